//! Trained models in PostgreSQL: the autoencoder's record, its flow and the loss curve
//! of every stage.

use dammp_shared::training::{AutoencoderMetrics, FlowMetrics};

use super::{blocking, parse_json, PgStore};
use crate::models::{metrics_text, parse_metrics};
use crate::prelude::ModelStore;
use crate::{EpochRow, FlowRecord, ModelRecord, StoreError};

impl ModelStore for PgStore {
    /// As the SQLite store, and safe when two processes register the same model at
    /// once: the row is inserted unless it exists, and an existing one is resumed only
    /// for the same dataset, seed and configuration.
    fn create_or_resume_model(&self, rec: &ModelRecord) -> Result<ModelRecord, StoreError> {
        blocking(|| {
            let inserted = self.db().execute(
                "INSERT INTO models (name, dataset, seed, config_json, normalization_json, status, dir)
                 VALUES ($1, $2, $3, $4, $5, 'training', $6)
                 ON CONFLICT (name) DO NOTHING",
                &[
                    &rec.name,
                    &rec.dataset,
                    &(rec.seed as i64),
                    &rec.config.to_string(),
                    &rec.normalization.to_string(),
                    &rec.dir,
                ],
            )?;
            let stored = self
                .model(&rec.name)?
                .ok_or_else(|| StoreError::Corrupt(format!("model `{}` vanished", rec.name)))?;
            if inserted == 0
                && (stored.dataset != rec.dataset
                    || stored.seed != rec.seed
                    || stored.config != rec.config)
            {
                return Err(StoreError::SettingsMismatch {
                    name: rec.name.clone(),
                    reason: format!(
                        "stored: dataset {}, seed {}, config {}; requested: dataset {}, seed {}, config {}",
                        stored.dataset, stored.seed, stored.config, rec.dataset, rec.seed, rec.config
                    ),
                });
            }
            Ok(stored)
        })
    }

    fn model(&self, name: &str) -> Result<Option<ModelRecord>, StoreError> {
        blocking(|| {
            let row = self.db().query_opt(
                "SELECT name, created_at, dataset, seed, config_json, normalization_json,
                        metrics_json, status, dir FROM models WHERE name = $1",
                &[&name],
            )?;
            let Some(r) = row else { return Ok(None) };
            Ok(Some(ModelRecord {
                name: r.try_get(0)?,
                created_at: r.try_get(1)?,
                dataset: r.try_get(2)?,
                seed: r.try_get::<_, i64>(3)? as u64,
                config: parse_json(r.try_get(4)?)?,
                normalization: parse_json(r.try_get(5)?)?,
                metrics: parse_metrics(r.try_get(6)?)?,
                status: r.try_get(7)?,
                dir: r.try_get(8)?,
            }))
        })
    }

    /// Its flow, loss curves and latent projections go with it (the tables cascade).
    fn delete_model(&self, name: &str) -> Result<bool, StoreError> {
        blocking(|| {
            let n = self
                .db()
                .execute("DELETE FROM models WHERE name = $1", &[&name])?;
            Ok(n == 1)
        })
    }

