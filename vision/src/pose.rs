//! The pose of a circle of known radius from its image edges: a ring in flight is not
//! quite level, and a tilt of a few degrees, seen obliquely, changes the size of its
//! back-projection on a horizontal plane by a percent (a few centimetres of range at
//! 3 m). Starting from the level solution, Levenberg-Marquardt moves the circle's
//! centre and normal until the conics it projects to (one per edge of the band, radii
//! `R - r` and `R + r`) pass through the edge points, by their signed Sampson
//! distances in normalized image coordinates.

use nalgebra::{DMatrix, DVector, Matrix3, Point3, Vector2, Vector3};

use crate::camera::Camera;

/// A circle's centre and unit normal in the world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CirclePose {
    pub centre: Point3<f64>,
    pub normal: Vector3<f64>,
}

/// Two unit vectors that, with the unit normal `n`, make a right-handed orthonormal
/// frame of a circle's plane.
pub fn plane_basis(n: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let n = n.normalize();
    let helper = if n.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let u = (helper - n * n.dot(&helper)).normalize();
    (u, n.cross(&u))
}

/// The conic (normalized image coordinates) a circle of `radius` at `pose` projects to.
pub fn image_conic(cam: &Camera, pose: &CirclePose, radius: f64) -> Option<Matrix3<f64>> {
    let rot = cam.world_from_camera.rotation.inverse();
    let c = cam
        .world_from_camera
        .inverse_transform_point(&pose.centre)
        .coords;
    let (u, v) = plane_basis(&(rot * pose.normal));
    // (cos, sin, 1) on the circle maps to the image point H (cos, sin, 1).
    let h = Matrix3::from_columns(&[u * radius, v * radius, c]);
    let hi = h.try_inverse()?;
    Some(hi.transpose() * Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0)) * hi)
}

fn signed_distance(conic: &Matrix3<f64>, p: &Vector2<f64>) -> f64 {
    let h = Vector3::new(p.x, p.y, 1.0);
    let cp = conic * h;
    let g = 2.0 * Vector2::new(cp.x, cp.y).norm();
    h.dot(&cp) / g.max(1e-300)
}

fn pose_of(x: &DVector<f64>) -> CirclePose {
    CirclePose {
        centre: Point3::new(x[0], x[1], x[2]),
        normal: Vector3::new(x[3], x[4], 1.0).normalize(),
    }
}

fn residuals(
    cam: &Camera,
    edges: &[(&[Vector2<f64>], f64)],
    x: &DVector<f64>,
) -> Option<DVector<f64>> {
    let pose = pose_of(x);
    let n: usize = edges.iter().map(|e| e.0.len()).sum();
    let mut r = DVector::zeros(n);
    let mut i = 0;
    for (points, radius) in edges {
        let conic = image_conic(cam, &pose, *radius)?;
        for p in points.iter() {
            r[i] = signed_distance(&conic, p);
            i += 1;
        }
    }
    Some(r)
}

/// The refined pose, the RMS residual (normalized units) and the centre's covariance
/// (world, m^2).
#[derive(Debug, Clone, PartialEq)]
pub struct Refined {
    pub pose: CirclePose,
    pub rms: f64,
    pub centre_cov: Matrix3<f64>,
}

