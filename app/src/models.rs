//! Stored models as the services use them: where their files live, loading a ready
//! autoencoder, a policy (decoder + flow) and a generator (policy + landing model), and
//! the errors of learning code in the application's terms.

use std::path::{Path, PathBuf};

use super::settings::{AeSettings, FlowSettings};
use super::{AppError, ErrorKind};
use dammp_core::config::Setup;
use dammp_core::generator::{Aim, Generator, GeneratorConfig, Selection};
use dammp_core::landing_model::LandingModel;
use dammp_learn::{
    Autoencoder, LatentPolicy, LearningError, Normalizer, Parameterization, VelocityNet,
};
use dammp_store::prelude::*;
use dammp_store::ModelRecord;

/// A stored model whose weight file is missing or unreadable.
pub fn model_files_err(model: &str, e: LearningError) -> AppError {
    match e {
        LearningError::Io { .. } | LearningError::Checkpoint { .. } | LearningError::Tensor(_) => {
            AppError::new(
                ErrorKind::ModelDamaged,
                format!(
                    "model `{model}` cannot be loaded ({e}); train it again or restore its files"
                ),
            )
        }
        _ => learn_err(e),
    }
}

/// A learning error: a bad setting or architecture is the caller's, anything else the
/// training's.
pub fn learn_err(e: LearningError) -> AppError {
    match e {
        LearningError::Setting(_) | LearningError::Architecture(_) => {
            AppError::invalid(e.to_string())
        }
        _ => AppError::from_source(ErrorKind::Learning, e),
    }
}

/// The directory of a model's files in the data directory.
pub fn model_dir(data: &Path, model: &str) -> PathBuf {
    data.join("models").join(model)
}

/// Loads a ready model's autoencoder and normalizer.
pub fn load_autoencoder(
    data: &Path,
    store: &dyn Storage,
    model: &str,
) -> Result<(ModelRecord, Autoencoder, Normalizer), AppError> {
    let rec = store
        .model(model)
        .map_err(AppError::from)?
        .ok_or_else(|| AppError::new(ErrorKind::NotFound, format!("no model named `{model}`")))?;
    if rec.status != "ready" {
        return Err(AppError::invalid(format!(
            "model `{model}` has not finished training (rerun train-ae to resume)"
        )));
    }
    let settings: AeSettings = serde_json::from_value(rec.config["settings"].clone())
        .map_err(|e| AppError::new(ErrorKind::Store, format!("model `{model}` settings: {e}")))?;
    let norm: Normalizer = serde_json::from_value(rec.normalization.clone()).map_err(|e| {
        AppError::new(
            ErrorKind::Store,
            format!("model `{model}` normalization: {e}"),
        )
    })?;
    let ae = Autoencoder::load(
        &settings.autoencoder,
        &model_dir(data, model).join("autoencoder.safetensors"),
    )
    .map_err(|e| model_files_err(model, e))?;
    Ok((rec, ae, norm))
}

/// The vector layout a stored model learned.
pub fn model_parameterization(rec: &ModelRecord) -> Parameterization {
    serde_json::from_value::<AeSettings>(rec.config["settings"].clone())
        .map(|s| s.parameterization)
        .unwrap_or_default()
}

/// The first `rows` (default all) stored throws of a dataset as vectors of `layout`
/// (the stored VMP parameters, or waypoints sampled from their paths at the control
/// rate `rate_hz`). An unknown dataset is not found.
pub fn dataset_rows(
    store: &dyn Storage,
    dataset: &str,
    rows: Option<usize>,
    layout: Parameterization,
    rate_hz: f64,
) -> Result<Vec<Vec<f64>>, AppError> {
    let stored = store.dataset(dataset)?.stored;
    let params: Vec<Vec<f64>> = store
        .throws(dataset, 0, rows.unwrap_or(stored).min(stored))?
        .into_iter()
        .map(|t| t.params)
        .collect();
    layout.from_vmp_rows(&params, rate_hz).map_err(learn_err)
}

