//! The `dammp` command line. Global flags (`--data`, `--store`, `--json`) are accepted before or
//! after the subcommand.

mod bench_detect;
mod bench_learn;
mod bench_plan;
mod bench_serve;
mod bench_slurm;
mod bench_soak;
mod bench_soak_memory;
mod bench_store;
mod calibrate;
mod collect;
mod datasets;
mod detect_landing;
pub(crate) mod eval_ae;
pub(crate) mod evaluate;
pub(crate) mod execute;
mod export;
mod import;
pub(crate) mod learn;
pub(crate) mod output;
pub(crate) mod plan;
mod reproduce;
mod robot;
mod serve;
mod slurm;
mod steer;
pub(crate) mod throw;
mod users;

use std::io::Write;
use std::path::PathBuf;

use clap::{Parser, Subcommand};
use dammp_shared::vocab::{Backend, Drag};
use dammp_store::DataHome;

pub use output::{AppError, Report};

pub(crate) use dammp_app::request::vocab;

/// DA-MMP ring-tossing workbench.
#[derive(Debug, Parser)]
#[command(name = "dammp", version, about)]
pub struct Cli {
    /// Data directory holding the model files, reports and (by default) the SQLite
    /// database.
    #[arg(long, global = true, env = "DAMMP_DATA", default_value = "data")]
    pub data: PathBuf,
    /// Where the records live: a `postgres://user:password@host:port/database` URL (a
    /// store that several processes and hosts share), or the path of an SQLite file.
    /// Without it, `dammp.sqlite` in the data directory.
    #[arg(long, global = true, env = "DAMMP_STORE")]
    pub store: Option<String>,
    /// Print one JSON object (or JSON lines for streaming commands) on stdout.
    #[arg(long, global = true)]
    pub json: bool,
    /// Exit when standard input closes (set by the server for the jobs it runs, so a
    /// stopped server leaves no work behind).
    #[arg(long, global = true, hide = true)]
    pub lifeline: bool,
    /// Run at a lower CPU priority (`nice` 0-19; the server's jobs run at its
    /// `--job-nice`).
    #[arg(long, global = true, value_parser = clap::value_parser!(u8).range(0..=19))]
    pub nice: Option<u8>,
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// The robot model: joints and limits, forward and inverse kinematics.
    Robot {
        #[command(subcommand)]
        command: robot::RobotCommand,
    },
    /// Write a stored throw as a `dammp.joint_trajectory.v1` JSON file.
    ExportTrajectory(export::ExportArgs),
    /// Store the landing a camera measured for an exported throw run on a real arm.
    ImportLanding(import::ImportArgs),
    /// The ring's landing and the peg from camera frames: one frame of a ring lying in
    /// a known plane (`--plane-z`), or a flight's frames (`--fps`, optional 16-bit
    /// depth) whose track crosses the peg-top plane z = 0.1 m. Exit code 0 whether or
    /// not a ring is found (`reason` says why not); non-zero only for bad input.
    DetectLanding(detect_landing::DetectLandingArgs),
    /// List the trials of a trial set (executed throws with their measured landings).
    Trials { name: String },
    /// Plan a dataset of throws (resumes an interrupted one).
    Plan(dammp_app::dataset::PlanRequest),
    /// List the datasets of planned throws.
    Datasets,
    /// Inspect one dataset.
    Dataset {
        #[command(subcommand)]
        command: datasets::DatasetCommand,
    },
    /// DIMT steering of JSON lines on stdin ({"q0","v0","q1","v1","vmax","amax"}, any
    /// number of joints): per line, the synchronised minimum duration and each joint's
    /// phases (switch_times, accelerations, durations), as JSON with or without --json.
    Steer,
    /// Execute a `dammp.joint_trajectory.v1` throw on a backend and report the landing.
    Execute {
        /// The throw file (`dammp.joint_trajectory.v1` JSON).
        #[arg(long)]
        trajectory: PathBuf,
        #[arg(long, value_parser = vocab::<Backend>())]
        backend: Backend,
        /// Air drag (dv/dt = -d v (1 + |v|), the simulator's damping rule). Default on: a single execution is an
        /// evaluation; data collection passes off. `reality` always has its air.
        #[arg(long, value_parser = vocab::<Drag>(), default_value = "on")]
        drag: Drag,
        /// Seed of the backend's randomness.
        #[arg(long, default_value_t = 0)]
        seed: u64,
    },
    /// Write a built (unplanned) test throw as a `dammp.joint_trajectory.v1` file.
    TestThrow {
        /// Target distance on the x axis, m.
        #[arg(long, default_value_t = 1.8)]
        r: f64,
        /// Which of the seeded candidates (0-based).
        #[arg(long, default_value_t = 0)]
        index: usize,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Output file (stdout when absent).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Benchmarks.
    Bench {
        #[command(subcommand)]
        command: execute::BenchCommand,
    },
    /// Train the manifold autoencoder on a dataset of planned throws (resumes).
    TrainAe(dammp_app::training::TrainAeRequest),
    /// Plan throws, execute them on a backend and store the trials for the flow.
    Collect(dammp_app::collection::CollectRequest),
    /// Train the latent conditional flow of a model on a trial set (resumes).
    TrainFm(dammp_app::training::TrainFmRequest),
    /// Learn from executed throws: they join the flow's trials, the landing model refits
    /// and the flow fine-tunes on old and new trials together (resumes).
    Adapt(dammp_app::adaptation::AdaptRequest),
    /// Throw at a target with DA-MMP or a motion-planning baseline (executed, not stored).
    Throw(throw::ThrowArgs),
    /// Reconstruction RMSE, LRE and MSSD of a trained autoencoder on a dataset.
    EvalAe(dammp_app::reconstruction::EvalAeRequest),
    /// Success rates of DA-MMP and motion planning on the same random targets, by seed.
    Evaluate(dammp_app::evaluation::EvaluateRequest),
    /// The `reality` stand-in's calibration figures from motion-planning throws: bias,
    /// spread across plans, spread of one plan repeated, and Table I's baselines.
    CalibrateReality(calibrate::CalibrateArgs),
    /// Reproduce the paper's section IV (Tables I-III, ablation, scatter, generalization) the sample-efficiency and adaptation studies as a report
    Reproduce(reproduce::ReproduceArgs),
    /// Serve the web app and the REST API (`/api`, OpenAPI at `/api/openapi.json`).
    Serve(serve::ServeArgs),
    /// Run work as a Slurm job array on a cluster: each task does its shard of it
    /// (`--shard K/N`) on the same store.
    Slurm {
        #[command(subcommand)]
        command: slurm::SlurmCommand,
    },
    /// Add a user with a role to a token file for `dammp serve --tokens` (or give an
    /// existing one a new role and token); prints the new token once.
    AddUser(users::AddUserArgs),
}

/// Runs a parsed command line and returns the process exit code.
pub fn run(cli: Cli) -> i32 {
    // First, before any thread starts: threads inherit the priority.
    if let Some(n) = cli.nice {
        lower_priority(n);
    }
    if cli.lifeline {
        watch_lifeline();
    }
    let home = match DataHome::new(&cli.data, cli.store.as_deref()) {
        Ok(home) => home,
        Err(e) => return output::emit(Err(e.into()), cli.json),
    };
    let result = match cli.command {
        Command::Robot { command } => robot::run(command),
        Command::ExportTrajectory(args) => export::run(&home, args),
        Command::ImportLanding(args) => import::run(&home, args),
        Command::DetectLanding(args) => detect_landing::run(args),
        Command::Trials { name } => import::list_trials(&home, &name),
        Command::Plan(args) => plan::run(&home, cli.json, args),
        Command::Datasets => datasets::list(&home),
        Command::Dataset { command } => datasets::run(&home, command),
        Command::Steer => return steer::run(std::io::stdin().lock(), std::io::stdout().lock()),
        Command::Execute {
            trajectory,
            backend,
            drag,
            seed,
        } => execute::execute(&trajectory, backend, drag, seed),
        Command::TestThrow {
            r,
            index,
            seed,
            out,
        } => execute::test_throw(r, index, seed, out.as_ref()),
        Command::Bench { command } => execute::bench(&home, command, cli.json),
        Command::TrainAe(args) => learn::train_ae(&home, cli.json, args),
        Command::Collect(args) => collect::run(&home, cli.json, args),
        Command::TrainFm(args) => learn::train_fm(&home, cli.json, args),
        Command::Adapt(args) => learn::adapt(&home, cli.json, args),
        Command::Throw(args) => throw::throw(&home, args),
        Command::EvalAe(args) => eval_ae::run(&home, args),
        Command::Evaluate(args) => evaluate::run(&home, cli.json, args),
        Command::CalibrateReality(args) => calibrate::run(cli.json, args),
        Command::Reproduce(args) => reproduce::run(&home, cli.json, args),
        Command::Serve(args) => serve::run(&home, cli.json, args),
        Command::Slurm { command } => slurm::run(&home, cli.json, command),
        Command::AddUser(args) => users::add_user(args),
    };
    output::emit(result, cli.json)
}

/// Lowers the CPU priority of this process before it starts any thread (threads
/// inherit it): by `n` niceness steps from the default.
fn lower_priority(n: u8) {
    #[cfg(unix)]
    {
        if let Err(e) = rustix::process::setpriority_process(None, i32::from(n)) {
            let _ = writeln!(
                std::io::stderr(),
                "dammp: cannot lower the CPU priority: {e}"
            );
        }
    }
    #[cfg(not(unix))]
    let _ = n;
}

/// Exits the process once standard input reaches its end (the parent went away).
fn watch_lifeline() {
    std::thread::spawn(|| {
        let mut sink = Vec::new();
        let _ = std::io::Read::read_to_end(&mut std::io::stdin().lock(), &mut sink);
        // The parent's end of standard error may be gone too: never panic writing it.
        let _ = writeln!(std::io::stderr(), "dammp: parent process gone, stopping");
        std::process::exit(130);
    });
}
