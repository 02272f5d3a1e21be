//! One stored throw at a target by a method, checked and executed on a backend: what
//! `POST /api/throws` runs.
//!
//! Methods:
//! - `dammp`: the model's generator ([`dammp_core::generator`], default choices): sample
//!   candidates from the flow for the target, decode, turn joint 1 onto the target,
//!   execute the best-predicted candidate that passes the safety check.
//! - `planning`: the motion-planning baseline: plan for the target, execute.
//! - `planning2`: the baseline with two attempts: after a miss, plan a second throw for
//!   the same target (the planner's next random draws) and execute it.
//! - `residual`: residual correction: plan and execute; after a miss, plan a second
//!   throw for `target - (landing - target)` and execute it. Success is judged on the
//!   second landing against the real target.
//!
//! Every motion passes [`dammp_core::safety::check_motion`] (limits, collisions, finite
//! numbers) right before it is executed, whatever produced it; a failing one is refused
//! with the reason and nothing is executed.

use dammp_shared::api::{Attempt, GeneratorReport, Trajectory, TrialDetail};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::service::{MotionSource, ThrowService};
use super::{AppError, ErrorKind};
use dammp_core::simulation::{Drag, Execution, ExecutionBackend, ThrowRequest};
use dammp_shared::target::Target;
use dammp_shared::vocab::{Backend, Method};
use dammp_store::NewThrowTrial;

/// What to throw.
#[derive(Debug, Clone, PartialEq)]
pub struct ThrowSpec {
    /// The peg on the floor (checked: inside the throwable range).
    pub target: Target,
    pub method: Method,
    pub backend: Backend,
    pub drag: Drag,
    pub seed: u64,
    /// Model with a trained flow (DA-MMP only; default the newest one).
    pub model: Option<String>,
    /// Who throws (stored with the trial).
    pub made_by: Option<String>,
}

/// A finished throw, stored.
#[derive(Debug, Clone)]
pub struct ThrowOutcome {
    pub id: i64,
    pub execution: Execution,
}

/// The message of a throw that did not happen says why in the answer's words: a refused
/// motion was "refused before execution", a missing plan "no throw found".
fn refusal(e: AppError) -> AppError {
    let prefix = match e.kind {
        ErrorKind::Unsafe | ErrorKind::UnsafeTrajectory => "refused before execution",
        ErrorKind::Planning | ErrorKind::NoSolution => "no throw found",
        _ => return e,
    };
    AppError::new(e.kind, format!("{prefix}: {}", e.message))
}

impl ThrowService {
    /// Runs `spec`: chooses the motion, checks it, executes it and stores the trial.
    pub fn throw(&self, spec: &ThrowSpec) -> Result<ThrowOutcome, AppError> {
        self.throw_inner(spec).map_err(refusal)
    }

    fn throw_inner(&self, spec: &ThrowSpec) -> Result<ThrowOutcome, AppError> {
        let store = self.stores().get()?;
        let exec = self.backend(spec.backend);
        let parts = self.parts();
        let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
        let mut attempts = Vec::new();
        let mut resamples = 0;
        let mut refusals = Vec::new();
        let mut generated = None;
        let mut model = None;
        let (request, execution) = match spec.method {
            Method::Dammp => {
                let name = match &spec.model {
                    Some(m) => m.clone(),
                    None => store.newest_model_with_flow()?.ok_or_else(|| {
                        AppError::new(
                            ErrorKind::Unavailable,
                            "no model with a trained flow yet (run the pipeline job)",
                        )
                    })?,
                };
                let generator = self.generator(&store, &name)?;
                model = Some(name);
                let s = parts.generate(&generator, spec.target.xy(), &mut rng)?;
                resamples = s.refused;
                refusals = s.refusals;
                generated = Some(GeneratorReport {
                    drawn: s.drawn,
                    refused: s.refused,
                    turn_rad: s.turn_rad,
                    predicted_landing: s.predicted,
                    aim: generator.config.aim,
                    selection: generator.config.selection,
                });
                self.attempt(exec, s.request, spec, spec.target.xy(), 0, &mut attempts)?
            }
            Method::Planning | Method::Planning2 | Method::Residual => {
                let planner = parts.default_planner()?;
                let source = MotionSource::Plan(&planner);
                let first = parts.motion(&source, spec.target.xy(), spec.target.xy(), &mut rng)?;
                let first = self.attempt(
                    exec,
                    first.request,
                    spec,
                    spec.target.xy(),
                    0,
                    &mut attempts,
                )?;
                if spec.method == Method::Planning || first.1.success {
                    first
                } else {
                    let aim = if spec.method == Method::Residual {
                        dammp_core::protocol::residual_aim(spec.target.xy(), first.1.landing.xy)
                    } else {
                        spec.target.xy()
                    };
                    let second = parts.motion(&source, spec.target.xy(), aim, &mut rng)?;
                    self.attempt(exec, second.request, spec, aim, 1, &mut attempts)?
                }
            }
        };
        let e = &execution;
        let detail = TrialDetail {
            planned: Some(trajectory_body(
                &request.trajectory,
                request.release_step,
                false,
            )),
            executed: Some(trajectory_body(&e.executed, request.release_step, true)),
            flight_path: e.flight_path.iter().map(|p| p.map(round6)).collect(),
            release: Some(e.release),
            planned_release: Some(dammp_core::motion::planned_release(self.setup(), &request)),
            landing_kind: Some(e.landing.kind),
            max_tracking_error_rad: Some(e.max_tracking_error_rad),
            refusals,
            generator: generated,
        };
        let id = store.insert_throw_trial(&NewThrowTrial {
            method: spec.method,
            backend: e.backend,
            drag: spec.drag,
            seed: spec.seed,
            model,
            target: spec.target.xy(),
            landing: e.landing.xy,
            error_m: e.error_m,
            success: e.success,
            resamples,
            attempts,
            detail,
            made_by: spec.made_by.clone(),
        })?;
        Ok(ThrowOutcome { id, execution })
    }

    /// Checks and executes one attempt (backend seed: the throw's seed + the attempt)
    /// and records it.
    fn attempt(
        &self,
        exec: &dyn ExecutionBackend,
        request: ThrowRequest,
        spec: &ThrowSpec,
        aim: [f64; 2],
        attempt: u64,
        attempts: &mut Vec<Attempt>,
    ) -> Result<(ThrowRequest, Execution), AppError> {
        self.parts().check(&request)?;
        let seed = spec.seed.wrapping_add(attempt);
        let e = exec
            .execute(&request, seed, spec.drag)
            .map_err(|e| AppError::new(ErrorKind::Execution, format!("execution: {e}")))?;
        attempts.push(Attempt {
            aim,
            landing: e.landing.xy,
            error_m: e.error_m,
            success: e.success,
            landing_kind: Some(e.landing.kind),
            backend_seed: seed,
        });
        Ok((request, e))
    }
}

fn round6(v: f64) -> f64 {
    (v * 1e6).round() / 1e6
}

/// The API's trajectory (`rate_hz`, `release_step`, `q`, `qd`), its numbers rounded to
/// 1e-6 when `rounded`.
pub fn trajectory_body(
    traj: &dammp_shared::JointTrajectory,
    release_step: usize,
    rounded: bool,
) -> Trajectory {
    let rows = |rows: &[dammp_shared::JointVector]| -> Vec<dammp_shared::JointVector> {
        rows.iter()
            .map(|q| q.map(|v| if rounded { round6(v) } else { v }))
            .collect()
    };
    Trajectory {
        rate_hz: traj.rate_hz,
        release_step,
        q: rows(&traj.q),
        qd: rows(&traj.qd),
    }
}
