//! The 3D view: the scene, a trial or dataset throw played on the timeline (executed
//! arm solid, planned arm ghosted, TCP paths of both, ring flight, release point,
//! landing marker and success circle), the orbit camera on the mouse, and picking a
//! target by clicking the floor (the throw panel, `throw_panel`, sends the throws).

use std::cell::Cell;

use dammp_shared::{Robot, SceneConfig};
use nalgebra::Vector3;
use wasm_bindgen::JsCast;

use super::gpu::{Draw, Gpu, Layer};
use super::{dom, http, mat, with};
use crate::api::{DatasetThrow, ThrowRequest, Trajectory, Trial, TrialSummary};
use crate::camera::OrbitCamera;
use crate::mesh::Mesh;
use crate::scene_model::{self as model, SceneStyle};
use crate::target::{Target, TargetRangeConfig};
use crate::timeline::Timeline;

const PLANNED_PATH: [f32; 4] = [0.35, 0.65, 1.0, 1.0];
const EXECUTED_PATH: [f32; 4] = [1.0, 0.55, 0.2, 1.0];
const FLIGHT: [f32; 4] = [0.95, 0.35, 0.20, 1.0];
const SUCCESS: [f32; 4] = [0.3, 0.9, 0.4, 1.0];
const MISS: [f32; 4] = [0.95, 0.3, 0.3, 1.0];
const PICK: [f32; 4] = [1.0, 1.0, 1.0, 1.0];
const HISTORY: [f32; 4] = [0.75, 0.75, 0.35, 1.0];
const BAND_FILL: [f32; 4] = [0.25, 0.55, 0.95, 0.22];
const BAND_EDGE: [f32; 4] = [0.40, 0.70, 1.00, 1.0];

/// A motion loaded for playback.
pub struct Playback {
    pub trial_id: Option<i64>,
    pub planned: Trajectory,
    pub executed: Option<Trajectory>,
    /// Ring centre after release, one point per control period.
    pub flight: Vec<[f64; 3]>,
    pub release_t_s: f64,
    pub timeline: Timeline,
    /// Paths, markers and the success circle (fixed for the motion).
    layer: Layer,
}

#[derive(Default)]
struct Drag {
    x: f64,
    y: f64,
    moved_px: f64,
    pan: bool,
}

pub struct SceneView {
    pub camera: OrbitCamera,
    style: SceneStyle,
    static_layer: Layer,
    history: Layer,
    /// The band of distances the throwing model's trials landed at.
    band: Layer,
    pub playback: Option<Playback>,
    range: TargetRangeConfig,
    pub(super) pick: Option<Target>,
    drag: Option<Drag>,
    /// A throw is on its way (the panel sends one at a time).
    pub(super) busy: bool,
    /// The last throw posted (for repeating it).
    pub(super) last: Option<ThrowRequest>,
    /// Throws left in the running batch; 0 when none runs (set to 0 to cancel).
    pub(super) batch_left: usize,
}

impl SceneView {
    pub fn new(gpu: &Gpu, scene: &SceneConfig) -> Self {
        let style = SceneStyle::default();
        let static_layer = Layer::new(gpu, &model::static_scene(scene, &style), &[]);
        Self {
            camera: OrbitCamera::default(),
            style,
            static_layer,
            history: Layer::default(),
            band: Layer::default(),
            playback: None,
            range: TargetRangeConfig::default(),
            pick: None,
            drag: None,
            busy: false,
            last: None,
            batch_left: 0,
        }
    }

    pub fn timeline_mut(&mut self) -> Option<&mut Timeline> {
        self.playback.as_mut().map(|p| &mut p.timeline)
    }

    pub fn advance(&mut self, dt_s: f64) {
        if let Some(p) = &mut self.playback {
            p.timeline.advance(dt_s);
        }
    }

    /// Marks the landings of stored trials on the floor (the landing history).
    pub fn set_history(&mut self, gpu: &Gpu, trials: &[TrialSummary]) {
        let mut m = Mesh::default();
        for t in trials {
            model::floor_cross(
                &mut m,
                t.measured_landing.unwrap_or(t.landing),
                0.02,
                HISTORY,
            );
        }
        self.history = Layer::new(gpu, &m, &[]);
    }

