//! Steering checked against closed forms and against an independent feasibility test.
//!
//! Independent test: for one joint, duration T and end velocity v1, the set of reachable
//! displacements is an interval (the admissible acceleration functions form a convex
//! set and the displacement is linear in them). Its upper end is the area under the
//! pointwise largest admissible velocity U(t) = min(v0 + a t, v1 + a (T - t), v_max),
//! which is itself admissible when |v1 - v0| <= a T; the lower end is the mirror image.
//! So "a profile of duration T exists" <=> |v1 - v0| <= a T and
//! -area(-v0, -v1) <= d <= area(v0, v1). None of this uses the steering code.

use proptest::prelude::*;

use super::*;

/// Exact area under min(v0 + a t, v1 + a (T - t), vm) over [0, T] (piecewise linear,
/// breaking only where two of the three lines cross).
fn envelope_area(v0: f64, v1: f64, vm: f64, a: f64, t: f64) -> f64 {
    let f = |s: f64| (v0 + a * s).min(v1 + a * (t - s)).min(vm);
    let mut knots = vec![0.0, t];
    for k in [
        (v1 - v0 + a * t) / (2.0 * a),
        (vm - v0) / a,
        t - (vm - v1) / a,
    ] {
        if k > 0.0 && k < t {
            knots.push(k);
        }
    }
    knots.sort_by(f64::total_cmp);
    knots
        .windows(2)
        .map(|w| 0.5 * (f(w[0]) + f(w[1])) * (w[1] - w[0]))
        .sum()
}

/// Whether a profile of duration `t` takes (0, v0) to (d, v1) within the limits,
/// allowing `tol` of slack in displacement and velocity.
fn feasible(d: f64, v0: f64, v1: f64, vm: f64, a: f64, t: f64, tol: f64) -> bool {
    if (v1 - v0).abs() > a * t + tol {
        return false;
    }
    let hi = envelope_area(v0, v1, vm, a, t);
    let lo = -envelope_area(-v0, -v1, vm, a, t);
    d <= hi + tol && d >= lo - tol
}

fn problem<'a>(
    q0: &'a [f64],
    v0: &'a [f64],
    q1: &'a [f64],
    v1: &'a [f64],
    vm: &'a [f64],
    am: &'a [f64],
) -> SteerProblem<'a> {
    SteerProblem {
        q0,
        v0,
        q1,
        v1,
        v_max: vm,
        a_max: am,
    }
}

fn one_joint_time(d: f64, v0: f64, v1: f64, vm: f64, am: f64) -> f64 {
    steer(&problem(&[0.0], &[v0], &[d], &[v1], &[vm], &[am]))
        .unwrap()
        .duration_s()
}

/// Asserts every limit and the exact end state of a steering result.
fn assert_valid(p: &SteerProblem, traj: &DimtTrajectory) {
    let t = traj.duration_s();
    for (j, prof) in traj.joints().iter().enumerate() {
        let scale = 1.0 + p.q1[j].abs() + p.v1[j].abs() + t;
        assert!(
            (prof.duration_s() - t).abs() <= 1e-9 * scale,
            "joint {j} duration"
        );
        let (q_end, v_end) = prof.integrated_end();
        assert!(
            (q_end - p.q1[j]).abs() <= 1e-9 * scale,
            "joint {j} q end {q_end}"
        );
        assert!(
            (v_end - p.v1[j]).abs() <= 1e-9 * scale,
            "joint {j} v end {v_end}"
        );
        assert!(
            prof.max_acceleration() <= p.a_max[j] * (1.0 + 1e-7),
            "joint {j} accel"
        );
        assert!(
            prof.max_speed() <= p.v_max[j] * (1.0 + 1e-7),
            "joint {j} speed"
        );
        for k in 0..=400 {
            let s = prof.state_at(t * k as f64 / 400.0);
            assert!(
                s.v.abs() <= p.v_max[j] * (1.0 + 1e-7),
                "joint {j} v at sample {k}"
            );
            assert!(
                s.a.abs() <= p.a_max[j] * (1.0 + 1e-7),
                "joint {j} a at sample {k}"
            );
        }
        let (qe, ve) = (traj.end_state().0[j], traj.end_state().1[j]);
        assert_eq!((qe, ve), (p.q1[j], p.v1[j]), "exact end state");
    }
}

