//! `dammp eval-ae`: reconstruction quality of a trained autoencoder on any dataset of
//! planned throws (typically one planned with another seed, so every row is unseen):
//! the paper's Table II metrics (normalized parameter RMSE, LRE) and Table III's
//! smoothness (MSSD of the reconstructed joint paths, beside the MSSD of the stored
//! throws themselves).

use std::path::Path;

use clap::Args;
use serde_json::json;

use super::learn::{learn_err, load_autoencoder, model_parameterization};
use super::output::{AppError, Report};
use crate::app::ErrorKind;
use crate::learning::manifold::reconstruct_rows;
use crate::learning::ReconstructionMetrics;
use crate::store::{Store, StoreError};

#[derive(Debug, Args)]
pub struct EvalAeArgs {
    /// A model whose autoencoder has finished training.
    #[arg(long)]
    pub model: String,
    /// Dataset of planned throws to reconstruct.
    #[arg(long)]
    pub dataset: String,
    /// Use only the first N throws of the dataset.
    #[arg(long)]
    pub rows: Option<usize>,
}

/// `dammp eval-ae`.
pub fn run(data: &Path, args: EvalAeArgs) -> Result<Report, AppError> {
    let store = Store::open(data).map_err(AppError::from)?;
    let (record, ae, norm) = load_autoencoder(data, &store, &args.model)?;
    let info = store.dataset(&args.dataset).map_err(|e| match e {
        StoreError::UnknownDataset(_) => AppError::new(ErrorKind::NotFound, e.to_string()),
        e => e.into(),
    })?;
    let limit = args.rows.unwrap_or(info.stored).min(info.stored);
    let rows: Vec<Vec<f64>> = store
        .throws(&args.dataset, 0, limit)
        .map_err(AppError::from)?
        .into_iter()
        .map(|t| t.params)
        .collect();
    let layout = model_parameterization(&record);
    let rate_hz = crate::config::Setup::load_default()?.scene.control.rate_hz;
    let rows = layout.from_vmp_rows(&rows, rate_hz).map_err(learn_err)?;
    if rows.is_empty() {
        return Err(AppError::invalid(format!(
            "dataset `{}` holds no throws",
            args.dataset
        )));
    }
    let metrics = ReconstructionMetrics::measure(&ae, &norm, &rows).map_err(learn_err)?;
    let rec = reconstruct_rows(&ae, &norm, &rows).map_err(learn_err)?;
    let mean_mssd = |set: &[Vec<f64>]| -> Option<f64> {
        let values: Vec<f64> = set
            .iter()
            .filter_map(|p| layout.mssd(p, rate_hz).ok())
            .collect();
        (values.len() == set.len()).then(|| values.iter().sum::<f64>() / values.len() as f64)
    };
    let (mssd_rec, mssd_data) = (mean_mssd(&rec), mean_mssd(&rows));
    let same_data = record.dataset == args.dataset;
    let fmt = |v: Option<f64>| v.map_or("n/a (invalid L)".to_string(), |v| format!("{v:.1}"));
    let text = format!(
        "model {} (trained on {}) on dataset {} ({} rows{}): normalized RMSE {:.4}, LRE {:.3} % (worst |L - L̂| {:.2} steps), MSSD {} (stored throws {})",
        args.model,
        record.dataset,
        args.dataset,
        metrics.rows,
        if same_data { ", includes training rows" } else { "" },
        metrics.rmse_normalized,
        metrics.lre_percent,
        metrics.max_length_error_steps,
        fmt(mssd_rec),
        fmt(mssd_data),
    );
    Ok(Report {
        json: json!({
            "model": args.model, "trained_on": record.dataset, "dataset": args.dataset,
            "rows": metrics.rows, "rmse_normalized": metrics.rmse_normalized,
            "lre_percent": metrics.lre_percent,
            "max_length_error_steps": metrics.max_length_error_steps,
            "mssd_reconstructed": mssd_rec, "mssd_dataset": mssd_data,
            "includes_training_rows": same_data, "parameterization": layout.name(),
        }),
        text,
    })
}
