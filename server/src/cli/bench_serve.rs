//! `dammp bench serve`: a bounded load test of the HTTP server on loopback. It starts a
//! real `dammp serve` on a fresh temporary data directory and, for each client count,
//! sends a fixed number of `sim` throw requests (motion planning, drag on, random
//! targets in 1.5-2.0 m) from that many concurrent clients, then prints throughput and
//! latency percentiles.
//!
//! With `--dammp-targets N` the server instead starts with its bootstrap (the quick
//! pipeline a fresh user gets), the bench waits for that job to finish, and then throws
//! DA-MMP (sim, drag on, the server's default generator) at N random targets in
//! 1.5-2.0 m within +-20 degrees, one at a time after a warm-up throw: it prints the
//! hit rate, the landing errors and the click-to-landing time (request to stored
//! result) p50 / p95.

use dammp_shared::vocab::EVALUATION_RANGE_M;
use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use clap::Args;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::{json, Value};

use super::output::{print_line, AppError, Report};
use dammp_app::ErrorKind;
use dammp_core::protocol::execution_seed;

/// The job `--busy-job` runs beside the throws.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum BusyJob {
    TrainAe,
    Reproduce,
}

impl BusyJob {
    fn name(self) -> &'static str {
        match self {
            BusyJob::TrainAe => "train-ae",
            BusyJob::Reproduce => "reproduce",
        }
    }

    fn body(self) -> Value {
        match self {
            BusyJob::TrainAe => json!({"kind": "train-ae", "params": {"dataset": "quick",
                "model": "bench-busy", "preset": "paper"}}),
            BusyJob::Reproduce => json!({"kind": "reproduce", "params": {"preset": "paper"}}),
        }
    }
}

#[derive(Debug, Args)]
pub struct BenchServeArgs {
    /// Client counts to measure, comma separated.
    #[arg(long, value_delimiter = ',', default_value = "1,4,16")]
    pub clients: Vec<usize>,
    /// Throw requests per client count.
    #[arg(long, default_value_t = 48)]
    pub requests: usize,
    /// Seed of the targets.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// DA-MMP throws after the bootstrap pipeline (0: skip; the server then starts
    /// without bootstrap).
    #[arg(long, default_value_t = 0)]
    pub dammp_targets: usize,
    /// Seconds to wait for the bootstrap pipeline.
    #[arg(long, default_value_t = 3600)]
    pub bootstrap_timeout: u64,
    /// Measure with a paper-preset job running on the server, started after the
    /// bootstrap and stopped with the server at the end: `train-ae` (the paper's
    /// autoencoder schedule on the bootstrap dataset) or `reproduce` (the paper
    /// preset's reproduction, planning its 90 000 throws on every core). How responsive
    /// throws stay while a job works.
    #[arg(long, value_enum)]
    pub busy_job: Option<BusyJob>,
    /// The server's `--job-nice` (CPU priority of its jobs; 0 runs them as the
    /// server's equals).
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u8).range(0..=19))]
    pub job_nice: u8,
}

/// The server child, killed when dropped; its data directory removed.
pub(super) struct ServerProc {
    child: Child,
    dir: std::path::PathBuf,
}

impl ServerProc {
    pub(super) fn pid(&self) -> u32 {
        self.child.id()
    }
}

