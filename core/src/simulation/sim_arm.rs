//! Building the rapier3d world of a throw: the arm as a multibody from the URDF model,
//! the ring as a torus of capsules, and the table, floor and peg.
//!
//! rapier3d 0.36 works in `f32` with glam types (`Pose`, `Vec3`, `Quat`); the robot
//! model is `f64` nalgebra. Conversions go through [`pose_to_rapier`] and
//! [`vec_from_rapier`] only.
//!
//! Joint frames: a URDF joint maps its child frame to `parent_from_joint * Rot(axis, q)`
//! (revolute) or `parent_from_joint * Trans(axis q)` (prismatic). rapier's free axis
//! is the x axis of the joint frames, so each joint is built with
//! `local_frame1 = parent_from_joint * R_a`, `local_frame2 = R_a`, where R_a is the
//! rotation taking x to the URDF axis; then rapier's coordinate equals the URDF value.
//!
//! Collision groups: the environment, the arm links and the fingers collide only with
//! the ring (plans are collision-checked before execution; arm contacts would only
//! cost time); the ring collides with everything.

use ::nalgebra::{Isometry3, Matrix3, UnitQuaternion, Vector3};
use dammp_shared::robot::{JointKind, Primitive};
use dammp_shared::{task, Robot, SceneConfig, DOF};
use rapier3d::prelude::*;

use super::sim_config::SimConfig;

const ENV: Group = Group::GROUP_1;
const ARM: Group = Group::GROUP_2;
const FINGER: Group = Group::GROUP_3;
const RING: Group = Group::GROUP_4;

/// nalgebra f64 pose -> rapier pose.
pub(crate) fn pose_to_rapier(p: &Isometry3<f64>) -> Pose {
    let t = p.translation.vector;
    let q = p.rotation.coords;
    Pose::from_parts(
        Vec3::new(t.x as f32, t.y as f32, t.z as f32),
        Rotation::from_xyzw(q.x as f32, q.y as f32, q.z as f32, q.w as f32).normalize(),
    )
}

/// rapier pose -> nalgebra f64 pose.
pub(crate) fn pose_from_rapier(p: &Pose) -> Isometry3<f64> {
    let t = p.translation;
    let r = p.rotation;
    Isometry3::from_parts(
        ::nalgebra::Translation3::new(t.x as f64, t.y as f64, t.z as f64),
        UnitQuaternion::from_quaternion(::nalgebra::Quaternion::new(
            r.w as f64, r.x as f64, r.y as f64, r.z as f64,
        )),
    )
}

pub(crate) fn vec_from_rapier(v: Vec3) -> Vector3<f64> {
    Vector3::new(v.x as f64, v.y as f64, v.z as f64)
}

pub(crate) fn vec_to_rapier(v: &Vector3<f64>) -> Vec3 {
    Vec3::new(v.x as f32, v.y as f32, v.z as f32)
}

/// Handles into the world of one throw.
pub(crate) struct ArmHandles {
    /// Multibody joint of each arm joint, base to wrist.
    pub arm: [MultibodyJointHandle; DOF],
    /// Multibody joints of the fingers (URDF order): fixed while the ring is held.
    pub fingers: Vec<MultibodyJointHandle>,
    /// (parent body, finger body, prismatic joint) of each finger, inserted when the
    /// gripper opens.
    pub finger_prismatic: Vec<(RigidBodyHandle, RigidBodyHandle, GenericJoint)>,
    pub finger_colliders: Vec<ColliderHandle>,
    /// The body the TCP is fixed to (arm_seg6) and the TCP's pose in it.
    pub tcp_body: RigidBodyHandle,
    pub body_from_tcp: Isometry3<f64>,
}

/// Handles of the ring.
pub(crate) struct RingHandles {
    pub body: RigidBodyHandle,
}

fn groups(member: Group, filter: Group) -> InteractionGroups {
    InteractionGroups::new(member, filter, InteractionTestMode::And)
}

