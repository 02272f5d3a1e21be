//! `dammp slurm plan ... --tasks N`: a dataset planned by a Slurm job array. Each task
//! runs the same `dammp plan` with `--shard $SLURM_ARRAY_TASK_ID/N` on the same store
//! (a PostgreSQL database the cluster's hosts share, or the data directory's SQLite
//! file on a shared file system for a few tasks), so the tasks together store exactly
//! the rows of one unsharded run. With `--wait` the command follows the array to its
//! end, checks that every throw is stored, submits the tasks whose share is incomplete
//! once more, and reports what is still missing.

use std::collections::BTreeSet;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use clap::{Args, Subcommand};
use serde_json::json;

use super::output::{AppError, Report};
use dammp_app::dataset::PlanRequest;
use dammp_app::{ErrorKind, Progress};
use dammp_shared::events::{Advance, ProgressEvent};
use dammp_store::{DataHome, StoreAddress};

/// The most tasks of one array (Slurm's default `MaxArraySize` is 1001).
const MAX_TASKS: usize = 1000;
/// How often a waiting submitter asks Slurm for the array's state.
const POLL: Duration = Duration::from_millis(500);

#[derive(Debug, Subcommand)]
pub enum SlurmCommand {
    /// Plan a dataset with a job array, each task planning its shard.
    Plan {
        #[command(flatten)]
        plan: PlanRequest,
        #[command(flatten)]
        array: ArrayArgs,
    },
}

/// How the job array is submitted.
#[derive(Debug, Args)]
pub struct ArrayArgs {
    /// Tasks of the array (1..=1000); task K plans shard K/N.
    #[arg(long)]
    pub tasks: usize,
    /// CPU cores per task (the task's planner uses that many threads).
    #[arg(long, default_value_t = 1)]
    pub cpus_per_task: usize,
    /// Slurm partition (the cluster's default without it).
    #[arg(long)]
    pub partition: Option<String>,
    /// Time limit per task, in Slurm's notation (`30`, `1:00:00`, `1-00:00:00`).
    #[arg(long)]
    pub time: Option<String>,
    /// Follow the array to its end, submit the incomplete tasks once more, and report
    /// what is stored.
    #[arg(long)]
    pub wait: bool,
}

impl ArrayArgs {
    fn check(&self) -> Result<(), AppError> {
        if self.tasks == 0 || self.tasks > MAX_TASKS {
            return Err(AppError::invalid(format!(
                "--tasks must be in 1..={MAX_TASKS}"
            )));
        }
        if self.cpus_per_task == 0 || self.cpus_per_task > 1024 {
            return Err(AppError::invalid("--cpus-per-task must be in 1..=1024"));
        }
        let plain = |s: &str| {
            !s.is_empty()
                && s.chars()
                    .all(|c| c.is_ascii_alphanumeric() || "-_:.,".contains(c))
        };
        if let Some(p) = self.partition.as_deref().filter(|p| !plain(p)) {
            return Err(AppError::invalid(format!(
                "--partition `{p}` is not a partition name"
            )));
        }
        if let Some(t) = self.time.as_deref().filter(|t| !plain(t)) {
            return Err(AppError::invalid(format!(
                "--time `{t}` is not a time limit"
            )));
        }
        Ok(())
    }
}

/// `dammp slurm ...`.
pub fn run(home: &DataHome, as_json: bool, command: SlurmCommand) -> Result<Report, AppError> {
    match command {
        SlurmCommand::Plan { plan, array } => run_plan(home, as_json, &plan, &array),
    }
}

/// The `dammp plan` arguments of a request, without its shard.
fn plan_args(r: &PlanRequest) -> Vec<String> {
    let mut args = vec![
        "plan".to_string(),
        "--dataset".into(),
        r.dataset.clone(),
        "--n".into(),
        r.n.to_string(),
        "--seed".into(),
        r.seed.to_string(),
        // Written with Rust's shortest round-trip form: the task reads the same value.
        format!("--r-min={}", r.r_min),
        format!("--r-max={}", r.r_max),
        format!("--angle={}", r.angle),
        "--batch".into(),
        r.batch.to_string(),
    ];
    if r.no_stability_filter {
        args.push("--no-stability-filter".into());
    }
    args
}

