//! The page: start-up, shared state, routing between views and the frame loop.
//!
//! All state lives in one `App` owned by a thread-local cell (the page has one thread);
//! event handlers and finished requests borrow it for the moment through `with`, never across
//! an `.await`. One canvas is moved into the active view; each view turns its state
//! into a list of draws for the renderer every animation frame.

mod adapt_panel;
mod browser_view;
mod dom;
mod frames_view;
mod gpu;
mod http;
mod jobs_view;
mod landing_view;
mod latent_view;
mod marker;
mod plots_view;
mod reports_view;
mod scene_view;
mod session;
mod throw_panel;
mod token;

use std::cell::RefCell;

use dammp_shared::{Robot, SceneConfig};
use nalgebra::Matrix4;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

use crate::api::RobotDescription;
use crate::route::{Route, Selection, View, VIEWS};
use gpu::{Draw, Gpu, Layer};

/// Background colour of every view.
const CLEAR: [f64; 3] = [0.09, 0.10, 0.12];

pub struct App {
    gpu: Gpu,
    robot: Robot,
    scene_config: SceneConfig,
    route: Route,
    scene: scene_view::SceneView,
    latent: latent_view::LatentView,
    plots: plots_view::PlotsView,
    landings: landing_view::LandingView,
    jobs: jobs_view::JobsView,
    /// requestAnimationFrame timestamps of recent frames, ms.
    frame_ms: Vec<f64>,
    /// Draw the scene and the latent scatter side by side (frame-time measurement).
    bench: bool,
    /// The first navigation has run (it loads the selection of the opening hash).
    started: bool,
}

thread_local! {
    static APP: RefCell<Option<App>> = const { RefCell::new(None) };
}

/// Runs `f` on the app if it has started.
fn with<R>(f: impl FnOnce(&mut App) -> R) -> Option<R> {
    APP.with(|a| a.borrow_mut().as_mut().map(f))
}

/// Column-major clip matrix for wgpu.
fn mat(m: &Matrix4<f64>) -> [f32; 16] {
    let mut out = [0f32; 16];
    for (o, v) in out.iter_mut().zip(m.as_slice()) {
        *o = *v as f32;
    }
    out
}

fn identity() -> [f32; 16] {
    mat(&Matrix4::identity())
}

#[wasm_bindgen(start)]
pub fn start() {
    console_error_panic_hook::set_once();
    wasm_bindgen_futures::spawn_local(async {
        if let Err(e) = boot().await {
            dom::status(&format!("start-up failed: {e}"), true);
            web_sys::console::error_1(&JsValue::from_str(&e));
        }
    });
}

/// The method and backend choices of the throw panel and the filters, from the shared
/// vocabulary (the names the server accepts): the throw panel offers every method with
/// `dammp` on `sim` first, the filters add "all".
fn fill_vocabulary_selects() {
    use dammp_shared::vocab::{Backend, Method};
    let options = |all: Option<&str>, names: Vec<&str>| -> Vec<(String, String)> {
        all.map(|label| (String::new(), label.to_string()))
            .into_iter()
            .chain(names.into_iter().map(|n| (n.to_string(), n.to_string())))
            .collect()
    };
    dom::set_options("throw-method", &options(None, Method::names()));
    dom::select("throw-method").set_value(Method::Dammp.name());
    dom::set_options("throw-backend", &options(None, Backend::names()));
    dom::select("throw-backend").set_value(Backend::Sim.name());
    for (id, all) in [("land-method", "all"), ("trials-method", "all methods")] {
        dom::set_options(id, &options(Some(all), Method::names()));
    }
    for (id, all) in [("land-backend", "all"), ("trials-backend", "all backends")] {
        dom::set_options(id, &options(Some(all), Backend::names()));
    }
}

