//! The latent view: a model's latent codes of a dataset (projected to 2-D by the
//! server) as one texture-fed point cloud with axes, coloured by a chosen attribute
//! (target distance, L, dataset order, dataset against trials); the flow's collected
//! trials on the same axes (green hit, red miss); flow samples for a chosen target overlaid and
//! filled by their predicted landing distance; hover naming the throw and click
//! selecting it (the 3D view plays it, the plots draw it, the point stays marked).

use super::gpu::{Draw, Gpu, Layer};
use super::{dom, http, with};
use crate::api::{Latents, ModelList, Samples};
use crate::chart::{inset, x_title, Label, Panel, TickStyle};
use crate::colormap;
use crate::latent::PointIndex;
use crate::mesh::{Mesh, Vertex};
use crate::plot::Range;
use crate::route::{encode, Route, Selection, View};
use crate::scatter::{pack, rgba, yes_no_table, Scale};

const SAMPLE: [f32; 4] = [1.0, 0.2, 0.3, 1.0];
const DATASET_GREY: [u8; 4] = [110, 116, 128, 255];
const HIT: [u8; 4] = [80, 230, 110, 255];
const MISS: [u8; 4] = [240, 80, 80, 255];

fn trials_legend(t: &Option<Latents>) -> String {
    match t {
        Some(t) => format!(
            "the flow's {} collected trials of {}: <span style=\"color:#50e66e\">■</span> hit, <span style=\"color:#f05050\">■</span> miss",
            t.count,
            crate::markdown::escape(t.trials.as_deref().unwrap_or(""))
        ),
        None => "no flow trials (train a flow to see them)".into(),
    }
}
const OUTLINE: [f32; 4] = [1.0, 1.0, 1.0, 1.0];
/// Margins of the scatter's panel, pixels: left, right, top, bottom.
const MARGINS: [f64; 4] = [52.0, 14.0, 12.0, 30.0];
/// Point size, pixels, for a cloud of `n` points: small clouds get big points.
fn point_px(n: usize) -> f32 {
    match n {
        0..=2_000 => 6.0,
        2_001..=20_000 => 4.0,
        _ => 3.0,
    }
}

/// What colours the points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ColourBy {
    #[default]
    TargetDistance,
    /// L, the control steps up to release.
    Steps,
    /// Position in the dataset (planning order).
    Index,
    /// The dataset grey, so the flow's trials (always coloured by success) stand out.
    Source,
}

#[derive(Default)]
pub struct LatentView {
    model: Option<String>,
    data: Option<Latents>,
    index: Option<PointIndex>,
    colour_by: ColourBy,
    cloud: Layer,
    /// Each point's colour value and the colour table of the cloud as uploaded.
    colours: (Vec<f64>, Vec<[u8; 4]>),
    /// The flow's collected trials on the same axes: codes and the cloud (green hit,
    /// red miss).
    trials: Option<Latents>,
    trial_cloud: Layer,
    /// Flow samples: a white outline and the fill coloured by predicted landing.
    sample_outline: Layer,
    samples: Layer,
    /// The colour ramp's range of the target distances (samples share it).
    r_range: Option<Range>,
    highlight: super::marker::Marker,
    /// The frame and grid for the canvas size in `laid_out`.
    decor: Layer,
    laid_out: (u32, u32),
    panel: Option<Panel>,
    /// The data window shown after zooming or panning (None: every point).
    zoom: Option<crate::plot::Axes>,
    /// A drag in progress: last cursor position (CSS px) and the distance moved.
    drag: Option<(f64, f64, f64)>,
}

