//! The web workbench in a real headless Chromium against the real `dammp serve`.
//!
//! One test drives one browser session through every acceptance check (sharing the
//! server and browser keeps the run short on two cores): the page loads without
//! console errors and with its icon, the canvas shows a rendered scene (pixels of a
//! screenshot, not a status string), the job form built from the API's schema shows
//! defaults and names a bad field (its own check and the server's) without starting a
//! job, a job started through the form runs to completion with progress, clicking the
//! floor throws and the landing appears in the scatter, an out-of-range click is
//! refused with a reason, a batch of throws fills the landings, clicking a landing
//! selects its trial (the 3D view and the plots follow, through the navigation links
//! and a key), clicking a latent point selects that throw (the hash keeps it; the
//! scene and the plots show it), no view scrolls sideways at 1280x720, and the frame
//! time with 90 000 latent points and a playing trial is measured (printed: a figure,
//! not a pass/fail timing). The server runs with a token file (`dammp add-user`): the
//! page asks for a token, shows its user and role, and for a viewer hides the throw
//! and job controls.
//!
//! Needs `/usr/bin/chromium` and `/usr/bin/chromedriver` (Debian's `chromium` and
//! `chromium-driver`); the test fails, not skips, without them. With
//! `DAMMP_SCREENSHOTS=DIR` it saves a screenshot of every view into DIR.

use std::io::{Read, Write};
use std::net::{TcpListener, TcpStream};
use std::os::unix::process::CommandExt;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use dammp_tests::dammp_bin;
use fantoccini::{Client, ClientBuilder, Locator};
use serde_json::{json, Value};

/// The admin token the test's own HTTP requests carry (the server has a token file).
static TOKEN: std::sync::OnceLock<String> = std::sync::OnceLock::new();

const CHROMIUM: &str = "/usr/bin/chromium";
const CHROMEDRIVER: &str = "/usr/bin/chromedriver";

/// A child process killed when dropped; one started as a process group leader takes
/// its whole group along (chromedriver's Chromium processes outlive it otherwise).
struct Proc(Child);

