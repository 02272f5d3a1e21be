//! What a training run records with its model, and the API shows: the autoencoder's
//! metrics (epochs, early stopping, Table II's reconstruction figures on the training
//! and held-out rows), the flow's (epochs, final loss, the landing model's fit on its
//! trials) and the adaptation state of a flow that learned from executed throws.
//!
//! Every field has a default, so a record written before a field existed still reads.

use serde::{Deserialize, Serialize};

/// Reconstruction quality of an autoencoder on a set of rows (the paper's Table II).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct Reconstruction {
    pub rows: usize,
    /// RMSE of the normalized parameters.
    pub rmse_normalized: f64,
    /// Length reconstruction error, percent of L.
    pub lre_percent: f64,
    /// Largest |L - L̂| in control steps.
    pub max_length_error_steps: f64,
}

/// An autoencoder's training record.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct AutoencoderMetrics {
    /// Epochs trained in all runs together.
    pub epochs: usize,
    /// The epoch of the lowest validation loss (the weights kept).
    pub best_epoch: usize,
    /// That loss (none before the first validation).
    pub best_val_loss: Option<f64>,
    /// Early stopping ended the training.
    pub stopped_early: bool,
    /// Seconds of the last run (a resumed run counts only its own).
    pub seconds_this_run: f64,
    /// Rows it trained on (the rest of the dataset is held out).
    pub train_rows: usize,
    pub held_out: Option<Reconstruction>,
    pub training: Option<Reconstruction>,
}

/// How well a landing model predicts the trials it was fitted on (leave-one-out).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct LandingModelFit {
    pub trials: usize,
    /// RMS of the leave-one-out distance residuals, m.
    pub loo_radial_rms_m: f64,
    /// RMS of the leave-one-out sideways residuals (azimuth error times distance), m.
    pub loo_lateral_rms_m: f64,
    /// RMS of the drag-free prediction's distance error, m (what the fit corrects).
    pub ballistic_radial_rms_m: f64,
    /// Mean executed-minus-planned azimuth, rad.
    pub mean_azimuth_offset_rad: f64,
    /// Distances the trials landed at, m (min, max).
    pub landing_range_m: (f64, f64),
}

/// One adaptation's record (`adaptation.runs` of a flow's metrics).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct AdaptationRun {
    /// Trials before and after.
    pub trials_before: usize,
    pub trials_after: usize,
    /// Fine-tuning epochs (0: the landing model only).
    pub epochs: usize,
    /// Flow epoch the fine-tune continued from.
    pub start_epoch: usize,
    /// Seconds of fine-tuning.
    #[serde(default)]
    pub seconds: f64,
    /// Landing distances the trials cover after it, m.
    pub landing_range_m: (f64, f64),
}

/// The adaptation state of a flow (`adaptation` of its metrics).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct AdaptationState {
    /// The trial set the flow was trained on before its first adaptation.
    pub base_trials: String,
    /// Finished adaptations, oldest first.
    pub runs: Vec<AdaptationRun>,
    /// An adaptation whose fine-tune has not finished.
    pub pending: Option<AdaptationRun>,
}

/// A flow's training record.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct FlowMetrics {
    /// Epochs trained in all runs together.
    pub epochs: usize,
    /// Mean training loss of the last 50 epochs.
    pub final_loss_mean_last_50: Option<f64>,
    /// Trials it learned from.
    pub trials: usize,
    /// Seconds of the last run.
    pub seconds_this_run: f64,
    /// The landing model fitted on its trials (none when it could not be fitted).
    pub landing_model: Option<LandingModelFit>,
    /// Present once the flow has learned from executed throws.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub adaptation: Option<AdaptationState>,
}

impl FlowMetrics {
    /// Adaptations it finished.
    pub fn adaptations(&self) -> usize {
        self.adaptation.as_ref().map_or(0, |a| a.runs.len())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_read_back_and_older_ones_take_defaults() {
        let m = FlowMetrics {
            epochs: 600,
            final_loss_mean_last_50: Some(0.87),
            trials: 16,
            seconds_this_run: 3.9,
            landing_model: Some(LandingModelFit {
                trials: 16,
                landing_range_m: (1.43, 2.01),
                ..LandingModelFit::default()
            }),
            adaptation: None,
        };
        let text = serde_json::to_string(&m).unwrap();
        assert!(!text.contains("adaptation"), "{text}");
        assert_eq!(serde_json::from_str::<FlowMetrics>(&text).unwrap(), m);
        // A record without the keys added later, and with keys since dropped.
        let old: AutoencoderMetrics =
            serde_json::from_str(r#"{"epochs": 121, "rmse": 0.01, "best_val_loss": null}"#)
                .unwrap();
        assert_eq!(old.epochs, 121);
        assert_eq!((old.best_val_loss, old.held_out), (None, None));
    }
}
