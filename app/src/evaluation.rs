//! An evaluation: success rates of throw methods on the same random targets, over
//! several seeds (the paper's Table I protocol), as `dammp evaluate` and reproduce run
//! it.
//!
//! Methods: `dammp` (one sampled throw), `planning` (motion planning, one attempt),
//! `planning2` (motion planning, a second planned throw for the same target after a
//! miss) and `residual` (after a miss, the second throw is planned for
//! `target - (landing - target)`). A target counts as hit when any of its attempts lands
//! within the success radius of the real target.
//!
//! For seed S, target i has r uniform in [r_min, r_max] (angle 0) from the ChaCha stream
//! (S, 0), identical for every method. The first attempt at target i draws its
//! randomness from the stream (S, 1 + i) (DA-MMP: noise of the flow; planning: the
//! planner's sampling), a second attempt from (S, 1 + n + i), so `planning`,
//! `planning2` and `residual` share their first throw. Attempt a at target i is executed
//! with backend seed [`dammp_core::protocol::execution_seed`]`(S, a * n + i)` and stored as trial index `a * n + i`
//! in the set `MODEL.eval[.TAG].METHOD.sS`; rerunning the command resumes what is
//! missing and recomputes the rates from the store ([`target_outcomes`]). A target for
//! which a method produces no throw (planning finds no plan, or every DA-MMP candidate
//! fails the safety check) counts as a miss and is reported as such.

use serde_json::{json, Value};

use super::models::GeneratorOptions;
use super::request::check_name;
use super::shard::Shard;
use super::{AppError, ErrorKind, MotionSource, Progress, ThrowService};
use dammp_core::execution::second_aim;
use dammp_core::generator::GeneratorConfig;
use dammp_core::protocol::{attempt_rng, execution_seed};
use dammp_learn::SamplerConfig;
use dammp_shared::events::{Advance, ProgressEvent};
use dammp_shared::stats::{ErrorSummary, Rate};
use dammp_shared::vocab::{check_range, Backend, Drag, Method};
use dammp_store::prelude::*;
use dammp_store::{DataHome, StoredTrial};

#[derive(Debug)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct EvaluateRequest {
    /// Model with a trained flow (needed for the `dammp` method; names the trial sets).
    #[cfg_attr(feature = "cli", arg(long))]
    pub model: String,
    /// Methods to compare, comma-separated (dammp, planning, planning2, residual).
    #[cfg_attr(feature = "cli", arg(long, value_parser = crate::request::vocab::<Method>(), value_delimiter = ',', default_value = "dammp,planning"))]
    pub methods: Vec<Method>,
    #[cfg_attr(feature = "cli", arg(long, value_parser = crate::request::vocab::<Backend>()))]
    pub backend: Backend,
    /// Air drag; default on (an evaluation).
    #[cfg_attr(feature = "cli", arg(long, value_parser = crate::request::vocab::<Drag>(), default_value = "on"))]
    pub drag: Drag,
    /// Targets per seed.
    #[cfg_attr(feature = "cli", arg(long, default_value_t = 10))]
    pub n: usize,
    /// Seeds, comma-separated.
    #[cfg_attr(
        feature = "cli",
        arg(long, value_delimiter = ',', default_value = "1,2,3")
    )]
    pub seeds: Vec<u64>,
    #[cfg_attr(feature = "cli", arg(long, default_value_t = dammp_shared::vocab::EVALUATION_RANGE_M.0))]
    pub r_min: f64,
    #[cfg_attr(feature = "cli", arg(long, default_value_t = dammp_shared::vocab::EVALUATION_RANGE_M.1))]
    pub r_max: f64,
    /// Targets' angles are uniform in +-this many degrees (0: all on the x axis).
    #[cfg_attr(feature = "cli", arg(long, default_value_t = 0.0))]
    pub angle_max: f64,
    /// DA-MMP candidates per target (ranked with `--selection predicted`, drawn until
    /// one is safe with `first`).
    #[cfg_attr(feature = "cli", arg(long, default_value_t = 16))]
    pub max_samples: usize,
    #[cfg_attr(feature = "cli", command(flatten))]
    pub generator: GeneratorOptions,
    /// Extra name part of the trial sets (`MODEL.eval.TAG.METHOD.sS`), to keep
    /// evaluations with other settings apart.
    #[cfg_attr(feature = "cli", arg(long))]
    pub tag: Option<String>,
    /// Throw at only this share of each seed's targets, `K/N` (target indices i with
    /// i mod N = K, K from 0): a target's attempts depend only on its seed and index,
    /// so N shards store exactly the trials of one unsharded run. Each shard's result
    /// is computed from what the store holds when it ends.
    #[cfg_attr(feature = "cli", arg(long, default_value_t = Shard::WHOLE))]
    pub shard: Shard,
    /// Evaluate again, from the start, a trial set stored with other settings than this
    /// evaluation's (another generator, flow, range or number of candidates) instead of
    /// refusing to resume it.
    #[cfg_attr(feature = "cli", arg(long))]
    pub replace_changed: bool,
}

