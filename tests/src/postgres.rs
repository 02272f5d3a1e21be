//! A database of its own on the PostgreSQL server a test run is given, for the tests
//! that run the store, the CLI and the API on PostgreSQL as well as on SQLite.
//!
//! `DAMMP_TEST_POSTGRES` holds the URL of a role that may create databases (see
//! `scripts/postgres-local.sh`, which `.ci/run` starts); without it those tests print
//! why they are skipped and pass.

use std::sync::atomic::{AtomicUsize, Ordering};

/// The environment variable naming the test server.
pub const ENV: &str = "DAMMP_TEST_POSTGRES";

/// A database created for one test, dropped (with its connections) when this is dropped.
pub struct TestDatabase {
    /// The new database's URL (the test server's URL with its database replaced).
    pub url: String,
    admin: String,
    name: String,
}

/// A fresh, empty database on the test server, or `None` (with the reason printed)
/// when no server is given.
pub fn fresh_database(test: &str) -> Option<TestDatabase> {
    let Ok(admin) = std::env::var(ENV) else {
        eprintln!("skipped on PostgreSQL ({test}): {ENV} is not set");
        return None;
    };
    static NEXT: AtomicUsize = AtomicUsize::new(0);
    let name = format!(
        "dammp_test_{}_{}_{}",
        test.chars()
            .filter(|c| c.is_ascii_alphanumeric())
            .take(24)
            .collect::<String>()
            .to_ascii_lowercase(),
        std::process::id(),
        NEXT.fetch_add(1, Ordering::Relaxed)
    );
    let mut client = postgres::Client::connect(&admin, postgres::NoTls)
        .unwrap_or_else(|e| panic!("{ENV} names a server that does not answer: {e}"));
    client
        .batch_execute(&format!("CREATE DATABASE {name}"))
        .unwrap_or_else(|e| panic!("cannot create the test database {name}: {e}"));
    let url = with_database(&admin, &name);
    Some(TestDatabase { url, admin, name })
}

impl Drop for TestDatabase {
    fn drop(&mut self) {
        if let Ok(mut client) = postgres::Client::connect(&self.admin, postgres::NoTls) {
            let _ = client.batch_execute(&format!(
                "DROP DATABASE IF EXISTS {} WITH (FORCE)",
                self.name
            ));
        }
    }
}

/// `url` naming the database `name` instead of its own (query parameters kept).
fn with_database(url: &str, name: &str) -> String {
    let (base, query) = match url.split_once('?') {
        Some((b, q)) => (b, Some(q)),
        None => (url, None),
    };
    let scheme_end = base.find("://").map_or(0, |i| i + 3);
    let base = match base[scheme_end..].find('/') {
        Some(i) => &base[..scheme_end + i],
        None => base,
    };
    match query {
        Some(q) => format!("{base}/{name}?{q}"),
        None => format!("{base}/{name}"),
    }
}

#[cfg(test)]
mod tests {
    use super::with_database;

    #[test]
    fn a_url_names_another_database_keeping_its_credentials_and_options() {
        assert_eq!(
            with_database("postgres://u:p@127.0.0.1:5432/dammp", "t1"),
            "postgres://u:p@127.0.0.1:5432/t1"
        );
        assert_eq!(
            with_database("postgres://u:p@h/dammp?sslmode=disable", "t2"),
            "postgres://u:p@h/t2?sslmode=disable"
        );
        assert_eq!(with_database("postgres://h", "t3"), "postgres://h/t3");
    }
}
