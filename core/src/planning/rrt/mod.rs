//! DIMT-RRT (Kunz & Stilman 2014): a bidirectional RRT in (q, q̇) space whose edges are
//! DIMT steering trajectories.
//!
//! Scheme, per sample (at most `max_samples`, the paper's N_planning):
//! * sample 1 is the goal itself: the direct steering start -> goal, kept if valid;
//! * afterwards the two trees (forward from the start, backward from the goal) take
//!   turns: the active tree draws a target state (the other tree's root with
//!   probability `goal_bias`, else a random state inside the limits with room to brake
//!   in both directions), steers to it from its nearest node and, if the edge is valid,
//!   adds it with `intermediate_nodes` states along the edge; the other tree then tries
//!   to steer its nearest node to (or, for the backward tree, from) the new state. A
//!   valid connection ends the search.
//! * **Metric**: the synchronised minimum steering time from node to sample (forward
//!   tree) or from sample to node (backward tree), which is what an edge would cost and
//!   respects the direction of time.
//! * Edges are checked by [`EdgeChecker`]: exact position range per parabolic phase,
//!   validity every `collision_dt_s` (the paper's Δt_col) and at the end.

mod tree;

use std::time::Instant;

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::path::PiecewiseTrajectory;
use super::steering::DimtTrajectory;
use super::validity::{ConfigurationValidity, EdgeChecker, EdgeRejection, JointLimits};
use tree::{Direction, Tree};

/// Tunables of DIMT-RRT.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RrtConfig {
    /// Samples per attempt, including the direct connection (the paper's
    /// N_planning = 80, section IV).
    pub max_samples: usize,
    /// Probability that a sample is the other tree's root (goal biasing; 0.1, a
    /// common RRT choice).
    pub goal_bias: f64,
    /// Period of the validity check along edges, seconds (the paper's
    /// Δt_col = 1/30 s).
    pub collision_dt_s: f64,
    /// States added to the tree along each new edge besides its end (4: more
    /// branching points for later edges at the cost of a longer nearest search).
    pub intermediate_nodes: usize,
    /// Random velocities are drawn in ±fraction × v_max (1.0: the whole range).
    pub velocity_sample_fraction: f64,
    /// Redraws per sample to find a state with braking room in both directions
    /// (100; only cheap arithmetic per draw).
    pub max_draws_per_sample: usize,
}

impl Default for RrtConfig {
    fn default() -> Self {
        Self {
            max_samples: 80,
            goal_bias: 0.1,
            collision_dt_s: 1.0 / 30.0,
            intermediate_nodes: 4,
            velocity_sample_fraction: 1.0,
            max_draws_per_sample: 100,
        }
    }
}

/// A joint-space state: positions (rad) and velocities (rad/s).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JointSpaceState {
    pub q: Vec<f64>,
    pub v: Vec<f64>,
}

/// What one planning attempt did.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RrtStats {
    /// Samples drawn, the direct connection included (<= max_samples).
    pub samples_used: usize,
    /// Random samples discarded before steering (invalid configuration or no state
    /// with braking room found).
    pub samples_discarded: usize,
    /// Edges steered and checked (extensions and connections).
    pub edges_checked: usize,
    pub edges_rejected_position_limit: usize,
    pub edges_rejected_invalid: usize,
    /// Nodes of the forward (from start) and backward (from goal) trees.
    pub forward_nodes: usize,
    pub backward_nodes: usize,
    /// Whether the direct steering start -> goal was the answer.
    pub direct: bool,
    /// Wall time of the attempt, seconds.
    pub elapsed_s: f64,
}

/// A found trajectory from start to goal, with statistics.
#[derive(Debug, Clone)]
pub struct RrtSolution {
    pub trajectory: PiecewiseTrajectory,
    pub stats: RrtStats,
}

