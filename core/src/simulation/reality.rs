//! The `reality` backend: the stand-in for the physical arm. It is `sim` with gaps
//! that neither the planner nor the learner may read, each a physical mechanism:
//! - the joint drives ([`super::servo`]): a transport delay, PD servos of limited
//!   bandwidth without acceleration feed-forward, torque saturation, Stribeck and
//!   viscous friction, gear compliance and backlash; the arm follows the link
//!   trajectory they produce, so the release state departs from the plan by an amount
//!   that depends on the motion;
//! - the gripper: the fingers start to open after a latency that grows with the
//!   ring's inertial load on the pads at the release command (the pads must slide
//!   against it), plus a random jitter; the pads' friction varies from throw to throw,
//!   and the ring slides against them as they open (rapier's contact);
//! - the air: quadratic drag and a small random wind;
//! - the camera ([`super::camera`]): the landing is what the paper's camera step
//!   finds in rendered frames of the flight's end (edges, ellipse fits, the track
//!   through the peg-top plane), seen through a camera whose calibrated pose is a few
//!   centimetres off; a ring the detector cannot find is a throw without a landing
//!   ([`SimulationError::NotSeen`]).
//!
//! Most of the deviation is therefore a deterministic function of the motion; only
//! the latency jitter, the pad friction, the wind and the camera's frames (their
//! phase and sensor noise) are dice.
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

use dammp_shared::JointTrajectory;

use super::camera::{CameraConfig, LandingCamera, Measured};
use super::kinematic::{flight_config, ring_state_in_grasp};
use super::ring::DragLaw;
use super::servo::ServoModel;
use super::sim::Gaps;
use super::Backend;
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
    servo: ServoModel,
    gripper: GripperGap,
    air: AirGap,
    camera: CameraConfig,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct GripperGap {
    latency_base_s: f64,
    latency_per_g_s: f64,
    latency_jitter_s: f64,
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
        let checks: [(&'static str, bool); 6] = [
            ("version", self.version >= 1),
            ("servo", self.servo.is_valid()),
            (
                "gripper.latency",
                nonneg(self.gripper.latency_base_s)
                    && nonneg(self.gripper.latency_per_g_s)
                    && nonneg(self.gripper.latency_jitter_s)
                    && self.gripper.latency_jitter_s <= self.gripper.latency_base_s,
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
            ("camera", self.camera.is_valid()),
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
    camera: LandingCamera,
}

impl RealityBackend {
    /// Reads `config/reality.toml` of the assets directory.
    pub fn load(sim: SimBackend, assets_dir: &Path) -> Result<Self, RealityConfigError> {
        Self::load_file(sim, &assets_dir.join("config/reality.toml"))
    }

    /// Reads a reality config from `path` (the calibration command's `--config`).
    pub fn load_file(sim: SimBackend, path: &Path) -> Result<Self, RealityConfigError> {
        let config = RealityConfig::load(path)?;
        let camera = LandingCamera::new(&config.camera, &sim.scene);
        Ok(Self {
            sim,
            config,
            camera,
        })
    }

    /// The config's version (reports name it; it reveals no gap).
    pub fn version(&self) -> u32 {
        self.config.version
    }

    /// The version of the assets' `config/reality.toml`.
    pub fn config_version(assets_dir: &Path) -> Result<u32, RealityConfigError> {
        Ok(RealityConfig::load(&assets_dir.join("config/reality.toml"))?.version)
    }

    /// The gaps of one throw of `request`, the random parts drawn from `rng`.
    fn gaps(&self, request: &ThrowRequest, rng: &mut ChaCha8Rng) -> Gaps {
        let c = &self.config;
        let scene = &self.sim.scene;
        let rate = scene.control.rate_hz;
        let effort = self.sim.robot.effort_limits();
        // The drives settle for half a second after the command ends.
        let extra = ((c.servo.delay_s + 0.5) * rate).ceil() as usize;
        let on_time = c.servo.track(&request.trajectory, &effort, extra, 0.0);
        let load_g = self.grasp_load_g(&on_time, request.release_step);
        let jitter = rng.random_range(-c.gripper.latency_jitter_s..=c.gripper.latency_jitter_s);
        let latency_steps =
            (c.gripper.latency_base_s + c.gripper.latency_per_g_s * load_g + jitter).max(0.0)
                * rate;
        // The fingers open on a control step: the arm's command is delayed by the
        // fraction of a step that puts the opening at the latency's exact time.
        let open_steps = latency_steps.ceil();
        let fraction = open_steps - latency_steps;
        let drive = if fraction > 0.0 {
            c.servo.track(&request.trajectory, &effort, extra, fraction)
        } else {
            on_time
        };
        let friction =
            rng.random_range(c.gripper.finger_friction_min..=c.gripper.finger_friction_max);
        let wind = [
            c.air.wind_sigma_m_per_s * normal(rng),
            c.air.wind_sigma_m_per_s * normal(rng),
            0.0,
        ];
        Gaps {
            drive: Some(drive),
            joint_viscous_friction_n_m_s: self.sim.config.motor.joint_viscous_friction_n_m_s,
            release_delay_steps: open_steps as usize,
            finger_friction: friction,
            air: DragLaw {
                linear_a: 0.0,
                linear_b: c.air.quadratic_per_m,
                angular_a: c.air.angular_linear_per_s,
                angular_b: c.air.angular_quadratic_per_rad,
                wind_m_per_s: wind,
            },
            film_after_crossing_s: (c.camera.frames_after() as f64 + 1.0) / c.camera.fps(),
        }
    }

    /// The ring's load on the finger pads at step `l` of the driven motion, in g: its
    /// acceleration in the grasp less gravity (central difference), over g.
    fn grasp_load_g(&self, drive: &JointTrajectory, l: usize) -> f64 {
        let (robot, scene) = (&self.sim.robot, &self.sim.scene);
        let g = scene.world.gravity_m_per_s2;
        let at = |k: usize| ring_state_in_grasp(robot, scene, &drive.q[k], &drive.qd[k]).velocity;
        let (a, b) = (l.saturating_sub(1), (l + 1).min(drive.len() - 1));
        if b <= a {
            return 1.0;
        }
        let acc = (at(b) - at(a)) * (drive.rate_hz / (b - a) as f64);
        let load = acc + ::nalgebra::Vector3::new(0.0, 0.0, g);
        load.norm() / g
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
        let gaps = self.gaps(request, &mut rng);
        let (mut out, _) = self.sim.run(request, &gaps)?;
        // The camera films the flight's end; its detection is the landing.
        let dt = flight_config(&self.sim.scene, 1).dt_s;
        let truth = out.landing;
        let measured = self.camera.measure(
            &out.flight_path,
            &out.ring_axes,
            dt,
            truth.time_after_release_s,
            request.target,
            &mut rng,
        );
        let xy = match measured {
            Measured::Landing { xy, .. } => xy,
            Measured::NotSeen(reason) => return Err(SimulationError::NotSeen { reason }),
        };
        // The path as the lab sees it: through the camera's error at the landing.
        let shift = [xy[0] - truth.xy[0], xy[1] - truth.xy[1]];
        for p in &mut out.flight_path {
            p[0] += shift[0];
            p[1] += shift[1];
        }
        out.landing = Landing { xy, ..truth };
        let parts = out.into_parts(Backend::Reality, seed, Drag::On);
        Ok(finish(&self.sim.scene, parts, request))
    }
}