async fn boot() -> Result<(), String> {
    dom::status("signing in...", false);
    if !session::sign_in().await? {
        return Ok(());
    }
    dom::status("loading the robot and the scene...", false);
    let desc: RobotDescription = http::get("/api/robot").await?;
    let robot = desc
        .robot()
        .map_err(|e| format!("robot description: {e}"))?;
    let scene_config: SceneConfig = http::get("/api/scene").await?;
    fill_vocabulary_selects();
    let canvas: web_sys::HtmlCanvasElement =
        dom::by_id("gl").dyn_into().map_err(|_| "no canvas")?;
    let search = dom::window().location().search().unwrap_or_default();
    let gpu = Gpu::new(canvas, search.contains("webgl")).await?;
    dom::set_text("backend", gpu.backend);
    let scene = scene_view::SceneView::new(&gpu, &scene_config);
    APP.with(|a| {
        *a.borrow_mut() = Some(App {
            gpu,
            robot,
            scene_config,
            route: Route::default(),
            scene,
            latent: Default::default(),
            plots: Default::default(),
            landings: Default::default(),
            jobs: Default::default(),
            frame_ms: Vec::new(),
            bench: false,
            started: false,
        })
    });
    scene_view::install();
    frames_view::install();
    throw_panel::install();
    latent_view::install();
    landing_view::install();
    adapt_panel::install();
    plots_view::install();
    jobs_view::install();
    browser_view::install();
    install_keys();
    dom::on(&dom::window(), "hashchange", |_: web_sys::Event| navigate());
    navigate();
    dom::status("ready", false);
    request_frame();
    Ok(())
}

/// Selects a dataset throw or a trial: the 3D scene plays it, the plots draw it, the
/// latent and landing views highlight it, and the location hash keeps it (the view
/// shown stays).
pub fn select(selection: Selection) {
    let view = with(|a| a.route.view.clone()).unwrap_or_default();
    go(&Route::new(view, selection));
}

/// Moves the page to `route` (through the location hash, so history and links work).
pub fn go(route: &Route) {
    dom::window().location().set_hash(&route.hash()).ok();
}

/// Called when the selection's motion has been loaded into the 3D view: the other
/// views follow it.
pub fn selection_loaded() {
    plots_view::plot_current();
    landing_view::highlight();
    latent_view::highlight();
    let words = with(|a| a.route.selection.describe()).unwrap_or_default();
    dom::set_text("selection-text", &words);
}

/// Shows the view named by the location hash and loads what it needs.
fn navigate() {
    let hash = dom::window().location().hash().unwrap_or_default();
    let route = Route::parse(&hash);
    let view = route.view();
    dom::each("section.view", |s| {
        dom::toggle_class(&s, "active", s.id() == format!("view-{view}"));
    });
    dom::each("nav a", |a| {
        let name = a.get_attribute("data-view").unwrap_or_default();
        dom::toggle_class(&a, "active", name == view);
        // Every link keeps the selection.
        if let Some(v) = View::named(&name) {
            a.set_attribute("href", &Route::new(v, route.selection.clone()).hash())
                .ok();
        }
    });
    if let Ok(Some(host)) = dom::document().query_selector(&format!("#view-{view} .canvas-host")) {
        host.append_child(&dom::by_id("gl")).ok();
    }
    let changed = with(|a| {
        let before = std::mem::replace(&mut a.route, route.clone());
        let started = std::mem::replace(&mut a.started, true);
        !started || before.selection != route.selection
    })
    .unwrap_or(false);
    if changed {
        match &route.selection {
            Selection::Trial(id) => scene_view::load_trial(*id),
            Selection::Throw { dataset, index } => {
                scene_view::load_dataset_throw(dataset.clone(), *index)
            }
            Selection::None => {}
        }
        dom::set_text("selection-text", &route.selection.describe());
    }
    match route.view {
        View::Scene => {}
        View::Latent { model } => latent_view::open(model),
        View::Plots => plots_view::plot_current(),
        View::Landings => landing_view::refresh(),
        View::Jobs => jobs_view::refresh(),
        View::Browser => browser_view::refresh(),
        View::Reports => reports_view::refresh(),
    }
}

