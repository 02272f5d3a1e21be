//! A real `dammp serve` process on a free loopback port with its own data directory,
//! and a small blocking HTTP client for it (status codes are answers, not errors).

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;

use crate::dammp_bin;

/// A running server, killed (SIGKILL) when dropped.
pub struct Server {
    child: Child,
    /// `http://127.0.0.1:PORT`.
    pub url: String,
    pub data: PathBuf,
    agent: ureq::Agent,
    token: Option<String>,
}

/// One HTTP answer.
#[derive(Debug, Clone)]
pub struct Answer {
    pub status: u16,
    pub content_type: String,
    pub body: Vec<u8>,
}

impl Answer {
    /// The body as JSON (panics with the body when it is not).
    pub fn json(&self) -> Value {
        serde_json::from_slice(&self.body).unwrap_or_else(|e| {
            panic!(
                "status {} body is not JSON ({e}): {}",
                self.status,
                String::from_utf8_lossy(&self.body)
            )
        })
    }

    pub fn text(&self) -> String {
        String::from_utf8_lossy(&self.body).into_owned()
    }
}

impl Server {
    /// Starts `dammp serve` on `data` with `extra` arguments (no first-run pipeline
    /// unless `extra` asks for it) and waits for its `listening` line.
    pub fn start(data: &Path, extra: &[&str]) -> Server {
        Self::start_logged(data, extra, None)
    }

    /// As [`Server::start`], with the server's log (standard error) written to `log`
    /// when given.
    pub fn start_logged(data: &Path, extra: &[&str], log: Option<&Path>) -> Server {
        Self::start_in(data, extra, log, &[])
    }

    /// As [`Server::start`], with `env` added to the server's environment (which its
    /// jobs' processes inherit).
    pub fn start_with_env(data: &Path, extra: &[&str], env: &[(&str, &std::ffi::OsStr)]) -> Server {
        Self::start_in(data, extra, None, env)
    }

