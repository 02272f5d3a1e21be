//! Where the workbench keeps its things: the files (models, reports, exports) in a data
//! directory, and the records in a store. The store is the directory's own SQLite file
//! by default, another SQLite file, or a PostgreSQL database that several processes and
//! hosts share (on a cluster the data directory is then on a shared file system, so
//! every host sees the same model files).

use std::ffi::OsString;
use std::ops::Deref;
use std::path::{Path, PathBuf};

use crate::{StoreError, DB_FILE};

/// Where a store's records live.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum StoreAddress {
    /// An SQLite database file (by default `dammp.sqlite` in the data directory).
    Sqlite(PathBuf),
    /// A PostgreSQL database, by its `postgres://user:password@host:port/database` URL.
    Postgres(String),
}

impl StoreAddress {
    /// Reads a `--store` value: a `postgres://` (or `postgresql://`) URL, or the path of
    /// an SQLite database file. Any other URL scheme is refused, naming what is accepted.
    pub fn parse(text: &str) -> Result<Self, StoreError> {
        let text = text.trim();
        if text.is_empty() {
            return Err(StoreError::BadAddress(
                "the store address is empty (give a postgres:// URL or an SQLite file path)".into(),
            ));
        }
        if text.starts_with("postgres://") || text.starts_with("postgresql://") {
            return Ok(Self::Postgres(text.to_string()));
        }
        if let Some((scheme, _)) = text.split_once("://") {
            return Err(StoreError::BadAddress(format!(
                "unknown store scheme `{scheme}://` (use postgres://user:password@host:port/database, \
                 or a path for an SQLite file)"
            )));
        }
        Ok(Self::Sqlite(PathBuf::from(text)))
    }

    /// The address as a person reads it: the file's path, or the URL without its
    /// password.
    pub fn shown(&self) -> String {
        match self {
            Self::Sqlite(path) => path.display().to_string(),
            Self::Postgres(url) => without_password(url),
        }
    }
}

/// `url` with the password of its user part replaced by `***`.
pub fn without_password(url: &str) -> String {
    let Some((scheme, rest)) = url.split_once("://") else {
        return url.to_string();
    };
    let (authority, tail) = match rest.find('/') {
        Some(i) => rest.split_at(i),
        None => (rest, ""),
    };
    match authority.rsplit_once('@') {
        Some((user_part, host)) => match user_part.split_once(':') {
            Some((user, _password)) => format!("{scheme}://{user}:***@{host}{tail}"),
            None => url.to_string(),
        },
        None => url.to_string(),
    }
}

/// A data directory and the store that holds its records.
///
/// It reads as the directory's [`Path`] (files are joined onto it as before); the store
/// is opened with [`open`](crate::open).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DataHome {
    dir: PathBuf,
    store: StoreAddress,
}

impl DataHome {
    /// The data directory `dir` with its records in the store `store` (a `--store`
    /// value, see [`StoreAddress::parse`]), or in `dir`'s own SQLite file when `None`.
    pub fn new(dir: impl Into<PathBuf>, store: Option<&str>) -> Result<Self, StoreError> {
        let dir = dir.into();
        let store = match store {
            Some(text) => StoreAddress::parse(text)?,
            None => StoreAddress::Sqlite(dir.join(DB_FILE)),
        };
        Ok(Self { dir, store })
    }

    /// The data directory `dir` with its records in its own SQLite file.
    pub fn local(dir: impl Into<PathBuf>) -> Self {
        let dir = dir.into();
        let store = StoreAddress::Sqlite(dir.join(DB_FILE));
        Self { dir, store }
    }

    /// The data directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Where the records live.
    pub fn store(&self) -> &StoreAddress {
        &self.store
    }

    /// Whether the records live in the data directory's own SQLite file (the default).
    pub fn is_local(&self) -> bool {
        self.store == StoreAddress::Sqlite(self.dir.join(DB_FILE))
    }

