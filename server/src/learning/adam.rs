//! Adam with coupled L2 weight decay, as PyTorch's `torch.optim.Adam(weight_decay=..)`
//! (the optimizer the paper names): the decay term `wd * theta` is added to the
//! gradient before the moment updates, unlike AdamW's decoupled decay.
//!
//! With g = grad + wd theta, step t (from 1):
//!   m = b1 m + (1 - b1) g,  v = b2 v + (1 - b2) g²,
//!   theta -= lr (m / (1 - b1^t)) / (sqrt(v / (1 - b2^t)) + eps).
//! The moments live in f64 buffers and each variable is updated in one fused loop
//! (instead of a dozen whole-tensor operations with their allocations); they are saved
//! with a checkpoint so a resumed run continues exactly where it stopped.

use std::collections::HashMap;
use std::path::Path;

use std::cell::RefCell;

use candle_core::{
    backprop::GradStore, CpuStorage, DType, Device, InplaceOp1, Layout, Tensor, WithDType,
};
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
    /// Coupled L2 weight decay.
    pub weight_decay: f64,
    pub beta1: f64,
    pub beta2: f64,
    pub eps: f64,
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
        }
    }
}

/// Optimizer state over a [`ParamSet`]: the moments of every variable as flat f64
/// buffers, updated in one fused pass per variable (read θ and g once, write θ once).
pub struct Adam {
    pub config: AdamConfig,
    /// Steps taken so far.
    pub step: u64,
    m: Vec<Vec<f64>>,
    v: Vec<Vec<f64>>,
}

impl Adam {
    pub fn new(params: &ParamSet, config: AdamConfig) -> Result<Self, LearningError> {
        let zeros: Vec<Vec<f64>> = params
            .vars()
            .iter()
            .map(|(_, v)| vec![0.0; v.elem_count()])
            .collect();
        Ok(Self {
            config,
            step: 0,
            m: zeros.clone(),
            v: zeros,
        })
    }

    /// One update from the gradients of a scalar loss. Variables the loss does not
    /// depend on receive only the decay.
    pub fn step(&mut self, params: &ParamSet, grads: &GradStore) -> Result<(), LearningError> {
        self.step += 1;
        let c = self.config;
        let t = self.step as i32;
        let rule = Rule {
            c,
            bias1: 1.0 - c.beta1.powi(t),
            bias2: 1.0 - c.beta2.powi(t),
        };
        for (i, (_, var)) in params.vars().iter().enumerate() {
            let theta = var.as_tensor();
            let grad = grads.get(theta);
            let (m, v) = (&mut self.m[i], &mut self.v[i]);
            let next = match theta.dtype() {
                DType::F32 => rule.apply::<f32>(theta, grad, m, v)?,
                DType::F64 => rule.apply::<f64>(theta, grad, m, v)?,
                other => {
                    return Err(LearningError::Setting(format!(
                        "Adam supports f32 and f64 variables, not {other:?}"
                    )))
                }
            };
            var.set(&next)?;
        }
        Ok(())
    }

