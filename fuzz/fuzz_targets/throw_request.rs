//! The throw request parser (`POST /api/throws` body): no panic, every refusal has a
//! message, and every accepted request has a finite target in the throwable range.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    match dammp_server::api::parse_throw_request(data) {
        Err(e) => assert!(!e.is_empty()),
        Ok(spec) => {
            let xy = spec.target.xy();
            assert!(xy.iter().all(|v| v.is_finite()));
            let r = xy[0].hypot(xy[1]);
            let (lo, hi) = dammp_server::shared::vocab::THROW_RANGE_M;
            assert!((lo..=hi).contains(&r), "accepted r = {r}");
            if let Some(m) = &spec.model {
                assert!(dammp_store::is_valid_name(m));
            }
        }
    }
});
