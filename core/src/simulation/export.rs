//! The `dammp.joint_trajectory.v1` exchange format: a throw as a 240 Hz joint
//! trajectory for another controller (a lab's real A1), and the format `execute`
//! reads.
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
//!
//! Reading validates everything before anything executes: the format string, the
//! robot and joint names, the rate, row counts and the release index, finite
//! numbers, rest at both ends, joint position and velocity limits (URDF) and
//! acceleration limits by finite differences of the velocities (scene config), and
//! that the ring and the grasp match the scene's.

use dammp_shared::{task, JointTrajectory, JointVector, Robot, SceneConfig, DOF};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use serde::{Deserialize, Serialize};

use super::{ReleaseState, ThrowRequest};

/// The format string of this version.
pub const FORMAT_V1: &str = "dammp.joint_trajectory.v1";
/// The robot description every exported throw refers to.
pub const ROBOT_URDF: &str = "assets/robots/a1/a1.urdf";
/// Velocity accepted as rest at both ends, rad/s.
const REST_TOLERANCE: f64 = 1e-6;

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

/// Why a file was refused.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ExportError {
    #[error("not valid {FORMAT_V1} JSON: {message}")]
    Json { message: String },
    #[error("format is `{found}`, expected `{FORMAT_V1}`")]
    Format { found: String },
    #[error("`{field}` is `{found}`, expected `{expected}`")]
    Mismatch {
        field: &'static str,
        found: String,
        expected: String,
    },
    #[error("{positions} position rows but {velocities} velocity rows")]
    RowCounts { positions: usize, velocities: usize },
    #[error("release_step {release_step} is outside 1..{rows}")]
    ReleaseStep { release_step: usize, rows: usize },
    #[error("`{field}` holds a non-finite number (row {row})")]
    NotFinite { field: &'static str, row: usize },
    #[error("the trajectory is not at rest at {end} (joint {joint}: {velocity} rad/s)")]
    NotAtRest {
        end: &'static str,
        joint: usize,
        velocity: f64,
    },
    /// A joint position, velocity or acceleration limit is broken (the project's
    /// safety check, `crate::safety`).
    #[error("{0}")]
    Limit(#[from] crate::safety::SafetyViolation),
}

fn mismatch(field: &'static str, found: impl ToString, expected: impl ToString) -> ExportError {
    ExportError::Mismatch {
        field,
        found: found.to_string(),
        expected: expected.to_string(),
    }
}

impl ExportedThrow {
    /// Writes a throw (trajectory, release step, target) with its planned release.
    pub fn new(
        robot: &Robot,
        scene: &SceneConfig,
        request: &ThrowRequest,
        planned: &ReleaseState,
    ) -> Self {
        Self {
            format: FORMAT_V1.to_string(),
            robot: ROBOT_URDF.to_string(),
            base_in_world: Pose::from_isometry(&robot.world_from_base),
            joint_names: (0..DOF).map(|i| robot.arm_joint(i).name.clone()).collect(),
            rate_hz: request.trajectory.rate_hz,
            release_step: request.release_step,
            positions: request.trajectory.q.clone(),
            velocities: request.trajectory.qd.clone(),
            tcp: TcpSpec {
                link: robot.links[robot.tcp_link].name.clone(),
                pose: Pose::from_isometry(&Isometry3::identity()),
            },
            ring_in_tcp: Pose::from_isometry(&task::tcp_from_ring(scene.ring.grasp_offset_m)),
            ring: RingSpec {
                radius: scene.ring.radius_m,
                tube_radius: scene.ring.tube_radius_m,
                mass: scene.ring.mass_kg,
            },
            target: request.target,
            planned_release: PlannedRelease {
                position: planned.position_m,
                velocity: planned.velocity_m_per_s,
                angular_velocity: planned.angular_velocity_rad_per_s,
            },
        }
    }

    /// Parses and validates a file's text.
    pub fn from_json(text: &str, robot: &Robot, scene: &SceneConfig) -> Result<Self, ExportError> {
        let throw: Self = serde_json::from_str(text).map_err(|e| ExportError::Json {
            message: e.to_string(),
        })?;
        throw.validate(robot, scene)?;
        Ok(throw)
    }

    pub fn to_json_pretty(&self) -> String {
        serde_json::to_string_pretty(self).expect("plain data serializes")
    }

    /// The throw as an execution request (call [`Self::validate`] first).
    pub fn to_request(&self) -> ThrowRequest {
        ThrowRequest {
            trajectory: JointTrajectory {
                rate_hz: self.rate_hz,
                q: self.positions.clone(),
                qd: self.velocities.clone(),
            },
            release_step: self.release_step,
            target: self.target,
        }
    }

    /// Every check of the module documentation, first failure reported.
    pub fn validate(&self, robot: &Robot, scene: &SceneConfig) -> Result<(), ExportError> {
        if self.format != FORMAT_V1 {
            return Err(ExportError::Format {
                found: self.format.clone(),
            });
        }
        self.validate_header(robot, scene)?;
        self.validate_rows()?;
        self.validate_limits(robot, scene)
    }

    fn validate_header(&self, robot: &Robot, scene: &SceneConfig) -> Result<(), ExportError> {
        if self.robot != ROBOT_URDF {
            return Err(mismatch("robot", &self.robot, ROBOT_URDF));
        }
        let names: Vec<String> = (0..DOF).map(|i| robot.arm_joint(i).name.clone()).collect();
        if self.joint_names != names {
            return Err(mismatch(
                "joint_names",
                self.joint_names.join(","),
                names.join(","),
            ));
        }
        if (self.rate_hz - scene.control.rate_hz).abs() > 1e-9 {
            return Err(mismatch("rate_hz", self.rate_hz, scene.control.rate_hz));
        }
        let tcp_name = &robot.links[robot.tcp_link].name;
        if &self.tcp.link != tcp_name {
            return Err(mismatch("tcp.link", &self.tcp.link, tcp_name));
        }
        let close = |a: &Pose, b: &Isometry3<f64>| {
            a.to_isometry().is_some_and(|p| {
                let (dp, dr) = crate::kinematics::pose_error(&p, b);
                dp < 1e-9 && dr < 1e-9
            })
        };
        if !close(&self.tcp.pose, &Isometry3::identity()) {
            return Err(mismatch("tcp.pose", "another pose", "identity"));
        }
        if !close(&self.base_in_world, &robot.world_from_base) {
            return Err(mismatch(
                "base_in_world",
                "another pose",
                "the scene's base pose",
            ));
        }
        let grasp = task::tcp_from_ring(scene.ring.grasp_offset_m);
        if !close(&self.ring_in_tcp, &grasp) {
            return Err(mismatch("ring_in_tcp", "another pose", "the scene's grasp"));
        }
        let r = &scene.ring;
        let same = (self.ring.radius - r.radius_m).abs() < 1e-9
            && (self.ring.tube_radius - r.tube_radius_m).abs() < 1e-9
            && (self.ring.mass - r.mass_kg).abs() < 1e-9;
        if !same {
            return Err(mismatch(
                "ring",
                format!("{:?}", self.ring),
                "the scene's ring",
            ));
        }
        let p = &self.planned_release;
        let finite = self.target.iter().all(|v| v.is_finite())
            && p.position
                .iter()
                .chain(&p.velocity)
                .chain(&p.angular_velocity)
                .all(|v| v.is_finite());
        if !finite {
            return Err(ExportError::NotFinite {
                field: "target/planned_release",
                row: 0,
            });
        }
        Ok(())
    }

    fn validate_rows(&self) -> Result<(), ExportError> {
        let (np, nv) = (self.positions.len(), self.velocities.len());
        if np != nv {
            return Err(ExportError::RowCounts {
                positions: np,
                velocities: nv,
            });
        }
        if self.release_step < 1 || self.release_step >= np {
            return Err(ExportError::ReleaseStep {
                release_step: self.release_step,
                rows: np,
            });
        }
        for (field, rows) in [
            ("positions", &self.positions),
            ("velocities", &self.velocities),
        ] {
            if let Some(row) = rows.iter().position(|r| !r.iter().all(|v| v.is_finite())) {
                return Err(ExportError::NotFinite { field, row });
            }
        }
        for (end, row) in [("the start", 0), ("the end", nv - 1)] {
            if let Some(joint) = (0..DOF).find(|&j| self.velocities[row][j].abs() > REST_TOLERANCE)
            {
                return Err(ExportError::NotAtRest {
                    end,
                    joint,
                    velocity: self.velocities[row][joint],
                });
            }
        }
        Ok(())
    }

    fn validate_limits(&self, robot: &Robot, scene: &SceneConfig) -> Result<(), ExportError> {
        let trajectory = self.to_request().trajectory;
        crate::safety::check_trajectory(robot, scene, None, 1, None, &trajectory)?;
        Ok(())
    }
}