/// A rapier world with -z gravity and the solver settings of `config`.
pub(crate) fn empty_world(scene: &SceneConfig, config: &SimConfig) -> PhysicsWorld {
    let mut world = PhysicsWorld::new();
    world.gravity = Vec3::new(0.0, 0.0, -scene.world.gravity_m_per_s2 as f32);
    let p = &mut world.integration_parameters;
    p.dt = scene.dt() as f32;
    p.num_solver_iterations = config.solver.substeps;
    p.num_internal_pgs_iterations = config.solver.pgs_iterations;
    p.num_internal_stabilization_iterations = config.solver.stabilization_iterations;
    p.warmstart_joints = config.solver.warmstart_joints;
    world
}

/// Floor (a half-space at z = 0), the table box and the peg cylinder.
pub(crate) fn add_environment(world: &mut PhysicsWorld, scene: &SceneConfig, config: &SimConfig) {
    let c = &config.contact;
    let env = |b: ColliderBuilder| {
        b.friction(c.environment_friction as f32)
            .restitution(c.environment_restitution as f32)
            .collision_groups(groups(ENV, RING))
    };
    // A thick slab whose top face is the floor plane z = 0.
    let floor = ColliderBuilder::cuboid(50.0, 50.0, 0.5).translation(Vec3::new(0.0, 0.0, -0.5));
    world.insert_collider(env(floor), None);
    let t = &scene.table;
    let table = ColliderBuilder::cuboid(
        t.size_xy_m[0] as f32 / 2.0,
        t.size_xy_m[1] as f32 / 2.0,
        t.height_m as f32 / 2.0,
    )
    .translation(Vec3::new(
        t.center_xy_m[0] as f32,
        t.center_xy_m[1] as f32,
        t.height_m as f32 / 2.0,
    ));
    world.insert_collider(env(table), None);
}

/// Adds a peg standing at `target` (world x, y).
pub(crate) fn add_peg(
    world: &mut PhysicsWorld,
    scene: &SceneConfig,
    config: &SimConfig,
    target: [f64; 2],
) {
    let c = &config.contact;
    let h = scene.peg.height_m as f32;
    // rapier cylinders run along local y: turn y onto z.
    let pose = Pose::from_parts(
        Vec3::new(target[0] as f32, target[1] as f32, h / 2.0),
        Rotation::from_rotation_x(std::f32::consts::FRAC_PI_2),
    );
    let peg = ColliderBuilder::cylinder(h / 2.0, scene.peg.radius_m as f32)
        .position(pose)
        .friction(c.environment_friction as f32)
        .restitution(c.environment_restitution as f32)
        .collision_groups(groups(ENV, RING));
    world.insert_collider(peg, None);
}

fn collider_for(primitive: &Primitive) -> (ColliderBuilder, Isometry3<f64>) {
    let along_z = Isometry3::from_parts(
        ::nalgebra::Translation3::identity(),
        UnitQuaternion::from_euler_angles(std::f64::consts::FRAC_PI_2, 0.0, 0.0),
    );
    match *primitive {
        Primitive::Cylinder { radius, length } => (
            ColliderBuilder::cylinder(length as f32 / 2.0, radius as f32),
            along_z,
        ),
        Primitive::Box { size } => (
            ColliderBuilder::cuboid(
                size[0] as f32 / 2.0,
                size[1] as f32 / 2.0,
                size[2] as f32 / 2.0,
            ),
            Isometry3::identity(),
        ),
        Primitive::Sphere { radius } => {
            (ColliderBuilder::ball(radius as f32), Isometry3::identity())
        }
        Primitive::Capsule { radius, length } => (
            ColliderBuilder::capsule_z(length as f32 / 2.0, radius as f32),
            Isometry3::identity(),
        ),
    }
}

