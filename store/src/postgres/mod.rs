//! The store in a PostgreSQL database ([`PgStore`]): the same records and the same
//! answers as the SQLite file, for a data directory that several processes and hosts
//! share. Each concept's trait is implemented in its own file, beside the SQLite one's
//! counterpart; the schema, with its migrations, in `schema.rs`.
//!
//! Rows are keyed as in the SQLite store (dataset and index, trial set and index,
//! model, stage and epoch), and a row written again is kept where the SQLite store
//! keeps it (throws, trials) and replaced where it replaces it (epochs, gaps,
//! projections), so processes writing at once never lose a row or store one twice.
//! Every batch is one transaction.

mod dataset_pages;
mod datasets;
mod jobs;
mod models;
mod projections;
mod schema;
mod throw_trials;
mod trials;

pub use schema::SCHEMA_VERSION;

use std::sync::{Mutex, MutexGuard, PoisonError};
use std::time::Duration;

use ::postgres::{Client, Config, NoTls};

use crate::{without_password, Storage, StorageFault, StoreError};

/// How long a connection attempt waits for the server when the URL does not say.
const CONNECT_TIMEOUT: Duration = Duration::from_secs(10);

/// How long a statement waits for another session's lock before failing as busy (the
/// SQLite store's busy timeout), when the server's or URL's setting does not say.
const LOCK_TIMEOUT: &str = "10s";

/// A PostgreSQL database holding the workbench's records: the [`Storage`] of a data
/// directory whose store is a `postgres://` URL.
///
/// The connection sits behind a mutex so that the traits' `&self` writes can use it
/// and the handle can move between threads; one handle runs one statement at a time,
/// and concurrent work takes one handle each (a [`StorePool`](crate::StorePool)).
pub struct PgStore {
    /// `None` only while the handle is dropped (see `Drop`).
    client: Option<Mutex<Client>>,
    url: String,
    read_only: bool,
}

impl PgStore {
    /// Connects to the database at `url` (`postgres://user:password@host:port/db`, or
    /// libpq's `key=value` form) and brings its schema up to date. Without TLS; a
    /// connection attempt gives up after 10 s unless the URL sets `connect_timeout`.
    pub fn connect(url: &str) -> Result<Self, StoreError> {
        blocking(|| Self::connect_here(url))
    }

    fn connect_here(url: &str) -> Result<Self, StoreError> {
        let mut config: Config = url.parse()?;
        if config.get_connect_timeout().is_none() {
            config.connect_timeout(CONNECT_TIMEOUT);
        }
        if config.get_application_name().is_none() {
            config.application_name("dammp");
        }
        let mut client = config.connect(NoTls)?;
        let lock_timeout: String = client
            .query_one("SELECT current_setting('lock_timeout')", &[])?
            .try_get(0)?;
        if lock_timeout == "0" {
            client.batch_execute(&format!("SET lock_timeout = '{LOCK_TIMEOUT}'"))?;
        }
        schema::migrate(&mut client)?;
        let read_only: String = client
            .query_one("SELECT current_setting('transaction_read_only')", &[])?
            .try_get(0)?;
        Ok(Self {
            client: Some(Mutex::new(client)),
            url: url.to_string(),
            read_only: read_only == "on",
        })
    }

    /// The connection, for one method's statements. A handle whose previous user
    /// panicked is still usable: its transaction was rolled back when it unwound
    /// (and [`Storage::reusable`] says not to pool it again).
    pub(crate) fn db(&self) -> MutexGuard<'_, Client> {
        self.client
            .as_ref()
            .expect("open until dropped")
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
    }

    /// The connection, for the batched writes that hold the handle exclusively.
    pub(crate) fn db_mut(&mut self) -> &mut Client {
        self.client
            .as_mut()
            .expect("open until dropped")
            .get_mut()
            .unwrap_or_else(PoisonError::into_inner)
    }
}

impl Storage for PgStore {
    /// Whether the session can only read: the server is a standby or the role's
    /// transactions default to read-only (writes then fail with
    /// [`StorageFault::ReadOnly`]).
    fn read_only(&self) -> bool {
        self.read_only
    }

    /// A round trip to the server and a check that the schema is the one this build
    /// knows (the server keeps its own pages consistent; there is no file to scan).
    fn quick_check(&self) -> Result<(), StoreError> {
        blocking(|| {
            let mut db = self.db();
            let one: i32 = db.query_one("SELECT 1", &[])?.try_get(0)?;
            if one != 1 {
                return Err(StoreError::Corrupt(format!("SELECT 1 answered {one}")));
            }
            let version = schema::version(&mut db)?;
            if version != SCHEMA_VERSION {
                return Err(StoreError::Corrupt(format!(
                    "the database has schema version {version}, this build needs {SCHEMA_VERSION}"
                )));
            }
            Ok(())
        })
    }

