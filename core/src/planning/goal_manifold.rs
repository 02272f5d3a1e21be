//! Goal-manifold sampling of ring release states (the paper's section III-B).
//!
//! # Scheme
//! A throw state fixes the ring's pose and twist at release. For a target peg at polar
//! distance r and angle alpha (about the world origin, on the floor):
//!
//! 1. The throw is sampled in the *alpha = 0 frame*: joint 1's axis is vertical
//!    through the pivot c (its world x, y), so rotating q1 by beta rotates the whole
//!    arm, ring and throw about that axis. With beta the target's polar angle about c
//!    and r' its distance from c, the sampler aims at c + (r', 0) and then adds beta to
//!    q1, which lands the throw exactly on the target.
//! 2. Ring centre from three surrogate variables ([`GoalManifoldConfig`]): distance
//!    rho from joint 1's axis, azimuth phi about it, and height h above the table top;
//!    each uniform in its range.
//! 3. Ring frame R: x_R along the horizontal direction to the target, z_R up,
//!    y_R = z_R x x_R. Spin w = (0, 0, w_z) with w_z uniform in the spin range; linear
//!    velocity |v| x_R with v_z = 0 and |v| = d_xy sqrt(g / (2 (z_R - z_peg))).
//! 4. TCP from the fixed grasp: world_from_tcp = world_from_ring * tcp_from_ring^-1,
//!    v_tcp = v_R + w x (p_tcp - p_R), same w.
//! 5. q by inverse kinematics: every analytic branch ([`AnalyticIk`], up to 8,
//!    polished by damped least squares), q̇ = J(q)^-1 (v_tcp, w) for each. A branch is
//!    refused on a singular Jacobian, a joint velocity above its limit, joint 1 out of
//!    range after the rotation by beta, a collision at the rotated release
//!    configuration, or the quick rejection ([`quick_reject`]); the first branch, in
//!    the analytic enumeration's fixed order, that passes gives the state, so one pose
//!    always maps to the same branch.
//!
//! Every rejection has a stable snake_case name, counted in [`SamplingStats`]
//! (`ik_failed` when no branch reaches the pose).

use dammp_shared::task::{release_speed, target_xy, tcp_from_ring};
use dammp_shared::{JointVector, DOF};
use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use rand::Rng;
use serde::{Deserialize, Serialize};

use super::quick_reject::{quick_reject, QuickRejectConfig, Rejection};
use super::sampling_stats::{SamplingStats, FILTER_ORDER};
use crate::collision::CollisionModel;
use crate::config::Setup;
use crate::kinematics::{
    joint_velocities_for_twist, polish_config, AnalyticIk, AnalyticIkError, IkConfig, IkSolver,
};

/// Ranges of the surrogate variables and the spin.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct GoalManifoldConfig {
    /// Distance of the ring centre from joint 1's axis, metres.
    pub radius_m: [f64; 2],
    /// Azimuth of the ring centre about joint 1's axis in the alpha = 0 frame, from +x
    /// towards +y, radians.
    pub azimuth_rad: [f64; 2],
    /// Height of the ring centre above the table top, metres.
    pub height_above_table_m: [f64; 2],
    /// Spin w_z about the ring normal, rad/s.
    pub spin_rad_per_s: [f64; 2],
    /// Random-restart damped least squares, used only when `ik_random_fallback` is
    /// set and no analytic branch reaches the release pose.
    pub ik: IkConfig,
    /// Try random-restart IK when the analytic branches fail. Default off: the
    /// branches solve ~98% of reachable poses and a failing random-restart search costs
    /// its full budget (61 descents), which dominates sampling when it runs.
    pub ik_random_fallback: bool,
}

impl Default for GoalManifoldConfig {
    /// The sector that covers the dense box of feasible releases (x in [0.15, 0.45], y in
    /// [-0.80, -0.55], 0.15-0.45 m above the table; the lobe of feasible states lies at
    /// y < 0 for positive spin): rho 0.55-0.92 m, azimuth -80 to -50 deg. Spin range of
    /// the paper's section IV: [1.5 pi, 3 pi] rad/s. Measured: 34% of candidates pass
    /// every filter for r ~ U[1.0, 2.5] m (`examples/goal_manifold.rs`).
    fn default() -> Self {
        Self {
            radius_m: [0.55, 0.92],
            azimuth_rad: [-80f64.to_radians(), -50f64.to_radians()],
            height_above_table_m: [0.15, 0.45],
            spin_rad_per_s: [1.5 * std::f64::consts::PI, 3.0 * std::f64::consts::PI],
            ik: IkConfig::default(),
            ik_random_fallback: false,
        }
    }
}

