//! Learning from throws (not in the paper): each backend's DA-MMP model throws at
//! random targets over the whole planned range (1.0-2.5 m), learns from those throws
//! (`dammp adapt` on a copy of the model), and is measured again where the
//! generalization study and Table I measured it: at 1.2 m and 2.3 m, and in the band.

use std::fmt::Write as _;

use dammp_shared::reproduce::{Adaptation, AdaptationBackend, AdaptationRow};

use super::stages::{self, Ctx, Evaluation};
use super::{method_summary, DAMMP_TAG, GENERALIZATION_R};
use dammp_app::adaptation::{adapt, adapted_set_name, AdaptRequest};
use dammp_app::models::model_dir;
use dammp_app::{AppError, ErrorKind};
use dammp_shared::vocab::{Backend, Method, EVALUATION_RANGE_M, PLAN_RANGE_M};
use dammp_store::FlowRecord;

/// Seed of the targets the model learns from (apart from every evaluation seed).
pub const ADAPTATION_SEED: u64 = 7;

/// Makes `dst` a copy of the model `src` with its ready flow (records and weights).
fn copy_with_flow(ctx: &mut Ctx, src: &str, dst: &str) -> Result<(), AppError> {
    // A copy older than its source is discarded (with its flow) first.
    stages::copy_autoencoder(ctx, src, dst)?;
    let store = ctx.store()?;
    if store
        .flow(dst)
        .map_err(AppError::from)?
        .is_some_and(|f| f.status == "ready")
    {
        return Ok(());
    }
    let flow = store
        .flow(src)
        .map_err(AppError::from)?
        .filter(|f| f.status == "ready")
        .ok_or_else(|| AppError::invalid(format!("model `{src}` has no trained flow")))?;
    ctx.step(&format!("copy the flow of {src} to {dst}"));
    let file = "flow.safetensors";
    let from = model_dir(ctx.data, src).join(file);
    std::fs::copy(&from, model_dir(ctx.data, dst).join(file))
        .map_err(|e| AppError::new(ErrorKind::Io, format!("{}: {e}", from.display())))?;
    store
        .create_or_resume_flow(&FlowRecord {
            model: dst.into(),
            trials: flow.trials.clone(),
            seed: flow.seed,
            config: flow.config.clone(),
            normalization: flow.normalization.clone(),
            metrics: None,
            status: String::new(),
        })
        .map_err(AppError::from)?;
    store
        .finish_flow(dst, &flow.metrics.unwrap_or_default())
        .map_err(AppError::from)?;
    Ok(())
}

/// Targets DA-MMP is measured on before and after (the same seeds as Table I).
struct Targets {
    label: String,
    r: (f64, f64),
    n: usize,
    tag: String,
}

/// One backend: the model's throws, what it learned, and DA-MMP before and after.
fn backend_part(ctx: &mut Ctx, backend: Backend) -> Result<AdaptationBackend, AppError> {
    let p = ctx.preset;
    let model = stages::policy(ctx, backend)?;
    let adapted = format!("{model}-adapted");
    copy_with_flow(ctx, &model, &adapted)?;
    let throws = stages::evaluate(
        ctx,
        &Evaluation {
            model: &model,
            backend,
            methods: &[Method::Dammp],
            targets: p.adaptation_throws,
            seeds: &[ADAPTATION_SEED],
            r: PLAN_RANGE_M,
            tag: Some(&format!("adapt-src.{DAMMP_TAG}")),
            paper_generator: false,
        },
    )?;
    let source = throws[0].trial_set.clone();
    let learned = ctx
        .store()?
        .flow(&adapted)
        .map_err(AppError::from)?
        .is_some_and(|f| {
            f.trials == adapted_set_name(&adapted)
                && f.metrics
                    .as_ref()
                    .is_some_and(|m| m.adaptation.as_ref().is_none_or(|a| a.pending.is_none()))
        });
    if !learned {
        ctx.step(&format!("adapt {adapted} to the throws of {source}"));
    }
    let done = adapt(
        ctx.data,
        ctx.progress(),
        &AdaptRequest {
            model: adapted.clone(),
            trials: Some(source.clone()),
            throws: Vec::new(),
            epochs: None,
            no_fine_tune: false,
            stop_after: None,
        },
    )?;
    // Where DA-MMP was measured before: the generalization distances and the band.
    let mut rows = Vec::new();
    let mut points: Vec<Targets> = GENERALIZATION_R
        .iter()
        .map(|&r| Targets {
            label: format!("{r} m"),
            r: (r, r),
            n: p.generalization_targets,
            tag: format!("r{r}.{DAMMP_TAG}"),
        })
        .collect();
    points.push(Targets {
        label: format!("{:.1}-{:.1} m", EVALUATION_RANGE_M.0, EVALUATION_RANGE_M.1),
        r: EVALUATION_RANGE_M,
        n: p.targets,
        tag: DAMMP_TAG.to_string(),
    });
    for t in points {
        let mut row = AdaptationRow {
            targets: t.label.clone(),
            ..Default::default()
        };
        for (after, m) in [(false, &model), (true, &adapted)] {
            let results = stages::evaluate(
                ctx,
                &Evaluation {
                    model: m,
                    backend,
                    methods: &[Method::Dammp],
                    targets: t.n,
                    seeds: &p.seeds,
                    r: t.r,
                    tag: Some(&t.tag),
                    paper_generator: false,
                },
            )?;
            let summary = method_summary(&results, Method::Dammp);
            if after {
                row.after = summary;
            } else {
                row.before = summary;
            }
        }
        rows.push(row);
    }
    Ok(AdaptationBackend {
        model,
        adapted_model: adapted,
        throws: source,
        throws_hit: throws[0].successes,
        throws_made: throws[0].targets,
        trials: done.trials,
        trial_set: done.trial_set,
        landing_range_m: [done.landing_range_m.0, done.landing_range_m.1],
        landing_model: done.landing_model,
        rows,
    })
}

/// The study on both backends (`reproduce --only adaptation`).
pub fn run(ctx: &mut Ctx) -> Result<Adaptation, AppError> {
    Ok(Adaptation {
        throws: ctx.preset.adaptation_throws,
        seed: ADAPTATION_SEED,
        r: [PLAN_RANGE_M.0, PLAN_RANGE_M.1],
        sim: backend_part(ctx, Backend::Sim)?,
        reality: backend_part(ctx, Backend::Reality)?,
    })
}

/// The report's section.
pub fn report(md: &mut String, a: &Adaptation) {
    let _ = writeln!(
        md,
        "## Learning from throws: DA-MMP before and after {} of its own throws\n\n\
         Each backend's DA-MMP model throws at {} random targets in {}-{} m (seed {}); a copy \
         of the model learns from them (`dammp adapt`: they join its flow's trials, the landing \
         model refits, the flow fine-tunes on old and new trials), and is measured again on the \
         generalization study's and Table I's targets.\n\n\
         | targets | backend | before | after | trials after |\n|---|---|---|---|---|",
        a.throws,
        a.throws,
        js(&a.r[0]),
        js(&a.r[1]),
        a.seed
    );
    for (b, e) in [("sim", &a.sim), ("reality", &a.reality)] {
        for row in &e.rows {
            let _ = writeln!(
                md,
                "| {} | {b} | {} | {} | {} |",
                row.targets,
                super::cells::rate_cell(&row.before),
                super::cells::rate_cell(&row.after),
                e.trials
            );
        }
    }
    md.push('\n');
}

/// A value as JSON writes it (`1.0`, `[1,2]`).
fn js<T: serde::Serialize>(v: &T) -> String {
    serde_json::to_string(v).unwrap_or_default()
}
