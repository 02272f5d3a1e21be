//! The real-arm seam end to end through the binary: plan, export a throw as
//! `dammp.joint_trajectory.v1`, play it on a backend as another controller would, post
//! the measured landing back, and find it stored as a trial.

use dammp_tests::run_dammp;
use serde_json::Value;

fn json(args: &[&str]) -> (i32, Value) {
    let (code, out) = run_dammp(args);
    let last = out.lines().last().unwrap_or("");
    (
        code,
        serde_json::from_str(last).unwrap_or_else(|e| panic!("{e}: {out}")),
    )
}

#[test]
fn export_execute_and_import_a_measured_landing() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().to_str().unwrap();
    let (code, _) = json(&[
        "plan",
        "--dataset",
        "d",
        "--n",
        "3",
        "--seed",
        "2",
        "--r-min",
        "1.5",
        "--r-max",
        "2.0",
        "--data",
        data,
        "--json",
    ]);
    assert_eq!(code, 0);

    // Export to stdout: the documented keys.
    let (code, file) = run_dammp(&[
        "export-trajectory",
        "--dataset",
        "d",
        "--index",
        "1",
        "--data",
        data,
    ]);
    assert_eq!(code, 0);
    let v: Value = serde_json::from_str(&file).unwrap();
    for key in [
        "format",
        "robot",
        "base_in_world",
        "joint_names",
        "rate_hz",
        "release_step",
        "positions",
        "velocities",
        "tcp",
        "ring_in_tcp",
        "ring",
        "target",
        "planned_release",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["format"], "dammp.joint_trajectory.v1");
    assert_eq!(v["robot"], "assets/robots/a1/a1.urdf");
    let rows = v["positions"].as_array().unwrap().len();
    assert!(v["release_step"].as_u64().unwrap() < rows as u64);

    // Another controller plays it; the kinematic model lands on the target.
    let path = dir.path().join("throw.json");
    let (code, _) = json(&[
        "export-trajectory",
        "--dataset",
        "d",
        "--index",
        "1",
        "--out",
        path.to_str().unwrap(),
        "--data",
        data,
        "--json",
    ]);
    assert_eq!(code, 0);
    let (code, run) = json(&[
        "execute",
        "--trajectory",
        path.to_str().unwrap(),
        "--backend",
        "kinematic",
        "--drag",
        "off",
        "--seed",
        "0",
        "--json",
    ]);
    assert_eq!(code, 0);
    assert!(run["error_m"].as_f64().unwrap() < 0.01, "{run}");
    assert_eq!(run["target"], v["target"]);

    // A trajectory inside every joint limit whose arm lies folded into the table (upper
    // arm up, forearm bent down onto the table top) is refused before any backend runs
    // it: the collision check, not only the limits.
    let mut folded = v.clone();
    let rows_q = folded["positions"].as_array().unwrap().len();
    folded["positions"] = serde_json::json!(vec![[0.0, 1.2, 0.0, 0.0, 0.0, 0.0]; rows_q]);
    folded["velocities"] = serde_json::json!(vec![[0.0; 6]; rows_q]);
    let folded_path = dir.path().join("folded.json");
    std::fs::write(&folded_path, folded.to_string()).unwrap();
    for backend in ["kinematic", "sim"] {
        let (code, err) = json(&[
            "execute",
            "--trajectory",
            folded_path.to_str().unwrap(),
            "--backend",
            backend,
            "--seed",
            "0",
            "--json",
        ]);
        assert_ne!(code, 0, "{err}");
        assert_eq!(err["error"]["kind"], "unsafe_trajectory", "{err}");
        let message = err["error"]["message"].as_str().unwrap();
        assert!(message.contains("table"), "{message}");
    }

    // The camera's landing comes back as a hardware trial.
    let landing = format!("{},{}", v["target"][0].as_f64().unwrap() - 0.03, 0.02);
    let (code, imported) = json(&[
        "import-landing",
        "--trials",
        "lab",
        "--dataset",
        "d",
        "--index",
        "1",
        "--landing",
        &landing,
        "--data",
        data,
        "--json",
    ]);
    assert_eq!(code, 0, "{imported}");
    assert_eq!(imported["success"], true);
    assert!((imported["error_m"].as_f64().unwrap() - (0.03f64.hypot(0.02))).abs() < 1e-9);
    let (code, listed) = json(&["trials", "lab", "--data", data, "--json"]);
    assert_eq!(code, 0);
    assert_eq!(listed["count"], 1);
    assert_eq!(listed["rows"][0]["backend"], "hardware");

    // Bad input changes nothing.
    let (code, err) = json(&[
        "import-landing",
        "--trials",
        "lab",
        "--dataset",
        "d",
        "--index",
        "99",
        "--landing",
        "1,0",
        "--data",
        data,
        "--json",
    ]);
    assert_ne!(code, 0);
    assert_eq!(err["error"]["kind"], "not_found");
    let (code, _) = json(&[
        "import-landing",
        "--trials",
        "lab",
        "--dataset",
        "d",
        "--index",
        "1",
        "--landing",
        "1,inf",
        "--data",
        data,
        "--json",
    ]);
    assert_ne!(code, 0);
    let (_, listed) = json(&["trials", "lab", "--data", data, "--json"]);
    assert_eq!(listed["count"], 1);
}
