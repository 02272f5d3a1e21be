//! How sure a figure is: success rates with their count and a 95 % interval, paired
//! and unpaired comparisons of two methods, bootstrap intervals of landing errors, and
//! the verdict of a claim decided by a stated test.
//!
//! - A single rate k of n carries the Wilson score interval (Wilson 1927), which keeps
//!   its coverage near 95 % at the small n of a throwing evaluation, where the normal
//!   approximation does not (at 0 of 10 it would be the empty interval [0, 0]).
//! - A rate over several seeds with the same number of targets each is the pooled
//!   count (the mean of the seeds' rates equals the pooled rate), with the Wilson
//!   interval of the pooled count: targets are drawn independently for every seed.
//! - Two methods thrown at the same targets are compared pairwise: the exact McNemar
//!   test (a two-sided binomial test on the targets where exactly one method hit).
//!   Two independent samples (different draws) are compared with Fisher's exact test.
//! - Landing errors (mean, median, RMS) carry a percentile bootstrap interval over the
//!   targets, with a fixed seed so that a report is the same every time it is drawn.
//!
//! A claim "holds" or "does not hold" only when its test decides at the 5 % level;
//! otherwise it is "not decided at this size (n = ...)".

use serde::{Deserialize, Serialize};

/// The standard normal quantile of 97.5 %: a two-sided 95 % interval.
pub const Z95: f64 = 1.959_963_984_540_054;

/// Significance level at which a claim is decided.
pub const ALPHA: f64 = 0.05;

/// Resamples of a bootstrap interval.
pub const BOOTSTRAP_RESAMPLES: usize = 2000;

/// The Wilson score interval of k successes in n trials at normal quantile `z`;
/// `[0, 1]` when n is 0.
pub fn wilson(k: usize, n: usize, z: f64) -> [f64; 2] {
    if n == 0 {
        return [0.0, 1.0];
    }
    let k = k.min(n);
    let (nf, p) = (n as f64, k as f64 / n as f64);
    let z2 = z * z;
    let centre = (p + z2 / (2.0 * nf)) / (1.0 + z2 / nf);
    let half = z / (1.0 + z2 / nf) * (p * (1.0 - p) / nf + z2 / (4.0 * nf * nf)).sqrt();
    let lo = if k == 0 {
        0.0
    } else {
        (centre - half).max(0.0)
    };
    let hi = if k == n {
        1.0
    } else {
        (centre + half).min(1.0)
    };
    [lo, hi]
}

/// A success rate with its count and 95 % Wilson interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Rate {
    pub successes: usize,
    pub targets: usize,
    /// successes / targets (0 when there are no targets).
    pub rate: f64,
    /// 95 % Wilson score interval of the rate.
    pub ci95: [f64; 2],
}

impl Rate {
    pub fn new(successes: usize, targets: usize) -> Self {
        let successes = successes.min(targets);
        Self {
            successes,
            targets,
            rate: if targets == 0 {
                0.0
            } else {
                successes as f64 / targets as f64
            },
            ci95: wilson(successes, targets, Z95),
        }
    }

    /// The pooled rate of several counts (seeds of one method), with the Wilson
    /// interval of the pooled count.
    pub fn pooled(parts: impl IntoIterator<Item = Rate>) -> Self {
        let (k, n) = parts
            .into_iter()
            .fold((0, 0), |(k, n), r| (k + r.successes, n + r.targets));
        Self::new(k, n)
    }

    /// "k/n (r %, 95 % CI lo-hi %)".
    pub fn label(&self) -> String {
        format!(
            "{}/{} ({:.1} %, 95 % CI {:.1}-{:.1} %)",
            self.successes,
            self.targets,
            100.0 * self.rate,
            100.0 * self.ci95[0],
            100.0 * self.ci95[1]
        )
    }

    /// "r % [lo-hi]", for tight table cells.
    pub fn short(&self) -> String {
        format!(
            "{:.1} % [{:.0}-{:.0}]",
            100.0 * self.rate,
            100.0 * self.ci95[0],
            100.0 * self.ci95[1]
        )
    }
}

