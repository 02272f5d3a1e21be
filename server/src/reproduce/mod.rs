//! `dammp reproduce`: the paper's section IV from one command. Each part runs what the
//! data directory does not hold yet (through the same steps as the individual
//! commands, so everything is stored and resumable), then recomputes its numbers from
//! the store and writes `results.json`, `report.md` and the figures into the report
//! directory. A second run with nothing new to compute only reads and redraws.
//!
//! - [`ReproducePreset`] (in `dammp_shared::reproduce`, with the result types):
//!   sizes, seeds and names of the `quick` and `paper` scales.
//! - [`stages`]: datasets, autoencoders, per-backend flows and evaluations on demand.
//! - [`ablation`]: raw-parameter flow vs latent flow, unconditional samples.
//! - [`efficiency`]: DA-MMP's success vs the number of executed trials, in and outside
//!   the trials' band.
//! - [`adaptation`]: DA-MMP before and after learning from its own throws.
//! - [`report`]: markdown, paper values, qualitative claims, figures.
//! - [`plots`]: the figures (plotters; PNG and SVG).

pub mod ablation;
pub mod adaptation;
mod cells;
pub mod efficiency;
pub mod plots;
pub mod report;
pub mod stages;

use std::path::Path;
use std::time::Instant;

use serde_json::Value;

pub use dammp_shared::reproduce::ReproducePreset;
use dammp_shared::reproduce::{
    AeRow, Generalization, GeneralizationAt, Hardware, MethodSummary, NotRun, PartRun, RangeCount,
    RealityCalibration, ReproduceResults, Scatter, ScatterBackend, SeedSummary, Smoother, Table1,
    Table1Backend, Table1Methods, Table1SeedSet, Table2Row, Table3Compared, Table3Row,
};
use stages::{Ctx, Evaluation};

use dammp_app::evaluation::{self as evaluate, SeedResult};
use dammp_app::AppError;
use dammp_app::ErrorKind;
use dammp_learn::Parameterization;
use dammp_shared::stats::{ErrorSummary, Rate};
use dammp_shared::vocab::Preset;
use dammp_shared::vocab::{Backend, Method};
use dammp_store::DataHome;

/// A part of the reproduction ([`ReproducePart`](dammp_shared::vocab::ReproducePart)).
pub use dammp_shared::vocab::ReproducePart as Part;

/// The UTC time as `YYYY-MM-DDTHH:MM:SSZ`.
fn utc_now() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let t = dammp_shared::calendar::UtcTime::from_unix(secs);
    format!(
        "{:04}-{:02}-{:02}T{:02}:{:02}:{:02}Z",
        t.year, t.month, t.day, t.hour, t.minute, t.second
    )
}

fn hardware() -> Hardware {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let model = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|s| s.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    Hardware {
        cores,
        description: format!("{model}, {cores} cores, no GPU used"),
    }
}

/// Tag of the evaluations of DA-MMP with the paper's generator.
pub const PAPER_GENERATOR_TAG: &str = "paper-generator";
/// Tag of the evaluations of DA-MMP with the default generator (`--selection search`),
/// so that trial sets stored by an earlier default are not reused.
pub const DAMMP_TAG: &str = "search";
/// Distances of the generalization study (m): inside the planned range, outside the
/// flow's trials' band on either side.
pub const GENERALIZATION_R: [f64; 2] = [1.2, 2.3];