impl Drop for ServerProc {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// Starts `dammp serve` on a fresh temporary data directory; answers its URL.
pub(super) fn start_server(
    bootstrap: bool,
    job_nice: u8,
) -> Result<(ServerProc, String), AppError> {
    let io = |e: std::io::Error| AppError::from_source(ErrorKind::Io, e);
    let dir = std::env::temp_dir().join(format!("dammp-bench-serve-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(io)?;
    let exe = std::env::current_exe().map_err(io)?;
    let mut child = Command::new(exe)
        .args([
            "serve",
            "--addr",
            "127.0.0.1:0",
            "--bootstrap",
            if bootstrap { "on" } else { "off" },
            "--job-nice",
            &job_nice.to_string(),
            "--json",
            "--data",
        ])
        .arg(&dir)
        .env("RUST_LOG", "warn")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .map_err(io)?;
    let stdout = child.stdout.take().expect("piped");
    let proc = ServerProc { child, dir };
    let mut line = String::new();
    let mut reader = BufReader::new(stdout);
    loop {
        line.clear();
        if reader.read_line(&mut line).map_err(io)? == 0 {
            return Err(AppError::new(
                ErrorKind::Io,
                "the server exited before listening",
            ));
        }
        if let Ok(v) = serde_json::from_str::<Value>(&line) {
            if let Some(url) = v["url"].as_str() {
                // Keep draining its output so it never blocks on a full pipe.
                std::thread::spawn(move || for _ in reader.lines() {});
                return Ok((proc, url.to_string()));
            }
        }
    }
}

/// Percentile by nearest rank of sorted values.
pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let rank = ((p / 100.0) * sorted.len() as f64).ceil() as usize;
    sorted[rank.clamp(1, sorted.len()) - 1]
}

struct Level {
    clients: usize,
    seconds: f64,
    latencies_ms: Vec<f64>,
    failures: usize,
}

fn run_level(url: &str, clients: usize, requests: usize, seed: u64) -> Level {
    let next = Arc::new(AtomicUsize::new(0));
    let t0 = Instant::now();
    let handles: Vec<_> = (0..clients)
        .map(|_| {
            let next = next.clone();
            let url = format!("{url}/api/throws");
            std::thread::spawn(move || {
                let agent = agent();
                let mut lat = Vec::new();
                let mut failures = 0;
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    if i >= requests {
                        break;
                    }
                    let mut rng = ChaCha8Rng::seed_from_u64(execution_seed(seed, i));
                    let body = json!({"r": rng.random_range(EVALUATION_RANGE_M.0..EVALUATION_RANGE_M.1),
                        "angle_deg": rng.random_range(-20.0..20.0),
                        "method": "planning", "backend": "sim", "seed": i});
                    let t = Instant::now();
                    let ok = agent
                        .post(&url)
                        .header("content-type", "application/json")
                        .send(body.to_string().as_bytes())
                        .is_ok_and(|r| r.status().as_u16() == 201);
                    lat.push(t.elapsed().as_secs_f64() * 1e3);
                    failures += usize::from(!ok);
                }
                (lat, failures)
            })
        })
        .collect();
    let mut latencies_ms = Vec::new();
    let mut failures = 0;
    for h in handles {
        let (l, f) = h.join().expect("client thread");
        latencies_ms.extend(l);
        failures += f;
    }
    latencies_ms.sort_by(f64::total_cmp);
    Level {
        clients,
        seconds: t0.elapsed().as_secs_f64(),
        latencies_ms,
        failures,
    }
}

pub(super) fn agent() -> ureq::Agent {
    ureq::Agent::config_builder()
        .http_status_as_error(false)
        .timeout_global(Some(Duration::from_secs(300)))
        .build()
        .new_agent()
}

/// Waits for the bootstrap pipeline job to finish.
fn wait_for_pipeline(url: &str, timeout_s: u64, as_json: bool) -> Result<f64, AppError> {
    let t0 = Instant::now();
    let agent = agent();
    let mut last = String::new();
    loop {
        let jobs: Value = agent
            .get(format!("{url}/api/jobs"))
            .call()
            .ok()
            .and_then(|mut r| r.body_mut().read_json().ok())
            .unwrap_or(Value::Null);
        let job = jobs["jobs"]
            .as_array()
            .and_then(|a| a.iter().find(|j| j["kind"] == "pipeline").cloned());
        if let Some(job) = job {
            let status = job["status"].as_str().unwrap_or("");
            match status {
                "done" => return Ok(t0.elapsed().as_secs_f64()),
                "failed" | "cancelled" | "interrupted" => {
                    return Err(AppError::new(
                        ErrorKind::Bench,
                        format!("the bootstrap pipeline ended `{status}`: {}", job["error"]),
                    ))
                }
                _ => {}
            }
            // One line per stage of the pipeline.
            let stage = format!("{status} {}", job["progress"]["stage"]);
            if stage != last && !as_json {
                eprintln!("bootstrap: {stage} ({:.0} s)", t0.elapsed().as_secs_f64());
                last = stage;
            }
        }
        if t0.elapsed().as_secs() > timeout_s {
            return Err(AppError::new(
                ErrorKind::Bench,
                "the bootstrap pipeline did not finish in time",
            ));
        }
        std::thread::sleep(Duration::from_secs(2));
    }
}

/// Starts the busy job and waits until it runs and reports progress.
fn start_busy_job(url: &str, kind: BusyJob) -> Result<i64, AppError> {
    let agent = agent();
    let bench = |m: String| AppError::new(ErrorKind::Bench, m);
    let body = kind.body();
    let mut r = agent
        .post(format!("{url}/api/jobs"))
        .header("content-type", "application/json")
        .send(body.to_string().as_bytes())
        .map_err(|e| bench(format!("cannot start the busy job: {e}")))?;
    let job: Value = r.body_mut().read_json().unwrap_or(Value::Null);
    let id = job["id"]
        .as_i64()
        .ok_or_else(|| bench(format!("the busy job was refused: {job}")))?;
    let t0 = Instant::now();
    loop {
        let job = job_state(&agent, url, id);
        let progressing = job["losses"].as_array().is_some_and(|l| !l.is_empty())
            || job["progress"]["done"].as_u64().is_some_and(|d| d > 0);
        if job["status"] == "running" && progressing {
            return Ok(id);
        }
        if job["status"] != "queued" && job["status"] != "running" {
            return Err(bench(format!("the busy job ended: {job}")));
        }
        if t0.elapsed().as_secs() > 300 {
            return Err(bench("the busy job reported no progress in 300 s".into()));
        }
        std::thread::sleep(Duration::from_millis(500));
    }
}

fn job_state(agent: &ureq::Agent, url: &str, id: i64) -> Value {
    agent
        .get(format!("{url}/api/jobs/{id}"))
        .call()
        .ok()
        .and_then(|mut r| r.body_mut().read_json().ok())
        .unwrap_or(Value::Null)
}

/// What the DA-MMP throws scored.
struct DammpLevel {
    latencies_ms: Vec<f64>,
    hits: usize,
    errors_m: Vec<f64>,
    failures: usize,
}

fn dammp_throw(agent: &ureq::Agent, url: &str, i: usize, seed: u64) -> Option<Value> {
    let mut rng = ChaCha8Rng::seed_from_u64(execution_seed(seed, i));
    let body = json!({"r": rng.random_range(EVALUATION_RANGE_M.0..EVALUATION_RANGE_M.1),
        "angle_deg": rng.random_range(-20.0..20.0),
        "method": "dammp", "backend": "sim", "seed": i});
    let mut r = agent
        .post(format!("{url}/api/throws"))
        .header("content-type", "application/json")
        .send(body.to_string().as_bytes())
        .ok()?;
    if r.status().as_u16() != 201 {
        return None;
    }
    r.body_mut().read_json::<Value>().ok()
}

fn run_dammp(url: &str, targets: usize, seed: u64) -> DammpLevel {
    let agent = agent();
    // Warm-up: the first DA-MMP throw loads the model and fits its landing model.
    let _ = dammp_throw(&agent, url, usize::MAX / 2, seed);
    let mut out = DammpLevel {
        latencies_ms: Vec::new(),
        hits: 0,
        errors_m: Vec::new(),
        failures: 0,
    };
    for i in 0..targets {
        let t = Instant::now();
        let trial = dammp_throw(&agent, url, i, seed);
        out.latencies_ms.push(t.elapsed().as_secs_f64() * 1e3);
        match trial {
            Some(v) => {
                out.hits += usize::from(v["success"] == true);
                if let Some(e) = v["error_m"].as_f64() {
                    out.errors_m.push(e);
                }
            }
            None => out.failures += 1,
        }
    }
    out.latencies_ms.sort_by(f64::total_cmp);
    out
}

pub fn run(args: BenchServeArgs, as_json: bool) -> Result<Report, AppError> {
    if args.clients.is_empty() || args.clients.iter().any(|&c| c == 0 || c > 64) {
        return Err(AppError::invalid("--clients must list counts in 1..=64"));
    }
    if !(1..=10_000).contains(&args.requests) {
        return Err(AppError::invalid("--requests must be in 1..=10000"));
    }
    if args.dammp_targets > 1000 {
        return Err(AppError::invalid("--dammp-targets must be in 0..=1000"));
    }
    if args.busy_job.is_some() && args.dammp_targets == 0 {
        return Err(AppError::invalid(
            "--busy-job runs beside the DA-MMP throws: give --dammp-targets too",
        ));
    }
    let (_server, url) = start_server(args.dammp_targets > 0, args.job_nice)?;
    let mut dammp = Value::Null;
    let mut dammp_text = String::new();
    let mut busy = Value::Null;
    let mut busy_job = None;
    if args.dammp_targets > 0 {
        let bootstrap_s = wait_for_pipeline(&url, args.bootstrap_timeout, as_json)?;
        if let Some(kind) = args.busy_job {
            let id = start_busy_job(&url, kind)?;
            busy_job = Some((id, kind));
            if !as_json {
                eprintln!("job #{id} ({}, preset paper) is running", kind.name());
            }
        }
        let d = run_dammp(&url, args.dammp_targets, args.seed);
        if let Some((id, kind)) = busy_job {
            let job = job_state(&agent(), &url, id);
            busy = json!({"id": id, "kind": kind.name(), "preset": "paper",
                "job_nice": args.job_nice,
                "running_after_dammp": job["status"] == "running",
                "progress": job["progress"]});
            if job["status"] != "running" {
                return Err(AppError::new(
                    ErrorKind::Bench,
                    format!(
                        "the busy job stopped during the measurement: {}",
                        job["status"]
                    ),
                ));
            }
        }
        let n = args.dammp_targets;
        let mut errs = d.errors_m.clone();
        errs.sort_by(f64::total_cmp);
        let (p50, p95) = (
            percentile(&d.latencies_ms, 50.0),
            percentile(&d.latencies_ms, 95.0),
        );
        let median_err = percentile(&errs, 50.0);
        let rate = dammp_shared::stats::Rate::new(d.hits, n);
        dammp = json!({"targets": n, "hits": d.hits, "hit_rate": rate.rate, "ci95": rate.ci95,
            "median_error_m": median_err, "failures": d.failures,
            "click_to_landing_p50_ms": p50, "click_to_landing_p95_ms": p95,
            "bootstrap_seconds": bootstrap_s, "busy_job": busy});
        if as_json {
            print_line(json!({"event": "dammp", "dammp": dammp}));
        }
        dammp_text = format!(
            "DA-MMP after the bootstrap pipeline ({bootstrap_s:.0} s){}: {} hits, \
             median landing error {:.1} cm, {} failed requests; click-to-landing p50 {p50:.0} ms, \
             p95 {p95:.0} ms\n",
            if let Some((_, kind)) = busy_job {
                format!(
                    ", with a paper-preset {} job running (job nice {})",
                    kind.name(),
                    args.job_nice
                )
            } else {
                String::new()
            },
            rate.label(),
            100.0 * median_err,
            d.failures
        );
    }
    // Warm-up: the first throw loads the planner's tables.
    run_level(&url, 1, 2, args.seed.wrapping_add(99));
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut rows = Vec::new();
    let mut text = format!(
        "{dammp_text}POST /api/throws (planning, sim, drag on), {} requests per level, {cores} cores\n\
         clients  throws/s   p50 ms   p99 ms   failures\n",
        args.requests
    );
    for &c in &args.clients {
        let l = run_level(&url, c, args.requests, args.seed);
        let (p50, p99) = (
            percentile(&l.latencies_ms, 50.0),
            percentile(&l.latencies_ms, 99.0),
        );
        let rate = l.latencies_ms.len() as f64 / l.seconds;
        let row = json!({"clients": l.clients, "requests": l.latencies_ms.len(),
            "seconds": l.seconds, "throws_per_s": rate, "p50_ms": p50, "p99_ms": p99,
            "failures": l.failures});
        if as_json {
            print_line(json!({"event": "level", "level": row}));
        }
        text.push_str(&format!(
            "{:>7}  {:>8.2}  {:>7.1}  {:>7.1}  {:>9}\n",
            l.clients, rate, p50, p99, l.failures
        ));
        rows.push(row);
    }
    Ok(Report {
        json: json!({"cores": cores, "requests_per_level": args.requests, "levels": rows,
                     "dammp": dammp}),
        text: text.trim_end().to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::percentile;

    #[test]
    fn nearest_rank_percentiles() {
        let v: Vec<f64> = (1..=100).map(f64::from).collect();
        assert_eq!(percentile(&v, 50.0), 50.0);
        assert_eq!(percentile(&v, 99.0), 99.0);
        assert_eq!(percentile(&v, 100.0), 100.0);
        assert_eq!(percentile(&[7.0], 99.0), 7.0);
        assert!(percentile(&[], 50.0).is_nan());
    }
}
