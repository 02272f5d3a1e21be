//! Tests of the execution backends against derived ground truth.

use std::sync::OnceLock;

use dammp_shared::{task, DOF};
use nalgebra::Vector3;

use super::test_throws::{build_throws, BuiltThrow};
use super::*;
use crate::config::Setup;
use crate::safety::SafetyViolation;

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

fn kinematic() -> KinematicBackend {
    let s = setup();
    KinematicBackend::new(s.scene.clone(), s.robot.clone(), 0.1)
}

fn release_state(t: &BuiltThrow) -> RingState {
    let p = t.planned_release;
    RingState {
        position: p.position_m.into(),
        velocity: p.velocity_m_per_s.into(),
        angular_velocity: p.angular_velocity_rad_per_s.into(),
    }
}

fn crossing(path: &[[f64; 3]]) -> [f64; 2] {
    let s = setup();
    let l = find_landing(path, s.scene.dt(), s.scene.peg.height_m, 0.08).unwrap();
    assert_eq!(l.kind, LandingKind::PegPlane);
    l.xy
}

#[test]
fn ring_only_flight_without_drag_is_the_analytic_projectile() {
    let s = setup();
    for t in throws_18().iter().take(4) {
        let start = release_state(t);
        let path = fly_ring_only(&s.scene, &sim_config(), &start, &DragLaw::NONE);
        let got = crossing(&path);
        let exact = task::ballistic_crossing(start.position, start.velocity, 0.1, 9.81).unwrap();
        let err = task::landing_error(got, exact);
        eprintln!(
            "ring-only rapier flight vs analytic projectile: {:.2e} m",
            err
        );
        assert!(err < 1e-3, "{err} m");
        // The throw was built to land on its target.
        assert!(task::landing_error(exact, t.request.target) < 1e-6);
    }
}

/// RK4 of dx/dt = v, dv/dt = -g e_z - d v (1 + |v|) at `h` seconds until z crosses
/// `plane` going down; the crossing is interpolated linearly (error ~ g h^2 / 8).
fn rk4_landing(p0: Vector3<f64>, v0: Vector3<f64>, d: f64, h: f64, plane: f64) -> [f64; 2] {
    let f = |v: &Vector3<f64>| Vector3::new(0.0, 0.0, -9.81) - d * v * (1.0 + v.norm());
    let (mut p, mut v) = (p0, v0);
    loop {
        let (k1p, k1v) = (v, f(&v));
        let v2 = v + k1v * (h / 2.0);
        let (k2p, k2v) = (v2, f(&v2));
        let v3 = v + k2v * (h / 2.0);
        let (k3p, k3v) = (v3, f(&v3));
        let v4 = v + k3v * h;
        let (k4p, k4v) = (v4, f(&v4));
        let pn = p + (k1p + 2.0 * k2p + 2.0 * k3p + k4p) * (h / 6.0);
        let vn = v + (k1v + 2.0 * k2v + 2.0 * k3v + k4v) * (h / 6.0);
        if pn.z < plane && p.z >= plane {
            let a = (p.z - plane) / (p.z - pn.z);
            return [p.x + a * (pn.x - p.x), p.y + a * (pn.y - p.y)];
        }
        (p, v) = (pn, vn);
    }
}

#[test]
fn ring_only_flight_with_drag_matches_an_rk4_integration_of_the_rule() {
    let s = setup();
    for t in throws_18().iter().take(4) {
        let start = release_state(t);
        let path = fly_ring_only(&s.scene, &sim_config(), &start, &DragLaw::damping(0.1));
        let got = crossing(&path);
        let reference = rk4_landing(start.position, start.velocity, 0.1, 1e-5, 0.1);
        let err = task::landing_error(got, reference);
        let short = task::landing_error(reference, t.request.target);
        eprintln!(
            "drag flight: rapier vs RK4 {:.2e} m (drag shortens by {:.3} m)",
            err, short
        );
        assert!(err < 5e-3, "{err} m");
        assert!(
            short > 0.05,
            "drag must matter for this test to mean anything"
        );
    }
}

#[test]
fn kinematic_lands_built_throws_on_target_and_short_with_drag() {
    let k = kinematic();
    for t in throws_18() {
        let e = k.execute(&t.request, 0, Drag::Off).unwrap();
        assert!(e.error_m < 0.01, "kinematic error {} m", e.error_m);
        assert!(e.success);
        assert_eq!(e.executed, t.request.trajectory);
        let v = Vector3::from(e.release.velocity_m_per_s);
        assert!((v - Vector3::from(t.planned_release.velocity_m_per_s)).norm() < 1e-6);
        let d = k.execute(&t.request, 0, Drag::On).unwrap();
        assert!(d.landing.xy[0] < e.landing.xy[0] - 0.05, "drag lands short");
    }
}

