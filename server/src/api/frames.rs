//! The camera step over HTTP: a trial's landing measured from camera frames
//! (`POST /api/trials/{id}/landing/frames`, [`dammp_vision`]), the frames kept with
//! the trial under the data directory, and served back with what was found in them.
//!
//! A trial's frames live in `<data>/frames/trial-<id>/`: `0.png`, `1.png`, ... (colour,
//! re-encoded as PNG whatever was uploaded), `depth-<k>.png` (16-bit), `camera.json`
//! and `detection.json` ([`FramesDetection`]). A new upload replaces them whole; a
//! deleted trial takes them with it.

use std::path::{Path, PathBuf};

use axum::body::Bytes;
use axum::extract::{Multipart, Path as UrlPath, State};
use axum::http::{header, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::Json;
use dammp_core::simulation::vision_geometry;
use dammp_shared::api::MeasuredTrial;
use dammp_shared::sightings::{
    DetectedRing, EllipsePx, FrameSighting, FramesDetection, FramesLanding, RingInFrame,
};
use dammp_vision::image::{self, DynamicImage, ImageFormat};
use dammp_vision::landing::{landing_from_frames, FrameInput, Landing, LandingRequest};
use dammp_vision::{Camera, Geometry};

use super::{ApiError, SharedState};

/// Largest body of a frames upload: a flight's 15 colour frames and their depth
/// frames at 1280x960 are about 60 MB as PNG.
pub const FRAMES_BODY_LIMIT_BYTES: usize = 96 * 1024 * 1024;
/// Most frames one upload may carry (four seconds at 60 fps).
const MAX_FRAMES: usize = 240;
/// A detection less sure than this stores nothing (422): a ring half out of the
/// frame, or seen in too few frames of a flight, scores below it.
pub const MIN_CONFIDENCE: f64 = 0.5;

/// The multipart fields of `POST /api/trials/{id}/landing/frames` (for the document).
#[derive(utoipa::ToSchema)]
#[allow(dead_code)]
pub struct FramesUpload {
    /// `CAMERA.json`: `{"width", "height", "fx", "fy", "cx", "cy", "distortion": [k1,
    /// k2, p1, p2, k3], "world_from_camera": 4x4 row-major}` (OpenCV conventions).
    camera: String,
    /// A colour frame (PNG or JPEG): once for a resting ring, once per frame, in order,
    /// for a flight.
    #[schema(value_type = Vec<String>, format = Binary)]
    frame: Vec<Vec<u8>>,
    /// Optional: a 16-bit depth frame (camera z) per colour frame, in the same order.
    #[schema(value_type = Option<Vec<String>>, format = Binary)]
    depth: Option<Vec<Vec<u8>>>,
    /// Metres per depth unit (default 0.001).
    depth_scale: Option<f64>,
    /// A single frame's resting ring has its centre at this height, m.
    plane_z: Option<f64>,
    /// Frames per second of a flight's frames.
    fps: Option<f64>,
}

/// What an upload carried, parsed.
struct Upload {
    camera: Camera,
    frames: Vec<DynamicImage>,
    depths: Vec<DynamicImage>,
    depth_scale: f64,
    plane_z: Option<f64>,
    fps: Option<f64>,
}

fn number(name: &str, text: &str) -> Result<f64, ApiError> {
    text.trim()
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| ApiError::invalid(format!("`{name}` must be a number (got `{text}`)")))
}

fn decode(name: &str, k: usize, bytes: &Bytes) -> Result<DynamicImage, ApiError> {
    image::load_from_memory(bytes)
        .map_err(|e| ApiError::invalid(format!("{name} {k} is not a readable image: {e}")))
}

