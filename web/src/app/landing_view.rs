//! The landing scatter: stored trials' landings relative to their targets in
//! centimetres (equal scale on both axes, ticks), one texture-fed point cloud coloured
//! by method and backend or by success, the success circle, a filter, the success
//! rates per group, and click selecting a trial (the 3D view plays it, the point stays
//! highlighted).

use super::gpu::{Draw, Gpu, Layer};
use super::{dom, http, with};
use crate::api::{TrialPage, TrialSummary as Trial};
use crate::chart::{inset, x_title, Label, Panel, TickStyle};
use crate::colormap;
use crate::landing::{
    band_stats, group_of, group_stats, offset, BandStats, GroupStats, LandingFilter,
};
use crate::latent::PointIndex;
use crate::mesh::Mesh;
use crate::plot::{Axes, Range};
use crate::route::Selection;
use crate::scatter::{pack, rgba, yes_no_table, Scale};

const MARGINS: [f64; 4] = [52.0, 14.0, 12.0, 30.0];
const POINT_PX: f32 = 7.0;
const SUCCESS: [f32; 4] = [0.3, 0.9, 0.4, 1.0];
const MISS: [f32; 4] = [0.95, 0.3, 0.3, 1.0];

/// What colours the landings.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColourBy {
    Group,
    Success,
}

#[derive(Default)]
pub struct LandingView {
    trials: Vec<Trial>,
    /// Trials shown (after the filter), in cloud order, and their offsets in cm.
    shown: Vec<i64>,
    index: Option<PointIndex>,
    /// Half width of the shown square, cm.
    extent_cm: f64,
    /// The success radius, cm.
    radius_cm: f64,
    cloud: Layer,
    /// Colour of each shown landing (for the selection marker).
    colours: Vec<[f32; 4]>,
    highlight: super::marker::Marker,
    decor: Layer,
    laid_out: (u32, u32),
    panel: Option<Panel>,
}

impl LandingView {
    pub fn draws<'a>(&'a mut self, gpu: &Gpu, vp: [f32; 4]) -> Vec<Draw<'a>> {
        if self.index.is_none() {
            return Vec::new();
        }
        let size = (vp[2] as u32, vp[3] as u32);
        if self.laid_out != size || self.panel.is_none() {
            self.lay_out(gpu, vp[2] as f64, vp[3] as f64);
            self.laid_out = size;
        }
        let m = self.panel.as_ref().expect("laid out").clip_from_data();
        let mut draws = vec![
            Draw {
                layer: &self.decor,
                clip_from_world: super::identity(),
                viewport: vp,
                point_px: 0.0,
            },
            Draw {
                layer: &self.cloud,
                clip_from_world: m,
                viewport: vp,
                point_px: POINT_PX,
            },
        ];
        draws.extend(self.highlight.draws(m, vp, POINT_PX));
        draws
    }

    /// Axes (equal cm per pixel), frame, grid, success circle and labels for a canvas.
    fn lay_out(&mut self, gpu: &Gpu, w: f64, h: f64) {
        let rect = inset(w, h, MARGINS);
        let e = self.extent_cm;
        let axes = Axes {
            x: Range { lo: -e, hi: e },
            y: Range { lo: -e, hi: e },
        }
        .equal_aspect((rect[2] - rect[0]) * w / 2.0, (rect[3] - rect[1]) * h / 2.0);
        let panel = Panel {
            axes,
            rect_ndc: rect,
        };
        let mut m = Mesh::default();
        let mut labels = panel.decorate(&mut m, &TickStyle::default());
        let radius_cm = self.radius_cm;
        let circle: Vec<[f64; 3]> = (0..=64)
            .map(|k| {
                let a = k as f64 / 64.0 * std::f64::consts::TAU;
                panel.point(radius_cm * a.cos(), radius_cm * a.sin())
            })
            .collect();
        m.polyline(&circle, SUCCESS);
        m.line(
            panel.point(axes.x.lo, 0.0),
            panel.point(axes.x.hi, 0.0),
            [0.35, 0.38, 0.44, 1.0],
        );
        m.line(
            panel.point(0.0, axes.y.lo),
            panel.point(0.0, axes.y.hi),
            [0.35, 0.38, 0.44, 1.0],
        );
        labels.push(x_title("landing − target, x [cm]", h));
        labels.push(panel.title("y [cm]"));
        self.decor = Layer::new(gpu, &m, &[]);
        self.panel = Some(panel);
        dom::set_html(
            "landing-labels",
            &labels.iter().map(Label::html).collect::<String>(),
        );
    }

    /// The stored throws the filter shows, newest first.
    pub fn shown_ids(&self) -> Vec<i64> {
        self.shown.clone()
    }

    fn rehighlight(&mut self, gpu: &Gpu, selection: &Selection) {
        self.highlight = Default::default();
        let (Some(id), Some(idx)) = (selection.trial(), &self.index) else {
            return;
        };
        if let Some(i) = self.shown.iter().position(|t| *t == id) {
            let pos = [idx.x[i] as f32, idx.y[i] as f32];
            let colour = self.colours.get(i).copied().unwrap_or([1.0; 4]);
            self.highlight = super::marker::Marker::at(gpu, pos, colour);
        }
    }
}

