//! The report of a reproduction: `results.json` (every number with the stored trial
//! sets, models and datasets it comes from), `report.md` (tables with the paper's values
//! beside ours, the qualitative claims checked) and the figures (PNG and SVG).

use std::fmt::Write as _;
use std::path::Path;

use serde_json::Value;

use super::plots::{self, Panel, Series};
use dammp_app::AppError;
use dammp_app::ErrorKind;
use dammp_shared::stats::{self, Decision, Estimate, Rate, Verdict};

/// The paper's Table I (success rates, %), by backend and method.
pub const PAPER_TABLE1: [(&str, [(&str, f64); 4]); 2] = [
    (
        "sim",
        [
            ("planning", 0.0),
            ("planning2", 0.0),
            ("residual", 93.3),
            ("dammp", 73.3),
        ],
    ),
    (
        "reality",
        [
            ("planning", 13.3),
            ("planning2", 23.3),
            ("residual", 6.7),
            ("dammp", 60.0),
        ],
    ),
];
/// The paper's Table II: (rows, normalized RMSE, LRE %).
pub const PAPER_TABLE2: [(usize, f64, f64); 4] = [
    (90, 0.201, 12.4),
    (900, 0.007, 1.9),
    (9000, 0.007, 1.1),
    (90_000, 0.001, 0.9),
];
/// The paper's Table III: (rows, MSSD RBF, MSSD waypoints).
pub const PAPER_TABLE3: [(usize, f64, f64); 3] = [
    (900, 280.7, 596.4),
    (9000, 282.4, 558.9),
    (90_000, 296.3, 555.9),
];

const METHOD_LABELS: [(&str, &str); 5] = [
    ("planning", "Motion planning (1 attempt)"),
    ("planning2", "Motion planning (2 attempts)"),
    ("residual", "Residual correction"),
    ("dammp", "DA-MMP"),
    ("dammp_paper", "DA-MMP, the paper's generator"),
];

pub(super) fn plot_err(e: plots::PlotError) -> AppError {
    AppError::from_source(ErrorKind::Io, e)
}

fn pct(v: Option<f64>) -> String {
    v.map_or("–".into(), |v| format!("{:.1} %", 100.0 * v))
}

fn num(v: &Value, digits: usize) -> String {
    v.as_f64().map_or("–".into(), |x| format!("{x:.digits$}"))
}

fn paper_t1(backend: &str, method: &str) -> Option<f64> {
    // The paper's figure is for its own generator; both DA-MMP rows show it.
    let method = if method == "dammp_paper" {
        "dammp"
    } else {
        method
    };
    PAPER_TABLE1
        .iter()
        .find(|b| b.0 == backend)
        .and_then(|b| b.1.iter().find(|m| m.0 == method))
        .map(|m| m.1)
}

/// A method summary's per-seed hits as "k/n, k/n, ...".
fn per_seed(summary: &Value) -> String {
    summary["per_seed"]
        .as_array()
        .map(|a| {
            a.iter()
                .map(|s| format!("{}/{}", s["successes"], s["targets"]))
                .collect::<Vec<_>>()
                .join(", ")
        })
        .unwrap_or_default()
}

/// The mean success rate of a method on a backend in `results["table1"]`.
fn t1_mean(results: &Value, backend: &str, method: &str) -> Option<f64> {
    results["table1"][backend]["methods"][method]["mean_success_rate"].as_f64()
}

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

/// Per-target outcomes of a method (every seed's targets in order), if recorded.
fn hits_of(summary: &Value) -> Option<Vec<bool>> {
    summary["target_hits"]
        .as_array()
        .map(|a| a.iter().filter_map(Value::as_bool).collect())
}

/// A comparison that cannot be tested because the results lack what it reads.
fn untested(what: &str) -> Decision {
    Decision {
        verdict: Verdict::NotDecided,
        n: 0,
        test: format!("no test: {what} not in the results"),
    }
}

/// A landing-error estimate in cm with its interval: "1.6 [1.2-2.1]".
fn cm_ci(e: &Value) -> String {
    serde_json::from_value::<Estimate>(e.clone()).map_or("–".into(), |e| {
        format!(
            "{:.1} [{:.1}-{:.1}]",
            100.0 * e.value,
            100.0 * e.ci95[0],
            100.0 * e.ci95[1]
        )
    })
}

