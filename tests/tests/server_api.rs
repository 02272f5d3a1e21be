//! The real `dammp serve` over HTTP only: a small pipeline through jobs with its live
//! events, throws by both methods, the stored trial, export and re-import of a landing,
//! paging through the dataset, the latent projection and the Python export.

use std::collections::BTreeSet;

use dammp_tests::server::Server;
use serde_json::{json, Value};

/// Starts a job and follows its event stream to the end.
fn run_job(s: &Server, spec: Value) -> (Value, Vec<Value>) {
    let posted = s.post("/api/jobs", &spec);
    assert_eq!(posted.status, 202, "{}", posted.text());
    let id = posted.json()["id"].as_i64().unwrap();
    let events = s.job_events(id);
    let job = s.get(&format!("/api/jobs/{id}")).json();
    (job, events)
}

fn all_throws(s: &Server, dataset: &str, page: usize) -> Vec<Value> {
    let mut out = Vec::new();
    let mut offset = 0;
    loop {
        let a = s.get(&format!(
            "/api/datasets/{dataset}/throws?offset={offset}&limit={page}"
        ));
        assert_eq!(a.status, 200, "{}", a.text());
        let v = a.json();
        let rows = v["throws"].as_array().unwrap().clone();
        assert!(rows.len() <= page);
        if rows.is_empty() {
            break;
        }
        offset += rows.len();
        out.extend(rows);
    }
    out
}

#[test]
fn pipeline_jobs_then_throw_trial_export_import_and_paging() {
    let dir = tempfile::tempdir().unwrap();
    let s = Server::start(dir.path(), &[]);
    pipeline_then_throws(&s);
}

/// The same exchange with the records in a PostgreSQL database (the model files stay in
/// the data directory); skipped, saying so, when no test server is given.
#[test]
fn pipeline_jobs_then_throw_trial_export_import_and_paging_on_postgres() {
    let Some(db) = dammp_tests::postgres::fresh_database("server_api") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let s = Server::start(dir.path(), &["--store", &db.url]);
    pipeline_then_throws(&s);
    assert!(
        !dir.path().join("dammp.sqlite").exists(),
        "the records went to the data directory's SQLite file"
    );
}

