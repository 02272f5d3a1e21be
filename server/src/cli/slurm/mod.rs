//! `dammp slurm <plan|collect|evaluate|reproduce> ... --tasks N`: work done by a Slurm
//! job array. Each task runs the same `dammp` command with `--shard
//! $SLURM_ARRAY_TASK_ID/N` on the same store (a PostgreSQL database the cluster's hosts
//! share, or the data directory's SQLite file on a shared file system for a few tasks),
//! so the tasks together store exactly the rows of one unsharded run. With `--wait` the
//! command follows the array to its end, checks that every item is stored, submits the
//! tasks whose share is incomplete once more, and reports what is still missing.
//!
//! - [`client`]: the batch script, `sbatch`, `squeue` and `scancel`.
//! - [`work`]: what each kind of work runs and how its stored items are counted.
//!
//! `reproduce` splits where its stages are independent: the datasets it plans (its
//! largest cost) are sharded over the array; training and evaluation, which need every
//! throw, run after it as one task.

mod client;
mod work;

use std::collections::BTreeSet;
use std::path::Path;

use clap::{Args, Subcommand};
use serde_json::Value;

use super::output::{AppError, Report};
use super::reproduce::ReproduceArgs;
use dammp_app::collection::CollectRequest;
use dammp_app::dataset::PlanRequest;
use dammp_app::evaluation::EvaluateRequest;
use dammp_app::{ErrorKind, Progress};
use dammp_shared::events::{Advance, ProgressEvent, SlurmArray};
use dammp_shared::outputs::{ReproduceOutput, SlurmOutput};
use dammp_store::DataHome;
use work::Work;

/// The most tasks of one array (Slurm's default `MaxArraySize` is 1001).
const MAX_TASKS: usize = 1000;

#[derive(Debug, Subcommand)]
pub enum SlurmCommand {
    /// Plan a dataset: task K plans the throws i with i mod N = K.
    Plan {
        #[command(flatten)]
        plan: PlanRequest,
        #[command(flatten)]
        array: ArrayArgs,
    },
    /// Collect a trial set: task K executes the trials i with i mod N = K (every task
    /// makes the pilot trials it finds missing first).
    Collect {
        #[command(flatten)]
        collect: CollectRequest,
        #[command(flatten)]
        array: ArrayArgs,
    },
    /// Evaluate methods: task K throws at the targets i with i mod N = K of every
    /// method and seed.
    Evaluate {
        #[command(flatten)]
        evaluate: EvaluateRequest,
        #[command(flatten)]
        array: ArrayArgs,
    },
    /// Reproduce the paper's section IV: the array plans the datasets, then one task
    /// (`--cpus-per-task` cores) trains, evaluates and writes the report.
    Reproduce {
        #[command(flatten)]
        reproduce: ReproduceArgs,
        #[command(flatten)]
        array: ArrayArgs,
    },
}

impl SlurmCommand {
    fn array(&self) -> &ArrayArgs {
        match self {
            SlurmCommand::Plan { array, .. }
            | SlurmCommand::Collect { array, .. }
            | SlurmCommand::Evaluate { array, .. }
            | SlurmCommand::Reproduce { array, .. } => array,
        }
    }
}

/// How the job array is submitted.
#[derive(Debug, Args)]
pub struct ArrayArgs {
    /// Tasks of the array (1..=1000); task K does shard K/N.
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
    /// Follow the array JOB_ID submitted earlier for this same work (by a `--wait`
    /// that was interrupted, e.g. a server that restarted) instead of submitting one;
    /// implies `--wait`.
    #[arg(long, value_name = "JOB_ID")]
    pub attach: Option<String>,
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
        if let Some(j) = self.attach.as_deref().filter(|j| !client::is_job_id(j)) {
            return Err(AppError::invalid(format!(
                "--attach `{j}` is not a Slurm job id"
            )));
        }
        Ok(())
    }

    fn waits(&self) -> bool {
        self.wait || self.attach.is_some()
    }
}

