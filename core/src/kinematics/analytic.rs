//! Analytic inverse-kinematics branches of an arm whose first two axes intersect and
//! whose last three axes (nearly) meet in a spherical wrist, as the A1's do (joints 4-6
//! meet at `arm_seg5`'s origin within 0.23 mm).
//!
//! # Scheme
//! Product of exponentials: with the joint axes (omega_i through r_i) and the tool pose
//! M at q = 0, FK(q) = e^(xi_1 q_1) ... e^(xi_6 q_6) M. For a target T let g = T M^-1
//! and p_w the wrist centre at q = 0; the wrist joints fix p_w, so
//! e^(xi_1 q_1) e^(xi_2 q_2) e^(xi_3 q_3) p_w = g p_w. The Paden-Kahan subproblems
//! split this:
//! 1. q3 (subproblem 3, up to 2): axis 2 meets axis 1 at r_12, and neither rotation
//!    changes the distance to r_12, so |e^(xi_3 q_3) p_w - r_12| = |g p_w - r_12|;
//! 2. q1, q2 (subproblem 2, up to 2 each): two rotations about axes meeting at r_12;
//! 3. q4, q5 (subproblem 2 about the wrist centre) on a point of axis 6, then q6
//!    (subproblem 1) on a point off axis 6.
//!
//! This gives up to 8 branches. The small offsets of the real arm make them
//! approximate (sub-millimetre), so each branch is polished by damped least squares
//! ([`IkSolver`]) before use.

use dammp_shared::{JointVector, Robot, DOF};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rand::Rng;

use super::{IkConfig, IkSolution, IkSolver};

/// Errors when the arm does not have the structure the analytic solution needs.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum AnalyticIkError {
    #[error("axes of joints {a} and {b} do not intersect (closest distance {distance_m:.2e} m)")]
    AxesDoNotMeet { a: usize, b: usize, distance_m: f64 },
}

/// Largest gap between axes treated as intersecting, metres (the A1's wrist: 0.23 mm).
const MAX_AXIS_GAP_M: f64 = 1e-3;

/// Relative slack within which a subproblem without an exact solution still returns
/// its closest (boundary) solution as a seed.
const SEED_SLACK: f64 = 1e-2;

/// Joint-limit slack for seeds, radians: a seed just outside a limit is clamped onto
/// it and left to the polish.
const LIMIT_SLACK_RAD: f64 = 1e-2;

/// The branches' geometry for one robot.
#[derive(Debug, Clone)]
pub struct AnalyticIk {
    omega: [Vector3<f64>; DOF],
    r: [Point3<f64>; DOF],
    /// Intersection of axes 1 and 2.
    r12: Point3<f64>,
    /// Wrist centre at q = 0.
    p_w: Point3<f64>,
    tcp_zero_inv: Isometry3<f64>,
    lower: JointVector,
    upper: JointVector,
}

/// Closest points of two lines (point, direction): returns the midpoint and the gap.
fn line_meeting(
    p1: &Point3<f64>,
    d1: &Vector3<f64>,
    p2: &Point3<f64>,
    d2: &Vector3<f64>,
) -> (Point3<f64>, f64) {
    let w = p1 - p2;
    let (b, d, e) = (d1.dot(d2), d1.dot(&w), d2.dot(&w));
    let denom = 1.0 - b * b;
    let (s, t) = if denom.abs() < 1e-12 {
        (0.0, e)
    } else {
        ((b * e - d) / denom, (e - b * d) / denom)
    };
    let (c1, c2) = (p1 + d1 * s, p2 + d2 * t);
    (nalgebra::center(&c1, &c2), (c1 - c2).norm())
}

/// Subproblem 1: the angle about unit axis `w` that turns `u` onto `v` (both taken
/// perpendicular to `w`).
fn sp1(w: &Vector3<f64>, u: &Vector3<f64>, v: &Vector3<f64>) -> f64 {
    let up = u - w * w.dot(u);
    let vp = v - w * w.dot(v);
    w.dot(&up.cross(&vp)).atan2(up.dot(&vp))
}

