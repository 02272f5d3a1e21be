//! `dammp datasets` and `dammp dataset show NAME`.

use dammp_store::DataHome;

use clap::Subcommand;
use serde_json::json;

use super::output::{AppError, Report};
use dammp_store::DatasetSummary;

#[derive(Debug, Subcommand)]
pub enum DatasetCommand {
    /// Summary of one dataset: counts, rejections by reason, lengths, throughput.
    Show { name: String },
    /// The stored throws (index, target, L, 193 parameters, throw state, statistics).
    Throws {
        name: String,
        #[arg(long, default_value_t = 0)]
        offset: usize,
        #[arg(long, default_value_t = 100)]
        limit: usize,
    },
}

/// `dammp datasets`.
pub fn list(data: &DataHome) -> Result<Report, AppError> {
    let store = dammp_store::open(data)?;
    let sets = store.datasets()?;
    let mut text = format!(
        "{:<24} {:>9} {:>9}  created\n",
        "dataset", "stored", "target"
    );
    for d in &sets {
        text += &format!(
            "{:<24} {:>9} {:>9}  {}\n",
            d.name, d.stored, d.target_count, d.created_at
        );
    }
    if sets.is_empty() {
        text = format!("no datasets in {}\n", store.location());
    }
    Ok(Report {
        json: json!({ "datasets": sets }),
        text,
    })
}

/// `dammp dataset ...`.
pub fn run(data: &DataHome, command: DatasetCommand) -> Result<Report, AppError> {
    match command {
        DatasetCommand::Show { name } => {
            let store = dammp_store::open(data)?;
            let summary = store.dataset_summary(&name)?;
            Ok(Report {
                text: summary_text(&summary),
                json: serde_json::to_value(&summary).expect("summary serializes"),
            })
        }
        DatasetCommand::Throws {
            name,
            offset,
            limit,
        } => {
            if limit == 0 || limit > 100_000 {
                return Err(AppError::invalid("--limit must be in 1..=100000"));
            }
            let store = dammp_store::open(data)?;
            let throws = store.throws(&name, offset, limit)?;
            let mut text = format!(
                "{:>7} {:>9} {:>9} {:>6} {:>7}\n",
                "index", "target_x", "target_y", "L", "stable"
            );
            for t in &throws {
                text += &format!(
                    "{:>7} {:>9.4} {:>9.4} {:>6} {:>7}\n",
                    t.index, t.target[0], t.target[1], t.steps, t.stable
                );
            }
            Ok(Report {
                json: json!({ "dataset": name, "offset": offset, "throws": throws }),
                text,
            })
        }
    }
}

fn summary_text(s: &DatasetSummary) -> String {
    let mut text = format!(
        "dataset {} ({} of {} throws, created {})\nsettings: {}\n",
        s.info.name, s.accepted, s.info.target_count, s.info.created_at, s.info.settings
    );
    if let (Some(lo), Some(mean), Some(hi)) = (s.steps_min, s.steps_mean, s.steps_max) {
        text += &format!("L (steps to release): min {lo}, mean {mean:.1}, max {hi}\n");
    }
    if let Some(rate) = s.throws_per_s {
        text += &format!("throughput: {rate:.2} throws/s\n");
    }
    let total: u64 = s.rejected.values().sum();
    text += &format!("rejected candidates: {total}\n");
    for (reason, n) in &s.rejected {
        text += &format!("  {reason:<24} {n}\n");
    }
    text
}
