//! What a planned motion must satisfy: joint limits and a configuration validity check
//! (collision freedom, supplied by the caller), tested along each steering edge.
//!
//! Velocity and acceleration limits hold on every steering result by construction;
//! position limits are checked exactly per parabolic phase (the extremum of a phase
//! can fall between two samples); validity is checked at samples every
//! `collision_dt_s` and at the edge's end.

use dammp_shared::{JointVector, Robot};

use super::steering::{DimtTrajectory, SteerError, SteerProblem};

/// "This configuration is collision-free" (and otherwise admissible). Implemented for
/// every `Fn(&[f64]) -> bool`.
pub trait ConfigurationValidity {
    fn is_valid(&self, q: &[f64]) -> bool;
}

impl<F: Fn(&[f64]) -> bool> ConfigurationValidity for F {
    fn is_valid(&self, q: &[f64]) -> bool {
        self(q)
    }
}

/// Accepts every configuration (a free space: only the joint limits apply).
#[derive(Debug, Clone, Copy, Default)]
pub struct FreeSpace;

impl ConfigurationValidity for FreeSpace {
    fn is_valid(&self, _q: &[f64]) -> bool {
        true
    }
}

/// Errors in planning input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LimitsError {
    #[error("`{field}` has {got} entries, expected {expected}")]
    Dimension {
        field: &'static str,
        expected: usize,
        got: usize,
    },
    #[error("joint {joint}: `{field}` = {value} is not valid ({reason})")]
    Invalid {
        field: &'static str,
        joint: usize,
        value: f64,
        reason: &'static str,
    },
}

/// Per-joint position (rad), velocity (rad/s) and acceleration (rad/s²) limits.
#[derive(Debug, Clone, PartialEq)]
pub struct JointLimits {
    q_min: Vec<f64>,
    q_max: Vec<f64>,
    v_max: Vec<f64>,
    a_max: Vec<f64>,
}

impl JointLimits {
    /// Checks that all four have one finite entry per joint, q_min < q_max and positive
    /// velocity and acceleration limits.
    pub fn new(
        q_min: Vec<f64>,
        q_max: Vec<f64>,
        v_max: Vec<f64>,
        a_max: Vec<f64>,
    ) -> Result<Self, LimitsError> {
        let n = q_min.len();
        for (field, values) in [("q_max", &q_max), ("v_max", &v_max), ("a_max", &a_max)] {
            if values.len() != n {
                return Err(LimitsError::Dimension {
                    field,
                    expected: n,
                    got: values.len(),
                });
            }
        }
        let bad = |field, joint, value, reason| {
            Err(LimitsError::Invalid {
                field,
                joint,
                value,
                reason,
            })
        };
        for j in 0..n {
            if !(q_min[j].is_finite() && q_max[j].is_finite() && q_min[j] < q_max[j]) {
                return bad("q_min", j, q_min[j], "finite and below q_max");
            }
            if !(v_max[j].is_finite() && v_max[j] > 0.0) {
                return bad("v_max", j, v_max[j], "positive and finite");
            }
            if !(a_max[j].is_finite() && a_max[j] > 0.0) {
                return bad("a_max", j, a_max[j], "positive and finite");
            }
        }
        Ok(Self {
            q_min,
            q_max,
            v_max,
            a_max,
        })
    }

    /// The arm's URDF position and velocity limits with the given acceleration limits
    /// (the scene's `robot.acceleration_limits`).
    pub fn for_robot(robot: &Robot, a_max: &JointVector) -> Result<Self, LimitsError> {
        let (lo, hi) = robot.position_limits();
        Self::new(
            lo.to_vec(),
            hi.to_vec(),
            robot.velocity_limits().to_vec(),
            a_max.to_vec(),
        )
    }

    pub fn dof(&self) -> usize {
        self.q_min.len()
    }
    pub fn q_min(&self) -> &[f64] {
        &self.q_min
    }
    pub fn q_max(&self) -> &[f64] {
        &self.q_max
    }
    pub fn v_max(&self) -> &[f64] {
        &self.v_max
    }
    pub fn a_max(&self) -> &[f64] {
        &self.a_max
    }

    /// Whether a state lies inside the position and velocity limits.
    pub fn contains(&self, q: &[f64], v: &[f64]) -> bool {
        (0..self.dof()).all(|j| {
            q[j] >= self.q_min[j]
                && q[j] <= self.q_max[j]
                && v[j].abs() <= self.v_max[j]
                && q[j].is_finite()
                && v[j].is_finite()
        })
    }

    /// The steering problem between two states under these limits.
    pub fn problem<'a>(
        &'a self,
        q0: &'a [f64],
        v0: &'a [f64],
        q1: &'a [f64],
        v1: &'a [f64],
    ) -> SteerProblem<'a> {
        SteerProblem {
            q0,
            v0,
            q1,
            v1,
            v_max: &self.v_max,
            a_max: &self.a_max,
        }
    }

    /// Minimum synchronised time between two states (the RRT's distance).
    pub fn steer_time(&self, q0: &[f64], v0: &[f64], q1: &[f64], v1: &[f64]) -> f64 {
        super::steering::sync_time(&self.problem(q0, v0, q1, v1)).unwrap_or(f64::INFINITY)
    }

    /// The steering trajectory between two states.
    pub fn steer(
        &self,
        q0: &[f64],
        v0: &[f64],
        q1: &[f64],
        v1: &[f64],
    ) -> Result<DimtTrajectory, SteerError> {
        super::steering::steer(&self.problem(q0, v0, q1, v1))
    }
}

