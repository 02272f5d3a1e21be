//! Database schema, versioned with SQLite's `user_version`.

use std::time::{Duration, Instant};

use rusqlite::{Connection, ErrorCode};

/// Each entry upgrades the schema by one version.
const MIGRATIONS: &[&str] = &[
    // 1: datasets of planned throws.
    "CREATE TABLE datasets (
        name TEXT PRIMARY KEY,
        created_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now')),
        settings_json TEXT NOT NULL,
        target_count INTEGER NOT NULL
    );
    CREATE TABLE throws (
        dataset TEXT NOT NULL REFERENCES datasets(name) ON DELETE CASCADE,
        idx INTEGER NOT NULL,
        target_x REAL NOT NULL,
        target_y REAL NOT NULL,
        steps INTEGER NOT NULL,
        params BLOB NOT NULL,
        throw_state_json TEXT NOT NULL,
        stats_json TEXT NOT NULL,
        stable INTEGER NOT NULL,
        PRIMARY KEY (dataset, idx)
    );
    CREATE TABLE dataset_runs (
        dataset TEXT NOT NULL REFERENCES datasets(name) ON DELETE CASCADE,
        finished_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now')),
        throws_added INTEGER NOT NULL,
        wall_s REAL NOT NULL,
        threads INTEGER NOT NULL
    );",
    // 2: trained models (autoencoder + the flow that belongs to it), their loss curves,
    // and executed trials for the flow.
    "CREATE TABLE models (
        name TEXT PRIMARY KEY,
        created_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now')),
        dataset TEXT NOT NULL,
        seed INTEGER NOT NULL,
        config_json TEXT NOT NULL,
        normalization_json TEXT NOT NULL,
        metrics_json TEXT,
        status TEXT NOT NULL,
        dir TEXT NOT NULL
    );
    CREATE TABLE model_flows (
        model TEXT PRIMARY KEY REFERENCES models(name) ON DELETE CASCADE,
        created_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now')),
        trials TEXT NOT NULL,
        seed INTEGER NOT NULL,
        config_json TEXT NOT NULL,
        normalization_json TEXT NOT NULL,
        metrics_json TEXT,
        status TEXT NOT NULL
    );
    CREATE TABLE loss_curves (
        model TEXT NOT NULL REFERENCES models(name) ON DELETE CASCADE,
        stage TEXT NOT NULL,
        epoch INTEGER NOT NULL,
        train_loss REAL NOT NULL,
        val_loss REAL,
        seconds REAL NOT NULL,
        PRIMARY KEY (model, stage, epoch)
    );
    CREATE TABLE trial_sets (
        name TEXT PRIMARY KEY,
        created_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now')),
        settings_json TEXT NOT NULL,
        target_count INTEGER NOT NULL
    );
    CREATE TABLE trials (
        trial_set TEXT NOT NULL REFERENCES trial_sets(name) ON DELETE CASCADE,
        idx INTEGER NOT NULL,
        backend TEXT NOT NULL,
        seed INTEGER NOT NULL,
        drag TEXT NOT NULL,
        target_x REAL NOT NULL,
        target_y REAL NOT NULL,
        landing_x REAL NOT NULL,
        landing_y REAL NOT NULL,
        error_m REAL NOT NULL,
        success INTEGER NOT NULL,
        steps INTEGER NOT NULL,
        params BLOB NOT NULL,
        PRIMARY KEY (trial_set, idx)
    );",
    // 3: the server's jobs, single throws (with their trajectories, for playback) and
    // cached 2-D projections of latent codes.
    "CREATE TABLE jobs (
        id INTEGER PRIMARY KEY AUTOINCREMENT,
        kind TEXT NOT NULL,
        params_json TEXT NOT NULL,
        status TEXT NOT NULL,
        progress_json TEXT NOT NULL DEFAULT '{}',
        losses_json TEXT NOT NULL DEFAULT '[]',
        error TEXT,
        result_json TEXT,
        created_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
        started_at TEXT,
        finished_at TEXT
    );
    CREATE TABLE throw_trials (
        id INTEGER PRIMARY KEY AUTOINCREMENT,
        created_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
        method TEXT NOT NULL,
        backend TEXT NOT NULL,
        drag TEXT NOT NULL,
        seed INTEGER NOT NULL,
        model TEXT,
        target_x REAL NOT NULL,
        target_y REAL NOT NULL,
        landing_x REAL NOT NULL,
        landing_y REAL NOT NULL,
        error_m REAL NOT NULL,
        success INTEGER NOT NULL,
        resamples INTEGER NOT NULL,
        attempts_json TEXT NOT NULL,
        detail_json TEXT NOT NULL,
        measured_x REAL,
        measured_y REAL
    );
    CREATE INDEX throw_trials_method ON throw_trials (method, backend);
    CREATE TABLE latent_projections (
        model TEXT NOT NULL REFERENCES models(name) ON DELETE CASCADE,
        dataset TEXT NOT NULL,
        projection_json TEXT NOT NULL,
        PRIMARY KEY (model, dataset)
    );",
    // 3: attempts of an evaluation that produced no throw (no plan, or every sampled
    // candidate refused by the safety check), so a rerun does not retry them.
    "CREATE TABLE trial_gaps (
        trial_set TEXT NOT NULL REFERENCES trial_sets(name) ON DELETE CASCADE,
        idx INTEGER NOT NULL,
        reason TEXT NOT NULL,
        PRIMARY KEY (trial_set, idx)
    );",
    // 4: per trial, the generator's candidates (drawn, refused by the safety check) and
    // the landing its landing model predicted, when a learned generator threw.
    "ALTER TABLE trials ADD COLUMN drawn INTEGER NOT NULL DEFAULT 0;
    ALTER TABLE trials ADD COLUMN refused INTEGER NOT NULL DEFAULT 0;
    ALTER TABLE trials ADD COLUMN predicted_x REAL;
    ALTER TABLE trials ADD COLUMN predicted_y REAL;",
    // 5: who started a job (and whether it is heavy, for the quotas) and who threw a
    // server throw.
    "ALTER TABLE jobs ADD COLUMN owner TEXT;
    ALTER TABLE jobs ADD COLUMN heavy INTEGER NOT NULL DEFAULT 0;
    ALTER TABLE throw_trials ADD COLUMN made_by TEXT;",
    // 6: a measured landing's standard uncertainty (m), when a camera's detection gave
    // it.
    "ALTER TABLE throw_trials ADD COLUMN measured_sigma_m REAL;",
];

