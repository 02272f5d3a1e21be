//! The ring and the peg in one frame.
//!
//! The ring, as the paper finds it: Canny edges, their contours, and a direct
//! least-squares ellipse fit to each (in undistorted normalized coordinates, outliers
//! trimmed). The edges are taken in the channel that separates the ring's colour from
//! the grey floor ((r + g) / 2 - b for the yellow ring), so the floor's clutter gives
//! few edges. Each ellipse is back-projected onto a horizontal plane through the
//! plane's homography (`C_plane = H^T C H`): a horizontal circle back-projects to a
//! circle, whose centre is the circle's centre (not the image of the ellipse's centre).
//! The ring is a pair of such circles with one centre, the inner and the outer edge of
//! its band (radii 0.070 and 0.080 m): a solid disc of the ring's size has only the
//! outer one and is not a ring. Seen from a camera at height `Z_c`, a horizontal circle
//! of radius `R` at height `H` back-projects onto the plane `h` as one of radius
//! `R (Z_c - h) / (Z_c - H)`: the pair's size says at what height the ring is, which
//! checks a given plane (a ring of the wrong size for it is refused) or, for a ring in
//! flight, gives the height.
//!
//! The peg (1 cm across: its top is a few pixels, too small for an ellipse fit) is
//! painted red and found by colour; its pixels back-projected onto the peg-top plane
//! put the top's pixels around its axis and the side's nearer the camera, so the axis is
//! the mean of the farthest ones.

use image::{GrayImage, Luma, RgbImage};
use imageproc::contours::find_contours;
use imageproc::edges::canny;
use imageproc::region_labelling::{connected_components, Connectivity};
use nalgebra::{Point3, Vector2};

use crate::camera::Camera;
use crate::conic::{
    circle_on_plane, fit_ellipse, fit_ellipse_robust, sampson_distance, Ellipse, PlaneCircle,
};
use crate::pose::{refine, CirclePose};
use crate::Geometry;

/// Where the ring's centre is looked for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Plane {
    /// The ring lies flat with its centre at this height (m).
    Known(f64),
    /// The ring is horizontal at a height its size tells.
    Free,
}

/// The ring found in a frame.
#[derive(Debug, Clone, PartialEq)]
pub struct RingSighting {
    /// The ring's centre in the world.
    pub centre: Point3<f64>,
    /// Standard uncertainty of the centre's horizontal position, m (the RMS distance
    /// from the truth it expects).
    pub sigma_m: f64,
    /// The part of it across the camera's ray to the centre (the ray's direction is
    /// known far better than the range along it).
    pub ray_sigma_m: f64,
    /// How much of both edges was seen and how well their sizes match the ring, 0-1.
    pub confidence: f64,
    /// The height the pair's size gives (m), and its standard uncertainty.
    pub size_height_m: f64,
    pub size_height_sigma_m: f64,
    /// The inner and outer edge as image ellipses in pixels (for overlays).
    pub inner_px: EllipsePx,
    pub outer_px: EllipsePx,
    /// The pixel where the ring's centre is seen.
    pub centre_px: Vector2<f64>,
    /// How far (m, on the ring's plane) the back-projected centre of the image
    /// ellipses lies from the circle's centre: the error the conic's back-projection
    /// avoids.
    pub ellipse_centre_offset_m: f64,
}

/// An ellipse in pixel coordinates: centre, semi-axes and the major axis' angle (rad).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct EllipsePx {
    pub cx: f64,
    pub cy: f64,
    pub a: f64,
    pub b: f64,
    pub angle: f64,
}

/// The peg found in a frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PegSighting {
    /// The peg's axis, world x and y.
    pub xy: Vector2<f64>,
    /// The pixel of its top.
    pub top_px: Vector2<f64>,
}

/// What one frame shows.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameDetection {
    pub ring: Option<RingSighting>,
    pub peg: Option<PegSighting>,
    /// Why the ring was not found.
    pub reason: Option<String>,
}

