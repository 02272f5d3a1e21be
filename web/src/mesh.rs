//! Triangle and line geometry the renderer draws, built on the CPU.
//!
//! A vertex is a world position and a linear RGBA colour. Solids are shaded here, once,
//! with a fixed directional light (Lambert plus ambient) so the GPU side needs a single
//! unlit shader for 3D solids, lines and 2-D plots alike. Solids are emitted as
//! independent triangles (flat normals per face); lines as vertex pairs.

use nalgebra::{Isometry3, Point3, Vector3};

/// One vertex: position (m, or plot units) and RGBA colour in [0, 1].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vertex {
    pub pos: [f32; 3],
    pub color: [f32; 4],
}

/// Number of f32 per vertex in the GPU buffer layout.
pub const VERTEX_FLOATS: usize = 7;

/// Direction towards the light (world frame, normalised at use) and the ambient term.
const LIGHT_DIR: [f64; 3] = [0.4, 0.3, 0.85];
const AMBIENT: f64 = 0.35;

/// A growing list of triangles (3 vertices each) and line segments (2 each).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mesh {
    pub triangles: Vec<Vertex>,
    pub lines: Vec<Vertex>,
}

/// Shade factor in [AMBIENT, 1] of a surface with world normal `n`.
pub fn shade(n: &Vector3<f64>) -> f64 {
    let l = Vector3::from(LIGHT_DIR).normalize();
    let lambert = n.normalize().dot(&l).max(0.0);
    AMBIENT + (1.0 - AMBIENT) * lambert
}

fn vtx(p: &Point3<f64>, color: [f32; 4]) -> Vertex {
    Vertex {
        pos: [p.x as f32, p.y as f32, p.z as f32],
        color,
    }
}

impl Mesh {
    /// Adds one flat-shaded triangle given in world coordinates (counter-clockwise seen
    /// from outside).
    pub fn triangle(&mut self, a: Point3<f64>, b: Point3<f64>, c: Point3<f64>, rgba: [f32; 4]) {
        let n = (b - a).cross(&(c - a));
        if n.norm() < 1e-15 {
            return;
        }
        let s = shade(&n) as f32;
        let col = [rgba[0] * s, rgba[1] * s, rgba[2] * s, rgba[3]];
        self.triangles
            .extend([vtx(&a, col), vtx(&b, col), vtx(&c, col)]);
    }

    /// Adds a quad a-b-c-d (counter-clockwise) as two triangles.
    pub fn quad(&mut self, p: [Point3<f64>; 4], rgba: [f32; 4]) {
        self.triangle(p[0], p[1], p[2], rgba);
        self.triangle(p[0], p[2], p[3], rgba);
    }

    /// A segment from a to b.
    pub fn line(&mut self, a: [f64; 3], b: [f64; 3], rgba: [f32; 4]) {
        self.lines
            .extend([vtx(&Point3::from(a), rgba), vtx(&Point3::from(b), rgba)]);
    }

    /// Segments through consecutive points.
    pub fn polyline(&mut self, points: &[[f64; 3]], rgba: [f32; 4]) {
        for w in points.windows(2) {
            self.line(w[0], w[1], rgba);
        }
    }

    /// A circle of radius `r` around `center` in the horizontal plane.
    pub fn circle_z(&mut self, center: [f64; 3], r: f64, segments: usize, rgba: [f32; 4]) {
        let pts: Vec<[f64; 3]> = (0..=segments)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / segments as f64;
                [center[0] + r * a.cos(), center[1] + r * a.sin(), center[2]]
            })
            .collect();
        self.polyline(&pts, rgba);
    }

    /// Cylinder of `radius` and `length` along the local z axis of `pose`, centred.
    pub fn cylinder(
        &mut self,
        pose: &Isometry3<f64>,
        radius: f64,
        length: f64,
        n: usize,
        rgba: [f32; 4],
    ) {
        let h = length / 2.0;
        let ring = |i: usize, z: f64| {
            let a = std::f64::consts::TAU * (i % n) as f64 / n as f64;
            pose * Point3::new(radius * a.cos(), radius * a.sin(), z)
        };
        let top = pose * Point3::new(0.0, 0.0, h);
        let bottom = pose * Point3::new(0.0, 0.0, -h);
        for i in 0..n {
            let (b0, b1, t0, t1) = (ring(i, -h), ring(i + 1, -h), ring(i, h), ring(i + 1, h));
            self.quad([b0, b1, t1, t0], rgba);
            self.triangle(top, t0, t1, rgba);
            self.triangle(bottom, b1, b0, rgba);
        }
    }

    /// Box with full side lengths `size`, centred on `pose`.
    pub fn cuboid(&mut self, pose: &Isometry3<f64>, size: [f64; 3], rgba: [f32; 4]) {
        let [hx, hy, hz] = [size[0] / 2.0, size[1] / 2.0, size[2] / 2.0];
        let c = |sx: f64, sy: f64, sz: f64| pose * Point3::new(sx * hx, sy * hy, sz * hz);
        let faces = [
            [
                c(1., -1., -1.),
                c(1., 1., -1.),
                c(1., 1., 1.),
                c(1., -1., 1.),
            ],
            [
                c(-1., 1., -1.),
                c(-1., -1., -1.),
                c(-1., -1., 1.),
                c(-1., 1., 1.),
            ],
            [
                c(1., 1., -1.),
                c(-1., 1., -1.),
                c(-1., 1., 1.),
                c(1., 1., 1.),
            ],
            [
                c(-1., -1., -1.),
                c(1., -1., -1.),
                c(1., -1., 1.),
                c(-1., -1., 1.),
            ],
            [
                c(-1., -1., 1.),
                c(1., -1., 1.),
                c(1., 1., 1.),
                c(-1., 1., 1.),
            ],
            [
                c(-1., 1., -1.),
                c(1., 1., -1.),
                c(1., -1., -1.),
                c(-1., -1., -1.),
            ],
        ];
        for f in faces {
            self.quad(f, rgba);
        }
    }

    /// Sphere of `radius` at `pose` (latitude-longitude tessellation).
    pub fn sphere(&mut self, pose: &Isometry3<f64>, radius: f64, n: usize, rgba: [f32; 4]) {
        let p = |i: usize, j: usize| {
            let th = std::f64::consts::PI * i as f64 / n as f64;
            let ph = std::f64::consts::TAU * j as f64 / (2 * n) as f64;
            pose * Point3::new(
                radius * th.sin() * ph.cos(),
                radius * th.sin() * ph.sin(),
                radius * th.cos(),
            )
        };
        for i in 0..n {
            for j in 0..2 * n {
                self.quad([p(i, j), p(i + 1, j), p(i + 1, j + 1), p(i, j + 1)], rgba);
            }
        }
    }

    /// Torus with major radius `r_major` around the local z axis of `pose` and tube
    /// radius `r_tube` (the thrown ring).
    pub fn torus(
        &mut self,
        pose: &Isometry3<f64>,
        r_major: f64,
        r_tube: f64,
        n: usize,
        rgba: [f32; 4],
    ) {
        let m = (n / 3).max(4);
        let p = |i: usize, j: usize| {
            let u = std::f64::consts::TAU * i as f64 / n as f64;
            let v = std::f64::consts::TAU * j as f64 / m as f64;
            let rr = r_major + r_tube * v.cos();
            pose * Point3::new(rr * u.cos(), rr * u.sin(), r_tube * v.sin())
        };
        for i in 0..n {
            for j in 0..m {
                self.quad([p(i, j), p(i + 1, j), p(i + 1, j + 1), p(i, j + 1)], rgba);
            }
        }
    }

    /// Appends another mesh.
    pub fn extend(&mut self, other: &Mesh) {
        self.triangles.extend_from_slice(&other.triangles);
        self.lines.extend_from_slice(&other.lines);
    }
}

