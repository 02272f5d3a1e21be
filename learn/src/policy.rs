//! The DA-MMP policy: the flow trained on executed trials in the autoencoder's latent
//! space, and target -> throw parameters at inference (paper III-C).
//!
//! Training data: each trial's parameter vector p is normalized with the autoencoder's
//! normalizer and encoded to z; latents are standardised with their own [`Normalizer`]
//! ("the (normalized) latent space") and the measured landings (x, y) with another.
//! Inference: the target (x, y) is standardised with the landing normalizer, a latent is
//! sampled by guided midpoint integration, de-standardised, decoded and de-normalized
//! back to a 193-number p.

use std::sync::Mutex;

use candle_core::{DType, Device, Tensor};
use rand_chacha::ChaCha8Rng;

use super::autoencoder::{rows_tensor, Autoencoder, Coder};
use super::flow::{FlowBuffers, FusedVelocity, GuidedSampler, SamplerConfig, VelocityNet};
use super::fused::{gather_rows, with_f32, FrozenMlp};
use super::normalization::Normalizer;
use super::training::Objective;
use super::{LearningError, ParamSet};

/// Encodes raw parameter vectors to raw (un-standardised) latents.
pub fn encode_latents(
    ae: &Autoencoder,
    p_norm: &Normalizer,
    rows: &[Vec<f64>],
) -> Result<Vec<Vec<f64>>, LearningError> {
    if rows.is_empty() {
        return Err(LearningError::EmptyData);
    }
    let x = rows_tensor(p_norm.normalize_rows(rows)?, p_norm.width())?;
    let (enc, _) = ae.inference();
    let z: Vec<Vec<f32>> = enc
        .forward(&x)?
        .to_dtype(candle_core::DType::F32)?
        .to_vec2()?;
    Ok(z.into_iter()
        .map(|r| r.into_iter().map(f64::from).collect())
        .collect())
}

/// Mini-batches of (standardised latent, standardised landing) for [`super::train`].
pub struct FlowObjective<'a> {
    pub net: &'a VelocityNet,
    pub latents: Tensor,
    pub cond: Vec<f32>,
    /// The fused path (f32 networks): the latents as flat values and reused buffers.
    fused: Option<FusedData>,
}

struct FusedData {
    net: FusedVelocity,
    /// The gathered latents and conditions, and the passes' buffers.
    work: Mutex<(Vec<f32>, Vec<f32>, FlowBuffers)>,
}

impl<'a> FlowObjective<'a> {
    pub fn new(
        net: &'a VelocityNet,
        z_norm: &Normalizer,
        c_norm: &Normalizer,
        latents: &[Vec<f64>],
        landings: &[Vec<f64>],
    ) -> Result<Self, LearningError> {
        if latents.len() != landings.len() {
            return Err(LearningError::Setting(format!(
                "{} latents but {} landings",
                latents.len(),
                landings.len()
            )));
        }
        let z = rows_tensor(z_norm.normalize_rows(latents)?, z_norm.width())?
            .to_dtype(net.params.dtype)?;
        Self::from_tensors(net, z, c_norm.normalize_rows(landings)?)
    }

    /// Standardised latents (n x d) and conditions (n x cond_dim, flat).
    pub fn from_tensors(
        net: &'a VelocityNet,
        latents: Tensor,
        cond: Vec<f32>,
    ) -> Result<Self, LearningError> {
        // The fused path reads the latents in place: contiguous f32.
        let latents = latents.to_dtype(net.params.dtype)?.contiguous()?;
        let fused = if net.params.dtype == DType::F32 {
            Some(FusedData {
                net: net.fused()?,
                work: Mutex::new((Vec::new(), Vec::new(), FlowBuffers::default())),
            })
        } else {
            None
        };
        Ok(Self {
            net,
            latents,
            cond,
            fused,
        })
    }
}

