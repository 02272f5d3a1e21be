//! Throws run through the server: list and filter, one with its planned and executed
//! trajectories, ring flight and landing, export, and import of a measured landing.

use axum::extract::{Path, State};
use axum::Json;
use dammp_shared::api::{LandingRequest, MeasuredTrial, Trial, TrialDetail, TrialPage};
use serde::Deserialize;
use utoipa::IntoParams;

use super::error::{ApiJson, ApiQuery};
use super::{ApiError, SharedState};
use dammp_core::simulation::{export_document, ExportedThrow, ReleaseState, ThrowRequest};
use dammp_shared::vocab::{Backend, Method, Vocabulary};
use dammp_store::{StorePool, ThrowTrialFilter, ThrowTrialRecord};

/// The full trial: summary plus the stored detail.
pub(super) fn trial_body(t: &ThrowTrialRecord, detail: TrialDetail) -> Trial {
    Trial {
        summary: t.clone(),
        detail,
    }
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
    ApiQuery(q): ApiQuery<TrialQuery>,
) -> Result<Json<TrialPage>, ApiError> {
    let (offset, limit) = super::datasets::page_bounds(q.offset, q.limit)?;
    // An empty filter (the page's "all" choice sends `method=`) filters nothing.
    let filter = ThrowTrialFilter {
        method: vocabulary_filter::<Method>(q.method.as_deref())?,
        backend: vocabulary_filter::<Backend>(q.backend.as_deref())?,
    };
    let stores = state.stores.clone();
    state
        .blocking(move || {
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

/// A filter by one vocabulary's value: none for a missing or empty one, a 400 for a
/// name outside it.
fn vocabulary_filter<T: Vocabulary>(name: Option<&str>) -> Result<Option<T>, ApiError> {
    match name.filter(|n| !n.is_empty()) {
        None => Ok(None),
        Some(n) => T::from_name(n).map(Some).map_err(|_| {
            ApiError::invalid(format!(
                "{} must be one of {} (got `{n}`)",
                T::CONCEPT,
                T::names().join(", ")
            ))
        }),
    }
}

fn load(stores: &StorePool, id: i64) -> Result<(ThrowTrialRecord, TrialDetail), ApiError> {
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
            Ok(Json(trial_body(&t, d)))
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
    let data = state.data_dir.clone();
    state
        .blocking(move || {
            if stores.get()?.delete_throw_trial(id)? {
                // Its camera frames go with it.
                let _ = std::fs::remove_dir_all(super::frames::frames_dir(&data, id));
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
            let motion = d
                .planned
                .ok_or_else(|| ApiError::internal("the trial has no stored planned motion"))?;
            let planned: ReleaseState = d
                .planned_release
                .ok_or_else(|| ApiError::internal("the trial has no stored planned release"))?;
            let mut traj =
                dammp_shared::JointTrajectory::with_capacity(motion.rate_hz, motion.q.len());
            for (q, qd) in motion.q.iter().zip(&motion.qd) {
                traj.push(*q, *qd);
            }
            let request = ThrowRequest {
                trajectory: traj,
                release_step: motion.release_step,
                target: t.target,
            };
            let setup = thrower.setup();
            Ok(Json(export_document(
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
            if !store.set_measured_landing(id, [body.x, body.y], None)? {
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
