//! Fused CPU kernels for the paper's MLPs, behind candle's types: the variables stay
//! candle [`Var`](candle_core::Var)s (read in place for each step and updated in place
//! by [`crate::Adam`]), the data stays candle tensors at the module's edges.
//!
//! A training step through candle's autograd records a graph of separate operations,
//! allocates every intermediate and synchronises its thread pool on each small matrix
//! product. Here one step is a forward pass into reused buffers, a backward pass that
//! writes each gradient once, and one Adam pass per variable, all on one thread pool
//! entered once per step:
//! - [`gemm`]: matrix products (the `gemm` crate's kernels, split per thread) and a
//!   kernel for products of up to four rows (sampling a few throws);
//! - [`elementwise`]: bias + activation, activation derivatives, column sums, a
//!   branch-free exponential, compiled for AVX2 where the CPU has it;
//! - [`net`]: an MLP's forward and backward passes over those;
//! - [`pool`]: the thread pool.
//!
//! The gradients equal candle's autograd gradients up to f32 rounding (tested against
//! them in `learning::tests`), so the training objectives are unchanged.

pub mod elementwise;
pub mod gemm;
pub mod net;
pub mod pool;
mod simd;

pub use net::{
    backward, forward, gather_rows, squared_error, with_f32, with_params, FrozenMlp, Grads, Layer,
    MlpSlots, Trace,
};
pub(crate) use simd::vectorized;
