//! A pinhole camera with OpenCV's distortion model and OpenCV's conventions: camera x
//! right, y down, z forward; pixel (0, 0) is the centre of the top-left pixel.
//!
//! A world point X is seen at `camera_from_world * X = (X_c, Y_c, Z_c)`, normalized
//! coordinates `(x, y) = (X_c / Z_c, Y_c / Z_c)`, distorted by
//! `x' = x (1 + k1 r^2 + k2 r^4 + k3 r^6) + 2 p1 x y + p2 (r^2 + 2 x^2)` (and `y'` the
//! same way with p1 and p2 exchanged), and the pixel is `(fx x' + cx, fy y' + cy)`.

use nalgebra::{
    Isometry3, Matrix3, Matrix4, Point3, Rotation3, Translation3, UnitQuaternion, Vector2, Vector3,
};
use serde::{Deserialize, Serialize};

/// A camera whose description cannot be used.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum CameraError {
    #[error("camera: {0}")]
    Invalid(String),
}

fn invalid(msg: impl Into<String>) -> CameraError {
    CameraError::Invalid(msg.into())
}

/// `CAMERA.json` as written and read: intrinsics, distortion `[k1, k2, p1, p2, k3]`
/// and the camera's pose as a 4x4 row-major matrix (16 numbers, or 4 rows of 4).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraFile {
    pub width: u32,
    pub height: u32,
    pub fx: f64,
    pub fy: f64,
    pub cx: f64,
    pub cy: f64,
    pub distortion: Vec<f64>,
    pub world_from_camera: PoseMatrix,
}

/// A 4x4 row-major matrix, flat or as rows.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(untagged)]
pub enum PoseMatrix {
    Rows(Vec<Vec<f64>>),
    Flat(Vec<f64>),
}

/// The distortion of the workbench's cameras: a little barrel, no tangential part.
const SLIGHT_BARREL: [f64; 5] = [-0.05, 0.01, 0.0, 0.0, 0.0];

/// A calibrated camera.
#[derive(Debug, Clone, PartialEq)]
pub struct Camera {
    pub width: u32,
    pub height: u32,
    pub fx: f64,
    pub fy: f64,
    pub cx: f64,
    pub cy: f64,
    /// `[k1, k2, p1, p2, k3]`.
    pub distortion: [f64; 5],
    /// The camera's pose in the world.
    pub world_from_camera: Isometry3<f64>,
}

impl Camera {
    /// Reads and checks a `CAMERA.json` document.
    pub fn from_json(text: &str) -> Result<Self, CameraError> {
        let file: CameraFile = serde_json::from_str(text)
            .map_err(|e| invalid(format!("not a camera document: {e}")))?;
        Self::try_from(file)
    }