/// Summary of (method, seed) results: per seed, the mean success, and the landing
/// errors of every target's last attempt pooled over the seeds. The rate over the
/// seeds is the pooled count with its Wilson interval (every seed has the same number
/// of targets, so the pooled rate is the seeds' mean rate); `target_hits` lists every
/// target's outcome, seed after seed, for paired comparisons; `landing_errors` has
/// bootstrap intervals over the pooled targets.
fn method_summary(results: &[SeedResult], method: Method) -> MethodSummary {
    let of: Vec<&SeedResult> = results.iter().filter(|r| r.method == method).collect();
    let mean = of.iter().map(|r| r.success_rate).sum::<f64>() / of.len().max(1) as f64;
    let count = Rate::pooled(of.iter().map(|r| Rate::new(r.successes, r.targets)));
    let errs: Vec<f64> = of.iter().filter_map(|r| r.mean_error_m).collect();
    let err = (!errs.is_empty()).then(|| errs.iter().sum::<f64>() / errs.len() as f64);
    let pooled: Vec<f64> = of
        .iter()
        .flat_map(|r| r.last_errors_m.iter().copied())
        .collect();
    let polar: Vec<[f64; 2]> = of
        .iter()
        .flat_map(|r| r.last_polar_errors_m.iter().copied())
        .collect();
    let k = polar.len().max(1) as f64;
    let sum = |f: &dyn Fn(&[f64; 2]) -> f64| polar.iter().map(f).sum::<f64>() / k;
    let split = |f: &dyn Fn(&SeedResult) -> Option<evaluate::RangeSplit>| {
        let parts: Vec<evaluate::RangeSplit> = of.iter().filter_map(|r| f(r)).collect();
        (!parts.is_empty()).then(|| RangeCount {
            targets: parts.iter().map(|p| p.targets).sum(),
            successes: parts.iter().map(|p| p.successes).sum(),
        })
    };
    MethodSummary {
        mean_success_rate: mean,
        successes: count.successes,
        targets: count.targets,
        ci95: count.ci95,
        target_hits: of
            .iter()
            .flat_map(|r| r.target_hits.iter().copied())
            .collect(),
        landing_errors: ErrorSummary::of(&pooled),
        mean_error_m: err,
        median_error_m: evaluate::median(&pooled),
        radial_error_mean_m: (!polar.is_empty()).then(|| sum(&|p| p[0])),
        radial_error_rms_m: (!polar.is_empty()).then(|| sum(&|p| p[0] * p[0]).sqrt()),
        lateral_error_rms_m: (!polar.is_empty()).then(|| sum(&|p| p[1] * p[1]).sqrt()),
        candidates_drawn: of.iter().map(|r| r.candidates_drawn).sum(),
        candidates_refused: of.iter().map(|r| r.candidates_refused).sum(),
        inside_range: split(&|r| r.inside_range),
        outside_range: split(&|r| r.outside_range),
        per_seed: of
            .iter()
            .map(|r| SeedSummary {
                seed: r.seed,
                trial_set: r.trial_set.clone(),
                successes: r.successes,
                targets: r.targets,
                success_rate: r.success_rate,
                ci95: r.ci95,
                executed: r.executed,
                second_attempts: r.second_attempts,
                no_throw: r.no_throw.len(),
            })
            .collect(),
        model: None,
    }
}

/// The seeds Table I evaluates: the preset's seeds, then those of its seed sets.
fn table1_seeds(p: &ReproducePreset) -> Vec<u64> {
    let mut seeds = p.seeds.clone();
    for &s in p.seed_sets.iter().flatten() {
        if !seeds.contains(&s) {
            seeds.push(s);
        }
    }
    seeds
}

/// Table I's rows from the results of `seeds` only.
fn table1_methods(results: &[SeedResult], paper: &[SeedResult], seeds: &[u64]) -> Table1Methods {
    let of = |r: &[SeedResult]| -> Vec<SeedResult> {
        r.iter()
            .filter(|x| seeds.contains(&x.seed))
            .cloned()
            .collect()
    };
    let (results, paper) = (of(results), of(paper));
    Table1Methods {
        planning: method_summary(&results, Method::Planning),
        planning2: method_summary(&results, Method::Planning2),
        residual: method_summary(&results, Method::Residual),
        dammp: method_summary(&results, Method::Dammp),
        dammp_paper: method_summary(&paper, Method::Dammp),
    }
}

