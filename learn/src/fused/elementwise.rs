//! The element-wise passes of a fused MLP step: bias + activation after a product,
//! the activation's derivative in the backward pass, column sums (bias gradients) and
//! the exponential they need.
//!
//! Each pass is written once as plain loops over slices and compiled by `pulp` for the
//! baseline target and for the vector extensions it detects at run time (AVX2: 8-lane
//! vector code). The loops use no fused multiply-add, so every build gives
//! bit-identical results.

use super::simd::vectorized;
use crate::Activation;

/// e^x for f32 without branches: x = n ln2 + r with |r| <= ln2 / 2, e^r by its Taylor
/// polynomial to degree 6 (relative error below 2e-7), 2^n from the exponent bits.
/// Inputs are clamped to [-87, 88] (the result stays a normal f32).
#[inline(always)]
pub fn exp(x: f32) -> f32 {
    const LOG2E: f32 = std::f32::consts::LOG2_E;
    const LN2_HI: f32 = 0.693_359_4;
    const LN2_LO: f32 = -2.121_944_4e-4;
    // 1.5 * 2^23: adding it rounds to the nearest integer, kept in the low mantissa bits.
    const ROUND: f32 = 12_582_912.0;
    let x = x.clamp(-87.0, 88.0);
    let t = x * LOG2E + ROUND;
    let n = t - ROUND;
    let r = (x - n * LN2_HI) - n * LN2_LO;
    let p = 1.0
        + r * (1.0
            + r * (0.5
                + r * (1.0 / 6.0 + r * (1.0 / 24.0 + r * (1.0 / 120.0 + r * (1.0 / 720.0))))));
    let k = (t.to_bits() as i32).wrapping_sub(ROUND.to_bits() as i32);
    p * f32::from_bits(((k + 127) as u32) << 23)
}

vectorized! {
    /// y = y + bias (row-broadcast) on `rows` x `bias.len()` values.
    fn add_bias<'a>(y: &'a mut [f32], bias: &'a [f32]) {
        for row in y.chunks_exact_mut(bias.len()) {
            for (v, b) in row.iter_mut().zip(bias) {
                *v += *b;
            }
        }
    }
}

vectorized! {
    /// y = leaky(y + bias) with negative slope `slope` (0 <= slope <= 1).
    fn bias_leaky<'a>(y: &'a mut [f32], bias: &'a [f32], slope: f32) {
        for row in y.chunks_exact_mut(bias.len()) {
            for (v, b) in row.iter_mut().zip(bias) {
                let x = *v + *b;
                *v = x.max(x * slope);
            }
        }
    }
}

vectorized! {
    /// s = sigmoid(y + bias), y = (y + bias) s: the swish and the sigmoid its
    /// derivative needs.
    fn bias_swish<'a>(y: &'a mut [f32], sig: &'a mut [f32], bias: &'a [f32]) {
        let w = bias.len();
        for (row, srow) in y.chunks_exact_mut(w).zip(sig.chunks_exact_mut(w)) {
            for ((v, s), b) in row.iter_mut().zip(srow.iter_mut()).zip(bias) {
                let x = *v + *b;
                let e = 1.0 / (1.0 + exp(-x));
                *s = e;
                *v = x * e;
            }
        }
    }
}

vectorized! {
    /// delta *= leaky'(pre), read from the activation's output `out` (same sign as
    /// the pre-activation for a positive slope; 1 where it is positive).
    fn leaky_backward<'a>(delta: &'a mut [f32], out: &'a [f32], slope: f32) {
        for (d, o) in delta.iter_mut().zip(out) {
            *d *= if *o > 0.0 { 1.0 } else { slope };
        }
    }
}

vectorized! {
    /// delta *= swish'(x) = s + a (1 - s), with a = x s the output and s the sigmoid.
    fn swish_backward<'a>(delta: &'a mut [f32], out: &'a [f32], sig: &'a [f32]) {
        for ((d, a), s) in delta.iter_mut().zip(out).zip(sig) {
            *d *= *s + *a * (1.0 - *s);
        }
    }
}

