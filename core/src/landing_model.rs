//! A forward model of executed landings, fitted on the executed trials a flow learns
//! from: throw parameters -> where the ring will land on the execution backend.
//!
//! The physical part is exact and cheap: the planned release state of the ring (FK and
//! the Jacobian at step L through the fixed grasp) and its drag-free ballistic crossing
//! of the peg-top plane, in polar form (distance `r_b`, azimuth `phi_b` about the base
//! axis). What the plan does not know (air drag, tracking lag, the release's contact
//! gap) is learned from the trials as two small least-squares fits:
//!
//! - distance: `r = b0 + b1 r_b + b2 r_b^2 + b3 (z_release - z_mean) + sum_j d_j qd_j`
//!   (the last term, linear in the six planned joint velocities at release, from 30
//!   trials on: drives that lag in proportion to speed move the executed release by a
//!   motion-dependent amount; on 60 `reality` trials it cuts the leave-one-out distance
//!   error from 10.6 to 3.0 cm RMS, on `sim` from 1.0 to 0.4 cm),
//! - azimuth offset: `phi - phi_b = c0 + c1 r_b` (the executed-minus-planned azimuth,
//!   nearly constant over a set of trials).
//!
//! The generator uses it twice (`crate::generator`): to turn joint 1 per candidate so
//! that its predicted landing lies on the target's azimuth (rotating joint 1 rotates the
//! whole throw about the base axis), and to choose among sampled candidates the one
//! whose predicted distance is closest to the target's. The fit reads nothing of the
//! backend but the trials' measured landings. Leave-one-out residuals give the
//! model's own error figures.

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use dammp_shared::vmp::VmpParams;
use dammp_shared::DOF;

use crate::config::Setup;
use crate::simulation::ring_state_in_grasp;

/// Why a landing model could not be fitted.
#[derive(Debug, thiserror::Error)]
pub enum LandingModelError {
    #[error("a landing model needs at least {need} trials with a ballistic release, got {got}")]
    TooFewTrials { need: usize, got: usize },
    #[error("trial {index}: {reason}")]
    BadTrial { index: usize, reason: String },
}

/// The drag-free flight of a planned release, in polar form about the base axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Ballistic {
    /// Distance of the peg-top crossing from the base axis, m.
    pub r_m: f64,
    /// Azimuth of the crossing, rad.
    pub azimuth_rad: f64,
    /// Height of the ring centre at release, m.
    pub release_height_m: f64,
    /// The joints' planned velocities at release, rad/s: a real arm's drives lag their
    /// command by amounts that grow with speed, so the executed release departs from the
    /// plan by a motion-dependent amount these velocities carry.
    pub release_qd: [f64; DOF],
}

/// The drag-free crossing of the peg-top plane by the ring released at the end of
/// `params` (None if the ring never comes down through that plane).
pub fn ballistic(setup: &Setup, params: &VmpParams) -> Option<Ballistic> {
    let ring = ring_state_in_grasp(
        &setup.robot,
        &setup.scene,
        &params.q_release,
        &params.qd_release,
    );
    let [x, y] = dammp_shared::task::ballistic_crossing(
        ring.position,
        ring.velocity,
        setup.scene.peg.height_m,
        setup.scene.world.gravity_m_per_s2,
    )?;
    Some(Ballistic {
        r_m: x.hypot(y),
        azimuth_rad: y.atan2(x),
        release_height_m: ring.position.z,
        release_qd: params.qd_release,
    })
}

/// A predicted landing in polar form.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PredictedLanding {
    pub r_m: f64,
    pub azimuth_rad: f64,
}

pub use dammp_shared::training::LandingModelFit;

/// The fitted model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LandingModel {
    radial: Vec<f64>,
    azimuth: Vec<f64>,
    z_mean_m: f64,
    pub fit: LandingModelFit,
}

/// Trials from which the distance fit also uses the release velocities.
pub const VELOCITY_FEATURE_TRIALS: usize = 30;

/// Features of the distance fit: the drag-free distance, its square and the release
/// height, then the six joint velocities at release (ten with enough trials, four with
/// fewer, two with very few).
fn radial_features(b: &Ballistic, z_mean: f64, width: usize) -> Vec<f64> {
    let mut all = vec![1.0, b.r_m, b.r_m * b.r_m, b.release_height_m - z_mean];
    all.extend_from_slice(&b.release_qd);
    all.truncate(width);
    all
}