/// Table I on both backends; `previous` is the report's earlier Table I, whose
/// `reality` calibration figures are kept when they were measured the same way.
fn table1(ctx: &mut Ctx, previous: Option<&Table1>) -> Result<Table1, AppError> {
    let p = ctx.preset;
    let seeds = table1_seeds(p);
    let mut out = Table1::default();
    for backend in [Backend::Sim, Backend::Reality] {
        let model = stages::policy(ctx, backend)?;
        // Every evaluation of Table I: the same seeds, targets and range.
        let run = |ctx: &mut Ctx, methods: &[Method], tag: Option<&str>, paper_generator| {
            stages::evaluate(
                ctx,
                &Evaluation {
                    model: &model,
                    backend,
                    methods,
                    targets: p.targets,
                    seeds: &seeds,
                    r: dammp_shared::vocab::EVALUATION_RANGE_M,
                    tag,
                    paper_generator,
                },
            )
        };
        let mut results = run(
            ctx,
            &[Method::Planning, Method::Planning2, Method::Residual],
            None,
            false,
        )?;
        results.extend(run(ctx, &[Method::Dammp], Some(DAMMP_TAG), false)?);
        let paper = run(ctx, &[Method::Dammp], Some(PAPER_GENERATOR_TAG), true)?;
        let row = Table1Backend {
            trials: p.trials(&ctx.label(backend.name())),
            model,
            drag: dammp_shared::vocab::Drag::EXECUTED,
            targets_per_seed: p.targets,
            seeds: p.seeds.clone(),
            methods: table1_methods(&results, &paper, &p.seeds),
            calibration: None,
            seed_sets: p
                .seed_sets
                .iter()
                .map(|set| Table1SeedSet {
                    seeds: set.clone(),
                    methods: table1_methods(&results, &paper, set),
                })
                .collect(),
        };
        match backend {
            Backend::Reality => out.reality = row,
            _ => out.sim = row,
        }
    }
    let config = dammp_core::reality_calibration::SpreadConfig::default();
    let kept = previous
        .and_then(|t| t.reality.calibration.clone())
        .filter(|c| calibration_matches(c, ctx.reality_version, &config));
    out.reality.calibration = Some(match kept {
        Some(c) => c,
        None => reality_calibration(ctx.reality_version, config)?,
    });
    Ok(out)
}

/// Whether stored calibration figures were measured on this `reality` version with
/// `config`.
fn calibration_matches(
    c: &RealityCalibration,
    version: u32,
    config: &dammp_core::reality_calibration::SpreadConfig,
) -> bool {
    c.version == version
        && c.r_m == config.r_m
        && c.plans == config.total_plans()
        && c.repeats == config.repeats
        && c.plan_seeds == config.seeds
        && c.ranges == dammp_core::reality_calibration::RANGES
}

/// The `reality` stand-in's calibration figures (`dammp calibrate-reality`'s spreads:
/// deterministic, about a minute, kept in the report rather than stored as a step).
fn reality_calibration(
    version: u32,
    config: dammp_core::reality_calibration::SpreadConfig,
) -> Result<RealityCalibration, AppError> {
    let parts = dammp_app::PlannerParts::load()?;
    let setup = &parts.setup;
    let planner = parts.default_planner()?;
    let reality =
        dammp_core::simulation::RealityBackend::load(parts.sim.clone(), &setup.assets_dir)
            .map_err(|e| AppError::from_source(ErrorKind::Config, e))?;
    let s = dammp_core::reality_calibration::spreads(setup, &planner, &reality, config, &mut || {})
        .map_err(|e| AppError::new(ErrorKind::Execution, e))?;
    Ok(RealityCalibration {
        version,
        bias_m: s.bias_m,
        plan_spread_m: s.plan_spread_m,
        repeat_spread_m: s.repeat_spread_m,
        r_m: s.config.r_m,
        plans: s.config.total_plans(),
        repeats: s.config.repeats,
        plan_seeds: s.config.seeds.clone(),
        ranges: dammp_core::reality_calibration::RANGES,
    })
}

