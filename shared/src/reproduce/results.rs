//! `results.json` of a reproduction: every number of the report with the stored trial
//! sets, models and datasets it comes from, one type per part. The report, the figures
//! and a job's result read these types; a part computed by an earlier run stays in the
//! file until the part runs again.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::preset::ReproducePreset;
use crate::stats::{ErrorSummary, Rate};
use crate::training::LandingModelFit;
use crate::vocab::{Drag, Method, Preset, ReproducePart};

/// Everything one report shows.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct ReproduceResults {
    /// `quick` or `paper`.
    pub preset: String,
    /// The preset's sizes, seeds and schedules.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub settings: Option<ReproducePreset>,
    /// The command line that makes the report.
    pub command: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hardware: Option<Hardware>,
    /// What the preset's numbers mean beside the paper's.
    pub notes: Vec<String>,
    /// Version of the `reality` stand-in's configuration.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reality_version: Option<u32>,
    /// Held-out throws of Tables II and III.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub heldout_rows: Option<usize>,
    /// When each part was last computed, by part name.
    pub parts: BTreeMap<String, PartRun>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub table1: Option<Table1>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub table2: Option<Vec<Table2Row>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub table3: Option<Vec<Table3Row>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub scatter: Option<Scatter>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub generalization: Option<Generalization>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub efficiency: Option<Efficiency>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub adaptation: Option<Adaptation>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ablation: Option<Ablation>,
    /// Steps this run computed (in the command's output, not in the file).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub computed_steps: Option<usize>,
}

/// Reads a field of `v`, or `None` when it is missing or does not read as `T`.
fn field<T: serde::de::DeserializeOwned>(v: &Value, key: &str) -> Option<T> {
    v.get(key)
        .filter(|x| !x.is_null())
        .and_then(|x| serde_json::from_value(x.clone()).ok())
}

impl ReproduceResults {
    /// The results in `v` part by part: a part written by an older version that no
    /// longer reads is left out (and recomputed by the next run of that part), the
    /// others are kept.
    pub fn from_value_lenient(v: &Value) -> Self {
        Self {
            preset: field(v, "preset").unwrap_or_default(),
            settings: field(v, "settings"),
            command: field(v, "command").unwrap_or_default(),
            hardware: field(v, "hardware"),
            notes: field(v, "notes").unwrap_or_default(),
            reality_version: field(v, "reality_version"),
            heldout_rows: field(v, "heldout_rows"),
            parts: field(v, "parts").unwrap_or_default(),
            table1: field(v, "table1"),
            table2: field(v, "table2"),
            table3: field(v, "table3"),
            scatter: field(v, "scatter"),
            generalization: field(v, "generalization"),
            efficiency: field(v, "efficiency"),
            adaptation: field(v, "adaptation"),
            ablation: field(v, "ablation"),
            computed_steps: field(v, "computed_steps"),
        }
    }

    /// Whether a part's figures are in the results.
    pub fn has(&self, part: ReproducePart) -> bool {
        match part {
            ReproducePart::Table1 => self.table1.is_some(),
            ReproducePart::Table2 => self.table2.is_some(),
            ReproducePart::Table3 => self.table3.is_some(),
            ReproducePart::Scatter => self.scatter.is_some(),
            ReproducePart::Generalization => self.generalization.is_some(),
            ReproducePart::Efficiency => self.efficiency.is_some(),
            ReproducePart::Adaptation => self.adaptation.is_some(),
            ReproducePart::Ablation => self.ablation.is_some(),
        }
    }
}

/// The machine a report was computed on.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Hardware {
    pub cores: usize,
    pub description: String,
}

/// When a part was last computed and how long it took.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct PartRun {
    /// UTC, `YYYY-MM-DDTHH:MM:SSZ`.
    pub computed_at: String,
    pub seconds: f64,
}

/// Targets and successes of one part of an evaluation.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct RangeCount {
    pub targets: usize,
    pub successes: usize,
}

/// One seed of a method's evaluation.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct SeedSummary {
    pub seed: u64,
    pub trial_set: String,
    pub successes: usize,
    pub targets: usize,
    pub success_rate: f64,
    pub ci95: [f64; 2],
    /// Executed throws (all attempts).
    pub executed: usize,
    pub second_attempts: usize,
    /// Attempts for which the method produced no throw.
    pub no_throw: usize,
}

/// A method's evaluation over its seeds: the pooled count with its Wilson interval,
/// every target's outcome (for paired comparisons) and the landing errors of every
/// target's last attempt pooled over the seeds.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct MethodSummary {
    pub mean_success_rate: f64,
    pub successes: usize,
    pub targets: usize,
    pub ci95: [f64; 2],
    /// Per target, seed after seed, whether any attempt hit.
    pub target_hits: Vec<bool>,
    pub landing_errors: Option<ErrorSummary>,
    pub mean_error_m: Option<f64>,
    pub median_error_m: Option<f64>,
    /// Signed distance error (positive: long) and sideways error of the last attempts.
    pub radial_error_mean_m: Option<f64>,
    pub radial_error_rms_m: Option<f64>,
    pub lateral_error_rms_m: Option<f64>,
    /// Learned-generator candidates drawn and refused by the safety check.
    pub candidates_drawn: usize,
    pub candidates_refused: usize,
    /// Targets inside and outside the distances the model's trials landed at.
    pub inside_range: Option<RangeCount>,
    pub outside_range: Option<RangeCount>,
    pub per_seed: Vec<SeedSummary>,
    /// The model evaluated (where a part evaluates several).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<String>,
}