/// Mass properties of a URDF link (inertia rotated into the link frame's axes).
fn mass_properties(inertial: &dammp_shared::robot::Inertial) -> MassProperties {
    let [ixx, iyy, izz, ixy, ixz, iyz] = inertial.inertia;
    let local = Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz);
    let r = inertial.link_from_com.rotation.to_rotation_matrix();
    let m = r.matrix() * local * r.matrix().transpose();
    let com = inertial.link_from_com.translation.vector;
    let mat = Mat3::from_cols(
        Vec3::new(m[(0, 0)] as f32, m[(1, 0)] as f32, m[(2, 0)] as f32),
        Vec3::new(m[(0, 1)] as f32, m[(1, 1)] as f32, m[(2, 1)] as f32),
        Vec3::new(m[(0, 2)] as f32, m[(1, 2)] as f32, m[(2, 2)] as f32),
    );
    MassProperties::with_inertia_matrix(vec_to_rapier(&com), inertial.mass_kg as f32, mat)
}

/// Rotation taking x onto `axis`.
fn x_to(axis: &Vector3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::rotation_between(&Vector3::x(), axis).unwrap_or_else(|| {
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI)
    })
}

/// Inserts the arm at joint values `q` (fingers closed) and returns its handles.
pub(crate) fn add_arm(
    world: &mut PhysicsWorld,
    robot: &Robot,
    config: &SimConfig,
    q: &dammp_shared::JointVector,
) -> ArmHandles {
    let poses = robot.fk_links(q, &[]);
    let mut bodies: Vec<Option<RigidBodyHandle>> = vec![None; robot.links.len()];
    let mut finger_colliders = Vec::new();
    let mut joint_of = vec![None; robot.joints.len()];
    let mut finger_prismatic = Vec::new();
    // Links in URDF order have their parents first in this URDF; insert in tree order.
    let order = tree_order(robot);
    for &li in &order {
        let link = &robot.links[li];
        let parent_joint = link.parent_joint.map(|j| &robot.joints[j]);
        if let Some(j) = parent_joint {
            if j.kind == JointKind::Fixed {
                continue; // the tcp frame: folded into its parent
            }
        }
        let builder = match parent_joint {
            None => RigidBodyBuilder::fixed(),
            Some(_) => RigidBodyBuilder::dynamic().can_sleep(false),
        };
        let mut builder = builder.pose(pose_to_rapier(&poses[li]));
        if let Some(inertial) = &link.inertial {
            builder = builder.additional_mass_properties(mass_properties(inertial));
        }
        let handle = world.insert_body(builder);
        bodies[li] = Some(handle);
        let is_finger = parent_joint.is_some_and(|j| j.kind == JointKind::Prismatic);
        let (member, friction) = if is_finger {
            (FINGER, config.contact.finger_friction)
        } else {
            (ARM, config.contact.arm_friction)
        };
        for shape in &link.collision {
            let (b, shape_from_rapier) = collider_for(&shape.primitive);
            let pose = pose_to_rapier(&(shape.link_from_shape * shape_from_rapier));
            let collider = b
                .position(pose)
                .density(0.0)
                .friction(friction as f32)
                .restitution(config.contact.arm_restitution as f32)
                .collision_groups(groups(member, RING));
            let ch = world.insert_collider(collider, Some(handle));
            if is_finger {
                finger_colliders.push(ch);
            }
        }
        if let Some(ji) = link.parent_joint {
            let j = &robot.joints[ji];
            let parent = bodies[j.parent_link].expect("parents come first");
            let joint = urdf_joint(j, config);
            if j.kind == JointKind::Prismatic {
                finger_prismatic.push((parent, handle, joint));
                joint_of[ji] = world.insert_multibody_joint(parent, handle, closed(&joint));
            } else {
                joint_of[ji] = world.insert_multibody_joint(parent, handle, joint);
            }
        }
    }
    let arm = std::array::from_fn(|i| joint_of[robot.arm_joints[i]].expect("arm joint inserted"));
    let fingers = robot
        .finger_joints
        .iter()
        .map(|&j| joint_of[j].expect("finger joint inserted"))
        .collect();
    // The TCP sits on a fixed joint: find the body it is attached to.
    let (tcp_body_link, body_from_tcp) = fixed_ancestor(robot, robot.tcp_link);
    set_zero_joint_damping(world, &arm, config);
    ArmHandles {
        arm,
        fingers,
        finger_prismatic,
        finger_colliders,
        tcp_body: bodies[tcp_body_link].expect("tcp parent body"),
        body_from_tcp,
    }
}

