//! Frames of the throwing scene as a camera sees them, by ray casting: the floor with
//! its clutter (tape, marks, discs of other sizes), the peg, the ring (a torus), and for
//! tests a solid disc of the ring's size. Then the camera's blur and sensor noise. The
//! detector's ground-truth tests and the `reality` stand-in read these frames.

use image::{ImageBuffer, Luma, Rgb, RgbImage};
use nalgebra::{Point3, Vector2, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use rayon::prelude::*;

use crate::camera::Camera;
use crate::Geometry;

/// The ring: its centre and the normal of its plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RingPose {
    pub centre: Point3<f64>,
    pub normal: Vector3<f64>,
}

impl RingPose {
    /// A ring lying flat with its centre at `centre`.
    pub fn flat(centre: Point3<f64>) -> Self {
        Self {
            centre,
            normal: Vector3::z(),
        }
    }
}

/// What is in front of the camera.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Scene {
    pub ring: Option<RingPose>,
    /// A solid disc of the ring's outer size lying flat, centred here (a decoy).
    pub disc: Option<Point3<f64>>,
    /// The peg's axis on the floor.
    pub peg: Option<Vector2<f64>>,
    /// Seed of the floor's clutter; `None` for a bare floor.
    pub clutter: Option<u64>,
}

/// How the frame is made: sub-pixel samples, optical blur, sensor noise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Look {
    /// Samples per pixel along each axis.
    pub supersample: u32,
    /// Gaussian blur, pixels (0: none).
    pub blur_px: f64,
    /// Sensor noise, standard deviation in 8-bit grey levels.
    pub noise: f64,
    /// Depth noise at 1 m, metres (it grows with the square of the depth).
    pub depth_noise_at_1m: f64,
    pub seed: u64,
}

impl Default for Look {
    fn default() -> Self {
        Self {
            supersample: 2,
            blur_px: 0.7,
            noise: 3.0,
            depth_noise_at_1m: 0.002,
            seed: 1,
        }
    }
}

/// A rendered frame: colour and depth (the camera's z of what each pixel sees, metres;
/// 0 where nothing is hit).
#[derive(Debug, Clone)]
pub struct Frame {
    pub rgb: RgbImage,
    pub depth_m: Vec<f32>,
}

impl Frame {
    /// The depth as a 16-bit image of `scale` metres per unit (RealSense: 0.001).
    pub fn depth_png(
        &self,
        width: u32,
        height: u32,
        scale: f64,
    ) -> ImageBuffer<Luma<u16>, Vec<u16>> {
        ImageBuffer::from_fn(width, height, |x, y| {
            let d = self.depth_m[(y * width + x) as usize] as f64 / scale;
            Luma([d.round().clamp(0.0, 65535.0) as u16])
        })
    }
}

const FLOOR: [f64; 3] = [0.52, 0.52, 0.50];
/// The ring's colour (a bright plastic toss ring).
pub const RING_RGB: [f64; 3] = [0.95, 0.78, 0.15];
/// The peg's colour: painted red, so that the detector finds it by colour.
pub const PEG_RGB: [f64; 3] = [0.80, 0.10, 0.08];

#[derive(Debug, Clone)]
enum Mark {
    Strip {
        a: Vector2<f64>,
        b: Vector2<f64>,
        half_width: f64,
        rgb: [f64; 3],
    },
    Spot {
        c: Vector2<f64>,
        r: f64,
        rgb: [f64; 3],
    },
}

fn clutter(seed: u64) -> Vec<Mark> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x005e_edc1_u64);
    let mut marks = Vec::new();
    let grey = |rng: &mut ChaCha8Rng| {
        let g = rng.random_range(0.15..0.9);
        let tint = rng.random_range(-0.05..0.05);
        [g + tint, g, g - tint]
    };
    for _ in 0..10 {
        let a = Vector2::new(rng.random_range(0.3..3.2), rng.random_range(-2.0..2.0));
        let len = rng.random_range(0.2..1.2);
        let ang: f64 = rng.random_range(0.0..std::f64::consts::PI);
        let rgb = grey(&mut rng);
        marks.push(Mark::Strip {
            a,
            b: a + len * Vector2::new(ang.cos(), ang.sin()),
            half_width: rng.random_range(0.008..0.03),
            rgb,
        });
    }
    for _ in 0..14 {
        // Round marks of other sizes than the ring's (0.07-0.08 m edges).
        let r = if rng.random_bool(0.5) {
            rng.random_range(0.01..0.045)
        } else {
            rng.random_range(0.11..0.2)
        };
        let rgb = grey(&mut rng);
        marks.push(Mark::Spot {
            c: Vector2::new(rng.random_range(0.3..3.2), rng.random_range(-2.0..2.0)),
            r,
            rgb,
        });
    }
    marks
}