#[test]
fn rest_to_rest_matches_bang_bang_and_bang_coast_bang() {
    // Bang-bang (d <= vm²/a): accelerate for half the time, T = 2 sqrt(d / a).
    // Bang-coast-bang (d > vm²/a): ramps take vm/a each and cover vm²/a, the rest is
    // coasted at vm, T = d / vm + vm / a.
    for &(d, vm, am) in &[
        (0.5f64, 2.0f64, 1.0f64),
        (1.0, 1.0, 1.0),
        (4.0, 1.0, 1.0),
        (2.5, 3.1, 12.5),
    ] {
        let expected = if d <= vm * vm / am {
            2.0 * (d / am).sqrt()
        } else {
            d / vm + vm / am
        };
        let t = one_joint_time(d, 0.0, 0.0, vm, am);
        assert!((t - expected).abs() < 1e-12, "d={d}: {t} vs {expected}");
        let t_neg = one_joint_time(-d, 0.0, 0.0, vm, am);
        assert!((t_neg - expected).abs() < 1e-12, "mirror");
    }
}

#[test]
fn moving_start_matches_closed_forms() {
    // From v0 > 0 to rest exactly at the braking distance: one phase, T = v0 / a.
    let (v0, am, vm) = (1.5, 3.0, 2.0);
    let t = one_joint_time(v0 * v0 / (2.0 * am), v0, 0.0, vm, am);
    assert!((t - v0 / am).abs() < 1e-9);
    // From rest to v1 at the place it starts: back up, turn, accelerate through.
    // Peak backward speed vp = v1 / sqrt(2): T = vp / a + (vp + v1) / a.
    let v1: f64 = 1.0;
    let vp = v1 / 2f64.sqrt();
    let t = one_joint_time(0.0, 0.0, v1, 3.0, 1.0);
    assert!((t - (2.0 * vp + v1)).abs() < 1e-12, "{t}");
    // Cruising at v0 with d < v0²/a must speed up, not reverse: bang-bang over v0.
    // vp² = a d + v0², T = 2 (vp - v0) / a.
    let (v0, d, am) = (1.0f64, 0.1, 1.0);
    let vp = (am * d + v0 * v0).sqrt();
    let t = one_joint_time(d, v0, v0, 5.0, am);
    assert!((t - 2.0 * (vp - v0) / am).abs() < 1e-12);
}

#[test]
fn loop_joint_forces_common_time_past_its_interval() {
    // Joint 0 stays in place at velocity 1: durations in (0, 4 v / a) are impossible
    // (it must decelerate to -v and come back: 2 v / a out, 2 v / a back).
    // Joint 1 moves 1 rad from rest to rest with a = 1: minimum 2 s, inside (0, 4).
    let p = problem(
        &[0.0, 0.0],
        &[1.0, 0.0],
        &[0.0, 1.0],
        &[1.0, 0.0],
        &[10.0, 10.0],
        &[1.0, 1.0],
    );
    let timing = p.joint_timing(0);
    assert!(timing.min_time_s.abs() < 1e-12);
    let (ta, tb) = timing.infeasible_s.unwrap();
    assert!(ta.abs() < 1e-12 && (tb - 4.0).abs() < 1e-12, "({ta}, {tb})");
    let traj = steer(&p).unwrap();
    assert!((traj.duration_s() - 4.0).abs() < 1e-12);
    assert_valid(&p, &traj);
}

