//! Fit-then-evaluate round trips and boundary conditions of the VMP parameterization,
//! and the waypoint alternative.

use dammp_shared::vmp::{Basis, VmpError, VmpParams, K_BASIS, PARAM_LEN};
use dammp_shared::waypoints::{WaypointParams, WAYPOINT_PARAM_LEN};
use dammp_shared::{JointTrajectory, DOF};
use proptest::prelude::*;

const RATE: f64 = 240.0;

/// A smooth throw-like trajectory of `steps` control steps: starts at rest at q_r,
/// swings back and returns to q_r with velocity qd_r. Per joint
/// q(t) = q_r + qd_r (t^3 / T^2 - t^2 / T) + A sin^2(pi t / T) sin(pi t / T + phase):
/// the first term has q(0) = q(T) = q_r, q̇(0) = 0, q̇(T) = qd_r; the second has zero
/// value and slope at both ends.
fn test_trajectory(steps: usize, seed: f64) -> JointTrajectory {
    let t_end = steps as f64 / RATE;
    let mut traj = JointTrajectory::with_capacity(RATE, steps + 1);
    for l in 0..=steps {
        let t = l as f64 / RATE;
        let x = std::f64::consts::PI * t / t_end;
        let mut q = [0.0; DOF];
        let mut qd = [0.0; DOF];
        for j in 0..DOF {
            let qr = 0.3 * j as f64 - 0.7 + 0.1 * seed;
            let vr = 2.0 * ((j as f64 + seed).sin());
            let amp = 0.8 * ((j as f64 * 1.3 + seed).cos());
            let ph = 0.5 * j as f64 + seed;
            q[j] = qr
                + vr * (t.powi(3) / t_end.powi(2) - t * t / t_end)
                + amp * x.sin().powi(2) * (x + ph).sin();
            let dx = std::f64::consts::PI / t_end;
            qd[j] = vr * (3.0 * t * t / t_end.powi(2) - 2.0 * t / t_end)
                + amp
                    * dx
                    * (2.0 * x.sin() * x.cos() * (x + ph).sin() + x.sin().powi(2) * (x + ph).cos());
        }
        traj.push(q, qd);
    }
    traj
}

fn rms(a: &[[f64; DOF]], b: &[[f64; DOF]]) -> f64 {
    let n = a.len() * DOF;
    let s: f64 = a
        .iter()
        .zip(b)
        .flat_map(|(x, y)| (0..DOF).map(move |j| (x[j] - y[j]).powi(2)))
        .sum();
    (s / n as f64).sqrt()
}

#[test]
fn layout_has_193_numbers() {
    assert_eq!(PARAM_LEN, 193);
    assert_eq!(WAYPOINT_PARAM_LEN, 193);
    let p = VmpParams::fit(&Basis::default(), &test_trajectory(200, 0.3)).unwrap();
    let v = p.to_vec();
    assert_eq!(v.len(), 193);
    assert_eq!(v[192], 200.0);
    assert_eq!(&v[180..186], &p.q_release);
    assert_eq!(&v[186..192], &p.qd_release);
    assert_eq!(v[K_BASIS.min(1) * DOF + 2], p.weights[1][2]);
    assert_eq!(VmpParams::from_slice(&v).unwrap(), p);
}

#[test]
fn fit_then_evaluate_reproduces_trajectories_from_100_to_500_steps() {
    let basis = Basis::default();
    for (i, steps) in [100usize, 150, 240, 333, 420, 500].into_iter().enumerate() {
        let traj = test_trajectory(steps, i as f64 * 0.7);
        let p = VmpParams::fit(&basis, &traj).unwrap();
        let back = p.evaluate(&basis, RATE);
        assert_eq!(back.len(), steps + 1);
        let eq = rms(&traj.q, &back.q);
        let ev = rms(&traj.qd, &back.qd);
        assert!(eq < 1e-3, "L = {steps}: position RMS {eq}");
        assert!(ev < 1e-2, "L = {steps}: velocity RMS {ev}");
    }
}

