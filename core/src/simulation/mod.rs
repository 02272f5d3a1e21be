//! Execution backends: what happens when a planned throw is played on an arm.
//!
//! Every backend takes the same [`ThrowRequest`] (a 240 Hz joint trajectory from rest
//! through release at step L, the settle and brake tail after it, and the target) and
//! returns an [`Execution`]: the joint trajectory actually reached, the ring's flight
//! path, its release state, where the ring centre crossed the peg-top plane
//! (z = peg height) going down, the error to the target and success by the paper's
//! criterion.
//!
//! | backend | arm | release | air |
//! |---|---|---|---|
//! | [`KinematicBackend`] | exact tracking | TCP's exact velocity through the grasp | none, or the damping drag rule |
//! | [`SimBackend`] | rapier3d multibody, motors capped at the URDF efforts | fingers open at step L | off or the damping drag rule |
//! | [`RealityBackend`] | `sim` with hidden actuator, gripper and air gaps | late, random | always on (hidden law) |
//!
//! A call is a pure function of (request, seed, drag): the same inputs give the same
//! output bit for bit.

mod camera;
mod export;
mod kinematic;
mod reality;
mod ring;
mod servo;
mod sim;
mod sim_arm;
mod sim_config;
mod stability;
pub mod test_throws;

pub use camera::vision_geometry;
pub use export::{
    document_request, export_document, read_document, validate_document, ExportError,
    ExportedThrow, PlannedRelease, Pose, RingSpec, TcpSpec, FORMAT_V1, ROBOT_URDF,
};
pub use kinematic::{ring_state_in_grasp, KinematicBackend};
pub use reality::{RealityBackend, RealityConfigError};
pub use ring::{find_landing, fly_point, DragLaw, FlightConfig, Landing, LandingKind, RingState};
pub use sim::{fly_ring_only, SimBackend, SimStats};
pub use sim_config::{
    AirConfig, ContactConfig, FingerConfig, MotorConfig, RingBodyConfig, SimConfig, SimConfigError,
    SolverConfig,
};

use dammp_shared::{JointTrajectory, JointVector, SceneConfig};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

pub use dammp_shared::vocab::{Backend, Drag};

/// A throw to execute.
#[derive(Debug, Clone, PartialEq)]
pub struct ThrowRequest {
    /// Every control step from rest (index 0) through release (index L) and the tail.
    pub trajectory: JointTrajectory,
    /// Index of the release sample, L.
    pub release_step: usize,
    /// Peg position on the floor, world x, y (m).
    pub target: [f64; 2],
}

pub use dammp_shared::api::ReleaseState;

/// What a backend reports for one throw.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Execution {
    pub backend: Backend,
    pub seed: u64,
    pub drag: Drag,
    /// Joint positions and velocities reached at every control step.
    pub executed: JointTrajectory,
    /// Ring centre positions (world, m) at every control step after release, starting
    /// with the release position.
    pub flight_path: Vec<[f64; 3]>,
    pub release: ReleaseState,
    pub landing: Landing,
    pub target: [f64; 2],
    /// Horizontal distance landing -> target (m).
    pub error_m: f64,
    pub success: bool,
    /// Largest |q_executed - q_planned| over all joints and steps (rad).
    pub max_tracking_error_rad: f64,
}

impl Execution {
    /// What an execution answers (`POST /api/execute`, `dammp execute`, `dammp throw`):
    /// the landing against the target and the release, without the trajectories.
    pub fn result(&self) -> dammp_shared::api::ExecutionResult {
        dammp_shared::api::ExecutionResult {
            landing: self.landing.xy,
            target: self.target,
            error_m: self.error_m,
            success: self.success,
            backend: self.backend,
            seed: self.seed,
            drag: self.drag,
            landing_kind: self.landing.kind,
            flight_time_s: self.landing.time_after_release_s,
            release: self.release,
            max_tracking_error_rad: self.max_tracking_error_rad,
        }
    }
}

