//! The stored settings of the two trainings: the autoencoder's ([`AeSettings`]) and the
//! flow's ([`FlowSettings`]), each with the paper's and the quick preset. A model's
//! record keeps them, so a resumed or reloaded model uses exactly what it was trained
//! with.

use serde::{Deserialize, Serialize};

use dammp_learn::training::PlateauDecay;
use dammp_learn::{
    AdamConfig, AutoencoderConfig, FlowConfig, Init, Parameterization, SamplerConfig, TrainConfig,
};
use dammp_shared::vocab::Preset;

/// The held-out rows early stopping leaves out: about 1 % of planned throws (those
/// whose RRT took a detour) lie far off the manifold of the rest and would otherwise
/// decide which epoch is kept; twice their share is left out.
pub const VAL_TRIM: f64 = 0.02;

/// Autoencoder settings of a preset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AeSettings {
    pub autoencoder: AutoencoderConfig,
    pub training: TrainConfig,
    /// Fraction of the dataset held out for early stopping and the metrics.
    pub val_fraction: f64,
    /// Share of the held-out rows with the largest errors that early stopping and the
    /// rate decay leave out (`dammp_learn::manifold::trimmed_mean`); models stored
    /// before it existed read every row.
    #[serde(default)]
    pub val_trim: f64,
    /// Layout of the vectors the autoencoder learns (VMP unless the smoothness ablation
    /// asks for waypoints).
    #[serde(default)]
    pub parameterization: Parameterization,
}

impl AeSettings {
    /// paper: [256, 512, 256], d_z 64, Adam lr 1e-4 wd 1e-5, batch 256, up to 30 000
    /// epochs; patience 300 epochs (the paper gives none), the rate halved after 100
    /// epochs without a better held-out loss (down to 1e-6). quick: the same network
    /// with lr 1e-3 and at most 400 epochs, patience 50, halving after 20. Both add the
    /// linear path started at the principal axes of the bulk of the rows
    /// (`AutoencoderConfig::linear_skip`; `--plain` trains the paper's plain MLP), and
    /// both decay the weights decoupled (AdamW's form, `AdamConfig::decoupled_decay`):
    /// under the coupled form the MLPs beside the linear path, which the loss does not
    /// need at the start, shrank by about lr per step to subnormal values (1e-36 after
    /// 300 epochs on 9 000 throws, every epoch six times slower), so the autoencoder
    /// never left its linear start.
    pub fn preset(preset: Preset, seed: u64) -> Self {
        let (max_epochs, lr, patience, decay_patience) = match preset {
            Preset::Paper => (30_000, 1e-4, 300, 100),
            Preset::Quick => (400, 1e-3, 50, 20),
        };
        Self {
            autoencoder: AutoencoderConfig {
                linear_skip: true,
                ..AutoencoderConfig::default()
            },
            training: TrainConfig {
                max_epochs,
                batch_size: 256,
                adam: AdamConfig::new(lr, 1e-5).decoupled(),
                patience: Some(patience),
                checkpoint_every: 10,
                seed,
                lr_decay: Some(PlateauDecay {
                    factor: 0.5,
                    patience: decay_patience,
                    min_lr: 1e-6,
                }),
                fill_batch: false,
                cosine_final_fraction: None,
            },
            val_fraction: 0.1,
            val_trim: VAL_TRIM,
            parameterization: Parameterization::Vmp,
        }
    }
}

/// How landing conditions are scaled before the flow sees them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum ConditionScale {
    /// One scale for x and y (the larger spread): distances keep their proportions.
    Isotropic,
    /// x and y each standardised on its own spread.
    PerAxis,
}

fn per_axis() -> ConditionScale {
    ConditionScale::PerAxis
}

/// Flow settings of a preset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlowSettings {
    pub flow: FlowConfig,
    pub training: TrainConfig,
    pub sampler: SamplerConfig,
    /// Flows stored before this setting existed scaled per axis.
    #[serde(default = "per_axis")]
    pub condition_scale: ConditionScale,
}

impl FlowSettings {
    /// paper: [256, 512, 1024, 1024, 512, 256] Swish, Adam lr 3e-4 wd 1e-6, batch 450,
    /// 20 000 epochs, the weights started variance-preserving (`Init::Preserving`). From
    /// PyTorch's default start the signal through the six Swish layers falls to a
    /// standard deviation near 0.01 and the network stays nearly linear: on 60 `sim`
    /// trials and the 9 000-throw autoencoder its loss was still falling at 20 000
    /// epochs (0.64) and the paper's generator hit 1 of 30 targets (median error 38 cm);
    /// started variance-preserving, 0.22 and 22 of 30 (median 5 cm). quick: [256, 512,
    /// 512, 256], lr 1e-3, 6000 epochs (one batch of 60 trials per epoch: 1500 left the
    /// flow visibly undertrained), PyTorch's default start (loss 0.32 on the same
    /// trials, the paper's generator 9 of 30).
    pub fn preset(preset: Preset, latent_dim: usize, seed: u64) -> Self {
        let (hidden, lr, max_epochs, init) = match preset {
            Preset::Paper => (FlowConfig::default().hidden, 3e-4, 20_000, Init::Preserving),
            Preset::Quick => (vec![256, 512, 512, 256], 1e-3, 6000, Init::Torch),
        };
        Self {
            flow: FlowConfig {
                latent_dim,
                hidden,
                init,
                ..FlowConfig::default()
            },
            training: TrainConfig {
                max_epochs,
                batch_size: 450,
                adam: AdamConfig::new(lr, 1e-6),
                patience: None,
                checkpoint_every: 100,
                seed,
                lr_decay: None,
                fill_batch: false,
                cosine_final_fraction: None,
            },
            sampler: SamplerConfig::default(),
            condition_scale: ConditionScale::Isotropic,
        }
    }
}