impl LatentView {
    pub fn draws<'a>(
        &'a mut self,
        gpu: &Gpu,
        vp: [f32; 4],
        labels_id: Option<&str>,
    ) -> Vec<Draw<'a>> {
        let Some(idx) = &self.index else {
            return Vec::new();
        };
        let size = (vp[2] as u32, vp[3] as u32);
        if self.laid_out != size || self.panel.is_none() {
            let panel = Panel {
                axes: self.zoom.unwrap_or(idx.axes),
                rect_ndc: inset(vp[2] as f64, vp[3] as f64, MARGINS),
            };
            let mut m = Mesh::default();
            let mut labels = panel.decorate(&mut m, &TickStyle::default());
            labels.push(x_title("latent PC 1", vp[3] as f64));
            labels.push(panel.title("latent PC 2"));
            self.decor = Layer::new(gpu, &m, &[]);
            self.panel = Some(panel);
            self.laid_out = size;
            if let Some(id) = labels_id {
                dom::set_html(id, &labels.iter().map(Label::html).collect::<String>());
            }
        }
        // The points are drawn in the panel's own viewport, so that a zoomed view
        // clips them at the frame.
        let panel = self.panel.as_ref().expect("laid out");
        let [x0, y0, x1, y1] = panel.rect_ndc;
        let inner_vp = [
            vp[0] + ((x0 + 1.0) / 2.0) as f32 * vp[2],
            vp[1] + ((1.0 - y1) / 2.0) as f32 * vp[3],
            ((x1 - x0) / 2.0) as f32 * vp[2],
            ((y1 - y0) / 2.0) as f32 * vp[3],
        ];
        let m = Panel {
            axes: panel.axes,
            rect_ndc: [-1.0, -1.0, 1.0, 1.0],
        }
        .clip_from_data();
        let d = |layer, px| Draw {
            layer,
            clip_from_world: m,
            viewport: inner_vp,
            point_px: px,
        };
        let identity = super::identity();
        let px = point_px(idx.x.len());
        let mut draws = vec![
            Draw {
                layer: &self.decor,
                clip_from_world: identity,
                viewport: vp,
                point_px: 0.0,
            },
            d(&self.cloud, px),
            d(&self.trial_cloud, px + 2.0),
            d(&self.sample_outline, 9.0),
            d(&self.samples, 6.0),
        ];
        draws.extend(self.highlight.draws(m, inner_vp, px.max(5.0)));
        draws
    }

    fn upload(&mut self, gpu: &Gpu) {
        let Some(data) = &self.data else { return };
        let n = data.x.len().min(data.y.len());
        let (values, scale): (Vec<f64>, Scale) = match self.colour_by {
            ColourBy::TargetDistance => {
                let r = self.r_range.unwrap_or(Range { lo: 0.0, hi: 1.0 });
                (data.r.clone(), Scale::Ramp { lo: r.lo, hi: r.hi })
            }
            ColourBy::Steps => {
                let r = Range::of(data.steps.iter().copied()).unwrap_or(Range { lo: 0.0, hi: 1.0 });
                (data.steps.clone(), Scale::Ramp { lo: r.lo, hi: r.hi })
            }
            ColourBy::Index | ColourBy::Source => (
                (0..n).map(|i| i as f64).collect(),
                Scale::Ramp {
                    lo: 0.0,
                    hi: n.saturating_sub(1) as f64,
                },
            ),
        };
        let units: Vec<f64> = (0..n)
            .map(|i| scale.unit(values.get(i).copied().unwrap_or(f64::NAN)))
            .collect();
        let packed = pack(n, |i| ([data.x[i], data.y[i]], units[i], 1.0));
        let table = if self.colour_by == ColourBy::Source {
            vec![DATASET_GREY; crate::scatter::LUT_SIZE]
        } else {
            scale.table()
        };
        self.cloud = Layer::cloud(gpu, &packed, &table);
        let legend = match (self.colour_by, scale) {
            (ColourBy::TargetDistance, Scale::Ramp { lo, hi }) => {
                format!("target distance {}", ramp_legend(lo, hi, " m"))
            }
            (ColourBy::Steps, Scale::Ramp { lo, hi }) => {
                format!("L (steps to release) {}", ramp_legend(lo, hi, ""))
            }
            (ColourBy::Index, Scale::Ramp { lo, hi }) => {
                format!("throw index {}", ramp_legend(lo, hi, ""))
            }
            (ColourBy::Source, _) => {
                format!("dataset throws grey, {}", trials_legend(&self.trials))
            }
            _ => String::new(),
        };
        dom::set_html("latent-legend", &legend);
        self.colours = (units, table);
    }

    fn set(&mut self, gpu: &Gpu, data: Latents) {
        self.index = Some(PointIndex::new(data.x.clone(), data.y.clone()));
        self.samples = Layer::default();
        self.sample_outline = Layer::default();
        self.trial_cloud = Layer::default();
        self.trials = None;
        self.r_range = Range::of(data.r.iter().copied());
        self.panel = None;
        self.zoom = None;
        let text = format!("{} points", data.count);
        self.data = Some(data);
        self.upload(gpu);
        dom::set_text("latent-count", &text);
    }

    /// Shows a flow's collected trials over the codes.
    fn set_trials(&mut self, gpu: &Gpu, t: Option<Latents>) {
        self.trial_cloud = match &t {
            Some(t) => {
                let n = t.x.len().min(t.y.len());
                let packed = pack(n, |i| {
                    let hit = t.success.get(i).copied().unwrap_or(false);
                    (
                        [t.x[i], t.y[i]],
                        Scale::Categories.unit(f64::from(u8::from(hit))),
                        1.0,
                    )
                });
                Layer::cloud(gpu, &packed, &yes_no_table(MISS, HIT))
            }
            None => Layer::default(),
        };
        self.trials = t;
        dom::set_html("latent-trials", &trials_legend(&self.trials));
    }

    /// The colour point `i` has in the cloud.
    fn colour_of(&self, i: usize) -> [f32; 4] {
        let (units, table) = &self.colours;
        rgba(table, units.get(i).copied().unwrap_or(0.0))
    }

    /// The point of the selected throw, marked if it belongs to the shown dataset.
    fn rehighlight(&mut self, gpu: &Gpu, selection: &Selection) {
        self.highlight = Default::default();
        let (Some(d), Selection::Throw { dataset, index }) = (&self.data, selection) else {
            return;
        };
        if *dataset != d.dataset {
            return;
        }
        if let Some(i) = d.index.iter().position(|k| k == index) {
            let pos = [d.x[i] as f32, d.y[i] as f32];
            self.highlight = super::marker::Marker::at(gpu, pos, self.colour_of(i));
        }
    }

    /// Synthetic codes for frame-time measurement: `n` points on a noisy spiral.
    pub fn load_synthetic(&mut self, gpu: &Gpu, n: usize) {
        let mut d = Latents {
            model: "synthetic".into(),
            dataset: "synthetic".into(),
            count: n,
            ..Default::default()
        };
        let mut s: u64 = 0x9E3779B97F4A7C15;
        let mut rnd = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        for i in 0..n {
            let t = i as f64 / n as f64 * 12.0;
            d.x.push(t.cos() * t + rnd() - 0.5);
            d.y.push(t.sin() * t + rnd() - 0.5);
            d.r.push(1.0 + 1.5 * t / 12.0);
            d.index.push(i as i64);
        }
        self.set(gpu, d);
    }
}

