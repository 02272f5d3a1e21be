//! Dataset and trial browser: paginated, filterable tables of datasets, their throws
//! and the stored trials; clicking a row selects it and opens it in the 3D view; the
//! selected row is marked.

use std::cell::Cell;

use wasm_bindgen::JsCast;

use super::{dom, http};
use crate::api::{DatasetList, ThrowPage, TrialPage};
use crate::markdown::escape;
use crate::route::{encode, Route, Selection, View};

const PAGE: usize = 50;

thread_local! {
    static THROWS_OFFSET: Cell<usize> = const { Cell::new(0) };
    static TRIALS_OFFSET: Cell<usize> = const { Cell::new(0) };
}

fn datasets() {
    wasm_bindgen_futures::spawn_local(async {
        match http::get::<DatasetList>("/api/datasets").await {
            Ok(list) => {
                let mut html = String::from(
                    "<tr><th>dataset</th><th>targets</th><th>accepted</th><th>created</th></tr>",
                );
                for d in &list.datasets {
                    html.push_str(&format!(
                        "<tr data-dataset=\"{n}\"><td>{n}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                        d.target_count,
                        d.stored,
                        escape(&d.created_at),
                        n = escape(&d.name)
                    ));
                }
                dom::set_html("ds-table", &html);
                let opts: Vec<(String, String)> = list
                    .datasets
                    .iter()
                    .map(|d| (d.name.clone(), d.name.clone()))
                    .collect();
                dom::set_options("throws-dataset", &opts);
                throws();
            }
            Err(e) => dom::set_html(
                "ds-table",
                &format!("<tr><td class=\"error\">{}</td></tr>", escape(&e)),
            ),
        }
    });
}

fn throws() {
    let ds = dom::value("throws-dataset");
    if ds.is_empty() {
        dom::set_html("throws-table", "<tr><td>no dataset yet</td></tr>");
        return;
    }
    let off = THROWS_OFFSET.get();
    let (rmin, rmax) = (dom::value("throws-rmin"), dom::value("throws-rmax"));
    let mut url = format!(
        "/api/datasets/{}/throws?offset={off}&limit={PAGE}",
        encode(&ds)
    );
    if !rmin.trim().is_empty() {
        url.push_str(&format!("&r_min={}", encode(rmin.trim())));
    }
    if !rmax.trim().is_empty() {
        url.push_str(&format!("&r_max={}", encode(rmax.trim())));
    }
    wasm_bindgen_futures::spawn_local(async move {
        match http::get::<ThrowPage>(&url).await {
            Ok(p) => {
                let selected = super::with(|a| match &a.route.selection {
                    Selection::Throw { dataset, index } if *dataset == ds => Some(*index),
                    _ => None,
                })
                .flatten();
                let mut html = String::from("<tr><th>index</th><th>r [m]</th><th>target</th><th>steps</th><th>stable</th></tr>");
                for t in &p.throws {
                    let class = if selected == Some(t.index as i64) {
                        " class=\"selected\""
                    } else {
                        ""
                    };
                    html.push_str(&format!(
                        "<tr data-throw=\"{}\"{class}><td>{}</td><td>{:.3}</td><td>({:.2}, {:.2})</td><td>{}</td><td>{}</td></tr>",
                        t.index, t.index, t.r, t.target[0], t.target[1], t.steps,
                        if t.stable { "yes" } else { "no" }
                    ));
                }
                dom::set_html("throws-table", &html);
                dom::set_text(
                    "throws-page",
                    &format!(
                        "{}-{} of {}",
                        (off + 1).min(p.total),
                        (off + p.throws.len()).min(p.total),
                        p.total
                    ),
                );
            }
            Err(e) => dom::set_html(
                "throws-table",
                &format!("<tr><td class=\"error\">{}</td></tr>", escape(&e)),
            ),
        }
    });
}

