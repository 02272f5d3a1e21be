//! Tests of the learning stack against derived ground truth.

use candle_core::{DType, Device, Tensor, Var};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::flow::standard_normal;
use super::training::Objective;
use super::*;

fn tmp_dir(tag: &str) -> tempfile::TempDir {
    tempfile::Builder::new().prefix(tag).tempdir().unwrap()
}

/// Rows on a 2-D linear manifold in 8-D: x = A t + b, t uniform in [-1, 1]².
fn manifold_rows(n: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let a: Vec<[f64; 2]> = (0..8)
        .map(|i| [(i as f64 * 0.7).sin(), (i as f64 * 1.3).cos()])
        .collect();
    (0..n)
        .map(|_| {
            let t = [rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)];
            a.iter()
                .enumerate()
                .map(|(i, r)| r[0] * t[0] + r[1] * t[1] + i as f64)
                .collect()
        })
        .collect()
}

fn small_ae_config() -> AutoencoderConfig {
    AutoencoderConfig {
        input_dim: 8,
        hidden: vec![32],
        latent_dim: 2,
        leaky_slope: 0.01,
        linear_skip: false,
    }
}

fn quick_train(lr: f64, epochs: usize, batch: usize) -> TrainConfig {
    TrainConfig {
        max_epochs: epochs,
        batch_size: batch,
        adam: AdamConfig::new(lr, 0.0),
        patience: None,
        checkpoint_every: 1000,
        seed: 3,
        lr_decay: None,
        fill_batch: false,
        cosine_final_fraction: None,
    }
}

#[test]
fn autoencoder_drives_its_loss_near_zero_on_a_tiny_dataset() {
    let rows = manifold_rows(32, 1);
    let norm = Normalizer::fit(&rows).unwrap();
    let ae = Autoencoder::new(&small_ae_config(), 7, DType::F32).unwrap();
    let obj = AeObjective::new(&ae, &norm, &rows, &[]).unwrap();
    let mut curve = Vec::new();
    let dir = tmp_dir("ae-zero");
    train(
        &obj,
        &quick_train(3e-3, 1500, 32),
        &CheckpointDir(dir.path().into()),
        None,
        &mut |r, _| {
            curve.push(r.train_loss);
            Ok(())
        },
    )
    .unwrap();
    let first = curve[0];
    let last = *curve.last().unwrap();
    // Normalized data: the loss of a constant prediction is 1 per feature.
    assert!(first > 0.3, "initial loss {first}");
    assert!(last < 2e-3, "final loss {last} (from {first})");
    let m = ReconstructionMetrics::measure(&ae, &norm, &rows).unwrap();
    assert!(m.rmse_normalized < 0.05, "{m:?}");
}

/// Central finite differences of a scalar loss with respect to every weight of a small
/// f64 network, against candle's backward pass.
fn check_gradients(activation: Activation) {
    let mut params = ParamSet::new(11, DType::F64);
    let net = Mlp::new(&mut params, "net", &[3, 5, 4, 2], activation).unwrap();
    let dev = Device::Cpu;
    let x = Tensor::new(
        &[[0.3f64, -0.7, 1.1], [-0.2, 0.5, 0.9], [1.4, -0.1, -0.6]],
        &dev,
    )
    .unwrap();
    let y = Tensor::new(&[[0.1f64, -0.4], [0.7, 0.2], [-0.3, 0.5]], &dev).unwrap();
    let loss = |net: &Mlp| {
        (net.forward(&x).unwrap() - &y)
            .unwrap()
            .sqr()
            .unwrap()
            .sum_all()
            .unwrap()
    };
    let grads = loss(&net).backward().unwrap();
    let eps = 1e-6;
    for (name, var) in params.vars() {
        let g: Vec<f64> = grads
            .get(var.as_tensor())
            .unwrap()
            .flatten_all()
            .unwrap()
            .to_vec1()
            .unwrap();
        let base: Vec<f64> = var.as_tensor().flatten_all().unwrap().to_vec1().unwrap();
        for i in 0..base.len() {
            let at = |delta: f64| {
                let mut v = base.clone();
                v[i] += delta;
                var.set(&Tensor::from_vec(v, var.dims(), &dev).unwrap())
                    .unwrap();
                loss(&net.detached()).to_scalar::<f64>().unwrap()
            };
            let fd = (at(eps) - at(-eps)) / (2.0 * eps);
            var.set(&Tensor::from_vec(base.clone(), var.dims(), &dev).unwrap())
                .unwrap();
            assert!(
                (fd - g[i]).abs() < 1e-6 * (1.0 + fd.abs()),
                "{name}[{i}]: backward {} vs finite difference {fd}",
                g[i]
            );
        }
    }
}