impl MethodSummary {
    /// The pooled success count with its interval.
    pub fn rate(&self) -> Rate {
        Rate::new(self.successes, self.targets)
    }
}

/// Table I: both backends.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Table1 {
    pub sim: Table1Backend,
    pub reality: Table1Backend,
}

/// Table I on one backend.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Table1Backend {
    /// The DA-MMP model.
    pub model: String,
    /// The trial set its flow learned from.
    pub trials: String,
    pub drag: Drag,
    pub targets_per_seed: usize,
    pub seeds: Vec<u64>,
    pub methods: Table1Methods,
    /// The `reality` stand-in's calibration figures (`reality` only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub calibration: Option<RealityCalibration>,
    /// The same rows on each of the preset's seed sets (none: only `seeds`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub seed_sets: Vec<Table1SeedSet>,
}

/// Table I's rows on one set of seeds.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Table1SeedSet {
    pub seeds: Vec<u64>,
    pub methods: Table1Methods,
}

/// Table I's rows.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Table1Methods {
    pub planning: MethodSummary,
    pub planning2: MethodSummary,
    pub residual: MethodSummary,
    pub dammp: MethodSummary,
    /// DA-MMP with the paper's generator (first safe sample, the paper's step).
    pub dammp_paper: MethodSummary,
}

/// A row of Table I: a method, or DA-MMP with the paper's generator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Table1Row {
    Method(Method),
    PaperGenerator,
}

impl Table1Row {
    /// Every row, in the table's order.
    pub const ALL: [Table1Row; 5] = [
        Table1Row::Method(Method::Planning),
        Table1Row::Method(Method::Planning2),
        Table1Row::Method(Method::Residual),
        Table1Row::Method(Method::Dammp),
        Table1Row::PaperGenerator,
    ];

    /// The row's key in `results.json`.
    pub fn key(self) -> &'static str {
        match self {
            Table1Row::Method(m) => m.name(),
            Table1Row::PaperGenerator => "dammp_paper",
        }
    }
}

impl Table1Methods {
    pub fn get(&self, row: Table1Row) -> &MethodSummary {
        match row {
            Table1Row::Method(Method::Planning) => &self.planning,
            Table1Row::Method(Method::Planning2) => &self.planning2,
            Table1Row::Method(Method::Residual) => &self.residual,
            Table1Row::Method(Method::Dammp) => &self.dammp,
            Table1Row::PaperGenerator => &self.dammp_paper,
        }
    }
}

/// An accepted interval.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Interval {
    pub min: f64,
    pub max: f64,
}

impl Interval {
    pub fn contains(&self, v: f64) -> bool {
        (self.min..=self.max).contains(&v)
    }
}

/// The `reality` stand-in's calibration targets, m.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct CalibrationRanges {
    pub bias_m: Interval,
    pub plan_spread_m: Interval,
    pub repeat_spread_m: Interval,
}

/// The `reality` stand-in's calibration figures (`dammp calibrate-reality`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct RealityCalibration {
    pub version: u32,
    pub bias_m: f64,
    pub plan_spread_m: f64,
    pub repeat_spread_m: f64,
    /// Target distance of the plans, m.
    pub r_m: f64,
    /// Plans in all, over every plan seed.
    pub plans: usize,
    /// Executions of each plan seed's first plan.
    pub repeats: usize,
    /// The plan seeds (empty in reports made before there were several: seed 1).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub plan_seeds: Vec<u64>,
    pub ranges: CalibrationRanges,
}

/// A Table II / III row left out by `--max-train-rows`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct NotRun {
    pub rows: usize,
    pub status: String,
}

/// An autoencoder of Table II with its held-out reconstruction figures.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct AeRow {
    pub rows: usize,
    pub model: String,
    pub dataset: String,
    pub heldout: String,
    /// `vmp` or `waypoints`.
    pub parameterization: String,
    pub hidden: Option<Vec<usize>>,
    pub latent_dim: Option<usize>,
    pub rmse_normalized: f64,
    pub lre_percent: f64,
    pub mssd_reconstructed: Option<f64>,
    pub mssd_dataset: Option<f64>,
    /// MSSD of each reconstructed held-out path (Table III's paired count reads it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mssd_reconstructed_per_throw: Option<Vec<f64>>,
    pub epochs: Option<usize>,
    pub best_epoch: Option<usize>,
    pub training_seconds: Option<f64>,
}

/// A row of Table II.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(untagged)]
pub enum Table2Row {
    NotRun(NotRun),
    Trained(Box<AeRow>),
}

/// Held-out throws whose RBF reconstruction is smoother than the waypoint one.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Smoother {
    pub smoother: usize,
    pub throws: usize,
}