/// Refuses a model whose autoencoder does not decode VMP vectors (a waypoint model of
/// the smoothness ablation cannot drive throws).
pub fn require_vmp(rec: &ModelRecord) -> Result<(), AppError> {
    match model_parameterization(rec) {
        Parameterization::Vmp => Ok(()),
        p => Err(AppError::invalid(format!(
            "model `{}` learned {} vectors; flows and throws need a VMP model",
            rec.name,
            p.name()
        ))),
    }
}

/// A model's policy (autoencoder decoder + flow) ready for sampling.
pub fn load_policy(
    data: &Path,
    store: &dyn Storage,
    model: &str,
) -> Result<(LatentPolicy, FlowSettings), AppError> {
    let (rec, ae, p_norm) = load_autoencoder(data, store, model)?;
    require_vmp(&rec)?;
    let flow = store
        .flow(model)
        .map_err(AppError::from)?
        .filter(|f| f.status == "ready")
        .ok_or_else(|| {
            AppError::invalid(format!(
                "model `{model}` has no trained flow (run train-fm)"
            ))
        })?;
    let settings: FlowSettings = serde_json::from_value(flow.config["settings"].clone())
        .map_err(|e| AppError::from_source(ErrorKind::Store, e))?;
    let norm = |key: &str| -> Result<Normalizer, AppError> {
        serde_json::from_value(flow.normalization[key].clone())
            .map_err(|e| AppError::from_source(ErrorKind::Store, e))
    };
    let net = VelocityNet::new(&settings.flow, 0, candle_core::DType::F32).map_err(learn_err)?;
    net.params
        .load(&model_dir(data, model).join("flow.safetensors"))
        .map_err(|e| model_files_err(model, e))?;
    let policy = LatentPolicy::new(
        &ae,
        p_norm,
        &net,
        norm("latent")?,
        norm("landing")?,
        settings.sampler,
    )
    .map_err(learn_err)?;
    Ok((policy, settings))
}

/// A model's generator: its policy, the landing model fitted on the flow's trials, and
/// the choices `config`.
pub fn load_generator(
    data: &Path,
    store: &dyn Storage,
    setup: &Setup,
    model: &str,
    config: GeneratorConfig,
) -> Result<Generator, AppError> {
    let (policy, _) = load_policy(data, store, model)?;
    let landing = match store.flow(model).map_err(AppError::from)? {
        Some(flow) => {
            let trials = store
                .trials(&flow.trials)
                .map_err(AppError::from)?
                .unwrap_or_default();
            let pairs: Vec<(Vec<f64>, [f64; 2])> =
                trials.into_iter().map(|t| (t.params, t.landing)).collect();
            LandingModel::fit(setup, &pairs).map_err(|e| e.to_string())
        }
        None => Err("no flow".to_string()),
    };
    let bank = match (&landing, config.selection) {
        (Ok(lm), Selection::Search) => latent_bank(data, store, setup, model, lm)?,
        _ => None,
    };
    Ok(Generator {
        policy,
        landing,
        config,
        bank,
        search: dammp_core::generator::SearchConfig::default(),
    })
}

/// Largest number of planned throws a latent bank keeps (evenly spaced).
pub const MAX_BANK_ROWS: usize = 20_000;

