use dammp_shared::task::ballistic_crossing;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::*;
use crate::collision::CollisionConfig;

fn fixture() -> (Setup, CollisionModel) {
    let setup = Setup::load_default().unwrap();
    let collision = CollisionModel::new(&setup, &CollisionConfig::default()).unwrap();
    (setup, collision)
}

fn v3(a: [f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

/// Checks every constraint of the goal manifold on a state, from FK and the Jacobian
/// of q_release alone.
fn assert_on_manifold(s: &Setup, m: &CollisionModel, cfg: &GoalManifoldConfig, st: &ThrowState) {
    let robot = &s.robot;
    let world_from_tcp = robot.fk_tcp(&st.q_release);
    let world_from_ring = world_from_tcp * tcp_from_ring(s.scene.ring.grasp_offset_m);
    let p = world_from_ring.translation.vector;
    assert!((p - v3(st.ring_position)).norm() < 1e-6, "ring position");
    // x_R horizontal, towards the target; z_R up.
    let x_r = world_from_ring.rotation * Vector3::x();
    let z_r = world_from_ring.rotation * Vector3::z();
    let to_target = Vector3::new(st.target_xy[0] - p.x, st.target_xy[1] - p.y, 0.0).normalize();
    assert!(
        x_r.z.abs() < 1e-6 && (x_r - to_target).norm() < 1e-6,
        "x_R {x_r:?}"
    );
    assert!((z_r - Vector3::z()).norm() < 1e-6, "z_R {z_r:?}");
    // Ring twist through the grasp from J(q) q̇.
    let (v_tcp, w) = robot.tcp_twist(&st.q_release, &st.qd_release);
    let v_ring = v_tcp + w.cross(&(p - world_from_tcp.translation.vector));
    assert!((v_ring - v3(st.ring_velocity)).norm() < 1e-6, "{v_ring:?}");
    assert!(v_ring.z.abs() < 1e-6);
    assert!(
        (w - Vector3::new(0.0, 0.0, st.spin_rad_per_s)).norm() < 1e-6,
        "{w:?}"
    );
    let [w_lo, w_hi] = cfg.spin_rad_per_s;
    assert!(st.spin_rad_per_s >= w_lo && st.spin_rad_per_s <= w_hi);
    // Surrogate variables inside their ranges (in the alpha = 0 frame).
    let [cx, cy] = [robot.arm_joint(0).parent_from_joint.translation.x, 0.0];
    let rho = (p.x - cx).hypot(p.y - cy);
    assert!(
        rho >= cfg.radius_m[0] - 1e-9 && rho <= cfg.radius_m[1] + 1e-9,
        "rho {rho}"
    );
    let h = p.z - s.scene.table.height_m;
    assert!(h >= cfg.height_above_table_m[0] - 1e-9 && h <= cfg.height_above_table_m[1] + 1e-9);
    // The drag-free flight crosses the peg top at the target.
    let g = s.scene.world.gravity_m_per_s2;
    let land = ballistic_crossing(p, v_ring, s.scene.peg.height_m, g).unwrap();
    assert!(
        (land[0] - st.target_xy[0]).hypot(land[1] - st.target_xy[1]) < 1e-6,
        "landing {land:?} target {:?}",
        st.target_xy
    );
    // Limits and collision.
    assert!(robot.within_limits(&st.q_release, 0.0));
    let vmax = robot.velocity_limits();
    assert!((0..DOF).all(|j| st.qd_release[j].abs() <= vmax[j]));
    assert!(!m.config_collides(&st.q_release));
}

#[test]
fn sampled_states_satisfy_every_constraint() {
    let (s, m) = fixture();
    let cfg = GoalManifoldConfig::default();
    let sampler = GoalManifold::new(&s, &m, cfg.clone()).unwrap();
    let quick = QuickRejectConfig::default();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut stats = SamplingStats::default();
    for (r, alpha) in [(1.0, 0.0), (1.5, 0.3), (2.0, -0.4), (2.5, 0.0), (1.8, 1.0)] {
        for _ in 0..4 {
            let st = sampler
                .sample(r, alpha, &quick, 10_000, &mut rng, &mut stats)
                .unwrap();
            let t = target_xy(r, alpha);
            assert!(
                (st.target_xy[0] - t[0]).abs() < 1e-12 && (st.target_xy[1] - t[1]).abs() < 1e-12
            );
            assert_on_manifold(&s, &m, &cfg, &st);
            assert_eq!(
                quick_reject(&s, &m, &quick, &st.q_release, &st.qd_release),
                Ok(())
            );
        }
    }
    assert_eq!(stats.accepted, 20);
    let rejected: u64 = stats.rejected.values().sum();
    assert_eq!(stats.candidates, stats.accepted + rejected);
}

#[test]
fn rotating_q1_rotates_the_release_state() {
    let (s, m) = fixture();
    let sampler = GoalManifold::new(&s, &m, GoalManifoldConfig::default()).unwrap();
    let [cx, cy] = sampler.pivot_xy();
    let (r, beta): (f64, f64) = (1.7, 0.6);
    let aim0 = Aim {
        target_xy: [cx + r, cy],
        distance_from_axis_m: r,
        angle_about_axis_rad: 0.0,
    };
    let aim1 = Aim {
        target_xy: [cx + r * beta.cos(), cy + r * beta.sin()],
        distance_from_axis_m: r,
        angle_about_axis_rad: beta,
    };
    let rot = Rotation3::from_axis_angle(&Vector3::z_axis(), beta);
    let pivot = Vector3::new(cx, cy, 0.0);
    let quick = QuickRejectConfig::default();
    let (mut compared, mut other_branch) = (0, 0);
    for seed in 0..60 {
        let a = sampler.sample_candidate(&aim0, &quick, &mut ChaCha8Rng::seed_from_u64(seed));
        let b = sampler.sample_candidate(&aim1, &quick, &mut ChaCha8Rng::seed_from_u64(seed));
        let (Ok(a), Ok(b)) = (a, b) else { continue };
        // The table is square, not round: a branch that passes at alpha = 0 may fail
        // rotated, and then another branch is taken.
        if (1..DOF).any(|j| (b.q_release[j] - a.q_release[j]).abs() > 1e-6) {
            other_branch += 1;
            continue;
        }
        compared += 1;
        assert!((b.q_release[0] - a.q_release[0] - beta).abs() < 1e-12);
        for j in 1..DOF {
            assert!((b.q_release[j] - a.q_release[j]).abs() < 1e-12);
        }
        for j in 0..DOF {
            assert!((b.qd_release[j] - a.qd_release[j]).abs() < 1e-9);
        }
        let pa = rot * (v3(a.ring_position) - pivot) + pivot;
        assert!((pa - v3(b.ring_position)).norm() < 1e-9);
        assert!((rot * v3(a.ring_velocity) - v3(b.ring_velocity)).norm() < 1e-9);
        // The rotated arm really is there: FK of the rotated q carries the ring.
        let ring = s.robot.fk_tcp(&b.q_release) * tcp_from_ring(s.scene.ring.grasp_offset_m);
        assert!((ring.translation.vector - v3(b.ring_position)).norm() < 1e-6);
    }
    assert!(
        compared >= 10 && other_branch <= compared,
        "{compared} {other_branch}"
    );
}

#[test]
fn the_sampler_can_be_shared_across_threads() {
    fn shared<T: Sync>(_: &T) {}
    let (s, m) = fixture();
    let sampler = GoalManifold::new(&s, &m, GoalManifoldConfig::default()).unwrap();
    shared(&sampler);
}

#[test]
fn aim_accounts_for_the_offset_of_joint_1() {
    let (s, m) = fixture();
    let sampler = GoalManifold::new(&s, &m, GoalManifoldConfig::default()).unwrap();
    let c = sampler.pivot_xy();
    // arm_joint1 sits 1.1147 mm behind the base origin (URDF).
    assert!((c[0] + 0.0011147).abs() < 1e-12 && c[1].abs() < 1e-12);
    let aim = sampler.aim(2.0, 0.5).unwrap();
    let back = [
        c[0] + aim.distance_from_axis_m * aim.angle_about_axis_rad.cos(),
        c[1] + aim.distance_from_axis_m * aim.angle_about_axis_rad.sin(),
    ];
    assert!((back[0] - 2.0 * 0.5f64.cos()).abs() < 1e-12);
    assert!((back[1] - 2.0 * 0.5f64.sin()).abs() < 1e-12);
}

#[test]
fn sampling_is_deterministic_for_a_seed() {
    let (s, m) = fixture();
    let sampler = GoalManifold::new(&s, &m, GoalManifoldConfig::default()).unwrap();
    let quick = QuickRejectConfig::default();
    let run = |seed| {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut stats = SamplingStats::default();
        let states: Vec<ThrowState> = (0..5)
            .map(|_| {
                sampler
                    .sample(1.5, 0.2, &quick, 10_000, &mut rng, &mut stats)
                    .unwrap()
            })
            .collect();
        (states, stats)
    };
    assert_eq!(run(9), run(9));
    assert_ne!(run(9).0, run(10).0);
}

#[test]
fn bad_input_is_refused() {
    let (s, m) = fixture();
    let bad = GoalManifoldConfig {
        radius_m: [0.9, 0.5],
        ..GoalManifoldConfig::default()
    };
    assert!(matches!(
        GoalManifold::new(&s, &m, bad),
        Err(GoalManifoldError::BadRange {
            field: "radius_m",
            ..
        })
    ));
    let bad = GoalManifoldConfig {
        spin_rad_per_s: [f64::NAN, 1.0],
        ..GoalManifoldConfig::default()
    };
    assert!(GoalManifold::new(&s, &m, bad).is_err());
    let low = GoalManifoldConfig {
        height_above_table_m: [-0.7, 0.1],
        ..GoalManifoldConfig::default()
    };
    assert!(matches!(
        GoalManifold::new(&s, &m, low),
        Err(GoalManifoldError::BadRange {
            field: "height_above_table_m",
            ..
        })
    ));
    let sampler = GoalManifold::new(&s, &m, GoalManifoldConfig::default()).unwrap();
    let quick = QuickRejectConfig::default();
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let mut stats = SamplingStats::default();
    for (r, a) in [(f64::NAN, 0.0), (-1.0, 0.0), (1.5, f64::INFINITY)] {
        assert!(matches!(
            sampler.sample(r, a, &quick, 10, &mut rng, &mut stats),
            Err(GoalManifoldError::BadTarget { .. })
        ));
    }
    assert_eq!(stats, SamplingStats::default(), "bad input changes nothing");
    // Out of reach: ring centres 3 m from the base.
    let far = GoalManifoldConfig {
        radius_m: [3.0, 3.1],
        ..GoalManifoldConfig::default()
    };
    let far = GoalManifold::new(&s, &m, far).unwrap();
    let r = far.sample(1.5, 0.0, &quick, 3, &mut rng, &mut stats);
    assert_eq!(r, Err(GoalManifoldError::Exhausted { candidates: 3 }));
    assert_eq!(stats.rejected.get("ik_failed"), Some(&3));
}

#[test]
fn acceptance_rates_are_reported() {
    // `cargo test -p dammp-core acceptance_rates -- --nocapture` prints the table.
    let (s, m) = fixture();
    let sampler = GoalManifold::new(&s, &m, GoalManifoldConfig::default()).unwrap();
    let quick = QuickRejectConfig::default();
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let mut stats = SamplingStats::default();
    for k in 0..40 {
        let r = 1.0 + 1.5 * (k as f64 + 0.5) / 40.0;
        sampler
            .sample(r, 0.0, &quick, 10_000, &mut rng, &mut stats)
            .unwrap();
    }
    println!(
        "accepted {} of {} candidates",
        stats.accepted, stats.candidates
    );
    for (name, reached, rate) in stats.filter_pass_rates() {
        println!(
            "  {name:<24} reached by {reached:>5}  passes {:>5.1}%",
            100.0 * rate
        );
    }
    // About 42 % of candidates pass in a similar region when IK finds nearly every branch.
    assert!(
        stats.acceptance_rate() > 0.15,
        "{}",
        stats.acceptance_rate()
    );
    let rates = stats.filter_pass_rates();
    assert_eq!(rates[0].1, stats.candidates);
    let survivors = rates
        .last()
        .map(|(_, reached, rate)| *reached as f64 * rate)
        .unwrap();
    assert!((survivors - stats.accepted as f64).abs() < 1e-6);
}

proptest::proptest! {
    #![proptest_config(proptest::test_runner::Config::with_cases(12))]

    /// Any seed, distance and angle: the state lies on the goal manifold.
    #[test]
    fn any_target_gives_states_on_the_manifold(
        seed in 0u64..10_000,
        r in 1.0f64..2.5,
        alpha in -1.0f64..1.0,
    ) {
        let (s, m) = fixture();
        let cfg = GoalManifoldConfig::default();
        let sampler = GoalManifold::new(&s, &m, cfg.clone()).unwrap();
        let quick = QuickRejectConfig::default();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut stats = SamplingStats::default();
        let st = sampler.sample(r, alpha, &quick, 10_000, &mut rng, &mut stats).unwrap();
        assert_on_manifold(&s, &m, &cfg, &st);
        proptest::prop_assert_eq!(quick_reject(&s, &m, &quick, &st.q_release, &st.qd_release), Ok(()));
    }
}

#[test]
fn the_opposite_spin_sign_is_infeasible_for_this_grasp() {
    // With this grasp the lobe of feasible releases holds positive spins only.
    let (s, m) = fixture();
    let pi = std::f64::consts::PI;
    let rate = |spin: [f64; 2]| {
        let cfg = GoalManifoldConfig {
            spin_rad_per_s: spin,
            ..GoalManifoldConfig::default()
        };
        let sampler = GoalManifold::new(&s, &m, cfg).unwrap();
        let quick = QuickRejectConfig::default();
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        let aim = sampler.aim(1.75, 0.0).unwrap();
        (0..300)
            .filter(|_| sampler.sample_candidate(&aim, &quick, &mut rng).is_ok())
            .count()
    };
    let positive = rate([1.5 * pi, 3.0 * pi]);
    let negative = rate([-3.0 * pi, -1.5 * pi]);
    println!("accepted of 300: positive spin {positive}, negative spin {negative}");
    assert!(positive > 60, "{positive}");
    assert!(negative <= 3, "{negative}");
}