async fn read_upload(mut form: Multipart) -> Result<Upload, ApiError> {
    let bad = |e: axum::extract::multipart::MultipartError| {
        ApiError::invalid(format!(
            "the multipart body cannot be read: {}",
            e.body_text()
        ))
    };
    let mut camera = None;
    let (mut frames, mut depths) = (Vec::new(), Vec::new());
    let (mut depth_scale, mut plane_z, mut fps) = (0.001, None, None);
    while let Some(field) = form.next_field().await.map_err(bad)? {
        let name = field.name().unwrap_or_default().to_string();
        let bytes = field.bytes().await.map_err(bad)?;
        let text = || String::from_utf8_lossy(&bytes).into_owned();
        match name.as_str() {
            "camera" => {
                let cam = Camera::from_json(&text())
                    .map_err(|e| ApiError::invalid(format!("camera: {e}")))?;
                camera = Some(cam);
            }
            "frame" => frames.push(decode("frame", frames.len(), &bytes)?),
            "depth" => depths.push(decode("depth frame", depths.len(), &bytes)?),
            "depth_scale" => depth_scale = number(&name, &text())?,
            "plane_z" => plane_z = Some(number(&name, &text())?),
            "fps" => fps = Some(number(&name, &text())?),
            other => {
                return Err(ApiError::invalid(format!(
                    "unknown field `{other}`: the fields are camera, frame, depth, \
                     depth_scale, plane_z and fps"
                )))
            }
        }
        if frames.len() > MAX_FRAMES {
            return Err(ApiError::invalid(format!(
                "more than {MAX_FRAMES} frames in one upload"
            )));
        }
    }
    let camera = camera.ok_or_else(|| ApiError::invalid("the `camera` field is missing"))?;
    if frames.is_empty() {
        return Err(ApiError::invalid(
            "no `frame` field: give at least one frame",
        ));
    }
    if !depths.is_empty() && depths.len() != frames.len() {
        return Err(ApiError::invalid(format!(
            "{} depth frames for {} colour frames: give one per frame or none",
            depths.len(),
            frames.len()
        )));
    }
    Ok(Upload {
        camera,
        frames,
        depths,
        depth_scale,
        plane_z,
        fps,
    })
}

/// The request the detector reads.
fn request(up: &Upload, geometry: Geometry) -> Result<LandingRequest, ApiError> {
    let mut frames = Vec::with_capacity(up.frames.len());
    for (k, f) in up.frames.iter().enumerate() {
        let depth = match up.depths.get(k) {
            Some(DynamicImage::ImageLuma16(d)) => Some((d.clone(), up.depth_scale)),
            Some(other) => {
                return Err(ApiError::invalid(format!(
                    "depth frame {k} must be 16-bit grey, it is {:?}",
                    other.color()
                )))
            }
            None => None,
        };
        frames.push(FrameInput {
            rgb: f.to_rgb8(),
            depth,
        });
    }
    Ok(LandingRequest {
        camera: up.camera.clone(),
        frames,
        plane_z: up.plane_z,
        fps: up.fps,
        geometry,
    })
}

fn ellipse(e: &dammp_vision::detect::EllipsePx) -> EllipsePx {
    EllipsePx {
        cx: e.cx,
        cy: e.cy,
        a: e.a,
        b: e.b,
        angle: e.angle,
    }
}

/// The detector's answer as the API shows it.
pub fn detection(req: &LandingRequest, landing: &Landing) -> FramesDetection {
    let frames = landing
        .frames
        .iter()
        .map(|d| FrameSighting {
            ring: d.ring.as_ref().map(|r| RingInFrame {
                inner: ellipse(&r.inner_px),
                outer: ellipse(&r.outer_px),
                centre_px: [r.centre_px.x, r.centre_px.y],
                centre: [r.centre.x, r.centre.y, r.centre.z],
                confidence: r.confidence,
            }),
            peg_top_px: d.peg.map(|p| [p.top_px.x, p.top_px.y]),
            reason: d.reason.clone(),
        })
        .collect();
    FramesDetection {
        width: req.camera.width,
        height: req.camera.height,
        mode: landing.mode.to_string(),
        fps: req.fps,
        plane_z: req.plane_z,
        with_depth: req.frames.iter().any(|f| f.depth.is_some()),
        ring: landing.ring.as_ref().map(|r| DetectedRing {
            x: r.x,
            y: r.y,
            z: r.z,
            sigma_m: r.sigma_m,
            confidence: r.confidence,
        }),
        target: landing.target.as_ref().map(|t| [t.x, t.y]),
        reason: landing.reason.clone(),
        frames_with_ring: landing.frames_with_ring,
        frames,
        track_px: landing
            .track
            .iter()
            .filter_map(|p| req.camera.project(p).map(|px| [px.x, px.y]))
            .collect(),
    }
}

/// The directory of trial `id`'s frames.
pub fn frames_dir(data: &Path, id: i64) -> PathBuf {
    data.join("frames").join(format!("trial-{id}"))
}

fn io(what: &str, e: impl std::fmt::Display) -> ApiError {
    ApiError::internal(format!("cannot {what}: {e}"))
}

