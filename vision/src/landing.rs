//! The landing from camera frames, in one of two modes:
//!
//! - **plane**: one frame of a ring lying flat with its centre at a known height
//!   (`plane_z`): the centre is the back-projected circle's on that plane.
//! - **track**: a sequence of frames of the ring's flight (`fps` apart). Each frame
//!   gives the ray to the ring's centre (precise: the back-projected conic's centre)
//!   and its range (from the ring's size, or from the depth frame along the ring when
//!   one is given, far less noisy). A quadratic track in time is fitted to them by
//!   weighted least squares (across each ray weighted by the centre's uncertainty, along
//!   it by the range's; soft priors hold the acceleration near gravity), and its
//!   descending crossing of the peg-top plane z = 0.1 m is the landing the success rule
//!   uses. Its uncertainty comes from the fit's covariance and the crossing time's.

use image::{ImageBuffer, Luma, RgbImage};
use nalgebra::{DMatrix, DVector, Matrix3, Point3, Vector2, Vector3};
use serde::Serialize;

use crate::camera::Camera;
use crate::detect::{detect_frame, FrameDetection, Plane};
use crate::Geometry;

/// A 16-bit depth frame: the camera z of each pixel in units of a scale.
pub type DepthImage = ImageBuffer<Luma<u16>, Vec<u16>>;

/// One camera frame and, optionally, its 16-bit depth (camera z) in units of `scale` m.
#[derive(Debug, Clone)]
pub struct FrameInput {
    pub rgb: RgbImage,
    pub depth: Option<(DepthImage, f64)>,
}

/// What to detect the landing from.
#[derive(Debug, Clone)]
pub struct LandingRequest {
    pub camera: Camera,
    pub frames: Vec<FrameInput>,
    /// The plane of a resting ring's centre (single-frame mode).
    pub plane_z: Option<f64>,
    /// Frames per second of a sequence.
    pub fps: Option<f64>,
    pub geometry: Geometry,
}

/// The ring's landing.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct RingLanding {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub sigma_m: f64,
    pub confidence: f64,
}

/// The peg's axis.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct TargetSighting {
    pub x: f64,
    pub y: f64,
}

/// `dammp detect-landing`'s answer.
#[derive(Debug, Clone, Serialize)]
pub struct Landing {
    pub ring: Option<RingLanding>,
    pub target: Option<TargetSighting>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// `plane` or `track`.
    pub mode: &'static str,
    /// Frames in which the ring was seen.
    pub frames_with_ring: usize,
    /// Each frame's detection (for overlays).
    #[serde(skip)]
    pub frames: Vec<FrameDetection>,
    /// The fitted track (track mode): the ring's centre from the first frame it was
    /// seen in to the crossing, every half frame interval (for overlays).
    #[serde(skip)]
    pub track: Vec<Point3<f64>>,
}

/// Input that cannot be used.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum LandingError {
    #[error("{0}")]
    Invalid(String),
}

fn invalid(msg: impl Into<String>) -> LandingError {
    LandingError::Invalid(msg.into())
}

