//! Times DIMT steering on seeded random six-joint problems with the A1's limits, and
//! DIMT-RRT plus shortcut smoothing on a six-joint wind-up blocked by a joint-space ball.
//!
//! Run: `cargo run --release -p dammp-core --example steer_bench [N]`.

use std::hint::black_box;
use std::time::Instant;

use dammp_core::config::Setup;
use dammp_core::planning::{
    plan_dimt_rrt, shortcut, steer, sync_time, JointLimits, JointSpaceState, RrtConfig,
    ShortcutConfig, SteerProblem,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

struct Problem {
    q0: [f64; 6],
    v0: [f64; 6],
    q1: [f64; 6],
    v1: [f64; 6],
}

fn as_problem<'a>(p: &'a Problem, v_max: &'a [f64], a_max: &'a [f64]) -> SteerProblem<'a> {
    SteerProblem {
        q0: &p.q0,
        v0: &p.v0,
        q1: &p.q1,
        v1: &p.v1,
        v_max,
        a_max,
    }
}

fn main() -> anyhow::Result<()> {
    let n: usize = std::env::args().nth(1).map_or(Ok(100_000), |s| s.parse())?;
    let setup = Setup::load_default()?;
    let (lo, hi) = setup.robot.position_limits();
    let v_max = setup.robot.velocity_limits();
    let a_max = setup.scene.robot.acceleration_limits;
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let state = |rng: &mut ChaCha8Rng| -> ([f64; 6], [f64; 6]) {
        (
            std::array::from_fn(|j| rng.random_range(lo[j]..hi[j])),
            std::array::from_fn(|j| rng.random_range(-1.0..1.0) * v_max[j]),
        )
    };
    let problems: Vec<Problem> = (0..n)
        .map(|_| {
            let (q0, v0) = state(&mut rng);
            let (q1, v1) = state(&mut rng);
            Problem { q0, v0, q1, v1 }
        })
        .collect();
    for round in 0..3 {
        let clock = Instant::now();
        let mut total = 0.0;
        for p in &problems {
            total += steer(black_box(&as_problem(p, &v_max, &a_max)))?.duration_s();
        }
        let steer_us = clock.elapsed().as_secs_f64() * 1e6 / n as f64;
        let clock = Instant::now();
        for p in &problems {
            total += sync_time(black_box(&as_problem(p, &v_max, &a_max)))?;
        }
        let time_us = clock.elapsed().as_secs_f64() * 1e6 / n as f64;
        println!(
            "round {round}: {n} six-joint problems: steer {steer_us:.3} us each, \
             sync_time only {time_us:.3} us each (mean T {:.3} s)",
            total / (2 * n) as f64
        );
    }
    rrt_bench(&JointLimits::for_robot(&setup.robot, &a_max)?)
}

/// Start at rest, release at the same configuration with a throw-sized velocity; a
/// ball of radius 0.05 rad sits on the direct wind-up's farthest point.
fn rrt_bench(limits: &JointLimits) -> anyhow::Result<()> {
    let q = vec![0.3, 1.2, -1.0, 0.4, 0.2, -0.3];
    let start = JointSpaceState {
        q: q.clone(),
        v: vec![0.0; 6],
    };
    let goal = JointSpaceState {
        q: q.clone(),
        v: vec![2.5, -1.0, 0.8, 4.0, 0.5, -0.6],
    };
    let direct = limits.steer(&q, &start.v, &q, &goal.v)?;
    let far = (0..=1000)
        .map(|k| direct.state_at(direct.duration_s() * k as f64 / 1000.0).0)
        .max_by(|a, b| dist2(a, &q).total_cmp(&dist2(b, &q)))
        .unwrap();
    let valid = |x: &[f64]| dist2(x, &far) > 0.09 * 0.09;
    let (mut solved, mut samples, mut plan_s, mut smooth_s) = (0, 0, 0.0, 0.0);
    let (mut before, mut after) = (0.0, 0.0);
    let seeds = 200;
    for seed in 0..seeds {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let clock = Instant::now();
        let result = plan_dimt_rrt(
            &start,
            &goal,
            limits,
            &valid,
            &RrtConfig::default(),
            &mut rng,
        );
        plan_s += clock.elapsed().as_secs_f64();
        if let Ok(sol) = result {
            solved += 1;
            samples += sol.stats.samples_used;
            let clock = Instant::now();
            let (smooth, _) = shortcut(
                &sol.trajectory,
                limits,
                &valid,
                &ShortcutConfig::default(),
                &mut rng,
            )?;
            smooth_s += clock.elapsed().as_secs_f64();
            before += sol.trajectory.duration_s();
            after += smooth.duration_s();
        }
    }
    let k = solved.max(1) as f64;
    println!(
        "DIMT-RRT, blocked wind-up: solved {solved}/{seeds}, {:.1} samples, {:.2} ms per attempt; \
         smoothing {:.2} ms, duration {:.3} s -> {:.3} s (direct {:.3} s)",
        samples as f64 / k,
        plan_s * 1e3 / seeds as f64,
        smooth_s * 1e3 / k,
        before / k,
        after / k,
        direct.duration_s()
    );
    Ok(())
}

fn dist2(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum()
}