/// Writes `report.md` and the figures into `out` from the results object.
pub fn write(out: &Path, results: &Value) -> Result<(), AppError> {
    let fig = out.join("figures");
    let mut md = String::new();
    let preset = results["preset"].as_str().unwrap_or("?");
    let _ = writeln!(md, "# DA-MMP reproduction: preset `{preset}`\n");
    let _ = writeln!(
        md,
        "Generated by `{}` on {}. Every number below is computed from the stored \
         trials, models and datasets named in `results.json`; nothing is typed in. Paper values \
         are from the DA-MMP paper's section IV.\n",
        results["command"].as_str().unwrap_or("dammp reproduce"),
        results["hardware"]["description"]
            .as_str()
            .unwrap_or("this machine"),
    );
    if let Some(parts) = results["parts"].as_object() {
        let _ = writeln!(
            md,
            "| part | last computed (UTC) | compute time |\n|---|---|---|"
        );
        for (k, v) in parts {
            let _ = writeln!(
                md,
                "| {k} | {} | {:.0} s |",
                v["computed_at"].as_str().unwrap_or("–"),
                v["seconds"].as_f64().unwrap_or(0.0)
            );
        }
        md.push('\n');
    }
    settings(&mut md, &results["settings"]);
    let mut claims: Vec<(String, Decision)> = Vec::new();

    if results["table1"].is_object() {
        table1(&mut md, results, &fig, &mut claims)?;
    }
    if results["table2"].is_array() {
        table2(&mut md, results, &fig)?;
    }
    if results["table3"].is_array() {
        table3(&mut md, results, &fig, &mut claims)?;
    }
    if results["ablation"].is_object() {
        ablation(&mut md, results, &mut claims);
    }
    if results["scatter"].is_object() {
        scatter(&mut md, results, &fig)?;
    }
    if results["generalization"].is_object() {
        generalization(&mut md, results);
    }
    if results["efficiency"].is_object() {
        super::efficiency::report(&mut md, results, &fig)?;
    }
    if results["adaptation"].is_object() {
        super::adaptation::report(&mut md, results);
    }
    if !claims.is_empty() {
        let _ = writeln!(
            md,
            "## The paper's qualitative claims\n\nEach claim is decided by the stated test at \
             the {:.0} % level: it holds or does not hold only when the test decides, and is \
             otherwise not decided at this size. Rates carry 95 % Wilson intervals; two methods \
             on the same targets are compared target by target (exact McNemar test), two \
             independent samples with Fisher's exact test.\n\n| claim | here | test |\n|---|---|---|",
            100.0 * stats::ALPHA
        );
        for (c, d) in &claims {
            let _ = writeln!(md, "| {c} | {} | {} |", d.reads(), d.test);
        }
        md.push('\n');
        for (c, _) in claims
            .iter()
            .filter(|c| c.1.verdict == Verdict::DoesNotHold)
        {
            if let Some(w) = why_not(c) {
                let _ = writeln!(md, "**Why not here:** {w}\n");
            }
        }
    }
    if let Some(notes) = results["notes"].as_array() {
        let _ = writeln!(md, "## Notes\n");
        for n in notes.iter().filter_map(Value::as_str) {
            let _ = writeln!(md, "- {n}");
        }
    }
    let path = out.join("report.md");
    std::fs::write(&path, md)
        .map_err(|e| AppError::new(ErrorKind::Io, format!("{}: {e}", path.display())))
}

/// What is known about why a claim of the paper fails in this workbench.
fn why_not(claim: &str) -> Option<&'static str> {
    let reasons = [
        (
            "sim: residual",
            "on `sim` the planner's throws miss by a systematic amount (the drag and the arm's \
             tracking that the planner does not model); if residual correction fails too, the \
             miss is not systematic for this backend and seed.",
        ),
        (
            "reality: DA-MMP",
            "DA-MMP can only be as good as what it learned from its 60 executed trials: most of \
             the `reality` gap is a function of the whole motion (the elbow's filtered command, \
             the gripper's load-dependent latency), while the landing model that ranks the \
             candidates sees only the planned release's crossing point and height, so it \
             mispredicts by about the spread across plans and the chosen throw misses.",
        ),
        (
            "reality: residual",
            "the `reality` stand-in's landings scatter from plan to plan by about as much as \
             their bias (see its calibration figures above), so a corrected target removes the \
             bias but adds the second plan's own deviation; where the bias dominates for these \
             targets, the correction still wins.",
        ),
        (
            "RBF",
            "the waypoint layout's reconstructions came out smoother than the RBF ones at some size.",
        ),
        (
            "the latent space",
            "samples of the raw-parameter flow passed the safety check as often as latent ones.",
        ),
    ];
    reasons
        .iter()
        .find(|(prefix, _)| claim.starts_with(prefix))
        .map(|r| r.1)
}

