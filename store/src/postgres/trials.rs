//! Trial sets in PostgreSQL: executed throws with their measured landings, and the
//! attempts that produced none (the gaps).

use std::collections::HashSet;

use ::postgres::Row;
use serde_json::Value;

use super::{big, blocking, parse_json, PgStore};
use crate::prelude::TrialSetStore;
use crate::{check_same_settings, decode_f64s, encode_f64s, StoreError, StoredTrial, TrialSetInfo};

/// A trial from the columns `idx, backend, seed, drag, target_x, target_y, landing_x,
/// landing_y, error_m, success, steps, params, drawn, refused, predicted_x,
/// predicted_y`.
fn trial_from_row(r: &Row) -> Result<StoredTrial, StoreError> {
    let px: Option<f64> = r.try_get(14)?;
    let py: Option<f64> = r.try_get(15)?;
    Ok(StoredTrial {
        index: r.try_get::<_, i64>(0)? as usize,
        backend: r.try_get(1)?,
        seed: r.try_get::<_, i64>(2)? as u64,
        drag: r.try_get(3)?,
        target: [r.try_get(4)?, r.try_get(5)?],
        landing: [r.try_get(6)?, r.try_get(7)?],
        error_m: r.try_get(8)?,
        success: r.try_get(9)?,
        steps: r.try_get::<_, i64>(10)? as usize,
        params: decode_f64s(r.try_get(11)?)?,
        candidates_drawn: r.try_get::<_, i64>(12)? as usize,
        candidates_refused: r.try_get::<_, i64>(13)? as usize,
        predicted: px.zip(py).map(|(x, y)| [x, y]),
    })
}

impl TrialSetStore for PgStore {
    /// As the SQLite store (a resume under other settings is refused, the target count
    /// is updated), and safe when two processes create the same set at once.
    fn create_or_resume_trials(
        &self,
        name: &str,
        settings: &Value,
        target_count: usize,
    ) -> Result<TrialSetInfo, StoreError> {
        blocking(|| {
            let inserted = self.db().execute(
                "INSERT INTO trial_sets (name, settings_json, target_count) VALUES ($1, $2, $3)
                 ON CONFLICT (name) DO NOTHING",
                &[&name, &settings.to_string(), &big(target_count)],
            )?;
            if inserted == 0 {
                let info = self
                    .trial_set(name)?
                    .ok_or_else(|| StoreError::Corrupt(format!("trial set `{name}` vanished")))?;
                check_same_settings(name, &info.settings, settings)?;
                self.db().execute(
                    "UPDATE trial_sets SET target_count = $1 WHERE name = $2",
                    &[&big(target_count), &name],
                )?;
            }
            self.trial_set(name)?
                .ok_or_else(|| StoreError::Corrupt(format!("trial set `{name}` vanished")))
        })
    }

    fn trial_set(&self, name: &str) -> Result<Option<TrialSetInfo>, StoreError> {
        blocking(|| {
            let row = self.db().query_opt(
                "SELECT name, created_at, settings_json, target_count,
                        (SELECT COUNT(*) FROM trials WHERE trial_set = s.name)
                 FROM trial_sets s WHERE name = $1",
                &[&name],
            )?;
            let Some(r) = row else { return Ok(None) };
            Ok(Some(TrialSetInfo {
                name: r.try_get(0)?,
                created_at: r.try_get(1)?,
                settings: parse_json(r.try_get(2)?)?,
                target_count: r.try_get::<_, i64>(3)? as usize,
                stored: r.try_get::<_, i64>(4)? as usize,
            }))
        })
    }

    fn trial_indices(&self, name: &str) -> Result<HashSet<usize>, StoreError> {
        blocking(|| {
            let rows = self
                .db()
                .query("SELECT idx FROM trials WHERE trial_set = $1", &[&name])?;
            rows.iter()
                .map(|r| Ok(r.try_get::<_, i64>(0)? as usize))
                .collect()
        })
    }

