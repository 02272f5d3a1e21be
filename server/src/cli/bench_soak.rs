//! `dammp bench soak`: a bounded soak test of the HTTP server on loopback. It starts a
//! real `dammp serve` on a fresh temporary data directory and runs two phases:
//!
//! 1. **Event streams**: while a long plan job runs, `--sse` clients hold its event
//!    stream (`GET /api/jobs/{id}/events`) open at once; meanwhile health reads and
//!    `sim` throws are timed. The job is then cancelled, which ends every stream.
//! 2. **Mixed load**: `--clients` clients for `--seconds` seconds, each drawing its next
//!    request from a seeded stream: a `sim` planning throw (40 %), a read of one of the
//!    listing, detail or page routes (40 %), a small plan job (10 %, at most one of its
//!    own at a time) or following the event stream of its latest job to its end (10 %).
//!    The server's resident memory and open file descriptors are sampled throughout.
//!
//! Afterwards every trial whose throw was answered 201 must still be readable. The
//! verdict fails on any 5xx answer or transport error, a lost trial, open file
//! descriptors that grow (the last sample against the one after the first tenth of the
//! run), memory that keeps growing through the second half of the run, or event streams
//! that stall other requests (p95 over 2 s).

use dammp_shared::vocab::EVALUATION_RANGE_M;
use std::collections::BTreeMap;
use std::io::{BufRead, BufReader};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use clap::Args;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use serde_json::{json, Value};

use super::bench_serve::{agent, percentile, start_server};
use super::bench_soak_memory::memory_trend;
use super::output::{AppError, Report};
use dammp_app::ErrorKind;

#[derive(Debug, Args)]
pub struct BenchSoakArgs {
    /// Concurrent clients of the mixed phase.
    #[arg(long, default_value_t = 16)]
    pub clients: usize,
    /// Length of the mixed phase, seconds.
    #[arg(long, default_value_t = 300)]
    pub seconds: u64,
    /// Event streams held open at once in the first phase.
    #[arg(long, default_value_t = 200)]
    pub sse: usize,
    /// Seed of the clients' request streams and targets.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
}

/// What one kind of request got.
#[derive(Debug, Default, Clone, Serialize)]
struct Tally {
    requests: usize,
    /// Answers by status code.
    statuses: BTreeMap<u16, usize>,
    /// No HTTP answer at all.
    transport_errors: usize,
    latencies_ms: Vec<f64>,
}

impl Tally {
    fn record(&mut self, status: Option<u16>, ms: f64) {
        self.requests += 1;
        match status {
            Some(s) => *self.statuses.entry(s).or_default() += 1,
            None => self.transport_errors += 1,
        }
        self.latencies_ms.push(ms);
    }
    fn server_errors(&self) -> usize {
        self.statuses.range(500..).map(|(_, n)| n).sum()
    }
    fn merge(&mut self, o: &Tally) {
        self.requests += o.requests;
        for (k, v) in &o.statuses {
            *self.statuses.entry(*k).or_default() += v;
        }
        self.transport_errors += o.transport_errors;
        self.latencies_ms.extend(&o.latencies_ms);
    }
    fn summary(&self) -> Value {
        let mut l = self.latencies_ms.clone();
        l.sort_by(f64::total_cmp);
        json!({"requests": self.requests, "statuses": self.statuses,
               "transport_errors": self.transport_errors,
               "p50_ms": percentile(&l, 50.0), "p95_ms": percentile(&l, 95.0),
               "max_ms": l.last().copied().unwrap_or(f64::NAN)})
    }
}

/// One HTTP exchange: the status (None without an answer), the body and the time.
fn exchange(
    agent: &ureq::Agent,
    method: &str,
    url: &str,
    body: Option<&Value>,
) -> (Option<u16>, Value, f64) {
    let t = Instant::now();
    let r = match (method, body) {
        ("POST", Some(b)) => agent
            .post(url)
            .header("content-type", "application/json")
            .send(b.to_string().as_bytes()),
        _ => agent.get(url).call(),
    };
    let out = match r {
        Ok(mut r) => {
            let status = r.status().as_u16();
            let text = r
                .body_mut()
                .with_config()
                .limit(64 * 1024 * 1024)
                .read_to_string()
                .unwrap_or_default();
            (
                Some(status),
                serde_json::from_str(&text).unwrap_or(Value::Null),
            )
        }
        Err(_) => (None, Value::Null),
    };
    (out.0, out.1, t.elapsed().as_secs_f64() * 1e3)
}

