//! `dammp train-ae` and `dammp train-fm`: the trainings of [`crate::app::training`]
//! with their reports.

use std::path::Path;

use serde_json::{json, Value};

use super::output::{AppError, Report};
use crate::app::training::{self, TrainAeRequest, TrainFmRequest, Trained};
use crate::app::Progress;

fn done_json(t: &Trained) -> Value {
    json!({"event": "done", "model": t.model, "status": t.status(), "metrics": t.metrics})
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

/// `dammp train-ae`.
pub fn train_ae(data: &Path, as_json: bool, args: TrainAeRequest) -> Result<Report, AppError> {
    let t = training::train_ae(data, Progress::for_json(as_json), &args)?;
    let (m, h) = (&t.metrics, &t.metrics["held_out"]);
    Ok(Report {
        text: format!(
            "model {} ({}): {} epochs ({} this run, {:.1} s), best epoch {}; held-out ({} rows) normalized RMSE {:.4}, LRE {:.2} %",
            t.model, t.status(), m["epochs"], t.epochs_run, f(&m["seconds_this_run"]), m["best_epoch"],
            h["rows"], f(&h["rmse_normalized"]), f(&h["lre_percent"])
        ),
        json: done_json(&t),
    })
}

/// `dammp train-fm`.
pub fn train_fm(data: &Path, as_json: bool, args: TrainFmRequest) -> Result<Report, AppError> {
    let t = training::train_fm(data, Progress::for_json(as_json), &args)?;
    let (m, fit) = (&t.metrics, &t.metrics["landing_model"]);
    Ok(Report {
        text: format!(
            "flow of model {} on trials {} ({}): {} epochs ({} this run, {:.1} s), loss {:.4} (mean of the last 50 epochs){}",
            t.model, args.trials, t.status(), m["epochs"], t.epochs_run, f(&m["seconds_this_run"]),
            f(&m["final_loss_mean_last_50"]),
            if fit.is_null() { String::new() } else { format!(
                "; landing model on the trials (leave-one-out RMS): distance {:.1} cm, sideways {:.1} cm (drag-free prediction {:.1} cm)",
                100.0 * f(&fit["loo_radial_rms_m"]), 100.0 * f(&fit["loo_lateral_rms_m"]), 100.0 * f(&fit["ballistic_radial_rms_m"])) }
        ),
        json: done_json(&t),
    })
}
