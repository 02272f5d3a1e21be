//! Quick rejection of release states before planning (necessary conditions in the
//! style of Zhang, Luo and Hauser 2012).
//!
//! # Scheme
//! The arm starts at rest at q_release and must pass q_release again with q̇_release,
//! so each joint has to swing back first and accelerate through it. Accelerating from
//! rest to q̇ at the acceleration limit a covers q̇² / (2a) at best, so the joint's
//! turning point lies at least that far behind q_release, against the direction of q̇.
//! A candidate is refused when, for any joint:
//! - q_release is outside the position limits (`position_limit`);
//! - |q̇_release| exceeds the velocity limit (`velocity_limit`);
//! - the wind-up room q̇² / (2a) behind q_release, against the direction of q̇, leaves
//!   the joint's range (`wind_up_room`);
//! - the motion after release (release velocities held for `scene.control.settle_s`,
//!   then braking at the acceleration limits: [`dammp_shared::trajectory::release_tail`])
//!   leaves the joint's range (`tail_position_limit`) or collides when checked every
//!   [`QuickRejectConfig::collision_dt_s`] and at rest (`tail_collision`). The ring
//!   counts as held during the settling horizon (it leaves between the opening
//!   fingers) and as gone while the arm brakes; the fingers keep their closed shape.
//!
//! These conditions are necessary, not sufficient: the planner still has to find a
//! collision-free wind-up within the velocity limits.

use dammp_shared::trajectory::release_tail;
use dammp_shared::{JointVector, DOF};
use serde::{Deserialize, Serialize};

use crate::collision::CollisionModel;
use crate::config::Setup;

/// Tunables of the quick rejection.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct QuickRejectConfig {
    /// Time between collision checks of the post-release motion, seconds. Default
    /// 1/30 s, the paper's collision resolution dt_col (section IV).
    pub collision_dt_s: f64,
    /// Slack on position limits, radians. Default 1e-9 (round-off of the tail's
    /// closed form only).
    pub position_tolerance_rad: f64,
}

impl Default for QuickRejectConfig {
    fn default() -> Self {
        Self {
            collision_dt_s: 1.0 / 30.0,
            position_tolerance_rad: 1e-9,
        }
    }
}

/// Why a release state cannot start a throw.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, thiserror::Error)]
#[serde(tag = "reason", rename_all = "snake_case")]
pub enum Rejection {
    #[error("joint {joint} at {q_rad:.4} rad is outside [{lower:.4}, {upper:.4}]")]
    PositionLimit {
        joint: usize,
        q_rad: f64,
        lower: f64,
        upper: f64,
    },
    #[error("joint {joint} velocity {qd_rad_per_s:.4} rad/s exceeds the limit {limit:.4}")]
    VelocityLimit {
        joint: usize,
        qd_rad_per_s: f64,
        limit: f64,
    },
    #[error("joint {joint} needs {needed_rad:.4} rad of wind-up room, has {available_rad:.4}")]
    WindUpRoom {
        joint: usize,
        needed_rad: f64,
        available_rad: f64,
    },
    #[error("joint {joint} leaves its range {time_s:.4} s after release (at {q_rad:.4} rad)")]
    TailPositionLimit {
        joint: usize,
        time_s: f64,
        q_rad: f64,
    },
    #[error("`{a}` hits `{b}` {time_s:.4} s after release")]
    TailCollision { time_s: f64, a: String, b: String },
}

impl Rejection {
    /// Stable snake_case name for counters.
    pub fn name(&self) -> &'static str {
        match self {
            Self::PositionLimit { .. } => "position_limit",
            Self::VelocityLimit { .. } => "velocity_limit",
            Self::WindUpRoom { .. } => "wind_up_room",
            Self::TailPositionLimit { .. } => "tail_position_limit",
            Self::TailCollision { .. } => "tail_collision",
        }
    }
}

fn check_limits(
    setup: &Setup,
    q: &JointVector,
    qd: &JointVector,
    tol: f64,
) -> Result<(), Rejection> {
    let robot = &setup.robot;
    let (lower, upper) = robot.position_limits();
    let vmax = robot.velocity_limits();
    for j in 0..DOF {
        if !(q[j] >= lower[j] - tol && q[j] <= upper[j] + tol) {
            return Err(Rejection::PositionLimit {
                joint: j,
                q_rad: q[j],
                lower: lower[j],
                upper: upper[j],
            });
        }
    }
    for j in 0..DOF {
        if qd[j].is_nan() || qd[j].abs() > vmax[j] {
            return Err(Rejection::VelocityLimit {
                joint: j,
                qd_rad_per_s: qd[j],
                limit: vmax[j],
            });
        }
    }
    Ok(())
}

fn check_wind_up(
    setup: &Setup,
    q: &JointVector,
    qd: &JointVector,
    tol: f64,
) -> Result<(), Rejection> {
    let (lower, upper) = setup.robot.position_limits();
    let acc = setup.scene.robot.acceleration_limits;
    for j in 0..DOF {
        let needed = qd[j] * qd[j] / (2.0 * acc[j]);
        let available = if qd[j] > 0.0 {
            q[j] - lower[j]
        } else {
            upper[j] - q[j]
        };
        if needed > available + tol {
            return Err(Rejection::WindUpRoom {
                joint: j,
                needed_rad: needed,
                available_rad: available,
            });
        }
    }
    Ok(())
}

fn check_tail(
    setup: &Setup,
    collision: &CollisionModel,
    config: &QuickRejectConfig,
    q: &JointVector,
    qd: &JointVector,
) -> Result<(), Rejection> {
    let scene = &setup.scene;
    let rate = scene.control.rate_hz;
    let tail = release_tail(
        q,
        qd,
        &scene.robot.acceleration_limits,
        scene.control.settle_s,
        rate,
    );
    let (lower, upper) = setup.robot.position_limits();
    let tol = config.position_tolerance_rad;
    for (k, qk) in tail.q.iter().enumerate() {
        if let Some(j) = (0..DOF).find(|&j| qk[j] < lower[j] - tol || qk[j] > upper[j] + tol) {
            return Err(Rejection::TailPositionLimit {
                joint: j,
                time_s: (k + 1) as f64 / rate,
                q_rad: qk[j],
            });
        }
    }
    let stride = ((config.collision_dt_s * rate).floor() as usize).max(1);
    let last = tail.len().saturating_sub(1);
    for (k, qk) in tail.q.iter().enumerate() {
        if (k + 1) % stride != 0 && k != last {
            continue;
        }
        // The ring rides between the opening fingers while the release velocities are
        // held, and has left once the arm brakes.
        let time_s = (k + 1) as f64 / rate;
        let hit = if time_s <= scene.control.settle_s + 1e-12 {
            collision.first_collision(qk)
        } else {
            collision.first_collision_without_ring(qk)
        };
        if let Some((a, b)) = hit {
            return Err(Rejection::TailCollision {
                time_s: (k + 1) as f64 / rate,
                a,
                b,
            });
        }
    }
    Ok(())
}

/// Checks the necessary conditions for a throw that releases at (`q`, `qd`); the
/// release configuration itself is assumed collision-free (the sampler checks it).
pub fn quick_reject(
    setup: &Setup,
    collision: &CollisionModel,
    config: &QuickRejectConfig,
    q: &JointVector,
    qd: &JointVector,
) -> Result<(), Rejection> {
    let tol = config.position_tolerance_rad;
    check_limits(setup, q, qd, tol)?;
    check_wind_up(setup, q, qd, tol)?;
    check_tail(setup, collision, config, q, qd)
}

#[cfg(test)]
#[path = "quick_reject_tests.rs"]
mod tests;
