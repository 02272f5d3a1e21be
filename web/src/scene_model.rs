//! What the 3D view draws, as meshes: the floor with its distance grid and rings, the
//! table, the peg at the target, the arm at a joint configuration (links from the
//! robot description's primitives, placed by the shared forward kinematics) and the
//! ring held in the grasp or in flight.

use dammp_shared::robot::Primitive;
use dammp_shared::{JointVector, Robot, SceneConfig};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::mesh::Mesh;

/// Colours (linear RGBA) and sizes of the scene drawing.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneStyle {
    pub floor: [f32; 4],
    pub grid: [f32; 4],
    pub ring_line: [f32; 4],
    pub table: [f32; 4],
    pub peg: [f32; 4],
    pub arm: [f32; 4],
    pub ring: [f32; 4],
    /// Alpha of the ghosted (planned) arm.
    pub ghost_alpha: f32,
    /// Half extent of the drawn floor square, metres.
    pub floor_half_m: f64,
    /// Spacing of grid lines and distance rings, metres.
    pub grid_step_m: f64,
    /// Segments of round shapes.
    pub segments: usize,
}

impl Default for SceneStyle {
    fn default() -> Self {
        Self {
            floor: [0.20, 0.22, 0.25, 1.0],
            grid: [0.32, 0.35, 0.40, 1.0],
            ring_line: [0.55, 0.60, 0.68, 1.0],
            table: [0.55, 0.42, 0.30, 1.0],
            peg: [0.85, 0.85, 0.30, 1.0],
            arm: [0.78, 0.80, 0.84, 1.0],
            ring: [0.95, 0.35, 0.20, 1.0],
            ghost_alpha: 0.3,
            floor_half_m: 3.5,
            grid_step_m: 0.5,
            segments: 20,
        }
    }
}

/// Floor, grid, distance rings around the base and the table (drawn once).
pub fn static_scene(scene: &SceneConfig, style: &SceneStyle) -> Mesh {
    let mut m = Mesh::default();
    let h = style.floor_half_m;
    let z = -0.005;
    m.quad(
        [[-h, -h, z], [h, -h, z], [h, h, z], [-h, h, z]].map(nalgebra::Point3::from),
        style.floor,
    );
    let n = (h / style.grid_step_m).round() as i64;
    for i in -n..=n {
        let v = i as f64 * style.grid_step_m;
        m.line([v, -h, 0.0], [v, h, 0.0], style.grid);
        m.line([-h, v, 0.0], [h, v, 0.0], style.grid);
    }
    for k in 1..=n {
        m.circle_z(
            [0.0, 0.0, 0.001],
            k as f64 * style.grid_step_m,
            96,
            style.ring_line,
        );
    }
    let t = &scene.table;
    let table_pose = Isometry3::translation(t.center_xy_m[0], t.center_xy_m[1], t.height_m / 2.0);
    m.cuboid(
        &table_pose,
        [t.size_xy_m[0], t.size_xy_m[1], t.height_m],
        style.table,
    );
    m
}

/// The peg standing at `target_xy` and the success circle around it.
pub fn peg(scene: &SceneConfig, target_xy: [f64; 2], style: &SceneStyle, circle: [f32; 4]) -> Mesh {
    let mut m = Mesh::default();
    let p = &scene.peg;
    let pose = Isometry3::translation(target_xy[0], target_xy[1], p.height_m / 2.0);
    m.cylinder(&pose, p.radius_m.max(0.01), p.height_m, 12, style.peg);
    m.circle_z(
        [target_xy[0], target_xy[1], 0.002],
        scene.success_radius_m(),
        48,
        circle,
    );
    m
}

fn primitive_mesh(m: &mut Mesh, pose: &Isometry3<f64>, prim: &Primitive, n: usize, rgba: [f32; 4]) {
    match prim {
        Primitive::Cylinder { radius, length } => m.cylinder(pose, *radius, *length, n, rgba),
        Primitive::Box { size } => m.cuboid(pose, *size, rgba),
        Primitive::Sphere { radius } => m.sphere(pose, *radius, n / 2, rgba),
        Primitive::Capsule { radius, length } => {
            m.cylinder(pose, *radius, *length, n, rgba);
            for s in [-0.5, 0.5] {
                let cap = pose * Isometry3::translation(0.0, 0.0, s * length);
                m.sphere(&cap, *radius, n / 2, rgba);
            }
        }
    }
}

