//! DIMT steering: the time-optimal trajectory between two states (q0, v0) -> (q1, v1)
//! of an n-joint double integrator with per-joint velocity and acceleration limits,
//! every joint synchronised to one common duration (Kunz & Stilman 2014).
//!
//! Scheme:
//! 1. per joint, the minimum time and the open interval of durations it cannot achieve
//!    ([`one_dof`]);
//! 2. the common duration T is the smallest time >= every joint's minimum that lies
//!    outside every joint's infeasible interval: start at the largest minimum and,
//!    while T falls inside some joint's interval, move it to that interval's upper end
//!    and check all joints again;
//! 3. each joint gets its least-acceleration profile of exactly T.
//!
//! Position limits are not part of steering; callers check them on the result
//! ([`JointProfile::position_range`] is exact).

mod one_dof;
mod profile;

pub use one_dof::{OneDofTiming, Segment};
pub use profile::{JointProfile, JointState};

use one_dof::OneDof;

/// Why a steering problem has no answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SteerError {
    #[error("`{field}` has {got} entries, expected {expected} (one per joint)")]
    Dimension {
        field: &'static str,
        expected: usize,
        got: usize,
    },
    #[error("`{field}`[{joint}] = {value} is not a finite number")]
    NotFinite {
        field: &'static str,
        joint: usize,
        value: f64,
    },
    #[error("limit `{field}`[{joint}] = {value} must be positive")]
    NonPositiveLimit {
        field: &'static str,
        joint: usize,
        value: f64,
    },
    #[error("`{field}`[{joint}] = {value} exceeds the velocity limit {limit}")]
    VelocityOutOfLimit {
        field: &'static str,
        joint: usize,
        value: f64,
        limit: f64,
    },
    #[error("no profile of duration {duration_s} s for joint {joint} (numerical failure)")]
    NoProfile { joint: usize, duration_s: f64 },
}

/// A steering problem: boundary states and limits, one entry per joint.
#[derive(Debug, Clone, Copy)]
pub struct SteerProblem<'a> {
    pub q0: &'a [f64],
    pub v0: &'a [f64],
    pub q1: &'a [f64],
    pub v1: &'a [f64],
    pub v_max: &'a [f64],
    pub a_max: &'a [f64],
}

impl SteerProblem<'_> {
    pub fn dof(&self) -> usize {
        self.q0.len()
    }

    /// Checks lengths, finiteness, positive limits and boundary velocities within the
    /// limits (a relative overshoot of 1e-9, as rounding produces, is accepted).
    pub fn validate(&self) -> Result<(), SteerError> {
        let n = self.dof();
        let fields = [
            ("q0", self.q0),
            ("v0", self.v0),
            ("q1", self.q1),
            ("v1", self.v1),
            ("vmax", self.v_max),
            ("amax", self.a_max),
        ];
        for (field, values) in fields {
            if values.len() != n {
                return Err(SteerError::Dimension {
                    field,
                    expected: n,
                    got: values.len(),
                });
            }
            if let Some((joint, &value)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                return Err(SteerError::NotFinite {
                    field,
                    joint,
                    value,
                });
            }
        }
        for (field, values) in [("vmax", self.v_max), ("amax", self.a_max)] {
            if let Some((joint, &value)) = values.iter().enumerate().find(|(_, v)| **v <= 0.0) {
                return Err(SteerError::NonPositiveLimit {
                    field,
                    joint,
                    value,
                });
            }
        }
        for (field, values) in [("v0", self.v0), ("v1", self.v1)] {
            for (joint, (&value, &limit)) in values.iter().zip(self.v_max).enumerate() {
                if value.abs() > limit * (1.0 + one_dof::REL_TOL) {
                    return Err(SteerError::VelocityOutOfLimit {
                        field,
                        joint,
                        value,
                        limit,
                    });
                }
            }
        }
        Ok(())
    }

    fn joint(&self, j: usize) -> OneDof {
        let vm = self.v_max[j];
        OneDof {
            d: self.q1[j] - self.q0[j],
            v0: self.v0[j].clamp(-vm, vm),
            v1: self.v1[j].clamp(-vm, vm),
            v_max: vm,
            a_max: self.a_max[j],
        }
    }

    /// Minimum time and infeasible interval of joint `j` (input assumed valid).
    pub fn joint_timing(&self, j: usize) -> OneDofTiming {
        self.joint(j).timing()
    }
}

