//! Training the manifold autoencoder on a dataset of planned throws and the latent flow
//! on a set of executed trials, as `dammp train-ae` / `train-fm`, the jobs and
//! reproduce run them.
//!
//! Both resume: the model's record in the database fixes its settings, checkpoints live
//! in `DATA/models/MODEL/{autoencoder,flow}/`, and rerunning the same request after an
//! interruption continues from the last checkpoint (`stop_after: N` ends a run after N
//! epochs, as an interruption would). Every epoch's losses go to the `loss_curves`
//! table.

use std::path::PathBuf;

use candle_core::DType;
use serde::Serialize;
use serde_json::json;

use super::models::{dataset_rows, learn_err, load_autoencoder, model_dir, require_vmp};
use super::request::check_name;
use super::settings::{AeSettings, ConditionScale, FlowSettings};
use super::{AppError, ErrorKind, Progress};
use dammp_learn::policy::encode_latents;
use dammp_learn::{
    split_rows, train, AeObjective, Autoencoder, CheckpointDir, FlowObjective, LearningError,
    Normalizer, Parameterization, ReconstructionMetrics, SamplerConfig, TrainConfig, VelocityNet,
};
use dammp_shared::events::{EpochDone, ProgressEvent};
use dammp_shared::training::{AutoencoderMetrics, FlowMetrics, Reconstruction};
use dammp_shared::vocab::Preset;
use dammp_store::prelude::*;
use dammp_store::{DataHome, EpochRow, FlowRecord, ModelRecord};

/// A training run's end: finished (the model or flow is ready) or interrupted
/// (`stop_after`), with the stored metrics (an autoencoder's or a flow's).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Trained<M> {
    pub model: String,
    /// The epoch budget is spent or early stopping ended the run.
    #[serde(skip)]
    pub finished: bool,
    /// Epochs, best epoch, losses and quality figures (as stored with the model).
    pub metrics: M,
    /// Epochs this run trained (a resumed run counts only its own).
    #[serde(skip)]
    pub epochs_run: usize,
}

impl<M> Trained<M> {
    /// `ready` or `interrupted`.
    pub fn status(&self) -> &'static str {
        if self.finished {
            "ready"
        } else {
            "interrupted"
        }
    }
}

#[derive(Debug)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct TrainAeRequest {
    /// Dataset of planned throws to learn from.
    #[cfg_attr(feature = "cli", arg(long))]
    pub dataset: String,
    /// Name of the model (created, or resumed with the same settings).
    #[cfg_attr(feature = "cli", arg(long))]
    pub model: String,
    #[cfg_attr(feature = "cli", arg(long, value_parser = crate::request::vocab::<Preset>(), default_value = "quick"))]
    pub preset: Preset,
    #[cfg_attr(feature = "cli", arg(long, default_value_t = 0))]
    pub seed: u64,
    /// Use only the first N throws of the dataset (dataset-size studies).
    #[cfg_attr(feature = "cli", arg(long))]
    pub rows: Option<usize>,
    /// Override the preset's epoch budget.
    #[cfg_attr(feature = "cli", arg(long))]
    pub max_epochs: Option<usize>,
    /// Override the preset's initial learning rate.
    #[cfg_attr(feature = "cli", arg(long))]
    pub lr: Option<f64>,
    /// The paper's plain MLP autoencoder (no linear path started at the principal axes).
    #[cfg_attr(feature = "cli", arg(long))]
    pub plain: bool,
    /// Encoder hidden widths, comma-separated (the decoder mirrors them); default the
    /// paper's 256,512,256. Smaller sets train scaled-down networks.
    #[cfg_attr(feature = "cli", arg(long))]
    pub hidden: Option<String>,
    /// Latent size d_z (default 64).
    #[cfg_attr(feature = "cli", arg(long))]
    pub latent_dim: Option<usize>,
    /// Vectors to learn: the stored VMP parameters, or 32 linear waypoints + L sampled
    /// from each stored throw's path (the smoothness ablation).
    #[cfg_attr(feature = "cli", arg(long, value_parser = crate::request::vocab::<Parameterization>(), default_value = "vmp"))]
    pub parameterization: Parameterization,
    /// End this run after N epochs (resume later with the same command).
    #[cfg_attr(feature = "cli", arg(long))]
    pub stop_after: Option<usize>,
}