/// Writes the frames, camera and detection into a new directory beside `dir`, to be
/// renamed into place once the landing is stored.
fn write_frames(
    dir: &Path,
    up: &Upload,
    req: &LandingRequest,
    found: &FramesDetection,
) -> Result<PathBuf, ApiError> {
    let parent = dir
        .parent()
        .expect("a trial's frames directory has a parent");
    std::fs::create_dir_all(parent).map_err(|e| io("create the frames directory", e))?;
    let tmp = parent.join(format!(
        ".{}.new-{}",
        dir.file_name().and_then(|n| n.to_str()).unwrap_or("trial"),
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&tmp);
    std::fs::create_dir(&tmp).map_err(|e| io("create the frames directory", e))?;
    let written = (|| {
        for (k, f) in req.frames.iter().enumerate() {
            f.rgb
                .save_with_format(tmp.join(format!("{k}.png")), ImageFormat::Png)
                .map_err(|e| io("write a frame", e))?;
        }
        for (k, d) in up.depths.iter().enumerate() {
            d.save_with_format(tmp.join(format!("depth-{k}.png")), ImageFormat::Png)
                .map_err(|e| io("write a depth frame", e))?;
        }
        let camera = serde_json::to_vec_pretty(&up.camera.to_file()).expect("plain data");
        std::fs::write(tmp.join("camera.json"), camera).map_err(|e| io("write the camera", e))?;
        let found = serde_json::to_vec_pretty(found).expect("plain data");
        std::fs::write(tmp.join("detection.json"), found).map_err(|e| io("write the detection", e))
    })();
    match written {
        Ok(()) => Ok(tmp),
        Err(e) => {
            let _ = std::fs::remove_dir_all(&tmp);
            Err(e)
        }
    }
}

/// Puts the new frames directory in place of the old one.
fn replace_dir(tmp: &Path, dir: &Path) -> Result<(), ApiError> {
    if dir.exists() {
        let old = tmp.with_extension("old");
        let _ = std::fs::remove_dir_all(&old);
        std::fs::rename(dir, &old).map_err(|e| io("replace the old frames", e))?;
        let _ = std::fs::remove_dir_all(&old);
    }
    std::fs::rename(tmp, dir).map_err(|e| io("keep the frames", e))
}

/// Measures a trial's landing from camera frames and stores it with its uncertainty.
///
/// Multipart fields: `camera` (`CAMERA.json`), `frame` (once per frame, in order),
/// optional `depth` (one 16-bit PNG per frame), `depth_scale` (m per unit, default
/// 0.001), `plane_z` (one frame of a resting ring) or `fps` (a flight's frames). A
/// detection without a ring, or less confident than 0.5, is answered 422 with the
/// reason and stores nothing. The frames are kept with the trial.
#[utoipa::path(post, path = "/api/trials/{id}/landing/frames", tag = "trials",
    params(("id" = i64, Path, description = "Trial id")),
    request_body(content = FramesUpload, content_type = "multipart/form-data"),
    security((), ("bearer" = [])),
    responses((status = 200, body = FramesLanding),
              (status = 400, body = super::error::ErrorBody),
              (status = 401, body = super::error::ErrorBody),
              (status = 404, body = super::error::ErrorBody),
              (status = 413, body = super::error::ErrorBody),
              (status = 422, description = "No ring found, or too unsure", body = super::error::ErrorBody)))]