/// The synchronised minimum duration of a validated problem, seconds.
fn sync_time_unchecked(p: &SteerProblem) -> f64 {
    let n = p.dof();
    let mut t = (0..n)
        .map(|j| p.joint_timing(j).min_time_s)
        .fold(0.0, f64::max);
    // Each pass either leaves T unchanged (done) or moves it to the upper end of one
    // joint's interval; T only grows, so at most n + 1 passes.
    for _ in 0..=n {
        let mut moved = false;
        for j in 0..n {
            if let Some(upper) = p.joint_timing(j).blocks(t) {
                t = upper;
                moved = true;
            }
        }
        if !moved {
            break;
        }
    }
    t
}

/// The synchronised minimum duration T of a steering problem, seconds, without
/// building the profiles (the nearest-neighbour metric of the RRT).
pub fn sync_time(p: &SteerProblem) -> Result<f64, SteerError> {
    p.validate()?;
    Ok(sync_time_unchecked(p))
}

/// Solves a steering problem: the synchronised time-optimal trajectory.
pub fn steer(p: &SteerProblem) -> Result<DimtTrajectory, SteerError> {
    p.validate()?;
    let duration_s = sync_time_unchecked(p);
    let joints = (0..p.dof())
        .map(|j| {
            let phases = p
                .joint(j)
                .fixed_time(duration_s)
                .ok_or(SteerError::NoProfile {
                    joint: j,
                    duration_s,
                })?;
            Ok(JointProfile::new(
                p.q0[j], p.v0[j], p.q1[j], p.v1[j], phases,
            ))
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(DimtTrajectory { duration_s, joints })
}

/// A synchronised multi-joint trajectory: every joint's profile lasts `duration_s`.
#[derive(Debug, Clone, PartialEq)]
pub struct DimtTrajectory {
    duration_s: f64,
    joints: Vec<JointProfile>,
}

impl DimtTrajectory {
    pub fn duration_s(&self) -> f64 {
        self.duration_s
    }

    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    pub fn joints(&self) -> &[JointProfile] {
        &self.joints
    }

    /// Writes the positions and velocities at time `t` (clamped to [0, duration]; at
    /// or past the end, the exact end state).
    pub fn state_into(&self, t: f64, q: &mut [f64], v: &mut [f64]) {
        if t >= self.duration_s {
            for (j, profile) in self.joints.iter().enumerate() {
                q[j] = profile.q_end;
                v[j] = profile.v_end;
            }
            return;
        }
        for (j, profile) in self.joints.iter().enumerate() {
            let s = profile.state_at(t);
            q[j] = s.q;
            v[j] = s.v;
        }
    }

    /// Positions and velocities at time `t`.
    pub fn state_at(&self, t: f64) -> (Vec<f64>, Vec<f64>) {
        let mut q = vec![0.0; self.dof()];
        let mut v = vec![0.0; self.dof()];
        self.state_into(t, &mut q, &mut v);
        (q, v)
    }

    /// The exact start state.
    pub fn start_state(&self) -> (Vec<f64>, Vec<f64>) {
        let q = self.joints.iter().map(|p| p.q_start).collect();
        let v = self.joints.iter().map(|p| p.v_start).collect();
        (q, v)
    }

    /// The exact end state (the steering target).
    pub fn end_state(&self) -> (Vec<f64>, Vec<f64>) {
        let q = self.joints.iter().map(|p| p.q_end).collect();
        let v = self.joints.iter().map(|p| p.v_end).collect();
        (q, v)
    }

    /// The part between `t0` and `t1`, re-timed to start at 0. Start and end states
    /// are exactly those `state_into` gives at `t0` and `t1` (the exact end state at
    /// or past the duration).
    pub fn slice(&self, t0: f64, t1: f64) -> Self {
        let t0 = t0.clamp(0.0, self.duration_s);
        let t1 = t1.clamp(t0, self.duration_s);
        let joints = if t0 >= self.duration_s {
            self.joints.iter().map(JointProfile::at_end).collect()
        } else {
            let to_end = t1 >= self.duration_s;
            self.joints
                .iter()
                .map(|p| p.slice(t0, t1, to_end))
                .collect()
        };
        Self {
            duration_s: t1 - t0,
            joints,
        }
    }
}

#[cfg(test)]
mod tests;