#[test]
fn gradients_match_finite_differences() {
    check_gradients(Activation::LeakyRelu { slope: 0.01 });
    check_gradients(Activation::Swish);
}

#[test]
fn save_then_load_gives_bit_identical_outputs() {
    let config = AutoencoderConfig {
        input_dim: 193,
        hidden: vec![64, 128, 64],
        latent_dim: 16,
        leaky_slope: 0.01,
        linear_skip: true,
    };
    let ae = Autoencoder::new(&config, 5, DType::F32).unwrap();
    let dir = tmp_dir("ae-save");
    let path = dir.path().join("ae.safetensors");
    ae.params.save(&path).unwrap();
    let loaded = Autoencoder::load(&config, &path).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let x: Vec<f32> = (0..4 * 193).map(|_| standard_normal(&mut rng)).collect();
    let x = Tensor::from_vec(x, (4, 193), &Device::Cpu).unwrap();
    let a: Vec<Vec<f32>> = ae.reconstruct(&x).unwrap().to_vec2().unwrap();
    let b: Vec<Vec<f32>> = loaded.reconstruct(&x).unwrap().to_vec2().unwrap();
    assert_eq!(a, b);
    let other = Autoencoder::new(&config, 6, DType::F32).unwrap();
    let c: Vec<Vec<f32>> = other.reconstruct(&x).unwrap().to_vec2().unwrap();
    assert_ne!(a, c, "a different seed must give different weights");
    // A file for another architecture is refused and changes nothing.
    let small = Autoencoder::new(&small_ae_config(), 1, DType::F32).unwrap();
    assert!(matches!(
        small.params.load(&path),
        Err(LearningError::Checkpoint { .. })
    ));
}

/// Marginal velocity of the straight path from N(0, I) to N(m, s² I) with independent
/// coupling: z(u) ~ N(u m, sigma(u)² I), sigma(u)² = (1-u)² + u² s², and
/// v(z, u) = E[x1 - x0 | z(u) = z] = m + (u s² - (1 - u)) / sigma(u)² (z - u m).
/// Its flow map is z(u) = u m + sigma(u) z0, so z(1) = m + s z0.
fn gaussian_velocity(
    m: &[f64],
    s: f64,
) -> impl FnMut(&[f64], f64, &mut Vec<f64>) -> Result<(), LearningError> + '_ {
    move |z, u, out| {
        let sigma2 = (1.0 - u).powi(2) + u * u * s * s;
        let k = (u * s * s - (1.0 - u)) / sigma2;
        out.clear();
        out.extend(z.iter().zip(m).map(|(z, m)| m + k * (z - u * m)));
        Ok(())
    }
}

#[test]
fn midpoint_sampler_matches_the_gaussian_to_gaussian_flow() {
    let (s, m) = (0.3, [1.5f64, -2.0, 0.5]);
    let z0 = vec![0.8f64, -1.2, 2.0];
    let exact: Vec<f64> = [1.5 + s * 0.8, -2.0 - s * 1.2, 0.5 + s * 2.0].to_vec();
    let err = |steps: usize| {
        let z = midpoint_integrate(z0.clone(), steps, gaussian_velocity(&m, s)).unwrap();
        z.iter()
            .zip(&exact)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    };
    assert!(err(1000) < 1e-6, "step 0.001: error {}", err(1000));
    // At least second order: halving the step divides the error by 4 or more.
    let ratio = err(20) / err(40);
    assert!(ratio > 3.5, "error ratio {ratio}");
}

