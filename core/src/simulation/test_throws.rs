//! Throws built without a planner, for tests, benchmarks and the calibration of
//! `reality` (the planning stage will replace them with planned throws).
//!
//! A throw is built from a ring release state in the feasible region of the
//! goal manifold (ring centre x in [0.15, 0.45] m, y in [-0.80, -0.55] m from
//! the base axis, 0.15-0.45 m above the table, spin w_z in [1.5 pi, 3 pi] rad/s,
//! v_z = 0, |v| = `release_speed` towards the target):
//!
//! 1. ring frame: x_R the horizontal direction to the target, z_R up;
//! 2. `world_from_tcp = world_from_ring * tcp_from_ring^-1`, q by [`IkSolver`];
//! 3. TCP twist from the ring twist: w_tcp = w, v_tcp = v_ring + w x (p_tcp - p_ring);
//!    q̇ by [`joint_velocities_for_twist`];
//! 4. the motion from rest to release is the zero-weight VMP
//!    `VmpParams { weights: 0, q_release, qd_release, steps: L }` at 240 Hz: it starts
//!    and ends at q_release (winding back by up to 4/27 T q̇ on the way), with the
//!    smallest L in 100..=400 whose finite-difference accelerations stay within the
//!    scene's limits and whose positions stay inside the joint range;
//! 5. the release tail (`release_tail`) is appended; it must stay in range too.
//!
//! Candidates that fail any step are skipped; [`build_throws`] draws release states
//! from a seeded generator until it has enough.

use dammp_shared::trajectory::release_tail;
use dammp_shared::vmp::K_BASIS;
use dammp_shared::{task, Basis, JointTrajectory, JointVector, Robot, SceneConfig, VmpParams, DOF};
use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{ReleaseState, ThrowRequest};
use crate::kinematics::{joint_velocities_for_twist, IkConfig, IkSolver};

/// A ring release state relative to the arm base axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReleaseSpec {
    /// Ring centre x, y relative to the base axis, m.
    pub xy_m: [f64; 2],
    /// Ring centre height above the table top, m.
    pub height_above_table_m: f64,
    /// Spin about the vertical, rad/s.
    pub spin_rad_per_s: f64,
}

/// A built throw and the release it was built for.
#[derive(Debug, Clone, PartialEq)]
pub struct BuiltThrow {
    pub request: ThrowRequest,
    pub planned_release: ReleaseState,
    pub spec: ReleaseSpec,
}

/// Builds the throw of one release state, or None if it is infeasible.
pub fn build_throw(
    robot: &Robot,
    scene: &SceneConfig,
    spec: &ReleaseSpec,
    target: [f64; 2],
    ik_seed: u64,
) -> Option<BuiltThrow> {
    let base = scene.robot.base_xyz_m;
    let p = Vector3::new(
        base[0] + spec.xy_m[0],
        base[1] + spec.xy_m[1],
        scene.table.height_m + spec.height_above_table_m,
    );
    let to_target = Vector3::new(target[0] - p.x, target[1] - p.y, 0.0);
    let d_xy = to_target.norm();
    let x_r = to_target / d_xy;
    let speed = task::release_speed(d_xy, p.z, scene.peg.height_m, scene.world.gravity_m_per_s2);
    let v = x_r * speed;
    let w = Vector3::new(0.0, 0.0, spec.spin_rad_per_s);
    let z_r = Vector3::z();
    let y_r = z_r.cross(&x_r);
    let rot = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x_r, y_r, z_r]));
    let world_from_ring = Isometry3::from_parts(
        Translation3::from(p),
        UnitQuaternion::from_rotation_matrix(&rot),
    );
    let world_from_tcp = world_from_ring * task::tcp_from_ring(scene.ring.grasp_offset_m).inverse();
    let solver = IkSolver::new(robot, IkConfig::default());
    let mut rng = ChaCha8Rng::seed_from_u64(ik_seed);
    let q = solver.solve(&world_from_tcp, None, &mut rng).ok()?.q;
    let v_tcp = v + w.cross(&(world_from_tcp.translation.vector - p));
    let qd = joint_velocities_for_twist(robot, &q, &v_tcp, &w).ok()?;
    let vmax = robot.velocity_limits();
    if (0..DOF).any(|j| qd[j].abs() > vmax[j]) {
        return None;
    }
    let trajectory = wind_up_and_tail(robot, scene, &q, &qd)?;
    let release_step = trajectory.1;
    Some(BuiltThrow {
        request: ThrowRequest {
            trajectory: trajectory.0,
            release_step,
            target,
        },
        planned_release: ReleaseState {
            position_m: [p.x, p.y, p.z],
            velocity_m_per_s: [v.x, v.y, v.z],
            angular_velocity_rad_per_s: [w.x, w.y, w.z],
            time_s: release_step as f64 / scene.control.rate_hz,
        },
        spec: *spec,
    })
}