    /// Marks on the floor the distances (m) a model's flow trials landed at.
    pub fn set_band(&mut self, gpu: &Gpu, range_m: Option<[f64; 2]>) {
        let mut m = Mesh::default();
        if let Some([lo, hi]) = range_m {
            model::trial_band(&mut m, lo, hi, BAND_FILL, BAND_EDGE);
        }
        self.band = Layer::new(gpu, &m, &[]);
    }

    pub fn draws<'a>(
        &'a self,
        gpu: &Gpu,
        robot: &Robot,
        scene: &SceneConfig,
        vp: [f32; 4],
        owned: &mut Vec<(Layer, [f32; 16], [f32; 4], f32)>,
    ) -> Vec<Draw<'a>> {
        let m = mat(&self
            .camera
            .clip_from_world(vp[2] as f64 / vp[3].max(1.0) as f64));
        let mut draws = vec![
            Draw {
                layer: &self.static_layer,
                clip_from_world: m,
                viewport: vp,
                point_px: 0.0,
            },
            Draw {
                layer: &self.band,
                clip_from_world: m,
                viewport: vp,
                point_px: 0.0,
            },
            Draw {
                layer: &self.history,
                clip_from_world: m,
                viewport: vp,
                point_px: 0.0,
            },
        ];
        if let Some(p) = &self.playback {
            draws.push(Draw {
                layer: &p.layer,
                clip_from_world: m,
                viewport: vp,
                point_px: 0.0,
            });
        }
        owned.push((Layer::new(gpu, &self.moving(robot, scene), &[]), m, vp, 0.0));
        draws
    }

    /// The arm(s) and the ring at the current time, and the picked target.
    fn moving(&self, robot: &Robot, scene: &SceneConfig) -> Mesh {
        let mut m = Mesh::default();
        if let Some(t) = self.pick {
            m.extend(&model::peg(scene, t.xy(), &self.style, PICK));
        }
        let Some(p) = &self.playback else {
            m.extend(&model::arm(
                robot,
                &[0.0, 0.6, -0.9, 0.0, 0.6, 0.0],
                &self.style,
                1.0,
            ));
            return m;
        };
        let tl = &p.timeline;
        let shown = p.executed.as_ref().unwrap_or(&p.planned);
        let q = shown.q[tl.index(shown.q.len())];
        m.extend(&model::arm(robot, &q, &self.style, 1.0));
        if p.executed.is_some() {
            let qp = p.planned.q[tl.index(p.planned.q.len())];
            m.extend(&model::arm(robot, &qp, &self.style, self.style.ghost_alpha));
        }
        let ring_pose = if tl.t_s < p.release_t_s || p.flight.is_empty() {
            let idx = tl.index(shown.q.len()).min(shown.release_step);
            model::held_ring_pose(robot, scene, &shown.q[idx])
        } else {
            let k = (((tl.t_s - p.release_t_s) / tl.dt_s).round() as usize).min(p.flight.len() - 1);
            model::flying_ring_pose(p.flight[k], 0.0)
        };
        m.extend(&model::ring(scene, &ring_pose, &self.style));
        m
    }
}

fn tcp_path(robot: &Robot, tr: &Trajectory) -> Vec<[f64; 3]> {
    tr.q.iter()
        .step_by(2)
        .map(|q| {
            let p = robot.fk_tcp(q).translation.vector;
            [p.x, p.y, p.z]
        })
        .collect()
}

