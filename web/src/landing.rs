//! The landing scatter: each trial's landing relative to its target, grouped by method
//! and backend, with success rates per group (each with its count and 95 % interval).

use crate::api::TrialSummary as Trial;
use dammp_shared::stats::{self, Estimate, Rate};

/// Which trials the scatter shows ("" matches every value).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LandingFilter {
    pub method: String,
    pub backend: String,
}

impl LandingFilter {
    pub fn accepts(&self, t: &Trial) -> bool {
        (self.method.is_empty() || self.method == t.method.name())
            && (self.backend.is_empty() || self.backend == t.backend.name())
    }
}

/// Success statistics of one (method, backend) group.
#[derive(Debug, Clone, PartialEq)]
pub struct GroupStats {
    pub method: String,
    pub backend: String,
    pub trials: usize,
    pub successes: usize,
    /// Horizontal landing error of every trial of the group, metres.
    pub errors_m: Vec<f64>,
}

impl GroupStats {
    pub fn success_rate(&self) -> f64 {
        self.rate().rate
    }

    /// Successes of trials with the 95 % Wilson interval.
    pub fn rate(&self) -> Rate {
        Rate::new(self.successes, self.trials)
    }

    /// Mean horizontal landing error, metres (0 for an empty group).
    pub fn mean_error_m(&self) -> f64 {
        if self.errors_m.is_empty() {
            0.0
        } else {
            stats::mean(&self.errors_m)
        }
    }

    /// The mean error with its bootstrap 95 % interval over the group's trials.
    pub fn mean_error(&self) -> Option<Estimate> {
        stats::bootstrap(&self.errors_m, stats::mean, 1)
    }
}

/// Landing minus target (m) of a trial: the measured landing where one was imported,
/// else the executed one; None when that landing is not a finite point.
pub fn offset(t: &Trial) -> Option<[f64; 2]> {
    let l = t.measured_landing.unwrap_or(t.landing);
    let o = [l[0] - t.target[0], l[1] - t.target[1]];
    o.iter().all(|v| v.is_finite()).then_some(o)
}

/// Groups the accepted trials with a landing by method and backend (sorted by name).
/// Success is judged from the offset against `success_radius_m`.
pub fn group_stats(
    trials: &[Trial],
    filter: &LandingFilter,
    success_radius_m: f64,
) -> Vec<GroupStats> {
    let mut groups: Vec<GroupStats> = Vec::new();
    for t in trials.iter().filter(|t| filter.accepts(t)) {
        let Some(o) = offset(t) else { continue };
        let e = o[0].hypot(o[1]);
        let g = match groups
            .iter_mut()
            .position(|g| g.method == t.method.name() && g.backend == t.backend.name())
        {
            Some(i) => &mut groups[i],
            None => {
                groups.push(GroupStats {
                    method: t.method.name().to_string(),
                    backend: t.backend.name().to_string(),
                    trials: 0,
                    successes: 0,
                    errors_m: Vec::new(),
                });
                groups.last_mut().expect("just pushed")
            }
        };
        g.errors_m.push(e);
        g.trials += 1;
        g.successes += usize::from(e <= success_radius_m);
    }
    groups.sort_by(|a, b| (&a.method, &a.backend).cmp(&(&b.method, &b.backend)));
    groups
}

/// Width of a target-distance band of the success-by-distance table (m).
pub const BAND_WIDTH_M: f64 = 0.5;
/// Target-distance bands (m) of the success-by-distance table: half-metre steps over
/// the throwable range; the last band includes its upper end.
pub const BANDS_M: [(f64, f64); 5] = {
    let lo = dammp_shared::vocab::THROW_RANGE_M.0;
    let mut bands = [(0.0, 0.0); 5];
    let mut k = 0;
    while k < 5 {
        bands[k] = (
            lo + k as f64 * BAND_WIDTH_M,
            lo + (k + 1) as f64 * BAND_WIDTH_M,
        );
        k += 1;
    }
    bands
};

/// Success of one method's trials whose target lies in one distance band.
#[derive(Debug, Clone, PartialEq)]
pub struct BandStats {
    pub band_m: (f64, f64),
    pub method: String,
    pub rate: Rate,
}

/// The band of a target distance, if it lies in the throwable range.
pub fn band_of(r: f64) -> Option<usize> {
    let last = BANDS_M.len() - 1;
    BANDS_M
        .iter()
        .position(|&(lo, hi)| r >= lo && r < hi)
        .or_else(|| (r == BANDS_M[last].1).then_some(last))
}

/// Success per (target-distance band, method) of the accepted trials with a landing,
/// sorted by band then method; empty cells are left out.
pub fn band_stats(
    trials: &[Trial],
    filter: &LandingFilter,
    success_radius_m: f64,
) -> Vec<BandStats> {
    let mut cells: Vec<(usize, String, usize, usize)> = Vec::new();
    for t in trials.iter().filter(|t| filter.accepts(t)) {
        let (Some(o), Some(b)) = (offset(t), band_of(t.target[0].hypot(t.target[1]))) else {
            continue;
        };
        let hit = usize::from(o[0].hypot(o[1]) <= success_radius_m);
        match cells
            .iter_mut()
            .find(|c| c.0 == b && c.1 == t.method.name())
        {
            Some(c) => {
                c.2 += hit;
                c.3 += 1;
            }
            None => cells.push((b, t.method.name().to_string(), hit, 1)),
        }
    }
    cells.sort_by(|a, b| (a.0, &a.1).cmp(&(b.0, &b.1)));
    cells
        .into_iter()
        .map(|(b, method, k, n)| BandStats {
            band_m: BANDS_M[b],
            method,
            rate: Rate::new(k, n),
        })
        .collect()
}