fn check(req: &LandingRequest) -> Result<(), LandingError> {
    if req.frames.is_empty() {
        return Err(invalid("no frame given"));
    }
    let (w, h) = (req.camera.width, req.camera.height);
    for (k, f) in req.frames.iter().enumerate() {
        if f.rgb.dimensions() != (w, h) {
            return Err(invalid(format!(
                "frame {k} is {}x{}, the camera's frames are {w}x{h}",
                f.rgb.width(),
                f.rgb.height()
            )));
        }
        if let Some((d, scale)) = &f.depth {
            if d.dimensions() != (w, h) {
                return Err(invalid(format!(
                    "depth frame {k} is {}x{}, the camera's frames are {w}x{h}",
                    d.width(),
                    d.height()
                )));
            }
            if !(scale.is_finite() && *scale > 0.0) {
                return Err(invalid(
                    "the depth scale must be a positive number of metres per unit",
                ));
            }
        }
    }
    match (req.frames.len(), req.plane_z, req.fps) {
        (1, Some(z), _) if z.is_finite() && (-1.0..=3.0).contains(&z) => Ok(()),
        (1, Some(z), _) => Err(invalid(format!("--plane-z {z} is outside -1..=3 m"))),
        (1, None, _) => Err(invalid(
            "one frame needs --plane-z (the height of the resting ring's centre); a ring in \
             flight needs a sequence of frames with --fps",
        )),
        (_, Some(_), _) => Err(invalid(
            "--plane-z is for a single frame of a resting ring; a sequence is a flight (give --fps)",
        )),
        (n, None, Some(f)) if f.is_finite() && f > 0.0 && f <= 10_000.0 && n >= 3 => Ok(()),
        (_, None, Some(f)) if !(f.is_finite() && f > 0.0 && f <= 10_000.0) => {
            Err(invalid(format!("--fps {f} must be in (0, 10000]")))
        }
        (_, None, Some(_)) => Err(invalid("a flight needs at least 3 frames")),
        (_, None, None) => Err(invalid("a sequence of frames needs --fps")),
    }
}

fn target(frames: &[FrameDetection]) -> Option<TargetSighting> {
    let mut xs: Vec<Vector2<f64>> = frames.iter().filter_map(|f| f.peg.map(|p| p.xy)).collect();
    if xs.is_empty() {
        return None;
    }
    xs.sort_by(|a, b| a.x.total_cmp(&b.x));
    let m = xs[xs.len() / 2];
    Some(TargetSighting { x: m.x, y: m.y })
}

/// Detects the landing from frames.
pub fn landing_from_frames(req: &LandingRequest) -> Result<Landing, LandingError> {
    check(req)?;
    let g = &req.geometry;
    if let Some(z) = req.plane_z {
        let d = detect_frame(&req.camera, &req.frames[0].rgb, g, Plane::Known(z));
        let ring = d.ring.as_ref().map(|r| RingLanding {
            x: r.centre.x,
            y: r.centre.y,
            z: r.centre.z,
            sigma_m: r.sigma_m,
            confidence: r.confidence,
        });
        return Ok(Landing {
            target: target(std::slice::from_ref(&d)),
            frames_with_ring: usize::from(ring.is_some()),
            ring,
            reason: d.reason.clone(),
            mode: "plane",
            frames: vec![d],
            track: Vec::new(),
        });
    }
    let fps = req.fps.expect("checked");
    let frames: Vec<FrameDetection> = req
        .frames
        .iter()
        .map(|f| detect_frame(&req.camera, &f.rgb, g, Plane::Free))
        .collect();
    let mut obs = Vec::new();
    for (k, (d, f)) in frames.iter().zip(&req.frames).enumerate() {
        let Some(ring) = &d.ring else { continue };
        if ring.size_height_m < LANDED_BELOW_M && f.depth.is_none() {
            // Down on the floor: what follows is no longer the flight.
            break;
        }
        let o = req.camera.centre();
        let dir = (ring.centre - o).normalize();
        let mut range = (ring.centre - o).norm();
        let dz = dir.z.abs().max(0.05);
        let mut range_sigma = ring.size_height_sigma_m / dz;
        if let Some((depth, scale)) = &f.depth {
            if let Some((r, s)) = range_from_depth(&req.camera, ring, depth, *scale, g) {
                // Both ranges, by their weights.
                let (w1, w2) = (range_sigma.powi(-2), s.powi(-2));
                range = (range * w1 + r * w2) / (w1 + w2);
                range_sigma = (w1 + w2).powf(-0.5);
                if (o + dir * r).z < LANDED_BELOW_M {
                    break;
                }
            }
        }
        obs.push(Observation {
            t: k as f64 / fps,
            point: o + dir * range,
            dir,
            across_sigma: ring.ray_sigma_m.max(1e-4),
            along_sigma: range_sigma.max(1e-3),
            confidence: ring.confidence,
        });
    }
    let target = target(&frames);
    let n_seen = obs.len();
    let answer = |ring, reason: Option<String>, frames, track| Landing {
        ring,
        target: target.clone(),
        reason,
        mode: "track",
        frames_with_ring: n_seen,
        frames,
        track,
    };
    if obs.len() < 3 {
        return Ok(answer(
            None,
            Some(format!(
                "the ring was seen in {} of {} frames; a track needs 3",
                obs.len(),
                frames.len()
            )),
            frames,
            Vec::new(),
        ));
    }
    match crossing(&obs, g.peg_height_m, 0.5 / fps) {
        Ok((ring, track)) => Ok(answer(Some(ring), None, frames, track)),
        Err(reason) => Ok(answer(None, Some(reason), frames, Vec::new())),
    }
}

