//! Adam with weight decay, coupled by default as PyTorch's
//! `torch.optim.Adam(weight_decay=..)` (the optimizer the paper names): the decay term
//! `wd * theta` is added to the gradient before the moment updates. With
//! [`AdamConfig::decoupled_decay`] it is AdamW's instead (`torch.optim.AdamW`,
//! Loshchilov & Hutter): theta shrinks by the factor (1 - lr wd) beside the step.
//!
//! Coupled, with g = grad + wd theta, step t (from 1):
//!   m = b1 m + (1 - b1) g,  v = b2 v + (1 - b2) g²,
//!   theta -= lr (m / (1 - b1^t)) / (sqrt(v / (1 - b2^t)) + eps).
//! Decoupled, g = grad and theta = (1 - lr wd) theta before the same step.
//!
//! Why the choice matters: Adam divides by the gradient's own scale, so a weight whose
//! loss gradient is far below `wd * theta` moves by about `lr` per step under the
//! coupled form, whatever `wd` is: it runs to zero within |theta| / lr steps. A network
//! part that the loss does not need yet (the autoencoder's MLP beside its linear path,
//! started at the principal axes) dies that way, down to subnormal values that also make
//! every product through it many times slower. Decoupled decay shrinks it by `lr wd`
//! relative per step instead.
//! The moments live in flat buffers in the variable's precision (f32 for the models,
//! as PyTorch keeps them; f64 for gradient checks) and each variable is updated in one
//! fused, vectorized loop (instead of a dozen whole-tensor operations with their
//! allocations); they are saved with a checkpoint (as f64) so a resumed run continues
//! exactly where it stopped.

use std::collections::HashMap;
use std::path::Path;

use std::cell::RefCell;

use candle_core::{backprop::GradStore, CpuStorage, DType, Device, InplaceOp1, Layout, Tensor};
use rayon::prelude::*;

use super::fused::{pool, vectorized};
use serde::{Deserialize, Serialize};

use super::mlp::{load_tensors, save_tensors, ParamSet};
use super::LearningError;

/// Optimizer settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AdamConfig {
    /// Learning rate.
    pub lr: f64,
    /// Weight decay: coupled L2 (added to the gradient), or decoupled with
    /// `decoupled_decay`.
    pub weight_decay: f64,
    pub beta1: f64,
    pub beta2: f64,
    pub eps: f64,
    /// AdamW's decoupled decay instead of the coupled L2 term (models stored before
    /// this setting existed used the coupled one).
    #[serde(default)]
    pub decoupled_decay: bool,
}

impl AdamConfig {
    /// PyTorch's defaults (betas 0.9 / 0.999, eps 1e-8) with the given rate and decay.
    pub fn new(lr: f64, weight_decay: f64) -> Self {
        Self {
            lr,
            weight_decay,
            beta1: 0.9,
            beta2: 0.999,
            eps: 1e-8,
            decoupled_decay: false,
        }
    }

    /// The same settings with AdamW's decoupled decay.
    pub fn decoupled(self) -> Self {
        Self {
            decoupled_decay: true,
            ..self
        }
    }

    /// (coupled L2 coefficient, factor theta is multiplied by before the step).
    fn decay_terms(&self) -> (f64, f64) {
        if self.decoupled_decay {
            (0.0, 1.0 - self.lr * self.weight_decay)
        } else {
            (self.weight_decay, 1.0)
        }
    }
}

/// Optimizer state over a [`ParamSet`]: the moments of every variable as flat buffers
/// in the variable's precision, updated in one fused pass per variable (read θ, g and
/// the moments once, write them once).
pub struct Adam {
    pub config: AdamConfig,
    /// Steps taken so far.
    pub step: u64,
    moments: Vec<Moments>,
}

/// First and second moments of one variable.
enum Moments {
    F32(Vec<f32>, Vec<f32>),
    F64(Vec<f64>, Vec<f64>),
}

