//! Runs one job's stages as child processes and turns their JSON lines into progress.

use std::path::PathBuf;
use std::process::Stdio;
use std::sync::Arc;
use std::time::{Duration, Instant};

use serde_json::Value;
use tokio::io::{AsyncBufReadExt, AsyncReadExt, BufReader};
use tokio::process::Command;
use tokio::sync::{watch, Notify, Semaphore};

use super::spec::{JobPlan, JobSpec, Stage};
use super::JobError;
use dammp_shared::api::{JobProgress, LossPoint};
use dammp_shared::events::{ProgressEvent, SlurmTask};
use dammp_shared::outputs::StageOutput;
use dammp_store::{JobRecord, JobStatus, PooledStore, StorePool};

pub(super) struct RunContext {
    pub stores: StorePool,
    pub exe: PathBuf,
    pub updates: watch::Sender<JobRecord>,
    pub cancel: Arc<Notify>,
    pub workers: Arc<Semaphore>,
    /// CPU priority of the stage processes.
    pub nice: u8,
}

/// How a stage ended.
enum StageEnd {
    Done(Value),
    Failed(String),
    Cancelled,
}

/// Loss entries kept per job (older ones are thinned out).
const MAX_LOSSES: usize = 2000;
/// Seconds between progress writes to the database (events go out at once).
const STORE_EVERY: Duration = Duration::from_millis(500);

struct Tracker {
    job: JobRecord,
    store: PooledStore,
    updates: watch::Sender<JobRecord>,
    last_store: Instant,
}

impl Tracker {
    fn publish(&mut self, force_store: bool) -> Result<(), JobError> {
        if force_store || self.last_store.elapsed() >= STORE_EVERY {
            self.store
                .set_job_progress(self.job.id, &self.job.progress, &self.job.losses)?;
            self.last_store = Instant::now();
        }
        self.updates.send_replace(self.job.clone());
        Ok(())
    }

    fn set_status(&mut self, status: JobStatus, error: Option<String>) -> Result<(), JobError> {
        self.store
            .set_job_status(self.job.id, status, error.as_deref())?;
        self.store
            .set_job_progress(self.job.id, &self.job.progress, &self.job.losses)?;
        if let Some(fresh) = self.store.job(self.job.id)? {
            self.job = fresh;
        }
        self.updates.send_replace(self.job.clone());
        Ok(())
    }

    /// Folds one output line of a stage into the job's progress; true when the line
    /// must be stored at once (where a Slurm array is: a restarted server follows it
    /// again from the record, and a cancel cancels it).
    fn line(&mut self, stage: &Stage, index: usize, count: usize, line: &Value) -> bool {
        let Some(event) = ProgressEvent::read(line) else {
            return false;
        };
        let p = &mut self.job.progress;
        let fallback = stage.total.map(|t| t as u64);
        match event {
            ProgressEvent::Progress(a) => {
                let done = a.done as u64;
                let total = a.total.map(|t| t as u64).or(fallback);
                p.done = done;
                p.total = total;
                p.message = Some(format!(
                    "{}: {done}{}",
                    stage.name,
                    total.map(|t| format!(" of {t}")).unwrap_or_default()
                ));
            }
            ProgressEvent::Epoch(e) => {
                let epoch = e.epoch as u64;
                p.done = epoch;
                p.total = Some(e.max_epochs as u64);
                p.message = Some(format!(
                    "{}: epoch {epoch}, loss {:.5}",
                    stage.name, e.train_loss
                ));
                let losses = &mut self.job.losses;
                losses.push(LossPoint {
                    stage: Some(e.stage),
                    epoch,
                    train_loss: e.train_loss,
                    val_loss: e.val_loss,
                });
                if losses.len() > MAX_LOSSES {
                    let last = losses.len() - 1;
                    let mut i = 0;
                    losses.retain(|_| {
                        let keep = i % 2 == 0 || i == last;
                        i += 1;
                        keep
                    });
                }
            }
            ProgressEvent::Slurm(array) => {
                let count =
                    |f: fn(&str) -> bool| array.states.iter().filter(|t| f(&t.state)).count();
                p.message = Some(format!(
                    "{}: Slurm job {}, {} tasks ({} running, {} pending, {} ended)",
                    stage.name,
                    array.job_id,
                    array.tasks,
                    count(|s| s == "RUNNING"),
                    count(|s| s == "PENDING" || s == "REQUEUED"),
                    count(|s| !SlurmTask::is_active_state(s)),
                ));
                p.slurm = Some(array);
                return true;
            }
            ProgressEvent::Stage { message } => {
                // A new step of a multi-step command: its own progress follows.
                p.done = 0;
                p.total = None;
                p.message = Some(format!("{}: {message}", stage.name));
            }
        }
        let within = match p.total {
            Some(t) if t > 0 => (p.done as f64 / t as f64).min(1.0),
            _ => 0.0,
        };
        p.fraction = (index as f64 + within) / count as f64;
        false
    }
}