/// Table III at one size: the RBF (VMP) and waypoint autoencoders side by side.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Table3Compared {
    pub rows: usize,
    pub rbf_model: String,
    pub waypoint_model: String,
    pub rbf_mssd: Option<f64>,
    pub waypoint_mssd: Option<f64>,
    pub heldout_rbf_mssd: Option<f64>,
    pub heldout_waypoint_mssd: Option<f64>,
    pub rbf_rmse_normalized: f64,
    pub waypoint_rmse_normalized: f64,
    pub rbf_smoother_throws: Option<Smoother>,
}

/// A row of Table III.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(untagged)]
pub enum Table3Row {
    NotRun(NotRun),
    Compared(Table3Compared),
}

/// The landing scatter of motion-planning throws to one target.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Scatter {
    pub success_radius_m: f64,
    /// Target distance, m.
    pub r: f64,
    pub sim: ScatterBackend,
    pub reality: ScatterBackend,
}

/// The scatter on one backend.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ScatterBackend {
    pub trial_set: String,
    pub landings: Vec<[f64; 2]>,
    pub mean: [f64; 2],
    /// Distance of the mean landing minus the target's, m.
    pub bias_m: f64,
    /// RMS distance of the landings from their mean, m.
    pub spread_m: f64,
    pub successes: usize,
    pub success: Rate,
}

/// DA-MMP at one distance outside the trials' band, on both backends.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct GeneralizationAt {
    pub r: f64,
    pub sim: MethodSummary,
    pub reality: MethodSummary,
}

/// The generalization study: the first distance at the top level (where earlier
/// reports kept it) and every distance in `distances`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Generalization {
    #[serde(flatten)]
    pub first: GeneralizationAt,
    pub distances: Vec<GeneralizationAt>,
}

/// A band of target distances of the efficiency study.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct BandRange {
    /// `in`, `below` or `above`.
    pub band: String,
    pub r: [f64; 2],
}

/// The sample-efficiency study: DA-MMP vs the number of executed trials.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Efficiency {
    pub sizes: Vec<usize>,
    pub seeds: Vec<u64>,
    pub targets_per_band_and_seed: usize,
    pub bands: Vec<BandRange>,
    pub flow_schedule: Preset,
    pub flow_epochs: Option<usize>,
    pub sim: EfficiencyBackend,
    pub reality: EfficiencyBackend,
}

/// The efficiency study on one backend.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct EfficiencyBackend {
    /// The autoencoder every flow of the study copies.
    pub autoencoder: String,
    pub rows: Vec<EfficiencyRow>,
}

/// DA-MMP after one number of trials, per band.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct EfficiencyRow {
    pub trials: usize,
    /// The trials' band.
    #[serde(rename = "in")]
    pub inside: MethodSummary,
    pub below: MethodSummary,
    pub above: MethodSummary,
    /// Below and above together.
    pub outside: MethodSummary,
}

impl EfficiencyRow {
    /// The summary of a band by its name (`in`, `below`, `above`, `outside`).
    pub fn band(&self, name: &str) -> Option<&MethodSummary> {
        match name {
            "in" => Some(&self.inside),
            "below" => Some(&self.below),
            "above" => Some(&self.above),
            "outside" => Some(&self.outside),
            _ => None,
        }
    }
}

/// Learning from throws on both backends.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Adaptation {
    /// DA-MMP throws the model learns from.
    pub throws: usize,
    /// Seed of their targets.
    pub seed: u64,
    /// Distances of their targets, m.
    pub r: [f64; 2],
    pub sim: AdaptationBackend,
    pub reality: AdaptationBackend,
}

/// Learning from throws on one backend.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct AdaptationBackend {
    pub model: String,
    pub adapted_model: String,
    /// The trial set of the throws it learned from.
    pub throws: String,
    pub throws_hit: usize,
    pub throws_made: usize,
    /// Trials the adapted flow learned from.
    pub trials: usize,
    pub trial_set: String,
    pub landing_range_m: [f64; 2],
    pub landing_model: Option<LandingModelFit>,
    pub rows: Vec<AdaptationRow>,
}

/// DA-MMP before and after learning, on one set of targets.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct AdaptationRow {
    /// The targets, e.g. `1.2 m` or `1.5-2.0 m`.
    pub targets: String,
    pub before: MethodSummary,
    pub after: MethodSummary,
}

/// One flow's unconditional samples, scored.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct SampleScore {
    pub samples: usize,
    /// Vectors that form a valid VMP vector (finite, a usable length L).
    pub valid: usize,
    /// Motions that pass the safety check.
    pub safe: usize,
    pub safe_fraction: f64,
    /// `safe` of `samples` with its 95 % Wilson interval.
    pub safe_rate: Rate,
    /// Mean MSSD over the valid samples.
    pub mssd_mean: Option<f64>,
    /// The first refusal reasons (at most 5).
    pub refusals: Vec<String>,
}

/// The ablation: a flow on raw parameters against the flow in the latent space.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Ablation {
    pub model: String,
    pub trials: String,
    pub raw: SampleScore,
    pub latent: SampleScore,
    /// The samples, relative to the data directory.
    pub samples_file: String,
}
