//! The motion-manifold autoencoder (paper III-C): the normalized
//! 193-number VMP vector p -> MLP encoder -> latent z (d_z = 64) -> mirrored MLP
//! decoder -> p̂, trained on the mean squared reconstruction error.
//!
//! Encoder layers are `input, hidden..., latent`; the decoder mirrors them. LeakyReLU
//! follows every layer except the encoder's and decoder's last, so the latent space and
//! the reconstruction are unbounded.
//!
//! With `linear_skip` each half also has a bias-free linear path beside its MLP:
//! z = A p + MLP_enc(p) and p̂ = B z + MLP_dec(z). [`Autoencoder::init_principal_axes`]
//! sets A to the top d_z principal axes of the bulk of the training rows (B = Aᵀ) and
//! zeroes the last layer of both MLPs, so training starts from the best linear
//! autoencoder of the bulk (PCA) and the MLPs learn the nonlinear remainder. Planned
//! throws lie close to a linear subspace, which a plain MLP started from random weights
//! approaches only after very long training; the skip keeps the paper's layer sizes,
//! optimizer and latent width.
//!
//! "The bulk": the few throws whose path needed the RRT's detour (about 3 % of a
//! dataset) sit far off that subspace (single parameters up to 40 standard deviations
//! out) and carry most of the variance the axes would otherwise chase: on 9 000 throws,
//! the top 64 axes of all rows leave a normalized RMSE of 0.003 on 100 held-out
//! throws, the top 64 of the rows that remain once those far out are set aside about
//! 2e-8 (on 900 throws and 32 axes, 0.0019 and 1.5e-4). [`principal_axes_of_bulk`]
//! does that one trimming pass; the detours are the MLPs' to learn.

use std::path::Path;

use candle_core::{DType, Device, Tensor};
use serde::{Deserialize, Serialize};

use candle_nn::{Linear, Module};

use super::fused::gemm::{matmul, View};
use super::fused::{backward, forward, squared_error, with_params, MlpSlots, Trace};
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
    /// Linear paths beside the MLPs (see the module documentation); false is the
    /// paper's plain network.
    #[serde(default)]
    pub linear_skip: bool,
}

impl Default for AutoencoderConfig {
    /// The paper's network (section IV-A, "Policy Learning Details").
    fn default() -> Self {
        Self {
            input_dim: dammp_shared::vmp::PARAM_LEN,
            hidden: vec![256, 512, 256],
            latent_dim: 64,
            leaky_slope: 0.01,
            linear_skip: false,
        }
    }
}

/// One half of the autoencoder: an MLP with an optional bias-free linear path.
#[derive(Debug, Clone)]
pub struct Coder {
    mlp: Mlp,
    skip: Option<Linear>,
}

impl Coder {
    pub fn forward(&self, x: &Tensor) -> candle_core::Result<Tensor> {
        let y = self.mlp.forward(x)?;
        match &self.skip {
            Some(l) => y + l.forward(x)?,
            None => Ok(y),
        }
    }

    /// The same map on detached weights (no autograd graph).
    pub fn detached(&self) -> Self {
        Self {
            mlp: self.mlp.detached(),
            skip: self
                .skip
                .as_ref()
                .map(|l| Linear::new(l.weight().detach(), None)),
        }
    }
}

/// Encoder and decoder with their variables.
pub struct Autoencoder {
    pub config: AutoencoderConfig,
    pub params: ParamSet,
    encoder: Coder,
    decoder: Coder,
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
        let (encoder, decoder) = if config.linear_skip {
            let (d, k) = (config.input_dim, config.latent_dim);
            let a = params.linear_weight("encoder.skip.weight", k, d)?;
            let b = params.linear_weight("decoder.skip.weight", d, k)?;
            (
                Coder {
                    mlp: encoder,
                    skip: Some(a),
                },
                Coder {
                    mlp: decoder,
                    skip: Some(b),
                },
            )
        } else {
            (
                Coder {
                    mlp: encoder,
                    skip: None,
                },
                Coder {
                    mlp: decoder,
                    skip: None,
                },
            )
        };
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
    pub fn inference(&self) -> (Coder, Coder) {
        (self.encoder.detached(), self.decoder.detached())
    }