fn ae_row(ctx: &mut Ctx, rows: usize, layout: Parameterization) -> Result<AeRow, AppError> {
    let model = stages::autoencoder(ctx, rows, layout)?;
    let m = stages::eval_ae(ctx, &model)?;
    let store = ctx.store()?;
    let rec = store.model(&model).map_err(AppError::from)?;
    let metrics = rec.as_ref().and_then(|r| r.metrics.clone());
    let spec = ctx.preset.ae_spec(rows).cloned();
    Ok(AeRow {
        rows,
        model,
        dataset: ctx.preset.dataset(),
        heldout: ctx.preset.heldout(),
        parameterization: layout.name().to_string(),
        hidden: spec.as_ref().map(|s| s.hidden.clone()),
        latent_dim: spec.as_ref().map(|s| s.latent_dim),
        rmse_normalized: m.rmse_normalized,
        lre_percent: m.lre_percent,
        mssd_reconstructed: m.mssd_reconstructed,
        mssd_dataset: m.mssd_dataset,
        mssd_reconstructed_per_throw: Some(m.mssd_reconstructed_per_throw),
        epochs: metrics.as_ref().map(|m| m.epochs),
        best_epoch: metrics.as_ref().map(|m| m.best_epoch),
        training_seconds: metrics.as_ref().map(|m| m.seconds_this_run),
    })
}

/// A Table II / III row left out by `--max-train-rows`.
fn not_run(rows: usize) -> NotRun {
    NotRun {
        rows,
        status: "not run (over --max-train-rows)".into(),
    }
}

fn table2(ctx: &mut Ctx) -> Result<Vec<Table2Row>, AppError> {
    let sizes: Vec<usize> = ctx.preset.table2.iter().map(|a| a.rows).collect();
    let mut rows = Vec::new();
    for n in sizes {
        if !ctx.preset.trains(n) {
            rows.push(Table2Row::NotRun(not_run(n)));
            continue;
        }
        let mut row = ae_row(ctx, n, Parameterization::Vmp)?;
        // Table III reads the per-throw figures; Table II does not keep them.
        row.mssd_reconstructed_per_throw = None;
        rows.push(Table2Row::Trained(Box::new(row)));
    }
    Ok(rows)
}

fn table3(ctx: &mut Ctx) -> Result<Vec<Table3Row>, AppError> {
    let sizes = ctx.preset.table3_rows.clone();
    let mut rows = Vec::new();
    for n in sizes {
        if !ctx.preset.trains(n) {
            rows.push(Table3Row::NotRun(not_run(n)));
            continue;
        }
        let rbf = ae_row(ctx, n, Parameterization::Vmp)?;
        let wp = ae_row(ctx, n, Parameterization::Waypoints)?;
        rows.push(Table3Row::Compared(Table3Compared {
            rows: n,
            rbf_smoother_throws: smoother_throws(&rbf, &wp),
            rbf_model: rbf.model,
            waypoint_model: wp.model,
            rbf_mssd: rbf.mssd_reconstructed,
            waypoint_mssd: wp.mssd_reconstructed,
            heldout_rbf_mssd: rbf.mssd_dataset,
            heldout_waypoint_mssd: wp.mssd_dataset,
            rbf_rmse_normalized: rbf.rmse_normalized,
            waypoint_rmse_normalized: wp.rmse_normalized,
        }));
    }
    Ok(rows)
}

/// Held-out throws whose RBF reconstruction is smoother than the waypoint one, of
/// those both layouts measured (none without per-throw figures).
fn smoother_throws(rbf: &AeRow, wp: &AeRow) -> Option<Smoother> {
    let each = |r: &AeRow| r.mssd_reconstructed_per_throw.clone().unwrap_or_default();
    let (a, b) = (each(rbf), each(wp));
    if a.is_empty() || a.len() != b.len() {
        return None;
    }
    let smoother = a.iter().zip(&b).filter(|(x, y)| x < y).count();
    Some(Smoother {
        smoother,
        throws: a.len(),
    })
}

