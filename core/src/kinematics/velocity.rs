//! Joint velocities that produce a given TCP twist.

use dammp_shared::{JointVector, Robot, DOF};
use nalgebra::{Vector3, Vector6};

/// Errors of the twist map.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum VelocityError {
    #[error("the arm is singular at this configuration (smallest singular value {0:.2e})")]
    Singular(f64),
}

/// Smallest singular value of the Jacobian accepted as regular.
const MIN_SINGULAR_VALUE: f64 = 1e-4;

/// Solves J(q) q̇ = (v, w) for the TCP's linear velocity `v` and angular velocity `w`
/// (world frame). Refuses near-singular configurations.
pub fn joint_velocities_for_twist(
    robot: &Robot,
    q: &JointVector,
    linear: &Vector3<f64>,
    angular: &Vector3<f64>,
) -> Result<JointVector, VelocityError> {
    let (_, jac) = robot.jacobian(q);
    let svd = jac.svd(true, true);
    let smallest = svd.singular_values.min();
    if smallest < MIN_SINGULAR_VALUE {
        return Err(VelocityError::Singular(smallest));
    }
    let twist = Vector6::new(
        linear.x, linear.y, linear.z, angular.x, angular.y, angular.z,
    );
    let qd = svd
        .solve(&twist, 0.0)
        .map_err(|_| VelocityError::Singular(smallest))?;
    Ok(std::array::from_fn::<f64, DOF, _>(|i| qd[i]))
}