impl Drop for Proc {
    fn drop(&mut self) {
        let _ = Command::new("kill")
            .args(["-KILL", "--", &format!("-{}", self.0.id())])
            .stderr(Stdio::null())
            .status();
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn free_port() -> u16 {
    TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

/// Plain HTTP GET on localhost: (status, body).
fn http_get(port: u16, path: &str) -> Option<(u16, String)> {
    let mut s = TcpStream::connect(("127.0.0.1", port)).ok()?;
    s.set_read_timeout(Some(Duration::from_secs(5))).ok()?;
    let auth = TOKEN
        .get()
        .map(|t| format!("Authorization: Bearer {t}\r\n"))
        .unwrap_or_default();
    write!(
        s,
        "GET {path} HTTP/1.1\r\nHost: 127.0.0.1\r\n{auth}Connection: close\r\n\r\n"
    )
    .ok()?;
    let mut buf = String::new();
    s.read_to_string(&mut buf).ok()?;
    let status = buf.split_whitespace().nth(1)?.parse().ok()?;
    Some((
        status,
        buf.split("\r\n\r\n").nth(1).unwrap_or("").to_string(),
    ))
}

fn wait_port(port: u16, what: &str, child: &mut Child) {
    let t0 = Instant::now();
    while TcpStream::connect(("127.0.0.1", port)).is_err() {
        if let Ok(Some(status)) = child.try_wait() {
            panic!("{what} exited early with {status}");
        }
        assert!(
            t0.elapsed() < Duration::from_secs(30),
            "{what} did not listen on {port}"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
}

/// Adds a user to a token file with the real CLI; answers its token.
fn add_user(file: &Path, name: &str, role: &str) -> String {
    let out = Command::new(dammp_bin())
        .args(["--json", "add-user", "--tokens"])
        .arg(file)
        .args(["--name", name, "--role", role])
        .output()
        .expect("dammp add-user");
    assert!(out.status.success(), "add-user: {out:?}");
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    v["token"].as_str().unwrap().to_string()
}

/// `dammp serve` on a free port with `auth` (`--tokens FILE` or `--token T`).
fn start_server(data: &Path, auth: [&str; 2]) -> (Proc, u16) {
    let port = free_port();
    let mut child = Command::new(dammp_bin())
        .args([
            "serve",
            auth[0],
            auth[1],
            "--bootstrap",
            "off",
            "--addr",
            &format!("127.0.0.1:{port}"),
            "--data",
        ])
        .arg(data)
        .stdout(Stdio::null())
        .stderr(Stdio::inherit())
        .spawn()
        .expect("start dammp serve");
    wait_port(port, "dammp serve", &mut child);
    let t0 = Instant::now();
    while http_get(port, "/api/health").map(|r| r.0) != Some(200) {
        assert!(
            t0.elapsed() < Duration::from_secs(30),
            "server never healthy"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
    (Proc(child), port)
}

async fn start_browser(profile: &Path) -> (Proc, Client) {
    assert!(
        Path::new(CHROMIUM).exists(),
        "{CHROMIUM} missing: apt-get install chromium chromium-driver"
    );
    assert!(
        Path::new(CHROMEDRIVER).exists(),
        "{CHROMEDRIVER} missing: apt-get install chromium-driver"
    );
    let port = free_port();
    let mut child = Command::new(CHROMEDRIVER)
        .process_group(0)
        .arg(format!("--port={port}"))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("start chromedriver");
    wait_port(port, "chromedriver", &mut child);
    let args = [
        "--headless",
        "--no-sandbox",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--window-size=1280,720",
        &format!("--user-data-dir={}", profile.display()),
    ];
    let caps = json!({"goog:chromeOptions": {"binary": CHROMIUM, "args": args}});
    let caps = caps.as_object().unwrap().clone();
    let conn = hyper_util::client::legacy::connect::HttpConnector::new();
    let client = ClientBuilder::new(conn)
        .capabilities(caps)
        .connect(&format!("http://127.0.0.1:{port}"))
        .await
        .expect("webdriver session");
    // A software-rendered frame with 90 000 points can hold the page's thread for
    // seconds; scripts queue behind it.
    client
        .update_timeouts(fantoccini::wd::TimeoutConfiguration::new(
            Some(Duration::from_secs(180)),
            Some(Duration::from_secs(120)),
            None,
        ))
        .await
        .expect("webdriver timeouts");
    (Proc(child), client)
}

async fn js(c: &Client, script: &str) -> Value {
    c.execute(script, vec![])
        .await
        .unwrap_or_else(|e| panic!("script failed: {script}: {e}"))
}

/// Polls a JS expression until it is truthy.
async fn wait_for(c: &Client, expr: &str, timeout_s: u64) -> Value {
    let t0 = Instant::now();
    loop {
        let v = js(c, &format!("return ({expr});")).await;
        if v.as_bool() != Some(false) && !v.is_null() && v != json!("") {
            return v;
        }
        if t0.elapsed() > Duration::from_secs(timeout_s) {
            let errors = js(c, "return window.__errors;").await;
            let status = js(c, "return document.getElementById('status').textContent;").await;
            panic!("timed out waiting for {expr}; page status {status}; errors {errors}");
        }
        tokio::time::sleep(Duration::from_millis(200)).await;
    }
}

async fn errors(c: &Client) -> Vec<String> {
    serde_json::from_value(js(c, "return window.__errors || [];").await).unwrap()
}

/// Distinct colours (quantised to 5 bits per channel) in the canvas's part of a
/// screenshot.
async fn canvas_colours(c: &Client) -> usize {
    let png_bytes = c
        .find(Locator::Id("gl"))
        .await
        .unwrap()
        .screenshot()
        .await
        .unwrap();
    let decoder = png::Decoder::new(std::io::Cursor::new(png_bytes));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let ch = info.color_type.samples();
    let mut seen = std::collections::HashSet::new();
    for px in buf[..info.buffer_size()].chunks(ch) {
        seen.insert((px[0] >> 3, px[1] >> 3, px[2] >> 3));
    }
    seen.len()
}

async fn screenshot(c: &Client, name: &str) {
    if let Ok(dir) = std::env::var("DAMMP_SCREENSHOTS") {
        tokio::time::sleep(Duration::from_millis(600)).await;
        let png = c.screenshot().await.unwrap();
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(Path::new(&dir).join(format!("{name}.png")), png).unwrap();
    }
}

async fn goto_view(c: &Client, hash: &str) {
    js(c, &format!("location.hash = '{hash}'; return true;")).await;
    tokio::time::sleep(Duration::from_millis(300)).await;
}

async fn text(c: &Client, id: &str) -> String {
    js(
        c,
        &format!("return document.getElementById('{id}').textContent;"),
    )
    .await
    .as_str()
    .unwrap_or("")
    .to_string()
}

/// Clicks the 3D view's floor at world (x, y).
async fn click_floor(c: &Client, x: f64, y: f64) {
    js(
        c,
        &format!(
            "const p = window.dammp.floor_point_on_screen({x}, {y}); const cv = document.getElementById('gl');
             const o = {{clientX: p[0], clientY: p[1], button: 0, bubbles: true}};
             cv.dispatchEvent(new MouseEvent('mousedown', o)); cv.dispatchEvent(new MouseEvent('mouseup', o)); return true;"
        ),
    )
    .await;
}

/// Chooses a job kind in the form and waits for its fields.
async fn choose_kind(c: &Client, kind: &str) {
    wait_for(
        c,
        &format!("Array.from(document.getElementById('job-kind').options).some(o => o.value === '{kind}')"),
        30,
    )
    .await;
    js(
        c,
        &format!(
            "const k = document.getElementById('job-kind'); k.value = '{kind}';
             k.dispatchEvent(new Event('change')); return true;"
        ),
    )
    .await;
    wait_for(
        c,
        "document.querySelectorAll('#job-form [name]').length > 0",
        10,
    )
    .await;
}

/// Fills the form's fields named in `params` (others keep their defaults) and presses
/// Start.
async fn submit_form(c: &Client, params: &Value) {
    let fill: String = params
        .as_object()
        .unwrap()
        .iter()
        .map(|(k, v)| {
            let text = match v {
                Value::String(s) => s.clone(),
                other => other.to_string(),
            };
            format!(
                "{{ const e = document.querySelector('#job-form [name=\"{k}\"]'); if (!e) throw new Error('no field {k}'); e.value = {}; }}",
                serde_json::to_string(&text).unwrap()
            )
        })
        .collect();
    js(
        c,
        &format!("{fill} document.getElementById('job-start').click(); return true;"),
    )
    .await;
}

async fn run_job(c: &Client, kind: &str, params: &Value, timeout_s: u64) -> Value {
    goto_view(c, "#/jobs").await;
    // The newest job is listed first; the new one is the first that was not there.
    let first = "(document.querySelector('#job-list .job') ? document.querySelector('#job-list .job').dataset.job : '')";
    let before = js(c, &format!("return {first};")).await;
    let before = before.as_str().unwrap_or("").to_string();
    choose_kind(c, kind).await;
    submit_form(c, params).await;
    let id = wait_for(c, &format!("{first} !== '{before}' && {first}"), 20).await;
    let id = id.as_str().unwrap().to_string();
    // Progress shows while it runs, then the final state.
    let sel = format!("document.getElementById('job-{id}')");
    let t0 = Instant::now();
    let mut widths = Vec::new();
    loop {
        let v = js(c, &format!("const e = {sel}; return e ? [e.className, e.querySelector('.bar div').style.width, e.textContent] : null;")).await;
        let class = v[0].as_str().unwrap_or("").to_string();
        widths.push(v[1].as_str().unwrap_or("").to_string());
        if class.contains("done") || class.contains("failed") || class.contains("cancelled") {
            assert!(class.contains("done"), "job {kind} ended as {v}");
            assert_eq!(
                widths.last().unwrap(),
                "100%",
                "finished job's bar is full: {v}"
            );
            return json!({"id": id, "widths": widths});
        }
        assert!(
            t0.elapsed() < Duration::from_secs(timeout_s),
            "job {kind} still {v} after {timeout_s} s"
        );
        tokio::time::sleep(Duration::from_millis(250)).await;
    }
}

/// Dispatches a click (mousemove, mousedown, mouseup, click) at client (x, y) on the
/// canvas.
async fn click_canvas_at(c: &Client, p: &Value) {
    let (x, y) = (p[0].as_f64().unwrap(), p[1].as_f64().unwrap());
    js(
        c,
        &format!(
            "const cv = document.getElementById('gl');
             const o = {{clientX: {x}, clientY: {y}, button: 0, bubbles: true}};
             for (const t of ['mousemove', 'mousedown', 'mouseup', 'click']) cv.dispatchEvent(new MouseEvent(t, o));
             return true;"
        ),
    )
    .await;
}

/// The page fits the window's width (no horizontal scroll bar).
async fn fits_width(c: &Client, view: &str) {
    let v = js(
        c,
        "return [document.documentElement.scrollWidth, window.innerWidth, window.innerHeight];",
    )
    .await;
    assert!(
        v[0].as_f64().unwrap() <= v[1].as_f64().unwrap(),
        "{view} scrolls sideways at {v}"
    );
}

fn landing_count_expr(n: usize) -> String {
    format!("document.getElementById('landing-count').textContent === '{n} landings'")
}

/// Plain HTTP POST on localhost with the test's token: (status, body).
fn http_post(port: u16, path: &str, content_type: &str, body: &[u8]) -> (u16, String) {
    let mut s = TcpStream::connect(("127.0.0.1", port)).expect("connect");
    s.set_read_timeout(Some(Duration::from_secs(60))).unwrap();
    let auth = TOKEN
        .get()
        .map(|t| format!("Authorization: Bearer {t}\r\n"))
        .unwrap_or_default();
    write!(
        s,
        "POST {path} HTTP/1.1\r\nHost: 127.0.0.1\r\n{auth}Content-Type: {content_type}\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
        body.len()
    )
    .unwrap();
    s.write_all(body).unwrap();
    let mut buf = String::new();
    s.read_to_string(&mut buf).unwrap();
    let status = buf.split_whitespace().nth(1).unwrap().parse().unwrap();
    (
        status,
        buf.split("\r\n\r\n").nth(1).unwrap_or("").to_string(),
    )
}

/// A multipart body of one rendered frame of a ring resting 3 cm beside the peg at
/// `target`, the workbench camera and its plane (a lab's camera step of one trial).
fn frames_upload(target: [f64; 2], boundary: &str) -> Vec<u8> {
    use dammp_vision::render::{render, Look, RingPose, Scene};
    use dammp_vision::{Camera, Geometry};
    let (cam, g) = (Camera::workbench(), Geometry::default());
    let scene = Scene {
        ring: Some(RingPose::flat(nalgebra::Point3::new(
            target[0] + 0.03,
            target[1],
            g.tube_radius_m,
        ))),
        disc: None,
        peg: Some(nalgebra::Vector2::new(target[0], target[1])),
        clutter: Some(2),
    };
    let mut png = std::io::Cursor::new(Vec::new());
    dammp_vision::image::DynamicImage::ImageRgb8(render(&cam, &scene, &g, &Look::default()).rgb)
        .write_to(&mut png, dammp_vision::image::ImageFormat::Png)
        .unwrap();
    let mut body = Vec::new();
    let text = |name: &str, value: &str| {
        format!(
            "--{boundary}\r\nContent-Disposition: form-data; name=\"{name}\"\r\n\r\n{value}\r\n"
        )
    };
    body.extend_from_slice(
        text("camera", &serde_json::to_string(&cam.to_file()).unwrap()).as_bytes(),
    );
    body.extend_from_slice(text("plane_z", "0.005").as_bytes());
    body.extend_from_slice(
        format!(
            "--{boundary}\r\nContent-Disposition: form-data; name=\"frame\"; filename=\"0.png\"\r\nContent-Type: image/png\r\n\r\n"
        )
        .as_bytes(),
    );
    body.extend_from_slice(&png.into_inner());
    body.extend_from_slice(format!("\r\n--{boundary}--\r\n").as_bytes());
    body
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn web_workbench_in_headless_chromium() {
    let t_start = Instant::now();
    let data = tempfile::tempdir().unwrap();
    let profile = tempfile::tempdir().unwrap();
    let tokens = data.path().join("tokens.toml");
    let admin = add_user(&tokens, "ada", "admin");
    let viewer = add_user(&tokens, "vic", "viewer");
    TOKEN.set(admin.clone()).unwrap();
    let (_server, port) = start_server(
        &data.path().join("data"),
        ["--tokens", tokens.to_str().unwrap()],
    );
    let (_driver, c) = start_browser(profile.path()).await;
    let base = format!("http://127.0.0.1:{port}/");
    c.goto(&base).await.unwrap();
    // The server needs a token: the page asks for one, and keeps it for the tab.
    wait_for(&c, "!document.getElementById('signin').hidden", 60).await;
    js(
        &c,
        &format!(
            "document.getElementById('signin-token').value = {}; document.getElementById('signin-btn').click(); return true;",
            serde_json::to_string(&admin).unwrap()
        ),
    )
    .await;
    tokio::time::sleep(Duration::from_millis(1500)).await;
    // A 1280x720 viewport (the window's frame comes on top of it).
    let v = js(
        &c,
        "return [window.outerWidth - window.innerWidth, window.outerHeight - window.innerHeight];",
    )
    .await;
    let frame = |i: usize| v[i].as_u64().unwrap_or(0) as u32;
    c.set_window_size(1280 + frame(0), 720 + frame(1))
        .await
        .unwrap();
    // The module's exports throw until its wasm is instantiated.
    wait_for(
        &c,
        "(() => { try { return window.dammp.ready(); } catch (e) { return false; } })()",
        60,
    )
    .await;
    tokio::time::sleep(Duration::from_millis(800)).await;
    assert_eq!(
        errors(&c).await,
        Vec::<String>::new(),
        "console errors on load"
    );
    assert_eq!(
        text(&c, "session").await,
        "ada · admin",
        "the signed-in user"
    );
    assert!(js(&c, "return document.getElementById('signin').hidden;").await == json!(true));
    // The page names its icon, and the server has it.
    let icon = js(
        &c,
        "return document.querySelector('link[rel=icon]').getAttribute('href');",
    )
    .await;
    let (status, svg) = http_get(port, &format!("/{}", icon.as_str().unwrap())).unwrap();
    assert!(status == 200 && svg.contains("<svg"), "favicon: {status}");
    let colours = canvas_colours(&c).await;
    assert!(
        colours >= 8,
        "the 3D canvas shows only {colours} colours: not rendered"
    );
    fits_width(&c, "3D scene").await;
    screenshot(&c, "scene-empty").await;

    // The job form is built from the API's schema: every kind, defaults filled in.
    goto_view(&c, "#/jobs").await;
    choose_kind(&c, "collect").await;
    let drag = js(
        &c,
        "return document.querySelector('#job-form [name=drag]').value;",
    )
    .await;
    assert_eq!(drag, json!("on"), "collect's default drag");
    // A bad value is named beside its field and starts nothing.
    choose_kind(&c, "plan").await;
    let jobs_before = js(
        &c,
        "return document.querySelectorAll('#job-list .job').length;",
    )
    .await;
    submit_form(&c, &json!({"dataset": "browser", "n": "2.5"})).await;
    let msg = wait_for(
        &c,
        "document.querySelector('#job-form .field-error[data-for=n]').textContent",
        10,
    )
    .await;
    assert!(
        msg.as_str().unwrap().contains("whole number"),
        "field message {msg}"
    );
    // The server's own check (n must be at least 1) comes back beside the field too.
    submit_form(&c, &json!({"dataset": "browser", "n": 0})).await;
    let server_msg = wait_for(&c, "document.getElementById('job-error').textContent", 10).await;
    // The page's own check lets 0 through (the schema's minimum is 0); the server's
    // 400 names the field.
    assert!(
        server_msg.as_str().unwrap().contains("not started")
            && server_msg.as_str().unwrap().contains("(400)"),
        "server refusal {server_msg}"
    );
    tokio::time::sleep(Duration::from_millis(500)).await;
    let jobs_after = js(
        &c,
        "return document.querySelectorAll('#job-list .job').length;",
    )
    .await;
    assert_eq!(jobs_before, jobs_after, "a refused form started a job");

    // A small plan job from the form, followed to completion.
    let job = run_job(
        &c,
        "plan",
        &json!({"dataset": "browser", "n": 200, "seed": 0, "r_min": 1.2, "r_max": 2.2}),
        120,
    )
    .await;
    println!(
        "plan job {}: bar widths seen {:?}",
        job["id"], job["widths"]
    );
    fits_width(&c, "jobs").await;

    // Throw by clicking the floor; the landing shows up in the landing scatter.
    goto_view(&c, "#/landings").await;
    let before: usize = wait_for(&c, "/^\\d+ landings$/.test(document.getElementById('landing-count').textContent) && document.getElementById('landing-count').textContent", 20)
        .await
        .as_str()
        .unwrap()
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    goto_view(&c, "#/scene").await;
    let methods = js(
        &c,
        "return Array.from(document.getElementById('throw-method').options).map(o => o.value);",
    )
    .await;
    assert!(
        methods.as_array().unwrap().contains(&json!("planning2")),
        "throw methods {methods}"
    );
    js(&c, "document.getElementById('throw-method').value = 'planning'; document.getElementById('throw-backend').value = 'sim'; return true;").await;
    click_floor(&c, 0.5, 0.0).await;
    let refused = text(&c, "pick-text").await;
    assert!(
        refused.contains("refused") && refused.contains("closer"),
        "out-of-range click: {refused}"
    );
    click_floor(&c, 1.7, 0.1).await;
    let picked = text(&c, "pick-text").await;
    // The click lands on a whole pixel: at this zoom a pixel is a few millimetres.
    let r: f64 = picked
        .strip_prefix("r = ")
        .and_then(|t| t.split(' ').next())
        .and_then(|t| t.parse().ok())
        .unwrap_or_else(|| panic!("picked target text: {picked}"));
    assert!(
        (r - 1.7f64.hypot(0.1)).abs() < 0.02,
        "picked target text: {picked}"
    );
    wait_for(&c, &landing_count_expr(before + 1), 90).await;
    wait_for(&c, "location.hash.startsWith('#/trial/')", 10).await;
    let info = text(&c, "trial-info").await;
    assert!(
        info.contains("error") && info.contains("cm"),
        "trial info: {info}"
    );
    // A trial without camera frames shows none.
    assert_eq!(
        js(&c, "return document.getElementById('frames-panel').hidden;").await,
        json!(true)
    );

    // A batch of three throws to random targets fills the landings view.
    js(&c, "document.getElementById('batch-n').value = '3'; document.getElementById('batch-btn').click(); return true;").await;
    wait_for(
        &c,
        "document.getElementById('batch-text').textContent.startsWith('batch: 3 of 3 thrown')",
        240,
    )
    .await;
    goto_view(&c, "#/landings").await;
    wait_for(&c, &landing_count_expr(before + 4), 30).await;
    // Success by target distance: every row names a half-metre band and a k/n count,
    // and the counts add up to the landings shown.
    wait_for(
        &c,
        &format!(
            "(() => {{ const rows = Array.from(document.querySelectorAll('#landing-bands tbody tr')); \
             return rows.length > 0 && rows.every(r => /^\\d\\.\\d-\\d\\.\\d m$/.test(r.cells[0].textContent)) && \
             rows.map(r => parseInt(r.cells[2].textContent.split('/')[1])).reduce((a, b) => a + b, 0) === {}; }})()",
            before + 4
        ),
        30,
    )
    .await;

    // Clicking a landing selects its trial; the 3D view plays it.
    let (_, page) = http_get(port, "/api/trials?limit=10").unwrap();
    let trials: Value = serde_json::from_str(&page).unwrap();
    let oldest = trials["trials"].as_array().unwrap().last().unwrap()["id"]
        .as_i64()
        .unwrap();
    // Its landing measured by the camera step from a frame, which the 3D view then
    // shows beside the replay.
    let target = &trials["trials"].as_array().unwrap().last().unwrap()["target"];
    let target = [target[0].as_f64().unwrap(), target[1].as_f64().unwrap()];
    let boundary = "dammp-browser-frames";
    let (status, answer) = http_post(
        port,
        &format!("/api/trials/{oldest}/landing/frames"),
        &format!("multipart/form-data; boundary={boundary}"),
        &frames_upload(target, boundary),
    );
    assert_eq!(status, 200, "frames upload: {answer}");
    let p = wait_for(
        &c,
        &format!("window.dammp.landing_on_screen({oldest}).length === 2 && Array.from(window.dammp.landing_on_screen({oldest}))"),
        20,
    )
    .await;
    click_canvas_at(&c, &p).await;
    wait_for(
        &c,
        &format!("window.dammp.selection() === 'trial {oldest}'"),
        10,
    )
    .await;
    wait_for(
        &c,
        &format!(
            "document.getElementById('landing-selected').textContent.includes('trial {oldest}')"
        ),
        10,
    )
    .await;
    fits_width(&c, "landings").await;
    // The selection travels with the navigation links.
    js(
        &c,
        "document.querySelector('nav a[data-view=scene]').click(); return true;",
    )
    .await;
    wait_for(
        &c,
        &format!("document.getElementById('trial-info').textContent.startsWith('trial {oldest} ')"),
        20,
    )
    .await;
    // The trial's frame with the detected ring's edges and the peg drawn over it.
    wait_for(
        &c,
        "(() => { const img = document.getElementById('frame-img'); \
         return !document.getElementById('frames-panel').hidden && img.src.startsWith('blob:') \
         && img.complete && img.naturalWidth === 1280; })()",
        30,
    )
    .await;
    assert_eq!(
        js(
            &c,
            "return [document.querySelectorAll('#frame-overlay ellipse.edge').length, \
             document.querySelectorAll('#frame-overlay .peg').length];"
        )
        .await,
        json!([2, 1])
    );
    let caption = text(&c, "frame-text").await;
    assert!(
        caption.starts_with("frame 1 of 1 · ring found") && caption.contains("landing ("),
        "frames caption: {caption}"
    );
    let info = text(&c, "trial-info").await;
    assert!(
        info.contains("measured (") && info.contains(" mm"),
        "trial info: {info}"
    );
    js(
        &c,
        "document.getElementById('frames-panel').scrollIntoView(); return true;",
    )
    .await;
    screenshot(&c, "scene-frames").await;
    // A click shows the frame large, another puts it back.
    js(
        &c,
        "document.getElementById('frame-host').click(); return true;",
    )
    .await;
    wait_for(
        &c,
        "document.getElementById('frame-host').getBoundingClientRect().width > 800",
        5,
    )
    .await;
    screenshot(&c, "scene-frame-large").await;
    js(
        &c,
        "document.getElementById('frame-host').click(); return true;",
    )
    .await;
    wait_for(
        &c,
        "document.getElementById('frame-host').getBoundingClientRect().width < 400",
        5,
    )
    .await;
    // Keyboard: 3 opens the trajectory plots of the same selection.
    js(
        &c,
        "window.dispatchEvent(new KeyboardEvent('keydown', {key: '3'})); return true;",
    )
    .await;
    wait_for(&c, "location.hash.startsWith('#/plots')", 10).await;
    let title = wait_for(
        &c,
        &format!("document.getElementById('plot-title').textContent.startsWith('trial {oldest}') && document.getElementById('plot-title').textContent"),
        10,
    )
    .await;
    println!("plots: {title}");
    let labels = wait_for(
        &c,
        "document.getElementById('plot-labels').textContent.includes('q̈') && document.getElementById('plot-labels').textContent",
        10,
    )
    .await;
    let labels = labels.as_str().unwrap();
    assert!(
        labels.contains("J6 q [rad]") && labels.contains("t [s]"),
        "plot labels: {labels}"
    );
    fits_width(&c, "plots").await;
    screenshot(&c, "plots").await;

    // Latent view of a model trained from the page on the planned dataset.
    run_job(
        &c,
        "train-ae",
        &json!({"dataset": "browser", "model": "browser", "preset": "quick"}),
        150,
    )
    .await;
    // The training job's loss curves, on a log scale with axes.
    let loss_labels = wait_for(
        &c,
        "document.getElementById('job-labels').textContent.includes('epoch') && document.getElementById('job-labels').textContent",
        20,
    )
    .await;
    assert!(
        loss_labels.as_str().unwrap().contains("loss (log scale)"),
        "loss plot labels: {loss_labels}"
    );
    screenshot(&c, "jobs").await;
    let (_, ds) = http_get(port, "/api/datasets/browser").unwrap();
    let accepted = serde_json::from_str::<Value>(&ds).unwrap()["accepted"]
        .as_u64()
        .unwrap();
    goto_view(&c, "#/latent/browser").await;
    wait_for(
        &c,
        &format!("document.getElementById('latent-count').textContent === '{accepted} points'"),
        30,
    )
    .await;
    // Clicking a latent point selects that throw: the scene and the plots show it.
    let (_, lat) = http_get(port, "/api/models/browser/latents").unwrap();
    let lat: Value = serde_json::from_str(&lat).unwrap();
    let index = lat["index"][accepted as usize / 2].as_i64().unwrap();
    let p = wait_for(
        &c,
        &format!("window.dammp.latent_point_on_screen({index}).length === 2 && Array.from(window.dammp.latent_point_on_screen({index}))"),
        20,
    )
    .await;
    click_canvas_at(&c, &p).await;
    let want = format!("throw {index} of browser");
    wait_for(&c, &format!("window.dammp.selection() === '{want}'"), 10).await;
    wait_for(
        &c,
        &format!("location.hash === '#/latent/browser?throw=browser/{index}'"),
        10,
    )
    .await;
    fits_width(&c, "latent").await;
    // The wheel zooms the latent axes about the cursor; a double click shows every point.
    let whole = text(&c, "latent-labels").await;
    js(
        &c,
        "const cv = document.getElementById('gl'); const r = cv.getBoundingClientRect();
         cv.dispatchEvent(new WheelEvent('wheel', {clientX: r.left + r.width / 2, clientY: r.top + r.height / 2, deltaY: -100, bubbles: true, cancelable: true}));
         return true;",
    )
    .await;
    wait_for(
        &c,
        &format!(
            "document.getElementById('latent-labels').textContent !== {}",
            serde_json::to_string(&whole).unwrap()
        ),
        10,
    )
    .await;
    js(&c, "document.getElementById('gl').dispatchEvent(new MouseEvent('dblclick', {bubbles: true})); return true;").await;
    wait_for(
        &c,
        &format!(
            "document.getElementById('latent-labels').textContent === {}",
            serde_json::to_string(&whole).unwrap()
        ),
        10,
    )
    .await;
    // Flow samples need a trained flow: this model has none yet, and the page says so.
    js(
        &c,
        "document.getElementById('sample-btn').click(); return true;",
    )
    .await;
    let no_flow = wait_for(&c, "document.getElementById('sample-text').textContent", 30).await;
    assert!(
        no_flow.as_str().unwrap().contains("unavailable"),
        "samples of a model without a flow: {no_flow}"
    );
    js(
        &c,
        "document.querySelector('nav a[data-view=scene]').click(); return true;",
    )
    .await;
    wait_for(
        &c,
        &format!("document.getElementById('trial-info').textContent.startsWith('dataset browser · throw {index}')"),
        20,
    )
    .await;
    js(
        &c,
        "document.querySelector('nav a[data-view=plots]').click(); return true;",
    )
    .await;
    wait_for(
        &c,
        &format!("document.getElementById('plot-title').textContent.startsWith('{want}')"),
        20,
    )
    .await;
    // A flow on collected trials: its samples for a target carry predicted landings.
    run_job(
        &c,
        "collect",
        &json!({"trials": "browser-sim", "backend": "sim", "n": 24, "r_min": 1.3, "r_max": 2.1}),
        300,
    )
    .await;
    run_job(
        &c,
        "train-fm",
        &json!({"model": "browser", "trials": "browser-sim", "preset": "quick"}),
        300,
    )
    .await;
    goto_view(&c, &format!("#/latent/browser?throw=browser/{index}")).await;
    js(&c, "document.getElementById('sample-r').value = '1.7'; document.getElementById('sample-btn').click(); return true;").await;
    let sampled = wait_for(
        &c,
        "document.getElementById('sample-text').textContent.startsWith('64 samples') && document.getElementById('sample-text').textContent",
        60,
    )
    .await;
    println!("flow samples: {sampled}");
    // The flow's collected trials sit on the same axes.
    wait_for(
        &c,
        "document.getElementById('latent-trials').textContent.includes('24 collected trials of browser-sim')",
        30,
    )
    .await;
    screenshot(&c, "latent").await;
    // DA-MMP throws from the panel name their candidates.
    goto_view(&c, "#/scene").await;
    js(&c, "document.getElementById('throw-method').value = 'dammp'; document.getElementById('batch-n').value = '4'; document.getElementById('throw-seed').value = '10'; document.getElementById('batch-btn').click(); return true;").await;
    let batch = wait_for(
        &c,
        "/^batch: \\d+ of 4 thrown/.test(document.getElementById('batch-text').textContent) && document.getElementById('batch-text').textContent",
        300,
    )
    .await;
    println!("DA-MMP {batch}");
    let thrown: usize = batch.as_str().unwrap()["batch: ".len()..]
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(thrown >= 1, "no DA-MMP throw ran: {batch}");
    let info = text(&c, "trial-info").await;
    assert!(
        info.contains("dammp on sim") && info.contains("candidates:"),
        "DA-MMP trial info: {info}"
    );
    screenshot(&c, "scene-trial").await;
    goto_view(&c, "#/landings").await;
    wait_for(&c, &landing_count_expr(before + 4 + thrown), 30).await;
    screenshot(&c, "landings").await;
    // The 3D view marks the band the flow's trials landed in.
    let band = wait_for(
        &c,
        "document.getElementById('band-text').textContent.includes(\"model browser's trials landed at\") && document.getElementById('band-text').textContent",
        30,
    )
    .await;
    println!("{band}");
    // Learning from the throws shown: an adapt job on the model, and what it added.
    js(
        &c,
        "document.getElementById('adapt-model').value = 'browser'; document.getElementById('adapt-btn').click(); return true;",
    )
    .await;
    let adapted = wait_for(
        &c,
        "/^job #\\d+: browser added \\d+ throws/.test(document.getElementById('adapt-text').textContent) && document.getElementById('adapt-text').textContent",
        300,
    )
    .await;
    println!("{adapted}");
    let (_, models) = http_get(port, "/api/models/browser").unwrap();
    let models: Value = serde_json::from_str(&models).unwrap();
    assert_eq!(models["flow"]["adaptations"], 1, "{models}");

    goto_view(&c, "#/browser").await;
    wait_for(
        &c,
        "document.querySelectorAll('#throws-table tr[data-throw]').length > 0",
        20,
    )
    .await;
    fits_width(&c, "datasets and trials").await;
    screenshot(&c, "browser").await;
    goto_view(&c, "#/reports").await;
    screenshot(&c, "reports").await;
    assert_eq!(
        errors(&c).await,
        Vec::<String>::new(),
        "console errors while using the page"
    );

    // Frame time with 90 000 latent points beside the playing trial.
    goto_view(&c, "#/scene").await;
    let normal = js(&c, "return Array.from(window.dammp.frame_stats(3000));").await;
    println!(
        "frame time, 3D view with a throw (headless Chromium, software rendering): frames {}, mean {:.1} ms, median {:.1} ms",
        normal[0], normal[1].as_f64().unwrap(), normal[2].as_f64().unwrap()
    );
    js(&c, "window.dammp.bench_mode(90000); return true;").await;
    // requestAnimationFrame deltas measured by the page's own clock, from the second
    // frame on (the first one uploads the 90 000 points).
    js(
        &c,
        "window.__raf = []; const f = (t) => { window.__raf.push(t); requestAnimationFrame(f); };
         requestAnimationFrame(f); return true;",
    )
    .await;
    wait_for(&c, "window.__raf.length >= 2", 120).await;
    js(
        &c,
        "window.__raf_from = window.__raf.length - 1; return true;",
    )
    .await;
    let t_measure = Instant::now();
    loop {
        tokio::time::sleep(Duration::from_millis(500)).await;
        let n = js(&c, "return window.__raf.length - window.__raf_from;").await;
        let enough =
            n.as_f64().unwrap_or(0.0) >= 60.0 || t_measure.elapsed() > Duration::from_secs(6);
        if enough && n.as_f64().unwrap_or(0.0) >= 3.0 {
            break;
        }
        assert!(
            t_measure.elapsed() < Duration::from_secs(120),
            "fewer than 3 frames in 120 s with 90 000 points"
        );
    }
    let s = js(
        &c,
        "const t = window.__raf.slice(window.__raf_from); const d = [];
         for (let i = 1; i < t.length; i++) d.push(t[i] - t[i - 1]);
         d.sort((a, b) => a - b);
         const q = (p) => d[Math.round((d.length - 1) * p)];
         return [d.length, d.reduce((a, b) => a + b, 0) / d.length, q(0.5), q(0.95), d[d.length - 1]];",
    )
    .await;
    println!("frame time, 90 000 latent points + playing trial (headless Chromium, {}): frames {}, mean {:.1} ms, median {:.1} ms, p95 {:.1} ms, max {:.1} ms",
        text(&c, "backend").await, s[0], s[1].as_f64().unwrap(), s[2].as_f64().unwrap(), s[3].as_f64().unwrap(), s[4].as_f64().unwrap());
    assert!(
        s[0].as_f64().unwrap() >= 2.0,
        "too few frame intervals: {s}"
    );
    assert!(canvas_colours(&c).await >= 8, "bench frame not rendered");
    screenshot(&c, "bench-latent-and-scene").await;

    // A viewer signs in on the same tab: reads work, the throw and job controls are
    // hidden, no job offers cancel or resume.
    js(
        &c,
        &format!(
            "sessionStorage.setItem('dammp-token', {}); location.reload(); return true;",
            serde_json::to_string(&viewer).unwrap()
        ),
    )
    .await;
    tokio::time::sleep(Duration::from_millis(1500)).await;
    wait_for(
        &c,
        "document.getElementById('session').textContent === 'vic · viewer'",
        60,
    )
    .await;
    let hidden = js(
        &c,
        "return [document.querySelector('#view-scene [data-role=operator]').hidden,
                 document.querySelector('#view-jobs [data-role=researcher]').hidden];",
    )
    .await;
    assert_eq!(
        hidden,
        json!([true, true]),
        "a viewer's page offers throws or jobs"
    );
    goto_view(&c, "#/jobs").await;
    wait_for(
        &c,
        "document.querySelectorAll('#job-list .job').length > 0",
        20,
    )
    .await;
    let controls = js(
        &c,
        "return document.querySelectorAll('#job-list button').length;",
    )
    .await;
    assert_eq!(controls, json!(0), "a viewer may cancel or resume jobs");
    assert!(
        text(&c, "job-list").await.contains("by ada"),
        "jobs name who started them"
    );
    assert_eq!(
        errors(&c).await,
        Vec::<String>::new(),
        "console errors as a viewer"
    );
    c.close().await.unwrap();
    println!("browser test took {:.1} s", t_start.elapsed().as_secs_f64());
}
