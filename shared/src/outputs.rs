//! What each long command reports when it ends: the last JSON line of `dammp plan`,
//! `train-ae`, `collect`, `train-fm`, `evaluate`, `adapt` and `reproduce` (with
//! `"event": "done"` added on the command line), and a job's result, one
//! [`StageOutput`] per stage.

use serde::{Deserialize, Serialize};

use crate::datasets::DatasetSummary;
use crate::reproduce::{RangeCount, ReproduceResults};
use crate::stats::{ErrorSummary, Paired};
use crate::training::{AutoencoderMetrics, FlowMetrics, LandingModelFit};
use crate::vocab::{Backend, Drag, Method, ReproducePart};

/// What a planning run leaves (`dammp plan`): the dataset's summary, the throws this
/// run added and its wall time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Planned {
    #[serde(flatten)]
    pub summary: DatasetSummary,
    pub added: usize,
    pub wall_s: f64,
}

/// A training run's end (`dammp train-ae`): the model, `ready` or `interrupted`, and
/// its metrics as stored with it.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct AutoencoderTrained {
    pub model: String,
    pub status: String,
    pub metrics: AutoencoderMetrics,
}

/// A flow training's end (`dammp train-fm`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct FlowTrained {
    pub model: String,
    pub status: String,
    pub metrics: FlowMetrics,
}

/// How well a trial set's landing distances cover [r_min, r_max].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Coverage {
    pub landing_min_m: f64,
    pub landing_max_m: f64,
    /// Share of [r_min, r_max] between the nearest and the farthest landing.
    pub covered_fraction: f64,
    /// Largest distance interval inside [r_min, r_max] holding no landing, m.
    pub largest_gap_m: f64,
}

/// What a collection holds when it ends (`dammp collect`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct CollectSummary {
    /// The trial set.
    pub trials: String,
    /// Trials stored in it.
    pub stored: usize,
    /// Trials this run added.
    pub added: usize,
    pub successes: usize,
    pub mean_error_m: f64,
    pub backend: Backend,
    pub coverage: Coverage,
}

/// An attempt for which a method produced no throw.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct NoThrow {
    /// The target's index.
    pub index: usize,
    /// 0 for the first attempt, 1 for the second.
    pub attempt: usize,
    /// The target's distance, m.
    pub r: f64,
    pub reason: String,
}

/// What one method scored with one seed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct SeedResult {
    pub method: Method,
    pub seed: u64,
    pub trial_set: String,
    pub targets: usize,
    pub successes: usize,
    /// Executed throws (all attempts).
    pub executed: usize,
    pub second_attempts: usize,
    pub success_rate: f64,
    /// 95 % Wilson interval of `success_rate` (see [`crate::stats`]).
    pub ci95: [f64; 2],
    /// Per target (index order), whether any attempt hit: the outcomes a paired
    /// comparison of two methods on the same targets reads.
    pub target_hits: Vec<bool>,
    /// Mean landing error of each target's last executed attempt (None: none executed).
    pub mean_error_m: Option<f64>,
    /// Median of the same errors.
    pub median_error_m: Option<f64>,
    /// Landing errors of the last attempts split along the target's direction: mean
    /// signed distance error (positive: long) and RMS, and RMS sideways error, m.
    pub radial_error_mean_m: Option<f64>,
    pub radial_error_rms_m: Option<f64>,
    pub lateral_error_rms_m: Option<f64>,
    /// Learned-generator candidates drawn and refused by the safety check, summed over
    /// the executed throws (0 for planned throws).
    pub candidates_drawn: usize,
    pub candidates_refused: usize,
    /// Targets and hits inside and outside the distance range the model's training
    /// trials landed in (None without a trained flow).
    pub inside_range: Option<RangeCount>,
    pub outside_range: Option<RangeCount>,
    /// Attempts for which the method produced no throw, with the reason.
    pub no_throw: Vec<NoThrow>,
    /// Landing error of every target's last executed attempt, m.
    pub last_errors_m: Vec<f64>,
    /// Mean, median and RMS of `last_errors_m` with bootstrap intervals over the targets.
    pub landing_errors: Option<ErrorSummary>,
    /// The same split into (signed distance, sideways) errors, m.
    pub last_polar_errors_m: Vec<[f64; 2]>,
}

/// A row of an evaluation's results: one seed of a method, or the method pooled over
/// its seeds (after its seeds).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(untagged)]
pub enum EvaluationRow {
    Seed(Box<SeedResult>),
    Pooled(MethodRate),
}