/// Natural logarithms of 0!, 1!, ..., n!.
fn ln_factorials(n: usize) -> Vec<f64> {
    let mut out = Vec::with_capacity(n + 1);
    let mut acc = 0.0;
    out.push(0.0);
    for i in 1..=n {
        acc += (i as f64).ln();
        out.push(acc);
    }
    out
}

/// Two-sided exact binomial test of x successes in m trials against p = 1/2:
/// `min(1, 2 P(X <= min(x, m - x)))`.
pub fn sign_test(x: usize, m: usize) -> f64 {
    if m == 0 {
        return 1.0;
    }
    let x = x.min(m);
    let lf = ln_factorials(m);
    let tail: f64 = (0..=x.min(m - x))
        .map(|i| (lf[m] - lf[i] - lf[m - i] - m as f64 * std::f64::consts::LN_2).exp())
        .sum();
    (2.0 * tail).min(1.0)
}

/// Two methods on the same targets: the four counts and the exact McNemar p-value.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Paired {
    /// Targets both hit, only the first hit, only the second hit, neither hit.
    pub both: usize,
    pub first_only: usize,
    pub second_only: usize,
    pub neither: usize,
    /// Two-sided exact McNemar p-value (a sign test on the discordant targets).
    pub p_value: f64,
}

impl Paired {
    /// Compares hit lists of equal length (target by target). Panics on unequal
    /// lengths: the pairing would be meaningless.
    pub fn of(first: &[bool], second: &[bool]) -> Self {
        assert_eq!(
            first.len(),
            second.len(),
            "paired outcomes of unequal length"
        );
        let mut c = [0usize; 4];
        for (&a, &b) in first.iter().zip(second) {
            c[match (a, b) {
                (true, true) => 0,
                (true, false) => 1,
                (false, true) => 2,
                (false, false) => 3,
            }] += 1;
        }
        Self {
            both: c[0],
            first_only: c[1],
            second_only: c[2],
            neither: c[3],
            p_value: sign_test(c[1], c[1] + c[2]),
        }
    }

    pub fn targets(&self) -> usize {
        self.both + self.first_only + self.second_only + self.neither
    }
}

/// Two-sided Fisher exact test of k1 of n1 against k2 of n2 (independent samples):
/// the probability, given the margins, of every table no more likely than the one seen.
pub fn fisher_exact(k1: usize, n1: usize, k2: usize, n2: usize) -> f64 {
    let (k1, k2) = (k1.min(n1), k2.min(n2));
    let n = n1 + n2;
    let k = k1 + k2;
    if n == 0 {
        return 1.0;
    }
    let lf = ln_factorials(n);
    let ln_p = |x: usize| {
        lf[n1] - lf[x] - lf[n1 - x] + lf[n2]
            - lf[k - x]
            - lf[n2 - (k - x)]
            - (lf[n] - lf[k] - lf[n - k])
    };
    let observed = ln_p(k1);
    let lo = k.saturating_sub(n2);
    let hi = k.min(n1);
    let p: f64 = (lo..=hi)
        .map(ln_p)
        .filter(|&l| l <= observed + 1e-7)
        .map(f64::exp)
        .sum();
    p.min(1.0)
}

/// A figure with a 95 % interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Estimate {
    pub value: f64,
    pub ci95: [f64; 2],
}

/// A small deterministic generator for resampling (SplitMix64).
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    fn below(&mut self, n: usize) -> usize {
        ((self.next() >> 11) as f64 / (1u64 << 53) as f64 * n as f64) as usize % n
    }
}

/// The `q`-quantile of sorted values (linear interpolation between order statistics).
fn quantile(sorted: &[f64], q: f64) -> f64 {
    let pos = q * (sorted.len() - 1) as f64;
    let (i, f) = (pos.floor() as usize, pos.fract());
    if i + 1 < sorted.len() {
        sorted[i] * (1.0 - f) + sorted[i + 1] * f
    } else {
        sorted[i]
    }
}

