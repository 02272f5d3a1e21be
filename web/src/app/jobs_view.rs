//! Jobs: a form per job kind built from the API's schema (`crate::job_form`), with
//! defaults and a message beside each field the request gets wrong; each running job
//! followed over its event stream (progress bar with the time left, status, errors in
//! words), cancel or resume it, and the selected job's loss curves on a log scale with
//! axes.

use std::cell::RefCell;
use std::collections::BTreeMap;

use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

use super::gpu::{Draw, Gpu, Layer};
use super::{dom, http, identity, with};
use crate::api::{duration_text, Job, JobList};
use crate::chart::{inset, x_title, Label, Panel, TickStyle};
use crate::job_form::{field_named_in, forms, params, FieldKind, JobForm};
use crate::markdown::escape;
use crate::mesh::Mesh;
use crate::plot::{Axes, Range};

#[derive(Default)]
pub struct JobsView {
    jobs: BTreeMap<i64, Job>,
    selected: Option<i64>,
    /// Jobs whose event stream is open.
    streaming: Vec<i64>,
    /// The forms of every job kind, from the API's schema.
    forms: Vec<JobForm>,
    /// When each job was first seen running and how far it was (page clock s, fraction).
    first_seen: BTreeMap<i64, (f64, f64)>,
    /// The loss plot's labels were written for (job, epochs, canvas size).
    labelled: Option<(i64, usize, (u32, u32))>,
}

/// Margins of the loss plot, pixels: left, right, top (room for the caption), bottom.
const LOSS_MARGINS: [f64; 4] = [56.0, 14.0, 30.0, 30.0];

fn now_s() -> f64 {
    js_sys::Date::now() / 1000.0
}

impl JobsView {
    /// Loss curves of the selected job, log10 of the loss over epochs, in NDC.
    pub fn draws<'a>(
        &'a mut self,
        gpu: &Gpu,
        vp: [f32; 4],
        owned: &mut Vec<(Layer, [f32; 16], [f32; 4], f32)>,
    ) -> Vec<Draw<'a>> {
        let Some(job) = self.selected.and_then(|id| self.jobs.get(&id)) else {
            return Vec::new();
        };
        // A log scale shows positive losses only.
        let positive = |v: &f64| v.is_finite() && *v > 0.0;
        let losses: Vec<_> = job
            .losses
            .iter()
            .filter(|l| positive(&l.train_loss))
            .cloned()
            .map(|mut l| {
                l.val_loss = l.val_loss.filter(positive);
                l
            })
            .collect();
        if losses.is_empty() {
            return Vec::new();
        }
        let lg = |v: f64| v.log10();
        let xs =
            Range::of(losses.iter().map(|l| l.epoch as f64)).unwrap_or(Range { lo: 0.0, hi: 1.0 });
        let ys = Range::of(
            losses
                .iter()
                .flat_map(|l| [Some(lg(l.train_loss)), l.val_loss.map(lg)])
                .flatten(),
        )
        .unwrap_or(Range { lo: 0.0, hi: 1.0 });
        let panel = Panel {
            axes: Axes {
                x: xs.padded(0.03),
                y: ys.padded(0.08),
            },
            rect_ndc: inset(vp[2] as f64, vp[3] as f64, LOSS_MARGINS),
        };
        let mut m = Mesh::default();
        let labels = panel.decorate(
            &mut m,
            &TickStyle {
                y_log10: true,
                ..Default::default()
            },
        );
        let train: Vec<[f64; 3]> = losses
            .iter()
            .map(|l| panel.point(l.epoch as f64, lg(l.train_loss)))
            .collect();
        let val: Vec<[f64; 3]> = losses
            .iter()
            .filter_map(|l| l.val_loss.map(|v| panel.point(l.epoch as f64, lg(v))))
            .collect();
        m.polyline(&train, [0.35, 0.65, 1.0, 1.0]);
        m.polyline(&val, [1.0, 0.55, 0.2, 1.0]);
        owned.push((Layer::new(gpu, &m, &[]), identity(), vp, 0.0));
        let key = (job.id, losses.len(), (vp[2] as u32, vp[3] as u32));
        if self.labelled != Some(key) {
            self.labelled = Some(key);
            let mut html: String = labels.iter().map(Label::html).collect();
            html.push_str(&panel.title("loss (log scale)").html());
            html.push_str(&x_title("epoch", vp[3] as f64).html());
            dom::set_html("job-labels", &html);
        }
        Vec::new()
    }
}

