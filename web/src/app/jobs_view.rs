//! Jobs: start plan / train-ae / collect / train-fm / pipeline with their parameters,
//! follow each running job over its event stream (progress bar, status, errors in
//! words), cancel or resume it, and draw the selected job's loss curves.

use std::collections::BTreeMap;

use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

use super::gpu::{Draw, Gpu, Layer};
use super::{dom, http, identity, with};
use crate::api::{Job, JobList};
use crate::markdown::escape;
use crate::mesh::Mesh;
use crate::plot::{Axes, Range};

#[derive(Default)]
pub struct JobsView {
    jobs: BTreeMap<i64, Job>,
    selected: Option<i64>,
    /// Jobs whose event stream is open.
    streaming: Vec<i64>,
}

/// Default parameters of each job kind (the API's documented keys).
pub fn default_params(kind: &str) -> &'static str {
    match kind {
        "plan" => r#"{"dataset": "default", "n": 20, "seed": 0, "r_min": 1.0, "r_max": 2.5}"#,
        "train-ae" => r#"{"dataset": "default", "model": "default", "preset": "quick"}"#,
        "collect" => {
            r#"{"trials": "default", "backend": "sim", "drag": "on", "n": 20, "r_min": 1.0, "r_max": 2.5, "seed": 0}"#
        }
        "train-fm" => r#"{"model": "default", "trials": "default", "preset": "quick"}"#,
        _ => r#"{"preset": "quick"}"#,
    }
}

impl JobsView {
    /// Loss curves of the selected job, log10 of the loss over epochs, in NDC.
    pub fn draws<'a>(
        &'a self,
        gpu: &Gpu,
        vp: [f32; 4],
        owned: &mut Vec<(Layer, [f32; 16], [f32; 4], f32)>,
    ) -> Vec<Draw<'a>> {
        let Some(job) = self.selected.and_then(|id| self.jobs.get(&id)) else {
            return Vec::new();
        };
        let losses = crate::api::losses(job);
        if losses.is_empty() {
            return Vec::new();
        }
        let lg = |v: f64| v.max(1e-12).log10();
        let xs = Range::of(losses.iter().map(|l| l.epoch)).unwrap_or(Range { lo: 0.0, hi: 1.0 });
        let ys = Range::of(
            losses
                .iter()
                .flat_map(|l| [Some(lg(l.train_loss)), l.val_loss.map(lg)])
                .flatten(),
        )
        .unwrap_or(Range { lo: 0.0, hi: 1.0 });
        let axes = Axes {
            x: xs.padded(0.03),
            y: ys.padded(0.08),
        };
        let mut m = Mesh::default();
        let pt = |x: f64, y: f64| {
            let n = axes.ndc(x, y);
            [n[0] * 0.95, n[1] * 0.9, 0.0]
        };
        let train: Vec<[f64; 3]> = losses
            .iter()
            .map(|l| pt(l.epoch, lg(l.train_loss)))
            .collect();
        let val: Vec<[f64; 3]> = losses
            .iter()
            .filter_map(|l| l.val_loss.map(|v| pt(l.epoch, lg(v))))
            .collect();
        m.polyline(
            &[
                [-0.95, -0.9, 0.0],
                [0.95, -0.9, 0.0],
                [0.95, 0.9, 0.0],
                [-0.95, 0.9, 0.0],
                [-0.95, -0.9, 0.0],
            ],
            [0.4, 0.42, 0.5, 1.0],
        );
        m.polyline(&train, [0.35, 0.65, 1.0, 1.0]);
        m.polyline(&val, [1.0, 0.55, 0.2, 1.0]);
        owned.push((Layer::new(gpu, &m, &[]), identity(), vp, 0.0));
        Vec::new()
    }
}

fn row_html(j: &Job) -> String {
    let progress = crate::api::progress(j);
    let pct = (progress.fraction.clamp(0.0, 1.0) * 100.0).round();
    let msg = progress
        .message
        .clone()
        .or(progress.stage.clone())
        .unwrap_or_default();
    let err = j
        .error
        .as_ref()
        .map(|e| format!("<div class=\"error\">{}</div>", escape(e)))
        .unwrap_or_default();
    let action = if j.status.is_final() {
        if matches!(j.status.as_str(), "interrupted" | "cancelled" | "failed") {
            format!("<button data-resume=\"{}\">resume</button>", j.id)
        } else {
            String::new()
        }
    } else {
        format!("<button data-cancel=\"{}\">cancel</button>", j.id)
    };
    format!(
        "<div class=\"job {status}\" data-job=\"{id}\" id=\"job-{id}\"><b>#{id} {kind}</b> <span class=\"job-status\">{status}</span> {action}\
         <div class=\"bar\"><div style=\"width:{pct}%\"></div></div><small>{pct}% · {done}/{total} {msg}</small>{err}</div>",
        id = j.id,
        kind = escape(&j.kind),
        status = escape(j.status.as_str()),
        done = progress.done,
        total = progress.total,
        msg = escape(&msg),
    )
}