impl GoalManifoldConfig {
    /// A wider region (rho 0.5-0.95 m, azimuth -95 to -35 deg, 0.05-0.7 m
    /// above the table), which holds most feasible states at a lower acceptance
    /// (measured: 15 % of candidates pass).
    pub fn wide() -> Self {
        Self {
            radius_m: [0.5, 0.95],
            azimuth_rad: [-95f64.to_radians(), -35f64.to_radians()],
            height_above_table_m: [0.05, 0.7],
            ..Self::default()
        }
    }
}

/// Errors of the sampler.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum GoalManifoldError {
    #[error("`{field}` must be a finite range [lo, hi] with lo <= hi{extra}, got {range:?}")]
    BadRange {
        field: &'static str,
        range: [f64; 2],
        extra: &'static str,
    },
    #[error(
        "joint 1's axis is not vertical (world axis {axis:?}); rotating q1 cannot aim the throw"
    )]
    TiltedBaseJoint { axis: [f64; 3] },
    #[error("target distance {r_m} m or angle {angle_rad} rad is not valid")]
    BadTarget { r_m: f64, angle_rad: f64 },
    #[error("the arm has no analytic IK: {0}")]
    Kinematics(#[from] AnalyticIkError),
    #[error("no feasible throw state after {candidates} candidates")]
    Exhausted { candidates: u64 },
}

pub use dammp_shared::planning::ThrowState;

/// Why one candidate was discarded by the sampler.
/// With several IK branches, the rejection of the branch that passed the most
/// filters is reported.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "reason", content = "detail", rename_all = "snake_case")]
pub enum CandidateRejection {
    IkFailed,
    Singular,
    VelocityLimit { joint: usize, qd: f64, limit: f64 },
    Joint1Range { q1: f64 },
    ReleaseCollision { a: String, b: String },
    QuickReject(Rejection),
}

impl CandidateRejection {
    /// Stable name for counters.
    pub fn name(&self) -> &'static str {
        match self {
            Self::IkFailed => "ik_failed",
            Self::Singular => "singular",
            Self::VelocityLimit { .. } => "velocity_limit",
            Self::Joint1Range { .. } => "joint1_range",
            Self::ReleaseCollision { .. } => "release_collision",
            Self::QuickReject(r) => match r {
                Rejection::PositionLimit { .. } => "qr_position_limit",
                Rejection::VelocityLimit { .. } => "qr_velocity_limit",
                Rejection::WindUpRoom { .. } => "qr_wind_up_room",
                Rejection::TailPositionLimit { .. } => "qr_tail_position_limit",
                Rejection::TailCollision { .. } => "qr_tail_collision",
            },
        }
    }

    /// Position of this rejection's filter in [`FILTER_ORDER`].
    fn stage(&self) -> usize {
        let name = self.name();
        FILTER_ORDER.iter().position(|n| *n == name).unwrap_or(0)
    }
}

/// The drawn release of one candidate, in the alpha = 0 frame.
struct Release {
    p_ring: Vector3<f64>,
    v_ring: Vector3<f64>,
    spin_rad_per_s: f64,
    world_from_tcp: Isometry3<f64>,
    v_tcp: Vector3<f64>,
}

/// A validated target and where it lies relative to joint 1's axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Aim {
    /// Peg position on the floor, world x, y, metres.
    pub target_xy: [f64; 2],
    /// Horizontal distance of the peg from joint 1's axis, metres.
    pub distance_from_axis_m: f64,
    /// Polar angle of the peg about joint 1's axis, radians: the q1 rotation.
    pub angle_about_axis_rad: f64,
}

/// The sampler for one scene.
pub struct GoalManifold<'a> {
    setup: &'a Setup,
    collision: &'a CollisionModel,
    config: GoalManifoldConfig,
    ik: IkSolver<'a>,
    polish: IkSolver<'a>,
    analytic: AnalyticIk,
    /// World x, y of joint 1's (vertical) axis.
    pivot_xy: [f64; 2],
}

fn check_range(
    field: &'static str,
    range: [f64; 2],
    min: f64,
    extra: &'static str,
) -> Result<(), GoalManifoldError> {
    let ok = range.iter().all(|v| v.is_finite()) && range[0] <= range[1] && range[0] >= min;
    if ok {
        Ok(())
    } else {
        Err(GoalManifoldError::BadRange {
            field,
            range,
            extra,
        })
    }
}

fn uniform(rng: &mut impl Rng, range: [f64; 2]) -> f64 {
    if range[0] < range[1] {
        rng.random_range(range[0]..range[1])
    } else {
        range[0]
    }
}

