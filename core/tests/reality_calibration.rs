//! Calibration check of the `reality` stand-in against the paper's real-arm figures,
//! with motion-planning throws only: thirty plans to r = 1.8 m (ten of each of three
//! plan seeds) executed once each, and each seed's first plan repeated ten times
//! ([`dammp_core::reality_calibration`], the same measurement `dammp calibrate-reality`
//! prints). Fails when a figure leaves its range:
//! bias 5-15 cm, spread across plans 12-15 cm, the same plan repeated 2-4 cm.

use dammp_core::collision::{CollisionConfig, CollisionModel};
use dammp_core::config::Setup;
use dammp_core::planning::{PipelineConfig, Planner};
use dammp_core::reality_calibration::{spreads, SpreadConfig, RANGES};
use dammp_core::simulation::{RealityBackend, SimBackend, SimConfig};

#[test]
fn reality_matches_the_calibration_targets_with_planned_throws() {
    let setup = Setup::load_default().unwrap();
    let collision = CollisionModel::new(&setup, &CollisionConfig::default()).unwrap();
    let sim_config = SimConfig::load(&setup.assets_dir).unwrap();
    let sim = SimBackend::new(setup.scene.clone(), setup.robot.clone(), sim_config.clone());
    let planner = Planner::new(&setup, &collision, PipelineConfig::default(), Some(&sim)).unwrap();
    let reality = RealityBackend::load(
        SimBackend::new(setup.scene.clone(), setup.robot.clone(), sim_config),
        &setup.assets_dir,
    )
    .unwrap();
    let measure = |config| spreads(&setup, &planner, &reality, config, &mut || {}).unwrap();
    let s = measure(SpreadConfig::default());
    eprintln!(
        "reality v{} with planned throws: bias {:.3} m, spread across plans {:.3} m, same plan repeated {:.3} m",
        reality.version(),
        s.bias_m,
        s.plan_spread_m,
        s.repeat_spread_m
    );
    assert_eq!(s.no_plan, 0, "every calibration plan is found");
    assert_eq!(s.not_seen, 0, "the camera sees every calibration landing");
    assert_eq!(s.plan_errors_m.len(), 30);
    assert!(RANGES.bias_m.contains(s.bias_m), "bias {}", s.bias_m);
    assert!(
        RANGES.plan_spread_m.contains(s.plan_spread_m),
        "spread across plans {}",
        s.plan_spread_m
    );
    assert!(
        RANGES.repeat_spread_m.contains(s.repeat_spread_m),
        "same plan repeated {}",
        s.repeat_spread_m
    );
    assert!(s.in_range());
    // Deterministic: the first seed's first plans measured again land where they did.
    let again = measure(SpreadConfig {
        plans: 2,
        repeats: 2,
        seeds: vec![1],
        ..SpreadConfig::default()
    });
    assert_eq!(again.plan_errors_m, s.plan_errors_m[..2]);
    assert_eq!(again.repeat_errors_m, s.repeat_errors_m[..2]);
}
