//! The safety check as a property: valid planned throws (their executable VMP motions)
//! are accepted, and every corruption of one is refused with the matching reason, for
//! seeded random corruptions (proptest with a fixed seed, so CI runs the same cases):
//! - a joint position past its limit at one step,
//! - a joint velocity past its limit at one step,
//! - a velocity step past the acceleration limit,
//! - NaN or an infinity in q or q̇,
//! - q and q̇ rows of different number, or no rows,
//! - another sample rate than the controller's,
//! - a colliding configuration held for one collision-check stride (a motion within
//!   the velocity limits cannot enter and leave a collision faster; the check samples
//!   collisions at that stride by design).
//!
//! `DAMMP_FUZZ_SCALE=K` runs K times as many corruptions (`scripts/fuzz-parsers.sh`).

use dammp_core::collision::{CollisionConfig, CollisionModel};
use dammp_core::config::Setup;
use dammp_core::motion::request_from_params;
use dammp_core::planning::{PipelineConfig, Planner, TargetRange};
use dammp_core::safety::{check_motion, collision_stride, SafetyViolation};
use dammp_shared::{JointTrajectory, JointVector, DOF};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A corruption of a valid motion.
#[derive(Debug, Clone)]
enum Fault {
    Position {
        step: usize,
        joint: usize,
        past: f64,
        upper: bool,
    },
    Velocity {
        step: usize,
        joint: usize,
        past: f64,
        sign: f64,
    },
    Acceleration {
        step: usize,
        joint: usize,
        past: f64,
        sign: f64,
    },
    NotFinite {
        step: usize,
        joint: usize,
        in_q: bool,
        kind: u8,
    },
    Rows {
        drop: usize,
    },
    Empty,
    Rate {
        factor: f64,
    },
    Collision {
        step: usize,
    },
}

fn fault() -> impl Strategy<Value = Fault> {
    let at = (0.0..1.0f64, 0..DOF);
    prop_oneof![
        (at.clone(), 1e-4..1.0f64, any::<bool>()).prop_map(|((s, joint), past, upper)| {
            Fault::Position {
                step: pos(s),
                joint,
                past,
                upper,
            }
        }),
        (at.clone(), 1e-4..1.0f64, any::<bool>()).prop_map(|((s, joint), past, neg)| {
            Fault::Velocity {
                step: pos(s),
                joint,
                past,
                sign: if neg { -1.0 } else { 1.0 },
            }
        }),
        (at.clone(), 1e-3..1.0f64, any::<bool>()).prop_map(|((s, joint), past, neg)| {
            Fault::Acceleration {
                step: pos(s).max(1),
                joint,
                past,
                sign: if neg { -1.0 } else { 1.0 },
            }
        }),
        (at.clone(), any::<bool>(), 0u8..3).prop_map(|((s, joint), in_q, kind)| Fault::NotFinite {
            step: pos(s),
            joint,
            in_q,
            kind
        }),
        (1usize..50).prop_map(|drop| Fault::Rows { drop }),
        Just(Fault::Empty),
        prop_oneof![0.25..0.999f64, 1.001..4.0f64].prop_map(|factor| Fault::Rate { factor }),
        (0.0..1.0f64).prop_map(|s| Fault::Collision { step: pos(s) }),
    ]
}

/// A fraction of the motion, resolved against its length when applied.
fn pos(s: f64) -> usize {
    (s * 1e6) as usize
}

/// Applies `fault` to `traj` (steps taken modulo its length).
fn corrupt(
    setup: &Setup,
    collide: &JointVector,
    stride: usize,
    traj: &mut JointTrajectory,
    fault: &Fault,
) {
    let n = traj.len();
    let at = |step: usize| step % n;
    let (lower, upper) = setup.robot.position_limits();
    let vmax = setup.robot.velocity_limits();
    let amax = setup.scene.robot.acceleration_limits;
    match *fault {
        Fault::Position {
            step,
            joint,
            past,
            upper: up,
        } => {
            traj.q[at(step)][joint] = if up {
                upper[joint] + past
            } else {
                lower[joint] - past
            }
        }
        Fault::Velocity {
            step,
            joint,
            past,
            sign,
        } => traj.qd[at(step)][joint] = sign * vmax[joint] * (1.0 + past),
        Fault::Acceleration {
            step,
            joint,
            past,
            sign,
        } => {
            let s = at(step).max(1);
            traj.qd[s][joint] =
                traj.qd[s - 1][joint] + sign * amax[joint] * (1.0 + past) / traj.rate_hz;
        }
        Fault::NotFinite {
            step,
            joint,
            in_q,
            kind,
        } => {
            let v = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY][kind as usize];
            let row = if in_q {
                &mut traj.q[at(step)]
            } else {
                &mut traj.qd[at(step)]
            };
            row[joint] = v;
        }
        Fault::Rows { drop } => {
            let keep = n.saturating_sub(drop % n).max(1).min(n - 1);
            traj.qd.truncate(keep);
        }
        Fault::Empty => {
            traj.q.clear();
            traj.qd.clear();
        }
        Fault::Rate { factor } => traj.rate_hz *= factor,
        Fault::Collision { step } => {
            let s = at(step).min(n - stride);
            for row in &mut traj.q[s..s + stride] {
                *row = *collide;
            }
        }
    }
}

