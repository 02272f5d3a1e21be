//! The server's jobs: long work (planning, training, collection) with its parameters,
//! status, last progress and loss history. A job row is written when the job is
//! accepted and updated as it runs, so a restarted server knows what was running.

use rusqlite::{params, OptionalExtension, Row};
use serde_json::Value;

use super::{Store, StoreError};

/// One job as stored: the API's job ([`dammp_shared::api::Job`]).
pub use dammp_shared::api::Job as JobRecord;
pub use dammp_shared::api::JobStatus;
use dammp_shared::api::{JobProgress, LossPoint};
use dammp_shared::jobs::JobSpec;
use dammp_shared::outputs::StageOutput;

fn parse_status(text: &str) -> Result<JobStatus, StoreError> {
    JobStatus::from_name(text).ok_or_else(|| StoreError::Corrupt(format!("job status `{text}`")))
}

const COLUMNS: &str = "id, kind, params_json, status, progress_json, losses_json, error, \
                       result_json, created_at, started_at, finished_at, owner, heavy";

fn parse_json(text: &str) -> rusqlite::Result<Value> {
    serde_json::from_str(text).map_err(|e| {
        rusqlite::Error::FromSqlConversionFailure(0, rusqlite::types::Type::Text, Box::new(e))
    })
}

/// A stored job's kind and parameters (a row that no longer reads as a job is damaged).
fn parse_spec(kind: &str, params: &str) -> rusqlite::Result<JobSpec> {
    JobSpec::from_stored(kind, &parse_json(params)?).map_err(|e| {
        rusqlite::Error::FromSqlConversionFailure(
            2,
            rusqlite::types::Type::Text,
            format!("job `{kind}`: {e}").into(),
        )
    })
}

/// A stored progress object: what of it reads (an unreadable one reads as none yet).
pub(crate) fn parse_progress(text: &str) -> JobProgress {
    serde_json::from_str(text).unwrap_or_default()
}

/// A stored loss history: its readable points (one that does not parse is skipped).
pub(crate) fn parse_losses(text: &str) -> Vec<LossPoint> {
    serde_json::from_str::<Vec<Value>>(text)
        .unwrap_or_default()
        .into_iter()
        .filter_map(|p| serde_json::from_value(p).ok())
        .collect()
}

/// A stored result: the stages' outputs that read (one written by an older version
/// that no longer reads is left out).
pub(crate) fn parse_result(text: &str) -> Vec<StageOutput> {
    serde_json::from_str::<Vec<Value>>(text)
        .unwrap_or_default()
        .into_iter()
        .filter_map(|s| serde_json::from_value(s).ok())
        .collect()
}

fn job_from_row(r: &Row<'_>) -> rusqlite::Result<(JobRecord, String)> {
    let status: String = r.get(3)?;
    let result: Option<String> = r.get(7)?;
    Ok((
        JobRecord {
            id: r.get(0)?,
            spec: parse_spec(&r.get::<_, String>(1)?, &r.get::<_, String>(2)?)?,
            status: JobStatus::Queued,
            progress: parse_progress(&r.get::<_, String>(4)?),
            losses: parse_losses(&r.get::<_, String>(5)?),
            error: r.get(6)?,
            result: result.as_deref().map(parse_result),
            created_at: r.get(8)?,
            started_at: r.get(9)?,
            finished_at: r.get(10)?,
            owner: r.get(11)?,
            heavy: r.get(12)?,
        },
        status,
    ))
}

fn finish_row(row: (JobRecord, String)) -> Result<JobRecord, StoreError> {
    let (mut job, status) = row;
    job.status = parse_status(&status)?;
    Ok(job)
}

/// The server's jobs: spec, status, progress, losses and results.
pub trait JobStore {
    /// Records a new job as queued and returns it: what it runs, who started it and
    /// whether it is heavy.
    fn insert_job(&self, spec: &JobSpec, owner: &str, heavy: bool)
        -> Result<JobRecord, StoreError>;

    /// Jobs that are queued or running, oldest first.
    fn active_jobs(&self) -> Result<Vec<JobRecord>, StoreError>;

    /// One job by id, if it exists.
    fn job(&self, id: i64) -> Result<Option<JobRecord>, StoreError>;

    /// Jobs, newest first.
    fn jobs(&self, limit: usize) -> Result<Vec<JobRecord>, StoreError>;

    /// Moves a job to `status`, stamping start or finish times as they apply.
    fn set_job_status(
        &self,
        id: i64,
        status: JobStatus,
        error: Option<&str>,
    ) -> Result<(), StoreError>;

    /// Stores the latest progress and loss history of a running job.
    fn set_job_progress(
        &self,
        id: i64,
        progress: &JobProgress,
        losses: &[LossPoint],
    ) -> Result<(), StoreError>;

    /// Stores what each of a finished job's stages printed as its result.
    fn set_job_result(&self, id: i64, result: &[StageOutput]) -> Result<(), StoreError>;

    /// Marks every job that was queued or running as interrupted (a server start after
    /// a stop or crash) and returns how many there were.
    fn interrupt_unfinished_jobs(&self) -> Result<usize, StoreError>;
}

