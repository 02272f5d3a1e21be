//! How many trials does DA-MMP need? The paper fixes 60 executed trials per backend and
//! never measures the curve. This study trains one flow per trial count (the first N
//! trials of one collection per seed, so a larger set contains the smaller ones) on a
//! copy of the policy autoencoder, and measures DA-MMP in the trials' band (1.5-2.0 m)
//! and outside it (1.0-1.45 m and 2.05-2.5 m), on `sim` and `reality`.
//!
//! Every flow of the study trains the `quick` flow schedule (6000 epochs of a smaller
//! network; the preset's `flow_epochs` when set): at the paper's schedule the study's
//! 30 flows would take hours on two cores. The report says so.

use std::fmt::Write as _;
use std::path::Path;

use serde_json::json;

use super::cells::rate_of;
use super::stages::{self, Ctx, Evaluation};
use super::{method_summary, plots, DAMMP_TAG};
use dammp_app::collection::CollectRequest;
use dammp_app::AppError;
use dammp_learn::Parameterization;
use dammp_shared::reproduce::{
    BandRange, Efficiency, EfficiencyBackend, EfficiencyRow, MethodSummary,
};
use dammp_shared::stats::Rate;
use dammp_shared::vocab::{Backend, Drag, Method, Preset, EVALUATION_RANGE_M, PLAN_RANGE_M};
use dammp_store::StoredTrial;

/// Gap between the trials' band and the bands beside it, m.
const BAND_GAP_M: f64 = 0.05;

/// The bands DA-MMP is measured in: the trials' band (the evaluation range) and the
/// two sides of the planning range outside it.
pub const BANDS: [(&str, f64, f64); 3] = [
    ("in", EVALUATION_RANGE_M.0, EVALUATION_RANGE_M.1),
    ("below", PLAN_RANGE_M.0, EVALUATION_RANGE_M.0 - BAND_GAP_M),
    ("above", EVALUATION_RANGE_M.1 + BAND_GAP_M, PLAN_RANGE_M.1),
];

/// Seed of the collection of study seed `s` (apart from the policy's trials).
fn collect_seed(s: u64) -> u64 {
    100 + s
}

/// The study on one backend: per trial count, the DA-MMP summaries per band.
fn backend_rows(ctx: &mut Ctx, backend: Backend) -> Result<EfficiencyBackend, AppError> {
    let p = ctx.preset;
    let ae = stages::autoencoder(ctx, p.policy_rows, Parameterization::Vmp)?;
    let label = ctx.label(backend.name());
    let most = p.efficiency_sizes.iter().copied().max().unwrap_or(0);
    let mut rows = Vec::new();
    let mut per_size: Vec<Vec<(String, Vec<dammp_app::evaluation::SeedResult>)>> =
        vec![Vec::new(); p.efficiency_sizes.len()];
    for &seed in &p.efficiency_seeds {
        let full = format!("{}-{label}-eff{seed}", p.name);
        stages::collection(
            ctx,
            &CollectRequest {
                trials: full.clone(),
                backend,
                drag: Drag::EXECUTED,
                n: most,
                r_min: EVALUATION_RANGE_M.0,
                r_max: EVALUATION_RANGE_M.1,
                seed: collect_seed(seed),
                shard: dammp_app::shard::Shard::WHOLE,
            },
        )?;
        for (k, &n) in p.efficiency_sizes.iter().enumerate() {
            let name = format!("{full}-n{n}");
            subset(ctx, &full, &name, n)?;
            stages::copy_autoencoder(ctx, &ae, &name)?;
            let request = stages::flow_request(ctx, &name, &name, Preset::Quick, seed);
            if !stages::flow_current(ctx, &request)? {
                ctx.step(&format!("train the flow of {name} on its {n} trials"));
                stages::train_flow(ctx, &name, &name, Preset::Quick, seed)?;
            }
            for (band, lo, hi) in BANDS {
                let tag = format!("eff-{band}.{DAMMP_TAG}");
                let results = stages::evaluate(
                    ctx,
                    &Evaluation {
                        model: &name,
                        backend,
                        methods: &[Method::Dammp],
                        targets: p.efficiency_targets,
                        seeds: &[seed],
                        r: (lo, hi),
                        tag: Some(&tag),
                        paper_generator: false,
                    },
                )?;
                per_size[k].push((band.to_string(), results));
            }
        }
    }
    for (k, &n) in p.efficiency_sizes.iter().enumerate() {
        let of = |bands: &[&str]| -> Vec<dammp_app::evaluation::SeedResult> {
            per_size[k]
                .iter()
                .filter(|(b, _)| bands.contains(&b.as_str()))
                .flat_map(|(_, r)| r.iter().cloned())
                .collect()
        };
        let band = |b: &str| method_summary(&of(&[b]), Method::Dammp);
        rows.push(EfficiencyRow {
            trials: n,
            inside: band(BANDS[0].0),
            below: band(BANDS[1].0),
            above: band(BANDS[2].0),
            outside: method_summary(&of(&[BANDS[1].0, BANDS[2].0]), Method::Dammp),
        });
    }
    Ok(EfficiencyBackend {
        autoencoder: ae,
        rows,
    })
}