    /// One update from gradients in flat f32 buffers, one per variable in the set's
    /// order (the fused kernels' output), applied in place to candle's storage. The
    /// same rule as [`Adam::step`]; an empty buffer means a zero gradient.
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
        self.step += 1;
        let c = self.config;
        let t = self.step as i32;
        let rule = Rule {
            c,
            bias1: 1.0 - c.beta1.powi(t),
            bias2: 1.0 - c.beta2.powi(t),
        };
        for (i, (name, var)) in params.vars().iter().enumerate() {
            let n = var.elem_count();
            if !grads[i].is_empty() && grads[i].len() != n {
                return Err(LearningError::Architecture(format!(
                    "gradient of {name} has {} values for {n}",
                    grads[i].len()
                )));
            }
            let op = InPlace {
                rule: &rule,
                grad: &grads[i],
                moments: RefCell::new((&mut self.m[i], &mut self.v[i])),
            };
            var.as_tensor().inplace_op1(&op)?;
        }
        Ok(())
    }

    /// Saves the moments (`m.NAME`, `v.NAME`, f64); the step count goes in the caller's
    /// checkpoint record.
    pub fn save(&self, params: &ParamSet, path: &Path) -> Result<(), LearningError> {
        let mut map = HashMap::new();
        for (i, (name, var)) in params.vars().iter().enumerate() {
            let shape = var.dims();
            map.insert(
                format!("m.{name}"),
                Tensor::from_slice(&self.m[i], shape, &Device::Cpu)?,
            );
            map.insert(
                format!("v.{name}"),
                Tensor::from_slice(&self.v[i], shape, &Device::Cpu)?,
            );
        }
        save_tensors(&map, path)
    }

    /// Restores moments saved by [`Adam::save`] and sets the step count.
    pub fn load(&mut self, params: &ParamSet, path: &Path, step: u64) -> Result<(), LearningError> {
        let map = load_tensors(path)?;
        let mut m = Vec::new();
        let mut v = Vec::new();
        for (name, var) in params.vars() {
            for (prefix, out) in [("m", &mut m), ("v", &mut v)] {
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
                out.push(t.flatten_all()?.to_dtype(DType::F64)?.to_vec1::<f64>()?);
            }
        }
        self.m = m;
        self.v = v;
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
    /// The same update on slices of an f32 variable (an empty `g` is a zero gradient),
    /// vectorized where the CPU allows.
    fn apply_slices(&self, theta: &mut [f32], g: &[f32], m: &mut [f64], v: &mut [f64]) {
        let c = self.c;
        let k = [
            c.lr / self.bias1,
            1.0 / self.bias2,
            c.weight_decay,
            c.beta1,
            c.beta2,
            c.eps,
        ];
        update_slices(k, theta, g, m, v)
    }

    /// θ' from θ, its gradient (None: zero) and the moments, updating the moments.
    fn apply<T: WithDType>(
        &self,
        theta: &Tensor,
        grad: Option<&Tensor>,
        m: &mut [f64],
        v: &mut [f64],
    ) -> Result<Tensor, LearningError> {
        let c = self.c;
        let th: Vec<T> = theta.flatten_all()?.to_vec1()?;
        let g: Option<Vec<T>> = match grad {
            Some(g) => Some(g.flatten_all()?.to_dtype(T::DTYPE)?.to_vec1()?),
            None => None,
        };
        let step_size = c.lr / self.bias1;
        let inv_bias2 = 1.0 / self.bias2;
        let mut out = Vec::with_capacity(th.len());
        for (k, x) in th.iter().enumerate() {
            let x = x.to_f64();
            let gk = g.as_ref().map_or(0.0, |g| g[k].to_f64()) + c.weight_decay * x;
            m[k] = c.beta1 * m[k] + (1.0 - c.beta1) * gk;
            v[k] = c.beta2 * v[k] + (1.0 - c.beta2) * gk * gk;
            out.push(T::from_f64(
                x - step_size * m[k] / ((v[k] * inv_bias2).sqrt() + c.eps),
            ));
        }
        Ok(Tensor::from_vec(out, theta.shape(), theta.device())?)
    }
}

vectorized! {
    /// The Adam rule over slices with constants (step size lr / bias1, 1 / bias2,
    /// decay, beta1, beta2, eps); an empty `g` is a zero gradient.
    fn update_slices<'a>(k: [f64; 6], theta: &'a mut [f32], g: &'a [f32], m: &'a mut [f64], v: &'a mut [f64]) {
        let [step_size, inv_bias2, wd, b1, b2, eps] = k;
        let n = theta.len();
        let (m, v) = (&mut m[..n], &mut v[..n]);
        let zero = g.is_empty();
        for k in 0..n {
            let x = theta[k] as f64;
            let gk = if zero { 0.0 } else { g[k] as f64 } + wd * x;
            m[k] = b1 * m[k] + (1.0 - b1) * gk;
            v[k] = b2 * v[k] + (1.0 - b2) * gk * gk;
            theta[k] = (x - step_size * m[k] / ((v[k] * inv_bias2).sqrt() + eps)) as f32;
        }
    }
}

/// Elements per parallel block of the in-place update.
const BLOCK: usize = 1 << 14;

/// The update of one f32 variable in place (a candle in-place operation).
struct InPlace<'a> {
    rule: &'a Rule,
    grad: &'a [f32],
    moments: RefCell<(&'a mut Vec<f64>, &'a mut Vec<f64>)>,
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
        let (rule, grad) = (self.rule, self.grad);
        let update = |k0: usize, th: &mut [f32], m: &mut [f64], v: &mut [f64]| {
            let g = if grad.is_empty() {
                &[][..]
            } else {
                &grad[k0..k0 + th.len()]
            };
            rule.apply_slices(th, g, m, v);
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

    fn params_push(params: &mut ParamSet, var: Var) {
        params.push_for_test("theta", var);
    }
}