/// Trains the flow on z | c ~ N(A c, 0.2² I) in 2-D and checks the conditional mean and
/// spread of its samples for a condition inside the training range.
#[test]
fn flow_learns_a_conditional_gaussian() {
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let n = 1500;
    let spread = 0.2;
    let mean_of = |c: [f64; 2]| [c[0] + 0.5 * c[1], -c[0]];
    let (mut z, mut c) = (Vec::new(), Vec::new());
    for _ in 0..n {
        let ci = [rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)];
        let m = mean_of(ci);
        z.push(vec![
            m[0] + spread * standard_normal(&mut rng) as f64,
            m[1] + spread * standard_normal(&mut rng) as f64,
        ]);
        c.push(ci.to_vec());
    }
    let identity = Normalizer {
        mean: vec![0.0; 2],
        std: vec![1.0; 2],
    };
    let config = FlowConfig {
        latent_dim: 2,
        cond_dim: 2,
        hidden: vec![64, 64, 64],
        cond_dropout: 0.1,
        init: Init::Torch,
    };
    let net = VelocityNet::new(&config, 4, DType::F32).unwrap();
    let obj = FlowObjective::new(&net, &identity, &identity, &z, &c).unwrap();
    let dir = tmp_dir("flow-2d");
    train(
        &obj,
        &quick_train(3e-3, 150, 128),
        &CheckpointDir(dir.path().into()),
        None,
        &mut |_, _| Ok(()),
    )
    .unwrap();
    let mlp = net.frozen().unwrap();
    let sampler = GuidedSampler {
        net: &mlp,
        latent_dim: 2,
        config: SamplerConfig {
            step_size: 0.02,
            guidance_weight: 1.0,
            noise_scale: 1.0,
        },
    };
    let cond = [0.4f32, -0.6];
    let samples: Vec<Vec<f32>> = sampler
        .sample(&vec![cond; 600], &mut rng)
        .unwrap()
        .to_vec2()
        .unwrap();
    let want = mean_of([0.4, -0.6]);
    for d in 0..2 {
        let xs: Vec<f64> = samples.iter().map(|r| r[d] as f64).collect();
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        let std = (xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / xs.len() as f64).sqrt();
        assert!(
            (mean - want[d]).abs() < 0.06,
            "dim {d}: mean {mean} vs {}",
            want[d]
        );
        assert!(
            (std - spread).abs() < 0.06,
            "dim {d}: spread {std} vs {spread}"
        );
    }
}