impl<'a> GoalManifold<'a> {
    pub fn new(
        setup: &'a Setup,
        collision: &'a CollisionModel,
        config: GoalManifoldConfig,
    ) -> Result<Self, GoalManifoldError> {
        check_range("radius_m", config.radius_m, 0.0, " and lo >= 0")?;
        check_range("azimuth_rad", config.azimuth_rad, f64::NEG_INFINITY, "")?;
        // The release must be above the peg top for the projectile speed to exist.
        let scene = &setup.scene;
        check_range(
            "height_above_table_m",
            config.height_above_table_m,
            scene.peg.height_m - scene.table.height_m + 1e-3,
            " and the release at least 1 mm above the peg top",
        )?;
        check_range(
            "spin_rad_per_s",
            config.spin_rad_per_s,
            f64::NEG_INFINITY,
            "",
        )?;
        let robot = &setup.robot;
        let j1 = robot.arm_joint(0);
        let world_from_j1 = robot.world_from_base * j1.parent_from_joint;
        let axis = world_from_j1.rotation * j1.axis.into_inner();
        if (axis - Vector3::z()).norm() > 1e-9 || robot.links[j1.parent_link].parent_joint.is_some()
        {
            return Err(GoalManifoldError::TiltedBaseJoint {
                axis: [axis.x, axis.y, axis.z],
            });
        }
        let t = world_from_j1.translation.vector;
        Ok(Self {
            setup,
            collision,
            ik: IkSolver::new(robot, config.ik.clone()),
            polish: IkSolver::new(robot, polish_config()),
            analytic: AnalyticIk::new(robot)?,
            config,
            pivot_xy: [t.x, t.y],
        })
    }

    pub fn config(&self) -> &GoalManifoldConfig {
        &self.config
    }

    /// World x, y of joint 1's axis.
    pub fn pivot_xy(&self) -> [f64; 2] {
        self.pivot_xy
    }

    /// Validates a target at polar distance `r_m` and angle `angle_rad` (about the
    /// world origin) and aims at it: its distance and polar angle about joint 1's axis.
    pub fn aim(&self, r_m: f64, angle_rad: f64) -> Result<Aim, GoalManifoldError> {
        if !(r_m.is_finite() && r_m > 0.0 && angle_rad.is_finite()) {
            return Err(GoalManifoldError::BadTarget { r_m, angle_rad });
        }
        let t = target_xy(r_m, angle_rad);
        let (dx, dy) = (t[0] - self.pivot_xy[0], t[1] - self.pivot_xy[1]);
        Ok(Aim {
            target_xy: t,
            distance_from_axis_m: dx.hypot(dy),
            angle_about_axis_rad: dy.atan2(dx),
        })
    }

    /// Draws one candidate for an aimed target and checks every IK branch of its
    /// release pose (velocity limits, joint 1 range after the rotation, collision at
    /// release, quick rejection); the first branch that passes gives the state.
    pub fn sample_candidate(
        &self,
        aim: &Aim,
        quick: &QuickRejectConfig,
        rng: &mut impl Rng,
    ) -> Result<ThrowState, CandidateRejection> {
        let release = self.draw(aim, rng);
        let mut best: Option<CandidateRejection> = None;
        for q in self.ik_branches(&release.world_from_tcp, rng) {
            match self.check_branch(q, &release, aim.angle_about_axis_rad, quick) {
                Ok((q, qd)) => return Ok(self.state(aim, &release, q, qd)),
                Err(r) => {
                    if best.as_ref().is_none_or(|b| r.stage() > b.stage()) {
                        best = Some(r);
                    }
                }
            }
        }
        Err(best.unwrap_or(CandidateRejection::IkFailed))
    }

    /// Draws the surrogate variables and the spin and derives the ring's and the
    /// TCP's release pose and twist, aiming at c + (r', 0).
    fn draw(&self, aim: &Aim, rng: &mut impl Rng) -> Release {
        let c = self.pivot_xy;
        let rho = uniform(rng, self.config.radius_m);
        let phi = uniform(rng, self.config.azimuth_rad);
        let h = uniform(rng, self.config.height_above_table_m);
        let w_z = uniform(rng, self.config.spin_rad_per_s);
        let p_ring = Vector3::new(
            c[0] + rho * phi.cos(),
            c[1] + rho * phi.sin(),
            self.setup.scene.table.height_m + h,
        );
        let target0 = Vector3::new(c[0] + aim.distance_from_axis_m, c[1], p_ring.z);
        let (world_from_ring, v_ring) = self.ring_release(&p_ring, &target0);
        let w = Vector3::new(0.0, 0.0, w_z);
        let world_from_tcp =
            world_from_ring * tcp_from_ring(self.setup.scene.ring.grasp_offset_m).inverse();
        let v_tcp = v_ring + w.cross(&(world_from_tcp.translation.vector - p_ring));
        Release {
            p_ring,
            v_ring,
            spin_rad_per_s: w_z,
            world_from_tcp,
            v_tcp,
        }
    }

