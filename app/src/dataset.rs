//! A dataset of planned throws, generated (or resumed) on all cores, as `dammp plan`,
//! the plan job and reproduce make it.
//!
//! Throw `i` of a dataset depends only on the seed and `i` (its own random stream), so
//! the dataset is identical whatever the thread count, and a run that was killed
//! resumes by planning exactly the indices that are missing. Finished throws are
//! committed in batches. A shard (`--shard K/N`) plans only its share of the indices.

use std::collections::BTreeMap;
use std::time::Instant;

use rayon::prelude::*;
use serde_json::json;

use super::request::check_name;
use super::shard::Shard;
use super::{AppError, ErrorKind, PlannerParts, Progress};
use dammp_core::planning::{PipelineConfig, PlannedThrow, TargetRange};
use dammp_shared::events::{Advance, ProgressEvent};
use dammp_store::{DataHome, StoredThrow};

#[derive(Debug)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct PlanRequest {
    /// Name of the dataset (created, or resumed if it exists with the same settings).
    #[cfg_attr(feature = "cli", arg(long))]
    pub dataset: String,
    /// Number of throws the dataset must hold.
    #[cfg_attr(feature = "cli", arg(long))]
    pub n: usize,
    #[cfg_attr(feature = "cli", arg(long, default_value_t = 0))]
    pub seed: u64,
    /// Smallest target distance, metres.
    #[cfg_attr(feature = "cli", arg(long, default_value_t = dammp_shared::vocab::PLAN_RANGE_M.0))]
    pub r_min: f64,
    /// Largest target distance, metres.
    #[cfg_attr(feature = "cli", arg(long, default_value_t = dammp_shared::vocab::PLAN_RANGE_M.1))]
    pub r_max: f64,
    /// Target angle about the base axis, degrees (the paper uses 0).
    #[cfg_attr(
        feature = "cli",
        arg(long, default_value_t = 0.0, allow_hyphen_values = true)
    )]
    pub angle: f64,
    /// Skip the stability filter (two perturbed simulated executions per throw).
    #[cfg_attr(feature = "cli", arg(long))]
    pub no_stability_filter: bool,
    /// Throws per committed batch.
    #[cfg_attr(feature = "cli", arg(long, default_value_t = 32))]
    pub batch: usize,
    /// Plan only this share of the throws, `K/N`: the indices i with i mod N = K (K
    /// from 0). N shards, run anywhere on one store, store exactly the rows of one
    /// unsharded run.
    #[cfg_attr(feature = "cli", arg(long, default_value_t = Shard::WHOLE))]
    pub shard: Shard,
}

impl PlanRequest {
    /// Refuses a request `plan` would refuse, before any work (a submitter's check).
    pub fn check(&self) -> Result<(), AppError> {
        self.validate().map(|_| ())
    }

    fn validate(&self) -> Result<TargetRange, AppError> {
        check_name("dataset", &self.dataset)?;
        if self.n == 0 || self.n > 10_000_000 {
            return Err(AppError::invalid("--n must be between 1 and 10000000"));
        }
        if self.batch == 0 {
            return Err(AppError::invalid("--batch must be positive"));
        }
        TargetRange::new(self.r_min, self.r_max, self.angle.to_radians())
            .map_err(|e| AppError::invalid(e.to_string()))
    }
}

fn stored(index: usize, t: PlannedThrow) -> StoredThrow {
    StoredThrow {
        index,
        target: t.state.target_xy,
        steps: t.params.step_count(),
        params: t.params.to_vec(),
        throw_state: t.state,
        stats: t.stats,
        stable: t.stable,
    }
}

pub use dammp_shared::outputs::Planned;

/// Plans what is missing of a dataset (`dammp plan`).
pub fn plan(data: &DataHome, progress: Progress, args: &PlanRequest) -> Result<Planned, AppError> {
    let range = args.validate()?;
    let mut config = PipelineConfig::default();
    config.stability.enabled = !args.no_stability_filter;
    let parts = PlannerParts::load()?;
    let planner = parts.planner(config.clone())?;
    let settings = json!({
        "seed": args.seed,
        "r_min": args.r_min,
        "r_max": args.r_max,
        "angle_deg": args.angle,
        "pipeline": config,
    });
    let mut store = dammp_store::open(data)?;
    store.create_or_resume_dataset(&args.dataset, &settings, args.n)?;
    let done = store.stored_indices(&args.dataset)?;
    let todo: Vec<usize> = (0..args.n)
        .filter(|&i| args.shard.contains(i) && !done.contains(&i))
        .collect();

    let bar = progress.bar(
        todo.len(),
        "{bar:30} {pos}/{len} throws  {per_sec}  eta {eta}  {msg}",
    );
    let start = Instant::now();
    let mut rejected: BTreeMap<String, u64> = BTreeMap::new();
    let mut added = 0usize;
    let chunk = args.batch.max(rayon::current_num_threads());
    for indices in todo.chunks(chunk) {
        let planned: Vec<(usize, PlannedThrow)> = indices
            .par_iter()
            .map(|&i| planner.plan(args.seed, i as u64, &range).map(|t| (i, t)))
            .collect::<Result<_, _>>()
            .map_err(|e| AppError::from_source(ErrorKind::Planning, e))?;
        let rows: Vec<StoredThrow> = planned
            .into_iter()
            .map(|(i, t)| {
                for (reason, n) in &t.stats.rejected {
                    *rejected.entry(reason.clone()).or_insert(0) += n;
                }
                stored(i, t)
            })
            .collect();
        store.insert_throws(&args.dataset, &rows)?;
        added += rows.len();
        bar.inc(rows.len() as u64);
        let total_rejected: u64 = rejected.values().sum();
        bar.set_message(format!(
            "accepted {added}, rejected {total_rejected} ({})",
            rejected
                .iter()
                .map(|(k, v)| format!("{k} {v}"))
                .collect::<Vec<_>>()
                .join(", ")
        ));
        progress.event(ProgressEvent::Progress(Advance {
            done: done.len() + added,
            total: Some(args.n),
            throws_per_s: Some(added as f64 / start.elapsed().as_secs_f64()),
            ..Default::default()
        }));
    }
    bar.finish_and_clear();
    let wall = start.elapsed().as_secs_f64();
    if added > 0 {
        store.record_dataset_run(&args.dataset, added, wall, rayon::current_num_threads())?;
    }
    Ok(Planned {
        summary: store.dataset_summary(&args.dataset)?,
        added,
        wall_s: wall,
    })
}
