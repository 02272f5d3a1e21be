//! The one error type of the layers above the domain: a kind every caller matches
//! exhaustively (the command line's exit codes and JSON errors, the HTTP API's status
//! codes) and a message.

use dammp_store::{fault_kind, StorageFault, StoreError};

/// What went wrong, in words a script can match.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// The request itself is wrong (a value out of range, an unknown name).
    InvalidInput,
    /// A named thing does not exist.
    NotFound,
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
            ErrorKind::Unsafe => "unsafe",
            ErrorKind::UnsafeTrajectory => "unsafe_trajectory",
            ErrorKind::Planning => "planning",
            ErrorKind::NoSolution => "no_solution",
            ErrorKind::Execution => "execution",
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
}

impl AppError {
    pub fn new(kind: ErrorKind, message: impl Into<String>) -> Self {
        Self {
            kind,
            message: message.into(),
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

impl std::error::Error for AppError {}

impl From<dammp_core::config::ConfigError> for AppError {
    fn from(e: dammp_core::config::ConfigError) -> Self {
        Self::new(ErrorKind::Config, e.to_string())
    }
}

impl From<StoreError> for AppError {
    /// Storage faults keep their kind; an unknown dataset or throw is not found;
    /// settings that differ from a stored run's are the caller's mistake; anything else
    /// is the database's.
    fn from(e: StoreError) -> Self {
        if let Some(fault) = e.fault() {
            return Self::new(ErrorKind::Fault(fault), e.to_string());
        }
        match e {
            StoreError::UnknownDataset(_) | StoreError::UnknownThrow { .. } => {
                Self::new(ErrorKind::NotFound, e.to_string())
            }
            StoreError::SettingsMismatch { .. } => Self::invalid(e.to_string()),
            _ => Self::new(ErrorKind::Store, e.to_string()),
        }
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
}
