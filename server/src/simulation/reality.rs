//! The `reality` backend: the stand-in for the physical arm. It is `sim` with gaps
//! that neither the planner nor the learner may read: the motors' gains and the joint
//! friction are off nominal, the gripper opens after a random latency, the finger pads'
//! friction varies from throw to throw, the air has quadratic drag and a small random
//! wind, and the landing is reported by a camera with noise and a fixed calibration
//! offset.
//!
//! The values live in `assets/config/reality.toml` (versioned, with the calibration
//! run in its comments); this module is the only reader, and none of them is exposed:
//! the configuration type and its fields are private, and the backend reports only
//! what a lab would see (the joint encoders, the camera's ring path and landing).
//!
//! Per-throw draws come from a ChaCha8 generator seeded with the call's seed, so a
//! call is reproducible bit for bit. Real air cannot be switched off: the `drag`
//! argument is ignored and the report says `drag: on`.

use std::path::Path;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;

use super::ring::DragLaw;
use super::sim::Gaps;
use super::{
    finish, Drag, Execution, ExecutionBackend, Landing, SimBackend, SimulationError, ThrowRequest,
};

/// Errors loading the hidden configuration (they name the file and the field, never
/// a value).
#[derive(Debug, thiserror::Error)]
pub enum RealityConfigError {
    #[error("cannot read {path}: {message}")]
    Read { path: String, message: String },
    #[error("{path} is not a valid reality config: {message}")]
    Parse { path: String, message: String },
    #[error("reality config: `{field}` is out of range")]
    Invalid { field: &'static str },
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RealityConfig {
    version: u32,
    actuator: ActuatorGap,
    gripper: GripperGap,
    air: AirGap,
    camera: CameraGap,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct ActuatorGap {
    stiffness_scale: [f64; 6],
    damping_scale: [f64; 6],
    joint_viscous_friction_n_m_s: f64,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct GripperGap {
    latency_min_s: f64,
    latency_max_s: f64,
    finger_friction_min: f64,
    finger_friction_max: f64,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct AirGap {
    quadratic_per_m: f64,
    angular_linear_per_s: f64,
    angular_quadratic_per_rad: f64,
    wind_sigma_m_per_s: f64,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraGap {
    offset_xy_m: [f64; 2],
    noise_sigma_m: f64,
}

impl RealityConfig {
    fn load(path: &Path) -> Result<Self, RealityConfigError> {
        let text = std::fs::read_to_string(path).map_err(|e| RealityConfigError::Read {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        let config: Self = toml::from_str(&text).map_err(|e| RealityConfigError::Parse {
            path: path.display().to_string(),
            message: e.message().to_string(),
        })?;
        config.validate()?;
        Ok(config)
    }

    fn validate(&self) -> Result<(), RealityConfigError> {
        let nonneg = |v: f64| v.is_finite() && v >= 0.0;
        let checks: [(&'static str, bool); 7] = [
            ("version", self.version >= 1),
            (
                "actuator",
                self.actuator
                    .stiffness_scale
                    .iter()
                    .chain(&self.actuator.damping_scale)
                    .all(|&v| nonneg(v))
                    && nonneg(self.actuator.joint_viscous_friction_n_m_s),
            ),
            (
                "gripper.latency",
                nonneg(self.gripper.latency_min_s)
                    && self.gripper.latency_max_s >= self.gripper.latency_min_s,
            ),
            (
                "gripper.finger_friction",
                nonneg(self.gripper.finger_friction_min)
                    && self.gripper.finger_friction_max >= self.gripper.finger_friction_min,
            ),
            (
                "air",
                nonneg(self.air.quadratic_per_m)
                    && nonneg(self.air.angular_linear_per_s)
                    && nonneg(self.air.angular_quadratic_per_rad)
                    && nonneg(self.air.wind_sigma_m_per_s),
            ),
            (
                "camera.offset_xy_m",
                self.camera.offset_xy_m.iter().all(|v| v.is_finite()),
            ),
            ("camera.noise_sigma_m", nonneg(self.camera.noise_sigma_m)),
        ];
        match checks.iter().find(|(_, ok)| !ok) {
            Some((field, _)) => Err(RealityConfigError::Invalid { field }),
            None => Ok(()),
        }
    }
}

/// One standard normal draw (Box-Muller).
fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = rng.random_range(f64::EPSILON..1.0);
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// `sim` plus hidden gaps.
#[derive(Debug, Clone)]
pub struct RealityBackend {
    sim: SimBackend,
    config: RealityConfig,
}

impl RealityBackend {
    /// Reads `config/reality.toml` of the assets directory.
    pub fn load(sim: SimBackend, assets_dir: &Path) -> Result<Self, RealityConfigError> {
        let config = RealityConfig::load(&assets_dir.join("config/reality.toml"))?;
        Ok(Self { sim, config })
    }

    /// The gaps of one throw, drawn from `rng`.
    fn draw_gaps(&self, rng: &mut ChaCha8Rng) -> Gaps {
        let c = &self.config;
        let rate = self.sim.scene.control.rate_hz;
        let latency_s = rng.random_range(c.gripper.latency_min_s..=c.gripper.latency_max_s);
        let friction =
            rng.random_range(c.gripper.finger_friction_min..=c.gripper.finger_friction_max);
        let wind = [
            c.air.wind_sigma_m_per_s * normal(rng),
            c.air.wind_sigma_m_per_s * normal(rng),
            0.0,
        ];
        Gaps {
            stiffness_scale: c.actuator.stiffness_scale,
            damping_scale: c.actuator.damping_scale,
            joint_viscous_friction_n_m_s: c.actuator.joint_viscous_friction_n_m_s,
            release_delay_steps: (latency_s * rate).round() as usize,
            finger_friction: friction,
            air: DragLaw {
                linear_a: 0.0,
                linear_b: c.air.quadratic_per_m,
                angular_a: c.air.angular_linear_per_s,
                angular_b: c.air.angular_quadratic_per_rad,
                wind_m_per_s: wind,
            },
        }
    }
}

impl ExecutionBackend for RealityBackend {
    fn name(&self) -> &'static str {
        "reality"
    }

    fn execute(
        &self,
        request: &ThrowRequest,
        seed: u64,
        _drag: Drag,
    ) -> Result<Execution, SimulationError> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let gaps = self.draw_gaps(&mut rng);
        let (mut out, _) = self.sim.run(request, &gaps)?;
        // The camera sees the whole path through its calibration offset and this
        // throw's measurement noise.
        let c = &self.config.camera;
        let shift = [
            c.offset_xy_m[0] + c.noise_sigma_m * normal(&mut rng),
            c.offset_xy_m[1] + c.noise_sigma_m * normal(&mut rng),
        ];
        for p in &mut out.flight_path {
            p[0] += shift[0];
            p[1] += shift[1];
        }
        out.landing = Landing {
            xy: [out.landing.xy[0] + shift[0], out.landing.xy[1] + shift[1]],
            ..out.landing
        };
        let parts = out.into_parts("reality", seed, Drag::On);
        Ok(finish(&self.sim.scene, parts, request))
    }
}
