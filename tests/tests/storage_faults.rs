//! Storage faults under the real `dammp serve`: a full file system, a read-only data
//! directory, a database locked by another process, a damaged database file and
//! missing or damaged model files. Each gives a clear error in the API's error shape,
//! the server stays up for what still works, and nothing else is damaged.
//!
//! The full and read-only file systems are real mounts (a small tmpfs, a read-only
//! bind mount), so these two cases need the right to mount (root in the CI container);
//! where mounting is refused they say so on stderr and check nothing.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use dammp_tests::server::{database_digest, Answer, Server};
use serde_json::{json, Value};

fn dammp(data: &Path, args: &[&str]) {
    dammp_tests::dammp().data(data).args(args).run().success();
}

/// A mount that is undone when dropped.
struct Mount(PathBuf);

impl Mount {
    fn run(args: &[&str]) -> bool {
        Command::new("mount")
            .args(args)
            .status()
            .is_ok_and(|s| s.success())
    }

    /// A tmpfs of `size` (mount's syntax, e.g. `2m`) at `at`.
    fn tmpfs(at: &Path, size: &str) -> Option<Mount> {
        std::fs::create_dir_all(at).unwrap();
        let opts = format!("size={size}");
        Self::run(&["-t", "tmpfs", "-o", &opts, "tmpfs", at.to_str().unwrap()])
            .then(|| Mount(at.to_path_buf()))
    }

    /// `from` seen read-only at `at`.
    fn read_only(from: &Path, at: &Path) -> Option<Mount> {
        std::fs::create_dir_all(at).unwrap();
        let (f, a) = (from.to_str().unwrap(), at.to_str().unwrap());
        if !Self::run(&["--bind", f, a]) {
            return None;
        }
        let m = Mount(at.to_path_buf());
        Self::run(&["-o", "remount,bind,ro", a]).then_some(m)
    }
}

impl Drop for Mount {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg("-l").arg(&self.0).status();
    }
}

fn skip(what: &str) {
    eprintln!("{what}: mounting is not permitted here; this case checks nothing");
}

fn assert_fault(what: &str, a: &Answer, status: u16, kind: &str, data: &Path) {
    assert_eq!(a.status, status, "{what}: {}", a.text());
    let v = a.json();
    assert_eq!(v["error"]["kind"], kind, "{what}: {v}");
    let msg = v["error"]["message"].as_str().unwrap_or("");
    assert!(msg.len() > 20, "{what}: no explanation: {v}");
    let dir = data.display().to_string();
    assert!(
        !msg.contains(&dir),
        "{what}: the message shows the data directory: {msg}"
    );
}

fn health_and_reads(s: &Server, what: &str) {
    for path in [
        "/api/health",
        "/api/datasets",
        "/api/models",
        "/api/trials",
        "/",
    ] {
        let a = s.get(path);
        assert_eq!(a.status, 200, "{what}: GET {path}: {}", a.text());
    }
}

fn throws_of(s: &Server, dataset: &str) -> Value {
    let a = s.get(&format!("/api/datasets/{dataset}/throws?limit=500"));
    assert_eq!(a.status, 200, "{}", a.text());
    a.json()["throws"].clone()
}

fn integrity_ok(db: &Path) {
    let conn = rusqlite::Connection::open(db).unwrap();
    let verdict: String = conn
        .query_row("PRAGMA integrity_check", [], |r| r.get(0))
        .unwrap();
    assert_eq!(verdict, "ok", "{}", db.display());
}

const PLANNING_THROW: &str = r#"{"r": 1.7, "method": "planning", "backend": "sim", "seed": 1}"#;

