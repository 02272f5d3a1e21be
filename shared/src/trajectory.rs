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

/// The motion after release: every joint keeps its release velocity for `settle_s`
/// (the settling horizon of the scene's control settings), then brakes at its acceleration limit until it
/// stops. Returns the samples after the release step (step L + 1 onwards), ending
/// when the last joint is at rest; positions are exact on the piecewise-parabolic
/// profile at each control step.
pub fn release_tail(
    q_release: &JointVector,
    qd_release: &JointVector,
    acceleration_limits: &JointVector,
    settle_s: f64,
    rate_hz: f64,
) -> JointTrajectory {
    let dt = 1.0 / rate_hz;
    let stop_after: JointVector =
        std::array::from_fn(|j| qd_release[j].abs() / acceleration_limits[j]);
    let brake_s = stop_after.iter().copied().fold(0.0, f64::max);
    let total = settle_s + brake_s;
    let n = (total / dt - 1e-9).ceil().max(0.0) as usize;
    let mut tail = JointTrajectory::with_capacity(rate_hz, n);
    for k in 1..=n {
        let t = (k as f64 * dt).min(total);
        let mut q = [0.0; crate::robot::DOF];
        let mut qd = [0.0; crate::robot::DOF];
        for j in 0..crate::robot::DOF {
            let v = qd_release[j];
            if t <= settle_s {
                q[j] = q_release[j] + v * t;
                qd[j] = v;
            } else {
                let tb = (t - settle_s).min(stop_after[j]);
                let a = -v.signum() * acceleration_limits[j];
                q[j] = q_release[j] + v * settle_s + v * tb + 0.5 * a * tb * tb;
                qd[j] = v + a * tb;
            }
        }
        tail.push(q, qd);
    }
    tail
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tail_settles_then_brakes_to_rest_within_limits() {
        let qr = [0.0, 1.0, -1.0, 0.5, 0.0, 0.2];
        let vr = [2.4, -1.2, 0.0, 3.0, -0.6, 1.5];
        let acc = [12.5, 12.5, 12.5, 15.0, 15.0, 15.0];
        let tail = release_tail(&qr, &vr, &acc, 0.1, 240.0);
        // Longest brake: joint 3 (index 3), 3.0 / 15 = 0.2 s; plus 0.1 s settle = 72 steps.
        assert_eq!(tail.len(), 72);
        // During settling the velocity is held: after 24 steps q = q_r + v * 0.1.
        assert!((tail.q[23][0] - 0.24).abs() < 1e-12);
        assert_eq!(tail.qd[23], vr);
        // At the end every joint is at rest, having travelled v^2 / (2 a) while braking.
        let last = tail.len() - 1;
        for j in 0..6 {
            assert!(tail.qd[last][j].abs() < 1e-12);
            let expected = qr[j] + vr[j] * 0.1 + vr[j] * vr[j].abs() / (2.0 * acc[j]);
            assert!((tail.q[last][j] - expected).abs() < 1e-12, "joint {j}");
        }
        // Acceleration never exceeds the limit (finite differences of velocity).
        for k in 1..tail.len() {
            for j in 0..6 {
                let a = (tail.qd[k][j] - tail.qd[k - 1][j]) * 240.0;
                assert!(a.abs() <= acc[j] + 1e-9);
            }
        }
    }
}
