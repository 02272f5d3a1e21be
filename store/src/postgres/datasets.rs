//! Datasets of planned throws in PostgreSQL: settings, one row per throw, run records.

use std::collections::{BTreeMap, HashSet};

use ::postgres::Row;
use serde_json::Value;

use dammp_shared::planning::PlanStats;

use super::{big, blocking, parse_json, PgStore};
use crate::prelude::DatasetStore;
use crate::{
    check_same_settings, decode_f64s, encode_f64s, DatasetInfo, DatasetSummary, StoreError,
    StoredThrow,
};

/// A throw from the columns `idx, target_x, target_y, steps, params,
/// throw_state_json, stats_json, stable`.
fn throw_from_row(r: &Row) -> Result<StoredThrow, StoreError> {
    let idx: i64 = r.try_get(0)?;
    let params: Vec<u8> = r.try_get(4)?;
    let state: String = r.try_get(5)?;
    let stats: String = r.try_get(6)?;
    Ok(StoredThrow {
        index: idx as usize,
        target: [r.try_get(1)?, r.try_get(2)?],
        steps: r.try_get::<_, i64>(3)? as usize,
        params: decode_f64s(&params)?,
        throw_state: serde_json::from_str(&state)
            .map_err(|e| StoreError::Corrupt(format!("throw {idx}'s state: {e}")))?,
        stats: serde_json::from_str(&stats)
            .map_err(|e| StoreError::Corrupt(format!("throw {idx}'s statistics: {e}")))?,
        stable: r.try_get(7)?,
    })
}

impl DatasetStore for PgStore {
    /// As the SQLite store, and safe when two processes create the same dataset at
    /// once: the row is inserted unless it exists, and an existing one is resumed only
    /// under its own settings.
    fn create_or_resume_dataset(
        &mut self,
        name: &str,
        settings: &Value,
        target_count: usize,
    ) -> Result<DatasetInfo, StoreError> {
        blocking(|| {
            let inserted = self.db().execute(
                "INSERT INTO datasets (name, settings_json, target_count) VALUES ($1, $2, $3)
                 ON CONFLICT (name) DO NOTHING",
                &[&name, &settings.to_string(), &big(target_count)],
            )?;
            if inserted == 0 {
                let info = self.dataset(name)?;
                check_same_settings(name, &info.settings, settings)?;
                if info.target_count != target_count {
                    self.db().execute(
                        "UPDATE datasets SET target_count = $1 WHERE name = $2",
                        &[&big(target_count), &name],
                    )?;
                }
            }
            self.dataset(name)
        })
    }

    fn dataset(&self, name: &str) -> Result<DatasetInfo, StoreError> {
        blocking(|| {
            let row = self
                .db()
                .query_opt(
                    "SELECT name, created_at, settings_json, target_count,
                            (SELECT COUNT(*) FROM throws WHERE dataset = d.name)
                     FROM datasets d WHERE name = $1",
                    &[&name],
                )?
                .ok_or_else(|| StoreError::UnknownDataset(name.to_string()))?;
            Ok(DatasetInfo {
                name: row.try_get(0)?,
                created_at: row.try_get(1)?,
                settings: parse_json(row.try_get(2)?)?,
                target_count: row.try_get::<_, i64>(3)? as usize,
                stored: row.try_get::<_, i64>(4)? as usize,
            })
        })
    }

    fn datasets(&self) -> Result<Vec<DatasetInfo>, StoreError> {
        blocking(|| {
            let names: Vec<String> = self
                .db()
                .query("SELECT name FROM datasets ORDER BY name", &[])?
                .iter()
                .map(|r| r.try_get(0))
                .collect::<Result<_, _>>()?;
            names.iter().map(|n| self.dataset(n)).collect()
        })
    }

    fn stored_indices(&self, name: &str) -> Result<HashSet<usize>, StoreError> {
        blocking(|| {
            let rows = self
                .db()
                .query("SELECT idx FROM throws WHERE dataset = $1", &[&name])?;
            rows.iter()
                .map(|r| Ok(r.try_get::<_, i64>(0)? as usize))
                .collect()
        })
    }