#[test]
fn a_full_file_system_refuses_writes_keeps_what_was_stored_and_recovers() {
    let root = tempfile::tempdir().unwrap();
    let data = root.path().join("small");
    let Some(_mount) = Mount::tmpfs(&data, "6m") else {
        return skip("full file system");
    };
    let s = Server::start(&data, &[]);
    let job = s.post(
        "/api/jobs",
        &json!({"kind": "plan", "params": {"dataset": "d", "n": 12, "seed": 1}}),
    );
    let id = job.json()["id"].as_i64().unwrap();
    assert_eq!(s.wait_job(id, Duration::from_secs(300))["status"], "done");
    let kept = throws_of(&s, "d");

    // Fill the file system with 64 KiB pieces, then free two: room for the job's own
    // status rows, not for a batch of planned throws.
    let mut pieces = Vec::new();
    for i in 0.. {
        let path = data.join(format!("filler-{i}"));
        if std::fs::write(&path, vec![0u8; 64 * 1024]).is_err() {
            let _ = std::fs::remove_file(&path);
            break;
        }
        pieces.push(path);
    }
    assert!(pieces.len() > 10, "the tmpfs filled too early");
    for p in pieces.drain(..2) {
        std::fs::remove_file(p).unwrap();
    }

    let throw = s.post_raw("/api/throws", PLANNING_THROW.as_bytes());
    assert_fault("throw on a full disk", &throw, 507, "storage_full", &data);
    let job = s.post(
        "/api/jobs",
        &json!({"kind": "plan", "params": {"dataset": "more", "n": 200, "seed": 2}}),
    );
    let failed = if job.status == 202 {
        let id = job.json()["id"].as_i64().unwrap();
        let j = s.wait_job(id, Duration::from_secs(300));
        assert_eq!(j["status"], "failed", "{j}");
        let msg = j["error"].as_str().unwrap_or("");
        assert!(msg.contains("full"), "the job's error names the cause: {j}");
        Some(id)
    } else {
        assert_fault("job on a full disk", &job, 507, "storage_full", &data);
        None
    };
    health_and_reads(&s, "full disk");
    assert_eq!(
        throws_of(&s, "d"),
        kept,
        "stored throws changed on a full disk"
    );

    // Space again: the same server stores, and the failed job resumes to completion.
    for p in pieces {
        std::fs::remove_file(p).unwrap();
    }
    let throw = s.post_raw("/api/throws", PLANNING_THROW.as_bytes());
    assert_eq!(throw.status, 201, "{}", throw.text());
    if let Some(id) = failed {
        let r = s.post(&format!("/api/jobs/{id}/resume"), &json!({}));
        assert!(r.status == 200 || r.status == 202, "{}", r.text());
        assert_eq!(s.wait_job(id, Duration::from_secs(300))["status"], "done");
        assert_eq!(s.get("/api/datasets/more").json()["accepted"], 200);
    }
    assert_eq!(throws_of(&s, "d"), kept);
    s.kill();
    integrity_ok(&data.join("dammp.sqlite"));
}

#[test]
fn a_read_only_data_directory_serves_reads_and_refuses_writes() {
    let root = tempfile::tempdir().unwrap();
    let src = root.path().join("src");
    dammp(&src, &["plan", "--dataset", "d", "--n", "6", "--seed", "1"]);
    let before = database_digest(&src.join("dammp.sqlite"));
    let ro = root.path().join("ro");
    let Some(mount) = Mount::read_only(&src, &ro) else {
        return skip("read-only data directory");
    };
    assert!(
        std::fs::write(ro.join("probe"), b"x").is_err(),
        "the bind mount is writable"
    );

    let s = Server::start(&ro, &[]);
    health_and_reads(&s, "read-only");
    assert_eq!(throws_of(&s, "d").as_array().unwrap().len(), 6);
    assert_eq!(s.get("/api/datasets/d/throws/0/export").status, 200);
    let throw = s.post_raw("/api/throws", PLANNING_THROW.as_bytes());
    assert_fault("throw", &throw, 503, "storage_read_only", &ro);
    let job = s.post(
        "/api/jobs",
        &json!({"kind": "plan", "params": {"dataset": "e", "n": 3}}),
    );
    assert_fault("job", &job, 503, "storage_read_only", &ro);
    health_and_reads(&s, "read-only, after the refusals");
    s.kill();
    drop(mount);
    assert_eq!(database_digest(&src.join("dammp.sqlite")), before);
}

#[test]
fn a_database_locked_by_another_process_answers_busy_and_recovers() {
    let root = tempfile::tempdir().unwrap();
    let data = root.path().join("data");
    dammp(
        &data,
        &["plan", "--dataset", "d", "--n", "4", "--seed", "1"],
    );
    let s = Server::start(&data, &[]);
    let kept = throws_of(&s, "d");

    let other = rusqlite::Connection::open(data.join("dammp.sqlite")).unwrap();
    other.execute_batch("BEGIN EXCLUSIVE").unwrap();
    // Reads go on while the lock is held (WAL readers do not wait for writers).
    let t0 = Instant::now();
    assert_eq!(throws_of(&s, "d"), kept);
    health_and_reads(&s, "locked");
    assert!(
        t0.elapsed() < Duration::from_secs(5),
        "reads waited for the lock"
    );
    let throw = s.post_raw("/api/throws", PLANNING_THROW.as_bytes());
    assert_fault("throw", &throw, 503, "storage_busy", &data);
    let job = s.post(
        "/api/jobs",
        &json!({"kind": "plan", "params": {"dataset": "e", "n": 3}}),
    );
    assert_fault("job", &job, 503, "storage_busy", &data);
    other.execute_batch("ROLLBACK").unwrap();
    drop(other);

    let throw = s.post_raw("/api/throws", PLANNING_THROW.as_bytes());
    assert_eq!(throw.status, 201, "{}", throw.text());
    assert_eq!(throws_of(&s, "d"), kept);
    s.kill();
    integrity_ok(&data.join("dammp.sqlite"));
}

