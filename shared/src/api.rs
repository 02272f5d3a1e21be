//! The HTTP API's response bodies: the server serializes these types (and derives its
//! OpenAPI schemas from them with the `openapi` feature), the page deserializes the
//! same types. Parts whose inner shape belongs to the server's configuration (planner
//! settings, planning statistics, job parameters, model metrics) stay JSON objects.
//!
//! Every list or record the server stores and shows as-is (datasets, throw rows, loss
//! epochs, trials, jobs) is one of these types in the server's store too, so the stored
//! record and the answer cannot drift apart.

use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::jobs::JobSpec;
use crate::planning::{PlanStats, ThrowState};
use crate::robot::JointVector;
use crate::scene::SceneConfig;
use crate::training::{AutoencoderMetrics, FlowMetrics};
use crate::vocab::{Aim, Backend, Drag, LandingKind, Method, Selection};

/// A constant derived in floating point (a difference of two configured lengths, say)
/// as the wire shows it: rounded to 12 significant digits, so `0.075 - 0.005` reads
/// `0.07`, not `0.06999999999999999`. Far below any measured quantity's precision;
/// the rules themselves keep the exact value.
pub fn wire_round(x: f64) -> f64 {
    if !x.is_finite() || x == 0.0 {
        return x;
    }
    format!("{x:.11e}").parse().unwrap_or(x)
}

/// `GET /api/health`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct Health {
    /// `ok`.
    pub status: String,
    pub version: String,
    /// Whether POST requests need a bearer token.
    pub token_required: bool,
    /// Target distances a throw accepts, m.
    pub throw_range_m: [f64; 2],
    /// A landing within this distance of the peg is a success, m (rounded as
    /// [`wire_round`] says).
    pub success_radius_m: f64,
}

/// `GET /api/session`: how the server knows its callers, and who this caller is.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct Session {
    pub auth: crate::vocab::AuthMode,
    /// The caller's user name, when its token is known (or when the server has no token).
    pub user: Option<String>,
    pub role: Option<crate::vocab::Role>,
    /// Whether the page must ask for a token before it can read (`users` without a
    /// known token).
    pub token_needed: bool,
}

/// A rigid pose: translation (m) and unit quaternion (x, y, z, w).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct Pose {
    pub translation: [f64; 3],
    pub rotation_xyzw: [f64; 4],
}

/// One arm joint's limits.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct JointInfo {
    pub name: String,
    /// Position limits, rad.
    pub lower: f64,
    pub upper: f64,
    /// Velocity limit, rad/s.
    pub velocity: f64,
    /// Acceleration limit, rad/s².
    pub acceleration: f64,
    /// Effort limit, N m.
    pub effort: f64,
}

/// `GET /api/robot`: the URDF text (for FK in the browser), tool link, base pose and
/// joint limits.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct RobotDescription {
    pub urdf: String,
    pub tcp_link: String,
    pub world_from_base: Pose,
    #[serde(default)]
    pub joints: Vec<JointInfo>,
}

impl RobotDescription {
    /// The robot model with the shared URDF parser.
    pub fn robot(&self) -> Result<crate::Robot, crate::RobotError> {
        let t = self.world_from_base.translation;
        let r = self.world_from_base.rotation_xyzw;
        let rot = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            r[3], r[0], r[1], r[2],
        ));
        let pose =
            nalgebra::Isometry3::from_parts(nalgebra::Translation3::new(t[0], t[1], t[2]), rot);
        crate::Robot::from_urdf_str(&self.urdf, &self.tcp_link, pose)
    }
}

/// `GET /api/scene`: the scene constants.
pub type Scene = SceneConfig;

/// A reproduction report in the data directory.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct ReportEntry {
    pub name: String,
    /// When `report.md` was last written (Unix seconds).
    pub modified_unix_s: u64,
    pub markdown: String,
}

/// `GET /api/reports`, newest first.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct ReportList {
    pub reports: Vec<ReportEntry>,
}

pub use crate::datasets::{DatasetInfo, DatasetSummary};

