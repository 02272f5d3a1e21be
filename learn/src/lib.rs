//! Stage II of DA-MMP (paper III-C): the motion-manifold autoencoder
//! over VMP parameter vectors and the conditional flow in its latent space that maps a
//! landing target to a throw.
//!
//! - [`normalization`]: per-feature standardisation stored with every model.
//! - [`mlp`]: seeded candle MLPs and their named variables ([`ParamSet`]).
//! - [`adam`]: Adam with coupled L2 weight decay (PyTorch's `Adam(weight_decay)`).
//! - [`autoencoder`]: the manifold autoencoder.
//! - [`flow`]: conditional flow matching, classifier-free guidance, midpoint sampling.
//! - [`training`]: the epoch loop with early stopping, checkpoints and resume.
//! - [`manifold`]: training data, held-out split and reconstruction metrics of the
//!   autoencoder.
//! - [`parameterization`]: VMP vectors or linear waypoints (the smoothness ablation).
//! - [`policy`]: flow training on executed trials and target -> parameter sampling.
//!
//! - [`fused`]: the CPU kernels training steps and sampling run on (candle's autograd
//!   remains the reference they are tested against, and the path for f64 models).
//!
//! Models are candle variables in f32 (f64 for gradient checks). Nothing here reads
//! the database or the command line; callers pass rows and directories.

pub mod adam;
pub mod autoencoder;
pub mod flow;
pub mod fused;
pub mod manifold;
pub mod mlp;
pub mod normalization;
pub mod parameterization;
pub mod policy;
pub mod training;

pub use adam::{Adam, AdamConfig};
pub use autoencoder::{Autoencoder, AutoencoderConfig};
pub use flow::{midpoint_integrate, FlowConfig, GuidedSampler, SamplerConfig, VelocityNet};
pub use manifold::{split_rows, AeObjective, ReconstructionMetrics};
pub use mlp::{Activation, Init, Mlp, ParamSet};
pub use normalization::Normalizer;
pub use parameterization::Parameterization;
pub use policy::{encode_latents, FlowObjective, LatentPolicy};
pub use training::{train, CheckpointDir, EpochRecord, TrainConfig, TrainOutcome, TrainState};

use std::path::PathBuf;

/// Errors of the learning module.
#[derive(Debug, thiserror::Error)]
pub enum LearningError {
    #[error("no training rows")]
    EmptyData,
    #[error("row {row} has {width} values, expected {expected}")]
    Width {
        row: usize,
        width: usize,
        expected: usize,
    },
    #[error("row {row} has a non-finite value")]
    NotFinite { row: usize },
    #[error("architecture: {0}")]
    Architecture(String),
    #[error("setting: {0}")]
    Setting(String),
    #[error("checkpoint {path}: {reason}")]
    Checkpoint { path: PathBuf, reason: String },
    #[error("{path}: {reason}")]
    Io { path: PathBuf, reason: String },
    #[error("training diverged (non-finite loss) in epoch {epoch}")]
    Diverged { epoch: usize },
    #[error("tensor: {0}")]
    Tensor(#[from] candle_core::Error),
}

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_fused;
#[cfg(test)]
mod tests_manifold;
