//! The steps of a reproduction, each of which does only what the data directory does
//! not hold yet: datasets, autoencoders, per-backend flows, evaluations. They call the
//! same code as the `plan`, `train-ae`, `collect`, `train-fm`, `evaluate` and
//! `eval-ae` commands, so every intermediate result is stored (and resumable) exactly
//! as those commands store it.
//!
//! A stored model is reused only while it is what the code would make now: an
//! autoencoder whose stored settings differ from the ones `train-ae` would train with,
//! a copy older than the autoencoder it copies, or a flow whose settings differ from
//! `train-fm`'s, is discarded and made again (with the evaluations of its DA-MMP
//! throws), so a report always comes from the code that made it.

use dammp_app::collection::{collect, CollectRequest};
use dammp_app::dataset::{plan, PlanRequest};
use dammp_app::evaluation::{self, EvaluateRequest, SeedResult};
use dammp_app::models::GeneratorOptions;
use dammp_app::reconstruction::{eval_ae as reconstruct, EvalAeRequest, Reconstruction};
use dammp_app::settings::{AeSettings, FlowSettings};
use dammp_app::shard::Shard;
use dammp_app::training::{
    ae_settings, flow_settings, train_ae, train_fm, TrainAeRequest, TrainFmRequest,
};
use dammp_app::{AppError, ErrorKind, Progress};
use dammp_learn::{Parameterization, SamplerConfig};
use dammp_shared::reproduce::ReproducePreset;
use dammp_shared::vocab::{Backend, Drag, Method, EVALUATION_RANGE_M};
use dammp_store::prelude::*;
use dammp_store::{DataHome, ModelRecord, PooledStore, StoreError, StorePool};

/// Where a reproduction runs and how it reports.
pub struct Ctx<'a> {
    pub data: &'a DataHome,
    /// Its open databases, reused between steps.
    pub stores: StorePool,
    pub json: bool,
    pub preset: &'a ReproducePreset,
    /// Steps that computed something (a rerun with nothing new reports 0).
    pub computed: usize,
    /// Version of the `reality` stand-in's config.
    pub reality_version: u32,
}

impl Ctx<'_> {
    /// How a backend's models and trial sets are named: `sim`, `reality-vN`.
    pub fn label(&self, backend: &str) -> String {
        match backend {
            "reality" => format!("reality-v{}", self.reality_version),
            other => other.to_string(),
        }
    }

    /// How the steps report.
    pub fn progress(&self) -> Progress {
        Progress::for_json(self.json)
    }

    /// Announces a step that computes something.
    pub fn step(&mut self, what: &str) {
        self.computed += 1;
        self.progress().stage("reproduce", what);
    }

    pub fn store(&self) -> Result<PooledStore, AppError> {
        self.stores.get().map_err(AppError::from)
    }
}

/// Makes the preset's dataset hold throws 0..n (planning what is missing).
pub fn dataset(ctx: &mut Ctx, name: &str, n: usize, seed: u64) -> Result<(), AppError> {
    let missing = {
        let store = ctx.store()?;
        match store.stored_indices(name) {
            Ok(done) => (0..n).filter(|i| !done.contains(i)).count(),
            Err(StoreError::UnknownDataset(_)) => n,
            Err(e) => return Err(e.into()),
        }
    };
    if missing == 0 {
        return Ok(());
    }
    ctx.step(&format!(
        "plan dataset {name}: {missing} of {n} throws missing"
    ));
    plan(ctx.data, ctx.progress(), &dataset_request(name, n, seed))?;
    Ok(())
}

/// How a reproduction plans its datasets: throws 0..n of `name` with `seed`, targets
/// in 1.0-2.5 m on the x axis.
pub fn dataset_request(name: &str, n: usize, seed: u64) -> PlanRequest {
    PlanRequest {
        dataset: name.into(),
        n,
        seed,
        r_min: 1.0,
        r_max: 2.5,
        angle: 0.0,
        no_stability_filter: false,
        batch: 32,
        shard: Shard::WHOLE,
    }
}

/// The datasets the parts plan, at their largest: the preset's dataset up to the
/// biggest autoencoder they train (the DA-MMP one at least) and, for Tables II and
/// III, the held-out throws. Planning them is the part of a reproduction that splits
/// into independent shards.
pub fn datasets(p: &ReproducePreset, parts: &[crate::reproduce::Part]) -> Vec<PlanRequest> {
    use crate::reproduce::Part;
    let tables = parts
        .iter()
        .any(|&x| x == Part::Table2 || x == Part::Table3);
    let rows = p
        .table2
        .iter()
        .map(|a| a.rows)
        .filter(|&r| tables && p.trains(r))
        .chain([p.policy_rows])
        .max()
        .unwrap_or(p.policy_rows);
    let mut out = vec![dataset_request(&p.dataset(), rows, p.dataset_seed)];
    if tables {
        out.push(dataset_request(&p.heldout(), p.heldout_n, p.heldout_seed));
    }
    out
}