#[test]
fn rapier_arm_is_placed_where_the_robot_model_says() {
    let s = setup();
    let cfg = sim_config();
    let q = throws_18()[0].request.trajectory.q[0];
    let mut world = super::sim_arm::empty_world(&s.scene, &cfg);
    let arm = super::sim_arm::add_arm(&mut world, &s.robot, &cfg, &[0.0; DOF]);
    super::sim::set_configuration(&mut world, &arm, &q);
    let tcp =
        super::sim_arm::pose_from_rapier(world.bodies[arm.tcp_body].position()) * arm.body_from_tcp;
    let (dp, dr) = crate::kinematics::pose_error(&tcp, &s.robot.fk_tcp(&q));
    assert!(dp < 1e-5 && dr < 1e-5, "tcp off by {dp} m, {dr} rad");
    let (q_read, qd_read) = super::sim::joint_state(&world, &arm);
    for j in 0..DOF {
        assert!((q_read[j] - q[j]).abs() < 1e-6 && qd_read[j] == 0.0);
    }
}

#[test]
fn finger_pads_touch_the_rim_of_the_held_ring() {
    let s = setup();
    let cfg = sim_config();
    let q0 = throws_18()[0].request.trajectory.q[0];
    let mut world = super::sim_arm::empty_world(&s.scene, &cfg);
    let arm = super::sim_arm::add_arm(&mut world, &s.robot, &cfg, &q0);
    super::sim::set_configuration(&mut world, &arm, &q0);
    let tcp_body = super::sim_arm::pose_from_rapier(world.bodies[arm.tcp_body].position());
    let w = tcp_body * arm.body_from_tcp * task::tcp_from_ring(s.scene.ring.grasp_offset_m);
    let ring = super::sim_arm::add_ring(&mut world, &s.scene, &cfg, &w, true);
    assert_eq!(arm.finger_colliders.len(), 2);
    for &f in &arm.finger_colliders {
        let a = &world.colliders[f];
        let b = &world.colliders[world.bodies[ring.body].colliders()[0]];
        let c =
            rapier3d::parry::query::contact(a.position(), a.shape(), b.position(), b.shape(), 0.01)
                .unwrap()
                .expect("pad within 1 cm of the rim");
        // The URDF's closed fingers pinch a 10 mm rim: contact, no deep overlap.
        assert!(c.dist.abs() < 1e-4, "pad-rim distance {} m", c.dist);
    }
}

#[test]
fn sim_tracks_the_plan_and_lands_near_the_kinematic_landing() {
    let (k, b) = (kinematic(), sim());
    let mut diffs = Vec::new();
    let mut successes = 0;
    for t in throws_18() {
        let e = b.execute(&t.request, 0, Drag::Off).unwrap();
        let ke = k.execute(&t.request, 0, Drag::Off).unwrap();
        assert!(
            e.max_tracking_error_rad < 0.002,
            "tracking {}",
            e.max_tracking_error_rad
        );
        assert_eq!(e.executed.len(), t.request.trajectory.len());
        let d = task::landing_error(e.landing.xy, ke.landing.xy);
        assert!(d < 0.03, "sim vs kinematic {d} m");
        diffs.push(d);
        successes += usize::from(e.success);
    }
    let mean = diffs.iter().sum::<f64>() / diffs.len() as f64;
    eprintln!(
        "sim (no drag) vs kinematic: mean {:.4} m, max {:.4} m; success {}/{}",
        mean,
        diffs.iter().copied().fold(0.0, f64::max),
        successes,
        diffs.len()
    );
    assert!(successes * 10 >= diffs.len() * 8);
}

#[test]
fn sim_with_drag_lands_short_consistently() {
    let b = sim();
    let mut short = Vec::new();
    for t in throws_18().iter().take(5) {
        let off = b.execute(&t.request, 0, Drag::Off).unwrap();
        let on = b.execute(&t.request, 0, Drag::On).unwrap();
        let ds = off.landing.xy[0] - on.landing.xy[0];
        assert!(ds > 0.05, "drag shortens by {ds} m");
        assert!(!on.success || on.error_m > 0.0);
        short.push(on.target[0] - on.landing.xy[0]);
    }
    let (mean, spread) = bias_and_spread_1d(&short);
    eprintln!("sim with drag lands short of the target by {mean:.3} m (spread {spread:.3} m)");
}

