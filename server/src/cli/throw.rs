//! `dammp collect` (executed trials for the flow) and `dammp throw` (one throw by
//! DA-MMP or by the motion-planning baseline, executed on a backend).
//!
//! Trial i of a set is planned from the stream (seed, i) exactly as `dammp plan` plans
//! throw i of a dataset, and executed with backend seed `seed * 1_000_003 + i`, so a
//! set is reproducible and an interrupted collection resumes with the missing indices.
//!
//! DA-MMP throws draw candidates from the flow one at a time in sampling order; the
//! first whose decoded trajectory (plus the settle-and-brake tail) passes the safety
//! check is executed. The selection uses nothing from the execution backend.
//! Off-axis targets (angle alpha) are thrown by conditioning on the target rotated onto
//! the x axis and adding alpha to joint 1 at every step (the scene's symmetry about the
//! base axis, brief "World frame").

use std::path::Path;

use clap::Args;
use dammp_shared::vmp::{Basis, VmpParams};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde_json::json;

use super::execute::{backend, BackendArg, DragArg};
use super::learn::{learn_err, load_autoencoder, model_dir, store_err, FlowSettings};
use super::output::{CliError, Report};
use crate::config::Setup;
use crate::learning::{LatentPolicy, Normalizer, VelocityNet};
use crate::planning::{
    with_tail, CollisionConfig, CollisionModel, PipelineConfig, Planner, TargetRange,
};
use crate::simulation::{Drag, Execution, SimBackend, SimStability, ThrowRequest};
use crate::store::{Store, StoredTrial};

#[derive(Debug, Args)]
pub struct CollectArgs {
    /// Name of the trial set (created, or resumed with the same settings).
    #[arg(long)]
    pub trials: String,
    #[arg(long, value_enum)]
    pub backend: BackendArg,
    /// Air drag; default off (the brief: off for data collection).
    #[arg(long, value_enum, default_value = "off")]
    pub drag: DragArg,
    #[arg(long, default_value_t = 60)]
    pub n: usize,
    #[arg(long, default_value_t = 1.5)]
    pub r_min: f64,
    #[arg(long, default_value_t = 2.0)]
    pub r_max: f64,
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
}

/// Which method throws.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Method {
    Dammp,
    Planning,
}

#[derive(Debug, Args)]
pub struct ThrowArgs {
    /// Model with a trained flow (needed for `--method dammp`).
    #[arg(long)]
    pub model: Option<String>,
    #[arg(long, value_enum, default_value = "dammp")]
    pub method: Method,
    /// Target distance from the base axis, m.
    #[arg(long)]
    pub r: f64,
    /// Target angle about the base axis, degrees.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub angle: f64,
    #[arg(long, value_enum)]
    pub backend: BackendArg,
    /// Air drag; default on (an evaluation throw).
    #[arg(long, value_enum, default_value = "on")]
    pub drag: DragArg,
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Candidates drawn at most when samples violate the safety check.
    #[arg(long, default_value_t = 16)]
    pub max_samples: usize,
    /// Override the guidance weight recorded with the flow.
    #[arg(long)]
    pub guidance: Option<f64>,
    /// Override the midpoint step recorded with the flow.
    #[arg(long)]
    pub step_size: Option<f64>,
}

pub(crate) fn drag_name(d: DragArg) -> &'static str {
    match d {
        DragArg::On => "on",
        DragArg::Off => "off",
    }
}

/// The collision model and the `sim` backend (for the stability filter) a
/// [`Planner`] borrows.
pub(crate) fn planner_parts(setup: &Setup) -> Result<(CollisionModel, SimBackend), CliError> {
    let collision = CollisionModel::new(setup, &CollisionConfig::default())
        .map_err(|e| CliError::new("config", e.to_string()))?;
    let sim = SimBackend::from_setup(setup).map_err(|e| CliError::new("config", e.to_string()))?;
    Ok((collision, sim))
}

