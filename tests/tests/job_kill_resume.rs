//! Every job kind survives SIGKILL of the server and of its child process at a seeded
//! random moment: after a restart the job is `interrupted`, every throw, trial and
//! loss record committed before the kill is still there, and resuming it ends in
//! exactly the state of an uninterrupted run of the same job from the same start
//! (database rows, model files and report figures, bit for bit, timings aside).
//!
//! Each case runs the job twice from copies of one prepared data directory: once
//! straight through (its wall time sets the range of the kill moment), once killed at
//! a uniform fraction in [0.15, 0.6] of that time and resumed. The cases run one at a
//! time so that the two runs see the same load.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use dammp_tests::server::Server;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::{json, Value};

static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());
const JOB_TIMEOUT: Duration = Duration::from_secs(600);

fn dammp(data: &Path, args: &[&str]) {
    dammp_tests::dammp().data(data).args(args).run().success();
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), target).unwrap();
        }
    }
}

/// Keys that hold timings or counts of one run's own work, not results.
fn is_run_detail(key: &str) -> bool {
    key.contains("seconds")
        || key.ends_with("_at")
        || key.contains("this_run")
        || key.contains("resumed")
        || key == "wall_s"
        || key == "threads"
}

fn strip(v: &mut Value) {
    match v {
        Value::Object(map) => {
            map.retain(|k, _| !is_run_detail(k));
            map.values_mut().for_each(strip);
        }
        Value::Array(items) => items.iter_mut().for_each(strip),
        _ => {}
    }
}

/// Tables whose rows only ever accumulate while a job runs: what they held at the
/// kill must survive unchanged.
const APPEND_ONLY: [&str; 3] = ["throws", "trials", "loss_curves"];
/// Tables compared between the two runs (the job table and run logs differ by nature).
const RESULT_TABLES: [&str; 10] = [
    "datasets",
    "throws",
    "models",
    "model_flows",
    "loss_curves",
    "trial_sets",
    "trials",
    "trial_gaps",
    "latent_projections",
    "throw_trials",
];

/// Everything a job leaves behind, keyed for comparison: database rows (by primary
/// key, timing columns left out, JSON columns without timing keys), model files
/// outside checkpoint directories, and each report's `results.json` without timings.
fn fingerprint(data: &Path) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    let db = rusqlite::Connection::open_with_flags(
        data.join("dammp.sqlite"),
        rusqlite::OpenFlags::SQLITE_OPEN_READ_ONLY,
    )
    .unwrap();
    for table in RESULT_TABLES {
        let cols: Vec<(String, bool)> = db
            .prepare(&format!("PRAGMA table_info({table})"))
            .unwrap()
            .query_map([], |r| {
                Ok((r.get::<_, String>(1)?, r.get::<_, i64>(5)? > 0))
            })
            .unwrap()
            .map(Result::unwrap)
            .collect();
        let kept: Vec<&(String, bool)> = cols.iter().filter(|(c, _)| !is_run_detail(c)).collect();
        let list = kept
            .iter()
            .map(|(c, _)| c.as_str())
            .collect::<Vec<_>>()
            .join(", ");
        let mut stmt = db.prepare(&format!("SELECT {list} FROM {table}")).unwrap();
        let mut rows = stmt.query([]).unwrap();
        while let Some(row) = rows.next().unwrap() {
            let mut key = vec![table.to_string()];
            let mut body = Vec::new();
            for (i, (col, pk)) in kept.iter().enumerate() {
                let text = match row.get_ref(i).unwrap() {
                    rusqlite::types::ValueRef::Null => "null".to_string(),
                    rusqlite::types::ValueRef::Integer(v) => v.to_string(),
                    rusqlite::types::ValueRef::Real(v) => format!("{:e}", v),
                    rusqlite::types::ValueRef::Text(t) => {
                        let t = String::from_utf8_lossy(t).into_owned();
                        match serde_json::from_str::<Value>(&t) {
                            Ok(mut v) if v.is_object() || v.is_array() => {
                                strip(&mut v);
                                v.to_string()
                            }
                            _ => t,
                        }
                    }
                    rusqlite::types::ValueRef::Blob(b) => format!("blob:{}", digest(b)),
                };
                // `id` columns count insertions, not results.
                if *pk && col != "id" {
                    key.push(text.clone());
                }
                if col != "id" {
                    body.push(format!("{col}={text}"));
                }
            }
            if kept.iter().any(|(c, _)| c == "id") {
                key.push(body.join(";"));
            }
            out.insert(key.join("/"), body.join(";"));
        }
    }
    files(&data.join("models"), data, &mut out);
    if let Ok(reports) = std::fs::read_dir(data.join("reports")) {
        for r in reports {
            let path = r.unwrap().path().join("results.json");
            if let Ok(text) = std::fs::read_to_string(&path) {
                let mut v: Value = serde_json::from_str(&text).unwrap();
                strip(&mut v);
                out.insert(rel(&path, data), v.to_string());
            }
        }
    }
    out
}

