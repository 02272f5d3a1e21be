//! A trajectory made of synchronised steering pieces laid end to end.

use dammp_shared::{JointTrajectory, JointVector, DOF};

use super::steering::DimtTrajectory;

/// Consecutive [`DimtTrajectory`] pieces; piece k starts at `start_times_s()[k]`.
/// Each piece starts exactly where the previous one ends (the planners build them so:
/// tree nodes and shortcut end points are shared states).
#[derive(Debug, Clone, PartialEq)]
pub struct PiecewiseTrajectory {
    dof: usize,
    pieces: Vec<DimtTrajectory>,
    start_times_s: Vec<f64>,
    duration_s: f64,
}

impl PiecewiseTrajectory {
    /// An empty trajectory of `dof` joints (duration 0).
    pub fn new(dof: usize) -> Self {
        Self {
            dof,
            pieces: Vec::new(),
            start_times_s: Vec::new(),
            duration_s: 0.0,
        }
    }

    /// Builds from pieces in order (zero-length pieces are dropped).
    pub fn from_pieces(dof: usize, pieces: impl IntoIterator<Item = DimtTrajectory>) -> Self {
        let mut path = Self::new(dof);
        for p in pieces {
            path.push(p);
        }
        path
    }

    /// Appends a piece; panics if its joint count differs.
    pub fn push(&mut self, piece: DimtTrajectory) {
        assert_eq!(piece.dof(), self.dof, "piece joint count");
        if piece.duration_s() <= 0.0 {
            return;
        }
        self.start_times_s.push(self.duration_s);
        self.duration_s += piece.duration_s();
        self.pieces.push(piece);
    }

    pub fn dof(&self) -> usize {
        self.dof
    }

    pub fn duration_s(&self) -> f64 {
        self.duration_s
    }

    pub fn pieces(&self) -> &[DimtTrajectory] {
        &self.pieces
    }

    pub fn start_times_s(&self) -> &[f64] {
        &self.start_times_s
    }

    /// Index of the piece holding time `t` (the last piece for t at or past the end).
    fn piece_at(&self, t: f64) -> usize {
        let k = self.start_times_s.partition_point(|&s| s <= t);
        k.saturating_sub(1)
    }

    /// Writes positions and velocities at time `t` (clamped to [0, duration]).
    /// An empty trajectory writes nothing.
    pub fn state_into(&self, t: f64, q: &mut [f64], v: &mut [f64]) {
        if self.pieces.is_empty() {
            return;
        }
        let k = self.piece_at(t);
        self.pieces[k].state_into(t - self.start_times_s[k], q, v);
    }

    /// Positions and velocities at time `t`.
    pub fn state_at(&self, t: f64) -> (Vec<f64>, Vec<f64>) {
        let mut q = vec![0.0; self.dof];
        let mut v = vec![0.0; self.dof];
        self.state_into(t, &mut q, &mut v);
        (q, v)
    }

    /// Exact start state of the first piece (None when empty).
    pub fn start_state(&self) -> Option<(Vec<f64>, Vec<f64>)> {
        self.pieces.first().map(DimtTrajectory::start_state)
    }

    /// Exact end state of the last piece (None when empty).
    pub fn end_state(&self) -> Option<(Vec<f64>, Vec<f64>)> {
        self.pieces.last().map(DimtTrajectory::end_state)
    }

    /// End time of piece `k`: the next piece's start (the same number `state_into`
    /// uses), or the total duration for the last piece.
    fn piece_end(&self, k: usize) -> f64 {
        self.start_times_s
            .get(k + 1)
            .copied()
            .unwrap_or(self.duration_s)
    }

    /// The part between `t0` and `t1`, re-timed to start at 0. Its start state is
    /// exactly `state_at(t0)` and its end state exactly `state_at(t1)`.
    pub fn slice(&self, t0: f64, t1: f64) -> Self {
        let t0 = t0.clamp(0.0, self.duration_s);
        let t1 = t1.clamp(t0, self.duration_s);
        let mut out = Self::new(self.dof);
        for (k, piece) in self.pieces.iter().enumerate() {
            let (start, end) = (self.start_times_s[k], self.piece_end(k));
            let (lo, hi) = (t0.max(start), t1.min(end));
            if hi <= lo {
                continue;
            }
            let local_lo = lo - start;
            let local_hi = if hi >= end {
                piece.duration_s()
            } else {
                hi - start
            };
            if local_lo <= 0.0 && local_hi >= piece.duration_s() {
                out.push(piece.clone());
            } else {
                out.push(piece.slice(local_lo, local_hi));
            }
        }
        out
    }

    /// Appends every piece of `other`.
    pub fn extend(&mut self, other: Self) {
        for p in other.pieces {
            self.push(p);
        }
    }

    /// Largest |acceleration| of any joint in any piece.
    pub fn max_acceleration(&self, joint: usize) -> f64 {
        self.pieces
            .iter()
            .map(|p| p.joints()[joint].max_acceleration())
            .fold(0.0, f64::max)
    }

