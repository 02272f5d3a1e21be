//! The workbench REST API as the page reads it: the response bodies are the shared
//! crate's [`dammp_shared::api`] types (the same the server serializes and documents),
//! plus the page's words for durations and times and its reading of job results.

use serde::Deserialize;

pub use dammp_shared::api::{
    DatasetInfo, DatasetList, DatasetThrow, Job, JobList, JobProgress, JobStatus, Latents,
    LossPoint, ModelList, ModelSummary, ReportList, RobotDescription, Samples, ThrowPage,
    ThrowRequest, Trajectory, Trial, TrialPage, TrialSummary,
};

/// Short words for a duration in seconds ("42 s", "3 min 5 s", "1 h 2 min").
pub fn duration_text(s: f64) -> String {
    let s = s.max(0.0).round() as u64;
    match s {
        0..=59 => format!("{s} s"),
        60..=3599 => format!("{} min {} s", s / 60, s % 60),
        _ => format!("{} h {} min", s / 3600, s % 3600 / 60),
    }
}

/// The clock time (`HH:MM:SS`) of an RFC 3339 timestamp, for narrow tables (the whole
/// text when it has no time part).
pub fn clock_time(stamp: &str) -> &str {
    match stamp.split_once('T') {
        Some((_, t)) => t.get(..8).unwrap_or(t),
        None => stamp,
    }
}

/// What an adapt job's result says (`dammp adapt`'s answer, the job's one stage).
pub use dammp_shared::outputs::Adapted;
use dammp_shared::outputs::StageOutput;

