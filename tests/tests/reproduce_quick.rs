//! `dammp reproduce --preset quick` end to end through the binary: every part runs, the
//! report directory holds the markdown, `results.json` and the figures, and the
//! report's numbers are recomputed here from the stored trials and models (not compared
//! with fixed values). A second run computes nothing.

use std::collections::BTreeMap;
use std::path::Path;

use serde_json::Value;

/// `dammp --data DATA --json ARGS`: whether it exited with 0, and its result object.
fn dammp(data: &Path, args: &[&str]) -> (bool, Value) {
    let run = dammp_tests::dammp().data(data).json().args(args).run();
    (run.ok(), run.json())
}

/// Successes per target from a trial set's rows: attempt a at target i is index a*n+i.
fn hits_from_trials(data: &Path, set: &str, n: usize) -> usize {
    let (ok, v) = dammp(data, &["trials", set]);
    assert!(ok, "{v}");
    let mut hit: BTreeMap<usize, bool> = BTreeMap::new();
    for row in v["rows"].as_array().unwrap() {
        let i = row["index"].as_u64().unwrap() as usize % n;
        *hit.entry(i).or_default() |= row["success"].as_bool().unwrap();
    }
    hit.values().filter(|h| **h).count()
}

/// Runs one UPDATE on the data directory's database; it must change exactly one row.
fn edit_one_row(data: &Path, sql: &str, params: &[&str]) {
    let db = rusqlite::Connection::open(data.join("dammp.sqlite")).unwrap();
    let changed = db
        .execute(sql, rusqlite::params_from_iter(params.iter()))
        .unwrap();
    assert_eq!(changed, 1, "{sql}");
}

/// `dammp --json reproduce --preset quick --only PART`, which must succeed.
fn reproduce_only(data: &Path, part: &str) -> dammp_tests::Run {
    let run = dammp_tests::dammp()
        .data(data)
        .json()
        .args(&["reproduce", "--preset", "quick", "--only", part])
        .run();
    assert!(run.ok(), "{}", run.stdout);
    run
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()))
}

