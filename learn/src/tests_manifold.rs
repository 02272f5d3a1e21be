//! Tests of the principal-axis start, the rate schedule and the smoothness metric
//! against closed forms.

use candle_core::{DType, Device, Tensor, Var};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::autoencoder::{principal_axes, principal_axes_of_bulk};
use super::manifold::{mssd, MSSD_SAMPLES};
use super::training::{Objective, PlateauDecay};
use super::*;

/// Zero-mean rows x = t0 u0 + t1 u1 with orthonormal u0, u1 in 6-D and variances 9, 1.
fn plane_rows(n: usize) -> (Vec<f32>, [[f64; 6]; 2]) {
    let s = 0.5f64.sqrt();
    let u = [[s, s, 0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.6, 0.8, 0.0, 0.0]];
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let mut out = Vec::new();
    // Pairs t, -t keep the sample mean exactly zero.
    for _ in 0..n / 2 {
        let t = [
            3.0 * rng.random_range(-1.7..1.7),
            rng.random_range(-1.7..1.7),
        ];
        for sign in [1.0, -1.0] {
            for j in 0..6 {
                out.push((sign * (t[0] * u[0][j] + t[1] * u[1][j])) as f32);
            }
        }
    }
    (out, u)
}

#[test]
fn principal_axes_recover_the_spanning_directions_in_order() {
    let (rows, u) = plane_rows(400);
    let x = Tensor::from_vec(rows, (400, 6), &Device::Cpu).unwrap();
    let axes = principal_axes(&x, 2).unwrap();
    for (k, truth) in u.iter().enumerate() {
        let dot: f64 = (0..6).map(|j| axes[k * 6 + j] * truth[j]).sum();
        assert!((dot.abs() - 1.0).abs() < 1e-4, "axis {k}: |dot| {dot}");
    }
    assert!(principal_axes(&x, 7).is_err());
}

#[test]
fn the_bulk_axes_ignore_a_few_rows_far_off_the_subspace() {
    // 400 rows on the plane (variances 9 and 1) and 4 rows far along e4, whose share of
    // the variance there (4 * 20² / 404, about 4) beats the plane's second axis: the
    // plain fit takes e4 as its second axis, the bulk fit the plane's.
    let (mut rows, u) = plane_rows(400);
    for sign in [1.0f32, -1.0, 1.0, -1.0] {
        rows.extend([0.0, 0.0, 0.0, 0.0, 20.0 * sign, 0.0]);
    }
    let x = Tensor::from_vec(rows, (404, 6), &Device::Cpu).unwrap();
    let plain = principal_axes(&x, 2).unwrap();
    assert!(
        plain[6 + 4].abs() > 0.99,
        "plain second axis {:?}",
        &plain[6..]
    );
    let bulk = principal_axes_of_bulk(&x, 2).unwrap();
    for (k, truth) in u.iter().enumerate() {
        let dot: f64 = (0..6).map(|j| bulk[k * 6 + j] * truth[j]).sum();
        assert!((dot.abs() - 1.0).abs() < 1e-4, "bulk axis {k}: |dot| {dot}");
    }
    // Without rows off the plane nothing is set aside: the same axes as the plain fit.
    let (rows, _) = plane_rows(400);
    let x = Tensor::from_vec(rows, (400, 6), &Device::Cpu).unwrap();
    assert_eq!(
        principal_axes_of_bulk(&x, 2).unwrap(),
        principal_axes(&x, 2).unwrap()
    );
}

#[test]
fn the_principal_start_reconstructs_rows_of_the_subspace_exactly() {
    let (rows, _) = plane_rows(200);
    let x = Tensor::from_vec(rows, (200, 6), &Device::Cpu).unwrap();
    let config = AutoencoderConfig {
        input_dim: 6,
        hidden: vec![16, 8],
        latent_dim: 2,
        leaky_slope: 0.01,
        linear_skip: true,
    };
    let ae = Autoencoder::new(&config, 3, DType::F32).unwrap();
    let before = ae.loss(&x).unwrap().to_scalar::<f32>().unwrap();
    ae.init_principal_axes(&x).unwrap();
    let after = ae.loss(&x).unwrap().to_scalar::<f32>().unwrap();
    assert!(before > 0.1, "random start loss {before}");
    assert!(after < 1e-9, "principal start loss {after}");
    // A row off the plane loses exactly its component normal to the plane.
    let off = Tensor::new(&[[0.0f32, 0.0, 0.0, 0.0, 2.0, 0.0]], &Device::Cpu).unwrap();
    let rec: Vec<Vec<f32>> = ae.reconstruct(&off).unwrap().to_vec2().unwrap();
    assert!(rec[0].iter().all(|v| v.abs() < 1e-5), "{rec:?}");
    let plain = Autoencoder::new(
        &AutoencoderConfig {
            linear_skip: false,
            ..config
        },
        3,
        DType::F32,
    )
    .unwrap();
    assert!(plain.init_principal_axes(&x).is_err());
}