fn floor_rgb(p: Vector2<f64>, marks: &[Mark]) -> [f64; 3] {
    let mut rgb = FLOOR;
    for m in marks {
        match m {
            Mark::Strip {
                a,
                b,
                half_width,
                rgb: c,
            } => {
                let ab = b - a;
                let t = ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
                if (p - (a + ab * t)).norm() < *half_width {
                    rgb = *c;
                }
            }
            Mark::Spot { c, r, rgb: col } => {
                if (p - c).norm() < *r {
                    rgb = *col;
                }
            }
        }
    }
    // A gentle texture so that the floor is not flat grey.
    let tex = 0.02 * ((p.x * 37.0).sin() * (p.y * 29.0).cos());
    [rgb[0] + tex, rgb[1] + tex, rgb[2] + tex]
}

struct Hit {
    t: f64,
    normal: Vector3<f64>,
    rgb: [f64; 3],
}

fn nearest(a: Option<Hit>, b: Option<Hit>) -> Option<Hit> {
    match (a, b) {
        (Some(a), Some(b)) => Some(if a.t <= b.t { a } else { b }),
        (a, b) => a.or(b),
    }
}

/// A vertical cylinder of radius `r` on the axis (x, y), z in [z0, z1], with its caps.
fn cylinder(
    o: &Point3<f64>,
    d: &Vector3<f64>,
    axis: Vector2<f64>,
    r: f64,
    z0: f64,
    z1: f64,
    rgb: [f64; 3],
) -> Option<Hit> {
    let mut best: Option<Hit> = None;
    let (ox, oy) = (o.x - axis.x, o.y - axis.y);
    let a = d.x * d.x + d.y * d.y;
    if a > 1e-15 {
        let b = ox * d.x + oy * d.y;
        let c = ox * ox + oy * oy - r * r;
        let disc = b * b - a * c;
        if disc >= 0.0 {
            let t = (-b - disc.sqrt()) / a;
            let z = o.z + t * d.z;
            if t > 0.0 && (z0..=z1).contains(&z) {
                let p = o + d * t;
                let n = Vector3::new(p.x - axis.x, p.y - axis.y, 0.0).normalize();
                best = Some(Hit { t, normal: n, rgb });
            }
        }
    }
    for (zc, nz) in [(z1, 1.0), (z0, -1.0)] {
        if d.z.abs() > 1e-15 {
            let t = (zc - o.z) / d.z;
            let p = o + d * t;
            if t > 0.0 && (p.x - axis.x).hypot(p.y - axis.y) <= r {
                best = nearest(
                    best,
                    Some(Hit {
                        t,
                        normal: Vector3::new(0.0, 0.0, nz),
                        rgb,
                    }),
                );
            }
        }
    }
    best
}

/// The torus of the ring by sphere tracing its distance function in the ring's frame.
fn torus(o: &Point3<f64>, d: &Vector3<f64>, pose: &RingPose, g: &Geometry) -> Option<Hit> {
    let n = pose.normal.normalize();
    let (u, v) = crate::pose::plane_basis(&n);
    let to_local = |p: Vector3<f64>| Vector3::new(p.dot(&u), p.dot(&v), p.dot(&n));
    let lo = to_local(o - pose.centre);
    let ld = to_local(*d);
    // The bounding sphere.
    let bound = g.ring_radius_m + g.tube_radius_m + 1e-4;
    let b = lo.dot(&ld);
    let c = lo.norm_squared() - bound * bound;
    let disc = b * b - c;
    if disc < 0.0 {
        return None;
    }
    let (mut t, t_out) = ((-b - disc.sqrt()).max(0.0), -b + disc.sqrt());
    let sdf = |p: Vector3<f64>| {
        let q = Vector2::new(p.x.hypot(p.y) - g.ring_radius_m, p.z);
        q.norm() - g.tube_radius_m
    };
    for _ in 0..256 {
        let p = lo + ld * t;
        let dist = sdf(p);
        if dist < 1e-7 {
            let rho = p.x.hypot(p.y).max(1e-12);
            let on_circle = Vector3::new(p.x / rho, p.y / rho, 0.0) * g.ring_radius_m;
            let ln = (p - on_circle).normalize();
            let normal = u * ln.x + v * ln.y + n * ln.z;
            return Some(Hit {
                t,
                normal,
                rgb: RING_RGB,
            });
        }
        t += dist;
        if t > t_out {
            return None;
        }
    }
    None
}

