//! The `dammp` command line. Global flags (`--data`, `--json`) are accepted before or
//! after the subcommand.

mod datasets;
mod output;
mod robot;
mod steer;

use std::path::PathBuf;

use clap::{Parser, Subcommand};

pub use output::{CliError, Report};

/// DA-MMP ring-tossing workbench.
#[derive(Debug, Parser)]
#[command(name = "dammp", version, about)]
pub struct Cli {
    /// Data directory holding the SQLite database and artifacts.
    #[arg(long, global = true, env = "DAMMP_DATA", default_value = "data")]
    pub data: PathBuf,
    /// Print one JSON object (or JSON lines for streaming commands) on stdout.
    #[arg(long, global = true)]
    pub json: bool,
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
}

/// Runs a parsed command line and returns the process exit code.
pub fn run(cli: Cli) -> i32 {
    let result = match cli.command {
        Command::Robot { command } => robot::run(command),
        Command::Datasets => datasets::list(&cli.data),
        Command::Dataset { command } => datasets::run(&cli.data, command),
        Command::Steer => return steer::run(std::io::stdin().lock(), std::io::stdout().lock()),
    };
    output::emit(result, cli.json)
}
