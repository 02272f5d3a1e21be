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
//! others wait as `queued`. Children run at a lower CPU priority than the server
//! (`nice`, 10 by default), so throws stay responsive while a job trains. The job row
//! in the database is the record, with who started it: a server that starts finds jobs
//! that were queued or running and marks them `interrupted`, except those running as
//! Slurm arrays (`"executor": "slurm"`), whose tasks go on without it: it follows
//! their arrays again (`dammp slurm ... --attach JOB`). Cancelling such a job cancels
//! its arrays (`scancel`).
//!
//! On a shared server every start is checked against its caller's [`Limits`] (jobs
//! queued or running per user, heavy ones per user and on the whole server); a start
//! over a limit is refused with the jobs that hold it and stores nothing.

mod runner;
pub mod spec;

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use tokio::sync::{watch, Semaphore};

use dammp_shared::access::may_control_job;
use dammp_shared::vocab::Role;

use dammp_store::{JobRecord, JobStatus, PooledStore, StoreError, StorePool};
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
    /// A start over a quota; the jobs that hold it.
    #[error("{message}")]
    Quota {
        message: String,
        running: Vec<JobRecord>,
    },
    /// Job control by someone who may not.
    #[error("{0}")]
    Forbidden(String),
    #[error(transparent)]
    Store(#[from] StoreError),
}

/// What one caller may have queued or running at once.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Jobs of any kind of this user.
    pub jobs: usize,
    /// Heavy jobs of this user.
    pub heavy_jobs: usize,
    /// Heavy jobs of all users.
    pub heavy_at_once: usize,
}

/// Who starts or controls a job.
#[derive(Debug, Clone, PartialEq)]
pub struct Submitter {
    pub name: String,
    pub role: Role,
    /// None: no quotas (a server without a token file).
    pub limits: Option<Limits>,
}

impl Submitter {
    /// The server itself (its bootstrap job).
    pub fn server() -> Self {
        Submitter {
            name: "server".into(),
            role: Role::Admin,
            limits: None,
        }
    }
}

