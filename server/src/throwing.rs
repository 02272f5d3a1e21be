//! One throw at a target by a method, checked and executed on a backend: the service
//! behind `POST /api/throws`.
//!
//! Methods:
//! - `dammp`: the model's generator ([`crate::generator`], default choices): sample
//!   candidates from the flow for the target, decode, turn joint 1 onto the target,
//!   execute the best-predicted candidate that passes the safety check.
//! - `planning`: the motion-planning baseline: plan for the target, execute.
//! - `planning2`: the baseline with two attempts: after a miss, plan a second throw for
//!   the same target (the planner's next random draws) and execute it.
//! - `residual`: residual correction: plan and execute; after a miss, plan a second
//!   throw for `target - (landing - target)` and execute it. Success is judged on the
//!   second landing against the real target.
//!
//! Every motion passes [`crate::safety::check_trajectory`] (limits, collisions, finite
//! numbers) right before it is executed, whatever produced it; a failing one is refused
//! with the reason and nothing is executed.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde_json::{json, Value};

use crate::app::{AppError, ErrorKind};
use crate::cli::throw_support::{backend, load_generator, planner_parts, sample_safe_throw};
use crate::config::Setup;
use crate::generator::{Generator, GeneratorConfig};
use crate::planning::{with_tail, CollisionModel, PipelineConfig, Planner};
use crate::simulation::{
    Drag, Execution, ExecutionBackend, ReleaseState, SimBackend, SimStability, ThrowRequest,
};
use crate::store::{NewThrowTrial, Store};

pub use dammp_shared::vocab::{Backend, Method, THROW_RANGE_M};

/// Flow candidates drawn at most for one DA-MMP throw.
pub const MAX_SAMPLES: usize = 16;

/// What to throw.
#[derive(Debug, Clone, PartialEq)]
pub struct ThrowSpec {
    /// Peg position on the floor (world x, y, m).
    pub target: [f64; 2],
    pub method: Method,
    pub backend: Backend,
    pub drag: Drag,
    pub seed: u64,
    /// Model with a trained flow (DA-MMP only).
    pub model: Option<String>,
}

/// Why a throw did not happen.
#[derive(Debug, thiserror::Error)]
pub enum ThrowError {
    #[error("{0}")]
    Invalid(String),
    #[error("{0}")]
    NotFound(String),
    #[error("{0}")]
    Unavailable(String),
    #[error("refused before execution: {0}")]
    Unsafe(String),
    #[error("no throw found: {0}")]
    Planning(String),
    /// A storage fault or a damaged model (`kind` as in the API's error kinds).
    #[error("{message}")]
    Fault { kind: &'static str, message: String },
    #[error("{0}")]
    Internal(String),
}

impl From<AppError> for ThrowError {
    fn from(e: AppError) -> Self {
        let m = e.message;
        match e.kind {
            ErrorKind::InvalidInput => ThrowError::Invalid(m),
            ErrorKind::NotFound => ThrowError::NotFound(m),
            ErrorKind::Unsafe | ErrorKind::UnsafeTrajectory => ThrowError::Unsafe(m),
            ErrorKind::Planning | ErrorKind::NoSolution => ThrowError::Planning(m),
            kind @ (ErrorKind::Fault(_) | ErrorKind::ModelDamaged) => ThrowError::Fault {
                kind: kind.name(),
                message: m,
            },
            ErrorKind::Execution
            | ErrorKind::Learning
            | ErrorKind::Config
            | ErrorKind::Io
            | ErrorKind::Store
            | ErrorKind::Storage
            | ErrorKind::Jobs
            | ErrorKind::Bench => ThrowError::Internal(m),
        }
    }
}

impl From<crate::store::StoreError> for ThrowError {
    fn from(e: crate::store::StoreError) -> Self {
        match e.fault() {
            Some(fault) => ThrowError::Fault {
                kind: crate::store::fault_kind(fault),
                message: e.to_string(),
            },
            None => ThrowError::Internal(e.to_string()),
        }
    }
}

/// A finished throw, stored.
#[derive(Debug, Clone)]
pub struct ThrowOutcome {
    pub id: i64,
    pub execution: Execution,
}

/// Checks a target: finite, within [`THROW_RANGE_M`].
pub fn check_target(target: [f64; 2]) -> Result<(), ThrowError> {
    if !target.iter().all(|v| v.is_finite()) {
        return Err(ThrowError::Invalid(
            "target coordinates must be finite numbers".into(),
        ));
    }
    let r = target[0].hypot(target[1]);
    let (lo, hi) = THROW_RANGE_M;
    if !(lo..=hi).contains(&r) {
        return Err(ThrowError::Invalid(format!(
            "target distance {r:.3} m is outside the throwable range {lo}..{hi} m"
        )));
    }
    Ok(())
}

/// The parts every throw shares (scene, robot, collision model, the execution
/// backends), loaded once, and a cache of loaded models.
pub struct Thrower {
    pub setup: Setup,
    collision: CollisionModel,
    sim: SimBackend,
    kinematic: Box<dyn ExecutionBackend>,
    reality: Box<dyn ExecutionBackend>,
    data_dir: PathBuf,
    policies: Mutex<HashMap<String, Arc<Generator>>>,
}

impl Thrower {
    pub fn new(data_dir: &Path) -> Result<Self, ThrowError> {
        let setup = Setup::load_default().map_err(|e| ThrowError::Internal(e.to_string()))?;
        let (collision, sim) = planner_parts(&setup)?;
        let kinematic = backend(&setup, Backend::Kinematic)?;
        let reality = backend(&setup, Backend::Reality)?;
        Ok(Self {
            setup,
            collision,
            sim,
            kinematic,
            reality,
            data_dir: data_dir.to_path_buf(),
            policies: Mutex::new(HashMap::new()),
        })
    }