fn summary_html(groups: &[GroupStats]) -> String {
    let mut html = String::from("<table class=\"groups\"><thead><tr><th></th><th>method</th><th>backend</th><th>n</th><th>success (95 % CI)</th><th>mean error (95 % CI)</th></tr></thead><tbody>");
    for (i, g) in groups.iter().enumerate() {
        let r = g.rate();
        let error = g.mean_error().map_or("–".into(), |e| {
            format!(
                "{:.1} cm ({:.1}-{:.1})",
                100.0 * e.value,
                100.0 * e.ci95[0],
                100.0 * e.ci95[1]
            )
        });
        html.push_str(&format!(
            "<tr><td style=\"color:{}\">●</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{error}</td></tr>",
            colormap::css(colormap::category(i)),
            crate::markdown::escape(&g.method),
            crate::markdown::escape(&g.backend),
            g.trials,
            rate_cell(&r),
        ));
    }
    html.push_str("</tbody></table>");
    html
}

/// "k/n · r% (lo-hi%)": a rate with its count and 95 % interval, for a table cell.
fn rate_cell(r: &dammp_shared::stats::Rate) -> String {
    format!(
        "{}/{} · {:.0}% ({:.0}-{:.0}%)",
        r.successes,
        r.targets,
        100.0 * r.rate,
        100.0 * r.ci95[0],
        100.0 * r.ci95[1]
    )
}

/// Success by target distance: one row per half-metre band and method.
fn bands_html(bands: &[BandStats]) -> String {
    if bands.is_empty() {
        return String::new();
    }
    let mut html = String::from("<table class=\"groups\" id=\"landing-bands\"><thead><tr><th>target distance</th><th>method</th><th>success (95 % CI)</th></tr></thead><tbody>");
    for b in bands {
        html.push_str(&format!(
            "<tr><td>{:.1}-{:.1} m</td><td>{}</td><td>{}</td></tr>",
            b.band_m.0,
            b.band_m.1,
            crate::markdown::escape(&b.method),
            rate_cell(&b.rate),
        ));
    }
    html.push_str("</tbody></table>");
    html
}

fn rebuild() {
    let filter = LandingFilter {
        method: dom::value("land-method"),
        backend: dom::value("land-backend"),
    };
    let by = match dom::value("land-colour").as_str() {
        "success" => ColourBy::Success,
        _ => ColourBy::Group,
    };
    let out = with(|a| {
        let radius = a.scene_config.success_radius_m();
        let groups = group_stats(&a.landings.trials, &filter, radius);
        let bands = band_stats(&a.landings.trials, &filter, radius);
        let (mut xs, mut ys, mut values, mut ids) = (vec![], vec![], vec![], vec![]);
        let mut extent: f64 = 2.0 * radius;
        for t in a.landings.trials.iter().filter(|t| filter.accepts(t)) {
            let (Some(o), Some(g)) = (offset(t), group_of(&groups, t)) else {
                continue;
            };
            extent = extent.max(o[0].abs()).max(o[1].abs());
            xs.push(o[0] * 100.0);
            ys.push(o[1] * 100.0);
            let ok = o[0].hypot(o[1]) <= radius;
            values.push(match by {
                ColourBy::Group => g as f64,
                ColourBy::Success => f64::from(u8::from(ok)),
            });
            ids.push(t.id);
        }
        let table: Vec<[u8; 4]> = match by {
            ColourBy::Group => Scale::Categories.table(),
            ColourBy::Success => {
                let byte = |c: [f32; 4]| c.map(|v| (v * 255.0).round() as u8);
                yes_no_table(byte(MISS), byte(SUCCESS))
            }
        };
        let scale = Scale::Categories;
        let packed = pack(ids.len(), |i| ([xs[i], ys[i]], scale.unit(values[i]), 1.0));
        let colours: Vec<[f32; 4]> = values
            .iter()
            .map(|v| rgba(&table, scale.unit(*v)))
            .collect();
        let view = &mut a.landings;
        view.cloud = Layer::cloud(&a.gpu, &packed, &table);
        view.extent_cm = (extent * 1.1).min(3.0) * 100.0;
        view.radius_cm = radius * 100.0;
        view.index = Some(PointIndex::new(xs, ys));
        view.shown = ids;
        view.colours = colours;
        view.panel = None;
        let sel = a.route.selection.clone();
        view.rehighlight(&a.gpu, &sel);
        (
            summary_html(&groups) + &bands_html(&bands),
            view.shown.len(),
        )
    });
    if let Some((html, n)) = out {
        dom::set_html("landing-summary", &html);
        dom::set_text("landing-count", &format!("{n} landings"));
        let legend = if by == ColourBy::Success {
            "green: success, red: miss; circle: success radius"
        } else {
            "colour: method and backend (table); circle: success radius"
        };
        dom::set_text("landing-scale", legend);
    }
}

