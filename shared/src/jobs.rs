//! The job requests of `POST /api/jobs`: a kind and its parameters, with every default
//! filled in when parsed. The server validates a request and turns it into command
//! lines; the page can build the same requests.

use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::vocab::{Backend, Drag, Method, Preset, EVALUATION_RANGE_M, PLAN_RANGE_M};

/// A job request: `{"kind": "...", "params": {...}}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(tag = "kind", content = "params", rename_all = "kebab-case")]
pub enum JobSpec {
    /// Plan a dataset of throws.
    Plan(PlanParams),
    /// Train a model's autoencoder on a dataset.
    TrainAe(TrainAeParams),
    /// Plan throws, execute them on a backend, store the trials.
    Collect(CollectParams),
    /// Train a model's latent flow on a trial set.
    TrainFm(TrainFmParams),
    /// plan -> train-ae -> collect -> train-fm with one set of names.
    Pipeline(PipelineParams),
    /// `dammp reproduce`: the paper's tables and figures as a report under `reports/`.
    Reproduce(ReproduceParams),
    /// `dammp evaluate`: success rates of throw methods on seeded random targets.
    Evaluate(EvaluateParams),
    /// `dammp adapt`: executed throws join a model's flow trials, the landing model
    /// refits and the flow fine-tunes (an operator's job).
    Adapt(AdaptParams),
}

/// Where a job's work runs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "lowercase")]
pub enum Executor {
    /// Child processes of the server.
    #[default]
    Local,
    /// A Slurm job array (`dammp slurm ... --wait`, followed by the server).
    Slurm,
}

impl Executor {
    pub fn is_local(&self) -> bool {
        *self == Executor::Local
    }
}

impl JobSpec {
    /// Where the job runs and with how many Slurm tasks (plan, collect and evaluate
    /// jobs can run on Slurm; the others run locally).
    pub fn executor(&self) -> (Executor, Option<usize>) {
        match self {
            JobSpec::Plan(p) => (p.executor, p.tasks),
            JobSpec::Collect(p) => (p.executor, p.tasks),
            JobSpec::Evaluate(p) => (p.executor, p.tasks),
            _ => (Executor::Local, None),
        }
    }
}

/// Stored throws one adaptation takes at most.
pub const MAX_ADAPT_THROWS: usize = 1000;

/// Throws or epochs above which a job counts as heavy ([`JobSpec::is_heavy`]).
pub const HEAVY_PLAN_THROWS: usize = 20_000;
pub const HEAVY_EXECUTED_THROWS: usize = 2_000;
pub const HEAVY_ADAPT_EPOCHS: usize = 20_000;

impl JobSpec {
    /// Whether the job holds the machine for a long time: anything at the paper's
    /// preset, planning more than [`HEAVY_PLAN_THROWS`] throws, or executing more than
    /// [`HEAVY_EXECUTED_THROWS`] (collection, or an evaluation's targets x seeds x
    /// attempts). A shared server runs few of them at once.
    pub fn is_heavy(&self) -> bool {
        match self {
            JobSpec::Plan(p) => p.n > HEAVY_PLAN_THROWS,
            JobSpec::TrainAe(p) => p.preset == Preset::Paper,
            JobSpec::TrainFm(p) => p.preset == Preset::Paper,
            JobSpec::Collect(p) => p.n > HEAVY_EXECUTED_THROWS,
            JobSpec::Pipeline(p) => {
                p.preset == Preset::Paper
                    || p.n > HEAVY_PLAN_THROWS
                    || p.collect_n > HEAVY_EXECUTED_THROWS
            }
            JobSpec::Reproduce(p) => p.preset == Preset::Paper,
            JobSpec::Evaluate(p) => {
                let attempts: usize = p.methods.iter().map(|m| m.attempts()).sum();
                p.n * p.seeds.len() * attempts > HEAVY_EXECUTED_THROWS
            }
            JobSpec::Adapt(p) => p.epochs.is_some_and(|e| e > HEAVY_ADAPT_EPOCHS),
        }
    }
}

