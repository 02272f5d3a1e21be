//! A collection: executed trials for the flow, as `dammp collect`, the collect job and
//! reproduce run it.
//!
//! Trial i of a set is planned from the stream (seed, i) exactly as `dammp plan` plans
//! throw i of a dataset, and executed with the backend seed
//! [`dammp_core::protocol::execution_seed`]`(seed, i)`, so a set is reproducible and an
//! interrupted collection resumes with the missing indices.
//!
//! `r_min..r_max` is the range the trials' *landings* must cover (the range targets will
//! be asked for). The first [`PILOT_TRIALS`] trials aim uniformly inside it; they
//! measure the backend's distance ratio k = landing / aim (air drag and tracking make
//! throws land short), and every later trial aims uniformly in
//! [(r_min - m) / k, (r_max + m) / k] with m = [`COVER_MARGIN_M`], so that targets at
//! the ends of the range are interpolation for the flow. Every trial executes exactly
//! the motion its stored parameters describe (the VMP evaluated at the control rate plus
//! the settle-and-brake tail), so the flow learns labels of the motion it will emit.

use serde_json::json;

use super::request::check_name;
use super::shard::Shard;
use super::{build_backend, AppError, ErrorKind, PlannerParts, Progress};
use dammp_core::planning::{PipelineConfig, TargetRange};
use dammp_shared::events::{Advance, ProgressEvent};
use dammp_shared::vocab::{Backend, Drag, THROW_RANGE_M};
use dammp_store::{DataHome, StoredTrial};

/// Trials of a collection that aim inside the landing range and measure the ratio.
pub const PILOT_TRIALS: usize = 10;
/// How far past each end of the range later trials aim to land, m.
pub const COVER_MARGIN_M: f64 = 0.05;

#[derive(Debug)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct CollectRequest {
    /// Name of the trial set (created, or resumed with the same settings).
    #[cfg_attr(feature = "cli", arg(long))]
    pub trials: String,
    #[cfg_attr(feature = "cli", arg(long, value_parser = crate::request::vocab::<Backend>()))]
    pub backend: Backend,
    /// Air drag; default on, as for every executed throw (the flow learns the dynamics
    /// it is evaluated with).
    #[cfg_attr(feature = "cli", arg(long, value_parser = crate::request::vocab::<Drag>(), default_value = "on"))]
    pub drag: Drag,
    #[cfg_attr(feature = "cli", arg(long, default_value_t = 60))]
    pub n: usize,
    /// Nearest landing distance the trials must cover, m.
    #[cfg_attr(feature = "cli", arg(long, default_value_t = dammp_shared::vocab::EVALUATION_RANGE_M.0))]
    pub r_min: f64,
    /// Farthest landing distance the trials must cover, m.
    #[cfg_attr(feature = "cli", arg(long, default_value_t = dammp_shared::vocab::EVALUATION_RANGE_M.1))]
    pub r_max: f64,
    #[cfg_attr(feature = "cli", arg(long, default_value_t = 0))]
    pub seed: u64,
    /// Collect only this share of the trials, `K/N` (indices i with i mod N = K, K
    /// from 0). Every shard also makes the pilot trials it finds missing (the later
    /// trials aim by the pilots' landings; a pilot two shards make is stored once, the
    /// same row), so N shards store exactly the trials of one unsharded run.
    #[cfg_attr(feature = "cli", arg(long, default_value_t = Shard::WHOLE))]
    pub shard: Shard,
}

pub use dammp_shared::outputs::CollectSummary;

impl CollectRequest {
    /// Every check of the request before anything is opened: the set's name, the
    /// trial count and the landing range.
    pub fn check(&self) -> Result<TargetRange, AppError> {
        check_name("trials", &self.trials)?;
        if self.n == 0 || self.n > 100_000 {
            return Err(AppError::invalid("--n must be in 1..=100000"));
        }
        TargetRange::new(self.r_min, self.r_max, 0.0).map_err(|e| AppError::invalid(e.to_string()))
    }
}

/// The indices of a collection that are done: its stored trials and the throws whose
/// landing the camera did not find (recorded as gaps, not tried again).
pub fn done_indices(
    store: &dyn dammp_store::Storage,
    trials: &str,
) -> Result<std::collections::HashSet<usize>, AppError> {
    let mut done = store.trial_indices(trials).map_err(AppError::from)?;
    let unseen = store.trial_gaps(trials).map_err(AppError::from)?;
    done.extend(unseen.iter().map(|(i, _)| *i));
    Ok(done)
}

