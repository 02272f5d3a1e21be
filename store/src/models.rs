//! Trained models: one row per autoencoder (its dataset, seed, configuration,
//! normalization, metrics and checkpoint directory), at most one flow per model, and
//! the loss curve of every training stage by epoch.

use rusqlite::{params, OptionalExtension};
use serde::de::DeserializeOwned;
use serde::Serialize;
use serde_json::Value;

use dammp_shared::training::{AutoencoderMetrics, FlowMetrics};

use super::{Store, StoreError};

/// An autoencoder's record.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelRecord {
    pub name: String,
    pub created_at: String,
    pub dataset: String,
    pub seed: u64,
    /// Architecture, training settings and preset.
    pub config: Value,
    pub normalization: Value,
    /// None until training finished.
    pub metrics: Option<AutoencoderMetrics>,
    /// `training` or `ready`.
    pub status: String,
    /// Checkpoint directory, relative to the data directory.
    pub dir: String,
}

/// The flow that belongs to a model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlowRecord {
    pub model: String,
    pub trials: String,
    pub seed: u64,
    pub config: Value,
    /// Latent and landing normalizers.
    pub normalization: Value,
    pub metrics: Option<FlowMetrics>,
    pub status: String,
}

pub use dammp_shared::api::EpochRow;

fn parse(text: &str) -> Result<Value, StoreError> {
    serde_json::from_str(text).map_err(|e| StoreError::Corrupt(e.to_string()))
}

/// Stored metrics: text that is no JSON is a damaged row; JSON of another shape (a
/// record older than its type) reads as none.
pub(crate) fn parse_metrics<M: DeserializeOwned>(
    text: Option<&str>,
) -> Result<Option<M>, StoreError> {
    let Some(text) = text else { return Ok(None) };
    Ok(serde_json::from_value(parse(text)?).ok())
}

pub(crate) fn metrics_text(metrics: &impl Serialize) -> String {
    serde_json::to_string(metrics).expect("plain data serializes")
}

/// Trained models: the autoencoder's record, its flow and every stage's loss curve.
pub trait ModelStore {
    /// Registers a model in `training` state, or returns the stored record if one with
    /// this name exists for the same dataset, seed and configuration (a resume).
    fn create_or_resume_model(&self, rec: &ModelRecord) -> Result<ModelRecord, StoreError>;

    /// A model by name.
    fn model(&self, name: &str) -> Result<Option<ModelRecord>, StoreError>;

    /// Deletes a model's record with its flow, loss curves and latent projections
    /// (its files are the caller's); false when there is no such model.
    fn delete_model(&self, name: &str) -> Result<bool, StoreError>;

    /// Registers `dst` as a copy of the model `src` (same dataset, configuration,
    /// normalization, metrics and status) with its files in `dir`; the caller copies
    /// the files. Used to give one autoencoder several flows (one per backend).
    fn copy_model(&self, src: &str, dst: &str, dir: &str) -> Result<ModelRecord, StoreError>;

    /// Marks a model ready with its metrics.
    fn finish_model(&self, name: &str, metrics: &AutoencoderMetrics) -> Result<(), StoreError>;

    /// Registers (or replaces, when trials, seed or configuration differ) the flow of a
    /// model; an identical one is returned as is (a resume).
    fn create_or_resume_flow(&self, rec: &FlowRecord) -> Result<(FlowRecord, bool), StoreError>;

    /// The flow of a model, if one was trained.
    fn flow(&self, model: &str) -> Result<Option<FlowRecord>, StoreError>;

    /// Marks a model's flow ready with its metrics.
    fn finish_flow(&self, model: &str, metrics: &FlowMetrics) -> Result<(), StoreError>;

    /// Points a model's flow at another trial set and replaces its metrics, keeping its
    /// weights' status (an adaptation: the trials it learns from grew). False when the
    /// model has no flow.
    fn update_flow(
        &self,
        model: &str,
        trials: &str,
        metrics: &FlowMetrics,
    ) -> Result<bool, StoreError>;

    /// Writes epochs of a loss curve (replacing epochs replayed after a resume).
    fn record_epochs(
        &mut self,
        model: &str,
        stage: &str,
        rows: &[EpochRow],
    ) -> Result<(), StoreError>;

    /// The loss curve of a model's stage (`autoencoder` or `flow`), by epoch.
    fn loss_curve(&self, model: &str, stage: &str) -> Result<Vec<EpochRow>, StoreError>;

