//! The motion-manifold autoencoder (paper III-C, brief step 9): the normalized
//! 193-number VMP vector p -> MLP encoder -> latent z (d_z = 64) -> mirrored MLP
//! decoder -> p̂, trained on the mean squared reconstruction error.
//!
//! Encoder layers are `input, hidden..., latent`; the decoder mirrors them. LeakyReLU
//! follows every layer except the encoder's and decoder's last, so the latent space and
//! the reconstruction are unbounded.

use std::path::Path;

use candle_core::{DType, Device, Tensor};
use serde::{Deserialize, Serialize};

use super::mlp::{Activation, Mlp, ParamSet};
use super::LearningError;

/// Architecture of the autoencoder.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AutoencoderConfig {
    /// Width of p (193 for the VMP parameterization).
    pub input_dim: usize,
    /// Encoder hidden widths; the paper uses [256, 512, 256].
    pub hidden: Vec<usize>,
    /// d_z; the paper uses 64.
    pub latent_dim: usize,
    /// LeakyReLU negative slope (PyTorch's default, 0.01).
    pub leaky_slope: f64,
}

impl Default for AutoencoderConfig {
    /// The paper's network (section IV-A, "Policy Learning Details").
    fn default() -> Self {
        Self {
            input_dim: dammp_shared::vmp::PARAM_LEN,
            hidden: vec![256, 512, 256],
            latent_dim: 64,
            leaky_slope: 0.01,
        }
    }
}

/// Encoder and decoder with their variables.
pub struct Autoencoder {
    pub config: AutoencoderConfig,
    pub params: ParamSet,
    encoder: Mlp,
    decoder: Mlp,
}

impl Autoencoder {
    /// A freshly initialised autoencoder (weights from `seed`).
    pub fn new(config: &AutoencoderConfig, seed: u64, dtype: DType) -> Result<Self, LearningError> {
        if config.latent_dim == 0 || config.input_dim == 0 {
            return Err(LearningError::Architecture(
                "input and latent widths must be positive".into(),
            ));
        }
        let mut params = ParamSet::new(seed, dtype);
        let act = Activation::LeakyRelu {
            slope: config.leaky_slope,
        };
        let mut enc_dims = vec![config.input_dim];
        enc_dims.extend(&config.hidden);
        enc_dims.push(config.latent_dim);
        let dec_dims: Vec<usize> = enc_dims.iter().rev().copied().collect();
        let encoder = Mlp::new(&mut params, "encoder", &enc_dims, act)?;
        let decoder = Mlp::new(&mut params, "decoder", &dec_dims, act)?;
        Ok(Self {
            config: config.clone(),
            params,
            encoder,
            decoder,
        })
    }

    /// Builds the architecture and loads its weights from a safetensors file.
    pub fn load(config: &AutoencoderConfig, path: &Path) -> Result<Self, LearningError> {
        let ae = Self::new(config, 0, DType::F32)?;
        ae.params.load(path)?;
        Ok(ae)
    }

    pub fn encode(&self, p: &Tensor) -> candle_core::Result<Tensor> {
        self.encoder.forward(p)
    }

    pub fn decode(&self, z: &Tensor) -> candle_core::Result<Tensor> {
        self.decoder.forward(z)
    }

    pub fn reconstruct(&self, p: &Tensor) -> candle_core::Result<Tensor> {
        self.decode(&self.encode(p)?)
    }

    /// Mean over rows and features of (p̂ - p)².
    pub fn loss(&self, p: &Tensor) -> candle_core::Result<Tensor> {
        (self.reconstruct(p)? - p)?.sqr()?.mean_all()
    }

    /// Encoder and decoder on detached weights, for evaluation without a graph.
    pub fn inference(&self) -> (Mlp, Mlp) {
        (self.encoder.detached(), self.decoder.detached())
    }
}

/// Rows of normalized values as an (n x width) f32 tensor.
pub fn rows_tensor(values: Vec<f32>, width: usize) -> Result<Tensor, LearningError> {
    let n = values.len() / width.max(1);
    Ok(Tensor::from_vec(values, (n, width), &Device::Cpu)?)
}
