//! `dammp bench plan`: throughput of the planning pipeline on all cores and where its
//! time goes, with the projection to the paper's 90 000-throw dataset.

use std::collections::BTreeMap;
use std::time::Instant;

use clap::Args;
use rayon::prelude::*;
use serde_json::json;

use super::output::{AppError, Report};
use dammp_app::ErrorKind;
use dammp_app::PlannerParts;
use dammp_core::planning::{PipelineConfig, PlannedThrow, StageSeconds, TargetRange};

#[derive(Debug, Args)]
pub struct BenchPlanArgs {
    /// Throws to plan.
    #[arg(long, default_value_t = 200)]
    pub n: usize,
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    #[arg(long, default_value_t = 1.0)]
    pub r_min: f64,
    #[arg(long, default_value_t = 2.5)]
    pub r_max: f64,
    /// Leave out the stability filter.
    #[arg(long)]
    pub no_stability_filter: bool,
}

pub fn run(args: BenchPlanArgs) -> Result<Report, AppError> {
    if args.n == 0 || args.n > 100_000 {
        return Err(AppError::invalid("--n must be in 1..=100000"));
    }
    let range = TargetRange::new(args.r_min, args.r_max, 0.0)
        .map_err(|e| AppError::invalid(e.to_string()))?;
    let parts = PlannerParts::load()?;
    let mut config = PipelineConfig::default();
    config.stability.enabled = !args.no_stability_filter;
    let planner = parts.planner(config)?;
    let threads = rayon::current_num_threads();
    let start = Instant::now();
    let planned: Vec<PlannedThrow> = (0..args.n as u64)
        .into_par_iter()
        .map(|i| planner.plan(args.seed, i, &range))
        .collect::<Result<_, _>>()
        .map_err(|e| AppError::from_source(ErrorKind::Planning, e))?;
    let wall = start.elapsed().as_secs_f64();

    let mut split = StageSeconds::default();
    let mut rejected: BTreeMap<String, u64> = BTreeMap::new();
    let (mut candidates, mut steps) = (0u64, 0usize);
    for t in &planned {
        let s = &t.stats.seconds;
        split.sampling += s.sampling;
        split.planning += s.planning;
        split.smoothing += s.smoothing;
        split.filtering += s.filtering;
        split.fitting += s.fitting;
        candidates += t.stats.candidates;
        steps += t.params.step_count();
        for (k, v) in &t.stats.rejected {
            *rejected.entry(k.clone()).or_insert(0) += v;
        }
    }
    let busy = split.sampling + split.planning + split.smoothing + split.filtering + split.fitting;
    let share = |v: f64| if busy > 0.0 { v / busy } else { 0.0 };
    let rate = args.n as f64 / wall;
    let projected_90k_s = 90_000.0 / rate;
    let json = json!({
        "throws": args.n,
        "threads": threads,
        "wall_s": wall,
        "throws_per_s": rate,
        "throws_per_s_per_core": rate / threads as f64,
        "candidates": candidates,
        "acceptance_rate": args.n as f64 / candidates.max(1) as f64,
        "rejected": rejected,
        "mean_steps": steps as f64 / args.n as f64,
        "stage_seconds": split,
        "stage_share": {
            "sampling": share(split.sampling),
            "planning": share(split.planning),
            "smoothing": share(split.smoothing),
            "filtering": share(split.filtering),
            "fitting": share(split.fitting),
        },
        "projected_90k_throws_s": projected_90k_s,
        "stability_filter": !args.no_stability_filter,
    });
    let text = format!(
        "planned {} throws in {:.2} s on {} threads: {:.1} throws/s ({:.1} per core)\n\
         candidates {} (acceptance {:.1}%), mean L {:.0} steps\n\
         time split: sampling {:.1}%, planning {:.1}%, smoothing {:.1}%, filtering {:.1}%, fitting {:.1}%\n\
         rejected: {}\n\
         projected time for 90 000 throws: {:.1} min",
        args.n,
        wall,
        threads,
        rate,
        rate / threads as f64,
        candidates,
        100.0 * args.n as f64 / candidates.max(1) as f64,
        steps as f64 / args.n as f64,
        100.0 * share(split.sampling),
        100.0 * share(split.planning),
        100.0 * share(split.smoothing),
        100.0 * share(split.filtering),
        100.0 * share(split.fitting),
        serde_json::to_string(&rejected).expect("map serializes"),
        projected_90k_s / 60.0,
    );
    Ok(Report { json, text })
}
