//! Single throws in PostgreSQL, with their attempts and replayable detail.

use ::postgres::Row;

use dammp_shared::api::TrialDetail;
use dammp_shared::vocab::{Backend, Method, Vocabulary};

use super::{big, blocking, PgStore};
use crate::prelude::ThrowTrialStore;
use crate::{NewThrowTrial, StoreError, ThrowTrialFilter, ThrowTrialRecord};

const COLUMNS: &str = "id, created_at, method, backend, drag, seed, model, target_x, target_y, \
                       landing_x, landing_y, error_m, success, resamples, attempts_json, \
                       measured_x, measured_y, made_by, measured_sigma_m";

/// A vocabulary column: its stored name read back as the value (another name is a
/// damaged row).
fn vocabulary<T: Vocabulary>(r: &Row, column: usize) -> Result<T, StoreError> {
    let name: &str = r.try_get(column)?;
    T::from_name(name).map_err(|e| StoreError::Corrupt(e.to_string()))
}

/// A throw's summary from the columns [`COLUMNS`].
fn record_from_row(r: &Row) -> Result<ThrowTrialRecord, StoreError> {
    let (x, y): (f64, f64) = (r.try_get(7)?, r.try_get(8)?);
    let id: i64 = r.try_get(0)?;
    let measured_x: Option<f64> = r.try_get(15)?;
    let measured_y: Option<f64> = r.try_get(16)?;
    Ok(ThrowTrialRecord {
        id,
        created_at: r.try_get(1)?,
        method: vocabulary(r, 2)?,
        backend: vocabulary(r, 3)?,
        drag: vocabulary(r, 4)?,
        seed: r.try_get::<_, i64>(5)? as u64,
        model: r.try_get(6)?,
        target: [x, y],
        r: x.hypot(y),
        landing: [r.try_get(9)?, r.try_get(10)?],
        error_m: r.try_get(11)?,
        success: r.try_get(12)?,
        candidates_refused: r.try_get::<_, i64>(13)? as usize,
        attempts: serde_json::from_str(r.try_get(14)?)
            .map_err(|e| StoreError::Corrupt(format!("throw {id}'s attempts: {e}")))?,
        measured_landing: measured_x.zip(measured_y).map(|(x, y)| [x, y]),
        measured_sigma_m: r.try_get(18)?,
        made_by: r.try_get(17)?,
    })
}

impl ThrowTrialStore for PgStore {
    fn insert_throw_trial(&self, t: &NewThrowTrial) -> Result<i64, StoreError> {
        blocking(|| {
            let row = self.db().query_one(
                "INSERT INTO throw_trials (method, backend, drag, seed, model, target_x, target_y,
                     landing_x, landing_y, error_m, success, resamples, attempts_json, detail_json,
                     made_by)
                 VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11, $12, $13, $14, $15)
                 RETURNING id",
                &[
                    &t.method.name(),
                    &t.backend.name(),
                    &t.drag.name(),
                    &(t.seed as i64),
                    &t.model,
                    &t.target[0],
                    &t.target[1],
                    &t.landing[0],
                    &t.landing[1],
                    &t.error_m,
                    &t.success,
                    &big(t.candidates_refused),
                    &serde_json::to_string(&t.attempts).expect("plain data"),
                    &serde_json::to_string(&t.detail).expect("plain data"),
                    &t.made_by,
                ],
            )?;
            Ok(row.try_get(0)?)
        })
    }

    fn throw_trial(&self, id: i64) -> Result<Option<(ThrowTrialRecord, TrialDetail)>, StoreError> {
        blocking(|| {
            let row = self.db().query_opt(
                &format!("SELECT {COLUMNS}, detail_json FROM throw_trials WHERE id = $1"),
                &[&id],
            )?;
            let Some(r) = row else { return Ok(None) };
            let detail = serde_json::from_str(r.try_get(19)?)
                .map_err(|e| StoreError::Corrupt(e.to_string()))?;
            Ok(Some((record_from_row(&r)?, detail)))
        })
    }

    fn throw_trials(
        &self,
        filter: &ThrowTrialFilter,
        offset: usize,
        limit: usize,
    ) -> Result<(usize, Vec<ThrowTrialRecord>), StoreError> {
        blocking(|| {
            let cond =
                "($1::TEXT IS NULL OR method = $1::TEXT) AND ($2::TEXT IS NULL OR backend = $2::TEXT)";
            let (method, backend) = (
                filter.method.map(Method::name),
                filter.backend.map(Backend::name),
            );
            let total: i64 = self
                .db()
                .query_one(
                    &format!("SELECT COUNT(*) FROM throw_trials WHERE {cond}"),
                    &[&method, &backend],
                )?
                .try_get(0)?;
            let rows = self.db().query(
                &format!(
                    "SELECT {COLUMNS} FROM throw_trials WHERE {cond}
                     ORDER BY id DESC LIMIT $3 OFFSET $4"
                ),
                &[&method, &backend, &big(limit), &big(offset)],
            )?;
            let list = rows.iter().map(record_from_row).collect::<Result<_, _>>()?;
            Ok((total as usize, list))
        })
    }

    fn delete_throw_trial(&self, id: i64) -> Result<bool, StoreError> {
        blocking(|| {
            let n = self
                .db()
                .execute("DELETE FROM throw_trials WHERE id = $1", &[&id])?;
            Ok(n == 1)
        })
    }

    fn set_measured_landing(
        &self,
        id: i64,
        landing: [f64; 2],
        sigma_m: Option<f64>,
    ) -> Result<bool, StoreError> {
        blocking(|| {
            let n = self.db().execute(
                "UPDATE throw_trials SET measured_x = $1, measured_y = $2, measured_sigma_m = $3
                 WHERE id = $4",
                &[&landing[0], &landing[1], &sigma_m, &id],
            )?;
            Ok(n == 1)
        })
    }
}
