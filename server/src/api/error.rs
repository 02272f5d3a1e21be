//! The API's error shape, `{"error": {"kind", "message"}}` with a matching status code,
//! and extractors that answer malformed requests in that shape.

use axum::extract::rejection::{JsonRejection, QueryRejection};
use axum::extract::{FromRequest, FromRequestParts, Request};
use axum::http::{header, request::Parts, StatusCode};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use axum::Json;
use serde::de::DeserializeOwned;
use serde::Serialize;
use serde_json::json;
use utoipa::ToSchema;

use dammp_app::{AppError, ErrorKind};
use dammp_store::{StorageFault, StoreError};

/// Body of every error answer.
#[derive(Debug, Serialize, ToSchema)]
pub struct ErrorBody {
    pub error: ErrorDetail,
}

#[derive(Debug, Serialize, ToSchema)]
pub struct ErrorDetail {
    /// Machine-readable kind: invalid_input, unauthorized, forbidden, forbidden_host,
    /// quota_exceeded, not_found, method_not_allowed,
    /// conflict, payload_too_large, unsafe_trajectory, planning, unavailable, timeout,
    /// storage_full, storage_busy, storage_read_only, storage_damaged, model_damaged,
    /// internal.
    pub kind: String,
    pub message: String,
    /// `quota_exceeded` only: the queued or running jobs that hold the quota.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(value_type = Option<Vec<Object>>)]
    pub running: Option<Vec<serde_json::Value>>,
}

/// Bytes of a refused request's body read (and dropped) before the refusal is sent, so
/// the client's kept-alive connection stays usable for its next request; a larger body
/// closes the connection instead.
const REFUSED_BODY_DRAIN: usize = 64 * 1024;

/// Answers `req` with `refusal` without running its handler: the one refusal path of
/// the guards in front of the routes (the host check and the access check). The body
/// the client sent is read first: answering a POST before its body has been read
/// leaves the rest of it on a kept-alive connection, and the client's next request on
/// it meets a closed peer.
pub async fn refuse(req: Request, refusal: Response) -> Response {
    let _ = axum::body::to_bytes(req.into_body(), REFUSED_BODY_DRAIN).await;
    refusal
}

/// Reads a request's whole body (at most [`body_limit`] bytes) before its handler
/// runs. A handler that answers without reading the body (a job's cancel or resume, a
/// refused path) would otherwise leave it on a kept-alive connection, which the server
/// then closes under the client's next request. A longer body is answered 413 with
/// the error shape.
pub async fn read_body(req: Request, next: Next) -> Response {
    let limit = body_limit(req.method(), req.uri().path());
    let (parts, body) = req.into_parts();
    match axum::body::to_bytes(body, limit).await {
        Ok(bytes) => next.run(Request::from_parts(parts, bytes.into())).await,
        Err(_) => ApiError::new(
            StatusCode::PAYLOAD_TOO_LARGE,
            "payload_too_large",
            format!("the request body is longer than {limit} bytes"),
        )
        .into_response(),
    }
}

/// The largest body a request may send: [`super::BODY_LIMIT_BYTES`], and for a
/// trial's camera frames [`super::frames::FRAMES_BODY_LIMIT_BYTES`].
pub fn body_limit(method: &axum::http::Method, path: &str) -> usize {
    let frames = method == axum::http::Method::POST
        && dammp_shared::access::matches("/api/trials/{id}/landing/frames", path);
    if frames {
        super::frames::FRAMES_BODY_LIMIT_BYTES
    } else {
        super::BODY_LIMIT_BYTES
    }
}

/// Absolute prefixes no answer shows: the data directory as given and as resolved.
static HIDDEN: std::sync::OnceLock<Vec<String>> = std::sync::OnceLock::new();

/// Registers the data directory whose location answers must not show (once, at start).
pub fn hide_data_dir(data: &std::path::Path) {
    let mut prefixes = Vec::new();
    for p in [Some(data.to_path_buf()), std::fs::canonicalize(data).ok()]
        .into_iter()
        .flatten()
    {
        let text = p.display().to_string();
        let text = text.trim_end_matches('/').to_string();
        if !text.is_empty() && !prefixes.contains(&text) {
            prefixes.push(text);
        }
    }
    // Longest first, so a prefix of another one cannot leave a piece behind.
    prefixes.sort_by_key(|p| std::cmp::Reverse(p.len()));
    let _ = HIDDEN.set(prefixes);
}