/// A statistic of `values` with its percentile bootstrap 95 % interval
/// ([`BOOTSTRAP_RESAMPLES`] resamples of the values, with replacement, from `seed`);
/// `None` for no values.
pub fn bootstrap(values: &[f64], statistic: impl Fn(&[f64]) -> f64, seed: u64) -> Option<Estimate> {
    if values.is_empty() {
        return None;
    }
    let value = statistic(values);
    let mut rng = SplitMix(seed);
    let mut sample = vec![0.0; values.len()];
    let mut stats: Vec<f64> = (0..BOOTSTRAP_RESAMPLES)
        .map(|_| {
            for s in sample.iter_mut() {
                *s = values[rng.below(values.len())];
            }
            statistic(&sample)
        })
        .collect();
    stats.sort_by(f64::total_cmp);
    Some(Estimate {
        value,
        ci95: [quantile(&stats, 0.025), quantile(&stats, 0.975)],
    })
}

/// Mean of a non-empty list.
pub fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

/// Median of a non-empty list.
pub fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    quantile(&s, 0.5)
}

/// Root mean square of a non-empty list.
pub fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
}

/// Mean, median and RMS of landing errors, each with its bootstrap interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ErrorSummary {
    pub n: usize,
    pub mean_m: Estimate,
    pub median_m: Estimate,
    pub rms_m: Estimate,
}

impl ErrorSummary {
    /// `None` for no errors.
    pub fn of(errors_m: &[f64]) -> Option<Self> {
        Some(Self {
            n: errors_m.len(),
            mean_m: bootstrap(errors_m, mean, 1)?,
            median_m: bootstrap(errors_m, median, 2)?,
            rms_m: bootstrap(errors_m, rms, 3)?,
        })
    }
}

/// How a claim reads after its test.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    Holds,
    DoesNotHold,
    NotDecided,
}

/// A claim's verdict with the test behind it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Decision {
    pub verdict: Verdict,
    /// Targets (or samples) the test saw.
    pub n: usize,
    /// The test and its figures, in words.
    pub test: String,
}

impl Decision {
    /// "holds", "does not hold" or "not decided at this size (n = N)".
    pub fn reads(&self) -> String {
        match self.verdict {
            Verdict::Holds => "holds".into(),
            Verdict::DoesNotHold => "does not hold".into(),
            Verdict::NotDecided => format!("not decided at this size (n = {})", self.n),
        }
    }

    /// Every part must hold: does not hold as soon as one part does not, holds only
    /// when all do, otherwise not decided. `n` is the smallest part's.
    pub fn all(parts: Vec<Decision>) -> Self {
        let verdict = if parts.iter().any(|d| d.verdict == Verdict::DoesNotHold) {
            Verdict::DoesNotHold
        } else if parts.iter().all(|d| d.verdict == Verdict::Holds) {
            Verdict::Holds
        } else {
            Verdict::NotDecided
        };
        Self {
            verdict,
            n: parts.iter().map(|d| d.n).min().unwrap_or(0),
            test: parts
                .iter()
                .map(|d| d.test.as_str())
                .collect::<Vec<_>>()
                .join("; "),
        }
    }
}

fn p_text(p: f64) -> String {
    if p < 0.001 {
        format!("p = {p:.1e}")
    } else {
        format!("p = {p:.3}")
    }
}

/// "`first` hits more targets than `second`", on the same targets: decided by the
/// exact McNemar test (holds when `first` is ahead with p < [`ALPHA`], does not hold
/// when `second` is ahead with p < [`ALPHA`]).
pub fn paired_better(first: (&str, &[bool]), second: (&str, &[bool])) -> Decision {
    let p = Paired::of(first.1, second.1);
    let verdict = if p.p_value >= ALPHA {
        Verdict::NotDecided
    } else if p.first_only > p.second_only {
        Verdict::Holds
    } else {
        Verdict::DoesNotHold
    };
    Decision {
        verdict,
        n: p.targets(),
        test: format!(
            "{} vs {}: exact McNemar on {} paired targets, {} hit only by the first, {} only by \
             the second, {}",
            first.0,
            second.0,
            p.targets(),
            p.first_only,
            p.second_only,
            p_text(p.p_value)
        ),
    }
}

