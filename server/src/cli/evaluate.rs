//! `dammp evaluate`: the evaluation of [`dammp_app::evaluation`] with its report.

use dammp_store::DataHome;

use super::output::{AppError, Report};
use dammp_app::evaluation::{evaluate, EvaluateRequest, SeedResult};
use dammp_app::Progress;
use dammp_shared::outputs::{Comparison, EvaluationReport, EvaluationRow, MethodRate};
use dammp_shared::stats::{Estimate, Paired, Rate};
use dammp_shared::vocab::Method;

/// `dammp evaluate`.
pub fn run(data: &DataHome, as_json: bool, args: EvaluateRequest) -> Result<Report, AppError> {
    let results = evaluate(data, Progress::for_json(as_json), &args)?;
    let (report, text) = summarize(&args, &results);
    Ok(Report {
        json: serde_json::to_value(report).expect("plain data"),
        text,
    })
}

/// The report of an evaluation's results, and its text: each method's seeds, its
/// pooled rate, and every pair of methods compared on the same targets.
pub fn summarize(args: &EvaluateRequest, results: &[SeedResult]) -> (EvaluationReport, String) {
    let mut rows = Vec::new();
    let mut text = String::new();
    let mut hits: Vec<(Method, Vec<bool>)> = Vec::new();
    let mut methods: Vec<Method> = results.iter().map(|r| r.method).collect();
    methods.dedup();
    for method in methods {
        let of: Vec<&SeedResult> = results.iter().filter(|r| r.method == method).collect();
        for r in &of {
            let cm = |v: Option<f64>| v.map_or("-".into(), |e| format!("{:.1}", 100.0 * e));
            let ci = |e: Option<Estimate>| {
                e.map_or("-".into(), |e| {
                    format!(
                        "{:.1} [{:.1}-{:.1}]",
                        100.0 * e.value,
                        100.0 * e.ci95[0],
                        100.0 * e.ci95[1]
                    )
                })
            };
            let errors = r.landing_errors;
            text += &format!(
                "{:<9} seed {}: {} successes, landing error mean {} / median {} / rms {} cm \
                 (bootstrap 95 % intervals), radial mean {} / rms {} cm, lateral rms {} cm, \
                 {} throws executed{}{}{}\n",
                method.name(),
                r.seed,
                Rate::new(r.successes, r.targets).label(),
                ci(errors.map(|e| e.mean_m)),
                ci(errors.map(|e| e.median_m)),
                ci(errors.map(|e| e.rms_m)),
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
            rows.push(EvaluationRow::Seed(Box::new((*r).clone())));
        }
        let mean = of.iter().map(|r| r.success_rate).sum::<f64>() / of.len() as f64;
        let pooled = Rate::pooled(of.iter().map(|r| Rate::new(r.successes, r.targets)));
        text += &format!(
            "{:<9} {} over {} seeds (mean {:.1} %; interval: Wilson on the pooled count)\n",
            method.name(),
            pooled.label(),
            of.len(),
            100.0 * mean
        );
        rows.push(EvaluationRow::Pooled(MethodRate {
            method,
            backend: args.backend,
            successes: pooled.successes,
            targets: pooled.targets,
            success_rate: pooled.rate,
            ci95: pooled.ci95,
            mean_success_rate: mean,
            seeds: of.iter().map(|r| r.seed).collect(),
        }));
        hits.push((
            method,
            of.iter().flat_map(|r| r.target_hits.clone()).collect(),
        ));
    }
    // Every pair of methods on the same targets: the exact McNemar test.
    let mut comparisons = Vec::new();
    for (i, (a, ha)) in hits.iter().enumerate() {
        for (b, hb) in &hits[i + 1..] {
            let p = Paired::of(ha, hb);
            text += &format!(
                "{} vs {}: {} of {} targets hit only by the first, {} only by the second \
                 (exact McNemar p = {:.3})\n",
                a.name(),
                b.name(),
                p.first_only,
                p.targets(),
                p.second_only,
                p.p_value
            );
            comparisons.push(Comparison {
                first: *a,
                second: *b,
                paired: p,
            });
        }
    }
    (
        EvaluationReport {
            model: args.model.clone(),
            backend: args.backend,
            drag: args.drag,
            results: rows,
            comparisons,
        },
        text.trim_end().to_string(),
    )
}