    fn backend(&self, kind: Backend) -> &dyn ExecutionBackend {
        match kind {
            Backend::Kinematic => self.kinematic.as_ref(),
            Backend::Sim => &self.sim,
            Backend::Reality => self.reality.as_ref(),
        }
    }

    /// The model's generator (policy and landing model), loaded once per model and flow.
    pub fn policy(&self, store: &Store, model: &str) -> Result<Arc<Generator>, ThrowError> {
        let flow = store
            .flow(model)
            .map_err(|e| ThrowError::Internal(e.to_string()))?;
        let Some(flow) = flow.filter(|f| f.status == "ready") else {
            return Err(if store.model(model).ok().flatten().is_none() {
                ThrowError::NotFound(format!("no model named `{model}`"))
            } else {
                ThrowError::Unavailable(format!("model `{model}` has no trained flow yet"))
            });
        };
        let key = format!("{model}@{}@{:?}", flow.trials, flow.metrics);
        if let Some(p) = self.policies.lock().expect("policy cache").get(&key) {
            return Ok(p.clone());
        }
        let config = GeneratorConfig {
            candidates: MAX_SAMPLES,
            ..GeneratorConfig::default()
        };
        let policy = Arc::new(load_generator(
            &self.data_dir,
            store,
            &self.setup,
            model,
            config,
        )?);
        self.policies
            .lock()
            .expect("policy cache")
            .insert(key, policy.clone());
        Ok(policy)
    }

    /// The newest model with a ready flow.
    pub fn default_model(&self, store: &Store) -> Result<Option<String>, ThrowError> {
        store
            .newest_model_with_flow()
            .map_err(|e| ThrowError::Internal(e.to_string()))
    }

    fn check(&self, request: &ThrowRequest) -> Result<(), ThrowError> {
        crate::safety::check_motion(
            &self.setup,
            &self.collision,
            request.release_step,
            &request.trajectory,
        )
        .map_err(|v| ThrowError::Unsafe(v.to_string()))
    }

    fn plan(
        &self,
        aim: [f64; 2],
        target: [f64; 2],
        rng: &mut ChaCha8Rng,
    ) -> Result<ThrowRequest, ThrowError> {
        let stability = SimStability { backend: &self.sim };
        let planner = Planner::new(
            &self.setup,
            &self.collision,
            PipelineConfig::default(),
            Some(&stability),
        )
        .map_err(|e| ThrowError::Internal(e.to_string()))?;
        let plan = planner
            .plan_target(aim[0].hypot(aim[1]), aim[1].atan2(aim[0]), rng)
            .map_err(|e| ThrowError::Planning(e.to_string()))?;
        Ok(ThrowRequest {
            trajectory: with_tail(&plan.trajectory, &self.setup.scene),
            release_step: plan.params.step_count(),
            target,
        })
    }

