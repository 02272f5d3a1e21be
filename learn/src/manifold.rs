//! Training data and evaluation of the manifold autoencoder: the seeded held-out split,
//! the mini-batch objective and the paper's Table II metrics.
//!
//! - RMSE: root mean square of p̂ - p over all 193 entries of the held-out rows, in the
//!   normalized space.
//! - LRE: mean over held-out rows of |L - L̂| / L x 100 %, with L the number of control
//!   steps up to release (the last entry of p, denormalized, not rounded).

use std::sync::Mutex;

use candle_core::{DType, Device, Tensor};
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::autoencoder::{rows_tensor, AeBuffers, Autoencoder, FusedAutoencoder};
use super::fused::{gather_rows, with_f32};
use super::normalization::Normalizer;
use super::training::Objective;
use super::{LearningError, ParamSet};

/// Splits row indices 0..n into (training, held-out) with `val_fraction` of them held
/// out (at least one when n >= 2 and the fraction is positive), shuffled by `seed`.
pub fn split_rows(
    n: usize,
    val_fraction: f64,
    seed: u64,
) -> Result<(Vec<usize>, Vec<usize>), LearningError> {
    if !(0.0..0.9).contains(&val_fraction) {
        return Err(LearningError::Setting(format!(
            "held-out fraction {val_fraction} must be in [0, 0.9)"
        )));
    }
    let mut order: Vec<usize> = (0..n).collect();
    order.shuffle(&mut ChaCha8Rng::seed_from_u64(seed));
    let mut n_val = (n as f64 * val_fraction).round() as usize;
    if val_fraction > 0.0 && n >= 2 {
        n_val = n_val.max(1);
    }
    let val = order.split_off(n - n_val);
    Ok((order, val))
}

/// Mini-batches of normalized parameter vectors for [`super::train`].
pub struct AeObjective<'a> {
    pub ae: &'a Autoencoder,
    pub train: Tensor,
    pub val: Option<Tensor>,
    /// The share of held-out rows with the largest errors the stopping rule leaves out
    /// ([`trimmed_mean`]); 0 reads every row.
    pub val_trim: f64,
    /// The fused path (f32 models): the rows as flat values and reused buffers.
    fused: Option<FusedData>,
}

struct FusedData {
    net: FusedAutoencoder,
    /// The gathered batch and the passes' buffers.
    work: Mutex<(Vec<f32>, AeBuffers)>,
}

impl<'a> AeObjective<'a> {
    /// Normalizes the training and held-out rows with `norm`.
    pub fn new(
        ae: &'a Autoencoder,
        norm: &Normalizer,
        train: &[Vec<f64>],
        val: &[Vec<f64>],
    ) -> Result<Self, LearningError> {
        let width = norm.width();
        let dtype = ae.params.dtype;
        let train = rows_tensor(norm.normalize_rows(train)?, width)?.to_dtype(dtype)?;
        let val = if val.is_empty() {
            None
        } else {
            Some(rows_tensor(norm.normalize_rows(val)?, width)?.to_dtype(dtype)?)
        };
        Self::from_tensors(ae, train, val)
    }

    /// Training (and held-out) rows already normalized, n x input width.
    pub fn from_tensors(
        ae: &'a Autoencoder,
        train: Tensor,
        val: Option<Tensor>,
    ) -> Result<Self, LearningError> {
        // The fused path reads the rows in place: contiguous f32.
        let rows = |t: Tensor| t.to_dtype(ae.params.dtype)?.contiguous();
        let (train, val) = (rows(train)?, val.map(rows).transpose()?);
        let fused = if ae.params.dtype == DType::F32 {
            Some(FusedData {
                net: ae.fused()?,
                work: Mutex::new((Vec::new(), AeBuffers::default())),
            })
        } else {
            None
        };
        Ok(Self {
            ae,
            train,
            val,
            val_trim: 0.0,
            fused,
        })
    }

    /// The same objective whose held-out loss leaves out the `trim` share of rows with
    /// the largest errors.
    pub fn with_val_trim(mut self, trim: f64) -> Result<Self, LearningError> {
        if !(0.0..0.5).contains(&trim) {
            return Err(LearningError::Setting(format!(
                "held-out trim {trim} must be in [0, 0.5)"
            )));
        }
        self.val_trim = trim;
        Ok(self)
    }
}

/// The mean of `values` without the `trim` share of the largest (`floor(n trim)` of
/// them, never all).
///
/// Held-out rows of planned throws are heavy-tailed: about 1 % of them (throws whose
/// RRT took a detour) lie far off the manifold of the rest, up to 76 standard
/// deviations, and carry over 90 % of a plain mean squared error. With a plain mean a
/// handful of them decides which epoch is kept and when the rate decays; the trimmed
/// mean reads the manifold the other 98 % lie on.
pub fn trimmed_mean(values: &[f64], trim: f64) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let drop = ((v.len() as f64 * trim).floor() as usize).min(v.len().saturating_sub(1));
    let kept = &v[..v.len() - drop];
    kept.iter().sum::<f64>() / kept.len().max(1) as f64
}

