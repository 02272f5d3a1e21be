//! JSON over fetch against the workbench API, and the job event stream.

use serde::de::DeserializeOwned;
use wasm_bindgen::JsCast;
use wasm_bindgen_futures::JsFuture;
use web_sys::{Request, RequestInit, Response};

use super::dom::window;
use crate::api::error_words;

/// Bearer token for POSTs, from `?token=...` in the page URL (servers started with
/// `--token`); empty when absent.
fn token() -> Option<String> {
    let search = window().location().search().ok()?;
    search
        .trim_start_matches('?')
        .split('&')
        .find_map(|kv| kv.strip_prefix("token="))
        .map(crate::route::decode)
}

async fn send(method: &str, url: &str, body: Option<String>) -> Result<String, String> {
    let init = RequestInit::new();
    init.set_method(method);
    if let Some(b) = &body {
        init.set_body(&wasm_bindgen::JsValue::from_str(b));
    }
    let req = Request::new_with_str_and_init(url, &init).map_err(|e| format!("{e:?}"))?;
    if body.is_some() {
        req.headers().set("Content-Type", "application/json").ok();
    }
    if let (Some(t), "POST") = (token(), method) {
        req.headers()
            .set("Authorization", &format!("Bearer {t}"))
            .ok();
    }
    let resp: Response = JsFuture::from(window().fetch_with_request(&req))
        .await
        .map_err(|_| format!("{method} {url}: the server cannot be reached"))?
        .dyn_into()
        .map_err(|_| "fetch gave no response".to_string())?;
    let text = JsFuture::from(resp.text().map_err(|e| format!("{e:?}"))?)
        .await
        .map_err(|e| format!("{e:?}"))?
        .as_string()
        .unwrap_or_default();
    if !resp.ok() {
        return Err(error_words(resp.status(), &text));
    }
    Ok(text)
}

fn parse<T: DeserializeOwned>(url: &str, text: &str) -> Result<T, String> {
    serde_json::from_str(text).map_err(|e| format!("{url}: unexpected answer ({e})"))
}

pub async fn get<T: DeserializeOwned>(url: &str) -> Result<T, String> {
    let text = send("GET", url, None).await?;
    parse(url, &text)
}

pub async fn post<T: DeserializeOwned>(url: &str, body: &serde_json::Value) -> Result<T, String> {
    let text = send("POST", url, Some(body.to_string())).await?;
    parse(url, &text)
}
