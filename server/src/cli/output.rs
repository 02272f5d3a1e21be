//! How commands report: one JSON object on stdout with `--json`, human text otherwise,
//! errors as `{"error": {"kind": .., "message": ..}}` with a non-zero exit code.

use serde_json::{json, Value};

/// A command's failure, with a machine-readable kind.
#[derive(Debug)]
pub struct CliError {
    pub kind: &'static str,
    pub message: String,
}

impl CliError {
    pub fn new(kind: &'static str, message: impl Into<String>) -> Self {
        Self {
            kind,
            message: message.into(),
        }
    }

    pub fn invalid(message: impl Into<String>) -> Self {
        Self::new("invalid_input", message)
    }
}

impl From<crate::config::ConfigError> for CliError {
    fn from(e: crate::config::ConfigError) -> Self {
        Self::new("config", e.to_string())
    }
}

/// What a command produced: the JSON object and its human rendering.
pub struct Report {
    pub json: Value,
    pub text: String,
}

/// Writes one line to standard output. A reader that went away (`dammp ... | head`)
/// is not an error of the command: the line is dropped.
pub fn print_line(line: impl std::fmt::Display) {
    use std::io::Write;
    let _ = writeln!(std::io::stdout().lock(), "{line}");
}

/// Prints a result or an error and returns the exit code.
pub fn emit(result: Result<Report, CliError>, as_json: bool) -> i32 {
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
            if as_json {
                print_line(json!({"error": {"kind": e.kind, "message": e.message}}));
            } else {
                eprintln!("error ({}): {}", e.kind, e.message);
            }
            match e.kind {
                "invalid_input" => 2,
                _ => 1,
            }
        }
    }
}

/// Parses `--seeds`: comma-separated integers.
pub fn parse_seeds(text: &str) -> Result<Vec<u64>, CliError> {
    text.split(',')
        .map(|s| s.trim().parse::<u64>())
        .collect::<Result<_, _>>()
        .map_err(|e| CliError::invalid(format!("--seeds: {e} in `{text}`")))
}

/// Parses a comma-separated list of exactly `n` finite numbers.
pub fn parse_list(text: &str, n: usize, what: &str) -> Result<Vec<f64>, CliError> {
    let values: Result<Vec<f64>, _> = text.split(',').map(|s| s.trim().parse::<f64>()).collect();
    let values = values.map_err(|e| CliError::invalid(format!("{what}: {e} in `{text}`")))?;
    if values.len() != n {
        return Err(CliError::invalid(format!(
            "{what}: expected {n} comma-separated numbers, got {}",
            values.len()
        )));
    }
    if values.iter().any(|v| !v.is_finite()) {
        return Err(CliError::invalid(format!("{what}: numbers must be finite")));
    }
    Ok(values)
}