#[derive(Debug)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct TrainFmRequest {
    /// Model whose autoencoder defines the latent space (the flow is stored with it).
    #[cfg_attr(feature = "cli", arg(long))]
    pub model: String,
    /// Trial set of executed throws.
    #[cfg_attr(feature = "cli", arg(long))]
    pub trials: String,
    #[cfg_attr(feature = "cli", arg(long, value_parser = crate::request::vocab::<Preset>(), default_value = "quick"))]
    pub preset: Preset,
    #[cfg_attr(feature = "cli", arg(long, default_value_t = 0))]
    pub seed: u64,
    /// Guidance weight recorded for sampling (v_null + w (v_cond - v_null)).
    #[cfg_attr(feature = "cli", arg(long, default_value_t = SamplerConfig::default().guidance_weight))]
    pub guidance: f64,
    /// Midpoint step recorded for sampling (the paper: 0.001).
    #[cfg_attr(feature = "cli", arg(long, default_value_t = SamplerConfig::default().step_size))]
    pub step_size: f64,
    /// Scale of the initial noise recorded for sampling (1: the learned distribution).
    #[cfg_attr(feature = "cli", arg(long, default_value_t = SamplerConfig::default().noise_scale))]
    pub noise_scale: f64,
    #[cfg_attr(feature = "cli", arg(long))]
    pub max_epochs: Option<usize>,
    #[cfg_attr(feature = "cli", arg(long))]
    pub stop_after: Option<usize>,
    /// Scale of the landing conditions (isotropic, or per axis as before).
    #[cfg_attr(feature = "cli", arg(long, value_enum))]
    pub condition_scale: Option<ConditionScale>,
    /// Fill each step's batch to the batch size by repeating the trials (true/false).
    #[cfg_attr(feature = "cli", arg(long))]
    pub fill_batch: Option<bool>,
    /// Cosine learning-rate schedule down to this fraction of the initial rate.
    #[cfg_attr(feature = "cli", arg(long))]
    pub cosine_final: Option<f64>,
    /// How the velocity network's weights start: `torch` (PyTorch's default) or
    /// `preserving` (variance-preserving through the Swish layers).
    #[cfg_attr(feature = "cli", arg(long, value_parser = clap::builder::ValueParser::new(str::parse::<dammp_learn::Init>)))]
    pub init: Option<dammp_learn::Init>,
}

