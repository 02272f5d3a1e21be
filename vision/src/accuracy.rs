//! The detector against ground truth: seeded random placements of a resting ring and
//! flights of a ring through the peg-top plane, rendered and detected, with the errors
//! summarized. `dammp bench detect` and the crate's tests run these.

use nalgebra::{Point3, Vector2, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use crate::camera::Camera;
use crate::landing::{landing_from_frames, FrameInput, LandingRequest};
use crate::render::{Look, Renderer, RingPose, Scene};
use crate::Geometry;

/// Targets the camera must serve: distance from the base axis and bearing.
pub const TARGET_RANGE_M: (f64, f64) = (1.0, 2.5);
pub const TARGET_BEARING_DEG: f64 = 30.0;

/// A resting ring near a peg.
#[derive(Debug, Clone, Copy)]
pub struct Placement {
    pub ring: Point3<f64>,
    pub peg: Vector2<f64>,
    pub seed: u64,
}

/// A peg at 1.0-2.5 m within +-30 degrees, and a point within 0.2 m of it.
fn near_target(rng: &mut ChaCha8Rng) -> (Vector2<f64>, Vector2<f64>) {
    let r = rng.random_range(TARGET_RANGE_M.0..TARGET_RANGE_M.1);
    let a = rng
        .random_range(-TARGET_BEARING_DEG..TARGET_BEARING_DEG)
        .to_radians();
    let peg = Vector2::new(r * a.cos(), r * a.sin());
    let d = rng.random_range(0.0..0.2);
    let b = rng.random_range(0.0..std::f64::consts::TAU);
    (peg, peg + d * Vector2::new(b.cos(), b.sin()))
}

/// `n` placements: a peg at 1.0-2.5 m within +-30 degrees, the ring lying flat within
/// 0.2 m of it (ringers among them).
pub fn placements(seed: u64, n: usize, g: &Geometry) -> Vec<Placement> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let (peg, c) = near_target(&mut rng);
            Placement {
                ring: Point3::new(c.x, c.y, g.tube_radius_m),
                peg,
                seed: rng.random(),
            }
        })
        .collect()
}

/// A flight of the ring through the peg-top plane, sampled at a frame rate.
#[derive(Debug, Clone)]
pub struct Flight {
    pub peg: Vector2<f64>,
    /// Where the centre crosses the peg-top plane going down.
    pub crossing: Point3<f64>,
    /// The ring's pose in each frame.
    pub poses: Vec<RingPose>,
    pub seed: u64,
}

/// Drag of the simulated flights, as `sim` applies it: dv/dt = -d v (1 + |v|).
const DRAG: f64 = 0.1;

/// `n` flights, each `frames` frames at `fps` ending shortly after the crossing: the
/// crossing within 0.2 m of a peg at 1.0-2.5 m, arriving outwards at 3-5 m/s and
/// coming down at 2-4 m/s, with drag, the ring wobbling up to 6 degrees off level.
pub fn flights(seed: u64, n: usize, frames: usize, fps: f64, g: &Geometry) -> Vec<Flight> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let (peg, c) = near_target(&mut rng);
            let crossing = Point3::new(c.x, c.y, g.peg_height_m);
            let out = c.normalize();
            let speed = rng.random_range(3.0..5.0);
            let sink = rng.random_range(2.0..4.0);
            let v_cross = Vector3::new(out.x * speed, out.y * speed, -sink);
            // The crossing falls between two frames.
            let after = rng.random_range(1..4) as f64 / fps + rng.random_range(0.0..1.0) / fps;
            let tilt = rng.random_range(0.0..6.0f64).to_radians();
            let spin = rng.random_range(5.0..9.0);
            let phase = rng.random_range(0.0..std::f64::consts::TAU);
            // Integrate from the crossing backwards and forwards in small steps.
            let dt = 1e-4;
            let state_at = |t: f64| {
                let (mut p, mut v) = (crossing, v_cross);
                let steps = (t.abs() / dt).round() as usize;
                let h = dt * t.signum();
                for _ in 0..steps {
                    let acc = Vector3::new(0.0, 0.0, -9.81) - DRAG * v * (1.0 + v.norm());
                    v += acc * h;
                    p += v * h;
                }
                p.z = p.z.max(g.tube_radius_m);
                p
            };
            let poses = (0..frames)
                .map(|k| {
                    let t = k as f64 / fps - ((frames - 1) as f64 / fps - after);
                    let w = phase + spin * t;
                    let normal =
                        Vector3::new(tilt.sin() * w.cos(), tilt.sin() * w.sin(), tilt.cos());
                    RingPose {
                        centre: state_at(t),
                        normal,
                    }
                })
                .collect();
            Flight {
                peg,
                crossing,
                poses,
                seed: rng.random(),
            }
        })
        .collect()
}