    /// A camera at `eye` looking at `target`, image x along the world's horizontal right
    /// of the view, with focal length `f` pixels and the principal point in the middle.
    pub fn looking_at(
        width: u32,
        height: u32,
        f: f64,
        eye: Point3<f64>,
        target: Point3<f64>,
    ) -> Self {
        let z = (target - eye).normalize();
        // Image y points down: along the world's -z where possible.
        let down = Vector3::new(0.0, 0.0, -1.0);
        let mut x = down.cross(&z);
        if x.norm() < 1e-9 {
            x = Vector3::new(0.0, -1.0, 0.0);
        }
        let x = x.normalize();
        let y = z.cross(&x);
        let rot = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z]));
        Self {
            width,
            height,
            fx: f,
            fy: f,
            cx: (width as f64 - 1.0) / 2.0,
            cy: (height as f64 - 1.0) / 2.0,
            distortion: [0.0; 5],
            world_from_camera: Isometry3::from_parts(
                Translation3::from(eye.coords),
                UnitQuaternion::from_rotation_matrix(&rot),
            ),
        }
    }

    /// The workbench's camera: 1280x960 on the ceiling 3.2 m above the floor, 0.5 m
    /// behind the middle of the target area and tilted 9 degrees towards it, slight
    /// barrel distortion. It sees targets at 1.0-2.5 m within +-30 degrees of the x
    /// axis, where the ring's 1 cm band is about 3.5 pixels wide.
    pub fn workbench() -> Self {
        Self::mounted((1280, 960, 1150.0), [1.2, 0.0, 3.2], [1.7, 0.0, 0.0])
    }

    /// A 640x480 camera 1.8 m above the floor looking at a target 1.8 m out: the frame
    /// size `dammp bench detect` times.
    pub fn vga() -> Self {
        Self::mounted((640, 480, 575.0), [1.5, 0.0, 1.8], [1.8, 0.0, 0.0])
    }

    /// A camera of the workbench's kind: (width, height, focal length), at `eye`
    /// looking at `at`, with its slight barrel distortion.
    fn mounted((w, h, f): (u32, u32, f64), eye: [f64; 3], at: [f64; 3]) -> Self {
        Self::looking_at(w, h, f, Point3::from(eye), Point3::from(at))
            .with_distortion(SLIGHT_BARREL)
    }

    /// The same camera with other distortion coefficients `[k1, k2, p1, p2, k3]`.
    pub fn with_distortion(mut self, distortion: [f64; 5]) -> Self {
        self.distortion = distortion;
        self
    }

    /// The document this camera reads from.
    pub fn to_file(&self) -> CameraFile {
        let m = self.world_from_camera.to_homogeneous();
        CameraFile {
            width: self.width,
            height: self.height,
            fx: self.fx,
            fy: self.fy,
            cx: self.cx,
            cy: self.cy,
            distortion: self.distortion.to_vec(),
            world_from_camera: PoseMatrix::Rows(
                (0..4)
                    .map(|r| (0..4).map(|c| m[(r, c)]).collect())
                    .collect(),
            ),
        }
    }

    /// The camera's centre in the world.
    pub fn centre(&self) -> Point3<f64> {
        Point3::from(self.world_from_camera.translation.vector)
    }

    /// Applies the distortion to normalized coordinates.
    pub fn distort(&self, p: Vector2<f64>) -> Vector2<f64> {
        let [k1, k2, p1, p2, k3] = self.distortion;
        let (x, y) = (p.x, p.y);
        let r2 = x * x + y * y;
        let radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
        Vector2::new(
            x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x),
            y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y,
        )
    }

    /// Removes the distortion (fixed-point iteration, as OpenCV's `undistortPoints`).
    pub fn undistort(&self, d: Vector2<f64>) -> Vector2<f64> {
        if self.distortion.iter().all(|&k| k == 0.0) {
            return d;
        }
        let [k1, k2, p1, p2, k3] = self.distortion;
        let mut p = d;
        for _ in 0..30 {
            let (x, y) = (p.x, p.y);
            let r2 = x * x + y * y;
            let radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
            let dx = 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
            let dy = p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
            let next = Vector2::new((d.x - dx) / radial, (d.y - dy) / radial);
            let step = (next - p).norm();
            p = next;
            if step < 1e-14 {
                break;
            }
        }
        p
    }

    /// Normalized (undistorted) coordinates of a pixel.
    pub fn normalized(&self, u: f64, v: f64) -> Vector2<f64> {
        self.undistort(Vector2::new(
            (u - self.cx) / self.fx,
            (v - self.cy) / self.fy,
        ))
    }

    /// The pixel of normalized coordinates.
    pub fn pixel_of_normalized(&self, p: Vector2<f64>) -> Vector2<f64> {
        let d = self.distort(p);
        Vector2::new(self.fx * d.x + self.cx, self.fy * d.y + self.cy)
    }

    /// The pixel where a world point is seen, `None` behind the camera.
    pub fn project(&self, world: &Point3<f64>) -> Option<Vector2<f64>> {
        let c = self.world_from_camera.inverse_transform_point(world);
        (c.z > 1e-9).then(|| self.pixel_of_normalized(Vector2::new(c.x / c.z, c.y / c.z)))
    }

    /// The unit direction, in the world, of the ray through a pixel.
    pub fn ray(&self, u: f64, v: f64) -> Vector3<f64> {
        let n = self.normalized(u, v);
        self.world_from_camera.rotation * Vector3::new(n.x, n.y, 1.0).normalize()
    }

    /// The homography from the horizontal plane z = `h` (world x, y, 1) to normalized
    /// image coordinates (homogeneous).
    pub fn plane_homography(&self, h: f64) -> Matrix3<f64> {
        let inv = self.world_from_camera.inverse();
        let r = inv.rotation.to_rotation_matrix();
        let r = r.matrix();
        let t = inv.translation.vector + r.column(2) * h;
        Matrix3::from_columns(&[r.column(0).into_owned(), r.column(1).into_owned(), t])
    }

    /// Where the ray through normalized coordinates `p` meets the plane z = `h`.
    pub fn on_plane(&self, p: Vector2<f64>, h: f64) -> Option<Vector2<f64>> {
        let d = self.world_from_camera.rotation * Vector3::new(p.x, p.y, 1.0);
        let o = self.centre();
        if d.z.abs() < 1e-12 {
            return None;
        }
        let s = (h - o.z) / d.z;
        (s > 0.0).then(|| Vector2::new(o.x + s * d.x, o.y + s * d.y))
    }

    /// Metres per pixel on the plane z = `h` at the world point `(x, y)`: the distance
    /// over the focal length, scaled by how obliquely the ray meets the plane.
    pub fn footprint_m(&self, x: f64, y: f64, h: f64) -> f64 {
        let p = Point3::new(x, y, h);
        let d = p - self.centre();
        let range = d.norm();
        let cos = (d.z.abs() / range).max(0.05);
        range / self.fx.min(self.fy) / cos.sqrt()
    }
}

