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

use candle_core::{backprop::GradStore, DType, Device, Tensor, WithDType};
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