/// Resident memory (kB) and open file descriptors of a process.
fn usage(pid: u32) -> Option<(u64, usize)> {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    let rss = status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))?
        .split_whitespace()
        .next()?
        .parse()
        .ok()?;
    let fds = std::fs::read_dir(format!("/proc/{pid}/fd")).ok()?.count();
    Some((rss, fds))
}

fn job_status(agent: &ureq::Agent, url: &str, id: i64) -> String {
    let (_, v, _) = exchange(agent, "GET", &format!("{url}/api/jobs/{id}"), None);
    v["status"].as_str().unwrap_or("").to_string()
}

/// Reads an event stream to its end; answers whether it opened with a `job` event.
fn follow_stream(agent: &ureq::Agent, url: &str, opened: Option<&AtomicUsize>) -> bool {
    let Ok(mut r) = agent.get(url).call() else {
        return false;
    };
    if r.status().as_u16() != 200 {
        return false;
    }
    let mut first = false;
    for line in BufReader::new(r.body_mut().as_reader()).lines() {
        let Ok(line) = line else { break };
        if !first && line.starts_with("event: job") {
            first = true;
            if let Some(o) = opened {
                o.fetch_add(1, Ordering::SeqCst);
            }
        }
    }
    first
}

fn throw_body(rng: &mut ChaCha8Rng, seed: u64) -> Value {
    json!({"r": rng.random_range(EVALUATION_RANGE_M.0..EVALUATION_RANGE_M.1), "angle_deg": rng.random_range(-20.0..20.0),
           "method": "planning", "backend": "sim", "seed": seed})
}

/// Phase 1: `n` open event streams on a running job, and what other requests took.
fn streams_phase(url: &str, n: usize, seed: u64) -> Result<Value, AppError> {
    let a = agent();
    let (status, job, _) = exchange(
        &a,
        "POST",
        &format!("{url}/api/jobs"),
        Some(&json!({"kind": "plan", "params": {"dataset": "soak-long", "n": 100000}})),
    );
    let id = job["id"]
        .as_i64()
        .filter(|_| status == Some(202))
        .ok_or_else(|| {
            AppError::new(
                ErrorKind::Bench,
                format!("the long job was refused: {status:?} {job}"),
            )
        })?;
    let t0 = Instant::now();
    while job_status(&a, url, id) != "running" {
        if t0.elapsed() > Duration::from_secs(60) {
            return Err(AppError::new(
                ErrorKind::Bench,
                "the long job did not start",
            ));
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let opened = Arc::new(AtomicUsize::new(0));
    let events = format!("{url}/api/jobs/{id}/events");
    let streams: Vec<_> = (0..n)
        .map(|_| {
            let (opened, events) = (opened.clone(), events.clone());
            std::thread::spawn(move || follow_stream(&agent(), &events, Some(&opened)))
        })
        .collect();
    let t0 = Instant::now();
    while opened.load(Ordering::SeqCst) < n && t0.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(20));
    }
    let open_s = t0.elapsed().as_secs_f64();
    let held = opened.load(Ordering::SeqCst);
    let (mut health, mut throws) = (Tally::default(), Tally::default());
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5eed);
    for i in 0..20 {
        let (s, _, ms) = exchange(&a, "GET", &format!("{url}/api/health"), None);
        health.record(s, ms);
        if i % 4 == 0 {
            let body = throw_body(&mut rng, i);
            let (s, _, ms) = exchange(&a, "POST", &format!("{url}/api/throws"), Some(&body));
            throws.record(s, ms);
        }
    }
    let (s, _, _) = exchange(
        &a,
        "POST",
        &format!("{url}/api/jobs/{id}/cancel"),
        Some(&json!({})),
    );
    let mut ended = 0;
    for t in streams {
        ended += usize::from(t.join().unwrap_or(false));
    }
    let mut during = health.clone();
    during.merge(&throws);
    Ok(
        json!({"streams": n, "held_open": held, "seconds_to_open_all": open_s,
              "streams_ended_after_cancel": ended, "cancel_status": s,
              "health": health.summary(), "throws": throws.summary(),
              "during": during}),
    )
}