    /// Exact IK solutions of the release pose: the polished analytic branches, or one
    /// random-restart solution when they fail and the fallback is enabled.
    fn ik_branches(&self, world_from_tcp: &Isometry3<f64>, rng: &mut impl Rng) -> Vec<JointVector> {
        let mut qs: Vec<JointVector> = self
            .analytic
            .solve_all(world_from_tcp, &self.polish, rng)
            .into_iter()
            .map(|s| s.q)
            .collect();
        if qs.is_empty() && self.config.ik_random_fallback {
            qs.extend(self.ik.solve(world_from_tcp, None, rng).ok().map(|s| s.q));
        }
        qs
    }

    /// Joint velocities and the filters for one IK branch; returns the rotated
    /// release configuration and its velocities.
    fn check_branch(
        &self,
        mut q: JointVector,
        release: &Release,
        beta: f64,
        quick: &QuickRejectConfig,
    ) -> Result<(JointVector, JointVector), CandidateRejection> {
        let robot = &self.setup.robot;
        let w = Vector3::new(0.0, 0.0, release.spin_rad_per_s);
        let qd = joint_velocities_for_twist(robot, &q, &release.v_tcp, &w)
            .map_err(|_| CandidateRejection::Singular)?;
        let limits = robot.velocity_limits();
        if let Some(j) = (0..DOF).find(|&j| qd[j].abs() > limits[j]) {
            return Err(CandidateRejection::VelocityLimit {
                joint: j,
                qd: qd[j],
                limit: limits[j],
            });
        }
        q[0] += beta;
        let j1 = robot.arm_joint(0);
        if !(j1.lower..=j1.upper).contains(&q[0]) {
            return Err(CandidateRejection::Joint1Range { q1: q[0] });
        }
        if let Some((a, b)) = self.collision.first_collision(&q) {
            return Err(CandidateRejection::ReleaseCollision { a, b });
        }
        quick_reject(self.setup, self.collision, quick, &q, &qd)
            .map_err(CandidateRejection::QuickReject)?;
        Ok((q, qd))
    }

    /// The accepted state, rotated from the alpha = 0 frame by beta about joint 1.
    fn state(&self, aim: &Aim, release: &Release, q: JointVector, qd: JointVector) -> ThrowState {
        let c = self.pivot_xy;
        let beta = aim.angle_about_axis_rad;
        let rot = Rotation3::from_axis_angle(&Vector3::z_axis(), beta);
        let pc = Vector3::new(c[0], c[1], 0.0);
        let p = rot * (release.p_ring - pc) + pc;
        let v = rot * release.v_ring;
        ThrowState {
            target_xy: aim.target_xy,
            angle_rad: beta,
            ring_position: [p.x, p.y, p.z],
            ring_velocity: [v.x, v.y, v.z],
            spin_rad_per_s: release.spin_rad_per_s,
            q_release: q,
            qd_release: qd,
        }
    }

    /// Ring pose (x_R towards the target, z_R up) and velocity at release for a ring
    /// centre `p_ring` and a target `target` (only x, y are used).
    fn ring_release(
        &self,
        p_ring: &Vector3<f64>,
        target: &Vector3<f64>,
    ) -> (Isometry3<f64>, Vector3<f64>) {
        let d = Vector3::new(target.x - p_ring.x, target.y - p_ring.y, 0.0);
        let d_xy = d.norm();
        let x_r = d / d_xy;
        let z_r = Vector3::z();
        let y_r = z_r.cross(&x_r);
        let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(
            Matrix3::from_columns(&[x_r, y_r, z_r]),
        ));
        let scene = &self.setup.scene;
        let speed = release_speed(
            d_xy,
            p_ring.z,
            scene.peg.height_m,
            scene.world.gravity_m_per_s2,
        );
        (
            Isometry3::from_parts(Translation3::from(*p_ring), rotation),
            x_r * speed,
        )
    }

    /// Draws candidates until one passes every filter, at most `max_candidates`,
    /// counting every outcome in `stats`. Bad targets are refused before any draw.
    pub fn sample(
        &self,
        r_m: f64,
        angle_rad: f64,
        quick: &QuickRejectConfig,
        max_candidates: u64,
        rng: &mut impl Rng,
        stats: &mut SamplingStats,
    ) -> Result<ThrowState, GoalManifoldError> {
        let aim = self.aim(r_m, angle_rad)?;
        for _ in 0..max_candidates {
            stats.candidates += 1;
            match self.sample_candidate(&aim, quick, rng) {
                Ok(state) => {
                    stats.accepted += 1;
                    return Ok(state);
                }
                Err(rejection) => stats.reject(rejection.name()),
            }
        }
        Err(GoalManifoldError::Exhausted {
            candidates: max_candidates,
        })
    }
}

#[cfg(test)]
#[path = "goal_manifold_tests.rs"]
mod tests;