/// Canny's thresholds on the ring channel (gradient magnitudes).
const CANNY_LOW: f32 = 25.0;
const CANNY_HIGH: f32 = 70.0;
/// A pixel this far into the ring's colour (the grey floor is near 0, the ring near
/// 180) may be the ring's: Canny runs on the box round all of them.
const RING_PIXEL: f32 = 40.0;
/// Fewest contour points worth a fit.
const MIN_POINTS: usize = 14;
/// Largest RMS distance of a fit's points from its ellipse, pixels.
const MAX_RMS_PX: f64 = 0.8;
/// Outer over inner edge radius of a band, and the slack allowed around it.
const RATIO_SLACK: f64 = 0.06;

struct Edge {
    circle: PlaneCircle,
    ellipse: Ellipse,
    /// The fit's kept points, normalized coordinates.
    points: Vec<Vector2<f64>>,
    rms_px: f64,
}

/// The channel in which the ring stands out: (r + g) / 2 - b.
pub fn ring_channel(rgb: &RgbImage) -> GrayImage {
    GrayImage::from_fn(rgb.width(), rgb.height(), |x, y| {
        let p = rgb.get_pixel(x, y).0;
        let v = (p[0] as f64 + p[1] as f64) / 2.0 - p[2] as f64;
        Luma([v.clamp(0.0, 255.0) as u8])
    })
}

fn ellipse_px(cam: &Camera, e: &Ellipse) -> EllipsePx {
    // The ellipse through its own points mapped to pixels (distortion is small over
    // one ring): centre and axes in pixels.
    let c = cam.pixel_of_normalized(e.centre);
    let eig = nalgebra::Matrix2::new(
        e.conic[(0, 0)],
        e.conic[(0, 1)],
        e.conic[(1, 0)],
        e.conic[(1, 1)],
    )
    .symmetric_eigen();
    let major = if eig.eigenvalues[0].abs() < eig.eigenvalues[1].abs() {
        eig.eigenvectors.column(0).into_owned()
    } else {
        eig.eigenvectors.column(1).into_owned()
    };
    EllipsePx {
        cx: c.x,
        cy: c.y,
        a: e.axes.0 * cam.fx,
        b: e.axes.1 * cam.fy,
        angle: (major.y * cam.fy).atan2(major.x * cam.fx),
    }
}

/// A good ellipse through part of `pts`: the robust fit of all of them, or, when that
/// leaves too much out (two edges joined into one contour where something crosses the
/// band), the best robust fit seeded by one of eight consecutive chunks.
fn one_ellipse(pts: &[Vector2<f64>], px: f64) -> Option<(Ellipse, Vec<Vector2<f64>>, f64)> {
    let good = |fit: Option<(Ellipse, Vec<Vector2<f64>>)>| {
        let (e, kept) = fit?;
        if kept.len() < MIN_POINTS {
            return None;
        }
        let rms = (kept
            .iter()
            .map(|p| sampson_distance(&e.conic, p).powi(2))
            .sum::<f64>()
            / kept.len() as f64)
            .sqrt()
            / px;
        (rms <= MAX_RMS_PX).then_some((e, kept, rms))
    };
    let whole = good(fit_ellipse_robust(pts, 0.7 * px));
    if whole
        .as_ref()
        .is_some_and(|w| w.1.len() * 10 >= pts.len() * 9)
    {
        return whole;
    }
    let chunk = (pts.len() / 8).max(MIN_POINTS);
    let mut best = whole;
    for seed in pts.chunks(chunk).filter(|c| c.len() >= MIN_POINTS) {
        let Some(e0) = fit_ellipse(seed) else {
            continue;
        };
        let near: Vec<Vector2<f64>> = pts
            .iter()
            .filter(|p| sampson_distance(&e0.conic, p) <= 1.5 * px)
            .copied()
            .collect();
        if near.len() < MIN_POINTS {
            continue;
        }
        if let Some(c) = good(fit_ellipse_robust(&near, 0.7 * px)) {
            if best.as_ref().is_none_or(|b| c.1.len() > b.1.len()) {
                best = Some(c);
            }
        }
    }
    best
}

