//! Jobs: long work (planning, training, collection, the whole pipeline) run off the
//! HTTP runtime, with progress, cancellation and persistence.
//!
//! Each stage of a job runs as a child `dammp --json ...` process of the same binary:
//! its JSON-lines output carries progress and losses, cancelling kills it, and a crash
//! of either side cannot corrupt the other. The child watches its standard input
//! (`--lifeline`) and exits when the server goes away, so a killed server leaves no
//! work running. Every command commits its results in batches and resumes from what
//! is stored, so a cancelled or interrupted job resumes by running its stages again.
//!
//! At most `workers` jobs run at once (each child uses every core through rayon);
//! others wait as `queued`. The job row in the database is the record: a server that
//! starts finds jobs that were queued or running and marks them `interrupted`.

mod runner;
pub mod spec;

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use tokio::sync::{watch, Semaphore};

use crate::store::{JobRecord, JobStatus, Store, StoreError};
pub use spec::{JobPlan, JobSpec};

/// Errors of job control.
#[derive(Debug, thiserror::Error)]
pub enum JobError {
    #[error("{0}")]
    Invalid(String),
    #[error("no job with id {0}")]
    NotFound(i64),
    #[error("job {id} is {status}; {action} needs a job that is {needs}")]
    WrongState {
        id: i64,
        status: &'static str,
        action: &'static str,
        needs: &'static str,
    },
    #[error(transparent)]
    Store(#[from] StoreError),
}

struct LiveJob {
    updates: watch::Sender<JobRecord>,
    cancel: Arc<tokio::sync::Notify>,
}

/// Starts, tracks and cancels jobs.
pub struct JobManager {
    data_dir: PathBuf,
    exe: PathBuf,
    workers: Arc<Semaphore>,
    live: Mutex<HashMap<i64, LiveJob>>,
}

impl JobManager {
    /// `exe` is the `dammp` binary the stages run.
    pub fn new(data_dir: PathBuf, exe: PathBuf, workers: usize) -> Result<Arc<Self>, JobError> {
        let store = Store::open(&data_dir)?;
        if store.read_only() {
            tracing::warn!("the data directory is read-only: jobs cannot start");
        } else {
            let n = store.interrupt_unfinished_jobs()?;
            if n > 0 {
                tracing::warn!(jobs = n, "marked jobs of a previous run as interrupted");
            }
        }
        Ok(Arc::new(Self {
            data_dir,
            exe,
            workers: Arc::new(Semaphore::new(workers.max(1))),
            live: Mutex::new(HashMap::new()),
        }))
    }

    fn store(&self) -> Result<Store, JobError> {
        Ok(Store::open(&self.data_dir)?)
    }

    /// Validates and queues a job; it starts when a worker is free.
    pub fn submit(self: &Arc<Self>, spec: JobSpec) -> Result<JobRecord, JobError> {
        spec.validate().map_err(JobError::Invalid)?;
        let job = self.store()?.insert_job(spec.kind(), &spec.params())?;
        self.launch(job.clone(), spec);
        Ok(job)
    }

    /// Runs an interrupted, cancelled or failed job again; stages continue from what
    /// they had stored.
    pub fn resume(self: &Arc<Self>, id: i64) -> Result<JobRecord, JobError> {
        let store = self.store()?;
        let job = store.job(id)?.ok_or(JobError::NotFound(id))?;
        if !matches!(
            job.status,
            JobStatus::Interrupted | JobStatus::Cancelled | JobStatus::Failed
        ) || self.live.lock().expect("jobs").contains_key(&id)
        {
            return Err(JobError::WrongState {
                id,
                status: job.status.as_str(),
                action: "resume",
                needs: "interrupted, cancelled or failed",
            });
        }
        let spec = JobSpec::from_stored(&job.kind, &job.params).map_err(JobError::Invalid)?;
        store.set_job_status(id, JobStatus::Queued, None)?;
        let job = store.job(id)?.ok_or(JobError::NotFound(id))?;
        self.launch(job.clone(), spec);
        Ok(job)
    }

    /// Cancels a queued or running job (its child process is killed; what it had
    /// committed stays).
    pub fn cancel(&self, id: i64) -> Result<JobRecord, JobError> {
        let store = self.store()?;
        let job = store.job(id)?.ok_or(JobError::NotFound(id))?;
        let live = self.live.lock().expect("jobs");
        match live.get(&id) {
            Some(l) if !job.status.is_final() => {
                l.cancel.notify_one();
                Ok(job)
            }
            _ => Err(JobError::WrongState {
                id,
                status: job.status.as_str(),
                action: "cancel",
                needs: "queued or running",
            }),
        }
    }

    pub fn get(&self, id: i64) -> Result<JobRecord, JobError> {
        self.store()?.job(id)?.ok_or(JobError::NotFound(id))
    }

    pub fn list(&self, limit: usize) -> Result<Vec<JobRecord>, JobError> {
        Ok(self.store()?.jobs(limit)?)
    }

    /// A receiver of a live job's updates, or None when the job is not running here.
    pub fn subscribe(&self, id: i64) -> Option<watch::Receiver<JobRecord>> {
        self.live
            .lock()
            .expect("jobs")
            .get(&id)
            .map(|l| l.updates.subscribe())
    }

    fn launch(self: &Arc<Self>, job: JobRecord, spec: JobSpec) {
        let (updates, _) = watch::channel(job.clone());
        let cancel = Arc::new(tokio::sync::Notify::new());
        self.live.lock().expect("jobs").insert(
            job.id,
            LiveJob {
                updates: updates.clone(),
                cancel: cancel.clone(),
            },
        );
        let this = self.clone();
        tokio::spawn(async move {
            let id = job.id;
            let ctx = runner::RunContext {
                data_dir: this.data_dir.clone(),
                exe: this.exe.clone(),
                updates,
                cancel,
                workers: this.workers.clone(),
            };
            if let Err(e) = runner::run(ctx, job, spec).await {
                tracing::error!(job = id, error = %e, "job bookkeeping failed");
            }
            this.live.lock().expect("jobs").remove(&id);
        });
    }

    /// Whether any job (of any status) was ever recorded.
    pub fn has_any(&self) -> Result<bool, JobError> {
        Ok(!self.store()?.jobs(1)?.is_empty())
    }
}