fn azimuth_features(b: &Ballistic, width: usize) -> Vec<f64> {
    [1.0, b.r_m][..width].to_vec()
}

/// Least squares with a tiny ridge (keeps nearly collinear features solvable).
fn least_squares(rows: &[Vec<f64>], y: &[f64]) -> Vec<f64> {
    let (n, k) = (rows.len(), rows[0].len());
    let a = DMatrix::from_fn(n, k, |i, j| rows[i][j]);
    let b = DVector::from_column_slice(y);
    let mut ata = a.transpose() * &a;
    let scale = ata.diagonal().max().max(1e-12);
    for j in 0..k {
        ata[(j, j)] += 1e-10 * scale;
    }
    let atb = a.transpose() * b;
    ata.lu()
        .solve(&atb)
        .map(|x| x.iter().copied().collect())
        .unwrap_or_else(|| vec![0.0; k])
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Wraps an angle to (-pi, pi].
pub fn wrap_angle(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    let w = a.rem_euclid(t);
    if w > std::f64::consts::PI {
        w - t
    } else {
        w
    }
}

impl LandingModel {
    /// Fewest trials a fit accepts.
    pub const MIN_TRIALS: usize = 3;

    /// Fits the model on trials given as (parameters, measured landing (x, y)).
    /// Trials whose release never comes down through the peg-top plane are skipped.
    pub fn fit(setup: &Setup, trials: &[(Vec<f64>, [f64; 2])]) -> Result<Self, LandingModelError> {
        let mut points = Vec::new();
        for (index, (p, landing)) in trials.iter().enumerate() {
            let params = VmpParams::from_slice(p).map_err(|e| LandingModelError::BadTrial {
                index,
                reason: e.to_string(),
            })?;
            if let Some(b) = ballistic(setup, &params) {
                points.push((b, *landing));
            }
        }
        Self::fit_points(&points)
    }

    /// [`Self::fit`] on precomputed drag-free flights and measured landings.
    pub fn fit_points(points: &[(Ballistic, [f64; 2])]) -> Result<Self, LandingModelError> {
        let n = points.len();
        if n < Self::MIN_TRIALS {
            return Err(LandingModelError::TooFewTrials {
                need: Self::MIN_TRIALS,
                got: n,
            });
        }
        // Few trials: constant corrections only on top of the ballistic distance.
        let (rw, aw) = if n >= VELOCITY_FEATURE_TRIALS {
            (4 + DOF, 2)
        } else if n >= 12 {
            (4, 2)
        } else {
            (2, 1)
        };
        let z_mean = points.iter().map(|p| p.0.release_height_m).sum::<f64>() / n as f64;
        let fit_on = |keep: &dyn Fn(usize) -> bool| -> (Vec<f64>, Vec<f64>) {
            let idx: Vec<usize> = (0..n).filter(|&i| keep(i)).collect();
            let rx: Vec<Vec<f64>> = idx
                .iter()
                .map(|&i| radial_features(&points[i].0, z_mean, rw))
                .collect();
            let ry: Vec<f64> = idx
                .iter()
                .map(|&i| points[i].1[0].hypot(points[i].1[1]))
                .collect();
            let ax: Vec<Vec<f64>> = idx
                .iter()
                .map(|&i| azimuth_features(&points[i].0, aw))
                .collect();
            let ay: Vec<f64> = idx
                .iter()
                .map(|&i| {
                    let (b, l) = (&points[i].0, points[i].1);
                    wrap_angle(l[1].atan2(l[0]) - b.azimuth_rad)
                })
                .collect();
            (least_squares(&rx, &ry), least_squares(&ax, &ay))
        };
        let (radial, azimuth) = fit_on(&|_| true);
        let mut model = Self {
            radial,
            azimuth,
            z_mean_m: z_mean,
            fit: LandingModelFit {
                trials: n,
                loo_radial_rms_m: 0.0,
                loo_lateral_rms_m: 0.0,
                ballistic_radial_rms_m: 0.0,
                mean_azimuth_offset_rad: 0.0,
                landing_range_m: (f64::INFINITY, f64::NEG_INFINITY),
            },
        };
        let (mut se_r, mut se_l, mut se_b, mut off) = (0.0, 0.0, 0.0, 0.0);
        for i in 0..n {
            let (b, l) = (&points[i].0, points[i].1);
            let r = l[0].hypot(l[1]);
            let phi = l[1].atan2(l[0]);
            let (rc, ac) = fit_on(&|j| j != i);
            let loo = Self {
                radial: rc,
                azimuth: ac,
                ..model.clone()
            };
            let p = loo.predict(b);
            se_r += (p.r_m - r).powi(2);
            se_l += (wrap_angle(p.azimuth_rad - phi) * r).powi(2);
            se_b += (b.r_m - r).powi(2);
            off += wrap_angle(phi - b.azimuth_rad);
            let range = &mut model.fit.landing_range_m;
            *range = (range.0.min(r), range.1.max(r));
        }
        let nf = n as f64;
        model.fit.loo_radial_rms_m = (se_r / nf).sqrt();
        model.fit.loo_lateral_rms_m = (se_l / nf).sqrt();
        model.fit.ballistic_radial_rms_m = (se_b / nf).sqrt();
        model.fit.mean_azimuth_offset_rad = off / nf;
        Ok(model)
    }

    /// Where a throw with drag-free flight `b` is predicted to land.
    pub fn predict(&self, b: &Ballistic) -> PredictedLanding {
        let rf = radial_features(b, self.z_mean_m, self.radial.len());
        let af = azimuth_features(b, self.azimuth.len());
        PredictedLanding {
            r_m: dot(&self.radial, &rf),
            azimuth_rad: wrap_angle(b.azimuth_rad + dot(&self.azimuth, &af)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(r_b: f64, z: f64, phi_b: f64, r: f64, phi: f64) -> (Ballistic, [f64; 2]) {
        (
            Ballistic {
                r_m: r_b,
                azimuth_rad: phi_b,
                release_height_m: z,
                release_qd: [0.0; DOF],
            },
            [r * phi.cos(), r * phi.sin()],
        )
    }

    #[test]
    fn a_known_correction_is_recovered_exactly() {
        // Executed landings made from a known law: r = 0.02 + 0.93 r_b - 0.01 r_b^2
        // + 0.2 (z - 1.1), phi = phi_b - 0.004 + 0.001 r_b.
        let points: Vec<_> = (0..20)
            .map(|i| {
                let r_b = 1.5 + 0.04 * i as f64;
                let z = 1.0 + 0.01 * ((i * 7) % 20) as f64;
                let phi_b = -0.01 * (i % 5) as f64;
                let r = 0.02 + 0.93 * r_b - 0.01 * r_b * r_b + 0.2 * (z - 1.1);
                point(r_b, z, phi_b, r, phi_b - 0.004 + 0.001 * r_b)
            })
            .collect();
        let m = LandingModel::fit_points(&points).unwrap();
        assert!(m.fit.loo_radial_rms_m < 1e-6, "{:?}", m.fit);
        assert!(m.fit.loo_lateral_rms_m < 1e-6, "{:?}", m.fit);
        assert!(m.fit.ballistic_radial_rms_m > 0.05);
        let p = m.predict(&Ballistic {
            r_m: 1.9,
            azimuth_rad: 0.3,
            release_height_m: 1.05,
            release_qd: [0.0; DOF],
        });
        let want_r = 0.02 + 0.93 * 1.9 - 0.01 * 1.9 * 1.9 + 0.2 * (1.05 - 1.1);
        assert!((p.r_m - want_r).abs() < 1e-6);
        assert!((p.azimuth_rad - (0.3 - 0.004 + 0.0019)).abs() < 1e-7);
    }

    #[test]
    fn a_lag_that_grows_with_the_release_velocities_is_learned_from_30_trials() {
        // Landings short by 3 cm per rad/s of joint 2 and long by 1 cm per rad/s of
        // joint 3 at release, on top of a known distance law.
        let law = |r_b: f64, qd: &[f64; DOF]| 0.05 + 0.9 * r_b - 0.03 * qd[1] + 0.01 * qd[2];
        let points: Vec<_> = (0..40)
            .map(|i| {
                let r_b = 1.4 + 0.02 * i as f64;
                let qd: [f64; DOF] = std::array::from_fn(|j| {
                    let (i, j) = (i as f64, j as f64);
                    2.0 * (1.7 * i + 2.3 * j + 0.37 * i * j).sin()
                });
                let mut p = point(r_b, 1.1, 0.0, law(r_b, &qd), 0.0);
                p.0.release_qd = qd;
                p
            })
            .collect();
        let m = LandingModel::fit_points(&points).unwrap();
        assert!(m.fit.loo_radial_rms_m < 1e-6, "{:?}", m.fit);
        // A release velocity outside the trials' is extrapolated by the same law.
        let qd = [0.5, 3.5, -2.5, 1.0, 0.0, -1.0];
        let b = Ballistic {
            r_m: 2.4,
            azimuth_rad: 0.0,
            release_height_m: 1.1,
            release_qd: qd,
        };
        let miss = (m.predict(&b).r_m - law(2.4, &qd)).abs();
        assert!(miss < 1e-4, "extrapolated {miss} m off the law");
        // Under 30 trials the velocities are not used: the law is only approximated.
        let few = LandingModel::fit_points(&points[..29]).unwrap();
        assert!(few.fit.loo_radial_rms_m > 0.01, "{:?}", few.fit);
    }

    #[test]
    fn noise_shows_in_the_leave_one_out_figures_and_few_trials_fall_back() {
        let points: Vec<_> = (0..30)
            .map(|i| {
                let r_b = 1.5 + 0.02 * i as f64;
                let jitter = if i % 2 == 0 { 0.01 } else { -0.01 };
                point(r_b, 1.1, 0.0, 0.95 * r_b + jitter, 0.0)
            })
            .collect();
        let m = LandingModel::fit_points(&points).unwrap();
        assert!(
            (0.009..0.013).contains(&m.fit.loo_radial_rms_m),
            "{:?}",
            m.fit
        );
        let few = LandingModel::fit_points(&points[..5]).unwrap();
        assert_eq!(few.radial.len(), 2);
        assert!(matches!(
            LandingModel::fit_points(&points[..2]),
            Err(LandingModelError::TooFewTrials { got: 2, .. })
        ));
    }

    #[test]
    fn angles_wrap_into_the_half_open_circle() {
        assert!((wrap_angle(3.5) - (3.5 - std::f64::consts::TAU)).abs() < 1e-12);
        assert!((wrap_angle(-3.5) - (-3.5 + std::f64::consts::TAU)).abs() < 1e-12);
        assert_eq!(wrap_angle(0.25), 0.25);
    }

    /// Ground truth from the kinematic backend (exact tracking and release): without
    /// drag every landing is the drag-free crossing of the planned release, so the fit
    /// is the identity to well under a millimetre; with the scene's air drag the
    /// throws land about 10 cm short, by a smooth function of the flight that the fit
    /// learns to within two centimetres (leave-one-out, hand-built throws of varied
    /// height and speed).
    #[test]
    fn the_kinematic_backend_lands_where_the_model_says() {
        use crate::simulation::{test_throws::build_throws, Drag, ExecutionBackend};
        let setup = Setup::load_default().expect("assets load");
        let exec =
            crate::simulation::KinematicBackend::new(setup.scene.clone(), setup.robot.clone(), 0.1);
        let mut throws = Vec::new();
        for (k, r) in [1.5, 1.7, 1.9, 2.1].into_iter().enumerate() {
            throws.extend(build_throws(
                &setup.robot,
                &setup.scene,
                r,
                5,
                40 + k as u64,
            ));
        }
        assert!(throws.len() >= 16, "{} throws built", throws.len());
        for (drag, radial_max, ballistic_min) in [(Drag::Off, 1e-3, 0.0), (Drag::On, 0.02, 0.05)] {
            let mut pairs = Vec::new();
            for t in &throws {
                let l = t.request.release_step;
                let traj = &t.request.trajectory;
                let params = VmpParams {
                    weights: vec![[0.0; dammp_shared::DOF]; dammp_shared::vmp::K_BASIS],
                    q_release: traj.q[l],
                    qd_release: traj.qd[l],
                    steps: l as f64,
                };
                let e = exec.execute(&t.request, 0, drag).expect("executes");
                pairs.push((params.to_vec(), e.landing.xy));
            }
            let m = LandingModel::fit(&setup, &pairs).unwrap();
            assert!(m.fit.loo_radial_rms_m < radial_max, "{drag:?}: {:?}", m.fit);
            assert!(
                m.fit.loo_lateral_rms_m < radial_max,
                "{drag:?}: {:?}",
                m.fit
            );
            assert!(
                m.fit.ballistic_radial_rms_m >= ballistic_min,
                "{drag:?}: {:?}",
                m.fit
            );
        }
    }
}
