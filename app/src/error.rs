//! The one error type of the layers above the domain: a kind every caller matches
//! exhaustively (the command line's exit codes and JSON errors, the HTTP API's status
//! codes), a message, and the error it came from (kept as its `source`, so a log or a
//! caller can follow the chain; answers show the message only).

use dammp_store::{fault_kind, StorageFault, StoreError};

/// What went wrong, in words a script can match.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// The request itself is wrong (a value out of range, an unknown name).
    InvalidInput,
    /// A named thing does not exist.
    NotFound,
    /// A named thing exists with other settings than the request's (a stored run that
    /// a resume would have to change).
    Conflict,
    /// A generated candidate failed the safety check.
    Unsafe,
    /// A motion failed the safety check before execution.
    UnsafeTrajectory,
    /// The planner found no throw.
    Planning,
    /// No inverse-kinematics or release-state solution.
    NoSolution,
    /// A backend could not execute a motion.
    Execution,
    /// The throw was executed but its landing was not measured: the camera did not
    /// find the ring.
    NotSeen,
    /// Training or sampling failed.
    Learning,
    /// The scene, robot or backend configuration is wrong.
    Config,
    /// Reading or writing a file failed.
    Io,
    /// The database refused an operation (not a storage fault).
    Store,
    /// Stored data could not be decoded.
    Storage,
    /// A storage fault: full, busy, read-only or damaged.
    Fault(StorageFault),
    /// A model's files are missing or damaged.
    ModelDamaged,
    /// What the request needs does not exist yet (no model with a trained flow).
    Unavailable,
    /// The job runner failed.
    Jobs,
    /// A benchmark could not run.
    Bench,
}

impl ErrorKind {
    /// The kind's name in JSON errors (`{"error": {"kind": ...}}`).
    pub fn name(self) -> &'static str {
        match self {
            ErrorKind::InvalidInput => "invalid_input",
            ErrorKind::NotFound => "not_found",
            ErrorKind::Conflict => "conflict",
            ErrorKind::Unsafe => "unsafe",
            ErrorKind::UnsafeTrajectory => "unsafe_trajectory",
            ErrorKind::Planning => "planning",
            ErrorKind::NoSolution => "no_solution",
            ErrorKind::Execution => "execution",
            ErrorKind::NotSeen => "not_seen",
            ErrorKind::Learning => "learning",
            ErrorKind::Config => "config",
            ErrorKind::Io => "io",
            ErrorKind::Store => "store",
            ErrorKind::Storage => "storage",
            ErrorKind::Fault(f) => fault_kind(f),
            ErrorKind::ModelDamaged => "model_damaged",
            ErrorKind::Unavailable => "unavailable",
            ErrorKind::Jobs => "jobs",
            ErrorKind::Bench => "bench",
        }
    }
}

/// A failure of a command, a request or a job stage.
#[derive(Debug)]
pub struct AppError {
    pub kind: ErrorKind,
    pub message: String,
    /// The error this one was made from, if any.
    pub source: Option<Box<dyn std::error::Error + Send + Sync + 'static>>,
}

impl AppError {
    pub fn new(kind: ErrorKind, message: impl Into<String>) -> Self {
        Self {
            kind,
            message: message.into(),
            source: None,
        }
    }

    /// An error of `kind` made from `source`, whose text is the message.
    pub fn from_source(
        kind: ErrorKind,
        source: impl std::error::Error + Send + Sync + 'static,
    ) -> Self {
        Self {
            kind,
            message: source.to_string(),
            source: Some(Box::new(source)),
        }
    }

    pub fn invalid(message: impl Into<String>) -> Self {
        Self::new(ErrorKind::InvalidInput, message)
    }
}

impl std::fmt::Display for AppError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} ({})", self.message, self.kind.name())
    }
}

impl std::error::Error for AppError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        self.source
            .as_deref()
            .map(|e| e as &(dyn std::error::Error + 'static))
    }
}

impl From<dammp_core::config::ConfigError> for AppError {
    fn from(e: dammp_core::config::ConfigError) -> Self {
        Self::from_source(ErrorKind::Config, e)
    }
}

impl From<StoreError> for AppError {
    /// The one mapping of store errors (the command line and the HTTP API both use
    /// it): storage faults keep their kind; an unknown dataset or throw is not found;
    /// settings that differ from a stored run's are a conflict; a malformed `--store`
    /// address is the request's; anything else is the database's.
    fn from(e: StoreError) -> Self {
        let kind = match (&e, e.fault()) {
            (_, Some(fault)) => ErrorKind::Fault(fault),
            (StoreError::UnknownDataset(_) | StoreError::UnknownThrow { .. }, None) => {
                ErrorKind::NotFound
            }
            (StoreError::SettingsMismatch { .. }, None) => ErrorKind::Conflict,
            (StoreError::BadAddress(_), None) => ErrorKind::InvalidInput,
            _ => ErrorKind::Store,
        };
        Self::from_source(kind, e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_keep_the_names_scripts_match() {
        assert_eq!(ErrorKind::InvalidInput.name(), "invalid_input");
        assert_eq!(ErrorKind::Fault(StorageFault::Full).name(), "storage_full");
        assert_eq!(ErrorKind::UnsafeTrajectory.name(), "unsafe_trajectory");
        let e = AppError::invalid("--n must be positive");
        assert_eq!(e.to_string(), "--n must be positive (invalid_input)");
    }

    #[test]
    fn a_store_error_keeps_its_source_and_maps_to_one_kind() {
        use std::error::Error;
        let e = AppError::from(StoreError::SettingsMismatch {
            name: "d".into(),
            reason: "seed 1 vs 2".into(),
        });
        assert_eq!(e.kind, ErrorKind::Conflict);
        let source = e.source().expect("the store error is kept");
        assert!(source.to_string().contains("seed 1 vs 2"), "{source}");
        let e = AppError::from(StoreError::UnknownDataset("x".into()));
        assert_eq!(e.kind, ErrorKind::NotFound);
        assert!(e.message.starts_with("no dataset named"), "{}", e.message);
        assert!(e.source().is_some());
    }
}
