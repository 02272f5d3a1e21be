//! What each kind of sharded work runs on a task and how its stored items are counted:
//! the `dammp` arguments (without the shard, which each task adds) and the items not
//! stored yet, each by the index that decides its shard (item `i` belongs to task
//! `i mod N`).

use super::super::output::AppError;
use dammp_app::collection::CollectRequest;
use dammp_app::dataset::PlanRequest;
use dammp_app::evaluation::{self, EvaluateRequest};
use dammp_store::Storage;

/// Indices of the items a store does not hold yet (repeated when several sets share
/// an index, as an evaluation's seeds do).
pub type Pending<'a> = Box<dyn Fn(&dyn Storage) -> Result<Vec<usize>, AppError> + 'a>;

/// One piece of sharded work.
pub struct Work<'a> {
    /// The command (`plan`, `collect`, `evaluate`): script, job and log names.
    pub kind: &'static str,
    /// The dataset, trial set or model it fills.
    pub name: String,
    /// What its items are called in reports.
    pub items: &'static str,
    /// The `dammp` command lines each task runs in turn, each with `--shard K/N` added.
    pub lines: Vec<Vec<String>>,
    /// Items in all.
    pub total: usize,
    pub pending: Pending<'a>,
}

fn refuse_shard(shard: &dammp_app::shard::Shard) -> Result<(), AppError> {
    if shard.is_whole() {
        Ok(())
    } else {
        Err(AppError::invalid(
            "--shard is set for each task by `dammp slurm`; leave it out",
        ))
    }
}

/// A float written with Rust's shortest round-trip form: the task reads the same value.
fn float(flag: &str, v: f64) -> String {
    format!("--{flag}={v}")
}

/// The `dammp plan` arguments of a request, without its shard.
pub fn plan_words(r: &PlanRequest) -> Vec<String> {
    let mut args = vec![
        "plan".to_string(),
        "--dataset".into(),
        r.dataset.clone(),
        "--n".into(),
        r.n.to_string(),
        "--seed".into(),
        r.seed.to_string(),
        float("r-min", r.r_min),
        float("r-max", r.r_max),
        float("angle", r.angle),
        "--batch".into(),
        r.batch.to_string(),
    ];
    if r.no_stability_filter {
        args.push("--no-stability-filter".into());
    }
    args
}

/// Throws of dataset `name` among its first `n` that are not stored.
fn missing_throws(store: &dyn Storage, name: &str, n: usize) -> Result<Vec<usize>, AppError> {
    // A dataset not created yet has every throw to plan (no stored index); one
    // planned larger before holds more than `n`.
    let stored = store.stored_indices(name)?;
    Ok((0..n).filter(|i| !stored.contains(i)).collect())
}

pub fn plan(r: &PlanRequest) -> Result<Work<'_>, AppError> {
    r.check()?;
    refuse_shard(&r.shard)?;
    Ok(Work {
        kind: "plan",
        name: r.dataset.clone(),
        items: "throws",
        lines: vec![plan_words(r)],
        total: r.n,
        pending: Box::new(move |store| missing_throws(store, &r.dataset, r.n)),
    })
}

/// The datasets of a reproduction, planned by one array (each task plans its shard
/// of each in turn).
pub fn plans<'a>(preset: &str, plans: &'a [PlanRequest]) -> Result<Work<'a>, AppError> {
    for p in plans {
        p.check()?;
    }
    Ok(Work {
        kind: "plan",
        name: preset.to_string(),
        items: "throws",
        lines: plans.iter().map(plan_words).collect(),
        total: plans.iter().map(|p| p.n).sum(),
        pending: Box::new(move |store| {
            let mut left = Vec::new();
            for p in plans {
                left.extend(missing_throws(store, &p.dataset, p.n)?);
            }
            Ok(left)
        }),
    })
}

/// The `dammp collect` arguments of a request, without its shard.
pub fn collect_words(r: &CollectRequest) -> Vec<String> {
    vec![
        "collect".to_string(),
        "--trials".into(),
        r.trials.clone(),
        "--backend".into(),
        r.backend.name().into(),
        "--drag".into(),
        r.drag.name().into(),
        "--n".into(),
        r.n.to_string(),
        float("r-min", r.r_min),
        float("r-max", r.r_max),
        "--seed".into(),
        r.seed.to_string(),
    ]
}