#[test]
fn bump_is_rechecked_against_every_joint() {
    // A cruising joint (v0 = v1 = v, d > 0, no velocity limit in play) that slows down
    // must dip to r = sqrt(v² - a d) without reversing, or reverse to -r: its
    // infeasible interval is ((2v - 2r)/a, (2v + 2r)/a).
    // Joint A: v = 3, r = 0.5, a = 1 -> d = 8.75, interval (5, 7), minimum 2.426 s.
    // Joint B: v = 1.75, r = 1.25, a = 1 -> d = 1.5, interval (1, 6).
    // Start at A's minimum 2.426 -> B moves it to 6 -> A must then move it to 7.
    let a = (8.75, 3.0);
    let b = (1.5, 1.75);
    for (first, second) in [(a, b), (b, a)] {
        let v = [first.1, second.1];
        let q1 = [first.0, second.0];
        let p = problem(&[0.0; 2], &v, &q1, &v, &[10.0; 2], &[1.0; 2]);
        let (ta, tb) = p
            .joint_timing(if first == a { 0 } else { 1 })
            .infeasible_s
            .unwrap();
        assert!((ta - 5.0).abs() < 1e-12 && (tb - 7.0).abs() < 1e-12);
        let traj = steer(&p).unwrap();
        assert!(
            (traj.duration_s() - 7.0).abs() < 1e-12,
            "{}",
            traj.duration_s()
        );
        assert_valid(&p, &traj);
    }
}

#[test]
fn interval_ends_are_boundaries_of_the_feasible_set() {
    // Cruising at v = 1 with d = 0.05: the interval ends are feasible durations and
    // the inside is not (independent test). The reversal speed r = sqrt(v² - a d) never
    // exceeds |v|, so the velocity limit does not shape the interval.
    let (d, v, vm, am) = (0.05, 1.0, 1.2, 1.0);
    let (vs, ds, vms, ams) = ([v], [d], [vm], [am]);
    let p = problem(&[0.0], &vs, &ds, &vs, &vms, &ams);
    let (ta, tb) = p.joint_timing(0).infeasible_s.unwrap();
    for t in [ta, tb] {
        assert!(feasible(d, v, v, vm, am, t, 1e-9));
    }
    for t in [ta + 1e-4, 0.5 * (ta + tb), tb - 1e-4] {
        assert!(!feasible(d, v, v, vm, am, t, 1e-12), "t = {t}");
    }
}