fn pipeline_then_throws(s: &Server) {
    assert_eq!(s.get("/api/health").json()["status"], "ok");

    // The pipeline at toy scale, watched live.
    let (job, events) = run_job(
        s,
        json!({"kind": "pipeline", "params": {"dataset": "d", "model": "m", "trials": "t",
               "n": 40, "collect_n": 4, "ae_max_epochs": 3, "fm_max_epochs": 3, "seed": 2}}),
    );
    assert_eq!(job["status"], "done", "{job}");
    assert!(events.len() >= 4, "few events: {events:?}");
    assert_eq!(events.last().unwrap()["status"], "done");
    let fractions: Vec<f64> = events
        .iter()
        .filter_map(|e| e["progress"]["fraction"].as_f64())
        .collect();
    assert!(
        fractions.windows(2).all(|w| w[1] >= w[0] - 1e-12),
        "progress goes backwards: {fractions:?}"
    );
    assert!(
        fractions.iter().any(|f| *f > 0.0 && *f < 1.0),
        "{fractions:?}"
    );
    let stages: BTreeSet<&str> = events
        .iter()
        .filter_map(|e| e["progress"]["stage"].as_str())
        .collect();
    for st in ["plan", "train-ae", "collect", "train-fm"] {
        assert!(stages.contains(st), "stage {st} never reported: {stages:?}");
    }
    assert!(
        !job["losses"].as_array().unwrap().is_empty(),
        "no losses recorded: {job}"
    );

    // The dataset, page by page, is the whole dataset once.
    let summary = s.get("/api/datasets/d").json();
    let accepted = summary["accepted"].as_u64().unwrap() as usize;
    assert_eq!(accepted, 40, "{summary}");
    let throws = all_throws(s, "d", 7);
    let indices: BTreeSet<u64> = throws
        .iter()
        .map(|t| t["index"].as_u64().unwrap())
        .collect();
    assert_eq!(throws.len(), accepted);
    assert_eq!(indices.len(), accepted, "duplicate rows across pages");
    // A distance filter keeps only matching rows.
    let near = s.get("/api/datasets/d/throws?limit=100&r_max=1.6").json();
    for t in near["throws"].as_array().unwrap() {
        assert!(t["r"].as_f64().unwrap() <= 1.6 + 1e-9, "{t}");
    }
    let one = s
        .get(&format!("/api/datasets/d/throws/{}", throws[0]["index"]))
        .json();
    assert!(
        one["trajectory"]["q"].as_array().unwrap().len() > 10,
        "{one}"
    );

    // Python export: a zip archive of .npy arrays.
    let npz = s.get("/api/datasets/d/export.npz");
    assert_eq!(npz.status, 200);
    assert_eq!(&npz.body[..2], b"PK");

    // Latent codes projected to 2-D, one per accepted throw, cached on the second call.
    let lat = s.get("/api/models/m/latents?dataset=d").json();
    assert_eq!(lat["count"], accepted, "{lat}");
    assert_eq!(lat["x"].as_array().unwrap().len(), accepted);
    assert_eq!(lat["y"].as_array().unwrap().len(), accepted);
    // Each code's L is its throw's step count up to release.
    let steps = lat["steps"].as_array().unwrap();
    assert_eq!(steps.len(), accepted);
    let first = lat["index"][0].as_u64().unwrap();
    let row = throws.iter().find(|t| t["index"] == first).unwrap();
    assert!(
        (steps[0].as_f64().unwrap() - row["steps"].as_f64().unwrap()).abs() <= 1.0,
        "L {} of throw {first}: {row}",
        steps[0]
    );
    let again = s.get("/api/models/m/latents?dataset=d").json();
    assert_eq!(lat, again);
    // The collected trials' executed motions on the same axes, with their outcomes.
    let tl = s.get("/api/models/m/latents?trials=t");
    assert_eq!(tl.status, 200, "{}", tl.text());
    let tl = tl.json();
    assert_eq!(
        (tl["trials"].as_str(), tl["count"].as_u64()),
        (Some("t"), Some(4)),
        "{tl}"
    );
    for key in ["x", "y", "r", "index", "steps", "success"] {
        assert_eq!(tl[key].as_array().map(|a| a.len()), Some(4), "{key}: {tl}");
    }
    assert_eq!(tl["projection"], lat["projection"]);
    assert_eq!(s.get("/api/models/m/latents?trials=nope").status, 404);
    let loss = s.get("/api/models/m/loss?stage=ae").json();
    assert!(!loss["epochs"].as_array().unwrap().is_empty(), "{loss}");

    // Throws by DA-MMP and by planning; each answers its stored trial.
    let mut thrown = Vec::new();
    for method in ["dammp", "planning"] {
        let a = s.post(
            "/api/throws",
            &json!({"r": 1.8, "angle_deg": 5.0, "method": method, "backend": "sim",
                    "seed": 3, "model": "m"}),
        );
        assert_eq!(a.status, 201, "{method}: {}", a.text());
        let trial = a.json();
        assert_eq!(trial["method"], method);
        let id = trial["id"].as_i64().unwrap();
        thrown.push(id);
        let fetched = s.get(&format!("/api/trials/{id}")).json();
        assert_eq!(fetched["id"], id);
        for key in [
            "planned",
            "executed",
            "flight_path",
            "landing",
            "target",
            "success",
        ] {
            assert!(!fetched[key].is_null(), "trial lacks {key}: {fetched}");
        }
        let err = fetched["error_m"].as_f64().unwrap();
        let (l, t) = (&fetched["landing"], &fetched["target"]);
        let d = ((l[0].as_f64().unwrap() - t[0].as_f64().unwrap()).powi(2)
            + (l[1].as_f64().unwrap() - t[1].as_f64().unwrap()).powi(2))
        .sqrt();
        assert!(
            (d - err).abs() < 1e-9,
            "error_m {err} vs landing distance {d}"
        );
    }

    // Flow samples for a target carry the landing each would have (the flow's landing
    // model on the decoded motion).
    let samples = s.get("/api/models/m/samples?r=1.8&n=4&seed=1");
    assert_eq!(samples.status, 200, "{}", samples.text());
    let samples = samples.json();
    let predicted = samples["predicted_r"].as_array().unwrap();
    assert_eq!((samples["count"].as_u64(), predicted.len()), (Some(4), 4));
    assert!(
        predicted.iter().any(|p| p.is_number())
            && predicted
                .iter()
                .all(|p| p.is_null() || (0.3..5.0).contains(&p.as_f64().unwrap())),
        "predicted landings {samples}"
    );

    // Export a trial's throw, then import a measured landing for it.
    let all = s.get("/api/trials?method=&backend=").json();
    assert_eq!(all["total"], 2, "empty filters list every trial: {all}");
    let trials = s.get("/api/trials?method=planning").json();
    assert_eq!(trials["total"], 1, "{trials}");
    // Every method a throw can be made with is a filter (none of these was thrown).
    let two = s.get("/api/trials?method=planning2");
    assert_eq!(two.status, 200, "{}", two.text());
    assert_eq!(two.json()["total"], 0);
    let id = trials["trials"][0]["id"].as_i64().unwrap();
    let doc = s.get(&format!("/api/trials/{id}/export"));
    assert_eq!(doc.status, 200);
    assert_eq!(doc.json()["format"], "dammp.joint_trajectory.v1");
    let target = s.get(&format!("/api/trials/{id}")).json()["target"].clone();
    let (tx, ty) = (target[0].as_f64().unwrap(), target[1].as_f64().unwrap());
    let imported = s.post(
        &format!("/api/trials/{id}/landing"),
        &json!({"x": tx + 0.03, "y": ty - 0.04}),
    );
    assert_eq!(imported.status, 200, "{}", imported.text());
    let answer = imported.json();
    assert!(
        (answer["measured_error_m"].as_f64().unwrap() - 0.05).abs() < 1e-9,
        "{answer}"
    );
    assert_eq!(
        answer["measured_success"], true,
        "5 cm is inside the success radius"
    );
    let after = s.get(&format!("/api/trials/{id}")).json();
    assert!((after["measured_landing"][0].as_f64().unwrap() - (tx + 0.03)).abs() < 1e-12);
    assert!((after["measured_landing"][1].as_f64().unwrap() - (ty - 0.04)).abs() < 1e-12);

    // Learning from the throws: one more planning throw, then an adapt job over all
    // three. The planning throw with a camera landing is a hardware trial, which a flow
    // trained on sim does not take.
    let extra = s.post(
        "/api/throws",
        &json!({"r": 1.7, "method": "planning", "backend": "sim", "seed": 4}),
    );
    assert_eq!(extra.status, 201, "{}", extra.text());
    thrown.push(extra.json()["id"].as_i64().unwrap());
    for (body, status) in [
        (json!({}), 400),
        (json!({"throws": [1], "epochs": 0}), 400),
        (json!({"throws": [1], "extra": 1}), 400),
    ] {
        let a = s.post("/api/models/m/adapt", &body);
        assert_eq!(a.status, status, "{body}: {}", a.text());
    }
    assert_eq!(
        s.post("/api/models/nope/adapt", &json!({"throws": [1]}))
            .status,
        404
    );
    let before = s.get("/api/models/m").json();
    let flow_epochs = s.get("/api/models/m/loss?stage=fm").json()["epochs"]
        .as_array()
        .unwrap()
        .len();
    let posted = s.post(
        "/api/models/m/adapt",
        &json!({"throws": thrown, "epochs": 3}),
    );
    assert_eq!(posted.status, 202, "{}", posted.text());
    let job = posted.json();
    assert_eq!(job["kind"], "adapt");
    let id = job["id"].as_i64().unwrap();
    s.job_events(id);
    let job = s.get(&format!("/api/jobs/{id}")).json();
    assert_eq!(job["status"], "done", "{job}");
    let result = &job["result"][0]["result"];
    let skipped = result["skipped"].as_array().unwrap();
    assert!(
        skipped
            .iter()
            .any(|k| k["source"] == format!("throw {}", thrown[1])
                && k["reason"].as_str().unwrap().contains("hardware")),
        "{result}"
    );
    let added = result["added"].as_u64().unwrap();
    assert!(added >= 1, "the plain planning throw joins: {result}");
    let after = s.get("/api/models/m").json();
    assert_eq!(after["flow"]["trials"], "m.adapted", "{after}");
    assert_eq!(after["flow"]["adaptations"], 1);
    let trials_before = before["flow"]["metrics"]["trials"].as_u64().unwrap();
    assert_eq!(
        after["flow"]["metrics"]["landing_model"]["trials"].as_u64(),
        Some(trials_before + added),
        "{after}"
    );
    let range = after["flow"]["landing_range_m"].as_array().unwrap();
    let (lo, hi) = (range[0].as_f64().unwrap(), range[1].as_f64().unwrap());
    assert!(0.3 < lo && lo <= hi && hi < 5.0, "{after}");
    // The fine-tune's epochs continue the flow's loss curve.
    let curve = s.get("/api/models/m/loss?stage=fm").json();
    assert_eq!(curve["epochs"].as_array().unwrap().len(), flow_epochs + 3);

    // The job list shows the finished jobs.
    let jobs = s.get("/api/jobs").json();
    assert_eq!(jobs["jobs"][0]["status"], "done");
}

