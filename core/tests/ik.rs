//! Inverse kinematics against forward kinematics: random reachable poses are solved
//! within limits and tolerance; unreachable ones return an error, never a wrong answer.

use dammp_core::config::Setup;
use dammp_core::kinematics::{joint_velocities_for_twist, pose_error, IkConfig, IkSolver};
use dammp_shared::{JointVector, DOF};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random_q(setup: &Setup, rng: &mut impl Rng) -> JointVector {
    let (lo, hi) = setup.robot.position_limits();
    std::array::from_fn(|i| rng.random_range(lo[i]..=hi[i]))
}

#[test]
fn solves_99_percent_of_1000_random_reachable_poses() {
    let setup = Setup::load_default().unwrap();
    let solver = IkSolver::new(&setup.robot, IkConfig::default());
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    let (mut solved, mut starts) = (0, 0);
    for _ in 0..1000 {
        let q = random_q(&setup, &mut rng);
        let target = setup.robot.fk_tcp(&q);
        match solver.solve(&target, None, &mut rng) {
            Ok(sol) => {
                // Independent check of what the solver claims.
                let (dp, dr) = pose_error(&target, &setup.robot.fk_tcp(&sol.q));
                assert!(
                    dp < 1e-6 && dr < 1e-6,
                    "claimed solution off: {dp} m {dr} rad"
                );
                assert!(setup.robot.within_limits(&sol.q, 0.0), "{:?}", sol.q);
                solved += 1;
                starts += sol.starts;
            }
            Err(e) => eprintln!("unsolved: {e}"),
        }
    }
    eprintln!(
        "solved {solved}/1000, mean starts {:.2}",
        starts as f64 / solved as f64
    );
    assert!(solved >= 990, "only {solved} of 1000 solved");
}

#[test]
fn unreachable_and_non_finite_poses_are_errors() {
    let setup = Setup::load_default().unwrap();
    let solver = IkSolver::new(
        &setup.robot,
        IkConfig {
            restarts: 10,
            ..IkConfig::default()
        },
    );
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    // 3 m from the base: the arm reaches about 0.7 m.
    let far = Isometry3::from_parts(Translation3::new(3.0, 0.0, 1.0), UnitQuaternion::identity());
    assert!(solver.solve(&far, None, &mut rng).is_err());
    let nan = Isometry3::from_parts(
        Translation3::new(f64::NAN, 0.0, 1.0),
        UnitQuaternion::identity(),
    );
    assert!(solver.solve(&nan, None, &mut rng).is_err());
}

#[test]
fn initial_guess_near_the_solution_is_used_first() {
    let setup = Setup::load_default().unwrap();
    let solver = IkSolver::new(&setup.robot, IkConfig::default());
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let q = [0.4, 1.3, -1.1, 0.6, 0.5, -0.3];
    let target = setup.robot.fk_tcp(&q);
    let guess = q.map(|v| v + 0.01);
    let sol = solver.solve(&target, Some(&guess), &mut rng).unwrap();
    assert_eq!(sol.starts, 1);
    for i in 0..DOF {
        assert!((sol.q[i] - q[i]).abs() < 1e-6);
    }
}

#[test]
fn twist_map_inverts_the_jacobian() {
    let setup = Setup::load_default().unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let mut checked = 0;
    for _ in 0..200 {
        let q = random_q(&setup, &mut rng);
        let qd: JointVector = std::array::from_fn(|_| rng.random_range(-2.0..2.0));
        let (v, w) = setup.robot.tcp_twist(&q, &qd);
        let Ok(back) = joint_velocities_for_twist(&setup.robot, &q, &v, &w) else {
            continue; // near-singular configurations are refused, which is allowed
        };
        checked += 1;
        for i in 0..DOF {
            assert!(
                (back[i] - qd[i]).abs() < 1e-6,
                "joint {i}: {} vs {}",
                back[i],
                qd[i]
            );
        }
    }
    assert!(checked > 150, "too many singular draws: {checked}");
    // A stretched-out singular arm (q = 0 puts joints 4 and 6 in line) is refused.
    let (_, jac) = setup.robot.jacobian(&[0.0; DOF]);
    let smallest = jac.svd(false, false).singular_values.min();
    let res =
        joint_velocities_for_twist(&setup.robot, &[0.0; DOF], &Vector3::x(), &Vector3::zeros());
    assert_eq!(res.is_err(), smallest < 1e-4);
}
