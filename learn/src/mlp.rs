//! Multi-layer perceptrons on candle with named, seeded parameters.
//!
//! A [`ParamSet`] owns every trainable variable of a model under a dotted name
//! (`encoder.l0.weight`), in creation order, so that checkpoints are safetensors files
//! keyed by those names and an optimizer can walk the same list. Weights are
//! initialised from a seeded ChaCha stream, by default with PyTorch's `nn.Linear` start
//! (weight and bias uniform in ±1/sqrt(fan_in)) or variance-preserving ([`Init`]), so a
//! training run is reproducible from its seed (candle's own initialisers draw from an
//! unseeded generator).
//!
//! An [`Mlp`] is a chain of affine layers with an activation after every layer but the
//! last. [`Mlp::detached`] gives a copy whose weights share storage with the variables
//! but record no autograd graph, for sampling.

use std::collections::HashMap;
use std::path::Path;

use candle_core::{DType, Device, Module, Tensor, Var};
use candle_nn::Linear;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::LearningError;

/// Hidden-layer nonlinearity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Activation {
    /// max(x, slope x); the paper's autoencoder (PyTorch's default slope is 0.01).
    LeakyRelu { slope: f64 },
    /// x sigmoid(x) (Swish / SiLU); the paper's velocity network.
    Swish,
}

impl Activation {
    fn apply(self, x: &Tensor) -> candle_core::Result<Tensor> {
        match self {
            // max(x, s x) equals leaky ReLU for 0 <= s <= 1.
            Activation::LeakyRelu { slope } => x.maximum(&x.affine(slope, 0.0)?),
            Activation::Swish => candle_nn::ops::silu(x),
        }
    }
}

impl Activation {
    /// E[act(x)²] for x ~ N(0, 1): how much of a unit-variance input's second moment a
    /// layer's activation passes on (Swish 0.3557; leaky ReLU
    /// (1 + slope²) / 2). A unit test checks both against a Monte Carlo estimate.
    pub fn second_moment(self) -> f64 {
        match self {
            Activation::LeakyRelu { slope } => 0.5 * (1.0 + slope * slope),
            Activation::Swish => 0.3557,
        }
    }
}

/// How an [`Mlp`]'s weights start.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Init {
    /// PyTorch's `nn.Linear` default: weight and bias uniform in ±1/sqrt(fan_in). Each
    /// layer keeps about a third of its input's variance, less the activation's share:
    /// through the paper's six Swish layers a unit input reaches the last hidden layer
    /// at a standard deviation near 0.01, where the network is nearly linear.
    #[default]
    Torch,
    /// Variance-preserving: weights uniform with variance 1/fan_in on the first layer
    /// and 1/(fan_in E[act(x)²]) after an activation, biases zero, so that every
    /// layer's pre-activations keep a standard deviation of about one.
    Preserving,
}

impl Init {
    /// Its name on the command line and in stored settings.
    pub fn name(self) -> &'static str {
        match self {
            Init::Torch => "torch",
            Init::Preserving => "preserving",
        }
    }
}

impl std::str::FromStr for Init {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "torch" => Ok(Init::Torch),
            "preserving" => Ok(Init::Preserving),
            other => Err(format!(
                "unknown initialisation `{other}` (torch, preserving)"
            )),
        }
    }
}

/// The trainable variables of a model, by name, in creation order.
#[derive(Debug, Clone)]
pub struct ParamSet {
    pub dtype: DType,
    vars: Vec<(String, Var)>,
    rng: ChaCha8Rng,
}

