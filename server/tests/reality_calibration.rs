//! Calibration check of the `reality` stand-in against the paper's Fig. 5 with
//! motion-planning throws only: ten plans to r = 1.8 m executed once each, and one
//! plan repeated ten times. The brief's targets: bias 5-15 cm, spread across plans
//! 5-10 cm, the same plan repeated 2-4 cm.

use dammp_server::config::Setup;
use dammp_server::motion::request_from_params;
use dammp_server::planning::{CollisionConfig, CollisionModel, PipelineConfig, Planner};
use dammp_server::simulation::{
    test_throws::bias_and_spread, Drag, ExecutionBackend, RealityBackend, SimBackend, SimConfig,
    SimStability, ThrowRequest,
};

/// Seed of the ten calibration plans (recorded in assets/config/reality.toml).
const CALIBRATION_SEED: u64 = 18;

#[test]
fn reality_matches_the_calibration_targets_with_planned_throws() {
    let setup = Setup::load_default().unwrap();
    let collision = CollisionModel::new(&setup, &CollisionConfig::default()).unwrap();
    let sim_config = SimConfig::load(&setup.assets_dir).unwrap();
    let sim = SimBackend::new(setup.scene.clone(), setup.robot.clone(), sim_config.clone());
    let check = SimStability { backend: &sim };
    let planner =
        Planner::new(&setup, &collision, PipelineConfig::default(), Some(&check)).unwrap();
    let requests: Vec<ThrowRequest> = (0..10)
        .map(|i| {
            let mut rng = Planner::rng_for(CALIBRATION_SEED, i);
            let t = planner.plan_target(1.8, 0.0, &mut rng).unwrap();
            request_from_params(&setup, &t.params, t.state.target_xy).0
        })
        .collect();
    let reality = RealityBackend::load(
        SimBackend::new(setup.scene.clone(), setup.robot.clone(), sim_config),
        &setup.assets_dir,
    )
    .unwrap();
    let err = |r: &ThrowRequest, seed: u64| {
        let e = reality.execute(r, seed, Drag::On).unwrap();
        [e.landing.xy[0] - e.target[0], e.landing.xy[1] - e.target[1]]
    };
    let plans: Vec<[f64; 2]> = requests
        .iter()
        .enumerate()
        .map(|(i, r)| err(r, i as u64))
        .collect();
    let repeats: Vec<[f64; 2]> = (0..10).map(|s| err(&requests[0], 100 + s)).collect();
    let (bias, plan_spread) = bias_and_spread(&plans);
    let (_, repeat_spread) = bias_and_spread(&repeats);
    eprintln!(
        "reality with planned throws: bias {bias:.3} m, spread across plans {plan_spread:.3} m, same plan repeated {repeat_spread:.3} m"
    );
    assert!((0.05..=0.15).contains(&bias), "bias {bias}");
    assert!(
        (0.05..=0.10).contains(&plan_spread),
        "plan spread {plan_spread}"
    );
    assert!(
        (0.02..=0.04).contains(&repeat_spread),
        "repeat spread {repeat_spread}"
    );
}
