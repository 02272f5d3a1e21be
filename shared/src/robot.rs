//! The arm as a kinematic tree loaded from URDF, with forward kinematics of every link
//! and the geometric Jacobian at the tool frame (TCP).
//!
//! The model keeps the URDF's joint tree. The six actuated arm joints are the revolute
//! joints on the path from the root link to the TCP link, in order from the base; every
//! other movable joint (the two prismatic fingers) takes a value from a separate vector.
//! All poses are in the world frame: `world_from_base` places the URDF root (the arm
//! sits on a table, so this is a lift of the table height).

use nalgebra::{Isometry3, Matrix6, Point3, Translation3, Unit, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// Number of actuated arm joints.
pub const DOF: usize = 6;

/// Joint-space vector of the arm (radians, radians per second, ...).
pub type JointVector = [f64; DOF];

/// Errors while building the robot model.
#[derive(Debug, thiserror::Error)]
pub enum RobotError {
    #[error("URDF could not be parsed: {0}")]
    Parse(String),
    #[error("URDF has no link named `{0}`")]
    UnknownLink(String),
    #[error("URDF joint tree is not a tree: {0}")]
    NotATree(String),
    #[error("expected {DOF} revolute joints between the root and `{tip}`, found {found}")]
    WrongDof { tip: String, found: usize },
    #[error("joint `{joint}` has an invalid limit: {reason}")]
    BadLimit { joint: String, reason: String },
}

/// Kind of a joint, as far as kinematics is concerned.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum JointKind {
    Revolute,
    Prismatic,
    Fixed,
}

/// Simple collision/visual primitive of a link, in the link's frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "lowercase")]
pub enum Primitive {
    /// Cylinder along the local z axis, centred on the origin.
    Cylinder {
        radius: f64,
        length: f64,
    },
    /// Box with full side lengths.
    Box {
        size: [f64; 3],
    },
    Sphere {
        radius: f64,
    },
    /// Capsule along the local z axis; `length` is the distance between the cap centres.
    Capsule {
        radius: f64,
        length: f64,
    },
}

/// A primitive placed in its link's frame.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkShape {
    pub link_from_shape: Isometry3<f64>,
    pub primitive: Primitive,
}

/// Mass properties of a link (URDF `<inertial>`), inertia about the centre of mass.
#[derive(Debug, Clone, PartialEq)]
pub struct Inertial {
    pub link_from_com: Isometry3<f64>,
    pub mass_kg: f64,
    /// ixx, iyy, izz, ixy, ixz, iyz in kg m^2, in the `link_from_com` frame.
    pub inertia: [f64; 6],
}

/// One link of the tree.
#[derive(Debug, Clone)]
pub struct Link {
    pub name: String,
    /// Index of the joint that has this link as child (None for the root).
    pub parent_joint: Option<usize>,
    pub inertial: Option<Inertial>,
    pub collision: Vec<LinkShape>,
}

/// One joint of the tree.
#[derive(Debug, Clone)]
pub struct Joint {
    pub name: String,
    pub kind: JointKind,
    pub parent_link: usize,
    pub child_link: usize,
    /// Pose of the joint frame in the parent link's frame at joint value zero.
    pub parent_from_joint: Isometry3<f64>,
    /// Unit axis in the joint frame.
    pub axis: Unit<Vector3<f64>>,
    pub lower: f64,
    pub upper: f64,
    pub velocity_limit: f64,
    pub effort_limit: f64,
}

impl Joint {
    /// Transform parent link -> child link at joint value `value`.
    pub fn transform(&self, value: f64) -> Isometry3<f64> {
        match self.kind {
            JointKind::Revolute => {
                self.parent_from_joint * UnitQuaternion::from_axis_angle(&self.axis, value)
            }
            JointKind::Prismatic => {
                self.parent_from_joint * Translation3::from(self.axis.into_inner() * value)
            }
            JointKind::Fixed => self.parent_from_joint,
        }
    }
}