    /// Starts a `linear_skip` autoencoder at the principal-component projection of
    /// `train` (normalized rows, n x input_dim, zero mean by construction): A = top
    /// d_z eigenvectors of the covariance as rows, B = Aᵀ, and the last layer of both
    /// MLPs zero, so reconstruct(p) = AᵀA p. Deterministic in the data.
    pub fn init_principal_axes(&self, train: &Tensor) -> Result<(), LearningError> {
        if !self.config.linear_skip {
            return Err(LearningError::Architecture(
                "principal-axis start needs linear_skip".into(),
            ));
        }
        let axes = principal_axes_of_bulk(train, self.config.latent_dim)?;
        let (d, k) = (self.config.input_dim, self.config.latent_dim);
        let dt = self.params.dtype;
        let a = Tensor::from_vec(axes, (k, d), &Device::Cpu)?.to_dtype(dt)?;
        self.params.set("encoder.skip.weight", &a)?;
        self.params
            .set("decoder.skip.weight", &a.t()?.contiguous()?)?;
        let last = self.config.hidden.len();
        for half in ["encoder", "decoder"] {
            for part in ["weight", "bias"] {
                let name = format!("{half}.l{last}.{part}");
                let zero = self.params.get(&name)?.as_tensor().zeros_like()?;
                self.params.set(&name, &zero)?;
            }
        }
        Ok(())
    }
}

/// The top `k` eigenvectors (row-major, k x d, by decreasing eigenvalue) of XᵀX / n for
/// the rows of `x` (n x d), computed in f64.
pub fn principal_axes(x: &Tensor, k: usize) -> Result<Vec<f64>, LearningError> {
    let (n, d) = x.dims2()?;
    if n == 0 || k > d {
        return Err(LearningError::Architecture(format!(
            "{k} principal axes of {n} rows of width {d}"
        )));
    }
    let x = x.to_dtype(DType::F64)?;
    let cov: Vec<f64> = (x.t()?.matmul(&x)? / n as f64)?.flatten_all()?.to_vec1()?;
    let eig = nalgebra::SymmetricEigen::new(nalgebra::DMatrix::from_row_slice(d, d, &cov));
    let mut order: Vec<usize> = (0..d).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[j].total_cmp(&eig.eigenvalues[i]));
    let mut out = Vec::with_capacity(k * d);
    for &i in &order[..k] {
        out.extend(eig.eigenvectors.column(i).iter());
    }
    Ok(out)
}

/// A row counts as off the bulk when its squared residual from the first fit's axes is
/// more than this many times the median row's.
pub const BULK_RESIDUAL_FACTOR: f64 = 25.0;

/// A row counts as off the bulk when its mean square (of standardized values) is more
/// than this many times the median row's: a few rows far out can take axes of their
/// own and then have no residual at all. Ordinary planned throws stay within 3 times
/// the median (the 90th percentile is 2.8 times it), detours reach 100.
pub const BULK_NORM_FACTOR: f64 = 4.0;

/// Residuals (mean square per value) below this are never set aside: rows already
/// reconstructed to about 1e-4 per value are part of the bulk even when the median
/// is exactly zero.
const BULK_RESIDUAL_FLOOR: f64 = 1e-8;

