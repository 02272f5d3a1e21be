//! The Slurm side of an array: its batch script, `sbatch`, `squeue` and `scancel`.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use super::super::output::AppError;
use super::ArrayArgs;
use dammp_app::ErrorKind;
use dammp_shared::events::SlurmTask;
use dammp_store::{DataHome, StoreAddress};

/// How often a waiting submitter asks Slurm for the array's state.
const POLL: Duration = Duration::from_millis(500);
/// How long `squeue` may keep failing (a controller restarting) before waiting stops.
const SQUEUE_OUTAGE: Duration = Duration::from_secs(60);

/// Whether `s` reads as a Slurm job id.
pub fn is_job_id(s: &str) -> bool {
    !s.is_empty() && s.len() <= 20 && s.chars().all(|c| c.is_ascii_digit())
}

/// Single-quotes `s` for the shell.
fn quoted(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

/// A task's log file name; with `%A` and `%a` it is the pattern Slurm fills in.
fn log_name(kind: &str, name: &str, job: &str, task: &str) -> String {
    format!("{kind}-{name}-{job}_{task}.log")
}

/// Where task `task` of job `job` writes its log.
pub fn log_path(home: &DataHome, kind: &str, name: &str, job: &str, task: usize) -> PathBuf {
    home.join("slurm")
        .join(log_name(kind, name, job, &task.to_string()))
}

/// Writes an array's batch script into `DATA/slurm/` (readable by its owner only: it
/// may hold the store's password) and returns its path. Every task runs each of
/// `lines` (`dammp` arguments after the global flags) in turn, with `--shard K/N`
/// appended when `sharded`.
pub fn write_script(
    home: &DataHome,
    exe: &Path,
    kind: &str,
    name: &str,
    lines: &[Vec<String>],
    sharded: bool,
    array: &ArrayArgs,
) -> Result<PathBuf, AppError> {
    let dir = home.join("slurm");
    let io = |e: std::io::Error| AppError::new(ErrorKind::Io, format!("{}: {e}", dir.display()));
    std::fs::create_dir_all(&dir).map_err(io)?;
    let stamp = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    let path = dir.join(format!("{kind}-{name}-{stamp}.sbatch"));
    let n = array.tasks;
    let mut text = format!(
        "#!/bin/bash\n\
         # dammp {kind} {name} as a Slurm array of {n} tasks{share}.\n\
         #SBATCH --job-name=dammp-{kind}-{name}\n\
         #SBATCH --array=0-{last}\n\
         #SBATCH --cpus-per-task={cpus}\n\
         #SBATCH --requeue\n\
         #SBATCH --output={out}/{log}\n",
        share = if sharded {
            format!(": task K does shard K/{n}")
        } else {
            String::new()
        },
        last = n - 1,
        cpus = array.cpus_per_task,
        out = dir.display(),
        log = log_name(kind, name, "%A", "%a"),
    );
    if let Some(p) = &array.partition {
        text += &format!("#SBATCH --partition={p}\n");
    }
    if let Some(t) = &array.time {
        text += &format!("#SBATCH --time={t}\n");
    }
    text += "set -eu\n";
    text += &format!("export RAYON_NUM_THREADS={}\n", array.cpus_per_task);
    let mut head = vec![
        quoted(&exe.display().to_string()),
        "--data".into(),
        quoted(&home.dir().display().to_string()),
    ];
    match home.store() {
        // The URL travels in the environment, not on the command line (where `ps`
        // shows it to every user of the host).
        StoreAddress::Postgres(url) => text += &format!("export DAMMP_STORE={}\n", quoted(url)),
        StoreAddress::Sqlite(path) if !home.is_local() => {
            head.push("--store".into());
            head.push(quoted(&path.display().to_string()));
        }
        StoreAddress::Sqlite(_) => {}
    }
    head.push("--json".into());
    for (k, args) in lines.iter().enumerate() {
        let mut line = head.clone();
        line.extend(args.iter().map(|a| quoted(a)));
        if sharded {
            line.push(format!("--shard \"$SLURM_ARRAY_TASK_ID/{n}\""));
        }
        let last = k + 1 == lines.len();
        text += &format!("{}{}\n", if last { "exec " } else { "" }, line.join(" "));
    }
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

/// A Slurm client command's failure: its standard error.
struct Refused(String);

/// Runs a Slurm client command and returns its standard output.
fn slurm_raw(tool: &str, args: &[&str]) -> Result<Result<String, Refused>, AppError> {
    let out = Command::new(tool).args(args).output().map_err(|e| {
        AppError::new(
            ErrorKind::Jobs,
            format!("cannot run {tool} ({e}): is Slurm installed here and SLURM_CONF set?"),
        )
    })?;
    Ok(if out.status.success() {
        Ok(String::from_utf8_lossy(&out.stdout).into_owned())
    } else {
        Err(Refused(
            String::from_utf8_lossy(&out.stderr).trim().to_string(),
        ))
    })
}

/// Runs a Slurm client command; a failure is an error with its message.
fn slurm(tool: &str, args: &[&str]) -> Result<String, AppError> {
    slurm_raw(tool, args)?.map_err(|Refused(e)| {
        AppError::new(ErrorKind::Jobs, format!("{tool} {}: {e}", args.join(" ")))
    })
}

/// Submits the script (all its tasks, or only `tasks`), to start after the job
/// `after` has ended when given, and returns the job id.
pub fn submit(
    script: &Path,
    tasks: Option<&[usize]>,
    after: Option<&str>,
) -> Result<String, AppError> {
    let script = script.display().to_string();
    let array = tasks.map(|t| {
        format!(
            "--array={}",
            t.iter().map(usize::to_string).collect::<Vec<_>>().join(",")
        )
    });
    let dependency = after.map(|j| format!("--dependency=afterany:{j}"));
    let mut args = vec!["--parsable"];
    args.extend(array.as_deref());
    args.extend(dependency.as_deref());
    args.push(&script);
    let out = slurm("sbatch", &args)?;
    let id = out.trim().split(';').next().unwrap_or("").to_string();
    if !is_job_id(&id) {
        return Err(AppError::new(
            ErrorKind::Jobs,
            format!("sbatch answered `{}`, not a job id", out.trim()),
        ));
    }
    Ok(id)
}

/// The tasks of `squeue -r -o "%i %T"` lines (`123_4 RUNNING`; a job that is no
/// array is task 0), by task index.
fn tasks_of(listing: &str) -> Vec<SlurmTask> {
    let mut tasks: Vec<SlurmTask> = listing
        .lines()
        .filter_map(|l| {
            let mut words = l.split_whitespace();
            let id = words.next()?;
            let state = words.next()?.to_string();
            let task = match id.split_once('_') {
                Some((_, t)) => t.parse().ok()?,
                None => 0,
            };
            Some(SlurmTask { task, state })
        })
        .collect();
    tasks.sort_by_key(|t| t.task);
    tasks.dedup_by_key(|t| t.task);
    tasks
}

/// Waits until no task of the job `job` is active; `tick` sees the tasks' states
/// every two seconds.
pub fn wait_for(job: &str, mut tick: impl FnMut(&[SlurmTask])) -> Result<(), AppError> {
    let mut last_tick: Option<Instant> = None;
    let mut failing_since: Option<Instant> = None;
    loop {
        let args = ["-h", "-r", "-t", "all", "-j", job, "-o", "%i %T"];
        let listed = match slurm_raw("squeue", &args)? {
            Ok(text) => {
                failing_since = None;
                text
            }
            // A job Slurm has forgotten (past MinJobAge) is over.
            Err(Refused(e)) if e.contains("Invalid job id") => return Ok(()),
            // The controller does not answer (restarting, overloaded): ask again for
            // a while before giving up.
            Err(Refused(e)) => {
                let since = *failing_since.get_or_insert_with(Instant::now);
                if since.elapsed() > SQUEUE_OUTAGE {
                    return Err(AppError::new(
                        ErrorKind::Jobs,
                        format!(
                            "squeue has failed for {} s while following job {job}: {e}",
                            SQUEUE_OUTAGE.as_secs()
                        ),
                    ));
                }
                std::thread::sleep(POLL);
                continue;
            }
        };
        let tasks = tasks_of(&listed);
        if last_tick.is_none_or(|t| t.elapsed() >= Duration::from_secs(2)) {
            tick(&tasks);
            last_tick = Some(Instant::now());
        }
        if !tasks.iter().any(SlurmTask::is_active) {
            tick(&tasks);
            return Ok(());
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
            assert!(SlurmTask::is_active_state(s), "{s}");
        }
        for s in [
            "COMPLETED",
            "FAILED",
            "CANCELLED",
            "CANCELLED+",
            "NODE_FAIL",
            "TIMEOUT",
        ] {
            assert!(!SlurmTask::is_active_state(s), "{s}");
        }
    }

    #[test]
    fn a_quoted_word_survives_the_shell() {
        assert_eq!(quoted("plain"), "'plain'");
        assert_eq!(quoted("it's"), r"'it'\''s'");
    }

    #[test]
    fn squeue_lines_read_as_tasks() {
        let t = tasks_of("41_2 RUNNING\n41_0 COMPLETED\n41_1 PENDING\n");
        let read: Vec<(usize, &str)> = t.iter().map(|t| (t.task, t.state.as_str())).collect();
        assert_eq!(read, vec![(0, "COMPLETED"), (1, "PENDING"), (2, "RUNNING")]);
        assert_eq!(tasks_of("42 RUNNING")[0].task, 0);
        assert!(tasks_of("").is_empty());
        assert!(is_job_id("123") && !is_job_id("12;3") && !is_job_id(""));
    }
}
