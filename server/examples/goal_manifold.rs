//! Measures the goal-manifold sampler and the collision model: acceptance rate of every
//! filter, accepted throw states per second on one core, and nanoseconds per collision
//! check.
//!
//! `cargo run --release -p dammp-server --example goal_manifold -- [N] [wide]`
//! draws N feasible throw states (default 300) for targets r ~ U[1.0, 2.5] m,
//! alpha = 0, with the default sampling region (or the brief's wider one).

use std::time::Instant;

use dammp_server::config::Setup;
use dammp_server::planning::{
    CollisionConfig, CollisionModel, GoalManifold, GoalManifoldConfig, QuickRejectConfig,
    SamplingStats,
};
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
    let start = Instant::now();
    for _ in 0..n {
        let r = rng.random_range(1.0..2.5);
        sampler.sample(r, 0.0, &quick, 100_000, &mut rng, &mut stats)?;
    }
    let secs = start.elapsed().as_secs_f64();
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

    let (lo, hi) = setup.robot.position_limits();
    let qs: Vec<[f64; 6]> = (0..20_000)
        .map(|_| std::array::from_fn(|i| rng.random_range(lo[i]..hi[i])))
        .collect();
    let start = Instant::now();
    let hits = qs.iter().filter(|q| collision.config_collides(q)).count();
    let ns = start.elapsed().as_secs_f64() * 1e9 / qs.len() as f64;
    println!(
        "collision check: {ns:.0} ns per random configuration ({:.1}% colliding)",
        100.0 * hits as f64 / qs.len() as f64
    );
    Ok(())
}
