//! How the report shows a method's success: its pooled count over the seeds and the
//! cell with the rate, the count and the 95 % interval.

use serde_json::Value;

use dammp_shared::stats::Rate;

/// A method summary's pooled count over its seeds (from `successes`/`targets`, or
/// summed over `per_seed` in a results file written before those keys existed).
pub(super) fn rate_of(summary: &Value) -> Option<Rate> {
    if let (Some(k), Some(n)) = (summary["successes"].as_u64(), summary["targets"].as_u64()) {
        return Some(Rate::new(k as usize, n as usize));
    }
    let seeds = summary["per_seed"].as_array()?;
    let count = |k: &str| seeds.iter().filter_map(|s| s[k].as_u64()).sum::<u64>() as usize;
    (!seeds.is_empty()).then(|| Rate::new(count("successes"), count("targets")))
}

/// A method's rate over the seeds, with its count and interval: "30.0 % (9/30, 95 % CI
/// 16.7-47.9 %)".
pub(super) fn rate_cell(summary: &Value) -> String {
    rate_of(summary).map_or("–".into(), |r| {
        format!(
            "{:.1} % ({}/{}, 95 % CI {:.1}-{:.1} %)",
            100.0 * r.rate,
            r.successes,
            r.targets,
            100.0 * r.ci95[0],
            100.0 * r.ci95[1]
        )
    })
}