fn rel(path: &Path, data: &Path) -> String {
    path.strip_prefix(data).unwrap().display().to_string()
}

/// Files under `dir`, skipping checkpoint directories (their slot in use depends on
/// how many checkpoints a run wrote, not on what it computed).
fn files(dir: &Path, data: &Path, out: &mut BTreeMap<String, String>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    if dir.join("state.json").is_file() {
        return;
    }
    for e in entries {
        let path = e.unwrap().path();
        if path.is_dir() {
            files(&path, data, out);
        } else if !path.to_string_lossy().ends_with(".tmp") {
            let bytes = std::fs::read(&path).unwrap();
            out.insert(rel(&path, data), format!("file:{}", digest(&bytes)));
        }
    }
}

/// FNV-1a, 64 bits: enough to tell byte sequences apart in a comparison.
fn digest(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}:{}", bytes.len())
}

fn submit(s: &Server, job: &Value) -> i64 {
    let posted = s.post("/api/jobs", job);
    assert_eq!(posted.status, 202, "{}", posted.text());
    posted.json()["id"].as_i64().unwrap()
}

fn wait_running(s: &Server, id: i64) {
    let t0 = Instant::now();
    loop {
        let job = s.get(&format!("/api/jobs/{id}")).json();
        if job["status"] != "queued" {
            return;
        }
        assert!(t0.elapsed() < JOB_TIMEOUT, "job {id} never started");
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Process ids whose parent is `pid`.
fn children(pid: u32) -> Vec<u32> {
    let mut out = Vec::new();
    for e in std::fs::read_dir("/proc").unwrap().flatten() {
        let Ok(child) = e.file_name().to_string_lossy().parse::<u32>() else {
            continue;
        };
        let Ok(stat) = std::fs::read_to_string(e.path().join("stat")) else {
            continue;
        };
        // pid (comm) state ppid ...: comm may hold spaces, so split after the ')'.
        let ppid = stat
            .rsplit_once(')')
            .and_then(|(_, rest)| rest.split_whitespace().nth(1))
            .and_then(|p| p.parse::<u32>().ok());
        if ppid == Some(pid) {
            out.push(child);
        }
    }
    out
}

fn sigkill(pids: &[u32]) {
    if pids.is_empty() {
        return;
    }
    let status = std::process::Command::new("kill")
        .arg("-KILL")
        .args(pids.iter().map(|p| p.to_string()))
        .status()
        .expect("kill runs");
    assert!(status.success(), "kill -KILL {pids:?}");
}

fn first_difference(a: &BTreeMap<String, String>, b: &BTreeMap<String, String>) -> String {
    for (k, v) in a {
        match b.get(k) {
            None => return format!("`{k}` only in the uninterrupted run"),
            Some(w) if w != v => return format!("`{k}`:\n  straight {v}\n  resumed  {w}"),
            _ => {}
        }
    }
    for k in b.keys() {
        if !a.contains_key(k) {
            return format!("`{k}` only in the resumed run");
        }
    }
    "none".into()
}

/// Runs `job` straight and killed-then-resumed from copies of the directory that
/// `prepare` fills, and compares the two.
fn kill_and_resume(case: &str, seed: u64, prepare: impl Fn(&Path), job: Value) {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let root = tempfile::tempdir().unwrap();
    let base: PathBuf = root.path().join("base");
    std::fs::create_dir_all(&base).unwrap();
    prepare(&base);
    let (straight, killed) = (root.path().join("straight"), root.path().join("killed"));
    copy_dir(&base, &straight);
    copy_dir(&base, &killed);

    // The uninterrupted run.
    let s = Server::start(&straight, &[]);
    let id = submit(&s, &job);
    wait_running(&s, id);
    let t0 = Instant::now();
    let done = s.wait_job(id, JOB_TIMEOUT);
    let wall = t0.elapsed();
    assert_eq!(
        (&done["status"], &done["error"]),
        (&json!("done"), &Value::Null),
        "{case}: {done}"
    );
    s.kill();
    let want = fingerprint(&straight);
    // The fingerprint is all that is compared: the directory's disk space is freed
    // before the second run writes its own.
    std::fs::remove_dir_all(&straight).unwrap();

    // The same job, killed (server and child together) at a random moment.
    let fraction = ChaCha8Rng::seed_from_u64(seed).random_range(0.15..0.6);
    let s = Server::start(&killed, &[]);
    let id = submit(&s, &job);
    wait_running(&s, id);
    std::thread::sleep(wall.mul_f64(fraction));
    let before = s.get(&format!("/api/jobs/{id}")).json();
    // The status and the error side by side in the comparison itself, which a
    // shortened test log still shows.
    assert_eq!(
        (&before["status"], &before["error"]),
        (&json!("running"), &Value::Null),
        "{case}: the job ended before the kill at {fraction:.2} x {wall:?}; progress: {}",
        before["progress"]
    );
    let stage_pids = children(s.pid());
    sigkill(&[vec![s.pid()], stage_pids.clone()].concat());
    s.kill();
    // The stage processes are gone too (nothing keeps writing behind the restart).
    let t1 = Instant::now();
    while stage_pids
        .iter()
        .any(|p| Path::new(&format!("/proc/{p}")).exists())
    {
        assert!(
            t1.elapsed() < Duration::from_secs(10),
            "{case}: a stage survived"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    let kept = fingerprint(&killed);

    let s = Server::start(&killed, &[]);
    let job_now = s.get(&format!("/api/jobs/{id}")).json();
    assert_eq!(job_now["status"], "interrupted", "{case}: {job_now}");
    let resumed = s.post(&format!("/api/jobs/{id}/resume"), &json!({}));
    assert!(
        resumed.status == 200 || resumed.status == 202,
        "{case}: {}",
        resumed.text()
    );
    let done = s.wait_job(id, JOB_TIMEOUT);
    assert_eq!(
        (&done["status"], &done["error"]),
        (&json!("done"), &Value::Null),
        "{case}: {done}"
    );
    s.kill();
    let got = fingerprint(&killed);

    let mut committed = 0;
    for (k, v) in &kept {
        if APPEND_ONLY.iter().any(|t| k.starts_with(&format!("{t}/"))) {
            committed += 1;
            assert_eq!(
                got.get(k),
                Some(v),
                "{case}: `{k}` changed or vanished after the resume"
            );
        }
    }
    assert!(
        got == want,
        "{case}: killed at {fraction:.2} x {wall:?} and resumed, the result differs from \
         the uninterrupted run: first difference {}",
        first_difference(&want, &got)
    );
    eprintln!(
        "{case}: killed at {:.1} s of {:.1} s with {committed} append-only rows committed \
         (of {}); resumed to the same {} entries",
        wall.as_secs_f64() * fraction,
        wall.as_secs_f64(),
        want.keys()
            .filter(|k| APPEND_ONLY.iter().any(|t| k.starts_with(&format!("{t}/"))))
            .count(),
        want.len()
    );
}

fn plan(data: &Path, n: &str) {
    dammp(
        data,
        &[
            "plan",
            "--dataset",
            "d",
            "--n",
            n,
            "--seed",
            "3",
            "--r-min",
            "1.0",
            "--r-max",
            "2.5",
        ],
    );
}

fn train_ae(data: &Path, epochs: &str) {
    dammp(
        data,
        &[
            "train-ae",
            "--dataset",
            "d",
            "--model",
            "m",
            "--seed",
            "1",
            "--max-epochs",
            epochs,
        ],
    );
}

fn collect(data: &Path, n: &str) {
    dammp(
        data,
        &[
            "collect",
            "--trials",
            "t",
            "--backend",
            "sim",
            "--n",
            n,
            "--seed",
            "2",
        ],
    );
}

fn train_fm(data: &Path, epochs: &str) {
    dammp(
        data,
        &[
            "train-fm",
            "--model",
            "m",
            "--trials",
            "t",
            "--seed",
            "1",
            "--max-epochs",
            epochs,
        ],
    );
}

#[test]
fn plan_job() {
    kill_and_resume(
        "plan",
        1,
        |_| {},
        json!({"kind": "plan", "params": {"dataset": "d", "n": 400, "seed": 3,
                                          "r_min": 1.0, "r_max": 2.5}}),
    );
}

#[test]
fn train_ae_job() {
    kill_and_resume(
        "train-ae",
        2,
        |d| plan(d, "120"),
        json!({"kind": "train-ae", "params": {"dataset": "d", "model": "m", "seed": 1,
                                              "max_epochs": 300}}),
    );
}

#[test]
fn collect_job() {
    kill_and_resume(
        "collect",
        3,
        |_| {},
        json!({"kind": "collect", "params": {"trials": "t", "backend": "sim", "n": 150,
                                             "seed": 2}}),
    );
}

#[test]
fn train_fm_job() {
    kill_and_resume(
        "train-fm",
        4,
        |d| {
            plan(d, "120");
            train_ae(d, "40");
            collect(d, "16");
        },
        json!({"kind": "train-fm", "params": {"model": "m", "trials": "t", "seed": 1,
                                              "max_epochs": 1500}}),
    );
}

#[test]
fn evaluate_job() {
    kill_and_resume(
        "evaluate",
        5,
        |d| {
            plan(d, "120");
            train_ae(d, "40");
            collect(d, "16");
            train_fm(d, "300");
        },
        json!({"kind": "evaluate", "params": {"model": "m", "backend": "sim",
            "methods": ["dammp", "planning", "planning2", "residual"], "n": 6,
            "seeds": [1, 2, 3], "max_samples": 8}}),
    );
}

#[test]
fn adapt_job() {
    kill_and_resume(
        "adapt",
        8,
        |d| {
            plan(d, "120");
            train_ae(d, "40");
            collect(d, "16");
            train_fm(d, "300");
            dammp(
                d,
                &[
                    "collect",
                    "--trials",
                    "t2",
                    "--backend",
                    "sim",
                    "--n",
                    "8",
                    "--seed",
                    "5",
                    "--r-min",
                    "1.1",
                    "--r-max",
                    "2.4",
                ],
            );
        },
        json!({"kind": "adapt", "params": {"model": "m", "trials": "t2", "epochs": 1500}}),
    );
}

#[test]
fn pipeline_job() {
    kill_and_resume(
        "pipeline",
        6,
        |_| {},
        json!({"kind": "pipeline", "params": {"dataset": "d", "model": "m", "trials": "t",
            "n": 150, "collect_n": 30, "ae_max_epochs": 100, "fm_max_epochs": 500}}),
    );
}

#[test]
fn reproduce_job() {
    kill_and_resume(
        "reproduce",
        7,
        |_| {},
        json!({"kind": "reproduce", "params": {"preset": "quick"}}),
    );
}
