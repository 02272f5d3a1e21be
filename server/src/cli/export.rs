//! `dammp export-trajectory`: one stored throw as a `dammp.joint_trajectory.v1` file for
//! another controller (a lab's real A1, an independent simulator).

use dammp_store::DataHome;
use std::path::PathBuf;

use clap::Args;
use serde_json::json;

use super::output::{AppError, Report};
use dammp_app::ErrorKind;
use dammp_core::config::Setup;
use dammp_core::motion::request_from_vector;
use dammp_core::simulation::{export_document, validate_document, ReleaseState, ThrowRequest};
use dammp_store::StoredThrow;

#[derive(Debug, Args)]
pub struct ExportArgs {
    #[arg(long)]
    pub dataset: String,
    /// Index of the throw in the dataset.
    #[arg(long)]
    pub index: usize,
    /// Output file (standard output when absent).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

fn stored_request(
    setup: &Setup,
    throw: &StoredThrow,
) -> Result<(ThrowRequest, ReleaseState), AppError> {
    request_from_vector(setup, &throw.params, throw.target)
        .map_err(|e| AppError::new(ErrorKind::Storage, format!("stored parameters: {e}")))
}

pub fn run(data: &DataHome, args: ExportArgs) -> Result<Report, AppError> {
    let setup = Setup::load_default()?;
    let store = dammp_store::open(data)?;
    let throw = store.throw(&args.dataset, args.index)?;
    let (request, release) = stored_request(&setup, &throw)?;
    let exported = export_document(&setup.robot, &setup.scene, &request, &release);
    validate_document(&exported, &setup.robot, &setup.scene).map_err(|e| {
        AppError::new(
            ErrorKind::UnsafeTrajectory,
            format!("stored throw fails the checks: {e}"),
        )
    })?;
    let text = exported.to_json_pretty();
    match args.out {
        Some(path) => {
            std::fs::write(&path, &text).map_err(|e| {
                AppError::new(
                    ErrorKind::Io,
                    format!("cannot write {}: {e}", path.display()),
                )
            })?;
            Ok(Report {
                json: json!({"written": path, "steps": request.trajectory.len(), "release_step": request.release_step}),
                text: format!(
                    "wrote {} ({} steps, release at step {})",
                    path.display(),
                    request.trajectory.len(),
                    request.release_step
                ),
            })
        }
        // The file itself is the output, with or without --json.
        None => Ok(Report {
            json: serde_json::from_str(&text).expect("exported JSON parses"),
            text,
        }),
    }
}
