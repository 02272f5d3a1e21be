//! Latent search: reaching targets the flow's samples do not.
//!
//! The flow learns only where its trials landed (the paper collects them in
//! 1.5-2.0 m), so its samples for a target outside that band land near the band's edge
//! or fail the safety check. The autoencoder's latent space was trained on planned
//! throws over the whole planned range, so it holds valid motions there. The search
//! is a cross-entropy method over raw latents: it starts from the flow's samples for
//! the target and from the codes of the planned throws whose predicted landing
//! distance is nearest the target's ([`LatentBank`]), and each generation draws a
//! population from a diagonal Gaussian fitted to the best safe candidates so far,
//! ranked by the landing model's predicted error (an unsafe candidate ranks behind
//! every safe one). It stops when a safe candidate is predicted within the tolerance.

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

/// Codes of planned throws with their predicted landing distance.
pub struct LatentBank {
    z: Vec<Vec<f64>>,
    r_m: Vec<f64>,
    /// Per-dimension standard deviation of the codes (at least 1e-6), computed once.
    std: Vec<f64>,
}

impl LatentBank {
    /// A bank from raw latents and their predicted landing distances (m); rows whose
    /// distance is not finite are left out.
    pub fn new(z: Vec<Vec<f64>>, r_m: Vec<f64>) -> Self {
        let (z, r_m): (Vec<Vec<f64>>, Vec<f64>) = z
            .into_iter()
            .zip(r_m)
            .filter(|(_, r)| r.is_finite())
            .unzip();
        let std = spread(&z);
        Self { z, r_m, std }
    }

    /// The floor of the search's deviation per dimension: `fraction` of the codes'
    /// spread.
    pub fn floor(&self, fraction: f64) -> Vec<f64> {
        self.std.iter().map(|s| fraction * s).collect()
    }

    pub fn len(&self) -> usize {
        self.z.len()
    }

    pub fn is_empty(&self) -> bool {
        self.z.is_empty()
    }

    /// The `k` codes whose predicted distance is nearest `r`, nearest first.
    pub fn nearest(&self, r: f64, k: usize) -> Vec<Vec<f64>> {
        let mut idx: Vec<usize> = (0..self.z.len()).collect();
        idx.sort_by(|&a, &b| (self.r_m[a] - r).abs().total_cmp(&(self.r_m[b] - r).abs()));
        idx.into_iter().take(k).map(|i| self.z[i].clone()).collect()
    }
}

/// The search's sizes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchConfig {
    /// Candidates per generation.
    pub population: usize,
    /// Best safe candidates the next generation's Gaussian is fitted to.
    pub elites: usize,
    /// Generations at most.
    pub generations: usize,
    /// Codes of planned throws added to the flow's samples as the first generation.
    pub bank_seeds: usize,
    /// Floor of the Gaussian's standard deviation per dimension, as a fraction of the
    /// bank's spread in that dimension (keeps the search from collapsing too early).
    pub min_std_fraction: f64,
}

impl Default for SearchConfig {
    fn default() -> Self {
        Self {
            population: 64,
            elites: 8,
            generations: 8,
            bank_seeds: 32,
            min_std_fraction: 0.02,
        }
    }
}

/// A candidate's fitness: its predicted landing error (m) when safe; unsafe or
/// unusable candidates rank behind every safe one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Fitness {
    Safe(f64),
    Unsafe(f64),
}

impl Fitness {
    /// Safe by error, then unsafe by error.
    pub fn rank(&self, other: &Fitness) -> std::cmp::Ordering {
        let key = |f: &Fitness| match *f {
            Fitness::Safe(e) => (0u8, e),
            Fitness::Unsafe(e) => (1u8, e),
        };
        let (a, b) = (key(self), key(other));
        a.0.cmp(&b.0).then(a.1.total_cmp(&b.1))
    }
}

/// One generation's sample: `count` latents from the diagonal Gaussian of `elites`
/// with each dimension's deviation at least `floor[d]`.
pub fn sample_generation(
    elites: &[Vec<f64>],
    floor: &[f64],
    count: usize,
    rng: &mut ChaCha8Rng,
) -> Vec<Vec<f64>> {
    let d = floor.len();
    let n = elites.len().max(1) as f64;
    let mut mean = vec![0.0; d];
    for e in elites {
        for (m, v) in mean.iter_mut().zip(e) {
            *m += v / n;
        }
    }
    let mut std = vec![0.0; d];
    for e in elites {
        for ((s, v), m) in std.iter_mut().zip(e).zip(&mean) {
            *s += (v - m).powi(2) / n;
        }
    }
    for (s, f) in std.iter_mut().zip(floor) {
        *s = s.sqrt().max(*f);
    }
    (0..count)
        .map(|_| {
            mean.iter()
                .zip(&std)
                .map(|(m, s)| m + s * rng.sample::<f64, _>(StandardNormal))
                .collect()
        })
        .collect()
}

