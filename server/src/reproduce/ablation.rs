//! The autoencoder ablation (paper Fig. 7): a flow trained directly on the raw 193
//! parameters of the executed trials against the DA-MMP flow in the latent space, both
//! sampled without a condition. Each sample is decoded (latent) or de-normalized (raw)
//! to a VMP vector, evaluated at the control rate with the settle-and-brake tail, run
//! through the safety check and scored by MSSD. The raw flow has the same network,
//! schedule and seed as the latent one; it is stored beside the policy model
//! (`raw_flow.safetensors`, loss curve stage `raw-flow`), and the drawn samples are kept
//! in the model directory so a rerun reuses them.

use std::path::Path;

use candle_core::DType;
use dammp_shared::vmp::{Basis, VmpParams};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::stages::Ctx;
use dammp_app::models::{learn_err, load_policy, model_dir};
use dammp_app::settings::FlowSettings;
use dammp_app::AppError;
use dammp_app::ErrorKind;
use dammp_core::collision::{CollisionConfig, CollisionModel};
use dammp_core::config::Setup;
use dammp_core::planning::with_tail;
use dammp_learn::{
    CheckpointDir, FlowObjective, GuidedSampler, Normalizer, SamplerConfig, VelocityNet,
};

/// What the raw flow was trained with (kept beside its weights).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct RawFlowRecord {
    trials: String,
    seed: u64,
    settings: FlowSettings,
    params: Normalizer,
    landing: Normalizer,
}

/// The samples of both flows.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct AblationSamples {
    pub raw: Vec<Vec<f64>>,
    pub latent: Vec<Vec<f64>>,
}

use dammp_shared::reproduce::Ablation;
pub use dammp_shared::reproduce::SampleScore;

/// One sample's joint path: (t, q, q̇) of every step.
pub type Path6 = Vec<(f64, [f64; 6], [f64; 6])>;

/// Joint paths of some samples of each flow, for the figure.
pub struct Paths {
    pub raw: Vec<Path6>,
    pub latent: Vec<Path6>,
}

fn io_err(path: &Path, e: impl std::fmt::Display) -> AppError {
    AppError::new(ErrorKind::Io, format!("{}: {e}", path.display()))
}

/// Trains (or resumes, or reuses) the raw-parameter flow of `model` on `trials`.
fn raw_flow(
    ctx: &mut Ctx,
    model: &str,
    trials: &str,
) -> Result<(VelocityNet, RawFlowRecord), AppError> {
    let p = ctx.preset;
    let mut store = ctx.store()?;
    let set = store
        .trials(trials)
        .map_err(AppError::from)?
        .ok_or_else(|| AppError::new(ErrorKind::NotFound, format!("no trial set `{trials}`")))?;
    let params: Vec<Vec<f64>> = set.iter().map(|t| t.params.clone()).collect();
    let landings: Vec<Vec<f64>> = set.iter().map(|t| t.landing.to_vec()).collect();
    let width = params.first().map_or(0, Vec::len);
    let mut settings = FlowSettings::preset(p.flow_schedule, width, p.model_seed);
    if let Some(e) = p.flow_epochs {
        settings.training.max_epochs = e;
    }
    let record = RawFlowRecord {
        trials: trials.into(),
        seed: p.model_seed,
        settings: settings.clone(),
        params: Normalizer::fit(&params).map_err(learn_err)?,
        landing: Normalizer::fit(&landings).map_err(learn_err)?,
    };
    let dir = model_dir(ctx.data, model);
    let (weights, meta) = (dir.join("raw_flow.safetensors"), dir.join("raw_flow.json"));
    let net = VelocityNet::new(&settings.flow, p.model_seed, DType::F32).map_err(learn_err)?;
    let stored: Option<RawFlowRecord> = std::fs::read_to_string(&meta)
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok());
    if stored.as_ref() == Some(&record) && weights.exists() {
        net.params.load(&weights).map_err(learn_err)?;
        return Ok((net, record));
    }
    let ckpt = CheckpointDir(dir.join("raw_flow"));
    if stored.as_ref() != Some(&record) {
        // Other trials or settings: start over.
        let _ = std::fs::remove_dir_all(&ckpt.0);
        let _ = std::fs::remove_file(&weights);
        std::fs::create_dir_all(&dir).map_err(|e| io_err(&dir, e))?;
        std::fs::write(
            &meta,
            serde_json::to_string_pretty(&record).expect("plain data"),
        )
        .map_err(|e| io_err(&meta, e))?;
    }
    ctx.step(&format!(
        "train the raw-parameter flow of {model} on {trials} ({} epochs)",
        settings.training.max_epochs
    ));
    let objective = FlowObjective::new(&net, &record.params, &record.landing, &params, &landings)
        .map_err(learn_err)?;
    let out = dammp_app::training::run_loop(
        &mut *store,
        model,
        "raw-flow",
        0,
        &objective,
        &settings.training,
        &ckpt,
        None,
        ctx.progress(),
    )?;
    if out.state.epochs_done < settings.training.max_epochs {
        return Err(AppError::new(
            ErrorKind::Learning,
            "raw flow training stopped early",
        ));
    }
    net.params.save(&weights).map_err(learn_err)?;
    Ok((net, record))
}

