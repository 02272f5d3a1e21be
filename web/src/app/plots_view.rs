//! Trajectory plots of the selection (the motion loaded in the 3D view): q, q̇ and q̈
//! of every joint, planned (dashed) against executed (solid), limits and release
//! marked, ticks and units. The wheel zooms the time range about the cursor, a double
//! click shows the whole motion, a click moves the playhead, which the plots share with
//! the 3D view's timeline.

use super::gpu::{Draw, Gpu, Layer};
use super::{dom, identity, with};
use crate::chart::Label;
use crate::mesh::Mesh;
use crate::plot::Range;
use crate::trajectory_plot::{build, playhead, zoom, JointPanel, Limits, PlotStyle};

const PLAYHEAD: [f32; 4] = [1.0, 1.0, 1.0, 0.8];

#[derive(Default)]
pub struct PlotsView {
    layer: Layer,
    panels: Vec<JointPanel>,
    limits: Option<Limits>,
    /// The time range shown (None: the whole motion).
    time: Option<Range>,
    /// The canvas size the layer was built for; (0, 0) forces a rebuild.
    laid_out: (u32, u32),
}

impl PlotsView {
    pub fn draws<'a>(
        &'a mut self,
        gpu: &Gpu,
        vp: [f32; 4],
        scene: &super::scene_view::SceneView,
        owned: &mut Vec<(Layer, [f32; 16], [f32; 4], f32)>,
    ) -> Vec<Draw<'a>> {
        let Some(p) = scene.playback.as_ref() else {
            return Vec::new();
        };
        let size = (vp[2] as u32, vp[3] as u32);
        if self.laid_out != size {
            let Some(limits) = &self.limits else {
                return Vec::new();
            };
            let (panels, mesh, labels) = build(
                &p.planned,
                p.executed.as_ref(),
                limits,
                self.time,
                (vp[2] as f64, vp[3] as f64),
                &PlotStyle::default(),
            );
            self.layer = Layer::new(gpu, &mesh, &[]);
            self.panels = panels;
            self.laid_out = size;
            dom::set_html(
                "plot-labels",
                &labels.iter().map(Label::html).collect::<String>(),
            );
        }
        let head: Mesh = playhead(&self.panels, p.timeline.t_s, PLAYHEAD);
        owned.push((Layer::new(gpu, &head, &[]), identity(), vp, 0.0));
        vec![Draw {
            layer: &self.layer,
            clip_from_world: identity(),
            viewport: vp,
            point_px: 0.0,
        }]
    }
}

/// Plots the motion currently loaded in the 3D view (the selection).
pub fn plot_current() {
    let done = with(|a| {
        let p = a.scene.playback.as_ref()?;
        let (lower, upper) = a.robot.position_limits();
        let acc = a.scene_config.robot.acceleration_limits;
        a.plots.limits = Some(Limits {
            lower,
            upper,
            velocity: a.robot.velocity_limits(),
            acceleration: acc,
        });
        a.plots.time = None;
        a.plots.laid_out = (0, 0);
        Some((a.route.selection.describe(), p.executed.is_some()))
    })
    .flatten();
    match done {
        Some((what, executed)) => {
            let lines = if executed {
                "planned (blue, dashed) vs executed (orange)"
            } else {
                "planned (blue)"
            };
            dom::set_text(
                "plot-title",
                &format!("{what}: {lines}; red: joint limits; green: release; white: playhead"),
            );
        }
        None => {
            dom::set_text(
                "plot-title",
                "nothing selected: throw, or pick a throw in the latent, landing or dataset view",
            );
            dom::set_html("plot-labels", "");
        }
    }
}

/// The time (s) under a mouse event, if it is over a panel.
fn time_at(e: &web_sys::MouseEvent) -> Option<f64> {
    let ndc = dom::canvas_ndc(e);
    with(|a| {
        if a.route.view() != "plots" {
            return None;
        }
        let p = a.plots.panels.iter().find(|p| p.panel.contains(ndc))?;
        Some(p.panel.from_ndc(ndc)[0])
    })
    .flatten()
}

pub fn install() {
    let canvas = dom::by_id("gl");
    dom::on(&canvas, "wheel", |e: web_sys::WheelEvent| {
        let Some(t) = time_at(&e) else { return };
        e.prevent_default();
        let factor = if e.delta_y() > 0.0 { 1.25 } else { 0.8 };
        with(|a| {
            let Some(p) = a.scene.playback.as_ref() else {
                return;
            };
            let d = p.timeline.duration_s;
            let now = a.plots.time.unwrap_or(Range { lo: 0.0, hi: d });
            a.plots.time = Some(zoom(now, t, factor, d));
            a.plots.laid_out = (0, 0);
        });
    });
    dom::on(&canvas, "dblclick", |_: web_sys::MouseEvent| {
        with(|a| {
            if a.route.view() == "plots" {
                a.plots.time = None;
                a.plots.laid_out = (0, 0);
            }
        });
    });
    dom::on(&canvas, "click", |e: web_sys::MouseEvent| {
        if let Some(t) = time_at(&e) {
            with(|a| {
                if let Some(tl) = a.scene.timeline_mut() {
                    tl.playing = false;
                    tl.seek(t);
                }
            });
        }
    });
}