fn shade(h: &Hit) -> [f64; 3] {
    let light = Vector3::new(0.3, 0.2, 1.0).normalize();
    let k = 0.4 + 0.6 * h.normal.dot(&light).abs();
    [h.rgb[0] * k, h.rgb[1] * k, h.rgb[2] * k]
}

/// Colour and camera depth along one ray.
fn trace(
    cam: &Camera,
    scene: &Scene,
    g: &Geometry,
    marks: &[Mark],
    d: &Vector3<f64>,
) -> ([f64; 3], f64) {
    let o = cam.centre();
    let mut hit = None;
    if let Some(pose) = &scene.ring {
        hit = nearest(hit, torus(&o, d, pose, g));
    }
    if let Some(c) = scene.disc {
        let r = g.ring_radius_m + g.tube_radius_m;
        hit = nearest(
            hit,
            cylinder(
                &o,
                d,
                Vector2::new(c.x, c.y),
                r,
                c.z - g.tube_radius_m,
                c.z + g.tube_radius_m,
                RING_RGB,
            ),
        );
    }
    if let Some(p) = scene.peg {
        hit = nearest(
            hit,
            cylinder(&o, d, p, g.peg_radius_m, 0.0, g.peg_height_m, PEG_RGB),
        );
    }
    if d.z < -1e-12 {
        let t = -o.z / d.z;
        if hit.as_ref().is_none_or(|h| t < h.t) {
            let p = o + d * t;
            let rgb = floor_rgb(Vector2::new(p.x, p.y), marks);
            hit = Some(Hit {
                t,
                normal: Vector3::z(),
                rgb,
            });
        }
    }
    match hit {
        Some(h) => {
            let cam_z = (cam.world_from_camera.rotation.inverse() * (d * h.t)).z;
            (shade(&h), cam_z)
        }
        None => ([0.2, 0.2, 0.22], 0.0),
    }
}

/// Separable Gaussian blur of one channel plane in place.
fn blur(plane: &mut [f64], w: usize, h: usize, sigma: f64) {
    if sigma <= 0.0 {
        return;
    }
    let radius = (3.0 * sigma).ceil() as isize;
    let kernel: Vec<f64> = (-radius..=radius)
        .map(|i| (-(i * i) as f64 / (2.0 * sigma * sigma)).exp())
        .collect();
    let sum: f64 = kernel.iter().sum();
    let kernel: Vec<f64> = kernel.iter().map(|k| k / sum).collect();
    // Along rows, then along columns: the pixel (x, y) of a pass reads its line at
    // `offset + i * step` for i in 0..len.
    let pass =
        |src: &[f64], dst: &mut [f64], lines: usize, len: usize, line: usize, step: usize| {
            for l in 0..lines {
                for i in 0..len {
                    let mut acc = 0.0;
                    for (k, wgt) in kernel.iter().enumerate() {
                        let j =
                            (i as isize + k as isize - radius).clamp(0, len as isize - 1) as usize;
                        acc += wgt * src[l * line + j * step];
                    }
                    dst[l * line + i * step] = acc;
                }
            }
        };
    let mut tmp = vec![0.0; plane.len()];
    pass(plane, &mut tmp, h, w, w, 1);
    pass(&tmp, plane, w, h, 1, w);
}

/// The noise-free pixels of a scene (colour in 0-255 per channel, depth), before the
/// camera's blur and noise.
#[derive(Debug, Clone)]
struct Sharp {
    planes: [Vec<f64>; 3],
    depth: Vec<f32>,
}

fn sharp_pixel(
    cam: &Camera,
    scene: &Scene,
    g: &Geometry,
    marks: &[Mark],
    ss: u32,
    x: usize,
    y: usize,
) -> ([f64; 3], f32) {
    let mut acc = [0.0; 3];
    for sy in 0..ss {
        for sx in 0..ss {
            let u = x as f64 + (sx as f64 + 0.5) / ss as f64 - 0.5;
            let v = y as f64 + (sy as f64 + 0.5) / ss as f64 - 0.5;
            let (rgb, _) = trace(cam, scene, g, marks, &cam.ray(u, v));
            for c in 0..3 {
                acc[c] += rgb[c];
            }
        }
    }
    let n = (ss * ss) as f64 / 255.0;
    let depth = trace(cam, scene, g, marks, &cam.ray(x as f64, y as f64)).1;
    ([acc[0] / n, acc[1] / n, acc[2] / n], depth as f32)
}

