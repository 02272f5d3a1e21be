//! `dammp collect` (executed trials for the flow) and `dammp throw` (one throw by
//! DA-MMP or by the motion-planning baseline, executed on a backend).
//!
//! Trial i of a set is planned from the stream (seed, i) exactly as `dammp plan` plans
//! throw i of a dataset, and executed with the backend seed
//! [`crate::protocol::execution_seed`]`(seed, i)`, so a
//! set is reproducible and an interrupted collection resumes with the missing indices.
//!
//! `--r-min/--r-max` of `collect` is the range the trials' *landings* must cover (the
//! range targets will be asked for). The first [`PILOT_TRIALS`] trials aim uniformly
//! inside it; they measure the backend's distance ratio k = landing / aim (air drag and
//! tracking make throws land short), and every later trial aims uniformly in
//! [(r_min - m) / k, (r_max + m) / k] with m = [`COVER_MARGIN_M`], so that targets at
//! the ends of the range are interpolation for the flow. Every trial executes exactly
//! the motion its stored parameters describe (the VMP evaluated at the control rate plus
//! the settle-and-brake tail), so the flow learns labels of the motion it will emit.
//!
//! DA-MMP throws come from [`crate::generator`]: candidates from the flow, a joint-1
//! turn onto the target, a selection, the safety check. The choices are selectable
//! (`--aim`, `--selection`); the paper's generator is `--aim condition --selection
//! first`.

use std::path::Path;

use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde_json::json;

use super::execute::backend;
use super::learn::{learn_err, load_autoencoder, model_dir, FlowSettings};
use super::output::{AppError, Report};
use crate::app::ErrorKind;
use crate::config::Setup;
use crate::generator::{
    Aim, GeneratedThrow, Generator, GeneratorConfig, GeneratorError, Selection,
};
use crate::landing_model::LandingModel;
use crate::learning::{LatentPolicy, Normalizer, VelocityNet};
use crate::planning::{
    with_tail, CollisionConfig, CollisionModel, PipelineConfig, Planner, TargetRange,
};
use crate::simulation::{Execution, SimBackend, SimStability, ThrowRequest};
use crate::store::{Store, StoredTrial};
use dammp_shared::vocab::{
    check_distance, Backend, Drag, Method, EVALUATION_RANGE_M, THROW_RANGE_M,
};

/// Trials of a collection that aim inside the landing range and measure the ratio.
pub const PILOT_TRIALS: usize = 10;
/// How far past each end of the range later trials aim to land, m.
pub const COVER_MARGIN_M: f64 = 0.05;

#[derive(Debug, Args)]
pub struct CollectArgs {
    /// Name of the trial set (created, or resumed with the same settings).
    #[arg(long)]
    pub trials: String,
    #[arg(long, value_parser = super::vocab::<Backend>())]
    pub backend: Backend,
    /// Air drag; default on, as for every executed throw (the flow learns the dynamics
    /// it is evaluated with).
    #[arg(long, value_parser = super::vocab::<Drag>(), default_value = "on")]
    pub drag: Drag,
    #[arg(long, default_value_t = 60)]
    pub n: usize,
    /// Nearest landing distance the trials must cover, m.
    #[arg(long, default_value_t = EVALUATION_RANGE_M.0)]
    pub r_min: f64,
    /// Farthest landing distance the trials must cover, m.
    #[arg(long, default_value_t = EVALUATION_RANGE_M.1)]
    pub r_max: f64,
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
}

