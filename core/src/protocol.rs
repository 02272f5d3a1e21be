//! The evaluation protocol of the paper's Table I, as rules every caller shares: the
//! targets of a seed, the random stream of each attempt, the execution seed of a
//! trial and the residual correction's aim.
//!
//! For seed S and n targets, target i has r uniform in [r_min, r_max] from the ChaCha
//! stream (S, 0) and, when asked for, an angle from the stream (S, 2^40). Attempt a at
//! target i draws its randomness from the stream (S, 1 + a n + i) and is executed with
//! backend seed `S * 1_000_003 + a n + i`.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The target radii of seed `seed`.
pub fn evaluation_radii(seed: u64, n: usize, r_min: f64, r_max: f64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(0);
    (0..n).map(|_| rng.random_range(r_min..=r_max)).collect()
}

/// Stream of the targets' angles (far above the attempts' streams 1..=2n).
const ANGLE_STREAM: u64 = 1 << 40;

/// The targets of seed `seed`: [`evaluation_radii`] at angles uniform in
/// +-`angle_max_deg` (all 0 when it is 0, so the radii's targets stay as they were).
pub fn evaluation_targets(
    seed: u64,
    n: usize,
    r_min: f64,
    r_max: f64,
    angle_max_deg: f64,
) -> Vec<[f64; 2]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(ANGLE_STREAM);
    evaluation_radii(seed, n, r_min, r_max)
        .into_iter()
        .map(|r| {
            let a = if angle_max_deg > 0.0 {
                rng.random_range(-angle_max_deg..=angle_max_deg)
            } else {
                0.0
            };
            dammp_shared::task::target_xy(r, a.to_radians())
        })
        .collect()
}

/// The random stream of trial `index` (= a n + i) of seed `seed`.
pub fn attempt_rng(seed: u64, index: usize) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(1 + index as u64);
    rng
}

/// The backend seed of trial `index` of seed `seed`.
pub fn execution_seed(seed: u64, index: usize) -> u64 {
    seed.wrapping_mul(1_000_003).wrapping_add(index as u64)
}

/// The aim of a residual second throw after the first landed at `landing`: the
/// target moved against the observed error.
pub fn residual_aim(target: [f64; 2], landing: [f64; 2]) -> [f64; 2] {
    [2.0 * target[0] - landing[0], 2.0 * target[1] - landing[1]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn residual_aim_mirrors_the_landing_about_the_target() {
        let aim = residual_aim([1.8, 0.0], [1.7, 0.1]);
        assert!((aim[0] - 1.9).abs() < 1e-12 && (aim[1] + 0.1).abs() < 1e-12);
    }

    #[test]
    fn targets_lie_in_their_range_and_repeat_for_a_seed() {
        let (lo, hi) = dammp_shared::vocab::EVALUATION_RANGE_M;
        let a = evaluation_targets(3, 10, lo, hi, 20.0);
        assert_eq!(a, evaluation_targets(3, 10, lo, hi, 20.0));
        for t in &a {
            let (r, phi) = (t[0].hypot(t[1]), t[1].atan2(t[0]).to_degrees());
            assert!((lo..=hi).contains(&r) && phi.abs() <= 20.0 + 1e-9);
        }
        let b = evaluation_targets(3, 10, lo, hi, 0.0);
        assert!(b.iter().all(|t| t[1] == 0.0));
        assert_eq!(execution_seed(2, 5), 2_000_011);
    }
}
