//! Shortcut smoothing with bounded-acceleration segments (Hauser & Ng-Thow-Hing 2010).
//!
//! Each iteration picks two random times t_a < t_b on the trajectory, steers (DIMT)
//! from the state at t_a to the state at t_b, and replaces the part in between when
//! the shortcut is shorter and passes the same edge check as planning (exact position
//! range, validity every `collision_dt_s`). Velocity and acceleration limits hold on
//! every steering piece, the end points are shared states, so the result never breaks
//! a limit, and a replacement is only accepted when it is shorter: the duration never
//! grows.

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::path::PiecewiseTrajectory;
use super::validity::{ConfigurationValidity, EdgeChecker, EdgeRejection, JointLimits};

/// Tunables of shortcut smoothing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShortcutConfig {
    /// Iterations (the paper's N_smoothing = 100, section IV).
    pub iterations: usize,
    /// Period of the validity check along shortcuts, seconds (Δt_col = 1/30 s).
    pub collision_dt_s: f64,
    /// A shortcut must save at least this much time to be taken, seconds (1e-6:
    /// guards against replacing a piece by itself through rounding).
    pub min_gain_s: f64,
}

impl Default for ShortcutConfig {
    fn default() -> Self {
        Self {
            iterations: 100,
            collision_dt_s: 1.0 / 30.0,
            min_gain_s: 1e-6,
        }
    }
}

/// What smoothing did.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ShortcutStats {
    pub iterations: usize,
    pub accepted: usize,
    pub rejected_not_shorter: usize,
    pub rejected_position_limit: usize,
    pub rejected_invalid: usize,
    pub duration_before_s: f64,
    pub duration_after_s: f64,
}

/// Why smoothing could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ShortcutError {
    #[error("the trajectory has {got} joints, the limits have {expected}")]
    Dimension { expected: usize, got: usize },
    #[error("config `{field}`: {reason}")]
    Config {
        field: &'static str,
        reason: &'static str,
    },
}

/// Shortens `path` by random shortcuts; deterministic for a given `rng` state.
pub fn shortcut<V: ConfigurationValidity + ?Sized>(
    path: &PiecewiseTrajectory,
    limits: &JointLimits,
    validity: &V,
    config: &ShortcutConfig,
    rng: &mut ChaCha8Rng,
) -> Result<(PiecewiseTrajectory, ShortcutStats), ShortcutError> {
    if path.dof() != limits.dof() {
        return Err(ShortcutError::Dimension {
            expected: limits.dof(),
            got: path.dof(),
        });
    }
    if !(config.collision_dt_s.is_finite() && config.collision_dt_s > 0.0) {
        return Err(ShortcutError::Config {
            field: "collision_dt_s",
            reason: "must be positive",
        });
    }
    let checker = EdgeChecker {
        limits,
        validity,
        collision_dt_s: config.collision_dt_s,
    };
    let mut current = path.clone();
    let mut stats = ShortcutStats {
        duration_before_s: path.duration_s(),
        ..ShortcutStats::default()
    };
    for _ in 0..config.iterations {
        stats.iterations += 1;
        let total = current.duration_s();
        if total <= 0.0 {
            break;
        }
        let (x, y) = (rng.random_range(0.0..total), rng.random_range(0.0..total));
        let (ta, tb) = (x.min(y), x.max(y));
        match try_shortcut(&current, ta, tb, &checker, limits, config.min_gain_s) {
            Ok(shorter) => {
                current = shorter;
                stats.accepted += 1;
            }
            Err(Refusal::NotShorter) => stats.rejected_not_shorter += 1,
            Err(Refusal::Edge(EdgeRejection::PositionLimit)) => stats.rejected_position_limit += 1,
            Err(Refusal::Edge(EdgeRejection::Invalid)) => stats.rejected_invalid += 1,
        }
    }
    stats.duration_after_s = current.duration_s();
    Ok((current, stats))
}

enum Refusal {
    NotShorter,
    Edge(EdgeRejection),
}

fn try_shortcut<V: ConfigurationValidity + ?Sized>(
    path: &PiecewiseTrajectory,
    ta: f64,
    tb: f64,
    checker: &EdgeChecker<V>,
    limits: &JointLimits,
    min_gain_s: f64,
) -> Result<PiecewiseTrajectory, Refusal> {
    if tb - ta <= min_gain_s {
        return Err(Refusal::NotShorter);
    }
    let (qa, va) = path.state_at(ta);
    let (qb, vb) = path.state_at(tb);
    let bridge = limits
        .steer(&qa, &va, &qb, &vb)
        .map_err(|_| Refusal::NotShorter)?;
    if bridge.duration_s() > tb - ta - min_gain_s {
        return Err(Refusal::NotShorter);
    }
    checker.check(&bridge).map_err(Refusal::Edge)?;
    let mut out = path.slice(0.0, ta);
    out.push(bridge);
    out.extend(path.slice(tb, path.duration_s()));
    Ok(out)
}

#[cfg(test)]
mod tests {
    use rand::SeedableRng;

    use super::*;
    use crate::planning::rrt::{plan_dimt_rrt, JointSpaceState, RrtConfig};
    use crate::planning::validity::FreeSpace;