/// Runs the training loop with a progress bar and the loss curve going to the store
/// (epochs numbered after `epoch_offset`: a fine-tune continues its stage's curve).
#[allow(clippy::too_many_arguments)]
pub fn run_loop(
    store: &mut dyn Storage,
    model: &str,
    stage: &str,
    epoch_offset: usize,
    objective: &dyn dammp_learn::training::Objective,
    config: &TrainConfig,
    dir: &CheckpointDir,
    stop_after: Option<usize>,
    progress: Progress,
) -> Result<dammp_learn::TrainOutcome, AppError> {
    let done = dir
        .load_state()
        .map_err(learn_err)?
        .map_or(0, |s| s.epochs_done);
    let bar = progress.bar(
        config.max_epochs,
        &format!("{stage} {{bar:30}} {{pos}}/{{len}} epochs  eta {{eta}}  {{msg}}"),
    );
    bar.set_position(done as u64);
    let mut on_epoch = |r: &dammp_learn::EpochRecord, s: &dammp_learn::TrainState| {
        let row = EpochRow {
            epoch: epoch_offset + r.epoch,
            train_loss: r.train_loss,
            val_loss: r.val_loss,
            seconds: r.seconds,
        };
        store
            .record_epochs(model, stage, &[row])
            .map_err(|e| LearningError::Io {
                path: PathBuf::from(store.location()),
                reason: e.to_string(),
            })?;
        bar.set_position(r.epoch as u64);
        bar.set_message(match r.val_loss {
            Some(v) => format!(
                "train {:.3e}  held-out {:.3e}  best {:.3e}",
                r.train_loss,
                v,
                s.best_val.unwrap_or(v)
            ),
            None => format!("loss {:.3e}", r.train_loss),
        });
        progress.event(ProgressEvent::Epoch(EpochDone {
            stage: stage.to_string(),
            epoch: epoch_offset + r.epoch,
            max_epochs: epoch_offset + config.max_epochs,
            train_loss: r.train_loss,
            val_loss: r.val_loss,
        }));
        Ok(())
    };
    let out = train(objective, config, dir, stop_after, &mut on_epoch).map_err(learn_err)?;
    bar.finish_and_clear();
    Ok(out)
}

/// The autoencoder settings `train-ae` trains (and stores) for a request: the
/// preset's with the request's overrides.
pub fn ae_settings(args: &TrainAeRequest) -> Result<AeSettings, AppError> {
    let mut settings = AeSettings::preset(args.preset, args.seed);
    if let Some(n) = args.max_epochs {
        settings.training.max_epochs = n;
    }
    if let Some(lr) = args.lr {
        settings.training.adam.lr = lr;
    }
    if args.plain {
        settings.autoencoder.linear_skip = false;
    }
    if let Some(h) = &args.hidden {
        let widths: Vec<usize> = h
            .split(',')
            .map(|w| w.trim().parse::<usize>())
            .collect::<Result<_, _>>()
            .map_err(|e| AppError::invalid(format!("--hidden: {e} in `{h}`")))?;
        if widths.is_empty() || widths.iter().any(|&w| w == 0 || w > 8192) {
            return Err(AppError::invalid("--hidden widths must be in 1..=8192"));
        }
        settings.autoencoder.hidden = widths;
    }
    if let Some(d) = args.latent_dim {
        if d == 0 || d > 1024 {
            return Err(AppError::invalid("--latent-dim must be in 1..=1024"));
        }
        settings.autoencoder.latent_dim = d;
    }
    settings.parameterization = args.parameterization;
    Ok(settings)
}

/// The figures of a measured reconstruction as stored with the model.
pub fn reconstruction(m: &ReconstructionMetrics) -> Reconstruction {
    Reconstruction {
        rows: m.rows,
        rmse_normalized: m.rmse_normalized,
        lre_percent: m.lre_percent,
        max_length_error_steps: m.max_length_error_steps,
    }
}

