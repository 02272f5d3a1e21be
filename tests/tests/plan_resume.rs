//! `dammp plan` killed mid-run and started again ends with exactly N throws, none
//! duplicated or lost, identical to a dataset planned in one go on one thread.

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use dammp_tests::{dammp_bin, run_dammp};
use serde_json::Value;

const N: usize = 120;

fn plan_args<'a>(dataset: &'a str, data: &'a str) -> Vec<&'a str> {
    vec![
        "plan",
        "--dataset",
        dataset,
        "--n",
        "120",
        "--seed",
        "3",
        "--batch",
        "4",
        "--data",
        data,
        "--json",
    ]
}

fn accepted(dataset: &str, data: &str) -> usize {
    let (code, out) = run_dammp(&["dataset", "show", dataset, "--data", data, "--json"]);
    if code != 0 {
        return 0;
    }
    let v: Value = serde_json::from_str(out.trim()).unwrap();
    v["accepted"].as_u64().unwrap() as usize
}

fn throws(dataset: &str, data: &str) -> Vec<Value> {
    let (code, out) = run_dammp(&[
        "dataset", "throws", dataset, "--limit", "1000", "--data", data, "--json",
    ]);
    assert_eq!(code, 0, "{out}");
    let v: Value = serde_json::from_str(out.trim()).unwrap();
    v["throws"].as_array().unwrap().clone()
}

#[test]
fn killed_plan_resumes_to_exactly_n_identical_throws() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().to_str().unwrap();

    // Interrupted run on two threads: killed once some batches are committed.
    let log = dir.path().join("interrupted.stderr");
    let mut child = Command::new(dammp_bin())
        .args(plan_args("resumed", data))
        .env("RAYON_NUM_THREADS", "2")
        .stdout(Stdio::null())
        .stderr(std::fs::File::create(&log).unwrap())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while accepted("resumed", data) < 12 {
        if let Some(status) = child.try_wait().unwrap() {
            panic!(
                "dammp plan exited early with {status}: {}",
                std::fs::read_to_string(&log).unwrap_or_default()
            );
        }
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "no progress: {:?}",
            run_dammp(&["dataset", "show", "resumed", "--data", data, "--json"])
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let partial = accepted("resumed", data);
    assert!(
        partial < N,
        "the run finished before it could be killed ({partial})"
    );

    // Resume to the end.
    let mut args = plan_args("resumed", data);
    args.retain(|a| *a != "--json");
    let out = Command::new(dammp_bin())
        .args(&args)
        .env("RAYON_NUM_THREADS", "2")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(accepted("resumed", data), N);

    // Reference in one go, one thread.
    let out = Command::new(dammp_bin())
        .args(plan_args("reference", data))
        .env("RAYON_NUM_THREADS", "1")
        .output()
        .unwrap();
    assert!(out.status.success());
    let last: Value = serde_json::from_str(
        String::from_utf8(out.stdout)
            .unwrap()
            .lines()
            .last()
            .unwrap(),
    )
    .unwrap();
    assert_eq!(last["event"], "done");
    assert_eq!(last["accepted"], N);

    let a = throws("resumed", data);
    let b = throws("reference", data);
    assert_eq!(a.len(), N);
    let indices: Vec<u64> = a.iter().map(|t| t["index"].as_u64().unwrap()).collect();
    assert_eq!(indices, (0..N as u64).collect::<Vec<_>>());
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x["params"], y["params"], "throw {} differs", x["index"]);
        assert_eq!(x["target"], y["target"]);
    }

    // Running again with nothing missing adds nothing.
    let (code, out) = run_dammp(&plan_args("resumed", data));
    assert_eq!(code, 0);
    let last: Value = serde_json::from_str(out.lines().last().unwrap()).unwrap();
    assert_eq!(last["added"], 0);

    // Other settings under the same name are refused and change nothing.
    let (code, out) = run_dammp(&[
        "plan",
        "--dataset",
        "resumed",
        "--n",
        "120",
        "--seed",
        "4",
        "--data",
        data,
        "--json",
    ]);
    assert_ne!(code, 0);
    assert!(out.contains("different settings"), "{out}");
    assert_eq!(accepted("resumed", data), N);
}