/// The arm at `q`: every link's primitives at its forward-kinematics pose, with alpha
/// `alpha` (1 for the executed arm, the ghost alpha for the plan).
pub fn arm(robot: &Robot, q: &JointVector, style: &SceneStyle, alpha: f32) -> Mesh {
    let mut m = Mesh::default();
    let poses = robot.fk_links(q, &[]);
    let rgba = [style.arm[0], style.arm[1], style.arm[2], alpha];
    for (link, world_from_link) in robot.links.iter().zip(&poses) {
        for shape in &link.collision {
            let pose = world_from_link * shape.link_from_shape;
            primitive_mesh(&mut m, &pose, &shape.primitive, style.segments, rgba);
        }
    }
    m
}

/// World pose of the ring held in the grasp at `q`.
pub fn held_ring_pose(robot: &Robot, scene: &SceneConfig, q: &JointVector) -> Isometry3<f64> {
    robot.fk_tcp(q) * dammp_shared::task::tcp_from_ring(scene.ring.grasp_offset_m)
}

/// The ring as a torus at `world_from_ring` (its normal along the local z axis).
pub fn ring(scene: &SceneConfig, world_from_ring: &Isometry3<f64>, style: &SceneStyle) -> Mesh {
    let mut m = Mesh::default();
    let tube = scene.ring.tube_radius_m.max(0.006);
    m.torus(world_from_ring, scene.ring.radius_m, tube, 32, style.ring);
    m
}

/// The ring in flight at `position`, level, spun `spin_rad` about z.
pub fn flying_ring_pose(position: [f64; 3], spin_rad: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(position[0], position[1], position[2]),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), spin_rad),
    )
}

/// The band of distances a flow's trials landed at, on the floor around the base axis:
/// a translucent annulus from `r_lo` to `r_hi` m with its two edge circles. Inside it
/// DA-MMP has learned from executed throws; outside it extrapolates.
pub fn trial_band(m: &mut Mesh, r_lo: f64, r_hi: f64, fill: [f32; 4], edge: [f32; 4]) {
    if !(r_lo.is_finite() && r_hi.is_finite() && 0.0 <= r_lo && r_lo < r_hi) {
        return;
    }
    let z = 0.002;
    let n = 128;
    let at = |r: f64, i: usize| {
        let a = std::f64::consts::TAU * i as f64 / n as f64;
        nalgebra::Point3::new(r * a.cos(), r * a.sin(), z)
    };
    for i in 0..n {
        m.quad(
            [at(r_lo, i), at(r_hi, i), at(r_hi, i + 1), at(r_lo, i + 1)],
            fill,
        );
    }
    m.circle_z([0.0, 0.0, z], r_lo, n, edge);
    m.circle_z([0.0, 0.0, z], r_hi, n, edge);
}

