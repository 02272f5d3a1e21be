//! The `reality` stand-in's landing camera: a fixed camera over the target area that
//! films the end of each flight, and the paper's camera step ([`dammp_vision`]) that
//! measures the landing from those frames. The landing a `reality` throw reports is
//! what the detector found, with its real errors (edges, fits, the track through the
//! peg-top plane, the camera's calibration), and a ring it cannot find has no landing.
//!
//! The camera runs free at its frame rate (the first frame's phase after the release is
//! drawn per throw) and the frames round the ring's crossing of the peg-top plane are
//! rendered by ray casting ([`dammp_vision::render`]: the floor with its clutter, the
//! peg, the ring tilted as it flies, blur and sensor noise). The detector believes the
//! camera stands where its calibration says; the frames are taken from where it really
//! stands, `pose_error_xy_m` away: the calibration offset of the landings.

use std::sync::{Arc, OnceLock};

use nalgebra::{Point3, Vector2, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;

use dammp_shared::scene::SceneConfig;
use dammp_vision::landing::{landing_from_frames, FrameInput, LandingRequest};
use dammp_vision::render::{Look, Renderer, RingPose, Scene};
use dammp_vision::{Camera, Geometry};

/// The sizes the detector looks for: the scene's ring and peg.
pub fn vision_geometry(scene: &SceneConfig) -> Geometry {
    Geometry {
        ring_radius_m: scene.ring.radius_m,
        tube_radius_m: scene.ring.tube_radius_m,
        peg_radius_m: scene.peg.radius_m,
        peg_height_m: scene.peg.height_m,
    }
}

/// The `[camera]` section of `config/reality.toml`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct CameraConfig {
    width: u32,
    height: u32,
    focal_px: f64,
    /// Where the calibration says the camera is, and the point it looks at, m.
    position_m: [f64; 3],
    look_at_m: [f64; 3],
    /// OpenCV's `[k1, k2, p1, p2, k3]`.
    distortion: [f64; 5],
    /// Where it really is, relative to the calibration, world x and y, m.
    pose_error_xy_m: [f64; 2],
    fps: f64,
    /// Frames taken before and after the crossing of the peg-top plane.
    frames_before: usize,
    frames_after: usize,
    /// Sensor noise (8-bit grey levels), optical blur (pixels), the floor's clutter.
    noise: f64,
    blur_px: f64,
    clutter_seed: u64,
    /// Whether a depth frame comes with each colour frame, its noise at 1 m (m) and
    /// scale (m per unit).
    depth: bool,
    depth_noise_at_1m: f64,
    depth_scale_m: f64,
}

impl CameraConfig {
    pub(super) fn fps(&self) -> f64 {
        self.fps
    }

    pub(super) fn frames_after(&self) -> usize {
        self.frames_after
    }

    pub(super) fn is_valid(&self) -> bool {
        let pos = |v: f64| v.is_finite() && v > 0.0;
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        (16..=8192).contains(&self.width)
            && (16..=8192).contains(&self.height)
            && pos(self.focal_px)
            && finite(&self.position_m)
            && finite(&self.look_at_m)
            && self.position_m != self.look_at_m
            && finite(&self.distortion)
            && finite(&self.pose_error_xy_m)
            && pos(self.fps)
            && self.fps <= 1000.0
            && self.frames_before >= 3
            && self.frames_before + self.frames_after <= 120
            && self.noise.is_finite()
            && self.noise >= 0.0
            && self.blur_px.is_finite()
            && (0.0..=5.0).contains(&self.blur_px)
            && self.depth_noise_at_1m.is_finite()
            && self.depth_noise_at_1m >= 0.0
            && pos(self.depth_scale_m)
    }

    fn camera(&self, offset: [f64; 2]) -> Camera {
        let p = self.position_m;
        let eye = Point3::new(p[0] + offset[0], p[1] + offset[1], p[2]);
        let a = self.look_at_m;
        let at = Point3::new(a[0] + offset[0], a[1] + offset[1], a[2]);
        Camera::looking_at(self.width, self.height, self.focal_px, eye, at)
            .with_distortion(self.distortion)
    }
}

/// A landing the camera measured, or why there is none.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Measured {
    /// The detected crossing of the peg-top plane, world x and y, with its stated
    /// standard uncertainty (m).
    Landing {
        xy: [f64; 2],
        sigma_m: f64,
    },
    NotSeen(String),
}

/// The camera and the detector behind it.
#[derive(Debug, Clone)]
pub(super) struct LandingCamera {
    config: CameraConfig,
    geometry: Geometry,
    /// Where the detector believes the camera is.
    believed: Camera,
    /// Where the frames are taken from.
    truth: Camera,
    look: Look,
    /// The floor and its clutter, traced once and shared by every throw.
    floor: Arc<OnceLock<Renderer>>,
}

