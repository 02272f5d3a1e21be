//! Reproduction reports (`dammp reproduce` writes `reports/<name>/report.md` under the
//! data directory).

use axum::extract::State;
use axum::Json;
use serde_json::{json, Value};

use super::{ApiError, SharedState};

/// Reports found in the data directory, newest first, with their markdown.
#[utoipa::path(get, path = "/api/reports", tag = "reports",
    responses((status = 200, description = "`{reports: [{name, created_at, markdown}]}`", body = Value)))]
pub async fn list_reports(State(state): State<SharedState>) -> Result<Json<Value>, ApiError> {
    let dir = state.data_dir.join("reports");
    state
        .blocking(move || {
            let mut out = Vec::new();
            if let Ok(entries) = std::fs::read_dir(&dir) {
                for e in entries.flatten() {
                    let md = e.path().join("report.md");
                    let Ok(text) = std::fs::read_to_string(&md) else {
                        continue;
                    };
                    let modified = std::fs::metadata(&md)
                        .and_then(|m| m.modified())
                        .ok()
                        .and_then(|t| t.duration_since(std::time::UNIX_EPOCH).ok())
                        .map_or(0, |d| d.as_secs());
                    out.push((
                        modified,
                        json!({"name": e.file_name().to_string_lossy(),
                        "modified_unix_s": modified, "markdown": text}),
                    ));
                }
            }
            out.sort_by_key(|e| std::cmp::Reverse(e.0));
            Ok(Json(
                json!({"reports": out.into_iter().map(|(_, v)| v).collect::<Vec<_>>()}),
            ))
        })
        .await
}