fn ramp_legend(lo: f64, hi: f64, unit: &str) -> String {
    format!(
        "<span style=\"color:{}\">■</span> {lo:.2}{unit} … <span style=\"color:{}\">■</span> {hi:.2}{unit}",
        colormap::css(colormap::ramp(0.0)),
        colormap::css(colormap::ramp(1.0)),
    )
}

/// Follows the page's selection.
pub fn highlight() {
    with(|a| {
        let sel = a.route.selection.clone();
        let gpu = &a.gpu;
        a.latent.rehighlight(gpu, &sel);
    });
}

/// Opens the view for `model` (or the newest model) and loads its latents.
pub fn open(model: Option<String>) {
    wasm_bindgen_futures::spawn_local(async move {
        let list = match http::get::<ModelList>("/api/models").await {
            Ok(l) => l,
            Err(e) => return dom::status(&format!("models: {e}"), true),
        };
        let opts: Vec<(String, String)> = list
            .models
            .iter()
            .map(|m| {
                (
                    m.name.clone(),
                    format!("{} ({}, {})", m.name, m.dataset, m.status),
                )
            })
            .collect();
        dom::set_options("latent-model", &opts);
        let Some(name) = model.or_else(|| list.models.first().map(|m| m.name.clone())) else {
            dom::set_text(
                "latent-count",
                "no trained model yet: start train-ae in Jobs",
            );
            return;
        };
        dom::select("latent-model").set_value(&name);
        let flow_trials = list
            .models
            .iter()
            .find(|m| m.name == name)
            .and_then(|m| m.flow.as_ref().map(|f| f.trials.clone()));
        if with(|a| a.latent.model.as_deref() == Some(name.as_str()) && a.latent.data.is_some())
            .unwrap_or(false)
        {
            highlight();
            let shown = with(|a| a.latent.trials.as_ref().and_then(|t| t.trials.clone())).flatten();
            if shown != flow_trials {
                load_trials(&name, flow_trials).await;
            }
            return;
        }
        dom::set_text("latent-count", "loading...");
        match http::get::<Latents>(&format!("/api/models/{}/latents", encode(&name))).await {
            Ok(d) => {
                with(|a| {
                    a.latent.model = Some(name.clone());
                    let gpu = &a.gpu;
                    a.latent.set(gpu, d);
                });
                highlight();
                load_trials(&name, flow_trials).await;
            }
            Err(e) => {
                dom::set_text("latent-count", &format!("no latents: {e}"));
                dom::status(&format!("latents of {name}: {e}"), true);
            }
        }
    });
}

