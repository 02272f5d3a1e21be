//! Support for the end-to-end tests in `tests/`: the one way a test runs the real
//! `dammp` binary that `cargo test --workspace` builds alongside the test executables
//! ([`dammp`] -> [`Dammp`] -> [`Run`]), the real server ([`server`]), and a database of
//! a test's own on a PostgreSQL server when one is given ([`postgres`]).
//!
//! Convention: unit tests live next to the code in `#[cfg(test)] mod tests`; tests of
//! one crate's public API in that crate's `tests/`; anything that runs the binary or
//! the server lives here and goes through these helpers.

use std::ffi::OsString;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use serde_json::Value;

/// Path of the `dammp` binary in the same target directory as the running test
/// (`target/<profile>/deps/<test>` -> `target/<profile>/dammp`).
pub fn dammp_bin() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    let profile_dir = exe
        .parent()
        .and_then(|deps| deps.parent())
        .expect("test executable lives in target/<profile>/deps");
    let bin = profile_dir.join(format!("dammp{}", std::env::consts::EXE_SUFFIX));
    assert!(
        bin.is_file(),
        "{} is missing: run the tests with `cargo test --workspace`, which builds it",
        bin.display()
    );
    bin
}

/// A `dammp` command line to run: `dammp().data(dir).json().args(&[...]).run()`.
pub fn dammp() -> Dammp {
    Dammp {
        args: Vec::new(),
        env: Vec::new(),
        stdin: None,
    }
}

/// A `dammp` command line being built.
pub struct Dammp {
    args: Vec<OsString>,
    env: Vec<(OsString, OsString)>,
    stdin: Option<String>,
}

impl Dammp {
    /// `--data DIR`.
    pub fn data(mut self, dir: &Path) -> Self {
        self.args.push("--data".into());
        self.args.push(dir.into());
        self
    }

    /// `--json`: one JSON object (or JSON lines) on standard output.
    pub fn json(mut self) -> Self {
        self.args.push("--json".into());
        self
    }

    /// More arguments, in order.
    pub fn args(mut self, args: &[&str]) -> Self {
        self.args.extend(args.iter().map(OsString::from));
        self
    }

    /// An environment variable of the run.
    pub fn env(mut self, key: &str, value: impl Into<OsString>) -> Self {
        self.env.push((key.into(), value.into()));
        self
    }

    /// Text written to standard input (which is then closed).
    pub fn stdin(mut self, text: &str) -> Self {
        self.stdin = Some(text.to_string());
        self
    }

    /// Runs it to the end.
    pub fn run(self) -> Run {
        let mut child = Command::new(dammp_bin())
            .args(&self.args)
            .envs(self.env.iter().map(|(k, v)| (k, v)))
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("dammp starts");
        let mut stdin = child.stdin.take().expect("piped stdin");
        if let Some(text) = &self.stdin {
            stdin.write_all(text.as_bytes()).expect("stdin accepts");
        }
        drop(stdin);
        let out = child.wait_with_output().expect("dammp ends");
        Run {
            args: self.args,
            code: out.status.code().unwrap_or(-1),
            stdout: String::from_utf8(out.stdout).expect("utf-8 output"),
            stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
        }
    }
}

/// A finished `dammp` run.
pub struct Run {
    args: Vec<OsString>,
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

impl Run {
    pub fn ok(&self) -> bool {
        self.code == 0
    }

    /// The run, after asserting it exited with 0.
    pub fn success(self) -> Self {
        assert_eq!(self.code, 0, "{self}");
        self
    }

    /// The last line of standard output as JSON: the result (or the error object) of a
    /// command run with `--json`.
    pub fn json(&self) -> Value {
        let last = self
            .stdout
            .lines()
            .last()
            .unwrap_or_else(|| panic!("no output from {self}"));
        serde_json::from_str(last).unwrap_or_else(|e| panic!("{e} in the last line of {self}"))
    }

    /// Every line of standard output as JSON (streaming commands).
    pub fn lines(&self) -> Vec<Value> {
        self.stdout
            .lines()
            .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: `{l}` of {self}")))
            .collect()
    }
}

impl std::fmt::Display for Run {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "dammp {:?} (exit {}): stdout `{}` stderr `{}`",
            self.args,
            self.code,
            self.stdout.trim_end(),
            self.stderr.trim_end()
        )
    }
}

/// Runs `dammp` with `args`; returns the exit code and standard output (shorthand for
/// [`dammp`]`().args(args).run()`).
pub fn run_dammp(args: &[&str]) -> (i32, String) {
    let run = dammp().args(args).run();
    (run.code, run.stdout)
}

/// Every stored throw of a dataset as `dammp dataset throws --json` prints it (index,
/// target, parameters, throw state, statistics), without the planner's wall-clock stage
/// times: what two runs of the same seed store alike, whichever store and shards.
pub fn stored_throws(data: &Path, store: Option<&str>, dataset: &str) -> Vec<Value> {
    let mut args = vec!["dataset", "throws", dataset, "--limit", "100000"];
    if let Some(s) = store {
        args.extend(["--store", s]);
    }
    let v = dammp().data(data).json().args(&args).run().success().json();
    let mut rows = v["throws"].as_array().expect("a throws list").clone();
    for row in &mut rows {
        let timed = row["stats"]
            .as_object_mut()
            .expect("statistics")
            .remove("seconds");
        assert!(timed.is_some(), "no stage times in {row}");
    }
    rows
}

/// `dammp trials NAME` of a data directory (and `store`) as JSON: every trial's
/// target, landing, error and seed, and the set's counts; the set must hold trials.
pub fn stored_trials(data: &Path, store: Option<&str>, name: &str) -> Value {
    let mut args = vec!["trials", name];
    if let Some(s) = store {
        args.extend(["--store", s]);
    }
    let v = dammp().data(data).json().args(&args).run().success().json();
    assert!(
        v["rows"].as_array().is_some_and(|r| !r.is_empty()),
        "no trials in {name}: {v}"
    );
    v
}

pub mod postgres;
pub mod server;
