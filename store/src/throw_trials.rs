//! Single throws run through the server (or any caller that wants them replayable):
//! the method, backend and seed, every attempt's landing, and the planned and executed
//! trajectories with the ring's flight, so a throw can be played back and exported.
//! A landing measured by a camera on a real arm can be attached afterwards.

use rusqlite::{params, OptionalExtension, Row};

use dammp_shared::api::{Attempt, TrialDetail};
use dammp_shared::vocab::{Backend, Drag, Method, Vocabulary};

use super::{Store, StoreError};

/// What a caller stores for one throw.
#[derive(Debug, Clone, PartialEq)]
pub struct NewThrowTrial {
    pub method: Method,
    pub backend: Backend,
    pub drag: Drag,
    pub seed: u64,
    pub model: Option<String>,
    pub target: [f64; 2],
    /// Landing of the last attempt (world x, y, m).
    pub landing: [f64; 2],
    pub error_m: f64,
    pub success: bool,
    /// Flow samples refused by the safety check before the executed one.
    pub candidates_refused: usize,
    /// Every attempt (one for most methods, two for residual correction).
    pub attempts: Vec<Attempt>,
    /// Trajectories, flight path and release of the last attempt.
    pub detail: TrialDetail,
    /// Who threw it.
    pub made_by: Option<String>,
}

/// A stored throw without its bulky detail: the API's trial summary.
pub use dammp_shared::api::TrialSummary as ThrowTrialRecord;

/// Which throws to list.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ThrowTrialFilter {
    pub method: Option<Method>,
    pub backend: Option<Backend>,
}

/// A vocabulary column: its stored name read back as the value.
fn vocabulary<T: Vocabulary>(r: &Row<'_>, column: usize) -> rusqlite::Result<T> {
    let name: String = r.get(column)?;
    T::from_name(&name).map_err(|e| {
        rusqlite::Error::FromSqlConversionFailure(column, rusqlite::types::Type::Text, Box::new(e))
    })
}

const COLUMNS: &str = "id, created_at, method, backend, drag, seed, model, target_x, target_y, \
                       landing_x, landing_y, error_m, success, resamples, attempts_json, measured_x, measured_y, made_by, measured_sigma_m";

fn record_from_row(r: &Row<'_>) -> rusqlite::Result<ThrowTrialRecord> {
    let attempts: String = r.get(14)?;
    let measured_x: Option<f64> = r.get(15)?;
    let measured_y: Option<f64> = r.get(16)?;
    Ok(ThrowTrialRecord {
        id: r.get(0)?,
        created_at: r.get(1)?,
        method: vocabulary(r, 2)?,
        backend: vocabulary(r, 3)?,
        drag: vocabulary(r, 4)?,
        seed: r.get::<_, i64>(5)? as u64,
        model: r.get(6)?,
        target: [r.get(7)?, r.get(8)?],
        r: f64::hypot(r.get(7)?, r.get(8)?),
        landing: [r.get(9)?, r.get(10)?],
        error_m: r.get(11)?,
        success: r.get(12)?,
        candidates_refused: r.get::<_, i64>(13)? as usize,
        attempts: serde_json::from_str(&attempts).map_err(|e| {
            rusqlite::Error::FromSqlConversionFailure(14, rusqlite::types::Type::Text, Box::new(e))
        })?,
        measured_landing: measured_x.zip(measured_y).map(|(x, y)| [x, y]),
        measured_sigma_m: r.get(18)?,
        made_by: r.get(17)?,
    })
}

/// Single throws made through the API or the page, with their trials.
pub trait ThrowTrialStore {
    /// Stores a throw and returns its id.
    fn insert_throw_trial(&self, t: &NewThrowTrial) -> Result<i64, StoreError>;

    /// One throw with its detail (trajectories, flight, release).
    fn throw_trial(&self, id: i64) -> Result<Option<(ThrowTrialRecord, TrialDetail)>, StoreError>;

    /// Throws matching `filter`, newest first, and how many match in all.
    fn throw_trials(
        &self,
        filter: &ThrowTrialFilter,
        offset: usize,
        limit: usize,
    ) -> Result<(usize, Vec<ThrowTrialRecord>), StoreError>;

    /// Deletes a stored throw; false when there is no such throw.
    fn delete_throw_trial(&self, id: i64) -> Result<bool, StoreError>;

    /// Attaches a measured landing to a throw, with its standard uncertainty (m) when
    /// the measurement gave one (a camera's detection); false when there is no such
    /// throw.
    fn set_measured_landing(
        &self,
        id: i64,
        landing: [f64; 2],
        sigma_m: Option<f64>,
    ) -> Result<bool, StoreError>;
}

