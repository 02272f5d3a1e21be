//! How commands report: one JSON object on stdout with `--json`, human text otherwise,
//! errors as `{"error": {"kind": .., "message": ..}}` with a non-zero exit code.

use serde_json::{json, Value};

pub use dammp_app::{AppError, ErrorKind};

/// What a command produced: the JSON object and its human rendering.
pub struct Report {
    pub json: Value,
    pub text: String,
}

pub use dammp_app::write_line as print_line;

/// Prints a result or an error and returns the exit code.
pub fn emit(result: Result<Report, AppError>, as_json: bool) -> i32 {
    match result {
        Ok(report) => {
            if as_json {
                print_line(&report.json);
            } else {
                print_line(report.text.trim_end());
            }
            0
        }
        Err(e) => {
            let kind = e.kind.name();
            if as_json {
                print_line(json!({"error": {"kind": kind, "message": e.message}}));
            } else {
                eprintln!("error ({kind}): {}", e.message);
            }
            exit_code(e.kind)
        }
    }
}

/// The exit code of a failed command: 2 for a wrong request, 1 for anything else.
pub fn exit_code(kind: ErrorKind) -> i32 {
    match kind {
        ErrorKind::InvalidInput | ErrorKind::Conflict => 2,
        ErrorKind::NotFound
        | ErrorKind::Unsafe
        | ErrorKind::UnsafeTrajectory
        | ErrorKind::Planning
        | ErrorKind::NoSolution
        | ErrorKind::Execution
        | ErrorKind::NotSeen
        | ErrorKind::Learning
        | ErrorKind::Config
        | ErrorKind::Io
        | ErrorKind::Store
        | ErrorKind::Storage
        | ErrorKind::Fault(_)
        | ErrorKind::ModelDamaged
        | ErrorKind::Unavailable
        | ErrorKind::Jobs
        | ErrorKind::Bench => 1,
    }
}

/// Parses `--seeds`: comma-separated integers.
pub fn parse_seeds(text: &str) -> Result<Vec<u64>, AppError> {
    text.split(',')
        .map(|s| s.trim().parse::<u64>())
        .collect::<Result<_, _>>()
        .map_err(|e| AppError::invalid(format!("--seeds: {e} in `{text}`")))
}

/// Parses a comma-separated list of exactly `n` finite numbers.
pub fn parse_list(text: &str, n: usize, what: &str) -> Result<Vec<f64>, AppError> {
    let values: Result<Vec<f64>, _> = text.split(',').map(|s| s.trim().parse::<f64>()).collect();
    let values = values.map_err(|e| AppError::invalid(format!("{what}: {e} in `{text}`")))?;
    if values.len() != n {
        return Err(AppError::invalid(format!(
            "{what}: expected {n} comma-separated numbers, got {}",
            values.len()
        )));
    }
    if values.iter().any(|v| !v.is_finite()) {
        return Err(AppError::invalid(format!("{what}: numbers must be finite")));
    }
    Ok(values)
}