    fn limits_2d() -> JointLimits {
        JointLimits::new(vec![-1.5; 2], vec![1.5; 2], vec![1.5; 2], vec![1.0; 2]).unwrap()
    }

    fn outside_disk(radius: f64) -> impl Fn(&[f64]) -> bool {
        move |q: &[f64]| (q[0] + 0.5).hypot(q[1]) > radius
    }

    /// A detour in free space: origin -> (1, 1) -> (-1, 0.5) -> origin moving at (1, 0).
    fn detour(limits: &JointLimits) -> PiecewiseTrajectory {
        let states = [
            ([0.0, 0.0], [0.0, 0.0]),
            ([1.0, 1.0], [0.5, -0.5]),
            ([-1.0, 0.5], [0.0, 0.3]),
            ([0.0, 0.0], [1.0, 0.0]),
        ];
        let pieces = states
            .windows(2)
            .map(|w| limits.steer(&w[0].0, &w[0].1, &w[1].0, &w[1].1).unwrap());
        PiecewiseTrajectory::from_pieces(2, pieces)
    }

    fn assert_within(
        path: &PiecewiseTrajectory,
        limits: &JointLimits,
        valid: &dyn Fn(&[f64]) -> bool,
    ) {
        for j in 0..2 {
            let (lo, hi) = path.position_range(j);
            assert!(lo >= limits.q_min()[j] && hi <= limits.q_max()[j]);
            assert!(path.max_speed(j) <= limits.v_max()[j] * (1.0 + 1e-7));
            assert!(path.max_acceleration(j) <= limits.a_max()[j] * (1.0 + 1e-7));
        }
        for w in path.pieces().windows(2) {
            assert_eq!(w[0].end_state(), w[1].start_state());
        }
        let n = (path.duration_s() * 1000.0).ceil() as usize;
        for k in 0..=n {
            let (q, _) = path.state_at(path.duration_s() * k as f64 / n as f64);
            assert!(valid(&q), "{q:?}");
        }
    }

    #[test]
    fn free_space_shortcuts_shrink_towards_the_time_optimum() {
        let limits = limits_2d();
        let path = detour(&limits);
        // The direct steering is time-optimal, so no trajectory between the same
        // states is shorter: smoothing must end between it and the detour.
        let optimum = limits
            .steer(&[0.0; 2], &[0.0; 2], &[0.0; 2], &[1.0, 0.0])
            .unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let one = ShortcutConfig {
            iterations: 1,
            ..ShortcutConfig::default()
        };
        let mut current = path.clone();
        for _ in 0..100 {
            let (next, _) = shortcut(&current, &limits, &FreeSpace, &one, &mut rng).unwrap();
            assert!(next.duration_s() <= current.duration_s(), "lengthened");
            current = next;
        }
        assert!(current.duration_s() >= optimum.duration_s() - 1e-9);
        assert!(
            current.duration_s() < 0.7 * path.duration_s(),
            "{}",
            current.duration_s()
        );
        assert_eq!(current.start_state(), path.start_state());
        assert_eq!(current.end_state(), path.end_state());
        assert_within(&current, &limits, &|_| true);
    }

    #[test]
    fn smoothing_keeps_limits_and_validity_around_an_obstacle() {
        let limits = limits_2d();
        let check = outside_disk(0.12);
        let truth = outside_disk(0.1);
        let start = JointSpaceState {
            q: vec![0.0; 2],
            v: vec![0.0; 2],
        };
        let goal = JointSpaceState {
            q: vec![0.0; 2],
            v: vec![1.0, 0.0],
        };
        for seed in 0..5 {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let plan = plan_dimt_rrt(
                &start,
                &goal,
                &limits,
                &check,
                &RrtConfig::default(),
                &mut rng,
            )
            .unwrap();
            let path = plan.trajectory;
            let (smooth, stats) =
                shortcut(&path, &limits, &check, &ShortcutConfig::default(), &mut rng).unwrap();
            assert_eq!(stats.iterations, 100);
            assert!(smooth.duration_s() <= path.duration_s());
            assert_eq!(stats.duration_after_s, smooth.duration_s());
            assert_eq!(smooth.start_state(), path.start_state());
            assert_eq!(smooth.end_state(), path.end_state());
            assert_within(&smooth, &limits, &truth);
        }
    }

    #[test]
    fn same_seed_same_result_and_bad_input_refused() {
        let limits = limits_2d();
        let path = detour(&limits);
        let run = |seed| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            shortcut(
                &path,
                &limits,
                &FreeSpace,
                &ShortcutConfig::default(),
                &mut rng,
            )
            .unwrap()
        };
        assert_eq!(run(4), run(4));
        let three =
            JointLimits::new(vec![-1.0; 3], vec![1.0; 3], vec![1.0; 3], vec![1.0; 3]).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let err = shortcut(
            &path,
            &three,
            &FreeSpace,
            &ShortcutConfig::default(),
            &mut rng,
        );
        assert_eq!(
            err.unwrap_err(),
            ShortcutError::Dimension {
                expected: 3,
                got: 2
            }
        );
    }
}