fn run_plan(
    home: &DataHome,
    as_json: bool,
    plan: &PlanRequest,
    array: &ArrayArgs,
) -> Result<Report, AppError> {
    array.check()?;
    plan.check()?;
    if !plan.shard.is_whole() {
        return Err(AppError::invalid(
            "--shard is set for each task by `dammp slurm`; leave it out",
        ));
    }
    let home = home
        .absolute()
        .map_err(|e| AppError::from_source(ErrorKind::Io, e))?;
    // The store must answer before anything is submitted.
    drop(dammp_store::open(&home)?);
    let exe = std::env::current_exe().map_err(|e| AppError::from_source(ErrorKind::Io, e))?;
    let script = write_script(&home, &exe, &plan_args(plan), array, &plan.dataset)?;
    let first = submit(&script, None)?;
    let mut report = json!({
        "slurm_job_id": first,
        "tasks": array.tasks,
        "script": script.display().to_string(),
    });
    if !array.wait {
        return Ok(Report {
            text: format!(
                "submitted Slurm job {first}: {} tasks planning dataset {} (script {})",
                array.tasks,
                plan.dataset,
                script.display()
            ),
            json: report,
        });
    }
    let progress = Progress::for_json(as_json);
    let count = |home: &DataHome| -> Result<BTreeSet<usize>, AppError> {
        let store = dammp_store::open(home)?;
        // Indices of this dataset's first `n` throws that are stored (a dataset that
        // was planned larger before holds more).
        Ok(store
            .stored_indices(&plan.dataset)
            .map(|s| s.into_iter().filter(|&i| i < plan.n).collect())
            .unwrap_or_default())
    };
    let follow = |job: &str| -> Result<(), AppError> {
        wait_for(job, || {
            if let Ok(stored) = count(&home) {
                progress.event(ProgressEvent::Progress(Advance {
                    done: stored.len(),
                    total: Some(plan.n),
                    ..Default::default()
                }));
            }
        })
    };
    follow(&first)?;
    let incomplete = |stored: &BTreeSet<usize>| -> Vec<usize> {
        let mut shards: BTreeSet<usize> = BTreeSet::new();
        for i in (0..plan.n).filter(|i| !stored.contains(i)) {
            shards.insert(i % array.tasks);
        }
        shards.into_iter().collect()
    };
    let mut stored = count(&home)?;
    let resubmitted = incomplete(&stored);
    if !resubmitted.is_empty() {
        let again = submit(&script, Some(&resubmitted))?;
        report["resubmitted_job_id"] = json!(again);
        follow(&again)?;
        stored = count(&home)?;
    }
    let missing = plan.n - stored.len();
    report["resubmitted_tasks"] = json!(resubmitted);
    report["stored"] = json!(stored.len());
    report["missing"] = json!(missing);
    report["incomplete_tasks"] = json!(incomplete(&stored));
    if missing > 0 {
        return Err(AppError::new(
            ErrorKind::Jobs,
            format!(
                "Slurm job {first}: {missing} of {} throws of dataset {} are missing after \
                 resubmitting tasks {resubmitted:?} once (tasks still incomplete: {:?}; task \
                 logs in {})",
                plan.n,
                plan.dataset,
                incomplete(&stored),
                home.join("slurm").display()
            ),
        ));
    }
    Ok(Report {
        text: format!(
            "Slurm job {first}: dataset {} holds all {} throws ({} tasks{})",
            plan.dataset,
            plan.n,
            array.tasks,
            if resubmitted.is_empty() {
                String::new()
            } else {
                format!(", tasks {resubmitted:?} submitted again")
            }
        ),
        json: report,
    })
}

/// Single-quotes `s` for the shell.
fn quoted(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

/// Writes the array's batch script into `DATA/slurm/` (readable by its owner only: it
/// may hold the store's password) and returns its path.
fn write_script(
    home: &DataHome,
    exe: &Path,
    args: &[String],
    array: &ArrayArgs,
    name: &str,
) -> Result<PathBuf, AppError> {
    let dir = home.join("slurm");
    let io = |e: std::io::Error| AppError::new(ErrorKind::Io, format!("{}: {e}", dir.display()));
    std::fs::create_dir_all(&dir).map_err(io)?;
    let stamp = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_millis());
    let path = dir.join(format!("plan-{name}-{stamp}.sbatch"));
    let n = array.tasks;
    let mut text = format!(
        "#!/bin/bash\n\
         # dammp plan of dataset {name} as a Slurm array: task K plans shard K/{n}.\n\
         #SBATCH --job-name=dammp-plan-{name}\n\
         #SBATCH --array=0-{last}\n\
         #SBATCH --cpus-per-task={cpus}\n\
         #SBATCH --requeue\n\
         #SBATCH --output={out}/plan-{name}-%A_%a.log\n",
        last = n - 1,
        cpus = array.cpus_per_task,
        out = dir.display(),
    );
    if let Some(p) = &array.partition {
        text += &format!("#SBATCH --partition={p}\n");
    }
    if let Some(t) = &array.time {
        text += &format!("#SBATCH --time={t}\n");
    }
    text += "set -eu\n";
    text += &format!("export RAYON_NUM_THREADS={}\n", array.cpus_per_task);
    let mut line = vec![
        quoted(&exe.display().to_string()),
        "--data".into(),
        quoted(&home.dir().display().to_string()),
    ];
    match home.store() {
        // The URL travels in the environment, not on the command line (where `ps`
        // shows it to every user of the host).
        StoreAddress::Postgres(url) => text += &format!("export DAMMP_STORE={}\n", quoted(url)),
        StoreAddress::Sqlite(path) if !home.is_local() => {
            line.push("--store".into());
            line.push(quoted(&path.display().to_string()));
        }
        StoreAddress::Sqlite(_) => {}
    }
    line.push("--json".into());
    line.extend(args.iter().map(|a| quoted(a)));
    line.push(format!("--shard \"$SLURM_ARRAY_TASK_ID/{n}\""));
    text += &format!("exec {}\n", line.join(" "));
    let mut file = open_private(&path).map_err(io)?;
    file.write_all(text.as_bytes()).map_err(io)?;
    Ok(path)
}

