//! Conditional flow matching in the latent space (paper III-C) with
//! classifier-free guidance and a midpoint sampler.
//!
//! Training pairs a data latent z_tau with Gaussian noise z_noise and a time u ~ U[0, 1]:
//! z(u) = (1 - u) z_noise + u z_tau, and the velocity network v(z(u), u, c) regresses the
//! target velocity z_tau - z_noise. The network's input is (z(u), u, c, m): c is the
//! normalized landing (x, y) and m a presence flag. With probability
//! `cond_dropout` a training row has its condition dropped (c = 0, m = 0), which trains
//! the unconditional field in the same network; the flag keeps "no condition" apart from
//! a condition that happens to equal the mean landing.
//!
//! Sampling integrates dz/du = v from u = 0 (noise) to 1 with the explicit midpoint
//! method, z_{k+1} = z_k + h v(z_k + h/2 v(z_k, u_k), u_k + h/2), using the guided
//! velocity v_null + w (v_cond - v_null) (Ho & Salimans' classifier-free guidance; w = 1
//! is the plain conditional field). Conditional and unconditional rows are evaluated in
//! one batched pass through the fused kernels ([`super::fused`]).

use candle_core::{DType, Device, Tensor};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::fused::{
    backward, forward, pool, squared_error, with_params, FrozenMlp, MlpSlots, Trace,
};
use super::mlp::{Activation, Init, Mlp, ParamSet};
use super::LearningError;

/// Architecture of the velocity network and its training-time condition dropout.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlowConfig {
    /// Width of the latent (the autoencoder's d_z).
    pub latent_dim: usize,
    /// Width of the condition (landing x, y).
    pub cond_dim: usize,
    /// Hidden widths; the paper uses [256, 512, 1024, 1024, 512, 256].
    pub hidden: Vec<usize>,
    /// Probability of dropping a training row's condition (classifier-free guidance;
    /// 0.1 is Ho & Salimans' usual choice, the paper gives no figure).
    pub cond_dropout: f64,
    /// How the weights start (flows stored before this setting started as PyTorch's
    /// default).
    #[serde(default)]
    pub init: Init,
}

impl Default for FlowConfig {
    /// The paper's velocity network (section IV-A).
    fn default() -> Self {
        Self {
            latent_dim: 64,
            cond_dim: 2,
            hidden: vec![256, 512, 1024, 1024, 512, 256],
            cond_dropout: 0.1,
            init: Init::Torch,
        }
    }
}

/// How samples are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SamplerConfig {
    /// Midpoint step in flow time. Default 0.05 (20 steps): with the default generator
    /// 1000, 100, 50, 20 and 10 steps gave the same success (90/90 targets, median
    /// landing error 0.6-0.8 cm; the report's settings list the measurement). The
    /// paper's 0.001 (1000 steps) stays selectable (`--step-size 0.001`).
    pub step_size: f64,
    /// Guidance weight w in v_null + w (v_cond - v_null); 1 is unguided conditional
    /// sampling (the paper gives no figure). Default 1: on the quick pipeline's flow
    /// (90 targets, 20 steps) w = 1 / 1.5 gave 100 % / 100 % hits with the default
    /// generator (median error 0.4 / 0.8 cm at noise scale 0.5) and 76.7 % / 65.6 % with
    /// the paper's generator.
    pub guidance_weight: f64,
    /// Scale of the initial noise z0 ~ N(0, s² I); 1 samples the learned distribution,
    /// smaller values concentrate samples near its centre (a temperature). Default 0.5:
    /// at w = 1 the paper's generator hit 76.7 % at 0.5 against 36.7 % at 1, the default
    /// generator 100 % at both (median error 0.4 against 0.8-1.0 cm).
    #[serde(default = "unit")]
    pub noise_scale: f64,
}

fn unit() -> f64 {
    1.0
}

impl Default for SamplerConfig {
    fn default() -> Self {
        Self {
            step_size: 0.05,
            guidance_weight: 1.0,
            noise_scale: 0.5,
        }
    }
}

