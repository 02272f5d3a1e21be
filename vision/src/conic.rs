//! Conics: the direct least-squares ellipse fit, and the circle a conic is on a plane.
//!
//! A conic is the symmetric 3x3 matrix `C` with `p^T C p = 0` for the points
//! `p = (x, y, 1)` on it. The fit is Fitzgibbon, Pilu and Fisher's direct least-squares
//! ellipse fit ("Direct least square fitting of ellipses", 1999) in the numerically
//! stable form of Halir and Flusser (1998), on points first centred and scaled to unit
//! spread.

use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};

/// A fitted ellipse: its conic and its shape.
#[derive(Debug, Clone, PartialEq)]
pub struct Ellipse {
    pub conic: Matrix3<f64>,
    pub centre: Vector2<f64>,
    /// Semi-axes, major first.
    pub axes: (f64, f64),
}

/// The direct least-squares ellipse through `points` (at least 6); `None` when they
/// determine no ellipse (collinear, a hyperbola fits better, too few).
pub fn fit_ellipse(points: &[Vector2<f64>]) -> Option<Ellipse> {
    if points.len() < 6 {
        return None;
    }
    let n = points.len() as f64;
    let mean = points.iter().sum::<Vector2<f64>>() / n;
    let spread = (points
        .iter()
        .map(|p| (p - mean).norm_squared())
        .sum::<f64>()
        / n)
        .sqrt();
    if spread < 1e-300 {
        return None;
    }
    let s = std::f64::consts::SQRT_2 / spread;
    let (mut s1, mut s2, mut s3) = (Matrix3::zeros(), Matrix3::zeros(), Matrix3::zeros());
    for p in points {
        let (x, y) = ((p.x - mean.x) * s, (p.y - mean.y) * s);
        let d1 = Vector3::new(x * x, x * y, y * y);
        let d2 = Vector3::new(x, y, 1.0);
        s1 += d1 * d1.transpose();
        s2 += d1 * d2.transpose();
        s3 += d2 * d2.transpose();
    }
    let t = -s3.try_inverse()? * s2.transpose();
    let m = s1 + s2 * t;
    // Premultiply by the inverse of the constraint matrix [[0, 0, 2], [0, -1, 0], [2, 0, 0]].
    let m = Matrix3::from_rows(&[
        (m.row(2) / 2.0).into_owned(),
        (-m.row(1)).into_owned(),
        (m.row(0) / 2.0).into_owned(),
    ]);
    let mut best: Option<Vector3<f64>> = None;
    for lambda in m.complex_eigenvalues().iter() {
        if lambda.im.abs() > 1e-9 * (1.0 + lambda.re.abs()) {
            continue;
        }
        let a = m - Matrix3::identity() * lambda.re;
        // The null vector: the largest cross product of two rows.
        let cands = [
            a.row(0).transpose().cross(&a.row(1).transpose()),
            a.row(0).transpose().cross(&a.row(2).transpose()),
            a.row(1).transpose().cross(&a.row(2).transpose()),
        ];
        let v = *cands.iter().max_by(|x, y| x.norm().total_cmp(&y.norm()))?;
        if v.norm() < 1e-300 {
            continue;
        }
        if 4.0 * v.x * v.z - v.y * v.y > 0.0 {
            best = Some(v.normalize());
        }
    }
    let a1 = best?;
    let a2 = t * a1;
    let (a, b, c, d, e, f) = (a1.x, a1.y, a1.z, a2.x, a2.y, a2.z);
    let scaled = Matrix3::new(
        a,
        b / 2.0,
        d / 2.0,
        b / 2.0,
        c,
        e / 2.0,
        d / 2.0,
        e / 2.0,
        f,
    );
    // Back to the points' own coordinates: p_scaled = T p.
    let tr = Matrix3::new(s, 0.0, -s * mean.x, 0.0, s, -s * mean.y, 0.0, 0.0, 1.0);
    ellipse_from_conic(tr.transpose() * scaled * tr)
}

