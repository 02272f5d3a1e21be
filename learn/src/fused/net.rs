//! Forward and backward passes of an MLP on plain f32 slices with reused buffers: one
//! product per layer, bias and activation in one pass over its output, and in the
//! backward pass the weight gradient, the bias gradient and the input gradient with the
//! activation's derivative folded in. The weights are read in place from candle's
//! storage ([`with_f32`]); nothing is allocated once the buffers have grown to a
//! batch's size.

use candle_core::{CpuStorage, Storage, Tensor};

use super::elementwise::{activation_backward, add_bias, bias_activation, column_sums};
use super::gemm::{matmul, View};
use super::pool;
use crate::{Activation, LearningError, Mlp, ParamSet};
use rayon::prelude::*;

/// One affine layer: weight (n_out x n_in, row-major; with `transposed`, n_in x n_out)
/// and bias.
#[derive(Debug, Clone, Copy)]
pub struct Layer<'a> {
    pub w: &'a [f32],
    pub b: &'a [f32],
    pub n_out: usize,
    pub n_in: usize,
    pub transposed: bool,
}

impl Layer<'_> {
    /// The weight as the right operand of input rows x weightᵀ.
    fn rhs(&self) -> View<'_> {
        if self.transposed {
            View::rows(self.w, self.n_out)
        } else {
            View::transposed(self.w, self.n_in)
        }
    }
}

/// An MLP's weights copied once for inference, each transposed (n_in x n_out,
/// row-major): products with few input rows (sampling) then read every weight row
/// contiguously (the layout the `gemm` kernels run fastest with few rows).
#[derive(Debug, Clone)]
pub struct FrozenMlp {
    layers: Vec<(Vec<f32>, Vec<f32>, usize, usize)>,
    pub activation: Activation,
}

/// Each layer's weight and bias with the weight's (n_out, n_in).
fn affine_layers(mlp: &Mlp) -> Result<Vec<(&Tensor, &Tensor, usize, usize)>, LearningError> {
    mlp.layer_tensors()
        .into_iter()
        .map(|(w, b)| {
            let b = b.ok_or_else(|| LearningError::Architecture("a layer without bias".into()))?;
            let (n_out, n_in) = w.dims2()?;
            Ok((w, b, n_out, n_in))
        })
        .collect()
}

impl FrozenMlp {
    pub fn new(mlp: &Mlp) -> Result<Self, LearningError> {
        let mut layers = Vec::new();
        for (w, b, n_out, n_in) in affine_layers(mlp)? {
            let wt: Vec<f32> = w
                .to_dtype(candle_core::DType::F32)?
                .t()?
                .contiguous()?
                .flatten_all()?
                .to_vec1()?;
            let b: Vec<f32> = b.to_dtype(candle_core::DType::F32)?.to_vec1()?;
            layers.push((wt, b, n_out, n_in));
        }
        Ok(Self {
            layers,
            activation: mlp.activation(),
        })
    }

    pub fn layers(&self) -> Vec<Layer<'_>> {
        self.layers
            .iter()
            .map(|(w, b, n_out, n_in)| Layer {
                w,
                b,
                n_out: *n_out,
                n_in: *n_in,
                transposed: true,
            })
            .collect()
    }

    pub fn input_dim(&self) -> usize {
        self.layers[0].3
    }

    pub fn output_dim(&self) -> usize {
        self.layers[self.layers.len() - 1].2
    }
}

/// Runs `f` on the values of contiguous f32 CPU tensors, read in place (the tensors are
/// read-locked meanwhile).
pub fn with_f32<R>(
    tensors: &[&Tensor],
    f: impl FnOnce(&[&[f32]]) -> R,
) -> Result<R, LearningError> {
    let guards: Vec<_> = tensors.iter().map(|t| t.storage_and_layout()).collect();
    let mut slices = Vec::with_capacity(guards.len());
    for (storage, layout) in &guards {
        let start = layout.start_offset();
        let len = layout.shape().elem_count();
        match &**storage {
            Storage::Cpu(CpuStorage::F32(v)) if layout.is_contiguous() => {
                slices.push(&v[start..start + len])
            }
            _ => {
                return Err(LearningError::Architecture(
                    "the fused kernels need contiguous f32 tensors on the CPU".into(),
                ))
            }
        }
    }
    Ok(f(&slices))
}

/// Where an MLP's layers sit among a [`ParamSet`]'s variables, with the layer sizes.
#[derive(Debug, Clone)]
pub struct MlpSlots {
    /// (weight index, bias index, n_out, n_in) per layer.
    layers: Vec<(usize, usize, usize, usize)>,
    pub activation: Activation,
}