/// What a collection stores with its trial set: everything its trials depend on (the
/// backend, the air, the seed, the range, the planner's settings, how the trials aim), so
/// that a set made otherwise is never resumed as this one.
pub fn trial_set_settings(args: &CollectRequest, pipeline: &PipelineConfig) -> serde_json::Value {
    json!({"backend": args.backend.name(), "drag": args.drag.name(), "seed": args.seed,
           "r_min": args.r_min, "r_max": args.r_max, "pipeline": pipeline,
           "aim": {"rule": "cover-landings", "pilot": PILOT_TRIALS, "margin_m": COVER_MARGIN_M},
           "executes": "vmp"})
}

/// Whether collection `args` is stored with other settings than `collect` would store
/// now (another planner, say): resumed, it would mix two collections.
pub fn changed(store: &dyn dammp_store::Storage, args: &CollectRequest) -> Result<bool, AppError> {
    let want = trial_set_settings(args, &PipelineConfig::default());
    Ok(store
        .trial_set(&args.trials)
        .map_err(AppError::from)?
        .is_some_and(|info| info.settings != want))
}

/// Runs what is missing of a collection (`dammp collect`).
pub fn collect(
    data: &DataHome,
    progress: Progress,
    args: &CollectRequest,
) -> Result<CollectSummary, AppError> {
    let range = args.check()?;
    let parts = PlannerParts::load()?;
    let setup = &parts.setup;
    let config = PipelineConfig::default();
    let planner = parts.planner(config.clone())?;
    let exec = build_backend(setup, args.backend)?;
    let mut store = dammp_store::open(data).map_err(AppError::from)?;
    let settings = trial_set_settings(args, &config);
    store
        .create_or_resume_trials(&args.trials, &settings, args.n)
        .map_err(AppError::from)?;
    // A trial whose landing the camera did not find is not made up nor tried again.
    let done = done_indices(&*store, &args.trials)?;
    let todo: Vec<usize> = (0..args.n)
        .filter(|&i| (i < PILOT_TRIALS || args.shard.contains(i)) && !done.contains(&i))
        .collect();
    let bar = progress.bar(
        todo.len(),
        "collect {bar:30} {pos}/{len} trials  eta {eta}  {msg}",
    );
    let mut successes = 0usize;
    // Measured once, when the first trial after the pilots is due (indices run in
    // order, so every pilot is stored by then).
    let mut after_pilots: Option<TargetRange> = None;
    for &i in &todo {
        let aim = if i < PILOT_TRIALS {
            range
        } else if let Some(r) = after_pilots {
            r
        } else {
            let pilots = store
                .trials(&args.trials)
                .map_err(AppError::from)?
                .unwrap_or_default();
            *after_pilots.insert(aim_range(&pilots, args.r_min, args.r_max)?)
        };
        let plan = planner
            .plan(args.seed, i as u64, &aim)
            .map_err(|e| AppError::from_source(ErrorKind::Planning, e))?;
        // Execute the stored parameters' own motion (the VMP fit), not the plan it
        // was fitted to: the trial's label then belongs to its parameters exactly.
        let (request, _) =
            dammp_core::motion::request_from_params(setup, &plan.params, plan.state.target_xy);
        let seed = dammp_core::protocol::execution_seed(args.seed, i);
        let e = match parts.execute(exec.as_ref(), &request, seed, args.drag) {
            Ok(e) => e,
            Err(e) if e.kind == ErrorKind::NotSeen => {
                store
                    .record_trial_gap(&args.trials, i, &e.message)
                    .map_err(AppError::from)?;
                bar.inc(1);
                continue;
            }
            Err(e) => return Err(AppError::new(e.kind, format!("trial {i}: {}", e.message))),
        };
        successes += usize::from(e.success);
        store
            .insert_trials(
                &args.trials,
                &[StoredTrial {
                    index: i,
                    backend: e.backend.name().to_string(),
                    seed,
                    drag: args.drag.name().into(),
                    target: e.target,
                    landing: e.landing.xy,
                    error_m: e.error_m,
                    success: e.success,
                    steps: plan.params.step_count(),
                    params: plan.params.to_vec(),
                    ..Default::default()
                }],
            )
            .map_err(AppError::from)?;
        bar.inc(1);
        bar.set_message(format!("{successes} hits"));
        progress.event(ProgressEvent::Progress(Advance {
            done: args.n - todo.len() + bar.position() as usize,
            total: Some(args.n),
            successes: Some(successes),
            ..Default::default()
        }));
    }
    bar.finish_and_clear();
    let all = store
        .trials(&args.trials)
        .map_err(AppError::from)?
        .unwrap_or_default();
    let hits = all.iter().filter(|t| t.success).count();
    let mean_err = all.iter().map(|t| t.error_m).sum::<f64>() / all.len().max(1) as f64;
    Ok(CollectSummary {
        trials: args.trials.clone(),
        stored: all.len(),
        added: todo.len(),
        successes: hits,
        mean_error_m: mean_err,
        backend: args.backend,
        coverage: coverage(&all, args.r_min, args.r_max),
    })
}