/// Flattens vertices into the GPU layout (x, y, z, r, g, b, a).
pub fn pack(vertices: &[Vertex]) -> Vec<f32> {
    let mut out = Vec::with_capacity(vertices.len() * VERTEX_FLOATS);
    for v in vertices {
        out.extend_from_slice(&v.pos);
        out.extend_from_slice(&v.color);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Translation3;

    /// Signed volume enclosed by a closed triangle mesh (divergence theorem).
    fn volume(tris: &[Vertex]) -> f64 {
        tris.chunks(3)
            .map(|t| {
                let p = |k: usize| {
                    Vector3::new(t[k].pos[0] as f64, t[k].pos[1] as f64, t[k].pos[2] as f64)
                };
                p(0).dot(&p(1).cross(&p(2))) / 6.0
            })
            .sum()
    }

    const W: [f32; 4] = [1.0; 4];

    #[test]
    fn box_volume_and_outward_orientation() {
        let mut m = Mesh::default();
        let pose = Isometry3::translation(0.3, -0.2, 1.0);
        m.cuboid(&pose, [0.2, 0.4, 0.6], W);
        assert_eq!(m.triangles.len(), 36);
        assert!((volume(&m.triangles) - 0.048).abs() < 1e-6);
    }

    #[test]
    fn cylinder_volume_converges_to_pi_r2_l() {
        let mut m = Mesh::default();
        let pose = Isometry3::rotation(Vector3::new(0.3, 0.5, 0.1));
        m.cylinder(&pose, 0.05, 0.4, 64, W);
        // A regular n-gon prism: n/2 r^2 sin(2 pi / n) * l.
        let n = 64.0;
        let exact = n / 2.0 * 0.05f64.powi(2) * (std::f64::consts::TAU / n).sin() * 0.4;
        assert!((volume(&m.triangles) - exact).abs() < 1e-6 * exact.max(1e-3));
    }

    #[test]
    fn torus_and_sphere_volumes_are_close_to_analytic() {
        let mut t = Mesh::default();
        t.torus(
            &Isometry3::from_parts(Translation3::new(1.0, 0.0, 0.5), Default::default()),
            0.075,
            0.01,
            96,
            W,
        );
        let exact = 2.0 * std::f64::consts::PI.powi(2) * 0.075 * 0.01f64.powi(2);
        assert!((volume(&t.triangles) / exact - 1.0).abs() < 0.05);
        let mut s = Mesh::default();
        s.sphere(&Isometry3::identity(), 0.1, 24, W);
        let exact = 4.0 / 3.0 * std::f64::consts::PI * 1e-3;
        assert!((volume(&s.triangles) / exact - 1.0).abs() < 0.03);
    }

    #[test]
    fn shading_is_brightest_facing_the_light_and_never_below_ambient() {
        let l = Vector3::from(LIGHT_DIR);
        assert!((shade(&l) - 1.0).abs() < 1e-12);
        assert!((shade(&-l) - AMBIENT).abs() < 1e-12);
    }

    #[test]
    fn circle_closes_and_pack_is_seven_floats() {
        let mut m = Mesh::default();
        m.circle_z([1.0, 2.0, 0.0], 0.5, 32, W);
        assert_eq!(m.lines.len(), 64);
        assert_eq!(m.lines.first().unwrap().pos, m.lines.last().unwrap().pos);
        let packed = pack(&m.lines);
        assert_eq!(packed.len(), 64 * VERTEX_FLOATS);
        assert_eq!(packed[0], 1.5);
    }
}