#[derive(Debug, Args)]
pub struct ThrowArgs {
    /// Model with a trained flow (needed for `--method dammp`).
    #[arg(long)]
    pub model: Option<String>,
    /// `dammp` or `planning` (the two-attempt methods run in `dammp evaluate` and
    /// `POST /api/throws`, which store both attempts).
    #[arg(long, value_parser = super::vocab::<Method>(), default_value = "dammp")]
    pub method: Method,
    /// Target distance from the base axis, m.
    #[arg(long)]
    pub r: f64,
    /// Target angle about the base axis, degrees.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub angle: f64,
    #[arg(long, value_parser = super::vocab::<Backend>())]
    pub backend: Backend,
    /// Air drag; default on (an evaluation throw).
    #[arg(long, value_parser = super::vocab::<Drag>(), default_value = "on")]
    pub drag: Drag,
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Candidates drawn (ranked with `--selection predicted`, drawn until one is safe
    /// with `first`).
    #[arg(long, default_value_t = 16)]
    pub max_samples: usize,
    #[command(flatten)]
    pub generator: GeneratorArgs,
}

/// The generator's choices and sampler overrides on the command line.
#[derive(Debug, Clone, Args)]
pub struct GeneratorArgs {
    /// Joint-1 turn: per candidate onto its predicted landing azimuth (`release`), or
    /// by the target's angle from the conditioned azimuth (`condition`, the paper).
    #[arg(long, value_enum, default_value = "release")]
    pub aim: Aim,
    /// Which candidate is executed: the one whose predicted landing is closest to the
    /// target (`predicted`), or the first safe sample (`first`, the paper).
    #[arg(long, value_enum, default_value = "predicted")]
    pub selection: Selection,
    /// With `--selection predicted`: batches of candidates drawn at most while no safe
    /// candidate is predicted within `--tolerance` of the target.
    #[arg(long, default_value_t = GeneratorConfig::default().max_batches)]
    pub batches: usize,
    /// With `--selection predicted`: predicted landing error (m) that ends the search.
    #[arg(long, default_value_t = GeneratorConfig::default().tolerance_m)]
    pub tolerance: f64,
    /// Override the guidance weight recorded with the flow.
    #[arg(long)]
    pub guidance: Option<f64>,
    /// Override the midpoint step recorded with the flow.
    #[arg(long)]
    pub step_size: Option<f64>,
    /// Override the initial-noise scale recorded with the flow.
    #[arg(long)]
    pub noise_scale: Option<f64>,
}

impl GeneratorArgs {
    /// The generator configuration with `candidates` draws (per batch).
    pub fn config(&self, candidates: usize) -> GeneratorConfig {
        GeneratorConfig {
            aim: self.aim,
            selection: self.selection,
            candidates,
            max_batches: self.batches,
            tolerance_m: self.tolerance,
        }
    }

    /// Checks the numbers.
    pub fn check(&self) -> Result<(), AppError> {
        if !(1..=64).contains(&self.batches) {
            return Err(AppError::invalid("--batches must be in 1..=64"));
        }
        if !(self.tolerance.is_finite() && (0.0..=1.0).contains(&self.tolerance)) {
            return Err(AppError::invalid("--tolerance must be in 0..=1 m"));
        }
        Ok(())
    }

    /// Applies the sampler overrides to a loaded policy, checking them.
    pub fn apply(&self, policy: &mut LatentPolicy) -> Result<(), AppError> {
        self.check()?;
        if let Some(w) = self.guidance {
            policy.sampler.guidance_weight = w;
        }
        if let Some(h) = self.step_size {
            policy.sampler.step_size = h;
        }
        if let Some(s) = self.noise_scale {
            policy.sampler.noise_scale = s;
        }
        policy.sampler.steps().map_err(learn_err)?;
        Ok(())
    }
}

/// The collision model and the `sim` backend (for the stability filter) a
/// [`Planner`] borrows.
pub(crate) fn planner_parts(setup: &Setup) -> Result<(CollisionModel, SimBackend), AppError> {
    let collision = CollisionModel::new(setup, &CollisionConfig::default())
        .map_err(|e| AppError::new(ErrorKind::Config, e.to_string()))?;
    let sim = SimBackend::from_setup(setup)
        .map_err(|e| AppError::new(ErrorKind::Config, e.to_string()))?;
    Ok((collision, sim))
}

/// The pipeline's default planner with the `sim` stability filter, on parts from
/// [`planner_parts`].
pub(crate) fn default_planner<'a>(
    setup: &'a Setup,
    collision: &'a CollisionModel,
    stability: &'a SimStability<'a>,
) -> Result<Planner<'a>, AppError> {
    Planner::new(setup, collision, PipelineConfig::default(), Some(stability))
        .map_err(|e| AppError::new(ErrorKind::Config, e.to_string()))
}

