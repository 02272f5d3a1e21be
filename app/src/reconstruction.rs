//! An autoencoder evaluation (`dammp eval-ae`): reconstruction quality of a trained autoencoder on any dataset of
//! planned throws (typically one planned with another seed, so every row is unseen):
//! the paper's Table II metrics (normalized parameter RMSE, LRE) and Table III's
//! smoothness (MSSD of the reconstructed joint paths, beside the MSSD of the stored
//! throws themselves).

use dammp_store::DataHome;

use serde::Serialize;

use super::models::{dataset_rows, learn_err, load_autoencoder, model_parameterization};
use super::AppError;
use dammp_learn::manifold::reconstruct_rows;
use dammp_learn::ReconstructionMetrics;

#[derive(Debug)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct EvalAeRequest {
    /// A model whose autoencoder has finished training.
    #[cfg_attr(feature = "cli", arg(long))]
    pub model: String,
    /// Dataset of planned throws to reconstruct.
    #[cfg_attr(feature = "cli", arg(long))]
    pub dataset: String,
    /// Use only the first N throws of the dataset.
    #[cfg_attr(feature = "cli", arg(long))]
    pub rows: Option<usize>,
}

/// A model's reconstruction figures on a dataset.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Reconstruction {
    pub model: String,
    /// The dataset the model was trained on.
    pub trained_on: String,
    pub dataset: String,
    pub rows: usize,
    pub rmse_normalized: f64,
    pub lre_percent: f64,
    pub max_length_error_steps: f64,
    /// Mean MSSD of the reconstructed and of the stored paths (None: some L invalid).
    pub mssd_reconstructed: Option<f64>,
    pub mssd_dataset: Option<f64>,
    /// MSSD of each reconstructed path, in the dataset's order (empty when some L is
    /// invalid): what a paired comparison of two parameterizations on the same throws
    /// reads.
    pub mssd_reconstructed_per_throw: Vec<f64>,
    pub includes_training_rows: bool,
    pub parameterization: &'static str,
}

/// Reconstructs a dataset with a model's autoencoder (`dammp eval-ae`).
pub fn eval_ae(data: &DataHome, args: &EvalAeRequest) -> Result<Reconstruction, AppError> {
    let store = dammp_store::open(data).map_err(AppError::from)?;
    let (record, ae, norm) = load_autoencoder(data, &*store, &args.model)?;
    let layout = model_parameterization(&record);
    let rate_hz = dammp_core::config::Setup::load_default()?
        .scene
        .control
        .rate_hz;
    let rows = dataset_rows(&*store, &args.dataset, args.rows, layout, rate_hz)?;
    if rows.is_empty() {
        return Err(AppError::invalid(format!(
            "dataset `{}` holds no throws",
            args.dataset
        )));
    }
    let metrics = ReconstructionMetrics::measure(&ae, &norm, &rows).map_err(learn_err)?;
    let rec = reconstruct_rows(&ae, &norm, &rows).map_err(learn_err)?;
    let each_mssd = |set: &[Vec<f64>]| -> Option<Vec<f64>> {
        let values: Vec<f64> = set
            .iter()
            .filter_map(|p| layout.mssd(p, rate_hz).ok())
            .collect();
        (values.len() == set.len()).then_some(values)
    };
    let mean = |v: &Vec<f64>| v.iter().sum::<f64>() / v.len() as f64;
    let rec_each = each_mssd(&rec);
    let (mssd_rec, mssd_data) = (
        rec_each.as_ref().map(mean),
        each_mssd(&rows).as_ref().map(mean),
    );
    Ok(Reconstruction {
        model: args.model.clone(),
        trained_on: record.dataset.clone(),
        dataset: args.dataset.clone(),
        rows: metrics.rows,
        rmse_normalized: metrics.rmse_normalized,
        lre_percent: metrics.lre_percent,
        max_length_error_steps: metrics.max_length_error_steps,
        mssd_reconstructed: mssd_rec,
        mssd_dataset: mssd_data,
        mssd_reconstructed_per_throw: rec_each.unwrap_or_default(),
        includes_training_rows: record.dataset == args.dataset,
        parameterization: layout.name(),
    })
}
