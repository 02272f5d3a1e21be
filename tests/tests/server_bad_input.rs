//! Bad requests to the real `dammp serve` get 4xx answers in the documented error
//! shape and leave the database file's contents exactly as they were.

use std::time::Duration;

use dammp_tests::server::{Answer, Server};
use serde_json::{json, Value};

const TOKEN: &str = "bad-input-suite-token";

fn assert_error_shape(what: &str, a: &Answer, status: u16, kind: &str) {
    assert_eq!(a.status, status, "{what}: {} {}", a.status, a.text());
    assert!(
        a.content_type.starts_with("application/json"),
        "{what}: content type {}",
        a.content_type
    );
    let v = a.json();
    assert_eq!(v["error"]["kind"], kind, "{what}: {v}");
    let msg = v["error"]["message"].as_str().unwrap_or("");
    assert!(!msg.is_empty(), "{what}: empty message: {v}");
    // No answer shows the token or where the data lives (the data directory is a
    // temporary directory).
    let text = a.text();
    assert!(
        !text.contains(TOKEN),
        "{what}: the answer shows the token: {text}"
    );
    let tmp = std::env::temp_dir().display().to_string();
    assert!(
        !text.contains(&tmp),
        "{what}: the answer shows a file-system path: {text}"
    );
}

#[test]
fn bad_input_gets_4xx_in_the_error_shape_and_changes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let s = Server::start(
        dir.path(),
        &["--token", TOKEN, "--allowed-host", "lab.example"],
    );

    // Something to refer to: a tiny planned dataset and one planning trial.
    let job = s.post(
        "/api/jobs",
        &json!({"kind": "plan", "params": {"dataset": "d", "n": 4, "seed": 1}}),
    );
    assert_eq!(job.status, 202, "{}", job.text());
    let job = s.wait_job(job.json()["id"].as_i64().unwrap(), Duration::from_secs(120));
    assert_eq!(job["status"], "done", "{job}");
    let trial = s.post(
        "/api/throws",
        &json!({"r": 1.7, "method": "planning", "backend": "sim", "seed": 1}),
    );
    assert_eq!(trial.status, 201, "{}", trial.text());
    let doc: Value = s.get("/api/datasets/d/throws/0/export").json();
    assert_eq!(doc["format"], "dammp.joint_trajectory.v1");

    let before = s.database_digest();
    let throw = |body: Value| s.post("/api/throws", &body);
    let ok_throw = json!({"r": 1.8, "method": "planning", "backend": "sim", "seed": 2});

    // Targets: out of range, non-finite, contradictory.
    for (what, body) in [
        (
            "too close",
            json!({"r": 0.2, "method": "planning", "backend": "sim"}),
        ),
        (
            "too far",
            json!({"r": 7.5, "method": "planning", "backend": "sim"}),
        ),
        (
            "negative",
            json!({"r": -1.8, "method": "planning", "backend": "sim"}),
        ),
        (
            "angle",
            json!({"r": 1.8, "angle_deg": 400.0, "method": "planning", "backend": "sim"}),
        ),
        (
            "huge x",
            json!({"x": 1e308, "y": 1e308, "method": "planning", "backend": "sim"}),
        ),
        (
            "r and x",
            json!({"r": 1.8, "x": 1.8, "y": 0.0, "method": "planning", "backend": "sim"}),
        ),
        ("no target", json!({"method": "planning", "backend": "sim"})),
        (
            "drag",
            json!({"r": 1.8, "method": "planning", "backend": "sim", "drag": "maybe"}),
        ),
        (
            "unknown field",
            json!({"r": 1.8, "method": "planning", "backend": "sim", "speed": 9}),
        ),
        (
            "model",
            json!({"r": 1.8, "method": "dammp", "backend": "sim", "model": "../../etc"}),
        ),
    ] {
        let a = throw(body);
        assert!(
            a.status == 400 || a.status == 404,
            "{what}: {} {}",
            a.status,
            a.text()
        );
        let kind = if a.status == 404 {
            "not_found"
        } else {
            "invalid_input"
        };
        assert_error_shape(what, &a, a.status, kind);
    }
    // Non-finite numbers cannot be written in JSON; the attempts are malformed bodies.
    for raw in [
        r#"{"r": NaN, "method": "planning", "backend": "sim"}"#,
        r#"{"r": Infinity, "method": "planning", "backend": "sim"}"#,
        r#"{"r": 1e999, "method": "planning", "backend": "sim"}"#,
        r#"{"r": 1.8, "method": "planning", "#,
        r#"[1, 2, 3]"#,
        "",
    ] {
        assert_error_shape(
            raw,
            &s.post_raw("/api/throws", raw.as_bytes()),
            400,
            "invalid_input",
        );
    }
    // Wrong method and backend names.
    for (what, body) in [
        (
            "method",
            json!({"r": 1.8, "method": "catapult", "backend": "sim"}),
        ),
        (
            "backend",
            json!({"r": 1.8, "method": "planning", "backend": "moon"}),
        ),
    ] {
        assert_error_shape(what, &throw(body), 400, "invalid_input");
    }
    // DA-MMP with no trained model is unavailable, not a crash.
    let a = throw(json!({"r": 1.8, "method": "dammp", "backend": "sim"}));
    assert!(
        a.status == 404 || a.status == 409 || a.status == 503,
        "{}",
        a.text()
    );

    // Oversized body (the limit is 2 MiB).
    let big = format!(
        r#"{{"r": 1.8, "method": "planning", "backend": "sim", "pad": "{}"}}"#,
        "x".repeat(3 << 20)
    );
    assert_error_shape(
        "oversized",
        &s.post_oversized("/api/throws", big.as_bytes()),
        413,
        "payload_too_large",
    );

    // Unknown ids and names.
    for path in [
        "/api/trials/999999",
        "/api/trials/999999/export",
        "/api/datasets/nope",
        "/api/datasets/nope/throws",
        "/api/datasets/d/throws/99999",
        "/api/datasets/d/throws/99999/export",
        "/api/models/nope",
        "/api/models/nope/latents",
        "/api/models/nope/loss",
        "/api/jobs/999999",
        "/api/jobs/999999/events",
        "/api/no/such/route",
    ] {
        assert_error_shape(path, &s.get(path), 404, "not_found");
    }
    for path in [
        "/api/trials/999999/landing",
        "/api/jobs/999999/cancel",
        "/api/jobs/999999/resume",
    ] {
        assert_error_shape(
            path,
            &s.post(path, &json!({"x": 1.0, "y": 0.0})),
            404,
            "not_found",
        );
    }
    // Bad query and path parameters.
    for path in [
        "/api/datasets/d/throws?limit=0",
        "/api/datasets/d/throws?limit=many",
        "/api/datasets/d/throws?r_min=-5",
        "/api/trials?method=catapult",
        "/api/trials?colour=red",
        "/api/trials/abc",
        "/api/models/nope/loss?stage=xyz",
    ] {
        let a = s.get(path);
        assert!(
            a.status == 400 || a.status == 404,
            "{path}: {} {}",
            a.status,
            a.text()
        );
        let kind = if a.status == 404 {
            "not_found"
        } else {
            "invalid_input"
        };
        assert_error_shape(path, &a, a.status, kind);
    }
    // Landings that are not numbers on the floor.
    let tid = trial.json()["id"].as_i64().unwrap();
    for raw in [
        r#"{"x": 1e400, "y": 0}"#,
        r#"{"x": 50, "y": 0}"#,
        r#"{"x": "far", "y": 0}"#,
    ] {
        let a = s.post_raw(&format!("/api/trials/{tid}/landing"), raw.as_bytes());
        assert_error_shape(raw, &a, 400, "invalid_input");
    }
    // Jobs with bad parameters.
    for spec in [
        json!({"kind": "plan", "params": {"dataset": "../escape", "n": 5}}),
        json!({"kind": "plan", "params": {"dataset": "ok", "n": 0}}),
        json!({"kind": "plan", "params": {"dataset": "ok", "n": 5, "r_min": 2.5, "r_max": 1.5}}),
        json!({"kind": "plan", "params": {"dataset": "ok", "n": 5, "r_min": 0.1}}),
        json!({"kind": "bake", "params": {}}),
        json!({"kind": "train-ae", "params": {"dataset": "d", "model": "m", "preset": "huge"}}),
        json!({"kind": "collect", "params": {"trials": "t", "backend": "moon", "n": 5}}),
        json!({"kind": "reproduce", "params": {"only": "table9"}}),
        json!({"kind": "reproduce", "params": {"preset": "huge"}}),
        json!({"kind": "reproduce", "params": {"flow_epochs": 0}}),
    ] {
        assert_error_shape(
            &spec.to_string(),
            &s.post("/api/jobs", &spec),
            400,
            "invalid_input",
        );
    }
    // Wrong HTTP methods.
    assert_error_shape(
        "DELETE throws",
        &s.delete("/api/throws"),
        405,
        "method_not_allowed",
    );
    assert_error_shape(
        "GET throws",
        &s.get("/api/throws"),
        405,
        "method_not_allowed",
    );
    assert_error_shape(
        "DELETE a trial's export",
        &s.delete(&format!("/api/trials/{tid}/export")),
        405,
        "method_not_allowed",
    );

    // Unsafe trajectories are refused with the reason, before any execution.
    let mut fast = doc.clone();
    let rows = fast["velocities"].as_array_mut().expect("velocities");
    let mid = rows.len() / 2;
    let v = rows[mid][1].as_f64().unwrap();
    rows[mid][1] = json!(v * 40.0 + 40.0);
    let a = s.post(
        "/api/execute",
        &json!({"trajectory": fast, "backend": "sim"}),
    );
    assert_error_shape("too fast", &a, 422, "unsafe_trajectory");
    // Every other corruption of the same document: refused, nothing executed or stored.
    let corrupt = |f: &dyn Fn(&mut Value)| {
        let mut d = doc.clone();
        f(&mut d);
        s.post("/api/execute", &json!({"trajectory": d, "backend": "sim"}))
    };
    let quarter = doc["positions"].as_array().expect("positions").len() / 4;
    type Corruption<'a> = (&'a str, &'a dyn Fn(&mut Value), u16, &'a str);
    let cases: [Corruption; 5] = [
        (
            "position past its limit",
            &|d| d["positions"][quarter][2] = json!(10.0),
            422,
            "unsafe_trajectory",
        ),
        (
            "velocity step past the acceleration limit",
            &|d| {
                let v = d["velocities"][quarter][0].as_f64().unwrap();
                d["velocities"][quarter][0] = json!(v + 0.5);
            },
            422,
            "unsafe_trajectory",
        ),
        (
            "another sample rate",
            &|d| d["rate_hz"] = json!(100.0),
            400,
            "invalid_input",
        ),
        (
            "one velocity row missing",
            &|d| {
                d["velocities"].as_array_mut().unwrap().pop();
            },
            400,
            "invalid_input",
        ),
        (
            "not at rest at the start",
            &|d| d["velocities"][0][1] = json!(0.3),
            422,
            "unsafe_trajectory",
        ),
    ];
    for (what, f, status, kind) in cases {
        assert_error_shape(what, &corrupt(f), status, kind);
    }
    let a = s.post(
        "/api/execute",
        &json!({"trajectory": {"format": "something.else"}, "backend": "sim"}),
    );
    assert_error_shape("not a throw document", &a, 400, "invalid_input");

    // Missing or wrong token: refused before anything runs.
    assert_error_shape(
        "no token",
        &s.post_anonymous("/api/throws", ok_throw.to_string().as_bytes()),
        401,
        "unauthorized",
    );
    assert_error_shape(
        "no token (job)",
        &s.post_anonymous(
            "/api/jobs",
            br#"{"kind": "plan", "params": {"dataset": "x", "n": 3}}"#,
        ),
        401,
        "unauthorized",
    );

    // Every state-changing route the OpenAPI document lists refuses a missing token,
    // a wrong one (same length or not), another scheme and a token with extra bytes.
    let doc = s.get("/api/openapi.json").json();
    let mut posts = 0;
    for (path, item) in doc["paths"].as_object().unwrap() {
        for method in item.as_object().unwrap().keys() {
            assert!(
                ["get", "post", "delete"].contains(&method.as_str()),
                "{method} {path}: a route with another method needs its token check here"
            );
            if method == "get" {
                continue;
            }
            posts += 1;
            let path = path.replace("{id}", "1");
            let body = br#"{"kind": "plan", "params": {"dataset": "x", "n": 3}}"#;
            let wrong_same_len: String = TOKEN.chars().rev().collect();
            for header in [
                None,
                Some(format!("Bearer {wrong_same_len}")),
                Some("Bearer short".to_string()),
                Some(format!("Basic {TOKEN}")),
                Some(format!("Bearer {TOKEN}x")),
                Some(format!("Bearer  {TOKEN}")),
            ] {
                let a = match (method.as_str(), &header) {
                    ("post", None) => s.post_anonymous(&path, body),
                    ("post", Some(h)) => s.post_with_authorization(&path, h, body),
                    (_, h) => {
                        let mut lines =
                            vec![format!("Host: {}", s.url.trim_start_matches("http://"))];
                        lines.extend(h.iter().map(|h| format!("Authorization: {h}")));
                        s.raw_request("DELETE", &path, &lines, b"")
                    }
                };
                assert_error_shape(
                    &format!("{} {path} with {header:?}", method.to_uppercase()),
                    &a,
                    401,
                    "unauthorized",
                );
            }
        }
    }
    assert!(
        posts >= 5,
        "only {posts} POST routes in the OpenAPI document"
    );

    // DNS rebinding and cross-site requests: a foreign Host is refused on every route
    // the OpenAPI document lists (and on the page), a foreign or null Origin on every
    // POST, even with the right token.
    let port = s.url.rsplit(':').next().unwrap().to_string();
    let mut routes = vec![("GET".to_string(), "/".to_string())];
    for (path, item) in doc["paths"].as_object().unwrap() {
        for method in item.as_object().unwrap().keys() {
            let path = path
                .replace("{id}", "1")
                .replace("{name}", "d")
                .replace("{index}", "0");
            routes.push((method.to_uppercase(), path));
        }
    }
    let body = br#"{"kind": "plan", "params": {"dataset": "x", "n": 3}}"#;
    for (method, path) in &routes {
        for host in [
            format!("evil.example:{port}"),
            "evil.example".to_string(),
            format!("127.0.0.1.evil.example:{port}"),
            format!("localhost.evil.example:{port}"),
            format!("10.1.2.3:{port}"),
        ] {
            let a = s.raw_request(method, path, &[format!("Host: {host}")], body);
            assert_error_shape(
                &format!("{method} {path}, Host {host}"),
                &a,
                403,
                "forbidden_host",
            );
        }
        if method == "POST" || method == "DELETE" {
            for origin in [
                "http://evil.example",
                "null",
                "http://lab.example.evil.example",
            ] {
                let a = s.raw_request(
                    method,
                    path,
                    &[
                        format!("Host: 127.0.0.1:{port}"),
                        format!("Origin: {origin}"),
                    ],
                    body,
                );
                assert_error_shape(
                    &format!("{method} {path}, Origin {origin}"),
                    &a,
                    403,
                    "forbidden_host",
                );
            }
        }
    }
    // A refused POST's body is read before the refusal, by both guards in front of the
    // routes: the client's next request on the same kept-alive connection is answered.
    let host_line = format!("Host: 127.0.0.1:{port}");
    let auth_line = format!("Authorization: Bearer {TOKEN}");
    let json_line = "Content-Type: application/json".to_string();
    let big = vec![b' '; 60 * 1024];
    for (what, lines, status) in [
        (
            "a foreign Origin",
            vec![
                host_line.clone(),
                "Origin: http://evil.example".to_string(),
                json_line.clone(),
                auth_line.clone(),
            ],
            403,
        ),
        ("no token", vec![host_line.clone(), json_line.clone()], 401),
    ] {
        for _ in 0..5 {
            let answers = s.on_one_connection(&[
                ("POST", "/api/throws", lines.clone(), big.clone()),
                (
                    "GET",
                    "/api/health",
                    vec![host_line.clone(), auth_line.clone()],
                    Vec::new(),
                ),
            ]);
            let first = answers[0]
                .as_ref()
                .unwrap_or_else(|| panic!("no answer to a POST with {what}"));
            assert_eq!(first.status, status, "POST with {what}: {}", first.text());
            let next = answers[1].as_ref().unwrap_or_else(|| {
                panic!("the connection closed after the refusal of a POST with {what}")
            });
            assert_eq!(next.status, 200, "GET after {what}: {}", next.text());
        }
    }
    // A handler that answers without reading the body (a job's cancel and resume take
    // none) leaves nothing on the connection either.
    for path in ["/api/jobs/999999/cancel", "/api/jobs/999999/resume"] {
        let lines = vec![host_line.clone(), json_line.clone(), auth_line.clone()];
        for _ in 0..5 {
            let answers = s.on_one_connection(&[
                ("POST", path, lines.clone(), big.clone()),
                ("GET", "/api/health", lines.clone(), Vec::new()),
            ]);
            let first = answers[0].as_ref().expect("an answer to the POST");
            assert_eq!(first.status, 404, "POST {path}: {}", first.text());
            let next = answers[1]
                .as_ref()
                .unwrap_or_else(|| panic!("the connection closed after POST {path}"));
            assert_eq!(next.status, 200, "GET after POST {path}: {}", next.text());
        }
    }
    // Loopback names, the allowed host and the page's own origin pass the guard (a bad
    // body then gets the ordinary 400).
    for host in [
        format!("127.0.0.1:{port}"),
        format!("localhost:{port}"),
        format!("[::1]:{port}"),
        format!("lab.example:{port}"),
        "LAB.example.".to_string(),
    ] {
        let a = s.raw_request("GET", "/api/health", &[format!("Host: {host}")], b"");
        assert_eq!(
            a.status,
            200,
            "GET /api/health with Host {host}: {}",
            a.text()
        );
        let a = s.raw_request(
            "POST",
            "/api/throws",
            &[format!("Host: {host}"), format!("Origin: http://{host}")],
            b"{not json",
        );
        assert_error_shape(
            &format!("POST /api/throws from {host}"),
            &a,
            400,
            "invalid_input",
        );
    }

    assert!(
        s.database_digest() == before,
        "the bad requests changed the database"
    );
    // And the server still works.
    let a = s.post("/api/throws", &ok_throw);
    assert_eq!(a.status, 201, "{}", a.text());
}
