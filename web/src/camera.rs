//! Orbit camera of the 3D view and screen-to-world rays.
//!
//! The camera circles a target point: `yaw_rad` around world z (0 looks along +x),
//! `pitch_rad` above the horizontal plane, at `distance_m` from the target. World z is
//! up. Mouse drags orbit (left) or pan (right / shift), the wheel zooms by a factor per
//! notch. Projection is a right-handed perspective with depth in [0, 1] (wgpu).

use nalgebra::{Matrix4, Point3, Vector3};

/// Limits and sensitivities of the orbit camera.
#[derive(Debug, Clone, PartialEq)]
pub struct CameraConfig {
    /// Vertical field of view, radians (0.8 rad is about 46 degrees).
    pub fov_y_rad: f64,
    /// Near and far clip distances, metres.
    pub near_m: f64,
    pub far_m: f64,
    /// Orbit speed, radians per pixel of drag.
    pub orbit_rad_per_px: f64,
    /// Zoom factor per wheel unit (one notch is ~100 units in browsers).
    pub zoom_per_unit: f64,
    /// Pitch is kept inside (min, max) so the view never flips.
    pub pitch_min_rad: f64,
    pub pitch_max_rad: f64,
    pub distance_min_m: f64,
    pub distance_max_m: f64,
}

impl Default for CameraConfig {
    fn default() -> Self {
        Self {
            fov_y_rad: 0.8,
            near_m: 0.05,
            far_m: 60.0,
            orbit_rad_per_px: 0.008,
            zoom_per_unit: 0.0012,
            pitch_min_rad: -0.1,
            pitch_max_rad: 1.55,
            distance_min_m: 0.3,
            distance_max_m: 20.0,
        }
    }
}

/// The orbit camera state.
#[derive(Debug, Clone, PartialEq)]
pub struct OrbitCamera {
    pub target_m: [f64; 3],
    pub yaw_rad: f64,
    pub pitch_rad: f64,
    pub distance_m: f64,
    pub config: CameraConfig,
}

impl Default for OrbitCamera {
    /// Looks from behind the arm, to its right, over the whole target range (+x).
    fn default() -> Self {
        Self {
            target_m: [1.1, 0.0, 0.35],
            yaw_rad: -2.5,
            pitch_rad: 0.5,
            distance_m: 4.6,
            config: CameraConfig::default(),
        }
    }
}

/// A ray in world coordinates; `direction` has unit length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ray {
    pub origin: Vector3<f64>,
    pub direction: Vector3<f64>,
}

impl OrbitCamera {
    /// Camera position in the world frame, metres.
    pub fn eye(&self) -> Vector3<f64> {
        let (sp, cp) = self.pitch_rad.sin_cos();
        let (sy, cy) = self.yaw_rad.sin_cos();
        Vector3::from(self.target_m) + self.distance_m * Vector3::new(cp * cy, cp * sy, sp)
    }

    /// World-to-camera transform (right-handed, camera looks along its -z).
    pub fn view(&self) -> Matrix4<f64> {
        let eye = Point3::from(self.eye());
        Matrix4::look_at_rh(&eye, &Point3::from(self.target_m), &Vector3::z())
    }

    /// Perspective projection with depth mapped to [0, 1].
    pub fn projection(&self, aspect: f64) -> Matrix4<f64> {
        let f = 1.0 / (self.config.fov_y_rad / 2.0).tan();
        let (n, fa) = (self.config.near_m, self.config.far_m);
        let mut m = Matrix4::zeros();
        m[(0, 0)] = f / aspect;
        m[(1, 1)] = f;
        m[(2, 2)] = fa / (n - fa);
        m[(2, 3)] = n * fa / (n - fa);
        m[(3, 2)] = -1.0;
        m
    }

    /// Clip-from-world matrix for a viewport of the given aspect ratio (width / height).
    pub fn clip_from_world(&self, aspect: f64) -> Matrix4<f64> {
        self.projection(aspect) * self.view()
    }

    /// Orbits by a mouse drag of (dx, dy) pixels.
    pub fn orbit(&mut self, dx_px: f64, dy_px: f64) {
        let c = &self.config;
        self.yaw_rad -= dx_px * c.orbit_rad_per_px;
        self.pitch_rad =
            (self.pitch_rad + dy_px * c.orbit_rad_per_px).clamp(c.pitch_min_rad, c.pitch_max_rad);
    }

    /// Moves the target in the view plane so the scene follows a drag of (dx, dy)
    /// pixels in a viewport `height_px` tall.
    pub fn pan(&mut self, dx_px: f64, dy_px: f64, height_px: f64) {
        let m_per_px =
            2.0 * self.distance_m * (self.config.fov_y_rad / 2.0).tan() / height_px.max(1.0);
        let forward = (Vector3::from(self.target_m) - self.eye()).normalize();
        let right = forward.cross(&Vector3::z()).normalize();
        let up = right.cross(&forward);
        let t = Vector3::from(self.target_m) - right * dx_px * m_per_px + up * dy_px * m_per_px;
        self.target_m = [t.x, t.y, t.z];
    }