/// Trains (or resumes) a model's autoencoder (`dammp train-ae`).
pub fn train_ae(
    data: &DataHome,
    progress: Progress,
    args: &TrainAeRequest,
) -> Result<Trained<AutoencoderMetrics>, AppError> {
    check_name("model", &args.model)?;
    let settings = ae_settings(args)?;
    let mut store = dammp_store::open(data).map_err(AppError::from)?;
    let rate_hz = dammp_core::config::Setup::load_default()?
        .scene
        .control
        .rate_hz;
    let rows = dataset_rows(
        &*store,
        &args.dataset,
        args.rows,
        settings.parameterization,
        rate_hz,
    )?;
    if rows.len() < 4 {
        return Err(AppError::invalid(format!(
            "dataset `{}` holds {} throws; at least 4 are needed",
            args.dataset,
            rows.len()
        )));
    }
    let (train_idx, val_idx) =
        split_rows(rows.len(), settings.val_fraction, args.seed).map_err(learn_err)?;
    let pick = |idx: &[usize]| idx.iter().map(|&i| rows[i].clone()).collect::<Vec<_>>();
    let (train_rows, val_rows) = (pick(&train_idx), pick(&val_idx));
    let norm = Normalizer::fit(&train_rows).map_err(learn_err)?;
    let dir_rel = format!("models/{}", args.model);
    store
        .create_or_resume_model(&ModelRecord {
            name: args.model.clone(),
            created_at: String::new(),
            dataset: args.dataset.clone(),
            seed: args.seed,
            config: json!({"preset": args.preset, "rows": rows.len(), "settings": settings}),
            normalization: serde_json::to_value(&norm).expect("plain data"),
            metrics: None,
            status: String::new(),
            dir: dir_rel,
        })
        .map_err(AppError::from)?;
    let ae = Autoencoder::new(&settings.autoencoder, args.seed, DType::F32).map_err(learn_err)?;
    let objective = AeObjective::new(&ae, &norm, &train_rows, &val_rows)
        .and_then(|o| o.with_val_trim(settings.val_trim))
        .map_err(learn_err)?;
    if settings.autoencoder.linear_skip {
        ae.init_principal_axes(&objective.train)
            .map_err(learn_err)?;
    }
    let dir = CheckpointDir(model_dir(data, &args.model).join("autoencoder"));
    let out = run_loop(
        &mut *store,
        &args.model,
        "autoencoder",
        0,
        &objective,
        &settings.training,
        &dir,
        args.stop_after,
        progress,
    )?;
    let finished = out.state.stopped_early || out.state.epochs_done >= settings.training.max_epochs;
    let held_out = ReconstructionMetrics::measure(&ae, &norm, &val_rows).map_err(learn_err)?;
    let training = ReconstructionMetrics::measure(&ae, &norm, &train_rows).map_err(learn_err)?;
    let metrics = AutoencoderMetrics {
        epochs: out.state.epochs_done,
        best_epoch: out.state.best_epoch,
        best_val_loss: out.state.best_val,
        stopped_early: out.state.stopped_early,
        seconds_this_run: out.seconds,
        train_rows: train_rows.len(),
        held_out: Some(reconstruction(&held_out)),
        training: Some(reconstruction(&training)),
    };
    if finished {
        ae.params
            .save(&model_dir(data, &args.model).join("autoencoder.safetensors"))
            .map_err(learn_err)?;
        store
            .finish_model(&args.model, &metrics)
            .map_err(AppError::from)?;
    }
    Ok(Trained {
        model: args.model.clone(),
        finished,
        metrics,
        epochs_run: out.epochs_run,
    })
}

/// The flow settings `train-fm` trains (and stores) for a request on an autoencoder
/// with latent size `latent_dim`: the preset's with the request's overrides.
pub fn flow_settings(args: &TrainFmRequest, latent_dim: usize) -> Result<FlowSettings, AppError> {
    let mut settings = FlowSettings::preset(args.preset, latent_dim, args.seed);
    settings.sampler = SamplerConfig {
        step_size: args.step_size,
        guidance_weight: args.guidance,
        noise_scale: args.noise_scale,
    };
    settings.sampler.steps().map_err(learn_err)?;
    if let Some(n) = args.max_epochs {
        settings.training.max_epochs = n;
    }
    if let Some(c) = args.condition_scale {
        settings.condition_scale = c;
    }
    if let Some(f) = args.fill_batch {
        settings.training.fill_batch = f;
    }
    if let Some(f) = args.cosine_final {
        settings.training.cosine_final_fraction = Some(f);
    }
    if let Some(i) = args.init {
        settings.flow.init = i;
    }
    Ok(settings)
}

