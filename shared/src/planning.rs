//! What planning one throw produces besides its motion, as the planner makes it, the
//! store keeps it and the HTTP API shows it: the sampled throw state (the release
//! state of the ring and the arm) and the planning statistics.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::robot::JointVector;

/// A release state of the ring and the arm.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ThrowState {
    /// Target peg position on the floor (world x, y), metres.
    pub target_xy: [f64; 2],
    /// Rotation added to q1 after sampling in the alpha = 0 frame, radians (the
    /// target's polar angle about joint 1's axis).
    pub angle_rad: f64,
    /// Ring centre at release, world frame, metres.
    pub ring_position: [f64; 3],
    /// Ring centre velocity at release, world frame, m/s (horizontal, towards the
    /// target).
    pub ring_velocity: [f64; 3],
    /// Spin about the world z axis (the ring normal), rad/s.
    pub spin_rad_per_s: f64,
    /// Joint positions at release, rad.
    #[cfg_attr(feature = "openapi", schema(value_type = Vec<f64>))]
    pub q_release: JointVector,
    /// Joint velocities at release, rad/s.
    #[cfg_attr(feature = "openapi", schema(value_type = Vec<f64>))]
    pub qd_release: JointVector,
}

/// Seconds spent per stage for one throw (all candidates included).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct StageSeconds {
    pub sampling: f64,
    pub planning: f64,
    pub smoothing: f64,
    pub filtering: f64,
    pub fitting: f64,
}

/// What planning one throw took.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct PlanStats {
    /// Candidates drawn from the goal manifold.
    pub candidates: u64,
    /// Rejections by reason, every stage.
    pub rejected: BTreeMap<String, u64>,
    /// Samples the RRT drew (1: the straight path was free).
    pub rrt_samples: usize,
    pub duration_planned_s: f64,
    pub duration_smoothed_s: f64,
    pub seconds: StageSeconds,
    /// RMS of the VMP fit over positions (rad) and velocities (rad/s).
    pub fit_rms_q_rad: f64,
    pub fit_rms_qd_rad_per_s: f64,
    /// Peak |acceleration| / limit of the fitted trajectory.
    pub fit_peak_acceleration_ratio: f64,
    /// Landings of the stability filter's two executions, when it ran.
    pub stability_landings: Option<[[f64; 2]; 2]>,
}