fn row_html(j: &Job, first_seen: Option<(f64, f64)>) -> String {
    let progress = &j.progress;
    let eta = first_seen
        .filter(|_| !j.status.is_final())
        .and_then(|f| progress.eta_s(f, now_s()))
        .map(|s| format!(" · about {} left", duration_text(s)))
        .unwrap_or_default();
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
    let action = if !super::session::may_control(j.owner.as_deref()) {
        String::new()
    } else if j.status.is_final() {
        if matches!(j.status.as_str(), "interrupted" | "cancelled" | "failed") {
            format!("<button data-resume=\"{}\">resume</button>", j.id)
        } else {
            String::new()
        }
    } else {
        format!("<button data-cancel=\"{}\">cancel</button>", j.id)
    };
    format!(
        "<div class=\"job {status}\" data-job=\"{id}\" id=\"job-{id}\"><b>#{id} {kind}</b> <span class=\"job-status\">{status}</span> <span class=\"job-owner muted\">{owner}</span> {action}\
         <div class=\"bar\"><div style=\"width:{pct}%\"></div></div><small>{pct}% · {done}/{total} {msg}{eta}</small>{tasks}{err}</div>",
        id = j.id,
        kind = escape(j.spec.kind()),
        status = escape(j.status.as_str()),
        owner = j
            .owner
            .as_deref()
            .map(|o| format!("by {}", escape(o)))
            .unwrap_or_default(),
        done = progress.done,
        total = progress.total.map_or("?".to_string(), |t| t.to_string()),
        msg = escape(&msg),
        tasks = crate::api::slurm_tasks_html(progress.slurm.as_ref()),
    )
}

fn render_list() {
    let html = with(|a| {
        a.jobs
            .jobs
            .values()
            .rev()
            .map(|j| row_html(j, a.jobs.first_seen.get(&j.id).copied()))
            .collect::<String>()
    })
    .unwrap_or_default();
    dom::set_html(
        "job-list",
        if html.is_empty() {
            "<p>no jobs yet</p>"
        } else {
            &html
        },
    );
    let sel = with(|a| {
        a.jobs
            .selected
            .and_then(|id| a.jobs.jobs.get(&id).map(|j| (id, j.losses.len())))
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
        if job.status.as_str() == "running" && !a.jobs.first_seen.contains_key(&id) {
            let f = job.progress.fraction;
            a.jobs.first_seen.insert(id, (now_s(), f));
        }
        a.jobs.jobs.insert(id, job);
        if a.jobs.selected.is_none() {
            a.jobs.selected = Some(id);
        }
    });
    render_list();
    if !finished {
        return;
    }
    super::landing_view::refresh();
    let Some(job) = with(|a| a.jobs.jobs.get(&id).cloned()).flatten() else {
        return;
    };
    for then in ON_FINISHED.with(|h| h.borrow().clone()) {
        then(&job);
    }
}

thread_local! {
    /// What other panels do when a job ends.
    static ON_FINISHED: RefCell<Vec<fn(&Job)>> = const { RefCell::new(Vec::new()) };
}

/// Registers what to do when a job the page follows ends.
pub fn on_finished(then: fn(&Job)) {
    ON_FINISHED.with(|h| h.borrow_mut().push(then));
}

/// Follows a job the page started elsewhere (the adapt panel) until it ends.
pub fn follow(id: i64) {
    stream(id);
}

/// Waits `ms` milliseconds.
async fn sleep_ms(ms: i32) {
    let promise = js_sys::Promise::new(&mut |resolve, _| {
        let _ = dom::window().set_timeout_with_callback_and_timeout_and_arguments_0(&resolve, ms);
    });
    let _ = wasm_bindgen_futures::JsFuture::from(promise).await;
}

/// Follows a job by asking for it every second until its final status (an
/// `EventSource` cannot send the tab's token, which a server with users needs).
fn poll(id: i64) {
    with(|a| a.jobs.streaming.push(id));
    wasm_bindgen_futures::spawn_local(async move {
        loop {
            sleep_ms(1000).await;
            match http::get::<Job>(&format!("/api/jobs/{id}")).await {
                Ok(j) => {
                    let done = j.status.is_final();
                    update(j);
                    if done {
                        break;
                    }
                }
                Err(e) => {
                    dom::status(&format!("job {id}: {e}"), true);
                    break;
                }
            }
        }
        with(|a| a.jobs.streaming.retain(|j| *j != id));
    });
}