impl Moments {
    fn zeros(dtype: DType, n: usize) -> Result<Self, LearningError> {
        match dtype {
            DType::F32 => Ok(Self::F32(vec![0.0; n], vec![0.0; n])),
            DType::F64 => Ok(Self::F64(vec![0.0; n], vec![0.0; n])),
            other => Err(LearningError::Setting(format!(
                "Adam supports f32 and f64 variables, not {other:?}"
            ))),
        }
    }

    /// (m, v) widened to f64 (what a checkpoint stores).
    fn widened(&self) -> (Vec<f64>, Vec<f64>) {
        match self {
            Self::F32(m, v) => (
                m.iter().map(|&x| x as f64).collect(),
                v.iter().map(|&x| x as f64).collect(),
            ),
            Self::F64(m, v) => (m.clone(), v.clone()),
        }
    }
}

impl Adam {
    pub fn new(params: &ParamSet, config: AdamConfig) -> Result<Self, LearningError> {
        let moments = params
            .vars()
            .iter()
            .map(|(_, v)| Moments::zeros(v.dtype(), v.elem_count()))
            .collect::<Result<_, _>>()?;
        Ok(Self {
            config,
            step: 0,
            moments,
        })
    }

    /// Advances the step count and returns this step's rule.
    fn next_rule(&mut self) -> Rule {
        self.step += 1;
        let c = self.config;
        let t = self.step as i32;
        Rule {
            c,
            bias1: 1.0 - c.beta1.powi(t),
            bias2: 1.0 - c.beta2.powi(t),
        }
    }

    /// One update from the gradients of a scalar loss. Variables the loss does not
    /// depend on receive only the decay.
    pub fn step(&mut self, params: &ParamSet, grads: &GradStore) -> Result<(), LearningError> {
        let rule = self.next_rule();
        for (i, (_, var)) in params.vars().iter().enumerate() {
            let theta = var.as_tensor();
            let grad = grads.get(theta);
            match &mut self.moments[i] {
                Moments::F32(m, v) => {
                    let g: Vec<f32> = match grad {
                        Some(g) => g.flatten_all()?.to_dtype(DType::F32)?.to_vec1()?,
                        None => Vec::new(),
                    };
                    in_place_f32(&rule, var, &g, m, v)?;
                }
                Moments::F64(m, v) => var.set(&rule.apply_f64(theta, grad, m, v)?)?,
            }
        }
        Ok(())
    }

    /// One update from gradients in flat f32 buffers, one per variable in the set's
    /// order (the fused kernels' output), applied in place to candle's storage. The
    /// same rule as [`Adam::step`] (f32 variables); an empty buffer means a zero
    /// gradient.
    pub fn step_flat(
        &mut self,
        params: &ParamSet,
        grads: &[Vec<f32>],
    ) -> Result<(), LearningError> {
        if grads.len() != params.vars().len() {
            return Err(LearningError::Architecture(format!(
                "{} gradient buffers for {} variables",
                grads.len(),
                params.vars().len()
            )));
        }
        let rule = self.next_rule();
        for (i, (name, var)) in params.vars().iter().enumerate() {
            let n = var.elem_count();
            if !grads[i].is_empty() && grads[i].len() != n {
                return Err(LearningError::Architecture(format!(
                    "gradient of {name} has {} values for {n}",
                    grads[i].len()
                )));
            }
            let Moments::F32(m, v) = &mut self.moments[i] else {
                return Err(LearningError::Architecture(format!(
                    "{name} is not an f32 variable"
                )));
            };
            in_place_f32(&rule, var, &grads[i], m, v)?;
        }
        Ok(())
    }

