//! Measures the goal-manifold sampler and the collision model: acceptance rate of every
//! filter, accepted throw states per second on one core, and nanoseconds per collision
//! check.
//!
//! `cargo run --release -p dammp-core --example goal_manifold -- [N] [wide]`
//! draws N feasible throw states (default 300) for targets r ~ U[1.0, 2.5] m,
//! alpha = 0, with the default sampling region (or the wider one, `GoalManifoldConfig::wide`); with
//! `collision`, only the collision timing runs.

use std::time::Instant;

use dammp_core::collision::{CollisionConfig, CollisionModel};
use dammp_core::config::Setup;
use dammp_core::kinematics::{polish_config, AnalyticIk, IkConfig, IkSolver};
use dammp_core::planning::{GoalManifold, GoalManifoldConfig, QuickRejectConfig, SamplingStats};
use dammp_shared::vocab::PLAN_RANGE_M;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args.get(1).map(|s| s.parse()).transpose()?.unwrap_or(300);
    let wide = args.iter().any(|a| a == "wide");
    let setup = Setup::load_default()?;
    let collision = CollisionModel::new(&setup, &CollisionConfig::default())?;
    let config = if wide {
        GoalManifoldConfig::wide()
    } else {
        GoalManifoldConfig::default()
    };
    let sampler = GoalManifold::new(&setup, &collision, config)?;
    let quick = QuickRejectConfig::default();
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut stats = SamplingStats::default();
    let mut releases = Vec::new();
    let start = Instant::now();
    let n = if args.iter().any(|a| a == "collision") {
        0
    } else {
        n
    };
    for _ in 0..n {
        let r = rng.random_range(PLAN_RANGE_M.0..PLAN_RANGE_M.1);
        let state = sampler.sample(r, 0.0, &quick, 100_000, &mut rng, &mut stats)?;
        releases.push(state.q_release);
    }
    let secs = start.elapsed().as_secs_f64();
    if n > 0 {
        println!("region: {}", if wide { "wide" } else { "default" });
        println!(
        "{} accepted of {} candidates ({:.1}%), {:.1} accepted/s, {:.1} candidates/s on one core",
        stats.accepted,
        stats.candidates,
        100.0 * stats.acceptance_rate(),
        stats.accepted as f64 / secs,
        stats.candidates as f64 / secs
    );
        for (name, reached, rate) in stats.filter_pass_rates() {
            println!(
                "  {name:<24} reached by {reached:>7}  passes {:>5.1}%",
                100.0 * rate
            );
        }
        println!("{}", serde_json::to_string(&stats)?);
    }

    if n > 0 {
        bands(&setup, &collision, &quick);
    }
    let (lo, hi) = setup.robot.position_limits();
    let qs: Vec<[f64; 6]> = (0..200_000)
        .map(|_| std::array::from_fn(|i| rng.random_range(lo[i]..hi[i])))
        .collect();
    let start = Instant::now();
    let hits = qs.iter().filter(|q| collision.config_collides(q)).count();
    let ns = start.elapsed().as_secs_f64() * 1e9 / qs.len() as f64;
    println!(
        "collision check: {ns:.0} ns per random configuration ({:.1}% colliding)",
        100.0 * hits as f64 / qs.len() as f64
    );
    if n > 0 {
        let start = Instant::now();
        let reps = 200;
        for _ in 0..reps {
            for q in &releases {
                assert!(!collision.config_collides(q));
            }
        }
        let ns = start.elapsed().as_secs_f64() * 1e9 / (reps * releases.len()) as f64;
        println!("collision check: {ns:.0} ns per accepted release configuration (all free)");
        ik_costs(&setup, &qs[..2000]);
    }
    Ok(())
}

/// Acceptance of single candidates by target distance and by spin.
fn bands(setup: &Setup, collision: &CollisionModel, quick: &QuickRejectConfig) {
    let pi = std::f64::consts::PI;
    let rate = |config: GoalManifoldConfig, r: [f64; 2]| {
        let sampler = GoalManifold::new(setup, collision, config).expect("valid config");
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let n = 2000;
        let ok = (0..n)
            .filter(|_| {
                let aim = sampler
                    .aim(rng.random_range(r[0]..r[1]), 0.0)
                    .expect("valid");
                sampler.sample_candidate(&aim, quick, &mut rng).is_ok()
            })
            .count();
        100.0 * ok as f64 / n as f64
    };
    for r in [[1.0, 1.25], [1.75, 2.0], [2.25, 2.5]] {
        let pct = rate(GoalManifoldConfig::default(), r);
        println!(
            "  r in [{:.2}, {:.2}] m: {pct:.1}% of candidates accepted",
            r[0], r[1]
        );
    }
    for w in [[1.5, 1.75], [2.75, 3.0]] {
        let config = GoalManifoldConfig {
            spin_rad_per_s: [w[0] * pi, w[1] * pi],
            ..GoalManifoldConfig::default()
        };
        let pct = rate(config, [PLAN_RANGE_M.0, PLAN_RANGE_M.1]);
        println!(
            "  w_z in [{:.2}, {:.2}] pi rad/s: {pct:.1}% accepted",
            w[0], w[1]
        );
    }
}

/// Time per pose of the analytic branches (all of them, polished) and of one
/// random-restart damped-least-squares solution, on poses from random configurations.
fn ik_costs(setup: &Setup, qs: &[[f64; 6]]) {
    let robot = &setup.robot;
    let poses: Vec<_> = qs.iter().map(|q| robot.fk_tcp(q)).collect();
    let analytic = AnalyticIk::new(robot).expect("spherical wrist");
    let polish = IkSolver::new(robot, polish_config());
    let random = IkSolver::new(robot, IkConfig::default());
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let start = Instant::now();
    let mut solved = 0;
    let mut branches = 0;
    for p in &poses {
        let sols = analytic.solve_all(p, &polish, &mut rng);
        solved += usize::from(!sols.is_empty());
        branches += sols.len();
    }
    let us = start.elapsed().as_secs_f64() * 1e6 / poses.len() as f64;
    println!(
        "analytic IK: {us:.1} us per pose, {:.1}% solved, {:.2} solutions per pose",
        100.0 * solved as f64 / poses.len() as f64,
        branches as f64 / poses.len() as f64
    );
    let start = Instant::now();
    let mut solved = 0;
    for p in &poses {
        solved += usize::from(random.solve(p, None, &mut rng).is_ok());
    }
    let us = start.elapsed().as_secs_f64() * 1e6 / poses.len() as f64;
    println!(
        "random-restart IK: {us:.1} us per pose, {:.1}% solved (one solution)",
        100.0 * solved as f64 / poses.len() as f64
    );
}