/// Traces the pixels of the box `[x0, x1) x [y0, y1)` into `sharp`, rows in parallel.
fn trace_box(
    cam: &Camera,
    scene: &Scene,
    g: &Geometry,
    marks: &[Mark],
    ss: u32,
    b: (usize, usize, usize, usize),
    sharp: &mut Sharp,
) {
    let full = (0, 0, cam.width as usize);
    trace_box_into(cam, scene, g, marks, ss, b, sharp, full);
}

/// [`trace_box`] into a part of the frame: `sharp` holds the pixels from column `ox`
/// and row `oy` on, `w` wide.
#[allow(clippy::too_many_arguments)]
fn trace_box_into(
    cam: &Camera,
    scene: &Scene,
    g: &Geometry,
    marks: &[Mark],
    ss: u32,
    (x0, x1, y0, y1): (usize, usize, usize, usize),
    sharp: &mut Sharp,
    (ox, oy, w): (usize, usize, usize),
) {
    let rows: Vec<Vec<([f64; 3], f32)>> = (y0..y1)
        .into_par_iter()
        .map(|y| {
            (x0..x1)
                .map(|x| sharp_pixel(cam, scene, g, marks, ss, x, y))
                .collect()
        })
        .collect();
    for (row, y) in rows.iter().zip(y0..y1) {
        for (px, x) in row.iter().zip(x0..x1) {
            let i = (y - oy) * w + (x - ox);
            for c in 0..3 {
                sharp.planes[c][i] = px.0[c];
            }
            sharp.depth[i] = px.1;
        }
    }
}

/// How far (pixels) the blur of `sigma` reaches.
fn blur_radius(sigma: f64) -> usize {
    if sigma <= 0.0 {
        0
    } else {
        (3.0 * sigma).ceil() as usize
    }
}

/// The box `b` grown by `by` pixels on every side, within a `w` x `h` frame.
fn grow(
    (x0, x1, y0, y1): (usize, usize, usize, usize),
    by: usize,
    w: usize,
    h: usize,
) -> (usize, usize, usize, usize) {
    (
        x0.saturating_sub(by),
        (x1 + by).min(w),
        y0.saturating_sub(by),
        (y1 + by).min(h),
    )
}

/// Renders many frames of one static scene (floor, clutter, peg, decoys) with a ring
/// that moves: the static part is traced once, each frame traces only the pixels round
/// the ring, then blurs and adds noise.
#[derive(Debug, Clone)]
pub struct Renderer {
    cam: Camera,
    scene: Scene,
    geometry: Geometry,
    look: Look,
    marks: Vec<Mark>,
    background: Sharp,
    /// The background's colour planes blurred: a frame's blur changes only the pixels
    /// the blur reaches from the ring.
    blurred: [Vec<f64>; 3],
}

impl Renderer {
    /// Traces the static scene (`scene.ring` is ignored: each frame gives its own).
    pub fn new(cam: &Camera, scene: &Scene, g: &Geometry, look: &Look) -> Self {
        let n = (cam.width * cam.height) as usize;
        let mut background = Sharp {
            planes: [vec![0.0; n], vec![0.0; n], vec![0.0; n]],
            depth: vec![0.0; n],
        };
        let marks = scene.clutter.map(clutter).unwrap_or_default();
        let still = Scene {
            ring: None,
            ..scene.clone()
        };
        let ss = look.supersample.max(1);
        let full = (0, cam.width as usize, 0, cam.height as usize);
        trace_box(cam, &still, g, &marks, ss, full, &mut background);
        let blurred = blur_planes(&background.planes, cam, look.blur_px);
        Self {
            cam: cam.clone(),
            scene: still,
            geometry: *g,
            look: *look,
            marks,
            background,
            blurred,
        }
    }