/// The ring's range along its centre's ray from the depth frame: the median camera z
/// of points spread evenly round the ring's circle (their mean z is the centre's).
fn range_from_depth(
    cam: &Camera,
    ring: &crate::detect::RingSighting,
    depth: &DepthImage,
    scale: f64,
    g: &Geometry,
) -> Option<(f64, f64)> {
    let rot = cam.world_from_camera.rotation;
    let centre_cam = cam.world_from_camera.inverse_transform_point(&ring.centre);
    let mut zs = Vec::new();
    for i in 0..72 {
        let a = i as f64 / 72.0 * std::f64::consts::TAU;
        let p = ring.centre + Vector3::new(a.cos(), a.sin(), 0.0) * g.ring_radius_m;
        let Some(px) = cam.project(&p) else { continue };
        let (u, v) = (px.x.round(), px.y.round());
        if u < 0.0 || v < 0.0 || u >= cam.width as f64 || v >= cam.height as f64 {
            continue;
        }
        let d = depth.get_pixel(u as u32, v as u32).0[0];
        if d == 0 {
            continue;
        }
        let z_point = cam.world_from_camera.inverse_transform_point(&p).z;
        // The pixel sees the tube's surface, one tube radius nearer along the ray than
        // the circle through the tube's middle; then the circle's own geometry moves
        // the point's depth to the centre's.
        let ray_z = (p - cam.centre()).normalize();
        let ray_z = (rot.inverse() * ray_z).z;
        zs.push(d as f64 * scale + g.tube_radius_m * ray_z - (z_point - centre_cam.z));
    }
    if zs.len() < 12 {
        return None;
    }
    zs.sort_by(f64::total_cmp);
    let z = zs[zs.len() / 2];
    let mad = {
        let mut dev: Vec<f64> = zs.iter().map(|v| (v - z).abs()).collect();
        dev.sort_by(f64::total_cmp);
        dev[dev.len() / 2]
    };
    let dir_cam = rot.inverse() * (ring.centre - cam.centre()).normalize();
    if dir_cam.z <= 1e-6 {
        return None;
    }
    let sigma = (1.4826 * mad * 1.25 / (zs.len() as f64).sqrt()).max(scale) / dir_cam.z;
    Some((z / dir_cam.z, sigma))
}

struct Observation {
    t: f64,
    point: Point3<f64>,
    dir: Vector3<f64>,
    across_sigma: f64,
    along_sigma: f64,
    confidence: f64,
}

/// Gravity, m/s^2, and how far drag may move the track's acceleration from it.
const GRAVITY: f64 = 9.81;
const ACCEL_PRIOR_SIGMA: f64 = 4.0;
/// A ring whose centre is lower than this (m) is down on the floor: the frames from
/// there on are not the flight.
const LANDED_BELOW_M: f64 = 0.04;

