//! Cached 2-D projections of a model's latent codes of a dataset (computed once, read
//! by the latent-space view).

use rusqlite::{params, OptionalExtension};
use serde_json::Value;

use super::{Store, StoreError};

impl Store {
    pub fn latent_projection(
        &self,
        model: &str,
        dataset: &str,
    ) -> Result<Option<Value>, StoreError> {
        let text: Option<String> = self
            .conn()
            .query_row(
                "SELECT projection_json FROM latent_projections WHERE model = ?1 AND dataset = ?2",
                params![model, dataset],
                |r| r.get(0),
            )
            .optional()?;
        text.map(|t| serde_json::from_str(&t).map_err(|e| StoreError::Corrupt(e.to_string())))
            .transpose()
    }

    pub fn put_latent_projection(
        &self,
        model: &str,
        dataset: &str,
        projection: &Value,
    ) -> Result<(), StoreError> {
        self.conn().execute(
            "INSERT OR REPLACE INTO latent_projections (model, dataset, projection_json) VALUES (?1, ?2, ?3)",
            params![model, dataset, projection.to_string()],
        )?;
        Ok(())
    }
}

impl Store {
    /// The most recently created model whose flow is trained.
    pub fn newest_model_with_flow(&self) -> Result<Option<String>, StoreError> {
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

    /// Names of all models, newest first.
    pub fn model_names(&self) -> Result<Vec<String>, StoreError> {
        let mut stmt = self
            .conn()
            .prepare("SELECT name FROM models ORDER BY created_at DESC, name")?;
        let rows = stmt.query_map([], |r| r.get(0))?;
        Ok(rows.collect::<rusqlite::Result<_>>()?)
    }
}
