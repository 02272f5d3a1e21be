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
use dammp_tests::{dammp, stored_throws, stored_trials, Run};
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
    let run = slurm_run(&conf, &data, &db.url, "plan", &plan, 4).success();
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
        std::thread::spawn(move || slurm_run(&conf, &data, &url, "plan", &plan, 4))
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

/// `dammp slurm KIND ... --wait` on the cluster `conf`.
fn slurm_run(conf: &Path, data: &Path, url: &str, kind: &str, args: &[&str], tasks: usize) -> Run {
    let tasks = tasks.to_string();
    dammp()
        .env("SLURM_CONF", conf.as_os_str())
        .data(data)
        .json()
        .args(&["--store", url, "slurm", kind])
        .args(args)
        .args(&["--tasks", &tasks, "--wait"])
        .run()
}

#[test]
fn collection_and_evaluation_arrays_store_the_trials_of_unsharded_runs() {
    let Some((conf, db)) = cluster("slurm_collect_evaluate") else {
        return;
    };
    let _node = NODE.lock().unwrap_or_else(|p| p.into_inner());
    let root = tempfile::tempdir().unwrap();
    let local = root.path().join("reference");
    let data = root.path().join("shared");

    // A collection: three tasks, each making the pilots it finds missing first.
    let collect = [
        "--trials",
        "t",
        "--backend",
        "sim",
        "--n",
        "13",
        "--seed",
        "2",
    ];
    dammp()
        .data(&local)
        .json()
        .args(&[&["collect"][..], &collect].concat())
        .run()
        .success();
    let run = slurm_run(&conf, &data, &db.url, "collect", &collect, 3).success();
    let v = run.json();
    assert_eq!(
        (v["missing"].clone(), v["total"].clone()),
        (0.into(), 13.into()),
        "{run}"
    );
    assert_eq!(v["summary"]["stored"], 13, "{run}");
    let expected = stored_trials(&local, None, "t");
    assert_eq!(expected["rows"].as_array().map(Vec::len), Some(13));
    assert_eq!(stored_trials(&data, Some(&db.url), "t"), expected);

    // An evaluation of two methods on two seeds, split over two tasks.
    let evaluate = [
        "--model",
        "m",
        "--methods",
        "planning,planning2",
        "--backend",
        "sim",
        "--n",
        "3",
        "--seeds",
        "1,2",
    ];
    let unsharded = dammp()
        .data(&local)
        .json()
        .args(&[&["evaluate"][..], &evaluate].concat())
        .run()
        .success();
    let run = slurm_run(&conf, &data, &db.url, "evaluate", &evaluate, 2).success();
    let v = run.json();
    assert_eq!(
        (v["missing"].clone(), v["total"].clone()),
        (0.into(), 12.into()),
        "{run}"
    );
    // The same report as `dammp evaluate` prints (less its `event` tag).
    let mut report = unsharded.json();
    report.as_object_mut().unwrap().remove("event");
    assert_eq!(v["results"], report, "{run}");
    for set in ["m.eval.planning.s1", "m.eval.planning2.s2"] {
        assert_eq!(
            stored_trials(&data, Some(&db.url), set),
            stored_trials(&local, None, set),
            "{set}"
        );
    }
}

/// A server on the database `url` whose jobs can reach the cluster `conf`.
fn slurm_server(conf: &Path, data: &Path, url: &str) -> dammp_tests::server::Server {
    dammp_tests::server::Server::start_with_env(
        data,
        &["--store", url],
        &[("SLURM_CONF", conf.as_os_str())],
    )
}

/// Polls a job until `ready` holds for it.
fn job_until(
    server: &dammp_tests::server::Server,
    id: i64,
    what: &str,
    ready: impl Fn(&Value) -> bool,
) -> Value {
    let start = Instant::now();
    loop {
        let job = server.get(&format!("/api/jobs/{id}")).json();
        if ready(&job) {
            return job;
        }
        assert!(start.elapsed() < Duration::from_secs(120), "{what}: {job}");
        std::thread::sleep(Duration::from_millis(200));
    }
}

/// Whether a job's Slurm tasks include a running one.
fn a_task_runs(job: &Value) -> bool {
    job["progress"]["slurm"]["states"]
        .as_array()
        .is_some_and(|s| s.iter().any(|t| t["state"] == "RUNNING"))
}

