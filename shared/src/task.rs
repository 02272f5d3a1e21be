//! Task geometry of ring tossing: the fixed grasp, the target, ballistic flight and the
//! success criterion.
//!
//! Frames: world W (floor origin under the base, z up, x towards alpha = 0), TCP, ring R
//! (x_R the horizontal release direction, z_R the ring normal, up at release).

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// The fixed grasp: pose of the ring frame in the TCP frame,
/// `Trans(0, 0, offset) * Rx(-90 deg)`. The ring centre lies on z_TCP, x_R = x_TCP and
/// z_R = +y_TCP.
pub fn tcp_from_ring(grasp_offset_m: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(0.0, 0.0, grasp_offset_m),
        UnitQuaternion::from_euler_angles(-std::f64::consts::FRAC_PI_2, 0.0, 0.0),
    )
}

/// World position of a peg at polar distance `r_m` and angle `angle_rad` (from +x
/// towards +y), on the floor.
pub fn target_xy(r_m: f64, angle_rad: f64) -> [f64; 2] {
    [r_m * angle_rad.cos(), r_m * angle_rad.sin()]
}

/// Horizontal release speed that carries a projectile released with zero vertical
/// velocity at height `z_release_m` over `d_xy_m` horizontally while it falls to
/// `z_target_m`: |v| = d_xy sqrt(g / (2 (z_release - z_target))).
pub fn release_speed(d_xy_m: f64, z_release_m: f64, z_target_m: f64, g: f64) -> f64 {
    d_xy_m * (g / (2.0 * (z_release_m - z_target_m))).sqrt()
}

/// Where a drag-free projectile crosses the plane z = `z_plane_m` on its way down, or
/// None if it never reaches that height going down.
pub fn ballistic_crossing(
    position: Vector3<f64>,
    velocity: Vector3<f64>,
    z_plane_m: f64,
    g: f64,
) -> Option<[f64; 2]> {
    // z(t) = z0 + vz t - g t^2 / 2 = z_plane  ->  the larger root.
    let a = 0.5 * g;
    let b = -velocity.z;
    let c = z_plane_m - position.z;
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return None;
    }
    let t = (-b + disc.sqrt()) / (2.0 * a);
    if t < 0.0 {
        return None;
    }
    Some([position.x + velocity.x * t, position.y + velocity.y * t])
}

/// Horizontal distance between a landing point and the target.
pub fn landing_error(landing: [f64; 2], target: [f64; 2]) -> f64 {
    ((landing[0] - target[0]).powi(2) + (landing[1] - target[1]).powi(2)).sqrt()
}

/// The paper's success criterion: where the ring centre crosses the peg's top height it
/// is within `success_radius_m` (ring radius minus peg radius) of the peg axis.
pub fn is_success(landing: [f64; 2], target: [f64; 2], success_radius_m: f64) -> bool {
    landing_error(landing, target) < success_radius_m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grasp_axes_are_the_fixed_ring_grasp() {
        let g = tcp_from_ring(0.085);
        // x_R = x_TCP, z_R = +y_TCP, y_R = -z_TCP, centre on z_TCP.
        assert!((g.rotation * Vector3::x() - Vector3::x()).norm() < 1e-12);
        assert!((g.rotation * Vector3::z() - Vector3::y()).norm() < 1e-12);
        assert!((g.rotation * Vector3::y() + Vector3::z()).norm() < 1e-12);
        assert!((g.translation.vector - Vector3::new(0.0, 0.0, 0.085)).norm() < 1e-15);
    }

    #[test]
    fn release_speed_reaches_the_target() {
        // Release 1.2 m high, 1.7 m from the target: fall of 1.1 m to the peg top.
        let g = 9.81;
        let v = release_speed(1.7, 1.2, 0.1, g);
        let land = ballistic_crossing(
            Vector3::new(0.1, 0.0, 1.2),
            Vector3::new(v, 0.0, 0.0),
            0.1,
            g,
        )
        .unwrap();
        assert!((land[0] - 1.8).abs() < 1e-12, "{land:?}");
        assert!(land[1].abs() < 1e-12);
        // Hand check: t = sqrt(2 * 1.1 / 9.81) = 0.47356 s, v = 1.7 / t = 3.58985 m/s.
        assert!((v - 3.589_85).abs() < 1e-4, "{v}");
    }

    #[test]
    fn crossing_takes_the_descending_root() {
        // Thrown upward from below the plane: crosses going up first, then down.
        let land = ballistic_crossing(
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(1.0, 0.0, 5.0),
            1.0,
            10.0,
        )
        .unwrap();
        // z = 5t - 5t^2 = 1 -> t = (5 + sqrt(5)) / 10 = 0.72361.
        assert!((land[0] - 0.723_606_8).abs() < 1e-6);
        assert!(
            ballistic_crossing(Vector3::zeros(), Vector3::new(1.0, 0.0, 1.0), 5.0, 10.0).is_none()
        );
    }

    #[test]
    fn success_uses_the_radius() {
        assert!(is_success([1.06, 0.0], [1.0, 0.0], 0.07));
        assert!(!is_success([1.0, 0.071], [1.0, 0.0], 0.07));
    }
}