/// Why an edge was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EdgeRejection {
    PositionLimit,
    Invalid,
}

/// Checks steering edges against position limits and a validity check.
pub struct EdgeChecker<'a, V: ConfigurationValidity + ?Sized> {
    pub limits: &'a JointLimits,
    pub validity: &'a V,
    /// Sampling period of the validity check, seconds (the paper's Δt_col).
    pub collision_dt_s: f64,
}

impl<V: ConfigurationValidity + ?Sized> EdgeChecker<'_, V> {
    /// Accepts an edge whose exact position range stays in the limits and whose
    /// configurations at t = k dt (k >= 1) and at the end are valid. The start is taken
    /// as already checked (it is a tree node or a point of a checked trajectory).
    pub fn check(&self, edge: &DimtTrajectory) -> Result<(), EdgeRejection> {
        let lim = self.limits;
        for (j, prof) in edge.joints().iter().enumerate() {
            let (lo, hi) = prof.position_range();
            if lo < lim.q_min[j] || hi > lim.q_max[j] {
                return Err(EdgeRejection::PositionLimit);
            }
        }
        let n = edge.dof();
        let mut q = vec![0.0; n];
        let mut v = vec![0.0; n];
        let t_end = edge.duration_s();
        let mut k = 1usize;
        loop {
            let t = (k as f64 * self.collision_dt_s).min(t_end);
            edge.state_into(t, &mut q, &mut v);
            if !self.validity.is_valid(&q) {
                return Err(EdgeRejection::Invalid);
            }
            if t >= t_end {
                return Ok(());
            }
            k += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one_joint(q_max: f64) -> JointLimits {
        JointLimits::new(vec![-1.0], vec![q_max], vec![2.0], vec![1.0]).unwrap()
    }

    #[test]
    fn position_limit_is_checked_at_the_parabola_vertex() {
        // From (0.9, +1) to (0.9, -1) with a = 1: a single braking phase whose vertex
        // is at 0.9 + v² / (2a) = 1.4; both ends are inside [-1, 1].
        let limits = one_joint(1.0);
        let edge = limits.steer(&[0.9], &[1.0], &[0.9], &[-1.0]).unwrap();
        assert!((edge.duration_s() - 2.0).abs() < 1e-12);
        let (lo, hi) = edge.joints()[0].position_range();
        assert!((hi - 1.4).abs() < 1e-12 && (lo - 0.9).abs() < 1e-12);
        // A period longer than the edge samples only its end, which is inside.
        let checker = EdgeChecker {
            limits: &limits,
            validity: &FreeSpace,
            collision_dt_s: 10.0,
        };
        assert_eq!(checker.check(&edge), Err(EdgeRejection::PositionLimit));
        let roomy = one_joint(1.4 + 1e-9);
        let checker = EdgeChecker {
            limits: &roomy,
            ..checker
        };
        assert_eq!(checker.check(&edge), Ok(()));
    }

    #[test]
    fn validity_is_sampled_every_period_and_at_the_end() {
        // Rest to rest over 1 rad, a = 1: T = 2 s. Record the sampled times.
        let limits = JointLimits::new(vec![-5.0], vec![5.0], vec![5.0], vec![1.0]).unwrap();
        let edge = limits.steer(&[0.0], &[0.0], &[1.0], &[0.0]).unwrap();
        let seen = std::cell::RefCell::new(Vec::new());
        let record = |q: &[f64]| {
            seen.borrow_mut().push(q[0]);
            true
        };
        let checker = EdgeChecker {
            limits: &limits,
            validity: &record,
            collision_dt_s: 0.3,
        };
        assert_eq!(checker.check(&edge), Ok(()));
        // t = 0.3, 0.6, ..., 1.8 and the end 2.0: seven samples; q(t) = t²/2 before
        // the switch at 1 s, 1 - (2 - t)²/2 after.
        let seen = seen.into_inner();
        assert_eq!(seen.len(), 7);
        assert!((seen[0] - 0.045).abs() < 1e-12);
        assert!((seen[5] - (1.0 - 0.02)).abs() < 1e-12);
        assert_eq!(seen[6], 1.0);
        // A configuration check that fails in the middle rejects the edge.
        let wall = |q: &[f64]| q[0] < 0.4 || q[0] > 0.6;
        let checker = EdgeChecker {
            limits: &limits,
            validity: &wall,
            collision_dt_s: 0.05,
        };
        assert_eq!(checker.check(&edge), Err(EdgeRejection::Invalid));
    }

    #[test]
    fn limits_are_validated() {
        let e = JointLimits::new(vec![0.0], vec![0.0], vec![1.0], vec![1.0]).unwrap_err();
        assert!(matches!(
            e,
            LimitsError::Invalid {
                field: "q_min",
                joint: 0,
                ..
            }
        ));
        let e = JointLimits::new(vec![0.0], vec![1.0], vec![1.0, 1.0], vec![1.0]).unwrap_err();
        assert!(matches!(e, LimitsError::Dimension { field: "v_max", .. }));
        let e = JointLimits::new(vec![0.0], vec![1.0], vec![1.0], vec![f64::NAN]).unwrap_err();
        assert!(matches!(e, LimitsError::Invalid { field: "a_max", .. }));
    }
}