impl JobStore for Store {
    fn insert_job(
        &self,
        spec: &JobSpec,
        owner: &str,
        heavy: bool,
    ) -> Result<JobRecord, StoreError> {
        self.conn().execute(
            "INSERT INTO jobs (kind, params_json, status, owner, heavy) VALUES (?1, ?2, 'queued', ?3, ?4)",
            params![spec.kind(), spec.params().to_string(), owner, heavy],
        )?;
        let id = self.conn().last_insert_rowid();
        self.job(id)?
            .ok_or_else(|| StoreError::Corrupt(format!("job {id} vanished after insert")))
    }

    fn active_jobs(&self) -> Result<Vec<JobRecord>, StoreError> {
        let mut stmt = self.conn().prepare(&format!(
            "SELECT {COLUMNS} FROM jobs WHERE status IN ('queued', 'running') ORDER BY id"
        ))?;
        let rows = stmt.query_map([], job_from_row)?;
        rows.map(|r| finish_row(r?)).collect()
    }

    fn job(&self, id: i64) -> Result<Option<JobRecord>, StoreError> {
        let row = self
            .conn()
            .query_row(
                &format!("SELECT {COLUMNS} FROM jobs WHERE id = ?1"),
                params![id],
                job_from_row,
            )
            .optional()?;
        row.map(finish_row).transpose()
    }

    fn jobs(&self, limit: usize) -> Result<Vec<JobRecord>, StoreError> {
        let mut stmt = self.conn().prepare(&format!(
            "SELECT {COLUMNS} FROM jobs ORDER BY id DESC LIMIT ?1"
        ))?;
        let rows = stmt.query_map(params![limit as i64], job_from_row)?;
        rows.map(|r| finish_row(r?)).collect()
    }

    fn set_job_status(
        &self,
        id: i64,
        status: JobStatus,
        error: Option<&str>,
    ) -> Result<(), StoreError> {
        let stamp = "strftime('%Y-%m-%dT%H:%M:%fZ', 'now')";
        let sql = match status {
            JobStatus::Running => format!(
                "UPDATE jobs SET status = ?1, error = ?2, started_at = {stamp}, finished_at = NULL WHERE id = ?3"
            ),
            JobStatus::Queued => {
                "UPDATE jobs SET status = ?1, error = ?2, finished_at = NULL WHERE id = ?3".into()
            }
            _ => format!(
                "UPDATE jobs SET status = ?1, error = ?2, finished_at = {stamp} WHERE id = ?3"
            ),
        };
        self.conn()
            .execute(&sql, params![status.as_str(), error, id])?;
        Ok(())
    }

    fn set_job_progress(
        &self,
        id: i64,
        progress: &JobProgress,
        losses: &[LossPoint],
    ) -> Result<(), StoreError> {
        self.conn().execute(
            "UPDATE jobs SET progress_json = ?1, losses_json = ?2 WHERE id = ?3",
            params![
                serde_json::to_string(progress).expect("plain data"),
                serde_json::to_string(losses).expect("plain data"),
                id
            ],
        )?;
        Ok(())
    }

    fn set_job_result(&self, id: i64, result: &[StageOutput]) -> Result<(), StoreError> {
        self.conn().execute(
            "UPDATE jobs SET result_json = ?1 WHERE id = ?2",
            params![serde_json::to_string(result).expect("plain data"), id],
        )?;
        Ok(())
    }

    fn interrupt_unfinished_jobs(&self) -> Result<usize, StoreError> {
        Ok(self.conn().execute(
            "UPDATE jobs SET status = 'interrupted', finished_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now')
             WHERE status IN ('queued', 'running')",
            [],
        )?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn plan_job() -> JobSpec {
        serde_json::from_value(json!({"kind": "plan", "params": {"dataset": "d", "n": 5}})).unwrap()
    }

    #[test]
    fn job_lifecycle_round_trips() {
        let dir = tempfile::tempdir().unwrap();
        let store = Store::open(dir.path()).unwrap();
        let job = store.insert_job(&plan_job(), "ann", true).unwrap();
        assert_eq!(job.status, JobStatus::Queued);
        assert_eq!(job.owner.as_deref(), Some("ann"));
        assert!(job.heavy);
        assert_eq!(store.active_jobs().unwrap().len(), 1);
        assert_eq!(job.spec, plan_job());
        store
            .set_job_status(job.id, JobStatus::Running, None)
            .unwrap();
        store
            .set_job_progress(
                job.id,
                &JobProgress {
                    done: 2,
                    ..JobProgress::default()
                },
                &[LossPoint {
                    epoch: 1,
                    train_loss: 0.5,
                    ..LossPoint::default()
                }],
            )
            .unwrap();
        let running = store.job(job.id).unwrap().unwrap();
        assert_eq!(running.status, JobStatus::Running);
        assert!(running.started_at.is_some());
        assert_eq!(running.progress.done, 2);
        assert_eq!(running.losses.len(), 1);
        // A stored history with a point that does not parse reads without it.
        assert_eq!(
            parse_losses(r#"[{"epoch":1,"train_loss":0.5},{"epoch":"bad"}]"#).len(),
            1
        );
        assert_eq!(parse_progress("not json"), JobProgress::default());
        assert_eq!(store.interrupt_unfinished_jobs().unwrap(), 1);
        let after = store.job(job.id).unwrap().unwrap();
        assert_eq!(after.status, JobStatus::Interrupted);
        assert!(store.active_jobs().unwrap().is_empty());
        assert!(after.finished_at.is_some());
        assert!(store.job(job.id + 1).unwrap().is_none());
        assert_eq!(store.jobs(10).unwrap().len(), 1);
    }
}
