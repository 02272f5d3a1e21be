//! End to end through the binary at toy scale: plan -> train-ae (interrupted, then
//! resumed) -> collect -> train-fm -> adapt (interrupted, then resumed) -> throw, with
//! the JSON contract of each step.

use std::path::Path;

use serde_json::Value;

/// `dammp --data DATA --json ARGS`: its result object (or error object).
fn dammp(data: &Path, args: &[&str]) -> Value {
    dammp_tests::dammp()
        .data(data)
        .json()
        .args(args)
        .run()
        .json()
}

#[test]
fn quick_pipeline_runs_end_to_end() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path();
    let plan = dammp(
        data,
        &[
            "plan",
            "--dataset",
            "d",
            "--n",
            "48",
            "--seed",
            "1",
            "--r-min",
            "1.0",
            "--r-max",
            "2.5",
        ],
    );
    assert_eq!(plan["accepted"], 48, "{plan}");

    let first = dammp(
        data,
        &[
            "train-ae",
            "--dataset",
            "d",
            "--model",
            "m",
            "--max-epochs",
            "4",
            "--stop-after",
            "2",
        ],
    );
    assert_eq!(first["status"], "interrupted", "{first}");
    let resumed = dammp(
        data,
        &[
            "train-ae",
            "--dataset",
            "d",
            "--model",
            "m",
            "--max-epochs",
            "4",
        ],
    );
    assert_eq!(resumed["status"], "ready", "{resumed}");
    assert_eq!(resumed["metrics"]["epochs"], 4);
    assert!(resumed["metrics"]["held_out"]["rmse_normalized"]
        .as_f64()
        .unwrap()
        .is_finite());
    // Changing the settings of an existing model is refused as a conflict (exit code 2).
    let clash = dammp(
        data,
        &[
            "train-ae",
            "--dataset",
            "d",
            "--model",
            "m",
            "--max-epochs",
            "5",
        ],
    );
    assert_eq!(clash["error"]["kind"], "conflict", "{clash}");

    let trials = dammp(
        data,
        &[
            "collect",
            "--trials",
            "t",
            "--backend",
            "kinematic",
            "--n",
            "3",
            "--seed",
            "2",
        ],
    );
    assert_eq!(trials["stored"], 3, "{trials}");
    let fm = dammp(
        data,
        &[
            "train-fm",
            "--model",
            "m",
            "--trials",
            "t",
            "--max-epochs",
            "3",
        ],
    );
    assert_eq!(fm["status"], "ready", "{fm}");

    // Adaptation: another trial set's landings join the flow's trials; interrupted, the
    // fine-tune resumes; rerun, nothing is added twice.
    let more = dammp(
        data,
        &[
            "collect",
            "--trials",
            "t2",
            "--backend",
            "kinematic",
            "--n",
            "2",
            "--seed",
            "5",
            "--r-min",
            "1.0",
            "--r-max",
            "1.4",
        ],
    );
    assert_eq!(more["stored"], 2, "{more}");
    let adapt = |extra: &[&str]| {
        let mut args = vec!["adapt", "--model", "m", "--trials", "t2", "--epochs", "4"];
        args.extend_from_slice(extra);
        dammp(data, &args)
    };
    let part = adapt(&["--stop-after", "2"]);
    assert_eq!(part["status"], "interrupted", "{part}");
    assert_eq!(
        (
            part["added"].as_u64(),
            part["trials"].as_u64(),
            part["epochs_run"].as_u64()
        ),
        (Some(2), Some(5), Some(2)),
        "{part}"
    );
    assert_eq!(part["trial_set"], "m.adapted");
    assert_eq!(
        part["landing_model"]["trials"], 5,
        "the landing model refits at once"
    );
    let done = adapt(&[]);
    assert_eq!(done["status"], "ready", "{done}");
    assert_eq!(
        (done["added"].as_u64(), done["epochs_run"].as_u64()),
        (Some(0), Some(2))
    );
    let skipped = done["skipped"].as_array().unwrap();
    assert_eq!(skipped.len(), 2, "{done}");
    assert!(
        skipped[0]["reason"].as_str().unwrap().contains("already"),
        "{done}"
    );
    let again = adapt(&[]);
    assert_eq!(
        (again["added"].as_u64(), again["epochs_run"].as_u64()),
        (Some(0), Some(0))
    );
    // Nothing to learn from, an unknown set or throw: clear errors.
    let none = dammp(data, &["adapt", "--model", "m"]);
    assert_eq!(none["error"]["kind"], "invalid_input", "{none}");
    let unknown = dammp(data, &["adapt", "--model", "m", "--trials", "nope"]);
    assert_eq!(unknown["error"]["kind"], "not_found", "{unknown}");
    let unknown = dammp(data, &["adapt", "--model", "m", "--throws", "77"]);
    assert_eq!(unknown["error"]["kind"], "not_found", "{unknown}");

    let throw = dammp(
        data,
        &[
            "throw",
            "--model",
            "m",
            "--method",
            "dammp",
            "--r",
            "1.8",
            "--backend",
            "kinematic",
            "--seed",
            "3",
            "--step-size",
            "0.1",
            "--max-samples",
            "3",
        ],
    );
    // A barely trained model may decode only unsafe throws: then the refusal is reported
    // with its reason and nothing executes.
    if throw.get("error").is_some() {
        assert_eq!(throw["error"]["kind"], "unsafe", "{throw}");
        assert!(throw["error"]["message"]
            .as_str()
            .unwrap()
            .contains("safety check"));
    } else {
        for key in [
            "landing",
            "target",
            "error_m",
            "success",
            "backend",
            "seed",
            "method",
            "candidates_refused",
        ] {
            assert!(throw.get(key).is_some(), "missing {key}: {throw}");
        }
        assert_eq!(throw["method"], "dammp");
    }
    let planned = dammp(
        data,
        &[
            "throw",
            "--method",
            "planning",
            "--r",
            "1.8",
            "--backend",
            "kinematic",
            "--drag",
            "off",
            "--seed",
            "3",
        ],
    );
    assert_eq!(planned["method"], "planning", "{planned}");
    assert!(
        planned["error_m"].as_f64().unwrap() < 0.01,
        "kinematic planned throws land on target: {planned}"
    );
    assert_eq!(
        planned["attempts"].as_array().unwrap().len(),
        1,
        "{planned}"
    );
    // A two-attempt baseline from the command line runs the API's protocol: after a
    // miss, a second plan for the target moved against the first error.
    let residual = dammp(
        data,
        &[
            "throw",
            "--method",
            "residual",
            "--r",
            "1.9",
            "--angle",
            "10",
            "--backend",
            "reality",
            "--seed",
            "5",
        ],
    );
    assert_eq!(residual["method"], "residual", "{residual}");
    let attempts = residual["attempts"].as_array().unwrap();
    let xy = |v: &serde_json::Value| [v[0].as_f64().unwrap(), v[1].as_f64().unwrap()];
    let target = xy(&residual["target"]);
    assert_eq!(xy(&attempts[0]["aim"]), target, "{residual}");
    if attempts[0]["success"] == true {
        assert_eq!(attempts.len(), 1, "no second throw after a hit: {residual}");
    } else {
        assert_eq!(attempts.len(), 2, "{residual}");
        let (aim, first) = (xy(&attempts[1]["aim"]), xy(&attempts[0]["landing"]));
        for k in 0..2 {
            assert!(
                (aim[k] - (2.0 * target[k] - first[k])).abs() < 1e-9,
                "{residual}"
            );
        }
        assert_eq!(xy(&attempts[1]["landing"]), xy(&residual["landing"]));
    }

    let bad = dammp(
        data,
        &["throw", "--model", "nope", "--r", "1.8", "--backend", "sim"],
    );
    assert_eq!(bad["error"]["kind"], "not_found", "{bad}");
    let bad_r = dammp(
        data,
        &["throw", "--model", "m", "--r", "NaN", "--backend", "sim"],
    );
    assert_eq!(bad_r["error"]["kind"], "invalid_input", "{bad_r}");
}