    fn trial_sets_with_prefix(&self, prefix: &str) -> Result<Vec<String>, StoreError> {
        blocking(|| {
            let rows = self.db().query(
                "SELECT name FROM trial_sets WHERE starts_with(name, $1::TEXT) ORDER BY name",
                &[&prefix],
            )?;
            Ok(rows
                .iter()
                .map(|r| r.try_get(0))
                .collect::<Result<_, _>>()?)
        })
    }

    /// Its trials and gaps go with it (the tables cascade).
    fn delete_trial_set(&self, name: &str) -> Result<(), StoreError> {
        blocking(|| {
            self.db()
                .execute("DELETE FROM trial_sets WHERE name = $1", &[&name])?;
            Ok(())
        })
    }

    /// A gap recorded again replaces the reason (the SQLite store's `INSERT OR
    /// REPLACE`).
    fn record_trial_gap(&self, name: &str, index: usize, reason: &str) -> Result<(), StoreError> {
        blocking(|| {
            self.db().execute(
                "INSERT INTO trial_gaps (trial_set, idx, reason) VALUES ($1, $2, $3)
                 ON CONFLICT (trial_set, idx) DO UPDATE SET reason = EXCLUDED.reason",
                &[&name, &big(index), &reason],
            )?;
            Ok(())
        })
    }

    fn trial_gaps(&self, name: &str) -> Result<Vec<(usize, String)>, StoreError> {
        blocking(|| {
            let rows = self.db().query(
                "SELECT idx, reason FROM trial_gaps WHERE trial_set = $1 ORDER BY idx",
                &[&name],
            )?;
            rows.iter()
                .map(|r| Ok((r.try_get::<_, i64>(0)? as usize, r.try_get(1)?)))
                .collect()
        })
    }

    /// One transaction. A trial whose index is already stored (by this process or a
    /// concurrent writer) is kept as stored, as in the SQLite store.
    fn insert_trials(&mut self, name: &str, trials: &[StoredTrial]) -> Result<(), StoreError> {
        blocking(|| {
            let mut tx = self.db_mut().transaction()?;
            let stmt = tx.prepare(
                "INSERT INTO trials (trial_set, idx, backend, seed, drag, target_x, target_y,
                                     landing_x, landing_y, error_m, success, steps, params,
                                     drawn, refused, predicted_x, predicted_y)
                 VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11, $12, $13, $14, $15,
                         $16, $17)
                 ON CONFLICT (trial_set, idx) DO NOTHING",
            )?;
            for t in trials {
                tx.execute(
                    &stmt,
                    &[
                        &name,
                        &big(t.index),
                        &t.backend,
                        &(t.seed as i64),
                        &t.drag,
                        &t.target[0],
                        &t.target[1],
                        &t.landing[0],
                        &t.landing[1],
                        &t.error_m,
                        &t.success,
                        &big(t.steps),
                        &encode_f64s(&t.params),
                        &big(t.candidates_drawn),
                        &big(t.candidates_refused),
                        &t.predicted.map(|p| p[0]),
                        &t.predicted.map(|p| p[1]),
                    ],
                )?;
            }
            tx.commit()?;
            Ok(())
        })
    }

    fn trials(&self, name: &str) -> Result<Option<Vec<StoredTrial>>, StoreError> {
        blocking(|| {
            if self.trial_set(name)?.is_none() {
                return Ok(None);
            }
            let rows = self.db().query(
                "SELECT idx, backend, seed, drag, target_x, target_y, landing_x, landing_y,
                        error_m, success, steps, params, drawn, refused, predicted_x, predicted_y
                 FROM trials WHERE trial_set = $1 ORDER BY idx",
                &[&name],
            )?;
            rows.iter()
                .map(trial_from_row)
                .collect::<Result<_, _>>()
                .map(Some)
        })
    }
}