fn bias_and_spread_1d(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    (
        m,
        (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / n).sqrt(),
    )
}

fn reality() -> RealityBackend {
    RealityBackend::load(sim(), &setup().assets_dir).unwrap()
}

#[test]
fn same_throw_and_seed_give_the_same_landing_bit_for_bit() {
    let t = &throws_18()[1].request;
    let b = sim();
    let a1 = b.execute(t, 5, Drag::On).unwrap();
    let a2 = b.execute(t, 5, Drag::On).unwrap();
    assert_eq!(a1.landing.xy[0].to_bits(), a2.landing.xy[0].to_bits());
    assert_eq!(a1, a2);
    let r = reality();
    let r1 = r.execute(t, 9, Drag::On).unwrap();
    let r2 = r.execute(t, 9, Drag::On).unwrap();
    assert_eq!(r1, r2);
    let r3 = r.execute(t, 10, Drag::On).unwrap();
    assert_ne!(r1.landing.xy, r3.landing.xy, "another seed, another throw");
}

/// FNV-1a over the bits of every executed joint position and flight point.
fn golden_hash(e: &Execution) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let rows = e.executed.q.iter().map(|r| r.to_vec());
    let points = e.flight_path.iter().map(|p| p.to_vec());
    for v in rows.chain(points).flatten() {
        for b in v.to_bits().to_le_bytes() {
            h = (h ^ b as u64).wrapping_mul(0x0100_0000_01b3);
        }
    }
    h
}

#[test]
fn golden_determinism_hash_of_a_simulated_throw() {
    // Pins the simulation: any change of the model, the solver settings or rapier's
    // arithmetic changes it (as rapier's own golden tests do). Update the constant
    // deliberately, with the reason, when the simulation is meant to change.
    let e = sim()
        .execute(&throws_18()[0].request, 0, Drag::Off)
        .unwrap();
    let h = golden_hash(&e);
    eprintln!("golden hash {h:#018x}");
    assert_eq!(h, GOLDEN);
}

const GOLDEN: u64 = 0x00bb_2af1_e0e2_c4a9;

#[test]
fn reality_departs_from_sim_by_the_motion_and_little_by_the_seed() {
    // Most of the gap is a function of the motion: ten throws differ from `sim` by far
    // more than one throw repeated with other seeds differs from itself. (The
    // calibration against the paper's figures, with planned throws, is the
    // `reality_calibration` integration test and `dammp calibrate-reality`.)
    let (r, s) = (reality(), sim());
    let gap = |t: &ThrowRequest, seed: u64| {
        let a = r.execute(t, seed, Drag::On).unwrap().landing.xy;
        let b = s.execute(t, seed, Drag::On).unwrap().landing.xy;
        [a[0] - b[0], a[1] - b[1]]
    };
    let throws = throws_18();
    let plans: Vec<[f64; 2]> = throws.iter().map(|t| gap(&t.request, 0)).collect();
    let repeats: Vec<[f64; 2]> = (0..10).map(|k| gap(&throws[0].request, 100 + k)).collect();
    let (_, plan_spread) = test_throws::bias_and_spread(&plans);
    let (_, repeat_spread) = test_throws::bias_and_spread(&repeats);
    eprintln!("reality - sim: spread across throws {plan_spread:.3} m, one throw repeated {repeat_spread:.3} m");
    assert!(repeat_spread > 0.005, "the seed draws the random parts");
    assert!(
        plan_spread > 2.0 * repeat_spread,
        "across throws {plan_spread}, repeated {repeat_spread}"
    );
}

fn exported(t: &BuiltThrow) -> ExportedThrow {
    let s = setup();
    export_document(&s.robot, &s.scene, &t.request, &t.planned_release)
}