/// The top `k` principal axes (as [`principal_axes`]) of the bulk of the rows of `x`:
/// rows whose mean square exceeds [`BULK_NORM_FACTOR`] times the median row's, or whose
/// residual from the top `k` axes of all rows exceeds [`BULK_RESIDUAL_FACTOR`] times the
/// median residual, are set aside and the axes are fitted again on the rest (one pass;
/// all rows when none is set aside or fewer than `k` would remain).
pub fn principal_axes_of_bulk(x: &Tensor, k: usize) -> Result<Vec<f64>, LearningError> {
    let axes = principal_axes(x, k)?;
    let (n, d) = x.dims2()?;
    let rows: Vec<Vec<f64>> = x.to_dtype(DType::F64)?.to_vec2()?;
    let residual = |r: &[f64]| -> f64 {
        let mut rest = r.to_vec();
        for a in axes.chunks(d) {
            let c: f64 = a.iter().zip(r).map(|(a, v)| a * v).sum();
            rest.iter_mut().zip(a).for_each(|(v, a)| *v -= c * a);
        }
        rest.iter().map(|v| v * v).sum::<f64>() / d as f64
    };
    let median = |v: &[f64]| {
        let mut sorted = v.to_vec();
        sorted.sort_by(f64::total_cmp);
        sorted[n / 2]
    };
    let res: Vec<f64> = rows.iter().map(|r| residual(r)).collect();
    let ms: Vec<f64> = rows
        .iter()
        .map(|r| r.iter().map(|v| v * v).sum::<f64>() / d as f64)
        .collect();
    let res_limit = (BULK_RESIDUAL_FACTOR * median(&res)).max(BULK_RESIDUAL_FLOOR);
    let ms_limit = BULK_NORM_FACTOR * median(&ms);
    let kept: Vec<f64> = rows
        .iter()
        .zip(res.iter().zip(&ms))
        .filter(|(_, (&e, &m))| e <= res_limit && m <= ms_limit)
        .flat_map(|(r, _)| r.iter().copied())
        .collect();
    let n_kept = kept.len() / d;
    if n_kept == n || n_kept < k.max(1) {
        return Ok(axes);
    }
    principal_axes(&Tensor::from_vec(kept, (n_kept, d), &Device::Cpu)?, k)
}

/// Rows of normalized values as an (n x width) f32 tensor.
pub fn rows_tensor(values: Vec<f32>, width: usize) -> Result<Tensor, LearningError> {
    let n = values.len() / width.max(1);
    Ok(Tensor::from_vec(values, (n, width), &Device::Cpu)?)
}

/// The autoencoder for the fused kernels: where its layers and linear paths sit among
/// its variables.
pub struct FusedAutoencoder {
    enc: MlpSlots,
    dec: MlpSlots,
    /// (A, B) of the linear paths.
    skip: Option<(usize, usize)>,
    input_dim: usize,
    latent_dim: usize,
}

/// Buffers of fused passes, reused from batch to batch.
#[derive(Debug, Default)]
pub struct AeBuffers {
    enc: Trace,
    dec: Trace,
    d_out: Vec<f32>,
    d_z: Vec<f32>,
}

impl Autoencoder {
    /// The fused view of this autoencoder (f32 variables only).
    pub fn fused(&self) -> Result<FusedAutoencoder, LearningError> {
        let slot = |name: &str| {
            self.params
                .vars()
                .iter()
                .position(|(n, _)| n == name)
                .ok_or_else(|| LearningError::Architecture(format!("no variable named {name}")))
        };
        let skip = if self.config.linear_skip {
            Some((slot("encoder.skip.weight")?, slot("decoder.skip.weight")?))
        } else {
            None
        };
        Ok(FusedAutoencoder {
            enc: MlpSlots::in_params(&self.encoder.mlp, &self.params)?,
            dec: MlpSlots::in_params(&self.decoder.mlp, &self.params)?,
            skip,
            input_dim: self.config.input_dim,
            latent_dim: self.config.latent_dim,
        })
    }
}