/// Where the trials after the pilot aim: the landing range stretched by the pilots'
/// mean landing/aim distance ratio, with [`COVER_MARGIN_M`] past each end.
pub fn aim_range(pilots: &[StoredTrial], r_min: f64, r_max: f64) -> Result<TargetRange, AppError> {
    let ratios: Vec<f64> = pilots
        .iter()
        .filter(|t| t.index < PILOT_TRIALS)
        .map(|t| t.landing[0].hypot(t.landing[1]) / t.target[0].hypot(t.target[1]))
        .filter(|k| k.is_finite() && *k > 0.2 && *k < 5.0)
        .collect();
    let k = if ratios.is_empty() {
        1.0
    } else {
        ratios.iter().sum::<f64>() / ratios.len() as f64
    };
    let (min, max) = THROW_RANGE_M;
    let lo = ((r_min - COVER_MARGIN_M) / k).clamp(min, max);
    let hi = ((r_max + COVER_MARGIN_M) / k).clamp(lo, max);
    TargetRange::new(lo, hi, 0.0).map_err(|e| AppError::invalid(e.to_string()))
}

pub use dammp_shared::outputs::Coverage;

/// [`Coverage`] of `trials` over [r_min, r_max].
pub fn coverage(trials: &[StoredTrial], r_min: f64, r_max: f64) -> Coverage {
    let mut r: Vec<f64> = trials
        .iter()
        .map(|t| t.landing[0].hypot(t.landing[1]))
        .collect();
    r.sort_by(f64::total_cmp);
    let (lo, hi) = (
        r.first().copied().unwrap_or(f64::NAN),
        r.last().copied().unwrap_or(f64::NAN),
    );
    let span = (hi.min(r_max) - lo.max(r_min)).max(0.0);
    let mut edges = vec![r_min];
    edges.extend(r.iter().copied().filter(|v| (r_min..=r_max).contains(v)));
    edges.push(r_max);
    let gap = edges.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
    Coverage {
        landing_min_m: lo,
        landing_max_m: hi,
        covered_fraction: if r_max > r_min {
            span / (r_max - r_min)
        } else {
            1.0
        },
        largest_gap_m: gap,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn trial(index: usize, aim_r: f64, landing_r: f64) -> StoredTrial {
        StoredTrial {
            index,
            target: [aim_r, 0.0],
            landing: [landing_r, 0.0],
            ..Default::default()
        }
    }

    #[test]
    fn later_trials_aim_past_the_measured_shortfall() {
        // Pilots land 5 % short: aims stretch by 1/0.95 beyond the margins.
        let pilots: Vec<StoredTrial> = (0..PILOT_TRIALS)
            .map(|i| {
                let aim = 1.5 + 0.05 * i as f64;
                trial(i, aim, 0.95 * aim)
            })
            .collect();
        let r = aim_range(&pilots, 1.5, 2.0).unwrap();
        assert!((r.r_min_m - (1.5 - COVER_MARGIN_M) / 0.95).abs() < 1e-12);
        assert!((r.r_max_m - (2.0 + COVER_MARGIN_M) / 0.95).abs() < 1e-12);
        // Trials after the pilot do not change the ratio; without pilots it is 1.
        let mut more = pilots.clone();
        more.push(trial(PILOT_TRIALS, 2.0, 1.0));
        assert_eq!(aim_range(&more, 1.5, 2.0).unwrap(), r);
        let plain = aim_range(&[], 1.5, 2.0).unwrap();
        assert!((plain.r_min_m - 1.45).abs() < 1e-12 && (plain.r_max_m - 2.05).abs() < 1e-12);
    }

    #[test]
    fn coverage_reports_the_span_and_the_largest_hole() {
        let t: Vec<StoredTrial> = [1.4, 1.6, 1.65, 1.9]
            .iter()
            .enumerate()
            .map(|(i, &r)| trial(i, r, r))
            .collect();
        let c = coverage(&t, 1.5, 2.0);
        assert_eq!((c.landing_min_m, c.landing_max_m), (1.4, 1.9));
        assert!((c.covered_fraction - 0.8).abs() < 1e-12, "{c:?}");
        // Holes: 1.5-1.6, 1.6-1.65, 1.65-1.9 (the largest), 1.9-2.0.
        assert!((c.largest_gap_m - 0.25).abs() < 1e-12, "{c:?}");
    }
}
