//! `dammp serve` killed with SIGKILL while a plan job runs: after a restart every
//! committed throw is still there, the job is shown as interrupted, and resuming it
//! completes the dataset to exactly N throws with no duplicates.

use std::collections::BTreeMap;
use std::time::{Duration, Instant};

use dammp_tests::server::Server;
use serde_json::{json, Value};

const N: u64 = 400;

fn all_throws(s: &Server) -> BTreeMap<u64, Value> {
    let mut out = BTreeMap::new();
    let mut offset = 0;
    loop {
        let v = s
            .get(&format!(
                "/api/datasets/big/throws?offset={offset}&limit=500"
            ))
            .json();
        let rows = v["throws"].as_array().unwrap().clone();
        if rows.is_empty() {
            return out;
        }
        offset += rows.len();
        for r in rows {
            let i = r["index"].as_u64().unwrap();
            assert!(out.insert(i, r).is_none(), "throw {i} listed twice");
        }
    }
}

#[test]
fn killed_server_keeps_committed_throws_and_resumes_the_job() {
    let dir = tempfile::tempdir().unwrap();
    let s = Server::start(dir.path(), &[]);
    let posted = s.post(
        "/api/jobs",
        &json!({"kind": "plan", "params": {"dataset": "big", "n": N, "seed": 5}}),
    );
    assert_eq!(posted.status, 202, "{}", posted.text());
    let id = posted.json()["id"].as_i64().unwrap();

    // Wait until some throws are committed, then kill the server mid-job.
    let t0 = Instant::now();
    let committed = loop {
        let a = s.get("/api/datasets/big");
        if a.status == 200 {
            let n = a.json()["accepted"].as_u64().unwrap();
            if n > 0 {
                break n;
            }
        }
        assert!(
            t0.elapsed() < Duration::from_secs(120),
            "no throws committed"
        );
        std::thread::sleep(Duration::from_millis(100));
    };
    assert!(
        committed < N,
        "the job finished before the kill ({committed})"
    );
    s.kill();

    // Give the orphaned planner its moment to notice and exit.
    std::thread::sleep(Duration::from_millis(1500));
    let s = Server::start(dir.path(), &[]);
    let job = s.get(&format!("/api/jobs/{id}")).json();
    assert_eq!(job["status"], "interrupted", "{job}");
    let kept = all_throws(&s);
    assert!(
        kept.len() as u64 >= committed,
        "{} < {committed}",
        kept.len()
    );

    let resumed = s.post(&format!("/api/jobs/{id}/resume"), &json!({}));
    assert!(
        resumed.status == 200 || resumed.status == 202,
        "{}",
        resumed.text()
    );
    let job = s.wait_job(id, Duration::from_secs(300));
    assert_eq!(job["status"], "done", "{job}");

    let after = all_throws(&s);
    assert_eq!(after.len() as u64, N);
    assert_eq!(
        after.keys().copied().collect::<Vec<_>>(),
        (0..N).collect::<Vec<_>>()
    );
    for (i, t) in &kept {
        assert_eq!(&after[i], t, "throw {i} changed after the resume");
    }
    let summary = s.get("/api/datasets/big").json();
    assert_eq!(summary["accepted"].as_u64().unwrap(), N, "{summary}");
}
