//! The parsers under seeded random corruption (proptest, deterministic runner, so CI
//! runs the same cases): the `dammp.joint_trajectory.v1` reader, the scene TOML loader,
//! the URDF loader, the job-parameter parser and the throw request parser. None may
//! panic; each refusal is an error with a message; whatever the trajectory reader, the
//! scene loader and the job parser accept round-trips through its written form, and
//! every accepted throw request has a finite target inside the throwable range.
//!
//! `DAMMP_FUZZ_SCALE=K` runs K times as many cases and `DAMMP_FUZZ_SEED=S` draws
//! another sequence of them (`scripts/fuzz-parsers.sh` runs a long campaign); each test
//! prints how many inputs it tried.

use std::cell::Cell;

use dammp_core::collision::{CollisionConfig, CollisionModel};
use dammp_core::config::{default_assets_dir, load_scene, Setup};
use dammp_core::motion::request_from_params;
use dammp_core::planning::{PipelineConfig, Planner, TargetRange};
use dammp_core::simulation::{export_document, read_document};
use dammp_server::jobs::{JobPlan, JobSpec};
use dammp_shared::Robot;
use nalgebra::Isometry3;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use serde_json::{json, Value};

fn env_number(name: &str) -> Option<u64> {
    let text = std::env::var(name).ok()?;
    Some(
        text.parse()
            .unwrap_or_else(|_| panic!("{name} must be a whole number (got `{text}`)")),
    )
}

/// A deterministic runner of `cases` x `DAMMP_FUZZ_SCALE` cases, drawn from the seed
/// `DAMMP_FUZZ_SEED` (default: proptest's fixed deterministic seed).
fn runner(cases: u32) -> TestRunner {
    let scale = env_number("DAMMP_FUZZ_SCALE").unwrap_or(1).max(1);
    let config = Config {
        cases: cases.saturating_mul(scale.min(u32::MAX as u64) as u32),
        failure_persistence: None,
        ..Config::default()
    };
    let rng = match env_number("DAMMP_FUZZ_SEED") {
        None => TestRng::deterministic_rng(RngAlgorithm::ChaCha),
        Some(seed) => {
            let mut bytes = [0u8; 32];
            bytes[..8].copy_from_slice(&seed.to_le_bytes());
            TestRng::from_seed(RngAlgorithm::ChaCha, &bytes)
        }
    };
    TestRunner::new_with_rng(config, rng)
}

/// Values that replace a field: wrong types, edge numbers, empty and nested shapes.
fn odd_value() -> impl Strategy<Value = Value> {
    prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::Bool),
        prop_oneof![
            Just(0.0),
            Just(-1.0),
            Just(1e308),
            Just(-1e308),
            Just(1e-300),
            -1e4..1e4f64
        ]
        .prop_map(|v| json!(v)),
        any::<i64>().prop_map(|v| json!(v)),
        "[a-z_.]{0,12}".prop_map(Value::String),
        Just(json!([])),
        Just(json!({})),
        Just(json!([[0.0, 1.0], [2.0]])),
    ]
}

/// One edit of a JSON tree: at the node a path of random choices leads to, remove it
/// (object key or array element) or replace it.
fn edit(node: &mut Value, path: &[usize], remove: bool, with: Value) {
    let Some((&choice, rest)) = path.split_first() else {
        *node = with;
        return;
    };
    match node {
        Value::Object(map) if !map.is_empty() => {
            let key = map
                .keys()
                .nth(choice % map.len())
                .cloned()
                .expect("in range");
            if rest.is_empty() && remove {
                map.remove(&key);
            } else {
                edit(map.get_mut(&key).expect("present"), rest, remove, with);
            }
        }
        Value::Array(items) if !items.is_empty() => {
            let i = choice % items.len();
            if rest.is_empty() && remove {
                items.remove(i);
            } else {
                edit(&mut items[i], rest, remove, with);
            }
        }
        _ => *node = with,
    }
}