/// `GET /api/datasets`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct DatasetList {
    pub datasets: Vec<DatasetInfo>,
}

/// A dataset throw without its parameter vector.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct ThrowSummary {
    pub index: usize,
    pub target: [f64; 2],
    /// Target distance from the base axis (m).
    pub r: f64,
    /// L: control steps up to release.
    pub steps: usize,
    /// Whether it passed the stability filter.
    pub stable: bool,
}

/// `GET /api/datasets/{name}/throws`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct ThrowPage {
    /// Throws that match the filter.
    pub total: usize,
    pub offset: usize,
    pub limit: usize,
    pub throws: Vec<ThrowSummary>,
}

/// A joint trajectory at the control rate (`q`, `qd` one row per step).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct Trajectory {
    pub rate_hz: f64,
    pub release_step: usize,
    #[cfg_attr(feature = "openapi", schema(value_type = Vec<Vec<f64>>))]
    pub q: Vec<JointVector>,
    #[cfg_attr(feature = "openapi", schema(value_type = Vec<Vec<f64>>))]
    pub qd: Vec<JointVector>,
}

impl Trajectory {
    pub fn duration_s(&self) -> f64 {
        self.q.len().saturating_sub(1) as f64 / self.rate_hz.max(1.0)
    }
}

/// The ring's state at the moment it leaves the gripper (world frame).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct ReleaseState {
    pub position_m: [f64; 3],
    pub velocity_m_per_s: [f64; 3],
    pub angular_velocity_rad_per_s: [f64; 3],
    /// Seconds after the start of the trajectory.
    pub time_s: f64,
}

/// `GET /api/datasets/{name}/throws/{index}`: one throw, its parameters and the motion
/// they evaluate to (with the settle-and-brake tail).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct DatasetThrow {
    pub index: usize,
    pub target: [f64; 2],
    pub r: f64,
    pub steps: usize,
    pub stable: bool,
    /// The 193 VMP parameters.
    pub params: Vec<f64>,
    /// The sampled throw state (ring release state, q and q̇ at release).
    pub throw_state: ThrowState,
    /// Planning statistics (timings, samples, rejections by reason).
    pub stats: PlanStats,
    pub planned_release: ReleaseState,
    pub trajectory: Trajectory,
}

/// A model's flow.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct FlowSummary {
    /// The trial set it learned from.
    pub trials: String,
    /// `training` or `ready`.
    pub status: String,
    pub metrics: Option<FlowMetrics>,
    pub seed: u64,
    /// Its settings (`GET /api/models/{name}` only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(value_type = Object))]
    pub config: Option<Value>,
    /// Distances its trials landed at (min, max, m): where DA-MMP has learned; outside
    /// this band it extrapolates.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub landing_range_m: Option<[f64; 2]>,
    /// Adaptations it finished (`dammp adapt`, `POST /api/models/{name}/adapt`).
    #[serde(default)]
    pub adaptations: usize,
}

/// The body of `POST /api/models/{name}/adapt`: the throws (ids of `POST /api/throws`)
/// and trial sets whose measured landings the model learns from.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct AdaptRequest {
    /// Stored throws to learn from (at most 1000).
    #[serde(default)]
    pub throws: Vec<i64>,
    /// A trial set to learn from (collect, evaluate or import).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trials: Option<String>,
    /// Fine-tuning epochs (default by the flow's preset).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub epochs: Option<usize>,
}

/// A model (autoencoder) with its flow.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct ModelSummary {
    pub name: String,
    pub created_at: String,
    /// The dataset it was trained on.
    pub dataset: String,
    pub seed: u64,
    /// `training` or `ready`.
    pub status: String,
    pub metrics: Option<AutoencoderMetrics>,
    pub flow: Option<FlowSummary>,
    /// Its settings (`GET /api/models/{name}` only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(value_type = Object))]
    pub config: Option<Value>,
}

/// `GET /api/models`, newest first.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct ModelList {
    pub models: Vec<ModelSummary>,
}

/// One epoch of a loss curve.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct EpochRow {
    pub epoch: usize,
    pub train_loss: f64,
    pub val_loss: Option<f64>,
    pub seconds: f64,
}