/// "`first` hits no more targets than `second`", on the same targets: does not hold
/// when `first` is ahead with p < [`ALPHA`] (exact McNemar), holds when `second` is
/// ahead with p < [`ALPHA`], otherwise not decided (a test cannot show two rates equal).
pub fn paired_no_better(first: (&str, &[bool]), second: (&str, &[bool])) -> Decision {
    let mut d = paired_better(first, second);
    d.verdict = match d.verdict {
        Verdict::Holds => Verdict::DoesNotHold,
        Verdict::DoesNotHold => Verdict::Holds,
        Verdict::NotDecided => Verdict::NotDecided,
    };
    d
}

/// "`first` is higher than `second`" for independent samples: Fisher's exact test.
pub fn independent_better(first: (&str, Rate), second: (&str, Rate)) -> Decision {
    let (a, b) = (first.1, second.1);
    let p = fisher_exact(a.successes, a.targets, b.successes, b.targets);
    let verdict = if p >= ALPHA {
        Verdict::NotDecided
    } else if a.rate > b.rate {
        Verdict::Holds
    } else {
        Verdict::DoesNotHold
    };
    Decision {
        verdict,
        n: a.targets.min(b.targets),
        test: format!(
            "{} {} vs {} {}: Fisher's exact test, {}",
            first.0,
            a.label(),
            second.0,
            b.label(),
            p_text(p)
        ),
    }
}

/// "`name`'s rate is at least `threshold`": holds when the whole 95 % interval is at or
/// above it, does not hold when the whole interval is below it.
pub fn rate_at_least(name: &str, r: Rate, threshold: f64) -> Decision {
    threshold_decision(name, r, threshold, true)
}

/// "`name`'s rate is at most `threshold`": holds when the whole 95 % interval is at or
/// below it, does not hold when the whole interval is above it.
pub fn rate_at_most(name: &str, r: Rate, threshold: f64) -> Decision {
    threshold_decision(name, r, threshold, false)
}