/// Ballistic flight of the ring centre from the release state of a planned throw,
/// sampled at the control rate until it reaches the floor (no drag: the plan's model).
fn ballistic_flight(robot: &Robot, scene: &SceneConfig, tr: &Trajectory) -> Vec<[f64; 3]> {
    let l = tr.release_step.min(tr.q.len().saturating_sub(1));
    if tr.q.is_empty() {
        return Vec::new();
    }
    let ring = model::held_ring_pose(robot, scene, &tr.q[l])
        .translation
        .vector;
    let tcp = robot.fk_tcp(&tr.q[l]).translation.vector;
    let (v, w) = robot.tcp_twist(&tr.q[l], &tr.qd[l]);
    let vel: Vector3<f64> = v + w.cross(&(ring - tcp));
    let g = scene.world.gravity_m_per_s2;
    let dt = 1.0 / tr.rate_hz.max(1.0);
    (0..2000)
        .map(|k| {
            let t = k as f64 * dt;
            let p = ring + vel * t - Vector3::new(0.0, 0.0, 0.5 * g * t * t);
            [p.x, p.y, p.z]
        })
        .take_while(|p| p[2] >= 0.0)
        .collect()
}

/// Builds the playback of a motion with its fixed overlay layer.
fn playback(
    gpu: &Gpu,
    robot: &Robot,
    scene: &SceneConfig,
    trial: Option<&Trial>,
    planned: Trajectory,
    executed: Option<Trajectory>,
    flight: Vec<[f64; 3]>,
    target: [f64; 2],
) -> Playback {
    let style = SceneStyle::default();
    let mut m = Mesh::default();
    m.polyline(&tcp_path(robot, &planned), PLANNED_PATH);
    if let Some(e) = &executed {
        m.polyline(&tcp_path(robot, e), EXECUTED_PATH);
    }
    m.polyline(&flight, FLIGHT);
    let shown = executed.as_ref().unwrap_or(&planned);
    let dt = 1.0 / shown.rate_hz.max(1.0);
    let release_t_s = shown.release_step as f64 * dt;
    let release = trial
        .and_then(|t| t.detail.release.as_ref().map(|r| r.position_m))
        .or_else(|| flight.first().copied());
    if let Some(r) = release {
        let mut sphere = Mesh::default();
        sphere.sphere(
            &nalgebra::Isometry3::translation(r[0], r[1], r[2]),
            0.015,
            6,
            [0.4, 0.9, 0.4, 1.0],
        );
        m.extend(&sphere);
    }
    let success = trial.is_some_and(|t| t.summary.success);
    m.extend(&model::peg(
        scene,
        target,
        &style,
        if success {
            SUCCESS
        } else {
            [0.9, 0.9, 0.9, 1.0]
        },
    ));
    let landing = trial
        .map(|t| t.summary.measured_landing.unwrap_or(t.summary.landing))
        .or_else(|| flight.last().map(|p| [p[0], p[1]]));
    if let Some(l) = landing {
        model::floor_cross(&mut m, l, 0.05, if success { SUCCESS } else { MISS });
    }
    let duration = shown
        .duration_s()
        .max(release_t_s + flight.len() as f64 * dt);
    let mut timeline = Timeline::new(duration, dt);
    timeline.playing = true;
    Playback {
        trial_id: trial.map(|t| t.summary.id),
        planned,
        executed,
        flight,
        release_t_s,
        timeline,
        layer: Layer::new(gpu, &m, &[]),
    }
}

fn describe_trial(t: &Trial) -> String {
    let s = &t.summary;
    let landing = format!("({:.3}, {:.3}) m", s.landing[0], s.landing[1]);
    let ok = if s.success { "success" } else { "miss" };
    let mut text = format!(
        "trial {} · {} on {} · seed {}\ntarget r = {:.2} m ({:.2}, {:.2})\nlanding {landing}\nerror {:.1} cm · {ok}",
        s.id,
        s.method,
        s.backend,
        s.seed,
        s.r,
        s.target[0],
        s.target[1],
        s.error_m * 100.0
    );
    if let Some(m) = s.measured_landing {
        let error = (m[0] - s.target[0]).hypot(m[1] - s.target[1]);
        text.push_str(&format!(
            "\nmeasured ({:.3}, {:.3}) m{} · error {:.1} cm",
            m[0],
            m[1],
            s.measured_sigma_m
                .map(|sd| format!(" ± {:.1} mm", sd * 1e3))
                .unwrap_or_default(),
            error * 100.0
        ));
    }
    if let Some(g) = &t.detail.generator {
        text.push_str(&format!(
            "\ncandidates: {} drawn, {} refused by the safety check",
            g.candidates_drawn, g.candidates_refused
        ));
    } else if s.candidates_refused > 0 {
        text.push_str(&format!("\ncandidates refused: {}", s.candidates_refused));
    }
    if let Some(first) = t.detail.refusals.first() {
        text.push_str(&format!("\nfirst refusal: {first}"));
    }
    if s.attempts.len() > 1 {
        text.push_str(&format!("\nattempts: {}", s.attempts.len()));
    }
    text
}