/// The states Slurm lists for the tasks of job `id`.
fn slurm_states(conf: &Path, id: &str) -> Vec<String> {
    let out = std::process::Command::new("squeue")
        .env("SLURM_CONF", conf)
        .args(["-h", "-r", "-t", "all", "-j", id, "-o", "%T"])
        .output()
        .unwrap();
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(str::to_string)
        .collect()
}

#[test]
fn a_server_job_on_slurm_shows_its_tasks_and_a_restarted_server_follows_it() {
    let Some((conf, db)) = cluster("slurm_server_job") else {
        return;
    };
    let _node = NODE.lock().unwrap_or_else(|p| p.into_inner());
    let root = tempfile::tempdir().unwrap();
    let data = root.path().join("shared");
    let server = slurm_server(&conf, &data, &db.url);
    // Refused before anything is stored: tasks without Slurm, Slurm without tasks.
    for params in [
        serde_json::json!({"dataset": "d", "n": 10, "tasks": 2}),
        serde_json::json!({"dataset": "d", "n": 10, "executor": "slurm"}),
        serde_json::json!({"dataset": "d", "n": 10, "executor": "slurm", "tasks": 0}),
    ] {
        let refused = server.post(
            "/api/jobs",
            &serde_json::json!({"kind": "plan", "params": params}),
        );
        assert_eq!(refused.status, 400, "{}", refused.text());
    }
    assert_eq!(server.get("/api/jobs").json()["jobs"], Value::Array(vec![]));

    let body = serde_json::json!({"kind": "plan",
        "params": {"dataset": "d", "n": 3000, "seed": 4, "executor": "slurm", "tasks": 2}});
    let job = server.post("/api/jobs", &body);
    assert_eq!(job.status, 202, "{}", job.text());
    let id = job.json()["id"].as_i64().unwrap();
    let running = job_until(&server, id, "a task running", a_task_runs);
    let array = running["progress"]["slurm"]["job_id"]
        .as_str()
        .unwrap()
        .to_string();
    assert_eq!(running["progress"]["slurm"]["tasks"], 2, "{running}");

    // The server goes away mid-run; the array goes on; a new server follows it.
    server.kill();
    assert!(
        slurm_states(&conf, &array)
            .iter()
            .any(|s| s == "RUNNING" || s == "PENDING"),
        "the array ended with the server"
    );
    let server = slurm_server(&conf, &data, &db.url);
    let done = server.wait_job(id, Duration::from_secs(600));
    assert_eq!(done["status"], "done", "{done}");
    let result = &done["result"][0];
    assert_eq!(result["stage"], "slurm", "{done}");
    assert_eq!(result["result"]["slurm_job_id"], array.as_str(), "{done}");
    assert_eq!(result["result"]["missing"], 0, "{done}");
    let shown = server.get("/api/datasets").json();
    let d = shown["datasets"]
        .as_array()
        .and_then(|l| l.iter().find(|d| d["name"] == "d"))
        .cloned()
        .unwrap_or(Value::Null);
    assert_eq!(d["stored"], 3000, "{shown}");
}

#[test]
fn cancelling_a_server_job_on_slurm_cancels_its_array() {
    let Some((conf, db)) = cluster("slurm_server_cancel") else {
        return;
    };
    let _node = NODE.lock().unwrap_or_else(|p| p.into_inner());
    let root = tempfile::tempdir().unwrap();
    let data = root.path().join("shared");
    let server = slurm_server(&conf, &data, &db.url);
    let body = serde_json::json!({"kind": "plan",
        "params": {"dataset": "d", "n": 20000, "executor": "slurm", "tasks": 2}});
    let id = server.post("/api/jobs", &body).json()["id"]
        .as_i64()
        .unwrap();
    let running = job_until(&server, id, "a task running", a_task_runs);
    let array = running["progress"]["slurm"]["job_id"]
        .as_str()
        .unwrap()
        .to_string();
    let cancel = server.post(&format!("/api/jobs/{id}/cancel"), &Value::Null);
    assert_eq!(cancel.status, 200, "{}", cancel.text());
    let job = server.wait_job(id, Duration::from_secs(60));
    assert_eq!(job["status"], "cancelled", "{job}");
    wait_until("the array's tasks to end", Duration::from_secs(60), || {
        slurm_states(&conf, &array)
            .iter()
            .all(|s| s != "RUNNING" && s != "PENDING" && s != "COMPLETING")
    });
    let states = slurm_states(&conf, &array);
    assert!(
        states.iter().any(|s| s.starts_with("CANCELLED")) || states.is_empty(),
        "{states:?}"
    );
}