impl SamplerConfig {
    /// Number of midpoint steps covering u in [0, 1].
    pub fn steps(&self) -> Result<usize, LearningError> {
        if !(self.step_size.is_finite() && self.step_size > 0.0 && self.step_size <= 1.0) {
            return Err(LearningError::Setting(format!(
                "step size {} must be in (0, 1]",
                self.step_size
            )));
        }
        if !self.guidance_weight.is_finite() || self.guidance_weight.abs() > 100.0 {
            return Err(LearningError::Setting(format!(
                "guidance weight {} must be finite and |w| <= 100",
                self.guidance_weight
            )));
        }
        if !(self.noise_scale.is_finite() && (0.0..=10.0).contains(&self.noise_scale)) {
            return Err(LearningError::Setting(format!(
                "noise scale {} must be in [0, 10]",
                self.noise_scale
            )));
        }
        Ok((1.0 / self.step_size).round().max(1.0) as usize)
    }
}

/// The velocity network with its variables.
pub struct VelocityNet {
    pub config: FlowConfig,
    pub params: ParamSet,
    net: Mlp,
}

impl VelocityNet {
    pub fn new(config: &FlowConfig, seed: u64, dtype: DType) -> Result<Self, LearningError> {
        if config.latent_dim == 0 || !(0.0..1.0).contains(&config.cond_dropout) {
            return Err(LearningError::Architecture(
                "latent width must be positive and dropout in [0, 1)".into(),
            ));
        }
        let mut params = ParamSet::new(seed, dtype);
        let mut dims = vec![config.latent_dim + 1 + config.cond_dim + 1];
        dims.extend(&config.hidden);
        dims.push(config.latent_dim);
        let net = Mlp::with_init(
            &mut params,
            "velocity",
            &dims,
            Activation::Swish,
            config.init,
        )?;
        Ok(Self {
            config: config.clone(),
            params,
            net,
        })
    }

    /// The network on detached weights.
    pub fn inference(&self) -> Mlp {
        self.net.detached()
    }

    /// A frozen copy of the network for sampling ([`GuidedSampler`]).
    pub fn frozen(&self) -> Result<FrozenMlp, LearningError> {
        FrozenMlp::new(&self.net)
    }

    /// Flow-matching loss on one batch of data latents `z_tau` (n x d) and conditions
    /// `cond` (n x cond_dim), drawing noise, times and dropout from `rng`.
    pub fn loss(
        &self,
        z_tau: &Tensor,
        cond: &[f32],
        rng: &mut ChaCha8Rng,
    ) -> Result<Tensor, LearningError> {
        let (n, d) = z_tau.dims2()?;
        let k = self.config.cond_dim;
        let mut draws = PairDraws::default();
        draws.draw(n, d, cond, k, self.config.cond_dropout, rng);
        let PairDraws { noise, u, cm } = draws;
        let dev = Device::Cpu;
        let dt = self.params.dtype;
        let z0 = Tensor::from_vec(noise, (n, d), &dev)?.to_dtype(dt)?;
        let ut = Tensor::from_vec(u, (n, 1), &dev)?.to_dtype(dt)?;
        let cm = Tensor::from_vec(cm, (n, k + 1), &dev)?.to_dtype(dt)?;
        let zu = (z0.broadcast_mul(&ut.affine(-1.0, 1.0)?)? + z_tau.broadcast_mul(&ut)?)?;
        let target = (z_tau - &z0)?;
        let input = Tensor::cat(&[&zu, &ut, &cm], 1)?;
        let v = self.net.forward(&input)?;
        Ok((v - target)?.sqr()?.mean_all()?)
    }
}

/// The random part of a flow-matching batch of n rows, drawn in this order: noise
/// (n x d), times u (n), and per row whether its condition is kept; `cm` holds each
/// row's kept (or zeroed) condition and its presence flag, n x (k + 1). Both the
/// candle loss and the fused one draw through here, so they see the same numbers.
#[derive(Debug, Default)]
pub struct PairDraws {
    noise: Vec<f32>,
    u: Vec<f32>,
    cm: Vec<f32>,
}