pub use dammp_shared::outputs::{NoThrow, SeedResult};
/// Targets and successes of one part of an evaluation.
pub use dammp_shared::reproduce::RangeCount as RangeSplit;

/// (signed distance error, sideways error) of a landing relative to its target, m.
pub fn polar_error(landing: [f64; 2], target: [f64; 2]) -> (f64, f64) {
    let r_t = target[0].hypot(target[1]);
    let (ux, uy) = if r_t > 0.0 {
        (target[0] / r_t, target[1] / r_t)
    } else {
        (1.0, 0.0)
    };
    let (dx, dy) = (landing[0] - target[0], landing[1] - target[1]);
    (dx * ux + dy * uy, -dx * uy + dy * ux)
}

/// Median of a non-empty list.
pub fn median(values: &[f64]) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    Some(if v.len().is_multiple_of(2) {
        0.5 * (v[m - 1] + v[m])
    } else {
        v[m]
    })
}

/// Per target (index order), whether any attempt hit and the error of its last executed
/// attempt; `None` for a target with no executed throw. Trial index `a * n + i` is
/// attempt `a` at target `i`.
pub fn target_outcomes(trials: &[StoredTrial], n: usize) -> Vec<Option<(bool, f64)>> {
    last_attempts(trials, n)
        .into_iter()
        .enumerate()
        .map(|(i, last)| {
            last.map(|t| {
                let hit = trials.iter().any(|a| a.index % n.max(1) == i && a.success);
                (hit, t.error_m)
            })
        })
        .collect()
}

/// Per target (index order), its last executed attempt (the highest trial index).
pub fn last_attempts(trials: &[StoredTrial], n: usize) -> Vec<Option<&StoredTrial>> {
    let mut last: Vec<Option<&StoredTrial>> = vec![None; n];
    for t in trials {
        let i = t.index % n.max(1);
        if i < n && last[i].is_none_or(|p| p.index < t.index) {
            last[i] = Some(t);
        }
    }
    last
}

/// The attempt still to run at target `i`, if any: the first when neither a trial nor a
/// gap (an attempt that produced no throw) is stored at index `i`; the second (of a
/// two-attempt method) after a stored miss with nothing stored at `n + i`.
pub fn next_attempt(
    stored: &[StoredTrial],
    gaps: &[usize],
    n: usize,
    i: usize,
    attempts: usize,
) -> Option<usize> {
    let has = |index: usize| stored.iter().any(|t| t.index == index) || gaps.contains(&index);
    match stored.iter().find(|t| t.index == i) {
        None if gaps.contains(&i) => None,
        None => Some(0),
        Some(t) if attempts > 1 && !t.success && !has(n + i) => Some(1),
        Some(_) => None,
    }
}

/// Whether every target of a stored evaluation set is finished.
pub fn is_complete(
    store: &dyn Storage,
    set: &str,
    n: usize,
    method: Method,
) -> Result<bool, AppError> {
    let (stored, gaps) = attempts_made(store, set)?;
    Ok((0..n).all(|i| next_attempt(&stored, &gaps, n, i, method.attempts()).is_none()))
}

/// What a set holds of an evaluation: its stored trials and the attempt indices that
/// were gaps (no throw); both empty for a set that does not exist.
fn attempts_made(
    store: &dyn Storage,
    set: &str,
) -> Result<(Vec<StoredTrial>, Vec<usize>), AppError> {
    let Some(stored) = store.trials(set).map_err(AppError::from)? else {
        return Ok((Vec::new(), Vec::new()));
    };
    let gaps = store
        .trial_gaps(set)
        .map_err(AppError::from)?
        .into_iter()
        .map(|g| g.0)
        .collect();
    Ok((stored, gaps))
}

