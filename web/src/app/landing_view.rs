//! The landing scatter: stored trials' landings relative to their targets, coloured by
//! method and backend, the success circle, a filter and the success rates per group.

use super::gpu::{Draw, Layer};
use super::{dom, http, ortho, with};
use crate::api::{TrialPage, TrialSummary as Trial};
use crate::colormap;
use crate::landing::{group_of, group_stats, offset, LandingFilter};
use crate::mesh::{Mesh, Vertex};
use crate::plot::{Axes, Range};

#[derive(Default)]
pub struct LandingView {
    trials: Vec<Trial>,
    layer: Layer,
    axes: Option<Axes>,
}

impl LandingView {
    pub fn draws(&self, vp: [f32; 4]) -> Vec<Draw<'_>> {
        let Some(axes) = self.axes else {
            return Vec::new();
        };
        let a = axes.equal_aspect(vp[2] as f64, vp[3] as f64);
        vec![Draw {
            layer: &self.layer,
            clip_from_world: ortho(&a),
            viewport: vp,
            point_px: 4.0,
        }]
    }
}

fn rebuild() {
    let filter = LandingFilter {
        method: dom::value("land-method"),
        backend: dom::value("land-backend"),
    };
    let html = with(|a| {
        let radius = a.scene_config.success_radius_m();
        let groups = group_stats(&a.landings.trials, &filter, radius);
        let mut m = Mesh::default();
        let mut pts = Vec::new();
        let mut extent: f64 = 2.0 * radius;
        for t in a.landings.trials.iter().filter(|t| filter.accepts(t)) {
            let (Some(o), Some(g)) = (offset(t), group_of(&groups, t)) else {
                continue;
            };
            let c = colormap::category(g);
            extent = extent.max(o[0].abs()).max(o[1].abs());
            pts.push(Vertex {
                pos: [o[0] as f32, o[1] as f32, 0.0],
                color: [c[0], c[1], c[2], 1.0],
            });
        }
        let e = (extent * 1.1).min(3.0);
        m.circle_z([0.0, 0.0, 0.0], radius, 64, [0.3, 0.9, 0.4, 1.0]);
        m.line([-e, 0.0, 0.0], [e, 0.0, 0.0], [0.35, 0.38, 0.44, 1.0]);
        m.line([0.0, -e, 0.0], [0.0, e, 0.0], [0.35, 0.38, 0.44, 1.0]);
        a.landings.layer = Layer::new(&a.gpu, &m, &pts);
        a.landings.axes = Some(Axes {
            x: Range { lo: -e, hi: e },
            y: Range { lo: -e, hi: e },
        });
        let mut html = String::from("<table><thead><tr><th></th><th>method</th><th>backend</th><th>trials</th><th>success</th><th>mean error</th></tr></thead><tbody>");
        for (i, g) in groups.iter().enumerate() {
            html.push_str(&format!(
                "<tr><td style=\"color:{}\">●</td><td>{}</td><td>{}</td><td>{}</td><td>{:.0}% ({})</td><td>{:.3} m</td></tr>",
                colormap::css(colormap::category(i)),
                crate::markdown::escape(&g.method),
                crate::markdown::escape(&g.backend),
                g.trials,
                100.0 * g.success_rate(),
                g.successes,
                g.mean_error_m
            ));
        }
        html.push_str("</tbody></table>");
        (html, pts.len(), e)
    });
    if let Some((html, n, e)) = html {
        dom::set_html("landing-summary", &html);
        dom::set_text("landing-count", &format!("{n} landings"));
        dom::set_text(
            "landing-scale",
            &format!("landing minus target, ±{e:.2} m; green circle: success radius"),
        );
    }
}

/// Reloads the trials (newest 2000) and redraws.
pub fn refresh() {
    wasm_bindgen_futures::spawn_local(async {
        match http::get::<TrialPage>("/api/trials?limit=500").await {
            Ok(page) => {
                with(|a| {
                    a.scene.set_history(&a.gpu, &page.trials);
                    a.landings.trials = page.trials;
                });
                rebuild();
            }
            Err(e) => dom::status(&format!("trials: {e}"), true),
        }
    });
}

pub fn install() {
    dom::on_id("land-method", "change", |_: web_sys::Event| rebuild());
    dom::on_id("land-backend", "change", |_: web_sys::Event| rebuild());
    refresh();
}