/// Shows a trial with its motion (planned and executed) in the 3D view.
pub fn show_trial(t: &Trial) {
    let Some(planned) = t.detail.planned.clone() else {
        return;
    };
    let text = describe_trial(t);
    with(|a| {
        let p = playback(
            &a.gpu,
            &a.robot,
            &a.scene_config,
            Some(t),
            planned,
            t.detail.executed.clone(),
            t.detail.flight_path.clone(),
            t.summary.target,
        );
        a.scene.playback = Some(p);
    });
    dom::set_text("trial-info", &text);
    super::frames_view::load(t.summary.id);
    super::selection_loaded();
}

pub fn load_trial(id: i64) {
    if with(|a| a.scene.playback.as_ref().and_then(|p| p.trial_id) == Some(id)).unwrap_or(false) {
        return;
    }
    wasm_bindgen_futures::spawn_local(async move {
        match http::get::<Trial>(&format!("/api/trials/{id}")).await {
            Ok(t) => show_trial(&t),
            Err(e) => dom::status(&format!("trial {id}: {e}"), true),
        }
    });
}

pub fn load_dataset_throw(dataset: String, index: i64) {
    wasm_bindgen_futures::spawn_local(async move {
        let url = format!(
            "/api/datasets/{}/throws/{index}",
            crate::route::encode(&dataset)
        );
        match http::get::<DatasetThrow>(&url).await {
            Ok(t) => {
                super::frames_view::hide();
                let tr = t.trajectory.clone();
                with(|a| {
                    let flight = ballistic_flight(&a.robot, &a.scene_config, &tr);
                    a.scene.playback = Some(playback(
                        &a.gpu,
                        &a.robot,
                        &a.scene_config,
                        None,
                        tr,
                        None,
                        flight,
                        t.target,
                    ));
                });
                dom::set_text(
                    "trial-info",
                    &format!("dataset {dataset} · throw {index}\ntarget r = {:.2} m ({:.2}, {:.2})\nplanned motion, ballistic flight", t.r, t.target[0], t.target[1]),
                );
                super::selection_loaded();
            }
            Err(e) => dom::status(&format!("throw {index} of {dataset}: {e}"), true),
        }
    });
}

fn canvas_xy(e: &web_sys::MouseEvent) -> (f64, f64, f64, f64) {
    let c = dom::by_id("gl");
    let r = c.get_bounding_client_rect();
    (
        e.client_x() as f64 - r.left(),
        e.client_y() as f64 - r.top(),
        r.width(),
        r.height(),
    )
}

fn pick_at(x: f64, y: f64, w: f64, h: f64) {
    let outcome = with(|a| {
        let hit = a
            .scene
            .camera
            .ray_through_pixel(x, y, w, h)
            .hit_plane_z(0.0);
        match hit {
            None => Err("that is not the floor".to_string()),
            Some(xy) => a
                .scene
                .range
                .check(xy)
                .map_err(|e| e.to_string())
                .inspect(|t| a.scene.pick = Some(*t)),
        }
    });
    match outcome {
        Some(Ok(t)) => {
            dom::set_text(
                "pick-text",
                &format!("r = {:.2} m, angle {:.1}°", t.r_m(), t.angle_deg()),
            );
            dom::toggle_class(&dom::by_id("pick-text"), "error", false);
            if dom::input("throw-on-click").checked() {
                if let Some(then) = ON_PICK.with(Cell::get) {
                    then();
                }
            }
        }
        Some(Err(reason)) => {
            dom::set_text("pick-text", &format!("refused: {reason}"));
            dom::toggle_class(&dom::by_id("pick-text"), "error", true);
        }
        None => {}
    }
}

