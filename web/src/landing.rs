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
        (self.method.is_empty() || self.method == t.method)
            && (self.backend.is_empty() || self.backend == t.backend)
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
            .position(|g| g.method == t.method && g.backend == t.backend)
        {
            Some(i) => &mut groups[i],
            None => {
                groups.push(GroupStats {
                    method: t.method.clone(),
                    backend: t.backend.clone(),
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

/// Index of a trial's group in `groups` (its colour in the scatter).
pub fn group_of(groups: &[GroupStats], t: &Trial) -> Option<usize> {
    groups
        .iter()
        .position(|g| g.method == t.method && g.backend == t.backend)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn trial(method: &str, backend: &str, target: [f64; 2], landing: Option<[f64; 2]>) -> Trial {
        // None: a landing that is not a point (skipped by the scatter).
        Trial {
            method: method.into(),
            backend: backend.into(),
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
}