/// Loads the codes of the flow's trial set `set` (none: clears them).
async fn load_trials(model: &str, set: Option<String>) {
    let trials = match set {
        Some(set) => {
            let url = format!(
                "/api/models/{}/latents?trials={}",
                encode(model),
                encode(&set)
            );
            match http::get::<Latents>(&url).await {
                Ok(t) => Some(t),
                Err(e) => {
                    dom::status(&format!("trials of {set}: {e}"), true);
                    None
                }
            }
        }
        None => None,
    };
    with(|a| {
        let gpu = &a.gpu;
        a.latent.set_trials(gpu, trials);
    });
}

fn load_samples() {
    let Some(Some(model)) = with(|a| a.latent.model.clone()) else {
        return;
    };
    let r = dom::number("sample-r", 1.8);
    wasm_bindgen_futures::spawn_local(async move {
        let url = format!("/api/models/{}/samples?r={r}&n=64&seed=0", encode(&model));
        match http::get::<Samples>(&url).await {
            Ok(s) => {
                let text = with(|a| {
                    let radius = a.scene_config.success_radius_m();
                    let v = &mut a.latent;
                    let rr = v.r_range.unwrap_or(Range {
                        lo: r - 0.5,
                        hi: r + 0.5,
                    });
                    let (mut fill, mut outline) = (Vec::new(), Vec::new());
                    for (i, (x, y)) in s.x.iter().zip(&s.y).enumerate() {
                        let pos = [*x as f32, *y as f32, 0.0];
                        let color = match s.predicted_r.get(i).copied().flatten() {
                            Some(p) => {
                                let c = colormap::ramp_in(p, rr.lo, rr.hi);
                                [c[0], c[1], c[2], 1.0]
                            }
                            None => SAMPLE,
                        };
                        fill.push(Vertex { pos, color });
                        outline.push(Vertex {
                            pos,
                            color: OUTLINE,
                        });
                    }
                    v.samples = Layer::new(&a.gpu, &Mesh::default(), &fill);
                    v.sample_outline = Layer::new(&a.gpu, &Mesh::default(), &outline);
                    samples_text(&s, radius)
                });
                dom::set_text("sample-text", &text.unwrap_or_default());
            }
            Err(e) => dom::set_text("sample-text", &format!("no samples: {e}")),
        }
    });
}

/// Words for a sample set: how many, and where the landing model puts them.
fn samples_text(s: &Samples, radius_m: f64) -> String {
    let p: Vec<f64> = s.predicted_r.iter().flatten().copied().collect();
    let head = format!("{} samples for r = {:.2} m (white rings)", s.count, s.r);
    if p.is_empty() {
        return format!("{head}; no landing model to predict their landings");
    }
    let mean = p.iter().sum::<f64>() / p.len() as f64;
    let sd = (p.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / p.len() as f64).sqrt();
    let near = p.iter().filter(|v| (*v - s.r).abs() <= radius_m).count();
    format!(
        "{head}, filled by predicted landing distance: {mean:.2} ± {sd:.2} m; {near} of {} within {:.0} cm of the target distance",
        p.len(),
        radius_m * 100.0
    )
}

/// The shown panel, when the latent view is on screen (not in bench mode).
fn live_panel(a: &super::App) -> Option<Panel> {
    (a.route.view() == "latent" && !a.bench)
        .then_some(a.latent.panel)
        .flatten()
}

/// The data point under the cursor, when it is over the latent view's panel.
fn data_at(e: &web_sys::MouseEvent) -> Option<[f64; 2]> {
    let ndc = dom::canvas_ndc(e);
    with(|a| {
        let panel = live_panel(a)?;
        panel.contains(ndc).then(|| panel.from_ndc(ndc))
    })
    .flatten()
}

/// The dataset throw under the cursor (within 6 px), as (dataset, index, r).
fn hovered(e: &web_sys::MouseEvent) -> Option<(String, i64, f64)> {
    let p = data_at(e)?;
    let (w, h) = dom::canvas_size();
    with(|a| {
        let (ux, uy) = live_panel(a)?.units_per_px(w, h);
        let (idx, d) = (a.latent.index.as_ref()?, a.latent.data.as_ref()?);
        let i = idx.nearest(p[0], p[1], 6.0 * uy, uy / ux)?;
        Some((
            d.dataset.clone(),
            d.index.get(i).copied().unwrap_or(i as i64),
            d.r.get(i).copied().unwrap_or(f64::NAN),
        ))
    })
    .flatten()
}

