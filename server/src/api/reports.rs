//! Reproduction reports (`dammp reproduce` writes `reports/<name>/report.md` under the
//! data directory).

use axum::extract::State;
use axum::Json;
use dammp_shared::api::{ReportEntry, ReportList};

use super::{ApiError, SharedState};

/// Reports found in the data directory, newest first, with their markdown.
#[utoipa::path(get, path = "/api/reports", tag = "reports",
    responses((status = 200, body = ReportList)))]
pub async fn list_reports(State(state): State<SharedState>) -> Result<Json<ReportList>, ApiError> {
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
                    out.push(ReportEntry {
                        name: e.file_name().to_string_lossy().into_owned(),
                        modified_unix_s: modified,
                        markdown: text,
                    });
                }
            }
            out.sort_by_key(|e| std::cmp::Reverse(e.modified_unix_s));
            Ok(Json(ReportList { reports: out }))
        })
        .await
}
