//! Discrete collision checking of one arm configuration with parry3d.
//!
//! # Scheme
//! The arm is a set of *bodies*, each rigidly attached to one URDF link: every link
//! with collision primitives (URDF cylinders along local z become parry cylinders along
//! local y through a fixed +90 deg rotation about x; boxes become cuboids), the two
//! fingers at their closed value 0, and the held ring, a torus of radius
//! `ring.radius_m` and tube `ring.tube_radius_m` approximated by
//! [`CollisionConfig::ring_capsules`] capsules whose end points lie on the ring's centre
//! circle, attached to the TCP through the fixed grasp `tcp_from_ring`. The ring is part
//! of the arm.
//!
//! The environment is the table (a box from the floor to `table.height_m`) and the floor
//! (z = 0). The environment margin inflates both: the table becomes a rounded box (the
//! exact Minkowski sum of the box and a ball of the margin) and the floor rises to
//! z = margin. The fixed base link stands on the table by design and is checked only
//! against the moving bodies (self collision), never against the environment.
//!
//! Self collision is checked between every pair of bodies except:
//! - parent-child pairs (bodies whose links are joined by one joint);
//! - pairs that move rigidly together (their relative pose does not depend on q: the
//!   closed fingers, `arm_seg6` and the held ring, which the fingers pinch);
//! - pairs already touching at q = 0 (the URDF's primitives overlap at the joints);
//! - the ring and `arm_seg5`: the ring lies beyond `arm_seg6` on joint 6's axis, which
//!   is also `arm_seg5`'s axis, so the two can never meet.
//!
//! [`CollisionModel::excluded_pairs`] lists the resulting exclusions with their reason.
//!
//! # Speed
//! All shapes are built once (parry3d's f32 shapes; poses are converted from the f64
//! kinematics at the boundary). A check runs forward kinematics once (a parent-first
//! walk of the joint tree, `collision_fk`), then tests each
//! body's bounding sphere against the floor, the table's AABB and the other bodies'
//! spheres; only bodies that pass are placed part by part (closed-form AABBs), and only
//! parts whose AABBs overlap reach parry's GJK intersection test. Measured in release:
//! ~1-2 us per check (uniformly random configurations and accepted release
//! configurations alike; `examples/goal_manifold.rs`).

use dammp_shared::robot::Primitive;
use dammp_shared::task::tcp_from_ring;
use dammp_shared::{JointVector, Robot};
use nalgebra::{Isometry3, Vector3};
use parry3d::bounding_volume::Aabb;
use parry3d::math::{Pose, Rotation, Vector};
use parry3d::query::intersection_test;
use parry3d::shape::SharedShape;
use serde::{Deserialize, Serialize};

mod fk;

use crate::config::Setup;
use fk::LinkChain;

/// Tunables of the collision model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CollisionConfig {
    /// Clearance required between the arm (with the ring) and the table and floor,
    /// metres. Default 0: contact is collision.
    pub environment_margin_m: f64,
    /// Number of capsules approximating the ring torus. Default 16 (the same
    /// 16 capsules as the simulator's ring); with end points on the centre
    /// circle the chords sit at most R (1 - cos(pi / n)) = 1.4 mm inside it.
    pub ring_capsules: usize,
}

impl Default for CollisionConfig {
    fn default() -> Self {
        Self {
            environment_margin_m: 0.0,
            ring_capsules: 16,
        }
    }
}

/// Errors while building the collision model.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum CollisionError {
    #[error("environment margin must be a non-negative finite number of metres, got {margin_m}")]
    BadMargin { margin_m: f64 },
    #[error("the ring needs at least 3 capsules, got {count}")]
    TooFewRingCapsules { count: usize },
    #[error("the robot has no link named `{name}`")]
    MissingLink { name: String },
}

/// Why a pair of bodies is never checked against each other.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ExclusionReason {
    ParentChild,
    Rigid,
    TouchingAtZero,
    Unreachable,
}

/// One excluded pair, by body name.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ExcludedPair {
    pub a: String,
    pub b: String,
    pub reason: ExclusionReason,
}

/// Whether the ring is in the gripper.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Ring {
    Held,
    Gone,
}

/// Name of the ring body in collision reports.
pub const RING_BODY: &str = "ring";

struct Part {
    link_from_part: Pose,
    shape: SharedShape,
}

struct Body {
    name: String,
    link: usize,
    parts: Vec<Part>,
    /// Bounding sphere of all parts, in the link frame.
    sphere_center_link: Vector,
    sphere_radius_m: f32,
    /// Fixed bodies (the base) are not checked against the environment.
    moving: bool,
}

