//! The project's storage: datasets of planned throws, models and their loss curves,
//! trial sets, the server's single throws and jobs. Callers see the [`Storage`]
//! interface ([`storage`]), implemented twice: an SQLite database file, by default
//! `dammp.sqlite` in the data directory ([`Store`]), and a PostgreSQL database that
//! several processes and hosts share ([`PgStore`]). A [`DataHome`] names the data
//! directory and its store; [`open`] opens it.
//!
//! Writes go in batched transactions (WAL mode in SQLite), so a crash loses at most the
//! batch in flight and never leaves a half-written row; rows are keyed by what
//! identifies them, so concurrent writers of one row store it once.

mod dataset_pages;
mod datasets;
mod home;
mod jobs;
mod models;
mod pool;
pub mod postgres;
mod projections;
mod schema;
pub mod storage;
mod throw_trials;
mod trials;

pub use dataset_pages::ThrowSummary;

pub use self::postgres::PgStore;
pub use dammp_shared::vocab::is_valid_name;
pub use datasets::{DatasetInfo, DatasetSummary, StoredThrow};
pub use home::{without_password, DataHome, StoreAddress};
pub use jobs::{JobRecord, JobStatus};
pub use models::{EpochRow, FlowRecord, ModelRecord};
pub use pool::{PooledStore, StorePool};
pub use storage::{open, prelude, Storage};
pub use throw_trials::{NewThrowTrial, ThrowTrialFilter, ThrowTrialRecord};
pub use trials::{StoredTrial, TrialSetInfo};

use std::path::{Path, PathBuf};

use rusqlite::{Connection, OpenFlags};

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
    #[error("bad store address: {0}")]
    BadAddress(String),
    /// An error of a PostgreSQL store: the server's message, or what went wrong with
    /// the connection.
    #[error("database: {}", crate::postgres::describe(.0))]
    Postgres(#[from] ::postgres::Error),
}

/// What kind of storage fault an error is, for callers that answer differently.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StorageFault {
    /// The file system is full.
    Full,
    /// Another process holds the database lock.
    Busy,
    /// The database or its directory cannot be written.
    ReadOnly,
    /// The file is not a database or is damaged.
    Damaged,
}

/// The error kind of a storage fault in the CLI's and the API's error answers.
pub fn fault_kind(fault: StorageFault) -> &'static str {
    match fault {
        StorageFault::Full => "storage_full",
        StorageFault::Busy => "storage_busy",
        StorageFault::ReadOnly => "storage_read_only",
        StorageFault::Damaged => "storage_damaged",
    }
}

impl StoreError {
    /// The storage fault behind this error, if it is one. A PostgreSQL store's error
    /// maps by its SQLSTATE: `53100` (disk full) is [`StorageFault::Full`]; `40001`,
    /// `40P01`, `55P03` (serialization failure, deadlock, lock timeout), `53300` (too
    /// many connections), `57P03` (server starting or stopping) and a connection that
    /// is refused, lost or timed out are [`StorageFault::Busy`]; `25006` (read-only
    /// transaction) is [`StorageFault::ReadOnly`]; `XX001`/`XX002` (corrupted data or
    /// index) are [`StorageFault::Damaged`].
    pub fn fault(&self) -> Option<StorageFault> {
        use rusqlite::ErrorCode as C;
        let StoreError::Sql(rusqlite::Error::SqliteFailure(e, _)) = self else {
            return match self {
                StoreError::CreateDir { source, .. }
                    if source.kind() == std::io::ErrorKind::ReadOnlyFilesystem
                        || source.kind() == std::io::ErrorKind::PermissionDenied =>
                {
                    Some(StorageFault::ReadOnly)
                }
                StoreError::CreateDir { source, .. }
                    if source.kind() == std::io::ErrorKind::StorageFull =>
                {
                    Some(StorageFault::Full)
                }
                StoreError::Postgres(e) => crate::postgres::fault(e),
                StoreError::Corrupt(_) => Some(StorageFault::Damaged),
                _ => None,
            };
        };
        match e.code {
            C::DiskFull => Some(StorageFault::Full),
            C::DatabaseBusy | C::DatabaseLocked => Some(StorageFault::Busy),
            C::ReadOnly => Some(StorageFault::ReadOnly),
            C::NotADatabase | C::DatabaseCorrupt => Some(StorageFault::Damaged),
            _ => None,
        }
    }

    /// Whether the write failed because the database is open read-only.
    pub fn is_read_only(&self) -> bool {
        self.fault() == Some(StorageFault::ReadOnly)
    }
}