/// Whether `violation` is the refusal `fault` calls for.
fn matches(fault: &Fault, violation: &SafetyViolation) -> bool {
    use SafetyViolation as V;
    match fault {
        Fault::Position { .. } => matches!(violation, V::Position { .. }),
        // A velocity past its limit may first show as the step up to it.
        Fault::Velocity { .. } | Fault::Acceleration { .. } => {
            matches!(violation, V::Velocity { .. } | V::Acceleration { .. })
        }
        Fault::NotFinite { .. } => matches!(violation, V::NotFinite { .. }),
        Fault::Rows { .. } | Fault::Empty => matches!(violation, V::Shape),
        Fault::Rate { .. } => matches!(violation, V::Rate { .. }),
        Fault::Collision { .. } => matches!(violation, V::Collision { .. }),
    }
}

/// A configuration inside the joint limits where the arm itself collides (so also with
/// the ring held, before release), found by a seeded search.
fn colliding_pose(setup: &Setup, collision: &CollisionModel) -> JointVector {
    let (lower, upper) = setup.robot.position_limits();
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    for _ in 0..10_000 {
        let q: JointVector = std::array::from_fn(|j| rng.random_range(lower[j]..upper[j]));
        if collision.first_collision_without_ring(&q).is_some() {
            return q;
        }
    }
    panic!("no colliding configuration in 10 000 draws");
}

#[test]
fn valid_throws_pass_and_every_corruption_is_refused_with_its_reason() {
    let setup = Setup::load_default().unwrap();
    let collision = CollisionModel::new(&setup, &CollisionConfig::default()).unwrap();
    let mut config = PipelineConfig::default();
    config.stability.enabled = false;
    let planner = Planner::new(&setup, &collision, config, None).unwrap();
    let range = TargetRange::new(1.0, 2.5, 0.5).unwrap();
    let motions: Vec<(JointTrajectory, usize)> = (0..6)
        .map(|i| {
            let t = planner.plan(21, i, &range).unwrap();
            let (request, _) = request_from_params(&setup, &t.params, t.state.target_xy);
            (request.trajectory, request.release_step)
        })
        .collect();
    for (i, (traj, release)) in motions.iter().enumerate() {
        check_motion(&setup, &collision, *release, traj)
            .unwrap_or_else(|e| panic!("valid throw {i} refused: {e}"));
    }
    let collide = colliding_pose(&setup, &collision);
    let stride = collision_stride(&setup.scene);
    let scale: u32 = std::env::var("DAMMP_FUZZ_SCALE")
        .ok()
        .map(|s| s.parse().expect("DAMMP_FUZZ_SCALE must be a whole number"))
        .unwrap_or(1);
    let config = Config {
        cases: 400 * scale.max(1),
        failure_persistence: None,
        ..Config::default()
    };
    let mut runner =
        TestRunner::new_with_rng(config, TestRng::deterministic_rng(RngAlgorithm::ChaCha));
    let tried = std::cell::Cell::new(0usize);
    runner
        .run(&(0..motions.len(), fault()), |(k, fault)| {
            let (mut traj, release) = motions[k].clone();
            corrupt(&setup, &collide, stride, &mut traj, &fault);
            tried.set(tried.get() + 1);
            match check_motion(&setup, &collision, release, &traj) {
                Ok(()) => Err(TestCaseError::fail(format!(
                    "{fault:?} on throw {k} was accepted"
                ))),
                Err(v) if matches(&fault, &v) => Ok(()),
                Err(v) => Err(TestCaseError::fail(format!(
                    "{fault:?} refused for another reason: {v}"
                ))),
            }
        })
        .unwrap();
    eprintln!(
        "{} valid throws accepted; {} corrupted motions refused with their reason",
        motions.len(),
        tried.get()
    );
    assert!(tried.get() >= 400, "only {} cases ran", tried.get());
}
