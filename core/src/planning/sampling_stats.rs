//! Counters of goal-manifold candidates by outcome, mergeable across threads and
//! serializable for dataset summaries and progress reports.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// Counters of candidates by outcome. Reasons are the stable names of
/// [`super::CandidateRejection::name`] (quick-rejection reasons prefixed `qr_`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SamplingStats {
    pub candidates: u64,
    pub accepted: u64,
    pub rejected: BTreeMap<String, u64>,
}

/// The filters in the order they run; a candidate reaches a filter only if it passed
/// every earlier one. A candidate with several IK branches counts under the filter
/// that stopped its most successful branch.
pub const FILTER_ORDER: [&str; 10] = [
    "ik_failed",
    "singular",
    "velocity_limit",
    "joint1_range",
    "release_collision",
    "qr_position_limit",
    "qr_velocity_limit",
    "qr_wind_up_room",
    "qr_tail_position_limit",
    "qr_tail_collision",
];

impl SamplingStats {
    pub fn reject(&mut self, reason: &str) {
        *self.rejected.entry(reason.to_string()).or_default() += 1;
    }

    pub fn merge(&mut self, other: &SamplingStats) {
        self.candidates += other.candidates;
        self.accepted += other.accepted;
        for (k, v) in &other.rejected {
            *self.rejected.entry(k.clone()).or_default() += v;
        }
    }

    /// Accepted over candidates.
    pub fn acceptance_rate(&self) -> f64 {
        self.accepted as f64 / self.candidates.max(1) as f64
    }

    /// For each filter in [`FILTER_ORDER`]: (name, candidates that reached it, fraction
    /// of those it let through).
    pub fn filter_pass_rates(&self) -> Vec<(&'static str, u64, f64)> {
        let mut reached = self.candidates;
        FILTER_ORDER
            .iter()
            .map(|&name| {
                let r = self.rejected.get(name).copied().unwrap_or(0);
                let rate = 1.0 - r as f64 / reached.max(1) as f64;
                let row = (name, reached, rate);
                reached -= r.min(reached);
                row
            })
            .collect()
    }
}
