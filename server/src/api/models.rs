//! Trained models: list, one with its metrics and flow, loss curves.

use axum::extract::{Path, State};
use axum::Json;
use serde::Deserialize;
use serde_json::{json, Value};
use utoipa::IntoParams;

use super::error::ApiQuery;
use super::{ApiError, SharedState};
use crate::store::{ModelRecord, Store};

fn model_json(store: &Store, m: &ModelRecord, full: bool) -> Result<Value, ApiError> {
    let flow = store.flow(&m.name)?.map(|f| {
        let mut v =
            json!({"trials": f.trials, "status": f.status, "metrics": f.metrics, "seed": f.seed});
        if full {
            v["config"] = f.config.clone();
        }
        v
    });
    let mut v = json!({"name": m.name, "created_at": m.created_at, "dataset": m.dataset,
        "seed": m.seed, "status": m.status, "metrics": m.metrics, "flow": flow});
    if full {
        v["config"] = m.config.clone();
    }
    Ok(v)
}

/// All models, newest first, with their flows.
#[utoipa::path(get, path = "/api/models", tag = "models",
    responses((status = 200, description = "`{models: [{name, created_at, dataset, seed, status, metrics, flow}]}`", body = Value)))]
pub async fn list_models(State(state): State<SharedState>) -> Result<Json<Value>, ApiError> {
    let data = state.data_dir.clone();
    state
        .blocking(move || {
            let store = Store::open(&data)?;
            let mut out = Vec::new();
            for name in store.model_names()? {
                if let Some(m) = store.model(&name)? {
                    out.push(model_json(&store, &m, false)?);
                }
            }
            Ok(Json(json!({"models": out})))
        })
        .await
}

/// One model with its configuration, metrics and flow.
#[utoipa::path(get, path = "/api/models/{name}", tag = "models",
    params(("name" = String, Path, description = "Model name")),
    responses((status = 200, body = Value), (status = 404, body = super::error::ErrorBody)))]
pub async fn get_model(
    State(state): State<SharedState>,
    Path(name): Path<String>,
) -> Result<Json<Value>, ApiError> {
    let data = state.data_dir.clone();
    state
        .blocking(move || {
            let store = Store::open(&data)?;
            let m = store
                .model(&name)?
                .ok_or_else(|| ApiError::not_found(format!("no model named `{name}`")))?;
            Ok(Json(model_json(&store, &m, true)?))
        })
        .await
}

#[derive(Debug, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
pub struct LossQuery {
    /// `ae` (autoencoder, default) or `fm` (flow).
    pub stage: Option<String>,
}

/// A loss curve, one row per recorded epoch.
#[utoipa::path(get, path = "/api/models/{name}/loss", tag = "models",
    params(("name" = String, Path, description = "Model name"), LossQuery),
    responses((status = 200, description = "`{stage, epochs: [{epoch, train_loss, val_loss, seconds}]}`", body = Value),
              (status = 400, body = super::error::ErrorBody), (status = 404, body = super::error::ErrorBody)))]
pub async fn loss_curve(
    State(state): State<SharedState>,
    Path(name): Path<String>,
    ApiQuery(q): ApiQuery<LossQuery>,
) -> Result<Json<Value>, ApiError> {
    let (stage, stored) = match q.stage.as_deref().unwrap_or("ae") {
        "ae" => ("ae", "autoencoder"),
        "fm" => ("fm", "flow"),
        other => {
            return Err(ApiError::invalid(format!(
                "stage must be ae or fm (got `{other}`)"
            )))
        }
    };
    let data = state.data_dir.clone();
    state
        .blocking(move || {
            let store = Store::open(&data)?;
            if store.model(&name)?.is_none() {
                return Err(ApiError::not_found(format!("no model named `{name}`")));
            }
            let epochs = store.loss_curve(&name, stored)?;
            Ok(Json(json!({"stage": stage, "epochs": epochs})))
        })
        .await
}