#[test]
fn an_interrupted_run_resumes_to_the_same_weights() {
    let rows = manifold_rows(40, 2);
    let norm = Normalizer::fit(&rows).unwrap();
    let (tr, va) = split_rows(rows.len(), 0.25, 1).unwrap();
    let pick = |idx: &[usize]| idx.iter().map(|&i| rows[i].clone()).collect::<Vec<_>>();
    let (train_rows, val_rows) = (pick(&tr), pick(&va));
    let mut config = quick_train(1e-3, 6, 8);
    config.adam.weight_decay = 1e-3;
    config.checkpoint_every = 2;
    // Each call builds a fresh model with other initial weights: resuming must take
    // everything (weights, moments, step count, best loss) from the checkpoint.
    // `tear`: between calls, the slot the committed state does not name is overwritten
    // with garbage, as a process killed while writing the next checkpoint leaves it.
    let run = |stops: &[Option<usize>], tear: bool| {
        let dir = tmp_dir("resume");
        let mut epochs = Vec::new();
        let mut last = None;
        for (call, stop) in stops.iter().enumerate() {
            let ae =
                Autoencoder::new(&small_ae_config(), 7 + 100 * call as u64, DType::F32).unwrap();
            let obj = AeObjective::new(&ae, &norm, &train_rows, &val_rows).unwrap();
            train(
                &obj,
                &config,
                &CheckpointDir(dir.path().into()),
                *stop,
                &mut |r, _| {
                    epochs.push(r.epoch);
                    Ok(())
                },
            )
            .unwrap();
            last = Some(ae);
            if tear {
                let state = CheckpointDir(dir.path().into())
                    .load_state()
                    .unwrap()
                    .unwrap();
                let other = if state.slot.as_deref() == Some("a") {
                    "b"
                } else {
                    "a"
                };
                for what in ["weights", "adam"] {
                    std::fs::write(
                        dir.path().join(format!("{what}-{other}.safetensors")),
                        b"torn",
                    )
                    .unwrap();
                }
            }
        }
        let mut flat: Vec<(String, Vec<f32>)> = last
            .unwrap()
            .params
            .tensors()
            .into_iter()
            .map(|(k, t)| (k, t.flatten_all().unwrap().to_vec1().unwrap()))
            .collect();
        flat.sort_by(|a, b| a.0.cmp(&b.0));
        (flat, epochs)
    };
    let (straight, e1) = run(&[None], false);
    let (resumed, e2) = run(&[Some(3), None], false);
    assert_eq!(e1, vec![1, 2, 3, 4, 5, 6]);
    assert_eq!(e2, vec![1, 2, 3, 4, 5, 6]);
    assert_eq!(straight, resumed);
    let (torn, e3) = run(&[Some(3), Some(2), None], true);
    assert_eq!(e3, vec![1, 2, 3, 4, 5, 6]);
    assert_eq!(straight, torn);
}

#[test]
fn early_stopping_keeps_the_best_held_out_weights() {
    // Held-out rows from another manifold: the held-out loss soon stops improving.
    let train_rows = manifold_rows(24, 3);
    let val_rows: Vec<Vec<f64>> = manifold_rows(8, 4)
        .into_iter()
        .map(|r| r.iter().map(|v| -v).collect())
        .collect();
    let norm = Normalizer::fit(&train_rows).unwrap();
    let ae = Autoencoder::new(&small_ae_config(), 7, DType::F32).unwrap();
    let obj = AeObjective::new(&ae, &norm, &train_rows, &val_rows).unwrap();
    let mut config = quick_train(1e-2, 2000, 24);
    config.patience = Some(20);
    let dir = tmp_dir("early");
    // The starting point is a candidate too.
    let mut vals = vec![obj.validation_loss().unwrap().unwrap()];
    let out = train(
        &obj,
        &config,
        &CheckpointDir(dir.path().into()),
        None,
        &mut |r, _| {
            vals.push(r.val_loss.unwrap());
            Ok(())
        },
    )
    .unwrap();
    assert!(out.state.stopped_early && out.state.epochs_done < 2000);
    assert_eq!(out.state.epochs_done, out.state.best_epoch + 20);
    let best = vals.iter().copied().fold(f64::INFINITY, f64::min);
    assert_eq!(out.state.best_val, Some(best));
    // The variables now hold the best epoch's weights.
    let now = obj.validation_loss().unwrap().unwrap();
    assert_eq!(now, best);
}