pub fn collect(r: &CollectRequest) -> Result<Work<'_>, AppError> {
    refuse_shard(&r.shard)?;
    r.check()?;
    Ok(Work {
        kind: "collect",
        name: r.trials.clone(),
        items: "trials",
        lines: vec![collect_words(r)],
        total: r.n,
        pending: Box::new(move |store| {
            let done = dammp_app::collection::done_indices(store, &r.trials)?;
            Ok((0..r.n).filter(|i| !done.contains(i)).collect())
        }),
    })
}

/// The `dammp evaluate` arguments of a request, without its shard.
pub fn evaluate_words(r: &EvaluateRequest) -> Vec<String> {
    let join = |v: Vec<String>| v.join(",");
    let g = &r.generator;
    let mut args = vec![
        "evaluate".to_string(),
        "--model".into(),
        r.model.clone(),
        "--methods".into(),
        join(r.methods.iter().map(|m| m.name().to_string()).collect()),
        "--backend".into(),
        r.backend.name().into(),
        "--drag".into(),
        r.drag.name().into(),
        "--n".into(),
        r.n.to_string(),
        "--seeds".into(),
        join(r.seeds.iter().map(u64::to_string).collect()),
        float("r-min", r.r_min),
        float("r-max", r.r_max),
        float("angle-max", r.angle_max),
        "--max-samples".into(),
        r.max_samples.to_string(),
        "--aim".into(),
        g.aim.name().into(),
        "--selection".into(),
        g.selection.name().into(),
        "--batches".into(),
        g.batches.to_string(),
        float("tolerance", g.tolerance),
    ];
    for (flag, v) in [
        ("guidance", g.guidance),
        ("step-size", g.step_size),
        ("noise-scale", g.noise_scale),
    ] {
        if let Some(v) = v {
            args.push(float(flag, v));
        }
    }
    if let Some(t) = &r.tag {
        args.extend(["--tag".into(), t.clone()]);
    }
    args
}

pub fn evaluate(r: &EvaluateRequest) -> Result<Work<'_>, AppError> {
    refuse_shard(&r.shard)?;
    let total = evaluation::target_count(r)?;
    Ok(Work {
        kind: "evaluate",
        name: r
            .tag
            .as_ref()
            .map_or_else(|| r.model.clone(), |t| format!("{}.{t}", r.model)),
        items: "targets",
        lines: vec![evaluate_words(r)],
        total,
        pending: Box::new(move |store| {
            Ok(evaluation::pending_targets(store, r)?
                .into_iter()
                .map(|(_, i)| i)
                .collect())
        }),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::{Args, Parser};

    #[derive(Parser)]
    struct Wrap<T: Args> {
        #[command(flatten)]
        inner: T,
    }

    /// Parses `words` (after the subcommand) as `T`.
    fn parse<T: Args>(words: &[String]) -> T {
        let mut argv = vec!["dammp".to_string()];
        argv.extend(words.iter().skip(1).cloned());
        Wrap::<T>::try_parse_from(argv)
            .unwrap_or_else(|e| panic!("{words:?}: {e}"))
            .inner
    }

    fn words(s: &str) -> Vec<String> {
        s.split_whitespace().map(str::to_string).collect()
    }

    #[test]
    fn a_tasks_command_line_reads_back_as_the_request() {
        let r: PlanRequest = parse(&words(
            "plan --dataset d --n 7 --seed 3 --r-min 1.1 --r-max 2.3 --angle 0.1 --no-stability-filter",
        ));
        assert_eq!(
            format!("{:?}", parse::<PlanRequest>(&plan_words(&r))),
            format!("{r:?}")
        );
        let r: CollectRequest = parse(&words(
            "collect --trials t --backend reality --drag off --n 12 --r-min 1.4 --seed 9",
        ));
        assert_eq!(
            format!("{:?}", parse::<CollectRequest>(&collect_words(&r))),
            format!("{r:?}")
        );
        let r: EvaluateRequest = parse(&words(
            "evaluate --model m --methods planning,residual --backend sim --n 4 --seeds 4,5 \
             --angle-max 30 --max-samples 8 --aim condition --selection first --guidance 1.5 \
             --noise-scale 0.7 --tag x --r-max 1.9",
        ));
        assert_eq!(
            format!("{:?}", parse::<EvaluateRequest>(&evaluate_words(&r))),
            format!("{r:?}")
        );
        // Defaults survive too.
        let r: EvaluateRequest = parse(&words("evaluate --model m --backend sim"));
        assert_eq!(
            format!("{:?}", parse::<EvaluateRequest>(&evaluate_words(&r))),
            format!("{r:?}")
        );
    }
}
