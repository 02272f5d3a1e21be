//! The scene TOML loader (parse, then validate): no panic; what it accepts writes back
//! to TOML it loads identically.
#![no_main]

use dammp_server::shared::SceneConfig;
use libfuzzer_sys::fuzz_target;

fn load(text: &str) -> Option<SceneConfig> {
    let scene: SceneConfig = toml::from_str(text).ok()?;
    scene.validate().ok()?;
    Some(scene)
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Some(scene) = load(text) {
        let written = toml::to_string(&scene).expect("a valid scene writes");
        assert_eq!(load(&written), Some(scene));
    }
});
