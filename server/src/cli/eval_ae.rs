//! `dammp eval-ae`: the reconstruction figures of [`dammp_app::reconstruction`] with
//! their report.

use dammp_store::DataHome;

use super::output::{AppError, Report};
use dammp_app::reconstruction::{eval_ae, EvalAeRequest};

/// `dammp eval-ae`.
pub fn run(data: &DataHome, args: EvalAeRequest) -> Result<Report, AppError> {
    let r = eval_ae(data, &args)?;
    let fmt = |v: Option<f64>| v.map_or("n/a (invalid L)".to_string(), |v| format!("{v:.1}"));
    let text = format!(
        "model {} (trained on {}) on dataset {} ({} rows{}): normalized RMSE {:.4}, LRE {:.3} % (worst |L - L̂| {:.2} steps), MSSD {} (stored throws {})",
        r.model,
        r.trained_on,
        r.dataset,
        r.rows,
        if r.includes_training_rows { ", includes training rows" } else { "" },
        r.rmse_normalized,
        r.lre_percent,
        r.max_length_error_steps,
        fmt(r.mssd_reconstructed),
        fmt(r.mssd_dataset),
    );
    Ok(Report {
        json: serde_json::to_value(&r).expect("plain data"),
        text,
    })
}
