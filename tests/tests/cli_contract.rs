//! The JSON keys and exit codes of the robot and calibration commands that scripts
//! rely on, and the server's default address (loopback).

use dammp_tests::run_dammp;
use serde_json::Value;

fn json(args: &[&str]) -> (i32, Value) {
    let (code, out) = run_dammp(args);
    (
        code,
        serde_json::from_str(out.trim()).unwrap_or_else(|e| panic!("{e}: {out}")),
    )
}

#[test]
fn robot_info_lists_joints_limits_and_tcp() {
    let (code, v) = json(&["robot", "info", "--json"]);
    assert_eq!(code, 0);
    let joints = v["joints"].as_array().unwrap();
    assert_eq!(joints.len(), 6);
    assert_eq!(joints[0]["name"], "arm_joint1");
    assert_eq!(joints[3]["acceleration_limit"], 15.0);
    assert_eq!(v["tcp"]["link"], "tcp");
}

#[test]
fn fk_then_ik_round_trip_through_the_cli() {
    // Global flags are accepted before the subcommand too.
    let (code, fk) = json(&["--json", "robot", "fk", "--q", "0.3,1.2,-1.0,0.5,0.4,-0.2"]);
    assert_eq!(code, 0);
    let p: Vec<f64> = serde_json::from_value(fk["tcp"]["position"].clone()).unwrap();
    let quat: Vec<f64> = serde_json::from_value(fk["tcp"]["quaternion_xyzw"].clone()).unwrap();
    assert_eq!(quat.len(), 4);
    assert!(fk["links"]["arm_seg3"]["position"].is_array());
    let rpy: Vec<f64> = serde_json::from_value(fk["tcp"]["rpy"].clone()).unwrap();
    let pose = format!(
        "{},{},{},{},{},{}",
        p[0], p[1], p[2], rpy[0], rpy[1], rpy[2]
    );
    let (code, ik) = json(&["robot", "ik", "--pose", &pose, "--json"]);
    assert_eq!(code, 0, "{ik}");
    let q: Vec<f64> = serde_json::from_value(ik["q"].clone()).unwrap();
    let arg = q
        .iter()
        .map(|v| v.to_string())
        .collect::<Vec<_>>()
        .join(",");
    let (_, back) = json(&["robot", "fk", "--q", &arg, "--json"]);
    let p2: Vec<f64> = serde_json::from_value(back["tcp"]["position"].clone()).unwrap();
    for i in 0..3 {
        assert!((p[i] - p2[i]).abs() < 1e-6);
    }
}

#[test]
fn errors_are_json_objects_with_non_zero_exit() {
    let (code, v) = json(&["robot", "ik", "--pose", "3,0,1,0,0,0", "--json"]);
    assert_ne!(code, 0);
    assert_eq!(v["error"]["kind"], "no_solution");
    assert!(v["error"]["message"]
        .as_str()
        .unwrap()
        .contains("no solution"));
    let (code, v) = json(&["robot", "fk", "--q", "1,2,3", "--json"]);
    assert_ne!(code, 0);
    assert_eq!(v["error"]["kind"], "invalid_input");
    let (code, v) = json(&["robot", "fk", "--q", "0,5,0,0,0,0", "--json"]);
    assert_ne!(code, 0);
    assert!(v["error"]["message"].as_str().unwrap().contains("limits"));
}

#[test]
fn calibrate_reality_prints_the_spreads_their_ranges_and_the_baselines() {
    // A short run: 3 plans of each of two plan seeds, each seed's first repeated twice,
    // 2 baseline targets (the full run is the `reality_calibration` test and the
    // command's defaults).
    let args = [
        "calibrate-reality",
        "--json",
        "--plans",
        "3",
        "--repeats",
        "2",
        "--seed",
        "1,2",
        "--seeds",
        "1",
        "--targets",
        "2",
    ];
    let (code, v) = json(&args);
    assert_eq!(code, 0, "{v}");
    assert!(v["version"].as_u64().unwrap() >= 2);
    for key in ["bias_m", "plan_spread_m", "repeat_spread_m"] {
        let x = v["spreads"][key].as_f64().unwrap();
        assert!(x.is_finite() && x >= 0.0, "{key} {x}");
    }
    assert_eq!(v["spreads"]["config"]["seeds"], serde_json::json!([1, 2]));
    let seen = |key: &str| v["spreads"][key].as_array().unwrap().len();
    let not_seen = v["spreads"]["not_seen"].as_u64().unwrap() as usize;
    assert_eq!(
        seen("plan_errors_m") + seen("repeat_errors_m") + not_seen,
        10
    );
    assert_eq!(v["ranges"]["plan_spread_m"]["min"], 0.12);
    assert!(v["in_range"].is_boolean());
    let b = &v["baselines"];
    assert_eq!(b["targets"], 2);
    for m in ["planning", "planning2", "residual"] {
        let r = b[m].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&r), "{m} {r}");
    }
    assert!(b["planning"].as_f64() <= b["planning2"].as_f64());
    // Bad input: a clear error, exit code 2.
    for bad in [
        &["--plans", "1"][..],
        &["--seed", "1,1"],
        &["--seed", "one"],
    ] {
        let (code, v) = json(&[&["calibrate-reality", "--json"][..], bad].concat());
        assert_eq!(code, 2, "{bad:?}");
        assert_eq!(v["error"]["kind"], "invalid_input", "{bad:?}");
    }
}

#[test]
fn serve_listens_on_loopback_unless_told_otherwise() {
    use std::io::{BufRead, BufReader};
    let dir = tempfile::tempdir().unwrap();
    let mut child = std::process::Command::new(dammp_tests::dammp_bin())
        .args(["--json", "serve", "--bootstrap", "off", "--data"])
        .arg(dir.path())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    let _ = child.kill();
    let _ = child.wait();
    // Either it listens on the default address, or that port is taken and the error
    // names the address it tried: loopback in both cases.
    let v: Value = serde_json::from_str(&line).unwrap_or_else(|e| panic!("{e}: {line}"));
    let shown = if v["event"] == "listening" {
        v["url"].as_str().unwrap().to_string()
    } else {
        v["error"]["message"].as_str().unwrap().to_string()
    };
    assert!(shown.contains("127.0.0.1:8080"), "{line}");
}

#[test]
fn serve_refuses_an_allowed_host_that_is_no_host_name() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().to_str().unwrap();
    for bad in ["http://lab.example", "a b", "lab.example/x"] {
        let (code, v) = json(&[
            "--json",
            "serve",
            "--bootstrap",
            "off",
            "--data",
            d,
            "--allowed-host",
            bad,
        ]);
        assert_eq!(code, 2, "--allowed-host {bad:?}: {v}");
        assert_eq!(v["error"]["kind"], "invalid_input", "{v}");
        assert!(
            v["error"]["message"]
                .as_str()
                .unwrap()
                .contains("--allowed-host"),
            "{v}"
        );
    }
    // Nothing was created in the data directory.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}