/// The box (x0, y0, width, height) round every pixel of the ring's colour, with a
/// margin for Canny's blur: the edges are looked for only there.
fn ring_box(channel: &GrayImage) -> Option<(u32, u32, u32, u32)> {
    let (mut x0, mut y0, mut x1, mut y1) = (u32::MAX, u32::MAX, 0, 0);
    for (x, y, p) in channel.enumerate_pixels() {
        if p.0[0] as f32 >= RING_PIXEL {
            (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x), y1.max(y));
        }
    }
    if x0 > x1 {
        return None;
    }
    const MARGIN: u32 = 8;
    let (x0, y0) = (x0.saturating_sub(MARGIN), y0.saturating_sub(MARGIN));
    let x1 = (x1 + MARGIN).min(channel.width() - 1);
    let y1 = (y1 + MARGIN).min(channel.height() - 1);
    Some((x0, y0, x1 - x0 + 1, y1 - y0 + 1))
}

fn edges(cam: &Camera, channel: &GrayImage, h0: f64) -> Vec<Edge> {
    let Some((bx, by, bw, bh)) = ring_box(channel) else {
        return Vec::new();
    };
    let crop = image::imageops::crop_imm(channel, bx, by, bw, bh).to_image();
    let map = canny(&crop, CANNY_LOW, CANNY_HIGH);
    let homography = cam.plane_homography(h0);
    let px = 1.0 / cam.fx.min(cam.fy);
    let mut out = Vec::new();
    for contour in find_contours::<i32>(&map) {
        if contour.points.len() < MIN_POINTS {
            continue;
        }
        let mut rest: Vec<Vector2<f64>> = contour
            .points
            .iter()
            .map(|p| cam.normalized((p.x + bx as i32) as f64, (p.y + by as i32) as f64))
            .collect();
        // Peel ellipses off the contour: up to three edges joined into one.
        for _ in 0..3 {
            if rest.len() < MIN_POINTS {
                break;
            }
            let Some((ellipse, kept, rms)) = one_ellipse(&rest, px) else {
                break;
            };
            rest.retain(|p| sampson_distance(&ellipse.conic, p) > 1.5 * px);
            let Some(circle) = circle_on_plane(&ellipse.conic, &homography) else {
                continue;
            };
            if circle.roundness < 0.8 {
                continue;
            }
            out.push(Edge {
                circle,
                ellipse,
                points: kept,
                rms_px: rms,
            });
        }
    }
    out
}

/// Fraction of 36 sectors around `centre` (on plane `h`) that the edge's points reach.
fn coverage(cam: &Camera, e: &Edge, centre: Vector2<f64>, h: f64) -> f64 {
    let mut bins = [false; 36];
    for p in &e.points {
        if let Some(q) = cam.on_plane(*p, h) {
            let a = (q.y - centre.y).atan2(q.x - centre.x);
            let k = (((a + std::f64::consts::PI) / std::f64::consts::TAU) * 36.0) as usize;
            bins[k.min(35)] = true;
        }
    }
    bins.iter().filter(|&&b| b).count() as f64 / 36.0
}

/// A ring in flight may tilt: its level solution's centre and normal refined against
/// both edges (radii `r_in`, `r_out`), and the height and uncertainties with them.
fn refine_tilt(
    cam: &Camera,
    ring: &mut RingSighting,
    (inner, outer): (&Edge, &Edge),
    (r_in, r_out): (f64, f64),
    along_per_m: f64,
) {
    let start = CirclePose {
        centre: ring.centre,
        normal: nalgebra::Vector3::z(),
    };
    let edges = [(&inner.points[..], r_in), (&outer.points[..], r_out)];
    let Some(r) = refine(cam, &edges, start) else {
        return;
    };
    if (r.pose.centre - ring.centre).norm() >= 0.15 || r.pose.normal.z <= 0.9 {
        return;
    }
    ring.centre = r.pose.centre;
    ring.size_height_m = r.pose.centre.z;
    // The silhouettes of a torus are not quite circles: a floor of 3 mm on the fit's
    // own figure.
    ring.size_height_sigma_m = r.centre_cov[(2, 2)].sqrt().max(0.003);
    ring.sigma_m = ring
        .ray_sigma_m
        .hypot(along_per_m * ring.size_height_sigma_m);
    ring.centre_px = cam
        .project(&ring.centre)
        .unwrap_or(Vector2::new(f64::NAN, f64::NAN));
}