/// The codes of the planned throws the model's autoencoder learned, with the landing
/// model's predicted distance of each (the latent search's seeds). `None` when the
/// dataset is gone.
pub fn latent_bank(
    data: &Path,
    store: &dyn Storage,
    setup: &Setup,
    model: &str,
    landing: &LandingModel,
) -> Result<Option<dammp_core::generator::LatentBank>, AppError> {
    let (rec, ae, p_norm) = load_autoencoder(data, store, model)?;
    let rows = rec.config["rows"].as_u64().map(|r| r as usize);
    let Ok(params) = dataset_rows(
        store,
        &rec.dataset,
        rows,
        Parameterization::Vmp,
        setup.scene.control.rate_hz,
    ) else {
        return Ok(None);
    };
    let step = params.len().div_ceil(MAX_BANK_ROWS).max(1);
    let params: Vec<Vec<f64>> = params.into_iter().step_by(step).collect();
    if params.is_empty() {
        return Ok(None);
    }
    let z = dammp_learn::encode_latents(&ae, &p_norm, &params).map_err(learn_err)?;
    let r_m = params
        .iter()
        .map(|p| {
            dammp_shared::vmp::VmpParams::from_slice(p)
                .ok()
                .and_then(|vp| dammp_core::landing_model::ballistic(setup, &vp))
                .map_or(f64::NAN, |b| landing.predict(&b).r_m)
        })
        .collect();
    Ok(Some(dammp_core::generator::LatentBank::new(z, r_m)))
}

/// The generator's choices and sampler overrides of a throw or an evaluation
/// (`--aim`, `--selection`, ... on the command line).
#[derive(Debug, Clone)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct GeneratorOptions {
    /// Joint-1 turn: per candidate onto its predicted landing azimuth (`release`), or
    /// by the target's angle from the conditioned azimuth (`condition`, the paper).
    #[cfg_attr(feature = "cli", arg(long, value_parser = crate::request::vocab::<Aim>(), default_value = "release"))]
    pub aim: Aim,
    /// Which candidate is executed: the one whose predicted landing is closest to the
    /// target (`predicted`), that plus a latent search from the flow's samples and the
    /// planned throws' codes when none is predicted within `--tolerance` (`search`), or
    /// the first safe sample (`first`, the paper).
    #[cfg_attr(feature = "cli", arg(long, value_parser = crate::request::vocab::<Selection>(), default_value = "search"))]
    pub selection: Selection,
    /// With `--selection predicted`: batches of candidates drawn at most while no safe
    /// candidate is predicted within `--tolerance` of the target.
    #[cfg_attr(feature = "cli", arg(long, default_value_t = GeneratorConfig::default().max_batches))]
    pub batches: usize,
    /// With `--selection predicted`: predicted landing error (m) that ends the search.
    #[cfg_attr(feature = "cli", arg(long, default_value_t = GeneratorConfig::default().tolerance_m))]
    pub tolerance: f64,
    /// Override the guidance weight recorded with the flow.
    #[cfg_attr(feature = "cli", arg(long))]
    pub guidance: Option<f64>,
    /// Override the midpoint step recorded with the flow.
    #[cfg_attr(feature = "cli", arg(long))]
    pub step_size: Option<f64>,
    /// Override the initial-noise scale recorded with the flow.
    #[cfg_attr(feature = "cli", arg(long))]
    pub noise_scale: Option<f64>,
}

impl GeneratorOptions {
    /// The generator configuration with `candidates` draws (per batch).
    pub fn config(&self, candidates: usize) -> GeneratorConfig {
        GeneratorConfig {
            aim: self.aim,
            selection: self.selection,
            candidates,
            max_batches: self.batches,
            tolerance_m: self.tolerance,
        }
    }

    /// Checks the numbers.
    pub fn check(&self) -> Result<(), AppError> {
        if !(1..=64).contains(&self.batches) {
            return Err(AppError::invalid("--batches must be in 1..=64"));
        }
        if !(self.tolerance.is_finite() && (0.0..=1.0).contains(&self.tolerance)) {
            return Err(AppError::invalid("--tolerance must be in 0..=1 m"));
        }
        Ok(())
    }

    /// Applies the sampler overrides to a loaded policy, checking them.
    pub fn apply(&self, policy: &mut LatentPolicy) -> Result<(), AppError> {
        self.check()?;
        if let Some(w) = self.guidance {
            policy.sampler.guidance_weight = w;
        }
        if let Some(h) = self.step_size {
            policy.sampler.step_size = h;
        }
        if let Some(s) = self.noise_scale {
            policy.sampler.noise_scale = s;
        }
        policy.sampler.steps().map_err(learn_err)?;
        Ok(())
    }
}
