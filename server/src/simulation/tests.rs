//! Tests of the execution backends against derived ground truth.

use std::sync::OnceLock;

use dammp_shared::DOF;
use nalgebra::Vector3;

use super::test_throws::{build_throws, BuiltThrow};
use super::*;
use crate::config::Setup;

pub(crate) fn setup() -> &'static Setup {
    static SETUP: OnceLock<Setup> = OnceLock::new();
    SETUP.get_or_init(|| Setup::load_default().expect("assets load"))
}

pub(crate) fn sim_config() -> SimConfig {
    SimConfig::load(&setup().assets_dir).expect("sim.toml loads")
}

/// Ten throws to r = 1.8 m (the calibration set), built once.
pub(crate) fn throws_18() -> &'static [BuiltThrow] {
    static THROWS: OnceLock<Vec<BuiltThrow>> = OnceLock::new();
    THROWS.get_or_init(|| {
        let s = setup();
        let t = build_throws(&s.robot, &s.scene, 1.8, 10, 7);
        assert_eq!(t.len(), 10, "built throws");
        t
    })
}

fn sim() -> SimBackend {
    let s = setup();
    SimBackend::new(s.scene.clone(), s.robot.clone(), sim_config())
}

#[test]
fn explore_sim() {
    let s = setup();
    let k = KinematicBackend::new(s.scene.clone(), s.robot.clone(), 0.1);
    let b = sim();
    for t in throws_18().iter().take(10) {
        let start = std::time::Instant::now();
        let e = b.execute(&t.request, 0, Drag::Off).unwrap();
        let ms = start.elapsed().as_secs_f64() * 1e3;
        let ke = k.execute(&t.request, 0, Drag::Off).unwrap();
        let l = t.request.release_step;
        let ex = super::kinematic::ring_state_in_grasp(&s.robot, &s.scene, &e.executed.q[l], &e.executed.qd[l]);
        let qd_err: Vec<f64> = (0..6).map(|j| e.executed.qd[l][j] - t.request.trajectory.qd[l][j]).collect();
        eprintln!("ring v from executed q,qd {:?} qd err {:?}", ex.velocity, qd_err);
        eprintln!(
            "L={} sim {:?} kin {:?} diff {:.4} track {:.5} ms {:.1} rel v {:?} vs {:?} kind {:?}",
            t.request.release_step,
            e.landing.xy,
            ke.landing.xy,
            dammp_shared::task::landing_error(e.landing.xy, ke.landing.xy),
            e.max_tracking_error_rad,
            ms,
            e.release.velocity_m_per_s,
            ke.release.velocity_m_per_s,
            e.landing.kind
        );
    }
    let _ = (DOF, Vector3::<f64>::zeros());
}

#[test]
fn explore_pads() {
    let s = setup();
    let cfg = sim_config();
    let t = &throws_18()[0];
    let mut world = super::sim_arm::empty_world(&s.scene, &cfg);
    let q0 = t.request.trajectory.q[0];
    let arm = super::sim_arm::add_arm(&mut world, &s.robot, &cfg, &q0);
    super::sim::set_configuration(&mut world, &arm, &q0);
    let tcp_body = super::sim_arm::pose_from_rapier(world.bodies[arm.tcp_body].position());
    let w = tcp_body * arm.body_from_tcp * dammp_shared::task::tcp_from_ring(0.085);
    let ring = super::sim_arm::add_ring(&mut world, &s.scene, &cfg, &w, true);
    for &f in &arm.finger_colliders {
        let a = &world.colliders[f];
        let b = &world.colliders[world.bodies[ring.body].colliders()[0]];
        let d = rapier3d::parry::query::contact(a.position(), a.shape(), b.position(), b.shape(), 0.01).unwrap().map(|c| (c.dist, c.normal1, c.point1));
        eprintln!("pad-ring distance {d:?}");
    }
    let fk = s.robot.fk_tcp(&q0);
    eprintln!("tcp fk {:?} rapier {:?}", fk.translation.vector, (tcp_body * arm.body_from_tcp).translation.vector);
}

#[test]
fn explore_reality() {
    let s = setup();
    let r = RealityBackend::load(sim(), &s.assets_dir).unwrap();
    let err = |e: &Execution| [e.landing.xy[0] - e.target[0], e.landing.xy[1] - e.target[1]];
    let plans: Vec<[f64; 2]> = throws_18()
        .iter()
        .enumerate()
        .map(|(i, t)| err(&r.execute(&t.request, i as u64, Drag::On).unwrap()))
        .collect();
    let repeats: Vec<[f64; 2]> = (0..10)
        .map(|seed| err(&r.execute(&throws_18()[0].request, 100 + seed, Drag::On).unwrap()))
        .collect();
    eprintln!("plans {:?}", plans);
    eprintln!("repeats {:?}", repeats);
    eprintln!("plans bias/spread {:?} repeats {:?}", test_throws::bias_and_spread(&plans), test_throws::bias_and_spread(&repeats));
}
