//! The job request parser (`POST /api/jobs` body, then validation): no panic, every
//! refusal has a message, and what it accepts round-trips through its stored form.
#![no_main]

use dammp_server::jobs::{JobPlan, JobSpec};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(spec) = serde_json::from_slice::<JobSpec>(data) else {
        return;
    };
    match spec.validate() {
        Err(e) => assert!(!e.is_empty()),
        Ok(()) => {
            let again = JobSpec::from_stored(spec.kind(), &spec.params());
            assert_eq!(again.as_ref(), Ok(&spec));
            assert!(!spec.stages().is_empty());
        }
    }
});
