//! The URDF loader: no panic, and every refusal has a message.
#![no_main]

use dammp_server::shared::Robot;
use libfuzzer_sys::fuzz_target;
use nalgebra::Isometry3;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Err(e) = Robot::from_urdf_str(text, "tcp", Isometry3::identity()) {
        assert!(!e.to_string().is_empty());
    }
});
