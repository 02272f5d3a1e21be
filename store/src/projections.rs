//! Cached 2-D projections of a model's latent codes of a dataset (computed once, read
//! by the latent-space view).

use rusqlite::{params, OptionalExtension};
use serde_json::Value;

use super::{Store, StoreError};

/// Cached 2-D projections of a model's latent codes.
pub trait ProjectionStore {
    /// The stored projection of `model`'s codes of `dataset`, if one was computed.
    fn latent_projection(&self, model: &str, dataset: &str) -> Result<Option<Value>, StoreError>;

    /// Stores (or replaces) the projection of `model`'s codes of `dataset`.
    fn put_latent_projection(
        &self,
        model: &str,
        dataset: &str,
        projection: &Value,
    ) -> Result<(), StoreError>;
}

impl ProjectionStore for Store {
    fn latent_projection(&self, model: &str, dataset: &str) -> Result<Option<Value>, StoreError> {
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

    fn put_latent_projection(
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
