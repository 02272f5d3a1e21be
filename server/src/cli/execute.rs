//! `dammp execute`, `dammp test-throw` and `dammp bench sim`: playing exported throws
//! on the execution backends and timing the simulator.

use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Subcommand;
use dammp_shared::stats::Rate;
use dammp_shared::vocab::Backend;
use serde_json::json;

use super::output::{AppError, Report};
use dammp_app::{build_backend, ErrorKind};
use dammp_core::config::Setup;
use dammp_core::simulation::test_throws::{build_throws, BuiltThrow};
use dammp_core::simulation::{
    document_request, export_document, fly_ring_only, read_document, Drag, ExecutionBackend,
    ExportedThrow, RingState, SimBackend, SimConfig, ThrowRequest,
};
use dammp_store::DataHome;

#[derive(Debug, Subcommand)]
pub enum BenchCommand {
    /// Planned throws per second per core and the time split between the stages.
    Plan(super::bench_plan::BenchPlanArgs),
    /// Timings of autoencoder training, flow training and sampling (candle CPU).
    Learn(super::bench_learn::BenchLearnArgs),
    /// Throughput and latency of `sim` throw requests to the HTTP server at several
    /// client counts.
    Serve(super::bench_serve::BenchServeArgs),
    /// A bounded soak of the HTTP server on loopback: concurrent clients mixing throws,
    /// reads, job starts and event streams; 5xx answers, lost trials, memory and open
    /// files over time, and request latency while hundreds of event streams are open.
    Soak(super::bench_soak::BenchSoakArgs),
    /// Planning throughput of `dammp slurm plan` arrays of one and more tasks on the
    /// cluster `SLURM_CONF` names, and the cost of a task beyond its work.
    Slurm(super::bench_slurm::BenchSlurmArgs),
    /// Rows per second that N concurrent writers store into the store `--store`
    /// names (SQLite or PostgreSQL), each with its own connection.
    Store(super::bench_store::BenchStoreArgs),
    /// The camera step: time to detect the ring in one 640x480 frame, and the errors
    /// on rendered placements and flights against their truth.
    Detect(super::bench_detect::BenchDetectArgs),
    /// Simulated throws per second and steps per second of the `sim` backend.
    Sim {
        /// Number of built throws to time (targets spread over 1.5-2.0 m).
        #[arg(long, default_value_t = 20)]
        throws: usize,
        /// Seed of the throw builder.
        #[arg(long, default_value_t = 0)]
        seed: u64,
    },
}

/// Reads and validates a `dammp.joint_trajectory.v1` file.
pub fn read_throw(setup: &Setup, path: &Path) -> Result<ExportedThrow, AppError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| AppError::invalid(format!("cannot read {}: {e}", path.display())))?;
    read_document(&text, &setup.robot, &setup.scene)
        .map_err(|e| AppError::invalid(format!("{}: {e}", path.display())))
}

/// `dammp execute`.
pub fn execute(
    trajectory: &Path,
    which: Backend,
    drag: Drag,
    seed: u64,
) -> Result<Report, AppError> {
    let setup = Setup::load_default()?;
    let throw = read_throw(&setup, trajectory)?;
    // The reader checked the limits; the full safety check (collisions included, the
    // one every backend's motion passes) runs before anything moves.
    let parts = dammp_app::PlannerParts::new(setup)?;
    let backend = build_backend(&parts.setup, which)?;
    let e = parts.execute(backend.as_ref(), &document_request(&throw), seed, drag)?;
    let json = serde_json::to_value(e.result()).expect("plain data");
    let text = format!(
        "{} (drag {}, seed {}): landed at [{:.4}, {:.4}] m, target [{:.4}, {:.4}] m, error {:.4} m: {}\nmax tracking error {:.5} rad",
        e.backend,
        e.drag.name(),
        e.seed,
        e.landing.xy[0],
        e.landing.xy[1],
        e.target[0],
        e.target[1],
        e.error_m,
        if e.success { "success" } else { "miss" },
        e.max_tracking_error_rad
    );
    Ok(Report { json, text })
}