/// Follows the page's selection.
pub fn highlight() {
    with(|a| {
        let sel = a.route.selection.clone();
        a.landings.rehighlight(&a.gpu, &sel);
    });
}

/// Most trials the scatter shows (newest first), fetched in pages of the API's limit.
const MAX_TRIALS: usize = 2000;
const PAGE: usize = 500;

/// Reloads the trials (the newest `MAX_TRIALS`) and redraws.
pub fn refresh() {
    wasm_bindgen_futures::spawn_local(async {
        let mut trials = Vec::new();
        loop {
            let url = format!("/api/trials?limit={PAGE}&offset={}", trials.len());
            match http::get::<TrialPage>(&url).await {
                Ok(page) => {
                    let got = page.trials.len();
                    trials.extend(page.trials);
                    if got < PAGE || trials.len() >= page.total || trials.len() >= MAX_TRIALS {
                        break;
                    }
                }
                Err(e) => return dom::status(&format!("trials: {e}"), true),
            }
        }
        with(|a| {
            a.scene.set_history(&a.gpu, &trials);
            a.landings.trials = trials;
        });
        rebuild();
    });
}

/// The trial whose landing is under the cursor (within 8 px).
fn hovered(e: &web_sys::MouseEvent) -> Option<i64> {
    let ndc = dom::canvas_ndc(e);
    let (w, h) = dom::canvas_size();
    with(|a| {
        if a.route.view() != "landings" {
            return None;
        }
        let v = &a.landings;
        let (idx, panel) = (v.index.as_ref()?, v.panel.as_ref()?);
        if !panel.contains(ndc) {
            return None;
        }
        let p = panel.from_ndc(ndc);
        // Equal scale: a centimetre spans the same pixels on both axes.
        let (_, cm_per_px) = panel.units_per_px(w, h);
        let i = idx.nearest(p[0], p[1], 8.0 * cm_per_px, 1.0)?;
        v.shown.get(i).copied()
    })
    .flatten()
}

/// Canvas (CSS pixel) position of trial `id`'s landing.
pub fn point_on_screen(id: i64) -> Option<[f64; 2]> {
    let n = with(|a| {
        let v = &a.landings;
        let (idx, panel) = (v.index.as_ref()?, v.panel.as_ref()?);
        let i = v.shown.iter().position(|t| *t == id)?;
        Some(panel.to_ndc(idx.x[i], idx.y[i]))
    })
    .flatten()?;
    Some(dom::client_of_ndc(n))
}

fn describe(id: i64) -> String {
    with(|a| {
        a.landings.trials.iter().find(|t| t.id == id).map(|t| {
            format!(
                "trial {} · {} on {} · r = {:.2} m · error {:.1} cm · {}",
                t.id,
                t.method,
                t.backend,
                t.r,
                t.error_m * 100.0,
                if t.success { "success" } else { "miss" }
            )
        })
    })
    .flatten()
    .unwrap_or_default()
}

pub fn install() {
    for id in ["land-method", "land-backend", "land-colour"] {
        dom::on_id(id, "change", |_: web_sys::Event| rebuild());
    }
    let canvas = dom::by_id("gl");
    dom::on(&canvas, "mousemove", |e: web_sys::MouseEvent| {
        if let Some(id) = hovered(&e) {
            dom::set_text(
                "landing-hover",
                &format!("{} (click to select)", describe(id)),
            );
        }
    });
    dom::on(&canvas, "click", |e: web_sys::MouseEvent| {
        if let Some(id) = hovered(&e) {
            dom::set_html(
                "landing-selected",
                &format!(
                    "selected {}: <a href=\"#/trial/{id}\">3D</a> · <a href=\"#/plots?trial={id}\">plots</a>",
                    crate::markdown::escape(&describe(id))
                ),
            );
            super::select(Selection::Trial(id));
        }
    });
    refresh();
}