/// Subproblem 2: angles (t1, t2) with rot(w1, t1) rot(w2, t2) u = v, axes through the
/// common origin of `u` and `v`.
fn sp2(
    w1: &Vector3<f64>,
    w2: &Vector3<f64>,
    u: &Vector3<f64>,
    v: &Vector3<f64>,
) -> Vec<(f64, f64)> {
    let c = w1.dot(w2);
    let denom = c * c - 1.0;
    if denom.abs() < 1e-12 {
        return Vec::new();
    }
    let alpha = (c * w2.dot(u) - w1.dot(v)) / denom;
    let beta = (c * w1.dot(v) - w2.dot(u)) / denom;
    let n = w1.cross(w2);
    let g2 = (u.norm_squared() - alpha * alpha - beta * beta - 2.0 * alpha * beta * c)
        / n.norm_squared();
    if g2 < -SEED_SLACK * u.norm_squared() {
        return Vec::new();
    }
    let g = g2.max(0.0).sqrt();
    let signs: &[f64] = if g > 1e-12 { &[1.0, -1.0] } else { &[1.0] };
    signs
        .iter()
        .map(|s| {
            let z = w1 * alpha + w2 * beta + n * (s * g);
            (sp1(w1, &z, v), sp1(w2, u, &z))
        })
        .collect()
}

/// Subproblem 3: angles t with |rot(w, t) u - v| = delta (u, v from a point on the
/// axis).
fn sp3(w: &Vector3<f64>, u: &Vector3<f64>, v: &Vector3<f64>, delta: f64) -> Vec<f64> {
    let up = u - w * w.dot(u);
    let vp = v - w * w.dot(v);
    let along = w.dot(&(u - v));
    let dp2 = delta * delta - along * along;
    let (nu, nv) = (up.norm(), vp.norm());
    if dp2 < 0.0 || nu < 1e-12 || nv < 1e-12 {
        return Vec::new();
    }
    let cos = (nu * nu + nv * nv - dp2) / (2.0 * nu * nv);
    // The branches are seeds for a polish: near full extension or folding, where the
    // idealised geometry just misses, the boundary solution is still a good seed.
    if cos.abs() > 1.0 + SEED_SLACK {
        return Vec::new();
    }
    let theta0 = sp1(w, &up, &vp);
    let d = cos.clamp(-1.0, 1.0).acos();
    if d < 1e-12 {
        vec![theta0]
    } else {
        vec![theta0 + d, theta0 - d]
    }
}