    /// The most recently created model whose flow is trained.
    fn newest_model_with_flow(&self) -> Result<Option<String>, StoreError>;

    /// Names of all models, newest first.
    fn model_names(&self) -> Result<Vec<String>, StoreError>;
}

impl ModelStore for Store {
    fn create_or_resume_model(&self, rec: &ModelRecord) -> Result<ModelRecord, StoreError> {
        if let Some(old) = self.model(&rec.name)? {
            if old.dataset != rec.dataset || old.seed != rec.seed || old.config != rec.config {
                return Err(StoreError::SettingsMismatch {
                    name: rec.name.clone(),
                    reason: format!(
                        "stored: dataset {}, seed {}, config {}; requested: dataset {}, seed {}, config {}",
                        old.dataset, old.seed, old.config, rec.dataset, rec.seed, rec.config
                    ),
                });
            }
            return Ok(old);
        }
        self.conn().execute(
            "INSERT INTO models (name, dataset, seed, config_json, normalization_json, status, dir)
             VALUES (?1, ?2, ?3, ?4, ?5, 'training', ?6)",
            params![
                rec.name,
                rec.dataset,
                rec.seed as i64,
                rec.config.to_string(),
                rec.normalization.to_string(),
                rec.dir
            ],
        )?;
        Ok(self.model(&rec.name)?.expect("just inserted"))
    }

    fn model(&self, name: &str) -> Result<Option<ModelRecord>, StoreError> {
        let row = self
            .conn()
            .query_row(
                "SELECT name, created_at, dataset, seed, config_json, normalization_json,
                        metrics_json, status, dir FROM models WHERE name = ?1",
                [name],
                |r| {
                    Ok((
                        r.get::<_, String>(0)?,
                        r.get::<_, String>(1)?,
                        r.get::<_, String>(2)?,
                        r.get::<_, i64>(3)?,
                        r.get::<_, String>(4)?,
                        r.get::<_, String>(5)?,
                        r.get::<_, Option<String>>(6)?,
                        r.get::<_, String>(7)?,
                        r.get::<_, String>(8)?,
                    ))
                },
            )
            .optional()?;
        let Some(r) = row else { return Ok(None) };
        Ok(Some(ModelRecord {
            name: r.0,
            created_at: r.1,
            dataset: r.2,
            seed: r.3 as u64,
            config: parse(&r.4)?,
            normalization: parse(&r.5)?,
            metrics: parse_metrics(r.6.as_deref())?,
            status: r.7,
            dir: r.8,
        }))
    }

    fn delete_model(&self, name: &str) -> Result<bool, StoreError> {
        let n = self
            .conn()
            .execute("DELETE FROM models WHERE name = ?1", [name])?;
        Ok(n == 1)
    }