/// The centre and semi-axes of a conic that is a real ellipse.
pub fn ellipse_from_conic(conic: Matrix3<f64>) -> Option<Ellipse> {
    let scale = conic.abs().max();
    if !(scale.is_finite() && scale > 0.0) {
        return None;
    }
    let conic = conic / scale;
    let a = Matrix2::new(conic[(0, 0)], conic[(0, 1)], conic[(1, 0)], conic[(1, 1)]);
    let b = Vector2::new(conic[(0, 2)], conic[(1, 2)]);
    let centre = -a.try_inverse()? * b;
    let k = -(conic[(2, 2)] + b.dot(&centre));
    let eig = a.symmetric_eigen();
    let (l1, l2) = (eig.eigenvalues[0], eig.eigenvalues[1]);
    // An ellipse: both eigenvalues of the sign of k.
    if !(l1 * k > 0.0 && l2 * k > 0.0) {
        return None;
    }
    let (r1, r2) = ((k / l1).sqrt(), (k / l2).sqrt());
    Some(Ellipse {
        conic,
        centre,
        axes: (r1.max(r2), r1.min(r2)),
    })
}

/// Sampson's first-order distance of a point from a conic (in the point's units).
pub fn sampson_distance(conic: &Matrix3<f64>, p: &Vector2<f64>) -> f64 {
    let h = Vector3::new(p.x, p.y, 1.0);
    let cp = conic * h;
    let g = 2.0 * Vector2::new(cp.x, cp.y).norm();
    if g < 1e-300 {
        return f64::INFINITY;
    }
    h.dot(&cp).abs() / g
}

/// The ellipse fitted again without its outliers: up to eight times, points farther
/// than 2.5 times the median distance (and more than `floor`) are dropped. Answers the ellipse
/// and the points it kept.
pub fn fit_ellipse_robust(
    points: &[Vector2<f64>],
    floor: f64,
) -> Option<(Ellipse, Vec<Vector2<f64>>)> {
    let mut e = fit_ellipse(points)?;
    let mut kept: Vec<bool> = vec![true; points.len()];
    for _ in 0..8 {
        // Every point is judged against the current fit, so one dropped while the fit
        // was still pulled by outliers comes back.
        let d: Vec<f64> = points
            .iter()
            .map(|p| sampson_distance(&e.conic, p))
            .collect();
        let mut inliers: Vec<f64> = d
            .iter()
            .zip(&kept)
            .filter(|(_, k)| **k)
            .map(|(d, _)| *d)
            .collect();
        inliers.sort_by(f64::total_cmp);
        let cut = (2.5 * inliers[inliers.len() / 2]).max(floor);
        let next: Vec<bool> = d.iter().map(|&d| d <= cut).collect();
        if next == kept {
            break;
        }
        kept = next;
        let subset: Vec<Vector2<f64>> = points
            .iter()
            .zip(&kept)
            .filter(|(_, k)| **k)
            .map(|(p, _)| *p)
            .collect();
        e = fit_ellipse(&subset)?;
    }
    let subset = points
        .iter()
        .zip(&kept)
        .filter(|(_, k)| **k)
        .map(|(p, _)| *p)
        .collect();
    Some((e, subset))
}

/// A circle on a plane, read from the conic of its points in the plane's coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneCircle {
    pub centre: Vector2<f64>,
    /// The mean of the two semi-axes.
    pub radius: f64,
    /// Minor over major semi-axis: 1 for a circle.
    pub roundness: f64,
}

