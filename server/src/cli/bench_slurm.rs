//! `dammp bench slurm`: planning throughput of `dammp slurm plan` job arrays of one and
//! more tasks (one core each) on the cluster `SLURM_CONF` names, and what a task costs
//! beyond its work (scheduling, start, store connection, planner set-up).
//!
//! Each array plans a fresh dataset in its own directory under the data directory (a
//! file system the nodes share), with its records in that directory's own SQLite file;
//! the directories are removed at the end.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use clap::Args;
use serde_json::{json, Value};

use super::output::{AppError, Report};
use dammp_app::ErrorKind;
use dammp_store::DataHome;

#[derive(Debug, Args)]
pub struct BenchSlurmArgs {
    /// Throws each array plans.
    #[arg(long, default_value_t = 400)]
    pub n: usize,
    /// Task counts to time, comma-separated (each task on one core).
    #[arg(long, value_delimiter = ',', default_value = "1,2")]
    pub tasks: Vec<usize>,
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
}

/// One array's figures.
struct Timed {
    wall_s: f64,
    stored: u64,
}

/// Runs `dammp slurm plan ... --wait` into a fresh directory under `root`.
fn array(exe: &Path, root: &Path, n: usize, tasks: usize, seed: u64) -> Result<Timed, AppError> {
    let dir = root.join(format!("tasks-{tasks}-n-{n}"));
    let start = Instant::now();
    let out = Command::new(exe)
        .env_remove("DAMMP_STORE")
        .arg("--data")
        .arg(&dir)
        .args(["--json", "slurm", "plan", "--dataset", "bench"])
        .args(["--n", &n.to_string(), "--seed", &seed.to_string()])
        .args([
            "--tasks",
            &tasks.to_string(),
            "--cpus-per-task",
            "1",
            "--wait",
        ])
        .output()
        .map_err(|e| AppError::from_source(ErrorKind::Bench, e))?;
    let wall_s = start.elapsed().as_secs_f64();
    let last: Value = String::from_utf8_lossy(&out.stdout)
        .lines()
        .last()
        .and_then(|l| serde_json::from_str(l).ok())
        .unwrap_or(Value::Null);
    if !out.status.success() || last["missing"] != 0 {
        return Err(AppError::new(
            ErrorKind::Bench,
            format!(
                "the {tasks}-task array did not complete: {} {}",
                String::from_utf8_lossy(&out.stdout).trim(),
                String::from_utf8_lossy(&out.stderr).trim()
            ),
        ));
    }
    Ok(Timed {
        wall_s,
        stored: last["stored"].as_u64().unwrap_or(0),
    })
}

pub fn run(home: &DataHome, args: BenchSlurmArgs) -> Result<Report, AppError> {
    if args.n == 0 || args.n > 100_000 {
        return Err(AppError::invalid("--n must be in 1..=100000"));
    }
    if args.tasks.is_empty() || args.tasks.iter().any(|&t| t == 0 || t > 64) {
        return Err(AppError::invalid("--tasks must list counts in 1..=64"));
    }
    let exe = std::env::current_exe().map_err(|e| AppError::from_source(ErrorKind::Io, e))?;
    let stamp = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_millis());
    let root: PathBuf = home
        .absolute()
        .map_err(|e| AppError::from_source(ErrorKind::Io, e))?
        .join(format!("bench-slurm-{stamp}"));
    let result = measure(&exe, &root, &args);
    let _ = std::fs::remove_dir_all(&root);
    result
}

fn measure(exe: &Path, root: &Path, args: &BenchSlurmArgs) -> Result<Report, AppError> {
    // What a task costs beyond its work: an array whose tasks plan one throw each
    // (tens of milliseconds), so its wall time is scheduling, process start, store
    // connection and planner set-up.
    let widest = *args.tasks.iter().max().expect("checked non-empty");
    let tiny = array(exe, &root.join("overhead"), widest, widest, args.seed)?;
    let mut rows = Vec::new();
    let mut text = format!(
        "{} throws per array, seed {}\n{:>6} {:>9} {:>10} {:>8}\n",
        args.n, args.seed, "tasks", "wall s", "throws/s", "speedup"
    );
    let mut base: Option<f64> = None;
    for &t in &args.tasks {
        let timed = array(exe, &root.join("throughput"), args.n, t, args.seed)?;
        let rate = timed.stored as f64 / timed.wall_s;
        let speedup = rate / *base.get_or_insert(rate);
        text += &format!("{t:>6} {:>9.2} {rate:>10.2} {speedup:>8.2}\n", timed.wall_s);
        rows.push(json!({
            "tasks": t,
            "wall_s": timed.wall_s,
            "throws": timed.stored,
            "throws_per_s": rate,
            "speedup_vs_first": speedup,
        }));
    }
    text += &format!(
        "an array of {widest} one-throw tasks (the cost of a task beyond its work): {:.2} s\n",
        tiny.wall_s
    );
    Ok(Report {
        json: json!({
            "n": args.n,
            "seed": args.seed,
            "arrays": rows,
            "one_throw_tasks": {"tasks": widest, "wall_s": tiny.wall_s},
        }),
        text,
    })
}
