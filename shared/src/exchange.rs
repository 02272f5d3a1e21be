//! The `dammp.joint_trajectory.v1` exchange document: a throw as a 240 Hz joint
//! trajectory for another controller (a lab's real A1), the format `dammp execute` and
//! `POST /api/execute` read and the export routes write. This module holds its shape;
//! the domain (`dammp_core::simulation`) writes it from a planned throw and validates a
//! read one against the robot and the scene.
//!
//! Keys (exactly these; unknown keys are refused):
//!
//! | key | content |
//! |---|---|
//! | `format` | `"dammp.joint_trajectory.v1"` |
//! | `robot` | URDF path in the repository, `"assets/robots/a1/a1.urdf"` |
//! | `base_in_world` | pose of the URDF root in the world frame |
//! | `joint_names` | URDF names of the six arm joints, in the order of each row |
//! | `rate_hz` | sample rate of the rows |
//! | `release_step` | index L of the release row |
//! | `positions`, `velocities` | one row per step from rest through release, settle and brake (rad, rad/s) |
//! | `tcp` | `link`: the URDF's tool link (`"tcp"`, a fixed child of arm_seg6 0.05 m along its z); `pose`: the tool frame in that link's URDF frame, identity because the link is its own frame |
//! | `ring_in_tcp` | the grasp, `tcp_from_ring` |
//! | `ring` | `radius`, `tube_radius` (m), `mass` (kg) |
//! | `target` | peg position [x, y] on the floor, world frame (m) |
//! | `planned_release` | the ring's planned `position`, `velocity`, `angular_velocity` at release (world frame) |
//!
//! A pose is `{"xyz": [x, y, z], "quaternion_xyzw": [x, y, z, w]}`.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use serde::{Deserialize, Serialize};

use crate::{JointTrajectory, JointVector};

/// The format string of this version.
pub const FORMAT_V1: &str = "dammp.joint_trajectory.v1";
/// The robot description every exported throw refers to.
pub const ROBOT_URDF: &str = "assets/robots/a1/a1.urdf";
/// A pose in the exchange format.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[cfg_attr(feature = "openapi", schema(as = ExportPose))]
#[serde(deny_unknown_fields)]
pub struct Pose {
    pub xyz: [f64; 3],
    pub quaternion_xyzw: [f64; 4],
}

impl Pose {
    pub fn from_isometry(p: &Isometry3<f64>) -> Self {
        let t = p.translation.vector;
        let q = p.rotation.coords;
        Self {
            xyz: [t.x, t.y, t.z],
            quaternion_xyzw: [q.x, q.y, q.z, q.w],
        }
    }

    /// The isometry, or None if the quaternion is not finite and non-zero.
    pub fn to_isometry(&self) -> Option<Isometry3<f64>> {
        let [x, y, z, w] = self.quaternion_xyzw;
        let q = Quaternion::new(w, x, y, z);
        let finite = self
            .xyz
            .iter()
            .chain(&self.quaternion_xyzw)
            .all(|v| v.is_finite());
        if !finite || q.norm() < 1e-9 {
            return None;
        }
        Some(Isometry3::from_parts(
            Translation3::new(self.xyz[0], self.xyz[1], self.xyz[2]),
            UnitQuaternion::from_quaternion(q),
        ))
    }
}

/// The tool frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct TcpSpec {
    pub link: String,
    pub pose: Pose,
}

/// The thrown ring.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct RingSpec {
    pub radius: f64,
    pub tube_radius: f64,
    pub mass: f64,
}

/// The planned release of the ring, world frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct PlannedRelease {
    pub position: [f64; 3],
    pub velocity: [f64; 3],
    pub angular_velocity: [f64; 3],
}

/// One throw in `dammp.joint_trajectory.v1`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct ExportedThrow {
    pub format: String,
    pub robot: String,
    pub base_in_world: Pose,
    pub joint_names: Vec<String>,
    pub rate_hz: f64,
    pub release_step: usize,
    #[cfg_attr(feature = "openapi", schema(value_type = Vec<Vec<f64>>))]
    pub positions: Vec<JointVector>,
    #[cfg_attr(feature = "openapi", schema(value_type = Vec<Vec<f64>>))]
    pub velocities: Vec<JointVector>,
    pub tcp: TcpSpec,
    pub ring_in_tcp: Pose,
    pub ring: RingSpec,
    pub target: [f64; 2],
    pub planned_release: PlannedRelease,
}

impl ExportedThrow {
    pub fn to_json_pretty(&self) -> String {
        serde_json::to_string_pretty(self).expect("plain data serializes")
    }

    /// Its rows as a joint trajectory at its rate.
    pub fn trajectory(&self) -> JointTrajectory {
        JointTrajectory {
            rate_hz: self.rate_hz,
            q: self.positions.clone(),
            qd: self.velocities.clone(),
        }
    }
}