fn listing(jobs: &[&JobRecord]) -> String {
    jobs.iter()
        .map(|j| {
            format!(
                "#{} {} by {} ({})",
                j.id,
                j.spec.kind(),
                j.owner.as_deref().unwrap_or("unknown"),
                j.status.as_str()
            )
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// Checks a new job against the limits and what is active; the refusal names the jobs.
fn check_quota(by: &Submitter, heavy: bool, active: &[JobRecord]) -> Result<(), JobError> {
    let Some(l) = by.limits else {
        return Ok(());
    };
    let mine: Vec<&JobRecord> = active
        .iter()
        .filter(|j| j.owner.as_deref() == Some(by.name.as_str()))
        .collect();
    let refuse = |message: String, holding: Vec<&JobRecord>| {
        Err(JobError::Quota {
            message: if holding.is_empty() {
                message
            } else {
                format!("{message}; active: {}", listing(&holding))
            },
            running: holding.into_iter().cloned().collect(),
        })
    };
    if l.jobs == 0 {
        return refuse(
            format!(
                "{} ({}) may not start jobs on this server",
                by.name, by.role
            ),
            Vec::new(),
        );
    }
    if mine.len() >= l.jobs {
        return refuse(
            format!(
                "{} already has {} jobs queued or running; the {} quota is {}",
                by.name,
                mine.len(),
                by.role,
                l.jobs
            ),
            mine,
        );
    }
    if heavy {
        let my_heavy: Vec<&JobRecord> = mine.iter().copied().filter(|j| j.heavy).collect();
        if my_heavy.len() >= l.heavy_jobs {
            return refuse(
                format!(
                    "this job is heavy and {} may have {} heavy jobs queued or running (the {} quota)",
                    by.name, l.heavy_jobs, by.role
                ),
                my_heavy,
            );
        }
        let all_heavy: Vec<&JobRecord> = active.iter().filter(|j| j.heavy).collect();
        if all_heavy.len() >= l.heavy_at_once {
            return refuse(
                format!(
                    "this job is heavy and the server runs {} heavy jobs at once; wait for a free slot",
                    l.heavy_at_once
                ),
                all_heavy,
            );
        }
    }
    Ok(())
}

struct LiveJob {
    updates: watch::Sender<JobRecord>,
    cancel: Arc<tokio::sync::Notify>,
}

/// Starts, tracks and cancels jobs.
pub struct JobManager {
    /// The data directory's open databases (shared with the API's handlers).
    stores: StorePool,
    exe: PathBuf,
    workers: Arc<Semaphore>,
    live: Mutex<HashMap<i64, LiveJob>>,
    /// Held while a start is checked against the quotas and recorded.
    admission: Mutex<()>,
    /// CPU priority of the jobs' processes (`nice`, 0-19).
    nice: u8,
}

impl JobManager {
    /// Jobs on the databases of `stores`; `exe` is the `dammp` binary the stages run,
    /// at CPU priority `nice`.
    pub fn new(
        stores: StorePool,
        exe: PathBuf,
        workers: usize,
        nice: u8,
    ) -> Result<Arc<Self>, JobError> {
        let store = stores.get()?;
        // Jobs whose Slurm arrays go on without this server: followed again.
        let mut on_slurm = Vec::new();
        if store.read_only() {
            tracing::warn!("the data directory is read-only: jobs cannot start");
        } else {
            on_slurm = store
                .active_jobs()?
                .into_iter()
                .filter(|j| j.status == JobStatus::Running)
                .filter_map(|j| {
                    let array = j.progress.slurm.as_ref()?.job_id.clone();
                    Some((j, array))
                })
                .collect::<Vec<_>>();
            let n = store.interrupt_unfinished_jobs()?;
            if n > on_slurm.len() {
                tracing::warn!(
                    jobs = n - on_slurm.len(),
                    "marked jobs of a previous run as interrupted"
                );
            }
        }
        let this = Arc::new(Self {
            stores,
            exe,
            workers: Arc::new(Semaphore::new(workers.max(1))),
            live: Mutex::new(HashMap::new()),
            admission: Mutex::new(()),
            nice,
        });
        for (job, array) in on_slurm {
            tracing::info!(job = job.id, slurm_job = %array, "following a Slurm array again");
            store.set_job_status(job.id, JobStatus::Queued, None)?;
            let job = store.job(job.id)?.ok_or(JobError::NotFound(job.id))?;
            let spec = job.spec.clone();
            this.launch(job, spec, Some(array));
        }
        drop(store);
        Ok(this)
    }

    fn store(&self) -> Result<PooledStore, JobError> {
        Ok(self.stores.get()?)
    }

    /// Validates a job, checks it against the submitter's quota and queues it; it
    /// starts when a worker is free.
    pub fn submit(self: &Arc<Self>, spec: JobSpec, by: &Submitter) -> Result<JobRecord, JobError> {
        spec.validate().map_err(JobError::Invalid)?;
        let heavy = spec.is_heavy();
        let job = {
            let _admission = self.admission.lock().expect("jobs");
            let store = self.store()?;
            check_quota(by, heavy, &store.active_jobs()?)?;
            store.insert_job(&spec, &by.name, heavy)?
        };
        self.launch(job.clone(), spec, None);
        Ok(job)
    }

    /// Refuses control of a job its caller may not control.
    fn check_control(job: &JobRecord, by: &Submitter, action: &str) -> Result<(), JobError> {
        if may_control_job(by.role, &by.name, job.owner.as_deref()) {
            Ok(())
        } else {
            Err(JobError::Forbidden(format!(
                "job {} was started by {}; only it or an admin may {action} it",
                job.id,
                job.owner.as_deref().unwrap_or("someone else")
            )))
        }
    }

    /// Runs an interrupted, cancelled or failed job again; stages continue from what
    /// they had stored.
    /// A resumed job counts against its caller's quota like a new one.
    pub fn resume(self: &Arc<Self>, id: i64, by: &Submitter) -> Result<JobRecord, JobError> {
        let _admission = self.admission.lock().expect("jobs");
        let store = self.store()?;
        let job = store.job(id)?.ok_or(JobError::NotFound(id))?;
        Self::check_control(&job, by, "resume")?;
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
        let spec = job.spec.clone();
        check_quota(by, job.heavy, &store.active_jobs()?)?;
        store.set_job_status(id, JobStatus::Queued, None)?;
        let job = store.job(id)?.ok_or(JobError::NotFound(id))?;
        self.launch(job.clone(), spec, None);
        Ok(job)
    }

    /// Cancels a queued or running job (its child process is killed; what it had
    /// committed stays).
    pub fn cancel(&self, id: i64, by: &Submitter) -> Result<JobRecord, JobError> {
        let store = self.store()?;
        let job = store.job(id)?.ok_or(JobError::NotFound(id))?;
        Self::check_control(&job, by, "cancel")?;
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

    fn launch(self: &Arc<Self>, job: JobRecord, spec: JobSpec, attach: Option<String>) {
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
                stores: this.stores.clone(),
                exe: this.exe.clone(),
                updates,
                cancel,
                workers: this.workers.clone(),
                nice: this.nice,
            };
            if let Err(e) = runner::run(ctx, job, spec, attach).await {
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

#[cfg(test)]
mod tests {
    use super::*;

    fn job(id: i64, owner: &str, heavy: bool) -> JobRecord {
        serde_json::from_value(serde_json::json!({
            "id": id, "kind": "plan", "params": {"dataset": "d", "n": 5},
            "owner": owner, "heavy": heavy,
        }))
        .expect("a job")
    }

    fn researcher(name: &str) -> Submitter {
        Submitter {
            name: name.into(),
            role: Role::Researcher,
            limits: Some(Limits {
                jobs: 2,
                heavy_jobs: 1,
                heavy_at_once: 1,
            }),
        }
    }

    fn refused(r: Result<(), JobError>) -> (String, Vec<i64>) {
        match r {
            Err(JobError::Quota { message, running }) => {
                (message, running.iter().map(|j| j.id).collect())
            }
            other => panic!("expected a quota refusal, got {other:?}"),
        }
    }

    #[test]
    fn quotas_count_a_users_jobs_and_the_servers_heavy_slot() {
        let ann = researcher("ann");
        assert!(check_quota(&ann, true, &[]).is_ok());
        // Ann's heavy job holds her heavy quota and the server's slot.
        let active = vec![job(1, "ann", true)];
        let (m, ids) = refused(check_quota(&ann, true, &active));
        assert!(
            m.contains("ann may have 1 heavy") && m.contains("#1 plan by ann"),
            "{m}"
        );
        assert_eq!(ids, vec![1]);
        let (m, ids) = refused(check_quota(&researcher("bob"), true, &active));
        assert!(m.contains("1 heavy jobs at once"), "{m}");
        assert_eq!(ids, vec![1]);
        assert!(check_quota(&researcher("bob"), false, &active).is_ok());
        assert!(check_quota(&ann, false, &active).is_ok());
        // Two of ann's jobs: the third is refused, bob's is not.
        let active = vec![job(1, "ann", false), job(2, "ann", false)];
        let (m, ids) = refused(check_quota(&ann, false, &active));
        assert!(m.contains("the researcher quota is 2"), "{m}");
        assert_eq!(ids, vec![1, 2]);
        assert!(check_quota(&researcher("bob"), false, &active).is_ok());
        // No limits: anything goes; a zero quota: nothing.
        assert!(check_quota(&Submitter::server(), true, &active).is_ok());
        let viewer = Submitter {
            name: "vic".into(),
            role: Role::Viewer,
            limits: Some(Limits {
                jobs: 0,
                heavy_jobs: 0,
                heavy_at_once: 1,
            }),
        };
        assert!(refused(check_quota(&viewer, false, &[]))
            .0
            .contains("may not start jobs"));
    }
}