    /// One transaction. A throw whose index is already stored (by this process or a
    /// concurrent writer) is kept as stored, as in the SQLite store; a writer that
    /// meets another's uncommitted row waits for it to commit, then skips it.
    fn insert_throws(&mut self, name: &str, throws: &[StoredThrow]) -> Result<(), StoreError> {
        blocking(|| {
            let mut tx = self.db_mut().transaction()?;
            let stmt = tx.prepare(
                "INSERT INTO throws (dataset, idx, target_x, target_y, steps, params,
                                     throw_state_json, stats_json, stable)
                 VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9)
                 ON CONFLICT (dataset, idx) DO NOTHING",
            )?;
            for t in throws {
                tx.execute(
                    &stmt,
                    &[
                        &name,
                        &big(t.index),
                        &t.target[0],
                        &t.target[1],
                        &big(t.steps),
                        &encode_f64s(&t.params),
                        &serde_json::to_string(&t.throw_state).expect("plain data"),
                        &serde_json::to_string(&t.stats).expect("plain data"),
                        &t.stable,
                    ],
                )?;
            }
            tx.commit()?;
            Ok(())
        })
    }

    fn record_dataset_run(
        &self,
        name: &str,
        throws_added: usize,
        wall_s: f64,
        threads: usize,
    ) -> Result<(), StoreError> {
        blocking(|| {
            self.db().execute(
                "INSERT INTO dataset_runs (dataset, throws_added, wall_s, threads)
                 VALUES ($1, $2, $3, $4)",
                &[&name, &big(throws_added), &wall_s, &big(threads)],
            )?;
            Ok(())
        })
    }

    fn throws(
        &self,
        name: &str,
        offset: usize,
        limit: usize,
    ) -> Result<Vec<StoredThrow>, StoreError> {
        blocking(|| {
            self.dataset(name)?;
            let rows = self.db().query(
                "SELECT idx, target_x, target_y, steps, params, throw_state_json, stats_json, stable
                 FROM throws WHERE dataset = $1 ORDER BY idx LIMIT $2 OFFSET $3",
                &[&name, &big(limit), &big(offset)],
            )?;
            rows.iter().map(throw_from_row).collect()
        })
    }

    fn throw(&self, name: &str, index: usize) -> Result<StoredThrow, StoreError> {
        blocking(|| {
            self.dataset(name)?;
            let row = self.db().query_opt(
                "SELECT idx, target_x, target_y, steps, params, throw_state_json, stats_json, stable
                 FROM throws WHERE dataset = $1 AND idx = $2",
                &[&name, &big(index)],
            )?;
            match row {
                Some(r) => throw_from_row(&r),
                None => Err(StoreError::UnknownThrow {
                    name: name.to_string(),
                    index,
                }),
            }
        })
    }

    fn dataset_summary(&self, name: &str) -> Result<DatasetSummary, StoreError> {
        blocking(|| {
            let info = self.dataset(name)?;
            let mut rejected = BTreeMap::new();
            let rows = self
                .db()
                .query("SELECT stats_json FROM throws WHERE dataset = $1", &[&name])?;
            for row in &rows {
                let stats: PlanStats = serde_json::from_str(row.try_get(0)?)
                    .map_err(|e| StoreError::Corrupt(e.to_string()))?;
                for (reason, count) in stats.rejected {
                    *rejected.entry(reason).or_insert(0) += count;
                }
            }
            let steps = self.db().query_one(
                "SELECT MIN(steps), AVG(steps)::DOUBLE PRECISION, MAX(steps)
                 FROM throws WHERE dataset = $1",
                &[&name],
            )?;
            let (steps_min, steps_mean, steps_max): (Option<i64>, Option<f64>, Option<i64>) =
                (steps.try_get(0)?, steps.try_get(1)?, steps.try_get(2)?);
            let runs = self.db().query_one(
                "SELECT SUM(throws_added)::BIGINT, SUM(wall_s) FROM dataset_runs WHERE dataset = $1",
                &[&name],
            )?;
            let (added, wall): (Option<i64>, Option<f64>) = (runs.try_get(0)?, runs.try_get(1)?);
            let throws_per_s = match (added, wall) {
                (Some(a), Some(w)) if w > 0.0 && a > 0 => Some(a as f64 / w),
                _ => None,
            };
            Ok(DatasetSummary {
                accepted: info.stored,
                info,
                rejected,
                throws_per_s,
                steps_min: steps_min.map(|v| v as usize),
                steps_mean,
                steps_max: steps_max.map(|v| v as usize),
            })
        })
    }
}