#[test]
fn the_trajectory_reader_refuses_corrupted_documents_with_an_error_and_never_panics() {
    let setup = Setup::load_default().unwrap();
    let collision = CollisionModel::new(&setup, &CollisionConfig::default()).unwrap();
    let mut config = PipelineConfig::default();
    config.stability.enabled = false;
    let planner = Planner::new(&setup, &collision, config, None).unwrap();
    let t = planner
        .plan(3, 0, &TargetRange::new(1.5, 2.0, 0.0).unwrap())
        .unwrap();
    let (request, planned) = request_from_params(&setup, &t.params, t.state.target_xy);
    let text = export_document(&setup.robot, &setup.scene, &request, &planned).to_json_pretty();
    let valid: Value = serde_json::from_str(&text).unwrap();
    read_document(&text, &setup.robot, &setup.scene).expect("the exported throw reads back");
    let (refused, accepted) = (Cell::new(0), Cell::new(0));
    let cases = (
        prop::collection::vec(
            (
                prop::collection::vec(any::<usize>(), 1..4),
                any::<bool>(),
                odd_value(),
            ),
            1..4,
        ),
        prop_oneof![Just(None), (0.0..1.0f64).prop_map(Some)],
    );
    runner(300)
        .run(&cases, |(edits, cut)| {
            let mut doc = valid.clone();
            for (path, remove, with) in edits {
                edit(&mut doc, &path, remove, with);
            }
            let mut text = doc.to_string();
            if let Some(f) = cut {
                let mut at = (f * text.len() as f64) as usize;
                while !text.is_char_boundary(at) {
                    at -= 1;
                }
                text.truncate(at);
            }
            match read_document(&text, &setup.robot, &setup.scene) {
                Err(e) => {
                    prop_assert!(!e.to_string().is_empty());
                    refused.set(refused.get() + 1);
                }
                Ok(read) => {
                    // What the reader accepts writes back to a document it reads
                    // identically.
                    let again = read_document(&read.to_json_pretty(), &setup.robot, &setup.scene);
                    prop_assert_eq!(again.as_ref().ok(), Some(&read));
                    accepted.set(accepted.get() + 1);
                }
            }
            Ok(())
        })
        .unwrap();
    eprintln!(
        "v1 reader: {} corrupted documents refused, {} still valid and accepted",
        refused.get(),
        accepted.get()
    );
    assert!(refused.get() > 200, "too few refusals: {}", refused.get());
}

/// Text edits of a config file: a token of a random line replaced, a line dropped, or
/// the text cut.
fn text_edit() -> impl Strategy<Value = (usize, u8, String, f64)> {
    (
        any::<usize>(),
        0u8..3,
        prop_oneof![
            Just("-1".to_string()),
            Just("0".to_string()),
            Just("1e400".to_string()),
            Just("nan".to_string()),
            Just("inf".to_string()),
            Just("\"x\"".to_string()),
            Just("[]".to_string()),
            Just("<".to_string()),
            "[ -~]{0,8}",
        ],
        0.0..1.0f64,
    )
}

fn apply_text_edit(text: &str, (line, kind, with, cut): &(usize, u8, String, f64)) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    if lines.is_empty() {
        return with.clone();
    }
    let i = line % lines.len();
    match kind {
        0 => {
            // Replace the last whitespace-separated token of the line.
            let l = &lines[i];
            let start = l.rfind(' ').map_or(0, |p| p + 1);
            lines[i] = format!("{}{with}", &l[..start]);
        }
        1 => {
            lines.remove(i);
        }
        _ => {
            let keep = ((lines.len() as f64) * cut) as usize;
            lines.truncate(keep);
        }
    }
    lines.join("\n")
}