impl LandingCamera {
    pub(super) fn new(config: &CameraConfig, scene: &SceneConfig) -> Self {
        // The frames come from the true pose; seen through the believed one, a point
        // moves by the pose's error, so the truth is the calibration shifted by it.
        let e = config.pose_error_xy_m;
        Self {
            geometry: vision_geometry(scene),
            believed: config.camera([0.0, 0.0]),
            truth: config.camera([-e[0], -e[1]]),
            look: Look {
                supersample: 2,
                blur_px: config.blur_px,
                noise: config.noise,
                depth_noise_at_1m: config.depth_noise_at_1m,
                seed: 0,
            },
            config: config.clone(),
            floor: Arc::new(OnceLock::new()),
        }
    }

    /// Films the flight `path` (ring centres every `dt_s` from the release, with the
    /// ring's axis at each) whose centre crosses the peg-top plane `t_cross_s` after
    /// the release, next to the peg at `peg`, and measures its landing.
    pub(super) fn measure(
        &self,
        path: &[[f64; 3]],
        axes: &[[f64; 3]],
        dt_s: f64,
        t_cross_s: f64,
        peg: [f64; 2],
        rng: &mut ChaCha8Rng,
    ) -> Measured {
        let c = &self.config;
        let period = 1.0 / c.fps;
        let phase = rng.random_range(0.0..period);
        let end = (path.len().saturating_sub(1)) as f64 * dt_s;
        // The frames from `frames_before` periods before the crossing on, while the
        // path lasts.
        let first = ((t_cross_s - c.frames_before as f64 * period - phase) / period)
            .ceil()
            .max(0.0) as usize;
        let times: Vec<f64> = (first..)
            .map(|k| phase + k as f64 * period)
            .take(c.frames_before + c.frames_after)
            .take_while(|&t| t <= end)
            .collect();
        if times.len() < 3 {
            return Measured::NotSeen(format!(
                "the flight lasted {:.2} s: too short for the camera's frames",
                end
            ));
        }
        let floor = self.floor.get_or_init(|| {
            let scene = Scene {
                ring: None,
                disc: None,
                peg: None,
                clutter: Some(c.clutter_seed),
            };
            Renderer::new(&self.truth, &scene, &self.geometry, &self.look)
        });
        let renderer = floor.with_peg(Some(Vector2::new(peg[0], peg[1])));
        let noise_seed: u64 = rng.random();
        let frames = times
            .iter()
            .enumerate()
            .map(|(k, &t)| {
                let pose = pose_at(path, axes, dt_s, t);
                let frame = renderer.frame(Some(pose), noise_seed.wrapping_add(k as u64));
                let depth = c.depth.then(|| {
                    (
                        frame.depth_png(c.width, c.height, c.depth_scale_m),
                        c.depth_scale_m,
                    )
                });
                FrameInput {
                    rgb: frame.rgb,
                    depth,
                }
            })
            .collect();
        let request = LandingRequest {
            camera: self.believed.clone(),
            frames,
            plane_z: None,
            fps: Some(c.fps),
            geometry: self.geometry,
        };
        match landing_from_frames(&request) {
            Ok(found) => match found.ring {
                Some(r) => Measured::Landing {
                    xy: [r.x, r.y],
                    sigma_m: r.sigma_m,
                },
                None => Measured::NotSeen(
                    found
                        .reason
                        .unwrap_or_else(|| "the ring was not found".into()),
                ),
            },
            Err(e) => Measured::NotSeen(e.to_string()),
        }
    }
}