/// The arm: tree, arm joints, TCP and base placement.
#[derive(Debug, Clone)]
pub struct Robot {
    pub name: String,
    pub links: Vec<Link>,
    pub joints: Vec<Joint>,
    /// Indices into `joints` of the six arm joints, base to wrist.
    pub arm_joints: [usize; DOF],
    /// Indices into `joints` of the other movable joints (fingers), in URDF order.
    pub finger_joints: Vec<usize>,
    pub tcp_link: usize,
    pub world_from_base: Isometry3<f64>,
    /// Fixed chain transforms: `chain[i]` is the transform from the child frame of arm
    /// joint i-1 (or the root for i = 0) to the joint frame of arm joint i; `chain[6]`
    /// ends at the TCP.
    chain: [Isometry3<f64>; DOF + 1],
    chain_axes: [Unit<Vector3<f64>>; DOF],
}

fn pose_from_urdf(pose: &urdf_rs::Pose) -> Isometry3<f64> {
    let [x, y, z] = pose.xyz.0;
    let [r, p, yaw] = pose.rpy.0;
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(r, p, yaw),
    )
}

fn primitive_from_urdf(geometry: &urdf_rs::Geometry) -> Option<Primitive> {
    match geometry {
        urdf_rs::Geometry::Box { size } => Some(Primitive::Box { size: size.0 }),
        urdf_rs::Geometry::Cylinder { radius, length } => Some(Primitive::Cylinder {
            radius: *radius,
            length: *length,
        }),
        urdf_rs::Geometry::Capsule { radius, length } => Some(Primitive::Capsule {
            radius: *radius,
            length: *length,
        }),
        urdf_rs::Geometry::Sphere { radius } => Some(Primitive::Sphere { radius: *radius }),
        urdf_rs::Geometry::Mesh { .. } => None,
    }
}