/// `dammp slurm ...`.
pub fn run(home: &DataHome, as_json: bool, command: SlurmCommand) -> Result<Report, AppError> {
    command.array().check()?;
    let home = home
        .absolute()
        .map_err(|e| AppError::from_source(ErrorKind::Io, e))?;
    match command {
        SlurmCommand::Plan { plan, array } => {
            let work = work::plan(&plan)?;
            let (out, text) = run_array(&home, as_json, &work, &array)?;
            Ok(report(out, text))
        }
        SlurmCommand::Collect { collect, array } => {
            let work = work::collect(&collect)?;
            let (mut out, text) = run_array(&home, as_json, &work, &array)?;
            if out.missing == Some(0) {
                // Everything is stored: the summary of `dammp collect` (it computes
                // nothing now).
                out.summary = Some(dammp_app::collection::collect(
                    &home,
                    Progress::Terminal,
                    &collect,
                )?);
            }
            Ok(report(out, text))
        }
        SlurmCommand::Evaluate { evaluate, array } => {
            // Sets stored with other settings are deleted here, once, before the tasks
            // (which run without the flag) start on them.
            if evaluate.replace_changed {
                for set in dammp_app::evaluation::discard_changed(&home, &evaluate)? {
                    Progress::for_json(as_json).stage(
                        "slurm",
                        &format!("{set} was made with other settings: evaluate it again"),
                    );
                }
            }
            let work = work::evaluate(&evaluate)?;
            let (mut out, text) = run_array(&home, as_json, &work, &array)?;
            if out.missing == Some(0) {
                // What `dammp evaluate` reports (it computes nothing now).
                let results =
                    dammp_app::evaluation::evaluate(&home, Progress::Terminal, &evaluate)?;
                out.results = Some(super::evaluate::summarize(&evaluate, &results).0);
            }
            Ok(report(out, text))
        }
        SlurmCommand::Reproduce { reproduce, array } => {
            run_reproduce(&home, as_json, reproduce, &array)
        }
    }
}

/// A report of Slurm work: its text and its [`SlurmOutput`] as JSON.
fn report(out: SlurmOutput, text: String) -> Report {
    Report {
        text,
        json: serde_json::to_value(out).expect("plain data"),
    }
}

/// Submits (or attaches to) the array of `work`; with waiting, follows it, submits the
/// incomplete tasks once more and reports what is stored (`missing` is `Some(0)` only
/// when every item is). Returns the output and its text.
fn run_array(
    home: &DataHome,
    as_json: bool,
    work: &Work,
    array: &ArrayArgs,
) -> Result<(SlurmOutput, String), AppError> {
    // The store must answer before anything is submitted; the same handle counts the
    // stored items while the array runs.
    let store = dammp_store::open(home)?;
    let exe = std::env::current_exe().map_err(|e| AppError::from_source(ErrorKind::Io, e))?;
    let script = |home: &DataHome| -> Result<std::path::PathBuf, AppError> {
        client::write_script(home, &exe, work.kind, &work.name, &work.lines, true, array)
    };
    let mut scripts = Vec::new();
    let first = match &array.attach {
        Some(job) => job.clone(),
        None => {
            scripts.push(script(home)?);
            client::submit(&scripts[0], None, None)?
        }
    };
    let mut out = SlurmOutput {
        slurm_job_id: first.clone(),
        tasks: array.tasks,
        kind: work.kind.to_string(),
        name: work.name.clone(),
        total: work.total,
        script: scripts.first().map(|s| s.display().to_string()),
        job_ids: vec![first.clone()],
        ..Default::default()
    };
    if !array.waits() {
        let text = format!(
            "submitted Slurm job {first}: {} tasks, {} {} ({})",
            array.tasks,
            work.kind,
            work.name,
            out.script.as_deref().unwrap_or("")
        );
        return Ok((out, text));
    }
    let progress = Progress::for_json(as_json);
    let mut state = SlurmArray {
        job_id: first.clone(),
        job_ids: vec![first.clone()],
        tasks: array.tasks,
        states: Vec::new(),
    };
    progress.event(ProgressEvent::Slurm(state.clone()));
    let pending = |store: &dyn dammp_store::Storage| (work.pending)(store);
    let follow = |job: &str, state: &mut SlurmArray| -> Result<(), AppError> {
        client::wait_for(job, |tasks| {
            if tasks != state.states.as_slice() {
                state.states = tasks.to_vec();
                progress.event(ProgressEvent::Slurm(state.clone()));
            }
            if let Ok(left) = pending(&*store) {
                progress.event(ProgressEvent::Progress(Advance {
                    done: work.total - left.len(),
                    total: Some(work.total),
                    ..Default::default()
                }));
            }
        })
    };
    follow(&first, &mut state)?;
    let incomplete = |left: &[usize]| -> Vec<usize> {
        let shards: BTreeSet<usize> = left.iter().map(|i| i % array.tasks).collect();
        shards.into_iter().collect()
    };
    let mut left = pending(&*store)?;
    let resubmitted = incomplete(&left);
    if !resubmitted.is_empty() {
        if scripts.is_empty() {
            scripts.push(script(home)?);
        }
        let script = scripts.last().expect("a script");
        let again = client::submit(script, Some(&resubmitted), None)?;
        out.resubmitted_job_id = Some(again.clone());
        state.job_id = again.clone();
        state.job_ids.push(again.clone());
        state.states.clear();
        progress.event(ProgressEvent::Slurm(state.clone()));
        follow(&again, &mut state)?;
        left = pending(&*store)?;
    }
    let missing = left.len();
    out.job_ids = state.job_ids.clone();
    out.stored = Some(work.total - missing);
    out.missing = Some(missing);
    out.incomplete_tasks = incomplete(&left);
    out.resubmitted_tasks = resubmitted.clone();
    if missing > 0 {
        return Err(AppError::new(
            ErrorKind::Jobs,
            format!(
                "Slurm job {first}: {missing} of {} {} of {} {} are missing after \
                 resubmitting tasks {resubmitted:?} once (tasks still incomplete: {:?}; task \
                 logs in {})",
                work.total,
                work.items,
                work.kind,
                work.name,
                out.incomplete_tasks,
                home.join("slurm").display()
            ),
        ));
    }
    let text = format!(
        "Slurm job {first}: {} {} holds all {} {} ({} tasks{})",
        work.kind,
        work.name,
        work.total,
        work.items,
        array.tasks,
        if resubmitted.is_empty() {
            String::new()
        } else {
            format!(", tasks {resubmitted:?} submitted again")
        }
    );
    Ok((out, text))
}