    /// Saves the moments (`m.NAME`, `v.NAME`, f64); the step count goes in the caller's
    /// checkpoint record.
    pub fn save(&self, params: &ParamSet, path: &Path) -> Result<(), LearningError> {
        let mut map = HashMap::new();
        for (i, (name, var)) in params.vars().iter().enumerate() {
            let shape = var.dims();
            let (m, v) = self.moments[i].widened();
            map.insert(
                format!("m.{name}"),
                Tensor::from_vec(m, shape, &Device::Cpu)?,
            );
            map.insert(
                format!("v.{name}"),
                Tensor::from_vec(v, shape, &Device::Cpu)?,
            );
        }
        save_tensors(&map, path)
    }

    /// Restores moments saved by [`Adam::save`] and sets the step count.
    pub fn load(&mut self, params: &ParamSet, path: &Path, step: u64) -> Result<(), LearningError> {
        let map = load_tensors(path)?;
        let mut moments = Vec::new();
        for (name, var) in params.vars() {
            let mut pair = Vec::new();
            for prefix in ["m", "v"] {
                let t = map.get(&format!("{prefix}.{name}")).ok_or_else(|| {
                    LearningError::Checkpoint {
                        path: path.to_path_buf(),
                        reason: format!("no moment {prefix}.{name}"),
                    }
                })?;
                if t.dims() != var.dims() {
                    return Err(LearningError::Checkpoint {
                        path: path.to_path_buf(),
                        reason: format!("moment {prefix}.{name} has shape {:?}", t.dims()),
                    });
                }
                pair.push(t.flatten_all()?);
            }
            moments.push(match var.dtype() {
                DType::F32 => Moments::F32(
                    pair[0].to_dtype(DType::F32)?.to_vec1()?,
                    pair[1].to_dtype(DType::F32)?.to_vec1()?,
                ),
                _ => Moments::F64(
                    pair[0].to_dtype(DType::F64)?.to_vec1()?,
                    pair[1].to_dtype(DType::F64)?.to_vec1()?,
                ),
            });
        }
        self.moments = moments;
        self.step = step;
        Ok(())
    }
}

/// The update of one step, with its bias corrections.
struct Rule {
    c: AdamConfig,
    bias1: f64,
    bias2: f64,
}

impl Rule {
    /// (lr / bias1, 1 / bias2, coupled decay, beta1, beta2, eps, shrink factor) in
    /// f32, for f32 variables.
    fn f32_constants(&self) -> [f32; 7] {
        let c = self.c;
        let (l2, shrink) = c.decay_terms();
        [
            (c.lr / self.bias1) as f32,
            (1.0 / self.bias2) as f32,
            l2 as f32,
            c.beta1 as f32,
            c.beta2 as f32,
            c.eps as f32,
            shrink as f32,
        ]
    }

    /// θ' of an f64 variable from θ, its gradient (None: zero) and the moments,
    /// updating the moments.
    fn apply_f64(
        &self,
        theta: &Tensor,
        grad: Option<&Tensor>,
        m: &mut [f64],
        v: &mut [f64],
    ) -> Result<Tensor, LearningError> {
        let c = self.c;
        let th: Vec<f64> = theta.flatten_all()?.to_vec1()?;
        let g: Option<Vec<f64>> = match grad {
            Some(g) => Some(g.flatten_all()?.to_dtype(DType::F64)?.to_vec1()?),
            None => None,
        };
        let step_size = c.lr / self.bias1;
        let inv_bias2 = 1.0 / self.bias2;
        let (l2, shrink) = c.decay_terms();
        let mut out = Vec::with_capacity(th.len());
        for (k, &x) in th.iter().enumerate() {
            let gk = g.as_ref().map_or(0.0, |g| g[k]) + l2 * x;
            m[k] = c.beta1 * m[k] + (1.0 - c.beta1) * gk;
            v[k] = c.beta2 * v[k] + (1.0 - c.beta2) * gk * gk;
            out.push(shrink * x - step_size * m[k] / ((v[k] * inv_bias2).sqrt() + c.eps));
        }
        Ok(Tensor::from_vec(out, theta.shape(), theta.device())?)
    }
}