/// Finds the ring (and the peg) in one frame.
pub fn detect_frame(cam: &Camera, rgb: &RgbImage, g: &Geometry, plane: Plane) -> FrameDetection {
    let peg = find_peg(cam, rgb, g);
    let h0 = match plane {
        Plane::Known(h) => h,
        Plane::Free => g.tube_radius_m,
    };
    let zc = cam.centre().z;
    if zc <= h0 + 0.05 {
        return FrameDetection {
            ring: None,
            peg,
            reason: Some(format!(
                "the camera (z = {zc:.3} m) is not above the plane z = {h0:.3} m"
            )),
        };
    }
    let foot = Vector2::new(cam.centre().x, cam.centre().y);
    let found = edges(cam, &ring_channel(rgb), h0);
    let (r_in, r_out) = (
        g.ring_radius_m - g.tube_radius_m,
        g.ring_radius_m + g.tube_radius_m,
    );
    let ratio = r_out / r_in;
    // The best pair by confidence: (confidence, sighting, inner, outer, how far the
    // centre moves across per metre of height error).
    let mut best: Option<(f64, RingSighting, &Edge, &Edge, f64)> = None;
    let mut wrong_height: Option<f64> = None;
    for (i, a) in found.iter().enumerate() {
        for b in found.iter().skip(i + 1) {
            let (inner, outer) = if a.circle.radius < b.circle.radius {
                (a, b)
            } else {
                (b, a)
            };
            let q = outer.circle.radius / inner.circle.radius;
            if (q / ratio - 1.0).abs() > RATIO_SLACK {
                continue;
            }
            let mean_r = 0.5 * (inner.circle.radius + outer.circle.radius);
            if (inner.circle.centre - outer.circle.centre).norm() > 0.25 * mean_r {
                continue;
            }
            // The height the size gives: R (Z_c - h0) / r = Z_c - H.
            let height = zc - g.ring_radius_m * (zc - h0) / mean_r;
            let fp = cam.footprint_m(inner.circle.centre.x, inner.circle.centre.y, h0);
            let sigma_r = 0.25 * fp * (zc - h0).max(0.0) / (zc - height).max(1e-3);
            let height_sigma = (zc - h0) * g.ring_radius_m * sigma_r / (mean_r * mean_r);
            let scale = (zc - height) / (zc - h0);
            let w_in = inner.points.len() as f64;
            let w_out = outer.points.len() as f64;
            let c0 = (inner.circle.centre * w_in + outer.circle.centre * w_out) / (w_in + w_out);
            let (centre_xy, z) = match plane {
                Plane::Known(h) => {
                    let tol = 0.04 + 3.0 * height_sigma;
                    if (height - h).abs() > tol {
                        wrong_height = Some(height);
                        continue;
                    }
                    (c0, h)
                }
                Plane::Free => (foot + (c0 - foot) * scale, height),
            };
            let cov = 0.5 * (coverage(cam, inner, c0, h0) + coverage(cam, outer, c0, h0));
            let size_score = (-0.5 * ((q / ratio - 1.0) / (RATIO_SLACK / 2.0)).powi(2)).exp();
            let confidence = cov * (0.5 + 0.5 * size_score);
            // The centre's uncertainty across its ray: each edge's fit, the two edges'
            // disagreement, a quarter pixel for what is left (the torus' silhouettes
            // are not quite circles, the edges' sub-pixel positions).
            let fit = |e: &Edge| e.rms_px.max(0.1) * fp * (2.0 / e.points.len() as f64).sqrt();
            let disagreement = (inner.circle.centre - outer.circle.centre).norm();
            let across2 = 0.25 * (fit(inner).powi(2) + fit(outer).powi(2))
                + (0.5 * disagreement).powi(2)
                + (0.25 * fp).powi(2);
            let ray_sigma_m = across2.sqrt() * scale.max(1e-3);
            let sigma_m = match plane {
                Plane::Known(_) => ray_sigma_m,
                Plane::Free => ray_sigma_m.hypot((c0 - foot).norm() / (zc - h0) * height_sigma),
            };
            let ellipse_centre =
                (inner.ellipse.centre * w_in + outer.ellipse.centre * w_out) / (w_in + w_out);
            let offset = cam
                .on_plane(ellipse_centre, h0)
                .map_or(f64::NAN, |p| (p - c0).norm() * scale);
            let centre = Point3::new(centre_xy.x, centre_xy.y, z);
            let sighting = RingSighting {
                centre,
                sigma_m,
                ray_sigma_m,
                confidence,
                size_height_m: height,
                size_height_sigma_m: height_sigma,
                inner_px: ellipse_px(cam, &inner.ellipse),
                outer_px: ellipse_px(cam, &outer.ellipse),
                centre_px: cam
                    .project(&centre)
                    .unwrap_or(Vector2::new(f64::NAN, f64::NAN)),
                ellipse_centre_offset_m: offset,
            };
            if best.as_ref().is_none_or(|b| confidence > b.0) {
                let along_per_m = (c0 - foot).norm() / (zc - h0);
                best = Some((confidence, sighting, inner, outer, along_per_m));
            }
        }
    }
    if let Some((_, mut ring, inner, outer, along_per_m)) = best {
        if plane == Plane::Free {
            refine_tilt(cam, &mut ring, (inner, outer), (r_in, r_out), along_per_m);
        }
        return FrameDetection {
            ring: Some(ring),
            peg,
            reason: None,
        };
    }
    let reason = if let (Some(h), Plane::Known(p)) = (wrong_height, plane) {
        format!(
            "the ring's size puts it at z = {h:.3} m, not on the plane z = {p:.3} m: \
             wrong plane height?"
        )
    } else if found.iter().any(|e| match plane {
        Plane::Known(_) => (e.circle.radius / r_out - 1.0).abs() < 0.1,
        Plane::Free => true,
    }) {
        "no ring: a round edge of the ring's outer size without the inner edge of a band \
         (a solid disc?)"
            .to_string()
    } else {
        "no ring: no pair of round edges of the ring's band in the frame".to_string()
    };
    FrameDetection {
        ring: None,
        peg,
        reason: Some(reason),
    }
}