/// `dammp slurm reproduce`: the datasets by the array, the rest as one task after it.
fn run_reproduce(
    home: &DataHome,
    as_json: bool,
    mut args: ReproduceArgs,
    array: &ArrayArgs,
) -> Result<Report, AppError> {
    if args.render_only {
        return Err(AppError::invalid(
            "--render-only computes nothing: run `dammp reproduce --render-only` itself",
        ));
    }
    let (preset, parts) = args.prepare()?;
    let out_dir = args
        .out
        .clone()
        .unwrap_or_else(|| home.join("reports").join(&preset.name));
    let out_dir =
        std::path::absolute(&out_dir).map_err(|e| AppError::from_source(ErrorKind::Io, e))?;
    args.out = Some(out_dir.clone());
    let plans = crate::reproduce::stages::datasets(&preset, &parts);
    let work = work::plans(&preset.name, &plans)?;
    let exe = std::env::current_exe().map_err(|e| AppError::from_source(ErrorKind::Io, e))?;
    let mut rest = vec!["reproduce".to_string()];
    rest.extend(args.words());
    let single = ArrayArgs {
        tasks: 1,
        cpus_per_task: array.cpus_per_task,
        partition: array.partition.clone(),
        time: array.time.clone(),
        wait: false,
        attach: None,
    };
    let rest_script = |home: &DataHome| {
        client::write_script(
            home,
            &exe,
            "reproduce",
            &preset.name,
            &[rest.clone()],
            false,
            &single,
        )
    };
    let (mut out, mut text) = run_array(home, as_json, &work, array)?;
    let script = rest_script(home)?;
    if !array.waits() {
        // The rest starts when the array has ended, however it ended: it plans what
        // the array left undone itself.
        let then = client::submit(&script, None, Some(&out.slurm_job_id))?;
        text += &format!("; Slurm job {then} reproduces the rest after it");
        out.reproduce_job_id = Some(then);
        return Ok(report(out, text));
    }
    let then = client::submit(&script, None, None)?;
    out.reproduce_job_id = Some(then.clone());
    let progress = Progress::for_json(as_json);
    progress.stage(
        "slurm",
        &format!("reproduce {} as Slurm job {then}", preset.name),
    );
    client::wait_for(&then, |_| {})?;
    let log = client::log_path(home, "reproduce", &preset.name, &then, 0);
    let last = last_json_line(&log);
    match last
        .as_ref()
        .map(|v| serde_json::from_value::<ReproduceOutput>(v.clone()))
    {
        Some(Ok(done)) => {
            out.reproduce = Some(Box::new(done));
            text += &format!(
                "; reproduced by Slurm job {then}: report {}",
                out_dir.join("report.md").display()
            );
            Ok(report(out, text))
        }
        _ => Err(AppError::new(
            ErrorKind::Jobs,
            format!(
                "Slurm job {then} (reproduce {}) did not finish: {} (log {})",
                preset.name,
                last.as_ref()
                    .and_then(|v| v["error"]["message"].as_str())
                    .unwrap_or("no result"),
                log.display()
            ),
        )),
    }
}

/// The last line of a task's log that reads as JSON.
fn last_json_line(log: &Path) -> Option<Value> {
    let text = std::fs::read_to_string(log).ok()?;
    text.lines()
        .rev()
        .find_map(|l| serde_json::from_str::<Value>(l).ok())
}
