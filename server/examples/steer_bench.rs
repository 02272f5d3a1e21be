//! Times DIMT steering on seeded random six-joint problems with the A1's limits.
//!
//! Run: `cargo run --release -p dammp-server --example steer_bench [N]`.

use std::hint::black_box;
use std::time::Instant;

use dammp_server::config::Setup;
use dammp_server::planning::{steer, sync_time, SteerProblem};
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
    Ok(())
}