impl Robot {
    /// Builds the model from URDF text. `tcp_link` names the tool frame link.
    pub fn from_urdf_str(
        urdf: &str,
        tcp_link: &str,
        world_from_base: Isometry3<f64>,
    ) -> Result<Self, RobotError> {
        let parsed =
            urdf_rs::read_from_string(urdf).map_err(|e| RobotError::Parse(e.to_string()))?;
        let link_index = |name: &str| {
            parsed
                .links
                .iter()
                .position(|l| l.name == name)
                .ok_or_else(|| RobotError::UnknownLink(name.to_string()))
        };
        let mut links: Vec<Link> = parsed
            .links
            .iter()
            .map(|l| Link {
                name: l.name.clone(),
                parent_joint: None,
                inertial: Some(Inertial {
                    link_from_com: pose_from_urdf(&l.inertial.origin),
                    mass_kg: l.inertial.mass.value,
                    inertia: [
                        l.inertial.inertia.ixx,
                        l.inertial.inertia.iyy,
                        l.inertial.inertia.izz,
                        l.inertial.inertia.ixy,
                        l.inertial.inertia.ixz,
                        l.inertial.inertia.iyz,
                    ],
                })
                .filter(|i| i.mass_kg > 0.0),
                collision: l
                    .collision
                    .iter()
                    .filter_map(|c| {
                        primitive_from_urdf(&c.geometry).map(|primitive| LinkShape {
                            link_from_shape: pose_from_urdf(&c.origin),
                            primitive,
                        })
                    })
                    .collect(),
            })
            .collect();
        let mut joints = Vec::with_capacity(parsed.joints.len());
        for (ji, j) in parsed.joints.iter().enumerate() {
            let kind = match j.joint_type {
                urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
                    JointKind::Revolute
                }
                urdf_rs::JointType::Prismatic => JointKind::Prismatic,
                urdf_rs::JointType::Fixed => JointKind::Fixed,
                ref other => {
                    return Err(RobotError::NotATree(format!(
                        "joint `{}` has unsupported type {other:?}",
                        j.name
                    )))
                }
            };
            let parent_link = link_index(&j.parent.link)?;
            let child_link = link_index(&j.child.link)?;
            if links[child_link].parent_joint.is_some() {
                return Err(RobotError::NotATree(format!(
                    "link `{}` has two parent joints",
                    j.child.link
                )));
            }
            links[child_link].parent_joint = Some(ji);
            let axis = Vector3::from(j.axis.xyz.0);
            let axis = Unit::try_new(axis, 1e-9).ok_or_else(|| RobotError::BadLimit {
                joint: j.name.clone(),
                reason: "zero axis".into(),
            })?;
            let (lower, upper) = match (kind, &j.joint_type) {
                (_, urdf_rs::JointType::Continuous) => (-f64::INFINITY, f64::INFINITY),
                _ => (j.limit.lower, j.limit.upper),
            };
            if kind != JointKind::Fixed && (lower.is_nan() || upper.is_nan() || lower > upper) {
                return Err(RobotError::BadLimit {
                    joint: j.name.clone(),
                    reason: format!("lower {lower} > upper {upper}"),
                });
            }
            joints.push(Joint {
                name: j.name.clone(),
                kind,
                parent_link,
                child_link,
                parent_from_joint: pose_from_urdf(&j.origin),
                axis,
                lower,
                upper,
                velocity_limit: j.limit.velocity,
                effort_limit: j.limit.effort,
            });
        }
        let roots: Vec<_> = links.iter().filter(|l| l.parent_joint.is_none()).collect();
        if roots.len() != 1 {
            return Err(RobotError::NotATree(format!("{} root links", roots.len())));
        }
        let tcp = link_index(tcp_link)?;
        // Path root -> tcp, as joint indices from the root.
        let mut path = Vec::new();
        let mut link = tcp;
        while let Some(ji) = links[link].parent_joint {
            path.push(ji);
            link = joints[ji].parent_link;
            if path.len() > joints.len() {
                return Err(RobotError::NotATree("cycle in joint tree".into()));
            }
        }
        path.reverse();
        let revolute: Vec<usize> = path
            .iter()
            .copied()
            .filter(|&j| joints[j].kind == JointKind::Revolute)
            .collect();
        if revolute.len() != DOF || path.iter().any(|&j| joints[j].kind == JointKind::Prismatic) {
            return Err(RobotError::WrongDof {
                tip: tcp_link.to_string(),
                found: revolute.len(),
            });
        }
        let arm_joints: [usize; DOF] = revolute.clone().try_into().expect("length checked");
        let finger_joints = (0..joints.len())
            .filter(|j| !arm_joints.contains(j) && joints[*j].kind != JointKind::Fixed)
            .collect();
        // Fold fixed joints of the path into the chain transforms.
        let mut chain = [Isometry3::identity(); DOF + 1];
        let mut chain_axes = [Vector3::z_axis(); DOF];
        let mut k = 0;
        let mut acc = Isometry3::identity();
        for &ji in &path {
            let j = &joints[ji];
            acc *= j.parent_from_joint;
            if j.kind == JointKind::Revolute {
                chain[k] = acc;
                chain_axes[k] = j.axis;
                acc = Isometry3::identity();
                k += 1;
            }
        }
        chain[DOF] = acc;
        Ok(Self {
            name: parsed.name,
            links,
            joints,
            arm_joints,
            finger_joints,
            tcp_link: tcp,
            world_from_base,
            chain,
            chain_axes,
        })
    }

    /// The arm joints, base to wrist.
    pub fn arm_joint(&self, i: usize) -> &Joint {
        &self.joints[self.arm_joints[i]]
    }

    /// Lower and upper position limits of the arm joints (rad).
    pub fn position_limits(&self) -> (JointVector, JointVector) {
        (
            std::array::from_fn(|i| self.arm_joint(i).lower),
            std::array::from_fn(|i| self.arm_joint(i).upper),
        )
    }

    /// Velocity limits of the arm joints (rad/s).
    pub fn velocity_limits(&self) -> JointVector {
        std::array::from_fn(|i| self.arm_joint(i).velocity_limit)
    }

    /// Effort limits of the arm joints (N m).
    pub fn effort_limits(&self) -> JointVector {
        std::array::from_fn(|i| self.arm_joint(i).effort_limit)
    }

    /// True when every joint value lies within its position limits (with `tol` rad).
    pub fn within_limits(&self, q: &JointVector, tol: f64) -> bool {
        let (lo, hi) = self.position_limits();
        (0..DOF).all(|i| q[i].is_finite() && q[i] >= lo[i] - tol && q[i] <= hi[i] + tol)
    }

    /// World pose of the TCP.
    pub fn fk_tcp(&self, q: &JointVector) -> Isometry3<f64> {
        let mut pose = self.world_from_base;
        for i in 0..DOF {
            pose =
                pose * self.chain[i] * UnitQuaternion::from_axis_angle(&self.chain_axes[i], q[i]);
        }
        pose * self.chain[DOF]
    }

    /// World poses of every link (URDF order). `fingers` gives the finger joint values
    /// in the order of `finger_joints` (missing entries are zero).
    pub fn fk_links(&self, q: &JointVector, fingers: &[f64]) -> Vec<Isometry3<f64>> {
        let mut values = vec![0.0; self.joints.len()];
        for (i, &j) in self.arm_joints.iter().enumerate() {
            values[j] = q[i];
        }
        for (i, &j) in self.finger_joints.iter().enumerate() {
            values[j] = fingers.get(i).copied().unwrap_or(0.0);
        }
        let mut poses: Vec<Option<Isometry3<f64>>> = vec![None; self.links.len()];
        for li in 0..self.links.len() {
            self.link_pose(li, &values, &mut poses);
        }
        poses
            .into_iter()
            .map(|p| p.expect("every link visited"))
            .collect()
    }

    fn link_pose(
        &self,
        li: usize,
        values: &[f64],
        poses: &mut [Option<Isometry3<f64>>],
    ) -> Isometry3<f64> {
        if let Some(p) = poses[li] {
            return p;
        }
        let pose = match self.links[li].parent_joint {
            None => self.world_from_base,
            Some(ji) => {
                let j = &self.joints[ji];
                self.link_pose(j.parent_link, values, poses) * j.transform(values[ji])
            }
        };
        poses[li] = Some(pose);
        pose
    }

    /// World pose of the TCP and the geometric Jacobian at the TCP origin, in the world
    /// frame: rows 0-2 map q̇ to the TCP's linear velocity, rows 3-5 to its angular
    /// velocity.
    pub fn jacobian(&self, q: &JointVector) -> (Isometry3<f64>, Matrix6<f64>) {
        let mut pose = self.world_from_base;
        let mut origins = [Point3::origin(); DOF];
        let mut axes = [Vector3::zeros(); DOF];
        for i in 0..DOF {
            pose *= self.chain[i];
            origins[i] = Point3::from(pose.translation.vector);
            axes[i] = pose.rotation * self.chain_axes[i].into_inner();
            pose *= UnitQuaternion::from_axis_angle(&self.chain_axes[i], q[i]);
        }
        let tcp = pose * self.chain[DOF];
        let p = Point3::from(tcp.translation.vector);
        let mut jac = Matrix6::zeros();
        for i in 0..DOF {
            let lin = axes[i].cross(&(p - origins[i]));
            jac.fixed_view_mut::<3, 1>(0, i).copy_from(&lin);
            jac.fixed_view_mut::<3, 1>(3, i).copy_from(&axes[i]);
        }
        (tcp, jac)
    }

    /// Twist (linear, angular velocity in the world frame) of the TCP for joint
    /// velocities `qd` at `q`.
    pub fn tcp_twist(&self, q: &JointVector, qd: &JointVector) -> (Vector3<f64>, Vector3<f64>) {
        let (_, jac) = self.jacobian(q);
        let t = jac * nalgebra::Vector6::from_column_slice(qd);
        (
            Vector3::new(t[0], t[1], t[2]),
            Vector3::new(t[3], t[4], t[5]),
        )
    }

    /// Index of a link by name.
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }
}
