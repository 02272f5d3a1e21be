//! JSON over fetch against the workbench API, and the job event stream.

use serde::de::DeserializeOwned;
use wasm_bindgen::JsCast;
use wasm_bindgen_futures::JsFuture;
use web_sys::{Request, RequestInit, Response};

use super::dom::window;
use crate::api::error_words;

async fn send(method: &str, url: &str, body: Option<String>) -> Result<String, String> {
    send_status(method, url, body).await.map_err(|(_, e)| e)
}

/// Sends one request with the tab's token (a server with users needs it for reads) and
/// answers the response, whatever its status; 0 when there is no answer.
async fn fetch(method: &str, url: &str, body: Option<String>) -> Result<Response, (u16, String)> {
    let init = RequestInit::new();
    init.set_method(method);
    if let Some(b) = &body {
        init.set_body(&wasm_bindgen::JsValue::from_str(b));
    }
    let req = Request::new_with_str_and_init(url, &init).map_err(|e| (0, format!("{e:?}")))?;
    if body.is_some() {
        req.headers().set("Content-Type", "application/json").ok();
    }
    if let Some(t) = super::token::token() {
        req.headers()
            .set("Authorization", &format!("Bearer {t}"))
            .ok();
    }
    JsFuture::from(window().fetch_with_request(&req))
        .await
        .map_err(|_| (0, format!("{method} {url}: the server cannot be reached")))?
        .dyn_into()
        .map_err(|_| (0, "fetch gave no response".to_string()))
}

/// The answer's text, or its status (0: no answer) with the error in words.
async fn send_status(
    method: &str,
    url: &str,
    body: Option<String>,
) -> Result<String, (u16, String)> {
    let resp = fetch(method, url, body).await?;
    let text = JsFuture::from(resp.text().map_err(|e| (0, format!("{e:?}")))?)
        .await
        .map_err(|e| (0, format!("{e:?}")))?
        .as_string()
        .unwrap_or_default();
    if !resp.ok() {
        return Err((resp.status(), error_words(resp.status(), &text)));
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

/// A GET whose failure keeps its status code.
pub async fn get_with_status<T: DeserializeOwned>(url: &str) -> Result<T, (u16, String)> {
    let text = send_status("GET", url, None).await?;
    parse(url, &text).map_err(|e| (0, e))
}

/// GETs a binary answer (an image) and answers an object URL of it for an `<img>`
/// (the fetch carries the tab's token, which an `<img src>` could not).
pub async fn get_object_url(url: &str) -> Result<String, String> {
    let resp = fetch("GET", url, None).await.map_err(|(_, e)| e)?;
    if !resp.ok() {
        return Err(format!("GET {url}: status {}", resp.status()));
    }
    let blob: web_sys::Blob = JsFuture::from(resp.blob().map_err(|e| format!("{e:?}"))?)
        .await
        .map_err(|e| format!("{e:?}"))?
        .dyn_into()
        .map_err(|_| "the answer is not a blob".to_string())?;
    web_sys::Url::create_object_url_with_blob(&blob).map_err(|e| format!("{e:?}"))
}

pub async fn post<T: DeserializeOwned>(url: &str, body: &serde_json::Value) -> Result<T, String> {
    let text = send("POST", url, Some(body.to_string())).await?;
    parse(url, &text)
}