/// One method of an evaluation, pooled over its seeds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct MethodRate {
    pub method: Method,
    pub backend: Backend,
    pub successes: usize,
    pub targets: usize,
    pub success_rate: f64,
    pub ci95: [f64; 2],
    pub mean_success_rate: f64,
    pub seeds: Vec<u64>,
}

/// Two methods on the same targets, target by target.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Comparison {
    pub first: Method,
    pub second: Method,
    pub paired: Paired,
}

/// An evaluation's end (`dammp evaluate`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct EvaluationReport {
    pub model: String,
    pub backend: Backend,
    pub drag: Drag,
    pub results: Vec<EvaluationRow>,
    pub comparisons: Vec<Comparison>,
}

/// An offered trial that was not added.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Skipped {
    /// `throw 12` or `trial 3 of SET`.
    pub source: String,
    pub reason: String,
}

/// What an adaptation did (`dammp adapt`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Adapted {
    pub model: String,
    /// The trial set the flow learns from now.
    pub trial_set: String,
    /// Trials added by this run.
    pub added: usize,
    /// Offered trials left out, with the reason for each.
    pub skipped: Vec<Skipped>,
    pub trials: usize,
    /// Fine-tuning epochs run now (a resumed run counts only its own).
    pub epochs_run: usize,
    /// `ready` (fine-tune finished, or nothing to do) or `interrupted`.
    pub status: String,
    pub seconds: f64,
    /// The landing model's leave-one-out figures on the trials now.
    pub landing_model: Option<LandingModelFit>,
    /// Distances the trials landed at (min, max), m.
    pub landing_range_m: (f64, f64),
}

/// A reproduction's end (`dammp reproduce`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ReproduceOutput {
    /// `report.md`'s path.
    pub report: String,
    /// The report directory.
    pub out: String,
    pub computed_steps: usize,
    pub parts: Vec<ReproducePart>,
    pub results: ReproduceResults,
}

/// What one stage of a job reported, by the stage's command.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(tag = "stage", content = "result", rename_all = "kebab-case")]
pub enum StageOutput {
    Plan(Planned),
    TrainAe(AutoencoderTrained),
    Collect(CollectSummary),
    TrainFm(FlowTrained),
    Evaluate(EvaluationReport),
    Adapt(Adapted),
    Reproduce(Box<ReproduceOutput>),
    /// Work done by a Slurm job array (`dammp slurm ... --wait`).
    Slurm(Box<SlurmOutput>),
}

/// What `dammp slurm <plan|collect|evaluate> ...` reports: the array and, with
/// `--wait`, what is stored.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct SlurmOutput {
    /// The first array submitted (or the one followed with `--attach`).
    pub slurm_job_id: String,
    pub tasks: usize,
    /// `plan`, `collect` or `evaluate`, and the dataset, trial set or model it fills.
    pub kind: String,
    pub name: String,
    /// Items (throws, trials, targets) the work has in all.
    pub total: usize,
    /// The batch script (absent when following an array submitted earlier).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub script: Option<String>,
    /// With waiting: every array submitted, items stored and missing, the tasks
    /// submitted a second time and those still incomplete after it.
    #[serde(default)]
    pub job_ids: Vec<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub resubmitted_job_id: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stored: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub missing: Option<usize>,
    #[serde(default)]
    pub resubmitted_tasks: Vec<usize>,
    #[serde(default)]
    pub incomplete_tasks: Vec<usize>,
    /// A completed collection's summary.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub summary: Option<CollectSummary>,
    /// A completed evaluation's report, as `dammp evaluate` gives it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub results: Option<EvaluationReport>,
    /// `dammp slurm reproduce`: the job that trains, evaluates and writes the report
    /// after the array, and (with waiting) its result.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reproduce_job_id: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reproduce: Option<Box<ReproduceOutput>>,
}

impl StageOutput {
    /// Reads the last line a stage's command printed.
    pub fn read(stage: &str, line: &serde_json::Value) -> Result<Self, serde_json::Error> {
        serde_json::from_value(serde_json::json!({"stage": stage, "result": line}))
    }

    /// The stage's name.
    pub fn stage(&self) -> &'static str {
        match self {
            StageOutput::Plan(_) => "plan",
            StageOutput::TrainAe(_) => "train-ae",
            StageOutput::Collect(_) => "collect",
            StageOutput::TrainFm(_) => "train-fm",
            StageOutput::Evaluate(_) => "evaluate",
            StageOutput::Adapt(_) => "adapt",
            StageOutput::Reproduce(_) => "reproduce",
            StageOutput::Slurm(_) => "slurm",
        }
    }
}
