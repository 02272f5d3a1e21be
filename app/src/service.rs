//! The throw service: the parts every planned, generated or executed throw needs
//! (scene, robot, collision model, the execution backends, the planner), loaded once,
//! and the one way each kind of motion is made and checked. The command line's `plan`,
//! `collect`, `throw`, `evaluate` and `calibrate-reality`, reproduce and the HTTP API all
//! go through it.

use dammp_store::prelude::*;
use dammp_store::{DataHome, StorePool};
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use rand_chacha::ChaCha8Rng;

use super::models::load_generator;
use super::{AppError, ErrorKind};
use dammp_core::collision::{CollisionConfig, CollisionModel};
use dammp_core::config::Setup;
use dammp_core::execution::{ExecuteError, Executor};
use dammp_core::generator::{GeneratedThrow, Generator, GeneratorConfig, GeneratorError};
use dammp_core::planning::{PipelineConfig, Planner};
use dammp_core::simulation::{
    Drag, Execution, ExecutionBackend, KinematicBackend, RealityBackend, SimBackend, SimConfig,
    SimulationError, ThrowRequest,
};
use dammp_shared::vocab::Backend;

/// Flow candidates drawn at most for one DA-MMP throw of the API.
pub const MAX_SAMPLES: usize = 16;

/// What a planner needs: the setup, the collision model and the `sim` backend of the
/// stability filter. Owned here so that a [`Planner`] can borrow all three.
pub struct PlannerParts {
    pub setup: Setup,
    pub collision: CollisionModel,
    pub sim: SimBackend,
}

impl PlannerParts {
    /// The parts of `setup`.
    pub fn new(setup: Setup) -> Result<Self, AppError> {
        let collision = CollisionModel::new(&setup, &CollisionConfig::default())
            .map_err(|e| AppError::from_source(ErrorKind::Config, e))?;
        let sim = SimBackend::from_setup(&setup)
            .map_err(|e| AppError::from_source(ErrorKind::Config, e))?;
        Ok(Self {
            setup,
            collision,
            sim,
        })
    }

    /// The parts of the default scene and robot.
    pub fn load() -> Result<Self, AppError> {
        Self::new(Setup::load_default()?)
    }

    /// A planner with `config`, its stability filter on `sim`.
    pub fn planner(&self, config: PipelineConfig) -> Result<Planner<'_>, AppError> {
        Planner::new(&self.setup, &self.collision, config, Some(&self.sim))
            .map_err(|e| AppError::from_source(ErrorKind::Config, e))
    }

    /// The pipeline's default planner.
    pub fn default_planner(&self) -> Result<Planner<'_>, AppError> {
        self.planner(PipelineConfig::default())
    }

    /// The safety check in front of every backend ([`Executor`]).
    pub fn executor(&self) -> Executor<'_> {
        Executor::new(&self.setup, &self.collision)
    }

    /// Checks `request` and executes it on `backend` ([`Executor::execute`]): a refused
    /// motion is `UnsafeTrajectory`, a backend failure `Execution`.
    pub fn execute(
        &self,
        backend: &dyn ExecutionBackend,
        request: &ThrowRequest,
        seed: u64,
        drag: Drag,
    ) -> Result<Execution, AppError> {
        self.executor()
            .execute(backend, request, seed, drag)
            .map_err(|e| match e {
                ExecuteError::Unsafe(v) => AppError::from_source(ErrorKind::UnsafeTrajectory, v),
                ExecuteError::Backend(b @ SimulationError::NotSeen { .. }) => {
                    AppError::from_source(ErrorKind::NotSeen, b)
                }
                ExecuteError::Backend(b) => AppError::from_source(ErrorKind::Execution, b),
            })
    }

    /// A motion for `target` from `source`: planned for `aim` (the target itself, or
    /// residual correction's mirrored aim), or drawn from a generator for the target. No
    /// plan is `Planning`; every candidate refused is `Unsafe`.
    pub fn motion(
        &self,
        source: &MotionSource<'_>,
        target: [f64; 2],
        aim: [f64; 2],
        rng: &mut ChaCha8Rng,
    ) -> Result<Motion, AppError> {
        match source {
            MotionSource::Plan(planner) => {
                let plan = planner
                    .plan_target(aim[0].hypot(aim[1]), aim[1].atan2(aim[0]), rng)
                    .map_err(|e| AppError::from_source(ErrorKind::Planning, e))?;
                Ok(Motion {
                    request: dammp_core::motion::request_from_plan(&self.setup, &plan, target),
                    params: plan.params.to_vec(),
                    candidates_drawn: 0,
                    candidates_refused: 0,
                    predicted: None,
                })
            }
            MotionSource::Generate(generator) => {
                let g = self.generate(generator, target, rng)?;
                Ok(Motion {
                    request: g.request,
                    params: g.params,
                    candidates_drawn: g.candidates_drawn,
                    candidates_refused: g.candidates_refused,
                    predicted: g.predicted,
                })
            }
        }
    }

    /// Draws a safe DA-MMP motion for `target` ([`Generator::generate`]): every
    /// candidate refused by the safety check is `Unsafe`; a generator without a landing
    /// model is the caller's mistake.
    pub fn generate(
        &self,
        generator: &Generator,
        target: [f64; 2],
        rng: &mut ChaCha8Rng,
    ) -> Result<GeneratedThrow, AppError> {
        generator
            .generate(&self.setup, &self.collision, target, rng)
            .map_err(|e| match e {
                GeneratorError::Unsafe { .. } => AppError::from_source(ErrorKind::Unsafe, e),
                GeneratorError::NoLandingModel(_) => AppError::invalid(e.to_string()),
                GeneratorError::Learning(l) => super::models::learn_err(l),
            })
    }
}