    fn copy_model(&self, src: &str, dst: &str, dir: &str) -> Result<ModelRecord, StoreError> {
        blocking(|| {
            let n = self.db().execute(
                "INSERT INTO models (name, dataset, seed, config_json, normalization_json,
                                     metrics_json, status, dir)
                 SELECT $2, dataset, seed, config_json, normalization_json, metrics_json, status, $3
                 FROM models WHERE name = $1",
                &[&src, &dst, &dir],
            )?;
            if n == 0 {
                return Err(StoreError::Corrupt(format!(
                    "no model named `{src}` to copy"
                )));
            }
            self.model(dst)?
                .ok_or_else(|| StoreError::Corrupt(format!("model `{dst}` vanished")))
        })
    }

    fn finish_model(&self, name: &str, metrics: &AutoencoderMetrics) -> Result<(), StoreError> {
        blocking(|| {
            self.db().execute(
                "UPDATE models SET metrics_json = $1, status = 'ready' WHERE name = $2",
                &[&metrics_text(metrics), &name],
            )?;
            Ok(())
        })
    }

    /// A new or changed flow replaces the old one and its loss curve in one
    /// transaction.
    fn create_or_resume_flow(&self, rec: &FlowRecord) -> Result<(FlowRecord, bool), StoreError> {
        blocking(|| {
            if let Some(old) = self.flow(&rec.model)? {
                if old.trials == rec.trials && old.seed == rec.seed && old.config == rec.config {
                    return Ok((old, true));
                }
            }
            {
                let mut db = self.db();
                let mut tx = db.transaction()?;
                tx.execute("DELETE FROM model_flows WHERE model = $1", &[&rec.model])?;
                tx.execute(
                    "DELETE FROM loss_curves WHERE model = $1 AND stage = 'flow'",
                    &[&rec.model],
                )?;
                tx.execute(
                    "INSERT INTO model_flows (model, trials, seed, config_json, normalization_json,
                                              status)
                     VALUES ($1, $2, $3, $4, $5, 'training')",
                    &[
                        &rec.model,
                        &rec.trials,
                        &(rec.seed as i64),
                        &rec.config.to_string(),
                        &rec.normalization.to_string(),
                    ],
                )?;
                tx.commit()?;
            }
            let flow = self
                .flow(&rec.model)?
                .ok_or_else(|| StoreError::Corrupt(format!("flow of `{}` vanished", rec.model)))?;
            Ok((flow, false))
        })
    }

    fn flow(&self, model: &str) -> Result<Option<FlowRecord>, StoreError> {
        blocking(|| {
            let row = self.db().query_opt(
                "SELECT model, trials, seed, config_json, normalization_json, metrics_json, status
                 FROM model_flows WHERE model = $1",
                &[&model],
            )?;
            let Some(r) = row else { return Ok(None) };
            Ok(Some(FlowRecord {
                model: r.try_get(0)?,
                trials: r.try_get(1)?,
                seed: r.try_get::<_, i64>(2)? as u64,
                config: parse_json(r.try_get(3)?)?,
                normalization: parse_json(r.try_get(4)?)?,
                metrics: parse_metrics(r.try_get(5)?)?,
                status: r.try_get(6)?,
            }))
        })
    }

    fn finish_flow(&self, model: &str, metrics: &FlowMetrics) -> Result<(), StoreError> {
        blocking(|| {
            self.db().execute(
                "UPDATE model_flows SET metrics_json = $1, status = 'ready' WHERE model = $2",
                &[&metrics_text(metrics), &model],
            )?;
            Ok(())
        })
    }

    fn update_flow(
        &self,
        model: &str,
        trials: &str,
        metrics: &FlowMetrics,
    ) -> Result<bool, StoreError> {
        blocking(|| {
            let n = self.db().execute(
                "UPDATE model_flows SET trials = $1, metrics_json = $2 WHERE model = $3",
                &[&trials, &metrics_text(metrics), &model],
            )?;
            Ok(n == 1)
        })
    }

    /// One transaction; an epoch written again replaces the stored one (the SQLite
    /// store's `INSERT OR REPLACE`).
    fn record_epochs(
        &mut self,
        model: &str,
        stage: &str,
        rows: &[EpochRow],
    ) -> Result<(), StoreError> {
        blocking(|| {
            let mut tx = self.db_mut().transaction()?;
            let stmt = tx.prepare(
                "INSERT INTO loss_curves (model, stage, epoch, train_loss, val_loss, seconds)
                 VALUES ($1, $2, $3, $4, $5, $6)
                 ON CONFLICT (model, stage, epoch) DO UPDATE SET
                     train_loss = EXCLUDED.train_loss,
                     val_loss = EXCLUDED.val_loss,
                     seconds = EXCLUDED.seconds",
            )?;
            for r in rows {
                tx.execute(
                    &stmt,
                    &[
                        &model,
                        &stage,
                        &(r.epoch as i64),
                        &r.train_loss,
                        &r.val_loss,
                        &r.seconds,
                    ],
                )?;
            }
            tx.commit()?;
            Ok(())
        })
    }

    fn loss_curve(&self, model: &str, stage: &str) -> Result<Vec<EpochRow>, StoreError> {
        blocking(|| {
            let rows = self.db().query(
                "SELECT epoch, train_loss, val_loss, seconds FROM loss_curves
                 WHERE model = $1 AND stage = $2 ORDER BY epoch",
                &[&model, &stage],
            )?;
            rows.iter()
                .map(|r| {
                    Ok(EpochRow {
                        epoch: r.try_get::<_, i64>(0)? as usize,
                        train_loss: r.try_get(1)?,
                        val_loss: r.try_get(2)?,
                        seconds: r.try_get(3)?,
                    })
                })
                .collect()
        })
    }

    fn newest_model_with_flow(&self) -> Result<Option<String>, StoreError> {
        blocking(|| {
            let row = self.db().query_opt(
                "SELECT m.name FROM models m JOIN model_flows f ON f.model = m.name
                 WHERE f.status = 'ready' ORDER BY f.created_at DESC, m.name DESC LIMIT 1",
                &[],
            )?;
            Ok(row.map(|r| r.try_get(0)).transpose()?)
        })
    }

    fn model_names(&self) -> Result<Vec<String>, StoreError> {
        blocking(|| {
            let rows = self.db().query(
                "SELECT name FROM models ORDER BY created_at DESC, name",
                &[],
            )?;
            Ok(rows
                .iter()
                .map(|r| r.try_get(0))
                .collect::<Result<_, _>>()?)
        })
    }
}
