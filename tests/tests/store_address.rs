//! `--store`: where the records live. A bad address is refused before anything is
//! written; an SQLite file outside the data directory holds the records it is given;
//! and, when a PostgreSQL test server is given (`DAMMP_TEST_POSTGRES`), one database
//! is shared by concurrent shards of `dammp plan` (their rows bit for bit those of one
//! unsharded SQLite run) and by two servers with separate data directories. Shards of
//! `collect` and `evaluate` store the trials of one unsharded run.

use dammp_tests::postgres::fresh_database;
use dammp_tests::server::Server;
use dammp_tests::{dammp, stored_throws, stored_trials};
use serde_json::Value;

/// A planning throw: needs no trained model.
const PLANNING_THROW: &str = r#"{"r": 1.7, "method": "planning", "backend": "sim", "seed": 1}"#;

#[test]
fn a_bad_store_address_is_refused_and_creates_nothing() {
    let root = tempfile::tempdir().unwrap();
    let data = root.path().join("data");
    for (store, says) in [
        ("mysql://h/db", "unknown store scheme `mysql://`"),
        ("", "empty"),
    ] {
        let run = dammp()
            .data(&data)
            .json()
            .args(&["--store", store, "plan", "--dataset", "d", "--n", "2"])
            .run();
        assert!(!run.ok(), "{run}");
        let v = run.json();
        assert_eq!(v["error"]["kind"], "invalid_input", "{run}");
        let message = v["error"]["message"].as_str().unwrap();
        assert!(
            message.contains(says) && message.contains("postgres://"),
            "{run}"
        );
    }
    assert!(
        !data.exists(),
        "a refused address created the data directory"
    );
}

#[test]
fn an_sqlite_file_outside_the_data_directory_holds_the_records() {
    let root = tempfile::tempdir().unwrap();
    let data = root.path().join("data");
    let file = root.path().join("records").join("lab.sqlite");
    let store = file.to_str().unwrap();
    dammp()
        .data(&data)
        .json()
        .args(&[
            "--store",
            store,
            "plan",
            "--dataset",
            "d",
            "--n",
            "3",
            "--seed",
            "1",
        ])
        .run()
        .success();
    assert!(file.is_file(), "no database at {}", file.display());
    assert!(!data.join("dammp.sqlite").exists());
    let listed = dammp()
        .data(&data)
        .json()
        .args(&["--store", store, "datasets"])
        .run()
        .success()
        .json();
    assert_eq!(listed["datasets"][0]["name"], "d", "{listed}");
    assert_eq!(listed["datasets"][0]["stored"], 3, "{listed}");
    // The data directory's own store knows nothing of it.
    let own = dammp()
        .data(&data)
        .json()
        .args(&["datasets"])
        .run()
        .success();
    assert_eq!(own.json()["datasets"], Value::Array(vec![]), "{own}");
}

#[test]
fn on_postgres_four_concurrent_shards_store_the_rows_of_one_sqlite_run() {
    let Some(db) = fresh_database("store_address_shards") else {
        return;
    };
    let root = tempfile::tempdir().unwrap();
    let plan = ["plan", "--dataset", "d", "--n", "10", "--seed", "5"];
    // The reference: one unsharded run into the data directory's SQLite file.
    let local = root.path().join("local");
    dammp().data(&local).json().args(&plan).run().success();
    let expected = stored_throws(&local, None, "d");
    assert_eq!(expected.len(), 10);

    // Four shards planning into one PostgreSQL database at once.
    let shared = root.path().join("shared");
    let shard = |k: usize| {
        let (shared, url) = (shared.clone(), db.url.clone());
        std::thread::spawn(move || {
            dammp()
                .data(&shared)
                .json()
                .args(&["--store", &url])
                .args(&plan)
                .args(&["--shard", &format!("{k}/4")])
                .run()
        })
    };
    let runs: Vec<_> = (0..4).map(shard).collect();
    let mut added = 0;
    for run in runs {
        let run = run.join().unwrap().success();
        added += run.json()["added"].as_u64().unwrap();
    }
    assert_eq!(added, 10, "the shards' shares overlap or leave gaps");
    let stored = stored_throws(&shared, Some(&db.url), "d");
    assert_eq!(
        stored, expected,
        "the shards' rows differ from the unsharded run's"
    );
    assert!(!shared.join("dammp.sqlite").exists());

    // A shard that runs again finds its rows and adds nothing.
    let again = shard(1).join().unwrap().success();
    assert_eq!(again.json()["added"], 0, "{again}");
    assert_eq!(stored_throws(&shared, Some(&db.url), "d"), expected);
}