/// `GET /api/models/{name}/loss`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct LossCurve {
    /// `ae` or `fm`.
    pub stage: String,
    pub epochs: Vec<EpochRow>,
}

/// `GET /api/models/{name}/latents`: a dataset's latent codes (or a trial set's, with
/// `?trials=SET`) projected to 2-D along the model's dataset axes (flat arrays of
/// equal length).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct Latents {
    pub model: String,
    pub dataset: String,
    pub count: usize,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    /// Each throw's target distance, m.
    pub r: Vec<f64>,
    /// Each throw's index in the dataset.
    pub index: Vec<i64>,
    /// Each throw's L, the control steps up to release (empty in projections cached
    /// before it was recorded).
    pub steps: Vec<f64>,
    /// With `?trials=SET`: the trial set whose executed motions these codes are (then
    /// `index` holds trial indices, `r` the landing distances).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trials: Option<String>,
    /// With `?trials=SET`: whether each trial hit its target.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub success: Vec<bool>,
    /// The projection (mean and two principal axes).
    pub projection: LatentProjection,
}

/// A projection of latent codes to 2-D: their mean and two leading principal axes.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct LatentProjection {
    pub mean: Vec<f64>,
    /// Unit directions, the larger variance first.
    pub axes: [Vec<f64>; 2],
    /// Variance along each axis.
    pub variance: [f64; 2],
}

impl LatentProjection {
    /// The code's coordinates along the two axes.
    pub fn project(&self, code: &[f64]) -> [f64; 2] {
        let dot = |a: &[f64]| -> f64 {
            code.iter()
                .zip(&self.mean)
                .zip(a)
                .map(|((v, m), w)| (v - m) * w)
                .sum()
        };
        [dot(&self.axes[0]), dot(&self.axes[1])]
    }
}

/// `GET /api/models/{name}/samples`: flow samples for a target, projected like the
/// model's latents.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct Samples {
    pub count: usize,
    pub r: f64,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    /// Each sample's landing distance (m) as the flow's landing model predicts it for
    /// the decoded motion; null where the model has no landing model or the release
    /// never comes down.
    pub predicted_r: Vec<Option<f64>>,
}

/// Lifecycle of a job.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "lowercase")]
pub enum JobStatus {
    #[default]
    Queued,
    Running,
    Done,
    Failed,
    Cancelled,
    /// It was running when the server stopped; what it had committed is kept.
    Interrupted,
}

impl JobStatus {
    pub const ALL: [JobStatus; 6] = [
        JobStatus::Queued,
        JobStatus::Running,
        JobStatus::Done,
        JobStatus::Failed,
        JobStatus::Cancelled,
        JobStatus::Interrupted,
    ];

    pub fn as_str(self) -> &'static str {
        match self {
            JobStatus::Queued => "queued",
            JobStatus::Running => "running",
            JobStatus::Done => "done",
            JobStatus::Failed => "failed",
            JobStatus::Cancelled => "cancelled",
            JobStatus::Interrupted => "interrupted",
        }
    }

    /// The status of a name, if it is one.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.as_str() == name)
    }

    /// Whether the job will not change any more by itself.
    pub fn is_final(self) -> bool {
        !matches!(self, JobStatus::Queued | JobStatus::Running)
    }
}

/// How far a job has come, as far as known.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct JobProgress {
    /// The running stage's name.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stage: Option<String>,
    /// The stage's place among the job's stages (from 1) and their count.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub step: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub steps: Option<usize>,
    /// Units the stage has done (throws, epochs) and their total, when known.
    pub done: u64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub total: Option<u64>,
    /// Fraction of the whole job done, 0-1.
    pub fraction: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub message: Option<String>,
    /// A job run by Slurm (`"executor": "slurm"`): its array and the tasks' states.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub slurm: Option<crate::events::SlurmArray>,
}