/// Why planning gave no trajectory.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RrtError {
    #[error("{what} has {got} joints, the limits have {expected}")]
    Dimension {
        what: &'static str,
        expected: usize,
        got: usize,
    },
    #[error("the {what} state is outside the position or velocity limits")]
    OutsideLimits { what: &'static str },
    #[error("the {what} configuration fails the validity check")]
    InvalidConfiguration { what: &'static str },
    #[error("config `{field}`: {reason}")]
    Config {
        field: &'static str,
        reason: &'static str,
    },
    #[error("no trajectory found within {} samples", stats.samples_used)]
    NoPath { stats: RrtStats },
}

impl RrtConfig {
    fn validate(&self) -> Result<(), RrtError> {
        let bad = |field, reason| Err(RrtError::Config { field, reason });
        if self.max_samples == 0 {
            return bad("max_samples", "must be at least 1");
        }
        if !(0.0..=1.0).contains(&self.goal_bias) {
            return bad("goal_bias", "must be in [0, 1]");
        }
        if !(self.collision_dt_s.is_finite() && self.collision_dt_s > 0.0) {
            return bad("collision_dt_s", "must be positive");
        }
        if !(self.velocity_sample_fraction > 0.0 && self.velocity_sample_fraction <= 1.0) {
            return bad("velocity_sample_fraction", "must be in (0, 1]");
        }
        Ok(())
    }
}

/// Plans from `start` to `goal` with DIMT-RRT. Deterministic for a given `rng` state.
pub fn plan_dimt_rrt<V: ConfigurationValidity + ?Sized>(
    start: &JointSpaceState,
    goal: &JointSpaceState,
    limits: &JointLimits,
    validity: &V,
    config: &RrtConfig,
    rng: &mut ChaCha8Rng,
) -> Result<RrtSolution, RrtError> {
    config.validate()?;
    for (what, s) in [("start", start), ("goal", goal)] {
        check_state(what, s, limits, validity)?;
    }
    let mut planner = Planner {
        limits,
        checker: EdgeChecker {
            limits,
            validity,
            collision_dt_s: config.collision_dt_s,
        },
        config,
        stats: RrtStats::default(),
        clock: Instant::now(),
    };
    planner.run(start, goal, rng)
}

fn check_state<V: ConfigurationValidity + ?Sized>(
    what: &'static str,
    s: &JointSpaceState,
    limits: &JointLimits,
    validity: &V,
) -> Result<(), RrtError> {
    for got in [s.q.len(), s.v.len()] {
        if got != limits.dof() {
            return Err(RrtError::Dimension {
                what,
                expected: limits.dof(),
                got,
            });
        }
    }
    if !limits.contains(&s.q, &s.v) {
        return Err(RrtError::OutsideLimits { what });
    }
    if !validity.is_valid(&s.q) {
        return Err(RrtError::InvalidConfiguration { what });
    }
    Ok(())
}

struct Planner<'a, V: ConfigurationValidity + ?Sized> {
    limits: &'a JointLimits,
    checker: EdgeChecker<'a, V>,
    config: &'a RrtConfig,
    stats: RrtStats,
    clock: Instant,
}