#[test]
fn a_start_that_training_cannot_better_is_kept() {
    // A rate far too high: every epoch is worse on the held-out rows than the start.
    let rows = manifold_rows(40, 5);
    let norm = Normalizer::fit(&rows).unwrap();
    let ae = Autoencoder::new(&small_ae_config(), 7, DType::F32).unwrap();
    let obj = AeObjective::new(&ae, &norm, &rows[..30], &rows[30..]).unwrap();
    let start = obj.validation_loss().unwrap().unwrap();
    let mut config = quick_train(3.0, 200, 30);
    config.patience = Some(5);
    let dir = tmp_dir("start");
    let mut vals = Vec::new();
    let out = train(
        &obj,
        &config,
        &CheckpointDir(dir.path().into()),
        None,
        &mut |r, _| {
            vals.push(r.val_loss.unwrap());
            Ok(())
        },
    )
    .unwrap();
    assert!(vals.iter().all(|v| *v > start), "{start} vs {vals:?}");
    assert_eq!((out.state.best_epoch, out.state.epochs_done), (0, 5));
    assert_eq!(out.state.best_val, Some(start));
    assert_eq!(obj.validation_loss().unwrap().unwrap(), start);
}

#[test]
fn the_trimmed_held_out_loss_leaves_out_the_worst_rows() {
    assert_eq!(manifold::trimmed_mean(&[1.0, 2.0, 3.0, 100.0], 0.25), 2.0);
    assert_eq!(manifold::trimmed_mean(&[1.0, 2.0, 3.0, 100.0], 0.2), 26.5);
    assert_eq!(manifold::trimmed_mean(&[5.0], 0.4), 5.0);
    assert_eq!(manifold::trimmed_mean(&[4.0, 2.0], 0.0), 3.0);
    // One far-off row among nine on the manifold: with a tenth trimmed the held-out
    // loss is the nine rows' alone.
    let rows = manifold_rows(40, 6);
    let norm = Normalizer::fit(&rows).unwrap();
    let ae = Autoencoder::new(&small_ae_config(), 7, DType::F32).unwrap();
    let mut val = rows[30..39].to_vec();
    let clean = AeObjective::new(&ae, &norm, &rows[..30], &val).unwrap();
    let clean_loss = clean.validation_loss().unwrap().unwrap();
    val.push(rows[39].iter().map(|v| v * 40.0).collect());
    let plain = AeObjective::new(&ae, &norm, &rows[..30], &val).unwrap();
    let trimmed = AeObjective::new(&ae, &norm, &rows[..30], &val)
        .unwrap()
        .with_val_trim(0.1)
        .unwrap();
    let plain_loss = plain.validation_loss().unwrap().unwrap();
    let trimmed_loss = trimmed.validation_loss().unwrap().unwrap();
    assert!(
        plain_loss > 10.0 * clean_loss,
        "{plain_loss} vs {clean_loss}"
    );
    assert!(
        (trimmed_loss - clean_loss).abs() < 1e-9 * clean_loss.max(1e-12),
        "{trimmed_loss} vs {clean_loss}"
    );
    assert!(AeObjective::new(&ae, &norm, &rows, &val)
        .unwrap()
        .with_val_trim(0.5)
        .is_err());
}

#[test]
fn bad_settings_are_refused() {
    assert!(SamplerConfig {
        step_size: 0.0,
        ..SamplerConfig::default()
    }
    .steps()
    .is_err());
    assert!(SamplerConfig {
        step_size: 0.01,
        guidance_weight: f64::NAN,
        ..SamplerConfig::default()
    }
    .steps()
    .is_err());
    assert!(SamplerConfig {
        noise_scale: -0.5,
        ..SamplerConfig::default()
    }
    .steps()
    .is_err());
    assert!(split_rows(10, 0.95, 0).is_err());
    let ae = Autoencoder::new(&small_ae_config(), 1, DType::F32).unwrap();
    let norm = Normalizer::fit(&manifold_rows(4, 0)).unwrap();
    let obj = AeObjective::new(&ae, &norm, &manifold_rows(4, 0), &[]).unwrap();
    let dir = tmp_dir("bad");
    let bad = quick_train(-1.0, 1, 4);
    assert!(matches!(
        train(
            &obj,
            &bad,
            &CheckpointDir(dir.path().into()),
            None,
            &mut |_, _| Ok(())
        ),
        Err(LearningError::Setting(_))
    ));
    let _ = Var::from_tensor(&Tensor::zeros(1, DType::F32, &Device::Cpu).unwrap()).unwrap();
}