/// An open SQLite database: the [`Storage`] of a data directory.
pub struct Store {
    conn: Connection,
    path: PathBuf,
    read_only: bool,
}

/// How long a write waits for another process's lock before failing as busy.
const BUSY_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(10);

/// Whether files can be created in `dir` (a probe file is created and removed).
fn writable(dir: &Path) -> bool {
    let probe = dir.join(format!(".write-probe-{}", std::process::id()));
    match std::fs::File::create(&probe) {
        Ok(_) => {
            let _ = std::fs::remove_file(&probe);
            true
        }
        Err(_) => false,
    }
}

impl Store {
    /// Opens (creating if needed) the database in `data_dir`. When the directory is on
    /// a read-only file system (or not writable by this process) and the database
    /// exists, it opens read-only instead: reads work and every write fails with
    /// SQLite's "readonly" error ([`StoreError::is_read_only`]).
    pub fn open(data_dir: &Path) -> Result<Self, StoreError> {
        Self::open_file(&data_dir.join(DB_FILE))
    }

    /// Opens (creating it and its directory if needed) the database file `path`, read-only
    /// when its directory cannot be written and the file exists (as [`Store::open`]).
    pub fn open_file(path: &Path) -> Result<Self, StoreError> {
        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        if path.is_file() && !writable(dir) {
            return Self::open_file_read_only(path);
        }
        std::fs::create_dir_all(dir).map_err(|source| StoreError::CreateDir {
            path: dir.to_path_buf(),
            source,
        })?;
        let conn = Connection::open(path)?;
        conn.busy_timeout(BUSY_TIMEOUT)?;
        schema::use_wal(&conn, BUSY_TIMEOUT)?;
        conn.execute_batch("PRAGMA synchronous = NORMAL; PRAGMA foreign_keys = ON;")?;
        schema::migrate(&conn)?;
        Ok(Self {
            conn,
            path: path.to_path_buf(),
            read_only: false,
        })
    }

    /// Opens an existing database for reading only (its schema must be current).
    pub fn open_read_only(data_dir: &Path) -> Result<Self, StoreError> {
        Self::open_file_read_only(&data_dir.join(DB_FILE))
    }

    /// Opens an existing database file for reading only (its schema must be current).
    pub fn open_file_read_only(path: &Path) -> Result<Self, StoreError> {
        let conn = Connection::open_with_flags(
            path,
            OpenFlags::SQLITE_OPEN_READ_ONLY | OpenFlags::SQLITE_OPEN_NO_MUTEX,
        )?;
        conn.busy_timeout(BUSY_TIMEOUT)?;
        schema::check_current(&conn)?;
        Ok(Self {
            conn,
            path: path.to_path_buf(),
            read_only: true,
        })
    }

    /// SQLite's `quick_check` over the whole file (a few seconds for a 400 MB
    /// database): a damaged page or index is an error naming what is wrong.
    fn integrity_check(&self) -> Result<(), StoreError> {
        let mut stmt = self.conn.prepare("PRAGMA quick_check")?;
        let rows: Vec<String> = stmt
            .query_map([], |r| r.get::<_, String>(0))?
            .collect::<rusqlite::Result<_>>()?;
        if rows.len() == 1 && rows[0] == "ok" {
            return Ok(());
        }
        let mut shown: Vec<&str> = rows.iter().take(3).map(String::as_str).collect();
        if rows.len() > 3 {
            shown.push("...");
        }
        Err(StoreError::Corrupt(format!(
            "integrity check: {}",
            shown.join("; ")
        )))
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Many processes (here threads) opening one new database at once all succeed: the
    /// switch to WAL, which takes the file's exclusive lock without SQLite's busy
    /// handler, waits its turn instead of failing as "database is locked".
    #[test]
    fn concurrent_first_opens_all_succeed_in_wal_mode() {
        for round in 0..10 {
            let dir = tempfile::tempdir().unwrap();
            let path = dir.path().join(DB_FILE);
            let barrier = std::sync::Arc::new(std::sync::Barrier::new(12));
            let handles: Vec<_> = (0..12)
                .map(|_| {
                    let (path, barrier) = (path.clone(), barrier.clone());
                    std::thread::spawn(move || {
                        barrier.wait();
                        Store::open_file(&path).map(|_| ())
                    })
                })
                .collect();
            for h in handles {
                if let Err(e) = h.join().unwrap() {
                    panic!("round {round}: {e}");
                }
            }
            let conn = Connection::open(&path).unwrap();
            let mode: String = conn
                .query_row("PRAGMA journal_mode", [], |r| r.get(0))
                .unwrap();
            assert_eq!(mode, "wal");
        }
    }
}