vectorized! {
    /// The Adam rule in f32 over slices, with constants (step size lr / bias1,
    /// 1 / bias2, coupled decay, beta1, beta2, eps, shrink factor); an empty `g` is a
    /// zero gradient.
    fn update_f32<'a>(k: [f32; 7], theta: &'a mut [f32], g: &'a [f32], m: &'a mut [f32], v: &'a mut [f32]) {
        let [step_size, inv_bias2, wd, b1, b2, eps, shrink] = k;
        let n = theta.len();
        let (m, v) = (&mut m[..n], &mut v[..n]);
        let zero = g.is_empty();
        for k in 0..n {
            let x = theta[k];
            let gk = if zero { 0.0 } else { g[k] } + wd * x;
            m[k] = b1 * m[k] + (1.0 - b1) * gk;
            v[k] = b2 * v[k] + (1.0 - b2) * gk * gk;
            theta[k] = shrink * x - step_size * m[k] / ((v[k] * inv_bias2).sqrt() + eps);
        }
    }
}

/// The update of one f32 variable, in place in candle's storage (both [`Adam::step`]
/// and [`Adam::step_flat`] come here).
fn in_place_f32(
    rule: &Rule,
    var: &candle_core::Var,
    grad: &[f32],
    m: &mut Vec<f32>,
    v: &mut Vec<f32>,
) -> Result<(), LearningError> {
    let op = InPlace {
        k: rule.f32_constants(),
        grad,
        moments: RefCell::new((m, v)),
    };
    Ok(var.as_tensor().inplace_op1(&op)?)
}

/// Elements per parallel block of the in-place update.
const BLOCK: usize = 1 << 14;

/// The update of one f32 variable in place (a candle in-place operation).
struct InPlace<'a> {
    k: [f32; 7],
    grad: &'a [f32],
    moments: RefCell<(&'a mut Vec<f32>, &'a mut Vec<f32>)>,
}