pub async fn import_frames(
    State(state): State<SharedState>,
    UrlPath(id): UrlPath<i64>,
    form: Multipart,
) -> Result<Json<FramesLanding>, ApiError> {
    let upload = read_upload(form).await?;
    let stores = state.stores.clone();
    let scene = state.thrower.setup().scene.clone();
    let data = state.data_dir.clone();
    state
        .blocking(move || {
            if stores.get()?.throw_trial(id)?.is_none() {
                return Err(ApiError::not_found(format!("no trial with id {id}")));
            }
            let req = request(&upload, vision_geometry(&scene))?;
            let landing =
                landing_from_frames(&req).map_err(|e| ApiError::invalid(e.to_string()))?;
            let found = detection(&req, &landing);
            let ring = match &found.ring {
                Some(r) if r.confidence >= MIN_CONFIDENCE => *r,
                Some(r) => {
                    return Err(ApiError::new(
                        StatusCode::UNPROCESSABLE_ENTITY,
                        "not_detected",
                        format!(
                            "the ring was found with confidence {:.2}, below {MIN_CONFIDENCE}: \
                             nothing stored ({} of {} frames show it)",
                            r.confidence,
                            found.frames_with_ring,
                            found.frames.len()
                        ),
                    ))
                }
                None => {
                    return Err(ApiError::new(
                        StatusCode::UNPROCESSABLE_ENTITY,
                        "not_detected",
                        format!(
                            "no landing in the frames: {}; nothing stored",
                            found.reason.as_deref().unwrap_or("the ring was not found")
                        ),
                    ))
                }
            };
            let dir = frames_dir(&data, id);
            let tmp = write_frames(&dir, &upload, &req, &found)?;
            let store = stores.get()?;
            let stored = store.set_measured_landing(id, [ring.x, ring.y], Some(ring.sigma_m));
            if !matches!(stored, Ok(true)) {
                let _ = std::fs::remove_dir_all(&tmp);
            }
            if !stored? {
                return Err(ApiError::not_found(format!("no trial with id {id}")));
            }
            replace_dir(&tmp, &dir)?;
            let (t, _) = store
                .throw_trial(id)?
                .ok_or_else(|| ApiError::not_found(format!("no trial with id {id}")))?;
            let err = (ring.x - t.target[0]).hypot(ring.y - t.target[1]);
            let success = dammp_shared::task::is_success(
                [ring.x, ring.y],
                t.target,
                scene.success_radius_m(),
            );
            Ok(Json(FramesLanding {
                trial: MeasuredTrial {
                    summary: t,
                    measured_error_m: err,
                    measured_success: success,
                },
                detection: found,
            }))
        })
        .await
}

/// What the detector found in a trial's frames (404 when it has none).
#[utoipa::path(get, path = "/api/trials/{id}/frames", tag = "trials",
    params(("id" = i64, Path, description = "Trial id")),
    responses((status = 200, body = FramesDetection), (status = 404, body = super::error::ErrorBody)))]
pub async fn get_frames(
    State(state): State<SharedState>,
    UrlPath(id): UrlPath<i64>,
) -> Result<Json<FramesDetection>, ApiError> {
    let path = frames_dir(&state.data_dir, id).join("detection.json");
    state
        .blocking(move || {
            let text = std::fs::read_to_string(&path)
                .map_err(|_| ApiError::not_found(format!("trial {id} has no camera frames")))?;
            serde_json::from_str(&text)
                .map(Json)
                .map_err(|e| ApiError::internal(format!("trial {id}'s detection is damaged: {e}")))
        })
        .await
}

/// One of a trial's frames as PNG (`{frame}` is `K.png`, K from 0).
#[utoipa::path(get, path = "/api/trials/{id}/frames/{frame}", tag = "trials",
    params(("id" = i64, Path, description = "Trial id"),
           ("frame" = String, Path, description = "`K.png`, the K-th frame from 0")),
    responses((status = 200, description = "The frame", content_type = "image/png"),
              (status = 400, body = super::error::ErrorBody),
              (status = 404, body = super::error::ErrorBody)))]
pub async fn get_frame(
    State(state): State<SharedState>,
    UrlPath((id, frame)): UrlPath<(i64, String)>,
) -> Result<Response, ApiError> {
    let k: usize = frame
        .strip_suffix(".png")
        .and_then(|k| k.parse().ok())
        .filter(|k: &usize| *k < MAX_FRAMES)
        .ok_or_else(|| {
            ApiError::invalid(format!(
                "a frame is named K.png, K a frame number (got `{frame}`)"
            ))
        })?;
    let path = frames_dir(&state.data_dir, id).join(format!("{k}.png"));
    let bytes = state
        .blocking(move || {
            std::fs::read(&path)
                .map_err(|_| ApiError::not_found(format!("trial {id} has no frame {k}")))
        })
        .await?;
    Ok((
        [
            (header::CONTENT_TYPE, "image/png"),
            (header::CACHE_CONTROL, "no-cache"),
        ],
        bytes,
    )
        .into_response())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_read_or_refused_by_name() {
        assert_eq!(number("fps", " 60 ").unwrap(), 60.0);
        let e = number("plane_z", "low").unwrap_err();
        assert!(e.message.contains("`plane_z`"), "{}", e.message);
        assert!(number("fps", "NaN").is_err());
    }

    #[test]
    fn a_trials_frames_have_their_own_directory() {
        let d = frames_dir(Path::new("/data"), 7);
        assert_eq!(d, Path::new("/data/frames/trial-7"));
    }
}