impl Objective for FlowObjective<'_> {
    fn params(&self) -> &ParamSet {
        &self.net.params
    }

    fn rows(&self) -> usize {
        self.latents.dims()[0]
    }

    fn batch_loss(&self, batch: &[usize], rng: &mut ChaCha8Rng) -> Result<Tensor, LearningError> {
        let k = self.net.config.cond_dim;
        let idx: Vec<u32> = batch.iter().map(|&i| i as u32).collect();
        let idx = Tensor::from_vec(idx, batch.len(), &Device::Cpu)?;
        let z = self.latents.index_select(&idx, 0)?;
        let cond: Vec<f32> = batch
            .iter()
            .flat_map(|&i| self.cond[i * k..(i + 1) * k].iter().copied())
            .collect();
        self.net.loss(&z, &cond, rng)
    }

    fn validation_loss(&self) -> Result<Option<f64>, LearningError> {
        Ok(None)
    }

    fn fused_batch(
        &self,
        batch: &[usize],
        rng: &mut ChaCha8Rng,
        grads: &mut Vec<Vec<f32>>,
    ) -> Option<Result<f64, LearningError>> {
        let f = self.fused.as_ref()?;
        let (d, k) = (self.net.config.latent_dim, self.net.config.cond_dim);
        let mut work = f.work.lock().unwrap_or_else(|e| e.into_inner());
        let (z, c, bufs) = &mut *work;
        gather_rows(&self.cond, k, batch, c);
        if let Err(e) = with_f32(&[&self.latents], |v| gather_rows(v[0], d, batch, z)) {
            return Some(Err(e));
        }
        Some(
            f.net
                .loss_and_grads(&self.net.params, z, c, rng, bufs, grads),
        )
    }
}

/// Everything a throw needs, on detached weights.
pub struct LatentPolicy {
    pub p_norm: Normalizer,
    pub z_norm: Normalizer,
    pub c_norm: Normalizer,
    pub sampler: SamplerConfig,
    decoder: Coder,
    velocity: FrozenMlp,
    latent_dim: usize,
}

impl LatentPolicy {
    pub fn new(
        ae: &Autoencoder,
        p_norm: Normalizer,
        flow: &VelocityNet,
        z_norm: Normalizer,
        c_norm: Normalizer,
        sampler: SamplerConfig,
    ) -> Result<Self, LearningError> {
        if flow.config.latent_dim != ae.config.latent_dim
            || z_norm.width() != ae.config.latent_dim
            || c_norm.width() != 2
        {
            return Err(LearningError::Architecture(
                "flow, latent normalizer and autoencoder widths disagree".into(),
            ));
        }
        Ok(Self {
            p_norm,
            z_norm,
            c_norm,
            sampler,
            decoder: ae.inference().1,
            velocity: flow.frozen()?,
            latent_dim: ae.config.latent_dim,
        })
    }

    /// Mean azimuth of the training landings (rad about the base axis). Trials thrown
    /// along +x land with a small systematic sideways offset, so a condition at
    /// azimuth 0 would lie outside the data; targets are conditioned at this azimuth
    /// and reached by turning joint 1 (the task's rotational symmetry).
    pub fn landing_azimuth(&self) -> f64 {
        mean_azimuth(&self.c_norm.mean)
    }

    /// The condition for a target at distance `r`: the point at distance `r` on the
    /// training landings' mean azimuth.
    pub fn condition_at(&self, r: f64) -> [f64; 2] {
        on_azimuth(r, self.landing_azimuth())
    }

    /// `count` parameter vectors for a landing at `target` (world x, y, m), in the order
    /// sampled (batched in one integration).
    pub fn sample_params(
        &self,
        target: [f64; 2],
        count: usize,
        rng: &mut ChaCha8Rng,
    ) -> Result<Vec<Vec<f64>>, LearningError> {
        let z = self.sample_latents(target, count, rng)?;
        self.decode(&z)
    }