impl PairDraws {
    fn draw(
        &mut self,
        n: usize,
        d: usize,
        cond: &[f32],
        k: usize,
        dropout: f64,
        rng: &mut ChaCha8Rng,
    ) {
        self.noise.clear();
        self.noise.extend((0..n * d).map(|_| standard_normal(rng)));
        self.u.clear();
        self.u.extend((0..n).map(|_| rng.random::<f32>()));
        self.cm.clear();
        for i in 0..n {
            let keep = !rng.random_bool(dropout);
            for j in 0..k {
                self.cm.push(if keep { cond[i * k + j] } else { 0.0 });
            }
            self.cm.push(if keep { 1.0 } else { 0.0 });
        }
    }
}

/// Reals the integrator works on (f32 for sampling, f64 for its tests).
pub trait Real: Copy + std::ops::Add<Output = Self> + std::ops::Mul<Output = Self> {
    fn of(x: f64) -> Self;
}

impl Real for f32 {
    fn of(x: f64) -> Self {
        x as f32
    }
}

impl Real for f64 {
    fn of(x: f64) -> Self {
        x
    }
}

/// Integrates dz/du = velocity(z, u) from u = 0 to 1 with `steps` midpoint steps; the
/// velocity writes its value at (z, u) into its third argument.
pub fn midpoint_integrate<T: Real, F>(
    z0: Vec<T>,
    steps: usize,
    mut velocity: F,
) -> Result<Vec<T>, LearningError>
where
    F: FnMut(&[T], f64, &mut Vec<T>) -> Result<(), LearningError>,
{
    let h = 1.0 / steps as f64;
    let (half, full) = (T::of(0.5 * h), T::of(h));
    let mut z = z0;
    let (mut v, mut mid) = (Vec::with_capacity(z.len()), Vec::with_capacity(z.len()));
    for k in 0..steps {
        let u = k as f64 * h;
        velocity(&z, u, &mut v)?;
        mid.clear();
        mid.extend(z.iter().zip(&v).map(|(&a, &b)| a + b * half));
        velocity(&mid, u + 0.5 * h, &mut v)?;
        for (a, &b) in z.iter_mut().zip(&v) {
            *a = *a + b * full;
        }
    }
    Ok(z)
}

/// Guided sampling with a frozen copy of the velocity network.
pub struct GuidedSampler<'a> {
    pub net: &'a FrozenMlp,
    pub latent_dim: usize,
    pub config: SamplerConfig,
}

impl GuidedSampler<'_> {
    /// Draws one latent per row of `cond` (n x cond_dim, normalized), starting from
    /// noise drawn from `rng`. Returns the normalized latents, n x latent_dim.
    ///
    /// The network runs on the fused kernels with its weights read in place. With
    /// guidance, the conditional rows and the null-condition rows go through the
    /// network in one pass (one sweep of the weights, also for a single sample).
    pub fn sample(&self, cond: &[[f32; 2]], rng: &mut ChaCha8Rng) -> Result<Tensor, LearningError> {
        let steps = self.config.steps()?;
        let n = cond.len();
        if n == 0 {
            return Err(LearningError::EmptyData);
        }
        let d = self.latent_dim;
        let width = d + 1 + 3;
        if self.net.input_dim() != width || self.net.output_dim() != d {
            return Err(LearningError::Architecture(format!(
                "a velocity network {} -> {} for latents of width {d}",
                self.net.input_dim(),
                self.net.output_dim()
            )));
        }
        let scale = self.config.noise_scale as f32;
        let noise: Vec<f32> = (0..n * d).map(|_| scale * standard_normal(rng)).collect();
        let w = self.config.guidance_weight as f32;
        let guided = self.config.guidance_weight != 1.0;
        let rows = if guided { 2 * n } else { n };
        // Rows [z | u | condition | flag]: the conditional rows, then the null rows.
        let mut input = vec![0.0f32; rows * width];
        for (i, c) in cond.iter().enumerate() {
            input[i * width + d + 1..(i + 1) * width].copy_from_slice(&[c[0], c[1], 1.0]);
        }
        let layers = self.net.layers();
        let z = {
            let mut trace = Trace::default();
            pool::install(|| {
                midpoint_integrate(noise, steps, |z, u, out| {
                    for r in 0..rows {
                        let i = r % n;
                        let row = &mut input[r * width..(r + 1) * width];
                        row[..d].copy_from_slice(&z[i * d..(i + 1) * d]);
                        row[d] = u as f32;
                    }
                    forward(&layers, self.net.activation, &input, rows, &mut trace);
                    let v = trace.output();
                    out.clear();
                    if guided {
                        let (vc, vn) = v.split_at(n * d);
                        out.extend(vc.iter().zip(vn).map(|(&c, &u)| u + (c - u) * w));
                    } else {
                        out.extend_from_slice(&v[..n * d]);
                    }
                    Ok(())
                })
            })
        }?;
        Ok(Tensor::from_vec(z, (n, d), &Device::Cpu)?)
    }
}