#[cfg(unix)]
fn open_private(path: &Path) -> std::io::Result<std::fs::File> {
    use std::os::unix::fs::OpenOptionsExt;
    std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .mode(0o600)
        .open(path)
}

#[cfg(not(unix))]
fn open_private(path: &Path) -> std::io::Result<std::fs::File> {
    std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(path)
}

/// Runs a Slurm client command and returns its standard output.
fn slurm(tool: &str, args: &[&str]) -> Result<String, AppError> {
    let out = Command::new(tool).args(args).output().map_err(|e| {
        AppError::new(
            ErrorKind::Jobs,
            format!("cannot run {tool} ({e}): is Slurm installed here and SLURM_CONF set?"),
        )
    })?;
    if !out.status.success() {
        return Err(AppError::new(
            ErrorKind::Jobs,
            format!(
                "{tool} {}: {}",
                args.join(" "),
                String::from_utf8_lossy(&out.stderr).trim()
            ),
        ));
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

/// Submits the script (all its tasks, or only `tasks`) and returns the job id.
fn submit(script: &Path, tasks: Option<&[usize]>) -> Result<String, AppError> {
    let script = script.display().to_string();
    let array = tasks.map(|t| {
        format!(
            "--array={}",
            t.iter().map(usize::to_string).collect::<Vec<_>>().join(",")
        )
    });
    let mut args = vec!["--parsable"];
    if let Some(a) = &array {
        args.push(a);
    }
    args.push(&script);
    let out = slurm("sbatch", &args)?;
    let id = out.trim().split(';').next().unwrap_or("").to_string();
    if id.is_empty() || !id.chars().all(|c| c.is_ascii_digit()) {
        return Err(AppError::new(
            ErrorKind::Jobs,
            format!("sbatch answered `{}`, not a job id", out.trim()),
        ));
    }
    Ok(id)
}

/// Whether a Slurm job state is one a task leaves by itself (pending, running,
/// requeued after a node failure, ...), as opposed to an end state.
fn active(state: &str) -> bool {
    !matches!(
        state,
        "COMPLETED"
            | "FAILED"
            | "CANCELLED"
            | "TIMEOUT"
            | "NODE_FAIL"
            | "PREEMPTED"
            | "OUT_OF_MEMORY"
            | "BOOT_FAIL"
            | "DEADLINE"
    ) && !state.starts_with("CANCELLED")
}

/// Waits until no task of the array `job` is active; `tick` runs between polls.
fn wait_for(job: &str, mut tick: impl FnMut()) -> Result<(), AppError> {
    let start = Instant::now();
    let mut last_tick = Instant::now();
    loop {
        // A job Slurm has forgotten (past MinJobAge) is over: squeue then fails.
        let listed = match slurm("squeue", &["-h", "-t", "all", "-j", job, "-o", "%i %T"]) {
            Ok(text) => text,
            Err(_) if start.elapsed() > Duration::from_secs(5) => return Ok(()),
            Err(e) => return Err(e),
        };
        let busy = listed
            .lines()
            .filter_map(|l| l.split_whitespace().nth(1))
            .any(active);
        if !busy {
            return Ok(());
        }
        if last_tick.elapsed() >= Duration::from_secs(2) {
            tick();
            last_tick = Instant::now();
        }
        std::thread::sleep(POLL);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn end_states_are_told_from_states_a_task_leaves() {
        for s in [
            "PENDING",
            "RUNNING",
            "CONFIGURING",
            "COMPLETING",
            "REQUEUED",
        ] {
            assert!(active(s), "{s}");
        }
        for s in [
            "COMPLETED",
            "FAILED",
            "CANCELLED",
            "CANCELLED+",
            "NODE_FAIL",
            "TIMEOUT",
        ] {
            assert!(!active(s), "{s}");
        }
    }

    #[test]
    fn a_quoted_word_survives_the_shell() {
        assert_eq!(quoted("plain"), "'plain'");
        assert_eq!(quoted("it's"), r"'it'\''s'");
    }
}