    /// The same place with its directory (and an SQLite store's file) as absolute paths,
    /// so it means the same to processes started in another directory.
    pub fn absolute(&self) -> std::io::Result<Self> {
        let dir = std::path::absolute(&self.dir)?;
        let store = match &self.store {
            StoreAddress::Sqlite(path) => StoreAddress::Sqlite(std::path::absolute(path)?),
            StoreAddress::Postgres(url) => StoreAddress::Postgres(url.clone()),
        };
        Ok(Self { dir, store })
    }

    /// The global arguments that point another `dammp` process at the same place:
    /// `--data DIR`, and `--store ADDRESS` when the store is not the default one.
    pub fn args(&self) -> Vec<OsString> {
        let mut args = vec![OsString::from("--data"), self.dir.clone().into_os_string()];
        if !self.is_local() {
            args.push("--store".into());
            args.push(match &self.store {
                StoreAddress::Sqlite(path) => path.clone().into_os_string(),
                StoreAddress::Postgres(url) => url.into(),
            });
        }
        args
    }
}

impl Deref for DataHome {
    type Target = Path;

    fn deref(&self) -> &Path {
        &self.dir
    }
}

impl AsRef<Path> for DataHome {
    fn as_ref(&self) -> &Path {
        &self.dir
    }
}

impl From<&Path> for DataHome {
    fn from(dir: &Path) -> Self {
        Self::local(dir)
    }
}

impl From<PathBuf> for DataHome {
    fn from(dir: PathBuf) -> Self {
        Self::local(dir)
    }
}

impl From<&PathBuf> for DataHome {
    fn from(dir: &PathBuf) -> Self {
        Self::local(dir.as_path())
    }
}

impl From<&DataHome> for DataHome {
    fn from(home: &DataHome) -> Self {
        home.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_store_address_is_a_postgres_url_or_a_file_path() {
        assert_eq!(
            StoreAddress::parse("postgres://u:p@h:5432/db").unwrap(),
            StoreAddress::Postgres("postgres://u:p@h:5432/db".into())
        );
        assert_eq!(
            StoreAddress::parse("postgresql://h/db").unwrap(),
            StoreAddress::Postgres("postgresql://h/db".into())
        );
        assert_eq!(
            StoreAddress::parse("/srv/records.sqlite").unwrap(),
            StoreAddress::Sqlite("/srv/records.sqlite".into())
        );
        let err = StoreAddress::parse("mysql://h/db").unwrap_err().to_string();
        assert!(
            err.contains("mysql://") && err.contains("postgres://"),
            "{err}"
        );
        assert!(StoreAddress::parse("  ").is_err());
    }

    #[test]
    fn a_shown_url_hides_its_password_only() {
        assert_eq!(
            without_password("postgres://dammp:s3cret@127.0.0.1:5432/dammp"),
            "postgres://dammp:***@127.0.0.1:5432/dammp"
        );
        assert_eq!(
            without_password("postgres://dammp@host/db"),
            "postgres://dammp@host/db"
        );
        assert_eq!(without_password("postgres://host/db"), "postgres://host/db");
        // An @ in the password does not leak its first half.
        assert_eq!(
            without_password("postgres://u:a@b@host/db"),
            "postgres://u:***@host/db"
        );
    }

    #[test]
    fn a_home_passes_its_store_on_only_when_it_is_not_the_default() {
        let local = DataHome::new("/d", None).unwrap();
        assert!(local.is_local());
        assert_eq!(local.args(), vec![OsString::from("--data"), "/d".into()]);
        assert_eq!(local.join("models"), Path::new("/d/models"));

        let shared = DataHome::new("/d", Some("postgres://u:p@h/db")).unwrap();
        assert!(!shared.is_local());
        assert_eq!(
            shared.args(),
            vec![
                OsString::from("--data"),
                "/d".into(),
                "--store".into(),
                "postgres://u:p@h/db".into()
            ]
        );
        assert_eq!(shared.store().shown(), "postgres://u:***@h/db");
    }
}