vectorized! {
    /// `out[j]` = sum over rows of `d[row, j]`, rows added in order.
    fn column_sums<'a>(d: &'a [f32], out: &'a mut [f32]) {
        out.fill(0.0);
        for row in d.chunks_exact(out.len()) {
            for (o, v) in out.iter_mut().zip(row) {
                *o += *v;
            }
        }
    }
}

/// Bias + activation on a hidden layer's product `y`; `sig` receives the sigmoid for
/// swish (unused for leaky ReLU).
pub fn bias_activation(y: &mut [f32], sig: &mut [f32], bias: &[f32], act: Activation) {
    match act {
        Activation::LeakyRelu { slope } => bias_leaky(y, bias, slope as f32),
        Activation::Swish => bias_swish(y, sig, bias),
    }
}

/// The activation's derivative applied to `delta` (see [`bias_activation`]).
pub fn activation_backward(delta: &mut [f32], out: &[f32], sig: &[f32], act: Activation) {
    match act {
        Activation::LeakyRelu { slope } => leaky_backward(delta, out, slope as f32),
        Activation::Swish => swish_backward(delta, out, sig),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_exponential_is_within_a_few_ulp_of_the_library_one() {
        let mut worst = 0.0f64;
        let mut x = -87.0f32;
        while x < 88.0 {
            let want = (x as f64).exp();
            let rel = ((exp(x) as f64 - want) / want).abs();
            worst = worst.max(rel);
            x += 0.0137;
        }
        assert!(worst < 3e-7, "worst relative error {worst}");
        assert_eq!(exp(0.0), 1.0);
        // Clamped far outside the range instead of overflowing to inf or NaN.
        assert!(exp(1e4).is_finite() && exp(-1e4) > 0.0);
    }

    #[test]
    fn swish_and_its_derivative_match_finite_differences() {
        let xs: Vec<f32> = (0..200).map(|i| -10.0 + 0.1 * i as f32).collect();
        let mut y = xs.clone();
        let mut s = vec![0.0; xs.len()];
        bias_swish(&mut y, &mut s, &vec![0.0; xs.len()]);
        let mut d = vec![1.0; xs.len()];
        swish_backward(&mut d, &y, &s);
        for (i, &x) in xs.iter().enumerate() {
            let x = x as f64;
            let f = |x: f64| x / (1.0 + (-x).exp());
            assert!((y[i] as f64 - f(x)).abs() < 1e-5, "swish({x})");
            let fd = (f(x + 1e-4) - f(x - 1e-4)) / 2e-4;
            assert!(
                (d[i] as f64 - fd).abs() < 1e-4,
                "swish'({x}) {} vs {fd}",
                d[i]
            );
        }
    }

    #[test]
    fn bias_leaky_relu_and_column_sums_on_a_small_matrix() {
        // Two rows of three: y + b = [[1, -2, 0.5], [-1, 3, -4]].
        let mut y = vec![0.0, -1.0, 0.0, -2.0, 4.0, -4.5];
        bias_leaky(&mut y, &[1.0, -1.0, 0.5], 0.1);
        let want = [1.0, -0.2, 0.5, -0.1, 3.0, -0.4];
        for (a, b) in y.iter().zip(want) {
            assert!((a - b).abs() < 1e-7);
        }
        let mut d = vec![1.0; 6];
        leaky_backward(&mut d, &y, 0.1);
        assert_eq!(d, vec![1.0, 0.1, 1.0, 0.1, 1.0, 0.1]);
        let mut sums = vec![9.0; 3];
        column_sums(&y, &mut sums);
        assert!((sums[0] - 0.9).abs() < 1e-6 && (sums[1] - 2.8).abs() < 1e-6);
    }
}