struct Obstacle {
    name: &'static str,
    world_from_shape: Pose,
    shape: SharedShape,
    aabb: Aabb,
}

/// A part placed in the world for one configuration.
struct Placed {
    world_from_part: Pose,
    aabb: Aabb,
}

/// The collision model of arm, held ring and environment.
pub struct CollisionModel {
    robot: Robot,
    chain: LinkChain,
    bodies: Vec<Body>,
    /// Table; the floor is handled by `floor_z_m`.
    obstacles: Vec<Obstacle>,
    floor_z_m: f32,
    self_pairs: Vec<(usize, usize)>,
    excluded: Vec<ExcludedPair>,
}

fn pose_from_isometry(iso: &Isometry3<f64>) -> Pose {
    let t = iso.translation.vector;
    let q = iso.rotation.coords; // (x, y, z, w)
    Pose::from_parts(
        Vector::new(t.x as f32, t.y as f32, t.z as f32),
        Rotation::from_xyzw(q.x as f32, q.y as f32, q.z as f32, q.w as f32).normalize(),
    )
}

/// Parry shape for a URDF primitive, and the rotation that takes parry's local frame
/// (cylinders and capsules along y) to the URDF's (along z).
fn shape_from_primitive(p: &Primitive) -> (SharedShape, Isometry3<f64>) {
    let z_from_y = Isometry3::rotation(Vector3::x() * std::f64::consts::FRAC_PI_2);
    match *p {
        Primitive::Cylinder { radius, length } => (
            SharedShape::cylinder(length as f32 / 2.0, radius as f32),
            z_from_y,
        ),
        Primitive::Capsule { radius, length } => {
            let h = length as f32 / 2.0;
            let (a, b) = (Vector::new(0.0, 0.0, -h), Vector::new(0.0, 0.0, h));
            (
                SharedShape::capsule(a, b, radius as f32),
                Isometry3::identity(),
            )
        }
        Primitive::Box { size } => (
            SharedShape::cuboid(
                size[0] as f32 / 2.0,
                size[1] as f32 / 2.0,
                size[2] as f32 / 2.0,
            ),
            Isometry3::identity(),
        ),
        Primitive::Sphere { radius } => (SharedShape::ball(radius as f32), Isometry3::identity()),
    }
}

fn aabbs_overlap(a: &Aabb, b: &Aabb) -> bool {
    a.mins.x <= b.maxs.x
        && b.mins.x <= a.maxs.x
        && a.mins.y <= b.maxs.y
        && b.mins.y <= a.maxs.y
        && a.mins.z <= b.maxs.z
        && b.mins.z <= a.maxs.z
}

fn parts_intersect(pa: &Part, wa: &Placed, pb: &Part, wb: &Placed) -> bool {
    aabbs_overlap(&wa.aabb, &wb.aabb)
        && intersection_test(
            &wa.world_from_part,
            pa.shape.as_ref(),
            &wb.world_from_part,
            pb.shape.as_ref(),
        )
        .map(|r| r.intersecting)
        .unwrap_or(true)
}

fn bounding_sphere(parts: &[Part]) -> (Vector, f32) {
    let mut aabb = Aabb::new_invalid();
    for p in parts {
        let b = p.shape.compute_aabb(&p.link_from_part);
        aabb.mins = aabb.mins.min(b.mins);
        aabb.maxs = aabb.maxs.max(b.maxs);
    }
    let center = (aabb.mins + aabb.maxs) * 0.5;
    let radius = parts
        .iter()
        .map(|p| {
            let s = p.shape.compute_bounding_sphere(&p.link_from_part);
            (s.center - center).length() + s.radius
        })
        .fold(0.0, f32::max);
    (center, radius)
}

fn ring_parts(setup: &Setup, count: usize) -> Vec<Part> {
    let ring = &setup.scene.ring;
    let tcp_from_ring = tcp_from_ring(ring.grasp_offset_m);
    let point = |k: usize| {
        let a = std::f64::consts::TAU * k as f64 / count as f64;
        nalgebra::Point3::new(ring.radius_m * a.cos(), ring.radius_m * a.sin(), 0.0)
    };
    (0..count)
        .map(|k| {
            let (a, b) = (tcp_from_ring * point(k), tcp_from_ring * point(k + 1));
            let v = |p: nalgebra::Point3<f64>| Vector::new(p.x as f32, p.y as f32, p.z as f32);
            Part {
                link_from_part: Pose::IDENTITY,
                shape: SharedShape::capsule(v(a), v(b), ring.tube_radius_m as f32),
            }
        })
        .collect()
}