impl JobProgress {
    /// Seconds left at the rate seen since `first` (a moment `(t_s, fraction)` of this
    /// job's progress seen earlier, `now_s` on the same clock); None before any
    /// progress was made since.
    pub fn eta_s(&self, first: (f64, f64), now_s: f64) -> Option<f64> {
        let gained = self.fraction - first.1;
        let elapsed = now_s - first.0;
        (gained > 1e-6 && elapsed > 0.0 && self.fraction < 1.0)
            .then(|| elapsed / gained * (1.0 - self.fraction).max(0.0))
    }
}

/// One training epoch of a job's stage.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct LossPoint {
    /// What was trained (`autoencoder`, `flow`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stage: Option<String>,
    pub epoch: u64,
    pub train_loss: f64,
    #[serde(default)]
    pub val_loss: Option<f64>,
}

/// A job: its kind and parameters, status, last progress, loss history, error, result
/// and times (`POST /api/jobs`, `GET /api/jobs/{id}`, the `job` events).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Job {
    pub id: i64,
    /// What it runs, as submitted with the defaults filled in: `kind` (`plan`,
    /// `train-ae`, `collect`, `train-fm`, `pipeline`, `reproduce`, `evaluate` or
    /// `adapt`) and its `params`.
    #[serde(flatten)]
    pub spec: JobSpec,
    #[serde(default)]
    pub status: JobStatus,
    #[serde(default)]
    pub progress: JobProgress,
    /// Training epochs of its stages, thinned to at most a few thousand points.
    #[serde(default)]
    pub losses: Vec<LossPoint>,
    #[serde(default)]
    pub error: Option<String>,
    /// What each stage reported when the job is done: `[{"stage": "plan", "result":
    /// {...}}, ...]`.
    #[serde(default)]
    pub result: Option<Vec<crate::outputs::StageOutput>>,
    #[serde(default)]
    pub created_at: String,
    #[serde(default)]
    pub started_at: Option<String>,
    #[serde(default)]
    pub finished_at: Option<String>,
    /// Who started it: a user of the token file, `admin` for the server's one token,
    /// `local` on a server without tokens, `server` for its own bootstrap job.
    #[serde(default)]
    pub owner: Option<String>,
    /// Whether it counts as heavy for the quotas (the paper's preset, large sizes).
    #[serde(default)]
    pub heavy: bool,
}

/// `GET /api/jobs`, newest first.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct JobList {
    pub jobs: Vec<Job>,
}

/// A throw the server ran (`POST /api/throws`), without its bulky detail.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct TrialSummary {
    pub id: i64,
    pub created_at: String,
    pub method: Method,
    pub backend: Backend,
    pub drag: Drag,
    pub seed: u64,
    pub model: Option<String>,
    pub target: [f64; 2],
    /// Target distance from the base axis, m.
    #[serde(default)]
    pub r: f64,
    pub landing: [f64; 2],
    pub error_m: f64,
    pub success: bool,
    /// Learned-generator candidates refused before the executed one.
    #[serde(alias = "resamples")]
    pub candidates_refused: usize,
    /// Every executed attempt, in order.
    pub attempts: Vec<Attempt>,
    /// A landing measured outside the program (camera), when one was imported.
    pub measured_landing: Option<[f64; 2]>,
    /// The measured landing's standard uncertainty, m, when a camera's detection gave
    /// it (`POST /api/trials/{id}/landing/frames`).
    #[serde(default)]
    pub measured_sigma_m: Option<f64>,
    /// Who threw it (the caller's user name; `local` without tokens).
    #[serde(default)]
    pub made_by: Option<String>,
}

/// The detail of a trial the server stores beside its summary.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct TrialDetail {
    /// The motion as planned (full precision) and as executed (rounded to 1e-6).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub planned: Option<Trajectory>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub executed: Option<Trajectory>,
    /// Ring centre positions after release, m.
    #[serde(default)]
    pub flight_path: Vec<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub release: Option<ReleaseState>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub planned_release: Option<ReleaseState>,
    /// How the landing was found.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub landing_kind: Option<LandingKind>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_tracking_error_rad: Option<f64>,
    /// The safety check's reasons for every refused candidate.
    #[serde(default)]
    pub refusals: Vec<String>,
    /// The generator's figures of a DA-MMP throw; null for planned throws.
    #[serde(default)]
    pub generator: Option<GeneratorReport>,
}