/// Draws (or reloads) the unconditional samples of both flows.
pub fn samples(ctx: &mut Ctx, model: &str, trials: &str) -> Result<AblationSamples, AppError> {
    let n = ctx.preset.ablation_samples;
    let seed = ctx.preset.model_seed;
    let path = model_dir(ctx.data, model).join(format!("ablation-{n}-s{seed}.json"));
    let (net, record) = raw_flow(ctx, model, trials)?;
    if let Some(s) = std::fs::read_to_string(&path)
        .ok()
        .and_then(|t| serde_json::from_str::<AblationSamples>(&t).ok())
        .filter(|s| s.raw.len() == n && s.latent.len() == n)
    {
        return Ok(s);
    }
    ctx.step(&format!("draw {n} unconditional samples from each flow"));
    let store = ctx.store()?;
    let (policy, _) = load_policy(ctx.data, &*store, model)?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let latent = policy
        .sample_unconditional(n, &mut rng)
        .map_err(learn_err)?;
    let sampler = GuidedSampler {
        net: &net.frozen().map_err(learn_err)?,
        latent_dim: record.params.width(),
        config: SamplerConfig {
            guidance_weight: 0.0,
            ..policy.sampler
        },
    };
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let rows: Vec<Vec<f32>> = sampler
        .sample(&vec![[0.0, 0.0]; n], &mut rng)
        .map_err(learn_err)?
        .to_vec2()
        .map_err(|e| AppError::from_source(ErrorKind::Learning, e))?;
    let raw = rows
        .iter()
        .map(|r| record.params.denormalize(r))
        .collect::<Result<Vec<_>, _>>()
        .map_err(learn_err)?;
    let s = AblationSamples { raw, latent };
    std::fs::write(&path, serde_json::to_string(&s).expect("plain data"))
        .map_err(|e| io_err(&path, e))?;
    Ok(s)
}

/// Scores one flow's samples and returns the paths of the first `keep` valid ones.
pub fn score(
    setup: &Setup,
    collision: &CollisionModel,
    samples: &[Vec<f64>],
    keep: usize,
) -> Result<(SampleScore, Vec<Path6>), AppError> {
    let scene = &setup.scene;
    let stride = dammp_core::safety::collision_stride(scene);
    let basis = Basis::default();
    let rate = scene.control.rate_hz;
    let (mut valid, mut safe, mut mssd_sum) = (0, 0, 0.0);
    let mut refusals = Vec::new();
    let mut paths = Vec::new();
    for p in samples {
        let Ok(vmp) = VmpParams::from_slice(p) else {
            if refusals.len() < 5 {
                refusals.push("not a valid VMP vector".to_string());
            }
            continue;
        };
        valid += 1;
        mssd_sum += dammp_learn::manifold::mssd(p, rate).map_err(learn_err)?;
        let traj = vmp.evaluate(&basis, rate);
        let motion = with_tail(&traj, scene);
        match dammp_core::safety::check_trajectory(
            &setup.robot,
            scene,
            Some(collision),
            stride,
            Some(vmp.step_count()),
            &motion,
        ) {
            Ok(()) => safe += 1,
            Err(v) if refusals.len() < 5 => refusals.push(v.to_string()),
            Err(_) => {}
        }
        if paths.len() < keep {
            paths.push(
                (0..traj.len())
                    .map(|k| (k as f64 / rate, traj.q[k], traj.qd[k]))
                    .collect(),
            );
        }
    }
    let n = samples.len();
    Ok((
        SampleScore {
            samples: n,
            valid,
            safe,
            safe_fraction: safe as f64 / n.max(1) as f64,
            safe_rate: dammp_shared::stats::Rate::new(safe, n),
            mssd_mean: (valid > 0).then(|| mssd_sum / valid as f64),
            refusals,
        },
        paths,
    ))
}

/// Runs the ablation for the `sim` policy model: scores and paths of both flows.
pub fn run(
    ctx: &mut Ctx,
    model: &str,
    trials: &str,
    keep: usize,
) -> Result<(Ablation, Paths), AppError> {
    let s = samples(ctx, model, trials)?;
    let setup = Setup::load_default()?;
    let collision = CollisionModel::new(&setup, &CollisionConfig::default())
        .map_err(|e| AppError::from_source(ErrorKind::Config, e))?;
    let (raw, raw_paths) = score(&setup, &collision, &s.raw, keep)?;
    let (latent, latent_paths) = score(&setup, &collision, &s.latent, keep)?;
    Ok((
        Ablation {
            model: model.to_string(),
            trials: trials.to_string(),
            raw,
            latent,
            // Relative to the data directory: the report names no local paths.
            samples_file: Path::new("models")
                .join(model)
                .join(format!(
                    "ablation-{}-s{}.json",
                    ctx.preset.ablation_samples, ctx.preset.model_seed
                ))
                .display()
                .to_string(),
        },
        Paths {
            raw: raw_paths,
            latent: latent_paths,
        },
    ))
}