    /// Largest |velocity| of a joint anywhere on the trajectory.
    pub fn max_speed(&self, joint: usize) -> f64 {
        self.pieces
            .iter()
            .map(|p| p.joints()[joint].max_speed())
            .fold(0.0, f64::max)
    }

    /// Exact smallest and largest position of a joint.
    pub fn position_range(&self, joint: usize) -> (f64, f64) {
        self.pieces
            .iter()
            .map(|p| p.joints()[joint].position_range())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), (a, b)| {
                (lo.min(a), hi.max(b))
            })
    }

    /// Samples a six-joint trajectory at `rate_hz` from t = 0 for `steps` control steps
    /// (steps + 1 samples; times past the end give the end state). None when the
    /// trajectory does not have six joints.
    pub fn to_joint_trajectory(&self, rate_hz: f64, steps: usize) -> Option<JointTrajectory> {
        if self.dof != DOF || self.pieces.is_empty() {
            return None;
        }
        let mut out = JointTrajectory::with_capacity(rate_hz, steps + 1);
        let (mut q, mut v): (JointVector, JointVector) = ([0.0; DOF], [0.0; DOF]);
        for k in 0..=steps {
            self.state_into(k as f64 / rate_hz, &mut q, &mut v);
            out.push(q, v);
        }
        Some(out)
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;
    use crate::planning::steering::{steer, SteerProblem};

    fn three_pieces() -> PiecewiseTrajectory {
        let states = [
            ([0.0, 0.0], [0.0, 0.0]),
            ([0.7, -0.4], [0.3, 0.9]),
            ([-0.2, 0.5], [-1.0, 0.0]),
            ([0.1, 0.1], [0.5, -0.5]),
        ];
        let pieces = states.windows(2).map(|w| {
            steer(&SteerProblem {
                q0: &w[0].0,
                v0: &w[0].1,
                q1: &w[1].0,
                v1: &w[1].1,
                v_max: &[1.2, 1.5],
                a_max: &[2.0, 3.0],
            })
            .unwrap()
        });
        PiecewiseTrajectory::from_pieces(2, pieces)
    }

    proptest! {
        #[test]
        fn slice_matches_sampling_and_its_ends_are_exact(a in 0.0f64..1.0, b in 0.0f64..1.0) {
            let path = three_pieces();
            let total = path.duration_s();
            let (t0, t1) = (a.min(b) * total, a.max(b) * total);
            let part = path.slice(t0, t1);
            prop_assert!((part.duration_s() - (t1 - t0)).abs() < 1e-12);
            if part.duration_s() > 0.0 {
                prop_assert_eq!(part.start_state().unwrap(), path.state_at(t0));
                prop_assert_eq!(part.end_state().unwrap(), path.state_at(t1));
            }
            for k in 0..=20 {
                let s = part.duration_s() * k as f64 / 20.0;
                let (qa, va) = part.state_at(s);
                let (qb, vb) = path.state_at(t0 + s);
                for j in 0..2 {
                    prop_assert!((qa[j] - qb[j]).abs() < 1e-9 && (va[j] - vb[j]).abs() < 1e-9);
                }
            }
            // Cutting at t0 and gluing back gives the same end state, exactly.
            let mut glued = path.slice(0.0, t0);
            glued.extend(path.slice(t0, total));
            prop_assert_eq!(glued.end_state(), path.end_state());
            prop_assert!((glued.duration_s() - total).abs() < 1e-12);
        }
    }

    #[test]
    fn samples_at_the_control_rate() {
        assert!(
            three_pieces().to_joint_trajectory(240.0, 10).is_none(),
            "two joints"
        );
        let q1 = [0.1, -0.2, 0.3, 0.0, 0.5, -0.1];
        let v1 = [0.5, 0.0, -0.3, 1.0, 0.0, 0.2];
        let piece = steer(&SteerProblem {
            q0: &[0.0; 6],
            v0: &[0.0; 6],
            q1: &q1,
            v1: &v1,
            v_max: &[3.0; 6],
            a_max: &[12.5, 12.5, 12.5, 15.0, 15.0, 15.0],
        })
        .unwrap();
        let path = PiecewiseTrajectory::from_pieces(6, [piece]);
        let steps = (path.duration_s() * 240.0).ceil() as usize;
        let traj = path.to_joint_trajectory(240.0, steps).unwrap();
        assert_eq!(traj.len(), steps + 1);
        assert_eq!(traj.q[0], [0.0; 6]);
        // Past the end the samples hold the exact end state.
        assert_eq!((traj.q[steps], traj.qd[steps]), (q1, v1));
        let (q, v) = path.state_at(5.0 / 240.0);
        assert_eq!((traj.q[5].to_vec(), traj.qd[5].to_vec()), (q, v));
    }
}
