//! The throw-planning pipeline (the paper's section III-B, stage I): goal-manifold sample -> quick
//! rejection -> DIMT-RRT -> shortcut smoothing -> 240 Hz resampling up to release ->
//! safety check of the motion with its settle and brake tail -> stability filter ->
//! VMP fit.
//!
//! A throw is planned from its own random stream (dataset seed, throw index), so a
//! dataset does not depend on how many threads plan it. A candidate that fails any
//! stage is counted under that stage's reason and a new candidate is drawn.
//!
//! Resampling: the smoothed plan lasts T seconds and reaches the release state at T.
//! With L = ceil(T f) steps, step l is taken at t_l = T - (L - l) / f, so the release
//! state falls exactly on step L; the first t_l may be slightly negative, where the
//! arm is still at rest at its start state (the plan starts at rest), which is exact.

use std::collections::BTreeMap;
use std::time::Instant;

use dammp_shared::trajectory::release_tail;
use dammp_shared::vmp::{Basis, VmpParams};
use dammp_shared::{JointTrajectory, JointVector, DOF};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::{
    plan_dimt_rrt, shortcut, GoalManifold, GoalManifoldConfig, GoalManifoldError, JointLimits,
    JointSpaceState, PiecewiseTrajectory, QuickRejectConfig, RrtConfig, SamplingStats,
    ShortcutConfig, ThrowState,
};
use crate::collision::CollisionModel;
use crate::config::Setup;
use crate::safety::{check_trajectory, peak_acceleration_ratio};

/// Settings of the stability filter (the paper's section III-B: execute twice in
/// simulation and compare the landings).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StabilityConfig {
    pub enabled: bool,
    /// Largest accepted distance between the two landings, m (default 0.02).
    pub threshold_m: f64,
    /// Size of the seeded joint-offset perturbation of the second execution, rad
    /// (each joint offset by ±this amount for the whole motion; at the ring this is a
    /// grasp-sized displacement of about 1 mm).
    pub perturbation_rad: f64,
}

impl Default for StabilityConfig {
    fn default() -> Self {
        Self {
            enabled: true,
            threshold_m: 0.02,
            perturbation_rad: 1e-3,
        }
    }
}

/// Every tunable of the pipeline, stored with each dataset.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PipelineConfig {
    pub goal: GoalManifoldConfig,
    pub quick: QuickRejectConfig,
    pub rrt: RrtConfig,
    pub smoothing: ShortcutConfig,
    pub stability: StabilityConfig,
    /// RRT attempts per sampled throw state before drawing a new one.
    pub planning_attempts: usize,
    /// Candidates drawn per throw before giving up (a safeguard; never reached with
    /// the default region, where about a third of candidates are feasible).
    pub max_candidates: u64,
    /// Fraction of the joint acceleration limits the RRT and the smoothing plan with.
    /// The VMP fit smooths the plan's bang-bang acceleration steps and overshoots them
    /// by about 20% (measured: peak |a| / a_plan = 1.19-1.22 over 20 throws), so plans
    /// use 0.8 of the limits and the fitted trajectory is then checked against the
    /// full limits.
    pub acceleration_scale: f64,
}

impl Default for PipelineConfig {
    fn default() -> Self {
        Self {
            goal: GoalManifoldConfig::default(),
            quick: QuickRejectConfig::default(),
            rrt: RrtConfig::default(),
            smoothing: ShortcutConfig::default(),
            stability: StabilityConfig::default(),
            planning_attempts: 1,
            max_candidates: 2_000,
            acceleration_scale: 0.8,
        }
    }
}

/// The target distribution of a dataset.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TargetRange {
    pub r_min_m: f64,
    pub r_max_m: f64,
    pub angle_rad: f64,
}