fn wrap(a: f64) -> f64 {
    (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
}

impl AnalyticIk {
    pub fn new(robot: &Robot) -> Result<Self, AnalyticIkError> {
        let links = robot.fk_links(&[0.0; DOF], &[]);
        let mut omega = [Vector3::zeros(); DOF];
        let mut r = [Point3::origin(); DOF];
        for i in 0..DOF {
            let j = robot.arm_joint(i);
            let pose = links[j.child_link];
            omega[i] = pose.rotation * j.axis.into_inner();
            r[i] = Point3::from(pose.translation.vector);
        }
        let meet = |a: usize, b: usize| {
            let (p, gap) = line_meeting(&r[a], &omega[a], &r[b], &omega[b]);
            if gap > MAX_AXIS_GAP_M {
                Err(AnalyticIkError::AxesDoNotMeet {
                    a: a + 1,
                    b: b + 1,
                    distance_m: gap,
                })
            } else {
                Ok(p)
            }
        };
        let r12 = meet(0, 1)?;
        meet(3, 4)?;
        meet(4, 5)?;
        let (lower, upper) = robot.position_limits();
        Ok(Self {
            omega,
            r,
            r12,
            p_w: r[4],
            tcp_zero_inv: robot.fk_tcp(&[0.0; DOF]).inverse(),
            lower,
            upper,
        })
    }

    /// The rigid motion of joint `i` turned by `angle`.
    fn twist(&self, i: usize, angle: f64) -> Isometry3<f64> {
        let r = self.r[i].coords;
        let rot = UnitQuaternion::from_scaled_axis(self.omega[i] * angle);
        Translation3::from(r) * rot * Translation3::from(-r)
    }

    /// Fits an angle into joint `i`'s range by adding whole turns, if possible.
    fn in_range(&self, i: usize, a: f64) -> Option<f64> {
        let a = wrap(a);
        [a, a - std::f64::consts::TAU, a + std::f64::consts::TAU]
            .into_iter()
            .find(|v| {
                *v >= self.lower[i] - LIMIT_SLACK_RAD && *v <= self.upper[i] + LIMIT_SLACK_RAD
            })
            .map(|v| v.clamp(self.lower[i], self.upper[i]))
    }

    /// Approximate configurations (up to 8 branches, within the joint limits) that
    /// place the TCP at `target`.
    pub fn branches(&self, target: &Isometry3<f64>) -> Vec<JointVector> {
        let g = target * self.tcp_zero_inv;
        let w_target = g * self.p_w;
        let delta = (w_target - self.r12).norm();
        let mut out = Vec::new();
        for q3 in sp3(
            &self.omega[2],
            &(self.p_w - self.r[2]),
            &(self.r12 - self.r[2]),
            delta,
        ) {
            let p = self.twist(2, q3) * self.p_w;
            for (q1, q2) in sp2(
                &self.omega[0],
                &self.omega[1],
                &(p - self.r12),
                &(w_target - self.r12),
            ) {
                let arm = self.twist(0, q1) * self.twist(1, q2) * self.twist(2, q3);
                let wrist = arm.inverse() * g;
                for (q4, q5, q6) in self.wrist(&wrist) {
                    let q = [q1, q2, q3, q4, q5, q6];
                    let fitted: Option<Vec<f64>> =
                        (0..DOF).map(|i| self.in_range(i, q[i])).collect();
                    if let Some(f) = fitted {
                        out.push(std::array::from_fn(|i| f[i]));
                    }
                }
            }
        }
        out
    }

    /// Wrist angles with e^(xi_4 q4) e^(xi_5 q5) e^(xi_6 q6) = `wrist`.
    fn wrist(&self, wrist: &Isometry3<f64>) -> Vec<(f64, f64, f64)> {
        let p6 = self.p_w + self.omega[5] * 0.1;
        let u = p6 - self.p_w;
        let v = wrist * p6 - self.p_w;
        let mut out = Vec::new();
        for (q4, q5) in sp2(&self.omega[3], &self.omega[4], &u, &v) {
            let rest = (self.twist(3, q4) * self.twist(4, q5)).inverse() * wrist;
            let p = self.p_w + self.omega[4] * 0.1;
            let q6 = sp1(&self.omega[5], &(p - self.r[5]), &(rest * p - self.r[5]));
            out.push((q4, q5, q6));
        }
        out
    }

    /// Every distinct exact solution: each branch polished by `polish` (best built
    /// with [`polish_config`], so that no random restarts run), duplicates (within
    /// 1e-6 rad) removed.
    pub fn solve_all(
        &self,
        target: &Isometry3<f64>,
        polish: &IkSolver,
        rng: &mut impl Rng,
    ) -> Vec<IkSolution> {
        let mut out: Vec<IkSolution> = Vec::new();
        for seed in self.branches(target) {
            let Ok(sol) = polish.solve(target, Some(&seed), rng) else {
                continue;
            };
            let dup = out
                .iter()
                .any(|s| (0..DOF).all(|i| (s.q[i] - sol.q[i]).abs() < 1e-6));
            if !dup {
                out.push(sol);
            }
        }
        out
    }
}

/// Polishing configuration: a short damped least-squares descent from a good guess.
pub fn polish_config() -> IkConfig {
    IkConfig {
        max_iterations: 30,
        restarts: 0,
        ..IkConfig::default()
    }
}

#[cfg(test)]
mod tests {
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    use super::*;
    use crate::config::Setup;
    use crate::kinematics::pose_error;

    #[test]
    fn subproblems_invert_their_rotations() {
        let w1 = Vector3::new(0.0, 0.0, 1.0);
        let w2 = Vector3::new(0.0, 1.0, 0.0);
        let u = Vector3::new(0.3, -0.2, 0.5);
        let rot = |w: &Vector3<f64>, t: f64| UnitQuaternion::from_scaled_axis(w * t);
        assert!((sp1(&w1, &u, &(rot(&w1, 0.7) * u)) - 0.7).abs() < 1e-12);
        let v = rot(&w1, -1.1) * (rot(&w2, 0.4) * u);
        let sols = sp2(&w1, &w2, &u, &v);
        assert_eq!(sols.len(), 2);
        for (t1, t2) in sols {
            assert!((rot(&w1, t1) * (rot(&w2, t2) * u) - v).norm() < 1e-12);
        }
        // |rot(w1, t) u - v| = 0.4 for a v off the axis.
        let v = Vector3::new(0.1, 0.4, 0.2);
        for t in sp3(&w1, &u, &v, 0.4) {
            assert!(((rot(&w1, t) * u - v).norm() - 0.4).abs() < 1e-12);
        }
    }

    fn unit(v: [f64; 3]) -> Vector3<f64> {
        Vector3::from(v).normalize()
    }

    proptest::proptest! {
        #![proptest_config(proptest::test_runner::Config::with_cases(200))]

        /// Subproblem 2 on u = rot(w2, t2)^-1 rot(w1, t1)^-1 v built from known angles:
        /// every returned pair maps u onto v, and one of them is (t1, t2) itself.
        #[test]
        fn subproblem_2_recovers_the_generating_angles(
            a in proptest::array::uniform3(-1.0f64..1.0),
            b in proptest::array::uniform3(-1.0f64..1.0),
            u in proptest::array::uniform3(-1.0f64..1.0),
            t1 in -3.0f64..3.0,
            t2 in -3.0f64..3.0,
        ) {
            let (w1, w2, u) = (unit(a), unit(b), Vector3::from(u));
            proptest::prop_assume!(w1.cross(&w2).norm() > 0.2 && u.norm() > 0.1);
            let rot = |w: &Vector3<f64>, t: f64| UnitQuaternion::from_scaled_axis(w * t);
            let v = rot(&w1, t1) * (rot(&w2, t2) * u);
            let sols = sp2(&w1, &w2, &u, &v);
            proptest::prop_assert!(!sols.is_empty());
            for &(s1, s2) in &sols {
                proptest::prop_assert!((rot(&w1, s1) * (rot(&w2, s2) * u) - v).norm() < 1e-9);
            }
            let hit = sols.iter().any(|&(s1, s2)| wrap(s1 - t1).abs() < 1e-6 && wrap(s2 - t2).abs() < 1e-6);
            // Generic u off both axes: the pair is unique up to the second branch.
            proptest::prop_assert!(hit || (w2.cross(&u).norm() < 1e-3));
        }

        /// Subproblem 3 returns the angle that produced the distance.
        #[test]
        fn subproblem_3_recovers_the_generating_angle(
            a in proptest::array::uniform3(-1.0f64..1.0),
            u in proptest::array::uniform3(-1.0f64..1.0),
            v in proptest::array::uniform3(-1.0f64..1.0),
            t in -3.0f64..3.0,
        ) {
            let (w, u, v) = (unit(a), Vector3::from(u), Vector3::from(v));
            proptest::prop_assume!(w.cross(&u).norm() > 0.1 && w.cross(&v).norm() > 0.1);
            let rotated = UnitQuaternion::from_scaled_axis(w * t) * u;
            let delta = (rotated - v).norm();
            let sols = sp3(&w, &u, &v, delta);
            proptest::prop_assert!(sols.iter().any(|s| wrap(s - t).abs() < 1e-5), "{sols:?} vs {t}");
        }
    }

    #[test]
    fn branches_recover_random_reachable_poses() {
        let setup = Setup::load_default().unwrap();
        let robot = &setup.robot;
        let ik = AnalyticIk::new(robot).unwrap();
        let polish = IkSolver::new(robot, polish_config());
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let (lo, hi) = robot.position_limits();
        let (mut found, mut branches, mut original, n) = (0, 0, 0, 200);
        for _ in 0..n {
            let q: JointVector = std::array::from_fn(|i| rng.random_range(lo[i]..hi[i]));
            let target = robot.fk_tcp(&q);
            // Raw branches are seeds within a few centimetres of the pose.
            for b in ik.branches(&target) {
                let (dp, dr) = pose_error(&target, &robot.fk_tcp(&b));
                assert!(dp < 5e-2 && dr < 5e-2, "{dp} {dr}");
            }
            let sols = ik.solve_all(&target, &polish, &mut rng);
            branches += sols.len();
            if !sols.is_empty() {
                found += 1;
            }
            // The configuration that produced the pose is one of the branches.
            if sols
                .iter()
                .any(|s| (0..DOF).all(|i| (s.q[i] - q[i]).abs() < 1e-5))
            {
                original += 1;
            }
            for s in &sols {
                let (dp, dr) = pose_error(&target, &robot.fk_tcp(&s.q));
                assert!(dp < 1e-8 && dr < 1e-8);
                assert!(robot.within_limits(&s.q, 0.0));
            }
        }
        println!(
            "analytic IK: {found} of {n} random poses solved, {branches} solutions, \
             the generating configuration among them {original} times"
        );
        assert!(found as f64 >= 0.95 * n as f64, "{found}");
        assert!(original as f64 >= 0.95 * n as f64, "{original}");
    }
}