/// The red peg: its axis from the top's pixels on the peg-top plane.
pub fn find_peg(cam: &Camera, rgb: &RgbImage, g: &Geometry) -> Option<PegSighting> {
    let mask = GrayImage::from_fn(rgb.width(), rgb.height(), |x, y| {
        let p = rgb.get_pixel(x, y).0;
        let (r, gr, b) = (p[0] as f64, p[1] as f64, p[2] as f64);
        Luma([if r > 70.0 && r > 2.0 * gr && r > 2.0 * b {
            255
        } else {
            0
        }])
    });
    let labels = connected_components(&mask, Connectivity::Eight, Luma([0u8]));
    let mut sizes = std::collections::HashMap::<u32, Vec<(u32, u32)>>::new();
    for (x, y, l) in labels.enumerate_pixels() {
        if l.0[0] != 0 {
            sizes.entry(l.0[0]).or_default().push((x, y));
        }
    }
    let pixels = sizes
        .into_values()
        .filter(|v| v.len() >= 3)
        .max_by_key(|v| v.len())?;
    let foot = Vector2::new(cam.centre().x, cam.centre().y);
    let on_top: Vec<(Vector2<f64>, Vector2<f64>)> = pixels
        .iter()
        .filter_map(|&(x, y)| {
            let n = cam.normalized(x as f64, y as f64);
            cam.on_plane(n, g.peg_height_m)
                .map(|q| (q, Vector2::new(x as f64, y as f64)))
        })
        .collect();
    if on_top.is_empty() {
        return None;
    }
    let mean = on_top.iter().map(|p| p.0).sum::<Vector2<f64>>() / on_top.len() as f64;
    let away = (mean - foot).try_normalize(1e-9).unwrap_or(Vector2::x());
    let far = on_top
        .iter()
        .map(|p| (p.0 - foot).dot(&away))
        .fold(f64::MIN, f64::max);
    let fp = cam.footprint_m(mean.x, mean.y, g.peg_height_m);
    let band = 2.0 * g.peg_radius_m + fp;
    let top: Vec<_> = on_top
        .iter()
        .filter(|p| (p.0 - foot).dot(&away) >= far - band)
        .collect();
    let n = top.len() as f64;
    let xy = top.iter().map(|p| p.0).sum::<Vector2<f64>>() / n;
    let top_px = top.iter().map(|p| p.1).sum::<Vector2<f64>>() / n;
    Some(PegSighting { xy, top_px })
}
