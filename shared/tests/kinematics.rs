//! Forward kinematics and the Jacobian of the A1 model against derived ground truth.

mod common;

use common::{a1, random_q};
use dammp_shared::{robot::JointKind, DOF};
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// TCP at q = 0, derived by hand from the URDF joint origins with the rounded angles
/// taken as exact (1.5708 -> pi/2, 3.1416 -> pi):
/// - seg1 at (-0.0011147, 0, 0.75 + 0.0892), R = Rz(pi);
/// - joint 2 at seg1 + Rz(pi)(0, -4e-5, 0.0615) = (-0.0011147, 4e-5, 0.9007),
///   axes x2 = -x_W, y2 = z_W, z2 = y_W;
/// - joint 3 at + 0.34928 x2 + 0.02 y2 = (-0.3503947, 4e-5, 0.9207), x3 = z_W, y3 = x_W;
/// - joint 4 at + 0.07 x3 - 0.00395 y3 - 4e-5 z3 = (-0.3543447, 0, 0.9907), z4 = x_W,
///   y4 = -z_W;
/// - joint 5 at + 0.2776 z4 = (-0.0767447, 0, 0.9907), y5 = -x_W, z5 = z_W;
/// - joint 6 at - 0.1575 y5 - 0.00023266 z5 = (0.0807553, 0, 0.99046734),
///   x6 = y_W, y6 = z_W, z6 = x_W;
/// - TCP at + 0.05 z6 = (0.1307553, 0, 0.99046734), same axes.
///
/// The rounding of the angles moves the result by a few micrometres.
#[test]
fn tcp_at_zero_matches_hand_derivation() {
    let robot = a1();
    let tcp = robot.fk_tcp(&[0.0; DOF]);
    let expected = Vector3::new(0.1307553, 0.0, 0.990_467_34);
    let err = (tcp.translation.vector - expected).norm();
    assert!(
        err < 2e-5,
        "position {:?} vs {expected:?}",
        tcp.translation.vector
    );
    // Columns: x_tcp = y_W, y_tcp = z_W, z_tcp = x_W.
    let r = Rotation3::from_matrix_unchecked(Matrix3::new(
        0.0, 0.0, 1.0, //
        1.0, 0.0, 0.0, //
        0.0, 1.0, 0.0,
    ));
    let angle = tcp
        .rotation
        .angle_to(&UnitQuaternion::from_rotation_matrix(&r));
    assert!(angle < 5e-5, "rotation off by {angle} rad");
}

#[test]
fn model_has_six_arm_joints_and_two_prismatic_fingers() {
    let robot = a1();
    let names: Vec<_> = (0..DOF).map(|i| robot.arm_joint(i).name.clone()).collect();
    assert_eq!(
        names,
        [
            "arm_joint1",
            "arm_joint2",
            "arm_joint3",
            "arm_joint4",
            "arm_joint5",
            "arm_joint6"
        ]
    );
    assert_eq!(robot.finger_joints.len(), 2);
    for &f in &robot.finger_joints {
        let j = &robot.joints[f];
        assert_eq!(j.kind, JointKind::Prismatic);
        assert_eq!((j.lower, j.upper, j.velocity_limit), (0.0, 0.03, 0.25));
    }
    let (lo, hi) = robot.position_limits();
    assert_eq!(lo[1], 0.0);
    assert_eq!(hi[2], 0.0);
    assert_eq!(robot.velocity_limits()[2], 7.5398);
}

#[test]
fn fk_of_links_agrees_with_tcp_chain() {
    let robot = a1();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let tcp = robot.link_index("tcp").unwrap();
    for _ in 0..100 {
        let q = random_q(&robot, &mut rng);
        let links = robot.fk_links(&q, &[0.0, 0.0]);
        let a = robot.fk_tcp(&q);
        assert!((links[tcp].translation.vector - a.translation.vector).norm() < 1e-12);
        assert!(links[tcp].rotation.angle_to(&a.rotation) < 1e-12);
    }
}

#[test]
fn fingers_open_away_from_each_other() {
    let robot = a1();
    let g1 = robot.link_index("gripper1").unwrap();
    let g2 = robot.link_index("gripper2").unwrap();
    let q = [0.0; DOF];
    let gap = |v: f64| {
        let l = robot.fk_links(&q, &[v, v]);
        (l[g1].translation.vector - l[g2].translation.vector).norm()
    };
    assert!(gap(0.03) > gap(0.0) + 0.05);
}

/// The geometric Jacobian equals central finite differences of FK: linear rows from
/// the TCP position, angular rows from the rotation increment R(q + h e_i) R(q - h e_i)^T.
#[test]
fn jacobian_matches_finite_differences_at_1000_configurations() {
    let robot = a1();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let h = 1e-6;
    let mut worst: f64 = 0.0;
    for _ in 0..1000 {
        let q = random_q(&robot, &mut rng);
        let (_, jac) = robot.jacobian(&q);
        for i in 0..DOF {
            let mut qp = q;
            let mut qm = q;
            qp[i] += h;
            qm[i] -= h;
            let (tp, tm) = (robot.fk_tcp(&qp), robot.fk_tcp(&qm));
            let lin = (tp.translation.vector - tm.translation.vector) / (2.0 * h);
            let ang = (tp.rotation * tm.rotation.inverse()).scaled_axis() / (2.0 * h);
            for r in 0..3 {
                worst = worst.max((jac[(r, i)] - lin[r]).abs());
                worst = worst.max((jac[(r + 3, i)] - ang[r]).abs());
            }
        }
    }
    assert!(worst < 1e-6, "largest Jacobian deviation {worst}");
}

#[test]
fn spherical_wrist_axes_meet() {
    // Axes 4, 5 and 6 pass within 0.3 mm of arm_seg5's origin.
    let robot = a1();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let seg5 = robot.link_index("arm_seg5").unwrap();
    for _ in 0..20 {
        let q = random_q(&robot, &mut rng);
        let (_, jac) = robot.jacobian(&q);
        let c = robot.fk_links(&q, &[]).swap_remove(seg5).translation.vector;
        let tcp = robot.fk_tcp(&q).translation.vector;
        for i in 3..DOF {
            // Linear column = axis x (p_tcp - p_axis): the wrist centre's velocity from
            // joint i is zero, i.e. axis x (c - p_axis) = lin_i - axis x (tcp - c).
            let axis = Vector3::new(jac[(3, i)], jac[(4, i)], jac[(5, i)]);
            let lin = Vector3::new(jac[(0, i)], jac[(1, i)], jac[(2, i)]);
            let at_centre = lin - axis.cross(&(tcp - c));
            assert!(at_centre.norm() < 3e-4, "joint {i}: {}", at_centre.norm());
        }
    }
}

#[test]
fn malformed_urdf_is_refused_with_a_reason() {
    let base = nalgebra::Isometry3::identity();
    let err = dammp_shared::Robot::from_urdf_str("<robot", "tcp", base).unwrap_err();
    assert!(err.to_string().contains("parse"), "{err}");
    let err = dammp_shared::Robot::from_urdf_str(common::A1_URDF, "nope", base).unwrap_err();
    assert!(err.to_string().contains("nope"), "{err}");
    let err = dammp_shared::Robot::from_urdf_str(common::A1_URDF, "arm_seg4", base).unwrap_err();
    assert!(err.to_string().contains("revolute"), "{err}");
}