fn link_bodies(robot: &Robot) -> Vec<Body> {
    let mut bodies = Vec::new();
    for (li, link) in robot.links.iter().enumerate() {
        if link.collision.is_empty() {
            continue;
        }
        let parts = link
            .collision
            .iter()
            .map(|s| {
                let (shape, urdf_from_parry) = shape_from_primitive(&s.primitive);
                Part {
                    link_from_part: pose_from_isometry(&(s.link_from_shape * urdf_from_parry)),
                    shape,
                }
            })
            .collect();
        bodies.push(finish_body(
            link.name.clone(),
            li,
            parts,
            link.parent_joint.is_some(),
        ));
    }
    bodies
}

fn finish_body(name: String, link: usize, parts: Vec<Part>, moving: bool) -> Body {
    let (sphere_center_link, sphere_radius_m) = bounding_sphere(&parts);
    Body {
        name,
        link,
        parts,
        sphere_center_link,
        sphere_radius_m,
        moving,
    }
}

fn table_obstacle(setup: &Setup, margin: f32) -> Obstacle {
    let t = &setup.scene.table;
    let half = Vector::new(
        t.size_xy_m[0] as f32 / 2.0,
        t.size_xy_m[1] as f32 / 2.0,
        t.height_m as f32 / 2.0,
    );
    let center = Vector::new(
        t.center_xy_m[0] as f32,
        t.center_xy_m[1] as f32,
        t.height_m as f32 / 2.0,
    );
    let shape = if margin > 0.0 {
        SharedShape::round_cuboid(half.x, half.y, half.z, margin)
    } else {
        SharedShape::cuboid(half.x, half.y, half.z)
    };
    let world_from_shape = Pose::from_translation(center);
    let aabb = shape.compute_aabb(&world_from_shape);
    Obstacle {
        name: "table",
        world_from_shape,
        shape,
        aabb,
    }
}

impl CollisionModel {
    /// Builds every shape of the scene `setup` describes.
    pub fn new(setup: &Setup, config: &CollisionConfig) -> Result<Self, CollisionError> {
        let margin = config.environment_margin_m;
        if !(margin.is_finite() && margin >= 0.0) {
            return Err(CollisionError::BadMargin { margin_m: margin });
        }
        if config.ring_capsules < 3 {
            return Err(CollisionError::TooFewRingCapsules {
                count: config.ring_capsules,
            });
        }
        let robot = setup.robot.clone();
        let mut bodies = link_bodies(&robot);
        let ring = finish_body(
            RING_BODY.to_string(),
            robot.tcp_link,
            ring_parts(setup, config.ring_capsules),
            true,
        );
        bodies.push(ring);
        let mut model = Self {
            chain: LinkChain::new(&robot),
            robot,
            bodies,
            obstacles: vec![table_obstacle(setup, margin as f32)],
            floor_z_m: margin as f32,
            self_pairs: Vec::new(),
            excluded: Vec::new(),
        };
        model.choose_self_pairs()?;
        Ok(model)
    }

    fn body_index(&self, name: &str) -> Result<usize, CollisionError> {
        self.bodies
            .iter()
            .position(|b| b.name == name)
            .ok_or_else(|| CollisionError::MissingLink {
                name: name.to_string(),
            })
    }

    /// Link that carries body `b` when walking towards the root past links without
    /// collision shapes (the TCP frame for the ring counts as `arm_seg6`).
    fn carrier_link(&self, link: usize) -> usize {
        let mut l = link;
        while !self
            .bodies
            .iter()
            .any(|b| b.link == l && b.name != RING_BODY)
        {
            match self.robot.links[l].parent_joint {
                Some(j) => l = self.robot.joints[j].parent_link,
                None => break,
            }
        }
        l
    }

    fn parent_body_link(&self, link: usize) -> Option<usize> {
        let j = self.robot.links[link].parent_joint?;
        Some(self.carrier_link(self.robot.joints[j].parent_link))
    }