    fn start_in(
        data: &Path,
        extra: &[&str],
        log: Option<&Path>,
        env: &[(&str, &std::ffi::OsStr)],
    ) -> Server {
        let stderr = match log {
            Some(p) => Stdio::from(std::fs::File::create(p).expect("log file")),
            None => Stdio::inherit(),
        };
        let mut args = vec!["serve", "--addr", "127.0.0.1:0", "--json"];
        if !extra.contains(&"--bootstrap") {
            args.extend(["--bootstrap", "off"]);
        }
        args.extend(extra);
        let mut cmd = Command::new(dammp_bin());
        cmd.envs(env.iter().copied());
        if log.is_some() {
            // Every request's line, so a test can read what the server logs.
            cmd.env("RUST_LOG", "debug");
        }
        let mut child = cmd
            .args(&args)
            .arg("--data")
            .arg(data)
            .stdout(Stdio::piped())
            .stderr(stderr)
            .spawn()
            .expect("dammp serve starts");
        let stdout = child.stdout.take().unwrap();
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines() {
                let Ok(line) = line else { break };
                if let Ok(v) = serde_json::from_str::<Value>(&line) {
                    if v["event"] == "listening" {
                        let _ = tx.send(v["url"].as_str().unwrap_or("").to_string());
                    }
                }
            }
        });
        let url = rx
            .recv_timeout(Duration::from_secs(60))
            .expect("dammp serve printed its listening line");
        let token = extra
            .iter()
            .position(|a| *a == "--token")
            .map(|i| extra[i + 1].to_string());
        let agent = ureq::Agent::config_builder()
            .http_status_as_error(false)
            .timeout_global(Some(Duration::from_secs(300)))
            .build()
            .new_agent();
        Server {
            child,
            url: url.trim_end_matches('/').to_string(),
            data: data.to_path_buf(),
            agent,
            token,
        }
    }

    /// The server's process id.
    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// Kills the process with SIGKILL and waits for it.
    pub fn kill(mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }

    fn answer(r: Result<ureq::http::Response<ureq::Body>, ureq::Error>) -> Answer {
        let mut r = r.expect("HTTP exchange");
        let content_type = r
            .headers()
            .get("content-type")
            .and_then(|v| v.to_str().ok())
            .unwrap_or("")
            .to_string();
        let body = r
            .body_mut()
            .with_config()
            .limit(256 * 1024 * 1024)
            .read_to_vec()
            .expect("body");
        Answer {
            status: r.status().as_u16(),
            content_type,
            body,
        }
    }

    /// GETs `path`. A GET that gets no answer at all (a pooled keep-alive connection
    /// the server had already closed) is sent once more on a fresh connection.
    pub fn get(&self, path: &str) -> Answer {
        let url = format!("{}{path}", self.url);
        match self.agent.get(&url).call() {
            Err(ureq::Error::Io(_)) => {
                std::thread::sleep(Duration::from_millis(100));
                Self::answer(self.agent.get(&url).call())
            }
            r => Self::answer(r),
        }
    }

    /// Sends `method` on `path` with a JSON body (or none) and exactly the bearer token
    /// given (none: no `Authorization` header), whatever the server was started with.
    pub fn request_as(
        &self,
        method: &str,
        path: &str,
        body: Option<&[u8]>,
        token: Option<&str>,
    ) -> Answer {
        let url = format!("{}{path}", self.url);
        let mut req = ureq::http::Request::builder().method(method).uri(&url);
        if let Some(t) = token {
            req = req.header("authorization", format!("Bearer {t}"));
        }
        if body.is_some() {
            req = req.header("content-type", "application/json");
        }
        let req = req
            .body(body.unwrap_or_default().to_vec())
            .expect("request");
        Self::answer(self.agent.run(req))
    }

    /// POSTs raw bytes as JSON, with the server's token when it has one.
    pub fn post_raw(&self, path: &str, body: &[u8]) -> Answer {
        let mut req = self
            .agent
            .post(format!("{}{path}", self.url))
            .header("content-type", "application/json");
        if let Some(t) = &self.token {
            req = req.header("authorization", format!("Bearer {t}"));
        }
        Self::answer(req.send(body))
    }

    /// POSTs a body larger than the server accepts over a plain socket: the server may
    /// answer and close before the whole body is sent, so write errors are expected
    /// and ignored; the answer is whatever came back.
    pub fn post_oversized(&self, path: &str, body: &[u8]) -> Answer {
        use std::io::{Read, Write};
        let addr = self.url.trim_start_matches("http://").to_string();
        let mut s = std::net::TcpStream::connect(&addr).expect("connect");
        s.set_read_timeout(Some(Duration::from_secs(60))).unwrap();
        let mut head = format!(
            "POST {path} HTTP/1.1\r\nHost: {addr}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n",
            body.len()
        );
        if let Some(t) = &self.token {
            head.push_str(&format!("Authorization: Bearer {t}\r\n"));
        }
        head.push_str("\r\n");
        s.write_all(head.as_bytes()).expect("request head");
        let writer = {
            let mut w = s.try_clone().unwrap();
            let body = body.to_vec();
            std::thread::spawn(move || {
                let _ = w.write_all(&body);
            })
        };
        let mut raw = Vec::new();
        let mut buf = [0u8; 8192];
        loop {
            match s.read(&mut buf) {
                Ok(0) => break,
                Ok(n) => raw.extend_from_slice(&buf[..n]),
                Err(_) => break,
            }
        }
        let _ = s.shutdown(std::net::Shutdown::Both);
        let _ = writer.join();
        parse_raw_answer(&raw, "the oversized body")
    }

    /// Sends one request over a plain socket with exactly the given head lines after
    /// the request line (`Host` included, so a test can name any host), the server's
    /// token on a POST when it has one, and `body`.
    pub fn raw_request(
        &self,
        method: &str,
        path: &str,
        head_lines: &[String],
        body: &[u8],
    ) -> Answer {
        use std::io::{Read, Write};
        let addr = self.url.trim_start_matches("http://").to_string();
        let mut s = std::net::TcpStream::connect(&addr).expect("connect");
        s.set_read_timeout(Some(Duration::from_secs(60))).unwrap();
        let mut head = format!("{method} {path} HTTP/1.1\r\n");
        for l in head_lines {
            head.push_str(l);
            head.push_str("\r\n");
        }
        if method == "POST" {
            head.push_str("Content-Type: application/json\r\n");
            if let Some(t) = &self.token {
                head.push_str(&format!("Authorization: Bearer {t}\r\n"));
            }
        }
        head.push_str(&format!(
            "Content-Length: {}\r\nConnection: close\r\n\r\n",
            body.len()
        ));
        s.write_all(head.as_bytes()).expect("request head");
        s.write_all(body).expect("request body");
        let mut raw = Vec::new();
        let _ = s.read_to_end(&mut raw);
        parse_raw_answer(&raw, &format!("{method} {path}"))
    }

    /// Sends `requests` (method, path, extra head lines, body) one after the other on
    /// one kept-alive connection, each after the previous answer has been read; the
    /// answers, with `None` for a request the connection closed before answering. The
    /// head lines are sent as given: no token is added.
    pub fn on_one_connection(
        &self,
        requests: &[(&str, &str, Vec<String>, Vec<u8>)],
    ) -> Vec<Option<Answer>> {
        use std::io::{BufRead, BufReader, Read, Write};
        let addr = self.url.trim_start_matches("http://").to_string();
        let stream = std::net::TcpStream::connect(&addr).expect("connect");
        stream
            .set_read_timeout(Some(Duration::from_secs(60)))
            .unwrap();
        let mut writer = stream.try_clone().expect("a second handle on the socket");
        let mut reader = BufReader::new(stream);
        let mut answers = Vec::new();
        for (method, path, lines, body) in requests {
            let mut head = format!("{method} {path} HTTP/1.1\r\n");
            for l in lines {
                head.push_str(l);
                head.push_str("\r\n");
            }
            head.push_str(&format!("Content-Length: {}\r\n\r\n", body.len()));
            if writer.write_all(head.as_bytes()).is_err() || writer.write_all(body).is_err() {
                answers.push(None);
                continue;
            }
            // The head up to its blank line, then exactly Content-Length bytes.
            let mut raw = Vec::new();
            let mut length = 0usize;
            loop {
                let mut line = String::new();
                match reader.read_line(&mut line) {
                    Ok(0) | Err(_) => break,
                    Ok(_) => {}
                }
                if let Some((k, v)) = line.split_once(':') {
                    if k.eq_ignore_ascii_case("content-length") {
                        length = v.trim().parse().unwrap_or(0);
                    }
                }
                raw.extend_from_slice(line.as_bytes());
                if line == "\r\n" {
                    break;
                }
            }
            if raw.is_empty() {
                answers.push(None);
                continue;
            }
            let mut body = vec![0u8; length];
            if reader.read_exact(&mut body).is_err() {
                answers.push(None);
                continue;
            }
            raw.extend_from_slice(&body);
            answers.push(Some(parse_raw_answer(&raw, &format!("{method} {path}"))));
        }
        answers
    }

    /// POSTs raw bytes with `authorization` set to exactly `header`.
    pub fn post_with_authorization(&self, path: &str, header: &str, body: &[u8]) -> Answer {
        let req = self
            .agent
            .post(format!("{}{path}", self.url))
            .header("content-type", "application/json")
            .header("authorization", header);
        Self::answer(req.send(body))
    }

    /// POSTs raw bytes without any token.
    pub fn post_anonymous(&self, path: &str, body: &[u8]) -> Answer {
        let req = self
            .agent
            .post(format!("{}{path}", self.url))
            .header("content-type", "application/json");
        Self::answer(req.send(body))
    }

    /// POSTs `body` with its `content_type`, with the server's token when it has one.
    pub fn post_typed(&self, path: &str, content_type: &str, body: &[u8]) -> Answer {
        let mut req = self
            .agent
            .post(format!("{}{path}", self.url))
            .header("content-type", content_type);
        if let Some(t) = &self.token {
            req = req.header("authorization", format!("Bearer {t}"));
        }
        Self::answer(req.send(body))
    }

    pub fn post(&self, path: &str, body: &Value) -> Answer {
        self.post_raw(path, body.to_string().as_bytes())
    }

    /// DELETE (no route has it), with the server's token when it has one.
    pub fn delete(&self, path: &str) -> Answer {
        let mut req = self.agent.delete(format!("{}{path}", self.url));
        if let Some(t) = &self.token {
            req = req.header("authorization", format!("Bearer {t}"));
        }
        Self::answer(req.call())
    }

    /// Follows a job's event stream to its end; returns every `job` event.
    pub fn job_events(&self, id: i64) -> Vec<Value> {
        let mut r = self
            .agent
            .get(format!("{}/api/jobs/{id}/events", self.url))
            .call()
            .expect("event stream");
        assert_eq!(r.status().as_u16(), 200);
        let reader = BufReader::new(r.body_mut().as_reader());
        let mut events = Vec::new();
        for line in reader.lines() {
            let line = line.expect("event stream line");
            if let Some(data) = line.strip_prefix("data:") {
                events.push(serde_json::from_str(data.trim()).expect("event data is JSON"));
            }
        }
        events
    }

    /// Polls a job until it reaches a final status.
    pub fn wait_job(&self, id: i64, timeout: Duration) -> Value {
        let t0 = Instant::now();
        loop {
            let job = self.get(&format!("/api/jobs/{id}")).json();
            let s = job["status"].as_str().unwrap_or("").to_string();
            if ["done", "failed", "cancelled", "interrupted"].contains(&s.as_str()) {
                return job;
            }
            assert!(
                t0.elapsed() < timeout,
                "job {id} still {job} after {timeout:?}"
            );
            std::thread::sleep(Duration::from_millis(200));
        }
    }

    /// A digest of every row of every table of the server's database (read-only).
    pub fn database_digest(&self) -> String {
        database_digest(&self.data.join("dammp.sqlite"))
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Every row of every table of an SQLite file, in rowid order, as one string.
pub fn database_digest(path: &Path) -> String {
    let db =
        rusqlite::Connection::open_with_flags(path, rusqlite::OpenFlags::SQLITE_OPEN_READ_ONLY)
            .expect("open database read-only");
    let tables: Vec<String> = db
        .prepare("SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY name")
        .unwrap()
        .query_map([], |r| r.get(0))
        .unwrap()
        .collect::<Result<_, _>>()
        .unwrap();
    let mut out = String::new();
    for t in tables {
        let mut stmt = db.prepare(&format!("SELECT * FROM \"{t}\"")).unwrap();
        let cols = stmt.column_count();
        let mut rows = stmt.query([]).unwrap();
        out.push_str(&format!("# {t}\n"));
        while let Some(row) = rows.next().unwrap() {
            for c in 0..cols {
                let v: rusqlite::types::Value = row.get(c).unwrap();
                out.push_str(&format!("{v:?}|"));
            }
            out.push('\n');
        }
    }
    out
}

/// Status, content type and JSON body of a raw HTTP/1.1 answer.
fn parse_raw_answer(raw: &[u8], what: &str) -> Answer {
    let text = String::from_utf8_lossy(raw).into_owned();
    let (head, rest) = text.split_once("\r\n\r\n").unwrap_or((&text, ""));
    let status = head
        .split_whitespace()
        .nth(1)
        .and_then(|c| c.parse().ok())
        .unwrap_or_else(|| panic!("no HTTP answer to {what}: {text:?}"));
    let content_type = head
        .lines()
        .find_map(|l| {
            let (k, v) = l.split_once(':')?;
            k.eq_ignore_ascii_case("content-type")
                .then(|| v.trim().to_string())
        })
        .unwrap_or_default();
    // A chunked body: take the JSON object between the first '{' and the last '}'.
    let body = match (rest.find('{'), rest.rfind('}')) {
        (Some(a), Some(b)) if b > a => rest.as_bytes()[a..=b].to_vec(),
        _ => rest.as_bytes().to_vec(),
    };
    Answer {
        status,
        content_type,
        body,
    }
}
