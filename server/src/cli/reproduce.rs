//! `dammp reproduce --preset quick|paper [--only table1,...] [--out DIR] [--render-only]`: the paper's
//! Tables I-III, the autoencoder ablation, the landing scatter and the generalization
//! test, as a report directory (see [`crate::reproduce`]).

use dammp_store::DataHome;
use std::path::PathBuf;

use clap::Args;
use serde_json::json;

use super::output::{AppError, Report};
use crate::reproduce::{self, Part, ReproducePreset};
use dammp_shared::outputs::ReproduceOutput;
use dammp_shared::reproduce::Table1Row;
use dammp_shared::vocab::{Method, Preset};

#[derive(Debug, Args)]
pub struct ReproduceArgs {
    #[arg(long, value_parser = super::vocab::<Preset>(), default_value = "quick")]
    pub preset: Preset,
    /// Parts to run, comma-separated: table1, table2, table3, ablation, scatter,
    /// generalization, efficiency, adaptation (default: all).
    #[arg(long)]
    pub only: Option<String>,
    /// Report directory (default: DATA/reports/PRESET).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Override the preset's flow training epochs (recorded in the report).
    #[arg(long)]
    pub flow_epochs: Option<usize>,
    /// Leave out the autoencoders of Tables II and III trained on more throws than this
    /// (listed as not run; a later run without the limit adds them).
    #[arg(long)]
    pub max_train_rows: Option<usize>,
    /// Only rewrite `report.md` and the figures from the `results.json` in the report
    /// directory, with this build's layout: computes nothing and reads no data.
    #[arg(long, conflicts_with_all = ["only", "flow_epochs", "max_train_rows"])]
    pub render_only: bool,
}

impl ReproduceArgs {
    /// The preset with the overrides applied, and the parts to run; refused with a
    /// clear error before anything runs.
    pub fn prepare(&self) -> Result<(ReproducePreset, Vec<Part>), AppError> {
        let args = self;
        let parts = Part::parse_list(args.only.as_deref())
            .map_err(|e| AppError::invalid(format!("--only: {e}")))?;
        let mut preset = ReproducePreset::by_name(args.preset);
        if let Some(e) = args.flow_epochs {
            if e == 0 || e > 1_000_000 {
                return Err(AppError::invalid("--flow-epochs must be in 1..=1000000"));
            }
            preset.flow_epochs = Some(e);
        }
        if let Some(m) = args.max_train_rows {
            if m < preset.policy_rows {
                return Err(AppError::invalid(format!(
                    "--max-train-rows {m} is below the {} throws the DA-MMP autoencoder needs",
                    preset.policy_rows
                )));
            }
            preset.max_train_rows = Some(m);
        }
        Ok((preset, parts))
    }

    /// The command-line words of these arguments after `dammp reproduce`.
    pub fn words(&self) -> Vec<String> {
        let mut w = vec!["--preset".to_string(), self.preset.name().to_string()];
        if let Some(o) = &self.only {
            w.extend(["--only".into(), o.clone()]);
        }
        if let Some(o) = &self.out {
            w.extend(["--out".into(), o.display().to_string()]);
        }
        if let Some(e) = self.flow_epochs {
            w.extend(["--flow-epochs".into(), e.to_string()]);
        }
        if let Some(m) = self.max_train_rows {
            w.extend(["--max-train-rows".into(), m.to_string()]);
        }
        w
    }
}

/// `dammp reproduce`.
pub fn run(data: &DataHome, as_json: bool, args: ReproduceArgs) -> Result<Report, AppError> {
    let (preset, parts) = args.prepare()?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| data.join("reports").join(&preset.name));
    let mut command = format!("dammp reproduce --preset {}", preset.name);
    if let Some(o) = &args.only {
        command += &format!(" --only {o}");
    }
    if let Some(e) = args.flow_epochs {
        command += &format!(" --flow-epochs {e}");
    }
    if let Some(m) = args.max_train_rows {
        command += &format!(" --max-train-rows {m}");
    }
    let results = if args.render_only {
        reproduce::render(&preset, &out)?
    } else {
        reproduce::run(data, as_json, &preset, &parts, &out, &command)?
    };
    let steps = results.computed_steps.unwrap_or(0);
    let mut text = format!(
        "report written to {} ({} parts, {} steps computed)",
        out.join("report.md").display(),
        parts.len(),
        steps
    );
    if let Some(t1) = &results.table1 {
        for (backend, v) in [("reality", &t1.reality), ("sim", &t1.sim)] {
            let rates: Vec<String> = Method::ALL
                .iter()
                .map(|&m| {
                    let e = v.methods.get(Table1Row::Method(m));
                    format!("{m} {}", e.rate().label())
                })
                .collect();
            text += &format!("\nTable I {backend}: {}", rates.join(", "));
        }
    }
    Ok(Report {
        json: {
            let mut json = serde_json::to_value(ReproduceOutput {
                report: out.join("report.md").display().to_string(),
                out: out.display().to_string(),
                computed_steps: steps,
                parts,
                results,
            })
            .expect("plain data");
            json["event"] = json!("done");
            json
        },
        text,
    })
}