    fn classify(&self, a: usize, b: usize, placed: &[Vec<Placed>]) -> Option<ExclusionReason> {
        let (la, lb) = (
            self.carrier_link(self.bodies[a].link),
            self.carrier_link(self.bodies[b].link),
        );
        let ring = [a, b]
            .into_iter()
            .find(|&i| self.bodies[i].name == RING_BODY);
        let other = if ring == Some(a) { lb } else { la };
        let seg6 = self.robot.link_index("arm_seg6");
        let seg5 = self.robot.link_index("arm_seg5");
        let fingers: Vec<usize> = self
            .robot
            .finger_joints
            .iter()
            .map(|&j| self.robot.joints[j].child_link)
            .collect();
        let rigid_group = |l: usize| Some(l) == seg6 || fingers.contains(&l);
        if ring.is_some() {
            if rigid_group(other) {
                return Some(ExclusionReason::Rigid);
            }
            if Some(other) == seg5 {
                return Some(ExclusionReason::Unreachable);
            }
        } else {
            if self.parent_body_link(la) == Some(lb) || self.parent_body_link(lb) == Some(la) {
                return Some(ExclusionReason::ParentChild);
            }
            if la == lb || (rigid_group(la) && rigid_group(lb)) {
                return Some(ExclusionReason::Rigid);
            }
        }
        if self.bodies_intersect(a, b, &placed[a], &placed[b]) {
            return Some(ExclusionReason::TouchingAtZero);
        }
        None
    }

    fn choose_self_pairs(&mut self) -> Result<(), CollisionError> {
        self.body_index(RING_BODY)?;
        self.body_index("arm_seg6")?;
        let placed = self.place_all(&[0.0; dammp_shared::DOF]);
        let n = self.bodies.len();
        for a in 0..n {
            for b in a + 1..n {
                match self.classify(a, b, &placed) {
                    None => self.self_pairs.push((a, b)),
                    Some(reason) => self.excluded.push(ExcludedPair {
                        a: self.bodies[a].name.clone(),
                        b: self.bodies[b].name.clone(),
                        reason,
                    }),
                }
            }
        }
        Ok(())
    }

    /// Pairs of bodies never checked against each other, with the reason.
    pub fn excluded_pairs(&self) -> &[ExcludedPair] {
        &self.excluded
    }

    /// Pairs of bodies checked for self collision, by name.
    pub fn checked_pairs(&self) -> Vec<(String, String)> {
        self.self_pairs
            .iter()
            .map(|&(a, b)| (self.bodies[a].name.clone(), self.bodies[b].name.clone()))
            .collect()
    }

    /// Names of the arm's bodies (links with shapes, then the ring).
    pub fn body_names(&self) -> Vec<&str> {
        self.bodies.iter().map(|b| b.name.as_str()).collect()
    }

    /// World pose of each body's link for configuration `q`.
    fn link_poses(&self, q: &JointVector) -> Vec<Pose> {
        let all_links = self.chain.poses(q);
        self.bodies
            .iter()
            .map(|b| pose_from_isometry(&all_links[b.link]))
            .collect()
    }

    /// Every part of every body placed for configuration `q`.
    fn place_all(&self, q: &JointVector) -> Vec<Vec<Placed>> {
        let links = self.link_poses(q);
        self.bodies
            .iter()
            .zip(&links)
            .map(|(body, link)| place_parts(body, link))
            .collect()
    }

    fn bodies_intersect(
        &self,
        a: usize,
        b: usize,
        placed_a: &[Placed],
        placed_b: &[Placed],
    ) -> bool {
        let (ba, bb) = (&self.bodies[a], &self.bodies[b]);
        ba.parts.iter().zip(placed_a).any(|(pa, wa)| {
            bb.parts
                .iter()
                .zip(placed_b)
                .any(|(pb, wb)| parts_intersect(pa, wa, pb, wb))
        })
    }

