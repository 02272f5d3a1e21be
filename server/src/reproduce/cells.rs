//! How the report shows a method's success: its pooled count over the seeds and the
//! cell with the rate, the count and the 95 % interval.

use dammp_shared::reproduce::MethodSummary;
use dammp_shared::stats::Rate;

/// A method summary's pooled count over its seeds.
pub(super) fn rate_of(summary: &MethodSummary) -> Rate {
    summary.rate()
}

/// A method's rate over the seeds, with its count and interval: "30.0 % (9/30, 95 % CI
/// 16.7-47.9 %)".
pub(super) fn rate_cell(summary: &MethodSummary) -> String {
    let r = rate_of(summary);
    format!(
        "{:.1} % ({}/{}, 95 % CI {:.1}-{:.1} %)",
        100.0 * r.rate,
        r.successes,
        r.targets,
        100.0 * r.ci95[0],
        100.0 * r.ci95[1]
    )
}