fn trials() {
    let off = TRIALS_OFFSET.get();
    let (m, b) = (dom::value("trials-method"), dom::value("trials-backend"));
    let url = format!(
        "/api/trials?offset={off}&limit={PAGE}&method={}&backend={}",
        encode(&m),
        encode(&b)
    );
    wasm_bindgen_futures::spawn_local(async move {
        match http::get::<TrialPage>(&url).await {
            Ok(p) => {
                let selected = super::with(|a| a.route.selection.trial()).flatten();
                let mut html = String::from("<tr><th>id</th><th>method</th><th>backend</th><th>r [m]</th><th>error [cm]</th><th>result</th><th>by</th><th>time</th></tr>");
                for t in &p.trials {
                    let class = if selected == Some(t.id) {
                        " class=\"selected\""
                    } else {
                        ""
                    };
                    html.push_str(&format!(
                        "<tr data-trial=\"{}\"{class}><td>{}</td><td>{}</td><td>{}</td><td>{:.2}</td><td>{:.1}</td><td>{}</td><td>{}</td><td title=\"{}\">{}</td></tr>",
                        t.id, t.id, escape(t.method.name()), escape(t.backend.name()), t.r,
                        t.error_m * 100.0,
                        if t.success { "success" } else { "miss" },
                        escape(t.made_by.as_deref().unwrap_or("-")),
                        escape(&t.created_at),
                        escape(crate::api::clock_time(&t.created_at))
                    ));
                }
                dom::set_html("trials-table", &html);
                dom::set_text(
                    "trials-page",
                    &format!(
                        "{}-{} of {}",
                        (off + 1).min(p.total),
                        (off + p.trials.len()).min(p.total),
                        p.total
                    ),
                );
            }
            Err(e) => dom::set_html(
                "trials-table",
                &format!("<tr><td class=\"error\">{}</td></tr>", escape(&e)),
            ),
        }
    });
}

pub fn refresh() {
    datasets();
    trials();
}

fn row_attr(e: &web_sys::Event, attr: &str) -> Option<String> {
    let t = e.target()?.dyn_into::<web_sys::Element>().ok()?;
    t.closest(&format!("[{attr}]")).ok()??.get_attribute(attr)
}

fn page(cell: &'static std::thread::LocalKey<Cell<usize>>, forward: bool, reload: fn()) {
    cell.with(|c| {
        c.set(if forward {
            c.get() + PAGE
        } else {
            c.get().saturating_sub(PAGE)
        })
    });
    reload();
}

pub fn install() {
    dom::on_id("ds-table", "click", |e: web_sys::Event| {
        if let Some(d) = row_attr(&e, "data-dataset") {
            dom::select("throws-dataset").set_value(&d);
            THROWS_OFFSET.set(0);
            throws();
        }
    });
    dom::on_id("throws-table", "click", |e: web_sys::Event| {
        if let Some(i) = row_attr(&e, "data-throw").and_then(|s| s.parse().ok()) {
            let dataset = dom::value("throws-dataset");
            super::go(&Route::new(
                View::Scene,
                Selection::Throw { dataset, index: i },
            ));
        }
    });
    dom::on_id("trials-table", "click", |e: web_sys::Event| {
        if let Some(id) = row_attr(&e, "data-trial").and_then(|s| s.parse().ok()) {
            super::go(&Route::new(View::Scene, Selection::Trial(id)));
        }
    });
    dom::on_id("throws-prev", "click", |_: web_sys::Event| {
        page(&THROWS_OFFSET, false, throws)
    });
    dom::on_id("throws-next", "click", |_: web_sys::Event| {
        page(&THROWS_OFFSET, true, throws)
    });
    dom::on_id("trials-prev", "click", |_: web_sys::Event| {
        page(&TRIALS_OFFSET, false, trials)
    });
    dom::on_id("trials-next", "click", |_: web_sys::Event| {
        page(&TRIALS_OFFSET, true, trials)
    });
    for id in ["throws-dataset", "throws-rmin", "throws-rmax"] {
        dom::on_id(id, "change", |_: web_sys::Event| {
            THROWS_OFFSET.set(0);
            throws();
        });
    }
    for id in ["trials-method", "trials-backend"] {
        dom::on_id(id, "change", |_: web_sys::Event| {
            TRIALS_OFFSET.set(0);
            trials();
        });
    }
}
