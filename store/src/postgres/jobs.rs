//! The server's jobs in PostgreSQL: spec, status, progress, losses and results.

use ::postgres::Row;

use dammp_shared::api::{JobProgress, LossPoint};
use dammp_shared::jobs::JobSpec;
use dammp_shared::outputs::StageOutput;

use super::{big, blocking, parse_json, PgStore};
use crate::jobs::{parse_losses, parse_progress, parse_result};
use crate::prelude::JobStore;
use crate::{JobRecord, JobStatus, StoreError};

const COLUMNS: &str = "id, kind, params_json, status, progress_json, losses_json, error, \
                       result_json, created_at, started_at, finished_at, owner, heavy";

/// A job from the columns [`COLUMNS`]. A kind, parameters or status that no longer
/// read as a job are a damaged row; progress, losses and results keep what reads.
fn job_from_row(r: &Row) -> Result<JobRecord, StoreError> {
    let kind: &str = r.try_get(1)?;
    let spec = JobSpec::from_stored(kind, &parse_json(r.try_get(2)?)?)
        .map_err(|e| StoreError::Corrupt(format!("job `{kind}`: {e}")))?;
    let status: &str = r.try_get(3)?;
    let status = JobStatus::from_name(status)
        .ok_or_else(|| StoreError::Corrupt(format!("job status `{status}`")))?;
    let result: Option<&str> = r.try_get(7)?;
    Ok(JobRecord {
        id: r.try_get(0)?,
        spec,
        status,
        progress: parse_progress(r.try_get(4)?),
        losses: parse_losses(r.try_get(5)?),
        error: r.try_get(6)?,
        result: result.map(parse_result),
        created_at: r.try_get(8)?,
        started_at: r.try_get(9)?,
        finished_at: r.try_get(10)?,
        owner: r.try_get(11)?,
        heavy: r.try_get(12)?,
    })
}

impl JobStore for PgStore {
    fn insert_job(
        &self,
        spec: &JobSpec,
        owner: &str,
        heavy: bool,
    ) -> Result<JobRecord, StoreError> {
        blocking(|| {
            let id: i64 = self
                .db()
                .query_one(
                    "INSERT INTO jobs (kind, params_json, status, owner, heavy)
                     VALUES ($1, $2, 'queued', $3, $4) RETURNING id",
                    &[&spec.kind(), &spec.params().to_string(), &owner, &heavy],
                )?
                .try_get(0)?;
            self.job(id)?
                .ok_or_else(|| StoreError::Corrupt(format!("job {id} vanished after insert")))
        })
    }

    fn active_jobs(&self) -> Result<Vec<JobRecord>, StoreError> {
        blocking(|| {
            let rows = self.db().query(
                &format!(
                    "SELECT {COLUMNS} FROM jobs WHERE status IN ('queued', 'running') ORDER BY id"
                ),
                &[],
            )?;
            rows.iter().map(job_from_row).collect()
        })
    }

    fn job(&self, id: i64) -> Result<Option<JobRecord>, StoreError> {
        blocking(|| {
            let row = self
                .db()
                .query_opt(&format!("SELECT {COLUMNS} FROM jobs WHERE id = $1"), &[&id])?;
            row.as_ref().map(job_from_row).transpose()
        })
    }

    fn jobs(&self, limit: usize) -> Result<Vec<JobRecord>, StoreError> {
        blocking(|| {
            let rows = self.db().query(
                &format!("SELECT {COLUMNS} FROM jobs ORDER BY id DESC LIMIT $1"),
                &[&big(limit)],
            )?;
            rows.iter().map(job_from_row).collect()
        })
    }

    /// Running stamps the start (and clears the finish), queued clears the finish,
    /// every other status stamps the finish: the times the SQLite store writes.
    fn set_job_status(
        &self,
        id: i64,
        status: JobStatus,
        error: Option<&str>,
    ) -> Result<(), StoreError> {
        blocking(|| {
            let sql = match status {
                JobStatus::Running => {
                    "UPDATE jobs SET status = $1, error = $2, started_at = stamp_millis(),
                                     finished_at = NULL WHERE id = $3"
                }
                JobStatus::Queued => {
                    "UPDATE jobs SET status = $1, error = $2, finished_at = NULL WHERE id = $3"
                }
                _ => {
                    "UPDATE jobs SET status = $1, error = $2, finished_at = stamp_millis()
                     WHERE id = $3"
                }
            };
            self.db().execute(sql, &[&status.as_str(), &error, &id])?;
            Ok(())
        })
    }

    fn set_job_progress(
        &self,
        id: i64,
        progress: &JobProgress,
        losses: &[LossPoint],
    ) -> Result<(), StoreError> {
        blocking(|| {
            self.db().execute(
                "UPDATE jobs SET progress_json = $1, losses_json = $2 WHERE id = $3",
                &[
                    &serde_json::to_string(progress).expect("plain data"),
                    &serde_json::to_string(losses).expect("plain data"),
                    &id,
                ],
            )?;
            Ok(())
        })
    }

    fn set_job_result(&self, id: i64, result: &[StageOutput]) -> Result<(), StoreError> {
        blocking(|| {
            self.db().execute(
                "UPDATE jobs SET result_json = $1 WHERE id = $2",
                &[&serde_json::to_string(result).expect("plain data"), &id],
            )?;
            Ok(())
        })
    }

    fn interrupt_unfinished_jobs(&self) -> Result<usize, StoreError> {
        blocking(|| {
            let n = self.db().execute(
                "UPDATE jobs SET status = 'interrupted', finished_at = stamp_millis()
                 WHERE status IN ('queued', 'running')",
                &[],
            )?;
            Ok(n as usize)
        })
    }
}
