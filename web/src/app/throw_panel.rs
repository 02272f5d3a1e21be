//! The throw panel of the 3D view: a throw to the picked target with the panel's
//! method, backend and seed; repeat (the last throw with the next seed); a seeded
//! batch of throws to random targets, one after the other and cancellable. Each
//! finished throw becomes the selection, plays in the 3D view and lands in the
//! landings view.

use dammp_shared::vocab::{Backend, Method};

use super::scene_view::show_trial;
use super::{dom, http, with};
use crate::api::{ThrowRequest, Trial};
use crate::route::{Route, Selection, View};

/// The throw panel's method, backend and seed, or why they are refused.
fn panel_request(target: [f64; 2]) -> Result<ThrowRequest, String> {
    let method = dom::value("throw-method")
        .parse::<Method>()
        .map_err(|e| e.to_string())?;
    let backend = dom::value("throw-backend")
        .parse::<Backend>()
        .map_err(|e| e.to_string())?;
    let seed = dom::number("throw-seed", 0.0).max(0.0) as u64;
    Ok(ThrowRequest::at(target, method, backend, seed))
}

/// Posts a throw to the picked target with the panel's settings and plays it.
pub fn throw() {
    let Some((target, busy)) = with(|a| (a.scene.pick, a.scene.busy)) else {
        return;
    };
    let Some(target) = target else {
        dom::set_text("pick-text", "click the floor to pick a target first");
        return;
    };
    if busy {
        return;
    }
    match panel_request(target.xy()) {
        Ok(req) => post(req),
        Err(e) => dom::status(&format!("throw refused: {e}"), true),
    }
}

/// Repeats the last throw with the next seed.
pub fn repeat() {
    let Some(Some(mut req)) = with(|a| {
        if a.scene.busy {
            None
        } else {
            a.scene.last.clone()
        }
    }) else {
        return dom::status("nothing to repeat yet: throw first", true);
    };
    req.seed += 1;
    dom::input("throw-seed").set_value(&req.seed.to_string());
    post(req);
}

/// Sends one throw; plays it and shows it as the selection when it returns.
fn post(req: ThrowRequest) {
    with(|a| {
        a.scene.busy = true;
        a.scene.last = Some(req.clone());
    });
    let r = req.x.unwrap_or(0.0).hypot(req.y.unwrap_or(0.0));
    dom::status(
        &format!(
            "throwing to r = {r:.2} m with {} on {}...",
            req.method, req.backend
        ),
        false,
    );
    wasm_bindgen_futures::spawn_local(async move {
        let ok = send(&req).await;
        with(|a| a.scene.busy = false);
        if ok.is_some() {
            super::landing_view::refresh();
        }
    });
}

/// Posts `req`; when it runs, shows the trial and selects it, and answers whether the
/// throw hit its target.
async fn send(req: &ThrowRequest) -> Option<bool> {
    let body = serde_json::to_value(req).expect("serialisable");
    match http::post::<Trial>("/api/throws", &body).await {
        Ok(t) => {
            let id = t.summary.id;
            dom::status(
                &format!(
                    "trial {id} done: {} ({:.1} cm)",
                    if t.summary.success { "success" } else { "miss" },
                    t.summary.error_m * 100.0
                ),
                false,
            );
            let view = with(|a| {
                a.route.selection = Selection::Trial(id);
                a.route.view.clone()
            })
            .unwrap_or(View::Scene);
            show_trial(&t);
            super::go(&Route::new(view, Selection::Trial(id)));
            Some(t.summary.success)
        }
        Err(e) => {
            dom::status(&format!("throw refused: {e}"), true);
            None
        }
    }
}

/// Throws `batch-n` times to random targets in the evaluation range (seeded by the
/// panel's seed), one after the other, filling the landings view; cancellable.
pub fn batch() {
    if with(|a| a.scene.busy).unwrap_or(true) {
        return;
    }
    let n = dom::number("batch-n", 10.0).clamp(1.0, 200.0) as usize;
    let seed = dom::number("throw-seed", 0.0).max(0.0) as u64;
    let targets = crate::target::batch_targets(
        n,
        seed,
        dammp_shared::vocab::EVALUATION_RANGE_M,
        30f64.to_radians(),
    );
    let first = match panel_request(targets[0].xy()) {
        Ok(r) => r,
        Err(e) => return dom::status(&format!("batch refused: {e}"), true),
    };
    with(|a| {
        a.scene.busy = true;
        a.scene.batch_left = n;
    });
    dom::by_id("batch-cancel").set_hidden(false);
    wasm_bindgen_futures::spawn_local(async move {
        let (mut done, mut hits) = (0usize, 0usize);
        for (k, t) in targets.iter().enumerate() {
            if with(|a| a.scene.batch_left).unwrap_or(0) == 0 {
                break;
            }
            let mut req = first.clone();
            req.x = Some(t.xy()[0]);
            req.y = Some(t.xy()[1]);
            req.seed = seed + k as u64;
            dom::set_text(
                "batch-text",
                &format!("batch: throw {} of {n} (r = {:.2} m)...", k + 1, t.r_m()),
            );
            let Some(hit) = send(&req).await else {
                break;
            };
            done += 1;
            hits += usize::from(hit);
            with(|a| a.scene.batch_left = a.scene.batch_left.saturating_sub(1));
            super::landing_view::refresh();
        }
        with(|a| {
            a.scene.busy = false;
            a.scene.batch_left = 0;
        });
        dom::by_id("batch-cancel").set_hidden(true);
        dom::set_text(
            "batch-text",
            &format!(
                "batch: {done} of {n} thrown, successes {}",
                dammp_shared::stats::Rate::new(hits, done).label()
            ),
        );
    });
}

/// The panel's buttons.
pub fn install() {
    super::scene_view::on_pick(throw);
    dom::on_id("throw-btn", "click", |_: web_sys::Event| throw());
    dom::on_id("repeat-btn", "click", |_: web_sys::Event| repeat());
    dom::on_id("batch-btn", "click", |_: web_sys::Event| batch());
    dom::on_id("batch-cancel", "click", |_: web_sys::Event| {
        with(|a| a.scene.batch_left = 0);
    });
}
