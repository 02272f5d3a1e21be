//! Datasets of planned throws: settings, one row per throw, and run records.

use std::collections::{BTreeMap, HashSet};

use rusqlite::{params, OptionalExtension};
use serde::Serialize;
use serde_json::Value;

use super::{check_same_settings, decode_f64s, encode_f64s, Store, StoreError};

pub use dammp_shared::api::{DatasetInfo, DatasetSummary};
use dammp_shared::planning::{PlanStats, ThrowState};

/// One planned throw as stored.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StoredThrow {
    pub index: usize,
    pub target: [f64; 2],
    /// L: control steps up to release.
    pub steps: usize,
    /// The 193-number parameter vector.
    pub params: Vec<f64>,
    /// The sampled throw state (ring release state, q and q̇ at release).
    pub throw_state: ThrowState,
    /// Planning statistics (timings, samples, rejections by reason).
    pub stats: PlanStats,
    /// Whether it passed the stability filter.
    pub stable: bool,
}

/// Datasets of planned throws: created or resumed under fixed settings, filled in
/// batches, read back by index or page.
pub trait DatasetStore {
    /// Creates a dataset, or returns the existing one if its settings are identical.
    fn create_or_resume_dataset(
        &mut self,
        name: &str,
        settings: &Value,
        target_count: usize,
    ) -> Result<DatasetInfo, StoreError>;

    /// One dataset's identity and progress.
    fn dataset(&self, name: &str) -> Result<DatasetInfo, StoreError>;

    /// All datasets, by name.
    fn datasets(&self) -> Result<Vec<DatasetInfo>, StoreError>;

    /// Indices of the throws already stored.
    fn stored_indices(&self, name: &str) -> Result<HashSet<usize>, StoreError>;

    /// Stores a batch of throws in one transaction (all or nothing). A throw is keyed by
    /// its dataset and index: one already stored (by a concurrent writer, or a shard
    /// run again) is kept as it is, so no index is ever stored twice. Throw `i` depends
    /// only on the seed and `i`, so both writers hold the same row.
    fn insert_throws(&mut self, name: &str, throws: &[StoredThrow]) -> Result<(), StoreError>;

    /// Records one run of the generator (for throughput figures).
    fn record_dataset_run(
        &self,
        name: &str,
        throws_added: usize,
        wall_s: f64,
        threads: usize,
    ) -> Result<(), StoreError>;

    /// Throws of a dataset in index order, `offset` and `limit` for paging.
    fn throws(
        &self,
        name: &str,
        offset: usize,
        limit: usize,
    ) -> Result<Vec<StoredThrow>, StoreError>;

    /// One throw by index.
    fn throw(&self, name: &str, index: usize) -> Result<StoredThrow, StoreError>;

    /// Counts, rejection totals, lengths and throughput of a dataset.
    fn dataset_summary(&self, name: &str) -> Result<DatasetSummary, StoreError>;
}

impl DatasetStore for Store {
    fn create_or_resume_dataset(
        &mut self,
        name: &str,
        settings: &Value,
        target_count: usize,
    ) -> Result<DatasetInfo, StoreError> {
        // Insert-if-absent first, so two processes creating one dataset at once both
        // end up resuming the one row (and compare their settings with it).
        let inserted = self.conn().execute(
            "INSERT INTO datasets (name, settings_json, target_count) VALUES (?1, ?2, ?3)
             ON CONFLICT (name) DO NOTHING",
            params![name, settings.to_string(), target_count as i64],
        )?;
        if inserted == 0 {
            let info = self.dataset(name)?;
            check_same_settings(name, &info.settings, settings)?;
            if info.target_count != target_count {
                self.conn().execute(
                    "UPDATE datasets SET target_count = ?1 WHERE name = ?2",
                    params![target_count as i64, name],
                )?;
            }
        }
        self.dataset(name)
    }

    fn dataset(&self, name: &str) -> Result<DatasetInfo, StoreError> {
        let row = self
            .conn()
            .query_row(
                "SELECT name, created_at, settings_json, target_count,
                        (SELECT COUNT(*) FROM throws WHERE dataset = d.name)
                 FROM datasets d WHERE name = ?1",
                [name],
                |r| {
                    Ok((
                        r.get::<_, String>(0)?,
                        r.get::<_, String>(1)?,
                        r.get::<_, String>(2)?,
                        r.get::<_, i64>(3)?,
                        r.get::<_, i64>(4)?,
                    ))
                },
            )
            .optional()?
            .ok_or_else(|| StoreError::UnknownDataset(name.to_string()))?;
        Ok(DatasetInfo {
            name: row.0,
            created_at: row.1,
            settings: serde_json::from_str(&row.2)
                .map_err(|e| StoreError::Corrupt(e.to_string()))?,
            target_count: row.3 as usize,
            stored: row.4 as usize,
        })
    }