/// Per-dimension standard deviation of `z` (at least 1e-6; empty for no rows).
fn spread(z: &[Vec<f64>]) -> Vec<f64> {
    let Some(width) = z.first().map(Vec::len) else {
        return Vec::new();
    };
    let n = z.len() as f64;
    (0..width)
        .map(|j| {
            let m = z.iter().map(|r| r[j]).sum::<f64>() / n;
            let v = z.iter().map(|r| (r[j] - m).powi(2)).sum::<f64>() / n;
            v.sqrt().max(1e-6)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn the_bank_offers_the_codes_nearest_the_target_distance() {
        let bank = LatentBank::new(
            vec![vec![0.0], vec![1.0], vec![2.0], vec![3.0]],
            vec![1.0, 2.4, f64::NAN, 1.3],
        );
        assert_eq!(bank.len(), 3);
        assert_eq!(bank.nearest(1.25, 2), vec![vec![3.0], vec![0.0]]);
        assert_eq!(bank.nearest(2.5, 1), vec![vec![1.0]]);
        // The floor: a fraction of the kept codes' spread (0, 1, 3: std sqrt(14/9)).
        let f = bank.floor(0.5);
        assert!((f[0] - 0.5 * (14.0f64 / 9.0).sqrt()).abs() < 1e-12, "{f:?}");
    }

    #[test]
    fn safe_candidates_rank_before_unsafe_ones() {
        let mut f = [
            Fitness::Unsafe(0.01),
            Fitness::Safe(0.5),
            Fitness::Safe(0.1),
        ];
        f.sort_by(|a, b| a.rank(b));
        assert_eq!(
            f,
            [
                Fitness::Safe(0.1),
                Fitness::Safe(0.5),
                Fitness::Unsafe(0.01)
            ]
        );
    }

    #[test]
    fn generations_follow_the_elites_mean_and_spread_with_a_floor() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let elites = vec![vec![1.0, -2.0], vec![3.0, -2.0]];
        let g = sample_generation(&elites, &[0.0, 0.5], 20_000, &mut rng);
        let mean = |j: usize| g.iter().map(|z| z[j]).sum::<f64>() / g.len() as f64;
        let sd = |j: usize| {
            let m = mean(j);
            (g.iter().map(|z| (z[j] - m).powi(2)).sum::<f64>() / g.len() as f64).sqrt()
        };
        assert!((mean(0) - 2.0).abs() < 0.03 && (sd(0) - 1.0).abs() < 0.03);
        // Identical elites in dimension 1: the floor keeps the search alive.
        assert!((mean(1) + 2.0).abs() < 0.02 && (sd(1) - 0.5).abs() < 0.02);
    }

    /// The search loop itself, on a toy objective: the distance of a 2-D point from a
    /// target outside the seeds' spread, with a forbidden half-plane.
    #[test]
    fn the_cross_entropy_loop_walks_out_of_the_seeds_toward_the_target() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let target = [1.5, 0.0];
        let fitness = |z: &[f64]| {
            let e = (z[0] - target[0]).hypot(z[1] - target[1]);
            if z[1] > 0.5 {
                Fitness::Unsafe(e)
            } else {
                Fitness::Safe(e)
            }
        };
        let mut pool: Vec<(Vec<f64>, Fitness)> = (0..16)
            .map(|i| {
                let z = vec![0.1 * i as f64 - 0.8, 0.05 * i as f64 - 0.4];
                let f = fitness(&z);
                (z, f)
            })
            .collect();
        let cfg = SearchConfig::default();
        for _ in 0..cfg.generations {
            pool.sort_by(|a, b| a.1.rank(&b.1));
            pool.truncate(cfg.elites);
            let elites: Vec<Vec<f64>> = pool.iter().map(|p| p.0.clone()).collect();
            for z in sample_generation(&elites, &[0.05, 0.05], cfg.population, &mut rng) {
                let f = fitness(&z);
                pool.push((z, f));
            }
        }
        pool.sort_by(|a, b| a.1.rank(&b.1));
        let best = pool[0].1;
        assert!(matches!(best, Fitness::Safe(e) if e < 0.2), "{best:?}");
    }
}
