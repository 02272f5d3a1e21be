//! The paper's reconstruction and smoothness metrics (section IV-C).

use crate::robot::{JointVector, DOF};

/// Number of phase samples of the smoothness metric (the paper: N_eval = 100).
pub const N_EVAL: usize = 100;

/// Mean squared second derivative over the phase:
/// MSSD = 1 / (D (N - 2)) * sum_{i=2}^{N-1} |q''(s_i)|^2 with
/// q''(s_i) = (q(s_{i+1}) - 2 q(s_i) + q(s_{i-1})) / ds^2, s_i = (i - 1) / (N - 1).
pub fn mssd(position_at: impl Fn(f64) -> JointVector, n_eval: usize) -> f64 {
    assert!(n_eval >= 3, "MSSD needs at least three samples");
    let ds = 1.0 / (n_eval - 1) as f64;
    let q: Vec<JointVector> = (0..n_eval).map(|i| position_at(i as f64 * ds)).collect();
    let mut sum = 0.0;
    for i in 1..n_eval - 1 {
        for j in 0..DOF {
            let d2 = (q[i + 1][j] - 2.0 * q[i][j] + q[i - 1][j]) / (ds * ds);
            sum += d2 * d2;
        }
    }
    sum / (DOF as f64 * (n_eval - 2) as f64)
}

/// Root mean square difference of two equally long vectors (the paper applies it to
/// normalized parameter vectors, averaged over all numbers of all throws).
pub fn rmse(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len(), "RMSE of vectors of different length");
    assert!(!a.is_empty(), "RMSE of empty vectors");
    let sum: f64 = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum();
    (sum / a.len() as f64).sqrt()
}

/// Relative length reconstruction error in percent:
/// LRE = 100 / N * sum_j |L_j - L̂_j| / L_j.
pub fn lre_percent(lengths: &[f64], reconstructed: &[f64]) -> f64 {
    assert_eq!(
        lengths.len(),
        reconstructed.len(),
        "LRE of lists of different length"
    );
    assert!(!lengths.is_empty(), "LRE of empty lists");
    let sum: f64 = lengths
        .iter()
        .zip(reconstructed)
        .map(|(l, r)| (l - r).abs() / l)
        .sum();
    100.0 * sum / lengths.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mssd_of_a_parabola_is_exact() {
        // q_j(s) = 3 s^2 for every joint: q'' = 6 exactly under central differences,
        // so MSSD = 36.
        let m = mssd(|s| [3.0 * s * s; DOF], N_EVAL);
        assert!((m - 36.0).abs() < 1e-6, "{m}");
        // A straight line has none.
        assert!(mssd(|s| [2.0 * s - 1.0; DOF], N_EVAL).abs() < 1e-9);
    }

    #[test]
    fn mssd_small_example_by_hand() {
        // N = 3: s = 0, 0.5, 1; ds = 0.5. Joint 0 takes 0, 1, 0; others 0.
        // q'' = (0 - 2 + 0) / 0.25 = -8; MSSD = 64 / (6 * 1).
        let m = mssd(
            |s| {
                let mut q = [0.0; DOF];
                q[0] = if (s - 0.5).abs() < 1e-9 { 1.0 } else { 0.0 };
                q
            },
            3,
        );
        assert!((m - 64.0 / 6.0).abs() < 1e-12, "{m}");
    }

    #[test]
    fn rmse_and_lre_by_hand() {
        // Differences 3 and 4: sqrt((9 + 16) / 2).
        assert!((rmse(&[0.0, 0.0], &[3.0, 4.0]) - (12.5f64).sqrt()).abs() < 1e-12);
        // |100 - 90| / 100 = 10 %, |200 - 210| / 200 = 5 % -> mean 7.5 %.
        assert!((lre_percent(&[100.0, 200.0], &[90.0, 210.0]) - 7.5).abs() < 1e-12);
    }
}
