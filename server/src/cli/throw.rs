//! `dammp throw`: one throw by a method (DA-MMP or a motion-planning baseline), executed
//! on a backend and not stored, through the throw service of [`dammp_app`]: the same
//! attempts and safety check as `POST /api/throws`.
//!
//! DA-MMP throws come from [`dammp_core::generator`]: candidates from the flow, a joint-1
//! turn onto the target, a selection, the safety check. The choices are selectable
//! (`--aim`, `--selection`); the paper's generator is `--aim condition --selection
//! first`.

use dammp_store::DataHome;

use clap::Args;
use serde_json::json;

use super::output::{AppError, Report};
use dammp_app::models::GeneratorOptions;
use dammp_app::{ThrowService, ThrowSpec};
use dammp_shared::target::Target;
use dammp_shared::vocab::{Backend, Drag, Method};

#[derive(Debug, Args)]
pub struct ThrowArgs {
    /// Model with a trained flow (needed for `--method dammp`).
    #[arg(long)]
    pub model: Option<String>,
    /// `dammp`, `planning`, or a two-attempt baseline (`planning2`: a second plan for
    /// the target after a miss; `residual`: a second plan for the target moved against
    /// the first error). Every attempt passes the full safety check before it runs.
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

/// `dammp throw`.
pub fn throw(data: &DataHome, args: ThrowArgs) -> Result<Report, AppError> {
    let target = Target::from_polar_deg(args.r, args.angle)
        .map_err(|e| AppError::invalid(format!("--r/--angle: {e}")))?;
    if args.max_samples == 0 || args.max_samples > 1000 {
        return Err(AppError::invalid("--max-samples must be in 1..=1000"));
    }
    let service = ThrowService::new(data)?;
    let spec = ThrowSpec {
        target,
        method: args.method,
        backend: args.backend,
        drag: args.drag,
        seed: args.seed,
        model: args.model.clone(),
        made_by: None,
    };
    let generator = match args.method {
        Method::Dammp => {
            let model = args
                .model
                .as_deref()
                .ok_or_else(|| AppError::invalid("--method dammp needs --model"))?;
            let store = service.stores().get()?;
            let mut generator =
                service.load_generator(&*store, model, args.generator.config(args.max_samples))?;
            args.generator.apply(&mut generator.policy)?;
            Some(generator)
        }
        _ => None,
    };
    let thrown = service.run(&spec, generator.as_ref())?;
    let e = &thrown.execution;
    let refused = thrown.candidates_refused();
    let mut json = serde_json::to_value(e.result()).expect("plain data");
    json["method"] = json!(args.method);
    json["candidates_refused"] = json!(refused);
    json["refusals"] = json!(thrown.refusals);
    json["attempts"] = json!(thrown.attempts);
    let method = args.method;
    Ok(Report {
        text: format!(
            "{method} on {} (drag {}, seed {}): landed at [{:.4}, {:.4}] m, target [{:.4}, {:.4}] m, error {:.4} m: {} ({} attempts, {} candidates refused)",
            e.backend, args.drag.name(), e.seed, e.landing.xy[0], e.landing.xy[1], e.target[0], e.target[1], e.error_m,
            if e.success { "success" } else { "miss" }, thrown.attempts.len(), refused
        ),
        json,
    })
}