/// One executed attempt of a trial (motion planning's second attempt is the second).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct Attempt {
    /// Where this attempt aimed (the target, or the residual correction's shifted aim).
    pub aim: [f64; 2],
    pub landing: [f64; 2],
    pub error_m: f64,
    pub success: bool,
    /// How the landing was found; absent in attempts stored without it.
    pub landing_kind: Option<LandingKind>,
    /// Seed of the backend's noise for this attempt (the throw's seed + the attempt).
    pub backend_seed: u64,
}

/// What DA-MMP's generator did for one throw.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct GeneratorReport {
    /// Candidates drawn from the flow.
    #[serde(alias = "drawn")]
    pub candidates_drawn: usize,
    /// Candidates refused (safety check or undecodable) before the executed one.
    #[serde(alias = "refused")]
    pub candidates_refused: usize,
    /// Joint-1 turn applied to the executed candidate, rad.
    pub turn_rad: f64,
    /// The landing model's prediction for the executed candidate, when there is one.
    pub predicted_landing: Option<[f64; 2]>,
    pub aim: Aim,
    pub selection: Selection,
}

/// `GET /api/trials/{id}` and the answer of `POST /api/throws`: summary and detail.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct Trial {
    #[serde(flatten)]
    pub summary: TrialSummary,
    #[serde(flatten)]
    pub detail: TrialDetail,
}

/// `GET /api/trials`, newest first.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct TrialPage {
    pub total: usize,
    pub offset: usize,
    pub limit: usize,
    pub trials: Vec<TrialSummary>,
}

/// `POST /api/trials/{id}/landing`: the summary with the measured landing's figures.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct MeasuredTrial {
    #[serde(flatten)]
    pub summary: TrialSummary,
    /// Horizontal distance measured landing -> target, m.
    pub measured_error_m: f64,
    pub measured_success: bool,
}

/// The body of `POST /api/throws`: the target as `r` (+ `angle_deg`) or as `x`, `y`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct ThrowRequest {
    /// Target distance from the base axis (m), with `angle_deg`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub r: Option<f64>,
    /// Target angle about the base axis (degrees, default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle_deg: Option<f64>,
    /// Target world x (m), with `y`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub x: Option<f64>,
    /// Target world y (m), with `x`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub y: Option<f64>,
    pub method: Method,
    pub backend: Backend,
    /// Air drag, `on` (default, an evaluation throw) or `off`. `reality` always has its
    /// air.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drag: Option<Drag>,
    #[serde(default)]
    pub seed: u64,
    /// Model with a trained flow (DA-MMP; default the newest one).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<String>,
}

impl ThrowRequest {
    /// A throw at the world point `xy` with the default drag and model.
    pub fn at(xy: [f64; 2], method: Method, backend: Backend, seed: u64) -> Self {
        Self {
            r: None,
            angle_deg: None,
            x: Some(xy[0]),
            y: Some(xy[1]),
            method,
            backend,
            drag: None,
            seed,
            model: None,
        }
    }
}

/// The body of `POST /api/execute`: an uploaded throw document to execute.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct ExecuteRequest {
    /// A `dammp.joint_trajectory.v1` document.
    pub trajectory: crate::exchange::ExportedThrow,
    pub backend: Backend,
    /// Air drag, `on` (default) or `off`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drag: Option<Drag>,
    #[serde(default)]
    pub seed: u64,
}

/// The body of `POST /api/trials/{id}/landing`: a landing measured outside the program
/// (a camera over a real arm's throw).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct LandingRequest {
    /// World x of the landing (m).
    pub x: f64,
    /// World y of the landing (m).
    pub y: f64,
}

