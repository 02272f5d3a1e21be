//! Learning from throws, on the landings view: the throws the filter shows join a
//! model's flow trials through an `adapt` job (`POST /api/models/{name}/adapt`); when it
//! ends, the panel says what it added and skipped, and the 3D view's band of the
//! trials' distances follows.

use serde_json::json;

use super::{dom, http, jobs_view, with};
use crate::api::{Job, ModelList};

/// The models with a ready flow, newest first, with their trials' landing band.
async fn flow_models() -> Result<Vec<(String, Option<[f64; 2]>)>, String> {
    let list: ModelList = http::get("/api/models").await?;
    Ok(list
        .models
        .into_iter()
        .filter_map(|m| {
            let f = m.flow.filter(|f| f.status == "ready")?;
            Some((m.name, f.landing_range_m))
        })
        .collect())
}

/// Fills the model choice and draws the band of the model DA-MMP throws with (the
/// newest one with a flow, as the throw panel uses).
fn refresh_models() {
    wasm_bindgen_futures::spawn_local(async {
        let models = match flow_models().await {
            Ok(m) => m,
            Err(e) => return dom::status(&format!("models: {e}"), true),
        };
        let keep = dom::value("adapt-model");
        let options: Vec<(String, String)> =
            models.iter().map(|(n, _)| (n.clone(), n.clone())).collect();
        dom::set_options("adapt-model", &options);
        if models.iter().any(|(n, _)| *n == keep) {
            dom::select("adapt-model").set_value(&keep);
        }
        let newest = models.first().cloned();
        let text = match &newest {
            Some((name, Some([lo, hi]))) => format!(
                "blue band: model {name}'s trials landed at {lo:.2}-{hi:.2} m; there DA-MMP has learned, elsewhere it extrapolates"
            ),
            _ => String::new(),
        };
        dom::set_text("band-text", &text);
        with(|a| {
            let band = newest.and_then(|(_, r)| r);
            a.scene.set_band(&a.gpu, band);
        });
    });
}

/// Starts an adapt job on the throws the landings view shows.
fn learn() {
    let model = dom::value("adapt-model");
    if model.is_empty() {
        return dom::set_text("adapt-text", "no model with a trained flow yet");
    }
    let throws: Vec<i64> = with(|a| a.landings.shown_ids()).unwrap_or_default();
    if throws.is_empty() {
        return dom::set_text("adapt-text", "no throws shown: change the filter");
    }
    let throws: Vec<i64> = throws
        .into_iter()
        .take(dammp_shared::jobs::MAX_ADAPT_THROWS)
        .collect();
    let n = throws.len();
    dom::set_text("adapt-text", &format!("sending {n} throws..."));
    wasm_bindgen_futures::spawn_local(async move {
        let url = format!("/api/models/{model}/adapt");
        match http::post::<Job>(&url, &json!({ "throws": throws })).await {
            Ok(job) => {
                dom::set_html(
                    "adapt-text",
                    &format!(
                        "<a href=\"#/jobs\">job #{}</a>: {} learns from {n} throws...",
                        job.id,
                        crate::markdown::escape(&model)
                    ),
                );
                jobs_view::follow(job.id);
            }
            Err(e) => dom::set_text("adapt-text", &e),
        }
    });
}

/// An adapt job ended: what it did, and the models' bands again.
fn finished(job: &Job) {
    let text = crate::api::adapt_summary(job);
    dom::set_text("adapt-text", &text);
    refresh_models();
}

/// A job ended: an adaptation's summary, or a new flow's model choices and band.
fn job_ended(job: &Job) {
    match job.spec.kind() {
        "adapt" => finished(job),
        "train-fm" | "pipeline" | "reproduce" => refresh_models(),
        _ => {}
    }
}

pub fn install() {
    jobs_view::on_finished(job_ended);
    dom::on_id("adapt-btn", "click", |_: web_sys::Event| learn());
    refresh_models();
}
