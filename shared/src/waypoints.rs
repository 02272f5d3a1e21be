//! The linear-waypoint alternative to the VMP parameterization (the paper's smoothness
//! ablation, Table III): N_wp = 32 waypoints per joint, evenly spaced in phase, joined
//! by straight lines, plus the length L. The same 193 numbers as the VMP vector.
//!
//! Layout: `p[k * 6 + j]` = waypoint k (at s = k / 31) of joint j, for k in 0..32;
//! `p[192]` = L.

use crate::robot::{JointVector, DOF};
use crate::trajectory::JointTrajectory;
use crate::vmp::{VmpError, MIN_STEPS};

/// Number of waypoints per joint.
pub const N_WAYPOINTS: usize = 32;
/// Length of the waypoint parameter vector.
pub const WAYPOINT_PARAM_LEN: usize = N_WAYPOINTS * DOF + 1;

/// A throw as linear waypoints.
#[derive(Debug, Clone, PartialEq)]
pub struct WaypointParams {
    pub waypoints: Vec<JointVector>,
    pub steps: f64,
}

fn lerp(a: &JointVector, b: &JointVector, t: f64) -> JointVector {
    std::array::from_fn(|j| a[j] + (b[j] - a[j]) * t)
}

impl WaypointParams {
    pub fn to_vec(&self) -> Vec<f64> {
        let mut p: Vec<f64> = self.waypoints.iter().flatten().copied().collect();
        p.push(self.steps);
        p
    }

    pub fn from_slice(p: &[f64]) -> Result<Self, VmpError> {
        if p.len() != WAYPOINT_PARAM_LEN {
            return Err(VmpError::WrongLength(p.len()));
        }
        if let Some(i) = p.iter().position(|v| !v.is_finite()) {
            return Err(VmpError::NotFinite(i));
        }
        let steps = p[WAYPOINT_PARAM_LEN - 1];
        if !(MIN_STEPS as f64 - 0.5..=100_000.0).contains(&steps) {
            return Err(VmpError::BadSteps(steps));
        }
        Ok(Self {
            waypoints: (0..N_WAYPOINTS)
                .map(|k| std::array::from_fn(|j| p[k * DOF + j]))
                .collect(),
            steps,
        })
    }

    /// Samples a trajectory (every control step 0..=L) at the waypoint phases.
    pub fn fit(traj: &JointTrajectory) -> Result<Self, VmpError> {
        let n = traj.len();
        if n < MIN_STEPS + 1 {
            return Err(VmpError::BadInput);
        }
        let steps = n - 1;
        let waypoints = (0..N_WAYPOINTS)
            .map(|k| {
                let x = k as f64 / (N_WAYPOINTS - 1) as f64 * steps as f64;
                let i = (x.floor() as usize).min(steps - 1);
                lerp(&traj.q[i], &traj.q[i + 1], x - i as f64)
            })
            .collect();
        Ok(Self {
            waypoints,
            steps: steps as f64,
        })
    }

    pub fn step_count(&self) -> usize {
        (self.steps.round() as usize).max(MIN_STEPS)
    }

    /// Position at phase s and the segment's slope dq/ds.
    fn at(&self, s: f64) -> (JointVector, JointVector) {
        let x = s.clamp(0.0, 1.0) * (N_WAYPOINTS - 1) as f64;
        let i = (x.floor() as usize).min(N_WAYPOINTS - 2);
        let (a, b) = (&self.waypoints[i], &self.waypoints[i + 1]);
        let slope = std::array::from_fn(|j| (b[j] - a[j]) * (N_WAYPOINTS - 1) as f64);
        (lerp(a, b, x - i as f64), slope)
    }

    pub fn position_at(&self, s: f64) -> JointVector {
        self.at(s).0
    }

    /// q and q̇ (slope of the current segment divided by T) at every step 0..=L.
    pub fn evaluate(&self, rate_hz: f64) -> JointTrajectory {
        let steps = self.step_count();
        let duration = steps as f64 / rate_hz;
        let mut traj = JointTrajectory::with_capacity(rate_hz, steps + 1);
        for l in 0..=steps {
            let (q, dq) = self.at(l as f64 / steps as f64);
            traj.push(q, std::array::from_fn(|j| dq[j] / duration));
        }
        traj
    }
}