#[test]
fn a_bad_shard_is_refused() {
    let root = tempfile::tempdir().unwrap();
    let run = dammp()
        .data(root.path())
        .json()
        .args(&["plan", "--dataset", "d", "--n", "4", "--shard", "4/4"])
        .run();
    assert!(!run.ok(), "{run}");
    assert!(
        run.stderr.contains("K/N") || run.stdout.contains("K/N"),
        "{run}"
    );
    assert!(!root.path().join("dammp.sqlite").exists(), "{run}");
}

#[test]
fn on_postgres_a_throw_through_one_server_is_seen_by_another() {
    let Some(db) = fresh_database("store_address_servers") else {
        return;
    };
    let (a_dir, b_dir) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let a = Server::start(a_dir.path(), &["--store", &db.url]);
    let b = Server::start(b_dir.path(), &["--store", &db.url]);
    let thrown = a.post_raw("/api/throws", PLANNING_THROW.as_bytes());
    assert_eq!(thrown.status, 201, "{}", thrown.text());
    let id = thrown.json()["id"].as_i64().unwrap();
    let seen = b.get("/api/trials");
    assert_eq!(seen.status, 200, "{}", seen.text());
    let page = seen.json();
    assert_eq!(page["total"], 1, "{page}");
    assert_eq!(page["trials"][0]["id"], id, "{page}");
    let one = b.get(&format!("/api/trials/{id}"));
    assert_eq!(one.status, 200, "{}", one.text());
    assert_eq!(one.json()["method"], "planning");
}

#[test]
fn collection_and_evaluation_shards_store_the_trials_of_one_run() {
    let root = tempfile::tempdir().unwrap();
    let (whole, sharded) = (root.path().join("whole"), root.path().join("sharded"));
    let collect = [
        "collect",
        "--trials",
        "t",
        "--backend",
        "sim",
        "--n",
        "12",
        "--seed",
        "3",
    ];
    let evaluate = [
        "evaluate",
        "--model",
        "m",
        "--methods",
        "planning2",
        "--backend",
        "sim",
        "--n",
        "4",
        "--seeds",
        "5",
    ];
    dammp().data(&whole).json().args(&collect).run().success();
    let results = dammp()
        .data(&whole)
        .json()
        .args(&evaluate)
        .run()
        .success()
        .json();
    let mut added = 0;
    for k in 0..3 {
        let shard = format!("{k}/3");
        let run = dammp()
            .data(&sharded)
            .json()
            .args(&collect)
            .args(&["--shard", &shard])
            .run()
            .success();
        added += run.json()["added"].as_u64().unwrap();
        dammp()
            .data(&sharded)
            .json()
            .args(&evaluate)
            .args(&["--shard", &shard])
            .run()
            .success();
    }
    // The first shard makes the ten pilots, the others find them stored.
    assert_eq!(added, 12, "the shards' shares overlap or leave gaps");
    assert_eq!(
        stored_trials(&sharded, None, "t"),
        stored_trials(&whole, None, "t")
    );
    assert_eq!(
        stored_trials(&sharded, None, "m.eval.planning2.s5"),
        stored_trials(&whole, None, "m.eval.planning2.s5")
    );
    // Everything stored: an unsharded run computes nothing and reports the same.
    let again = dammp()
        .data(&sharded)
        .json()
        .args(&evaluate)
        .run()
        .success()
        .json();
    assert_eq!(again["results"], results["results"]);
    // Evaluating changed sets again needs the whole evaluation: with a shard it is
    // refused and deletes nothing; whole, on unchanged sets, it evaluates nothing again.
    let refused = dammp()
        .data(&sharded)
        .json()
        .args(&evaluate)
        .args(&["--replace-changed", "--shard", "0/3"])
        .run();
    assert!(!refused.ok());
    assert_eq!(
        refused.json()["error"]["kind"],
        "invalid_input",
        "{refused}"
    );
    assert_eq!(
        stored_trials(&sharded, None, "m.eval.planning2.s5"),
        stored_trials(&whole, None, "m.eval.planning2.s5")
    );
    let kept = dammp()
        .data(&sharded)
        .json()
        .args(&evaluate)
        .args(&["--replace-changed"])
        .run()
        .success();
    assert!(!kept.stdout.contains("other settings"), "{kept}");
    assert_eq!(kept.json()["results"], results["results"]);
    let rerun = dammp()
        .data(&sharded)
        .json()
        .args(&collect)
        .args(&["--shard", "1/3"])
        .run()
        .success();
    assert_eq!(rerun.json()["added"], 0, "{rerun}");
}