/// A small cross marker on the floor at `xy`.
pub fn floor_cross(m: &mut Mesh, xy: [f64; 2], half_m: f64, rgba: [f32; 4]) {
    let z = 0.003;
    m.line(
        [xy[0] - half_m, xy[1] - half_m, z],
        [xy[0] + half_m, xy[1] + half_m, z],
        rgba,
    );
    m.line(
        [xy[0] - half_m, xy[1] + half_m, z],
        [xy[0] + half_m, xy[1] - half_m, z],
        rgba,
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_trial_band_covers_its_distances_only() {
        let mut m = Mesh::default();
        trial_band(
            &mut m,
            1.47,
            2.03,
            [0.2, 0.6, 0.9, 0.25],
            [0.3, 0.7, 1.0, 1.0],
        );
        assert_eq!(m.triangles.len(), 128 * 2 * 3);
        for v in &m.triangles {
            let r = f64::from(v.pos[0]).hypot(f64::from(v.pos[1]));
            assert!((1.47 - 1e-5..=2.03 + 1e-5).contains(&r), "vertex at {r} m");
            assert!(v.pos[2] > 0.0, "the band lies on the floor, above it");
        }
        let radii: Vec<f64> = m
            .lines
            .iter()
            .map(|v| f64::from(v.pos[0]).hypot(f64::from(v.pos[1])))
            .collect();
        assert!(radii.iter().any(|r| (r - 1.47).abs() < 1e-5));
        assert!(radii.iter().any(|r| (r - 2.03).abs() < 1e-5));
        // An empty or reversed band draws nothing.
        let mut none = Mesh::default();
        trial_band(&mut none, 2.0, 1.5, [1.0; 4], [1.0; 4]);
        trial_band(&mut none, f64::NAN, 1.5, [1.0; 4], [1.0; 4]);
        assert!(none.triangles.is_empty() && none.lines.is_empty());
    }

    fn setup() -> (Robot, SceneConfig) {
        let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../assets");
        let scene: SceneConfig =
            toml::from_str(&std::fs::read_to_string(format!("{root}/config/scene.toml")).unwrap())
                .unwrap();
        let urdf = std::fs::read_to_string(format!("{root}/{}", scene.robot.urdf)).unwrap();
        let b = scene.robot.base_xyz_m;
        let robot = Robot::from_urdf_str(
            &urdf,
            &scene.robot.tcp_link,
            Isometry3::translation(b[0], b[1], b[2]),
        )
        .unwrap();
        (robot, scene)
    }

    #[test]
    fn arm_mesh_lies_above_the_table_and_follows_joint_one() {
        let (robot, _) = setup();
        let style = SceneStyle::default();
        let q0 = [0.0; 6];
        let m0 = arm(&robot, &q0, &style, 1.0);
        assert!(!m0.triangles.is_empty());
        let moved = m0
            .triangles
            .iter()
            .zip(&m1_triangles(&robot, &style))
            .filter(|(a, b)| a != b)
            .count();
        assert!(
            moved > m0.triangles.len() / 2,
            "most of the arm turns with joint 1"
        );
        let min_z = m0
            .triangles
            .iter()
            .map(|v| v.pos[2])
            .fold(f32::MAX, f32::min);
        assert!(min_z > 0.7, "arm reaches below the table top: {min_z}");
        // Turning joint 1 by 90 degrees rotates every vertex about the base axis, except
        // those of the base link, which stay put.
        let q1 = [std::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0, 0.0, 0.0];
        let m1 = arm(&robot, &q1, &style, 1.0);
        let j1 = robot.arm_joint(0);
        let c = robot.fk_links(&q0, &[])[j1.child_link].translation.vector;
        for (a, b) in m0.triangles.iter().zip(&m1.triangles) {
            // Rotation by +90 degrees about the vertical axis through (cx, cy).
            let (x, y) = (a.pos[0] as f64 - c.x, a.pos[1] as f64 - c.y);
            let rotated = (b.pos[0] as f64 - (c.x - y)).abs() < 1e-5
                && (b.pos[1] as f64 - (c.y + x)).abs() < 1e-5;
            assert!(rotated || a == b, "{a:?} -> {b:?}");
        }
    }

    fn m1_triangles(robot: &Robot, style: &SceneStyle) -> Vec<crate::mesh::Vertex> {
        arm(
            robot,
            &[std::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0, 0.0, 0.0],
            style,
            1.0,
        )
        .triangles
    }

    #[test]
    fn held_ring_centre_is_the_grasp_offset_along_tcp_z() {
        let (robot, scene) = setup();
        let q = [0.2, 0.4, -0.6, 0.1, 0.3, -0.2];
        let tcp = robot.fk_tcp(&q);
        let ring = held_ring_pose(&robot, &scene, &q);
        let expect = tcp * nalgebra::Point3::new(0.0, 0.0, scene.ring.grasp_offset_m);
        assert!((ring.translation.vector - expect.coords).norm() < 1e-12);
    }

    #[test]
    fn static_scene_has_the_table_top_at_its_height() {
        let (_, scene) = setup();
        let m = static_scene(&scene, &SceneStyle::default());
        let top = m
            .triangles
            .iter()
            .map(|v| v.pos[2])
            .fold(f32::MIN, f32::max);
        assert!((top as f64 - scene.table.height_m).abs() < 1e-6);
    }
}