    /// The URL without its password.
    fn location(&self) -> String {
        without_password(&self.url)
    }

    /// False once a user of the handle panicked (it may have been mid-write) or the
    /// connection to the server is gone.
    fn reusable(&self) -> bool {
        blocking(|| !self.client.as_ref().is_none_or(Mutex::is_poisoned) && !self.db().is_closed())
    }
}

impl Drop for PgStore {
    /// Closing the connection talks to the server too: off the runtime, as every call.
    fn drop(&mut self) {
        if let Some(client) = self.client.take() {
            blocking(move || drop(client));
        }
    }
}

/// Runs a call of the blocking client from any thread. The client drives its connection
/// on a runtime of its own, which may not start on a thread inside another tokio
/// runtime (the server's request handlers, its job runner, its start and stop): there
/// the call first leaves that runtime's context (`block_in_place`, which lets the
/// runtime's other tasks go on on other threads); anywhere else it runs as it is.
pub(crate) fn blocking<R>(call: impl FnOnce() -> R) -> R {
    use tokio::runtime::{Handle, RuntimeFlavor};
    match Handle::try_current().map(|h| h.runtime_flavor()) {
        Ok(RuntimeFlavor::MultiThread) => tokio::task::block_in_place(call),
        _ => call(),
    }
}

/// Counts and offsets as PostgreSQL's BIGINT: one beyond its range means "all", as the
/// SQLite store reads `usize::MAX` as no limit.
pub(crate) fn big(n: usize) -> i64 {
    i64::try_from(n).unwrap_or(i64::MAX)
}

/// A stored JSON text read back as a value (text that is no JSON is a damaged row).
pub(crate) fn parse_json(text: &str) -> Result<serde_json::Value, StoreError> {
    serde_json::from_str(text).map_err(|e| StoreError::Corrupt(e.to_string()))
}

/// The storage fault behind a PostgreSQL error, by its SQLSTATE:
///
/// - `53100` disk full: [`StorageFault::Full`];
/// - `40001` serialization failure, `40P01` deadlock, `55P03` lock not available
///   (the lock timeout ran out), `53300` too many connections, `57P03` the server is
///   starting or stopping: [`StorageFault::Busy`] (nothing was stored, try again);
/// - `25006` read-only transaction (a standby, or a read-only role):
///   [`StorageFault::ReadOnly`];
/// - `XX001` data corrupted, `XX002` index corrupted: [`StorageFault::Damaged`].
///
/// An error of the connection itself (refused, reset, timed out, closed) is
/// [`StorageFault::Busy`] as well: the server cannot be reached now and nothing was
/// stored. Other errors (a refused duplicate, a missing row's key) are no fault.
pub(crate) fn fault(e: &::postgres::Error) -> Option<StorageFault> {
    if let Some(code) = e.code() {
        return match code.code() {
            "53100" => Some(StorageFault::Full),
            "40001" | "40P01" | "55P03" | "53300" | "57P03" => Some(StorageFault::Busy),
            "25006" => Some(StorageFault::ReadOnly),
            "XX001" | "XX002" => Some(StorageFault::Damaged),
            _ => None,
        };
    }
    if e.is_closed() {
        return Some(StorageFault::Busy);
    }
    let io = std::error::Error::source(e).and_then(|s| s.downcast_ref::<std::io::Error>());
    match io.map(std::io::Error::kind) {
        Some(
            std::io::ErrorKind::ConnectionRefused
            | std::io::ErrorKind::ConnectionReset
            | std::io::ErrorKind::ConnectionAborted
            | std::io::ErrorKind::NotConnected
            | std::io::ErrorKind::BrokenPipe
            | std::io::ErrorKind::TimedOut
            | std::io::ErrorKind::UnexpectedEof,
        ) => Some(StorageFault::Busy),
        _ => None,
    }
}

/// A PostgreSQL error as a person reads it: the server's message with its detail and
/// hint, or what went wrong with the connection and why.
pub(crate) fn describe(e: &::postgres::Error) -> String {
    if let Some(db) = e.as_db_error() {
        return format!("{db} (SQLSTATE {})", db.code().code());
    }
    let mut text = e.to_string();
    let mut source = std::error::Error::source(e);
    while let Some(s) = source {
        let part = s.to_string();
        if !text.contains(&part) {
            text.push_str(": ");
            text.push_str(&part);
        }
        source = s.source();
    }
    text
}
