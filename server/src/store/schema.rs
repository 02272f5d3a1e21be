//! Database schema, versioned with SQLite's `user_version`.

use rusqlite::Connection;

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
];

pub fn migrate(conn: &Connection) -> rusqlite::Result<()> {
    let version: usize = conn.query_row("PRAGMA user_version", [], |r| r.get(0))?;
    for (i, sql) in MIGRATIONS.iter().enumerate().skip(version) {
        let tx = conn.unchecked_transaction()?;
        tx.execute_batch(sql)?;
        tx.pragma_update(None, "user_version", i + 1)?;
        tx.commit()?;
    }
    Ok(())
}