/// The targets of an evaluation that are not finished yet, as (trial set, target
/// index) over every method and seed, from what the store holds: a set that does not
/// exist has every target to do. The work a sharded evaluation leaves undone.
pub fn pending_targets(
    store: &dyn Storage,
    args: &EvaluateRequest,
) -> Result<Vec<(String, usize)>, AppError> {
    let (methods, seeds) = parse_args(args)?;
    let mut pending = Vec::new();
    for &method in &methods {
        for &seed in &seeds {
            let set = trial_set_name(&args.model, args.tag.as_deref(), method, seed);
            let (stored, gaps) = attempts_made(store, &set)?;
            pending.extend(
                (0..args.n)
                    .filter(|&i| {
                        next_attempt(&stored, &gaps, args.n, i, method.attempts()).is_some()
                    })
                    .map(|i| (set.clone(), i)),
            );
        }
    }
    Ok(pending)
}

/// Targets an evaluation throws at in all: methods x seeds x `n`.
pub fn target_count(args: &EvaluateRequest) -> Result<usize, AppError> {
    let (methods, seeds) = parse_args(args)?;
    Ok(methods.len() * seeds.len() * args.n)
}

pub use dammp_core::protocol::evaluation_targets;

/// The trial set of a method and seed.
pub fn trial_set_name(model: &str, tag: Option<&str>, method: Method, seed: u64) -> String {
    match tag {
        Some(t) => format!("{model}.eval.{t}.{}.s{seed}", method.name()),
        None => format!("{model}.eval.{}.s{seed}", method.name()),
    }
}

fn parse_args(args: &EvaluateRequest) -> Result<(Vec<Method>, Vec<u64>), AppError> {
    check_name("model", &args.model)?;
    if let Some(t) = &args.tag {
        check_name("tag", t)?;
    }
    let mut methods = Vec::new();
    for &m in &args.methods {
        if !methods.contains(&m) {
            methods.push(m);
        }
    }
    let seeds = args.seeds.clone();
    if args.n == 0 || args.n > 10_000 || seeds.is_empty() || methods.is_empty() {
        return Err(AppError::invalid(
            "--n must be in 1..=10000, --seeds and --methods non-empty",
        ));
    }
    check_range(args.r_min, args.r_max)
        .map_err(|e| AppError::invalid(format!("--r-min/--r-max: {e}")))?;
    if args.max_samples == 0 || args.max_samples > 1000 {
        return Err(AppError::invalid("--max-samples must be in 1..=1000"));
    }
    if !(args.angle_max.is_finite() && (0.0..=90.0).contains(&args.angle_max)) {
        return Err(AppError::invalid("--angle-max must be in 0..=90 degrees"));
    }
    if args.replace_changed && args.shard != Shard::WHOLE {
        return Err(AppError::invalid(
            "--replace-changed needs the whole evaluation: a shard would delete the \
             trials of the others",
        ));
    }
    Ok((methods, seeds))
}