/// The zero-weight VMP from rest to (q, q̇) with the smallest feasible L, plus the
/// tail. Returns the whole trajectory and L.
fn wind_up_and_tail(
    robot: &Robot,
    scene: &SceneConfig,
    q: &JointVector,
    qd: &JointVector,
) -> Option<(JointTrajectory, usize)> {
    let rate = scene.control.rate_hz;
    let acc = scene.robot.acceleration_limits;
    let tail = release_tail(q, qd, &acc, scene.control.settle_s, rate);
    if !tail.q.iter().all(|p| robot.within_limits(p, 0.0)) {
        return None;
    }
    for steps in 100..=400 {
        let params = VmpParams {
            weights: vec![[0.0; DOF]; K_BASIS],
            q_release: *q,
            qd_release: *qd,
            steps: steps as f64,
        };
        let mut traj = params.evaluate(&Basis::default(), rate);
        if !traj.q.iter().all(|p| robot.within_limits(p, 0.0)) {
            continue;
        }
        let ok = (1..traj.len()).all(|k| {
            (0..DOF).all(|j| ((traj.qd[k][j] - traj.qd[k - 1][j]) * rate).abs() <= acc[j])
        });
        if ok {
            traj.q.extend_from_slice(&tail.q);
            traj.qd.extend_from_slice(&tail.qd);
            return Some((traj, steps));
        }
    }
    None
}

/// `n` feasible throws to the target at distance `r_m` on the x axis, release states
/// drawn uniformly from the feasible box with a generator seeded by `seed`.
pub fn build_throws(
    robot: &Robot,
    scene: &SceneConfig,
    r_m: f64,
    n: usize,
    seed: u64,
) -> Vec<BuiltThrow> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let pi = std::f64::consts::PI;
    let mut throws = Vec::with_capacity(n);
    for attempt in 0..n * 200 {
        if throws.len() == n {
            break;
        }
        let spec = ReleaseSpec {
            xy_m: [rng.random_range(0.15..0.45), rng.random_range(-0.80..-0.55)],
            height_above_table_m: rng.random_range(0.15..0.45),
            spin_rad_per_s: rng.random_range(1.5 * pi..3.0 * pi),
        };
        if let Some(t) = build_throw(robot, scene, &spec, [r_m, 0.0], seed ^ attempt as u64) {
            throws.push(t);
        }
    }
    throws
}

/// Bias and spread of landing errors (landing - target, world x, y): the length of the
/// mean error and the root-mean-square distance of the errors from their mean, m.
pub fn bias_and_spread(errors: &[[f64; 2]]) -> (f64, f64) {
    let n = errors.len().max(1) as f64;
    let mean = [
        errors.iter().map(|e| e[0]).sum::<f64>() / n,
        errors.iter().map(|e| e[1]).sum::<f64>() / n,
    ];
    let var = errors
        .iter()
        .map(|e| (e[0] - mean[0]).powi(2) + (e[1] - mean[1]).powi(2))
        .sum::<f64>()
        / n;
    (mean[0].hypot(mean[1]), var.sqrt())
}