/// Errors of the pipeline.
#[derive(Debug, thiserror::Error)]
pub enum PipelineError {
    #[error(
        "target range [{r_min_m}, {r_max_m}] m is not valid (finite, 0.5 <= r_min <= r_max <= 3)"
    )]
    BadRange { r_min_m: f64, r_max_m: f64 },
    #[error("angle {0} rad is not finite")]
    BadAngle(f64),
    #[error("planning set-up: {0}")]
    Setup(String),
    #[error(transparent)]
    Sampling(#[from] GoalManifoldError),
    #[error("no throw planned after {candidates} candidates (rejected: {rejected:?})")]
    Exhausted {
        candidates: u64,
        rejected: BTreeMap<String, u64>,
    },
}

impl TargetRange {
    pub fn new(r_min_m: f64, r_max_m: f64, angle_rad: f64) -> Result<Self, PipelineError> {
        if dammp_shared::vocab::check_range(r_min_m, r_max_m).is_err() {
            return Err(PipelineError::BadRange { r_min_m, r_max_m });
        }
        if !angle_rad.is_finite() {
            return Err(PipelineError::BadAngle(angle_rad));
        }
        Ok(Self {
            r_min_m,
            r_max_m,
            angle_rad,
        })
    }
}

pub use dammp_shared::planning::{PlanStats, StageSeconds};

/// One planned throw.
#[derive(Debug, Clone)]
pub struct PlannedThrow {
    pub state: ThrowState,
    /// The smoothed plan resampled at the control rate, steps 0..=L.
    pub trajectory: JointTrajectory,
    pub params: VmpParams,
    pub stats: PlanStats,
    /// Passed the stability filter (false when the filter is switched off).
    pub stable: bool,
}

/// Executes a throw twice with a perturbation and returns both landings.
pub trait StabilityCheck: Sync {
    fn landings(
        &self,
        motion: &JointTrajectory,
        release_step: usize,
        target: [f64; 2],
        perturbation: &JointVector,
    ) -> Result<[[f64; 2]; 2], String>;
}

/// Plans throws for one scene.
pub struct Planner<'a> {
    setup: &'a Setup,
    collision: &'a CollisionModel,
    goal: GoalManifold<'a>,
    limits: JointLimits,
    basis: Basis,
    config: PipelineConfig,
    stability: Option<&'a dyn StabilityCheck>,
}

fn reject(stats: &mut PlanStats, reason: &str) {
    *stats.rejected.entry(reason.to_string()).or_insert(0) += 1;
}

fn rms(a: &[JointVector], b: &[JointVector]) -> f64 {
    let n = (a.len() * DOF) as f64;
    let s: f64 = a
        .iter()
        .zip(b)
        .flat_map(|(x, y)| (0..DOF).map(move |j| (x[j] - y[j]).powi(2)))
        .sum();
    (s / n).sqrt()
}

impl<'a> Planner<'a> {
    pub fn new(
        setup: &'a Setup,
        collision: &'a CollisionModel,
        config: PipelineConfig,
        stability: Option<&'a dyn StabilityCheck>,
    ) -> Result<Self, PipelineError> {
        let goal = GoalManifold::new(setup, collision, config.goal.clone())?;
        if !(config.acceleration_scale > 0.0 && config.acceleration_scale <= 1.0) {
            return Err(PipelineError::Setup(format!(
                "acceleration_scale must be in (0, 1], got {}",
                config.acceleration_scale
            )));
        }
        let planning_acceleration = setup
            .scene
            .robot
            .acceleration_limits
            .map(|a| a * config.acceleration_scale);
        let limits = JointLimits::for_robot(&setup.robot, &planning_acceleration)
            .map_err(|e| PipelineError::Setup(e.to_string()))?;
        if config.stability.enabled && stability.is_none() {
            return Err(PipelineError::Setup(
                "the stability filter is enabled but no simulator was given".into(),
            ));
        }
        Ok(Self {
            setup,
            collision,
            goal,
            limits,
            basis: Basis::default(),
            config,
            stability,
        })
    }