/// Runs what is missing of an evaluation and returns every (method, seed) result,
/// recomputed from the stored trials.
pub fn evaluate(
    data: &DataHome,
    progress: Progress,
    args: &EvaluateRequest,
) -> Result<Vec<SeedResult>, AppError> {
    let (methods, seeds) = parse_args(args)?;
    let service = ThrowService::new(data)?;
    let parts = service.parts();
    let planner = parts.default_planner()?;
    let mut store = dammp_store::open(data).map_err(AppError::from)?;
    let generator = if methods.contains(&Method::Dammp) {
        let mut g = service.load_generator(
            &*store,
            &args.model,
            args.generator.config(args.max_samples),
        )?;
        args.generator.apply(&mut g.policy)?;
        Some(g)
    } else {
        None
    };
    let choices = generator.as_ref().map(|g| (g.policy.sampler, g.config));
    let landing_range = trials_landing_range(&*store, &args.model)?;
    let exec = service.backend(args.backend);
    let drag = args.drag.name();
    let n = args.n;
    let mine = (0..n).filter(|&i| args.shard.contains(i)).count();
    let total = methods.len() * seeds.len() * mine;
    let bar = progress.bar(
        total,
        "evaluate {bar:30} {pos}/{len} targets  eta {eta}  {msg}",
    );
    let mut results = Vec::new();
    for &method in &methods {
        for &seed in &seeds {
            let set = trial_set_name(&args.model, args.tag.as_deref(), method, seed);
            bar.set_message(set.clone());
            let settings = set_settings(&*store, args, method, seed, choices.as_ref())?;
            if args.replace_changed && changed(&*store, &set, &settings)? {
                progress.stage(
                    "evaluate",
                    &format!("{set} was made with other settings: evaluate it again"),
                );
                store.delete_trial_set(&set).map_err(AppError::from)?;
            }
            store
                .create_or_resume_trials(&set, &settings, n)
                .map_err(AppError::from)?;
            let targets = evaluation_targets(seed, n, args.r_min, args.r_max, args.angle_max);
            let radii: Vec<f64> = targets.iter().map(|t| t[0].hypot(t[1])).collect();
            for (i, &target) in targets.iter().enumerate() {
                if !args.shard.contains(i) {
                    continue;
                }
                let (stored, gaps) = attempts_made(&*store, &set)?;
                let Some(attempt) = next_attempt(&stored, &gaps, n, i, method.attempts()) else {
                    bar.inc(1);
                    continue;
                };
                let first = stored.iter().find(|t| t.index == i).cloned();
                let mut prev = first;
                for a in attempt..method.attempts() {
                    let aim = match &prev {
                        Some(t) if a == 1 => {
                            second_aim(method, target, t.landing).expect("a two-attempt method")
                        }
                        _ => target,
                    };
                    let mut rng = attempt_rng(seed, a * n + i);
                    let source = match &generator {
                        Some(g) if method == Method::Dammp => MotionSource::Generate(g),
                        _ => MotionSource::Plan(&planner),
                    };
                    // No plan, or every candidate refused: the attempt is a stored gap
                    // (a miss with its reason).
                    let thrown = match parts.motion(&source, target, aim, &mut rng) {
                        Ok(t) => t,
                        Err(e) if matches!(e.kind, ErrorKind::Planning | ErrorKind::Unsafe) => {
                            store
                                .record_trial_gap(&set, a * n + i, &e.message)
                                .map_err(AppError::from)?;
                            break;
                        }
                        Err(e) => return Err(e),
                    };
                    let index = a * n + i;
                    let exec_seed = execution_seed(seed, index);
                    // A throw whose landing the camera did not find is a stored gap
                    // too: a miss with its reason, never a made-up landing.
                    let e = match parts.execute(exec, &thrown.request, exec_seed, args.drag) {
                        Ok(e) => e,
                        Err(e) if e.kind == ErrorKind::NotSeen => {
                            store
                                .record_trial_gap(&set, index, &e.message)
                                .map_err(AppError::from)?;
                            break;
                        }
                        Err(e) => return Err(e),
                    };
                    let trial = StoredTrial {
                        index,
                        backend: e.backend.name().to_string(),
                        seed: exec_seed,
                        drag: drag.into(),
                        target: e.target,
                        landing: e.landing.xy,
                        error_m: e.error_m,
                        success: e.success,
                        steps: thrown.request.release_step,
                        params: thrown.params,
                        candidates_drawn: thrown.candidates_drawn,
                        candidates_refused: thrown.candidates_refused,
                        predicted: thrown.predicted,
                    };
                    store
                        .insert_trials(&set, std::slice::from_ref(&trial))
                        .map_err(AppError::from)?;
                    let hit = trial.success;
                    prev = Some(trial);
                    if hit {
                        break;
                    }
                }
                bar.inc(1);
                progress.event(ProgressEvent::Progress(Advance {
                    done: bar.position() as usize,
                    total: Some(total),
                    trial_set: Some(set.clone()),
                    ..Default::default()
                }));
            }
            let trials = store
                .trials(&set)
                .map_err(AppError::from)?
                .unwrap_or_default();
            let no_throw: Vec<NoThrow> = store
                .trial_gaps(&set)
                .map_err(AppError::from)?
                .into_iter()
                .map(|(index, reason)| NoThrow {
                    index: index % n,
                    attempt: index / n,
                    r: radii[index % n],
                    reason,
                })
                .collect();
            results.push(seed_result(
                method,
                seed,
                set,
                n,
                &trials,
                &radii,
                landing_range,
                no_throw,
            ));
        }
    }
    bar.finish_and_clear();
    Ok(results)
}