fn scatter(ctx: &mut Ctx) -> Result<Scatter, AppError> {
    let p = ctx.preset;
    let setup = dammp_core::config::Setup::load_default()?;
    let mut each = Vec::new();
    for backend in [Backend::Sim, Backend::Reality] {
        let model = p.policy_model(&ctx.label(backend.name()));
        let results = stages::evaluate(
            ctx,
            &Evaluation {
                model: &model,
                backend,
                methods: &[Method::Planning],
                targets: p.scatter_throws,
                seeds: &[1],
                r: (1.8, 1.8),
                tag: Some("scatter"),
                paper_generator: false,
            },
        )?;
        let set = &results[0].trial_set;
        let trials = ctx
            .store()?
            .trials(set)
            .map_err(AppError::from)?
            .unwrap_or_default();
        let pts: Vec<[f64; 2]> = trials.iter().map(|t| t.landing).collect();
        let k = pts.len().max(1) as f64;
        let mean = [
            pts.iter().map(|p| p[0]).sum::<f64>() / k,
            pts.iter().map(|p| p[1]).sum::<f64>() / k,
        ];
        let spread = (pts
            .iter()
            .map(|p| (p[0] - mean[0]).powi(2) + (p[1] - mean[1]).powi(2))
            .sum::<f64>()
            / k)
            .sqrt();
        let successes = trials.iter().filter(|t| t.success).count();
        each.push(ScatterBackend {
            trial_set: set.clone(),
            landings: pts,
            mean,
            bias_m: mean[0].hypot(mean[1]) - 1.8,
            spread_m: spread,
            successes,
            success: Rate::new(successes, trials.len()),
        });
    }
    let reality = each.pop().expect("two backends");
    let sim = each.pop().expect("two backends");
    Ok(Scatter {
        success_radius_m: setup.scene.success_radius_m(),
        r: 1.8,
        sim,
        reality,
    })
}

fn generalization(ctx: &mut Ctx) -> Result<Generalization, AppError> {
    let p = ctx.preset;
    let mut distances = Vec::new();
    for r in GENERALIZATION_R {
        let mut at = GeneralizationAt {
            r,
            ..Default::default()
        };
        let tag = format!("r{r}.{DAMMP_TAG}");
        for backend in [Backend::Sim, Backend::Reality] {
            let model = stages::policy(ctx, backend)?;
            let results = stages::evaluate(
                ctx,
                &Evaluation {
                    model: &model,
                    backend,
                    methods: &[Method::Dammp],
                    targets: p.generalization_targets,
                    seeds: &p.seeds,
                    r: (r, r),
                    tag: Some(&tag),
                    paper_generator: false,
                },
            )?;
            let s = MethodSummary {
                model: Some(model),
                ..method_summary(&results, Method::Dammp)
            };
            match backend {
                Backend::Reality => at.reality = s,
                _ => at.sim = s,
            }
        }
        distances.push(at);
    }
    // The first distance also at the top level, where earlier results kept it.
    Ok(Generalization {
        first: distances[0].clone(),
        distances,
    })
}