/// `dammp collect`.
pub fn collect(data: &Path, as_json: bool, args: CollectArgs) -> Result<Report, CliError> {
    super::learn::check_name("trials", &args.trials)?;
    if args.n == 0 || args.n > 100_000 {
        return Err(CliError::invalid("--n must be in 1..=100000"));
    }
    let range = TargetRange::new(args.r_min, args.r_max, 0.0)
        .map_err(|e| CliError::invalid(e.to_string()))?;
    let setup = Setup::load_default()?;
    let (collision, sim) = planner_parts(&setup)?;
    let stability = SimStability { backend: &sim };
    let config = PipelineConfig::default();
    let planner = Planner::new(&setup, &collision, config.clone(), Some(&stability))
        .map_err(|e| CliError::new("config", e.to_string()))?;
    let exec = backend(&setup, args.backend)?;
    let mut store = Store::open(data).map_err(store_err)?;
    let settings = json!({"backend": exec.name(), "drag": drag_name(args.drag), "seed": args.seed,
                          "r_min": args.r_min, "r_max": args.r_max, "pipeline": config});
    store
        .create_or_resume_trials(&args.trials, &settings, args.n)
        .map_err(store_err)?;
    let done = store.trial_indices(&args.trials).map_err(store_err)?;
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
    for &i in &todo {
        let plan = planner
            .plan(args.seed, i as u64, &range)
            .map_err(|e| CliError::new("planning", e.to_string()))?;
        let request = ThrowRequest {
            trajectory: with_tail(&plan.trajectory, &setup.scene),
            release_step: plan.params.step_count(),
            target: plan.state.target_xy,
        };
        let seed = args.seed.wrapping_mul(1_000_003).wrapping_add(i as u64);
        let e = exec
            .execute(&request, seed, args.drag.into())
            .map_err(|e| CliError::new("execution", e.to_string()))?;
        successes += usize::from(e.success);
        store
            .insert_trials(
                &args.trials,
                &[StoredTrial {
                    index: i,
                    backend: e.backend.clone(),
                    seed,
                    drag: drag_name(args.drag).into(),
                    target: e.target,
                    landing: e.landing.xy,
                    error_m: e.error_m,
                    success: e.success,
                    steps: plan.params.step_count(),
                    params: plan.params.to_vec(),
                }],
            )
            .map_err(store_err)?;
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
        .map_err(store_err)?
        .unwrap_or_default();
    let hits = all.iter().filter(|t| t.success).count();
    let mean_err = all.iter().map(|t| t.error_m).sum::<f64>() / all.len().max(1) as f64;
    Ok(Report {
        text: format!(
            "trial set {}: {} trials on {} (drag {}), {} added; {} successes, mean landing error {:.3} m",
            args.trials, all.len(), exec.name(), drag_name(args.drag), todo.len(), hits, mean_err
        ),
        json: json!({"event": "done", "trials": args.trials, "stored": all.len(), "added": todo.len(),
                     "successes": hits, "mean_error_m": mean_err, "backend": exec.name()}),
    })
}

/// A model's policy (autoencoder decoder + flow) ready for sampling.
pub fn load_policy(
    data: &Path,
    store: &Store,
    model: &str,
) -> Result<(LatentPolicy, FlowSettings), CliError> {
    let (rec, ae, p_norm) = load_autoencoder(data, store, model)?;
    super::learn::require_vmp(&rec)?;
    let flow = store
        .flow(model)
        .map_err(store_err)?
        .filter(|f| f.status == "ready")
        .ok_or_else(|| {
            CliError::invalid(format!(
                "model `{model}` has no trained flow (run train-fm)"
            ))
        })?;
    let settings: FlowSettings = serde_json::from_value(flow.config["settings"].clone())
        .map_err(|e| CliError::new("store", e.to_string()))?;
    let norm = |key: &str| -> Result<Normalizer, CliError> {
        serde_json::from_value(flow.normalization[key].clone())
            .map_err(|e| CliError::new("store", e.to_string()))
    };
    let net = VelocityNet::new(&settings.flow, 0, candle_core::DType::F32).map_err(learn_err)?;
    net.params
        .load(&model_dir(data, model).join("flow.safetensors"))
        .map_err(learn_err)?;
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

/// The outcome of a DA-MMP throw before execution.
pub struct SampledThrow {
    pub request: ThrowRequest,
    /// The accepted candidate's 193 decoded VMP parameters.
    pub params: Vec<f64>,
    /// Candidates refused by the safety check before the accepted one.
    pub resamples: usize,
    pub refusals: Vec<String>,
}

/// Samples candidates for the target until one passes the safety check.
pub fn sample_safe_throw(
    setup: &Setup,
    collision: &CollisionModel,
    policy: &LatentPolicy,
    target: [f64; 2],
    max_samples: usize,
    rng: &mut ChaCha8Rng,
) -> Result<SampledThrow, CliError> {
    let (r, angle) = (target[0].hypot(target[1]), target[1].atan2(target[0]));
    let basis = Basis::default();
    let scene = &setup.scene;
    let stride = crate::safety::collision_stride(scene);
    let mut refusals = Vec::new();
    // Condition where the training landings lie, then turn joint 1 onto the target.
    let turn = angle - policy.landing_azimuth();
    for k in 0..max_samples {
        let p = policy
            .sample_params(policy.condition_at(r), 1, rng)
            .map_err(learn_err)?
            .remove(0);
        let params = match VmpParams::from_slice(&p) {
            Ok(v) => v,
            Err(e) => {
                refusals.push(format!("decoded parameters: {e}"));
                continue;
            }
        };
        let mut traj = params.evaluate(&basis, scene.control.rate_hz);
        for q in traj.q.iter_mut() {
            q[0] += turn;
        }
        let motion = with_tail(&traj, scene);
        let release = params.step_count();
        match crate::safety::check_trajectory(
            &setup.robot,
            scene,
            Some(collision),
            stride,
            Some(release),
            &motion,
        ) {
            Ok(()) => {
                return Ok(SampledThrow {
                    request: ThrowRequest {
                        trajectory: motion,
                        release_step: release,
                        target,
                    },
                    params: params.to_vec(),
                    resamples: k,
                    refusals,
                })
            }
            Err(v) => refusals.push(v.to_string()),
        }
    }
    Err(CliError::new(
        "unsafe",
        format!(
            "all {max_samples} sampled throws violated the safety check; last: {}",
            refusals.last().cloned().unwrap_or_default()
        ),
    ))
}

fn execution_json(
    e: &Execution,
    method: &str,
    resamples: usize,
    drag: DragArg,
) -> serde_json::Value {
    json!({
        "landing": e.landing.xy, "target": e.target, "error_m": e.error_m, "success": e.success,
        "backend": e.backend, "seed": e.seed, "method": method, "resamples": resamples,
        "drag": drag_name(drag), "landing_kind": e.landing.kind, "release": e.release,
        "max_tracking_error_rad": e.max_tracking_error_rad,
    })
}

/// `dammp throw`.
pub fn throw(data: &Path, args: ThrowArgs) -> Result<Report, CliError> {
    if !(args.r.is_finite() && (0.5..=3.0).contains(&args.r)) {
        return Err(CliError::invalid(format!(
            "--r {} m is outside 0.5..3.0 m",
            args.r
        )));
    }
    if !(args.angle.is_finite() && args.angle.abs() <= 180.0) {
        return Err(CliError::invalid("--angle must be within ±180 degrees"));
    }
    if args.max_samples == 0 || args.max_samples > 1000 {
        return Err(CliError::invalid("--max-samples must be in 1..=1000"));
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
                .ok_or_else(|| CliError::invalid("--method dammp needs --model"))?;
            let store = Store::open(data).map_err(store_err)?;
            let (mut policy, _) = load_policy(data, &store, model)?;
            if let Some(w) = args.guidance {
                policy.sampler.guidance_weight = w;
            }
            if let Some(h) = args.step_size {
                policy.sampler.step_size = h;
            }
            policy.sampler.steps().map_err(learn_err)?;
            let s = sample_safe_throw(
                &setup,
                &collision,
                &policy,
                target,
                args.max_samples,
                &mut rng,
            )?;
            refusals = s.refusals;
            (s.request, s.resamples, "dammp")
        }
        Method::Planning => {
            let stability = SimStability { backend: &sim };
            let planner = Planner::new(
                &setup,
                &collision,
                PipelineConfig::default(),
                Some(&stability),
            )
            .map_err(|e| CliError::new("config", e.to_string()))?;
            let plan = planner
                .plan_target(args.r, args.angle.to_radians(), &mut rng)
                .map_err(|e| CliError::new("planning", e.to_string()))?;
            let req = ThrowRequest {
                trajectory: with_tail(&plan.trajectory, &setup.scene),
                release_step: plan.params.step_count(),
                target,
            };
            (req, 0, "planning")
        }
    };
    let drag: Drag = args.drag.into();
    let e = exec
        .execute(&request, args.seed, drag)
        .map_err(|e| CliError::new("execution", e.to_string()))?;
    let mut json = execution_json(&e, method, resamples, args.drag);
    json["refusals"] = json!(refusals);
    Ok(Report {
        text: format!(
            "{method} on {} (drag {}, seed {}): landed at [{:.4}, {:.4}] m, target [{:.4}, {:.4}] m, error {:.4} m: {} ({} resamples)",
            e.backend, drag_name(args.drag), e.seed, e.landing.xy[0], e.landing.xy[1], e.target[0], e.target[1], e.error_m,
            if e.success { "success" } else { "miss" }, resamples
        ),
        json,
    })
}