/// What `dammp evaluate` runs; trials go to `MODEL.eval[.TAG].METHOD.sS`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct EvaluateParams {
    /// Model with a trained flow (needed by `dammp`; names the trial sets).
    pub model: String,
    pub backend: Backend,
    #[serde(default = "default_eval_methods")]
    pub methods: Vec<Method>,
    #[serde(default = "default_drag")]
    pub drag: Drag,
    /// Targets per seed (1..=1000).
    #[serde(default = "default_eval_n")]
    pub n: usize,
    /// 1 to 20 seeds.
    #[serde(default = "default_eval_seeds")]
    pub seeds: Vec<u64>,
    #[serde(default = "default_r_min")]
    pub r_min: f64,
    #[serde(default = "default_r_max")]
    pub r_max: f64,
    /// DA-MMP candidates per target (1..=256).
    #[serde(default = "default_max_samples")]
    pub max_samples: usize,
    #[serde(default)]
    pub tag: Option<String>,
    /// Where the work runs: `local` (the server's own processes, the default) or
    /// `slurm` (a job array of `tasks` tasks on the cluster the server's `SLURM_CONF`
    /// names, each doing its shard on the server's store).
    #[serde(default, skip_serializing_if = "Executor::is_local")]
    pub executor: Executor,
    /// Tasks of the Slurm array (1..=1000; with `"executor": "slurm"` only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tasks: Option<usize>,
}

/// What `dammp adapt` runs: the throws (ids of `POST /api/throws`) and trial sets whose
/// landings the model learns from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct AdaptParams {
    /// Model with a trained flow.
    pub model: String,
    /// Stored throws to learn from (at most 1000).
    #[serde(default)]
    pub throws: Vec<i64>,
    /// A trial set to learn from (collect, evaluate or import).
    #[serde(default)]
    pub trials: Option<String>,
    /// Fine-tuning epochs (1..=100000; default by the flow's preset).
    #[serde(default)]
    pub epochs: Option<usize>,
}

/// What `dammp reproduce` runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct ReproduceParams {
    #[serde(default = "default_preset")]
    pub preset: Preset,
    /// Parts, comma-separated (table1, table2, table3, ablation, scatter,
    /// generalization, efficiency, adaptation); all when absent.
    #[serde(default)]
    pub only: Option<String>,
    #[serde(default)]
    pub flow_epochs: Option<usize>,
    #[serde(default)]
    pub max_train_rows: Option<usize>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct PlanParams {
    pub dataset: String,
    /// Throws to plan (1..=100000).
    pub n: usize,
    #[serde(default)]
    pub seed: u64,
    #[serde(default = "default_plan_r_min")]
    pub r_min: f64,
    #[serde(default = "default_plan_r_max")]
    pub r_max: f64,
    /// Where the work runs: `local` (the server's own processes, the default) or
    /// `slurm` (a job array of `tasks` tasks on the cluster the server's `SLURM_CONF`
    /// names, each doing its shard on the server's store).
    #[serde(default, skip_serializing_if = "Executor::is_local")]
    pub executor: Executor,
    /// Tasks of the Slurm array (1..=1000; with `"executor": "slurm"` only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tasks: Option<usize>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct TrainAeParams {
    pub dataset: String,
    pub model: String,
    #[serde(default = "default_preset")]
    pub preset: Preset,
    #[serde(default)]
    pub seed: u64,
    /// Override of the preset's epoch budget (1..=100000).
    #[serde(default)]
    pub max_epochs: Option<usize>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct CollectParams {
    pub trials: String,
    pub backend: Backend,
    #[serde(default = "default_drag")]
    pub drag: Drag,
    /// Trials to collect (1..=100000).
    pub n: usize,
    #[serde(default = "default_r_min")]
    pub r_min: f64,
    #[serde(default = "default_r_max")]
    pub r_max: f64,
    #[serde(default)]
    pub seed: u64,
    /// Where the work runs: `local` (the server's own processes, the default) or
    /// `slurm` (a job array of `tasks` tasks on the cluster the server's `SLURM_CONF`
    /// names, each doing its shard on the server's store).
    #[serde(default, skip_serializing_if = "Executor::is_local")]
    pub executor: Executor,
    /// Tasks of the Slurm array (1..=1000; with `"executor": "slurm"` only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tasks: Option<usize>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct TrainFmParams {
    pub model: String,
    pub trials: String,
    #[serde(default = "default_preset")]
    pub preset: Preset,
    #[serde(default)]
    pub seed: u64,
    #[serde(default)]
    pub max_epochs: Option<usize>,
}

/// The whole quick pipeline. Names default to `quick`, `quick`, `quick-sim`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct PipelineParams {
    #[serde(default = "default_preset")]
    pub preset: Preset,
    #[serde(default = "default_pipeline_name")]
    pub dataset: String,
    #[serde(default = "default_pipeline_name")]
    pub model: String,
    #[serde(default = "default_pipeline_trials")]
    pub trials: String,
    /// Planned throws for the autoencoder.
    #[serde(default = "default_pipeline_n")]
    pub n: usize,
    /// Executed `sim` trials (drag on) for the flow.
    #[serde(default = "default_collect_n")]
    pub collect_n: usize,
    #[serde(default = "default_pipeline_seed")]
    pub seed: u64,
    #[serde(default)]
    pub ae_max_epochs: Option<usize>,
    #[serde(default)]
    pub fm_max_epochs: Option<usize>,
}

