//! The HTTP server: the REST API under `/api` (documented by the OpenAPI document at
//! `/api/openapi.json`, generated from the handlers) and the web bundle at `/`.
//!
//! Handlers validate their input, then do database and CPU work on blocking threads
//! (a store connection per request: SQLite in WAL mode serves concurrent readers).
//! Long work goes through [`crate::jobs`]. Errors answer `{"error": {"kind",
//! "message"}}` ([`error`]). Who may call which route is [`auth`]'s: no token, one
//! token for every POST, or a token file of users with roles and job quotas
//! ([`tokens`]). Every request must name a loopback host or an
//! `--allowed-host` one, and a POST's `Origin` must too ([`host`]).

pub mod auth;
mod datasets;
pub mod error;
pub mod frames;
pub mod host;
mod jobs;
mod latents;
mod meta;
mod models;
mod npz;
mod reports;
mod statics;
mod throws;
pub mod tokens;
mod trials;

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

use axum::extract::DefaultBodyLimit;
use axum::Router;
use tokio::sync::Semaphore;
use tower_http::request_id::{
    MakeRequestId, PropagateRequestIdLayer, RequestId, SetRequestIdLayer,
};
use tower_http::timeout::TimeoutLayer;
use tower_http::trace::TraceLayer;
use utoipa::OpenApi;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use crate::jobs::JobManager;
use dammp_app::ThrowService;
pub use error::{hide_paths, ApiError};
pub use throws::parse_throw_request;

/// Largest request body accepted (bytes): a `dammp.joint_trajectory.v1` document of a
/// long throw is about 200 kB.
pub const BODY_LIMIT_BYTES: usize = 2 * 1024 * 1024;
/// Longest a request may take before it is answered with a timeout.
pub const REQUEST_TIMEOUT: Duration = Duration::from_secs(120);

/// What every handler shares.
pub struct AppState {
    pub data_dir: PathBuf,
    /// The database, opened once per concurrent request and reused.
    pub stores: dammp_store::StorePool,
    pub thrower: Arc<ThrowService>,
    pub jobs: Arc<JobManager>,
    /// Who may call what ([`auth`]).
    pub access: auth::AccessPolicy,
    /// The host names answered besides loopback ([`host`]).
    pub hosts: host::HostPolicy,
    /// The web bundle directory served at `/`.
    pub web_dir: PathBuf,
    /// Bounds concurrent throws (CPU work) to the core count.
    pub throw_permits: Arc<Semaphore>,
}

pub type SharedState = Arc<AppState>;

impl AppState {
    /// A caller as the job manager sees it: name, role and its quota.
    pub fn submitter(&self, caller: &auth::Caller) -> crate::jobs::Submitter {
        crate::jobs::Submitter {
            name: caller.name.clone(),
            role: caller.role,
            limits: self.access.limits(caller.role),
        }
    }

    /// Runs CPU-heavy work (a throw, flow sampling) on a blocking thread once one of
    /// the core-count permits is free.
    pub async fn cpu<T, F>(&self, f: F) -> Result<T, ApiError>
    where
        F: FnOnce() -> Result<T, ApiError> + Send + 'static,
        T: Send + 'static,
    {
        let permit = self
            .throw_permits
            .clone()
            .acquire_owned()
            .await
            .map_err(|e| ApiError::internal(e.to_string()))?;
        self.blocking(move || {
            let _permit = permit;
            f()
        })
        .await
    }

    /// Runs blocking work (database, simulation) off the async runtime.
    pub async fn blocking<T, F>(&self, f: F) -> Result<T, ApiError>
    where
        F: FnOnce() -> Result<T, ApiError> + Send + 'static,
        T: Send + 'static,
    {
        tokio::task::spawn_blocking(f)
            .await
            .map_err(|e| ApiError::internal(format!("worker thread failed: {e}")))?
    }
}

use auth::BearerScheme;

#[derive(OpenApi)]
#[openapi(
    info(
        title = "DA-MMP workbench API",
        description = "Plan throws, train the motion manifold and its flow, throw rings at targets on an execution backend, and browse the results. Errors answer {\"error\": {\"kind\", \"message\"}}. When the server has a token, every POST needs `Authorization: Bearer <token>`; with a token file of users, every request but health, session and this document does, and each route needs a role (viewer < operator < researcher < admin)."
    ),
    components(schemas(error::ErrorBody, error::ErrorDetail)),
    modifiers(&BearerScheme)
)]
struct ApiDoc;

