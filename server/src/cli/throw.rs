//! `dammp throw`: one throw by DA-MMP or by the motion-planning baseline, executed on a
//! backend, through the throw service of [`dammp_app`].
//!
//! DA-MMP throws come from [`dammp_core::generator`]: candidates from the flow, a joint-1
//! turn onto the target, a selection, the safety check. The choices are selectable
//! (`--aim`, `--selection`); the paper's generator is `--aim condition --selection
//! first`.

use std::path::Path;

use clap::Args;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde_json::json;

use super::output::{AppError, Report};
use dammp_app::models::GeneratorOptions;
use dammp_app::{ErrorKind, MotionSource, ThrowService};
use dammp_core::simulation::Execution;
use dammp_shared::target::Target;
use dammp_shared::vocab::{Backend, Drag, Method};
use dammp_store::Store;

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
    pub generator: GeneratorOptions,
}

/// The execution's answer with the method and its refused candidates.
fn execution_json(e: &Execution, method: &str, resamples: usize) -> serde_json::Value {
    let mut json = serde_json::to_value(e.result()).expect("plain data");
    json["method"] = json!(method);
    json["resamples"] = json!(resamples);
    json
}

/// `dammp throw`.
pub fn throw(data: &Path, args: ThrowArgs) -> Result<Report, AppError> {
    let target = Target::from_polar_deg(args.r, args.angle)
        .map_err(|e| AppError::invalid(format!("--r/--angle: {e}")))?
        .xy();
    if args.max_samples == 0 || args.max_samples > 1000 {
        return Err(AppError::invalid("--max-samples must be in 1..=1000"));
    }
    let service = ThrowService::new(data)?;
    let parts = service.parts();
    let exec = service.backend(args.backend);
    let mut rng = ChaCha8Rng::seed_from_u64(args.seed);
    let mut refusals = Vec::new();
    let (request, resamples, method) = match args.method {
        Method::Dammp => {
            let model = args
                .model
                .as_deref()
                .ok_or_else(|| AppError::invalid("--method dammp needs --model"))?;
            let store = Store::open(data).map_err(AppError::from)?;
            let mut generator =
                service.load_generator(&store, model, args.generator.config(args.max_samples))?;
            args.generator.apply(&mut generator.policy)?;
            let s = parts.generate(&generator, target, &mut rng)?;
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
            let planner = parts.default_planner()?;
            let motion = parts.motion(&MotionSource::Plan(&planner), target, target, &mut rng)?;
            (motion.request, 0, "planning")
        }
    };
    let drag = args.drag;
    let e = exec
        .execute(&request, args.seed, drag)
        .map_err(|e| AppError::from_source(ErrorKind::Execution, e))?;
    let mut json = execution_json(&e, method, resamples);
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
