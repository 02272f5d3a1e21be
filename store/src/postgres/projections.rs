//! Cached 2-D projections of a model's latent codes in PostgreSQL.

use serde_json::Value;

use super::{blocking, parse_json, PgStore};
use crate::prelude::ProjectionStore;
use crate::StoreError;

impl ProjectionStore for PgStore {
    fn latent_projection(&self, model: &str, dataset: &str) -> Result<Option<Value>, StoreError> {
        blocking(|| {
            let row = self.db().query_opt(
                "SELECT projection_json FROM latent_projections WHERE model = $1 AND dataset = $2",
                &[&model, &dataset],
            )?;
            row.map(|r| parse_json(r.try_get(0)?)).transpose()
        })
    }

    /// A projection stored again replaces the old one (the SQLite store's `INSERT OR
    /// REPLACE`).
    fn put_latent_projection(
        &self,
        model: &str,
        dataset: &str,
        projection: &Value,
    ) -> Result<(), StoreError> {
        blocking(|| {
            self.db().execute(
                "INSERT INTO latent_projections (model, dataset, projection_json) VALUES ($1, $2, $3)
                 ON CONFLICT (model, dataset) DO UPDATE SET projection_json = EXCLUDED.projection_json",
                &[&model, &dataset, &projection.to_string()],
            )?;
            Ok(())
        })
    }
}