/// Errors of the execution backends.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum SimulationError {
    #[error(
        "trajectory has {samples} samples, release step {release_step} needs at least {needed}"
    )]
    TooShort {
        samples: usize,
        release_step: usize,
        needed: usize,
    },
    #[error("trajectory rate {rate_hz} Hz differs from the control rate {expected_hz} Hz")]
    WrongRate { rate_hz: f64, expected_hz: f64 },
    #[error("trajectory has a non-finite value at step {step}")]
    NotFinite { step: usize },
    #[error("q and qd have different lengths ({q} and {qd})")]
    Ragged { q: usize, qd: usize },
    #[error("target [{x}, {y}] is not finite")]
    BadTarget { x: f64, y: f64 },
    #[error("the ring never reached the peg-top plane nor the floor within {flight_s} s")]
    NoLanding { flight_s: f64 },
    /// The landing camera did not find the ring (`reality`): the throw has no
    /// measured landing.
    #[error("the camera did not find the ring: {reason}")]
    NotSeen { reason: String },
    #[error("the simulation diverged at step {step}: {what}")]
    Diverged { step: usize, what: String },
}

impl ThrowRequest {
    /// Checks shape and finiteness (limits are checked on import, see `export`).
    pub fn check(&self, scene: &SceneConfig) -> Result<(), SimulationError> {
        let t = &self.trajectory;
        if t.q.len() != t.qd.len() {
            return Err(SimulationError::Ragged {
                q: t.q.len(),
                qd: t.qd.len(),
            });
        }
        if t.len() < self.release_step + 1 || self.release_step < 1 {
            return Err(SimulationError::TooShort {
                samples: t.len(),
                release_step: self.release_step,
                needed: self.release_step.max(1) + 1,
            });
        }
        if (t.rate_hz - scene.control.rate_hz).abs() > 1e-9 {
            return Err(SimulationError::WrongRate {
                rate_hz: t.rate_hz,
                expected_hz: scene.control.rate_hz,
            });
        }
        let finite = |v: &JointVector| v.iter().all(|x| x.is_finite());
        if let Some(step) = (0..t.len()).find(|&k| !finite(&t.q[k]) || !finite(&t.qd[k])) {
            return Err(SimulationError::NotFinite { step });
        }
        let [x, y] = self.target;
        if !x.is_finite() || !y.is_finite() {
            return Err(SimulationError::BadTarget { x, y });
        }
        Ok(())
    }
}

/// The execution interface: one throw, reproducible from `seed`.
pub trait ExecutionBackend: Send + Sync {
    /// Short name (`kinematic`, `sim`, `reality`).
    fn name(&self) -> &'static str;

    /// Plays `request` and reports what happened.
    fn execute(
        &self,
        request: &ThrowRequest,
        seed: u64,
        drag: Drag,
    ) -> Result<Execution, SimulationError>;
}

/// Assembles an [`Execution`] from the parts every backend produces.
pub(crate) fn finish(
    scene: &SceneConfig,
    parts: ExecutionParts,
    request: &ThrowRequest,
) -> Execution {
    let error_m = dammp_shared::task::landing_error(parts.landing.xy, request.target);
    let success =
        dammp_shared::task::is_success(parts.landing.xy, request.target, scene.success_radius_m());
    let max_tracking_error_rad = tracking_error(&request.trajectory, &parts.executed);
    Execution {
        backend: parts.backend,
        seed: parts.seed,
        drag: parts.drag,
        executed: parts.executed,
        flight_path: parts.flight_path,
        release: parts.release,
        landing: parts.landing,
        target: request.target,
        error_m,
        success,
        max_tracking_error_rad,
    }
}

/// Backend output before scoring.
pub(crate) struct ExecutionParts {
    pub backend: Backend,
    pub seed: u64,
    pub drag: Drag,
    pub executed: JointTrajectory,
    pub flight_path: Vec<[f64; 3]>,
    pub release: ReleaseState,
    pub landing: Landing,
}

/// Largest joint position difference between two trajectories over their common steps.
pub fn tracking_error(planned: &JointTrajectory, executed: &JointTrajectory) -> f64 {
    planned
        .q
        .iter()
        .zip(&executed.q)
        .flat_map(|(a, b)| a.iter().zip(b).map(|(x, y)| (x - y).abs()))
        .fold(0.0, f64::max)
}

pub(crate) fn to_array(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

#[cfg(test)]
mod tests;
