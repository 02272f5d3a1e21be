//! A trial's camera frames beside the 3D view: the frame as the camera took it with
//! what the camera step found drawn over it (the ring's two fitted edges, its centre,
//! the peg's top, a flight's fitted track; [`crate::frame_overlay`]), stepped through
//! with the buttons under it (a click on the frame shows it large). Shown only for trials whose landing was measured from
//! frames (`POST /api/trials/{id}/landing/frames`).

use std::cell::RefCell;

use dammp_shared::sightings::FramesDetection;

use super::{dom, http};
use crate::frame_overlay::{caption, first_frame, overlay_svg};

struct Shown {
    id: i64,
    detection: FramesDetection,
    frame: usize,
    /// The object URL of the image on screen (revoked when replaced).
    url: Option<String>,
}

thread_local! {
    static SHOWN: RefCell<Option<Shown>> = const { RefCell::new(None) };
}

/// Hides the frames (a dataset throw, or a trial without frames).
pub fn hide() {
    SHOWN.with(|s| {
        if let Some(url) = s.borrow_mut().take().and_then(|s| s.url) {
            web_sys::Url::revoke_object_url(&url).ok();
        }
    });
    dom::by_id("frames-panel").set_hidden(true);
}

/// Loads trial `id`'s frames, if it has any, and shows the most telling one.
pub fn load(id: i64) {
    if SHOWN.with(|s| s.borrow().as_ref().map(|s| s.id)) == Some(id) {
        return;
    }
    hide();
    wasm_bindgen_futures::spawn_local(async move {
        match http::get_with_status::<FramesDetection>(&format!("/api/trials/{id}/frames")).await {
            Ok(detection) => {
                let frame = first_frame(&detection);
                SHOWN.with(|s| {
                    *s.borrow_mut() = Some(Shown {
                        id,
                        detection,
                        frame,
                        url: None,
                    })
                });
                draw();
            }
            Err((404, _)) => {}
            Err((_, e)) => dom::status(&format!("trial {id}'s camera frames: {e}"), true),
        }
    });
}

/// Draws the shown frame's overlay and caption, and fetches its image.
fn draw() {
    let Some((id, frame, overlay, text)) = SHOWN.with(|s| {
        let s = s.borrow();
        let s = s.as_ref()?;
        let (view_box, svg) = overlay_svg(&s.detection, s.frame)?;
        let overlay = format!(
            "<svg viewBox=\"{view_box}\" preserveAspectRatio=\"none\" \
             xmlns=\"http://www.w3.org/2000/svg\">{svg}</svg>"
        );
        Some((s.id, s.frame, overlay, caption(&s.detection, s.frame)))
    }) else {
        return;
    };
    dom::by_id("frames-panel").set_hidden(false);
    dom::set_html("frame-overlay", &overlay);
    dom::set_text("frame-text", &text);
    wasm_bindgen_futures::spawn_local(async move {
        let url = format!("/api/trials/{id}/frames/{frame}.png");
        match http::get_object_url(&url).await {
            Ok(object) => {
                // Only if the same frame is still wanted.
                let current = SHOWN.with(|s| {
                    let mut s = s.borrow_mut();
                    match s.as_mut() {
                        Some(s) if s.id == id && s.frame == frame => {
                            Some(s.url.replace(object.clone()))
                        }
                        _ => None,
                    }
                });
                match current {
                    Some(old) => {
                        dom::by_id("frame-img").set_attribute("src", &object).ok();
                        if let Some(old) = old {
                            web_sys::Url::revoke_object_url(&old).ok();
                        }
                    }
                    None => {
                        web_sys::Url::revoke_object_url(&object).ok();
                    }
                }
            }
            Err(e) => dom::status(&format!("frame {frame} of trial {id}: {e}"), true),
        }
    });
}

fn step(by: isize) {
    let moved = SHOWN.with(|s| {
        let mut s = s.borrow_mut();
        let s = s.as_mut()?;
        let n = s.detection.frames.len() as isize;
        let next = (s.frame as isize + by).clamp(0, n - 1) as usize;
        (next != s.frame).then(|| s.frame = next)
    });
    if moved.is_some() {
        draw();
    }
}

pub fn install() {
    dom::on_id("frame-prev", "click", |_: web_sys::Event| step(-1));
    dom::on_id("frame-next", "click", |_: web_sys::Event| step(1));
    // A click on the frame shows it large over the page, another puts it back.
    dom::on_id("frame-host", "click", |_: web_sys::Event| {
        let host = dom::by_id("frame-host");
        dom::toggle_class(&host, "large", !host.class_list().contains("large"));
    });
}