/// The image conic `image` (in normalized coordinates) back-projected onto a plane
/// through the homography `plane_to_image`: `C_plane = H^T C H`. The circle's centre
/// is the centre of that conic, not the image of the ellipse's centre.
pub fn circle_on_plane(image: &Matrix3<f64>, plane_to_image: &Matrix3<f64>) -> Option<PlaneCircle> {
    let e = ellipse_from_conic(plane_to_image.transpose() * image * plane_to_image)?;
    Some(PlaneCircle {
        centre: e.centre,
        radius: 0.5 * (e.axes.0 + e.axes.1),
        roundness: e.axes.1 / e.axes.0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ellipse_points(
        c: Vector2<f64>,
        a: f64,
        b: f64,
        phi: f64,
        from: f64,
        to: f64,
        n: usize,
    ) -> Vec<Vector2<f64>> {
        (0..n)
            .map(|i| {
                let t = from + (to - from) * i as f64 / (n - 1) as f64;
                let (x, y) = (a * t.cos(), b * t.sin());
                c + Vector2::new(x * phi.cos() - y * phi.sin(), x * phi.sin() + y * phi.cos())
            })
            .collect()
    }

    #[test]
    fn fits_exact_points_exactly_even_on_a_short_arc() {
        let c = Vector2::new(312.5, 208.25);
        for (from, to) in [(0.0, 6.2), (0.3, 2.2)] {
            let pts = ellipse_points(c, 40.0, 22.0, 0.4, from, to, 60);
            let e = fit_ellipse(&pts).unwrap();
            assert!((e.centre - c).norm() < 1e-6, "{:?}", e.centre);
            assert!(
                (e.axes.0 - 40.0).abs() < 1e-6 && (e.axes.1 - 22.0).abs() < 1e-6,
                "{:?}",
                e.axes
            );
            for p in &pts {
                assert!(sampson_distance(&e.conic, p) < 1e-6);
            }
        }
    }

    #[test]
    fn the_robust_fit_drops_points_off_the_ellipse() {
        let c = Vector2::new(0.01, -0.02);
        let mut pts = ellipse_points(c, 0.03, 0.02, -0.7, 0.0, 6.0, 80);
        // A spur: an edge of something else touching the ellipse.
        pts.extend(
            (0..10).map(|i| Vector2::new(0.045 + 0.003 * i as f64, -0.03 + 0.002 * i as f64)),
        );
        let (e, kept) = fit_ellipse_robust(&pts, 1e-5).unwrap();
        assert!((e.centre - c).norm() < 1e-7, "{:?}", e.centre);
        assert!(kept.len() >= 80 && kept.len() < 90);
    }

    #[test]
    fn no_ellipse_from_a_line_or_too_few_points() {
        let line: Vec<_> = (0..20)
            .map(|i| Vector2::new(i as f64, 2.0 * i as f64))
            .collect();
        assert!(fit_ellipse(&line).is_none());
        assert!(fit_ellipse(&line[..5]).is_none());
    }

    #[test]
    fn a_circle_seen_obliquely_back_projects_to_its_centre() {
        // The plane z = 0 seen through a tilted homography: the image ellipse's centre
        // is not the image of the circle's centre, the back-projected conic's is.
        let h = Matrix3::new(0.9, 0.1, -0.3, -0.05, 0.6, 0.2, 0.02, 0.35, 1.4);
        let (cx, cy, r) = (0.4, -0.1, 0.075);
        let img: Vec<Vector2<f64>> = (0..90)
            .map(|i| {
                let t = i as f64 / 90.0 * std::f64::consts::TAU;
                let q = h * Vector3::new(cx + r * t.cos(), cy + r * t.sin(), 1.0);
                Vector2::new(q.x / q.z, q.y / q.z)
            })
            .collect();
        let e = fit_ellipse(&img).unwrap();
        let circle = circle_on_plane(&e.conic, &h).unwrap();
        assert!(
            (circle.centre - Vector2::new(cx, cy)).norm() < 1e-9,
            "{:?}",
            circle.centre
        );
        assert!((circle.radius - r).abs() < 1e-9 && circle.roundness > 1.0 - 1e-9);
        let q = h * Vector3::new(cx, cy, 1.0);
        let centre_image = Vector2::new(q.x / q.z, q.y / q.z);
        assert!(
            (e.centre - centre_image).norm() > 1e-4,
            "the two centres differ"
        );
    }
}
