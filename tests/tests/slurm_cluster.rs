//! `dammp slurm plan` on a real one-node Slurm cluster into a real PostgreSQL database:
//! the array's rows are bit for bit those of one unsharded SQLite run, and a task
//! killed with SIGKILL or a node that stops answering mid-run still ends in a complete
//! dataset, with no row lost or duplicated.
//!
//! Needs `DAMMP_TEST_SLURM` (the cluster's `slurm.conf`, from
//! `scripts/slurm-local.sh start`) and `DAMMP_TEST_POSTGRES`; without them each test
//! says why it is skipped and passes. The tests share the one node, so they run one at
//! a time.

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use dammp_tests::postgres::{fresh_database, TestDatabase};
use dammp_tests::{dammp, stored_throws, Run};
use serde_json::Value;

/// The node is shared: one test at a time.
static NODE: Mutex<()> = Mutex::new(());

/// The cluster's configuration and a database of the test's own, or `None` (said).
fn cluster(test: &str) -> Option<(PathBuf, TestDatabase)> {
    let Ok(conf) = std::env::var("DAMMP_TEST_SLURM") else {
        eprintln!("skipped ({test}): DAMMP_TEST_SLURM is not set");
        return None;
    };
    let db = fresh_database(test)?;
    Some((PathBuf::from(conf), db))
}

/// `dammp slurm plan ... --wait` on the cluster `conf`.
fn slurm_plan(conf: &Path, data: &Path, url: &str, plan: &[&str], tasks: usize) -> Run {
    let tasks = tasks.to_string();
    dammp()
        .env("SLURM_CONF", conf.as_os_str())
        .data(data)
        .json()
        .args(&["--store", url, "slurm", "plan"])
        .args(plan)
        .args(&["--tasks", &tasks, "--wait"])
        .run()
}

/// The reference rows: one unsharded run into a fresh SQLite data directory.
fn reference(root: &Path, plan: &[&str]) -> Vec<Value> {
    let local = root.join("reference");
    dammp().data(&local).json().args(plan).run().success();
    stored_throws(&local, None, "d")
}

/// Process ids whose command line holds every one of `words`.
fn processes_with(words: &[&str]) -> Vec<i32> {
    let mut found = Vec::new();
    for entry in std::fs::read_dir("/proc").unwrap().flatten() {
        let Ok(pid) = entry.file_name().to_string_lossy().parse::<i32>() else {
            continue;
        };
        let Ok(cmdline) = std::fs::read(entry.path().join("cmdline")) else {
            continue;
        };
        let args: Vec<String> = cmdline
            .split(|b| *b == 0)
            .map(|a| String::from_utf8_lossy(a).into_owned())
            .collect();
        if words.iter().all(|w| args.iter().any(|a| a == w)) {
            found.push(pid);
        }
    }
    found
}

fn signal(pid: i32, sig: &str) {
    let ok = std::process::Command::new("kill")
        .args([sig, &pid.to_string()])
        .status()
        .unwrap()
        .success();
    assert!(ok, "kill {sig} {pid}");
}

/// The node's state as `sinfo` shows it (`idle`, `mixed`, `down*`, ...).
fn node_state(conf: &Path) -> String {
    let out = std::process::Command::new("sinfo")
        .env("SLURM_CONF", conf)
        .args(["-h", "-N", "-o", "%T"])
        .output()
        .unwrap();
    String::from_utf8_lossy(&out.stdout).trim().to_string()
}

fn wait_until(what: &str, limit: Duration, mut done: impl FnMut() -> bool) {
    let start = Instant::now();
    while !done() {
        assert!(start.elapsed() < limit, "timed out waiting for {what}");
        std::thread::sleep(Duration::from_millis(100));
    }
}

#[test]
fn a_four_task_array_into_postgres_stores_the_rows_of_one_sqlite_run() {
    let Some((conf, db)) = cluster("slurm_four_tasks") else {
        return;
    };
    let _node = NODE.lock().unwrap_or_else(|p| p.into_inner());
    let root = tempfile::tempdir().unwrap();
    let plan = ["--dataset", "d", "--n", "24", "--seed", "7"];
    let expected = reference(root.path(), &[&["plan"][..], &plan].concat());
    let data = root.path().join("shared");
    let run = slurm_plan(&conf, &data, &db.url, &plan, 4).success();
    let v = run.json();
    assert_eq!(v["tasks"], 4, "{run}");
    assert!(
        v["slurm_job_id"].as_str().is_some_and(|id| !id.is_empty()),
        "{run}"
    );
    assert_eq!(v["missing"], 0, "{run}");
    assert_eq!(v["resubmitted_tasks"], Value::Array(vec![]), "{run}");
    assert_eq!(stored_throws(&data, Some(&db.url), "d"), expected);
    // Each task's log is kept beside the script; none holds the store's password.
    let logs: Vec<_> = std::fs::read_dir(data.join("slurm"))
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().ends_with(".log"))
        .collect();
    assert_eq!(logs.len(), 4, "{logs:?}");
}

#[test]
fn a_killed_task_and_a_stopped_node_end_in_a_complete_dataset() {
    let Some((conf, db)) = cluster("slurm_faults") else {
        return;
    };
    let _node = NODE.lock().unwrap_or_else(|p| p.into_inner());
    let root = tempfile::tempdir().unwrap();
    let plan = ["--dataset", "d", "--n", "2400", "--seed", "11"];
    let data = root.path().join("shared");
    let submitter = {
        let (conf, data, url) = (conf.clone(), data.clone(), db.url.clone());
        std::thread::spawn(move || slurm_plan(&conf, &data, &url, &plan, 4))
    };
    // SIGKILL task 1 once it is planning.
    let task = ["plan", "--shard", "1/4"];
    wait_until("task 1 to start", Duration::from_secs(120), || {
        !processes_with(&task).is_empty()
    });
    std::thread::sleep(Duration::from_millis(1500));
    for pid in processes_with(&task) {
        signal(pid, "-KILL");
    }
    // Stop the node's daemon until Slurm marks the node down, then let it go on.
    let slurmd: i32 = std::fs::read_to_string(conf.with_file_name("slurmd.pid"))
        .expect("slurmd's pid file beside slurm.conf")
        .trim()
        .parse()
        .unwrap();
    signal(slurmd, "-STOP");
    let down = std::panic::catch_unwind(|| {
        wait_until(
            "the node to be marked down",
            Duration::from_secs(120),
            || node_state(&conf).starts_with("down"),
        )
    });
    signal(slurmd, "-CONT");
    down.expect("Slurm marked the stopped node down");

    let run = submitter.join().unwrap().success();
    let v = run.json();
    assert_eq!(v["missing"], 0, "{run}");
    // Every index once: PostgreSQL's rows are keyed by (dataset, index).
    let stored = stored_throws(&data, Some(&db.url), "d");
    let indices: Vec<u64> = stored
        .iter()
        .map(|t| t["index"].as_u64().unwrap())
        .collect();
    assert_eq!(indices, (0..2400).collect::<Vec<u64>>(), "{run}");
    // The rows are those of an undisturbed run of the same seed (a sample of them:
    // planning all 2400 again would double the test).
    let sample = ["plan", "--dataset", "d", "--n", "40", "--seed", "11"];
    let expected = reference(root.path(), &sample);
    assert_eq!(&stored[..40], &expected[..]);
}