    /// The same renderer with the peg standing at `peg` instead: only the pixels round
    /// the old and the new peg are traced again, so one renderer of the floor and its
    /// clutter serves every target.
    pub fn with_peg(&self, peg: Option<Vector2<f64>>) -> Self {
        let mut r = self.clone();
        let boxes: Vec<_> = [self.scene.peg, peg]
            .into_iter()
            .flatten()
            .filter_map(|p| r.peg_box(p))
            .collect();
        r.scene.peg = peg;
        let ss = r.look.supersample.max(1);
        for b in boxes {
            trace_box(
                &r.cam,
                &r.scene,
                &r.geometry,
                &r.marks,
                ss,
                b,
                &mut r.background,
            );
        }
        r.blurred = blur_planes(&r.background.planes, &r.cam, r.look.blur_px);
        r
    }

    /// The pixel box of a world box (centre, half sizes) projected, with a margin, or
    /// `None` when any corner is behind the camera or none of it is in the frame.
    fn pixel_box(
        &self,
        centre: Point3<f64>,
        half: Vector3<f64>,
    ) -> Option<(usize, usize, usize, usize)> {
        let (mut lo, mut hi) = (
            Vector2::new(f64::MAX, f64::MAX),
            Vector2::new(f64::MIN, f64::MIN),
        );
        for k in 0..8 {
            let s = |bit: i32, h: f64| if k & bit == 0 { -h } else { h };
            let p = centre + Vector3::new(s(1, half.x), s(2, half.y), s(4, half.z));
            let px = self.cam.project(&p)?;
            lo = lo.inf(&px);
            hi = hi.sup(&px);
        }
        let (w, h) = (self.cam.width as f64, self.cam.height as f64);
        let x0 = (lo.x - 3.0).floor().clamp(0.0, w) as usize;
        let x1 = (hi.x + 4.0).ceil().clamp(0.0, w) as usize;
        let y0 = (lo.y - 3.0).floor().clamp(0.0, h) as usize;
        let y1 = (hi.y + 4.0).ceil().clamp(0.0, h) as usize;
        (x0 < x1 && y0 < y1).then_some((x0, x1, y0, y1))
    }

    /// The pixel box the ring can cover (its bounding cube projected, with a margin).
    fn ring_box(&self, pose: &RingPose) -> Option<(usize, usize, usize, usize)> {
        let r = self.geometry.ring_radius_m + self.geometry.tube_radius_m;
        self.pixel_box(pose.centre, Vector3::new(r, r, r))
    }

    /// The pixel box of the peg standing at `peg`.
    fn peg_box(&self, peg: Vector2<f64>) -> Option<(usize, usize, usize, usize)> {
        let (r, h) = (self.geometry.peg_radius_m, self.geometry.peg_height_m);
        self.pixel_box(
            Point3::new(peg.x, peg.y, h / 2.0),
            Vector3::new(r, r, h / 2.0),
        )
    }

    /// One frame with the ring at `ring` (or none), its noise drawn from `seed`.
    ///
    /// Only the pixels the ring can cover are traced, and only those its blur reaches
    /// are blurred again (from the traced ones and the background round them); every
    /// other pixel is the blurred background's. The frame is the same, to the bit, as
    /// tracing and blurring the whole of it.
    pub fn frame(&self, ring: Option<RingPose>, seed: u64) -> Frame {
        let (w, h) = (self.cam.width as usize, self.cam.height as usize);
        let mut planes = self.blurred.clone();
        let mut depth = self.background.depth.clone();
        if let Some((pose, b)) = ring.and_then(|p| Some((p, self.ring_box(&p)?))) {
            let r = blur_radius(self.look.blur_px);
            let changed = grow(b, r, w, h);
            let read = grow(b, 2 * r, w, h);
            let (sw, sh) = (read.1 - read.0, read.3 - read.2);
            let cut = |plane: &[f64]| -> Vec<f64> {
                (read.2..read.3)
                    .flat_map(|y| plane[y * w + read.0..y * w + read.1].iter().copied())
                    .collect()
            };
            let mut part = Sharp {
                planes: std::array::from_fn(|c| cut(&self.background.planes[c])),
                depth: (read.2..read.3)
                    .flat_map(|y| {
                        self.background.depth[y * w + read.0..y * w + read.1]
                            .iter()
                            .copied()
                    })
                    .collect(),
            };
            let scene = Scene {
                ring: Some(pose),
                ..self.scene.clone()
            };
            trace_box_into(
                &self.cam,
                &scene,
                &self.geometry,
                &self.marks,
                self.look.supersample.max(1),
                b,
                &mut part,
                (read.0, read.2, sw),
            );
            for (c, plane) in planes.iter_mut().enumerate() {
                blur(&mut part.planes[c], sw, sh, self.look.blur_px);
                for y in changed.2..changed.3 {
                    for x in changed.0..changed.1 {
                        plane[y * w + x] = part.planes[c][(y - read.2) * sw + (x - read.0)];
                    }
                }
            }
            for y in b.2..b.3 {
                for x in b.0..b.1 {
                    depth[y * w + x] = part.depth[(y - read.2) * sw + (x - read.0)];
                }
            }
        }
        add_noise(&self.cam, planes, depth, &Look { seed, ..self.look })
    }
}