fn threshold_decision(name: &str, r: Rate, threshold: f64, at_least: bool) -> Decision {
    let [lo, hi] = r.ci95;
    let verdict = match at_least {
        true if lo >= threshold => Verdict::Holds,
        true if hi < threshold => Verdict::DoesNotHold,
        false if hi <= threshold => Verdict::Holds,
        false if lo > threshold => Verdict::DoesNotHold,
        _ => Verdict::NotDecided,
    };
    Decision {
        verdict,
        n: r.targets,
        test: format!(
            "{name} {}, Wilson interval against {} {:.0} %",
            r.label(),
            if at_least { ">=" } else { "<=" },
            100.0 * threshold
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The score interval as the set of p whose score test does not reject:
    /// |k/n - p| <= z sqrt(p (1 - p) / n), solved by bisection (a second derivation).
    fn wilson_by_bisection(k: usize, n: usize) -> [f64; 2] {
        let ph = k as f64 / n as f64;
        let inside = |p: f64| (ph - p).abs() <= Z95 * (p * (1.0 - p) / n as f64).sqrt();
        let edge = |mut a: f64, mut b: f64| {
            // a outside, b inside (or the other way): shrink to the boundary.
            for _ in 0..200 {
                let m = 0.5 * (a + b);
                if inside(m) == inside(b) {
                    b = m;
                } else {
                    a = m;
                }
            }
            0.5 * (a + b)
        };
        let lo = if k == 0 { 0.0 } else { edge(0.0, ph) };
        let hi = if k == n { 1.0 } else { edge(1.0, ph) };
        [lo, hi]
    }

    #[test]
    fn wilson_matches_published_values_and_a_second_derivation() {
        // Newcombe (1998), "Two-sided confidence intervals for the single proportion",
        // Table II, method 3 (score interval without continuity correction).
        for (k, n, lo, hi) in [
            (81, 263, 0.2553, 0.3662),
            (15, 148, 0.0624, 0.1605),
            (0, 20, 0.0, 0.1611),
            (1, 29, 0.0061, 0.1718),
        ] {
            let [a, b] = wilson(k, n, Z95);
            assert!(
                (a - lo).abs() < 1e-4 && (b - hi).abs() < 1e-4,
                "{k}/{n}: {a} {b}"
            );
        }
        for n in [1, 3, 10, 30, 97] {
            for k in 0..=n {
                let [a, b] = wilson(k, n, Z95);
                let [c, d] = wilson_by_bisection(k, n);
                assert!((a - c).abs() < 1e-9 && (b - d).abs() < 1e-9, "{k}/{n}");
                assert!(a <= k as f64 / n as f64 && k as f64 / n as f64 <= b);
            }
        }
        // 1 of 3: about 6-79 %.
        let [a, b] = wilson(1, 3, Z95);
        assert!(
            (a - 0.0615).abs() < 1e-3 && (b - 0.7923).abs() < 1e-3,
            "{a} {b}"
        );
        assert_eq!(wilson(0, 0, Z95), [0.0, 1.0]);
    }

    #[test]
    fn pooled_rates_sum_their_counts() {
        let r = Rate::pooled([Rate::new(1, 10), Rate::new(2, 10), Rate::new(6, 10)]);
        assert_eq!((r.successes, r.targets), (9, 30));
        assert!((r.rate - 0.3).abs() < 1e-12);
        assert_eq!(r.ci95, wilson(9, 30, Z95));
        assert_eq!(Rate::new(3, 0).rate, 0.0);
        assert!(Rate::new(1, 3)
            .label()
            .starts_with("1/3 (33.3 %, 95 % CI 6.1-79.2 %"));
    }

    #[test]
    fn sign_and_mcnemar_tests_on_constructed_cases() {
        // Binomial tails computed by hand: P(X <= 0 | 10, 1/2) = 1/1024.
        assert!((sign_test(0, 10) - 2.0 / 1024.0).abs() < 1e-15);
        // P(X <= 1 | 5, 1/2) = 6/32, two-sided 12/32.
        assert!((sign_test(1, 5) - 0.375).abs() < 1e-15);
        assert!((sign_test(4, 5) - 0.375).abs() < 1e-15);
        assert_eq!(sign_test(5, 10), 1.0);
        assert_eq!(sign_test(0, 0), 1.0);

        // Identical methods: no discordant target, never decided.
        let same = [
            true, false, true, true, false, false, true, false, true, true,
        ];
        let d = paired_better(("a", &same), ("b", &same));
        assert_eq!(d.verdict, Verdict::NotDecided);
        assert_eq!(
            paired_no_better(("a", &same), ("b", &same)).verdict,
            Verdict::NotDecided
        );
        assert_eq!(Paired::of(&same, &same).p_value, 1.0);

        // 30 of 30 against 0 of 30 on the same targets: decided either way round.
        let all = [true; 30];
        let none = [false; 30];
        let d = paired_better(("a", &all), ("b", &none));
        assert_eq!(d.verdict, Verdict::Holds, "{}", d.test);
        assert!((Paired::of(&all, &none).p_value - 2.0 * 0.5f64.powi(30)).abs() < 1e-20);
        assert_eq!(
            paired_better(("b", &none), ("a", &all)).verdict,
            Verdict::DoesNotHold
        );
        assert_eq!(
            paired_no_better(("a", &all), ("b", &none)).verdict,
            Verdict::DoesNotHold
        );
        assert_eq!(
            paired_no_better(("b", &none), ("a", &all)).verdict,
            Verdict::Holds
        );

        // 1 of 3 against 2 of 3: the quick preset's case, not decided.
        let d = paired_better(("b", &[true, true, false]), ("a", &[true, false, false]));
        assert_eq!(d.verdict, Verdict::NotDecided);
        assert_eq!(d.reads(), "not decided at this size (n = 3)");
    }

    #[test]
    fn fisher_exact_against_hand_computed_tables() {
        // Fisher's tea tasting: 3 of 4 against 1 of 4, two-sided p = 34/70.
        assert!((fisher_exact(3, 4, 1, 4) - 34.0 / 70.0).abs() < 1e-12);
        // All against none with 4 each: 2 / C(8, 4).
        assert!((fisher_exact(4, 4, 0, 4) - 2.0 / 70.0).abs() < 1e-12);
        assert!((fisher_exact(2, 4, 2, 4) - 1.0).abs() < 1e-12);
        let d = independent_better(("latent", Rate::new(95, 100)), ("raw", Rate::new(10, 100)));
        assert_eq!(d.verdict, Verdict::Holds);
        let d = independent_better(("latent", Rate::new(5, 10)), ("raw", Rate::new(4, 10)));
        assert_eq!(d.verdict, Verdict::NotDecided);
    }

    #[test]
    fn thresholds_are_decided_by_the_whole_interval() {
        assert_eq!(
            rate_at_least("r", Rate::new(30, 30), 0.5).verdict,
            Verdict::Holds
        );
        assert_eq!(
            rate_at_least("r", Rate::new(3, 3), 0.5).verdict,
            Verdict::NotDecided
        );
        assert_eq!(
            rate_at_least("r", Rate::new(2, 30), 0.5).verdict,
            Verdict::DoesNotHold
        );
        assert_eq!(
            rate_at_most("r", Rate::new(0, 30), 0.2).verdict,
            Verdict::Holds
        );
        assert_eq!(
            rate_at_most("r", Rate::new(0, 3), 0.2).verdict,
            Verdict::NotDecided
        );
        assert_eq!(
            rate_at_most("r", Rate::new(20, 30), 0.2).verdict,
            Verdict::DoesNotHold
        );
        let both = Decision::all(vec![
            rate_at_least("r", Rate::new(30, 30), 0.5),
            rate_at_most("p", Rate::new(0, 3), 0.2),
        ]);
        assert_eq!((both.verdict, both.n), (Verdict::NotDecided, 3));
        let fails = Decision::all(vec![
            rate_at_least("r", Rate::new(0, 30), 0.5),
            rate_at_most("p", Rate::new(0, 3), 0.2),
        ]);
        assert_eq!(fails.verdict, Verdict::DoesNotHold);
    }

    #[test]
    fn bootstrap_intervals_cover_the_statistic_and_repeat() {
        let v: Vec<f64> = (0..40).map(|i| 0.01 * ((i * 7) % 13) as f64).collect();
        let e = bootstrap(&v, mean, 5).unwrap();
        assert!(e.ci95[0] < e.value && e.value < e.ci95[1], "{e:?}");
        assert_eq!(bootstrap(&v, mean, 5), Some(e), "deterministic");
        // The interval of a mean shrinks like 1/sqrt(n): about 2 standard errors wide
        // on each side.
        let sd = (v.iter().map(|x| (x - e.value).powi(2)).sum::<f64>() / v.len() as f64).sqrt();
        let se = sd / (v.len() as f64).sqrt();
        let half = 0.5 * (e.ci95[1] - e.ci95[0]);
        assert!(
            (half / (Z95 * se) - 1.0).abs() < 0.2,
            "{half} vs {}",
            Z95 * se
        );
        // A constant sample has a point interval.
        let c = bootstrap(&[0.02; 9], median, 1).unwrap();
        assert_eq!(c.ci95, [0.02, 0.02]);
        assert!(bootstrap(&[], mean, 1).is_none());
        let s = ErrorSummary::of(&[0.01, 0.03]).unwrap();
        assert_eq!(s.n, 2);
        assert!((s.median_m.value - 0.02).abs() < 1e-12);
        assert!((s.rms_m.value - (0.0005f64).sqrt()).abs() < 1e-12);
    }
}