/// Index of a trial's group in `groups` (its colour in the scatter).
pub fn group_of(groups: &[GroupStats], t: &Trial) -> Option<usize> {
    groups
        .iter()
        .position(|g| g.method == t.method.name() && g.backend == t.backend.name())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn trial(method: &str, backend: &str, target: [f64; 2], landing: Option<[f64; 2]>) -> Trial {
        // None: a landing that is not a point (skipped by the scatter).
        Trial {
            method: method.parse().unwrap(),
            backend: backend.parse().unwrap(),
            target,
            landing: landing.unwrap_or([f64::NAN; 2]),
            ..Default::default()
        }
    }

    #[test]
    fn rates_and_mean_errors_per_group() {
        let ts = vec![
            trial("dammp", "sim", [1.0, 0.0], Some([1.03, 0.04])), // 0.05 m: success
            trial("dammp", "sim", [2.0, 0.0], Some([2.1, 0.0])),   // 0.10 m: miss
            trial("planning", "sim", [1.5, 0.5], Some([1.5, 0.5])),
            trial("planning", "sim", [1.5, 0.5], None),
            trial("dammp", "kinematic", [1.0, 0.0], Some([1.0, 0.07])), // on the radius
        ];
        let g = group_stats(&ts, &LandingFilter::default(), 0.07);
        assert_eq!(g.len(), 3);
        assert_eq!(
            (g[0].method.as_str(), g[0].backend.as_str()),
            ("dammp", "kinematic")
        );
        assert_eq!(g[0].successes, 1);
        let ds = &g[1];
        assert_eq!((ds.trials, ds.successes), (2, 1));
        assert!((ds.mean_error_m() - 0.075).abs() < 1e-9);
        assert_eq!(ds.success_rate(), 0.5);
        assert_eq!(
            ds.rate().ci95,
            dammp_shared::stats::wilson(1, 2, stats::Z95)
        );
        let e = ds.mean_error().unwrap();
        assert!(
            e.ci95[0] >= 0.05 - 1e-12 && e.ci95[1] <= 0.10 + 1e-12,
            "{e:?}"
        );
        assert_eq!(g[2].trials, 1);
        let only = group_stats(
            &ts,
            &LandingFilter {
                method: "planning".into(),
                backend: String::new(),
            },
            0.07,
        );
        assert_eq!(only.len(), 1);
        assert_eq!(group_of(&g, &ts[2]), Some(2));
    }

    #[test]
    fn measured_landing_overrides_the_simulated_one() {
        let mut t = trial("dammp", "reality", [1.0, 0.0], Some([1.5, 0.0]));
        t.measured_landing = Some([1.01, 0.0]);
        let o = offset(&t).unwrap();
        assert!((o[0] - 0.01).abs() < 1e-12);
    }

    #[test]
    fn success_is_counted_per_target_distance_band_and_method() {
        let ts = vec![
            trial("dammp", "sim", [1.2, 0.0], Some([1.21, 0.0])), // 1.0-1.5: hit
            trial("dammp", "sim", [0.0, 1.4], Some([0.0, 1.6])),  // 1.0-1.5: miss
            trial("dammp", "reality", [1.8, 0.0], Some([1.8, 0.0])), // 1.5-2.0: hit
            trial("planning", "sim", [1.1, 0.0], Some([1.0, 0.0])), // 1.0-1.5: miss
            trial("dammp", "sim", [3.0, 0.0], Some([3.0, 0.0])),  // the last band's end
            trial("dammp", "sim", [0.3, 0.0], Some([0.3, 0.0])),  // outside the range
            trial("dammp", "sim", [1.6, 0.0], None),              // no landing
        ];
        let b = band_stats(&ts, &LandingFilter::default(), 0.07);
        let cells: Vec<_> = b
            .iter()
            .map(|c| {
                (
                    c.band_m,
                    c.method.as_str(),
                    c.rate.successes,
                    c.rate.targets,
                )
            })
            .collect();
        assert_eq!(
            cells,
            vec![
                ((1.0, 1.5), "dammp", 1, 2),
                ((1.0, 1.5), "planning", 0, 1),
                ((1.5, 2.0), "dammp", 1, 1),
                ((2.5, 3.0), "dammp", 1, 1),
            ]
        );
        assert_eq!(
            b[0].rate.ci95,
            dammp_shared::stats::wilson(1, 2, stats::Z95)
        );
        // The filter applies as in the scatter.
        let only_reality = LandingFilter {
            backend: "reality".into(),
            ..Default::default()
        };
        assert_eq!(band_stats(&ts, &only_reality, 0.07).len(), 1);
        assert_eq!(band_of(0.5), Some(0));
        assert_eq!(band_of(2.9999), Some(4));
        assert_eq!(band_of(3.0), Some(4));
        assert_eq!(band_of(3.01), None);
        assert_eq!(band_of(f64::NAN), None);
    }
}