impl ThrowTrialStore for Store {
    fn insert_throw_trial(&self, t: &NewThrowTrial) -> Result<i64, StoreError> {
        self.conn().execute(
            "INSERT INTO throw_trials (method, backend, drag, seed, model, target_x, target_y,
                 landing_x, landing_y, error_m, success, resamples, attempts_json, detail_json, made_by)
             VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15)",
            params![
                t.method.name(),
                t.backend.name(),
                t.drag.name(),
                t.seed as i64,
                t.model,
                t.target[0],
                t.target[1],
                t.landing[0],
                t.landing[1],
                t.error_m,
                t.success,
                t.candidates_refused as i64,
                serde_json::to_string(&t.attempts).expect("plain data"),
                serde_json::to_string(&t.detail).expect("plain data"),
                t.made_by
            ],
        )?;
        Ok(self.conn().last_insert_rowid())
    }

    fn throw_trial(&self, id: i64) -> Result<Option<(ThrowTrialRecord, TrialDetail)>, StoreError> {
        let row = self
            .conn()
            .query_row(
                &format!("SELECT {COLUMNS}, detail_json FROM throw_trials WHERE id = ?1"),
                params![id],
                |r| Ok((record_from_row(r)?, r.get::<_, String>(19)?)),
            )
            .optional()?;
        row.map(|(rec, detail)| {
            let detail =
                serde_json::from_str(&detail).map_err(|e| StoreError::Corrupt(e.to_string()))?;
            Ok((rec, detail))
        })
        .transpose()
    }

    fn throw_trials(
        &self,
        filter: &ThrowTrialFilter,
        offset: usize,
        limit: usize,
    ) -> Result<(usize, Vec<ThrowTrialRecord>), StoreError> {
        let cond = "(?1 IS NULL OR method = ?1) AND (?2 IS NULL OR backend = ?2)";
        let (method, backend) = (
            filter.method.map(Method::name),
            filter.backend.map(Backend::name),
        );
        let total: i64 = self.conn().query_row(
            &format!("SELECT COUNT(*) FROM throw_trials WHERE {cond}"),
            params![method, backend],
            |r| r.get(0),
        )?;
        let mut stmt = self.conn().prepare(&format!(
            "SELECT {COLUMNS} FROM throw_trials WHERE {cond} ORDER BY id DESC LIMIT ?3 OFFSET ?4"
        ))?;
        let rows = stmt.query_map(
            params![method, backend, limit as i64, offset as i64],
            record_from_row,
        )?;
        let list = rows.collect::<rusqlite::Result<Vec<_>>>()?;
        Ok((total as usize, list))
    }

    fn delete_throw_trial(&self, id: i64) -> Result<bool, StoreError> {
        let n = self
            .conn()
            .execute("DELETE FROM throw_trials WHERE id = ?1", params![id])?;
        Ok(n == 1)
    }

    fn set_measured_landing(
        &self,
        id: i64,
        landing: [f64; 2],
        sigma_m: Option<f64>,
    ) -> Result<bool, StoreError> {
        let n = self.conn().execute(
            "UPDATE throw_trials SET measured_x = ?1, measured_y = ?2, measured_sigma_m = ?3
             WHERE id = ?4",
            params![landing[0], landing[1], sigma_m, id],
        )?;
        Ok(n == 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn trial(method: Method, backend: Backend) -> NewThrowTrial {
        NewThrowTrial {
            method,
            backend,
            drag: Drag::On,
            seed: 3,
            model: None,
            target: [1.8, 0.0],
            landing: [1.75, 0.01],
            error_m: 0.051,
            success: false,
            candidates_refused: 0,
            attempts: vec![Attempt {
                landing: [1.75, 0.01],
                ..Attempt::default()
            }],
            detail: TrialDetail {
                flight_path: vec![[0.0, 0.0, 1.0]],
                ..TrialDetail::default()
            },
            made_by: Some("ann".into()),
        }
    }

    #[test]
    fn throws_store_filter_page_and_take_a_measured_landing() {
        let dir = tempfile::tempdir().unwrap();
        let store = Store::open(dir.path()).unwrap();
        let a = store
            .insert_throw_trial(&trial(Method::Planning, Backend::Sim))
            .unwrap();
        let b = store
            .insert_throw_trial(&trial(Method::Dammp, Backend::Sim))
            .unwrap();
        let c = store
            .insert_throw_trial(&trial(Method::Dammp, Backend::Reality))
            .unwrap();
        let (total, all) = store
            .throw_trials(&ThrowTrialFilter::default(), 0, 10)
            .unwrap();
        assert_eq!(total, 3);
        assert_eq!(all.iter().map(|t| t.id).collect::<Vec<_>>(), vec![c, b, a]);
        let filter = ThrowTrialFilter {
            method: Some(Method::Dammp),
            backend: None,
        };
        let (n, page) = store.throw_trials(&filter, 1, 1).unwrap();
        assert_eq!((n, page.len(), page[0].id), (2, 1, b));
        let (rec, detail) = store.throw_trial(a).unwrap().unwrap();
        assert_eq!(rec.seed, 3);
        assert_eq!(rec.made_by.as_deref(), Some("ann"));
        assert_eq!(detail.flight_path[0][2], 1.0);
        assert_eq!(rec.method, Method::Planning);
        assert_eq!(rec.attempts[0].landing, [1.75, 0.01]);
        assert!(rec.measured_landing.is_none());
        assert!(store
            .set_measured_landing(a, [1.7, 0.02], Some(0.004))
            .unwrap());
        assert!(!store.set_measured_landing(999, [1.7, 0.02], None).unwrap());
        assert!(store.delete_throw_trial(c).unwrap());
        assert!(!store.delete_throw_trial(c).unwrap());
        assert!(store.throw_trial(c).unwrap().is_none());
        let (rec, _) = store.throw_trial(a).unwrap().unwrap();
        assert_eq!(rec.measured_landing, Some([1.7, 0.02]));
        assert_eq!(rec.measured_sigma_m, Some(0.004));
    }
}