/// Renders what `cam` sees of `scene`. Deterministic for a given look's seed.
pub fn render(cam: &Camera, scene: &Scene, g: &Geometry, look: &Look) -> Frame {
    Renderer::new(cam, scene, g, look).frame(scene.ring, look.seed)
}

/// The colour planes blurred by the camera's optics.
fn blur_planes(planes: &[Vec<f64>; 3], cam: &Camera, sigma: f64) -> [Vec<f64>; 3] {
    let (w, h) = (cam.width as usize, cam.height as usize);
    std::array::from_fn(|c| {
        let mut p = planes[c].clone();
        blur(&mut p, w, h, sigma);
        p
    })
}

/// The sensor's noise on the blurred colour planes and on the depth.
fn add_noise(cam: &Camera, planes: [Vec<f64>; 3], mut depth: Vec<f32>, look: &Look) -> Frame {
    let w = cam.width as usize;
    let mut rng = ChaCha8Rng::seed_from_u64(look.seed);
    let noise = Normal::new(0.0, look.noise.max(0.0)).expect("finite noise");
    let rgb = RgbImage::from_fn(cam.width, cam.height, |x, y| {
        let i = (y as usize) * w + x as usize;
        let mut px = [0u8; 3];
        for c in 0..3 {
            let v = planes[c][i]
                + if look.noise > 0.0 {
                    noise.sample(&mut rng)
                } else {
                    0.0
                };
            px[c] = v.round().clamp(0.0, 255.0) as u8;
        }
        Rgb(px)
    });
    for d in depth.iter_mut() {
        if *d > 0.0 && look.depth_noise_at_1m > 0.0 {
            let s = look.depth_noise_at_1m * (*d as f64).powi(2);
            *d = (*d as f64 + s * rng.sample::<f64, _>(rand_distr::StandardNormal)) as f32;
        }
    }
    Frame {
        rgb,
        depth_m: depth,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The reference: the whole frame traced with the ring, blurred, then noised.
    fn whole(r: &Renderer, ring: RingPose, seed: u64) -> Frame {
        let mut sharp = r.background.clone();
        let scene = Scene {
            ring: Some(ring),
            ..r.scene.clone()
        };
        let full = (0, r.cam.width as usize, 0, r.cam.height as usize);
        trace_box(&r.cam, &scene, &r.geometry, &r.marks, 2, full, &mut sharp);
        let planes = blur_planes(&sharp.planes, &r.cam, r.look.blur_px);
        add_noise(&r.cam, planes, sharp.depth, &Look { seed, ..r.look })
    }

    #[test]
    fn a_frame_blurred_round_the_ring_only_equals_the_whole_frame_blurred() {
        let cam = Camera::vga();
        let g = Geometry::default();
        let scene = Scene {
            ring: None,
            disc: None,
            peg: Some(Vector2::new(1.8, 0.05)),
            clutter: Some(9),
        };
        let look = Look {
            blur_px: 1.3,
            ..Look::default()
        };
        let r = Renderer::new(&cam, &scene, &g, &look).with_peg(Some(Vector2::new(1.85, 0.0)));
        for (k, centre) in [
            Point3::new(1.8, 0.02, 0.3),
            // Partly out of the frame: the boxes meet the frame's edge.
            Point3::new(1.2, 0.0, 0.2),
        ]
        .into_iter()
        .enumerate()
        {
            let pose = RingPose {
                centre,
                normal: Vector3::new(0.1, 0.0, 1.0).normalize(),
            };
            let fast = r.frame(Some(pose), 40 + k as u64);
            let slow = whole(&r, pose, 40 + k as u64);
            assert_eq!(fast.rgb, slow.rgb, "frame {k}");
            assert_eq!(fast.depth_m, slow.depth_m, "frame {k}");
        }
    }
}
