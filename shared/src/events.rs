//! What a long command prints while it runs with `--json`, one event per line: the job
//! runner folds these into a job's progress and loss curve. (The command's last line is
//! its output, [`crate::outputs`].)

use serde::{Deserialize, Serialize};

/// One progress line.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "event", rename_all = "snake_case")]
pub enum ProgressEvent {
    /// Work items done of a total (throws planned, trials collected or evaluated).
    Progress(Advance),
    /// One training epoch finished.
    Epoch(EpochDone),
    /// A new step of a multi-step command starts; its own progress follows.
    Stage { message: String },
    /// The Slurm job array a command submitted or follows, with its tasks' states
    /// (`dammp slurm ... --wait`).
    Slurm(SlurmArray),
}

/// A Slurm job array as its submitter sees it.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct SlurmArray {
    /// Slurm's id of the array being followed (the latest, after a resubmission).
    pub job_id: String,
    /// Every array this work submitted, first to latest (cancelling cancels them all).
    #[serde(default)]
    pub job_ids: Vec<String>,
    /// Tasks of the whole array.
    pub tasks: usize,
    /// The state of each task Slurm lists (`PENDING`, `RUNNING`, `COMPLETED`, ...),
    /// by task index; a task missing here has not been listed yet or was forgotten.
    #[serde(default)]
    pub states: Vec<SlurmTask>,
}

/// One task of a [`SlurmArray`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct SlurmTask {
    pub task: usize,
    pub state: String,
}

impl SlurmTask {
    /// Whether a Slurm job state is one a task leaves by itself (pending, running,
    /// requeued after a node failure, ...), as opposed to an end state.
    pub fn is_active_state(state: &str) -> bool {
        !matches!(
            state,
            "COMPLETED"
                | "FAILED"
                | "CANCELLED"
                | "TIMEOUT"
                | "NODE_FAIL"
                | "PREEMPTED"
                | "OUT_OF_MEMORY"
                | "BOOT_FAIL"
                | "DEADLINE"
        ) && !state.starts_with("CANCELLED")
    }

    pub fn is_active(&self) -> bool {
        Self::is_active_state(&self.state)
    }
}

/// Items done so far.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Advance {
    pub done: usize,
    pub total: Option<usize>,
    /// The trial set being evaluated.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trial_set: Option<String>,
    /// Successes so far (a collection).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub successes: Option<usize>,
    /// Planning speed of this run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub throws_per_s: Option<f64>,
}

/// A training epoch: the stage (`autoencoder`, `flow`, ...), its number among all runs,
/// the budget and the losses.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct EpochDone {
    pub stage: String,
    pub epoch: usize,
    pub max_epochs: usize,
    pub train_loss: f64,
    pub val_loss: Option<f64>,
}

impl ProgressEvent {
    /// Reads a line; `None` for any other line (the command's output, a foreign line).
    pub fn read(line: &serde_json::Value) -> Option<Self> {
        serde_json::from_value(line.clone()).ok()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn events_read_back_and_other_lines_are_none() {
        let e = ProgressEvent::Epoch(EpochDone {
            stage: "flow".into(),
            epoch: 3,
            max_epochs: 10,
            train_loss: 0.5,
            val_loss: None,
        });
        let line = serde_json::to_value(&e).unwrap();
        assert_eq!(line["event"], "epoch");
        assert_eq!(ProgressEvent::read(&line), Some(e));
        let p = serde_json::json!({"event": "progress", "done": 4, "total": 9, "trial_set": "t"});
        assert!(matches!(
            ProgressEvent::read(&p),
            Some(ProgressEvent::Progress(Advance {
                done: 4,
                total: Some(9),
                ..
            }))
        ));
        assert_eq!(
            ProgressEvent::read(&serde_json::json!({"event": "done", "model": "m"})),
            None
        );
        assert_eq!(ProgressEvent::read(&serde_json::json!({"x": 1})), None);
    }
}