/// Runs a job; `attach` is the Slurm array a job that was running on Slurm when the
/// server stopped had submitted: its stage follows that array instead of submitting.
pub(super) async fn run(
    ctx: RunContext,
    job: JobRecord,
    spec: JobSpec,
    attach: Option<String>,
) -> Result<(), JobError> {
    let store = ctx.stores.get()?;
    let mut t = Tracker {
        job,
        store,
        updates: ctx.updates.clone(),
        last_store: Instant::now(),
    };
    // Wait for a worker (or a cancel while queued). A job on Slurm needs none: its
    // work runs on the cluster, and here only a follower waits for it.
    let on_slurm = spec.executor().0 == dammp_shared::jobs::Executor::Slurm;
    let permit = if on_slurm {
        None
    } else {
        tokio::select! {
            p = ctx.workers.clone().acquire_owned() => Some(p.expect("semaphore open")),
            _ = ctx.cancel.notified() => {
                return t.set_status(JobStatus::Cancelled, None);
            }
        }
    };
    t.job.losses = Vec::new();
    t.set_status(JobStatus::Running, None)?;
    let stages = spec.stages_following(attach.as_deref());
    let mut results = Vec::new();
    for (i, stage) in stages.iter().enumerate() {
        t.job.progress = JobProgress {
            stage: Some(stage.name.to_string()),
            step: Some(i + 1),
            steps: Some(stages.len()),
            done: 0,
            total: stage.total.map(|n| n as u64),
            fraction: i as f64 / stages.len() as f64,
            message: Some(format!("{}: starting", stage.name)),
            slurm: None,
        };
        t.publish(true)?;
        match run_stage(&ctx, &mut t, stage, i, stages.len()).await? {
            StageEnd::Done(v) => match StageOutput::read(stage.name, &v) {
                Ok(out) => results.push(out),
                Err(e) => {
                    drop(permit);
                    return t.set_status(
                        JobStatus::Failed,
                        Some(format!("{}: its result does not read: {e}", stage.name)),
                    );
                }
            },
            StageEnd::Failed(msg) => {
                drop(permit);
                return t.set_status(JobStatus::Failed, Some(format!("{}: {msg}", stage.name)));
            }
            StageEnd::Cancelled => {
                drop(permit);
                return t.set_status(JobStatus::Cancelled, None);
            }
        }
    }
    t.job.progress.fraction = 1.0;
    t.job.progress.message = Some("done".into());
    t.store.set_job_result(t.job.id, &results)?;
    drop(permit);
    t.set_status(JobStatus::Done, None)
}

async fn run_stage(
    ctx: &RunContext,
    t: &mut Tracker,
    stage: &Stage,
    index: usize,
    count: usize,
) -> Result<StageEnd, JobError> {
    let mut child = match Command::new(&ctx.exe)
        .args(ctx.stores.home().args())
        .arg("--json")
        .arg("--lifeline")
        .arg("--nice")
        .arg(ctx.nice.to_string())
        .args(&stage.args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .kill_on_drop(true)
        .spawn()
    {
        Ok(c) => c,
        Err(e) => {
            return Ok(StageEnd::Failed(format!(
                "cannot start {}: {e}",
                ctx.exe.display()
            )))
        }
    };
    // Keep the child's standard input open for as long as this server lives.
    let _lifeline = child.stdin.take();
    let mut lines = BufReader::new(child.stdout.take().expect("piped")).lines();
    let mut stderr = child.stderr.take().expect("piped");
    let stderr_task = tokio::spawn(async move {
        let mut text = String::new();
        let _ = stderr.read_to_string(&mut text).await;
        text
    });
    let mut last: Option<Value> = None;
    loop {
        tokio::select! {
            line = lines.next_line() => match line {
                Ok(Some(line)) => {
                    if let Ok(v) = serde_json::from_str::<Value>(&line) {
                        let now = t.line(stage, index, count, &v);
                        t.publish(now)?;
                        last = Some(v);
                    }
                }
                _ => break,
            },
            _ = ctx.cancel.notified() => {
                let _ = child.kill().await;
                if let Some(array) = &t.job.progress.slurm {
                    if let Err(e) = scancel(&array.job_ids).await {
                        return Ok(StageEnd::Failed(format!("cancelled here, but {e}")));
                    }
                }
                return Ok(StageEnd::Cancelled);
            }
        }
    }
    let status = child.wait().await;
    let err_text = stderr_task.await.unwrap_or_default();
    let code_ok = status.as_ref().is_ok_and(|s| s.success());
    match last {
        Some(v) if code_ok && v.get("error").is_none() => Ok(StageEnd::Done(v)),
        Some(v) if v.get("error").is_some() => Ok(StageEnd::Failed(
            v["error"]["message"]
                .as_str()
                .unwrap_or("failed")
                .to_string(),
        )),
        _ => {
            let tail: String = err_text
                .lines()
                .rev()
                .take(3)
                .collect::<Vec<_>>()
                .join(" / ");
            Ok(StageEnd::Failed(format!(
                "exited with {}{}",
                status
                    .map(|s| s.to_string())
                    .unwrap_or_else(|e| e.to_string()),
                if tail.is_empty() {
                    String::new()
                } else {
                    format!(": {tail}")
                }
            )))
        }
    }
}

/// Cancels the Slurm arrays `ids` with every task (`scancel`).
async fn scancel(ids: &[String]) -> Result<(), String> {
    if ids.is_empty() {
        return Ok(());
    }
    let out = Command::new("scancel")
        .args(ids)
        .stdin(Stdio::null())
        .output()
        .await
        .map_err(|e| format!("scancel could not run: {e}"))?;
    if out.status.success() {
        Ok(())
    } else {
        Err(format!(
            "scancel {}: {}",
            ids.join(" "),
            String::from_utf8_lossy(&out.stderr).trim()
        ))
    }
}