/// The sizes, seeds and schedules the numbers come from.
fn settings(md: &mut String, s: &Value) {
    let sizes = |k: &str| {
        s[k].as_array()
            .map(|a| {
                a.iter()
                    .map(|v| v["rows"].as_u64().or(v.as_u64()).unwrap_or(0).to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            })
            .unwrap_or_default()
    };
    let _ = writeln!(
        md,
        "| setting | value |\n|---|---|\n\
         | dataset | `{}`: targets in 1.0-2.5 m, seed {} |\n\
         | held-out throws | {} (seed {}) |\n\
         | Table II sizes / Table III sizes | {} / {} |\n\
         | DA-MMP autoencoder | first {} throws |\n\
         | trials per backend for the flow | {} in 1.5-2.0 m, drag on, seed {} |\n\
         | evaluation | seeds {}, {} targets per seed, at most {} DA-MMP candidates |\n\
         | schedules | autoencoder `{}`, flow `{}`{} |\n\
         | model seed | {} |\n\
         | scatter / generalization / ablation | {} throws / {} targets per seed / {} samples |\n",
        s["name"].as_str().unwrap_or("?"),
        s["dataset_seed"],
        s["heldout_n"],
        s["heldout_seed"],
        sizes("table2"),
        sizes("table3_rows"),
        s["policy_rows"],
        s["collect_n"],
        s["collect_seed"],
        s["seeds"],
        s["targets"],
        s["max_samples"],
        s["ae_schedule"].as_str().unwrap_or("?"),
        s["flow_schedule"].as_str().unwrap_or("?"),
        s["flow_epochs"]
            .as_u64()
            .map(|e| format!(", {e} flow epochs"))
            .unwrap_or_default(),
        s["model_seed"],
        s["scatter_throws"],
        s["generalization_targets"],
        s["ablation_samples"],
    );
}

fn table1(
    md: &mut String,
    r: &Value,
    fig: &Path,
    claims: &mut Vec<(String, Decision)>,
) -> Result<(), AppError> {
    let backends: Vec<&str> = ["sim", "reality"]
        .into_iter()
        .filter(|b| r["table1"][*b].is_object())
        .collect();
    let first = backends.first().map_or(&Value::Null, |b| &r["table1"][*b]);
    let _ = writeln!(
        md,
        "## Table I: success rate, {} random targets in [1.5, 2.0] m per seed, seeds {}\n",
        first["targets_per_seed"], first["seeds"]
    );
    let mut head = "| method |".to_string();
    let mut rule = "|---|".to_string();
    for b in &backends {
        head += &format!(" {b} (ours) | {b} per seed | {b} (paper) |");
        rule += "---|---|---|";
    }
    let _ = writeln!(md, "{head}\n{rule}");
    for (m, label) in METHOD_LABELS {
        if backends
            .iter()
            .all(|b| !r["table1"][*b]["methods"][m].is_object())
        {
            continue;
        }
        let mut row = format!("| {label} |");
        for b in &backends {
            let e = &r["table1"][*b]["methods"][m];
            row += &format!(
                " {} | {} | {:.1} % |",
                rate_cell(e),
                per_seed(e),
                paper_t1(b, m).unwrap_or(f64::NAN)
            );
        }
        let _ = writeln!(md, "{row}");
    }
    for b in &backends {
        let t = &r["table1"][*b];
        let _ = writeln!(
            md,
            "\n{b}: DA-MMP model `{}` (flow trained on trial set `{}`), drag on.",
            t["model"].as_str().unwrap_or("?"),
            t["trials"].as_str().unwrap_or("?")
        );
    }
    let c = &r["table1"]["reality"]["calibration"];
    if c.is_object() {
        let _ = writeln!(
            md,
            "\nThe `reality` stand-in: config version {}, calibrated on motion-planning throws \
             only (`dammp calibrate-reality`): {} plans to r = {} m give a bias of {} cm and a \
             spread across plans of {} cm RMS, and one plan repeated {} times spreads {} cm \
             (targets 5-15, 12-15 and 2-4 cm).",
            c["version"],
            c["plans"],
            c["r_m"],
            cm(&c["bias_m"]),
            cm(&c["plan_spread_m"]),
            c["repeats"],
            cm(&c["repeat_spread_m"])
        );
    }
    let _ = writeln!(
        md,
        "\nRates over the seeds are pooled counts (each seed has the same number of targets, so \
         the pooled rate is the seeds' mean) with the 95 % Wilson interval of the pooled count; \
         the figure draws those intervals as error bars."
    );
    let mut names = Vec::new();
    let mut values = Vec::new();
    let mut intervals = Vec::new();
    for b in &backends {
        names.push(format!("{b} (ours)"));
        values.push(
            METHOD_LABELS
                .iter()
                .map(|(m, _)| 100.0 * t1_mean(r, b, m).unwrap_or(f64::NAN))
                .collect(),
        );
        intervals.push(
            METHOD_LABELS
                .iter()
                .map(|(m, _)| {
                    rate_of(&r["table1"][*b]["methods"][*m])
                        .map(|x| [100.0 * x.ci95[0], 100.0 * x.ci95[1]])
                })
                .collect(),
        );
        names.push(format!("{b} (paper)"));
        values.push(
            METHOD_LABELS
                .iter()
                .map(|(m, _)| paper_t1(b, m).unwrap_or(f64::NAN))
                .collect(),
        );
        intervals.push(vec![None; METHOD_LABELS.len()]);
    }
    let cats: Vec<String> = [
        "planning ×1",
        "planning ×2",
        "residual",
        "DA-MMP",
        "DA-MMP (paper gen.)",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    plots::bar_chart_with_intervals(
        &fig.join("table1"),
        "Table I: success rate (ours with 95 % intervals)",
        "success %",
        &cats,
        &names,
        &values,
        &intervals,
        100.0,
    )
    .map_err(plot_err)?;
    let _ = writeln!(md, "\n![Table I](figures/table1.png)\n");
    landing_errors(md, r, &backends);
    let summary = |b: &str, m: &str| &r["table1"][b]["methods"][m];
    let rate = |b: &str, m: &str| rate_of(summary(b, m));
    if let (Some(res), Some(pl)) = (rate("sim", "residual"), rate("sim", "planning")) {
        claims.push((
            format!(
                "sim: residual correction high (>= 50 %), motion planning near zero (<= 20 %) \
                 ({} vs {})",
                pct(Some(res.rate)),
                pct(Some(pl.rate))
            ),
            Decision::all(vec![
                stats::rate_at_least("residual", res, 0.5),
                stats::rate_at_most("planning", pl, 0.2),
            ]),
        ));
    }
    if let Some(d) = rate("reality", "dammp") {
        let baselines: Vec<&str> = ["planning", "planning2", "residual"]
            .into_iter()
            .filter(|m| summary("reality", m).is_object())
            .collect();
        let best_other = baselines
            .iter()
            .filter_map(|m| rate("reality", m))
            .map(|x| x.rate)
            .fold(0.0f64, f64::max);
        let dammp_hits = hits_of(summary("reality", "dammp"));
        let tests = baselines
            .iter()
            .map(|m| match (&dammp_hits, hits_of(summary("reality", m))) {
                (Some(a), Some(b)) if a.len() == b.len() => {
                    stats::paired_better(("DA-MMP", a), (m, &b))
                }
                _ => untested("per-target outcomes"),
            })
            .collect();
        claims.push((
            format!(
                "reality: DA-MMP clearly best ({} vs best baseline {})",
                pct(Some(d.rate)),
                pct(Some(best_other))
            ),
            Decision::all(tests),
        ));
    }
    if let (Some(res), Some(p2)) = (rate("reality", "residual"), rate("reality", "planning2")) {
        let test = match (
            hits_of(summary("reality", "residual")),
            hits_of(summary("reality", "planning2")),
        ) {
            (Some(a), Some(b)) if a.len() == b.len() => {
                stats::paired_no_better(("residual", &a), ("planning2", &b))
            }
            _ => untested("per-target outcomes"),
        };
        claims.push((
            format!(
                "reality: residual correction no better than two plain attempts ({} vs {})",
                pct(Some(res.rate)),
                pct(Some(p2.rate))
            ),
            test,
        ));
    }
    Ok(())
}

/// Centimetres with one decimal, or a dash.
fn cm(v: &Value) -> String {
    v.as_f64()
        .map_or("–".into(), |x| format!("{:.1}", 100.0 * x))
}

/// Table I's landing errors per method (every target's last attempt, pooled over seeds).
fn landing_errors(md: &mut String, r: &Value, backends: &[&str]) {
    let _ = writeln!(
        md,
        "Landing errors of Table I (each target's last attempt, all seeds pooled; radial: \
         signed distance error, positive long; lateral: sideways):\n\n\
         | backend | method | mean error (cm) | median (cm) | RMS (cm) | radial mean / RMS (cm) | lateral RMS (cm) | DA-MMP candidates drawn / refused | hits inside / outside the trials' landing range |\n\
         |---|---|---|---|---|---|---|---|---|"
    );
    for b in backends {
        for (m, label) in METHOD_LABELS {
            let e = &r["table1"][*b]["methods"][m];
            if !e.is_object() {
                continue;
            }
            let range = |k: &str| {
                let v = &e[k];
                match (v["successes"].as_u64(), v["targets"].as_u64()) {
                    (Some(k), Some(n)) if n > 0 => {
                        let r = Rate::new(k as usize, n as usize);
                        format!(
                            "{k}/{n} [{:.0}-{:.0} %]",
                            100.0 * r.ci95[0],
                            100.0 * r.ci95[1]
                        )
                    }
                    (Some(_), Some(_)) => "0/0".into(),
                    _ => "–".into(),
                }
            };
            let cands = if m.starts_with("dammp") {
                format!("{} / {}", e["candidates_drawn"], e["candidates_refused"])
            } else {
                "–".into()
            };
            let errors = &e["landing_errors"];
            let (mean, median, rms) = if errors.is_object() {
                (
                    cm_ci(&errors["mean_m"]),
                    cm_ci(&errors["median_m"]),
                    cm_ci(&errors["rms_m"]),
                )
            } else {
                (cm(&e["mean_error_m"]), cm(&e["median_error_m"]), "–".into())
            };
            let _ = writeln!(
                md,
                "| {b} | {label} | {mean} | {median} | {rms} | {} / {} | {} | {cands} | {} / {} |",
                cm(&e["radial_error_mean_m"]),
                cm(&e["radial_error_rms_m"]),
                cm(&e["lateral_error_rms_m"]),
                range("inside_range"),
                range("outside_range"),
            );
        }
    }
    md.push_str(
        "\nBrackets: 95 % percentile-bootstrap intervals over the targets (2000 resamples); \
         on the hits inside and outside the trials' landing range, the 95 % Wilson interval.\n\
         \nDA-MMP's generator (`dammp throw --aim release --selection search`, the default) \
         turns joint 1 per candidate onto its predicted landing azimuth and executes the safe \
         candidate whose predicted landing (a forward model fitted on the flow's executed \
         trials) is closest to the target, drawing batches of 16 until one is predicted within \
         2 cm (at most 4 batches); while none is, it searches the latent space (cross-entropy \
         method, 8 generations of 64) from the flow's samples and the codes of the planned \
         throws whose predicted landing is nearest the target's distance. The paper's \
         generator (`--aim condition --selection first`) executes the first safe sample, \
         turned by the target's angle.\n\n",
    );
}

fn table2(md: &mut String, r: &Value, fig: &Path) -> Result<(), AppError> {
    let rows = r["table2"].as_array().expect("checked");
    let _ = writeln!(
        md,
        "## Table II: autoencoder reconstruction on {} held-out throws (another seed)\n\n\
         | training throws | model | hidden, d_z | RMSE (ours) | RMSE (paper) | LRE (ours) | LRE (paper) | epochs |\n|---|---|---|---|---|---|---|---|",
        r["heldout_rows"]
    );
    let (mut ours_rmse, mut ours_lre, mut paper_rmse, mut paper_lre) =
        (vec![], vec![], vec![], vec![]);
    for t in rows {
        let n = t["rows"].as_u64().unwrap_or(0) as usize;
        let paper = PAPER_TABLE2.iter().find(|p| p.0 == n);
        let x = (n as f64).log10();
        if t["rmse_normalized"].is_number() {
            ours_rmse.push((x, t["rmse_normalized"].as_f64().unwrap_or(f64::NAN)));
            ours_lre.push((x, t["lre_percent"].as_f64().unwrap_or(f64::NAN)));
        }
        if let Some(p) = paper {
            paper_rmse.push((x, p.1));
            paper_lre.push((x, p.2));
        }
        let _ = writeln!(
            md,
            "| {n} | `{}` | {}, {} | {} | {} | {} | {} | {} |",
            t["model"].as_str().unwrap_or("–"),
            t["hidden"],
            t["latent_dim"],
            num(&t["rmse_normalized"], 4),
            paper.map_or("–".into(), |p| format!("{:.3}", p.1)),
            t["lre_percent"].as_f64().map_or(
                t["status"].as_str().unwrap_or("–").to_string(),
                |v| format!("{v:.2} %")
            ),
            paper.map_or("–".into(), |p| format!("{:.1} %", p.2)),
            t["epochs"]
        );
    }
    let series = |a: Vec<(f64, f64)>, b: Vec<(f64, f64)>| {
        vec![
            Series {
                label: "ours".into(),
                points: a,
            },
            Series {
                label: "paper".into(),
                points: b,
            },
        ]
    };
    plots::line_panels(
        &fig.join("table2"),
        "Table II: reconstruction vs training-set size",
        1,
        2,
        &[
            Panel {
                title: "normalized RMSE".into(),
                x_label: "log10 throws".into(),
                y_label: "RMSE".into(),
                series: series(ours_rmse, paper_rmse),
                hlines: vec![],
            },
            Panel {
                title: "length error".into(),
                x_label: "log10 throws".into(),
                y_label: "LRE %".into(),
                series: series(ours_lre, paper_lre),
                hlines: vec![],
            },
        ],
    )
    .map_err(plot_err)?;
    let _ = writeln!(md, "\n![Table II](figures/table2.png)\n");
    Ok(())
}

fn table3(
    md: &mut String,
    r: &Value,
    fig: &Path,
    claims: &mut Vec<(String, Decision)>,
) -> Result<(), AppError> {
    let rows = r["table3"].as_array().expect("checked");
    let _ = writeln!(
        md,
        "## Table III: smoothness (MSSD) of reconstructions of the held-out throws\n\n\
         | training throws | RBF (ours) | waypoints (ours) | RBF (paper) | waypoints (paper) | held-out throws, RBF / waypoints |\n|---|---|---|---|---|---|"
    );
    let mut cats = Vec::new();
    let (mut rbf, mut wp) = (Vec::new(), Vec::new());
    let mut smoother = Vec::new();
    for t in rows {
        let n = t["rows"].as_u64().unwrap_or(0) as usize;
        let paper = PAPER_TABLE3.iter().find(|p| p.0 == n);
        let _ = writeln!(
            md,
            "| {n} | {} | {} | {} | {} | {} / {} |",
            num(&t["rbf_mssd"], 1),
            num(&t["waypoint_mssd"], 1),
            paper.map_or("–".into(), |p| format!("{:.1}", p.1)),
            paper.map_or("–".into(), |p| format!("{:.1}", p.2)),
            num(&t["heldout_rbf_mssd"], 1),
            num(&t["heldout_waypoint_mssd"], 1),
        );
        if t["status"].is_string() {
            continue;
        }
        cats.push(super::preset::size_label(n));
        let (a, b) = (t["rbf_mssd"].as_f64(), t["waypoint_mssd"].as_f64());
        rbf.push(a.unwrap_or(f64::NAN));
        wp.push(b.unwrap_or(f64::NAN));
        smoother.push(smoother_decision(n, &t["rbf_smoother_throws"]));
    }
    let _ = writeln!(
        md,
        "\nMSSD: mean squared second difference of q over 100 uniform phases (rad² per unit phase⁴)."
    );
    plots::bar_chart(
        &fig.join("table3"),
        "Table III: MSSD of reconstructions",
        "MSSD",
        &cats,
        &["RBF (VMP)".into(), "32 waypoints + L".into()],
        &[rbf, wp],
        0.0,
    )
    .map_err(plot_err)?;
    let _ = writeln!(md, "\n![Table III](figures/table3.png)\n");
    claims.push((
        "RBF reconstructions smoother than waypoint ones (every size)".into(),
        Decision::all(smoother),
    ));
    Ok(())
}

/// "RBF is smoother than waypoints" at one size: a sign test over the held-out throws
/// (each reconstructed in both layouts) on which of the two has the lower MSSD.
fn smoother_decision(rows: usize, counts: &Value) -> Decision {
    let (Some(k), Some(n)) = (counts["smoother"].as_u64(), counts["throws"].as_u64()) else {
        return untested(&format!("per-throw MSSD at {rows} throws"));
    };
    let (k, n) = (k as usize, n as usize);
    let p = stats::sign_test(k, n);
    let verdict = match (p < stats::ALPHA, 2 * k > n) {
        (false, _) => Verdict::NotDecided,
        (true, true) => Verdict::Holds,
        (true, false) => Verdict::DoesNotHold,
    };
    Decision {
        verdict,
        n,
        test: format!(
            "{rows} training throws: RBF smoother on {k} of {n} held-out throws, sign test p = {}",
            if p < 0.001 {
                format!("{p:.1e}")
            } else {
                format!("{p:.3}")
            }
        ),
    }
}

fn ablation(md: &mut String, r: &Value, claims: &mut Vec<(String, Decision)>) {
    let a = &r["ablation"];
    let _ = writeln!(
        md,
        "## Autoencoder ablation (Fig. 7): unconditional samples of a flow on raw parameters vs on the latent space\n\n\
         | flow | samples | valid VMP vectors | pass the safety check | MSSD (mean) |\n|---|---|---|---|---|"
    );
    for (k, label) in [
        ("raw", "raw 193 parameters"),
        ("latent", "latent space (DA-MMP)"),
    ] {
        let s = &a[k];
        let _ = writeln!(
            md,
            "| {label} | {} | {} | {} | {} |",
            s["samples"],
            s["valid"],
            sample_rate(s).map_or("–".into(), |x| x.label()),
            num(&s["mssd_mean"], 1)
        );
    }
    let _ = writeln!(
        md,
        "\nBoth flows: the same network, schedule and seed, trained on trial set `{}`. \
         First refusals of raw samples: {}.\n\n![Fig. 7](figures/fig7.png)\n",
        a["trials"].as_str().unwrap_or("?"),
        a["raw"]["refusals"]
            .as_array()
            .map(|v| v
                .iter()
                .filter_map(Value::as_str)
                .collect::<Vec<_>>()
                .join("; "))
            .filter(|s| !s.is_empty())
            .unwrap_or_else(|| "none".into())
    );
    if let (Some(l), Some(w)) = (sample_rate(&a["latent"]), sample_rate(&a["raw"])) {
        claims.push((
            format!(
                "the latent space is needed for executable samples ({} vs {} pass)",
                pct(Some(l.rate)),
                pct(Some(w.rate))
            ),
            stats::independent_better(("latent", l), ("raw", w)),
        ));
    }
}

/// Samples of one ablation flow that pass the safety check, as a rate.
fn sample_rate(s: &Value) -> Option<Rate> {
    Some(Rate::new(
        s["safe"].as_u64()? as usize,
        s["samples"].as_u64()? as usize,
    ))
}

/// Draws Fig. 7 from sampled paths: rows raw / latent, columns q and q̇ of two joints.
pub fn fig7(
    out: &Path,
    paths: &super::ablation::Paths,
    joints: [usize; 2],
    limits: ([f64; 6], [f64; 6], [f64; 6]),
) -> Result<(), AppError> {
    let mut panels = Vec::new();
    for (name, set) in [("raw", &paths.raw), ("latent", &paths.latent)] {
        for j in joints {
            for vel in [false, true] {
                let series = set
                    .iter()
                    .map(|p| Series {
                        label: String::new(),
                        points: p
                            .iter()
                            .map(|(t, q, qd)| (*t, if vel { qd[j] } else { q[j] }))
                            .collect(),
                    })
                    .collect();
                let (lo, hi, v) = limits;
                panels.push(Panel {
                    title: format!("{name}: {} joint {}", if vel { "q̇" } else { "q" }, j + 1),
                    x_label: "t [s]".into(),
                    y_label: if vel { "rad/s".into() } else { "rad".into() },
                    series,
                    hlines: if vel {
                        vec![-v[j], v[j]]
                    } else {
                        vec![lo[j], hi[j]]
                    },
                });
            }
        }
    }
    plots::line_panels(
        &out.join("figures").join("fig7"),
        "Fig. 7: unconditional samples, raw vs latent flow",
        2,
        4,
        &panels,
    )
    .map_err(plot_err)?;
    Ok(())
}

fn scatter(md: &mut String, r: &Value, fig: &Path) -> Result<(), AppError> {
    let s = &r["scatter"];
    let _ = writeln!(
        md,
        "## Landing scatter (Fig. 5): motion-planning throws to r = 1.8 m\n\n\
         | backend | throws | mean landing (x, y) | bias (distance) | spread (RMS about the mean) | successes |\n|---|---|---|---|---|---|"
    );
    let mut groups = Vec::new();
    for b in ["sim", "reality"] {
        let e = &s[b];
        if !e.is_object() {
            continue;
        }
        let pts: Vec<[f64; 2]> = e["landings"]
            .as_array()
            .map(|a| {
                a.iter()
                    .filter_map(|p| Some([p[0].as_f64()?, p[1].as_f64()?]))
                    .collect()
            })
            .unwrap_or_default();
        let _ = writeln!(
            md,
            "| {b} | {} | ({}, {}) m | {} m | {} m | {} |",
            pts.len(),
            num(&e["mean"][0], 3),
            num(&e["mean"][1], 3),
            num(&e["bias_m"], 3),
            num(&e["spread_m"], 3),
            e["successes"]
                .as_u64()
                .map_or("–".into(), |k| Rate::new(k as usize, pts.len()).label())
        );
        groups.push((b.to_string(), pts));
    }
    let radius = s["success_radius_m"].as_f64().unwrap_or(0.05);
    plots::scatter(
        &fig.join("scatter"),
        "Fig. 5: landings of motion-planning throws to r = 1.8 m",
        &groups,
        [1.8, 0.0],
        radius,
    )
    .map_err(plot_err)?;
    let _ = writeln!(md, "\n![Fig. 5](figures/scatter.png)\n");
    Ok(())
}

fn generalization(md: &mut String, r: &Value) {
    let g = &r["generalization"];
    let distances: Vec<&Value> = match g["distances"].as_array() {
        Some(d) => d.iter().collect(),
        None => vec![g],
    };
    let rs: Vec<String> = distances
        .iter()
        .map(|d| format!("{} m", num(&d["r"], 1)))
        .collect();
    let _ = writeln!(
        md,
        "## Generalization: DA-MMP throws to r = {} (the flow saw 1.5-2.0 m)\n\n| r | backend | success (pooled over seeds) | per seed | mean landing error | targets without a safe sample |\n|---|---|---|---|---|---|",
        rs.join(" and ")
    );
    for d in distances {
        for b in ["sim", "reality"] {
            let e = &d[b];
            if !e.is_object() {
                continue;
            }
            let gaps: u64 = e["per_seed"]
                .as_array()
                .map(|a| a.iter().filter_map(|s| s["no_throw"].as_u64()).sum())
                .unwrap_or(0);
            let _ = writeln!(
                md,
                "| {} m | {b} | {} | {} | {} m | {gaps} |",
                num(&d["r"], 1),
                rate_cell(e),
                per_seed(e),
                num(&e["mean_error_m"], 3)
            );
        }
    }
    md.push('\n');
}

#[cfg(test)]
mod tests {
    use serde_json::json;

    use super::*;

    /// A Table I method summary as `reproduce` writes it: pooled count and per-target
    /// outcomes over one seed.
    fn method(hits: &[bool]) -> Value {
        let k = hits.iter().filter(|h| **h).count();
        json!({"mean_success_rate": k as f64 / hits.len() as f64, "successes": k,
               "targets": hits.len(), "target_hits": hits,
               "per_seed": [{"seed": 1, "successes": k, "targets": hits.len()}]})
    }

    fn results(sim: [&[bool]; 4], reality: [&[bool]; 4]) -> Value {
        let methods = |m: [&[bool]; 4]| {
            json!({"planning": method(m[0]), "planning2": method(m[1]),
                   "residual": method(m[2]), "dammp": method(m[3])})
        };
        json!({"preset": "test", "settings": {},
               "table1": {
                   "sim": {"model": "m", "trials": "t", "targets_per_seed": sim[0].len(),
                           "seeds": [1], "methods": methods(sim)},
                   "reality": {"model": "m", "trials": "t", "targets_per_seed": reality[0].len(),
                               "seeds": [1], "methods": methods(reality)}}})
    }

    fn claim_rows(r: &Value) -> Vec<String> {
        let dir = tempfile::tempdir().unwrap();
        write(dir.path(), r).unwrap();
        let md = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
        md.lines()
            .skip_while(|l| !l.starts_with("## The paper's qualitative claims"))
            .filter(|l| l.starts_with("| sim:") || l.starts_with("| reality:"))
            .map(String::from)
            .collect()
    }

    #[test]
    fn three_targets_decide_no_claim() {
        // The quick preset's size: 3 targets, DA-MMP 1/3 against a baseline's 2/3.
        let (one, two, all, none) = (
            &[true, false, false][..],
            &[true, true, false][..],
            &[true; 3][..],
            &[false; 3][..],
        );
        let rows = claim_rows(&results([none, none, all, all], [one, two, two, one]));
        assert_eq!(rows.len(), 3, "{rows:?}");
        for row in &rows {
            assert!(row.contains("not decided at this size (n = 3)"), "{row}");
        }
    }

    #[test]
    fn thirty_targets_decide_clear_differences() {
        let all = [true; 30];
        let none = [false; 30];
        let mut third = [false; 30];
        third[..10].fill(true);
        // sim: residual 30/30, planning 0/30; reality: DA-MMP 30/30 against baselines of
        // 0 and 10 of 30; residual 0/30 against planning2's 10/30.
        let rows = claim_rows(&results(
            [&none, &none, &all, &all],
            [&none, &third, &none, &all],
        ));
        assert_eq!(rows.len(), 3, "{rows:?}");
        assert!(
            rows[0].starts_with("| sim:") && rows[0].contains("| holds |"),
            "{}",
            rows[0]
        );
        assert!(rows[1].contains("DA-MMP clearly best") && rows[1].contains("| holds |"));
        assert!(
            rows[1].contains("exact McNemar on 30 paired targets"),
            "{}",
            rows[1]
        );
        assert!(rows[2].contains("no better than") && rows[2].contains("| holds |"));
        // The other way round, the same tests decide against the claims.
        let rows = claim_rows(&results(
            [&all, &all, &none, &none],
            [&all, &none, &all, &none],
        ));
        assert!(
            rows.iter().all(|r| r.contains("| does not hold |")),
            "{rows:?}"
        );
    }

    #[test]
    fn rates_are_printed_with_count_and_interval() {
        let mut half = [false; 30];
        half[..15].fill(true);
        let dir = tempfile::tempdir().unwrap();
        write(dir.path(), &results([&half; 4], [&half; 4])).unwrap();
        let md = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
        let row = md
            .lines()
            .find(|l| l.starts_with("| DA-MMP |"))
            .expect("DA-MMP row");
        let [lo, hi] = stats::wilson(15, 30, stats::Z95);
        let cell = format!(
            "50.0 % (15/30, 95 % CI {:.1}-{:.1} %)",
            100.0 * lo,
            100.0 * hi
        );
        assert!(row.contains(&cell), "{row} lacks {cell}");
        // A results file from before the counts were kept: pooled from the seeds.
        let old = json!({"mean_success_rate": 0.5,
                         "per_seed": [{"successes": 5, "targets": 10}, {"successes": 10, "targets": 20}]});
        assert_eq!(rate_of(&old), Some(Rate::new(15, 30)));
        assert_eq!(hits_of(&old), None);
    }
}
