//! `dammp import-landing`: takes back the landing a camera measured for a throw that was
//! exported with `dammp export-trajectory` and played on a real arm, and stores it as
//! a trial (backend `hardware`) that flow matching can train on like simulated ones.

use dammp_store::DataHome;

use clap::Args;
use dammp_shared::task::{is_success, landing_error};
use serde_json::json;

use super::output::{parse_list, AppError, Report};
use dammp_app::ErrorKind;
use dammp_core::config::Setup;
use dammp_store::StoredTrial;

/// Backend name of imported trials.
pub const HARDWARE_BACKEND: &str = "hardware";

#[derive(Debug, Args)]
pub struct ImportArgs {
    /// Trial set to add the measured throw to (created if missing).
    #[arg(long)]
    pub trials: String,
    /// Dataset the throw was exported from.
    #[arg(long)]
    pub dataset: String,
    /// Index of the throw in the dataset.
    #[arg(long)]
    pub index: usize,
    /// Measured landing x,y in the world frame (m), where the ring centre crossed the
    /// peg's top height.
    #[arg(long, allow_hyphen_values = true)]
    pub landing: String,
    /// Identifier of the execution (recorded as the trial's seed).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
}

pub fn run(data: &DataHome, args: ImportArgs) -> Result<Report, AppError> {
    let xy = parse_list(&args.landing, 2, "--landing")?;
    if xy.iter().any(|v| v.abs() > 20.0) {
        return Err(AppError::invalid(
            "--landing: coordinates beyond 20 m are not a landing",
        ));
    }
    if args.trials.trim().is_empty() || args.trials.len() > 128 {
        return Err(AppError::invalid("--trials must be 1 to 128 characters"));
    }
    let setup = Setup::load_default()?;
    let mut store = dammp_store::open(data)?;
    let throw = store.throw(&args.dataset, args.index)?;
    let landing = [xy[0], xy[1]];
    let existing = store.trial_set(&args.trials)?;
    if let Some(info) = &existing {
        if info.settings["backend"] != HARDWARE_BACKEND {
            return Err(AppError::invalid(format!(
                "trial set `{}` holds {} trials, not imported hardware landings",
                args.trials, info.settings["backend"]
            )));
        }
    }
    let index = store
        .trial_indices(&args.trials)?
        .into_iter()
        .max()
        .map_or(0, |i| i + 1);
    store.create_or_resume_trials(
        &args.trials,
        &json!({"backend": HARDWARE_BACKEND}),
        index + 1,
    )?;
    let error_m = landing_error(landing, throw.target);
    let trial = StoredTrial {
        index,
        backend: HARDWARE_BACKEND.into(),
        seed: args.seed,
        drag: "on".into(),
        target: throw.target,
        landing,
        error_m,
        success: is_success(landing, throw.target, setup.scene.success_radius_m()),
        steps: throw.steps,
        params: throw.params.clone(),
        ..Default::default()
    };
    store.insert_trials(&args.trials, std::slice::from_ref(&trial))?;
    Ok(Report {
        text: format!(
            "stored trial {} of `{}`: landing [{:.4}, {:.4}] m, target [{:.4}, {:.4}] m, error {:.4} m ({})",
            index,
            args.trials,
            landing[0],
            landing[1],
            throw.target[0],
            throw.target[1],
            error_m,
            if trial.success { "success" } else { "miss" }
        ),
        json: json!({
            "trials": args.trials,
            "index": index,
            "dataset": args.dataset,
            "throw_index": args.index,
            "landing": landing,
            "target": throw.target,
            "error_m": error_m,
            "success": trial.success,
            "backend": HARDWARE_BACKEND,
            "seed": args.seed,
        }),
    })
}

/// `dammp trials NAME`: the stored trials of a set.
pub fn list_trials(data: &DataHome, name: &str) -> Result<Report, AppError> {
    let store = dammp_store::open(data)?;
    let trials = store.trials(name)?.ok_or_else(|| {
        AppError::new(ErrorKind::NotFound, format!("no trial set named `{name}`"))
    })?;
    let successes = trials.iter().filter(|t| t.success).count();
    let mut text = format!(
        "{:>6} {:>9} {:>6} {:>9} {:>9} {:>9} {:>9} {:>8}\n",
        "index", "backend", "drag", "target_x", "target_y", "landing_x", "landing_y", "error_m"
    );
    for t in &trials {
        text += &format!(
            "{:>6} {:>9} {:>6} {:>9.4} {:>9.4} {:>9.4} {:>9.4} {:>8.4}\n",
            t.index,
            t.backend,
            t.drag,
            t.target[0],
            t.target[1],
            t.landing[0],
            t.landing[1],
            t.error_m
        );
    }
    text += &format!(
        "{} successful\n",
        dammp_shared::stats::Rate::new(successes, trials.len()).label()
    );
    let rows: Vec<_> = trials
        .iter()
        .map(|t| {
            json!({"index": t.index, "backend": t.backend, "seed": t.seed, "drag": t.drag,
                   "target": t.target, "landing": t.landing, "error_m": t.error_m,
                   "success": t.success, "steps": t.steps})
        })
        .collect();
    Ok(Report {
        json: json!({"trials": name, "count": trials.len(), "successes": successes,
            "ci95": dammp_shared::stats::wilson(successes, trials.len(), dammp_shared::stats::Z95),
            "rows": rows}),
        text,
    })
}
