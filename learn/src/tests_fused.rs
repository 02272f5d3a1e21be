//! The fused kernels against candle's autograd: the same loss and gradients (up to f32
//! rounding) for the autoencoder, with and without its linear paths, and the flow's
//! velocity network; the flat Adam step against the graph one.

use candle_core::{DType, Device, Tensor};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::flow::standard_normal;
use super::training::Objective;
use super::*;

fn random(rows: usize, cols: usize, seed: u64) -> Tensor {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let v: Vec<f32> = (0..rows * cols)
        .map(|_| standard_normal(&mut rng))
        .collect();
    Tensor::from_vec(v, (rows, cols), &Device::Cpu).unwrap()
}

/// Autograd's gradient of every variable of `params`, flat, in the set's order.
fn graph_grads(params: &ParamSet, store: &candle_core::backprop::GradStore) -> Vec<Vec<f32>> {
    params
        .vars()
        .iter()
        .map(|(_, v)| {
            store
                .get(v.as_tensor())
                .unwrap()
                .flatten_all()
                .unwrap()
                .to_vec1()
                .unwrap()
        })
        .collect()
}

/// A loss and one gradient buffer per variable.
type LossAndGrads = (f64, Vec<Vec<f32>>);

/// Loss and gradients both ways (fused, autograd) from the same random stream.
fn both_ways(objective: &dyn Objective, batch: &[usize]) -> (LossAndGrads, LossAndGrads) {
    let mut grads = Vec::new();
    let fused = objective
        .fused_batch(batch, &mut ChaCha8Rng::seed_from_u64(9), &mut grads)
        .expect("an f32 objective has a fused path")
        .unwrap();
    let loss = objective
        .batch_loss(batch, &mut ChaCha8Rng::seed_from_u64(9))
        .unwrap();
    let graph = graph_grads(objective.params(), &loss.backward().unwrap());
    (
        (fused, grads),
        (loss.to_scalar::<f32>().unwrap() as f64, graph),
    )
}

fn assert_close(objective: &dyn Objective, batch: &[usize]) {
    let ((loss_f, gf), (loss_g, gg)) = both_ways(objective, batch);
    assert!(
        (loss_f - loss_g).abs() <= 1e-5 * loss_g.abs(),
        "loss {loss_f} vs {loss_g}"
    );
    for ((name, _), (a, b)) in objective.params().vars().iter().zip(gf.iter().zip(&gg)) {
        assert_eq!(a.len(), b.len(), "{name}");
        let scale = b.iter().fold(0.0f32, |m, v| m.max(v.abs()));
        let worst = a
            .iter()
            .zip(b)
            .fold(0.0f32, |m, (x, y)| m.max((x - y).abs()));
        assert!(scale > 0.0, "{name} has a zero gradient");
        assert!(
            worst <= 2e-4 * scale,
            "{name}: worst difference {worst} at scale {scale}"
        );
    }
}

#[test]
fn fused_autoencoder_gradients_equal_autograd_with_and_without_linear_paths() {
    for linear_skip in [false, true] {
        let config = AutoencoderConfig {
            input_dim: 61,
            hidden: vec![128, 96],
            latent_dim: 16,
            leaky_slope: 0.01,
            linear_skip,
        };
        let ae = Autoencoder::new(&config, 3, DType::F32).unwrap();
        let objective = AeObjective::from_tensors(&ae, random(300, 61, 1), None).unwrap();
        // A shuffled batch large enough for the products to split across threads.
        let batch: Vec<usize> = (0..300).map(|i| (i * 37) % 300).take(257).collect();
        assert_close(&objective, &batch);
    }
}

#[test]
fn fused_flow_matching_gradients_equal_autograd_with_the_same_draws() {
    let config = FlowConfig {
        latent_dim: 12,
        cond_dim: 2,
        hidden: vec![96, 160, 64],
        cond_dropout: 0.3,
        init: Init::Torch,
    };
    let net = VelocityNet::new(&config, 5, DType::F32).unwrap();
    let cond: Vec<f32> = random(200, 2, 2).flatten_all().unwrap().to_vec1().unwrap();
    let objective = FlowObjective::from_tensors(&net, random(200, 12, 3), cond).unwrap();
    let batch: Vec<usize> = (0..200).rev().collect();
    assert_close(&objective, &batch);
}