impl TryFrom<CameraFile> for Camera {
    type Error = CameraError;

    fn try_from(f: CameraFile) -> Result<Self, CameraError> {
        if !(1..=16384).contains(&f.width) || !(1..=16384).contains(&f.height) {
            return Err(invalid(format!(
                "width and height must be in 1..=16384 pixels, got {}x{}",
                f.width, f.height
            )));
        }
        for (name, v) in [("fx", f.fx), ("fy", f.fy)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(invalid(format!(
                    "{name} must be a positive focal length in pixels, got {v}"
                )));
            }
        }
        for (name, v) in [("cx", f.cx), ("cy", f.cy)] {
            if !v.is_finite() {
                return Err(invalid(format!("{name} must be finite")));
            }
        }
        let distortion: [f64; 5] = f.distortion.as_slice().try_into().map_err(|_| {
            invalid(format!(
                "distortion must be [k1, k2, p1, p2, k3] (5 numbers), got {}",
                f.distortion.len()
            ))
        })?;
        if distortion.iter().any(|v| !v.is_finite()) {
            return Err(invalid("distortion coefficients must be finite"));
        }
        let flat: Vec<f64> = match f.world_from_camera {
            PoseMatrix::Flat(v) => v,
            PoseMatrix::Rows(rows) => {
                if rows.len() != 4 || rows.iter().any(|r| r.len() != 4) {
                    return Err(invalid("world_from_camera must be 4 rows of 4 numbers"));
                }
                rows.concat()
            }
        };
        if flat.len() != 16 || flat.iter().any(|v| !v.is_finite()) {
            return Err(invalid(
                "world_from_camera must be 16 finite numbers (4x4, row-major)",
            ));
        }
        let m = Matrix4::from_row_slice(&flat);
        let last = [m[(3, 0)], m[(3, 1)], m[(3, 2)], m[(3, 3)]];
        if last != [0.0, 0.0, 0.0, 1.0] {
            return Err(invalid(format!(
                "world_from_camera's last row must be [0, 0, 0, 1], got {last:?}"
            )));
        }
        let r: Matrix3<f64> = m.fixed_view::<3, 3>(0, 0).into_owned();
        let off = (r.transpose() * r - Matrix3::identity()).abs().max();
        if off > 1e-6 {
            return Err(invalid(format!(
                "world_from_camera's rotation is not orthonormal (R^T R differs from I by {off:.2e})"
            )));
        }
        if r.determinant() < 0.0 {
            return Err(invalid(
                "world_from_camera's rotation is a reflection (determinant -1), not a rotation",
            ));
        }
        let rot = Rotation3::from_matrix_unchecked(r);
        Ok(Self {
            width: f.width,
            height: f.height,
            fx: f.fx,
            fy: f.fy,
            cx: f.cx,
            cy: f.cy,
            distortion,
            world_from_camera: Isometry3::from_parts(
                Translation3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]),
                UnitQuaternion::from_rotation_matrix(&rot),
            ),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cam() -> Camera {
        let mut c = Camera::looking_at(
            640,
            480,
            600.0,
            Point3::new(1.7, -0.8, 2.6),
            Point3::new(1.7, 0.0, 0.0),
        );
        c.distortion = [-0.12, 0.05, 0.001, -0.0015, -0.01];
        c
    }

