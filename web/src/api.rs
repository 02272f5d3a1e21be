//! The workbench REST API as the page reads it: the response bodies are the shared
//! crate's [`dammp_shared::api`] types (the same the server serializes and documents),
//! plus the page's reading of a job's progress and losses, which the server keeps as
//! open JSON objects.

use serde::Deserialize;

pub use dammp_shared::api::{
    DatasetInfo, DatasetList, DatasetThrow, Job, JobList, JobStatus, Latents, ModelList,
    ModelSummary, ReportList, RobotDescription, Samples, ThrowPage, ThrowRequest, Trajectory,
    Trial, TrialPage, TrialSummary,
};

/// A job's last progress (`Job::progress`) as the page shows it.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct Progress {
    #[serde(default)]
    pub done: f64,
    #[serde(default)]
    pub total: f64,
    #[serde(default)]
    pub fraction: f64,
    #[serde(default)]
    pub message: Option<String>,
    #[serde(default)]
    pub stage: Option<String>,
}

/// One point of a job's loss history (`Job::losses`).
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct LossPoint {
    pub epoch: f64,
    pub train_loss: f64,
    #[serde(default)]
    pub val_loss: Option<f64>,
}

/// A job's progress, read from its open JSON object (missing parts are zero).
pub fn progress(job: &Job) -> Progress {
    serde_json::from_value(job.progress.clone()).unwrap_or_default()
}

/// A job's loss history (points that do not parse are skipped).
pub fn losses(job: &Job) -> Vec<LossPoint> {
    job.losses
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|p| serde_json::from_value(p.clone()).ok())
                .collect()
        })
        .unwrap_or_default()
}

/// The error body of every 4xx/5xx answer.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct ApiError {
    pub error: ApiErrorBody,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct ApiErrorBody {
    pub kind: String,
    pub message: String,
}

/// Words for a failed request: the server's message if the body is an API error,
/// else the status and body text.
pub fn error_words(status: u16, body: &str) -> String {
    match serde_json::from_str::<ApiError>(body) {
        Ok(e) => format!("{} ({}): {}", e.error.kind, status, e.error.message),
        Err(_) if body.trim().is_empty() => format!("HTTP {status}"),
        Err(_) => format!(
            "HTTP {status}: {}",
            body.chars().take(200).collect::<String>()
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_words_use_the_api_message() {
        let body = r#"{"error":{"kind":"invalid_input","message":"r = 9 m is out of range"}}"#;
        assert_eq!(
            error_words(400, body),
            "invalid_input (400): r = 9 m is out of range"
        );
        assert_eq!(error_words(502, ""), "HTTP 502");
        assert!(error_words(500, "oops").contains("oops"));
    }

    #[test]
    fn job_progress_and_losses_read_from_their_objects() {
        let job: Job = serde_json::from_str(
            r#"{"id":3,"kind":"plan","params":{},"status":"running",
                "progress":{"stage":"plan","done":5,"total":20,"fraction":0.25},
                "losses":[{"stage":"ae","epoch":1,"train_loss":0.5,"val_loss":0.6},{"epoch":"bad"}],
                "error":null,"result":null,"created_at":"t","started_at":null,"finished_at":null}"#,
        )
        .unwrap();
        assert_eq!(job.status, JobStatus::Running);
        let p = progress(&job);
        assert_eq!((p.done, p.total, p.fraction), (5.0, 20.0, 0.25));
        assert_eq!(p.stage.as_deref(), Some("plan"));
        let l = losses(&job);
        assert_eq!(l.len(), 1, "the malformed point is skipped");
        assert_eq!(l[0].val_loss, Some(0.6));
        assert_eq!(progress(&Job::default()), Progress::default());
    }
}