/// What an evaluation stores with the trial set of (`method`, `seed`): everything its
/// trials depend on, so that a set made otherwise is never resumed as this one. For
/// DA-MMP that includes the flow's identity (a retrained flow does not resume old
/// results) and the generator's choices (`dammp`: its sampler and configuration).
fn set_settings(
    store: &dyn Storage,
    args: &EvaluateRequest,
    method: Method,
    seed: u64,
    dammp: Option<&(SamplerConfig, GeneratorConfig)>,
) -> Result<Value, AppError> {
    let mut settings = json!({"model": args.model, "method": method.name(), "seed": seed,
        "backend": args.backend.name(), "drag": args.drag.name(), "r_min": args.r_min,
        "r_max": args.r_max, "attempts": method.attempts()});
    if args.angle_max > 0.0 {
        settings["angle_max_deg"] = json!(args.angle_max);
    }
    if method == Method::Dammp {
        let flow = store.flow(&args.model).map_err(AppError::from)?;
        settings["flow"] = json!(flow.map(|f| json!({"trials": f.trials, "seed": f.seed,
            "config": f.config})));
        settings["max_samples"] = json!(args.max_samples);
        settings["guidance"] = json!(dammp.map(|(s, _)| s.guidance_weight));
        settings["noise_scale"] = json!(dammp.map(|(s, _)| s.noise_scale));
        settings["step_size"] = json!(dammp.map(|(s, _)| s.step_size));
        settings["generator"] = json!(dammp.map(|(_, c)| c));
    }
    Ok(settings)
}

/// Whether trial set `set` is stored with settings other than `settings`.
fn changed(store: &dyn Storage, set: &str, settings: &Value) -> Result<bool, AppError> {
    Ok(store
        .trial_set(set)
        .map_err(AppError::from)?
        .is_some_and(|info| &info.settings != settings))
}

/// The trial sets of this evaluation that are stored with other settings than it would
/// store now (another generator, flow, range or number of candidates): resumed, they
/// would mix two evaluations; `replace_changed` evaluates them again.
pub fn changed_sets(data: &DataHome, args: &EvaluateRequest) -> Result<Vec<String>, AppError> {
    let (methods, seeds) = parse_args(args)?;
    let store = dammp_store::open(data).map_err(AppError::from)?;
    let stored = |m: Method| -> Result<bool, AppError> {
        for &s in &seeds {
            let set = trial_set_name(&args.model, args.tag.as_deref(), m, s);
            if store.trial_set(&set).map_err(AppError::from)?.is_some() {
                return Ok(true);
            }
        }
        Ok(false)
    };
    // The generator's choices as `evaluate` loads them, read only when a DA-MMP set is
    // stored; a model whose flow cannot load has nothing current to compare with.
    let choices = if methods.contains(&Method::Dammp) && stored(Method::Dammp)? {
        match crate::models::load_policy(data.dir(), &*store, &args.model) {
            Ok((mut policy, _)) => {
                args.generator.apply(&mut policy)?;
                Some((policy.sampler, args.generator.config(args.max_samples)))
            }
            Err(e) if matches!(e.kind, ErrorKind::NotFound | ErrorKind::Unavailable) => None,
            Err(e) => return Err(e),
        }
    } else {
        None
    };
    let mut out = Vec::new();
    for &method in &methods {
        for &seed in &seeds {
            let set = trial_set_name(&args.model, args.tag.as_deref(), method, seed);
            let settings = set_settings(&*store, args, method, seed, choices.as_ref())?;
            if changed(&*store, &set, &settings)? {
                out.push(set);
            }
        }
    }
    Ok(out)
}

/// Deletes the trial sets [`changed_sets`] names, so that the evaluation makes them
/// again; returns their names. Done once before a sharded evaluation starts (its shards
/// must not delete each other's trials).
pub fn discard_changed(data: &DataHome, args: &EvaluateRequest) -> Result<Vec<String>, AppError> {
    let sets = changed_sets(data, args)?;
    let store = dammp_store::open(data).map_err(AppError::from)?;
    for set in &sets {
        store.delete_trial_set(set).map_err(AppError::from)?;
    }
    Ok(sets)
}