/// One draw of N(0, 1) (Box-Muller on two uniforms in (0, 1]).
pub fn standard_normal(rng: &mut ChaCha8Rng) -> f32 {
    let u1 = 1.0 - rng.random::<f64>();
    let u2 = rng.random::<f64>();
    ((-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()) as f32
}

/// The velocity network for the fused kernels.
pub struct FusedVelocity {
    slots: MlpSlots,
    latent_dim: usize,
    cond_dim: usize,
    cond_dropout: f64,
}

/// Buffers of fused flow-matching steps, reused from batch to batch.
#[derive(Debug, Default)]
pub struct FlowBuffers {
    draws: PairDraws,
    trace: Trace,
    input: Vec<f32>,
    target: Vec<f32>,
    d_out: Vec<f32>,
}

impl VelocityNet {
    /// The fused view of this network (f32 variables only).
    pub fn fused(&self) -> Result<FusedVelocity, LearningError> {
        Ok(FusedVelocity {
            slots: MlpSlots::in_params(&self.net, &self.params)?,
            latent_dim: self.config.latent_dim,
            cond_dim: self.config.cond_dim,
            cond_dropout: self.config.cond_dropout,
        })
    }
}

impl FusedVelocity {
    /// [`VelocityNet::loss`] on the rows `z_tau` (n x d, flat) with conditions `cond`
    /// (n x cond_dim), the same random draws in the same order, and its gradient with
    /// respect to every variable (`grads`, in the set's order).
    pub fn loss_and_grads(
        &self,
        params: &ParamSet,
        z_tau: &[f32],
        cond: &[f32],
        rng: &mut ChaCha8Rng,
        bufs: &mut FlowBuffers,
        grads: &mut Vec<Vec<f32>>,
    ) -> Result<f64, LearningError> {
        let (d, k) = (self.latent_dim, self.cond_dim);
        let n = z_tau.len() / d;
        let width = d + 1 + k + 1;
        bufs.draws.draw(n, d, cond, k, self.cond_dropout, rng);
        let PairDraws { noise, u, cm } = &bufs.draws;
        bufs.input.clear();
        bufs.target.clear();
        for i in 0..n {
            let (zt, z0) = (&z_tau[i * d..(i + 1) * d], &noise[i * d..(i + 1) * d]);
            let ui = u[i];
            let one_minus = -ui + 1.0;
            bufs.input
                .extend(z0.iter().zip(zt).map(|(a, b)| a * one_minus + b * ui));
            bufs.input.push(ui);
            bufs.input
                .extend_from_slice(&cm[i * (k + 1)..(i + 1) * (k + 1)]);
            bufs.target.extend(zt.iter().zip(z0).map(|(a, b)| a - b));
        }
        debug_assert_eq!(bufs.input.len(), n * width);
        grads.resize_with(params.vars().len(), Vec::new);
        with_params(params, |values| {
            let layers = self.slots.layers(values);
            forward(
                &layers,
                self.slots.activation,
                &bufs.input,
                n,
                &mut bufs.trace,
            );
            let loss = squared_error(bufs.trace.output(), &bufs.target, Some(&mut bufs.d_out));
            backward(
                &self.slots,
                &layers,
                &bufs.input,
                &mut bufs.trace,
                &bufs.d_out,
                grads,
                None,
            );
            loss
        })
    }
}