impl ParamSet {
    /// An empty set whose initial values come from `seed`.
    pub fn new(seed: u64, dtype: DType) -> Self {
        Self {
            dtype,
            vars: Vec::new(),
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }

    /// A new variable of `shape` with entries uniform in [-bound, bound].
    fn uniform(&mut self, name: String, shape: &[usize], bound: f64) -> Result<Var, LearningError> {
        let n: usize = shape.iter().product();
        let values: Vec<f64> = (0..n)
            .map(|_| self.rng.random_range(-bound..=bound))
            .collect();
        let t = Tensor::from_vec(values, shape, &Device::Cpu)?.to_dtype(self.dtype)?;
        let var = Var::from_tensor(&t)?;
        self.vars.push((name, var.clone()));
        Ok(var)
    }

    pub fn vars(&self) -> &[(String, Var)] {
        &self.vars
    }

    /// A new bias-free layer `fan_in -> fan_out` named `name`, initialised like
    /// `nn.Linear(bias=False)` (uniform in ±1/sqrt(fan_in)).
    pub fn linear_weight(
        &mut self,
        name: &str,
        fan_out: usize,
        fan_in: usize,
    ) -> Result<Linear, LearningError> {
        let bound = 1.0 / (fan_in as f64).sqrt();
        let w = self.uniform(name.to_string(), &[fan_out, fan_in], bound)?;
        Ok(Linear::new(w.as_tensor().clone(), None))
    }

    /// The variable called `name`.
    pub fn get(&self, name: &str) -> Result<&Var, LearningError> {
        self.vars
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v)
            .ok_or_else(|| LearningError::Architecture(format!("no variable named {name}")))
    }

    /// Overwrites the variable called `name` (same shape).
    pub fn set(&self, name: &str, value: &Tensor) -> Result<(), LearningError> {
        let var = self.get(name)?;
        if var.dims() != value.dims() {
            return Err(LearningError::Architecture(format!(
                "{name} has shape {:?}, got {:?}",
                var.dims(),
                value.dims()
            )));
        }
        Ok(var.set(&value.to_dtype(self.dtype)?)?)
    }

    /// Current values keyed by name (detached copies sharing no graph).
    pub fn tensors(&self) -> HashMap<String, Tensor> {
        self.vars
            .iter()
            .map(|(n, v)| (n.clone(), v.as_detached_tensor()))
            .collect()
    }

    /// Writes every variable to a safetensors file (through a temporary file, so a
    /// crash never leaves a truncated checkpoint).
    pub fn save(&self, path: &Path) -> Result<(), LearningError> {
        save_tensors(&self.tensors(), path)
    }

    /// Overwrites every variable from a safetensors file written by [`ParamSet::save`]
    /// for the same architecture; a missing name or a shape mismatch is an error and
    /// leaves the variables as they were.
    pub fn load(&self, path: &Path) -> Result<(), LearningError> {
        let loaded = load_tensors(path)?;
        self.assign(&loaded, path)
    }

    /// Overwrites every variable from named tensors (all checked before any write).
    pub fn assign(
        &self,
        values: &HashMap<String, Tensor>,
        origin: &Path,
    ) -> Result<(), LearningError> {
        for (name, var) in &self.vars {
            let t = values.get(name).ok_or_else(|| LearningError::Checkpoint {
                path: origin.to_path_buf(),
                reason: format!("no tensor named {name}"),
            })?;
            if t.dims() != var.dims() {
                return Err(LearningError::Checkpoint {
                    path: origin.to_path_buf(),
                    reason: format!(
                        "{name} has shape {:?}, the model needs {:?}",
                        t.dims(),
                        var.dims()
                    ),
                });
            }
        }
        for (name, var) in &self.vars {
            var.set(&values[name].to_dtype(self.dtype)?)?;
        }
        Ok(())
    }
}

/// Saves named tensors atomically (write to `*.tmp`, then rename).
pub fn save_tensors(tensors: &HashMap<String, Tensor>, path: &Path) -> Result<(), LearningError> {
    let tmp = path.with_extension("safetensors.tmp");
    candle_core::safetensors::save(tensors, &tmp)?;
    std::fs::rename(&tmp, path).map_err(|e| LearningError::Io {
        path: path.to_path_buf(),
        reason: e.to_string(),
    })
}

/// Loads every tensor of a safetensors file.
pub fn load_tensors(path: &Path) -> Result<HashMap<String, Tensor>, LearningError> {
    if !path.is_file() {
        return Err(LearningError::Checkpoint {
            path: path.to_path_buf(),
            reason: "file not found".into(),
        });
    }
    candle_core::safetensors::load(path, &Device::Cpu).map_err(|e| LearningError::Checkpoint {
        path: path.to_path_buf(),
        reason: e.to_string(),
    })
}