/// The ring's pose at `t` s after the release, between the path's samples.
fn pose_at(path: &[[f64; 3]], axes: &[[f64; 3]], dt_s: f64, t: f64) -> RingPose {
    let x = (t / dt_s).max(0.0);
    let k = (x.floor() as usize).min(path.len() - 1);
    let k1 = (k + 1).min(path.len() - 1);
    let f = (x - k as f64).clamp(0.0, 1.0);
    let lerp = |a: [f64; 3], b: [f64; 3]| {
        Vector3::new(
            a[0] + f * (b[0] - a[0]),
            a[1] + f * (b[1] - a[1]),
            a[2] + f * (b[2] - a[2]),
        )
    };
    let centre = Point3::from(lerp(path[k], path[k1]));
    let normal = match (axes.get(k), axes.get(k1)) {
        (Some(a), Some(b)) => lerp(*a, *b).try_normalize(1e-9).unwrap_or_else(Vector3::z),
        _ => Vector3::z(),
    };
    RingPose { centre, normal }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn assets_camera() -> (CameraConfig, SceneConfig) {
        let setup = crate::config::Setup::load_default().unwrap();
        let text = std::fs::read_to_string(setup.assets_dir.join("config/reality.toml")).unwrap();
        let table: toml::Table = toml::from_str(&text).unwrap();
        let camera: CameraConfig = table["camera"].clone().try_into().unwrap();
        assert!(camera.is_valid());
        (camera, setup.scene)
    }

    /// A flight's centres and axes, its crossing and the crossing's time.
    type Flight = (Vec<[f64; 3]>, Vec<[f64; 3]>, [f64; 2], f64);

    /// A drag-free flight from a release at `start` with velocity `v`, sampled every
    /// `dt`, the ring tilted 4 degrees; and the true crossing of z = 0.1 and its time.
    fn ballistic(start: [f64; 3], v: [f64; 3], dt: f64) -> Flight {
        let g = 9.81;
        let h = 0.1;
        let (a, b, c) = (-0.5 * g, v[2], start[2] - h);
        let t_cross = (-b - (b * b - 4.0 * a * c).sqrt()) / (2.0 * a);
        let n = ((t_cross + 0.08) / dt).ceil() as usize;
        let at = |t: f64| {
            [
                start[0] + v[0] * t,
                start[1] + v[1] * t,
                start[2] + v[2] * t - 0.5 * g * t * t,
            ]
        };
        let path: Vec<[f64; 3]> = (0..=n).map(|k| at(k as f64 * dt)).collect();
        let tilt = 4f64.to_radians();
        let axes = (0..=n)
            .map(|k| {
                let w = 7.0 * k as f64 * dt;
                [tilt.sin() * w.cos(), tilt.sin() * w.sin(), tilt.cos()]
            })
            .collect();
        let cross = at(t_cross);
        (path, axes, [cross[0], cross[1]], t_cross)
    }

    #[test]
    fn the_camera_measures_the_crossing_through_its_calibration_error() {
        let (config, scene) = assets_camera();
        let camera = LandingCamera::new(&config, &scene);
        let dt = 1.0 / 240.0;
        let e = config.pose_error_xy_m;
        for (seed, v) in [(1u64, [3.2, 0.3, 2.0]), (2, [3.6, -0.5, 1.2])] {
            let (path, axes, cross, t) = ballistic([0.4, 0.0, 0.9], v, dt);
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let peg = [cross[0] + 0.05, cross[1]];
            let Measured::Landing { xy, sigma_m } =
                camera.measure(&path, &axes, dt, t, peg, &mut rng)
            else {
                panic!("flight {seed} not seen");
            };
            let off = (xy[0] - (cross[0] + e[0])).hypot(xy[1] - (cross[1] + e[1]));
            assert!(
                off < 0.01,
                "flight {seed}: {xy:?} vs {cross:?} + {e:?}: {off}"
            );
            assert!(sigma_m > 0.0 && sigma_m < 0.02, "{sigma_m}");
            // The same dice, the same measurement.
            let mut again = ChaCha8Rng::seed_from_u64(seed);
            assert_eq!(
                camera.measure(&path, &axes, dt, t, peg, &mut again),
                Measured::Landing { xy, sigma_m }
            );
        }
    }

    #[test]
    fn a_ring_the_camera_cannot_see_has_no_landing() {
        let (config, scene) = assets_camera();
        let camera = LandingCamera::new(&config, &scene);
        let dt = 1.0 / 240.0;
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        // Far behind the arm, out of the camera's view.
        let (path, axes, cross, t) = ballistic([0.0, 0.0, 0.9], [-2.5, 0.0, 1.5], dt);
        match camera.measure(&path, &axes, dt, t, [1.8, 0.0], &mut rng) {
            Measured::NotSeen(reason) => assert!(!reason.is_empty()),
            m => panic!("a ring at {cross:?} was measured: {m:?}"),
        }
        // A flight cut short before the camera has frames of it.
        let short = &path[..2];
        assert!(matches!(
            camera.measure(short, &axes[..2], dt, t, [1.8, 0.0], &mut rng),
            Measured::NotSeen(_)
        ));
    }

    #[test]
    fn a_pose_between_samples_is_interpolated_and_its_axis_normalized() {
        let path = [[0.0, 0.0, 1.0], [0.1, 0.0, 0.9]];
        let axes = [[0.0, 0.0, 1.0], [0.0, 1.0, 0.0]];
        let p = pose_at(&path, &axes, 0.01, 0.005);
        assert!((p.centre - Point3::new(0.05, 0.0, 0.95)).norm() < 1e-12);
        assert!((p.normal.norm() - 1.0).abs() < 1e-12);
        assert!((p.normal.y - p.normal.z).abs() < 1e-12);
        // Past the end: the last sample.
        let q = pose_at(&path, &axes, 0.01, 1.0);
        assert_eq!(q.centre, Point3::new(0.1, 0.0, 0.9));
    }
}