/// Fits `p(t) = a + b t + c t^2` and answers its descending crossing of z = `h`, with
/// the track from the first observation to the crossing every `step` seconds.
fn crossing(
    obs: &[Observation],
    h: f64,
    step: f64,
) -> Result<(RingLanding, Vec<Point3<f64>>), String> {
    let (params, cov) = fit_track(obs)?;
    let at = |t: f64, axis: usize| params[axis] + params[3 + axis] * t + params[6 + axis] * t * t;
    let vel = |t: f64, axis: usize| params[3 + axis] + 2.0 * params[6 + axis] * t;
    // Roots of c t^2 + b t + (a - h) = 0, descending.
    let (a, b, c) = (params[2] - h, params[5], params[8]);
    let roots: Vec<f64> = if c.abs() < 1e-12 {
        vec![-a / b]
    } else {
        let disc = b * b - 4.0 * c * a;
        if disc < 0.0 {
            vec![]
        } else {
            vec![
                (-b - disc.sqrt()) / (2.0 * c),
                (-b + disc.sqrt()) / (2.0 * c),
            ]
        }
    };
    let (t0, t1) = (obs[0].t, obs[obs.len() - 1].t);
    let span = (t1 - t0).max(1e-3);
    let t = roots
        .into_iter()
        .filter(|&t| t.is_finite() && vel(t, 2) < 0.0 && t > t0 - 0.5 * span && t < t1 + 0.5 * span)
        .min_by(|x, y| x.total_cmp(y))
        .ok_or_else(|| {
            format!("the ring's track does not come down through z = {h} m near the frames' times")
        })?;
    let basis = |t: f64, axis: usize| {
        let mut j = DVector::zeros(9);
        j[axis] = 1.0;
        j[3 + axis] = t;
        j[6 + axis] = t * t;
        j
    };
    let var = |axis: usize| {
        let j = basis(t, axis);
        (j.transpose() * &cov * &j)[(0, 0)]
    };
    let vz = vel(t, 2);
    let sigma_t2 = var(2) / (vz * vz);
    let vxy2 = vel(t, 0).powi(2) + vel(t, 1).powi(2);
    let sigma = (0.5 * (var(0) + var(1)) + vxy2 * sigma_t2).sqrt();
    let confidence = obs.iter().map(|o| o.confidence).sum::<f64>() / obs.len() as f64
        * (obs.len() as f64 / 6.0).min(1.0);
    let samples = (((t - t0) / step).ceil().max(0.0) as usize).min(10_000);
    let track = (0..=samples)
        .map(|k| {
            let tk = (t0 + k as f64 * step).min(t);
            Point3::new(at(tk, 0), at(tk, 1), at(tk, 2))
        })
        .collect();
    let ring = RingLanding {
        x: at(t, 0),
        y: at(t, 1),
        z: h,
        sigma_m: sigma,
        confidence,
    };
    Ok((ring, track))
}

/// Weighted least squares of the quadratic track: three rows per frame (the offset
/// across the ray and along it, each over its uncertainty) and priors on the
/// acceleration. Answers the parameters (a, b, c per axis) and their covariance.
fn fit_track(obs: &[Observation]) -> Result<(DVector<f64>, DMatrix<f64>), String> {
    let rows = 3 * obs.len() + 3;
    let mut a = DMatrix::zeros(rows, 9);
    let mut y = DVector::zeros(rows);
    let mut r = 0;
    for o in obs {
        // Whitening: W = (I - d d^T) / sigma_across + d d^T / sigma_along.
        let d = o.dir;
        let w = (Matrix3::identity() - d * d.transpose()) / o.across_sigma
            + d * d.transpose() / o.along_sigma;
        for i in 0..3 {
            for axis in 0..3 {
                let wi = w[(i, axis)];
                a[(r + i, axis)] += wi;
                a[(r + i, 3 + axis)] += wi * o.t;
                a[(r + i, 6 + axis)] += wi * o.t * o.t;
            }
            y[r + i] = (w.row(i) * o.point.coords)[(0, 0)];
        }
        r += 3;
    }
    for (axis, mean) in [(0, 0.0), (1, 0.0), (2, -GRAVITY / 2.0)] {
        let s = ACCEL_PRIOR_SIGMA / 2.0;
        a[(r, 6 + axis)] = 1.0 / s;
        y[r] = mean / s;
        r += 1;
    }
    let ata = a.transpose() * &a;
    let cov = ata
        .clone()
        .try_inverse()
        .ok_or("the frames do not determine a track (too few, or all at one time)")?;
    let params = &cov * (a.transpose() * y);
    Ok((params, cov))
}
