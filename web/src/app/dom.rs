//! Small helpers over web-sys: finding and creating elements, reading inputs, and
//! attaching event handlers that live as long as the page.

use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{Document, Element, HtmlElement, HtmlInputElement, HtmlSelectElement};

pub fn window() -> web_sys::Window {
    web_sys::window().expect("a browser window")
}

pub fn document() -> Document {
    window().document().expect("a document")
}

/// The element with this id (the page's HTML defines every id the code uses).
pub fn by_id(id: &str) -> HtmlElement {
    document()
        .get_element_by_id(id)
        .unwrap_or_else(|| panic!("page has no element #{id}"))
        .dyn_into::<HtmlElement>()
        .expect("an HTML element")
}

/// A new element with a class and text.
pub fn el(tag: &str, class: &str, text: &str) -> HtmlElement {
    let e = document()
        .create_element(tag)
        .expect("create element")
        .dyn_into::<HtmlElement>()
        .expect("html");
    if !class.is_empty() {
        e.set_class_name(class);
    }
    if !text.is_empty() {
        e.set_text_content(Some(text));
    }
    e
}

pub fn set_text(id: &str, text: &str) {
    by_id(id).set_text_content(Some(text));
}

pub fn set_html(id: &str, html: &str) {
    by_id(id).set_inner_html(html);
}

pub fn input(id: &str) -> HtmlInputElement {
    by_id(id).dyn_into().expect("an input element")
}

pub fn select(id: &str) -> HtmlSelectElement {
    by_id(id).dyn_into().expect("a select element")
}

pub fn value(id: &str) -> String {
    let e = by_id(id);
    if let Some(i) = e.dyn_ref::<HtmlInputElement>() {
        return i.value();
    }
    if let Some(s) = e.dyn_ref::<HtmlSelectElement>() {
        return s.value();
    }
    if let Some(t) = e.dyn_ref::<web_sys::HtmlTextAreaElement>() {
        return t.value();
    }
    String::new()
}

/// Numeric input value, or `default` when empty or not a number.
pub fn number(id: &str, default: f64) -> f64 {
    value(id).trim().parse().unwrap_or(default)
}

/// Replaces the options of a select (value, label), keeping the selection if present.
pub fn set_options(id: &str, options: &[(String, String)]) {
    let s = select(id);
    let keep = s.value();
    s.set_inner_html("");
    for (v, label) in options {
        let o = el("option", "", label);
        o.set_attribute("value", v).ok();
        s.append_child(&o).ok();
    }
    if options.iter().any(|(v, _)| *v == keep) {
        s.set_value(&keep);
    }
}

/// Calls `f` on every `event` of `target` for the life of the page.
pub fn on<E: wasm_bindgen::convert::FromWasmAbi + 'static>(
    target: &web_sys::EventTarget,
    event: &str,
    f: impl FnMut(E) + 'static,
) {
    let cb = Closure::<dyn FnMut(E)>::new(f);
    target
        .add_event_listener_with_callback(event, cb.as_ref().unchecked_ref())
        .expect("listener");
    cb.forget();
}

/// `on` for the element with this id.
pub fn on_id<E: wasm_bindgen::convert::FromWasmAbi + 'static>(
    id: &str,
    event: &str,
    f: impl FnMut(E) + 'static,
) {
    on(&by_id(id), event, f);
}

pub fn toggle_class(e: &Element, class: &str, on: bool) {
    e.class_list().toggle_with_force(class, on).ok();
}

/// Writes a message into the page's status line (errors in words for the operator).
pub fn status(msg: &str, error: bool) {
    let s = by_id("status");
    s.set_text_content(Some(msg));
    toggle_class(&s, "error", error);
    if error {
        web_sys::console::warn_1(&JsValue::from_str(msg));
    }
}

/// Runs `f` on every element matching `selector`.
pub fn each(selector: &str, mut f: impl FnMut(Element)) {
    let list = document()
        .query_selector_all(selector)
        .expect("a valid selector");
    for i in 0..list.length() {
        if let Some(e) = list.item(i).and_then(|n| n.dyn_into::<Element>().ok()) {
            f(e);
        }
    }
}

/// The canvas's size in CSS pixels.
pub fn canvas_size() -> (f64, f64) {
    let r = by_id("gl").get_bounding_client_rect();
    (r.width(), r.height())
}

/// Normalised device coordinates on the canvas of a mouse event (y up).
pub fn canvas_ndc(e: &web_sys::MouseEvent) -> [f64; 2] {
    let r = by_id("gl").get_bounding_client_rect();
    [
        2.0 * (e.client_x() as f64 - r.left()) / r.width() - 1.0,
        1.0 - 2.0 * (e.client_y() as f64 - r.top()) / r.height(),
    ]
}

/// Client (CSS pixel) position of a point in the canvas's normalised device
/// coordinates (the inverse of `canvas_ndc`).
pub fn client_of_ndc(ndc: [f64; 2]) -> [f64; 2] {
    let r = by_id("gl").get_bounding_client_rect();
    [
        r.left() + (ndc[0] + 1.0) / 2.0 * r.width(),
        r.top() + (1.0 - ndc[1]) / 2.0 * r.height(),
    ]
}