/// Errors of a set of detections.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ErrorSummary {
    pub cases: usize,
    /// Cases the detector answered with a ring.
    pub found: usize,
    pub median_m: f64,
    pub p95_m: f64,
    pub max_m: f64,
    /// Median of error / sigma_m: about 0.83 when sigma_m is the RMS error (a
    /// two-dimensional normal error's distance).
    pub median_error_over_sigma: f64,
    /// Median distance, on the ring's plane, between the back-projected centre of the
    /// image ellipses and the circle's centre (what reading the ellipse's centre would
    /// have cost; single frames only).
    pub median_ellipse_centre_offset_m: Option<f64>,
}

fn summarize(errors: &[(f64, f64)], cases: usize, mut offsets: Vec<f64>) -> ErrorSummary {
    offsets.retain(|v| v.is_finite());
    offsets.sort_by(f64::total_cmp);
    let mut e: Vec<f64> = errors.iter().map(|x| x.0).collect();
    e.sort_by(f64::total_cmp);
    let mut z: Vec<f64> = errors.iter().map(|x| x.0 / x.1.max(1e-9)).collect();
    z.sort_by(f64::total_cmp);
    let q = |v: &[f64], f: f64| {
        if v.is_empty() {
            f64::NAN
        } else {
            v[((v.len() - 1) as f64 * f).round() as usize]
        }
    };
    ErrorSummary {
        cases,
        found: errors.len(),
        median_m: q(&e, 0.5),
        p95_m: q(&e, 0.95),
        max_m: e.last().copied().unwrap_or(f64::NAN),
        median_error_over_sigma: q(&z, 0.5),
        median_ellipse_centre_offset_m: (!offsets.is_empty()).then(|| q(&offsets, 0.5)),
    }
}

/// Renders and detects each placement in single-frame mode; the horizontal error of
/// each found ring and its stated sigma.
pub fn single_frame(
    cam: &Camera,
    placements: &[Placement],
    g: &Geometry,
    look: &Look,
) -> ErrorSummary {
    let found: Vec<(f64, f64, f64)> = placements
        .iter()
        .filter_map(|p| {
            let scene = Scene {
                ring: Some(RingPose::flat(p.ring)),
                disc: None,
                peg: Some(p.peg),
                clutter: Some(p.seed),
            };
            let frame = Renderer::new(cam, &scene, g, look).frame(scene.ring, p.seed);
            let req = LandingRequest {
                camera: cam.clone(),
                frames: vec![FrameInput {
                    rgb: frame.rgb,
                    depth: None,
                }],
                plane_z: Some(p.ring.z),
                fps: None,
                geometry: *g,
            };
            let landing = landing_from_frames(&req).ok()?;
            let offset = landing.frames[0]
                .ring
                .as_ref()
                .map_or(f64::NAN, |r| r.ellipse_centre_offset_m);
            let ring = landing.ring?;
            Some((
                (ring.x - p.ring.x).hypot(ring.y - p.ring.y),
                ring.sigma_m,
                offset,
            ))
        })
        .collect();
    let errors: Vec<(f64, f64)> = found.iter().map(|f| (f.0, f.1)).collect();
    summarize(
        &errors,
        placements.len(),
        found.iter().map(|f| f.2).collect(),
    )
}

/// Renders each flight's frames and detects its crossing of the peg-top plane, with or
/// without depth frames; the horizontal error of each and its stated sigma.
pub fn tracks(
    cam: &Camera,
    flights: &[Flight],
    fps: f64,
    depth: bool,
    g: &Geometry,
    look: &Look,
) -> ErrorSummary {
    let scale = 0.001;
    let errors: Vec<(f64, f64)> = flights
        .iter()
        .filter_map(|f| {
            let scene = Scene {
                ring: None,
                disc: None,
                peg: Some(f.peg),
                clutter: Some(f.seed),
            };
            let renderer = Renderer::new(cam, &scene, g, look);
            let frames = f
                .poses
                .iter()
                .enumerate()
                .map(|(k, pose)| {
                    let fr = renderer.frame(Some(*pose), f.seed.wrapping_add(k as u64));
                    let d = depth.then(|| (fr.depth_png(cam.width, cam.height, scale), scale));
                    FrameInput {
                        rgb: fr.rgb,
                        depth: d,
                    }
                })
                .collect();
            let req = LandingRequest {
                camera: cam.clone(),
                frames,
                plane_z: None,
                fps: Some(fps),
                geometry: *g,
            };
            let ring = landing_from_frames(&req).ok()?.ring?;
            Some((
                (ring.x - f.crossing.x).hypot(ring.y - f.crossing.y),
                ring.sigma_m,
            ))
        })
        .collect();
    summarize(&errors, flights.len(), Vec::new())
}