#[derive(Default)]
struct ClientResult {
    by_kind: BTreeMap<&'static str, Tally>,
    trials: Vec<i64>,
}

fn client(url: &str, k: usize, seed: u64, stop: &AtomicBool) -> ClientResult {
    let a = agent();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(k as u64);
    let mut out = ClientResult::default();
    let mut my_job: Option<i64> = None;
    let mut jobs_started = 0;
    let reads = [
        "/api/health",
        "/api/datasets",
        "/api/datasets/soak/throws?limit=20",
        "/api/trials?limit=20",
        "/api/jobs",
        "/api/models",
        "/api/robot",
        "/",
    ];
    let mut i = 0u64;
    while !stop.load(Ordering::Relaxed) {
        i += 1;
        let roll: f64 = rng.random();
        let (kind, status, ms) = if roll < 0.4 {
            let body = throw_body(&mut rng, (k as u64) << 32 | i);
            let (s, v, ms) = exchange(&a, "POST", &format!("{url}/api/throws"), Some(&body));
            if s == Some(201) {
                if let Some(id) = v["id"].as_i64() {
                    out.trials.push(id);
                }
            }
            ("throw", s, ms)
        } else if roll < 0.8 {
            let path = match out.trials.last() {
                Some(id) if rng.random_bool(0.2) => format!("/api/trials/{id}"),
                _ => reads[rng.random_range(0..reads.len())].to_string(),
            };
            let (s, _, ms) = exchange(&a, "GET", &format!("{url}{path}"), None);
            ("read", s, ms)
        } else if roll < 0.9 {
            let busy = my_job.is_some_and(|id| {
                !matches!(
                    job_status(&a, url, id).as_str(),
                    "done" | "failed" | "cancelled" | "interrupted"
                )
            });
            if busy {
                continue;
            }
            jobs_started += 1;
            let spec = json!({"kind": "plan", "params": {
                "dataset": format!("soak-c{k}-{jobs_started}"), "n": 3, "seed": i}});
            let (s, v, ms) = exchange(&a, "POST", &format!("{url}/api/jobs"), Some(&spec));
            my_job = v["id"].as_i64().or(my_job);
            ("job", s, ms)
        } else {
            let Some(id) = my_job else { continue };
            let t = Instant::now();
            let ok = follow_stream(&a, &format!("{url}/api/jobs/{id}/events"), None);
            ("events", ok.then_some(200), t.elapsed().as_secs_f64() * 1e3)
        };
        out.by_kind.entry(kind).or_default().record(status, ms);
    }
    out
}