/// Follows a job's server-sent events until its final status.
fn stream(id: i64) {
    if with(|a| a.jobs.streaming.contains(&id)).unwrap_or(true) {
        return;
    }
    if super::token::token().is_some() {
        return poll(id);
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

/// The form of the kind chosen in `job-kind`.
fn current_form() -> Option<JobForm> {
    let kind = dom::value("job-kind");
    with(|a| a.jobs.forms.iter().find(|f| f.kind == kind).cloned()).flatten()
}

/// Writes the chosen kind's fields (with their defaults) into `job-form`.
fn render_form() {
    let Some(form) = current_form() else {
        return;
    };
    let mut html = String::new();
    for f in &form.fields {
        let id = format!("job-field-{}", f.name);
        let hint = match &f.kind {
            FieldKind::Choices(n) => format!("some of {} (comma-separated)", n.join(", ")),
            FieldKind::Integers => "whole numbers, comma-separated".into(),
            _ if f.nullable => "optional".into(),
            _ => String::new(),
        };
        let title = escape([f.doc.as_str(), hint.as_str()].join(" ").trim());
        let input = match &f.kind {
            FieldKind::Choice(names) => {
                let mut sel = format!("<select id=\"{id}\" name=\"{}\">", escape(&f.name));
                if f.nullable || !f.required && f.default.is_empty() {
                    sel.push_str("<option value=\"\">(default)</option>");
                }
                for n in names {
                    let chosen = if *n == f.default { " selected" } else { "" };
                    sel.push_str(&format!("<option{chosen}>{}</option>", escape(n)));
                }
                sel.push_str("</select>");
                sel
            }
            FieldKind::Integer { .. } | FieldKind::Number { .. } => format!(
                "<input id=\"{id}\" name=\"{}\" type=\"number\" step=\"any\" value=\"{}\">",
                escape(&f.name),
                escape(&f.default)
            ),
            _ => format!(
                "<input id=\"{id}\" name=\"{}\" type=\"text\" value=\"{}\" placeholder=\"{}\">",
                escape(&f.name),
                escape(&f.default),
                escape(&hint)
            ),
        };
        let star = if f.required { " *" } else { "" };
        html.push_str(&format!(
            "<label title=\"{title}\">{}{star} {input}<small class=\"field-error error\" data-for=\"{}\"></small></label>",
            escape(&f.name),
            escape(&f.name)
        ));
    }
    dom::set_html("job-form", &html);
    dom::set_text("job-doc", &form.doc);
    dom::set_text("job-error", "");
}

/// Shows `message` beside field `name`; with None, clears every field's message.
fn field_message(name: Option<&str>, message: &str) {
    dom::each("#job-form .field-error", |e| match name {
        None => e.set_text_content(Some("")),
        Some(n) if e.get_attribute("data-for").as_deref() == Some(n) => {
            e.set_text_content(Some(message))
        }
        Some(_) => {}
    });
}

fn start() {
    let Some(form) = current_form() else {
        return dom::set_text("job-error", "the job forms have not loaded");
    };
    let values: Vec<(String, String)> = form
        .fields
        .iter()
        .map(|f| (f.name.clone(), dom::value(&format!("job-field-{}", f.name))))
        .collect();
    field_message(None, "");
    let params = match params(&form, &values) {
        Ok(p) => p,
        Err(errors) => {
            for e in &errors {
                field_message(Some(&e.field), &e.message);
            }
            return dom::set_text(
                "job-error",
                &format!("not started: {} field(s) to fix", errors.len()),
            );
        }
    };
    dom::set_text("job-error", "");
    let kind = form.kind.clone();
    wasm_bindgen_futures::spawn_local(async move {
        let body = serde_json::json!({"kind": kind, "params": params});
        match http::post::<Job>("/api/jobs", &body).await {
            Ok(j) => {
                let id = j.id;
                with(|a| a.jobs.selected = Some(id));
                update(j);
                stream(id);
            }
            Err(e) => {
                if let Some(field) = field_named_in(&form, &e) {
                    field_message(Some(&field), &e);
                }
                dom::set_text("job-error", &format!("not started: {e}"));
            }
        }
    });
}

/// Loads the job forms from the API's OpenAPI document.
fn load_forms() {
    wasm_bindgen_futures::spawn_local(async {
        match http::get::<serde_json::Value>("/api/openapi.json").await {
            Ok(doc) => {
                let f = forms(&doc);
                let options: Vec<(String, String)> =
                    f.iter().map(|f| (f.kind.clone(), f.kind.clone())).collect();
                dom::set_options("job-kind", &options);
                with(|a| a.jobs.forms = f);
                render_form();
            }
            Err(e) => dom::set_text("job-error", &format!("job forms: {e}")),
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
    load_forms();
    dom::on_id("job-kind", "change", |_: web_sys::Event| render_form());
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