/// What the preset's numbers mean beside the paper's, said in the report.
fn notes(p: &ReproducePreset) -> Vec<String> {
    let mut n = vec![
        "Success: the ring crosses the peg-top plane within the success radius of the target. \
         The `reality` backend is `sim` with hidden gaps, each a physical mechanism (joint \
         drives with delay, limited bandwidth, saturation, Stribeck friction, a compliant gear \
         with backlash and the elbow's command filter; a gripper latency that grows with the \
         ring's load; quadratic drag and wind; landings measured by the camera step in rendered \
         frames from a camera whose calibrated pose is 5 cm off), mostly functions of the \
         motion; it stands in for the physical arm and is calibrated with motion-planning \
         throws only (see its figures under Table I)."
            .to_string(),
        "Table II / III held-out throws are planned with another seed; the autoencoders never \
         saw them. The DA-MMP flows use a copy of one autoencoder per backend."
            .to_string(),
        "DA-MMP samples its flow with 20 midpoint steps (step 0.05), guidance weight 1 and \
         initial-noise scale 0.5 by default. On the quick pipeline's flow (`sim`, 3 seeds x 30 \
         targets within +-20 degrees) 1000, 100, 50, 20 and 10 steps all hit 90/90 targets with \
         median landing errors of 0.6-0.8 cm, so the default takes 20; the paper's step 0.001 \
         stays selectable (`--step-size 0.001`). The row `DA-MMP, the paper's generator` \
         samples with the paper's step and executes the first safe sample."
            .to_string(),
    ];
    if p.name == "quick" {
        n.push(format!(
            "The quick preset is a smoke run: it checks that every part runs end to end in about \
             a minute, with {} targets on {} seed(s) per method and backend. Its rates carry \
             intervals tens of points wide and a claim reads \"not decided\" unless its test \
             decides at this size; the `paper` preset is the one whose figures say something.",
            p.targets,
            p.seeds.len()
        ));
    }
    if p.ae_schedule == Preset::Paper {
        n.push(
            "Autoencoders train with the paper's schedule (Adam 1e-4, weight decay 1e-5, batch \
             256, up to 30 000 epochs); early stopping waits 300 epochs without a better \
             held-out loss and halves the rate after 100 (the paper gives no patience)."
                .to_string(),
        );
    }
    if p.flow_schedule == Preset::Paper {
        n.push(
            "The DA-MMP flows are the paper's network and schedule ([256, 512, 1024, 1024, 512, \
             256] Swish, Adam 3e-4, weight decay 1e-6, batch 450, 20 000 epochs) with its weights \
             started variance-preserving instead of PyTorch's default, under which the six Swish \
             layers carry the signal at a standard deviation near 0.01 and the flow ends \
             undertrained (on 60 `sim` trials: loss 0.64 against 0.22, the paper's generator 1 \
             against 22 of 30 targets)."
                .to_string(),
        );
    }
    if let Some(e) = p.flow_epochs {
        n.push(format!(
            "Flows train {e} epochs, not the `{}` schedule's budget.",
            p.flow_schedule.name()
        ));
    }
    if let Some(m) = p.max_train_rows {
        n.push(format!(
            "Autoencoders on more than {m} throws are not run here (`--max-train-rows`); \
             rerunning without the limit adds them."
        ));
    }
    n
}

/// The results in a `results.json`, read leniently (a part that no longer reads is
/// left out, see [`ReproduceResults::from_value_lenient`]).
fn read_results(path: &Path) -> Result<ReproduceResults, AppError> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        AppError::new(
            ErrorKind::NotFound,
            format!(
                "{}: {e} (a report is rendered from the results of an earlier run)",
                path.display()
            ),
        )
    })?;
    let value: Value = serde_json::from_str(&text)
        .map_err(|e| AppError::invalid(format!("{}: not a results file: {e}", path.display())))?;
    Ok(ReproduceResults::from_value_lenient(&value))
}

/// Rewrites `report.md` and the figures in `out` from the `results.json` there, with
/// this build's report layout, computing nothing (no data directory is read). The
/// ablation's Fig. 7, drawn from stored samples, is left as it is.
pub fn render(preset: &ReproducePreset, out: &Path) -> Result<ReproduceResults, AppError> {
    let results_path = out.join("results.json");
    let mut results = read_results(&results_path)?;
    if results.preset != preset.name {
        return Err(AppError::invalid(format!(
            "{} holds the results of preset `{}`, not `{}`",
            results_path.display(),
            results.preset,
            preset.name
        )));
    }
    report::write(out, &results)?;
    results.computed_steps = Some(0);
    Ok(results)
}