/// `dammp collect`.
pub fn collect(data: &Path, as_json: bool, args: CollectArgs) -> Result<Report, AppError> {
    super::learn::check_name("trials", &args.trials)?;
    if args.n == 0 || args.n > 100_000 {
        return Err(AppError::invalid("--n must be in 1..=100000"));
    }
    let range = TargetRange::new(args.r_min, args.r_max, 0.0)
        .map_err(|e| AppError::invalid(e.to_string()))?;
    let setup = Setup::load_default()?;
    let (collision, sim) = planner_parts(&setup)?;
    let stability = SimStability { backend: &sim };
    let config = PipelineConfig::default();
    let planner = Planner::new(&setup, &collision, config.clone(), Some(&stability))
        .map_err(|e| AppError::new(ErrorKind::Config, e.to_string()))?;
    let exec = backend(&setup, args.backend)?;
    let mut store = Store::open(data).map_err(AppError::from)?;
    let settings = json!({"backend": exec.name(), "drag": args.drag.name(), "seed": args.seed,
                          "r_min": args.r_min, "r_max": args.r_max, "pipeline": config,
                          "aim": {"rule": "cover-landings", "pilot": PILOT_TRIALS,
                                  "margin_m": COVER_MARGIN_M},
                          "executes": "vmp"});
    store
        .create_or_resume_trials(&args.trials, &settings, args.n)
        .map_err(AppError::from)?;
    let done = store.trial_indices(&args.trials).map_err(AppError::from)?;
    let todo: Vec<usize> = (0..args.n).filter(|i| !done.contains(i)).collect();
    let bar = ProgressBar::with_draw_target(Some(todo.len() as u64), ProgressDrawTarget::stderr());
    if as_json {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    bar.set_style(
        ProgressStyle::with_template("collect {bar:30} {pos}/{len} trials  eta {eta}  {msg}")
            .expect("valid template"),
    );
    let mut successes = 0usize;
    // Measured once, when the first trial after the pilots is due (indices run in
    // order, so every pilot is stored by then).
    let mut after_pilots: Option<TargetRange> = None;
    for &i in &todo {
        let aim = if i < PILOT_TRIALS {
            range
        } else if let Some(r) = after_pilots {
            r
        } else {
            let pilots = store
                .trials(&args.trials)
                .map_err(AppError::from)?
                .unwrap_or_default();
            *after_pilots.insert(aim_range(&pilots, args.r_min, args.r_max)?)
        };
        let plan = planner
            .plan(args.seed, i as u64, &aim)
            .map_err(|e| AppError::new(ErrorKind::Planning, e.to_string()))?;
        // Execute the stored parameters' own motion (the VMP fit), not the plan it
        // was fitted to: the trial's label then belongs to its parameters exactly.
        let (request, _) =
            crate::motion::request_from_params(&setup, &plan.params, plan.state.target_xy);
        crate::safety::check_motion(
            &setup,
            &collision,
            request.release_step,
            &request.trajectory,
        )
        .map_err(|v| AppError::new(ErrorKind::UnsafeTrajectory, format!("trial {i}: {v}")))?;
        let seed = crate::protocol::execution_seed(args.seed, i);
        let e = exec
            .execute(&request, seed, args.drag)
            .map_err(|e| AppError::new(ErrorKind::Execution, e.to_string()))?;
        successes += usize::from(e.success);
        store
            .insert_trials(
                &args.trials,
                &[StoredTrial {
                    index: i,
                    backend: e.backend.clone(),
                    seed,
                    drag: args.drag.name().into(),
                    target: e.target,
                    landing: e.landing.xy,
                    error_m: e.error_m,
                    success: e.success,
                    steps: plan.params.step_count(),
                    params: plan.params.to_vec(),
                    ..Default::default()
                }],
            )
            .map_err(AppError::from)?;
        bar.inc(1);
        bar.set_message(format!("{successes} hits"));
        if as_json {
            super::output::print_line(
                json!({"event": "progress", "done": args.n - todo.len() + bar.position() as usize,
                       "total": args.n, "successes": successes}),
            );
        }
    }
    bar.finish_and_clear();
    let all = store
        .trials(&args.trials)
        .map_err(AppError::from)?
        .unwrap_or_default();
    let hits = all.iter().filter(|t| t.success).count();
    let mean_err = all.iter().map(|t| t.error_m).sum::<f64>() / all.len().max(1) as f64;
    let cov = coverage(&all, args.r_min, args.r_max);
    Ok(Report {
        text: format!(
            "trial set {}: {} trials on {} (drag {}), {} added; {} successes, mean landing error {:.3} m; \
             landings {:.3}-{:.3} m cover {:.0} % of {}-{} m (largest gap {:.3} m)",
            args.trials, all.len(), exec.name(), args.drag.name(), todo.len(), hits, mean_err,
            cov.landing_min_m, cov.landing_max_m, 100.0 * cov.covered_fraction, args.r_min, args.r_max,
            cov.largest_gap_m
        ),
        json: json!({"event": "done", "trials": args.trials, "stored": all.len(), "added": todo.len(),
                     "successes": hits, "mean_error_m": mean_err, "backend": exec.name(),
                     "coverage": cov}),
    })
}

/// A model's policy (autoencoder decoder + flow) ready for sampling.
pub fn load_policy(
    data: &Path,
    store: &Store,
    model: &str,
) -> Result<(LatentPolicy, FlowSettings), AppError> {
    let (rec, ae, p_norm) = load_autoencoder(data, store, model)?;
    super::learn::require_vmp(&rec)?;
    let flow = store
        .flow(model)
        .map_err(AppError::from)?
        .filter(|f| f.status == "ready")
        .ok_or_else(|| {
            AppError::invalid(format!(
                "model `{model}` has no trained flow (run train-fm)"
            ))
        })?;
    let settings: FlowSettings = serde_json::from_value(flow.config["settings"].clone())
        .map_err(|e| AppError::new(ErrorKind::Store, e.to_string()))?;
    let norm = |key: &str| -> Result<Normalizer, AppError> {
        serde_json::from_value(flow.normalization[key].clone())
            .map_err(|e| AppError::new(ErrorKind::Store, e.to_string()))
    };
    let net = VelocityNet::new(&settings.flow, 0, candle_core::DType::F32).map_err(learn_err)?;
    net.params
        .load(&model_dir(data, model).join("flow.safetensors"))
        .map_err(|e| super::learn::model_files_err(model, e))?;
    let policy = LatentPolicy::new(
        &ae,
        p_norm,
        &net,
        norm("latent")?,
        norm("landing")?,
        settings.sampler,
    )
    .map_err(learn_err)?;
    Ok((policy, settings))
}

/// A model's generator: its policy, the landing model fitted on the flow's trials, and
/// the choices `config`.
pub fn load_generator(
    data: &Path,
    store: &Store,
    setup: &Setup,
    model: &str,
    config: GeneratorConfig,
) -> Result<Generator, AppError> {
    let (policy, _) = load_policy(data, store, model)?;
    let landing = match store.flow(model).map_err(AppError::from)? {
        Some(flow) => {
            let trials = store
                .trials(&flow.trials)
                .map_err(AppError::from)?
                .unwrap_or_default();
            let pairs: Vec<(Vec<f64>, [f64; 2])> =
                trials.into_iter().map(|t| (t.params, t.landing)).collect();
            LandingModel::fit(setup, &pairs).map_err(|e| e.to_string())
        }
        None => Err("no flow".to_string()),
    };
    Ok(Generator {
        policy,
        landing,
        config,
    })
}

/// Draws a safe DA-MMP motion for `target` ([`Generator::generate`]).
pub fn sample_safe_throw(
    setup: &Setup,
    collision: &CollisionModel,
    generator: &Generator,
    target: [f64; 2],
    rng: &mut ChaCha8Rng,
) -> Result<GeneratedThrow, AppError> {
    generator
        .generate(setup, collision, target, rng)
        .map_err(|e| match e {
            GeneratorError::Unsafe { .. } => AppError::new(ErrorKind::Unsafe, e.to_string()),
            GeneratorError::NoLandingModel(_) => AppError::invalid(e.to_string()),
            GeneratorError::Learning(l) => learn_err(l),
        })
}

/// Where the trials after the pilot aim: the landing range stretched by the pilots'
/// mean landing/aim distance ratio, with [`COVER_MARGIN_M`] past each end.
pub fn aim_range(pilots: &[StoredTrial], r_min: f64, r_max: f64) -> Result<TargetRange, AppError> {
    let ratios: Vec<f64> = pilots
        .iter()
        .filter(|t| t.index < PILOT_TRIALS)
        .map(|t| t.landing[0].hypot(t.landing[1]) / t.target[0].hypot(t.target[1]))
        .filter(|k| k.is_finite() && *k > 0.2 && *k < 5.0)
        .collect();
    let k = if ratios.is_empty() {
        1.0
    } else {
        ratios.iter().sum::<f64>() / ratios.len() as f64
    };
    let (min, max) = THROW_RANGE_M;
    let lo = ((r_min - COVER_MARGIN_M) / k).clamp(min, max);
    let hi = ((r_max + COVER_MARGIN_M) / k).clamp(lo, max);
    TargetRange::new(lo, hi, 0.0).map_err(|e| AppError::invalid(e.to_string()))
}

/// How well a trial set's landing distances cover [r_min, r_max].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Coverage {
    pub landing_min_m: f64,
    pub landing_max_m: f64,
    /// Share of [r_min, r_max] between the nearest and the farthest landing.
    pub covered_fraction: f64,
    /// Largest distance interval inside [r_min, r_max] holding no landing, m.
    pub largest_gap_m: f64,
}

