//! Trajectory plots of the trial shown in the 3D view (or one named in the URL):
//! q and q̇ of every joint, planned against executed, limits and release marked.

use super::gpu::{Draw, Layer};
use super::{dom, http, identity, with};
use crate::api::Trial;
use crate::trajectory_plot::{build, Limits, Panel, PlotStyle};

#[derive(Default)]
pub struct PlotsView {
    layer: Layer,
    panels: Vec<Panel>,
    trial: Option<i64>,
}

impl PlotsView {
    pub fn draws(&self, vp: [f32; 4]) -> Vec<Draw<'_>> {
        vec![Draw {
            layer: &self.layer,
            clip_from_world: identity(),
            viewport: vp,
            point_px: 0.0,
        }]
    }
}

fn labels(panels: &[Panel]) -> String {
    let mut html = String::new();
    for p in panels {
        let [x0, _, _, y1] = p.rect_ndc;
        let (left, top) = ((x0 + 1.0) * 50.0, (1.0 - y1) * 50.0);
        let what = if p.velocity { "q̇ [rad/s]" } else { "q [rad]" };
        html.push_str(&format!(
            "<div class=\"plot-label\" style=\"left:{left:.2}%;top:{top:.2}%\">joint {} {what} · {:.2} … {:.2} · 0 … {:.2} s</div>",
            p.joint + 1,
            p.axes.y.lo,
            p.axes.y.hi,
            p.axes.x.hi
        ));
    }
    html
}

/// Plots the motion currently loaded in the 3D view.
fn plot_current() {
    let done = with(|a| {
        let p = a.scene.playback.as_ref()?;
        let (lower, upper) = a.robot.position_limits();
        let limits = Limits {
            lower,
            upper,
            velocity: a.robot.velocity_limits(),
        };
        let (panels, mesh) = build(
            &p.planned,
            p.executed.as_ref(),
            &limits,
            &PlotStyle::default(),
        );
        a.plots.layer = Layer::new(&a.gpu, &mesh, &[]);
        a.plots.trial = p.trial_id;
        let html = labels(&panels);
        a.plots.panels = panels;
        Some((html, p.trial_id, p.executed.is_some()))
    })
    .flatten();
    match done {
        Some((html, id, executed)) => {
            dom::set_html("plot-labels", &html);
            let what = id
                .map(|i| format!("trial {i}"))
                .unwrap_or_else(|| "dataset throw".into());
            let lines = if executed {
                "planned (blue) vs executed (orange)"
            } else {
                "planned (blue)"
            };
            dom::set_text(
                "plot-title",
                &format!("{what}: {lines}; red: joint limits; green: release step"),
            );
        }
        None => dom::set_text("plot-title", "no trial loaded: throw or open a trial first"),
    }
}

pub fn open(trial: Option<i64>) {
    let Some(id) = trial else {
        return plot_current();
    };
    wasm_bindgen_futures::spawn_local(async move {
        match http::get::<Trial>(&format!("/api/trials/{id}")).await {
            Ok(t) => {
                super::scene_view::show_trial(&t);
                plot_current();
            }
            Err(e) => dom::status(&format!("trial {id}: {e}"), true),
        }
    });
}