/// Puts the database file in WAL mode, waiting up to `budget` for other connections.
///
/// The switch needs the file's exclusive lock, and SQLite takes it without calling the
/// busy handler: when several processes open a new database at once, all but one would
/// fail at once with "database is locked". So the mode is read first (WAL is a property
/// of the file: once set, every later open reads it and takes no lock), and a refused
/// switch is retried with a growing pause until another opener has made it or the
/// budget is spent.
pub fn use_wal(conn: &Connection, budget: Duration) -> rusqlite::Result<()> {
    let start = Instant::now();
    let mut pause = Duration::from_millis(1);
    loop {
        let mode: String = conn.query_row("PRAGMA journal_mode", [], |r| r.get(0))?;
        if mode.eq_ignore_ascii_case("wal") {
            return Ok(());
        }
        match conn.query_row("PRAGMA journal_mode = WAL", [], |r| r.get::<_, String>(0)) {
            Ok(mode) if mode.eq_ignore_ascii_case("wal") => return Ok(()),
            Ok(_) => {}
            Err(e) if is_busy(&e) => {}
            Err(e) => return Err(e),
        }
        if start.elapsed() >= budget {
            return Err(rusqlite::Error::SqliteFailure(
                rusqlite::ffi::Error::new(rusqlite::ffi::SQLITE_BUSY),
                Some(format!(
                    "could not switch the database to WAL mode within {budget:?}: \
                     other connections kept it locked"
                )),
            ));
        }
        std::thread::sleep(pause);
        pause = (pause * 2).min(Duration::from_millis(50));
    }
}

fn is_busy(e: &rusqlite::Error) -> bool {
    matches!(
        e.sqlite_error_code(),
        Some(ErrorCode::DatabaseBusy | ErrorCode::DatabaseLocked)
    )
}

/// Brings the schema up to date. Safe when several processes open a new database at
/// once: each step takes the write lock first (`BEGIN IMMEDIATE`, waiting through the
/// busy timeout) and re-reads the version under it, so a step runs exactly once.
pub fn migrate(conn: &Connection) -> rusqlite::Result<()> {
    for (i, sql) in MIGRATIONS.iter().enumerate() {
        let current: usize = conn.query_row("PRAGMA user_version", [], |r| r.get(0))?;
        if current > i {
            continue;
        }
        conn.execute_batch("BEGIN IMMEDIATE")?;
        let step = || -> rusqlite::Result<()> {
            let version: usize = conn.query_row("PRAGMA user_version", [], |r| r.get(0))?;
            if version <= i {
                conn.execute_batch(sql)?;
                conn.pragma_update(None, "user_version", i + 1)?;
            }
            Ok(())
        };
        match step() {
            Ok(()) => conn.execute_batch("COMMIT")?,
            Err(e) => {
                let _ = conn.execute_batch("ROLLBACK");
                return Err(e);
            }
        }
    }
    Ok(())
}

/// Checks, without writing, that a database opened read-only has the current schema.
pub fn check_current(conn: &Connection) -> Result<(), super::StoreError> {
    let version: usize = conn.query_row("PRAGMA user_version", [], |r| r.get(0))?;
    if version == MIGRATIONS.len() {
        Ok(())
    } else {
        Err(super::StoreError::Corrupt(format!(
            "the read-only database has schema version {version}, this build needs {} \
             (open it once writable to upgrade it)",
            MIGRATIONS.len()
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn concurrent_openers_migrate_once() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("db.sqlite");
        let handles: Vec<_> = (0..4)
            .map(|_| {
                let path = path.clone();
                std::thread::spawn(move || {
                    let conn = Connection::open(&path).unwrap();
                    conn.busy_timeout(std::time::Duration::from_secs(10))
                        .unwrap();
                    migrate(&conn)
                })
            })
            .collect();
        for h in handles {
            h.join().unwrap().unwrap();
        }
        let conn = Connection::open(&path).unwrap();
        let v: usize = conn
            .query_row("PRAGMA user_version", [], |r| r.get(0))
            .unwrap();
        assert_eq!(v, MIGRATIONS.len());
    }
}