#[test]
fn openapi_document_is_consistent_and_matches_the_routes() {
    let dir = tempfile::tempdir().unwrap();
    let s = Server::start(dir.path(), &[]);
    let doc = s.get("/api/openapi.json").json();
    assert!(
        doc["openapi"].as_str().unwrap().starts_with("3."),
        "{}",
        doc["openapi"]
    );
    assert!(doc["info"]["title"].is_string());
    let schemas = doc["components"]["schemas"].as_object().unwrap().clone();
    let paths = doc["paths"].as_object().unwrap();
    assert!(paths.len() >= 20, "only {} paths documented", paths.len());

    // The vocabulary documents the spellings the API accepts (the page builds its job
    // forms from these enums).
    use dammp_shared::vocab::{Backend, Drag, Method, Preset};
    for (name, spellings) in [
        ("Backend", Backend::names()),
        ("Drag", Drag::names()),
        ("Method", Method::names()),
        ("Preset", Preset::names()),
    ] {
        assert_eq!(
            schemas[name]["enum"],
            json!(spellings),
            "{name}'s documented values"
        );
    }

    // Every $ref resolves.
    fn refs(v: &Value, out: &mut Vec<String>) {
        match v {
            Value::Object(m) => {
                if let Some(Value::String(r)) = m.get("$ref") {
                    out.push(r.clone());
                }
                m.values().for_each(|x| refs(x, out));
            }
            Value::Array(a) => a.iter().for_each(|x| refs(x, out)),
            _ => {}
        }
    }
    let mut all = Vec::new();
    refs(&doc, &mut all);
    for r in &all {
        let name = r
            .strip_prefix("#/components/schemas/")
            .unwrap_or_else(|| panic!("unexpected $ref {r}"));
        assert!(schemas.contains_key(name), "dangling $ref {r}");
    }

    for (path, ops) in paths {
        assert!(path.starts_with("/api/"), "{path}");
        let ops = ops.as_object().unwrap();
        for (method, op) in ops {
            // Path parameters are declared, and every operation documents answers.
            for seg in path.split('/').filter(|s| s.starts_with('{')) {
                let name = seg.trim_matches(|c| c == '{' || c == '}');
                let declared = op["parameters"]
                    .as_array()
                    .is_some_and(|ps| ps.iter().any(|p| p["name"] == name && p["in"] == "path"));
                assert!(
                    declared,
                    "{method} {path}: path parameter {name} undeclared"
                );
            }
            assert!(
                op["responses"].as_object().is_some_and(|r| !r.is_empty()),
                "{method} {path}: no responses"
            );
            // Every JSON answer names a typed schema (an untyped value documents as {}).
            for (status, answer) in op["responses"].as_object().unwrap() {
                if let Some(schema) = answer["content"]["application/json"].get("schema") {
                    let typed = schema.get("$ref").is_some()
                        || schema.get("type").is_some()
                        || schema.get("allOf").is_some();
                    assert!(typed, "{method} {path} {status}: untyped answer {schema}");
                    if let Some(Value::String(r)) = schema.get("$ref") {
                        let target = &schemas[r.trim_start_matches("#/components/schemas/")];
                        assert!(
                            target.get("properties").is_some()
                                || target.get("allOf").is_some()
                                || target.get("type").is_some(),
                            "{method} {path} {status}: {r} has no shape"
                        );
                    }
                }
            }
            // The route exists: a request never meets the unknown-route answer.
            let concrete = path
                .split('/')
                .map(|seg| if seg.starts_with('{') { "999999" } else { seg })
                .collect::<Vec<_>>()
                .join("/");
            let a = match method.as_str() {
                "get" => s.get(&concrete),
                "post" => s.post_raw(&concrete, b"{}"),
                "delete" => s.delete(&concrete),
                other => panic!("undocumented method kind {other}"),
            };
            assert!(
                a.status < 500,
                "{method} {concrete}: {} {}",
                a.status,
                a.text()
            );
            if a.status == 404 {
                let msg = a.json()["error"]["message"]
                    .as_str()
                    .unwrap_or("")
                    .to_string();
                assert!(
                    !msg.starts_with("no API route"),
                    "{method} {path} is not routed"
                );
            }
        }
    }
    // And an undocumented path is answered as unknown, in the error shape.
    let a = s.get("/api/no-such-thing");
    assert_eq!(a.status, 404);
    assert_eq!(a.json()["error"]["kind"], "not_found");
    // The web bundle is served at / and nothing outside it.
    let index = s.get("/");
    assert_eq!(index.status, 200);
    assert!(index.content_type.starts_with("text/html"));
    assert_eq!(s.get("/../Cargo.toml").status, 404);
    assert_eq!(s.get("/%2e%2e/dammp.sqlite").status, 404);
}
