//! Calibration of the `reality` stand-in against the paper's real-arm figures, with
//! motion-planning throws only (never with the learned method: its `reality` success
//! is what the backend exists to predict).
//!
//! The paper's Fig. 5 and its discussion: on the real arm, planned throws to one
//! target land with a bias and with a large spread across plans, while the same plan
//! repeated lands close to itself. So the targets are, for plans to r = 1.8 m (thirty
//! by default, ten of each of three plan seeds; [`RANGES`]): a bias (length of the mean
//! landing error) of 5-15 cm, a spread across plans (RMS distance of the errors from
//! their mean) of 12-15 cm, and a spread of one plan repeated of 2-4 cm. They should
//! hold on plan seeds the stand-in was not tuned on as well. With those, Table I's
//! baselines on `reality` should land near the paper's 13.3 % (one attempt) and 23.3 %
//! (two), with residual correction
//! (6.7 % in the paper) no better than two attempts; [`baselines`] measures them with
//! exactly the Table I protocol ([`crate::protocol`]).

use dammp_shared::vocab::{Method, EVALUATION_RANGE_M};
use serde::Serialize;

use crate::config::Setup;
use crate::execution::{second_aim, ExecuteError, Executor};
use crate::planning::{with_tail, Planner};
use crate::protocol::{attempt_rng, evaluation_targets, execution_seed};
use crate::simulation::test_throws::bias_and_spread;
use crate::simulation::{Drag, ExecutionBackend, SimulationError, ThrowRequest};

/// An accepted interval, metres, and the calibration targets.
pub use dammp_shared::reproduce::{CalibrationRanges as Ranges, Interval as Range};

pub const RANGES: Ranges = Ranges {
    bias_m: Range {
        min: 0.05,
        max: 0.15,
    },
    plan_spread_m: Range {
        min: 0.12,
        max: 0.15,
    },
    repeat_spread_m: Range {
        min: 0.02,
        max: 0.04,
    },
};

/// The paper's real-arm Table I rates of the baselines.
pub const PAPER_REAL: Baselines = Baselines {
    planning: 0.133,
    planning2: 0.233,
    residual: 0.067,
    successes: [4, 7, 2],
    targets: 30,
    no_plan: 0,
    not_seen: 0,
};

/// How the spreads are measured.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpreadConfig {
    /// Target distance (angle 0), m.
    pub r_m: f64,
    /// Plans per seed, each executed once (plan i of seed s: attempt stream i of s).
    pub plans: usize,
    /// Executions of each seed's first plan with other backend seeds.
    pub repeats: usize,
    /// Plan seeds.
    pub seeds: Vec<u64>,
}

impl SpreadConfig {
    /// Plans over all seeds.
    pub fn total_plans(&self) -> usize {
        self.plans * self.seeds.len()
    }
}

impl Default for SpreadConfig {
    /// Thirty plans to 1.8 m over three plan seeds, each seed's first plan repeated ten
    /// times.
    fn default() -> Self {
        Self {
            r_m: 1.8,
            plans: 10,
            repeats: 10,
            seeds: vec![1, 2, 3],
        }
    }
}

/// Trial indices of the repeats (far from the plans' 0..plans).
const REPEAT_INDEX: usize = 1 << 20;

/// The measured spreads.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Spreads {
    pub config: SpreadConfig,
    pub bias_m: f64,
    pub plan_spread_m: f64,
    pub repeat_spread_m: f64,
    /// Landing minus target of each plan and of each repeat (seed after seed), m.
    pub plan_errors_m: Vec<[f64; 2]>,
    pub repeat_errors_m: Vec<[f64; 2]>,
    /// Plans the planner did not find (skipped).
    pub no_plan: usize,
    /// Throws whose landing the camera did not find (skipped).
    pub not_seen: usize,
}

impl Spreads {
    pub fn in_range(&self) -> bool {
        RANGES.bias_m.contains(self.bias_m)
            && RANGES.plan_spread_m.contains(self.plan_spread_m)
            && RANGES.repeat_spread_m.contains(self.repeat_spread_m)
    }
}

/// Success rates of the baselines over a Table I protocol.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Baselines {
    pub planning: f64,
    pub planning2: f64,
    pub residual: f64,
    /// Targets hit by `planning`, `planning2` and `residual`, of `targets`.
    pub successes: [usize; 3],
    pub targets: usize,
    /// Attempts for which the planner found no plan (each a miss).
    pub no_plan: usize,
    /// Throws whose landing the camera did not find (each a miss).
    pub not_seen: usize,
}

impl Baselines {
    /// `planning`, `planning2` and `residual` as counts with their 95 % intervals.
    pub fn rates(&self) -> [dammp_shared::stats::Rate; 3] {
        self.successes
            .map(|k| dammp_shared::stats::Rate::new(k, self.targets))
    }
}

/// A planned throw (the planning baseline's) for `aim`, judged at `target`.
fn planned(
    setup: &Setup,
    planner: &Planner,
    target: [f64; 2],
    aim: [f64; 2],
    seed: u64,
    index: usize,
) -> Option<ThrowRequest> {
    let mut rng = attempt_rng(seed, index);
    let plan = planner
        .plan_target(aim[0].hypot(aim[1]), aim[1].atan2(aim[0]), &mut rng)
        .ok()?;
    Some(ThrowRequest {
        trajectory: with_tail(&plan.trajectory, &setup.scene),
        release_step: plan.params.step_count(),
        target,
    })
}

/// A landing, its error from the target (m) and whether it hit.
type Landed = ([f64; 2], [f64; 2], bool);