#[test]
fn the_scene_and_urdf_loaders_refuse_corrupted_files_with_an_error_and_never_panic() {
    let assets = default_assets_dir();
    let scene_text = std::fs::read_to_string(assets.join("config/scene.toml")).unwrap();
    let urdf_text = std::fs::read_to_string(assets.join("robots/a1/a1.urdf")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("scene.toml");
    let (refused, accepted) = (Cell::new(0), Cell::new(0));
    runner(200)
        .run(&prop::collection::vec(text_edit(), 1..3), |edits| {
            let mut text = scene_text.clone();
            for e in &edits {
                text = apply_text_edit(&text, e);
            }
            std::fs::write(&path, &text).unwrap();
            match load_scene(&path) {
                Err(e) => {
                    prop_assert!(!e.to_string().is_empty());
                    refused.set(refused.get() + 1);
                }
                Ok(scene) => {
                    // What the loader accepts writes back to TOML it loads identically.
                    std::fs::write(&path, toml::to_string(&scene).unwrap()).unwrap();
                    prop_assert_eq!(load_scene(&path).ok(), Some(scene));
                    accepted.set(accepted.get() + 1);
                }
            }
            let mut urdf = urdf_text.clone();
            for e in &edits {
                urdf = apply_text_edit(&urdf, e);
            }
            if let Err(e) = Robot::from_urdf_str(&urdf, "tcp", Isometry3::identity()) {
                prop_assert!(!e.to_string().is_empty());
            }
            Ok(())
        })
        .unwrap();
    eprintln!(
        "scene loader: {} corrupted files refused, {} still valid",
        refused.get(),
        accepted.get()
    );
    assert!(refused.get() > 50, "too few refusals: {}", refused.get());
}

#[test]
fn the_job_parameter_parser_refuses_garbage_with_an_error_and_round_trips_what_it_accepts() {
    let kinds = [
        "plan",
        "train-ae",
        "collect",
        "train-fm",
        "pipeline",
        "reproduce",
        "nonsense",
        "",
    ];
    let keys = [
        "dataset",
        "n",
        "r_min",
        "r_max",
        "seed",
        "model",
        "trials",
        "backend",
        "drag",
        "preset",
        "rows",
        "epochs",
        "only",
        "angle_max_deg",
        "x",
    ];
    let (refused, accepted) = (Cell::new(0), Cell::new(0));
    let params = prop::collection::vec((0..keys.len(), odd_value()), 0..6);
    runner(400)
        .run(&(0..kinds.len(), params), |(k, fields)| {
            let mut p = serde_json::Map::new();
            for (key, value) in fields {
                p.insert(keys[key].to_string(), value);
            }
            let p = Value::Object(p);
            match JobSpec::from_stored(kinds[k], &p).and_then(|s| s.validate().map(|()| s)) {
                Err(e) => {
                    prop_assert!(!e.is_empty());
                    refused.set(refused.get() + 1);
                }
                Ok(spec) => {
                    let again = JobSpec::from_stored(spec.kind(), &spec.params());
                    prop_assert_eq!(again.as_ref(), Ok(&spec));
                    accepted.set(accepted.get() + 1);
                }
            }
            Ok(())
        })
        .unwrap();
    eprintln!(
        "job parameters: {} refused, {} accepted and round-tripped",
        refused.get(),
        accepted.get()
    );
    assert!(refused.get() > 100);
}

#[test]
fn the_throw_request_parser_refuses_garbage_with_an_error_and_accepts_only_throwable_targets() {
    let valid = [
        json!({"r": 1.7, "method": "planning", "backend": "sim"}),
        json!({"r": 2.2, "angle_deg": -30.0, "method": "dammp", "backend": "reality",
               "model": "quick", "seed": 4}),
        json!({"x": 1.2, "y": -0.4, "method": "residual", "backend": "kinematic",
               "drag": "off"}),
        json!({"r": 1.9, "method": "planning2", "backend": "sim", "drag": "on", "seed": 9}),
    ];
    for v in &valid {
        dammp_server::api::parse_throw_request(v.to_string().as_bytes())
            .unwrap_or_else(|e| panic!("{v} refused: {e}"));
    }
    let keys = [
        "r",
        "angle_deg",
        "x",
        "y",
        "method",
        "backend",
        "drag",
        "seed",
        "model",
        "extra",
    ];
    let (refused, accepted) = (Cell::new(0), Cell::new(0));
    // Replacements include plausible targets, so edits also land inside the range.
    let value = prop_oneof![odd_value(), (-1.0..5.0f64).prop_map(|v| json!(v))];
    let json_edit = (
        prop::collection::vec(0usize..8, 0..3),
        any::<bool>(),
        value,
        proptest::option::of((0..keys.len(), odd_value())),
    );
    // A byte edit of the written body: cut it, or overwrite one byte.
    let byte_edit =
        proptest::option::of((any::<prop::sample::Index>(), any::<u8>(), any::<bool>()));
    runner(600)
        .run(
            &(
                0..valid.len(),
                prop::collection::vec(json_edit, 0..3),
                byte_edit,
            ),
            |(which, edits, bytes)| {
                let mut body = valid[which].clone();
                for (path, remove, with, insert) in edits {
                    edit(&mut body, &path, remove, with);
                    if let (Some((k, v)), Some(map)) = (insert, body.as_object_mut()) {
                        map.insert(keys[k].to_string(), v);
                    }
                }
                let mut raw = body.to_string().into_bytes();
                if let Some((at, byte, cut)) = bytes {
                    let i = at.index(raw.len().max(1));
                    if cut {
                        raw.truncate(i);
                    } else if i < raw.len() {
                        raw[i] = byte;
                    }
                }
                match dammp_server::api::parse_throw_request(&raw) {
                    Err(e) => {
                        prop_assert!(!e.is_empty());
                        refused.set(refused.get() + 1);
                    }
                    Ok(spec) => {
                        let xy = spec.target.xy();
                        let r = xy[0].hypot(xy[1]);
                        let (lo, hi) = dammp_shared::vocab::THROW_RANGE_M;
                        prop_assert!(xy.iter().all(|v| v.is_finite()));
                        prop_assert!((lo..=hi).contains(&r), "accepted r = {}", r);
                        if let Some(m) = &spec.model {
                            prop_assert!(dammp_store::is_valid_name(m));
                        }
                        accepted.set(accepted.get() + 1);
                    }
                }
                Ok(())
            },
        )
        .unwrap();
    eprintln!(
        "throw requests: {} tried, {} refused, {} accepted (finite, throwable targets)",
        refused.get() + accepted.get(),
        refused.get(),
        accepted.get()
    );
    assert!(refused.get() > 100 && accepted.get() > 30);
}
