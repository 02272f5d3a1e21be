//! Trained models: list, one with its metrics and flow, loss curves.

use axum::extract::{Path, State};
use axum::http::StatusCode;
use axum::{Extension, Json};
use dammp_shared::api::{AdaptRequest, FlowSummary, Job, LossCurve, ModelList, ModelSummary};
use dammp_shared::jobs::{AdaptParams, JobSpec};
use serde::Deserialize;
use utoipa::IntoParams;

use super::auth::Caller;
use super::error::{ApiJson, ApiQuery};
use super::{ApiError, SharedState};
use dammp_shared::training::FlowMetrics;
use dammp_store::prelude::*;
use dammp_store::ModelRecord;

/// A model as the API shows it; `full` adds the model's and the flow's settings.
fn model_body(store: &dyn Storage, m: &ModelRecord, full: bool) -> Result<ModelSummary, ApiError> {
    let flow = store.flow(&m.name)?.map(|f| {
        let metrics = f.metrics.as_ref();
        let range = metrics
            .and_then(|m| m.landing_model)
            .map(|fit| [fit.landing_range_m.0, fit.landing_range_m.1])
            .map(|r| r.map(|v| (v * 1e3).round() / 1e3));
        let adaptations = metrics.map_or(0, FlowMetrics::adaptations);
        FlowSummary {
            trials: f.trials,
            status: f.status,
            metrics: f.metrics,
            seed: f.seed,
            config: full.then_some(f.config),
            landing_range_m: range,
            adaptations,
        }
    });
    Ok(ModelSummary {
        name: m.name.clone(),
        created_at: m.created_at.clone(),
        dataset: m.dataset.clone(),
        seed: m.seed,
        status: m.status.clone(),
        metrics: m.metrics.clone(),
        flow,
        config: full.then(|| m.config.clone()),
    })
}

/// All models, newest first, with their flows.
#[utoipa::path(get, path = "/api/models", tag = "models",
    responses((status = 200, body = ModelList)))]
pub async fn list_models(State(state): State<SharedState>) -> Result<Json<ModelList>, ApiError> {
    let stores = state.stores.clone();
    state
        .blocking(move || {
            let store = stores.get()?;
            let mut out = Vec::new();
            for name in store.model_names()? {
                if let Some(m) = store.model(&name)? {
                    out.push(model_body(&*store, &m, false)?);
                }
            }
            Ok(Json(ModelList { models: out }))
        })
        .await
}

/// One model with its configuration, metrics and flow.
#[utoipa::path(get, path = "/api/models/{name}", tag = "models",
    params(("name" = String, Path, description = "Model name")),
    responses((status = 200, body = ModelSummary), (status = 404, body = super::error::ErrorBody)))]
pub async fn get_model(
    State(state): State<SharedState>,
    Path(name): Path<String>,
) -> Result<Json<ModelSummary>, ApiError> {
    let stores = state.stores.clone();
    state
        .blocking(move || {
            let store = stores.get()?;
            let m = store
                .model(&name)?
                .ok_or_else(|| ApiError::not_found(format!("no model named `{name}`")))?;
            Ok(Json(model_body(&*store, &m, true)?))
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
    responses((status = 200, body = LossCurve),
              (status = 400, body = super::error::ErrorBody), (status = 404, body = super::error::ErrorBody)))]
pub async fn loss_curve(
    State(state): State<SharedState>,
    Path(name): Path<String>,
    ApiQuery(q): ApiQuery<LossQuery>,
) -> Result<Json<LossCurve>, ApiError> {
    let (stage, stored) = match q.stage.as_deref().unwrap_or("ae") {
        "ae" => ("ae", "autoencoder"),
        "fm" => ("fm", "flow"),
        other => {
            return Err(ApiError::invalid(format!(
                "stage must be ae or fm (got `{other}`)"
            )))
        }
    };
    let stores = state.stores.clone();
    state
        .blocking(move || {
            let store = stores.get()?;
            if store.model(&name)?.is_none() {
                return Err(ApiError::not_found(format!("no model named `{name}`")));
            }
            let epochs = store.loss_curve(&name, stored)?;
            Ok(Json(LossCurve {
                stage: stage.into(),
                epochs,
            }))
        })
        .await
}

/// Learn from executed throws: starts an `adapt` job (its owner is the caller; an
/// operator may start one). The throws join the model's flow trials, the landing model
/// refits as soon as they are stored and the flow fine-tunes on old and new trials.
#[utoipa::path(post, path = "/api/models/{name}/adapt", tag = "models",
    params(("name" = String, Path, description = "Model name")),
    request_body = AdaptRequest, security((), ("bearer" = [])),
    responses((status = 202, description = "The queued adapt job", body = Job),
              (status = 400, body = super::error::ErrorBody), (status = 401, body = super::error::ErrorBody),
              (status = 403, body = super::error::ErrorBody), (status = 404, body = super::error::ErrorBody),
              (status = 409, description = "the model has no trained flow", body = super::error::ErrorBody),
              (status = 429, body = super::error::ErrorBody)))]
pub async fn adapt_model(
    State(state): State<SharedState>,
    Extension(caller): Extension<Caller>,
    Path(name): Path<String>,
    ApiJson(body): ApiJson<AdaptRequest>,
) -> Result<(StatusCode, Json<Job>), ApiError> {
    let spec = JobSpec::Adapt(AdaptParams {
        model: name.clone(),
        throws: body.throws,
        trials: body.trials,
        epochs: body.epochs,
    });
    // Bad parameters answer 400 before the model is looked up (submit checks them too).
    crate::jobs::spec::JobPlan::validate(&spec).map_err(ApiError::invalid)?;
    let stores = state.stores.clone();
    state
        .blocking(move || {
            let store = stores.get()?;
            if store.model(&name)?.is_none() {
                return Err(ApiError::not_found(format!("no model named `{name}`")));
            }
            if store.flow(&name)?.is_none_or(|f| f.status != "ready") {
                return Err(ApiError::conflict(format!(
                    "model `{name}` has no trained flow yet"
                )));
            }
            Ok(())
        })
        .await?;
    let job = state.jobs.submit(spec, &state.submitter(&caller))?;
    Ok((StatusCode::ACCEPTED, Json(super::jobs::job_body(&job))))
}