/// Where a motion comes from: the motion planner, or a model's generator.
pub enum MotionSource<'a> {
    Plan(&'a Planner<'a>),
    Generate(&'a Generator),
}

/// A motion to execute and what produced it.
pub struct Motion {
    pub request: ThrowRequest,
    /// Its 193 VMP parameters (a generated motion's before the joint-1 turn).
    pub params: Vec<f64>,
    /// Generator candidates drawn, and refused before this one (0 for a planned motion).
    pub candidates_drawn: usize,
    pub candidates_refused: usize,
    /// The landing model's prediction for a generated motion.
    pub predicted: Option<[f64; 2]>,
}

/// The execution backend of a name, built from the setup and `assets/config/sim.toml`
/// (and `reality.toml` for `reality`).
pub fn build_backend(setup: &Setup, which: Backend) -> Result<Box<dyn ExecutionBackend>, AppError> {
    let config = || {
        SimConfig::load(&setup.assets_dir).map_err(|e| AppError::from_source(ErrorKind::Config, e))
    };
    let (scene, robot) = (setup.scene.clone(), setup.robot.clone());
    Ok(match which {
        Backend::Kinematic => {
            let d = config()?.air.drag_d;
            Box::new(KinematicBackend::new(scene, robot, d))
        }
        Backend::Sim => Box::new(SimBackend::new(scene, robot, config()?)),
        Backend::Reality => Box::new(
            RealityBackend::load(SimBackend::new(scene, robot, config()?), &setup.assets_dir)
                .map_err(|e| AppError::from_source(ErrorKind::Config, e))?,
        ),
    })
}

/// The throw service: [`PlannerParts`], every execution backend, the data directory
/// and a cache of loaded generators.
pub struct ThrowService {
    parts: PlannerParts,
    kinematic: Box<dyn ExecutionBackend>,
    reality: Box<dyn ExecutionBackend>,
    /// The data directory's database, opened once per concurrent throw and reused.
    stores: StorePool,
    generators: Mutex<HashMap<String, Arc<Generator>>>,
}

impl ThrowService {
    /// The service of the default scene and robot over the data directory `data_dir`.
    pub fn new(data_dir: &DataHome) -> Result<Self, AppError> {
        let parts = PlannerParts::load()?;
        let kinematic = build_backend(&parts.setup, Backend::Kinematic)?;
        let reality = build_backend(&parts.setup, Backend::Reality)?;
        Ok(Self {
            parts,
            kinematic,
            reality,
            stores: StorePool::new(data_dir),
            generators: Mutex::new(HashMap::new()),
        })
    }

    pub fn setup(&self) -> &Setup {
        &self.parts.setup
    }

    pub fn parts(&self) -> &PlannerParts {
        &self.parts
    }

    pub fn data_dir(&self) -> &DataHome {
        self.stores.home()
    }

    /// The pool of open databases on the data directory (shared with the server).
    pub fn stores(&self) -> &StorePool {
        &self.stores
    }

    /// The backend of a name.
    pub fn backend(&self, kind: Backend) -> &dyn ExecutionBackend {
        match kind {
            Backend::Kinematic => self.kinematic.as_ref(),
            Backend::Sim => &self.parts.sim,
            Backend::Reality => self.reality.as_ref(),
        }
    }

    /// A model's generator with the choices `config`, loaded now (not cached).
    pub fn load_generator(
        &self,
        store: &dyn Storage,
        model: &str,
        config: GeneratorConfig,
    ) -> Result<Generator, AppError> {
        load_generator(self.data_dir(), store, &self.parts.setup, model, config)
    }

    /// The model's generator with the default choices and [`MAX_SAMPLES`] candidates,
    /// loaded once per model and flow. A model without a ready flow is `Unavailable`.
    pub fn generator(&self, store: &dyn Storage, model: &str) -> Result<Arc<Generator>, AppError> {
        let Some(flow) = store.flow(model)?.filter(|f| f.status == "ready") else {
            return Err(if store.model(model).ok().flatten().is_none() {
                AppError::new(ErrorKind::NotFound, format!("no model named `{model}`"))
            } else {
                AppError::new(
                    ErrorKind::Unavailable,
                    format!("model `{model}` has no trained flow yet"),
                )
            });
        };
        let key = format!("{model}@{}@{:?}", flow.trials, flow.metrics);
        if let Some(g) = self.generators.lock().expect("generator cache").get(&key) {
            return Ok(g.clone());
        }
        let config = GeneratorConfig {
            candidates: MAX_SAMPLES,
            ..GeneratorConfig::default()
        };
        let generator = Arc::new(self.load_generator(store, model, config)?);
        self.generators
            .lock()
            .expect("generator cache")
            .insert(key, generator.clone());
        Ok(generator)
    }

    /// Runs the safety check on a motion, then executes it (nothing stored). A backend
    /// refusing the request is the caller's mistake (an uploaded motion).
    pub fn execute_checked(
        &self,
        request: &ThrowRequest,
        backend: Backend,
        drag: Drag,
        seed: u64,
    ) -> Result<Execution, AppError> {
        self.parts
            .execute(self.backend(backend), request, seed, drag)
            .map_err(|e| match e.kind {
                ErrorKind::Execution => AppError::invalid(format!("execution: {}", e.message)),
                _ => e,
            })
    }
}