    /// The setup and collision model it plans against.
    pub fn setup(&self) -> &'a Setup {
        self.setup
    }

    pub fn collision(&self) -> &'a CollisionModel {
        self.collision
    }

    pub fn config(&self) -> &PipelineConfig {
        &self.config
    }

    /// The random stream of throw `index` of a dataset with `seed`.
    pub fn rng_for(seed: u64, index: u64) -> ChaCha8Rng {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(index);
        rng
    }

    /// Plans throw `index` of a dataset: draws its target from `range`, then candidates
    /// until one passes every stage.
    pub fn plan(
        &self,
        seed: u64,
        index: u64,
        range: &TargetRange,
    ) -> Result<PlannedThrow, PipelineError> {
        let mut rng = Self::rng_for(seed, index);
        let r = if range.r_max_m > range.r_min_m {
            rng.random_range(range.r_min_m..=range.r_max_m)
        } else {
            range.r_min_m
        };
        self.plan_target(r, range.angle_rad, &mut rng)
    }

    /// Plans a throw to the target at distance `r_m`, angle `angle_rad`.
    pub fn plan_target(
        &self,
        r_m: f64,
        angle_rad: f64,
        rng: &mut ChaCha8Rng,
    ) -> Result<PlannedThrow, PipelineError> {
        let mut stats = PlanStats::default();
        let mut sampling = SamplingStats::default();
        while stats.candidates < self.config.max_candidates {
            let t0 = Instant::now();
            let state = self.goal.sample(
                r_m,
                angle_rad,
                &self.config.quick,
                self.config.max_candidates - stats.candidates,
                rng,
                &mut sampling,
            );
            stats.seconds.sampling += t0.elapsed().as_secs_f64();
            stats.candidates = sampling.candidates;
            let state = match state {
                Ok(state) => state,
                Err(GoalManifoldError::Exhausted { .. }) => break,
                Err(e) => return Err(e.into()),
            };
            if let Some(mut throw) = self.plan_state(state, rng, &mut stats) {
                for (k, v) in &sampling.rejected {
                    *throw.stats.rejected.entry(k.clone()).or_insert(0) += v;
                }
                return Ok(throw);
            }
        }
        for (k, v) in &sampling.rejected {
            *stats.rejected.entry(k.clone()).or_insert(0) += v;
        }
        Err(PipelineError::Exhausted {
            candidates: stats.candidates,
            rejected: stats.rejected,
        })
    }

    /// Stages 3-8 for one sampled state; None (with the reason counted) on failure.
    fn plan_state(
        &self,
        state: ThrowState,
        rng: &mut ChaCha8Rng,
        stats: &mut PlanStats,
    ) -> Option<PlannedThrow> {
        let validity = |q: &[f64]| {
            let q: JointVector = std::array::from_fn(|i| q[i]);
            !self.collision.config_collides(&q)
        };
        let start = JointSpaceState {
            q: state.q_release.to_vec(),
            v: vec![0.0; DOF],
        };
        let goal = JointSpaceState {
            q: state.q_release.to_vec(),
            v: state.qd_release.to_vec(),
        };
        let t0 = Instant::now();
        let mut solution = None;
        for _ in 0..self.config.planning_attempts.max(1) {
            match plan_dimt_rrt(
                &start,
                &goal,
                &self.limits,
                &validity,
                &self.config.rrt,
                rng,
            ) {
                Ok(s) => {
                    stats.rrt_samples += s.stats.samples_used;
                    solution = Some(s);
                    break;
                }
                Err(_) => reject(stats, "rrt_no_path"),
            }
        }
        stats.seconds.planning += t0.elapsed().as_secs_f64();
        let solution = solution?;
        stats.duration_planned_s = solution.trajectory.duration_s();

        let t0 = Instant::now();
        let smoothed = shortcut(
            &solution.trajectory,
            &self.limits,
            &validity,
            &self.config.smoothing,
            rng,
        );
        stats.seconds.smoothing += t0.elapsed().as_secs_f64();
        let Ok((smoothed, _)) = smoothed else {
            reject(stats, "smoothing_failed");
            return None;
        };
        stats.duration_smoothed_s = smoothed.duration_s();

        let t0 = Instant::now();
        let scene = &self.setup.scene;
        let trajectory = resample_to_release(&smoothed, scene.control.rate_hz);
        let steps = trajectory.len() - 1;
        let motion = with_tail(&trajectory, scene);
        let stride = crate::safety::collision_stride(scene);
        if check_trajectory(
            &self.setup.robot,
            scene,
            Some(self.collision),
            stride,
            Some(steps),
            &motion,
        )
        .is_err()
        {
            reject(stats, "resampled_unsafe");
            stats.seconds.filtering += t0.elapsed().as_secs_f64();
            return None;
        }
        let mut stable = false;
        if self.config.stability.enabled {
            let check = self.stability.expect("checked in new");
            let a = self.config.stability.perturbation_rad;
            let perturbation: JointVector =
                std::array::from_fn(|_| if rng.random_bool(0.5) { a } else { -a });
            match check.landings(&motion, steps, state.target_xy, &perturbation) {
                Ok(l) => {
                    stats.stability_landings = Some(l);
                    let d = ((l[0][0] - l[1][0]).powi(2) + (l[0][1] - l[1][1]).powi(2)).sqrt();
                    if d >= self.config.stability.threshold_m {
                        reject(stats, "unstable");
                        stats.seconds.filtering += t0.elapsed().as_secs_f64();
                        return None;
                    }
                    stable = true;
                }
                Err(_) => {
                    reject(stats, "simulation_failed");
                    stats.seconds.filtering += t0.elapsed().as_secs_f64();
                    return None;
                }
            }
        }
        stats.seconds.filtering += t0.elapsed().as_secs_f64();

        let t0 = Instant::now();
        let fitted = VmpParams::fit(&self.basis, &trajectory).ok();
        let checked = fitted.and_then(|params| {
            let back = params.evaluate(&self.basis, scene.control.rate_hz);
            stats.fit_rms_q_rad = rms(&trajectory.q, &back.q);
            stats.fit_rms_qd_rad_per_s = rms(&trajectory.qd, &back.qd);
            stats.fit_peak_acceleration_ratio = peak_acceleration_ratio(scene, &back);
            check_trajectory(&self.setup.robot, scene, None, 1, None, &back)
                .is_ok()
                .then_some(params)
        });
        stats.seconds.fitting += t0.elapsed().as_secs_f64();
        let Some(params) = checked else {
            reject(stats, "fit_violates_limits");
            return None;
        };
        Some(PlannedThrow {
            state,
            trajectory,
            params,
            stats: stats.clone(),
            stable,
        })
    }
}