fn model_ready(store: &dyn Storage, name: &str) -> Result<bool, AppError> {
    Ok(store
        .model(name)
        .map_err(AppError::from)?
        .is_some_and(|m| m.status == "ready"))
}

/// Trains (or resumes) the autoencoder on the first `rows` throws; returns its name.
pub fn autoencoder(
    ctx: &mut Ctx,
    rows: usize,
    layout: Parameterization,
) -> Result<String, AppError> {
    let p = ctx.preset;
    let name = p.ae_model(rows, layout == Parameterization::Waypoints);
    let spec = p.ae_spec(rows).ok_or_else(|| {
        AppError::invalid(format!(
            "preset {} has no autoencoder of {rows} rows",
            p.name
        ))
    })?;
    let request = TrainAeRequest {
        dataset: p.dataset(),
        model: name.clone(),
        preset: p.ae_schedule,
        seed: p.model_seed,
        rows: Some(rows),
        max_epochs: None,
        lr: None,
        plain: false,
        hidden: Some(
            spec.hidden
                .iter()
                .map(|w| w.to_string())
                .collect::<Vec<_>>()
                .join(","),
        ),
        latent_dim: Some(spec.latent_dim),
        parameterization: layout,
        stop_after: None,
    };
    if let Some(rec) = ctx.store()?.model(&name).map_err(AppError::from)? {
        if !same_autoencoder(&rec, &request)? {
            ctx.step(&format!(
                "discard autoencoder {name}: it was trained with other settings"
            ));
            discard_model(ctx, &name)?;
        } else if rec.status == "ready" {
            return Ok(name);
        }
    }
    dataset(ctx, &p.dataset(), rows, p.dataset_seed)?;
    ctx.step(&format!(
        "train autoencoder {name} ({rows} throws, {} layout, hidden {:?}, d_z {})",
        layout.name(),
        spec.hidden,
        spec.latent_dim
    ));
    train_ae(ctx.data, ctx.progress(), &request)?;
    if !model_ready(&*ctx.store()?, &name)? {
        return Err(AppError::new(
            ErrorKind::Learning,
            format!("autoencoder {name} did not finish training"),
        ));
    }
    Ok(name)
}

/// Whether a stored model is the autoencoder `request` trains: same dataset, seed,
/// preset and settings (the row count is in its name). The stored settings are read as
/// settings, so a setting added since, stored without it, reads as its default.
fn same_autoencoder(rec: &ModelRecord, request: &TrainAeRequest) -> Result<bool, AppError> {
    let stored = serde_json::from_value::<AeSettings>(rec.config["settings"].clone()).ok();
    Ok(rec.dataset == request.dataset
        && rec.seed == request.seed
        && rec.config.get("preset") == Some(&serde_json::json!(request.preset))
        && stored == Some(ae_settings(request)?))
}

/// Deletes the trial sets of `model`'s DA-MMP evaluations (its planning baselines,
/// which do not depend on the model, stay).
fn discard_dammp_evaluations(store: &dyn Storage, model: &str) -> Result<(), AppError> {
    for set in store
        .trial_sets_with_prefix(&format!("{model}.eval."))
        .map_err(AppError::from)?
    {
        if set.contains(".dammp.") {
            store.delete_trial_set(&set).map_err(AppError::from)?;
        }
    }
    Ok(())
}

/// Deletes a model (its record, flow, loss curves and files) and the trial sets of its
/// DA-MMP evaluations, which it made.
fn discard_model(ctx: &Ctx, name: &str) -> Result<(), AppError> {
    let store = ctx.store()?;
    discard_dammp_evaluations(&*store, name)?;
    store.delete_model(name).map_err(AppError::from)?;
    let dir = dammp_app::models::model_dir(ctx.data, name);
    match std::fs::remove_dir_all(&dir) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(AppError::new(
            ErrorKind::Io,
            format!("{}: {e}", dir.display()),
        )),
    }
}

/// The held-out dataset.
pub fn heldout(ctx: &mut Ctx) -> Result<String, AppError> {
    let p = ctx.preset;
    dataset(ctx, &p.heldout(), p.heldout_n, p.heldout_seed)?;
    Ok(p.heldout())
}

/// Metrics of `model` on the held-out throws (`dammp eval-ae`'s JSON).
pub fn eval_ae(ctx: &mut Ctx, model: &str) -> Result<Reconstruction, AppError> {
    let heldout = heldout(ctx)?;
    let r = reconstruct(
        ctx.data,
        &EvalAeRequest {
            model: model.into(),
            dataset: heldout,
            rows: None,
        },
    )?;
    Ok(r)
}

