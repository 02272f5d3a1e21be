//! Executed trials: throws planned for targets, run on an execution backend, with the
//! landing the backend measured. A trial set is the flow's training data.

use std::collections::HashSet;

use rusqlite::{params, OptionalExtension};
use serde::Serialize;
use serde_json::Value;

use super::{check_same_settings, decode_f64s, encode_f64s, Store, StoreError};

/// A trial set's identity and progress.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrialSetInfo {
    pub name: String,
    pub created_at: String,
    pub settings: Value,
    pub target_count: usize,
    pub stored: usize,
}

/// One executed throw.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct StoredTrial {
    pub index: usize,
    pub backend: String,
    /// Seed of the backend's randomness for this execution.
    pub seed: u64,
    /// `on` or `off`.
    pub drag: String,
    pub target: [f64; 2],
    /// Measured landing where the ring crossed the peg-top plane (world x, y, m).
    pub landing: [f64; 2],
    pub error_m: f64,
    pub success: bool,
    pub steps: usize,
    /// The executed throw's 193 VMP parameters.
    pub params: Vec<f64>,
    /// Candidates a learned generator drew for this throw (0 for planned throws).
    pub candidates_drawn: usize,
    /// Candidates it refused (safety check, undecodable) before the executed one.
    pub candidates_refused: usize,
    /// The landing its landing model predicted (world x, y, m), if it used one.
    pub predicted: Option<[f64; 2]>,
}

/// Trial sets: executed throws (aim, landing, parameters) that a flow learns from,
/// filled in batches, with the indices that could not be collected.
pub trait TrialSetStore {
    /// Creates a trial set, or returns it if it exists with identical settings.
    fn create_or_resume_trials(
        &self,
        name: &str,
        settings: &Value,
        target_count: usize,
    ) -> Result<TrialSetInfo, StoreError>;

    /// A trial set by name.
    fn trial_set(&self, name: &str) -> Result<Option<TrialSetInfo>, StoreError>;

    /// Indices already stored in a trial set.
    fn trial_indices(&self, name: &str) -> Result<HashSet<usize>, StoreError>;

    /// Names of the trial sets that start with `prefix`.
    fn trial_sets_with_prefix(&self, prefix: &str) -> Result<Vec<String>, StoreError>;

    /// Deletes a trial set with its trials and gaps (nothing if it does not exist).
    fn delete_trial_set(&self, name: &str) -> Result<(), StoreError>;

    /// Records that attempt `index` of a trial set produced no throw, and why.
    fn record_trial_gap(&self, name: &str, index: usize, reason: &str) -> Result<(), StoreError>;

    /// The attempts of a trial set that produced no throw: (index, reason), by index.
    fn trial_gaps(&self, name: &str) -> Result<Vec<(usize, String)>, StoreError>;

    /// Stores trials in one transaction (all or nothing). A trial is keyed by its set
    /// and index: one already stored (by a concurrent writer, or a shard run again) is
    /// kept as it is, so no index is ever stored twice.
    fn insert_trials(&mut self, name: &str, trials: &[StoredTrial]) -> Result<(), StoreError>;

    /// Every trial of a set in index order (None if the set does not exist).
    fn trials(&self, name: &str) -> Result<Option<Vec<StoredTrial>>, StoreError>;
}

impl TrialSetStore for Store {
    fn create_or_resume_trials(
        &self,
        name: &str,
        settings: &Value,
        target_count: usize,
    ) -> Result<TrialSetInfo, StoreError> {
        // Insert-if-absent first: two processes creating one trial set at once both
        // resume the one row.
        let inserted = self.conn().execute(
            "INSERT INTO trial_sets (name, settings_json, target_count) VALUES (?1, ?2, ?3)
             ON CONFLICT (name) DO NOTHING",
            params![name, settings.to_string(), target_count as i64],
        )?;
        if inserted == 0 {
            let info = self.trial_set(name)?.expect("a row that conflicted exists");
            check_same_settings(name, &info.settings, settings)?;
            self.conn().execute(
                "UPDATE trial_sets SET target_count = ?1 WHERE name = ?2",
                params![target_count as i64, name],
            )?;
        }
        Ok(self.trial_set(name)?.expect("exists"))
    }