/// `dammp test-throw`: a built (not planned) throw as a `dammp.joint_trajectory.v1`
/// file, for trying the backends and cross-checking simulators.
pub fn test_throw(
    r_m: f64,
    index: usize,
    seed: u64,
    out: Option<&PathBuf>,
) -> Result<Report, AppError> {
    dammp_shared::target::check_distance(r_m)
        .map_err(|e| AppError::invalid(format!("--r: {e}")))?;
    if index >= 100 {
        return Err(AppError::invalid("--index must be below 100"));
    }
    let setup = Setup::load_default()?;
    let throws = build_throws(&setup.robot, &setup.scene, r_m, index + 1, seed);
    let t = throws.get(index).ok_or_else(|| {
        AppError::new(ErrorKind::NoSolution, "not enough feasible release states")
    })?;
    let exported = export_document(&setup.robot, &setup.scene, &t.request, &t.planned_release);
    let text = exported.to_json_pretty();
    match out {
        Some(path) => {
            std::fs::write(path, &text).map_err(|e| {
                AppError::new(
                    ErrorKind::Io,
                    format!("cannot write {}: {e}", path.display()),
                )
            })?;
            Ok(Report {
                json: json!({"written": path, "release_step": t.request.release_step, "steps": t.request.trajectory.len()}),
                text: format!(
                    "wrote {} ({} steps, release at {})",
                    path.display(),
                    t.request.trajectory.len(),
                    t.request.release_step
                ),
            })
        }
        None => Ok(Report {
            json: serde_json::to_value(&exported).expect("plain data"),
            text,
        }),
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
}

/// `dammp bench sim`.
pub fn bench(home: &DataHome, command: BenchCommand, as_json: bool) -> Result<Report, AppError> {
    let (throws, seed) = match command {
        BenchCommand::Slurm(args) => return super::bench_slurm::run(home, args),
        BenchCommand::Store(args) => return super::bench_store::run(home, args),
        BenchCommand::Sim { throws, seed } => (throws, seed),
        BenchCommand::Plan(args) => return super::bench_plan::run(args),
        BenchCommand::Learn(args) => return super::bench_learn::run(args),
        BenchCommand::Serve(args) => return super::bench_serve::run(args, as_json),
        BenchCommand::Soak(args) => return super::bench_soak::run(args, as_json),
        BenchCommand::Detect(args) => return super::bench_detect::run(args),
    };
    if throws == 0 || throws > 1000 {
        return Err(AppError::invalid("--throws must be in 1..=1000"));
    }
    let setup = Setup::load_default()?;
    let config = SimConfig::load(&setup.assets_dir)
        .map_err(|e| AppError::from_source(ErrorKind::Config, e))?;
    let built: Vec<BuiltThrow> = (0..throws)
        .map(|i| 1.5 + 0.5 * (i as f64 + 0.5) / throws as f64)
        .enumerate()
        .filter_map(|(i, r)| build_throws(&setup.robot, &setup.scene, r, 1, seed + i as u64).pop())
        .collect();
    let sim = SimBackend::new(setup.scene.clone(), setup.robot.clone(), config.clone());
    let requests: Vec<&ThrowRequest> = built.iter().map(|t| &t.request).collect();
    // Warm-up (allocations, caches), then the timed runs.
    if let Some(r) = requests.first() {
        sim.execute(r, 0, Drag::Off)
            .map_err(|e| AppError::from_source(ErrorKind::Execution, e))?;
    }
    let mut ms = Vec::new();
    let mut steps = 0usize;
    let mut tracking = Vec::new();
    let mut successes = 0usize;
    let start = Instant::now();
    for r in &requests {
        let t0 = Instant::now();
        let (e, stats) = sim
            .execute_with_stats(r, 0, Drag::Off)
            .map_err(|e| AppError::from_source(ErrorKind::Execution, e))?;
        ms.push(t0.elapsed().as_secs_f64() * 1e3);
        steps += stats.steps;
        tracking.push(e.max_tracking_error_rad);
        successes += usize::from(e.success);
    }
    let total_s = start.elapsed().as_secs_f64();
    // Ring-only flight of the same releases, to split arm phase and flight phase.
    let t0 = Instant::now();
    for t in &built {
        let p = t.planned_release;
        let state = RingState {
            position: p.position_m.into(),
            velocity: p.velocity_m_per_s.into(),
            angular_velocity: p.angular_velocity_rad_per_s.into(),
        };
        fly_ring_only(
            &setup.scene,
            &config,
            &state,
            &dammp_core::simulation::DragLaw::NONE,
        );
    }
    let flight_ms = t0.elapsed().as_secs_f64() * 1e3 / built.len().max(1) as f64;
    let n = requests.len() as f64;
    let rate = Rate::new(successes, requests.len());
    let json = json!({
        "throws": requests.len(),
        "throws_per_s": n / total_s,
        "steps_per_s": steps as f64 / total_s,
        "ms_per_throw_median": median(ms.clone()),
        "ms_per_throw_mean": total_s * 1e3 / n,
        "steps_per_throw_mean": steps as f64 / n,
        "ring_only_flight_ms": flight_ms,
        "max_tracking_error_rad": tracking.iter().copied().fold(0.0, f64::max),
        "median_tracking_error_rad": median(tracking.clone()),
        "success_rate_no_drag": successes as f64 / n,
        "successes_no_drag": rate.successes,
        "success_ci95_no_drag": rate.ci95,
        "solver": {"substeps": config.solver.substeps, "pgs_iterations": config.solver.pgs_iterations},
    });
    let text = format!(
        "sim: {} throws, {:.1} throws/s, {:.0} steps/s, {:.2} ms/throw median ({:.0} steps/throw), ring-only flight {:.2} ms\ntracking error max {:.5} rad, median {:.5} rad; {} land within the success radius (no drag)",
        requests.len(),
        n / total_s,
        steps as f64 / total_s,
        median(ms),
        steps as f64 / n,
        flight_ms,
        tracking.iter().copied().fold(0.0, f64::max),
        median(tracking),
        rate.label()
    );
    Ok(Report { json, text })
}