impl FusedAutoencoder {
    /// Encodes and decodes `rows` rows of `x` into `bufs`.
    fn forward(&self, values: &[&[f32]], x: &[f32], rows: usize, bufs: &mut AeBuffers) {
        let (d, k) = (self.input_dim, self.latent_dim);
        forward(
            &self.enc.layers(values),
            self.enc.activation,
            x,
            rows,
            &mut bufs.enc,
        );
        if let Some((a, _)) = self.skip {
            let z = bufs.enc.output_mut();
            matmul(
                rows,
                k,
                d,
                View::rows(x, d),
                View::transposed(values[a], d),
                z,
                true,
            );
        }
        let z = bufs.enc.output();
        forward(
            &self.dec.layers(values),
            self.dec.activation,
            z,
            rows,
            &mut bufs.dec,
        );
        if let Some((_, b)) = self.skip {
            let out = bufs.dec.output_mut();
            matmul(
                rows,
                d,
                k,
                View::rows(z, k),
                View::transposed(values[b], k),
                out,
                true,
            );
        }
    }

    /// Mean squared reconstruction error of `x` (rows x input width).
    pub fn loss(
        &self,
        params: &ParamSet,
        x: &[f32],
        bufs: &mut AeBuffers,
    ) -> Result<f64, LearningError> {
        let rows = x.len() / self.input_dim;
        with_params(params, |values| {
            self.forward(values, x, rows, bufs);
            squared_error(bufs.dec.output(), x, None)
        })
    }

    /// Each row's mean squared reconstruction error of `x` (rows x input width).
    pub fn row_errors(
        &self,
        params: &ParamSet,
        x: &[f32],
        bufs: &mut AeBuffers,
    ) -> Result<Vec<f64>, LearningError> {
        let d = self.input_dim;
        let rows = x.len() / d;
        with_params(params, |values| {
            self.forward(values, x, rows, bufs);
            bufs.dec
                .output()
                .chunks(d)
                .zip(x.chunks(d))
                .map(|(y, t)| {
                    y.iter()
                        .zip(t)
                        .map(|(a, b)| ((a - b) as f64).powi(2))
                        .sum::<f64>()
                        / d as f64
                })
                .collect()
        })
    }

    /// The same loss and its gradient with respect to every variable (`grads`, one
    /// buffer per variable in the set's order).
    pub fn loss_and_grads(
        &self,
        params: &ParamSet,
        x: &[f32],
        bufs: &mut AeBuffers,
        grads: &mut Vec<Vec<f32>>,
    ) -> Result<f64, LearningError> {
        let (d, k) = (self.input_dim, self.latent_dim);
        let rows = x.len() / d;
        grads.resize_with(params.vars().len(), Vec::new);
        with_params(params, |values| {
            self.forward(values, x, rows, bufs);
            let mut d_out = std::mem::take(&mut bufs.d_out);
            let loss = squared_error(bufs.dec.output(), x, Some(&mut d_out));
            let mut d_z = std::mem::take(&mut bufs.d_z);
            let z = bufs.enc.output();
            let dec_layers = self.dec.layers(values);
            backward(
                &self.dec,
                &dec_layers,
                z,
                &mut bufs.dec,
                &d_out,
                grads,
                Some(&mut d_z),
            );
            if let Some((_, b)) = self.skip {
                grads[b].resize(d * k, 0.0);
                matmul(
                    d,
                    k,
                    rows,
                    View::transposed(&d_out, d),
                    View::rows(z, k),
                    &mut grads[b],
                    false,
                );
                matmul(
                    rows,
                    k,
                    d,
                    View::rows(&d_out, d),
                    View::rows(values[b], k),
                    &mut d_z,
                    true,
                );
            }
            let enc_layers = self.enc.layers(values);
            backward(&self.enc, &enc_layers, x, &mut bufs.enc, &d_z, grads, None);
            if let Some((a, _)) = self.skip {
                grads[a].resize(k * d, 0.0);
                matmul(
                    k,
                    d,
                    rows,
                    View::transposed(&d_z, k),
                    View::rows(x, d),
                    &mut grads[a],
                    false,
                );
            }
            bufs.d_out = d_out;
            bufs.d_z = d_z;
            loss
        })
    }
}