    fn copy_model(&self, src: &str, dst: &str, dir: &str) -> Result<ModelRecord, StoreError> {
        let n = self.conn().execute(
            "INSERT INTO models (name, dataset, seed, config_json, normalization_json,
                                 metrics_json, status, dir)
             SELECT ?2, dataset, seed, config_json, normalization_json, metrics_json, status, ?3
             FROM models WHERE name = ?1",
            params![src, dst, dir],
        )?;
        if n == 0 {
            return Err(StoreError::Corrupt(format!(
                "no model named `{src}` to copy"
            )));
        }
        Ok(self.model(dst)?.expect("just inserted"))
    }

    fn finish_model(&self, name: &str, metrics: &AutoencoderMetrics) -> Result<(), StoreError> {
        self.conn().execute(
            "UPDATE models SET metrics_json = ?1, status = 'ready' WHERE name = ?2",
            params![metrics_text(metrics), name],
        )?;
        Ok(())
    }

    fn create_or_resume_flow(&self, rec: &FlowRecord) -> Result<(FlowRecord, bool), StoreError> {
        if let Some(old) = self.flow(&rec.model)? {
            if old.trials == rec.trials && old.seed == rec.seed && old.config == rec.config {
                return Ok((old, true));
            }
        }
        let tx = self.conn().unchecked_transaction()?;
        tx.execute("DELETE FROM model_flows WHERE model = ?1", [&rec.model])?;
        tx.execute(
            "DELETE FROM loss_curves WHERE model = ?1 AND stage = 'flow'",
            [&rec.model],
        )?;
        tx.execute(
            "INSERT INTO model_flows (model, trials, seed, config_json, normalization_json, status)
             VALUES (?1, ?2, ?3, ?4, ?5, 'training')",
            params![
                rec.model,
                rec.trials,
                rec.seed as i64,
                rec.config.to_string(),
                rec.normalization.to_string()
            ],
        )?;
        tx.commit()?;
        Ok((self.flow(&rec.model)?.expect("just inserted"), false))
    }

    fn flow(&self, model: &str) -> Result<Option<FlowRecord>, StoreError> {
        let row = self
            .conn()
            .query_row(
                "SELECT model, trials, seed, config_json, normalization_json, metrics_json, status
                 FROM model_flows WHERE model = ?1",
                [model],
                |r| {
                    Ok((
                        r.get::<_, String>(0)?,
                        r.get::<_, String>(1)?,
                        r.get::<_, i64>(2)?,
                        r.get::<_, String>(3)?,
                        r.get::<_, String>(4)?,
                        r.get::<_, Option<String>>(5)?,
                        r.get::<_, String>(6)?,
                    ))
                },
            )
            .optional()?;
        let Some(r) = row else { return Ok(None) };
        Ok(Some(FlowRecord {
            model: r.0,
            trials: r.1,
            seed: r.2 as u64,
            config: parse(&r.3)?,
            normalization: parse(&r.4)?,
            metrics: parse_metrics(r.5.as_deref())?,
            status: r.6,
        }))
    }

    fn finish_flow(&self, model: &str, metrics: &FlowMetrics) -> Result<(), StoreError> {
        self.conn().execute(
            "UPDATE model_flows SET metrics_json = ?1, status = 'ready' WHERE model = ?2",
            params![metrics_text(metrics), model],
        )?;
        Ok(())
    }

    fn update_flow(
        &self,
        model: &str,
        trials: &str,
        metrics: &FlowMetrics,
    ) -> Result<bool, StoreError> {
        let n = self.conn().execute(
            "UPDATE model_flows SET trials = ?1, metrics_json = ?2 WHERE model = ?3",
            params![trials, metrics_text(metrics), model],
        )?;
        Ok(n == 1)
    }

    fn record_epochs(
        &mut self,
        model: &str,
        stage: &str,
        rows: &[EpochRow],
    ) -> Result<(), StoreError> {
        let tx = self.conn_mut().transaction()?;
        {
            let mut stmt = tx.prepare_cached(
                "INSERT OR REPLACE INTO loss_curves (model, stage, epoch, train_loss, val_loss, seconds)
                 VALUES (?1, ?2, ?3, ?4, ?5, ?6)",
            )?;
            for r in rows {
                stmt.execute(params![
                    model,
                    stage,
                    r.epoch as i64,
                    r.train_loss,
                    r.val_loss,
                    r.seconds
                ])?;
            }
        }
        tx.commit()?;
        Ok(())
    }

    fn loss_curve(&self, model: &str, stage: &str) -> Result<Vec<EpochRow>, StoreError> {
        let mut stmt = self.conn().prepare(
            "SELECT epoch, train_loss, val_loss, seconds FROM loss_curves
             WHERE model = ?1 AND stage = ?2 ORDER BY epoch",
        )?;
        let rows = stmt.query_map(params![model, stage], |r| {
            Ok(EpochRow {
                epoch: r.get::<_, i64>(0)? as usize,
                train_loss: r.get(1)?,
                val_loss: r.get(2)?,
                seconds: r.get(3)?,
            })
        })?;
        rows.map(|r| r.map_err(StoreError::from)).collect()
    }

    fn newest_model_with_flow(&self) -> Result<Option<String>, StoreError> {
        Ok(self
            .conn()
            .query_row(
                "SELECT m.name FROM models m JOIN model_flows f ON f.model = m.name
                 WHERE f.status = 'ready' ORDER BY f.created_at DESC, m.name DESC LIMIT 1",
                [],
                |r| r.get(0),
            )
            .optional()?)
    }

    fn model_names(&self) -> Result<Vec<String>, StoreError> {
        let mut stmt = self
            .conn()
            .prepare("SELECT name FROM models ORDER BY created_at DESC, name")?;
        let rows = stmt.query_map([], |r| r.get(0))?;
        Ok(rows.collect::<rusqlite::Result<_>>()?)
    }
}
