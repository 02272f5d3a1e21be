//! `dammp bench learn`: timings of the learning stack on the paper's networks with
//! random inputs (timings do not depend on the values): autoencoder seconds per epoch,
//! flow-matching seconds per 1000 optimizer steps at batch 450, and sampling latency
//! of 1000 midpoint steps at batch 1 and 64, with and without guidance. Each figure is
//! the median of `--repeats` timed runs.

use std::time::Instant;

use candle_core::{DType, Device, Tensor};
use clap::Args;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde_json::json;

use super::output::{parse_list, AppError, Report};
use dammp_app::models::learn_err;
use dammp_learn::flow::standard_normal;
use dammp_learn::fused::pool;
use dammp_learn::training::{optimizer_step, Objective};
use dammp_learn::{
    Adam, AdamConfig, AeObjective, Autoencoder, AutoencoderConfig, FlowConfig, FlowObjective,
    GuidedSampler, LearningError, SamplerConfig, VelocityNet,
};

#[derive(Debug, Args)]
pub struct BenchLearnArgs {
    /// Autoencoder dataset sizes (rows), comma-separated.
    #[arg(long, default_value = "9000,90000")]
    pub ae_rows: String,
    /// Flow-matching optimizer steps to time (reported per 1000).
    #[arg(long, default_value_t = 100)]
    pub fm_steps: usize,
    /// Midpoint steps per sample (1000 = the paper's step 0.001).
    #[arg(long, default_value_t = 1000)]
    pub sample_steps: usize,
    /// Sampling batch sizes, comma-separated.
    #[arg(long, default_value = "1,64")]
    pub sample_batches: String,
    /// Guidance weight of the guided timings.
    #[arg(long, default_value_t = 1.5)]
    pub guidance: f64,
    /// Timed runs per figure; each figure is their median (a shared machine's noise
    /// moves single runs by 10-20 %).
    #[arg(long, default_value_t = 3)]
    pub repeats: usize,
}

/// The median of `repeats` runs of `f`.
fn median_of(
    repeats: usize,
    mut f: impl FnMut() -> Result<f64, LearningError>,
) -> Result<f64, LearningError> {
    let mut runs = (0..repeats).map(|_| f()).collect::<Result<Vec<_>, _>>()?;
    runs.sort_by(f64::total_cmp);
    Ok(runs[runs.len() / 2])
}

fn random(rows: usize, cols: usize, rng: &mut ChaCha8Rng) -> Result<Tensor, LearningError> {
    let v: Vec<f32> = (0..rows * cols).map(|_| standard_normal(rng)).collect();
    Ok(Tensor::from_vec(v, (rows, cols), &Device::Cpu)?)
}

/// Seconds of `steps` optimizer steps over consecutive batches of `objective` (the
/// median of `repeats` timed runs after three warm-up steps).
fn time_steps(
    objective: &dyn Objective,
    batch: usize,
    steps: usize,
    adam: AdamConfig,
    repeats: usize,
) -> Result<f64, LearningError> {
    let mut opt = Adam::new(objective.params(), adam)?;
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let n = objective.rows();
    let mut grads = Vec::new();
    let mut step = |k: usize, opt: &mut Adam, rng: &mut ChaCha8Rng| -> Result<f64, LearningError> {
        let start = (k * batch) % n;
        let idx: Vec<usize> = (start..(start + batch).min(n)).collect();
        optimizer_step(objective, opt, &idx, rng, &mut grads)
    };
    // On the learning pool, as the training loop runs its epochs.
    pool::install(|| {
        for k in 0..3 {
            step(k, &mut opt, &mut rng)?;
        }
        median_of(repeats, || {
            let t0 = Instant::now();
            for k in 0..steps {
                step(k, &mut opt, &mut rng)?;
            }
            Ok(t0.elapsed().as_secs_f64())
        })
    })
}

fn bench_ae(rows: usize, repeats: usize, rng: &mut ChaCha8Rng) -> Result<f64, LearningError> {
    let ae = Autoencoder::new(&AutoencoderConfig::default(), 0, DType::F32)?;
    let obj = AeObjective::from_tensors(&ae, random(rows, 193, rng)?, None)?;
    time_steps(
        &obj,
        256,
        rows.div_ceil(256),
        AdamConfig::new(1e-4, 1e-5),
        repeats,
    )
}

