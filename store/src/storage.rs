//! The storage interface: what the application and the server ask of a store, with
//! no SQL in sight. Each concept has its trait (datasets, pages of a dataset, trial
//! sets, models, latent projections, jobs, single throws); [`Storage`] is all of them
//! together with the health checks a server needs. [`Store`], the embedded SQLite file
//! of the data directory, implements every one; [`PgStore`], a PostgreSQL database,
//! implements them again. [`open`] picks the one a [`DataHome`] names, and
//! [`StorePool`](crate::StorePool) pools either.

use crate::postgres::PgStore;
use crate::{DataHome, Store, StoreAddress, StoreError};

pub use crate::dataset_pages::DatasetPageStore;
pub use crate::datasets::DatasetStore;
pub use crate::jobs::JobStore;
pub use crate::models::ModelStore;
pub use crate::projections::ProjectionStore;
pub use crate::throw_trials::ThrowTrialStore;
pub use crate::trials::TrialSetStore;

/// A whole store: every concept's records and the checks on the store itself.
pub trait Storage:
    DatasetStore
    + DatasetPageStore
    + TrialSetStore
    + ModelStore
    + ProjectionStore
    + JobStore
    + ThrowTrialStore
    + Send
{
    /// Whether this handle can only read (every write fails with
    /// [`StorageFault::ReadOnly`](crate::StorageFault::ReadOnly)).
    fn read_only(&self) -> bool;

    /// A full integrity check: a damaged page or index is an error naming what is
    /// wrong.
    fn quick_check(&self) -> Result<(), StoreError>;

    /// Where the records live, for messages (a file path, a server address).
    fn location(&self) -> String;

    /// Whether the handle may be reused for another request: it holds no unfinished
    /// transaction (a panic in the middle of a write).
    fn reusable(&self) -> bool;
}

impl Storage for Store {
    fn read_only(&self) -> bool {
        self.read_only
    }

    fn quick_check(&self) -> Result<(), StoreError> {
        self.integrity_check()
    }

    fn location(&self) -> String {
        self.path.display().to_string()
    }

    fn reusable(&self) -> bool {
        self.conn().is_autocommit()
    }
}

/// Opens the store of `at`: a data directory (its own SQLite file, created and migrated
/// if needed, [`Store::open`]) or a [`DataHome`] whose records may live in another
/// SQLite file or in a PostgreSQL database ([`PgStore::connect`]).
pub fn open(at: impl Into<DataHome>) -> Result<Box<dyn Storage>, StoreError> {
    let home: DataHome = at.into();
    Ok(match home.store() {
        StoreAddress::Sqlite(path) => Box::new(Store::open_file(path)?),
        StoreAddress::Postgres(url) => Box::new(PgStore::connect(url)?),
    })
}

/// Every storage trait, for `use dammp_store::prelude::*` where records are read or
/// written through a [`Storage`].
pub mod prelude {
    pub use super::{
        DatasetPageStore, DatasetStore, JobStore, ModelStore, ProjectionStore, Storage,
        ThrowTrialStore, TrialSetStore,
    };
}

#[cfg(test)]
mod tests {
    use super::prelude::*;
    use super::*;
    use crate::DB_FILE;

    #[test]
    fn a_data_directory_opens_as_a_storage_that_reads_what_it_wrote() {
        let dir = tempfile::tempdir().unwrap();
        let mut store: Box<dyn Storage> = open(dir.path()).unwrap();
        assert!(!store.read_only());
        assert!(store.location().ends_with(DB_FILE), "{}", store.location());
        store
            .create_or_resume_dataset("d", &serde_json::json!({"n": 3}), 3)
            .unwrap();
        assert_eq!(store.dataset("d").unwrap().target_count, 3);
        assert!(store.model("m").unwrap().is_none());
        assert!(store.jobs(10).unwrap().is_empty());
        store.quick_check().unwrap();
        assert!(store.reusable());
        // A second handle on the same directory sees the first one's rows.
        let again = open(dir.path()).unwrap();
        assert_eq!(again.datasets().unwrap().len(), 1);
    }

    #[test]
    fn a_path_that_is_not_a_directory_is_the_stores_error() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("file");
        std::fs::write(&file, b"x").unwrap();
        assert!(matches!(open(&file), Err(StoreError::CreateDir { .. })));
    }
}