    /// `count` parameter vectors drawn without a condition: guidance weight 0 leaves
    /// only the null-condition velocity (the ablation's unconditional samples).
    pub fn sample_unconditional(
        &self,
        count: usize,
        rng: &mut ChaCha8Rng,
    ) -> Result<Vec<Vec<f64>>, LearningError> {
        let config = SamplerConfig {
            guidance_weight: 0.0,
            ..self.sampler
        };
        let z = self.draw_latents(&vec![[0.0, 0.0]; count], config, rng)?;
        self.decode(&z)
    }

    /// `count` raw (de-standardised) latents for a landing at `target`, as
    /// [`Self::sample_params`] draws them before decoding.
    pub fn sample_latents(
        &self,
        target: [f64; 2],
        count: usize,
        rng: &mut ChaCha8Rng,
    ) -> Result<Vec<Vec<f64>>, LearningError> {
        let c = self.c_norm.normalize(&target)?;
        self.draw_latents(&vec![[c[0], c[1]]; count], self.sampler, rng)
    }

    fn draw_latents(
        &self,
        cond: &[[f32; 2]],
        config: SamplerConfig,
        rng: &mut ChaCha8Rng,
    ) -> Result<Vec<Vec<f64>>, LearningError> {
        let sampler = GuidedSampler {
            net: &self.velocity,
            latent_dim: self.latent_dim,
            config,
        };
        let z: Vec<Vec<f32>> = sampler.sample(cond, rng)?.to_vec2()?;
        z.iter().map(|row| self.z_norm.denormalize(row)).collect()
    }

    /// Decodes raw latents to raw parameter vectors.
    pub fn decode(&self, z: &[Vec<f64>]) -> Result<Vec<Vec<f64>>, LearningError> {
        if z.is_empty() {
            return Ok(Vec::new());
        }
        let mut z_raw = Vec::with_capacity(z.len() * self.latent_dim);
        for row in z {
            if row.len() != self.latent_dim {
                return Err(LearningError::Architecture(format!(
                    "a latent of width {} for a {}-wide latent space",
                    row.len(),
                    self.latent_dim
                )));
            }
            z_raw.extend(row.iter().map(|&v| v as f32));
        }
        let p = self
            .decoder
            .forward(&rows_tensor(z_raw, self.latent_dim)?)?;
        let p: Vec<Vec<f32>> = p.to_vec2()?;
        p.iter().map(|r| self.p_norm.denormalize(r)).collect()
    }

    /// Width of the latent space.
    pub fn latent_dim(&self) -> usize {
        self.latent_dim
    }
}

/// Azimuth (rad) of a mean landing (x, y).
pub fn mean_azimuth(mean_xy: &[f64]) -> f64 {
    mean_xy[1].atan2(mean_xy[0])
}

/// The floor point at distance `r` and azimuth `phi`.
pub fn on_azimuth(r: f64, phi: f64) -> [f64; 2] {
    [r * phi.cos(), r * phi.sin()]
}

#[cfg(test)]
mod azimuth_tests {
    use super::*;

    #[test]
    fn conditions_sit_on_the_landings_azimuth_at_the_target_distance() {
        // Landings centred 5 cm to the right of +x at 1.7 m.
        let phi = mean_azimuth(&[1.7, -0.05]);
        assert!((phi - (-0.05f64).atan2(1.7)).abs() < 1e-15);
        for r in [1.2, 1.5, 2.0] {
            let c = on_azimuth(r, phi);
            assert!((c[0].hypot(c[1]) - r).abs() < 1e-12);
            assert!((c[1].atan2(c[0]) - phi).abs() < 1e-12);
            // Turning joint 1 by (target angle - phi) maps the condition onto the target.
            let target_angle = 0.3f64;
            let turn = target_angle - phi;
            let (s, co) = turn.sin_cos();
            let rotated = [co * c[0] - s * c[1], s * c[0] + co * c[1]];
            let want = on_azimuth(r, target_angle);
            assert!((rotated[0] - want[0]).abs() < 1e-12 && (rotated[1] - want[1]).abs() < 1e-12);
        }
    }
}