#[test]
fn single_joint_minimum_matches_independent_bisection() {
    let cases = [
        (0.7, 0.3, -0.4, 1.0, 2.0),
        (-1.2, 0.9, 0.9, 1.0, 12.5),
        (0.01, -0.5, 0.8, 0.9, 3.0),
        (3.0, -1.0, 0.0, 1.5, 15.0),
    ];
    for (d, v0, v1, vm, am) in cases {
        let t = one_joint_time(d, v0, v1, vm, am);
        // Smallest feasible time by bisection on the independent test.
        let (mut lo, mut hi) = (0.0, 100.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if feasible(d, v0, v1, vm, am, mid, 0.0) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        assert!((t - hi).abs() < 1e-7, "{d} {v0} {v1}: {t} vs {hi}");
    }
}

#[test]
fn slices_and_position_range_agree_with_sampling() {
    let p = problem(
        &[0.0, 1.0, -0.5],
        &[0.5, -1.0, 0.0],
        &[0.3, 0.2, 0.5],
        &[-0.2, 0.8, 1.0],
        &[1.5, 2.0, 1.0],
        &[2.0, 3.0, 1.5],
    );
    let traj = steer(&p).unwrap();
    let t = traj.duration_s();
    let (t0, t1) = (0.23 * t, 0.81 * t);
    let part = traj.slice(t0, t1);
    assert!((part.duration_s() - (t1 - t0)).abs() < 1e-12);
    for k in 0..=50 {
        let s = (t1 - t0) * k as f64 / 50.0;
        let (qa, va) = part.state_at(s);
        let (qb, vb) = traj.state_at(t0 + s);
        for j in 0..3 {
            assert!((qa[j] - qb[j]).abs() < 1e-12 && (va[j] - vb[j]).abs() < 1e-12);
        }
    }
    for prof in traj.joints() {
        let (lo, hi) = prof.position_range();
        let samples: Vec<f64> = (0..=20_000)
            .map(|k| prof.state_at(t * k as f64 / 20_000.0).q)
            .collect();
        let s_lo = samples.iter().copied().fold(f64::INFINITY, f64::min);
        let s_hi = samples.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        // Samples never leave the range, and the range is attained to within the
        // vertex error of the sampling (a dt² / 8).
        assert!(s_lo >= lo - 1e-12 && s_hi <= hi + 1e-12);
        assert!(s_lo - lo < 1e-7 && hi - s_hi < 1e-7);
    }
}

#[test]
fn bad_input_is_rejected_with_the_field() {
    let ok = [0.0, 0.0];
    let e = steer(&problem(&ok, &ok, &ok, &[0.0], &ok, &[1.0, 1.0])).unwrap_err();
    assert!(matches!(e, SteerError::Dimension { field: "v1", .. }));
    let e = steer(&problem(
        &ok,
        &[f64::NAN, 0.0],
        &ok,
        &ok,
        &[1.0; 2],
        &[1.0; 2],
    ))
    .unwrap_err();
    assert!(matches!(
        e,
        SteerError::NotFinite {
            field: "v0",
            joint: 0,
            ..
        }
    ));
    let e = steer(&problem(&ok, &ok, &ok, &ok, &[1.0, 0.0], &[1.0; 2])).unwrap_err();
    assert!(matches!(
        e,
        SteerError::NonPositiveLimit {
            field: "vmax",
            joint: 1,
            ..
        }
    ));
    let e = steer(&problem(&ok, &[0.0, 1.5], &ok, &ok, &[1.0; 2], &[1.0; 2])).unwrap_err();
    assert!(matches!(
        e,
        SteerError::VelocityOutOfLimit {
            field: "v0",
            joint: 1,
            ..
        }
    ));
}

#[test]
fn identical_states_take_no_time() {
    let q = [0.3, -0.2];
    let p = problem(&q, &[0.0; 2], &q, &[0.0; 2], &[1.0; 2], &[1.0; 2]);
    let traj = steer(&p).unwrap();
    assert_eq!(traj.duration_s(), 0.0);
    assert_eq!(traj.state_at(0.0).0, q.to_vec());
}

/// A random joint: limits, boundary velocities (sometimes equal, sometimes at rest or
/// at the limit) and displacement.
fn joint_strategy() -> impl Strategy<Value = [f64; 5]> {
    (
        0.3f64..3.0,
        0.5f64..15.0,
        -1.0f64..1.0,
        -1.0f64..1.0,
        -2.0f64..2.0,
        0u8..6,
    )
        .prop_map(|(vm, am, u0, u1, d, kind)| {
            let (v0, v1) = match kind {
                0 => (u0 * vm, u0 * vm),
                1 => (0.0, 0.0),
                2 => (vm, u1 * vm),
                3 => (u0 * vm, 0.0),
                _ => (u0 * vm, u1 * vm),
            };
            [d, v0, v1, vm, am]
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn no_shorter_common_duration_on_a_fine_grid(
        joints in prop::collection::vec(joint_strategy(), 1..=6),
        offset in -1.0f64..1.0,
    ) {
        let n = joints.len();
        let q0: Vec<f64> = (0..n).map(|j| offset * j as f64).collect();
        let q1: Vec<f64> = (0..n).map(|j| q0[j] + joints[j][0]).collect();
        let v0: Vec<f64> = joints.iter().map(|x| x[1]).collect();
        let v1: Vec<f64> = joints.iter().map(|x| x[2]).collect();
        let vm: Vec<f64> = joints.iter().map(|x| x[3]).collect();
        let am: Vec<f64> = joints.iter().map(|x| x[4]).collect();
        let p = problem(&q0, &v0, &q1, &v1, &vm, &am);
        let traj = steer(&p).map_err(|e| TestCaseError::fail(format!("{e} for {joints:?}")))?;
        assert_valid(&p, &traj);
        let t = traj.duration_s();
        prop_assert!((sync_time(&p).unwrap() - t).abs() == 0.0);
        let joint_ok = |j: usize, time: f64, tol: f64| {
            feasible(joints[j][0], v0[j], v1[j], vm[j], am[j], time, tol)
        };
        for j in 0..n {
            prop_assert!(joint_ok(j, t, 1e-7), "joint {} infeasible at T = {}", j, t);
        }
        const GRID: usize = 500;
        for k in 0..GRID {
            let candidate = t * k as f64 / GRID as f64;
            if candidate >= t {
                break; // T = 0: nothing shorter to try
            }
            let blocked = (0..n).any(|j| !joint_ok(j, candidate, 1e-10));
            prop_assert!(blocked, "T = {} but {} is feasible for every joint", t, candidate);
        }
    }
}