#[test]
fn time_to_phase_factor_is_exact() {
    // A trajectory that is exactly the Hermite part (zero weights) with q̇_r = 1 rad/s:
    // q(t) = q_r + (t^3 / T^2 - t^2 / T). Its fit must have zero weights, and evaluation
    // must return q̇(T) = 1 rad/s exactly. Getting the factor wrong (using L instead of
    // T, or forgetting it on psi') would leave weights of order 1 or a wrong end speed.
    for steps in [120usize, 240, 480] {
        let t_end = steps as f64 / RATE;
        let mut traj = JointTrajectory::with_capacity(RATE, steps + 1);
        for l in 0..=steps {
            let t = l as f64 / RATE;
            let q = 0.5 + t.powi(3) / t_end.powi(2) - t * t / t_end;
            let qd = 3.0 * t * t / t_end.powi(2) - 2.0 * t / t_end;
            traj.push([q; DOF], [qd; DOF]);
        }
        let p = VmpParams::fit(&Basis::default(), &traj).unwrap();
        let wmax = p
            .weights
            .iter()
            .flatten()
            .fold(0.0f64, |m, w| m.max(w.abs()));
        assert!(wmax < 1e-9, "L = {steps}: weights {wmax}");
        let back = p.evaluate(&Basis::default(), RATE);
        assert!((back.qd[steps][0] - 1.0).abs() < 1e-12);
        assert!((p.duration_s(RATE) - t_end).abs() < 1e-15);
        // Mid-trajectory speed: q̇(T/2) = 3/4 - 1 = -1/4 rad/s.
        if steps % 2 == 0 {
            assert!((back.qd[steps / 2][0] + 0.25).abs() < 1e-12);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// Whatever the weights, q(0) = q(1) = q_release, dq/ds(0) = 0 and
    /// q̇(1) = q̇_release hold exactly.
    #[test]
    fn boundary_conditions_hold_for_any_weights(
        w in proptest::collection::vec(-3.0f64..3.0, K_BASIS * DOF),
        qr in proptest::collection::vec(-2.0f64..2.0, DOF),
        vr in proptest::collection::vec(-5.0f64..5.0, DOF),
        steps in 2usize..600,
    ) {
        let mut v = w.clone();
        v.extend_from_slice(&qr);
        v.extend_from_slice(&vr);
        v.push(steps as f64);
        let p = VmpParams::from_slice(&v).unwrap();
        let traj = p.evaluate(&Basis::default(), RATE);
        for j in 0..DOF {
            prop_assert!((traj.q[0][j] - qr[j]).abs() < 1e-12);
            prop_assert!((traj.q[steps][j] - qr[j]).abs() < 1e-12);
            prop_assert!(traj.qd[0][j].abs() < 1e-12);
            prop_assert!((traj.qd[steps][j] - vr[j]).abs() < 1e-9);
        }
    }
}

#[test]
fn basis_derivative_matches_finite_differences() {
    let basis = Basis::default();
    let h = 1e-6;
    for i in 1..200 {
        let s = i as f64 / 200.0;
        let (_, d) = basis.eval(s);
        let (p, _) = basis.eval(s + h);
        let (m, _) = basis.eval(s - h);
        for k in 0..K_BASIS {
            assert!(
                (d[k] - (p[k] - m[k]) / (2.0 * h)).abs() < 1e-6,
                "s = {s}, k = {k}"
            );
        }
    }
}

#[test]
fn bad_vectors_are_refused() {
    assert_eq!(
        VmpParams::from_slice(&[0.0; 10]),
        Err(VmpError::WrongLength(10))
    );
    let mut v = vec![0.0; PARAM_LEN];
    v[192] = 100.0;
    v[5] = f64::NAN;
    assert_eq!(VmpParams::from_slice(&v), Err(VmpError::NotFinite(5)));
    v[5] = 0.0;
    v[192] = -4.0;
    assert_eq!(VmpParams::from_slice(&v), Err(VmpError::BadSteps(-4.0)));
}

#[test]
fn waypoints_round_trip_and_interpolate_linearly() {
    let traj = test_trajectory(310, 0.2);
    let p = WaypointParams::fit(&traj).unwrap();
    let back = WaypointParams::from_slice(&p.to_vec()).unwrap();
    assert_eq!(back, p);
    // Waypoints are exact samples at s = k / 31 and the curve is linear between them.
    assert_eq!(p.position_at(0.0), traj.q[0]);
    assert_eq!(p.position_at(1.0), traj.q[310]);
    let (a, b) = (p.position_at(2.0 / 31.0), p.position_at(3.0 / 31.0));
    let mid = p.position_at(2.5 / 31.0);
    for j in 0..DOF {
        assert!((mid[j] - 0.5 * (a[j] + b[j])).abs() < 1e-12);
    }
    let eval = p.evaluate(RATE);
    assert_eq!(eval.len(), 311);
    // A linear curve through 32 samples of a smooth swing stays close to it.
    assert!(rms(&eval.q, &traj.q) < 0.02);
}

#[test]
fn a_turned_throw_is_the_same_throw_with_joint_1_offset() {
    let p = VmpParams::fit(&Basis::default(), &test_trajectory(180, 0.7)).unwrap();
    let angle = -0.4;
    let a = p.evaluate(&Basis::default(), RATE);
    let b = p.turned(angle).evaluate(&Basis::default(), RATE);
    assert_eq!(a.q.len(), b.q.len());
    for (qa, qb) in a.q.iter().zip(&b.q) {
        assert!((qb[0] - qa[0] - angle).abs() < 1e-12);
        for j in 1..DOF {
            assert_eq!(qa[j], qb[j]);
        }
    }
    // Velocities do not change.
    assert!(rms(&a.qd, &b.qd) < 1e-12);
    // Turning back restores the vector.
    let back = p.turned(angle).turned(-angle).to_vec();
    for (x, y) in back.iter().zip(p.to_vec()) {
        assert!((x - y).abs() < 1e-12);
    }
}