impl Objective for AeObjective<'_> {
    fn params(&self) -> &ParamSet {
        &self.ae.params
    }

    fn rows(&self) -> usize {
        self.train.dims()[0]
    }

    fn batch_loss(&self, batch: &[usize], _rng: &mut ChaCha8Rng) -> Result<Tensor, LearningError> {
        let idx: Vec<u32> = batch.iter().map(|&i| i as u32).collect();
        let idx = Tensor::from_vec(idx, batch.len(), &Device::Cpu)?;
        Ok(self.ae.loss(&self.train.index_select(&idx, 0)?)?)
    }

    fn fused_batch(
        &self,
        batch: &[usize],
        _rng: &mut ChaCha8Rng,
        grads: &mut Vec<Vec<f32>>,
    ) -> Option<Result<f64, LearningError>> {
        let f = self.fused.as_ref()?;
        let mut work = f.work.lock().unwrap_or_else(|e| e.into_inner());
        let (x, bufs) = &mut *work;
        let width = self.train.dims()[1];
        let gathered = with_f32(&[&self.train], |v| gather_rows(v[0], width, batch, x));
        Some(gathered.and_then(|()| f.net.loss_and_grads(&self.ae.params, x, bufs, grads)))
    }

    fn validation_loss(&self) -> Result<Option<f64>, LearningError> {
        let Some(val) = &self.val else {
            return Ok(None);
        };
        let rows = if let Some(f) = &self.fused {
            let mut work = f.work.lock().unwrap_or_else(|e| e.into_inner());
            with_f32(&[val], |v| {
                f.net.row_errors(&self.ae.params, v[0], &mut work.1)
            })??
        } else {
            let (enc, dec) = self.ae.inference();
            let rec = dec.forward(&enc.forward(val)?)?;
            (rec - val)?
                .sqr()?
                .mean(1)?
                .to_dtype(candle_core::DType::F64)?
                .to_vec1::<f64>()?
        };
        Ok(Some(trimmed_mean(&rows, self.val_trim)))
    }
}

/// Reconstruction quality on a set of rows (paper Table II).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReconstructionMetrics {
    pub rows: usize,
    pub rmse_normalized: f64,
    pub lre_percent: f64,
    /// Largest |L - L̂| in control steps.
    pub max_length_error_steps: f64,
}

impl ReconstructionMetrics {
    /// Encodes and decodes `rows` (raw parameter vectors) and compares.
    pub fn measure(
        ae: &Autoencoder,
        norm: &Normalizer,
        rows: &[Vec<f64>],
    ) -> Result<Self, LearningError> {
        if rows.is_empty() {
            return Err(LearningError::EmptyData);
        }
        let width = norm.width();
        let x = rows_tensor(norm.normalize_rows(rows)?, width)?;
        let (enc, dec) = ae.inference();
        let rec = dec
            .forward(&enc.forward(&x)?)?
            .to_dtype(candle_core::DType::F32)?;
        let rec: Vec<Vec<f32>> = rec.to_vec2()?;
        let xs: Vec<Vec<f32>> = x.to_vec2()?;
        let last = width - 1;
        let (mut sq, mut lre, mut worst) = (0.0f64, 0.0f64, 0.0f64);
        for ((r, x), raw) in rec.iter().zip(&xs).zip(rows) {
            sq += r
                .iter()
                .zip(x)
                .map(|(a, b)| (*a as f64 - *b as f64).powi(2))
                .sum::<f64>();
            let l_hat = norm.denormalize(r)?[last];
            let err = (l_hat - raw[last]).abs();
            lre += err / raw[last];
            worst = worst.max(err);
        }
        Ok(Self {
            rows: rows.len(),
            rmse_normalized: (sq / (rows.len() * width) as f64).sqrt(),
            lre_percent: 100.0 * lre / rows.len() as f64,
            max_length_error_steps: worst,
        })
    }
}

/// Phase samples of the smoothness metric (paper eq. for MSSD: N_eval = 100).
pub const MSSD_SAMPLES: usize = 100;

/// Mean squared second derivative of the joint path over the phase (paper Table III):
/// q is sampled at N = [`MSSD_SAMPLES`] uniform phases s_i in [0, 1], q''(s_i) is the
/// central second difference with Δs = 1 / (N - 1), and the result is
/// Σ_i ||q''(s_i)||² / (D (N - 2)) over the N - 2 interior points, D = 6 joints
/// (rad² per unit phase⁴). Parameters that do not form a valid VMP vector are an error.
pub fn mssd(params: &[f64], rate_hz: f64) -> Result<f64, LearningError> {
    let vmp = dammp_shared::vmp::VmpParams::from_slice(params)
        .map_err(|e| LearningError::Setting(format!("parameter vector: {e}")))?;
    let basis = dammp_shared::vmp::Basis::default();
    let n = MSSD_SAMPLES;
    let ds = 1.0 / (n - 1) as f64;
    let q: Vec<_> = (0..n)
        .map(|i| vmp.position_at(&basis, i as f64 * ds, rate_hz))
        .collect();
    let dof = q[0].len();
    let mut sum = 0.0;
    for i in 1..n - 1 {
        for j in 0..dof {
            let d2 = (q[i + 1][j] - 2.0 * q[i][j] + q[i - 1][j]) / (ds * ds);
            sum += d2 * d2;
        }
    }
    Ok(sum / (dof * (n - 2)) as f64)
}

/// Reconstructs `rows` (raw parameter vectors) through the autoencoder and returns the
/// raw reconstructions.
pub fn reconstruct_rows(
    ae: &Autoencoder,
    norm: &Normalizer,
    rows: &[Vec<f64>],
) -> Result<Vec<Vec<f64>>, LearningError> {
    if rows.is_empty() {
        return Err(LearningError::EmptyData);
    }
    let x = rows_tensor(norm.normalize_rows(rows)?, norm.width())?;
    let (enc, dec) = ae.inference();
    let rec: Vec<Vec<f32>> = dec
        .forward(&enc.forward(&x)?)?
        .to_dtype(candle_core::DType::F32)?
        .to_vec2()?;
    rec.iter().map(|r| norm.denormalize(r)).collect()
}
