//! Every parameter of the `sim` backend, read from `assets/config/sim.toml` (which
//! documents each value and where it comes from).

use std::path::Path;

use dammp_shared::JointVector;
use serde::{Deserialize, Serialize};

/// Solver settings (rapier `IntegrationParameters`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverConfig {
    /// rapier `num_solver_iterations`: substeps per control step.
    pub substeps: usize,
    /// rapier `num_internal_pgs_iterations`: velocity iterations per substep.
    pub pgs_iterations: usize,
    /// rapier `num_internal_stabilization_iterations`.
    pub stabilization_iterations: usize,
    /// rapier `warmstart_joints`.
    pub warmstart_joints: bool,
}

/// Arm joint motors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotorConfig {
    /// Position gain of each arm joint motor, N m/rad.
    pub stiffness_n_m_per_rad: JointVector,
    /// Velocity gain of each arm joint motor, N m s/rad.
    pub damping_n_m_s_per_rad: JointVector,
    /// Viscous joint friction (rapier multibody damping), N m s/rad, every dof.
    pub joint_viscous_friction_n_m_s: f64,
}

/// The two prismatic fingers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FingerConfig {
    /// Position gain holding the fingers closed, N/m.
    pub stiffness_n_per_m: f64,
    /// Velocity gain of the finger motors, N s/m.
    pub damping_n_s_per_m: f64,
    /// Opening speed at release, m/s (the URDF's finger velocity limit).
    pub open_speed_m_per_s: f64,
}

/// Friction and restitution coefficients.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactConfig {
    pub ring_friction: f64,
    pub ring_restitution: f64,
    pub finger_friction: f64,
    pub arm_friction: f64,
    pub arm_restitution: f64,
    pub environment_friction: f64,
    pub environment_restitution: f64,
}

/// The ring body.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RingBodyConfig {
    /// Capsules approximating the torus.
    pub capsule_segments: usize,
    /// Continuous collision detection on the ring.
    pub ccd: bool,
}

/// Air and flight.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AirConfig {
    /// The damping coefficient d in dv/dt = -d v (1 + |v|), dw/dt = -d w (1 + |w|).
    pub drag_d: f64,
    /// Longest flight simulated after release, s.
    pub max_flight_s: f64,
}

/// Every parameter of the `sim` backend (`assets/config/sim.toml` documents values).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimConfig {
    pub solver: SolverConfig,
    pub motor: MotorConfig,
    pub finger: FingerConfig,
    pub contact: ContactConfig,
    pub ring: RingBodyConfig,
    pub air: AirConfig,
}

/// Errors loading the `sim` configuration.
#[derive(Debug, thiserror::Error)]
pub enum SimConfigError {
    #[error("cannot read {path}: {message}")]
    Read { path: String, message: String },
    #[error("{path}: {message}")]
    Toml { path: String, message: String },
    #[error("sim config: `{field}` {reason}")]
    Invalid { field: String, reason: String },
}

impl SimConfig {
    /// Reads and validates `config/sim.toml` of an assets directory.
    pub fn load(assets_dir: &Path) -> Result<Self, SimConfigError> {
        let path = assets_dir.join("config/sim.toml");
        let text = std::fs::read_to_string(&path).map_err(|e| SimConfigError::Read {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        let config: SimConfig = toml::from_str(&text).map_err(|e| SimConfigError::Toml {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        config.validate()?;
        Ok(config)
    }

    pub fn validate(&self) -> Result<(), SimConfigError> {
        let bad = |field: &str, reason: &str| SimConfigError::Invalid {
            field: field.into(),
            reason: reason.into(),
        };
        let nonneg = |v: f64| v.is_finite() && v >= 0.0;
        if self.solver.substeps == 0 || self.solver.pgs_iterations == 0 {
            return Err(bad("solver", "substeps and pgs_iterations must be >= 1"));
        }
        let gains = self.motor.stiffness_n_m_per_rad.iter();
        if !gains
            .chain(&self.motor.damping_n_m_s_per_rad)
            .all(|&v| nonneg(v))
        {
            return Err(bad("motor", "gains must be finite and >= 0"));
        }
        let c = &self.contact;
        let coefficients = [
            c.ring_friction,
            c.ring_restitution,
            c.finger_friction,
            c.arm_friction,
            c.arm_restitution,
            c.environment_friction,
            c.environment_restitution,
            self.finger.stiffness_n_per_m,
            self.finger.damping_n_s_per_m,
            self.motor.joint_viscous_friction_n_m_s,
            self.air.drag_d,
        ];
        if !coefficients.iter().all(|&v| nonneg(v)) {
            return Err(bad(
                "contact/finger/air",
                "coefficients must be finite and >= 0",
            ));
        }
        if !(self.finger.open_speed_m_per_s > 0.0 && self.air.max_flight_s > 0.0) {
            return Err(bad("finger/air", "speeds and durations must be positive"));
        }
        if self.ring.capsule_segments < 3 {
            return Err(bad("ring.capsule_segments", "must be at least 3"));
        }
        Ok(())
    }
}
