//! Jobs over HTTP: submit, list, get, cancel, resume, and a live event stream (SSE).

use std::convert::Infallible;
use std::time::Duration;

use axum::extract::{Path, State};
use axum::http::StatusCode;
use axum::response::sse::{Event, KeepAlive, Sse};
use axum::response::{IntoResponse, Response};
use axum::{Extension, Json};
use dammp_shared::api::{Job, JobList};
use futures_util::stream::{self, Stream, StreamExt};

use super::auth::Caller;
use super::error::ApiJson;
use super::{ApiError, SharedState};
use crate::jobs::{JobError, JobSpec};
use dammp_store::JobRecord;

impl From<JobError> for ApiError {
    fn from(e: JobError) -> Self {
        match e {
            JobError::Invalid(m) => ApiError::invalid(m),
            JobError::NotFound(_) => ApiError::not_found(e.to_string()),
            JobError::WrongState { .. } => ApiError::conflict(e.to_string()),
            JobError::Forbidden(m) => ApiError::new(StatusCode::FORBIDDEN, "forbidden", m),
            JobError::Quota { message, running } => {
                ApiError::new(StatusCode::TOO_MANY_REQUESTS, "quota_exceeded", message)
                    .with_running(running.iter().map(job_body).collect())
            }
            JobError::Store(s) => s.into(),
        }
    }
}

/// A job as the API shows it: its error message without the data directory's location.
pub(super) fn job_body(j: &JobRecord) -> Job {
    Job {
        error: j.error.as_deref().map(super::hide_paths),
        ..j.clone()
    }
}

/// Start a job: `{"kind": "plan" | "train-ae" | "collect" | "train-fm" | "pipeline" |
/// "reproduce" | "evaluate" | "adapt", "params": {...}}`.
#[utoipa::path(post, path = "/api/jobs", tag = "jobs", request_body = JobSpec,
    security((), ("bearer" = [])),
    responses((status = 202, description = "The queued job", body = Job),
              (status = 400, body = super::error::ErrorBody), (status = 401, body = super::error::ErrorBody),
              (status = 403, body = super::error::ErrorBody), (status = 413, body = super::error::ErrorBody),
              (status = 429, description = "quota_exceeded: the caller's or the server's job quota is used; `running` lists the jobs that hold it", body = super::error::ErrorBody)))]
pub async fn post_job(
    State(state): State<SharedState>,
    Extension(caller): Extension<Caller>,
    ApiJson(spec): ApiJson<JobSpec>,
) -> Result<(StatusCode, Json<Job>), ApiError> {
    let job = state.jobs.submit(spec, &state.submitter(&caller))?;
    Ok((StatusCode::ACCEPTED, Json(job_body(&job))))
}

/// All jobs, newest first (at most 500).
#[utoipa::path(get, path = "/api/jobs", tag = "jobs",
    responses((status = 200, body = JobList)))]
pub async fn list_jobs(State(state): State<SharedState>) -> Result<Json<JobList>, ApiError> {
    let jobs = state.jobs.clone();
    state
        .blocking(move || {
            let jobs = jobs.list(500)?.iter().map(job_body).collect();
            Ok(Json(JobList { jobs }))
        })
        .await
}

/// One job: kind, params, status, progress, losses, error, result, times.
#[utoipa::path(get, path = "/api/jobs/{id}", tag = "jobs",
    params(("id" = i64, Path, description = "Job id")),
    responses((status = 200, body = Job), (status = 404, body = super::error::ErrorBody)))]
pub async fn get_job(
    State(state): State<SharedState>,
    Path(id): Path<i64>,
) -> Result<Json<Job>, ApiError> {
    Ok(Json(job_body(&state.jobs.get(id)?)))
}

/// Cancel a queued or running job (what it committed is kept; it can be resumed).
#[utoipa::path(post, path = "/api/jobs/{id}/cancel", tag = "jobs",
    params(("id" = i64, Path, description = "Job id")), security((), ("bearer" = [])),
    responses((status = 200, body = Job), (status = 401, body = super::error::ErrorBody),
              (status = 403, body = super::error::ErrorBody), (status = 404, body = super::error::ErrorBody),
              (status = 409, body = super::error::ErrorBody)))]
pub async fn cancel_job(
    State(state): State<SharedState>,
    Extension(caller): Extension<Caller>,
    Path(id): Path<i64>,
) -> Result<Json<Job>, ApiError> {
    Ok(Json(job_body(
        &state.jobs.cancel(id, &state.submitter(&caller))?,
    )))
}

/// Resume an interrupted, cancelled or failed job from what it had stored.
#[utoipa::path(post, path = "/api/jobs/{id}/resume", tag = "jobs",
    params(("id" = i64, Path, description = "Job id")), security((), ("bearer" = [])),
    responses((status = 200, body = Job), (status = 401, body = super::error::ErrorBody),
              (status = 403, body = super::error::ErrorBody), (status = 404, body = super::error::ErrorBody),
              (status = 409, body = super::error::ErrorBody), (status = 429, body = super::error::ErrorBody)))]
pub async fn resume_job(
    State(state): State<SharedState>,
    Extension(caller): Extension<Caller>,
    Path(id): Path<i64>,
) -> Result<Json<Job>, ApiError> {
    Ok(Json(job_body(
        &state.jobs.resume(id, &state.submitter(&caller))?,
    )))
}

fn event(job: &JobRecord) -> Result<Event, Infallible> {
    Ok(Event::default()
        .event("job")
        .data(serde_json::to_string(&job_body(job)).expect("plain data")))
}

/// Live events of a job (Server-Sent Events): `event: job` with the job as JSON on
/// every change; the stream ends after the job reaches a final status.
#[utoipa::path(get, path = "/api/jobs/{id}/events", tag = "jobs",
    params(("id" = i64, Path, description = "Job id")),
    responses((status = 200, description = "text/event-stream of `job` events", content_type = "text/event-stream"),
              (status = 404, body = super::error::ErrorBody)))]
pub async fn job_events(
    State(state): State<SharedState>,
    Path(id): Path<i64>,
) -> Result<Response, ApiError> {
    let current = state.jobs.get(id)?;
    let stream: std::pin::Pin<Box<dyn Stream<Item = Result<Event, Infallible>> + Send>> =
        match state.jobs.subscribe(id) {
            Some(rx) if !current.status.is_final() => Box::pin(live_stream(rx)),
            _ => Box::pin(stream::once(async move { event(&current) })),
        };
    Ok(Sse::new(stream)
        .keep_alive(KeepAlive::new().interval(Duration::from_secs(10)))
        .into_response())
}

fn live_stream(
    rx: tokio::sync::watch::Receiver<JobRecord>,
) -> impl Stream<Item = Result<Event, Infallible>> {
    // State: the receiver and whether the final event went out.
    stream::unfold(Some((rx, true)), |state| async move {
        let (mut rx, first) = state?;
        if !first && rx.changed().await.is_err() {
            // The job's task ended: send its last state once more and stop.
            let last = rx.borrow().clone();
            return Some((event(&last), None));
        }
        let job = rx.borrow_and_update().clone();
        let next = if job.status.is_final() {
            None
        } else {
            Some((rx, false))
        };
        Some((event(&job), next))
    })
    .boxed()
}