    fn body_hits_environment(&self, body: usize, placed: &[Placed]) -> Option<&'static str> {
        let b = &self.bodies[body];
        if !b.moving {
            return None;
        }
        if placed.iter().any(|p| p.aabb.mins.z < self.floor_z_m) {
            return Some("floor");
        }
        for obstacle in &self.obstacles {
            let hit = b.parts.iter().zip(placed).any(|(part, w)| {
                aabbs_overlap(&w.aabb, &obstacle.aabb)
                    && intersection_test(
                        &w.world_from_part,
                        part.shape.as_ref(),
                        &obstacle.world_from_shape,
                        obstacle.shape.as_ref(),
                    )
                    .map(|r| r.intersecting)
                    .unwrap_or(true)
            });
            if hit {
                return Some(obstacle.name);
            }
        }
        None
    }

    fn sphere_world(&self, body: usize, world_from_link: &Pose) -> (Vector, f32) {
        let b = &self.bodies[body];
        (
            world_from_link.transform_point(b.sphere_center_link),
            b.sphere_radius_m,
        )
    }

    /// The first colliding pair at `q`, (arm body, other body or `table` / `floor`), or
    /// None when the configuration is free. A configuration with a non-finite value is
    /// reported as colliding with the pair ("configuration", "not finite").
    pub fn first_collision(&self, q: &JointVector) -> Option<(String, String)> {
        self.first_collision_of(q, Ring::Held)
    }

    /// As [`CollisionModel::first_collision`] for the arm alone, after the ring has
    /// left the gripper.
    pub fn first_collision_without_ring(&self, q: &JointVector) -> Option<(String, String)> {
        self.first_collision_of(q, Ring::Gone)
    }

    fn first_collision_of(&self, q: &JointVector, ring: Ring) -> Option<(String, String)> {
        if q.iter().any(|v| !v.is_finite()) {
            return Some(("configuration".into(), "not finite".into()));
        }
        let links = self.link_poses(q);
        // Parts are placed only for bodies whose bounding sphere is near something.
        let mut placed: Vec<Option<Vec<Placed>>> = (0..self.bodies.len()).map(|_| None).collect();
        let place = |i: usize, placed: &mut Vec<Option<Vec<Placed>>>| {
            if placed[i].is_none() {
                placed[i] = Some(place_parts(&self.bodies[i], &links[i]));
            }
        };
        let skip = |i: usize| ring == Ring::Gone && self.bodies[i].name == RING_BODY;
        for i in 0..self.bodies.len() {
            if skip(i) || !self.sphere_near_environment(i, &links[i]) {
                continue;
            }
            place(i, &mut placed);
            if let Some(env) = self.body_hits_environment(i, placed[i].as_deref().unwrap_or(&[])) {
                return Some((self.bodies[i].name.clone(), env.to_string()));
            }
        }
        let spheres: Vec<(Vector, f32)> = (0..self.bodies.len())
            .map(|i| self.sphere_world(i, &links[i]))
            .collect();
        for &(a, b) in &self.self_pairs {
            if skip(a) || skip(b) {
                continue;
            }
            let ((ca, ra), (cb, rb)) = (spheres[a], spheres[b]);
            if (ca - cb).length() > ra + rb {
                continue;
            }
            place(a, &mut placed);
            place(b, &mut placed);
            let (pa, pb) = (placed[a].as_deref(), placed[b].as_deref());
            if self.bodies_intersect(a, b, pa.unwrap_or(&[]), pb.unwrap_or(&[])) {
                return Some((self.bodies[a].name.clone(), self.bodies[b].name.clone()));
            }
        }
        None
    }

    /// False when body `i`'s bounding sphere at `world_from_link` clears the floor
    /// and every obstacle's AABB (or the body is fixed).
    fn sphere_near_environment(&self, i: usize, world_from_link: &Pose) -> bool {
        let (c, r) = self.sphere_world(i, world_from_link);
        if !self.bodies[i].moving {
            return false;
        }
        c.z - r < self.floor_z_m
            || self.obstacles.iter().any(|o| {
                let nearest = c.clamp(o.aabb.mins, o.aabb.maxs);
                (nearest - c).length() <= r
            })
    }

    /// True when the arm (with fingers and ring) at `q` touches the environment or
    /// itself, or `q` is not finite.
    pub fn config_collides(&self, q: &JointVector) -> bool {
        self.first_collision(q).is_some()
    }
}

/// World AABB of a part. Cylinders (parry's local y axis) in closed form: along world
/// axis i the extent is h |a_i| + r sqrt(1 - a_i^2) for the unit axis a; parry finds
/// the same box from six support-point queries.
fn part_aabb(part: &Part, world_from_part: &Pose) -> Aabb {
    match part.shape.as_cylinder() {
        Some(c) => {
            let a = world_from_part.rotation * Vector::Y;
            let ext =
                |ai: f32| c.half_height * ai.abs() + c.radius * (1.0 - ai * ai).max(0.0).sqrt();
            let half = Vector::new(ext(a.x), ext(a.y), ext(a.z));
            let center = world_from_part.translation;
            Aabb::new(center - half, center + half)
        }
        None => part.shape.compute_aabb(world_from_part),
    }
}

fn place_parts(body: &Body, world_from_link: &Pose) -> Vec<Placed> {
    body.parts
        .iter()
        .map(|p| {
            let world_from_part = *world_from_link * p.link_from_part;
            Placed {
                aabb: part_aabb(p, &world_from_part),
                world_from_part,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests;
