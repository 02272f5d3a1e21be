//! Writing and reading the `dammp.joint_trajectory.v1` exchange document
//! ([`dammp_shared::exchange`], where its keys are listed): a planned throw written for
//! another controller, and a read document validated before anything executes.
//!
//! Reading validates everything: the format string, the robot and joint names, the
//! rate, row counts and the release index, finite numbers, rest at both ends, joint
//! position and velocity limits (URDF) and acceleration limits by finite differences of
//! the velocities (scene config), and that the ring and the grasp match the scene's.

use dammp_shared::{task, Robot, SceneConfig, DOF};
use nalgebra::Isometry3;

pub use dammp_shared::exchange::{
    ExportedThrow, PlannedRelease, Pose, RingSpec, TcpSpec, FORMAT_V1, ROBOT_URDF,
};

use super::{ReleaseState, ThrowRequest};

/// Velocity accepted as rest at both ends, rad/s.
const REST_TOLERANCE: f64 = 1e-6;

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

/// A throw (trajectory, release step, target) with its planned release, as a document.
pub fn export_document(
    robot: &Robot,
    scene: &SceneConfig,
    request: &ThrowRequest,
    planned: &ReleaseState,
) -> ExportedThrow {
    ExportedThrow {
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

/// Parses and validates a document's text.
pub fn read_document(
    text: &str,
    robot: &Robot,
    scene: &SceneConfig,
) -> Result<ExportedThrow, ExportError> {
    let throw: ExportedThrow = serde_json::from_str(text).map_err(|e| ExportError::Json {
        message: e.to_string(),
    })?;
    validate_document(&throw, robot, scene)?;
    Ok(throw)
}

/// The document as an execution request (validate it first).
pub fn document_request(throw: &ExportedThrow) -> ThrowRequest {
    ThrowRequest {
        trajectory: throw.trajectory(),
        release_step: throw.release_step,
        target: throw.target,
    }
}

/// Every check of the module documentation, first failure reported.
pub fn validate_document(
    throw: &ExportedThrow,
    robot: &Robot,
    scene: &SceneConfig,
) -> Result<(), ExportError> {
    if throw.format != FORMAT_V1 {
        return Err(ExportError::Format {
            found: throw.format.clone(),
        });
    }
    validate_header(throw, robot, scene)?;
    validate_rows(throw)?;
    crate::safety::check_trajectory(robot, scene, None, 1, None, &throw.trajectory())?;
    Ok(())
}

fn validate_header(
    throw: &ExportedThrow,
    robot: &Robot,
    scene: &SceneConfig,
) -> Result<(), ExportError> {
    if throw.robot != ROBOT_URDF {
        return Err(mismatch("robot", &throw.robot, ROBOT_URDF));
    }
    let names: Vec<String> = (0..DOF).map(|i| robot.arm_joint(i).name.clone()).collect();
    if throw.joint_names != names {
        return Err(mismatch(
            "joint_names",
            throw.joint_names.join(","),
            names.join(","),
        ));
    }
    if (throw.rate_hz - scene.control.rate_hz).abs() > 1e-9 {
        return Err(mismatch("rate_hz", throw.rate_hz, scene.control.rate_hz));
    }
    let tcp_name = &robot.links[robot.tcp_link].name;
    if &throw.tcp.link != tcp_name {
        return Err(mismatch("tcp.link", &throw.tcp.link, tcp_name));
    }
    let close = |a: &Pose, b: &Isometry3<f64>| {
        a.to_isometry().is_some_and(|p| {
            let (dp, dr) = crate::kinematics::pose_error(&p, b);
            dp < 1e-9 && dr < 1e-9
        })
    };
    if !close(&throw.tcp.pose, &Isometry3::identity()) {
        return Err(mismatch("tcp.pose", "another pose", "identity"));
    }
    if !close(&throw.base_in_world, &robot.world_from_base) {
        return Err(mismatch(
            "base_in_world",
            "another pose",
            "the scene's base pose",
        ));
    }
    let grasp = task::tcp_from_ring(scene.ring.grasp_offset_m);
    if !close(&throw.ring_in_tcp, &grasp) {
        return Err(mismatch("ring_in_tcp", "another pose", "the scene's grasp"));
    }
    let r = &scene.ring;
    let same = (throw.ring.radius - r.radius_m).abs() < 1e-9
        && (throw.ring.tube_radius - r.tube_radius_m).abs() < 1e-9
        && (throw.ring.mass - r.mass_kg).abs() < 1e-9;
    if !same {
        return Err(mismatch(
            "ring",
            format!("{:?}", throw.ring),
            "the scene's ring",
        ));
    }
    let p = &throw.planned_release;
    let finite = throw.target.iter().all(|v| v.is_finite())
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

fn validate_rows(throw: &ExportedThrow) -> Result<(), ExportError> {
    let (np, nv) = (throw.positions.len(), throw.velocities.len());
    if np != nv {
        return Err(ExportError::RowCounts {
            positions: np,
            velocities: nv,
        });
    }
    if throw.release_step < 1 || throw.release_step >= np {
        return Err(ExportError::ReleaseStep {
            release_step: throw.release_step,
            rows: np,
        });
    }
    for (field, rows) in [
        ("positions", &throw.positions),
        ("velocities", &throw.velocities),
    ] {
        if let Some(row) = rows.iter().position(|r| !r.iter().all(|v| v.is_finite())) {
            return Err(ExportError::NotFinite { field, row });
        }
    }
    for (end, row) in [("the start", 0), ("the end", nv - 1)] {
        if let Some(joint) = (0..DOF).find(|&j| throw.velocities[row][j].abs() > REST_TOLERANCE) {
            return Err(ExportError::NotAtRest {
                end,
                joint,
                velocity: throw.velocities[row][joint],
            });
        }
    }
    Ok(())
}