pub fn run(args: BenchSoakArgs, as_json: bool) -> Result<Report, AppError> {
    if !(1..=64).contains(&args.clients) {
        return Err(AppError::invalid("--clients must be in 1..=64"));
    }
    if !(1..=3600).contains(&args.seconds) {
        return Err(AppError::invalid("--seconds must be in 1..=3600"));
    }
    if !(1..=1000).contains(&args.sse) {
        return Err(AppError::invalid("--sse must be in 1..=1000"));
    }
    let (server, url) = start_server(false, 10)?;
    let pid = server.pid();
    let a = agent();
    // Something to read: a small planned dataset.
    let (s, v, _) = exchange(
        &a,
        "POST",
        &format!("{url}/api/jobs"),
        Some(&json!({"kind": "plan", "params": {"dataset": "soak", "n": 8, "seed": 1}})),
    );
    if let Some(id) = v["id"].as_i64().filter(|_| s == Some(202)) {
        while !matches!(job_status(&a, &url, id).as_str(), "done" | "failed") {
            std::thread::sleep(Duration::from_millis(100));
        }
    }

    let say = |text: String| {
        if !as_json {
            eprintln!("{text}");
        }
    };
    say(format!("phase 1: {} event streams open at once", args.sse));
    let streams = streams_phase(&url, args.sse, args.seed)?;

    say(format!(
        "phase 2: {} clients for {} s (throws, reads, jobs, event streams)",
        args.clients, args.seconds
    ));
    let stop = Arc::new(AtomicBool::new(false));
    let samples = Arc::new(Mutex::new(Vec::<(f64, u64, usize)>::new()));
    let t0 = Instant::now();
    let sampler = {
        let (stop, samples) = (stop.clone(), samples.clone());
        std::thread::spawn(move || {
            while !stop.load(Ordering::Relaxed) {
                if let Some((rss, fds)) = usage(pid) {
                    samples
                        .lock()
                        .expect("samples")
                        .push((t0.elapsed().as_secs_f64(), rss, fds));
                }
                std::thread::sleep(Duration::from_millis(250));
            }
        })
    };
    let handles: Vec<_> = (0..args.clients)
        .map(|k| {
            let (url, stop, seed) = (url.clone(), stop.clone(), args.seed);
            std::thread::spawn(move || client(&url, k, seed, &stop))
        })
        .collect();
    let deadline = t0 + Duration::from_secs(args.seconds);
    let mut shown = 0;
    while Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(200));
        let at = t0.elapsed().as_secs() / 30;
        if !as_json && at > shown {
            shown = at;
            eprintln!("  {} s of {}", 30 * at, args.seconds);
        }
    }
    stop.store(true, Ordering::Relaxed);
    let mut by_kind: BTreeMap<&'static str, Tally> = BTreeMap::new();
    let mut trials = Vec::new();
    for h in handles {
        let r = h
            .join()
            .map_err(|_| AppError::new(ErrorKind::Bench, "a client thread panicked"))?;
        for (k, t) in r.by_kind {
            by_kind.entry(k).or_default().merge(&t);
        }
        trials.extend(r.trials);
    }
    let _ = sampler.join();
    let wall = t0.elapsed().as_secs_f64();

    // Every answered throw is still there.
    let lost = trials
        .iter()
        .filter(|id| exchange(&a, "GET", &format!("{url}/api/trials/{id}"), None).0 != Some(200))
        .count();
    let samples = samples.lock().expect("samples").clone();
    drop(server);

    let mut all = Tally::default();
    by_kind.values().for_each(|t| all.merge(t));
    let phase1_5xx = streams["during"]["statuses"]
        .as_object()
        .map(|m| {
            m.iter()
                .filter(|(k, _)| k.starts_with('5'))
                .filter_map(|(_, v)| v.as_u64())
                .sum::<u64>()
        })
        .unwrap_or(0) as usize;
    let phase1_p95 = f64::max(
        streams["health"]["p95_ms"]
            .as_f64()
            .unwrap_or(f64::INFINITY),
        streams["throws"]["p95_ms"]
            .as_f64()
            .unwrap_or(f64::INFINITY),
    );
    // The sample nearest a fraction of the run.
    let at = |f: f64| {
        samples
            .iter()
            .find(|(t, _, _)| *t >= wall * f)
            .or(samples.last())
            .copied()
    };
    let (settle, half, last) = (at(0.1), at(0.5), samples.last().copied());
    let growth = |a: Option<(f64, u64, usize)>, b: Option<(f64, u64, usize)>| match (a, b) {
        (Some((_, r0, f0)), Some((_, r1, f1))) => (r1 as i64 - r0 as i64, f1 as i64 - f0 as i64),
        _ => (0, 0),
    };
    let (rss_growth_kb, fd_growth) = growth(settle, last);
    let trend = memory_trend(&samples, wall);
    let (rss_late_growth_kb, _) = growth(half, last);
    let rss_max = samples.iter().map(|s| s.1).max().unwrap_or(0);
    let fd_max = samples.iter().map(|s| s.2).max().unwrap_or(0);
    let rss_start = settle.map_or(0, |s| s.1);
    let rss_half = half.map_or(0, |s| s.1);
    let checks = [
        ("no 5xx answers", all.server_errors() + phase1_5xx == 0),
        (
            "no transport errors",
            all.transport_errors
                + streams["during"]["transport_errors"].as_u64().unwrap_or(1) as usize
                == 0,
        ),
        ("no lost trials", lost == 0),
        (
            "every event stream held open and ended",
            streams["held_open"] == args.sse && streams["streams_ended_after_cancel"] == args.sse,
        ),
        (
            "open streams do not stall other requests (p95 <= 2 s)",
            phase1_p95 <= 2000.0,
        ),
        ("open files flat (<= 8 more)", fd_growth <= 8),
        // Allocator arenas and caches fill in steps; a leak grows all the way.
        (
            "memory flat: no growth through all three windows after the warm-up \
             (each step <= 5 % or 8 MB)",
            !trend.sustained_growth,
        ),
    ];
    let passed = checks.iter().all(|(_, ok)| *ok);
    let kinds: BTreeMap<&str, Value> = by_kind.iter().map(|(k, t)| (*k, t.summary())).collect();
    let json = json!({
        "clients": args.clients, "seconds": wall, "seed": args.seed,
        "requests": all.requests, "server_errors": all.server_errors(),
        "transport_errors": all.transport_errors, "by_kind": kinds,
        "trials_stored": trials.len(), "trials_lost": lost,
        "memory_kb": {"after_warmup": rss_start, "half_way": rss_half,
                      "end": last.map(|s| s.1), "max": rss_max, "growth": rss_growth_kb,
                      "second_half_growth": rss_late_growth_kb,
                      "window_peaks": trend.window_peaks_kb,
                      "step_allowance": trend.step_allowance_kb},
        "open_fds": {"after_warmup": settle.map(|s| s.2), "end": last.map(|s| s.2),
                     "max": fd_max, "growth": fd_growth},
        "samples": samples.len(),
        "event_streams": {"streams": streams["streams"], "held_open": streams["held_open"],
            "seconds_to_open_all": streams["seconds_to_open_all"],
            "streams_ended_after_cancel": streams["streams_ended_after_cancel"],
            "health": streams["health"], "throws": streams["throws"]},
        "checks": checks.iter().map(|(n, ok)| json!({"check": n, "passed": ok})).collect::<Vec<_>>(),
        "passed": passed,
    });
    let mut text = format!(
        "{} requests from {} clients in {:.0} s: {} 5xx, {} without an answer; {} trials \
         stored, {} lost\n",
        all.requests,
        args.clients,
        wall,
        all.server_errors(),
        all.transport_errors,
        trials.len(),
        lost
    );
    for (k, t) in &by_kind {
        let s = t.summary();
        text += &format!(
            "  {k:<7} {:>6} requests, p50 {:.0} ms, p95 {:.0} ms, statuses {}\n",
            t.requests,
            s["p50_ms"].as_f64().unwrap_or(f64::NAN),
            s["p95_ms"].as_f64().unwrap_or(f64::NAN),
            s["statuses"]
        );
    }
    text += &format!(
        "memory {} -> {} -> {} kB at 10 / 50 / 100 % (max {rss_max}; window peaks {:?}), \
         open files {} -> {} (max {fd_max})\n",
        rss_start,
        rss_half,
        last.map_or(0, |s| s.1),
        trend.window_peaks_kb,
        settle.map_or(0, |s| s.2),
        last.map_or(0, |s| s.2)
    );
    text += &format!(
        "{} event streams open ({} held, all open in {:.1} s): health p95 {:.0} ms, \
         throw p95 {:.0} ms; {} ended after the cancel\n",
        args.sse,
        streams["held_open"],
        streams["seconds_to_open_all"].as_f64().unwrap_or(f64::NAN),
        streams["health"]["p95_ms"].as_f64().unwrap_or(f64::NAN),
        streams["throws"]["p95_ms"].as_f64().unwrap_or(f64::NAN),
        streams["streams_ended_after_cancel"]
    );
    for (name, ok) in &checks {
        text += &format!("  [{}] {name}\n", if *ok { "ok" } else { "FAILED" });
    }
    if !passed {
        return Err(AppError::new(
            ErrorKind::Bench,
            format!("the soak failed a check:\n{}", text.trim_end()),
        ));
    }
    Ok(Report {
        json,
        text: text.trim_end().to_string(),
    })
}