/// The figures of one (method, seed) from its stored trials.
fn seed_result(
    method: Method,
    seed: u64,
    trial_set: String,
    n: usize,
    trials: &[StoredTrial],
    radii: &[f64],
    landing_range: Option<(f64, f64)>,
    no_throw: Vec<NoThrow>,
) -> SeedResult {
    let outcomes = target_outcomes(trials, n);
    let hits = outcomes.iter().filter(|o| o.is_some_and(|o| o.0)).count();
    let errors: Vec<f64> = outcomes.iter().flatten().map(|o| o.1).collect();
    let polar: Vec<(f64, f64)> = last_attempts(trials, n)
        .iter()
        .flatten()
        .map(|t| polar_error(t.landing, t.target))
        .collect();
    let mean = |v: &[f64]| (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64);
    let rms = |v: Vec<f64>| mean(&v.iter().map(|x| x * x).collect::<Vec<_>>()).map(f64::sqrt);
    let radial: Vec<f64> = polar.iter().map(|p| p.0).collect();
    let split = |inside: bool| {
        landing_range.map(|(lo, hi)| {
            let idx: Vec<usize> = (0..n)
                .filter(|&i| (lo..=hi).contains(&radii[i]) == inside)
                .collect();
            RangeSplit {
                targets: idx.len(),
                successes: idx
                    .iter()
                    .filter(|&&i| outcomes[i].is_some_and(|o| o.0))
                    .count(),
            }
        })
    };
    let rate = Rate::new(hits, n);
    SeedResult {
        method,
        seed,
        trial_set,
        targets: n,
        successes: hits,
        executed: trials.len(),
        second_attempts: trials.iter().filter(|t| t.index >= n).count(),
        success_rate: rate.rate,
        ci95: rate.ci95,
        target_hits: outcomes.iter().map(|o| o.is_some_and(|o| o.0)).collect(),
        mean_error_m: mean(&errors),
        median_error_m: median(&errors),
        radial_error_mean_m: mean(&radial),
        radial_error_rms_m: rms(radial.clone()),
        lateral_error_rms_m: rms(polar.iter().map(|p| p.1).collect()),
        candidates_drawn: trials.iter().map(|t| t.candidates_drawn).sum(),
        candidates_refused: trials.iter().map(|t| t.candidates_refused).sum(),
        inside_range: split(true),
        outside_range: split(false),
        no_throw,
        landing_errors: ErrorSummary::of(&errors),
        last_errors_m: errors,
        last_polar_errors_m: polar.iter().map(|p| [p.0, p.1]).collect(),
    }
}