/// `text` with every registered data-directory prefix removed (`<data>/models/m` reads
/// `models/m`; the directory itself reads `the data directory`).
pub fn hide_paths(text: &str) -> String {
    let Some(prefixes) = HIDDEN.get() else {
        return text.to_string();
    };
    let mut out = text.to_string();
    for p in prefixes {
        out = out.replace(&format!("{p}/"), "");
        out = out.replace(p.as_str(), "the data directory");
    }
    out
}

/// An error answer.
#[derive(Debug)]
pub struct ApiError {
    pub status: StatusCode,
    pub kind: &'static str,
    pub message: String,
    /// The jobs that hold a quota (`quota_exceeded`).
    pub running: Option<Vec<dammp_shared::api::Job>>,
}

impl ApiError {
    /// An answer; the data directory's location is cut from the message (paths
    /// inside it read relative to it).
    pub fn new(status: StatusCode, kind: &'static str, message: impl Into<String>) -> Self {
        Self {
            status,
            kind,
            message: hide_paths(&message.into()),
            running: None,
        }
    }

    /// The answer with the jobs that hold a quota.
    pub fn with_running(mut self, jobs: Vec<dammp_shared::api::Job>) -> Self {
        self.running = Some(jobs);
        self
    }

    pub fn invalid(message: impl Into<String>) -> Self {
        Self::new(StatusCode::BAD_REQUEST, "invalid_input", message)
    }

    pub fn not_found(message: impl Into<String>) -> Self {
        Self::new(StatusCode::NOT_FOUND, "not_found", message)
    }

    pub fn conflict(message: impl Into<String>) -> Self {
        Self::new(StatusCode::CONFLICT, "conflict", message)
    }

    pub fn internal(message: impl Into<String>) -> Self {
        Self::new(StatusCode::INTERNAL_SERVER_ERROR, "internal", message)
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        if self.status.is_server_error() {
            tracing::error!(kind = self.kind, message = %self.message, "request failed");
        }
        let mut body = json!({"error": {"kind": self.kind, "message": self.message}});
        if let Some(running) = self.running {
            body["error"]["running"] = json!(running);
        }
        (self.status, Json(body)).into_response()
    }
}

impl From<StoreError> for ApiError {
    /// Through the application layer's one mapping of store errors.
    fn from(e: StoreError) -> Self {
        ApiError::from(AppError::from(e))
    }
}

impl ApiError {
    /// A storage fault: the server stays up and answers what it still can.
    pub fn storage(fault: StorageFault, detail: &str) -> Self {
        let (status, kind, what) = match fault {
            StorageFault::Full => (
                StatusCode::INSUFFICIENT_STORAGE,
                "storage_full",
                "the data directory's file system is full; nothing was stored",
            ),
            StorageFault::Busy => (
                StatusCode::SERVICE_UNAVAILABLE,
                "storage_busy",
                "another process holds the database lock; nothing was stored, try again",
            ),
            StorageFault::ReadOnly => (
                StatusCode::SERVICE_UNAVAILABLE,
                "storage_read_only",
                "the data directory is read-only: reads work, nothing can be stored",
            ),
            StorageFault::Damaged => (
                StatusCode::INTERNAL_SERVER_ERROR,
                "storage_damaged",
                "the database file is damaged",
            ),
        };
        ApiError::new(status, kind, format!("{what} ({detail})"))
    }
}

