//! Scene configuration: every constant of the ring-tossing setup in one place.
//!
//! The values live in `assets/config/scene.toml`; this module defines their meaning,
//! units and validation. The server reads the file; the browser receives the same
//! struct over the API.

use serde::{Deserialize, Serialize};

use crate::robot::{JointVector, DOF};

/// Errors found when validating a scene configuration.
#[derive(Debug, thiserror::Error, PartialEq)]
#[error("scene config: `{field}` {reason}")]
pub struct SceneConfigError {
    pub field: String,
    pub reason: String,
}

/// The whole scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct SceneConfig {
    pub robot: RobotConfig,
    pub table: TableConfig,
    pub ring: RingConfig,
    pub peg: PegConfig,
    pub world: WorldConfig,
    pub control: ControlConfig,
}

/// Where the arm is and what the URDF does not say.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct RobotConfig {
    /// URDF path relative to the assets directory.
    pub urdf: String,
    /// Name of the tool-frame link in the URDF.
    pub tcp_link: String,
    /// Position of the URDF root (base_link) in the world frame, metres. The world
    /// origin is on the floor under the base, so z is the table height.
    pub base_xyz_m: [f64; 3],
    /// Joint acceleration limits, rad/s^2 (the paper's section IV).
    #[cfg_attr(feature = "openapi", schema(value_type = Vec<f64>))]
    pub acceleration_limits: JointVector,
}

/// The table the arm stands on: a box from the floor to `height_m`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct TableConfig {
    pub height_m: f64,
    /// Side lengths of the table top along world x and y, metres.
    pub size_xy_m: [f64; 2],
    /// Centre of the table top in world x, y, metres.
    pub center_xy_m: [f64; 2],
}

/// The thrown ring: a torus.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct RingConfig {
    /// Distance from the ring centre to the centre of its tube, metres.
    pub radius_m: f64,
    /// Radius of the tube, metres.
    pub tube_radius_m: f64,
    pub mass_kg: f64,
    /// Distance of the ring centre from the TCP along z_TCP in the fixed grasp
    /// `tcp_from_ring = Trans(0, 0, d) * Rx(-90 deg)`, metres.
    pub grasp_offset_m: f64,
}

/// The target peg standing on the floor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct PegConfig {
    pub radius_m: f64,
    pub height_m: f64,
}

/// Physical constants.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct WorldConfig {
    /// Magnitude of gravity, m/s^2 (acts along -z).
    pub gravity_m_per_s2: f64,
}

/// Control-loop constants.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct ControlConfig {
    /// Control frequency f_ctrl, Hz (the paper: 240).
    pub rate_hz: f64,
    /// Settling horizon after release: joint velocities held, seconds.
    pub settle_s: f64,
}

fn check(ok: bool, field: &str, reason: &str) -> Result<(), SceneConfigError> {
    if ok {
        Ok(())
    } else {
        Err(SceneConfigError {
            field: field.to_string(),
            reason: reason.to_string(),
        })
    }
}

fn positive(v: f64, field: &str) -> Result<(), SceneConfigError> {
    check(
        v.is_finite() && v > 0.0,
        field,
        &format!("must be a positive finite number, got {v}"),
    )
}

impl SceneConfig {
    /// Checks every value for range and consistency.
    pub fn validate(&self) -> Result<(), SceneConfigError> {
        check(
            !self.robot.urdf.is_empty(),
            "robot.urdf",
            "must not be empty",
        )?;
        check(
            !self.robot.tcp_link.is_empty(),
            "robot.tcp_link",
            "must not be empty",
        )?;
        check(
            self.robot.base_xyz_m.iter().all(|v| v.is_finite()),
            "robot.base_xyz_m",
            "must be finite",
        )?;
        for i in 0..DOF {
            positive(
                self.robot.acceleration_limits[i],
                &format!("robot.acceleration_limits[{i}]"),
            )?;
        }
        positive(self.table.height_m, "table.height_m")?;
        positive(self.table.size_xy_m[0], "table.size_xy_m[0]")?;
        positive(self.table.size_xy_m[1], "table.size_xy_m[1]")?;
        check(
            (self.robot.base_xyz_m[2] - self.table.height_m).abs() < 1e-9,
            "robot.base_xyz_m[2]",
            "must equal table.height_m (the base stands on the table)",
        )?;
        positive(self.ring.radius_m, "ring.radius_m")?;
        positive(self.ring.tube_radius_m, "ring.tube_radius_m")?;
        check(
            self.ring.tube_radius_m < self.ring.radius_m,
            "ring.tube_radius_m",
            "must be smaller than ring.radius_m",
        )?;
        positive(self.ring.mass_kg, "ring.mass_kg")?;
        positive(self.ring.grasp_offset_m, "ring.grasp_offset_m")?;
        positive(self.peg.radius_m, "peg.radius_m")?;
        positive(self.peg.height_m, "peg.height_m")?;
        check(
            self.peg.radius_m < self.ring.radius_m - self.ring.tube_radius_m,
            "peg.radius_m",
            "must be smaller than the ring's inner radius",
        )?;
        positive(self.world.gravity_m_per_s2, "world.gravity_m_per_s2")?;
        positive(self.control.rate_hz, "control.rate_hz")?;
        check(
            self.control.settle_s.is_finite() && self.control.settle_s >= 0.0,
            "control.settle_s",
            "must be a non-negative finite number",
        )?;
        Ok(())
    }

    /// Horizontal tolerance of a successful throw: ring radius minus peg radius (m).
    pub fn success_radius_m(&self) -> f64 {
        self.ring.radius_m - self.peg.radius_m
    }

    /// Control period, seconds.
    pub fn dt(&self) -> f64 {
        1.0 / self.control.rate_hz
    }
}