    /// Runs `spec`: chooses the motion, checks it, executes it and stores the trial.
    pub fn throw(&self, spec: &ThrowSpec) -> Result<ThrowOutcome, ThrowError> {
        check_target(spec.target)?;
        let store = Store::open(&self.data_dir)?;
        let exec = self.backend(spec.backend);
        let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
        let mut attempts = Vec::new();
        let mut resamples = 0;
        let mut refusals = Vec::new();
        let mut generated = Value::Null;
        let mut model = None;
        let (request, execution) = match spec.method {
            Method::Dammp => {
                let name = match &spec.model {
                    Some(m) => m.clone(),
                    None => self.default_model(&store)?.ok_or_else(|| {
                        ThrowError::Unavailable(
                            "no model with a trained flow yet (run the pipeline job)".into(),
                        )
                    })?,
                };
                let generator = self.policy(&store, &name)?;
                model = Some(name);
                let s = sample_safe_throw(
                    &self.setup,
                    &self.collision,
                    &generator,
                    spec.target,
                    &mut rng,
                )?;
                resamples = s.refused;
                refusals = s.refusals;
                generated = json!({"drawn": s.drawn, "refused": s.refused,
                    "turn_rad": s.turn_rad, "predicted_landing": s.predicted,
                    "aim": generator.config.aim, "selection": generator.config.selection});
                self.run(exec, s.request, spec, spec.target, 0, &mut attempts)?
            }
            Method::Planning => {
                let req = self.plan(spec.target, spec.target, &mut rng)?;
                self.run(exec, req, spec, spec.target, 0, &mut attempts)?
            }
            Method::Planning2 | Method::Residual => {
                let req = self.plan(spec.target, spec.target, &mut rng)?;
                let first = self.run(exec, req, spec, spec.target, 0, &mut attempts)?;
                if first.1.success {
                    first
                } else {
                    let l = first.1.landing.xy;
                    let aim = if spec.method == Method::Residual {
                        [2.0 * spec.target[0] - l[0], 2.0 * spec.target[1] - l[1]]
                    } else {
                        spec.target
                    };
                    let req = self.plan(aim, spec.target, &mut rng)?;
                    self.run(exec, req, spec, aim, 1, &mut attempts)?
                }
            }
        };
        let e = &execution;
        let planned_release = planned_release(&self.setup, &request);
        let detail = json!({
            "planned": trajectory_json(&request.trajectory, request.release_step, false),
            "executed": trajectory_json(&e.executed, request.release_step, true),
            "flight_path": e.flight_path.iter().map(|p| p.map(round6)).collect::<Vec<_>>(),
            "release": e.release,
            "planned_release": planned_release,
            "landing_kind": e.landing.kind,
            "max_tracking_error_rad": e.max_tracking_error_rad,
            "refusals": refusals,
            "generator": generated,
        });
        let id = store.insert_throw_trial(&NewThrowTrial {
            method: spec.method.name().into(),
            backend: e.backend.clone(),
            drag: spec.drag.name().into(),
            seed: spec.seed,
            model,
            target: spec.target,
            landing: e.landing.xy,
            error_m: e.error_m,
            success: e.success,
            resamples,
            attempts: Value::Array(attempts),
            detail,
        })?;
        Ok(ThrowOutcome { id, execution })
    }

    /// Runs the safety check on an uploaded motion, then executes it (nothing stored).
    pub fn execute_checked(
        &self,
        request: &ThrowRequest,
        backend: Backend,
        drag: Drag,
        seed: u64,
    ) -> Result<Execution, ThrowError> {
        self.check(request)?;
        self.backend(backend)
            .execute(request, seed, drag)
            .map_err(|e| ThrowError::Invalid(format!("execution: {e}")))
    }

    /// Checks and executes one attempt and records it.
    fn run(
        &self,
        exec: &dyn ExecutionBackend,
        request: ThrowRequest,
        spec: &ThrowSpec,
        aim: [f64; 2],
        attempt: u64,
        attempts: &mut Vec<Value>,
    ) -> Result<(ThrowRequest, Execution), ThrowError> {
        self.check(&request)?;
        let seed = spec.seed.wrapping_add(attempt);
        let e = exec
            .execute(&request, seed, spec.drag)
            .map_err(|e| ThrowError::Internal(format!("execution: {e}")))?;
        attempts.push(json!({
            "aim": aim, "landing": e.landing.xy, "error_m": e.error_m, "success": e.success,
            "landing_kind": e.landing.kind, "backend_seed": seed,
        }));
        Ok((request, e))
    }
}

fn round6(v: f64) -> f64 {
    (v * 1e6).round() / 1e6
}

/// The API's trajectory object (`rate_hz`, `release_step`, `q`, `qd`).
pub fn trajectory_json(
    traj: &dammp_shared::JointTrajectory,
    release_step: usize,
    rounded: bool,
) -> Value {
    let rows = |rows: &[dammp_shared::JointVector]| -> Vec<Vec<f64>> {
        rows.iter()
            .map(|q| {
                q.iter()
                    .map(|&v| if rounded { round6(v) } else { v })
                    .collect()
            })
            .collect()
    };
    json!({"rate_hz": traj.rate_hz, "release_step": release_step, "q": rows(&traj.q), "qd": rows(&traj.qd)})
}

/// The ring's release state the motion plans (FK and Jacobian through the grasp).
pub fn planned_release(setup: &Setup, request: &ThrowRequest) -> ReleaseState {
    let l = request.release_step;
    let t = &request.trajectory;
    let ring =
        crate::simulation::ring_state_in_grasp(&setup.robot, &setup.scene, &t.q[l], &t.qd[l]);
    ReleaseState {
        position_m: ring.position.into(),
        velocity_m_per_s: ring.velocity.into(),
        angular_velocity_rad_per_s: ring.angular_velocity.into(),
        time_s: l as f64 / t.rate_hz,
    }
}