/// Runs the parts and writes the report into `out`; returns the results object.
pub fn run(
    data: &DataHome,
    as_json: bool,
    preset: &ReproducePreset,
    parts: &[Part],
    out: &Path,
    command: &str,
) -> Result<ReproduceResults, AppError> {
    std::fs::create_dir_all(out)
        .map_err(|e| AppError::new(ErrorKind::Io, format!("{}: {e}", out.display())))?;
    let results_path = out.join("results.json");
    // The parts an earlier run computed (an older report's unknown keys, such as a
    // local data directory, are dropped: the report names no local paths).
    let mut results = read_results(&results_path)
        .ok()
        .filter(|r| r.preset == preset.name)
        .unwrap_or_default();
    results.preset = preset.name.clone();
    results.settings = Some(preset.clone());
    results.command = command.to_string();
    results.hardware = Some(hardware());
    results.computed_steps = None;
    results.notes = notes(preset);
    let setup = dammp_core::config::Setup::load_default()?;
    let reality_version = dammp_core::simulation::RealityBackend::config_version(&setup.assets_dir)
        .map_err(|e| AppError::from_source(ErrorKind::Config, e))?;
    results.reality_version = Some(reality_version);
    let mut ctx = Ctx {
        data,
        stores: dammp_store::StorePool::new(data),
        json: as_json,
        preset,
        computed: 0,
        reality_version,
    };
    let mut figure_paths = None;
    for &part in parts {
        let before = ctx.computed;
        let start = Instant::now();
        match part {
            Part::Table1 => results.table1 = Some(table1(&mut ctx, results.table1.as_ref())?),
            Part::Table2 => results.table2 = Some(table2(&mut ctx)?),
            Part::Table3 => results.table3 = Some(table3(&mut ctx)?),
            Part::Scatter => results.scatter = Some(scatter(&mut ctx)?),
            Part::Generalization => results.generalization = Some(generalization(&mut ctx)?),
            Part::Efficiency => results.efficiency = Some(efficiency::run(&mut ctx)?),
            Part::Adaptation => results.adaptation = Some(adaptation::run(&mut ctx)?),
            Part::Ablation => {
                let model = stages::policy(&mut ctx, Backend::Sim)?;
                let (v, paths) = ablation::run(&mut ctx, &model, &preset.trials("sim"), 10)?;
                figure_paths = Some(paths);
                results.ablation = Some(v);
            }
        }
        if part == Part::Table2 || part == Part::Table3 {
            results.heldout_rows = Some(preset.heldout_n);
        }
        let key = part.name();
        if ctx.computed > before || !results.parts.contains_key(key) {
            results.parts.insert(
                key.to_string(),
                PartRun {
                    computed_at: utc_now(),
                    seconds: start.elapsed().as_secs_f64(),
                },
            );
        }
        // Every finished part is on disk before the next starts.
        std::fs::write(
            &results_path,
            serde_json::to_string_pretty(&results).expect("plain data"),
        )
        .map_err(|e| AppError::new(ErrorKind::Io, format!("{}: {e}", results_path.display())))?;
    }
    if let Some(paths) = &figure_paths {
        let (lo, hi) = setup.robot.position_limits();
        report::fig7(out, paths, [1, 2], (lo, hi, setup.robot.velocity_limits()))?;
    }
    report::write(out, &results)?;
    results.computed_steps = Some(ctx.computed);
    Ok(results)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The committed report (`docs/results/paper`) is what this build writes from its
    /// `results.json`: a change to the report's layout comes with the report rendered
    /// again (`dammp reproduce --preset paper --out docs/results/paper --render-only`).
    #[test]
    fn the_committed_report_is_what_its_results_render_to() {
        let committed = Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/results/paper");
        let dir = tempfile::tempdir().unwrap();
        std::fs::copy(
            committed.join("results.json"),
            dir.path().join("results.json"),
        )
        .unwrap();
        let preset = ReproducePreset::by_name(Preset::Paper);
        let results = render(&preset, dir.path()).unwrap();
        assert_eq!(results.computed_steps, Some(0));
        let ours = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
        let theirs = std::fs::read_to_string(committed.join("report.md")).unwrap();
        if ours != theirs {
            let line = ours
                .lines()
                .zip(theirs.lines())
                .position(|(a, b)| a != b)
                .unwrap_or(ours.lines().count().min(theirs.lines().count()));
            panic!(
                "docs/results/paper/report.md differs from its rendering at line {}:\n  rendered:  {:?}\n  committed: {:?}",
                line + 1,
                ours.lines().nth(line),
                theirs.lines().nth(line)
            );
        }
        // The wrong preset's results are refused, and nothing is written.
        let quick = ReproducePreset::by_name(Preset::Quick);
        let other = tempfile::tempdir().unwrap();
        std::fs::copy(
            committed.join("results.json"),
            other.path().join("results.json"),
        )
        .unwrap();
        let err = render(&quick, other.path()).unwrap_err();
        assert!(err.to_string().contains("`paper`"), "{err}");
        assert!(!other.path().join("report.md").exists());
        // No results: a clear error.
        let empty = tempfile::tempdir().unwrap();
        assert!(render(&preset, empty.path()).is_err());
    }
}