/// Standard deviation of each layer's pre-activations of the paper's velocity network
/// for unit-normal inputs.
fn layer_spreads(init: Init) -> Vec<f64> {
    let dims = [68, 256, 512, 1024, 1024, 512, 256, 64];
    let mut params = ParamSet::new(3, DType::F64);
    let net = Mlp::with_init(&mut params, "v", &dims, Activation::Swish, init).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let x: Vec<f64> = (0..256 * 68)
        .map(|_| f64::from(standard_normal(&mut rng)))
        .collect();
    let mut h = Tensor::from_vec(x, (256, 68), &Device::Cpu).unwrap();
    let mut out = Vec::new();
    let layers = net.layer_tensors();
    for (i, (w, b)) in layers.iter().enumerate() {
        let mut a = h.matmul(&w.t().unwrap()).unwrap();
        if let Some(b) = b {
            a = a.broadcast_add(b).unwrap();
        }
        let v: Vec<f64> = a.flatten_all().unwrap().to_vec1().unwrap();
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / v.len() as f64;
        out.push(var.sqrt());
        h = if i + 1 < layers.len() {
            candle_nn::ops::silu(&a).unwrap()
        } else {
            a
        };
    }
    out
}

#[test]
fn preserving_init_keeps_the_velocity_networks_signal_where_torch_init_loses_it() {
    let torch = layer_spreads(Init::Torch);
    let kept = layer_spreads(Init::Preserving);
    // PyTorch's default: each layer keeps about a third of the variance, less the
    // activation's share; the middle layers are down near 0.01.
    assert!(torch[3] < 0.03 && torch[4] < 0.03, "{torch:?}");
    // Variance-preserving: every layer between 0.7 and 3.
    assert!(kept.iter().all(|&s| (0.7..3.0).contains(&s)), "{kept:?}");
    // Its biases start at zero; the torch ones do not.
    let mut params = ParamSet::new(3, DType::F64);
    let net = Mlp::with_init(
        &mut params,
        "v",
        &[4, 8, 2],
        Activation::Swish,
        Init::Preserving,
    )
    .unwrap();
    for (_, b) in net.layer_tensors() {
        let b: Vec<f64> = b.unwrap().to_vec1().unwrap();
        assert!(b.iter().all(|&x| x == 0.0));
    }
}

#[test]
fn the_activations_second_moments_match_a_monte_carlo_estimate() {
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    let n = 1_000_000;
    let (mut silu, mut leaky) = (0.0, 0.0);
    for _ in 0..n {
        let x = f64::from(standard_normal(&mut rng));
        silu += (x / (1.0 + (-x).exp())).powi(2);
        leaky += x.max(0.01 * x).powi(2);
    }
    let (silu, leaky) = (silu / n as f64, leaky / n as f64);
    assert!(
        (silu - Activation::Swish.second_moment()).abs() < 2e-3,
        "{silu}"
    );
    let l = Activation::LeakyRelu { slope: 0.01 }.second_moment();
    assert!((leaky - l).abs() < 3e-3, "{leaky} vs {l}");
}

#[test]
fn init_names_round_trip_and_old_flow_settings_read_as_torch() {
    for init in [Init::Torch, Init::Preserving] {
        assert_eq!(init.name().parse::<Init>().unwrap(), init);
        assert_eq!(
            serde_json::to_value(init).unwrap(),
            serde_json::json!(init.name())
        );
    }
    assert!("he"
        .parse::<Init>()
        .unwrap_err()
        .contains("torch, preserving"));
    let mut old = serde_json::to_value(FlowConfig::default()).unwrap();
    old.as_object_mut().unwrap().remove("init");
    let read: FlowConfig = serde_json::from_value(old).unwrap();
    assert_eq!(read.init, Init::Torch);
}
