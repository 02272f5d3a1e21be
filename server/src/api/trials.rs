//! Throws run through the server: list and filter, one with its planned and executed
//! trajectories, ring flight and landing, export, and import of a measured landing.

use axum::extract::{Path, State};
use axum::Json;
use dammp_shared::api::{LandingRequest, MeasuredTrial, Trial, TrialDetail, TrialPage};
use serde::Deserialize;
use serde_json::{json, Value};
use utoipa::IntoParams;

use super::error::{ApiJson, ApiQuery};
use super::{ApiError, SharedState};
use dammp_core::simulation::{ExportedThrow, ReleaseState, ThrowRequest};
use dammp_shared::vocab::{Backend, Method, Vocabulary};
use dammp_store::{StorePool, ThrowTrialFilter, ThrowTrialRecord};

/// The full trial: summary plus the stored detail.
pub(super) fn trial_body(t: &ThrowTrialRecord, detail: Value) -> Result<Trial, ApiError> {
    let detail: TrialDetail = serde_json::from_value(detail)
        .map_err(|e| ApiError::internal(format!("stored trial detail: {e}")))?;
    Ok(Trial {
        summary: t.clone(),
        detail,
    })
}

#[derive(Debug, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
pub struct TrialQuery {
    /// dammp, planning, planning2 or residual (empty: all).
    pub method: Option<String>,
    /// kinematic, sim or reality (empty: all).
    pub backend: Option<String>,
    pub offset: Option<usize>,
    /// 1..=500, default 50.
    pub limit: Option<usize>,
}

/// Throws, newest first, filtered by method and backend.
#[utoipa::path(get, path = "/api/trials", tag = "trials", params(TrialQuery),
    responses((status = 200, body = TrialPage),
              (status = 400, body = super::error::ErrorBody)))]
pub async fn list_trials(
    State(state): State<SharedState>,
    ApiQuery(mut q): ApiQuery<TrialQuery>,
) -> Result<Json<TrialPage>, ApiError> {
    let (offset, limit) = super::datasets::page_bounds(q.offset, q.limit)?;
    // An empty filter (the page's "all" choice sends `method=`) filters nothing.
    q.method = q.method.filter(|m| !m.is_empty());
    q.backend = q.backend.filter(|b| !b.is_empty());
    if let Some(m) = &q.method {
        // The methods a throw can be made with (`POST /api/throws`).
        let names: Vec<&str> = Method::names();
        if !names.contains(&m.as_str()) {
            return Err(ApiError::invalid(format!(
                "method must be one of {} (got `{m}`)",
                names.join(", ")
            )));
        }
    }
    if let Some(b) = &q.backend {
        if Backend::from_name(b).is_err() {
            return Err(ApiError::invalid(format!(
                "backend must be one of {} (got `{b}`)",
                Backend::names().join(", ")
            )));
        }
    }
    let stores = state.stores.clone();
    state
        .blocking(move || {
            let filter = ThrowTrialFilter {
                method: q.method,
                backend: q.backend,
            };
            let (total, trials) = stores.get()?.throw_trials(&filter, offset, limit)?;
            Ok(Json(TrialPage {
                total,
                offset,
                limit,
                trials,
            }))
        })
        .await
}

fn load(stores: &StorePool, id: i64) -> Result<(ThrowTrialRecord, Value), ApiError> {
    stores
        .get()?
        .throw_trial(id)?
        .ok_or_else(|| ApiError::not_found(format!("no trial with id {id}")))
}

/// One trial with planned and executed trajectories, ring flight, release and landing.
#[utoipa::path(get, path = "/api/trials/{id}", tag = "trials",
    params(("id" = i64, Path, description = "Trial id")),
    responses((status = 200, body = Trial), (status = 404, body = super::error::ErrorBody)))]
pub async fn get_trial(
    State(state): State<SharedState>,
    Path(id): Path<i64>,
) -> Result<Json<Trial>, ApiError> {
    let stores = state.stores.clone();
    state
        .blocking(move || {
            let (t, d) = load(&stores, id)?;
            Ok(Json(trial_body(&t, d)?))
        })
        .await
}

