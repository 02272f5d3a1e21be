//! The web bundle at `/` (only files of the bundle directory: index.html, the wasm
//! module, its JS glue, styles) and the JSON 404 for unknown API paths.

use axum::extract::{Request, State};
use axum::http::{header, StatusCode, Uri};
use axum::response::{Html, IntoResponse, Response};

use super::{ApiError, SharedState};

pub async fn api_fallback(uri: Uri) -> ApiError {
    ApiError::not_found(format!("no API route {}", uri.path()))
}

/// Content type of a bundle file by its extension.
fn content_type(name: &str) -> &'static str {
    match name.rsplit('.').next().unwrap_or("") {
        "html" => "text/html; charset=utf-8",
        "js" => "text/javascript; charset=utf-8",
        "wasm" => "application/wasm",
        "css" => "text/css; charset=utf-8",
        "png" => "image/png",
        "svg" => "image/svg+xml",
        "json" => "application/json",
        "ico" => "image/x-icon",
        _ => "application/octet-stream",
    }
}

/// A bundle file name: one plain path segment (no directories, no dot files).
fn bundle_name(path: &str) -> Option<&str> {
    let name = path.trim_start_matches('/');
    let name = if name.is_empty() { "index.html" } else { name };
    let plain = !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "_.-".contains(c));
    plain.then_some(name)
}

pub async fn web_bundle(State(state): State<SharedState>, req: Request) -> Response {
    let Some(name) = bundle_name(req.uri().path()) else {
        return (StatusCode::NOT_FOUND, "not found").into_response();
    };
    let path = state.web_dir.join(name);
    match tokio::fs::read(&path).await {
        Ok(bytes) => ([(header::CONTENT_TYPE, content_type(name))], bytes).into_response(),
        Err(_) if name == "index.html" => Html(
            "<!doctype html><title>DA-MMP workbench</title><p>The web bundle is missing \
             (assets/web). Build it with <code>cargo xtask web</code>. The API is at \
             <a href=\"/api/openapi.json\">/api/openapi.json</a>.</p>",
        )
        .into_response(),
        Err(_) => (StatusCode::NOT_FOUND, "not found").into_response(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_plain_bundle_names_are_served() {
        assert_eq!(bundle_name("/"), Some("index.html"));
        assert_eq!(bundle_name("/dammp_web_bg.wasm"), Some("dammp_web_bg.wasm"));
        for bad in ["/../Cargo.toml", "/a/b.js", "/.git", "/%2e%2e/x", "/x\\y"] {
            assert_eq!(bundle_name(bad), None, "{bad}");
        }
        assert_eq!(content_type("a.wasm"), "application/wasm");
    }
}
