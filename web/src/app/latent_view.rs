//! The latent view: a model's latent codes of a dataset (projected to 2-D by the
//! server) as point sprites coloured by target distance, flow samples for a chosen
//! target overlaid, hover naming the throw and click opening it in the 3D view.

use super::gpu::{Draw, Layer};
use super::{dom, http, ortho, with};
use crate::api::{Latents, ModelList, Samples};
use crate::colormap;
use crate::latent::PointIndex;
use crate::mesh::{Mesh, Vertex};
use crate::plot::{ticks, Range};
use crate::route::{encode, Route};

const SAMPLE: [f32; 4] = [1.0, 0.2, 0.3, 1.0];
const AXIS: [f32; 4] = [0.3, 0.33, 0.38, 1.0];

#[derive(Default)]
pub struct LatentView {
    model: Option<String>,
    data: Option<Latents>,
    index: Option<PointIndex>,
    points: Layer,
    samples: Layer,
    axes_layer: Layer,
    r_range: Option<Range>,
}

impl LatentView {
    pub fn draws(&self, vp: [f32; 4]) -> Vec<Draw<'_>> {
        let Some(idx) = &self.index else {
            return Vec::new();
        };
        let m = ortho(&idx.axes);
        vec![
            Draw {
                layer: &self.axes_layer,
                clip_from_world: m,
                viewport: vp,
                point_px: 0.0,
            },
            Draw {
                layer: &self.points,
                clip_from_world: m,
                viewport: vp,
                point_px: 2.0,
            },
            Draw {
                layer: &self.samples,
                clip_from_world: m,
                viewport: vp,
                point_px: 4.0,
            },
        ]
    }

    fn set(&mut self, gpu: &super::gpu::Gpu, data: Latents) {
        let idx = PointIndex::new(data.x.clone(), data.y.clone());
        let rr = Range::of(data.r.iter().copied()).unwrap_or(Range { lo: 0.0, hi: 1.0 });
        let pts: Vec<Vertex> = (0..data.x.len().min(data.y.len()))
            .map(|i| {
                let c = colormap::ramp_in(data.r.get(i).copied().unwrap_or(0.0), rr.lo, rr.hi);
                Vertex {
                    pos: [data.x[i] as f32, data.y[i] as f32, 0.0],
                    color: [c[0], c[1], c[2], 1.0],
                }
            })
            .collect();
        let mut axes = Mesh::default();
        let (ax, ay) = (idx.axes.x, idx.axes.y);
        for x in ticks(ax, 8) {
            axes.line([x, ay.lo, 0.0], [x, ay.hi, 0.0], AXIS);
        }
        for y in ticks(ay, 8) {
            axes.line([ax.lo, y, 0.0], [ax.hi, y, 0.0], AXIS);
        }
        self.points = super::gpu::Layer::new(gpu, &Mesh::default(), &pts);
        self.axes_layer = super::gpu::Layer::new(gpu, &axes, &[]);
        self.samples = Layer::default();
        self.index = Some(idx);
        self.r_range = Some(rr);
        let text = format!("{} points", data.count);
        self.data = Some(data);
        dom::set_text("latent-count", &text);
        dom::set_html(
            "latent-legend",
            &format!(
                "target distance: <span style=\"color:{}\">■</span> {:.2} m … <span style=\"color:{}\">■</span> {:.2} m",
                colormap::css(colormap::ramp(0.0)),
                rr.lo,
                colormap::css(colormap::ramp(1.0)),
                rr.hi
            ),
        );
    }

    /// Synthetic codes for frame-time measurement: `n` points on a noisy spiral.
    pub fn load_synthetic(&mut self, gpu: &super::gpu::Gpu, n: usize) {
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
        if with(|a| a.latent.model.as_deref() == Some(name.as_str()) && a.latent.data.is_some())
            .unwrap_or(false)
        {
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
            }
            Err(e) => {
                dom::set_text("latent-count", &format!("no latents: {e}"));
                dom::status(&format!("latents of {name}: {e}"), true);
            }
        }
    });
}

fn load_samples() {
    let Some(Some(model)) = with(|a| a.latent.model.clone()) else {
        return;
    };
    let r = dom::number("sample-r", 1.8);
    wasm_bindgen_futures::spawn_local(async move {
        let url = format!(
            "/api/models/{}/samples?r={r}&angle_deg=0&n=64&seed=0",
            encode(&model)
        );
        match http::get::<Samples>(&url).await {
            Ok(s) => {
                let pts: Vec<Vertex> =
                    s.x.iter()
                        .zip(&s.y)
                        .map(|(x, y)| Vertex {
                            pos: [*x as f32, *y as f32, 0.0],
                            color: SAMPLE,
                        })
                        .collect();
                with(|a| a.latent.samples = Layer::new(&a.gpu, &Mesh::default(), &pts));
                dom::set_text(
                    "sample-text",
                    &format!("{} samples for r = {r:.2} m", s.count),
                );
            }
            Err(e) => dom::set_text("sample-text", &format!("no samples: {e}")),
        }
    });
}

/// The dataset throw under the cursor, as (dataset, index, r).
fn hovered(e: &web_sys::MouseEvent) -> Option<(String, i64, f64)> {
    let c = dom::by_id("gl");
    let rect = c.get_bounding_client_rect();
    let (x, y) = (
        e.client_x() as f64 - rect.left(),
        e.client_y() as f64 - rect.top(),
    );
    let (w, h) = (rect.width(), rect.height());
    with(|a| {
        if a.route.view() != "latent" {
            return None;
        }
        let idx = a.latent.index.as_ref()?;
        let d = a.latent.data.as_ref()?;
        let p = idx.axes.data([2.0 * x / w - 1.0, 1.0 - 2.0 * y / h]);
        let units_per_px_y = (idx.axes.y.hi - idx.axes.y.lo) / h;
        let units_per_px_x = (idx.axes.x.hi - idx.axes.x.lo) / w;
        let i = idx.nearest(
            p[0],
            p[1],
            6.0 * units_per_px_y,
            units_per_px_y / units_per_px_x,
        )?;
        Some((
            d.dataset.clone(),
            d.index.get(i).copied().unwrap_or(i as i64),
            d.r.get(i).copied().unwrap_or(f64::NAN),
        ))
    })
    .flatten()
}

pub fn install() {
    let canvas = dom::by_id("gl");
    dom::on(&canvas, "mousemove", |e: web_sys::MouseEvent| {
        if let Some((ds, i, r)) = hovered(&e) {
            dom::set_text(
                "latent-hover",
                &format!("throw {i} of {ds}: r = {r:.3} m (click to open)"),
            );
        }
    });
    dom::on(&canvas, "click", |e: web_sys::MouseEvent| {
        if let Some((dataset, index, _)) = hovered(&e) {
            dom::window()
                .location()
                .set_hash(&Route::DatasetThrow { dataset, index }.hash())
                .ok();
        }
    });
    dom::on_id("latent-model", "change", |_: web_sys::Event| {
        let m = dom::value("latent-model");
        dom::window()
            .location()
            .set_hash(&Route::Latent { model: Some(m) }.hash())
            .ok();
    });
    dom::on_id("sample-btn", "click", |_: web_sys::Event| load_samples());
}