/// Delete a stored throw (admin only), e.g. one whose landing was measured wrongly.
#[utoipa::path(delete, path = "/api/trials/{id}", tag = "trials",
    params(("id" = i64, Path, description = "Trial id")), security(("bearer" = [])),
    responses((status = 204, description = "Deleted"), (status = 401, body = super::error::ErrorBody),
              (status = 403, body = super::error::ErrorBody), (status = 404, body = super::error::ErrorBody)))]
pub async fn delete_trial(
    State(state): State<SharedState>,
    Path(id): Path<i64>,
) -> Result<axum::http::StatusCode, ApiError> {
    let stores = state.stores.clone();
    state
        .blocking(move || {
            if stores.get()?.delete_throw_trial(id)? {
                Ok(axum::http::StatusCode::NO_CONTENT)
            } else {
                Err(ApiError::not_found(format!("no trial with id {id}")))
            }
        })
        .await
}

/// The trial's executed motion as a `dammp.joint_trajectory.v1` document.
#[utoipa::path(get, path = "/api/trials/{id}/export", tag = "trials",
    params(("id" = i64, Path, description = "Trial id")),
    responses((status = 200, description = "`dammp.joint_trajectory.v1`", body = ExportedThrow), (status = 404, body = super::error::ErrorBody)))]
pub async fn export_trial(
    State(state): State<SharedState>,
    Path(id): Path<i64>,
) -> Result<Json<ExportedThrow>, ApiError> {
    let stores = state.stores.clone();
    let thrower = state.thrower.clone();
    state
        .blocking(move || {
            let (t, d) = load(&stores, id)?;
            let traj: dammp_shared::JointTrajectory = serde_json::from_value(json!({
                "rate_hz": d["planned"]["rate_hz"], "q": d["planned"]["q"], "qd": d["planned"]["qd"],
            }))
            .map_err(|e| ApiError::internal(format!("stored trajectory: {e}")))?;
            let release_step = d["planned"]["release_step"]
                .as_u64()
                .ok_or_else(|| ApiError::internal("stored trajectory lacks its release step"))?
                as usize;
            let planned: ReleaseState = serde_json::from_value(d["planned_release"].clone())
                .map_err(|e| ApiError::internal(format!("stored release: {e}")))?;
            let request = ThrowRequest {
                trajectory: traj,
                release_step,
                target: t.target,
            };
            let setup = thrower.setup();
            Ok(Json(ExportedThrow::new(
                &setup.robot,
                &setup.scene,
                &request,
                &planned,
            )))
        })
        .await
}

/// Attaches a measured landing to a trial; answers the updated trial summary with the
/// measured error and success.
#[utoipa::path(post, path = "/api/trials/{id}/landing", tag = "trials",
    params(("id" = i64, Path, description = "Trial id")), request_body = LandingRequest,
    security((), ("bearer" = [])),
    responses((status = 200, body = MeasuredTrial), (status = 400, body = super::error::ErrorBody),
              (status = 401, body = super::error::ErrorBody), (status = 404, body = super::error::ErrorBody)))]
pub async fn import_landing(
    State(state): State<SharedState>,
    Path(id): Path<i64>,
    ApiJson(body): ApiJson<LandingRequest>,
) -> Result<Json<MeasuredTrial>, ApiError> {
    if !(body.x.is_finite() && body.y.is_finite()) || body.x.abs() > 20.0 || body.y.abs() > 20.0 {
        return Err(ApiError::invalid(
            "landing coordinates must be finite and within 20 m of the base",
        ));
    }
    let stores = state.stores.clone();
    let radius = state.thrower.setup().scene.success_radius_m();
    state
        .blocking(move || {
            let store = stores.get()?;
            if !store.set_measured_landing(id, [body.x, body.y])? {
                return Err(ApiError::not_found(format!("no trial with id {id}")));
            }
            let (t, _) = load(&stores, id)?;
            let err = (body.x - t.target[0]).hypot(body.y - t.target[1]);
            let success = dammp_shared::task::is_success([body.x, body.y], t.target, radius);
            Ok(Json(MeasuredTrial {
                summary: t,
                measured_error_m: err,
                measured_success: success,
            }))
        })
        .await
}