#[test]
fn the_flat_adam_step_equals_the_graph_step() {
    // A 200 x 200 weight is larger than two blocks of the parallel in-place update.
    let config = AutoencoderConfig {
        input_dim: 200,
        hidden: vec![200],
        latent_dim: 3,
        leaky_slope: 0.01,
        linear_skip: true,
    };
    let make = || Autoencoder::new(&config, 4, DType::F32).unwrap();
    let (a, b) = (make(), make());
    let adam = AdamConfig::new(1e-2, 1e-3);
    let (mut opt_a, mut opt_b) = (
        Adam::new(&a.params, adam).unwrap(),
        Adam::new(&b.params, adam).unwrap(),
    );
    let x = random(20, 200, 7);
    for _ in 0..3 {
        // Both models hold the same values, so the first one's gradients serve both.
        let store = a.loss(&x).unwrap().backward().unwrap();
        let flat = graph_grads(&a.params, &store);
        opt_a.step(&a.params, &store).unwrap();
        opt_b.step_flat(&b.params, &flat).unwrap();
    }
    for ((name, va), (_, vb)) in a.params.vars().iter().zip(b.params.vars()) {
        let (x, y): (Vec<f32>, Vec<f32>) = (
            va.as_tensor().flatten_all().unwrap().to_vec1().unwrap(),
            vb.as_tensor().flatten_all().unwrap().to_vec1().unwrap(),
        );
        assert_eq!(x, y, "{name} differs after three steps");
    }
}

#[test]
fn fused_guided_sampling_equals_the_network_run_through_candle() {
    let config = FlowConfig {
        latent_dim: 8,
        cond_dim: 2,
        hidden: vec![64, 96],
        cond_dropout: 0.1,
        init: Init::Torch,
    };
    let net = VelocityNet::new(&config, 11, DType::F32).unwrap();
    let mlp = net.inference();
    let frozen = net.frozen().unwrap();
    for (w, cond) in [
        (1.0, vec![[0.3f32, -0.4]]),
        (1.5, vec![[0.3f32, -0.4]]),
        (2.0, vec![[0.1, 0.2], [-1.0, 0.5], [0.0, 0.0]]),
    ] {
        let sampler_config = SamplerConfig {
            step_size: 0.1,
            guidance_weight: w,
            noise_scale: 0.7,
        };
        let sampler = GuidedSampler {
            net: &frozen,
            latent_dim: 8,
            config: sampler_config,
        };
        let fused: Vec<f32> = sampler
            .sample(&cond, &mut ChaCha8Rng::seed_from_u64(2))
            .unwrap()
            .flatten_all()
            .unwrap()
            .to_vec1()
            .unwrap();
        // The same integration with every velocity from candle's forward pass.
        let n = cond.len();
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let z0: Vec<f32> = (0..n * 8)
            .map(|_| 0.7 * standard_normal(&mut rng))
            .collect();
        let net_at = |z: &[f32], u: f64, flag: f32| -> Vec<f32> {
            let rows: Vec<f32> = (0..n)
                .flat_map(|i| {
                    let mut r = z[i * 8..(i + 1) * 8].to_vec();
                    r.extend([u as f32, cond[i][0] * flag, cond[i][1] * flag, flag]);
                    r
                })
                .collect();
            let x = Tensor::from_vec(rows, (n, 12), &Device::Cpu).unwrap();
            mlp.forward(&x)
                .unwrap()
                .flatten_all()
                .unwrap()
                .to_vec1()
                .unwrap()
        };
        let reference = midpoint_integrate(z0, 10, |z, u, out| {
            let (vc, vn) = (net_at(z, u, 1.0), net_at(z, u, 0.0));
            out.clear();
            out.extend(vc.iter().zip(&vn).map(|(&c, &u)| u + (c - u) * w as f32));
            Ok(())
        })
        .unwrap();
        let worst = fused
            .iter()
            .zip(&reference)
            .fold(0.0f32, |m, (a, b)| m.max((a - b).abs()));
        assert!(worst < 1e-4, "w {w}, {n} rows: worst difference {worst}");
    }
}