/// One line on an adapt job that ended: what it added and skipped (grouped by
/// reason), or why it failed.
pub fn adapt_summary(job: &Job) -> String {
    if job.status.as_str() != "done" {
        return format!(
            "job #{} {}: {}",
            job.id,
            job.status.as_str(),
            job.error.as_deref().unwrap_or("no reason given")
        );
    }
    let a: Adapted = job
        .result
        .iter()
        .flatten()
        .find_map(|s| match s {
            StageOutput::Adapt(a) => Some(a.clone()),
            _ => None,
        })
        .unwrap_or_default();
    let mut reasons: Vec<(String, usize)> = Vec::new();
    for s in &a.skipped {
        match reasons.iter_mut().find(|(r, _)| *r == s.reason) {
            Some((_, n)) => *n += 1,
            None => reasons.push((s.reason.clone(), 1)),
        }
    }
    let mut text = format!(
        "job #{}: {} added {} throws, {} trials in {} ({} fine-tuning epochs)",
        job.id, a.model, a.added, a.trials, a.trial_set, a.epochs_run
    );
    for (reason, n) in reasons {
        text.push_str(&format!("; {n} skipped: {reason}"));
    }
    text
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

/// A Slurm job's tasks as a row of chips, one per task, coloured by state (the
/// `title` names the task and its state); empty for a job that runs locally.
pub fn slurm_tasks_html(array: Option<&dammp_shared::events::SlurmArray>) -> String {
    let Some(a) = array else {
        return String::new();
    };
    let chips: String = (0..a.tasks)
        .map(|k| {
            let state = a
                .states
                .iter()
                .find(|t| t.task == k)
                .map_or("unlisted", |t| t.state.as_str());
            let class = match state {
                "RUNNING" | "COMPLETING" => "running",
                "PENDING" | "REQUEUED" | "CONFIGURING" => "pending",
                "COMPLETED" => "completed",
                "unlisted" => "unlisted",
                _ => "failed",
            };
            format!(
                "<span class=\"task {class}\" title=\"task {k}: {}\">{k}</span>",
                crate::markdown::escape(state)
            )
        })
        .collect();
    let arrays = if a.job_ids.len() > 1 {
        format!(
            " (after {})",
            crate::markdown::escape(&a.job_ids[..a.job_ids.len() - 1].join(", "))
        )
    } else {
        String::new()
    };
    format!(
        "<div class=\"slurm-tasks\">Slurm job {}{arrays}: {chips}</div>",
        crate::markdown::escape(&a.job_id)
    )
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
    fn an_adapt_job_is_summed_up_with_its_skips_grouped() {
        let job: Job = serde_json::from_value(serde_json::json!({
            "id": 7, "kind": "adapt", "params": {"model": "m", "throws": [4, 5, 9]}, "status": "done",
            "result": [{"stage": "adapt", "result": {
                "model": "m", "trial_set": "m.adapted", "added": 3, "trials": 63,
                "epochs_run": 1500, "status": "ready", "seconds": 12.5,
                "landing_model": null, "landing_range_m": [1.5, 2.0],
                "skipped": [
                    {"source": "throw 4", "reason": "the flow has it already"},
                    {"source": "throw 5", "reason": "the flow has it already"},
                    {"source": "throw 9", "reason": "it ran on reality, drag on; the flow learned from sim, drag on"}
                ]}}]
        }))
        .unwrap();
        assert_eq!(
            adapt_summary(&job),
            "job #7: m added 3 throws, 63 trials in m.adapted (1500 fine-tuning epochs); \
             2 skipped: the flow has it already; 1 skipped: it ran on reality, drag on; \
             the flow learned from sim, drag on"
        );
        let failed: Job = serde_json::from_value(serde_json::json!({
            "id": 8, "kind": "adapt", "params": {"model": "m", "throws": [3]},
            "status": "failed", "error": "no throw with id 3"
        }))
        .unwrap();
        assert_eq!(adapt_summary(&failed), "job #8 failed: no throw with id 3");
    }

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
            r#"{"id":3,"kind":"plan","params":{"dataset":"d","n":20},"status":"running",
                "progress":{"stage":"plan","done":5,"total":20,"fraction":0.25},
                "losses":[{"stage":"ae","epoch":1,"train_loss":0.5,"val_loss":0.6}],
                "error":null,"result":null,"created_at":"t","started_at":null,"finished_at":null}"#,
        )
        .unwrap();
        assert_eq!(job.status, JobStatus::Running);
        let p = &job.progress;
        assert_eq!((p.done, p.total, p.fraction), (5, Some(20), 0.25));
        assert_eq!(p.stage.as_deref(), Some("plan"));
        assert_eq!(job.losses.len(), 1);
        assert_eq!(job.losses[0].val_loss, Some(0.6));
        assert_eq!(job.spec.kind(), "plan");
        let bare: Job =
            serde_json::from_str(r#"{"id":4,"kind":"plan","params":{"dataset":"d","n":1}}"#)
                .unwrap();
        assert_eq!(bare.progress, JobProgress::default());
    }

    #[test]
    fn a_slurm_jobs_tasks_show_as_chips_by_state() {
        use dammp_shared::events::{SlurmArray, SlurmTask};
        assert_eq!(slurm_tasks_html(None), "");
        let a = SlurmArray {
            job_id: "42".into(),
            job_ids: vec!["41".into(), "42".into()],
            tasks: 3,
            states: vec![
                SlurmTask {
                    task: 0,
                    state: "COMPLETED".into(),
                },
                SlurmTask {
                    task: 2,
                    state: "NODE_FAIL".into(),
                },
            ],
        };
        let html = slurm_tasks_html(Some(&a));
        assert!(html.contains("Slurm job 42 (after 41)"), "{html}");
        assert!(
            html.contains("class=\"task completed\" title=\"task 0: COMPLETED\">0<"),
            "{html}"
        );
        assert!(
            html.contains("class=\"task unlisted\" title=\"task 1: unlisted\">1<"),
            "{html}"
        );
        assert!(
            html.contains("class=\"task failed\" title=\"task 2: NODE_FAIL\">2<"),
            "{html}"
        );
    }

    #[test]
    fn eta_follows_the_rate_since_first_seen() {
        let p = JobProgress {
            fraction: 0.5,
            ..Default::default()
        };
        // 0.25 -> 0.5 in 10 s: 0.5 left takes 20 s.
        assert!((p.eta_s((0.0, 0.25), 10.0).unwrap() - 20.0).abs() < 1e-9);
        assert_eq!(p.eta_s((0.0, 0.5), 10.0), None, "no progress since");
        let done = JobProgress {
            fraction: 1.0,
            ..Default::default()
        };
        assert_eq!(done.eta_s((0.0, 0.0), 5.0), None);
        assert_eq!(duration_text(42.4), "42 s");
        assert_eq!(duration_text(185.0), "3 min 5 s");
        assert_eq!(duration_text(3720.0), "1 h 2 min");
    }

    #[test]
    fn clock_time_cuts_the_date_and_fraction() {
        assert_eq!(clock_time("2026-12-19T19:00:21.412Z"), "19:00:21");
        assert_eq!(clock_time("2026-12-19T19:00Z"), "19:00Z");
        assert_eq!(clock_time("yesterday"), "yesterday");
    }
}
