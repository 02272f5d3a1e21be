//! Open stores kept for reuse: a server opens (and migrates) the database once per
//! concurrent request instead of once per request.

use std::ops::{Deref, DerefMut};
use std::sync::{Arc, Mutex};

use crate::{DataHome, Storage, StoreError};

/// Idle connections kept at most; more concurrent requests open more, and the extra
/// ones close when they are handed back.
const MAX_IDLE: usize = 8;

/// A pool of open [`Storage`]s on one data directory's store; clones share it.
#[derive(Clone)]
pub struct StorePool {
    inner: Arc<Inner>,
}

struct Inner {
    home: DataHome,
    idle: Mutex<Vec<Box<dyn Storage>>>,
}

impl StorePool {
    /// A pool on the store of `home` (a data directory, or a [`DataHome`] naming
    /// another store); the first [`StorePool::get`] opens the database.
    pub fn new(home: impl Into<DataHome>) -> Self {
        Self {
            inner: Arc::new(Inner {
                home: home.into(),
                idle: Mutex::new(Vec::new()),
            }),
        }
    }

    /// The data directory and its store.
    pub fn home(&self) -> &DataHome {
        &self.inner.home
    }

    /// An open store: an idle one, or a newly opened one ([`crate::open`]). It returns
    /// to the pool when dropped.
    pub fn get(&self) -> Result<PooledStore, StoreError> {
        let idle = self
            .inner
            .idle
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .pop();
        let store = match idle {
            Some(s) => s,
            None => crate::open(&self.inner.home)?,
        };
        Ok(PooledStore {
            store: Some(store),
            pool: self.clone(),
        })
    }

    /// Connections waiting for reuse.
    #[cfg(test)]
    fn idle(&self) -> usize {
        self.inner
            .idle
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .len()
    }
}

/// A [`Storage`] borrowed from a [`StorePool`].
pub struct PooledStore {
    store: Option<Box<dyn Storage>>,
    pool: StorePool,
}

impl Deref for PooledStore {
    type Target = dyn Storage;
    fn deref(&self) -> &(dyn Storage + 'static) {
        self.store.as_deref().expect("held until drop")
    }
}

impl DerefMut for PooledStore {
    fn deref_mut(&mut self) -> &mut (dyn Storage + 'static) {
        self.store.as_deref_mut().expect("held until drop")
    }
}

impl Drop for PooledStore {
    fn drop(&mut self) {
        let Some(store) = self.store.take() else {
            return;
        };
        // A connection inside a transaction (a panic mid-write) is not reused.
        if !store.reusable() {
            return;
        }
        let mut idle = self
            .pool
            .inner
            .idle
            .lock()
            .unwrap_or_else(|p| p.into_inner());
        if idle.len() < MAX_IDLE {
            idle.push(store);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::prelude::*;
    use crate::Store;

    #[test]
    fn a_connection_is_reused_and_sees_what_another_wrote() {
        let dir = tempfile::tempdir().unwrap();
        let pool = StorePool::new(dir.path());
        assert_eq!(pool.idle(), 0);
        {
            let a = pool.get().unwrap();
            let b = pool.get().unwrap();
            assert!(a.datasets().unwrap().is_empty() && b.datasets().unwrap().is_empty());
        }
        assert_eq!(pool.idle(), 2, "both handed back");
        let mut direct = Store::open(dir.path()).unwrap();
        direct
            .create_or_resume_dataset("d", &serde_json::json!({}), 2)
            .unwrap();
        let again = pool.get().unwrap();
        assert_eq!(pool.idle(), 1, "one reused");
        assert_eq!(
            again.datasets().unwrap().len(),
            1,
            "a reused connection reads new rows"
        );
    }

    #[test]
    fn opening_fails_with_the_stores_error() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("not-a-dir");
        std::fs::write(&file, b"x").unwrap();
        assert!(StorePool::new(&file).get().is_err());
    }
}