/// The DA-MMP model of one backend: a copy of the policy autoencoder with a flow
/// trained on trials collected on that backend (drag on). Returns the model name.
pub fn policy(ctx: &mut Ctx, backend: Backend) -> Result<String, AppError> {
    let p = ctx.preset;
    let ae = autoencoder(ctx, p.policy_rows, Parameterization::Vmp)?;
    let model = p.policy_model(&ctx.label(backend.name()));
    let trials = p.trials(&ctx.label(backend.name()));
    collection(
        ctx,
        &CollectRequest {
            trials: trials.clone(),
            backend,
            drag: Drag::EXECUTED,
            n: p.collect_n,
            r_min: EVALUATION_RANGE_M.0,
            r_max: EVALUATION_RANGE_M.1,
            seed: p.collect_seed,
            shard: Shard::WHOLE,
        },
    )?;
    copy_autoencoder(ctx, &ae, &model)?;
    let store = ctx.store()?;
    let request = flow_request(ctx, &model, &trials, p.flow_schedule, p.model_seed);
    if !flow_current(ctx, &request)? {
        // Evaluations of a replaced flow are stale: start them over.
        discard_dammp_evaluations(&*store, &model)?;
        ctx.step(&format!("train the flow of {model} on {trials}"));
        train_fm(ctx.data, ctx.progress(), &request)?;
    }
    Ok(model)
}

/// Makes collection `request` hold its trials (collecting what is missing). A collection
/// stored with other settings than `collect` would store now (another planner, say) is
/// deleted and collected again, with every model whose flow learned from it or from a
/// subset of it (`NAME-nK`, the efficiency study's) and those subsets.
pub fn collection(ctx: &mut Ctx, request: &CollectRequest) -> Result<(), AppError> {
    let trials = &request.trials;
    if dammp_app::collection::changed(&*ctx.store()?, request)? {
        ctx.step(&format!(
            "discard {trials}: it was collected with other settings"
        ));
        let store = ctx.store()?;
        let mut sets = store
            .trial_sets_with_prefix(&format!("{trials}-n"))
            .map_err(AppError::from)?;
        sets.push(trials.clone());
        for model in store.model_names().map_err(AppError::from)? {
            let learned = store
                .flow(&model)
                .map_err(AppError::from)?
                .is_some_and(|f| sets.contains(&f.trials));
            if learned {
                discard_model(ctx, &model)?;
            }
        }
        for set in &sets {
            store.delete_trial_set(set).map_err(AppError::from)?;
        }
    }
    let stored = dammp_app::collection::done_indices(&*ctx.store()?, trials)?.len();
    if stored < request.n {
        ctx.step(&format!(
            "collect {trials}: {} {} trials with drag",
            request.n - stored,
            request.backend
        ));
        collect(ctx.data, ctx.progress(), request)?;
    }
    Ok(())
}

/// How a reproduction trains `model`'s flow on `trials`: a schedule's defaults (the
/// preset's `flow_epochs` when set).
pub fn flow_request(
    ctx: &Ctx,
    model: &str,
    trials: &str,
    schedule: dammp_shared::vocab::Preset,
    seed: u64,
) -> TrainFmRequest {
    TrainFmRequest {
        model: model.into(),
        trials: trials.into(),
        preset: schedule,
        seed,
        guidance: SamplerConfig::default().guidance_weight,
        step_size: SamplerConfig::default().step_size,
        noise_scale: SamplerConfig::default().noise_scale,
        max_epochs: ctx.preset.flow_epochs,
        stop_after: None,
        condition_scale: None,
        fill_batch: None,
        cosine_final: None,
        init: None,
    }
}

/// Whether the model of `request` has a finished flow trained on its trials with the
/// settings `train-fm` would train it with now.
pub fn flow_current(ctx: &Ctx, request: &TrainFmRequest) -> Result<bool, AppError> {
    let store = ctx.store()?;
    let Some(model) = store.model(&request.model).map_err(AppError::from)? else {
        return Ok(false);
    };
    let latent_dim = model.config["settings"]["autoencoder"]["latent_dim"]
        .as_u64()
        .ok_or_else(|| {
            AppError::new(
                ErrorKind::Storage,
                format!("model {} has no latent size", request.model),
            )
        })?;
    let want = flow_settings(request, latent_dim as usize)?;
    Ok(store
        .flow(&request.model)
        .map_err(AppError::from)?
        .is_some_and(|f| {
            f.status == "ready"
                && f.trials == request.trials
                && serde_json::from_value::<FlowSettings>(f.config["settings"].clone())
                    .is_ok_and(|stored| stored == want)
        }))
}