fn bench_fm(steps: usize, repeats: usize, rng: &mut ChaCha8Rng) -> Result<f64, LearningError> {
    let net = VelocityNet::new(&FlowConfig::default(), 0, DType::F32)?;
    let cond: Vec<f32> = (0..450 * 2).map(|_| standard_normal(rng)).collect();
    let obj = FlowObjective::from_tensors(&net, random(450, 64, rng)?, cond)?;
    let seconds = time_steps(&obj, 450, steps, AdamConfig::new(3e-4, 1e-6), repeats)?;
    Ok(seconds * 1000.0 / steps as f64)
}

fn bench_sampling(
    batch: usize,
    steps: usize,
    w: f64,
    repeats: usize,
    rng: &mut ChaCha8Rng,
) -> Result<f64, LearningError> {
    let net = VelocityNet::new(&FlowConfig::default(), 0, DType::F32)?;
    let mlp = net.frozen()?;
    let sampler = GuidedSampler {
        net: &mlp,
        latent_dim: 64,
        config: SamplerConfig {
            step_size: 1.0 / steps as f64,
            guidance_weight: w,
            noise_scale: 1.0,
        },
    };
    let cond = vec![[0.1f32, -0.2]; batch];
    median_of(repeats, || {
        let t0 = Instant::now();
        sampler.sample(&cond, rng)?;
        Ok(t0.elapsed().as_secs_f64())
    })
}

/// `dammp bench learn`.
pub fn run(args: BenchLearnArgs) -> Result<Report, AppError> {
    let rows_list = parse_list(&args.ae_rows, args.ae_rows.split(',').count(), "--ae-rows")?;
    let batches = parse_list(
        &args.sample_batches,
        args.sample_batches.split(',').count(),
        "--sample-batches",
    )?;
    if rows_list
        .iter()
        .chain(&batches)
        .any(|v| *v < 1.0 || *v > 1e6 || v.fract() != 0.0)
        || args.fm_steps == 0
        || args.sample_steps == 0
        || !(1..=99).contains(&args.repeats)
    {
        return Err(AppError::invalid(
            "sizes and step counts must be positive integers up to 1e6, repeats 1-99",
        ));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let mut ae = Vec::new();
    for &r in &rows_list {
        ae.push(json!({"rows": r as usize, "seconds_per_epoch": bench_ae(r as usize, args.repeats, &mut rng).map_err(learn_err)?}));
    }
    let fm = bench_fm(args.fm_steps, args.repeats, &mut rng).map_err(learn_err)?;
    let mut sampling = Vec::new();
    for &b in &batches {
        for w in [1.0, args.guidance] {
            let s = bench_sampling(b as usize, args.sample_steps, w, args.repeats, &mut rng)
                .map_err(learn_err)?;
            sampling.push(json!({"batch": b as usize, "guidance_weight": w, "guided": w != 1.0, "steps": args.sample_steps, "seconds": s}));
        }
    }
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let threads = pool::threads();
    let mut text = format!(
        "learning benchmarks on {cores} cores ({threads} learning threads, fused kernels on candle variables, f32)\n"
    );
    for a in &ae {
        text += &format!(
            "autoencoder epoch at {} rows: {:.3} s\n",
            a["rows"],
            a["seconds_per_epoch"].as_f64().unwrap_or(f64::NAN)
        );
    }
    text += &format!(
        "flow matching at batch 450: {fm:.1} s per 1000 steps (timed over {})\n",
        args.fm_steps
    );
    for s in &sampling {
        text += &format!(
            "sampling {} midpoint steps, batch {}, {}: {:.3} s\n",
            s["steps"],
            s["batch"],
            if s["guided"].as_bool() == Some(true) {
                "guided"
            } else {
                "unguided"
            },
            s["seconds"].as_f64().unwrap_or(f64::NAN)
        );
    }
    Ok(Report {
        json: json!({"cores": cores, "threads": threads, "autoencoder": ae, "flow_seconds_per_1000_steps": fm, "fm_steps_timed": args.fm_steps, "repeats": args.repeats, "sampling": sampling}),
        text,
    })
}