/// One scalar parameter with a held-out loss that never improves after epoch 1.
struct Stalled {
    params: ParamSet,
}

impl Objective for Stalled {
    fn params(&self) -> &ParamSet {
        &self.params
    }
    fn rows(&self) -> usize {
        4
    }
    fn batch_loss(&self, _: &[usize], _: &mut ChaCha8Rng) -> Result<Tensor, LearningError> {
        Ok(self.params.vars()[0].1.as_tensor().sqr()?.sum_all()?)
    }
    fn validation_loss(&self) -> Result<Option<f64>, LearningError> {
        Ok(Some(1.0))
    }
}

#[test]
fn the_rate_halves_after_each_stall_of_patience_epochs_and_survives_resume() {
    let mut params = ParamSet::new(0, DType::F64);
    let var = Var::from_tensor(&Tensor::new(&[1.0f64], &Device::Cpu).unwrap()).unwrap();
    params.push_for_test("theta", var);
    let objective = Stalled { params };
    let config = TrainConfig {
        max_epochs: 12,
        batch_size: 4,
        adam: AdamConfig::new(0.1, 0.0),
        patience: None,
        checkpoint_every: 1,
        seed: 0,
        lr_decay: Some(PlateauDecay {
            factor: 0.5,
            patience: 3,
            min_lr: 0.02,
        }),
        fill_batch: false,
        cosine_final_fraction: None,
    };
    let dir = tempfile::Builder::new().prefix("decay").tempdir().unwrap();
    let dir = CheckpointDir(dir.path().to_path_buf());
    let mut rates = Vec::new();
    let mut record = |r: &EpochRecord, _: &TrainState| {
        rates.push(r.lr);
        Ok(())
    };
    train(&objective, &config, &dir, Some(5), &mut record).unwrap();
    train(&objective, &config, &dir, None, &mut record).unwrap();
    // The start sets the best; epochs 1-3 stall -> 0.05 from epoch 4; 4-6 -> 0.025 from
    // epoch 7; 7-9 -> clamped at 0.02 from epoch 10.
    let expected = [
        0.1, 0.1, 0.1, 0.05, 0.05, 0.05, 0.025, 0.025, 0.025, 0.02, 0.02, 0.02,
    ];
    assert_eq!(rates.len(), 12);
    for (got, want) in rates.iter().zip(expected) {
        assert!((got - want).abs() < 1e-15, "{rates:?}");
    }
}

#[test]
fn mssd_of_the_hermite_part_matches_its_closed_second_derivative() {
    // Weights zero: q_j(s) = q_r + T qd_j (s³ - s²), q'' = T qd_j (6 s - 2) exactly,
    // and the central second difference of a cubic is exact.
    let rate_hz = 240.0;
    let steps = 240.0;
    let qd = [1.0, -2.0, 0.5, 0.0, 3.0, -1.0];
    let mut p = vec![0.0; 180];
    p.extend([0.1, 0.2, 0.3, 0.4, 0.5, 0.6]);
    p.extend(qd);
    p.push(steps);
    let t = steps / rate_hz;
    let n = MSSD_SAMPLES;
    let mut want = 0.0;
    for i in 1..n - 1 {
        let s = i as f64 / (n - 1) as f64;
        for v in qd {
            want += (t * v * (6.0 * s - 2.0)).powi(2);
        }
    }
    want /= (6 * (n - 2)) as f64;
    let got = mssd(&p, rate_hz).unwrap();
    assert!((got - want).abs() < 1e-6 * want, "{got} vs {want}");
    p[192] = f64::NAN;
    assert!(mssd(&p, rate_hz).is_err());
}