    fn trial_set(&self, name: &str) -> Result<Option<TrialSetInfo>, StoreError> {
        let row = self
            .conn()
            .query_row(
                "SELECT name, created_at, settings_json, target_count,
                        (SELECT COUNT(*) FROM trials WHERE trial_set = s.name)
                 FROM trial_sets s WHERE name = ?1",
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
            .optional()?;
        let Some(r) = row else { return Ok(None) };
        Ok(Some(TrialSetInfo {
            name: r.0,
            created_at: r.1,
            settings: serde_json::from_str(&r.2).map_err(|e| StoreError::Corrupt(e.to_string()))?,
            target_count: r.3 as usize,
            stored: r.4 as usize,
        }))
    }

    fn trial_indices(&self, name: &str) -> Result<HashSet<usize>, StoreError> {
        let mut stmt = self
            .conn()
            .prepare("SELECT idx FROM trials WHERE trial_set = ?1")?;
        let rows = stmt.query_map([name], |r| r.get::<_, i64>(0))?;
        rows.map(|r| r.map(|v| v as usize).map_err(StoreError::from))
            .collect()
    }

    fn trial_sets_with_prefix(&self, prefix: &str) -> Result<Vec<String>, StoreError> {
        let mut stmt = self.conn().prepare(
            "SELECT name FROM trial_sets WHERE substr(name, 1, length(?1)) = ?1 ORDER BY name",
        )?;
        let rows = stmt.query_map([prefix], |r| r.get::<_, String>(0))?;
        rows.map(|r| r.map_err(StoreError::from)).collect()
    }

    fn delete_trial_set(&self, name: &str) -> Result<(), StoreError> {
        self.conn()
            .execute("DELETE FROM trial_sets WHERE name = ?1", [name])?;
        Ok(())
    }

    fn record_trial_gap(&self, name: &str, index: usize, reason: &str) -> Result<(), StoreError> {
        self.conn().execute(
            "INSERT OR REPLACE INTO trial_gaps (trial_set, idx, reason) VALUES (?1, ?2, ?3)",
            params![name, index as i64, reason],
        )?;
        Ok(())
    }

    fn trial_gaps(&self, name: &str) -> Result<Vec<(usize, String)>, StoreError> {
        let mut stmt = self
            .conn()
            .prepare("SELECT idx, reason FROM trial_gaps WHERE trial_set = ?1 ORDER BY idx")?;
        let rows = stmt.query_map([name], |r| {
            Ok((r.get::<_, i64>(0)? as usize, r.get::<_, String>(1)?))
        })?;
        rows.map(|r| r.map_err(StoreError::from)).collect()
    }

    fn insert_trials(&mut self, name: &str, trials: &[StoredTrial]) -> Result<(), StoreError> {
        let tx = self.conn_mut().transaction()?;
        {
            let mut stmt = tx.prepare_cached(
                "INSERT INTO trials (trial_set, idx, backend, seed, drag, target_x, target_y,
                                     landing_x, landing_y, error_m, success, steps, params,
                                     drawn, refused, predicted_x, predicted_y)
                 VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15,
                         ?16, ?17)
                 ON CONFLICT (trial_set, idx) DO NOTHING",
            )?;
            for t in trials {
                stmt.execute(params![
                    name,
                    t.index as i64,
                    t.backend,
                    t.seed as i64,
                    t.drag,
                    t.target[0],
                    t.target[1],
                    t.landing[0],
                    t.landing[1],
                    t.error_m,
                    t.success,
                    t.steps as i64,
                    encode_f64s(&t.params),
                    t.candidates_drawn as i64,
                    t.candidates_refused as i64,
                    t.predicted.map(|p| p[0]),
                    t.predicted.map(|p| p[1]),
                ])?;
            }
        }
        tx.commit()?;
        Ok(())
    }

    fn trials(&self, name: &str) -> Result<Option<Vec<StoredTrial>>, StoreError> {
        if self.trial_set(name)?.is_none() {
            return Ok(None);
        }
        let mut stmt = self.conn().prepare(
            "SELECT idx, backend, seed, drag, target_x, target_y, landing_x, landing_y,
                    error_m, success, steps, params, drawn, refused, predicted_x, predicted_y
             FROM trials WHERE trial_set = ?1 ORDER BY idx",
        )?;
        let rows = stmt.query_map([name], |r| {
            Ok((
                (
                    r.get::<_, i64>(0)?,
                    r.get::<_, String>(1)?,
                    r.get::<_, i64>(2)?,
                    r.get::<_, String>(3)?,
                ),
                [
                    r.get::<_, f64>(4)?,
                    r.get::<_, f64>(5)?,
                    r.get::<_, f64>(6)?,
                    r.get::<_, f64>(7)?,
                    r.get::<_, f64>(8)?,
                ],
                (
                    r.get::<_, bool>(9)?,
                    r.get::<_, i64>(10)?,
                    r.get::<_, Vec<u8>>(11)?,
                ),
                (
                    r.get::<_, i64>(12)?,
                    r.get::<_, i64>(13)?,
                    r.get::<_, Option<f64>>(14)?,
                    r.get::<_, Option<f64>>(15)?,
                ),
            ))
        })?;
        let mut out = Vec::new();
        for row in rows {
            let ((idx, backend, seed, drag), f, (success, steps, params), (drawn, refused, px, py)) =
                row?;
            out.push(StoredTrial {
                index: idx as usize,
                backend,
                seed: seed as u64,
                drag,
                target: [f[0], f[1]],
                landing: [f[2], f[3]],
                error_m: f[4],
                success,
                steps: steps as usize,
                params: decode_f64s(&params)?,
                candidates_drawn: drawn as usize,
                candidates_refused: refused as usize,
                predicted: px.zip(py).map(|(x, y)| [x, y]),
            });
        }
        Ok(Some(out))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::prelude::*;

    fn trial(index: usize) -> StoredTrial {
        StoredTrial {
            index,
            backend: "sim".into(),
            seed: 4,
            drag: "off".into(),
            target: [1.8, 0.0],
            landing: [1.75, -0.02],
            error_m: 0.0539,
            success: true,
            steps: 210,
            params: (0..193).map(|i| i as f64 * 0.5 - 1.0 / 3.0).collect(),
            candidates_drawn: index + 1,
            candidates_refused: index,
            predicted: (index == 1).then_some([1.79, 0.01]),
        }
    }

    #[test]
    fn trials_and_models_round_trip() {
        let dir = tempfile::tempdir().unwrap();
        let mut store = Store::open(dir.path()).unwrap();
        let settings = serde_json::json!({"backend": "sim"});
        store.create_or_resume_trials("t", &settings, 2).unwrap();
        store.insert_trials("t", &[trial(0), trial(1)]).unwrap();
        assert_eq!(
            store.trials("t").unwrap().unwrap(),
            vec![trial(0), trial(1)]
        );
        assert!(store.trials("missing").unwrap().is_none());
        let other = serde_json::json!({"backend": "reality"});
        assert!(matches!(
            store.create_or_resume_trials("t", &other, 2),
            Err(StoreError::SettingsMismatch { .. })
        ));
        assert_eq!(store.trial_set("t").unwrap().unwrap().stored, 2);

        let rec = crate::ModelRecord {
            name: "m".into(),
            created_at: String::new(),
            dataset: "d".into(),
            seed: 1,
            config: serde_json::json!({"a": 1}),
            normalization: serde_json::json!({"mean": [0.5]}),
            metrics: None,
            status: String::new(),
            dir: "models/m".into(),
        };
        let stored = store.create_or_resume_model(&rec).unwrap();
        assert_eq!(stored.status, "training");
        let mut changed = rec.clone();
        changed.seed = 2;
        assert!(store.create_or_resume_model(&changed).is_err());
        store
            .finish_model("m", &dammp_shared::training::AutoencoderMetrics::default())
            .unwrap();
        assert_eq!(store.model("m").unwrap().unwrap().status, "ready");
        // A copy has everything but the name and directory of the original.
        let copy = store.copy_model("m", "m2", "models/m2").unwrap();
        let orig = store.model("m").unwrap().unwrap();
        assert_eq!((copy.name.as_str(), copy.dir.as_str()), ("m2", "models/m2"));
        assert_eq!(
            (
                &copy.dataset,
                copy.seed,
                &copy.config,
                &copy.metrics,
                &copy.status
            ),
            (
                &orig.dataset,
                orig.seed,
                &orig.config,
                &orig.metrics,
                &orig.status
            )
        );
        assert!(store.copy_model("missing", "m3", "models/m3").is_err());
        assert!(
            store.copy_model("m", "m2", "models/m2").is_err(),
            "name taken"
        );
        // Gaps: attempts without a throw, by index.
        store.record_trial_gap("t", 5, "no plan").unwrap();
        store.record_trial_gap("t", 3, "unsafe").unwrap();
        assert_eq!(
            store.trial_gaps("t").unwrap(),
            vec![(3, "unsafe".to_string()), (5, "no plan".to_string())]
        );
        assert!(store.trial_gaps("missing").unwrap().is_empty());
        // Deleting a set takes its trials and gaps with it.
        assert_eq!(
            store.trial_sets_with_prefix("t").unwrap(),
            vec!["t".to_string()]
        );
        assert!(store.trial_sets_with_prefix("u").unwrap().is_empty());
        store.delete_trial_set("t").unwrap();
        assert!(store.trials("t").unwrap().is_none());
        assert!(store.trial_gaps("t").unwrap().is_empty());
        let rows = [
            crate::EpochRow {
                epoch: 1,
                train_loss: 1.0,
                val_loss: Some(1.5),
                seconds: 0.1,
            },
            crate::EpochRow {
                epoch: 2,
                train_loss: 0.5,
                val_loss: None,
                seconds: 0.1,
            },
        ];
        store.record_epochs("m", "autoencoder", &rows).unwrap();
        store.record_epochs("m", "autoencoder", &rows[1..]).unwrap();
        assert_eq!(store.loss_curve("m", "autoencoder").unwrap(), rows.to_vec());
    }
}