impl<V: ConfigurationValidity + ?Sized> Planner<'_, V> {
    fn run(
        &mut self,
        start: &JointSpaceState,
        goal: &JointSpaceState,
        rng: &mut ChaCha8Rng,
    ) -> Result<RrtSolution, RrtError> {
        self.stats.samples_used = 1;
        if let Some(edge) = self.valid_edge(start, goal) {
            self.stats.direct = true;
            self.stats.forward_nodes = 1;
            self.stats.backward_nodes = 1;
            return Ok(self.finish(vec![edge]));
        }
        let mut trees = [
            Tree::new(start.clone(), Direction::Forward),
            Tree::new(goal.clone(), Direction::Backward),
        ];
        let mut active = 0;
        while self.stats.samples_used < self.config.max_samples {
            self.stats.samples_used += 1;
            let target = if rng.random::<f64>() < self.config.goal_bias {
                Some(trees[1 - active].root().clone())
            } else {
                self.random_state(rng)
            };
            if let Some(target) = target {
                if let Some(pieces) = self.grow(&mut trees, active, target) {
                    self.record_sizes(&trees);
                    return Ok(self.finish(pieces));
                }
            }
            active = 1 - active;
        }
        self.record_sizes(&trees);
        self.stats.elapsed_s = self.clock.elapsed().as_secs_f64();
        Err(RrtError::NoPath {
            stats: self.stats.clone(),
        })
    }

    /// Extends tree `active` to `target` and tries to connect the other tree to it;
    /// returns the start-to-goal pieces on success.
    fn grow(
        &mut self,
        trees: &mut [Tree; 2],
        active: usize,
        target: JointSpaceState,
    ) -> Option<Vec<DimtTrajectory>> {
        let limits = self.limits;
        let (near, _) = trees[active].nearest(&target, limits)?;
        let (from, to) = trees[active].edge_ends(near, &target);
        let edge = self.valid_edge(from, to)?;
        let new_id = trees[active].attach(near, target, edge, self.intermediate_nodes());
        let other = 1 - active;
        let new_state = trees[active].state(new_id).clone();
        let (near_other, _) = trees[other].nearest(&new_state, limits)?;
        let (from, to) = trees[other].edge_ends(near_other, &new_state);
        let bridge = self.valid_edge(from, to)?;
        let (fwd_id, bwd_id) = if active == 0 {
            (new_id, near_other)
        } else {
            (near_other, new_id)
        };
        let mut pieces = trees[0].edges_from_root(fwd_id);
        pieces.push(bridge);
        pieces.extend(trees[1].edges_to_root(bwd_id));
        Some(pieces)
    }

    fn intermediate_nodes(&self) -> usize {
        self.config.intermediate_nodes
    }

    /// Steers between two states and checks the edge; None if it fails.
    fn valid_edge(&mut self, a: &JointSpaceState, b: &JointSpaceState) -> Option<DimtTrajectory> {
        let edge = self.limits.steer(&a.q, &a.v, &b.q, &b.v).ok()?;
        self.stats.edges_checked += 1;
        match self.checker.check(&edge) {
            Ok(()) => Some(edge),
            Err(EdgeRejection::PositionLimit) => {
                self.stats.edges_rejected_position_limit += 1;
                None
            }
            Err(EdgeRejection::Invalid) => {
                self.stats.edges_rejected_invalid += 1;
                None
            }
        }
    }

    /// A random valid state with braking room ahead and behind, or None.
    fn random_state(&mut self, rng: &mut ChaCha8Rng) -> Option<JointSpaceState> {
        let lim = self.limits;
        let n = lim.dof();
        let frac = self.config.velocity_sample_fraction;
        for _ in 0..self.config.max_draws_per_sample.max(1) {
            let q: Vec<f64> = (0..n)
                .map(|j| rng.random_range(lim.q_min()[j]..=lim.q_max()[j]))
                .collect();
            let v: Vec<f64> = (0..n)
                .map(|j| frac * lim.v_max()[j] * rng.random_range(-1.0..=1.0))
                .collect();
            let room = (0..n).all(|j| {
                let brake = v[j] * v[j].abs() / (2.0 * lim.a_max()[j]);
                let (ahead, behind) = (q[j] + brake, q[j] - brake);
                ahead.max(behind) <= lim.q_max()[j] && ahead.min(behind) >= lim.q_min()[j]
            });
            if room {
                if self.checker.validity.is_valid(&q) {
                    return Some(JointSpaceState { q, v });
                }
                break;
            }
        }
        self.stats.samples_discarded += 1;
        None
    }

    fn record_sizes(&mut self, trees: &[Tree; 2]) {
        self.stats.forward_nodes = trees[0].len();
        self.stats.backward_nodes = trees[1].len();
    }

    fn finish(&mut self, pieces: Vec<DimtTrajectory>) -> RrtSolution {
        self.stats.elapsed_s = self.clock.elapsed().as_secs_f64();
        RrtSolution {
            trajectory: PiecewiseTrajectory::from_pieces(self.limits.dof(), pieces),
            stats: self.stats.clone(),
        }
    }
}

#[cfg(test)]
mod tests;