#[test]
fn a_damaged_database_file_stops_the_server_with_a_clear_error_and_stays_as_it_was() {
    let root = tempfile::tempdir().unwrap();
    let good = root.path().join("good");
    dammp(
        &good,
        &["plan", "--dataset", "d", "--n", "4", "--seed", "1"],
    );
    let bytes = std::fs::read(good.join("dammp.sqlite")).unwrap();
    assert!(bytes.len() > 8192);
    let mut header = bytes.clone();
    header[..16].copy_from_slice(b"not a database!\0");
    let mut pages = bytes.clone();
    for b in &mut pages[4096..8192] {
        *b = 0xA5;
    }
    for (what, damaged, expect) in [
        ("truncated", bytes[..bytes.len() / 3].to_vec(), "malformed"),
        ("header overwritten", header, "not a database"),
        ("a page overwritten", pages, "malformed"),
    ] {
        let dir = root.path().join(what.replace(' ', "-"));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("dammp.sqlite"), &damaged).unwrap();
        let out = Command::new(dammp_tests::dammp_bin())
            .args([
                "serve",
                "--addr",
                "127.0.0.1:0",
                "--bootstrap",
                "off",
                "--data",
            ])
            .arg(&dir)
            .output()
            .unwrap();
        let text = format!(
            "{}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(!out.status.success(), "{what}: the server started: {text}");
        assert!(
            text.contains(expect) && text.contains("is damaged") && text.contains("backup"),
            "{what}: unclear error: {text}"
        );
        assert_eq!(
            std::fs::read(dir.join("dammp.sqlite")).unwrap(),
            damaged,
            "{what}: the damaged file was changed"
        );
    }
}

#[test]
fn missing_or_damaged_model_files_fail_that_model_only() {
    let root = tempfile::tempdir().unwrap();
    let data = root.path().join("data");
    dammp(
        &data,
        &["plan", "--dataset", "d", "--n", "80", "--seed", "1"],
    );
    dammp(
        &data,
        &[
            "collect",
            "--trials",
            "t",
            "--backend",
            "sim",
            "--n",
            "12",
            "--seed",
            "2",
        ],
    );
    for m in ["good", "bad-ae", "no-flow"] {
        dammp(
            &data,
            &[
                "train-ae",
                "--dataset",
                "d",
                "--model",
                m,
                "--max-epochs",
                "20",
            ],
        );
        dammp(
            &data,
            &[
                "train-fm",
                "--model",
                m,
                "--trials",
                "t",
                "--max-epochs",
                "100",
            ],
        );
    }
    std::fs::write(
        data.join("models/bad-ae/autoencoder.safetensors"),
        b"garbage",
    )
    .unwrap();
    std::fs::remove_file(data.join("models/no-flow/flow.safetensors")).unwrap();

    let s = Server::start(&data, &[]);
    let trials = || s.get("/api/trials").json()["total"].clone();
    let before = trials();
    let dammp_throw = |m: &str| {
        s.post(
            "/api/throws",
            &json!({"r": 1.7, "method": "dammp", "model": m, "backend": "sim", "seed": 1}),
        )
    };
    for m in ["bad-ae", "no-flow"] {
        let a = dammp_throw(m);
        assert_fault(m, &a, 503, "model_damaged", &data);
        assert!(
            a.text().contains(m),
            "{m}: the message names the model: {}",
            a.text()
        );
    }
    let latents = s.get("/api/models/bad-ae/latents");
    assert_fault("latents", &latents, 503, "model_damaged", &data);
    let samples = s.get("/api/models/no-flow/samples?r=1.7");
    assert_fault("samples", &samples, 503, "model_damaged", &data);
    assert_eq!(trials(), before, "a refused throw stored a trial");
    // Everything else still works.
    health_and_reads(&s, "damaged models");
    assert_eq!(dammp_throw("good").status, 201);
    assert_eq!(s.get("/api/models/good/latents").status, 200);
    assert_eq!(
        s.post_raw("/api/throws", PLANNING_THROW.as_bytes()).status,
        201
    );
    let listed = s.get("/api/models").json();
    assert_eq!(listed["models"].as_array().unwrap().len(), 3, "{listed}");
}