    fn datasets(&self) -> Result<Vec<DatasetInfo>, StoreError> {
        let mut stmt = self
            .conn()
            .prepare("SELECT name FROM datasets ORDER BY name")?;
        let names: Vec<String> = stmt
            .query_map([], |r| r.get(0))?
            .collect::<Result<_, _>>()?;
        names.iter().map(|n| self.dataset(n)).collect()
    }

    fn stored_indices(&self, name: &str) -> Result<HashSet<usize>, StoreError> {
        let mut stmt = self
            .conn()
            .prepare("SELECT idx FROM throws WHERE dataset = ?1")?;
        let rows = stmt.query_map([name], |r| r.get::<_, i64>(0))?;
        rows.map(|r| r.map(|v| v as usize).map_err(StoreError::from))
            .collect()
    }

    fn insert_throws(&mut self, name: &str, throws: &[StoredThrow]) -> Result<(), StoreError> {
        let tx = self.conn_mut().transaction()?;
        {
            let mut stmt = tx.prepare_cached(
                "INSERT INTO throws (dataset, idx, target_x, target_y, steps, params,
                                     throw_state_json, stats_json, stable)
                 VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)
                 ON CONFLICT (dataset, idx) DO NOTHING",
            )?;
            for t in throws {
                stmt.execute(params![
                    name,
                    t.index as i64,
                    t.target[0],
                    t.target[1],
                    t.steps as i64,
                    encode_f64s(&t.params),
                    serde_json::to_string(&t.throw_state).expect("plain data"),
                    serde_json::to_string(&t.stats).expect("plain data"),
                    t.stable,
                ])?;
            }
        }
        tx.commit()?;
        Ok(())
    }

    fn record_dataset_run(
        &self,
        name: &str,
        throws_added: usize,
        wall_s: f64,
        threads: usize,
    ) -> Result<(), StoreError> {
        self.conn().execute(
            "INSERT INTO dataset_runs (dataset, throws_added, wall_s, threads) VALUES (?1, ?2, ?3, ?4)",
            params![name, throws_added as i64, wall_s, threads as i64],
        )?;
        Ok(())
    }

    fn throws(
        &self,
        name: &str,
        offset: usize,
        limit: usize,
    ) -> Result<Vec<StoredThrow>, StoreError> {
        self.dataset(name)?;
        let mut stmt = self.conn().prepare(
            "SELECT idx, target_x, target_y, steps, params, throw_state_json, stats_json, stable
             FROM throws WHERE dataset = ?1 ORDER BY idx LIMIT ?2 OFFSET ?3",
        )?;
        let rows = stmt.query_map(params![name, limit as i64, offset as i64], |r| {
            Ok((
                r.get::<_, i64>(0)?,
                r.get::<_, f64>(1)?,
                r.get::<_, f64>(2)?,
                r.get::<_, i64>(3)?,
                r.get::<_, Vec<u8>>(4)?,
                r.get::<_, String>(5)?,
                r.get::<_, String>(6)?,
                r.get::<_, bool>(7)?,
            ))
        })?;
        let mut out = Vec::new();
        for row in rows {
            let (idx, x, y, steps, params, state, stats, stable) = row?;
            out.push(StoredThrow {
                index: idx as usize,
                target: [x, y],
                steps: steps as usize,
                params: decode_f64s(&params)?,
                throw_state: serde_json::from_str(&state)
                    .map_err(|e| StoreError::Corrupt(format!("throw {idx}'s state: {e}")))?,
                stats: serde_json::from_str(&stats)
                    .map_err(|e| StoreError::Corrupt(format!("throw {idx}'s statistics: {e}")))?,
                stable,
            });
        }
        Ok(out)
    }

    fn throw(&self, name: &str, index: usize) -> Result<StoredThrow, StoreError> {
        let mut stmt = self
            .conn()
            .prepare("SELECT COUNT(*) FROM throws WHERE dataset = ?1 AND idx < ?2")?;
        let offset: i64 = stmt.query_row(params![name, index as i64], |r| r.get(0))?;
        self.throws(name, offset as usize, 1)?
            .into_iter()
            .find(|t| t.index == index)
            .ok_or_else(|| StoreError::UnknownThrow {
                name: name.to_string(),
                index,
            })
    }

    fn dataset_summary(&self, name: &str) -> Result<DatasetSummary, StoreError> {
        let info = self.dataset(name)?;
        let mut rejected = BTreeMap::new();
        let mut stmt = self
            .conn()
            .prepare("SELECT stats_json FROM throws WHERE dataset = ?1")?;
        for stats in stmt.query_map([name], |r| r.get::<_, String>(0))? {
            let stats: PlanStats =
                serde_json::from_str(&stats?).map_err(|e| StoreError::Corrupt(e.to_string()))?;
            for (reason, count) in stats.rejected {
                *rejected.entry(reason).or_insert(0) += count;
            }
        }
        let (steps_min, steps_mean, steps_max): (Option<i64>, Option<f64>, Option<i64>) =
            self.conn().query_row(
                "SELECT MIN(steps), AVG(steps), MAX(steps) FROM throws WHERE dataset = ?1",
                [name],
                |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?)),
            )?;
        let (added, wall): (Option<i64>, Option<f64>) = self.conn().query_row(
            "SELECT SUM(throws_added), SUM(wall_s) FROM dataset_runs WHERE dataset = ?1",
            [name],
            |r| Ok((r.get(0)?, r.get(1)?)),
        )?;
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
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn throw(i: usize) -> StoredThrow {
        StoredThrow {
            index: i,
            target: [1.5 + i as f64 * 0.01, 0.0],
            steps: 200 + i,
            params: (0..193).map(|k| k as f64 * 0.5 + i as f64).collect(),
            throw_state: ThrowState {
                target_xy: [1.5 + i as f64 * 0.01, 0.0],
                angle_rad: 0.0,
                ring_position: [0.3, -0.5, 1.0],
                ring_velocity: [3.0, 1.2, 0.0],
                spin_rad_per_s: 6.0,
                q_release: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6],
                qd_release: [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            },
            stats: PlanStats {
                rejected: [("ik".to_string(), 2), ("collision".to_string(), i as u64)].into(),
                ..PlanStats::default()
            },
            stable: true,
        }
    }

    #[test]
    fn throws_round_trip_and_summarise() {
        let dir = tempfile::tempdir().unwrap();
        let mut store = Store::open(dir.path()).unwrap();
        let settings = json!({"seed": 1, "r_min": 1.0});
        store.create_or_resume_dataset("a", &settings, 3).unwrap();
        store.insert_throws("a", &[throw(0), throw(2)]).unwrap();
        assert_eq!(store.stored_indices("a").unwrap(), HashSet::from([0, 2]));
        assert_eq!(store.throw("a", 2).unwrap(), throw(2));
        assert!(matches!(
            store.throw("a", 1),
            Err(StoreError::UnknownThrow { .. })
        ));
        // An index stored again keeps its first row; the rest of the batch is stored.
        let mut other = throw(2);
        other.steps = 999;
        store.insert_throws("a", &[throw(1), other]).unwrap();
        assert_eq!(store.dataset("a").unwrap().stored, 3);
        assert_eq!(store.throw("a", 2).unwrap(), throw(2));
        assert_eq!(store.throw("a", 1).unwrap(), throw(1));
        store.record_dataset_run("a", 3, 4.0, 2).unwrap();
        let s = store.dataset_summary("a").unwrap();
        assert_eq!(s.accepted, 3);
        assert_eq!(s.rejected["ik"], 6);
        assert_eq!(s.rejected["collision"], 3);
        assert_eq!(s.throws_per_s, Some(0.75));
        assert_eq!((s.steps_min, s.steps_max), (Some(200), Some(202)));
        // Reopening sees the same data; other settings under the same name are refused.
        drop(store);
        let mut store = Store::open(dir.path()).unwrap();
        assert_eq!(store.throws("a", 0, 10).unwrap().len(), 3);
        assert!(store
            .create_or_resume_dataset("a", &json!({"seed": 2}), 3)
            .is_err());
        assert!(matches!(
            store.dataset("b"),
            Err(StoreError::UnknownDataset(_))
        ));
    }
}