/// Links sorted so that every parent comes before its children.
fn tree_order(robot: &Robot) -> Vec<usize> {
    let depth = |mut li: usize| {
        let mut d = 0;
        while let Some(j) = robot.links[li].parent_joint {
            li = robot.joints[j].parent_link;
            d += 1;
        }
        d
    };
    let mut order: Vec<usize> = (0..robot.links.len()).collect();
    order.sort_by_key(|&li| depth(li));
    order
}

/// The nearest ancestor of `link` reached through a non-fixed joint (or the root), and
/// the fixed transform from it to `link`.
fn fixed_ancestor(robot: &Robot, mut link: usize) -> (usize, Isometry3<f64>) {
    let mut acc = Isometry3::identity();
    while let Some(ji) = robot.links[link].parent_joint {
        let j = &robot.joints[ji];
        if j.kind != JointKind::Fixed {
            break;
        }
        acc = j.parent_from_joint * acc;
        link = j.parent_link;
    }
    (link, acc)
}

/// The same joint with every axis locked: a closed finger is a fixed part of the hand
/// until the gripper opens, which keeps the multibody at six degrees of freedom (its
/// mass matrix costs grow with the square of the count) for the whole wind-up.
fn closed(joint: &GenericJoint) -> GenericJoint {
    GenericJointBuilder::new(JointAxesMask::LOCKED_FIXED_AXES)
        .local_frame1(joint.local_frame1)
        .local_frame2(joint.local_frame2)
        .contacts_enabled(false)
        .build()
}

fn urdf_joint(j: &dammp_shared::robot::Joint, config: &SimConfig) -> GenericJoint {
    let r_a = x_to(&j.axis.into_inner());
    let frame1 =
        j.parent_from_joint * Isometry3::from_parts(::nalgebra::Translation3::identity(), r_a);
    let frame2 = Isometry3::from_parts(::nalgebra::Translation3::identity(), r_a);
    let (locked, axis) = match j.kind {
        JointKind::Revolute => (JointAxesMask::LOCKED_REVOLUTE_AXES, JointAxis::AngX),
        JointKind::Prismatic => (JointAxesMask::LOCKED_PRISMATIC_AXES, JointAxis::LinX),
        JointKind::Fixed => (JointAxesMask::LOCKED_FIXED_AXES, JointAxis::AngX),
    };
    let mut joint = GenericJointBuilder::new(locked)
        .local_frame1(pose_to_rapier(&frame1))
        .local_frame2(pose_to_rapier(&frame2))
        .contacts_enabled(false)
        .build();
    if j.kind == JointKind::Prismatic {
        joint.set_limits(axis, [j.lower as f32, j.upper as f32]);
        joint.set_motor_model(axis, MotorModel::ForceBased);
        joint.set_motor(
            axis,
            0.0,
            0.0,
            config.finger.stiffness_n_per_m as f32,
            config.finger.damping_n_s_per_m as f32,
        );
        joint.set_motor_max_force(axis, j.effort_limit as f32);
    } else if j.kind == JointKind::Revolute {
        joint.set_motor_model(axis, MotorModel::ForceBased);
        joint.set_motor_max_force(axis, j.effort_limit as f32);
    }
    joint
}

