//! From a 193-number parameter vector to the motion an execution backend plays: the
//! VMP evaluated at the control rate up to release (step L), followed by the settle and
//! brake tail, with the planned release state of the ring from FK and the Jacobian at
//! step L through the fixed grasp. A planned throw becomes its motion the same way: the
//! plan up to release, then the tail.

use dammp_shared::vmp::{Basis, VmpError, VmpParams};

use crate::config::Setup;
use crate::planning::{with_tail, PlannedThrow};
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
    let request = ThrowRequest {
        trajectory: with_tail(&up_to_release, &setup.scene),
        release_step: steps,
        target,
    };
    let release = planned_release(setup, &request);
    (request, release)
}

/// The execution request of a planned throw aimed at `target`: the plan up to release
/// (step L, the parameters' step count), then the settle-and-brake tail. Planning for one
/// point and judging at another (residual correction) passes the real target here.
pub fn request_from_plan(setup: &Setup, plan: &PlannedThrow, target: [f64; 2]) -> ThrowRequest {
    ThrowRequest {
        trajectory: with_tail(&plan.trajectory, &setup.scene),
        release_step: plan.params.step_count(),
        target,
    }
}

/// The ring's release state a motion plans: FK and Jacobian at the release step through
/// the grasp.
pub fn planned_release(setup: &Setup, request: &ThrowRequest) -> ReleaseState {
    let l = request.release_step;
    let t = &request.trajectory;
    let ring = ring_state_in_grasp(&setup.robot, &setup.scene, &t.q[l], &t.qd[l]);
    ReleaseState {
        position_m: ring.position.into(),
        velocity_m_per_s: ring.velocity.into(),
        angular_velocity_rad_per_s: ring.angular_velocity.into(),
        time_s: l as f64 / t.rate_hz,
    }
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
