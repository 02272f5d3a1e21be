//! `dammp evaluate`: the evaluation of [`crate::app::evaluation`] with its report.

use std::path::Path;

use serde_json::json;

use super::output::{AppError, Report};
use crate::app::evaluation::{evaluate, EvaluateRequest, SeedResult};
use crate::app::Progress;
use dammp_shared::vocab::Method;

/// `dammp evaluate`.
pub fn run(data: &Path, as_json: bool, args: EvaluateRequest) -> Result<Report, AppError> {
    let results = evaluate(data, Progress::for_json(as_json), &args)?;
    let mut rows = Vec::new();
    let mut text = String::new();
    let mut methods: Vec<Method> = results.iter().map(|r| r.method).collect();
    methods.dedup();
    for method in methods {
        let of: Vec<&SeedResult> = results.iter().filter(|r| r.method == method).collect();
        for r in &of {
            let cm = |v: Option<f64>| v.map_or("-".into(), |e| format!("{:.1}", 100.0 * e));
            text += &format!(
                "{:<9} seed {}: {}/{} successes ({:.1} %), landing error mean {} / median {} cm, \
                 radial mean {} / rms {} cm, lateral rms {} cm, {} throws executed{}{}{}\n",
                method.name(),
                r.seed,
                r.successes,
                r.targets,
                100.0 * r.success_rate,
                cm(r.mean_error_m),
                cm(r.median_error_m),
                cm(r.radial_error_mean_m),
                cm(r.radial_error_rms_m),
                cm(r.lateral_error_rms_m),
                r.executed,
                if r.candidates_drawn > 0 {
                    format!(
                        ", {} candidates drawn, {} refused",
                        r.candidates_drawn, r.candidates_refused
                    )
                } else {
                    String::new()
                },
                match (r.inside_range, r.outside_range) {
                    (Some(i), Some(o)) if o.targets > 0 => format!(
                        ", inside the trials' landings {}/{}, outside {}/{}",
                        i.successes, i.targets, o.successes, o.targets
                    ),
                    _ => String::new(),
                },
                if r.no_throw.is_empty() {
                    String::new()
                } else {
                    format!(", {} attempts without a throw", r.no_throw.len())
                }
            );
            rows.push(serde_json::to_value(r).expect("plain data"));
        }
        let mean = of.iter().map(|r| r.success_rate).sum::<f64>() / of.len() as f64;
        text += &format!(
            "{:<9} mean success {:.1} % over {} seeds\n",
            method.name(),
            100.0 * mean,
            of.len()
        );
        rows.push(json!({"method": method.name(), "mean_success_rate": mean,
                         "seeds": of.iter().map(|r| r.seed).collect::<Vec<_>>()}));
    }
    Ok(Report {
        json: json!({"model": args.model, "backend": args.backend.name(),
                     "drag": args.drag.name(), "results": rows}),
        text: text.trim_end().to_string(),
    })
}