    #[test]
    fn projection_and_ray_round_trip() {
        let c = cam();
        for p in [
            Point3::new(1.2, 0.3, 0.0),
            Point3::new(2.3, -0.4, 0.1),
            Point3::new(1.7, 0.0, 0.05),
        ] {
            let px = c.project(&p).unwrap();
            let d = c.ray(px.x, px.y);
            let to = (p - c.centre()).normalize();
            assert!((d - to).norm() < 1e-9, "{p}: {d} vs {to}");
            let n = c.normalized(px.x, px.y);
            let back = c.on_plane(n, p.z).unwrap();
            assert!((back - Vector2::new(p.x, p.y)).norm() < 1e-9);
        }
    }

    #[test]
    fn homography_maps_plane_points_to_their_image() {
        let c = cam();
        let h = c.plane_homography(0.1);
        let p = Point3::new(2.0, 0.2, 0.1);
        let q = h * Vector3::new(p.x, p.y, 1.0);
        let px = c.pixel_of_normalized(Vector2::new(q.x / q.z, q.y / q.z));
        assert!((px - c.project(&p).unwrap()).norm() < 1e-9);
    }

    #[test]
    fn the_document_round_trips_and_bad_ones_are_refused() {
        let c = cam();
        let text = serde_json::to_string(&c.to_file()).unwrap();
        let back = Camera::from_json(&text).unwrap();
        assert!(
            (back.world_from_camera.to_homogeneous() - c.world_from_camera.to_homogeneous())
                .abs()
                .max()
                < 1e-12
        );
        assert_eq!(back.distortion, c.distortion);

        let mut f = c.to_file();
        if let PoseMatrix::Rows(rows) = &mut f.world_from_camera {
            rows[0][0] *= 1.1;
        }
        let e = Camera::try_from(f).unwrap_err().to_string();
        assert!(e.contains("not orthonormal"), "{e}");

        let mut f = c.to_file();
        f.distortion.pop();
        assert!(Camera::try_from(f)
            .unwrap_err()
            .to_string()
            .contains("5 numbers"));
        let mut f = c.to_file();
        f.fx = -1.0;
        assert!(Camera::try_from(f).is_err());
        let mut f = c.to_file();
        if let PoseMatrix::Rows(rows) = &mut f.world_from_camera {
            for r in rows.iter_mut().take(3) {
                r[0] = -r[0];
            }
        }
        assert!(Camera::try_from(f)
            .unwrap_err()
            .to_string()
            .contains("reflection"));
        assert!(Camera::from_json("{\"width\": 3}").is_err());
    }
}