#[test]
fn quick_reproduction_reports_numbers_recomputable_from_the_store() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path();

    // Bad input first: an unknown part is refused and creates nothing.
    let (ok, err) = dammp(
        data,
        &["reproduce", "--preset", "quick", "--only", "table9"],
    );
    assert!(!ok);
    assert_eq!(err["error"]["kind"], "invalid_input", "{err}");
    assert!(!data.join("reports").exists());

    let (ok, done) = dammp(data, &["reproduce", "--preset", "quick"]);
    assert!(ok, "{done}");
    let out = Path::new(done["out"].as_str().unwrap()).to_path_buf();
    assert_eq!(out, data.join("reports").join("quick"));
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    let results: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    for fig in [
        "table1",
        "table2",
        "table3",
        "scatter",
        "fig7",
        "efficiency",
    ] {
        for ext in ["png", "svg"] {
            let p = out.join("figures").join(format!("{fig}.{ext}"));
            assert!(
                std::fs::metadata(&p).unwrap().len() > 1000,
                "{}",
                p.display()
            );
        }
    }

    // Table I: every (backend, method, seed) rate from its stored trial set, and the
    // means as printed in the report.
    let labels = [
        ("planning", "Motion planning (1 attempt)"),
        ("planning2", "Motion planning (2 attempts)"),
        ("residual", "Residual correction"),
        ("dammp", "DA-MMP"),
        ("dammp_paper", "DA-MMP, the paper's generator"),
    ];
    for backend in ["sim", "reality"] {
        let t = &results["table1"][backend];
        for (m, label) in labels {
            let e = &t["methods"][m];
            let per = e["per_seed"].as_array().unwrap();
            assert!(!per.is_empty());
            let mut rates = Vec::new();
            for s in per {
                let n = s["targets"].as_u64().unwrap() as usize;
                let hits = hits_from_trials(data, s["trial_set"].as_str().unwrap(), n);
                assert_eq!(s["successes"].as_u64().unwrap() as usize, hits, "{s}");
                rates.push(hits as f64 / n as f64);
            }
            let mean = rates.iter().sum::<f64>() / rates.len() as f64;
            assert!(close(e["mean_success_rate"].as_f64().unwrap(), mean), "{e}");
            let row = report
                .lines()
                .find(|l| l.starts_with(&format!("| {label} |")))
                .unwrap_or_else(|| panic!("no Table I row for {label}"));
            assert!(row.contains(&format!("{:.1} %", 100.0 * mean)), "{row}");
        }
        // One attempt per target for the single-attempt methods.
        let p1 = &t["methods"]["planning"]["per_seed"][0];
        assert!(p1["executed"].as_u64().unwrap() <= p1["targets"].as_u64().unwrap());
        // The preset's one seed set is its seeds: the same rows.
        let sets = t["seed_sets"].as_array().unwrap();
        assert_eq!(sets.len(), 1);
        assert_eq!(sets[0]["seeds"], results["settings"]["seeds"]);
        assert_eq!(sets[0]["methods"], t["methods"]);
    }
    // The stand-in's calibration: thirty plans over three plan seeds.
    let c = &results["table1"]["reality"]["calibration"];
    assert_eq!(c["plans"], 30, "{c}");
    assert_eq!(c["plan_seeds"], serde_json::json!([1, 2, 3]), "{c}");

    // Tables II / III: the autoencoders' held-out metrics, re-measured by eval-ae.
    let heldout = results["settings"]["heldout_n"].as_u64().unwrap();
    for row in results["table2"].as_array().unwrap() {
        let model = row["model"].as_str().unwrap();
        let (ok, m) = dammp(
            data,
            &["eval-ae", "--model", model, "--dataset", "quick-heldout"],
        );
        assert!(ok, "{m}");
        assert_eq!(m["rows"].as_u64().unwrap(), heldout);
        assert!(close(
            m["rmse_normalized"].as_f64().unwrap(),
            row["rmse_normalized"].as_f64().unwrap()
        ));
        assert!(close(
            m["lre_percent"].as_f64().unwrap(),
            row["lre_percent"].as_f64().unwrap()
        ));
        assert!(report.contains(&format!("{:.4}", row["rmse_normalized"].as_f64().unwrap())));
    }
    for row in results["table3"].as_array().unwrap() {
        let (ok, wp) = dammp(
            data,
            &[
                "eval-ae",
                "--model",
                row["waypoint_model"].as_str().unwrap(),
                "--dataset",
                "quick-heldout",
            ],
        );
        assert!(ok, "{wp}");
        assert_eq!(wp["parameterization"], "waypoints");
        assert!(close(
            wp["mssd_reconstructed"].as_f64().unwrap(),
            row["waypoint_mssd"].as_f64().unwrap()
        ));
    }

    // Scatter: the plotted landings are the stored ones.
    for backend in ["sim", "reality"] {
        let s = &results["scatter"][backend];
        let (ok, v) = dammp(data, &["trials", s["trial_set"].as_str().unwrap()]);
        assert!(ok);
        let stored: Vec<Value> = v["rows"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r["landing"].clone())
            .collect();
        assert_eq!(&Value::Array(stored), &s["landings"]);
    }

    // Ablation: counts are consistent.
    for k in ["raw", "latent"] {
        let a = &results["ablation"][k];
        let (n, valid, safe) = (
            a["samples"].as_u64().unwrap(),
            a["valid"].as_u64().unwrap(),
            a["safe"].as_u64().unwrap(),
        );
        assert_eq!(n, results["settings"]["ablation_samples"].as_u64().unwrap());
        assert!(safe <= valid && valid <= n);
    }

    // Generalization: targets at 1.2 m.
    for backend in ["sim", "reality"] {
        let g = &results["generalization"][backend];
        for s in g["per_seed"].as_array().unwrap() {
            let (ok, v) = dammp(data, &["trials", s["trial_set"].as_str().unwrap()]);
            assert!(ok);
            for r in v["rows"].as_array().unwrap() {
                let t = &r["target"];
                assert!(close(
                    t[0].as_f64().unwrap().hypot(t[1].as_f64().unwrap()),
                    1.2
                ));
            }
        }
    }

    // Sample efficiency: one row per trial count; each band's count is its trial sets'
    // hits, the flows learned from exactly that many trials.
    let e = &results["efficiency"];
    let sizes: Vec<u64> = e["sizes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .collect();
    assert!(report.contains("## How many trials does DA-MMP need?"));
    for backend in ["sim", "reality"] {
        let rows = e[backend]["rows"].as_array().unwrap();
        assert_eq!(rows.len(), sizes.len(), "{e}");
        for (row, n) in rows.iter().zip(&sizes) {
            assert_eq!(row["trials"].as_u64(), Some(*n));
            for band in ["in", "below", "above"] {
                let b = &row[band];
                let mut hits = 0;
                for s in b["per_seed"].as_array().unwrap() {
                    let set = s["trial_set"].as_str().unwrap();
                    let targets = s["targets"].as_u64().unwrap() as usize;
                    hits += hits_from_trials(data, set, targets);
                    // The model's flow learned from its first-N trial set.
                    let model = set.split(".eval.").next().unwrap();
                    let (ok, t) = dammp(data, &["trials", model]);
                    assert!(ok, "{t}");
                    assert_eq!(t["rows"].as_array().unwrap().len() as u64, *n, "{model}");
                }
                assert_eq!(
                    b["successes"].as_u64(),
                    Some(hits as u64),
                    "{backend} {n} {band}"
                );
            }
            let out = &row["outside"];
            assert_eq!(
                out["targets"].as_u64(),
                Some(
                    row["below"]["targets"].as_u64().unwrap()
                        + row["above"]["targets"].as_u64().unwrap()
                )
            );
        }
    }

    // Learning from throws: the adapted copy's flow learns from its trial set, which
    // holds the policy's trials and the throws it kept; before and after are measured on
    // the same targets.
    let a = &results["adaptation"];
    assert!(report.contains("## Learning from throws"));
    for backend in ["sim", "reality"] {
        let b = &a[backend];
        let set = b["trial_set"].as_str().unwrap();
        let (ok, t) = dammp(data, &["trials", set]);
        assert!(ok, "{t}");
        assert_eq!(
            t["rows"].as_array().unwrap().len() as u64,
            b["trials"].as_u64().unwrap()
        );
        assert!(
            b["trials"].as_u64().unwrap() >= results["settings"]["collect_n"].as_u64().unwrap()
        );
        for row in b["rows"].as_array().unwrap() {
            assert_eq!(row["before"]["targets"], row["after"]["targets"], "{row}");
        }
    }

    // Nothing new to compute: the rerun only reads, and reports the same Table I.
    let (ok, again) = dammp(data, &["reproduce", "--preset", "quick"]);
    assert!(ok, "{again}");
    assert_eq!(again["computed_steps"], 0, "{again}");
    assert_eq!(again["results"]["table1"], results["table1"]);

    // A model made with other settings than the code's is made again, and only it: the
    // smallest Table II autoencoder stored as one from before decoupled weight decay.
    edit_one_row(
        data,
        "UPDATE models SET config_json = json_set(config_json,
             '$.settings.training.adam.decoupled_decay', json('false'))
         WHERE name = 'quick-ae40'",
        &[],
    );
    let run = reproduce_only(data, "table2");
    let redone = run.json();
    assert_eq!(redone["computed_steps"], 2, "{redone}");
    assert!(
        run.stdout
            .contains("discard autoencoder quick-ae40: it was trained with other settings"),
        "{}",
        run.stdout
    );
    assert!(
        run.stdout.contains("train autoencoder quick-ae40 "),
        "{}",
        run.stdout
    );
    let (ok, settled) = dammp(data, &["reproduce", "--preset", "quick"]);
    assert!(ok, "{settled}");
    assert_eq!(settled["computed_steps"], 0, "{settled}");

    // An evaluation stored with other generator settings than the code's (a looser
    // tolerance) is evaluated again, and only it.
    let set = "quick-sim.eval.search.dammp.s1";
    edit_one_row(
        data,
        "UPDATE trial_sets SET settings_json = json_set(settings_json,
             '$.generator.tolerance_m', 0.5) WHERE name = ?1",
        &[set],
    );
    let run = reproduce_only(data, "table1");
    let redone = run.json();
    assert_eq!(redone["computed_steps"], 1, "{redone}");
    assert!(
        run.stdout
            .contains(&format!("made again with the settings of now: {set}")),
        "{}",
        run.stdout
    );
    assert_eq!(redone["results"]["table1"], results["table1"], "{redone}");

    // A collection stored with other settings (another seed) is collected again, with
    // its subsets and every flow that learned from them; nothing else.
    edit_one_row(
        data,
        "UPDATE trial_sets SET settings_json = json_set(settings_json, '$.seed', 7)
         WHERE name = 'quick-sim-eff1'",
        &[],
    );
    let run = reproduce_only(data, "efficiency");
    for step in [
        "discard quick-sim-eff1: it was collected with other settings",
        "collect quick-sim-eff1: ",
        "train the flow of quick-sim-eff1-n4 ",
        "train the flow of quick-sim-eff1-n8 ",
    ] {
        assert!(run.stdout.contains(step), "{step}: {}", run.stdout);
    }
    // Its steps (the report at the end names every part's models) touch no reality set.
    for line in run.stdout.lines() {
        let v: Value = serde_json::from_str(line).unwrap();
        if v["event"] == "stage" {
            assert!(
                !v["message"].as_str().unwrap().contains("reality"),
                "{line}"
            );
        }
    }
    assert_eq!(run.json()["computed_steps"], 12, "{}", run.stdout);
    let (ok, settled) = dammp(data, &["reproduce", "--preset", "quick"]);
    assert!(ok, "{settled}");
    assert_eq!(settled["computed_steps"], 0, "{settled}");
}
