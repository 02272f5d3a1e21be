//! A shared server with a token file (`dammp add-user`, `dammp serve --tokens`): the
//! role matrix over every route of the OpenAPI document that changes state, job
//! control by owner, the job quotas (429, nothing started), who made each job and
//! throw, and no token in any answer or log line.

use std::collections::BTreeMap;

use dammp_tests::dammp;
use dammp_tests::server::{Answer, Server};
use serde_json::{json, Value};

/// The least role each state-changing route needs, written here independently of the
/// server's table: a route the OpenAPI document lists and this table lacks fails.
const EXPECTED: &[(&str, &str, &str)] = &[
    ("post", "/api/throws", "operator"),
    ("post", "/api/execute", "operator"),
    ("post", "/api/trials/{id}/landing", "operator"),
    ("post", "/api/trials/{id}/landing/frames", "operator"),
    ("post", "/api/models/{name}/adapt", "operator"),
    ("post", "/api/jobs", "researcher"),
    ("post", "/api/jobs/{id}/cancel", "operator"),
    ("post", "/api/jobs/{id}/resume", "operator"),
    ("delete", "/api/trials/{id}", "admin"),
];

const ROLES: &[&str] = &["viewer", "operator", "researcher", "admin"];

fn rank(role: &str) -> usize {
    ROLES.iter().position(|r| *r == role).unwrap()
}

/// Adds a user to the token file through the real CLI; answers the token.
fn add_user(file: &std::path::Path, name: &str, role: &str) -> String {
    let run = dammp()
        .json()
        .args(&["add-user", "--tokens"])
        .args(&[file.to_str().unwrap(), "--name", name, "--role", role])
        .run()
        .success();
    let v = run.json();
    assert_eq!(v["user"], name);
    assert_eq!(v["role"], role);
    v["token"].as_str().unwrap().to_string()
}