/// Refines `start` (its normal should point up: the parametrization is a tilt from
/// the vertical) against edge points in normalized coordinates with their radii.
pub fn refine(
    cam: &Camera,
    edges: &[(&[Vector2<f64>], f64)],
    start: CirclePose,
) -> Option<Refined> {
    let n0 = start.normal.normalize();
    if n0.z <= 0.2 {
        return None;
    }
    let mut x = DVector::from_vec(vec![
        start.centre.x,
        start.centre.y,
        start.centre.z,
        n0.x / n0.z,
        n0.y / n0.z,
    ]);
    let mut r = residuals(cam, edges, &x)?;
    let mut cost = r.norm_squared();
    let mut mu = 1e-3;
    let steps = [1e-6, 1e-6, 1e-6, 1e-6, 1e-6];
    let rows = r.len();
    let jacobian = |x: &DVector<f64>| -> Option<DMatrix<f64>> {
        let mut j = DMatrix::zeros(rows, 5);
        for k in 0..5 {
            let (mut a, mut b) = (x.clone(), x.clone());
            a[k] += steps[k];
            b[k] -= steps[k];
            let d = (residuals(cam, edges, &a)? - residuals(cam, edges, &b)?) / (2.0 * steps[k]);
            j.set_column(k, &d);
        }
        Some(j)
    };
    for _ in 0..30 {
        let j = jacobian(&x)?;
        let jtj = j.transpose() * &j;
        let g = j.transpose() * &r;
        let mut improved = false;
        for _ in 0..8 {
            let mut a = jtj.clone();
            for k in 0..5 {
                a[(k, k)] += mu * jtj[(k, k)].max(1e-18);
            }
            let Some(step) = a.lu().solve(&(-&g)) else {
                mu *= 10.0;
                continue;
            };
            let trial = &x + &step;
            if let Some(rt) = residuals(cam, edges, &trial) {
                let c = rt.norm_squared();
                if c < cost {
                    // A step too small to matter ends the search.
                    improved = step.norm() > 1e-10;
                    x = trial;
                    r = rt;
                    cost = c;
                    mu = (mu / 3.0).max(1e-9);
                    break;
                }
            }
            mu *= 10.0;
        }
        if !improved {
            break;
        }
    }
    let j = jacobian(&x)?;
    let dof = (r.len() as f64 - 5.0).max(1.0);
    let var = cost / dof;
    let cov = (j.transpose() * &j).try_inverse()? * var;
    Some(Refined {
        pose: pose_of(&x),
        rms: (cost / r.len() as f64).sqrt(),
        centre_cov: cov.fixed_view::<3, 3>(0, 0).into_owned(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn circle_points(cam: &Camera, pose: &CirclePose, radius: f64, n: usize) -> Vec<Vector2<f64>> {
        let nrm = pose.normal.normalize();
        let (u, v) = plane_basis(&nrm);
        (0..n)
            .filter_map(|i| {
                let a = i as f64 / n as f64 * std::f64::consts::TAU;
                let p = pose.centre + (u * a.cos() + v * a.sin()) * radius;
                let c = cam.world_from_camera.inverse_transform_point(&p);
                (c.z > 0.0).then(|| Vector2::new(c.x / c.z, c.y / c.z))
            })
            .collect()
    }

    #[test]
    fn the_projected_conic_passes_through_the_circles_image() {
        let cam = Camera::workbench();
        let pose = CirclePose {
            centre: Point3::new(1.9, -0.4, 0.3),
            normal: Vector3::new(0.08, -0.05, 1.0).normalize(),
        };
        let conic = image_conic(&cam, &pose, 0.075).unwrap();
        for p in circle_points(&cam, &pose, 0.075, 40) {
            assert!(signed_distance(&conic, &p).abs() < 1e-12);
        }
    }

    #[test]
    fn a_tilted_circle_is_recovered_from_a_level_start() {
        let cam = Camera::workbench();
        let truth = CirclePose {
            centre: Point3::new(0.8, 0.5, 0.35),
            normal: Vector3::new(0.09, 0.03, 1.0).normalize(),
        };
        let inner = circle_points(&cam, &truth, 0.07, 90);
        let outer = circle_points(&cam, &truth, 0.08, 90);
        let start = CirclePose {
            centre: truth.centre + Vector3::new(0.01, -0.01, 0.04),
            normal: Vector3::z(),
        };
        let r = refine(&cam, &[(&inner, 0.07), (&outer, 0.08)], start).unwrap();
        assert!(
            (r.pose.centre - truth.centre).norm() < 1e-6,
            "{:?}",
            r.pose.centre
        );
        assert!(r.pose.normal.angle(&truth.normal) < 1e-5);
    }
}