impl InplaceOp1 for InPlace<'_> {
    fn name(&self) -> &'static str {
        "adam-step"
    }

    fn cpu_fwd(&self, storage: &mut CpuStorage, layout: &Layout) -> candle_core::Result<()> {
        let CpuStorage::F32(values) = storage else {
            return Err(candle_core::Error::Msg(
                "the fused Adam step updates f32 variables".into(),
            ));
        };
        if !layout.is_contiguous() {
            return Err(candle_core::Error::Msg(
                "the fused Adam step needs a contiguous variable".into(),
            ));
        }
        let start = layout.start_offset();
        let theta = &mut values[start..start + layout.shape().elem_count()];
        let mut moments = self.moments.borrow_mut();
        let (m, v) = &mut *moments;
        let (k, grad) = (self.k, self.grad);
        let update = |k0: usize, th: &mut [f32], m: &mut [f32], v: &mut [f32]| {
            let g = if grad.is_empty() {
                &[][..]
            } else {
                &grad[k0..k0 + th.len()]
            };
            update_f32(k, th, g, m, v);
        };
        if theta.len() < 2 * BLOCK {
            update(0, theta, m, v);
            return Ok(());
        }
        pool::install(|| {
            theta
                .par_chunks_mut(BLOCK)
                .zip(m.par_chunks_mut(BLOCK))
                .zip(v.par_chunks_mut(BLOCK))
                .enumerate()
                .for_each(|(b, ((th, m), v))| update(b * BLOCK, th, m, v));
        });
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use candle_core::Var;

    #[test]
    fn first_steps_match_the_closed_form() {
        // One scalar theta = 2, loss = theta² / 2 so grad = theta; wd 0.5 -> g = 1.5 theta.
        // Step 1: m̂ = g, v̂ = g², update = lr g / (|g| + eps) ≈ lr.
        let mut params = ParamSet::new(0, DType::F64);
        let var =
            Var::from_tensor(&Tensor::new(&[2.0f64], &candle_core::Device::Cpu).unwrap()).unwrap();
        params_push(&mut params, var.clone());
        let mut adam = Adam::new(&params, AdamConfig::new(0.1, 0.5)).unwrap();
        let loss = (var.as_tensor().sqr().unwrap() * 0.5)
            .unwrap()
            .sum_all()
            .unwrap();
        adam.step(&params, &loss.backward().unwrap()).unwrap();
        let theta = var.as_tensor().to_vec1::<f64>().unwrap()[0];
        assert!((theta - 1.9).abs() < 1e-9, "theta {theta}");
        // Step 2 by hand: g2 = 1.5 theta1.
        let (g1, g2) = (3.0f64, 1.5 * theta);
        let m = 0.9 * 0.1 * g1 + 0.1 * g2;
        let v = 0.999 * 0.001 * g1 * g1 + 0.001 * g2 * g2;
        let expected =
            theta - 0.1 * (m / (1.0 - 0.81)) / ((v / (1.0 - 0.999f64.powi(2))).sqrt() + 1e-8);
        let loss = (var.as_tensor().sqr().unwrap() * 0.5)
            .unwrap()
            .sum_all()
            .unwrap();
        adam.step(&params, &loss.backward().unwrap()).unwrap();
        let theta = var.as_tensor().to_vec1::<f64>().unwrap()[0];
        assert!(
            (theta - expected).abs() < 1e-12,
            "theta {theta} vs {expected}"
        );
    }

    /// A weight the loss does not depend on, under each decay, in f64 and f32 (the
    /// fused path): coupled, Adam normalizes the decay term away and the weight moves by
    /// about lr per step (to zero within |theta| / lr steps); decoupled, it shrinks by
    /// exactly (1 - lr wd) per step.
    #[test]
    fn an_unused_weight_runs_to_zero_under_coupled_decay_and_shrinks_slowly_decoupled() {
        let (lr, wd, theta0, steps) = (1e-3, 1e-5, 0.05, 40usize);
        for dtype in [DType::F64, DType::F32] {
            for decoupled in [false, true] {
                let mut params = ParamSet::new(0, dtype);
                let t = Tensor::new(&[theta0], &candle_core::Device::Cpu)
                    .unwrap()
                    .to_dtype(dtype)
                    .unwrap();
                let var = Var::from_tensor(&t).unwrap();
                params_push(&mut params, var.clone());
                let mut config = AdamConfig::new(lr, wd);
                if decoupled {
                    config = config.decoupled();
                }
                let mut adam = Adam::new(&params, config).unwrap();
                // Gradients of a loss on another variable: none for theta.
                let other = Var::new(&[1.0f64], &candle_core::Device::Cpu).unwrap();
                let none = other.as_tensor().sqr().unwrap().sum_all().unwrap();
                let none = none.backward().unwrap();
                for _ in 0..steps {
                    match dtype {
                        DType::F32 => adam.step_flat(&params, &[Vec::new()]).unwrap(),
                        _ => adam.step(&params, &none).unwrap(),
                    }
                }
                let theta: f64 = var
                    .as_tensor()
                    .to_dtype(DType::F64)
                    .unwrap()
                    .to_vec1::<f64>()
                    .unwrap()[0];
                let tol = if dtype == DType::F32 { 1e-7 } else { 1e-12 };
                if decoupled {
                    let want = theta0 * (1.0 - lr * wd).powi(steps as i32);
                    assert!((theta - want).abs() < tol, "{dtype:?}: {theta} vs {want}");
                } else {
                    // g = wd theta keeps one sign, so each step moves theta by at
                    // most lr (|m̂| <= sqrt(v̂)) and, while theta stays of the same
                    // order, by most of it.
                    let moved = theta0 - theta;
                    let budget = lr * steps as f64;
                    assert!(
                        moved > 0.5 * budget && moved <= budget * (1.0 + 1e-6),
                        "{dtype:?}: moved {moved} of at most {budget}"
                    );
                }
            }
        }
    }

    fn params_push(params: &mut ParamSet, var: Var) {
        params.push_for_test("theta", var);
    }
}