impl MlpSlots {
    /// The slots of `mlp`'s layers among `params`' variables (f32 only: the fused
    /// kernels run in f32).
    pub fn in_params(mlp: &Mlp, params: &ParamSet) -> Result<Self, LearningError> {
        if params.dtype != candle_core::DType::F32 {
            return Err(LearningError::Architecture(
                "the fused kernels run in f32".into(),
            ));
        }
        let find = |t: &Tensor| {
            params
                .vars()
                .iter()
                .position(|(_, v)| v.as_tensor().id() == t.id())
                .ok_or_else(|| {
                    LearningError::Architecture("a layer outside the model's variables".into())
                })
        };
        let mut layers = Vec::new();
        for (w, b, n_out, n_in) in affine_layers(mlp)? {
            layers.push((find(w)?, find(b)?, n_out, n_in));
        }
        Ok(Self {
            layers,
            activation: mlp.activation(),
        })
    }

    /// The layers on the values of the listed tensors.
    pub fn layers<'a>(&self, values: &[&'a [f32]]) -> Vec<Layer<'a>> {
        self.layers
            .iter()
            .map(|&(w, b, n_out, n_in)| Layer {
                w: values[w],
                b: values[b],
                n_out,
                n_in,
                transposed: false,
            })
            .collect()
    }
}

/// The activations of one batch through one MLP, kept for its backward pass.
#[derive(Debug, Default)]
pub struct Trace {
    pub rows: usize,
    /// Per layer, rows x n_out: after the activation (hidden layers) or affine (last).
    outs: Vec<Vec<f32>>,
    /// Per hidden layer, the sigmoid of the pre-activation (swish only).
    sigs: Vec<Vec<f32>>,
    delta: Vec<f32>,
    spare: Vec<f32>,
}

impl Trace {
    /// The last layer's output (rows x n_out).
    pub fn output(&self) -> &[f32] {
        self.outs.last().map_or(&[], |v| v.as_slice())
    }

    /// The same, writable (to add a parallel path's output).
    pub fn output_mut(&mut self) -> &mut [f32] {
        self.outs.last_mut().map_or(&mut [], |v| v.as_mut_slice())
    }
}

fn sized(v: &mut Vec<f32>, len: usize) {
    if v.len() != len {
        v.resize(len, 0.0);
    }
}

/// Values per parallel block of an element-wise pass (whole rows of `width`), or None
/// when the pass is too small to split.
fn block_len(len: usize, width: usize) -> Option<usize> {
    let rows = len / width.max(1);
    let parts = pool::threads().min(rows);
    (len >= 1 << 15 && parts > 1).then(|| rows.div_ceil(parts) * width)
}

/// `f(block of y, block of sig)` over row blocks in parallel; `sig` is empty or as long
/// as `y`.
fn par_rows2(
    y: &mut [f32],
    sig: &mut [f32],
    width: usize,
    f: impl Fn(&mut [f32], &mut [f32]) + Sync + Send,
) {
    let Some(chunk) = block_len(y.len(), width) else {
        return f(y, sig);
    };
    pool::install(|| {
        if sig.is_empty() {
            y.par_chunks_mut(chunk).for_each(|y| f(y, &mut []));
        } else {
            y.par_chunks_mut(chunk)
                .zip(sig.par_chunks_mut(chunk))
                .for_each(|(y, s)| f(y, s));
        }
    });
}

/// `f(block of d, same block of a, same block of b)` over row blocks in parallel; `a`
/// and `b` are empty or as long as `d`.
fn par_rows3(
    d: &mut [f32],
    a: &[f32],
    b: &[f32],
    width: usize,
    f: impl Fn(&mut [f32], &[f32], &[f32]) + Sync + Send,
) {
    let Some(chunk) = block_len(d.len(), width) else {
        return f(d, a, b);
    };
    let part = |s: &[f32], i: usize, len: usize| -> std::ops::Range<usize> {
        if s.is_empty() {
            0..0
        } else {
            i * chunk..i * chunk + len
        }
    };
    pool::install(|| {
        d.par_chunks_mut(chunk).enumerate().for_each(|(i, d)| {
            let len = d.len();
            f(d, &a[part(a, i, len)], &b[part(b, i, len)])
        });
    });
}

