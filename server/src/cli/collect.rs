//! `dammp collect`: the collection of [`dammp_app::collection`] with its report.

use dammp_store::DataHome;

use serde_json::json;

use super::output::{AppError, Report};
use dammp_app::collection::{collect, CollectRequest};
use dammp_app::Progress;

/// `dammp collect`.
pub fn run(data: &DataHome, as_json: bool, args: CollectRequest) -> Result<Report, AppError> {
    let s = collect(data, Progress::for_json(as_json), &args)?;
    let c = &s.coverage;
    let mut json = serde_json::to_value(&s).expect("plain data");
    json["event"] = json!("done");
    Ok(Report {
        text: format!(
            "trial set {}: {} trials on {} (drag {}), {} added; {} successes, mean landing error {:.3} m; \
             landings {:.3}-{:.3} m cover {:.0} % of {}-{} m (largest gap {:.3} m)",
            s.trials, s.stored, s.backend, args.drag.name(), s.added,
            dammp_shared::stats::Rate::new(s.successes, s.stored).label(), s.mean_error_m,
            c.landing_min_m, c.landing_max_m, 100.0 * c.covered_fraction, args.r_min, args.r_max,
            c.largest_gap_m
        ),
        json,
    })
}