/// [`Coverage`] of `trials` over [r_min, r_max].
pub fn coverage(trials: &[StoredTrial], r_min: f64, r_max: f64) -> Coverage {
    let mut r: Vec<f64> = trials
        .iter()
        .map(|t| t.landing[0].hypot(t.landing[1]))
        .collect();
    r.sort_by(f64::total_cmp);
    let (lo, hi) = (
        r.first().copied().unwrap_or(f64::NAN),
        r.last().copied().unwrap_or(f64::NAN),
    );
    let span = (hi.min(r_max) - lo.max(r_min)).max(0.0);
    let mut edges = vec![r_min];
    edges.extend(r.iter().copied().filter(|v| (r_min..=r_max).contains(v)));
    edges.push(r_max);
    let gap = edges.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
    Coverage {
        landing_min_m: lo,
        landing_max_m: hi,
        covered_fraction: if r_max > r_min {
            span / (r_max - r_min)
        } else {
            1.0
        },
        largest_gap_m: gap,
    }
}

fn execution_json(e: &Execution, method: &str, resamples: usize, drag: Drag) -> serde_json::Value {
    json!({
        "landing": e.landing.xy, "target": e.target, "error_m": e.error_m, "success": e.success,
        "backend": e.backend, "seed": e.seed, "method": method, "resamples": resamples,
        "drag": drag.name(), "landing_kind": e.landing.kind, "release": e.release,
        "max_tracking_error_rad": e.max_tracking_error_rad,
    })
}