/// Space plays or pauses the motion, arrow keys step it (shift: ten steps), `t`
/// throws to the picked target, `r` repeats the last throw, 1-7 open the views.
fn install_keys() {
    dom::on(&dom::window(), "keydown", |e: web_sys::KeyboardEvent| {
        let typing = dom::document()
            .active_element()
            .map(|el| matches!(el.tag_name().as_str(), "INPUT" | "TEXTAREA" | "SELECT"))
            .unwrap_or(false);
        if typing {
            return;
        }
        if e.ctrl_key() || e.alt_key() || e.meta_key() {
            return;
        }
        let key = e.key();
        if let Some(view) = key
            .parse::<usize>()
            .ok()
            .and_then(|k| VIEWS.get(k.wrapping_sub(1)))
            .and_then(|(name, _)| View::named(name))
        {
            let selection = with(|a| a.route.selection.clone()).unwrap_or_default();
            go(&Route::new(view, selection));
            return e.prevent_default();
        }
        match key.as_str() {
            "t" => return throw_panel::throw(),
            "r" => return throw_panel::repeat(),
            _ => {}
        }
        let n = if e.shift_key() { 10 } else { 1 };
        let handled = with(|a| match key.as_str() {
            " " => a.scene.timeline_mut().map(|t| t.toggle()).is_some(),
            "ArrowRight" => a.scene.timeline_mut().map(|t| t.step(n)).is_some(),
            "ArrowLeft" => a.scene.timeline_mut().map(|t| t.step(-n)).is_some(),
            _ => false,
        })
        .unwrap_or(false);
        if handled {
            e.prevent_default();
        }
    });
}

fn request_frame() {
    let cb = Closure::once_into_js(|t: f64| {
        frame(t);
        request_frame();
    });
    dom::window()
        .request_animation_frame(cb.unchecked_ref())
        .expect("animation frame");
}

/// Sizes the canvas to its box (device pixels), advances playback and draws.
fn frame(t_ms: f64) {
    let canvas: web_sys::HtmlCanvasElement = dom::by_id("gl").dyn_into().expect("canvas");
    let dpr = dom::window().device_pixel_ratio().max(1.0);
    let (w, h) = (
        (canvas.client_width() as f64 * dpr) as u32,
        (canvas.client_height() as f64 * dpr) as u32,
    );
    if w == 0 || h == 0 {
        return;
    }
    if canvas.width() != w || canvas.height() != h {
        canvas.set_width(w);
        canvas.set_height(h);
    }
    with(|a| {
        let dt_s = a
            .frame_ms
            .last()
            .map(|last| (t_ms - last) / 1000.0)
            .unwrap_or(0.0)
            .clamp(0.0, 0.1);
        a.frame_ms.push(t_ms);
        if a.frame_ms.len() > 2000 {
            a.frame_ms.drain(..1000);
        }
        a.gpu.resize(w, h);
        a.scene.advance(dt_s);
        let full = [0.0, 0.0, w as f32, h as f32];
        let view = a.route.view();
        let mut owned: Vec<(Layer, [f32; 16], [f32; 4], f32)> = Vec::new();
        if a.bench {
            let left = [0.0, 0.0, w as f32 / 2.0, h as f32];
            let right = [w as f32 / 2.0, 0.0, w as f32 / 2.0, h as f32];
            let mut draws = a
                .scene
                .draws(&a.gpu, &a.robot, &a.scene_config, left, &mut owned);
            draws.extend(a.latent.draws(&a.gpu, right, None));
            a.gpu.render(CLEAR, &draws_from(&owned, draws));
            return;
        }
        let draws = match view {
            "scene" => a
                .scene
                .draws(&a.gpu, &a.robot, &a.scene_config, full, &mut owned),
            "latent" => a.latent.draws(&a.gpu, full, Some("latent-labels")),
            "plots" => a.plots.draws(&a.gpu, full, &a.scene, &mut owned),
            "landings" => a.landings.draws(&a.gpu, full),
            "jobs" => a.jobs.draws(&a.gpu, full, &mut owned),
            _ => Vec::new(),
        };
        a.gpu.render(CLEAR, &draws_from(&owned, draws));
    });
    scene_view::sync_controls();
}