fn render_list() {
    let html =
        with(|a| a.jobs.jobs.values().rev().map(row_html).collect::<String>()).unwrap_or_default();
    dom::set_html(
        "job-list",
        if html.is_empty() {
            "<p>no jobs yet</p>"
        } else {
            &html
        },
    );
    let sel = with(|a| {
        a.jobs.selected.and_then(|id| {
            a.jobs
                .jobs
                .get(&id)
                .map(|j| (id, crate::api::losses(j).len()))
        })
    })
    .flatten();
    dom::set_text(
        "job-selected",
        &match sel {
            Some((id, n)) => {
                format!("job #{id}: {n} epochs (log10 loss; blue train, orange validation)")
            }
            None => "select a job to see its loss curves".into(),
        },
    );
}

fn update(job: Job) {
    let id = job.id;
    let finished = job.status.is_final();
    with(|a| {
        a.jobs.jobs.insert(id, job);
        if a.jobs.selected.is_none() {
            a.jobs.selected = Some(id);
        }
    });
    render_list();
    if finished {
        super::landing_view::refresh();
    }
}

/// Follows a job's server-sent events until its final status.
fn stream(id: i64) {
    if with(|a| a.jobs.streaming.contains(&id)).unwrap_or(true) {
        return;
    }
    let Ok(es) = web_sys::EventSource::new(&format!("/api/jobs/{id}/events")) else {
        return;
    };
    with(|a| a.jobs.streaming.push(id));
    let es2 = es.clone();
    let on_job =
        Closure::<dyn FnMut(web_sys::MessageEvent)>::new(move |e: web_sys::MessageEvent| {
            let Some(text) = e.data().as_string() else {
                return;
            };
            match serde_json::from_str::<Job>(&text) {
                Ok(job) => {
                    if job.status.is_final() {
                        es2.close();
                        with(|a| a.jobs.streaming.retain(|j| *j != id));
                    }
                    update(job);
                }
                Err(err) => dom::status(&format!("job {id} event: {err}"), true),
            }
        });
    es.add_event_listener_with_callback("job", on_job.as_ref().unchecked_ref())
        .ok();
    on_job.forget();
    let es3 = es.clone();
    let on_err = Closure::<dyn FnMut(web_sys::Event)>::new(move |_| {
        // The stream ends after the final status; fetch it once more and stop.
        es3.close();
        with(|a| a.jobs.streaming.retain(|j| *j != id));
        wasm_bindgen_futures::spawn_local(async move {
            if let Ok(j) = http::get::<Job>(&format!("/api/jobs/{id}")).await {
                let again = !j.status.is_final();
                update(j);
                if again {
                    stream(id);
                }
            }
        });
    });
    es.set_onerror(Some(on_err.as_ref().unchecked_ref()));
    on_err.forget();
}

pub fn refresh() {
    wasm_bindgen_futures::spawn_local(async {
        match http::get::<JobList>("/api/jobs").await {
            Ok(list) => {
                for j in list.jobs {
                    let (id, live) = (j.id, !j.status.is_final());
                    update(j);
                    if live {
                        stream(id);
                    }
                }
                render_list();
            }
            Err(e) => dom::status(&format!("jobs: {e}"), true),
        }
    });
}

fn start() {
    let kind = dom::value("job-kind");
    let params: serde_json::Value = match serde_json::from_str(&dom::value("job-params")) {
        Ok(v) => v,
        Err(e) => {
            return dom::set_text("job-error", &format!("parameters are not valid JSON: {e}"))
        }
    };
    dom::set_text("job-error", "");
    wasm_bindgen_futures::spawn_local(async move {
        let body = serde_json::json!({"kind": kind, "params": params});
        match http::post::<Job>("/api/jobs", &body).await {
            Ok(j) => {
                let id = j.id;
                with(|a| a.jobs.selected = Some(id));
                update(j);
                stream(id);
            }
            Err(e) => dom::set_text("job-error", &format!("not started: {e}")),
        }
    });
}

fn act(id: i64, what: &'static str) {
    wasm_bindgen_futures::spawn_local(async move {
        match http::post::<Job>(&format!("/api/jobs/{id}/{what}"), &serde_json::json!({})).await {
            Ok(j) => {
                update(j);
                stream(id);
            }
            Err(e) => dom::set_text("job-error", &format!("{what} #{id}: {e}")),
        }
    });
}

pub fn install() {
    dom::by_id("job-params").set_text_content(Some(default_params("plan")));
    dom::on_id("job-kind", "change", |_: web_sys::Event| {
        let p = default_params(&dom::value("job-kind"));
        let ta: web_sys::HtmlTextAreaElement =
            dom::by_id("job-params").dyn_into().expect("textarea");
        ta.set_value(p);
    });
    dom::on_id("job-start", "click", |_: web_sys::Event| start());
    dom::on_id("job-list", "click", |e: web_sys::Event| {
        let Some(t) = e
            .target()
            .and_then(|t| t.dyn_into::<web_sys::Element>().ok())
        else {
            return;
        };
        if let Some(id) = t.get_attribute("data-cancel").and_then(|s| s.parse().ok()) {
            return act(id, "cancel");
        }
        if let Some(id) = t.get_attribute("data-resume").and_then(|s| s.parse().ok()) {
            return act(id, "resume");
        }
        if let Ok(Some(row)) = t.closest("[data-job]") {
            if let Some(id) = row.get_attribute("data-job").and_then(|s| s.parse().ok()) {
                with(|a| a.jobs.selected = Some(id));
                render_list();
            }
        }
    });
}