/// Request ids: a counter per server, sent back as `x-request-id`.
#[derive(Clone, Default)]
struct Counter(Arc<std::sync::atomic::AtomicU64>);

impl MakeRequestId for Counter {
    fn make_request_id<B>(&mut self, _: &axum::http::Request<B>) -> Option<RequestId> {
        let n = self.0.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        axum::http::HeaderValue::from_str(&format!("req-{n}"))
            .ok()
            .map(RequestId::new)
    }
}

/// The API routes and their OpenAPI document.
pub fn api_router() -> (Router<SharedState>, utoipa::openapi::OpenApi) {
    OpenApiRouter::with_openapi(ApiDoc::openapi())
        .routes(routes!(meta::health))
        .routes(routes!(meta::session))
        .routes(routes!(meta::robot))
        .routes(routes!(meta::scene))
        .routes(routes!(datasets::list_datasets))
        .routes(routes!(datasets::get_dataset))
        .routes(routes!(datasets::list_throws))
        .routes(routes!(datasets::get_throw))
        .routes(routes!(datasets::export_throw))
        .routes(routes!(datasets::export_npz))
        .routes(routes!(models::list_models))
        .routes(routes!(models::get_model))
        .routes(routes!(models::loss_curve))
        .routes(routes!(models::adapt_model))
        .routes(routes!(latents::latents))
        .routes(routes!(latents::samples))
        .routes(routes!(trials::list_trials))
        .routes(routes!(trials::get_trial, trials::delete_trial))
        .routes(routes!(trials::export_trial))
        .routes(routes!(trials::import_landing))
        .routes(routes!(throws::post_throw))
        .routes(routes!(throws::post_execute))
        .routes(routes!(jobs::list_jobs, jobs::post_job))
        .routes(routes!(jobs::get_job))
        .routes(routes!(jobs::cancel_job))
        .routes(routes!(jobs::resume_job))
        .routes(routes!(jobs::job_events))
        .routes(routes!(reports::list_reports))
        .routes(routes!(frames::get_frames))
        .routes(routes!(frames::get_frame))
        .merge(
            // Frames are large: this route alone takes a body of up to
            // `FRAMES_BODY_LIMIT_BYTES`.
            OpenApiRouter::new()
                .routes(routes!(frames::import_frames))
                .layer(DefaultBodyLimit::max(frames::FRAMES_BODY_LIMIT_BYTES)),
        )
        .split_for_parts()
}

/// The whole application: API, OpenAPI document, web bundle, layers.
pub fn app(state: SharedState) -> Router {
    let (api, doc) = api_router();
    let doc = Arc::new(doc);
    let openapi = axum::routing::get(move || {
        let doc = doc.clone();
        async move { axum::Json(doc.as_ref().clone()) }
    });
    api.route("/api/openapi.json", openapi)
        .route("/api", axum::routing::any(statics::api_fallback))
        .route("/api/{*rest}", axum::routing::any(statics::api_fallback))
        .fallback(statics::web_bundle)
        .layer(axum::middleware::from_fn(error::read_body))
        .layer(axum::middleware::from_fn_with_state(
            state.clone(),
            auth::authorize,
        ))
        .layer(axum::middleware::from_fn_with_state(
            state.clone(),
            host::check_host,
        ))
        .layer(axum::middleware::from_fn(error::json_errors))
        .layer(DefaultBodyLimit::max(BODY_LIMIT_BYTES))
        .layer(TimeoutLayer::with_status_code(
            axum::http::StatusCode::REQUEST_TIMEOUT,
            REQUEST_TIMEOUT,
        ))
        .layer(PropagateRequestIdLayer::x_request_id())
        .layer(TraceLayer::new_for_http().make_span_with(|req: &axum::http::Request<_>| {
            let id = req
                .headers()
                .get("x-request-id")
                .and_then(|v| v.to_str().ok())
                .unwrap_or("-")
                .to_string();
            tracing::info_span!("request", id = %id, method = %req.method(), path = %req.uri().path())
        }))
        .layer(SetRequestIdLayer::x_request_id(Counter::default()))
        .with_state(state)
}
