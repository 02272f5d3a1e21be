//! The planning pipeline end to end against ground truth: planned throws, released
//! exactly (the `kinematic` model), land on their targets; in `sim` without drag they
//! land within the success radius; with drag they land short.

use dammp_core::collision::{CollisionConfig, CollisionModel};
use dammp_core::config::Setup;
use dammp_core::motion::request_from_params;
use dammp_core::planning::{PipelineConfig, PlannedThrow, Planner, TargetRange};
use dammp_core::safety::check_trajectory;
use dammp_core::simulation::{Drag, ExecutionBackend, KinematicBackend, SimBackend};
use dammp_shared::task::{ballistic_crossing, landing_error};

fn plan(
    setup: &Setup,
    n: u64,
    seed: u64,
    range: TargetRange,
    stability: bool,
) -> Vec<PlannedThrow> {
    let collision = CollisionModel::new(setup, &CollisionConfig::default()).unwrap();
    let sim = SimBackend::from_setup(setup).unwrap();
    let mut config = PipelineConfig::default();
    config.stability.enabled = stability;
    let planner = Planner::new(setup, &collision, config, Some(&sim)).unwrap();
    (0..n)
        .map(|i| planner.plan(seed, i, &range).unwrap())
        .collect()
}

#[test]
fn two_hundred_planned_throws_land_on_target_with_exact_release() {
    let setup = Setup::load_default().unwrap();
    let range = TargetRange::new(1.0, 2.5, 0.0).unwrap();
    let throws = plan(&setup, 200, 11, range, false);
    let collision = CollisionModel::new(&setup, &CollisionConfig::default()).unwrap();
    let kinematic = KinematicBackend::new(setup.scene.clone(), setup.robot.clone(), 0.1);
    let g = setup.scene.world.gravity_m_per_s2;
    let mut worst: f64 = 0.0;
    for (i, t) in throws.iter().enumerate() {
        // Release state from the resampled q, q̇ at step L by FK and the Jacobian.
        let l = t.trajectory.len() - 1;
        let (q, qd) = (t.trajectory.q[l], t.trajectory.qd[l]);
        let ring = dammp_core::simulation::ring_state_in_grasp(&setup.robot, &setup.scene, &q, &qd);
        let land =
            ballistic_crossing(ring.position, ring.velocity, setup.scene.peg.height_m, g).unwrap();
        let err = landing_error(land, t.state.target_xy);
        worst = worst.max(err);
        assert!(err < 0.01, "throw {i}: lands {err} m from its target");
        // The stored parameters give the same release (exact boundary conditions) and a
        // motion that passes the safety check.
        let (request, _) = request_from_params(&setup, &t.params, t.state.target_xy);
        assert_eq!(request.release_step, l);
        check_trajectory(
            &setup.robot,
            &setup.scene,
            Some(&collision),
            8,
            Some(l),
            &request.trajectory,
        )
        .unwrap_or_else(|e| panic!("throw {i}: {e}"));
        if i % 10 == 0 {
            let e = kinematic.execute(&request, 0, Drag::Off).unwrap();
            assert!(
                e.error_m < 0.01,
                "throw {i}: kinematic backend misses by {}",
                e.error_m
            );
        }
        // The plan starts at rest at the release configuration.
        for j in 0..6 {
            assert!((t.trajectory.q[0][j] - q[j]).abs() < 1e-9);
            assert!((t.state.q_release[j] - q[j]).abs() < 1e-9);
            assert!(t.trajectory.qd[0][j].abs() < 1e-12);
        }
    }
    eprintln!("worst kinematic landing error over 200 throws: {worst:.2e} m");
}

#[test]
fn planned_throws_land_in_sim_without_drag_and_short_with_drag() {
    let setup = Setup::load_default().unwrap();
    let range = TargetRange::new(1.5, 2.0, 0.0).unwrap();
    let throws = plan(&setup, 20, 5, range, true);
    let sim = SimBackend::from_setup(&setup).unwrap();
    let radius = setup.scene.success_radius_m();
    let (mut hits, mut shortfalls) = (0, Vec::new());
    for t in &throws {
        assert!(t.stable);
        let (request, _) = request_from_params(&setup, &t.params, t.state.target_xy);
        let off = sim.execute(&request, 0, Drag::Off).unwrap();
        hits += usize::from(off.error_m < radius);
        let on = sim.execute(&request, 0, Drag::On).unwrap();
        // Distance along the throw direction from the target (positive = short).
        let r_target = (t.state.target_xy[0].powi(2) + t.state.target_xy[1].powi(2)).sqrt();
        let r_landing = (on.landing.xy[0].powi(2) + on.landing.xy[1].powi(2)).sqrt();
        shortfalls.push(r_target - r_landing);
    }
    let mean = shortfalls.iter().sum::<f64>() / shortfalls.len() as f64;
    let spread = (shortfalls.iter().map(|s| (s - mean).powi(2)).sum::<f64>()
        / shortfalls.len() as f64)
        .sqrt();
    eprintln!(
        "sim without drag: {hits}/20 within {radius} m; with drag: short by {mean:.3} m on average, spread {spread:.3} m"
    );
    assert!(
        hits >= 16,
        "only {hits} of 20 planned throws land within the success radius"
    );
    assert!(shortfalls.iter().all(|s| *s > 0.03), "{shortfalls:?}");
    assert!(spread < 0.05, "drag shortfall spreads {spread} m");
}