fn default_plan_r_min() -> f64 {
    PLAN_RANGE_M.0
}
fn default_plan_r_max() -> f64 {
    PLAN_RANGE_M.1
}
fn default_r_min() -> f64 {
    EVALUATION_RANGE_M.0
}
fn default_r_max() -> f64 {
    EVALUATION_RANGE_M.1
}
fn default_preset() -> Preset {
    Preset::Quick
}
fn default_drag() -> Drag {
    Drag::EXECUTED
}
fn default_pipeline_name() -> String {
    "quick".into()
}
fn default_pipeline_trials() -> String {
    "quick-sim".into()
}
fn default_pipeline_n() -> usize {
    900
}
fn default_collect_n() -> usize {
    60
}
fn default_pipeline_seed() -> u64 {
    1
}
fn default_eval_methods() -> Vec<Method> {
    vec![Method::Dammp, Method::Planning]
}
fn default_eval_n() -> usize {
    10
}
fn default_eval_seeds() -> Vec<u64> {
    vec![1, 2, 3]
}
fn default_max_samples() -> usize {
    16
}

impl Default for PipelineParams {
    fn default() -> Self {
        serde_json::from_value(Value::Object(Default::default())).expect("all defaults")
    }
}

impl JobSpec {
    pub fn kind(&self) -> &'static str {
        match self {
            JobSpec::Plan(_) => "plan",
            JobSpec::TrainAe(_) => "train-ae",
            JobSpec::Collect(_) => "collect",
            JobSpec::TrainFm(_) => "train-fm",
            JobSpec::Pipeline(_) => "pipeline",
            JobSpec::Reproduce(_) => "reproduce",
            JobSpec::Evaluate(_) => "evaluate",
            JobSpec::Adapt(_) => "adapt",
        }
    }

    /// The parameters as stored (defaults filled in).
    pub fn params(&self) -> Value {
        let full = serde_json::to_value(self).expect("plain data");
        full["params"].clone()
    }

    /// Rebuilds a spec from a stored job.
    pub fn from_stored(kind: &str, params: &Value) -> Result<Self, String> {
        serde_json::from_value(serde_json::json!({"kind": kind, "params": params}))
            .map_err(|e| e.to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(v: serde_json::Value) -> JobSpec {
        serde_json::from_value(v).unwrap()
    }

    #[test]
    fn heavy_jobs_are_the_paper_preset_and_large_sizes() {
        use serde_json::json;
        let heavy = [
            json!({"kind": "reproduce", "params": {"preset": "paper"}}),
            json!({"kind": "train-ae", "params": {"dataset": "d", "model": "m", "preset": "paper"}}),
            json!({"kind": "plan", "params": {"dataset": "d", "n": 20001}}),
            json!({"kind": "collect", "params": {"trials": "t", "backend": "sim", "n": 2001}}),
            json!({"kind": "evaluate", "params": {"model": "m", "backend": "sim", "n": 400,
                "seeds": [1, 2], "methods": ["dammp", "residual"]}}),
            json!({"kind": "adapt", "params": {"model": "m", "trials": "t", "epochs": 20001}}),
        ];
        let light = [
            json!({"kind": "reproduce", "params": {"preset": "quick"}}),
            json!({"kind": "plan", "params": {"dataset": "d", "n": 20000}}),
            json!({"kind": "pipeline", "params": {}}),
            json!({"kind": "evaluate", "params": {"model": "m", "backend": "sim"}}),
            json!({"kind": "adapt", "params": {"model": "m", "throws": [3, 4]}}),
        ];
        for v in heavy {
            assert!(parse(v.clone()).is_heavy(), "{v}");
        }
        for v in light {
            assert!(!parse(v.clone()).is_heavy(), "{v}");
        }
    }
}