/// Makes the trial set `name` hold the first `n` trials of `full` (once).
fn subset(ctx: &mut Ctx, full: &str, name: &str, n: usize) -> Result<(), AppError> {
    let store = ctx.store()?;
    // The first n trials of the collection (fewer when the camera missed some).
    let trials: Vec<StoredTrial> = store
        .trials(full)
        .map_err(AppError::from)?
        .unwrap_or_default()
        .into_iter()
        .take(n)
        .collect();
    if store
        .trial_set(name)
        .map_err(AppError::from)?
        .is_some_and(|t| t.stored >= trials.len())
    {
        return Ok(());
    }
    let settings = json!({"first": n, "of": full});
    let mut store = store;
    store
        .create_or_resume_trials(name, &settings, n)
        .map_err(AppError::from)?;
    store.insert_trials(name, &trials).map_err(AppError::from)?;
    Ok(())
}

/// The study on both backends (`reproduce --only efficiency`).
pub fn run(ctx: &mut Ctx) -> Result<Efficiency, AppError> {
    let p = ctx.preset;
    Ok(Efficiency {
        sizes: p.efficiency_sizes.clone(),
        seeds: p.efficiency_seeds.clone(),
        targets_per_band_and_seed: p.efficiency_targets,
        bands: BANDS
            .iter()
            .map(|&(band, lo, hi)| BandRange {
                band: band.to_string(),
                r: [lo, hi],
            })
            .collect(),
        flow_schedule: Preset::Quick,
        flow_epochs: p.flow_epochs,
        sim: backend_rows(ctx, Backend::Sim)?,
        reality: backend_rows(ctx, Backend::Reality)?,
    })
}

fn cell(summary: &MethodSummary) -> String {
    let r = rate_of(summary);
    format!(
        "{}/{} ({:.0} %, {:.0}-{:.0} %)",
        r.successes,
        r.targets,
        100.0 * r.rate,
        100.0 * r.ci95[0],
        100.0 * r.ci95[1]
    )
}

/// The report's section: the table and the figure.
pub fn report(md: &mut String, e: &Efficiency, fig: &Path) -> Result<(), AppError> {
    let sizes = &e.sizes;
    let seeds = e.seeds.len();
    let _ = writeln!(
        md,
        "## How many trials does DA-MMP need? Success vs executed trials\n\n\
         One flow per trial count N, trained on the first N trials of one collection per seed \
         (targets in 1.5-2.0 m, drag on) on a copy of the policy autoencoder, with the `quick` \
         flow schedule; DA-MMP with the default generator throws at {} random targets per band \
         and seed, {seeds} seed(s), pooled. In band: 1.5-2.0 m (where the trials land); outside: \
         1.0-1.45 m and 2.05-2.5 m.\n\n\
         | trials | sim, in band | sim, outside | reality, in band | reality, outside |\n|---|---|---|---|---|",
        e.targets_per_band_and_seed
    );
    let row = |backend: &str, n: usize| -> Option<&EfficiencyRow> {
        let b = if backend == "reality" {
            &e.reality
        } else {
            &e.sim
        };
        b.rows.iter().find(|r| r.trials == n)
    };
    for &n in sizes {
        let c = |b: &str, band: &str| {
            row(b, n)
                .and_then(|r| r.band(band))
                .map_or("–".into(), cell)
        };
        let _ = writeln!(
            md,
            "| {n} | {} | {} | {} | {} |",
            c("sim", "in"),
            c("sim", "outside"),
            c("reality", "in"),
            c("reality", "outside")
        );
    }
    md.push('\n');
    let series = [
        ("sim", "in", "sim, in band"),
        ("sim", "outside", "sim, outside"),
        ("reality", "in", "reality, in band"),
        ("reality", "outside", "reality, outside"),
    ];
    let categories: Vec<String> = sizes.iter().map(|n| format!("{n} trials")).collect();
    let mut values = Vec::new();
    let mut intervals = Vec::new();
    for (b, band, _) in series {
        let rates: Vec<Option<Rate>> = sizes
            .iter()
            .map(|&n| row(b, n).and_then(|r| r.band(band)).map(rate_of))
            .collect();
        values.push(
            rates
                .iter()
                .map(|r| r.map_or(f64::NAN, |r| 100.0 * r.rate))
                .collect(),
        );
        intervals.push(
            rates
                .iter()
                .map(|r| r.map(|r| [100.0 * r.ci95[0], 100.0 * r.ci95[1]]))
                .collect(),
        );
    }
    let names: Vec<String> = series.iter().map(|s| s.2.to_string()).collect();
    plots::bar_chart_with_intervals(
        &fig.join("efficiency"),
        "DA-MMP success vs executed trials (95 % Wilson intervals)",
        "success rate (%)",
        &categories,
        &names,
        &values,
        &intervals,
        100.0,
    )
    .map_err(plots::plot_err)?;
    let _ = writeln!(md, "![success vs trials](figures/efficiency.png)\n");
    Ok(())
}
