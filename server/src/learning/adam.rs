//! Adam with coupled L2 weight decay, as PyTorch's `torch.optim.Adam(weight_decay=..)`
//! (the optimizer the paper names): the decay term `wd * theta` is added to the
//! gradient before the moment updates, unlike AdamW's decoupled decay.
//!
//! With g = grad + wd theta, step t (from 1):
//!   m = b1 m + (1 - b1) g,  v = b2 v + (1 - b2) g²,
//!   theta -= lr (m / (1 - b1^t)) / (sqrt(v / (1 - b2^t)) + eps).
//! The moments are plain tensors, saved with a checkpoint so a resumed run continues
//! exactly where it stopped.

use std::collections::HashMap;
use std::path::Path;

use candle_core::{backprop::GradStore, Tensor};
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

/// Optimizer state over a [`ParamSet`].
pub struct Adam {
    pub config: AdamConfig,
    /// Steps taken so far.
    pub step: u64,
    m: Vec<Tensor>,
    v: Vec<Tensor>,
}

impl Adam {
    pub fn new(params: &ParamSet, config: AdamConfig) -> Result<Self, LearningError> {
        let zeros = |_: ()| -> Result<Vec<Tensor>, LearningError> {
            params
                .vars()
                .iter()
                .map(|(_, v)| Ok(v.as_tensor().zeros_like()?))
                .collect()
        };
        Ok(Self {
            config,
            step: 0,
            m: zeros(())?,
            v: zeros(())?,
        })
    }

    /// One update from the gradients of a scalar loss. Variables the loss does not
    /// depend on receive only the decay.
    pub fn step(&mut self, params: &ParamSet, grads: &GradStore) -> Result<(), LearningError> {
        self.step += 1;
        let c = self.config;
        let t = self.step as i32;
        let bias1 = 1.0 - c.beta1.powi(t);
        let bias2 = 1.0 - c.beta2.powi(t);
        for (i, (_, var)) in params.vars().iter().enumerate() {
            let theta = var.as_tensor();
            let mut g = match grads.get(theta) {
                Some(g) => g.clone(),
                None => theta.zeros_like()?,
            };
            if c.weight_decay != 0.0 {
                g = (g + theta.detach().affine(c.weight_decay, 0.0)?)?;
            }
            self.m[i] = (self.m[i].affine(c.beta1, 0.0)? + g.affine(1.0 - c.beta1, 0.0)?)?;
            self.v[i] = (self.v[i].affine(c.beta2, 0.0)? + g.sqr()?.affine(1.0 - c.beta2, 0.0)?)?;
            let denom = self.v[i]
                .affine(1.0 / bias2, 0.0)?
                .sqrt()?
                .affine(1.0, c.eps)?;
            let update = self.m[i].affine(c.lr / bias1, 0.0)?.div(&denom)?;
            var.set(&theta.detach().sub(&update)?)?;
        }
        Ok(())
    }

    /// Saves the moments (`m.NAME`, `v.NAME`); the step count goes in the caller's
    /// checkpoint record.
    pub fn save(&self, params: &ParamSet, path: &Path) -> Result<(), LearningError> {
        let mut map = HashMap::new();
        for (i, (name, _)) in params.vars().iter().enumerate() {
            map.insert(format!("m.{name}"), self.m[i].clone());
            map.insert(format!("v.{name}"), self.v[i].clone());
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
                out.push(t.clone());
            }
        }
        self.m = m;
        self.v = v;
        self.step = step;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use candle_core::{DType, Var};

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