/// Distances (min, max) the model's flow trials landed at, if it has a flow.
pub fn trials_landing_range(
    store: &dyn Storage,
    model: &str,
) -> Result<Option<(f64, f64)>, AppError> {
    let Some(flow) = store.flow(model).map_err(AppError::from)? else {
        return Ok(None);
    };
    let trials = store
        .trials(&flow.trials)
        .map_err(AppError::from)?
        .unwrap_or_default();
    let r: Vec<f64> = trials
        .iter()
        .map(|t| t.landing[0].hypot(t.landing[1]))
        .collect();
    Ok((!r.is_empty()).then(|| {
        (
            r.iter().copied().fold(f64::INFINITY, f64::min),
            r.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        )
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use dammp_core::protocol::residual_aim;

    fn trial(index: usize, success: bool, error_m: f64) -> StoredTrial {
        StoredTrial {
            index,
            backend: "sim".into(),
            seed: 0,
            drag: "on".into(),
            target: [1.8, 0.0],
            landing: [1.8 + error_m, 0.0],
            error_m,
            success,
            steps: 200,
            params: vec![],
            ..Default::default()
        }
    }

    #[test]
    fn a_target_is_hit_when_any_attempt_hits_and_reports_its_last_error() {
        let n = 3;
        // Target 0: miss then hit; target 1: hit at once; target 2: nothing executed.
        let trials = [
            trial(0, false, 0.2),
            trial(1, true, 0.01),
            trial(n, true, 0.02),
        ];
        let o = target_outcomes(&trials, n);
        assert_eq!(o, vec![Some((true, 0.02)), Some((true, 0.01)), None]);
        // Order of storage does not matter.
        let mut rev = trials.to_vec();
        rev.reverse();
        assert_eq!(target_outcomes(&rev, n), o);
    }

    #[test]
    fn next_attempts_follow_the_protocol() {
        let n = 2;
        let none: [StoredTrial; 0] = [];
        assert_eq!(next_attempt(&none, &[], n, 0, 2), Some(0));
        // A gap at the first attempt ends the target (a miss, not retried).
        assert_eq!(next_attempt(&none, &[0], n, 0, 2), None);
        let miss = [trial(0, false, 0.3)];
        assert_eq!(next_attempt(&miss, &[], n, 0, 1), None, "one attempt only");
        assert_eq!(next_attempt(&miss, &[], n, 0, 2), Some(1));
        assert_eq!(
            next_attempt(&miss, &[n], n, 0, 2),
            None,
            "second attempt had no throw"
        );
        let hit = [trial(0, true, 0.01)];
        assert_eq!(
            next_attempt(&hit, &[], n, 0, 2),
            None,
            "no second throw after a hit"
        );
        let both = [trial(0, false, 0.3), trial(n, false, 0.2)];
        assert_eq!(next_attempt(&both, &[], n, 0, 2), None);
    }

    #[test]
    fn residual_aim_mirrors_the_landing_about_the_target() {
        let t = [1.8, 0.0];
        let first = StoredTrial {
            landing: [1.7, -0.05],
            ..trial(0, false, 0.11)
        };
        let aim = residual_aim(t, first.landing);
        assert!((aim[0] - 1.9).abs() < 1e-12 && (aim[1] - 0.05).abs() < 1e-12);
        assert!("planning3".parse::<Method>().is_err());
        assert_eq!(
            trial_set_name("m", Some("r1.2"), Method::Dammp, 2),
            "m.eval.r1.2.dammp.s2"
        );
        assert_eq!(
            trial_set_name("m", None, Method::Planning2, 1),
            "m.eval.planning2.s1"
        );
    }

    #[test]
    fn landing_errors_split_along_and_across_the_target_direction() {
        // Target at 45 degrees, landing 0.1 m long and 0.05 m to the left.
        let t = [1.0f64.sqrt(), 1.0f64.sqrt()];
        let u = [t[0] / t[0].hypot(t[1]), t[1] / t[0].hypot(t[1])];
        let l = [
            t[0] + 0.1 * u[0] - 0.05 * u[1],
            t[1] + 0.1 * u[1] + 0.05 * u[0],
        ];
        let (radial, lateral) = polar_error(l, t);
        assert!((radial - 0.1).abs() < 1e-12 && (lateral - 0.05).abs() < 1e-12);
        assert_eq!(median(&[3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), Some(2.5));
        assert_eq!(median(&[]), None);
    }

    #[test]
    fn seed_figures_use_each_targets_last_attempt_and_the_trials_range() {
        let n = 2;
        let mut first = trial(0, false, 0.2);
        first.landing = [1.6, 0.0];
        first.target = [1.8, 0.0];
        let mut second = trial(n, true, 0.01);
        second.landing = [1.8, 0.01];
        second.target = [1.8, 0.0];
        let mut other = trial(1, true, 0.02);
        other.landing = [1.22, 0.0];
        other.target = [1.2, 0.0];
        other.candidates_drawn = 16;
        other.candidates_refused = 2;
        let trials = [first, second, other];
        let r = seed_result(
            Method::Residual,
            1,
            "s".into(),
            n,
            &trials,
            &[1.8, 1.2],
            Some((1.4, 2.0)),
            vec![],
        );
        assert_eq!(r.successes, 2);
        assert_eq!(r.target_hits, vec![true, true]);
        assert_eq!(
            r.ci95,
            dammp_shared::stats::wilson(2, 2, dammp_shared::stats::Z95)
        );
        assert_eq!(r.landing_errors.unwrap().n, 2);
        assert_eq!(r.last_errors_m, vec![0.01, 0.02]);
        let radial = r.radial_error_mean_m.unwrap();
        assert!((radial - 0.01).abs() < 1e-12, "{radial}");
        assert!((r.lateral_error_rms_m.unwrap() - (0.01f64.powi(2) / 2.0).sqrt()).abs() < 1e-12);
        assert_eq!((r.candidates_drawn, r.candidates_refused), (16, 2));
        assert_eq!(r.inside_range.unwrap().targets, 1);
        assert_eq!(r.outside_range.unwrap().successes, 1);
        // Angles of the targets stay 0 unless asked for, and the radii do not move.
        let plain = evaluation_targets(3, 5, 1.5, 2.0, 0.0);
        let turned = evaluation_targets(3, 5, 1.5, 2.0, 20.0);
        for (a, b) in plain.iter().zip(&turned) {
            assert_eq!(a[1], 0.0);
            assert!((a[0] - b[0].hypot(b[1])).abs() < 1e-12);
            assert!(b[1].atan2(b[0]).abs() <= 20f64.to_radians() + 1e-12);
        }
    }
}