/// The landing, its error from the target and whether it hit, after the safety check
/// against the planner's collision model; None when the camera did not find the ring
/// (a miss without a landing, as `dammp evaluate` stores it).
fn execute(
    planner: &Planner,
    backend: &dyn ExecutionBackend,
    request: &ThrowRequest,
    seed: u64,
) -> Result<Option<Landed>, String> {
    let e = match Executor::new(planner.setup(), planner.collision()).execute(
        backend,
        request,
        seed,
        Drag::On,
    ) {
        Ok(e) => e,
        Err(ExecuteError::Backend(SimulationError::NotSeen { .. })) => return Ok(None),
        Err(e) => return Err(e.to_string()),
    };
    let error = [e.landing.xy[0] - e.target[0], e.landing.xy[1] - e.target[1]];
    Ok(Some((e.landing.xy, error, e.success)))
}

/// Plans to one target over several plan seeds (ten per seed by default), each
/// executed once, and each seed's first plan repeated. The bias and the spread across
/// plans are those of every plan's error together; the spread of one plan repeated is
/// the root mean square of each repeated plan's own spread. `progress` is called after
/// each execution.
pub fn spreads(
    setup: &Setup,
    planner: &Planner,
    backend: &dyn ExecutionBackend,
    config: SpreadConfig,
    progress: &mut dyn FnMut(),
) -> Result<Spreads, String> {
    if config.seeds.is_empty() {
        return Err("no plan seed for the calibration".into());
    }
    let target = dammp_shared::task::target_xy(config.r_m, 0.0);
    let mut plan_errors = Vec::new();
    let mut repeat_errors = Vec::new();
    let mut repeat_variance = Vec::new();
    let (mut no_plan, mut not_seen) = (0, 0);
    for &seed in &config.seeds {
        let mut first = None;
        for i in 0..config.plans {
            let Some(request) = planned(setup, planner, target, target, seed, i) else {
                no_plan += 1;
                progress();
                continue;
            };
            match execute(planner, backend, &request, execution_seed(seed, i))? {
                Some((_, e, _)) => {
                    plan_errors.push(e);
                    first.get_or_insert(request);
                }
                None => not_seen += 1,
            }
            progress();
        }
        let first = first.ok_or_else(|| {
            format!("no plan of seed {seed} found and seen for the calibration target")
        })?;
        let mut own = Vec::new();
        for j in 0..config.repeats {
            let exec_seed = execution_seed(seed, REPEAT_INDEX + j);
            match execute(planner, backend, &first, exec_seed)? {
                Some((_, e, _)) => own.push(e),
                None => not_seen += 1,
            }
            progress();
        }
        if own.len() >= 2 {
            repeat_variance.push(bias_and_spread(&own).1.powi(2));
        }
        repeat_errors.extend(own);
    }
    let (bias, plan_spread) = bias_and_spread(&plan_errors);
    let repeat_spread =
        (repeat_variance.iter().sum::<f64>() / repeat_variance.len().max(1) as f64).sqrt();
    Ok(Spreads {
        config,
        bias_m: bias,
        plan_spread_m: plan_spread,
        repeat_spread_m: repeat_spread,
        plan_errors_m: plan_errors,
        repeat_errors_m: repeat_errors,
        no_plan,
        not_seen,
    })
}

/// Table I's baselines on `backend`: `n` targets in [`EVALUATION_RANGE_M`] per seed, the first
/// attempt shared, a second one after a miss planned for the target (`planning2`) or
/// for the target moved against the first error (`residual`). The same streams and
/// execution seeds as `dammp evaluate`, so the rates equal Table I's.
pub fn baselines(
    setup: &Setup,
    planner: &Planner,
    backend: &dyn ExecutionBackend,
    seeds: &[u64],
    n: usize,
    progress: &mut dyn FnMut(),
) -> Result<Baselines, String> {
    let (mut one, mut two, mut res, mut no_plan, mut not_seen) = (0, 0, 0, 0, 0);
    for &seed in seeds {
        for (i, &target) in
            evaluation_targets(seed, n, EVALUATION_RANGE_M.0, EVALUATION_RANGE_M.1, 0.0)
                .iter()
                .enumerate()
        {
            // No first plan: a miss for every method (evaluate stops there too).
            let Some(request) = planned(setup, planner, target, target, seed, i) else {
                no_plan += 1;
                progress();
                continue;
            };
            // A first landing the camera did not see: a miss, and no second attempt
            // (no error to correct), as in `dammp evaluate`.
            let Some((landing, _, hit)) =
                execute(planner, backend, &request, execution_seed(seed, i))?
            else {
                not_seen += 1;
                progress();
                continue;
            };
            if hit {
                (one, two, res) = (one + 1, two + 1, res + 1);
                progress();
                continue;
            }
            let index = n + i;
            let mut second = |aim: [f64; 2]| -> Result<bool, String> {
                match planned(setup, planner, target, aim, seed, index) {
                    Some(r) => match execute(planner, backend, &r, execution_seed(seed, index))? {
                        Some((_, _, hit)) => Ok(hit),
                        None => {
                            not_seen += 1;
                            Ok(false)
                        }
                    },
                    None => {
                        no_plan += 1;
                        Ok(false)
                    }
                }
            };
            for (count, method) in [(&mut two, Method::Planning2), (&mut res, Method::Residual)] {
                let aim = second_aim(method, target, landing).expect("a two-attempt method");
                *count += usize::from(second(aim)?);
            }
            progress();
        }
    }
    let total = (seeds.len() * n).max(1) as f64;
    Ok(Baselines {
        planning: one as f64 / total,
        planning2: two as f64 / total,
        residual: res as f64 / total,
        successes: [one, two, res],
        targets: seeds.len() * n,
        no_plan,
        not_seen,
    })
}