    /// Zooms by a wheel delta (positive moves away).
    pub fn zoom(&mut self, wheel_delta: f64) {
        let c = &self.config;
        self.distance_m = (self.distance_m * (wheel_delta * c.zoom_per_unit).exp())
            .clamp(c.distance_min_m, c.distance_max_m);
    }

    /// The world ray through a pixel (x right, y down) of a `width` x `height` viewport.
    pub fn ray_through_pixel(&self, x_px: f64, y_px: f64, width_px: f64, height_px: f64) -> Ray {
        let ndc_x = 2.0 * x_px / width_px - 1.0;
        let ndc_y = 1.0 - 2.0 * y_px / height_px;
        let aspect = width_px / height_px;
        let tan = (self.config.fov_y_rad / 2.0).tan();
        let eye = self.eye();
        let forward = (Vector3::from(self.target_m) - eye).normalize();
        let right = forward.cross(&Vector3::z()).normalize();
        let up = right.cross(&forward);
        let dir = forward + right * (ndc_x * tan * aspect) + up * (ndc_y * tan);
        Ray {
            origin: eye,
            direction: dir.normalize(),
        }
    }
}

impl Ray {
    /// Where the ray meets the horizontal plane z = `z_m`, if it goes towards it.
    pub fn hit_plane_z(&self, z_m: f64) -> Option<[f64; 2]> {
        if self.direction.z.abs() < 1e-12 {
            return None;
        }
        let t = (z_m - self.origin.z) / self.direction.z;
        (t > 0.0).then(|| {
            let p = self.origin + self.direction * t;
            [p.x, p.y]
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector4;

    fn project(cam: &OrbitCamera, p: [f64; 3], w: f64, h: f64) -> (f64, f64, f64) {
        let c = cam.clip_from_world(w / h) * Vector4::new(p[0], p[1], p[2], 1.0);
        let (x, y, z) = (c.x / c.w, c.y / c.w, c.z / c.w);
        ((x + 1.0) * w / 2.0, (1.0 - y) * h / 2.0, z)
    }

    #[test]
    fn target_projects_to_the_viewport_centre_inside_the_depth_range() {
        let cam = OrbitCamera::default();
        let (x, y, z) = project(&cam, cam.target_m, 800.0, 600.0);
        assert!((x - 400.0).abs() < 1e-9 && (y - 300.0).abs() < 1e-9);
        assert!(z > 0.0 && z < 1.0);
    }

    #[test]
    fn eye_is_at_the_orbit_distance() {
        let cam = OrbitCamera::default();
        let d = (cam.eye() - Vector3::from(cam.target_m)).norm();
        assert!((d - cam.distance_m).abs() < 1e-12);
    }

    #[test]
    fn pixel_ray_round_trips_through_the_projection() {
        let cam = OrbitCamera::default();
        for &(px, py) in &[(10.0, 20.0), (400.0, 500.0), (790.0, 590.0), (123.0, 456.0)] {
            let ray = cam.ray_through_pixel(px, py, 800.0, 600.0);
            let p = ray.origin + ray.direction * 2.5;
            let (x, y, _) = project(&cam, [p.x, p.y, p.z], 800.0, 600.0);
            assert!((x - px).abs() < 1e-6 && (y - py).abs() < 1e-6, "{x} {y}");
        }
    }

    #[test]
    fn floor_hit_of_a_projected_floor_point_is_that_point() {
        let cam = OrbitCamera::default();
        let floor = [1.7, -0.4, 0.0];
        let (x, y, _) = project(&cam, floor, 640.0, 480.0);
        let hit = cam
            .ray_through_pixel(x, y, 640.0, 480.0)
            .hit_plane_z(0.0)
            .unwrap();
        assert!((hit[0] - 1.7).abs() < 1e-6 && (hit[1] + 0.4).abs() < 1e-6);
    }

    #[test]
    fn ray_pointing_away_from_the_plane_misses() {
        let ray = Ray {
            origin: Vector3::new(0.0, 0.0, 1.0),
            direction: Vector3::new(0.0, 0.0, 1.0),
        };
        assert_eq!(ray.hit_plane_z(0.0), None);
    }

    #[test]
    fn zoom_scales_distance_and_clamps() {
        let mut cam = OrbitCamera::default();
        let d0 = cam.distance_m;
        cam.zoom(100.0);
        assert!((cam.distance_m - d0 * (0.12f64).exp()).abs() < 1e-12);
        cam.zoom(1e6);
        assert_eq!(cam.distance_m, cam.config.distance_max_m);
        cam.orbit(0.0, 1e6);
        assert_eq!(cam.pitch_rad, cam.config.pitch_max_rad);
    }

    #[test]
    fn pan_moves_the_target_with_the_drag_on_screen() {
        // After a pan of dx pixels a world point that was under the cursor stays there.
        let mut cam = OrbitCamera::default();
        let (w, h) = (800.0, 600.0);
        let p = cam.target_m;
        cam.pan(50.0, -30.0, h);
        let (x, y, _) = project(&cam, p, w, h);
        assert!(
            (x - 450.0).abs() < 1e-6 && (y - 270.0).abs() < 1e-6,
            "{x} {y}"
        );
    }
}