fn in_scene() -> bool {
    with(|a| a.route.view() == "scene" && !a.bench).unwrap_or(false)
}

thread_local! {
    /// What a pick starts when "throw on click" is set (the throw panel registers its
    /// throw).
    static ON_PICK: Cell<Option<fn()>> = const { Cell::new(None) };
}

/// Registers what a pick on the floor starts when "throw on click" is set.
pub fn on_pick(then: fn()) {
    ON_PICK.with(|h| h.set(Some(then)));
}

/// Mouse camera and picking on the canvas, and the timeline.
pub fn install() {
    let canvas = dom::by_id("gl");
    dom::on(&canvas, "contextmenu", |e: web_sys::Event| {
        e.prevent_default()
    });
    dom::on(&canvas, "mousedown", |e: web_sys::MouseEvent| {
        if !in_scene() {
            return;
        }
        let (x, y, _, _) = canvas_xy(&e);
        let pan = e.button() != 0 || e.shift_key();
        with(|a| {
            a.scene.drag = Some(Drag {
                x,
                y,
                moved_px: 0.0,
                pan,
            })
        });
    });
    dom::on(&dom::window(), "mousemove", |e: web_sys::MouseEvent| {
        let (x, y, _, h) = canvas_xy(&e);
        with(|a| {
            if let Some(d) = &mut a.scene.drag {
                let (dx, dy) = (x - d.x, y - d.y);
                d.moved_px += dx.abs() + dy.abs();
                d.x = x;
                d.y = y;
                let pan = d.pan;
                if pan {
                    a.scene.camera.pan(dx, dy, h);
                } else {
                    a.scene.camera.orbit(dx, dy);
                }
            }
        });
    });
    dom::on(&dom::window(), "mouseup", |e: web_sys::MouseEvent| {
        let Some(Some(d)) = with(|a| a.scene.drag.take()) else {
            return;
        };
        if d.moved_px < 4.0 && e.button() == 0 && !d.pan {
            let (x, y, w, h) = canvas_xy(&e);
            pick_at(x, y, w, h);
        }
    });
    dom::on(&canvas, "wheel", |e: web_sys::WheelEvent| {
        if in_scene() {
            e.prevent_default();
            with(|a| a.scene.camera.zoom(e.delta_y()));
        }
    });
    dom::on_id("play-btn", "click", |_: web_sys::Event| {
        with(|a| a.scene.timeline_mut().map(|t| t.toggle()));
    });
    dom::on_id("scrub", "input", |_: web_sys::Event| {
        let u = dom::number("scrub", 0.0) / 1000.0;
        with(|a| {
            if let Some(t) = a.scene.timeline_mut() {
                t.playing = false;
                let d = t.duration_s;
                t.seek(u * d);
            }
        });
    });
    refresh_history();
}

/// Loads recent trials for the landing history on the floor.
pub fn refresh_history() {
    wasm_bindgen_futures::spawn_local(async {
        if let Ok(page) = http::get::<crate::api::TrialPage>("/api/trials?limit=200").await {
            with(|a| {
                let gpu = &a.gpu;
                a.scene.set_history(gpu, &page.trials);
            });
        }
    });
}

/// Keeps the timeline controls in step with playback (called every frame).
pub fn sync_controls() {
    let Some(Some((t, d, playing))) = with(|a| {
        a.scene
            .playback
            .as_ref()
            .map(|p| (p.timeline.t_s, p.timeline.duration_s, p.timeline.playing))
    }) else {
        return;
    };
    let scrub = dom::input("scrub");
    if dom::document().active_element().map(|e| e.id()) != Some("scrub".into()) {
        scrub.set_value(&format!("{}", (t / d.max(1e-9) * 1000.0).round()));
    }
    dom::set_text("time-text", &format!("{t:.3} / {d:.3} s"));
    dom::set_text("play-btn", if playing { "❚❚" } else { "▶" });
    let _ = scrub.dyn_ref::<web_sys::HtmlInputElement>();
}