/// Canvas (CSS pixel) position of dataset throw `index` in the latent view, for tests
/// that click a point.
pub fn point_on_screen(index: i64) -> Option<[f64; 2]> {
    let n = with(|a| {
        let (d, panel) = (a.latent.data.as_ref()?, a.latent.panel.as_ref()?);
        let i = d.index.iter().position(|k| *k == index)?;
        Some(panel.to_ndc(d.x[i], d.y[i]))
    })
    .flatten()?;
    Some(dom::client_of_ndc(n))
}

pub fn install() {
    let canvas = dom::by_id("gl");
    dom::on(&canvas, "mousemove", |e: web_sys::MouseEvent| {
        if let Some((ds, i, r)) = hovered(&e) {
            dom::set_text(
                "latent-hover",
                &format!("throw {i} of {ds}: r = {r:.3} m (click to select)"),
            );
        }
    });
    dom::on(&canvas, "wheel", |e: web_sys::WheelEvent| {
        let Some(at) = data_at(&e) else { return };
        e.prevent_default();
        let factor = if e.delta_y() > 0.0 { 1.25 } else { 0.8 };
        with(|a| {
            let v = &mut a.latent;
            if let Some(idx) = &v.index {
                v.zoom = Some(v.zoom.unwrap_or(idx.axes).zoomed(at, factor));
                v.panel = None;
            }
        });
    });
    dom::on(&canvas, "dblclick", |_: web_sys::MouseEvent| {
        with(|a| {
            if a.route.view() == "latent" {
                a.latent.zoom = None;
                a.latent.panel = None;
            }
        });
    });
    dom::on(&canvas, "mousedown", |e: web_sys::MouseEvent| {
        if e.button() == 0 && data_at(&e).is_some() {
            let (x, y) = (e.client_x() as f64, e.client_y() as f64);
            with(|a| a.latent.drag = Some((x, y, 0.0)));
        }
    });
    dom::on(&dom::window(), "mousemove", |e: web_sys::MouseEvent| {
        let (w, h) = dom::canvas_size();
        with(|a| {
            let v = &mut a.latent;
            let (Some((x, y, moved)), Some(panel)) = (v.drag, v.panel) else {
                return;
            };
            let (nx, ny) = (e.client_x() as f64, e.client_y() as f64);
            let (units_x, units_y) = panel.units_per_px(w, h);
            let moved = moved + (nx - x).abs() + (ny - y).abs();
            v.drag = Some((nx, ny, moved));
            if moved >= 4.0 {
                v.zoom = Some(panel.axes.shifted(-(nx - x) * units_x, (ny - y) * units_y));
                v.panel = None;
            }
        });
    });
    dom::on(&dom::window(), "mouseup", |_: web_sys::MouseEvent| {
        // A drag that moved ends here; the click that follows it selects nothing.
        with(|a| {
            if a.latent.drag.is_some_and(|d| d.2 < 4.0) {
                a.latent.drag = None;
            }
        });
    });
    dom::on(&canvas, "click", |e: web_sys::MouseEvent| {
        if with(|a| a.latent.drag.take().is_some()).unwrap_or(false) {
            return;
        }
        if let Some((dataset, index, r)) = hovered(&e) {
            dom::set_html(
                "latent-selected",
                &format!(
                    "selected throw {index} of {} (r = {r:.3} m): <a href=\"{}\">3D</a> · <a href=\"{}\">plots</a>",
                    crate::markdown::escape(&dataset),
                    Route::new(View::Scene, Selection::Throw { dataset: dataset.clone(), index }).hash(),
                    Route::new(View::Plots, Selection::Throw { dataset: dataset.clone(), index }).hash(),
                ),
            );
            super::select(Selection::Throw { dataset, index });
        }
    });
    dom::on_id("latent-model", "change", |_: web_sys::Event| {
        let m = dom::value("latent-model");
        let sel = with(|a| a.route.selection.clone()).unwrap_or_default();
        super::go(&Route::new(View::Latent { model: Some(m) }, sel));
    });
    dom::on_id("latent-colour", "change", |_: web_sys::Event| {
        let by = match dom::value("latent-colour").as_str() {
            "index" => ColourBy::Index,
            "steps" => ColourBy::Steps,
            "source" => ColourBy::Source,
            _ => ColourBy::TargetDistance,
        };
        with(|a| {
            a.latent.colour_by = by;
            let gpu = &a.gpu;
            a.latent.upload(gpu);
        });
        highlight();
    });
    dom::on_id("sample-btn", "click", |_: web_sys::Event| load_samples());
}
