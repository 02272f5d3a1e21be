//! The safety check every joint trajectory passes before any execution: finite numbers,
//! joint position, velocity and acceleration limits, and collisions.
//!
//! Accelerations are finite differences of consecutive velocity samples at the control
//! rate, which is what a position/velocity-tracking controller is asked to do.

use dammp_shared::{JointTrajectory, Robot, SceneConfig, DOF};
use serde::Serialize;

use crate::collision::CollisionModel;

/// Relative slack on velocity and acceleration limits (numerical round-off of exact
/// profiles sampled at the control rate).
pub const LIMIT_SLACK: f64 = 1e-6;

/// Why a trajectory was refused.
#[derive(Debug, Clone, PartialEq, Serialize, thiserror::Error)]
#[serde(tag = "violation", rename_all = "snake_case")]
pub enum SafetyViolation {
    #[error("trajectory is empty or its q and q̇ rows differ in number")]
    Shape,
    #[error("trajectory sampled at {rate_hz} Hz, the controller runs at {expected_hz} Hz")]
    Rate { rate_hz: f64, expected_hz: f64 },
    #[error("non-finite value at step {step}")]
    NotFinite { step: usize },
    #[error(
        "joint {joint} position {value:.4} rad at step {step} is outside [{lower:.4}, {upper:.4}]"
    )]
    Position {
        step: usize,
        joint: usize,
        value: f64,
        lower: f64,
        upper: f64,
    },
    #[error("joint {joint} velocity {value:.3} rad/s at step {step} exceeds the limit {limit:.3}")]
    Velocity {
        step: usize,
        joint: usize,
        value: f64,
        limit: f64,
    },
    #[error(
        "joint {joint} acceleration {value:.2} rad/s² at step {step} exceeds the limit {limit:.2}"
    )]
    Acceleration {
        step: usize,
        joint: usize,
        value: f64,
        limit: f64,
    },
    #[error("collision between {a} and {b} at step {step}")]
    Collision { step: usize, a: String, b: String },
}

/// Steps between collision checks of a motion at `scene`'s control rate: about 30
/// checks per second.
pub fn collision_stride(scene: &SceneConfig) -> usize {
    (scene.control.rate_hz / 30.0).round().max(1.0) as usize
}

/// The check before an execution: limits at every step, collisions (with the ring up to
/// `release_step`) at [`collision_stride`], for the setup's robot and scene.
pub fn check_motion(
    setup: &crate::config::Setup,
    collision: &CollisionModel,
    release_step: usize,
    motion: &JointTrajectory,
) -> Result<(), SafetyViolation> {
    check_trajectory(
        &setup.robot,
        &setup.scene,
        Some(collision),
        collision_stride(&setup.scene),
        Some(release_step),
        motion,
    )
}

/// Checks the sample rate (the scene's control rate), limits at every step and
/// collisions at every `collision_stride`-th step (and the last). `collision` may be
/// None to check limits only. Steps after `release_step` are checked without the ring,
/// which has left the gripper.
pub fn check_trajectory(
    robot: &Robot,
    scene: &SceneConfig,
    collision: Option<&CollisionModel>,
    collision_stride: usize,
    release_step: Option<usize>,
    traj: &JointTrajectory,
) -> Result<(), SafetyViolation> {
    if traj.is_empty() || traj.q.len() != traj.qd.len() {
        return Err(SafetyViolation::Shape);
    }
    let expected_hz = scene.control.rate_hz;
    if !(traj.rate_hz.is_finite() && (traj.rate_hz - expected_hz).abs() <= 1e-9 * expected_hz) {
        return Err(SafetyViolation::Rate {
            rate_hz: traj.rate_hz,
            expected_hz,
        });
    }
    let (lower, upper) = robot.position_limits();
    let vmax = robot.velocity_limits();
    let amax = scene.robot.acceleration_limits;
    for step in 0..traj.len() {
        let (q, qd) = (&traj.q[step], &traj.qd[step]);
        if q.iter().chain(qd).any(|v| !v.is_finite()) {
            return Err(SafetyViolation::NotFinite { step });
        }
        for joint in 0..DOF {
            if q[joint] < lower[joint] || q[joint] > upper[joint] {
                return Err(SafetyViolation::Position {
                    step,
                    joint,
                    value: q[joint],
                    lower: lower[joint],
                    upper: upper[joint],
                });
            }
            if qd[joint].abs() > vmax[joint] * (1.0 + LIMIT_SLACK) {
                return Err(SafetyViolation::Velocity {
                    step,
                    joint,
                    value: qd[joint],
                    limit: vmax[joint],
                });
            }
            if step > 0 {
                let acc = (qd[joint] - traj.qd[step - 1][joint]) * traj.rate_hz;
                if acc.abs() > amax[joint] * (1.0 + LIMIT_SLACK) {
                    return Err(SafetyViolation::Acceleration {
                        step,
                        joint,
                        value: acc,
                        limit: amax[joint],
                    });
                }
            }
        }
    }
    if let Some(model) = collision {
        let stride = collision_stride.max(1);
        let last = traj.len() - 1;
        for step in (0..traj.len()).step_by(stride).chain(std::iter::once(last)) {
            let released = release_step.is_some_and(|l| step > l);
            let hit = if released {
                model.first_collision_without_ring(&traj.q[step])
            } else {
                model.first_collision(&traj.q[step])
            };
            if let Some((a, b)) = hit {
                return Err(SafetyViolation::Collision { step, a, b });
            }
        }
    }
    Ok(())
}

/// Largest ratio |acceleration| / limit over a trajectory (finite differences).
pub fn peak_acceleration_ratio(scene: &SceneConfig, traj: &JointTrajectory) -> f64 {
    let amax = scene.robot.acceleration_limits;
    let mut worst: f64 = 0.0;
    for step in 1..traj.len() {
        for j in 0..DOF {
            let acc = (traj.qd[step][j] - traj.qd[step - 1][j]) * traj.rate_hz;
            worst = worst.max(acc.abs() / amax[j]);
        }
    }
    worst
}