/// Replaces rapier's default joint damping (0.1 per angular dof) by the configured
/// viscous friction (zero nominal).
fn set_zero_joint_damping(
    world: &mut PhysicsWorld,
    arm: &[MultibodyJointHandle; DOF],
    config: &SimConfig,
) {
    if let Some((mb, _)) = world.multibody_joints.get_mut(arm[0]) {
        mb.damping_mut()
            .fill(config.motor.joint_viscous_friction_n_m_s as f32);
    }
}

/// Collision groups of the ring: while held it is part of the arm and touches only
/// the environment (arm-ring contacts would be internal forces of one rigid grasp, and
/// computing them every step of the wind-up costs more than the rest of the step);
/// once let go it collides with the fingers and the arm too.
pub(crate) fn ring_groups(held: bool) -> InteractionGroups {
    if held {
        groups(RING, ENV)
    } else {
        groups(RING, ENV | ARM | FINGER)
    }
}

/// The ring: a torus of `segments` capsules in the ring frame's x-y plane (normal z_R),
/// with the torus' own mass properties: I_z = m (R^2 + 3/4 r^2),
/// I_x = I_y = m (R^2 / 2 + 5/8 r^2). A `held` ring feels rapier's gravity (it loads
/// the arm); a free ring has gravity scale zero and gets its gravity from the
/// backend's split step.
pub(crate) fn add_ring(
    world: &mut PhysicsWorld,
    scene: &SceneConfig,
    config: &SimConfig,
    world_from_ring: &Isometry3<f64>,
    held: bool,
) -> RingHandles {
    let (big, small, m) = (
        scene.ring.radius_m,
        scene.ring.tube_radius_m,
        scene.ring.mass_kg,
    );
    let n = config.ring.capsule_segments.max(3);
    let shapes = (0..n)
        .map(|i| {
            let a0 = i as f64 / n as f64 * std::f64::consts::TAU;
            let a1 = (i + 1) as f64 / n as f64 * std::f64::consts::TAU;
            let p = |a: f64| Vec3::new((big * a.cos()) as f32, (big * a.sin()) as f32, 0.0);
            (
                Pose::IDENTITY,
                SharedShape::capsule(p(a0), p(a1), small as f32),
            )
        })
        .collect();
    let i_z = m * (big * big + 0.75 * small * small);
    let i_xy = m * (0.5 * big * big + 0.625 * small * small);
    let mprops = MassProperties::new(
        Vec3::ZERO,
        m as f32,
        Vec3::new(i_xy as f32, i_xy as f32, i_z as f32),
    );
    let body = RigidBodyBuilder::dynamic()
        .pose(pose_to_rapier(world_from_ring))
        .additional_mass_properties(mprops)
        .gravity_scale(if held { 1.0 } else { 0.0 })
        .can_sleep(false)
        .ccd_enabled(config.ring.ccd);
    let body = world.insert_body(body);
    let collider = ColliderBuilder::compound(shapes)
        .density(0.0)
        .friction(config.contact.ring_friction as f32)
        .restitution(config.contact.ring_restitution as f32)
        .collision_groups(ring_groups(held));
    world.insert_collider(collider, Some(body));
    RingHandles { body }
}

/// Fixes the ring to the TCP body in the grasp `tcp_from_ring`, as a fixed link of the
/// arm's multibody (an impulse joint lets the 25 g ring lag the gripper by several
/// cm/s at release; a multibody link moves exactly with it).
pub(crate) fn grasp(
    world: &mut PhysicsWorld,
    scene: &SceneConfig,
    arm: &ArmHandles,
    ring: &RingHandles,
) -> Option<MultibodyJointHandle> {
    let body_from_ring = arm.body_from_tcp * task::tcp_from_ring(scene.ring.grasp_offset_m);
    let joint = GenericJointBuilder::new(JointAxesMask::LOCKED_FIXED_AXES)
        .local_frame1(pose_to_rapier(&body_from_ring))
        .local_frame2(Pose::IDENTITY)
        .contacts_enabled(false)
        .build();
    world.insert_multibody_joint(arm.tcp_body, ring.body, joint)
}
