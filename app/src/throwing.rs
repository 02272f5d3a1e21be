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
use dammp_core::execution::second_aim;
use dammp_core::generator::Generator;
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

/// A throw executed and not stored: the last attempt's motion and execution, every
/// attempt, and for DA-MMP the model and the generator's report.
#[derive(Debug, Clone)]
pub struct Thrown {
    pub request: ThrowRequest,
    pub execution: Execution,
    pub attempts: Vec<Attempt>,
    pub model: Option<String>,
    pub generator: Option<GeneratorReport>,
    /// The safety check's reasons for every refused generator candidate.
    pub refusals: Vec<String>,
}

impl Thrown {
    /// Generator candidates refused before the executed one.
    pub fn candidates_refused(&self) -> usize {
        self.generator.as_ref().map_or(0, |g| g.candidates_refused)
    }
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
    /// Runs `spec` and stores the trial with its trajectories and ring flight.
    pub fn throw(&self, spec: &ThrowSpec) -> Result<ThrowOutcome, AppError> {
        self.throw_and_store(spec).map_err(refusal)
    }

    /// Runs `spec` without storing it: chooses each attempt's motion, checks it and
    /// executes it. A DA-MMP throw uses `generator` when given (other choices than the
    /// defaults; `spec.model` names its model), else the model's cached default one.
    pub fn run(&self, spec: &ThrowSpec, generator: Option<&Generator>) -> Result<Thrown, AppError> {
        self.run_attempts(spec, generator).map_err(refusal)
    }

    fn run_attempts(
        &self,
        spec: &ThrowSpec,
        given: Option<&Generator>,
    ) -> Result<Thrown, AppError> {
        let exec = self.backend(spec.backend);
        let parts = self.parts();
        let target = spec.target.xy();
        let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
        let mut attempts = Vec::new();
        match spec.method {
            Method::Dammp => {
                let (name, cached);
                let generator = match given {
                    Some(g) => {
                        name = spec.model.clone().ok_or_else(|| {
                            AppError::invalid(
                                "a DA-MMP throw with its own generator names its model",
                            )
                        })?;
                        g
                    }
                    None => {
                        let store = self.stores().get()?;
                        name = match &spec.model {
                            Some(m) => m.clone(),
                            None => store.newest_model_with_flow()?.ok_or_else(|| {
                                AppError::new(
                                    ErrorKind::Unavailable,
                                    "no model with a trained flow yet (run the pipeline job)",
                                )
                            })?,
                        };
                        cached = self.generator(&*store, &name)?;
                        cached.as_ref()
                    }
                };
                let s = parts.generate(generator, target, &mut rng)?;
                let report = GeneratorReport {
                    candidates_drawn: s.candidates_drawn,
                    candidates_refused: s.candidates_refused,
                    turn_rad: s.turn_rad,
                    predicted_landing: s.predicted,
                    aim: generator.config.aim,
                    selection: generator.config.selection,
                };
                let (request, execution) =
                    self.attempt(exec, s.request, spec, target, 0, &mut attempts)?;
                Ok(Thrown {
                    request,
                    execution,
                    attempts,
                    model: Some(name),
                    generator: Some(report),
                    refusals: s.refusals,
                })
            }
            Method::Planning | Method::Planning2 | Method::Residual => {
                let planner = parts.default_planner()?;
                let source = MotionSource::Plan(&planner);
                let first = parts.motion(&source, target, target, &mut rng)?;
                let first = self.attempt(exec, first.request, spec, target, 0, &mut attempts)?;
                let (request, execution) = match second_aim(spec.method, target, first.1.landing.xy)
                {
                    Some(aim) if !first.1.success => {
                        let second = parts.motion(&source, target, aim, &mut rng)?;
                        self.attempt(exec, second.request, spec, aim, 1, &mut attempts)?
                    }
                    _ => first,
                };
                Ok(Thrown {
                    request,
                    execution,
                    attempts,
                    model: None,
                    generator: None,
                    refusals: Vec::new(),
                })
            }
        }
    }

    fn throw_and_store(&self, spec: &ThrowSpec) -> Result<ThrowOutcome, AppError> {
        let thrown = self.run_attempts(spec, None)?;
        let candidates_refused = thrown.candidates_refused();
        let Thrown {
            request,
            execution,
            attempts,
            model,
            generator,
            refusals,
        } = thrown;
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
            generator,
        };
        let id = self.stores().get()?.insert_throw_trial(&NewThrowTrial {
            method: spec.method,
            backend: e.backend,
            drag: spec.drag,
            seed: spec.seed,
            model,
            target: spec.target.xy(),
            landing: e.landing.xy,
            error_m: e.error_m,
            success: e.success,
            candidates_refused,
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
        let seed = spec.seed.wrapping_add(attempt);
        let e = self.parts().execute(exec, &request, seed, spec.drag)?;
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