/// Samples a plan that ends at the release state on the control grid, aligned so the
/// last sample is exactly the end (module documentation).
pub fn resample_to_release(plan: &PiecewiseTrajectory, rate_hz: f64) -> JointTrajectory {
    let duration = plan.duration_s();
    let steps = ((duration * rate_hz) - 1e-9).ceil().max(2.0) as usize;
    let mut out = JointTrajectory::with_capacity(rate_hz, steps + 1);
    let (mut q, mut v): (JointVector, JointVector) = ([0.0; DOF], [0.0; DOF]);
    for l in 0..=steps {
        let t = duration - (steps - l) as f64 / rate_hz;
        plan.state_into(t.max(0.0), &mut q, &mut v);
        out.push(q, v);
    }
    out
}

/// The motion to execute: the trajectory up to release followed by the settle and
/// brake tail.
pub fn with_tail(
    trajectory: &JointTrajectory,
    scene: &dammp_shared::SceneConfig,
) -> JointTrajectory {
    let last = trajectory.len() - 1;
    let tail = release_tail(
        &trajectory.q[last],
        &trajectory.qd[last],
        &scene.robot.acceleration_limits,
        scene.control.settle_s,
        trajectory.rate_hz,
    );
    let mut motion = trajectory.clone();
    motion.q.extend(tail.q);
    motion.qd.extend(tail.qd);
    motion
}
