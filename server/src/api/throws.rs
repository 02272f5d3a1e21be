//! Throwing: `POST /api/throws` runs one throw by a method on a backend and answers
//! the stored trial; `POST /api/execute` runs an uploaded `dammp.joint_trajectory.v1`
//! document after the same checks the CLI applies.

use axum::extract::State;
use axum::http::StatusCode;
use axum::{Extension, Json};
use dammp_shared::api::{ExecuteRequest, ExecutionResult, ThrowRequest, Trial};
use dammp_shared::target::Target;

use super::auth::Caller;
use super::error::ApiJson;
use super::{ApiError, SharedState};
use dammp_app::ThrowSpec;
use dammp_core::simulation::{document_request, validate_document, Drag, ExportError};

/// The target of a throw request, given either as r (and angle_deg) or as x and y.
fn target_of(b: &ThrowRequest) -> Result<Target, ApiError> {
    let target = match (b.r, b.angle_deg, b.x, b.y) {
        (Some(r), angle, None, None) => Target::from_polar_deg(r, angle.unwrap_or(0.0)),
        (None, None, Some(x), Some(y)) => Target::from_xy([x, y]),
        _ => {
            return Err(ApiError::invalid(
                "give the target either as r (and angle_deg) or as x and y",
            ))
        }
    };
    target.map_err(|e| ApiError::invalid(e.to_string()))
}

/// Checks a throw request and turns it into the throw to make.
pub fn throw_spec(body: ThrowRequest) -> Result<ThrowSpec, ApiError> {
    let target = target_of(&body)?;
    if let Some(m) = &body.model {
        if !dammp_store::is_valid_name(m) {
            return Err(ApiError::invalid(format!(
                "model must be 1-64 characters of A-Z a-z 0-9 _ . - (got `{m}`)"
            )));
        }
    }
    Ok(ThrowSpec {
        target,
        method: body.method,
        backend: body.backend,
        drag: body.drag.unwrap_or(Drag::EXECUTED),
        seed: body.seed,
        model: body.model,
        made_by: None,
    })
}

/// The body of `POST /api/throws` as the server reads it: the JSON shape, then every
/// check `throw_spec` makes. An error is the message the API would answer.
pub fn parse_throw_request(bytes: &[u8]) -> Result<ThrowSpec, String> {
    let body: ThrowRequest = serde_json::from_slice(bytes).map_err(|e| e.to_string())?;
    throw_spec(body).map_err(|e| e.message)
}

/// Throw at a target and answer the stored trial (as `GET /api/trials/{id}`).
#[utoipa::path(post, path = "/api/throws", tag = "throws", request_body = ThrowRequest,
    security((), ("bearer" = [])),
    responses((status = 201, description = "The trial", body = Trial),
              (status = 400, body = super::error::ErrorBody), (status = 401, body = super::error::ErrorBody),
              (status = 403, body = super::error::ErrorBody),
              (status = 404, body = super::error::ErrorBody), (status = 413, body = super::error::ErrorBody),
              (status = 422, description = "unsafe_trajectory or planning", body = super::error::ErrorBody),
              (status = 409, description = "unavailable: no model with a trained flow yet", body = super::error::ErrorBody)))]
pub async fn post_throw(
    State(state): State<SharedState>,
    caller: Option<Extension<Caller>>,
    ApiJson(body): ApiJson<ThrowRequest>,
) -> Result<(StatusCode, Json<Trial>), ApiError> {
    let mut spec = throw_spec(body)?;
    spec.made_by = caller.map(|Extension(c)| c.name);
    let thrower = state.thrower.clone();
    let stores = state.stores.clone();
    let trial = state
        .cpu(move || {
            let outcome = thrower.throw(&spec)?;
            let (t, d) = stores
                .get()?
                .throw_trial(outcome.id)?
                .ok_or_else(|| ApiError::internal("stored trial vanished"))?;
            Ok(super::trials::trial_body(&t, d))
        })
        .await?;
    Ok((StatusCode::CREATED, Json(trial)))
}

/// Execute an uploaded `dammp.joint_trajectory.v1` throw after the safety checks
/// (format, robot, limits, collisions); answers the landing. Nothing is stored.
#[utoipa::path(post, path = "/api/execute", tag = "throws", request_body = ExecuteRequest,
    security((), ("bearer" = [])),
    responses((status = 200, body = ExecutionResult),
              (status = 400, body = super::error::ErrorBody), (status = 401, body = super::error::ErrorBody),
              (status = 413, body = super::error::ErrorBody),
              (status = 422, description = "unsafe_trajectory", body = super::error::ErrorBody)))]
pub async fn post_execute(
    State(state): State<SharedState>,
    ApiJson(body): ApiJson<ExecuteRequest>,
) -> Result<Json<ExecutionResult>, ApiError> {
    let drag = body.drag.unwrap_or(Drag::EXECUTED);
    let thrower = state.thrower.clone();
    state
        .cpu(move || {
            let setup = thrower.setup();
            let doc = &body.trajectory;
            validate_document(doc, &setup.robot, &setup.scene).map_err(|e| match e {
                ExportError::Limit(_)
                | ExportError::NotAtRest { .. }
                | ExportError::NotFinite { .. } => ApiError::new(
                    StatusCode::UNPROCESSABLE_ENTITY,
                    "unsafe_trajectory",
                    e.to_string(),
                ),
                _ => ApiError::invalid(e.to_string()),
            })?;
            let request = document_request(doc);
            let e = thrower.execute_checked(&request, body.backend, drag, body.seed)?;
            Ok(Json(e.result()))
        })
        .await
}