/// Affine layers with an activation after each but the last.
#[derive(Debug, Clone)]
pub struct Mlp {
    layers: Vec<Linear>,
    activation: Activation,
}

impl Mlp {
    /// Layers `dims[0] -> dims[1] -> ... -> dims[n]`, variables `{prefix}.l{i}.weight`
    /// (out x in) and `{prefix}.l{i}.bias`.
    pub fn new(
        params: &mut ParamSet,
        prefix: &str,
        dims: &[usize],
        activation: Activation,
    ) -> Result<Self, LearningError> {
        Self::with_init(params, prefix, dims, activation, Init::Torch)
    }

    /// [`Mlp::new`] with the weights started as `init` says.
    pub fn with_init(
        params: &mut ParamSet,
        prefix: &str,
        dims: &[usize],
        activation: Activation,
        init: Init,
    ) -> Result<Self, LearningError> {
        if dims.len() < 2 || dims.contains(&0) {
            return Err(LearningError::Architecture(format!(
                "layer sizes {dims:?} need at least two positive entries"
            )));
        }
        let mut layers = Vec::with_capacity(dims.len() - 1);
        for (i, pair) in dims.windows(2).enumerate() {
            let (fan_in, fan_out) = (pair[0], pair[1]);
            let (w_bound, b_bound) = match init {
                Init::Torch => {
                    let bound = 1.0 / (fan_in as f64).sqrt();
                    (bound, bound)
                }
                Init::Preserving => {
                    // A layer after an activation sees E[act²] of a unit variance.
                    let moment = if i == 0 {
                        1.0
                    } else {
                        activation.second_moment()
                    };
                    // Uniform in ±b has variance b²/3.
                    ((3.0 / (fan_in as f64 * moment)).sqrt(), 0.0)
                }
            };
            let w = params.uniform(format!("{prefix}.l{i}.weight"), &[fan_out, fan_in], w_bound)?;
            let b = params.uniform(format!("{prefix}.l{i}.bias"), &[fan_out], b_bound)?;
            layers.push(Linear::new(
                w.as_tensor().clone(),
                Some(b.as_tensor().clone()),
            ));
        }
        Ok(Self { layers, activation })
    }

    /// The same network on detached weights: evaluating it records no graph.
    pub fn detached(&self) -> Self {
        let layers = self
            .layers
            .iter()
            .map(|l| Linear::new(l.weight().detach(), l.bias().map(Tensor::detach)))
            .collect();
        Self {
            layers,
            activation: self.activation,
        }
    }

    /// Each layer's weight (out x in) and bias tensors, first layer first.
    pub fn layer_tensors(&self) -> Vec<(&Tensor, Option<&Tensor>)> {
        self.layers.iter().map(|l| (l.weight(), l.bias())).collect()
    }

    pub fn activation(&self) -> Activation {
        self.activation
    }

    pub fn input_dim(&self) -> usize {
        self.layers[0].weight().dims()[1]
    }

    pub fn output_dim(&self) -> usize {
        self.layers[self.layers.len() - 1].weight().dims()[0]
    }

    /// Runs layers 1.. on the first layer's pre-activation output `h0`.
    pub fn forward_after_first(&self, h0: &Tensor) -> candle_core::Result<Tensor> {
        let mut h = h0.clone();
        for layer in &self.layers[1..] {
            h = self.activation.apply(&h)?;
            h = layer.forward(&h)?;
        }
        Ok(h)
    }

    pub fn forward(&self, x: &Tensor) -> candle_core::Result<Tensor> {
        let h0 = self.layers[0].forward(x)?;
        self.forward_after_first(&h0)
    }
}

#[cfg(test)]
impl ParamSet {
    pub(crate) fn push_for_test(&mut self, name: &str, var: Var) {
        self.vars.push((name.to_string(), var));
    }
}
