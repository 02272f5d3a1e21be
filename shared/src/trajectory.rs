//! Joint trajectories sampled at the control rate.

use serde::{Deserialize, Serialize};

use crate::robot::JointVector;

/// Positions (rad) and velocities (rad/s) of the arm joints at every control step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JointTrajectory {
    pub rate_hz: f64,
    pub q: Vec<JointVector>,
    pub qd: Vec<JointVector>,
}

impl JointTrajectory {
    pub fn with_capacity(rate_hz: f64, n: usize) -> Self {
        Self {
            rate_hz,
            q: Vec::with_capacity(n),
            qd: Vec::with_capacity(n),
        }
    }

    pub fn push(&mut self, q: JointVector, qd: JointVector) {
        self.q.push(q);
        self.qd.push(qd);
    }

    /// Number of samples (steps + 1 for a trajectory that includes both ends).
    pub fn len(&self) -> usize {
        self.q.len()
    }

    pub fn is_empty(&self) -> bool {
        self.q.is_empty()
    }

    /// Duration covered by the samples, seconds.
    pub fn duration_s(&self) -> f64 {
        self.len().saturating_sub(1) as f64 / self.rate_hz
    }
}