/// `dammp throw`.
pub fn throw(data: &Path, args: ThrowArgs) -> Result<Report, AppError> {
    check_distance(args.r).map_err(|e| AppError::invalid(format!("--r: {e}")))?;
    if !(args.angle.is_finite() && args.angle.abs() <= 180.0) {
        return Err(AppError::invalid("--angle must be within ±180 degrees"));
    }
    if args.max_samples == 0 || args.max_samples > 1000 {
        return Err(AppError::invalid("--max-samples must be in 1..=1000"));
    }
    let setup = Setup::load_default()?;
    let target = dammp_shared::task::target_xy(args.r, args.angle.to_radians());
    let (collision, sim) = planner_parts(&setup)?;
    let exec = backend(&setup, args.backend)?;
    let mut rng = ChaCha8Rng::seed_from_u64(args.seed);
    let mut refusals = Vec::new();
    let (request, resamples, method) = match args.method {
        Method::Dammp => {
            let model = args
                .model
                .as_deref()
                .ok_or_else(|| AppError::invalid("--method dammp needs --model"))?;
            let store = Store::open(data).map_err(AppError::from)?;
            let mut generator = load_generator(
                data,
                &store,
                &setup,
                model,
                args.generator.config(args.max_samples),
            )?;
            args.generator.apply(&mut generator.policy)?;
            let s = sample_safe_throw(&setup, &collision, &generator, target, &mut rng)?;
            refusals = s.refusals;
            (s.request, s.refused, "dammp")
        }
        Method::Planning2 | Method::Residual => {
            return Err(AppError::invalid(format!(
                "dammp throw runs dammp or planning; {} takes two attempts: use dammp evaluate or POST /api/throws",
                args.method
            )))
        }
        Method::Planning => {
            let stability = SimStability { backend: &sim };
            let planner = default_planner(&setup, &collision, &stability)?;
            let plan = planner
                .plan_target(args.r, args.angle.to_radians(), &mut rng)
                .map_err(|e| AppError::new(ErrorKind::Planning, e.to_string()))?;
            let req = ThrowRequest {
                trajectory: with_tail(&plan.trajectory, &setup.scene),
                release_step: plan.params.step_count(),
                target,
            };
            (req, 0, "planning")
        }
    };
    let drag = args.drag;
    let e = exec
        .execute(&request, args.seed, drag)
        .map_err(|e| AppError::new(ErrorKind::Execution, e.to_string()))?;
    let mut json = execution_json(&e, method, resamples, args.drag);
    json["refusals"] = json!(refusals);
    Ok(Report {
        text: format!(
            "{method} on {} (drag {}, seed {}): landed at [{:.4}, {:.4}] m, target [{:.4}, {:.4}] m, error {:.4} m: {} ({} resamples)",
            e.backend, args.drag.name(), e.seed, e.landing.xy[0], e.landing.xy[1], e.target[0], e.target[1], e.error_m,
            if e.success { "success" } else { "miss" }, resamples
        ),
        json,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn trial(index: usize, aim_r: f64, landing_r: f64) -> StoredTrial {
        StoredTrial {
            index,
            target: [aim_r, 0.0],
            landing: [landing_r, 0.0],
            ..Default::default()
        }
    }

    #[test]
    fn later_trials_aim_past_the_measured_shortfall() {
        // Pilots land 5 % short: aims stretch by 1/0.95 beyond the margins.
        let pilots: Vec<StoredTrial> = (0..PILOT_TRIALS)
            .map(|i| {
                let aim = 1.5 + 0.05 * i as f64;
                trial(i, aim, 0.95 * aim)
            })
            .collect();
        let r = aim_range(&pilots, 1.5, 2.0).unwrap();
        assert!((r.r_min_m - (1.5 - COVER_MARGIN_M) / 0.95).abs() < 1e-12);
        assert!((r.r_max_m - (2.0 + COVER_MARGIN_M) / 0.95).abs() < 1e-12);
        // Trials after the pilot do not change the ratio; without pilots it is 1.
        let mut more = pilots.clone();
        more.push(trial(PILOT_TRIALS, 2.0, 1.0));
        assert_eq!(aim_range(&more, 1.5, 2.0).unwrap(), r);
        let plain = aim_range(&[], 1.5, 2.0).unwrap();
        assert!((plain.r_min_m - 1.45).abs() < 1e-12 && (plain.r_max_m - 2.05).abs() < 1e-12);
    }

    #[test]
    fn coverage_reports_the_span_and_the_largest_hole() {
        let t: Vec<StoredTrial> = [1.4, 1.6, 1.65, 1.9]
            .iter()
            .enumerate()
            .map(|(i, &r)| trial(i, r, r))
            .collect();
        let c = coverage(&t, 1.5, 2.0);
        assert_eq!((c.landing_min_m, c.landing_max_m), (1.4, 1.9));
        assert!((c.covered_fraction - 0.8).abs() < 1e-12, "{c:?}");
        // Holes: 1.5-1.6, 1.6-1.65, 1.65-1.9 (the largest), 1.9-2.0.
        assert!((c.largest_gap_m - 0.25).abs() < 1e-12, "{c:?}");
    }
}
