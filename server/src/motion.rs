//! From a 193-number parameter vector to the motion an execution backend plays: the
//! VMP evaluated at the control rate up to release (step L), followed by the settle and
//! brake tail, with the planned release state of the ring from FK and the Jacobian at
//! step L through the fixed grasp.

use dammp_shared::vmp::{Basis, VmpError, VmpParams};

use crate::config::Setup;
use crate::planning::with_tail;
use crate::simulation::{ring_state_in_grasp, ReleaseState, ThrowRequest};

/// The execution request and the planned release for parameters `params` aimed at
/// `target`.
pub fn request_from_params(
    setup: &Setup,
    params: &VmpParams,
    target: [f64; 2],
) -> (ThrowRequest, ReleaseState) {
    let rate = setup.scene.control.rate_hz;
    let up_to_release = params.evaluate(&Basis::default(), rate);
    let steps = up_to_release.len() - 1;
    let ring = ring_state_in_grasp(
        &setup.robot,
        &setup.scene,
        &up_to_release.q[steps],
        &up_to_release.qd[steps],
    );
    let request = ThrowRequest {
        trajectory: with_tail(&up_to_release, &setup.scene),
        release_step: steps,
        target,
    };
    let release = ReleaseState {
        position_m: ring.position.into(),
        velocity_m_per_s: ring.velocity.into(),
        angular_velocity_rad_per_s: ring.angular_velocity.into(),
        time_s: steps as f64 / rate,
    };
    (request, release)
}

/// [`request_from_params`] for a stored parameter vector.
pub fn request_from_vector(
    setup: &Setup,
    params: &[f64],
    target: [f64; 2],
) -> Result<(ThrowRequest, ReleaseState), VmpError> {
    Ok(request_from_params(
        setup,
        &VmpParams::from_slice(params)?,
        target,
    ))
}