#[test]
fn export_round_trips_and_has_exactly_the_format_keys() {
    let s = setup();
    let t = &throws_18()[2];
    let e = exported(t);
    let text = e.to_json_pretty();
    let back = read_document(&text, &s.robot, &s.scene).unwrap();
    // Bit-exact: serde_json's `float_roundtrip` parses the shortest representation back.
    assert!(back == e, "round trip changed the throw");
    assert!(document_request(&back) == t.request);
    let value: serde_json::Value = serde_json::from_str(&text).unwrap();
    let mut keys: Vec<&str> = value
        .as_object()
        .unwrap()
        .keys()
        .map(|k| k.as_str())
        .collect();
    keys.sort();
    let mut expected = vec![
        "format",
        "robot",
        "base_in_world",
        "joint_names",
        "rate_hz",
        "release_step",
        "positions",
        "velocities",
        "tcp",
        "ring_in_tcp",
        "ring",
        "target",
        "planned_release",
    ];
    expected.sort();
    assert_eq!(keys, expected);
    assert_eq!(value["format"], FORMAT_V1);
    assert_eq!(value["robot"], ROBOT_URDF);
    assert_eq!(value["tcp"]["link"], "tcp");
    assert_eq!(value["base_in_world"]["xyz"][2], 0.75);
    // The grasp as written: ring centre 0.085 m along z_tcp, Rx(-90 deg).
    let q = &value["ring_in_tcp"]["quaternion_xyzw"];
    let h = std::f64::consts::FRAC_1_SQRT_2;
    assert!(
        (q[0].as_f64().unwrap() + h).abs() < 1e-12 && (q[3].as_f64().unwrap() - h).abs() < 1e-12
    );
}

fn refused(e: &ExportedThrow) -> ExportError {
    let s = setup();
    let text = serde_json::to_string(e).unwrap();
    read_document(&text, &s.robot, &s.scene).unwrap_err()
}

#[test]
fn export_refuses_bad_files_with_the_reason() {
    let s = setup();
    let good = exported(&throws_18()[0]);
    let mut e = good.clone();
    e.format = "dammp.joint_trajectory.v0".into();
    assert!(matches!(refused(&e), ExportError::Format { .. }));
    let mut e = good.clone();
    e.velocities.pop();
    assert!(matches!(refused(&e), ExportError::RowCounts { .. }));
    let mut e = good.clone();
    e.release_step = e.positions.len();
    assert!(matches!(refused(&e), ExportError::ReleaseStep { .. }));
    let mut e = good.clone();
    e.joint_names.swap(0, 1);
    assert!(matches!(
        refused(&e),
        ExportError::Mismatch {
            field: "joint_names",
            ..
        }
    ));
    let mut e = good.clone();
    e.ring.mass = 0.05;
    assert!(matches!(
        refused(&e),
        ExportError::Mismatch { field: "ring", .. }
    ));
    // A position past joint 2's upper limit (3.1415 rad).
    let mut e = good.clone();
    e.positions[10][1] = 3.2;
    assert!(matches!(
        refused(&e),
        ExportError::Limit(SafetyViolation::Position {
            step: 10,
            joint: 1,
            ..
        })
    ));
    // A velocity jump of 0.1 rad/s in one step is 24 rad/s^2 > 12.5.
    let mut e = good.clone();
    let k = e.release_step / 2;
    e.velocities[k][0] += 0.1;
    match refused(&e) {
        ExportError::Limit(SafetyViolation::Acceleration { step, joint: 0, .. }) => {
            assert_eq!(step, k)
        }
        other => panic!("{other:?}"),
    }
    let mut e = good.clone();
    e.velocities[0][3] = 0.01;
    assert!(matches!(refused(&e), ExportError::NotAtRest { .. }));
    // Unknown keys and malformed rows are refused by the parser.
    let mut v = serde_json::to_value(&good).unwrap();
    v["extra"] = serde_json::json!(1);
    let err = read_document(&v.to_string(), &s.robot, &s.scene).unwrap_err();
    assert!(matches!(err, ExportError::Json { .. }));
    let mut v = serde_json::to_value(&good).unwrap();
    v["positions"][3] = serde_json::json!([0.0, 1.0]);
    assert!(read_document(&v.to_string(), &s.robot, &s.scene).is_err());
    assert!(read_document("{", &s.robot, &s.scene).is_err());
}

#[test]
fn backends_refuse_malformed_requests_before_simulating() {
    let mut r = throws_18()[0].request.clone();
    r.trajectory.q[5][2] = f64::NAN;
    assert_eq!(
        sim().execute(&r, 0, Drag::Off),
        Err(SimulationError::NotFinite { step: 5 })
    );
    let mut r = throws_18()[0].request.clone();
    r.release_step = r.trajectory.len();
    assert!(matches!(
        kinematic().execute(&r, 0, Drag::Off),
        Err(SimulationError::TooShort { .. })
    ));
    let mut r = throws_18()[0].request.clone();
    r.trajectory.rate_hz = 100.0;
    assert!(matches!(
        reality().execute(&r, 0, Drag::Off),
        Err(SimulationError::WrongRate { .. })
    ));
}
