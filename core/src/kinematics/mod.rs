//! Inverse kinematics and the twist -> joint-velocity map (forward kinematics and the
//! Jacobian are in `dammp_shared::robot`).

mod analytic;
mod ik;
mod velocity;

pub use analytic::{polish_config, AnalyticIk, AnalyticIkError};
pub use ik::{IkConfig, IkError, IkSolution, IkSolver};
pub use velocity::{joint_velocities_for_twist, VelocityError};

use nalgebra::{Isometry3, Vector3};

/// Position and rotation error between two poses (m, rad).
pub fn pose_error(a: &Isometry3<f64>, b: &Isometry3<f64>) -> (f64, f64) {
    let dp = (a.translation.vector - b.translation.vector).norm();
    let dr = (a.rotation * b.rotation.inverse()).angle();
    (dp, dr)
}

/// The 6-vector error (position; rotation as scaled axis) that takes `current` to
/// `target`, both in the world frame.
pub(crate) fn twist_error(target: &Isometry3<f64>, current: &Isometry3<f64>) -> [f64; 6] {
    let dp: Vector3<f64> = target.translation.vector - current.translation.vector;
    let dr = (target.rotation * current.rotation.inverse()).scaled_axis();
    [dp.x, dp.y, dp.z, dr.x, dr.y, dr.z]
}