/// A request body and path that passes the access check and then fails cheaply in
/// the handler (unknown id, missing field), so an allowed call does no work.
fn probe(method: &str, pattern: &str) -> (String, Option<Vec<u8>>) {
    let path = pattern
        .replace("{id}", "999999")
        .replace("{name}", "no-such-model");
    let body = match (method, pattern) {
        ("delete", _) => None,
        (_, "/api/trials/{id}/landing") => Some(br#"{"x": 1.0, "y": 0.0}"#.to_vec()),
        _ => Some(b"{}".to_vec()),
    };
    (path, body)
}

struct Seen {
    answers: Vec<String>,
}

impl Seen {
    fn keep(&mut self, a: Answer) -> Answer {
        self.answers.push(a.text());
        a
    }
}

#[test]
fn roles_quotas_owners_and_no_token_in_answers_or_logs() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("tokens.toml");
    let mut tokens = BTreeMap::new();
    for (name, role) in [
        ("vera", "viewer"),
        ("otto", "operator"),
        ("rita", "researcher"),
        ("ralf", "researcher"),
        ("ada", "admin"),
    ] {
        tokens.insert(name, add_user(&file, name, role));
    }
    // The file keeps hashes only; quotas are set in it.
    let mut text = std::fs::read_to_string(&file).unwrap();
    for t in tokens.values() {
        assert!(!text.contains(t.as_str()), "a token is stored in clear");
    }
    text.push_str("\n[quotas.researcher]\njobs = 2\nheavy_jobs = 1\n");
    std::fs::write(&file, &text).unwrap();
    // A bad file is refused before anything listens.
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "[[users]]\nname = \"x\"\nrole = \"boss\"\n").unwrap();
    let refused = dammp()
        .data(&dir.path().join("unused"))
        .args(&["serve", "--addr", "127.0.0.1:0", "--tokens"])
        .args(&[bad.to_str().unwrap()])
        .run();
    assert_ne!(refused.code, 0, "a bad token file starts a server");

    let data = dir.path().join("data");
    let log = dir.path().join("server.log");
    let server = Server::start_logged(&data, &["--tokens", file.to_str().unwrap()], Some(&log));
    let mut seen = Seen {
        answers: Vec::new(),
    };
    let as_user = |name: &str| Some(tokens[name].as_str());

    // Open without a token: health, session, the OpenAPI document, the page.
    for path in ["/api/health", "/api/session", "/api/openapi.json", "/"] {
        let a = seen.keep(server.request_as("GET", path, None, None));
        assert_eq!(a.status, 200, "{path} without a token");
    }
    let s = server.request_as("GET", "/api/session", None, None).json();
    assert_eq!(
        (s["auth"].clone(), s["token_needed"].clone()),
        (json!("users"), json!(true))
    );
    let s = seen
        .keep(server.request_as("GET", "/api/session", None, as_user("vera")))
        .json();
    assert_eq!(
        (s["user"].clone(), s["role"].clone()),
        (json!("vera"), json!("viewer"))
    );
    assert_eq!(s["token_needed"], false);
    // Reads need a token, any role's.
    assert_eq!(
        server.request_as("GET", "/api/trials", None, None).status,
        401
    );
    assert_eq!(
        server
            .request_as("GET", "/api/trials", None, Some("dammp_guess"))
            .status,
        401
    );
    for name in tokens.keys() {
        let a = seen.keep(server.request_as("GET", "/api/jobs", None, as_user(name)));
        assert_eq!(a.status, 200, "{name} reads jobs");
    }

    // The role matrix over every route of the OpenAPI document that changes state.
    let doc = server
        .request_as("GET", "/api/openapi.json", None, None)
        .json();
    let mut listed = Vec::new();
    for (path, item) in doc["paths"].as_object().unwrap() {
        for method in ["post", "put", "patch", "delete"] {
            if item.get(method).is_some() {
                listed.push((method.to_string(), path.clone()));
            }
        }
    }
    let mut expected: Vec<(String, String)> = EXPECTED
        .iter()
        .map(|(m, p, _)| (m.to_string(), p.to_string()))
        .collect();
    listed.sort();
    expected.sort();
    assert_eq!(listed, expected, "routes that change state vs the table");
    for (method, pattern, least) in EXPECTED {
        let (path, body) = probe(method, pattern);
        let m = method.to_uppercase();
        let a = seen.keep(server.request_as(&m, &path, body.as_deref(), None));
        assert_eq!(a.status, 401, "{m} {path} without a token: {}", a.text());
        assert_eq!(a.json()["error"]["kind"], "unauthorized");
        let a = server.request_as(&m, &path, body.as_deref(), Some("dammp_not-a-user"));
        assert_eq!(a.status, 401, "{m} {path} with an unknown token");
        for (name, role) in [
            ("vera", "viewer"),
            ("otto", "operator"),
            ("rita", "researcher"),
            ("ada", "admin"),
        ] {
            let a = seen.keep(server.request_as(&m, &path, body.as_deref(), as_user(name)));
            if rank(role) >= rank(least) {
                assert!(
                    a.status != 401 && a.status != 403,
                    "{role} may {m} {path}, got {}: {}",
                    a.status,
                    a.text()
                );
            } else {
                assert_eq!(a.status, 403, "{role} may not {m} {path}: {}", a.text());
                let e = a.json();
                assert_eq!(e["error"]["kind"], "forbidden");
                assert!(e["error"]["message"].as_str().unwrap().contains(least));
            }
        }
    }
    let jobs_now = |seen: &mut Seen| -> Vec<Value> {
        let a = seen.keep(server.request_as("GET", "/api/jobs", None, as_user("vera")));
        a.json()["jobs"].as_array().unwrap().clone()
    };
    assert!(
        jobs_now(&mut seen).is_empty(),
        "a refused or invalid request started a job"
    );

    // Quotas: rita's heavy plan takes her heavy quota and the server's one heavy slot.
    let heavy = json!({"kind": "plan", "params": {"dataset": "big", "n": 50000}}).to_string();
    let light = json!({"kind": "plan", "params": {"dataset": "small", "n": 2}}).to_string();
    let paper = json!({"kind": "reproduce", "params": {"preset": "paper"}}).to_string();
    let post_job = |seen: &mut Seen, who: &str, body: &str| -> Answer {
        seen.keep(server.request_as("POST", "/api/jobs", Some(body.as_bytes()), as_user(who)))
    };
    let first = post_job(&mut seen, "rita", &heavy);
    assert_eq!(first.status, 202, "{}", first.text());
    let first = first.json();
    assert_eq!(first["owner"], "rita");
    assert_eq!(first["heavy"], true);
    let first_id = first["id"].as_i64().unwrap();
    for (who, why) in [
        ("rita", "rita may have 1 heavy"),
        ("ralf", "heavy jobs at once"),
    ] {
        let a = post_job(&mut seen, who, &paper);
        assert_eq!(a.status, 429, "{who}: {}", a.text());
        let e = a.json();
        assert_eq!(e["error"]["kind"], "quota_exceeded");
        let msg = e["error"]["message"].as_str().unwrap();
        assert!(
            msg.contains(why) && msg.contains(&format!("#{first_id}")),
            "{msg}"
        );
        assert_eq!(e["error"]["running"][0]["id"], first_id);
    }
    let second = post_job(&mut seen, "rita", &light);
    assert_eq!(second.status, 202, "{}", second.text());
    let second_id = second.json()["id"].as_i64().unwrap();
    let third = post_job(&mut seen, "rita", &light);
    assert_eq!(third.status, 429, "{}", third.text());
    assert!(third.json()["error"]["message"]
        .as_str()
        .unwrap()
        .contains("the researcher quota is 2"));
    assert_eq!(jobs_now(&mut seen).len(), 2, "a refused start stored a job");

    // Job control: the owner or an admin.
    let cancel = |seen: &mut Seen, who: &str, id: i64| -> Answer {
        seen.keep(server.request_as(
            "POST",
            &format!("/api/jobs/{id}/cancel"),
            Some(b"{}"),
            as_user(who),
        ))
    };
    let a = cancel(&mut seen, "ralf", first_id);
    assert_eq!(a.status, 403, "{}", a.text());
    assert!(a.json()["error"]["message"]
        .as_str()
        .unwrap()
        .contains("started by rita"));
    assert_eq!(cancel(&mut seen, "ada", first_id).status, 200);
    assert_eq!(cancel(&mut seen, "rita", second_id).status, 200);
    let t0 = std::time::Instant::now();
    while jobs_now(&mut seen)
        .iter()
        .any(|j| j["status"] == "queued" || j["status"] == "running")
    {
        assert!(t0.elapsed().as_secs() < 60, "cancelled jobs never stopped");
        std::thread::sleep(std::time::Duration::from_millis(200));
    }
    // With the slot free again, ralf's heavy job is admitted; cancel it at once.
    let a = post_job(&mut seen, "ralf", &heavy);
    assert_eq!(a.status, 202, "{}", a.text());
    let ralf_id = a.json()["id"].as_i64().unwrap();
    assert_eq!(cancel(&mut seen, "ralf", ralf_id).status, 200);
    for j in jobs_now(&mut seen) {
        assert!(j["owner"] == "rita" || j["owner"] == "ralf", "{j}");
    }

    // A throw records who made it.
    let body = json!({"r": 1.8, "method": "planning", "backend": "kinematic"}).to_string();
    let a = seen.keep(server.request_as(
        "POST",
        "/api/throws",
        Some(body.as_bytes()),
        as_user("otto"),
    ));
    assert_eq!(a.status, 201, "{}", a.text());
    let id = a.json()["id"].as_i64().unwrap();
    let page = seen
        .keep(server.request_as("GET", "/api/trials", None, as_user("vera")))
        .json();
    assert_eq!(page["trials"][0]["made_by"], "otto");
    // Deleting it is an admin's.
    let path = format!("/api/trials/{id}");
    assert_eq!(
        server
            .request_as("DELETE", &path, None, as_user("rita"))
            .status,
        403
    );
    assert_eq!(
        server
            .request_as("DELETE", &path, None, as_user("ada"))
            .status,
        204
    );
    assert_eq!(
        server.request_as("GET", &path, None, as_user("ada")).status,
        404
    );

    // No answer and no log line carries a token.
    drop(server);
    let log_text = std::fs::read_to_string(&log).unwrap();
    assert!(
        log_text.contains("request"),
        "the log has request lines: {log_text}"
    );
    for (name, t) in &tokens {
        for a in &seen.answers {
            assert!(!a.contains(t.as_str()), "{name}'s token in an answer: {a}");
        }
        assert!(!log_text.contains(t.as_str()), "{name}'s token in the log");
        // Nor a piece of one (the first 64 of its 256 random bits).
        let token_piece = &t["dammp_".len().."dammp_".len() + 16];
        assert!(
            !log_text.contains(token_piece),
            "part of {name}'s token in the log"
        );
    }
}
