//! The project's storage: one SQLite database file `dammp.sqlite` in the data
//! directory. Datasets of planned throws, models and their loss curves, trial sets, the
//! server's single throws and jobs live here.
//!
//! Writes go in batched transactions in WAL mode, so a crash loses at most the batch in
//! flight and never leaves a half-written row.

mod dataset_pages;
mod datasets;
mod jobs;
mod models;
mod projections;
mod schema;
mod throw_trials;
mod trials;

pub use dataset_pages::ThrowSummary;

/// Whether `name` may name a dataset, model or trial set (model names become directory
/// names): 1-64 of [A-Za-z0-9_.-], not starting with a dot.
pub fn is_valid_name(name: &str) -> bool {
    !name.is_empty()
        && name.len() <= 64
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "_.-".contains(c))
}
pub use datasets::{DatasetInfo, DatasetSummary, StoredThrow};
pub use jobs::{JobRecord, JobStatus};
pub use models::{EpochRow, FlowRecord, ModelRecord};
pub use throw_trials::{NewThrowTrial, ThrowTrialFilter, ThrowTrialRecord};
pub use trials::{StoredTrial, TrialSetInfo};

use std::path::{Path, PathBuf};

use rusqlite::Connection;

/// Name of the database file inside the data directory.
pub const DB_FILE: &str = "dammp.sqlite";

/// Errors of the store.
#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    #[error("cannot create data directory {path}: {source}")]
    CreateDir {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("database: {0}")]
    Sql(#[from] rusqlite::Error),
    #[error("no dataset named `{0}`")]
    UnknownDataset(String),
    #[error("`{name}` exists with different settings: {reason}")]
    SettingsMismatch { name: String, reason: String },
    #[error("dataset `{name}` has no throw with index {index}")]
    UnknownThrow { name: String, index: usize },
    #[error("stored data is corrupt: {0}")]
    Corrupt(String),
}

/// An open database.
pub struct Store {
    conn: Connection,
    path: PathBuf,
}

impl Store {
    /// Opens (creating if needed) the database in `data_dir`.
    pub fn open(data_dir: &Path) -> Result<Self, StoreError> {
        std::fs::create_dir_all(data_dir).map_err(|source| StoreError::CreateDir {
            path: data_dir.to_path_buf(),
            source,
        })?;
        let path = data_dir.join(DB_FILE);
        let conn = Connection::open(&path)?;
        conn.busy_timeout(std::time::Duration::from_secs(10))?;
        conn.execute_batch(
            "PRAGMA journal_mode = WAL; PRAGMA synchronous = NORMAL; PRAGMA foreign_keys = ON;",
        )?;
        schema::migrate(&conn)?;
        Ok(Self { conn, path })
    }

    /// Path of the database file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    pub(crate) fn conn(&self) -> &Connection {
        &self.conn
    }

    pub(crate) fn conn_mut(&mut self) -> &mut Connection {
        &mut self.conn
    }
}

/// Refuses to resume a stored record (dataset, trial set) under settings other than
/// the ones it was created with.
pub(crate) fn check_same_settings(
    name: &str,
    stored: &serde_json::Value,
    requested: &serde_json::Value,
) -> Result<(), StoreError> {
    if stored == requested {
        return Ok(());
    }
    Err(StoreError::SettingsMismatch {
        name: name.to_string(),
        reason: format!("stored {stored} vs requested {requested}"),
    })
}

/// Encodes floats as little-endian bytes (compact and exact).
pub(crate) fn encode_f64s(values: &[f64]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

/// Decodes what [`encode_f64s`] wrote.
pub(crate) fn decode_f64s(bytes: &[u8]) -> Result<Vec<f64>, StoreError> {
    if !bytes.len().is_multiple_of(8) {
        return Err(StoreError::Corrupt(format!(
            "float blob of {} bytes",
            bytes.len()
        )));
    }
    Ok(bytes
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
        .collect())
}