/// Trains (or resumes) `model`'s flow on `trials` as [`flow_request`] says.
pub fn train_flow(
    ctx: &mut Ctx,
    model: &str,
    trials: &str,
    schedule: dammp_shared::vocab::Preset,
    seed: u64,
) -> Result<(), AppError> {
    let request = flow_request(ctx, model, trials, schedule, seed);
    train_fm(ctx.data, ctx.progress(), &request)?;
    Ok(())
}

/// Makes `model` a copy of the trained autoencoder `ae` (its record and weights), once.
pub fn copy_autoencoder(ctx: &mut Ctx, ae: &str, model: &str) -> Result<(), AppError> {
    let store = ctx.store()?;
    if let Some(copy) = store.model(model).map_err(AppError::from)? {
        let source = store.model(ae).map_err(AppError::from)?.ok_or_else(|| {
            AppError::new(ErrorKind::NotFound, format!("no autoencoder {ae} to copy"))
        })?;
        // Timestamps are RFC 3339 UTC of one width: their text order is time order.
        let current = copy.config == source.config
            && copy.normalization == source.normalization
            && copy.created_at >= source.created_at;
        if current {
            return Ok(());
        }
        ctx.step(&format!(
            "discard {model}: the autoencoder {ae} it copied was trained again"
        ));
        discard_model(ctx, model)?;
    }
    ctx.step(&format!("copy autoencoder {ae} to {model}"));
    let src = dammp_app::models::model_dir(ctx.data, ae).join("autoencoder.safetensors");
    let dst_dir = dammp_app::models::model_dir(ctx.data, model);
    std::fs::create_dir_all(&dst_dir)
        .and_then(|_| std::fs::copy(&src, dst_dir.join("autoencoder.safetensors")))
        .map_err(|e| AppError::new(ErrorKind::Io, format!("{}: {e}", src.display())))?;
    store
        .copy_model(ae, model, &format!("models/{model}"))
        .map_err(AppError::from)?;
    Ok(())
}

/// One evaluation protocol run (resuming what is stored).
pub struct Evaluation<'a> {
    pub model: &'a str,
    pub backend: Backend,
    pub methods: &'a [Method],
    pub targets: usize,
    pub seeds: &'a [u64],
    pub r: (f64, f64),
    pub tag: Option<&'a str>,
    /// DA-MMP with the paper's generator (condition-azimuth turn, first safe sample)
    /// instead of the default one.
    pub paper_generator: bool,
}

/// Runs an evaluation; announces a step only when some trial set is incomplete or was
/// made with other settings than the code's now (another generator, say), which is
/// evaluated again from the start.
pub fn evaluate(ctx: &mut Ctx, e: &Evaluation) -> Result<Vec<SeedResult>, AppError> {
    let request = EvaluateRequest {
        model: e.model.into(),
        methods: e.methods.to_vec(),
        backend: e.backend,
        drag: Drag::EXECUTED,
        n: e.targets,
        seeds: e.seeds.to_vec(),
        r_min: e.r.0,
        r_max: e.r.1,
        angle_max: 0.0,
        max_samples: ctx.preset.max_samples,
        generator: GeneratorOptions {
            aim: if e.paper_generator {
                dammp_core::generator::Aim::Condition
            } else {
                dammp_core::generator::Aim::Release
            },
            selection: if e.paper_generator {
                dammp_core::generator::Selection::First
            } else {
                dammp_core::generator::Selection::Search
            },
            guidance: None,
            batches: dammp_core::generator::GeneratorConfig::default().max_batches,
            tolerance: dammp_core::generator::GeneratorConfig::default().tolerance_m,
            // The paper's generator samples with the paper's step.
            step_size: e.paper_generator.then_some(0.001),
            noise_scale: None,
        },
        tag: e.tag.map(str::to_string),
        shard: Shard::WHOLE,
        replace_changed: true,
    };
    let changed = evaluation::changed_sets(ctx.data, &request)?;
    let store = ctx.store()?;
    let mut incomplete = !changed.is_empty();
    for &m in e.methods {
        for &s in e.seeds {
            let set = evaluation::trial_set_name(e.model, e.tag, m, s);
            if !evaluation::is_complete(&*store, &set, e.targets, m)? {
                incomplete = true;
            }
        }
    }
    drop(store);
    if incomplete {
        ctx.step(&format!(
            "evaluate {} on {} ({} x {} targets{}{})",
            e.methods
                .iter()
                .map(|m| m.name())
                .collect::<Vec<_>>()
                .join(", "),
            e.backend,
            e.seeds.len(),
            e.targets,
            e.tag.map(|t| format!(", {t}")).unwrap_or_default(),
            if changed.is_empty() {
                String::new()
            } else {
                format!(
                    "; made again with the settings of now: {}",
                    changed.join(", ")
                )
            }
        ));
    }
    evaluation::evaluate(ctx.data, ctx.progress(), &request)
}