/// `POST /api/execute`: where an uploaded motion landed (nothing stored).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ExecutionResult {
    pub landing: [f64; 2],
    pub target: [f64; 2],
    pub error_m: f64,
    pub success: bool,
    pub backend: Backend,
    pub seed: u64,
    pub drag: Drag,
    pub landing_kind: LandingKind,
    /// Time from release to the landing (s).
    pub flight_time_s: f64,
    pub release: ReleaseState,
    pub max_tracking_error_rad: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_trial_reads_its_summary_and_detail_from_one_object() {
        let body = r#"{"id":4,"created_at":"t","method":"dammp","backend":"sim","drag":"on","seed":1,
          "model":null,"target":[1.8,0],"r":1.8,"landing":[1.79,0.01],"error_m":0.014,"success":true,
          "candidates_refused":0,"attempts":[],"measured_landing":null,
          "planned":{"rate_hz":240.0,"release_step":1,"q":[[0,0,0,0,0,0],[0,0,0,0,0,0.1],[0,0,0,0,0,0.2]],"qd":[[0,0,0,0,0,0],[0,0,0,0,0,1],[0,0,0,0,0,1]]},
          "flight_path":[[0,0,1],[1,0,0.5]],"release":{"position_m":[0,0,1],"velocity_m_per_s":[3,0,0],"angular_velocity_rad_per_s":[0,0,0],"time_s":0.5},
          "landing_kind":"peg_plane"}"#;
        let t: Trial = serde_json::from_str(body).unwrap();
        assert_eq!(t.summary.id, 4);
        assert!(t.summary.success);
        let p = t.detail.planned.as_ref().unwrap();
        assert!((p.duration_s() - 2.0 / 240.0).abs() < 1e-12);
        assert_eq!(t.detail.flight_path.len(), 2);
        // Serialized again, it is one flat object with both parts' keys.
        let v = serde_json::to_value(&t).unwrap();
        assert_eq!(v["id"], 4);
        assert_eq!(v["landing_kind"], "peg_plane");
        assert_eq!(t.detail.landing_kind, Some(LandingKind::PegPlane));
        assert!(v.get("summary").is_none() && v.get("detail").is_none());
    }

    #[test]
    fn a_throw_request_at_a_point_sends_only_what_it_sets() {
        let r = ThrowRequest::at([1.5, 0.2], Method::Dammp, Backend::Sim, 3);
        let v = serde_json::to_value(&r).unwrap();
        assert_eq!(v["x"], 1.5);
        assert_eq!(v["backend"], "sim");
        assert_eq!(v["method"], "dammp");
        assert!(v.get("model").is_none() && v.get("r").is_none());
        let back: ThrowRequest = serde_json::from_value(v).unwrap();
        assert_eq!(back, r);
        assert!(serde_json::from_str::<ThrowRequest>(
            r#"{"x":1,"y":0,"method":"dammp","backend":"sim","speed":3}"#
        )
        .is_err());
    }

    #[test]
    fn job_statuses_keep_their_names() {
        for s in JobStatus::ALL {
            assert_eq!(JobStatus::from_name(s.as_str()), Some(s));
            let v = serde_json::to_value(s).unwrap();
            assert_eq!(v, s.as_str());
        }
        assert_eq!(JobStatus::from_name("paused"), None);
        assert!(JobStatus::Done.is_final() && !JobStatus::Running.is_final());
    }

    #[test]
    fn optional_model_config_is_left_out_of_lists() {
        let m = ModelSummary {
            name: "m".into(),
            ..Default::default()
        };
        let v = serde_json::to_value(&m).unwrap();
        assert!(v.get("config").is_none());
        assert!(v.get("flow").unwrap().is_null());
    }
}

#[cfg(test)]
mod wire_tests {
    use super::wire_round;

    #[test]
    fn derived_constants_read_as_written_and_keep_twelve_digits() {
        assert_eq!(wire_round(0.075 - 0.005), 0.07);
        assert_eq!(
            serde_json::to_string(&wire_round(0.075 - 0.005)).unwrap(),
            "0.07"
        );
        assert_eq!(wire_round(1.0 / 3.0), 0.333333333333);
        assert_eq!(wire_round(-2.5e-7), -2.5e-7);
        assert_eq!(wire_round(0.0), 0.0);
        assert!(wire_round(f64::NAN).is_nan());
    }
}
