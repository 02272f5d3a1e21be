//! The `dammp.joint_trajectory.v1` reader: no panic; what it accepts writes back to a
//! document it reads identically.
#![no_main]

use std::sync::OnceLock;

use dammp_core::config::Setup;
use dammp_core::simulation::read_document;
use libfuzzer_sys::fuzz_target;

fn setup() -> &'static Setup {
    static SETUP: OnceLock<Setup> = OnceLock::new();
    SETUP.get_or_init(|| Setup::load_default().expect("the default setup loads"))
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let s = setup();
    match read_document(text, &s.robot, &s.scene) {
        Err(e) => assert!(!e.to_string().is_empty()),
        Ok(read) => {
            let again = read_document(&read.to_json_pretty(), &s.robot, &s.scene)
                .expect("a written document reads back");
            assert_eq!(again, read);
        }
    }
});