/// Trains (or resumes) a model's flow on a trial set (`dammp train-fm`).
pub fn train_fm(
    data: &DataHome,
    progress: Progress,
    args: &TrainFmRequest,
) -> Result<Trained<FlowMetrics>, AppError> {
    check_name("model", &args.model)?;
    let mut store = dammp_store::open(data).map_err(AppError::from)?;
    let (rec, ae, p_norm) = load_autoencoder(data, &*store, &args.model)?;
    require_vmp(&rec)?;
    let trials = store
        .trials(&args.trials)
        .map_err(AppError::from)?
        .ok_or_else(|| {
            AppError::new(
                ErrorKind::NotFound,
                format!("no trial set named `{}`", args.trials),
            )
        })?;
    if trials.len() < 2 {
        return Err(AppError::invalid(format!(
            "trial set `{}` holds {} trials; at least 2 are needed",
            args.trials,
            trials.len()
        )));
    }
    let settings = flow_settings(args, ae.config.latent_dim)?;
    let params: Vec<Vec<f64>> = trials.iter().map(|t| t.params.clone()).collect();
    let landings: Vec<Vec<f64>> = trials.iter().map(|t| t.landing.to_vec()).collect();
    let latents = encode_latents(&ae, &p_norm, &params).map_err(learn_err)?;
    let z_norm = Normalizer::fit(&latents).map_err(learn_err)?;
    let c_norm = match settings.condition_scale {
        ConditionScale::Isotropic => Normalizer::fit_isotropic(&landings),
        ConditionScale::PerAxis => Normalizer::fit(&landings),
    }
    .map_err(learn_err)?;
    let (_, resumed) = store
        .create_or_resume_flow(&FlowRecord {
            model: args.model.clone(),
            trials: args.trials.clone(),
            seed: args.seed,
            config: json!({"preset": args.preset, "trials": trials.len(), "settings": settings}),
            normalization: json!({"latent": z_norm, "landing": c_norm}),
            metrics: None,
            status: String::new(),
        })
        .map_err(AppError::from)?;
    let dir = CheckpointDir(model_dir(data, &args.model).join("flow"));
    if !resumed && dir.0.exists() {
        std::fs::remove_dir_all(&dir.0)
            .map_err(|e| AppError::new(ErrorKind::Io, format!("{}: {e}", dir.0.display())))?;
    }
    let net = VelocityNet::new(&settings.flow, args.seed, DType::F32).map_err(learn_err)?;
    let objective =
        FlowObjective::new(&net, &z_norm, &c_norm, &latents, &landings).map_err(learn_err)?;
    let out = run_loop(
        &mut *store,
        &args.model,
        "flow",
        0,
        &objective,
        &settings.training,
        &dir,
        args.stop_after,
        progress,
    )?;
    let finished = out.state.epochs_done >= settings.training.max_epochs;
    let curve = store
        .loss_curve(&args.model, "flow")
        .map_err(AppError::from)?;
    let tail: Vec<f64> = curve.iter().rev().take(50).map(|r| r.train_loss).collect();
    let final_loss = tail.iter().sum::<f64>() / tail.len().max(1) as f64;
    // The generator's landing model on the same trials, with its own error figures.
    let setup = dammp_core::config::Setup::load_default()?;
    let pairs: Vec<(Vec<f64>, [f64; 2])> = trials
        .iter()
        .map(|t| (t.params.clone(), t.landing))
        .collect();
    let landing_fit = dammp_core::landing_model::LandingModel::fit(&setup, &pairs)
        .ok()
        .map(|m| m.fit);
    let metrics = FlowMetrics {
        epochs: out.state.epochs_done,
        final_loss_mean_last_50: Some(final_loss),
        trials: trials.len(),
        seconds_this_run: out.seconds,
        landing_model: landing_fit,
        adaptation: None,
    };
    if finished {
        net.params
            .save(&model_dir(data, &args.model).join("flow.safetensors"))
            .map_err(learn_err)?;
        store
            .finish_flow(&args.model, &metrics)
            .map_err(AppError::from)?;
    }
    Ok(Trained {
        model: args.model.clone(),
        finished,
        metrics,
        epochs_run: out.epochs_run,
    })
}