/// Draws of layers owned by the view (`'a` borrows) followed by per-frame layers.
fn draws_from<'a>(
    owned: &'a [(Layer, [f32; 16], [f32; 4], f32)],
    mut draws: Vec<Draw<'a>>,
) -> Vec<Draw<'a>> {
    for (layer, m, vp, px) in owned {
        draws.push(Draw {
            layer,
            clip_from_world: *m,
            viewport: *vp,
            point_px: *px,
        });
    }
    draws
}

/// Frame-time figures for measurement: [frames, mean ms, median ms, p95 ms, max ms]
/// over the last `window_ms` of requestAnimationFrame timestamps.
#[wasm_bindgen]
pub fn frame_stats(window_ms: f64) -> Vec<f64> {
    with(|a| {
        let last = a.frame_ms.last().copied().unwrap_or(0.0);
        let ts: Vec<f64> = a
            .frame_ms
            .iter()
            .copied()
            .filter(|t| *t >= last - window_ms)
            .collect();
        let mut d: Vec<f64> = ts.windows(2).map(|w| w[1] - w[0]).collect();
        if d.is_empty() {
            return vec![0.0; 5];
        }
        let mean = d.iter().sum::<f64>() / d.len() as f64;
        d.sort_by(|a, b| a.total_cmp(b));
        let q = |p: f64| d[((d.len() - 1) as f64 * p).round() as usize];
        vec![
            d.len() as f64,
            mean,
            q(0.5),
            q(0.95),
            *d.last().expect("non-empty"),
        ]
    })
    .unwrap_or_default()
}

/// Measurement mode: `n` synthetic latent points drawn beside the 3D scene while the
/// loaded trial plays in a loop.
#[wasm_bindgen]
pub fn bench_mode(n: usize) {
    with(|a| {
        a.bench = true;
        a.latent.load_synthetic(&a.gpu, n);
        if let Some(t) = a.scene.timeline_mut() {
            t.playing = true;
            t.looping = true;
        }
    });
}

/// Client (CSS pixel) position of dataset throw `index` in the latent view (empty when
/// it is not shown), for tests that click a point.
#[wasm_bindgen]
pub fn latent_point_on_screen(index: f64) -> Vec<f64> {
    latent_view::point_on_screen(index as i64)
        .map(|p| p.to_vec())
        .unwrap_or_default()
}

/// Client (CSS pixel) position of trial `id`'s landing in the landings view (empty
/// when it is not shown), for tests that click a landing.
#[wasm_bindgen]
pub fn landing_on_screen(id: f64) -> Vec<f64> {
    landing_view::point_on_screen(id as i64)
        .map(|p| p.to_vec())
        .unwrap_or_default()
}

/// The page's selection in words ("trial 12", "throw 5 of browser").
#[wasm_bindgen]
pub fn selection() -> String {
    with(|a| a.route.selection.describe()).unwrap_or_default()
}

/// Whether the app has started (for tests waiting on the page).
#[wasm_bindgen]
pub fn ready() -> bool {
    with(|_| true).unwrap_or(false)
}

/// Client (CSS pixel) coordinates of the floor point (x, y) in the 3D view, for tests
/// that click the floor.
#[wasm_bindgen]
pub fn floor_point_on_screen(x_m: f64, y_m: f64) -> Vec<f64> {
    let (w, h) = dom::canvas_size();
    with(|a| {
        let c = a.scene.camera.clip_from_world(w / h.max(1.0))
            * nalgebra::Vector4::new(x_m, y_m, 0.0, 1.0);
        dom::client_of_ndc([c.x / c.w, c.y / c.w]).to_vec()
    })
    .unwrap_or_default()
}