/// The forward pass of `rows` input rows (rows x n_in of the first layer) into `trace`.
pub fn forward(layers: &[Layer], act: Activation, input: &[f32], rows: usize, trace: &mut Trace) {
    let n_layers = layers.len();
    trace.rows = rows;
    trace.outs.resize_with(n_layers, Vec::new);
    trace.sigs.resize_with(n_layers, Vec::new);
    for (l, layer) in layers.iter().enumerate() {
        let (done, rest) = trace.outs.split_at_mut(l);
        let x: &[f32] = if l == 0 { input } else { &done[l - 1] };
        let y = &mut rest[0];
        sized(y, rows * layer.n_out);
        matmul(
            rows,
            layer.n_out,
            layer.n_in,
            View::rows(x, layer.n_in),
            layer.rhs(),
            y,
            false,
        );
        if l + 1 < n_layers {
            let sig = &mut trace.sigs[l];
            if matches!(act, Activation::Swish) {
                sized(sig, rows * layer.n_out);
            }
            par_rows2(y, sig, layer.n_out, |y, s| {
                bias_activation(y, s, layer.b, act)
            });
        } else {
            add_bias(y, layer.b);
        }
    }
}

/// Gradient buffers, one per tensor of the list the slots index.
pub type Grads = [Vec<f32>];

/// The backward pass: from dL/d(output) in `d_out` (rows x n_out, consumed), writes each
/// layer's weight and bias gradients into `grads` at its slots and, with `d_input`,
/// dL/d(input) (rows x n_in).
pub fn backward(
    slots: &MlpSlots,
    layers: &[Layer],
    input: &[f32],
    trace: &mut Trace,
    d_out: &[f32],
    grads: &mut Grads,
    d_input: Option<&mut Vec<f32>>,
) {
    let rows = trace.rows;
    let act = slots.activation;
    let mut delta = std::mem::take(&mut trace.delta);
    let mut spare = std::mem::take(&mut trace.spare);
    delta.clear();
    delta.extend_from_slice(d_out);
    let mut d_input = d_input;
    for l in (0..layers.len()).rev() {
        let layer = layers[l];
        assert!(
            !layer.transposed,
            "the backward pass runs on a model's own variables"
        );
        let (n, k) = (layer.n_out, layer.n_in);
        let x: &[f32] = if l == 0 { input } else { &trace.outs[l - 1] };
        let (wi, bi, _, _) = slots.layers[l];
        sized(&mut grads[wi], n * k);
        matmul(
            n,
            k,
            rows,
            View::transposed(&delta, n),
            View::rows(x, k),
            &mut grads[wi],
            false,
        );
        sized(&mut grads[bi], n);
        column_sums(&delta, &mut grads[bi]);
        if l == 0 && d_input.is_none() {
            break;
        }
        let target = if l == 0 {
            d_input.as_deref_mut().expect("checked")
        } else {
            &mut spare
        };
        sized(target, rows * k);
        matmul(
            rows,
            k,
            n,
            View::rows(&delta, n),
            View::rows(layer.w, k),
            target,
            false,
        );
        if l > 0 {
            par_rows3(
                &mut spare,
                &trace.outs[l - 1],
                &trace.sigs[l - 1],
                k,
                |d, out, sig| activation_backward(d, out, sig, act),
            );
            std::mem::swap(&mut delta, &mut spare);
        }
    }
    trace.delta = delta;
    trace.spare = spare;
}

/// Appends the rows `batch` of `src` (rows of `width` values) to `out`, after clearing it.
pub fn gather_rows(src: &[f32], width: usize, batch: &[usize], out: &mut Vec<f32>) {
    out.clear();
    for &i in batch {
        out.extend_from_slice(&src[i * width..(i + 1) * width]);
    }
}

/// Runs `f` on the values of every variable of `params`, read in place.
pub fn with_params<R>(
    params: &ParamSet,
    f: impl FnOnce(&[&[f32]]) -> R,
) -> Result<R, LearningError> {
    let tensors: Vec<&Tensor> = params.vars().iter().map(|(_, v)| v.as_tensor()).collect();
    with_f32(&tensors, f)
}

/// Mean of (y - t)² (accumulated in f64) and, with `grad`, its gradient 2 (y - t) / n.
pub fn squared_error(y: &[f32], t: &[f32], grad: Option<&mut Vec<f32>>) -> f64 {
    let n = y.len() as f64;
    let sum: f64 = y.iter().zip(t).map(|(a, b)| ((a - b) as f64).powi(2)).sum();
    if let Some(g) = grad {
        let scale = (2.0 / n) as f32;
        g.clear();
        g.extend(y.iter().zip(t).map(|(a, b)| (a - b) * scale));
    }
    sum / n
}