impl From<AppError> for ApiError {
    fn from(e: AppError) -> Self {
        let m = e.message;
        match e.kind {
            ErrorKind::InvalidInput => ApiError::invalid(m),
            ErrorKind::NotFound => ApiError::not_found(m),
            ErrorKind::Conflict => ApiError::conflict(m),
            ErrorKind::Unsafe | ErrorKind::UnsafeTrajectory => {
                ApiError::new(StatusCode::UNPROCESSABLE_ENTITY, "unsafe_trajectory", m)
            }
            ErrorKind::Planning | ErrorKind::NoSolution => {
                ApiError::new(StatusCode::UNPROCESSABLE_ENTITY, "planning", m)
            }
            ErrorKind::NotSeen => ApiError::new(StatusCode::UNPROCESSABLE_ENTITY, "not_seen", m),
            ErrorKind::Fault(f) => ApiError::storage(f, &m),
            ErrorKind::ModelDamaged => {
                ApiError::new(StatusCode::SERVICE_UNAVAILABLE, "model_damaged", m)
            }
            // The model exists but is not ready (no trained flow): the resource's
            // state, not the server's.
            ErrorKind::Unavailable => ApiError::new(StatusCode::CONFLICT, "unavailable", m),
            ErrorKind::Execution
            | ErrorKind::Learning
            | ErrorKind::Config
            | ErrorKind::Io
            | ErrorKind::Store
            | ErrorKind::Storage
            | ErrorKind::Jobs
            | ErrorKind::Bench => ApiError::internal(m),
        }
    }
}

/// A JSON body; malformed, mistyped or oversized bodies answer in the error shape.
pub struct ApiJson<T>(pub T);

impl<S: Send + Sync, T: DeserializeOwned> FromRequest<S> for ApiJson<T> {
    type Rejection = ApiError;

    async fn from_request(req: Request, state: &S) -> Result<Self, Self::Rejection> {
        match Json::<T>::from_request(req, state).await {
            Ok(Json(v)) => Ok(ApiJson(v)),
            Err(rejection) => Err(json_rejection(rejection)),
        }
    }
}

fn json_rejection(r: JsonRejection) -> ApiError {
    let status = r.status();
    let message = r.body_text();
    match status {
        StatusCode::PAYLOAD_TOO_LARGE => ApiError::new(status, "payload_too_large", message),
        StatusCode::UNSUPPORTED_MEDIA_TYPE => ApiError::new(status, "invalid_input", message),
        _ => ApiError::new(StatusCode::BAD_REQUEST, "invalid_input", message),
    }
}

/// Query parameters; bad ones answer in the error shape.
pub struct ApiQuery<T>(pub T);

impl<S: Send + Sync, T: DeserializeOwned> FromRequestParts<S> for ApiQuery<T> {
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, state: &S) -> Result<Self, Self::Rejection> {
        match axum::extract::Query::<T>::from_request_parts(parts, state).await {
            Ok(axum::extract::Query(v)) => Ok(ApiQuery(v)),
            Err(r) => Err(query_rejection(r)),
        }
    }
}

fn query_rejection(r: QueryRejection) -> ApiError {
    ApiError::invalid(r.body_text())
}

/// Rewrites any error answer that is not already JSON (unknown route, wrong method,
/// body limit, timeout, bad path parameter) into the error shape.
pub async fn json_errors(req: Request, next: Next) -> Response {
    let is_api = req.uri().path().starts_with("/api");
    let response = next.run(req).await;
    let status = response.status();
    let is_json = response
        .headers()
        .get(header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
        .is_some_and(|v| v.starts_with("application/json"));
    if !(status.is_client_error() || status.is_server_error()) || is_json || !is_api {
        return response;
    }
    let (parts, body) = response.into_parts();
    let bytes = axum::body::to_bytes(body, 64 * 1024)
        .await
        .unwrap_or_default();
    let text = String::from_utf8_lossy(&bytes).trim().to_string();
    let kind = match status {
        StatusCode::NOT_FOUND => "not_found",
        StatusCode::METHOD_NOT_ALLOWED => "method_not_allowed",
        StatusCode::PAYLOAD_TOO_LARGE => "payload_too_large",
        StatusCode::REQUEST_TIMEOUT => "timeout",
        StatusCode::UNAUTHORIZED => "unauthorized",
        s if s.is_server_error() => "internal",
        _ => "invalid_input",
    };
    let message = if text.is_empty() {
        status.canonical_reason().unwrap_or("error").to_string()
    } else {
        text
    };
    let mut out = ApiError::new(status, kind, message).into_response();
    for (name, value) in parts.headers.iter() {
        if name != header::CONTENT_TYPE && name != header::CONTENT_LENGTH {
            out.headers_mut().insert(name.clone(), value.clone());
        }
    }
    out
}
