//! `dammp plan`: the dataset planning of [`dammp_app::dataset`] with its report.

use dammp_store::DataHome;

use serde_json::json;

use super::output::{AppError, Report};
use dammp_app::dataset::{plan, PlanRequest};
use dammp_app::Progress;

/// `dammp plan`.
pub fn run(data: &DataHome, as_json: bool, args: PlanRequest) -> Result<Report, AppError> {
    let p = plan(data, Progress::for_json(as_json), &args)?;
    let mut json = serde_json::to_value(&p).expect("summary serializes");
    json["event"] = json!("done");
    let (added, wall) = (p.added, p.wall_s);
    Ok(Report {
        text: format!(
            "dataset {}: {} of {} throws ({} added in {:.1} s, {:.2} throws/s on {} threads)\nrejected: {}",
            args.dataset,
            p.summary.accepted,
            args.n,
            added,
            wall,
            if wall > 0.0 { added as f64 / wall } else { 0.0 },
            rayon::current_num_threads(),
            serde_json::to_string(&p.summary.rejected).expect("map serializes"),
        ),
        json,
    })
}
