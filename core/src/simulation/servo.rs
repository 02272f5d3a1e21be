//! The joint drives of a physical arm, as the `reality` backend models them: what the
//! links actually do when the controller is sent a planned joint trajectory.
//!
//! Per joint, in the order the signal goes:
//! - a **transport delay**: the command reaches the drive `delay_s` late (bus and
//!   controller cycle);
//! - a **PD position servo** on the motor's encoder with velocity feed-forward, tuned
//!   to a bandwidth and damping ratio for the joint's whole inertia, without
//!   acceleration or friction feed-forward (so it lags by `J q̈ / k_p` while the joint
//!   accelerates);
//! - **torque saturation** at the joint's URDF effort limit;
//! - **friction** on the motor side: Coulomb with a Stribeck peak at low speed and a
//!   viscous term, `τ_f = sgn(ω) (τ_c + (τ_s - τ_c) exp(-(ω/ω_s)²)) + b ω`, the sign
//!   smoothed over `smoothing_rad_per_s`;
//! - a **compliant gear with backlash** between the motor (its rotor's reflected
//!   inertia) and the link (the links' inertia outboard of the joint): a spring and a
//!   damper across a dead zone of the backlash's width. The link therefore trails the
//!   motor while it accelerates and rings at the gear's resonance after every change
//!   of acceleration, so where the link is at the release depends on the whole recent
//!   history of the motion, not only on its state at that instant.
//!
//! The result is the link trajectory the encoders on the links would read; the rapier
//! arm is then driven along it with the nominal (stiff) motors. Everything here is a
//! deterministic function of the commanded motion.

use dammp_shared::{JointTrajectory, JointVector, DOF};
use serde::Deserialize;

/// One joint's drive.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct JointDrive {
    /// Time constant of the drive's first-order command filter (the smoothing a
    /// servo drive applies to its position command), s; 0: none.
    pub command_filter_s: f64,
    /// Reflected inertia of the rotor (rotor inertia times the gear ratio squared),
    /// kg m².
    pub motor_inertia_kg_m2: f64,
    /// Inertia of the links outboard of the joint about its axis, kg m².
    pub link_inertia_kg_m2: f64,
    /// Closed-loop bandwidth of the position servo, Hz.
    pub bandwidth_hz: f64,
    /// Damping ratio of the position servo.
    pub damping_ratio: f64,
    /// Coulomb friction, N m.
    pub coulomb_n_m: f64,
    /// Break-away (static) friction, N m (>= Coulomb).
    pub stribeck_peak_n_m: f64,
    /// Speed at which friction falls from the break-away to the Coulomb level, rad/s.
    pub stribeck_speed_rad_per_s: f64,
    /// Viscous friction, N m s/rad.
    pub viscous_n_m_s: f64,
    /// Gear stiffness, N m/rad.
    pub gear_stiffness_n_m_per_rad: f64,
    /// Gear damping, N m s/rad.
    pub gear_damping_n_m_s: f64,
    /// Total backlash, rad.
    pub backlash_rad: f64,
}

impl JointDrive {
    pub fn is_valid(&self) -> bool {
        let pos = |v: f64| v.is_finite() && v > 0.0;
        let nonneg = |v: f64| v.is_finite() && v >= 0.0;
        nonneg(self.command_filter_s)
            && pos(self.motor_inertia_kg_m2)
            && pos(self.link_inertia_kg_m2)
            && pos(self.bandwidth_hz)
            && pos(self.damping_ratio)
            && nonneg(self.coulomb_n_m)
            && nonneg(self.stribeck_peak_n_m)
            && self.stribeck_peak_n_m >= self.coulomb_n_m
            && pos(self.stribeck_speed_rad_per_s)
            && nonneg(self.viscous_n_m_s)
            && pos(self.gear_stiffness_n_m_per_rad)
            && nonneg(self.gear_damping_n_m_s)
            && nonneg(self.backlash_rad)
    }

    fn inertia(&self) -> f64 {
        self.motor_inertia_kg_m2 + self.link_inertia_kg_m2
    }

    fn gains(&self) -> (f64, f64) {
        let w = std::f64::consts::TAU * self.bandwidth_hz;
        (
            self.inertia() * w * w,
            2.0 * self.damping_ratio * self.inertia() * w,
        )
    }

    /// Friction torque at motor speed `w`, with the sign smoothed over `eps`.
    pub fn friction(&self, w: f64, eps: f64) -> f64 {
        let level = self.coulomb_n_m
            + (self.stribeck_peak_n_m - self.coulomb_n_m)
                * (-(w / self.stribeck_speed_rad_per_s).powi(2)).exp();
        (w / eps).tanh() * level + self.viscous_n_m_s * w
    }

    /// The gear's torque at a twist `x` (motor minus link) and twist rate `xd`: the
    /// spring acts beyond half the backlash on either side (a smooth dead zone).
    fn gear_torque(&self, x: f64, xd: f64) -> f64 {
        let h = 0.5 * self.backlash_rad;
        let engaged = if h > 0.0 { x - h * (x / h).tanh() } else { x };
        self.gear_stiffness_n_m_per_rad * engaged + self.gear_damping_n_m_s * xd
    }
}

/// The six drives and the shared signal path.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ServoModel {
    /// Transport delay of the joint commands, s.
    pub delay_s: f64,
    /// Integration substeps per control step.
    pub substeps: usize,
    /// Speed over which the friction's sign is smoothed, rad/s.
    pub smoothing_rad_per_s: f64,
    pub joints: [JointDrive; DOF],
}

/// One joint's state: the filtered command, motor angle and speed, link angle and
/// speed.
#[derive(Debug, Clone, Copy, Default)]
struct JointState {
    command: f64,
    theta: f64,
    omega: f64,
    q: f64,
    qd: f64,
}

impl ServoModel {
    pub fn is_valid(&self) -> bool {
        self.delay_s.is_finite()
            && self.delay_s >= 0.0
            && (1..=1000).contains(&self.substeps)
            && self.smoothing_rad_per_s.is_finite()
            && self.smoothing_rad_per_s > 0.0
            && self.joints.iter().all(JointDrive::is_valid)
    }

    /// The link trajectory the drives produce for `command` (sampled at its rate),
    /// `extra` samples longer; after its last sample the command holds its final pose.
    /// The arm starts at rest on the command's first sample; `offset_steps` (a
    /// fraction of a step, >= 0) delays the command on top of the transport delay, so
    /// that an event at a fractional time (the gripper opening) can fall on a sample.
    pub fn track(
        &self,
        command: &JointTrajectory,
        effort: &JointVector,
        extra: usize,
        offset_steps: f64,
    ) -> JointTrajectory {
        let n = command.len();
        let rate = command.rate_hz;
        let dt = 1.0 / (rate * self.substeps as f64);
        let delay_steps = self.delay_s * rate + offset_steps.max(0.0);
        let mut out = JointTrajectory::with_capacity(rate, n + extra);
        let mut state: [JointState; DOF] = std::array::from_fn(|j| JointState {
            command: command.q[0][j],
            theta: command.q[0][j],
            q: command.q[0][j],
            ..JointState::default()
        });
        out.push(command.q[0], [0.0; DOF]);
        for k in 0..n + extra - 1 {
            for s in 0..self.substeps {
                let t = k as f64 + s as f64 / self.substeps as f64 - delay_steps;
                for j in 0..DOF {
                    let d = &self.joints[j];
                    let x = &mut state[j];
                    let (q_in, qd_in) = sample(command, j, t);
                    // The filter's output and its rate (exact first-order step).
                    let (q_ref, qd_ref) = if d.command_filter_s > 0.0 {
                        let before = x.command;
                        x.command += (q_in - x.command) * (1.0 - (-dt / d.command_filter_s).exp());
                        (x.command, (x.command - before) / dt)
                    } else {
                        (q_in, qd_in)
                    };
                    let (kp, kd) = d.gains();
                    let cmd = kp * (q_ref - x.theta) + kd * (qd_ref - x.omega);
                    let tau = cmd.clamp(-effort[j], effort[j]);
                    let gear = d.gear_torque(x.theta - x.q, x.omega - x.qd);
                    let motor_acc = (tau - d.friction(x.omega, self.smoothing_rad_per_s) - gear)
                        / d.motor_inertia_kg_m2;
                    let link_acc = gear / d.link_inertia_kg_m2;
                    // Semi-implicit Euler: speeds first, then angles.
                    x.omega += dt * motor_acc;
                    x.qd += dt * link_acc;
                    x.theta += dt * x.omega;
                    x.q += dt * x.qd;
                }
            }
            out.push(
                std::array::from_fn(|j| state[j].q),
                std::array::from_fn(|j| state[j].qd),
            );
        }
        out
    }
}

/// Joint `j`'s command at fractional step `t`: linear between samples, the first
/// sample before the start, the last one (at rest) after the end.
fn sample(command: &JointTrajectory, j: usize, t: f64) -> (f64, f64) {
    let n = command.len();
    if t <= 0.0 {
        return (command.q[0][j], 0.0);
    }
    if t >= (n - 1) as f64 {
        return (command.q[n - 1][j], 0.0);
    }
    let i = t.floor() as usize;
    let f = t - i as f64;
    (
        command.q[i][j] * (1.0 - f) + command.q[i + 1][j] * f,
        command.qd[i][j] * (1.0 - f) + command.qd[i + 1][j] * f,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A stiff, well-damped gear without backlash or friction.
    fn drive() -> JointDrive {
        JointDrive {
            command_filter_s: 0.0,
            motor_inertia_kg_m2: 0.05,
            link_inertia_kg_m2: 0.15,
            bandwidth_hz: 10.0,
            damping_ratio: 0.8,
            coulomb_n_m: 0.0,
            stribeck_peak_n_m: 0.0,
            stribeck_speed_rad_per_s: 0.1,
            viscous_n_m_s: 0.0,
            gear_stiffness_n_m_per_rad: 2000.0,
            gear_damping_n_m_s: 10.0,
            backlash_rad: 0.0,
        }
    }

    fn model(d: JointDrive, delay_s: f64) -> ServoModel {
        ServoModel {
            delay_s,
            substeps: 10,
            smoothing_rad_per_s: 0.01,
            joints: [d; DOF],
        }
    }

    /// Constant acceleration `a` from rest for `n` samples at 240 Hz.
    fn ramp(a: f64, n: usize) -> JointTrajectory {
        let mut t = JointTrajectory::with_capacity(240.0, n);
        for k in 0..n {
            let s = k as f64 / 240.0;
            t.push([0.5 * a * s * s; DOF], [a * s; DOF]);
        }
        t
    }

    /// Constant speed `v` from the start for `n` samples at 240 Hz.
    fn cruise(v: f64, n: usize) -> JointTrajectory {
        let mut t = JointTrajectory::with_capacity(240.0, n);
        for k in 0..n {
            t.push([v * k as f64 / 240.0; DOF], [v; DOF]);
        }
        t
    }

    fn lag_at_end(d: JointDrive, a: f64, n: usize) -> f64 {
        let out = model(d, 0.0).track(&ramp(a, n), &[1e6; DOF], 0, 0.0);
        let s = (n - 1) as f64 / 240.0;
        0.5 * a * s * s - out.q[n - 1][0]
    }

    #[test]
    fn a_still_command_is_held_exactly() {
        let mut c = JointTrajectory::with_capacity(240.0, 50);
        for _ in 0..50 {
            c.push([0.3; DOF], [0.0; DOF]);
        }
        let mut d = drive();
        d.backlash_rad = 0.004;
        d.coulomb_n_m = 0.5;
        d.stribeck_peak_n_m = 0.8;
        let out = model(d, 0.01).track(&c, &[40.0; DOF], 10, 0.0);
        assert_eq!(out.len(), 60);
        assert!(out.q.iter().flatten().all(|&v| (v - 0.3).abs() < 1e-12));
        assert!(out.qd.iter().flatten().all(|&v| v.abs() < 1e-12));
    }

    #[test]
    fn under_constant_acceleration_the_link_lags_by_the_servo_lag_plus_the_gear_twist() {
        // Servo: J a / kp on the motor; gear: J_link a / k on the link.
        let (a, n) = (4.0, 720);
        let d = drive();
        let (kp, _) = d.gains();
        let expected = d.inertia() * a / kp + d.link_inertia_kg_m2 * a / 2000.0;
        let lag = lag_at_end(d, a, n);
        // (within 3 %: the semi-implicit integration and the servo's residual transient)
        assert!(
            (lag - expected).abs() < 0.03 * expected,
            "lag {lag}, expected {expected}"
        );
        // Backlash adds half its width once the gear carries a torque well past it
        // (the dead zone's edges are smooth).
        let mut loose = d;
        loose.backlash_rad = 0.004;
        let extra = lag_at_end(loose, 60.0, n) - lag_at_end(d, 60.0, n);
        assert!((extra - 0.002).abs() < 1e-4, "backlash adds {extra}");
    }

    #[test]
    fn a_transport_delay_shifts_the_motion_in_time() {
        let (a, n) = (4.0, 480);
        let d = drive();
        let fast = model(d, 0.0).track(&ramp(a, n), &[1e6; DOF], 0, 0.0);
        let late = model(d, 12.0 / 240.0).track(&ramp(a, n), &[1e6; DOF], 0, 0.0);
        for k in 100..n {
            assert!((late.q[k][0] - fast.q[k - 12][0]).abs() < 1e-9);
        }
        // A fractional offset lands between the whole-step ones.
        let half = model(d, 0.0).track(&ramp(a, n), &[1e6; DOF], 0, 0.5);
        let one = model(d, 0.0).track(&ramp(a, n), &[1e6; DOF], 0, 1.0);
        for k in 100..n {
            let (lo, hi) = (one.q[k][0].min(fast.q[k][0]), one.q[k][0].max(fast.q[k][0]));
            assert!(lo < half.q[k][0] && half.q[k][0] < hi);
        }
    }

    #[test]
    fn a_command_filter_lags_a_ramp_by_its_time_constant() {
        // A first-order filter follows a ramp v t at a distance v T.
        let mut d = drive();
        d.command_filter_s = 0.03;
        let v = 1.0;
        let c = cruise(v, 720);
        let plain = model(drive(), 0.0).track(&c, &[1e6; DOF], 0, 0.0);
        let filtered = model(d, 0.0).track(&c, &[1e6; DOF], 0, 0.0);
        let extra = plain.q[719][0] - filtered.q[719][0];
        assert!((extra - v * 0.03).abs() < 1e-3, "filter lag {extra}");
    }

    #[test]
    fn friction_adds_a_steady_lag_of_friction_over_kp() {
        let mut d = drive();
        d.coulomb_n_m = 0.5;
        d.stribeck_peak_n_m = 0.8;
        d.viscous_n_m_s = 0.1;
        let v = 1.0;
        let c = cruise(v, 720);
        let out = model(d, 0.0).track(&c, &[1e6; DOF], 0, 0.0);
        let (kp, _) = d.gains();
        let lag = c.q[719][0] - out.q[719][0];
        let expected = d.friction(v, 0.01) / kp;
        assert!(
            (lag - expected).abs() < 0.02 * expected,
            "{lag} vs {expected}"
        );
        assert!((expected - (0.5 + 0.1) / kp).abs() < 1e-4);
        assert!((out.qd[719][0] - v).abs() < 1e-3);
    }

    #[test]
    fn torque_saturation_caps_the_acceleration() {
        let d = drive();
        let limit = 0.4; // N m: at most 2 rad/s² for 0.2 kg m²
        let out = model(d, 0.0).track(&ramp(20.0, 240), &[limit; DOF], 0, 0.0);
        let s = 1.0 - 1.0 / 240.0;
        let bound = 0.5 * (limit / d.inertia()) * s * s;
        // Semi-implicit Euler at 2400 Hz overshoots a parabola by a dt t / 2 at most.
        assert!(out.q[239][0] <= bound + 1e-3, "{} > {bound}", out.q[239][0]);
        assert!(out.q[239][0] > 0.9 * bound);
    }

    #[test]
    fn a_soft_gear_rings_at_its_resonance_after_the_acceleration_stops() {
        // Accelerate, then hold the speed: the link overshoots and oscillates about the
        // commanded ramp at about sqrt(k / J_link) (the servo holds the motor side).
        let mut d = drive();
        d.gear_stiffness_n_m_per_rad = 200.0;
        d.gear_damping_n_m_s = 0.05;
        let mut c = JointTrajectory::with_capacity(240.0, 480);
        let (a, t1) = (10.0, 0.5);
        for k in 0..480 {
            let s = k as f64 / 240.0;
            let (q, v) = if s < t1 {
                (0.5 * a * s * s, a * s)
            } else {
                (0.5 * a * t1 * t1 + a * t1 * (s - t1), a * t1)
            };
            c.push([q; DOF], [v; DOF]);
        }
        let out = model(d, 0.0).track(&c, &[1e6; DOF], 0, 0.0);
        let err: Vec<f64> = (120..480).map(|k| out.qd[k][0] - c.qd[k][0]).collect();
        let crossings = err.windows(2).filter(|w| w[0] * w[1] < 0.0).count();
        let seconds = 360.0 / 240.0;
        let f = crossings as f64 / (2.0 * seconds);
        let f_gear = (200.0 / d.link_inertia_kg_m2).sqrt() / std::f64::consts::TAU;
        assert!(
            (f - f_gear).abs() < 0.25 * f_gear,
            "rings at {f} Hz, gear {f_gear} Hz"
        );
        let peak = err.iter().fold(0.0f64, |m, e| m.max(e.abs()));
        assert!(peak > 0.05, "speed error peak {peak} rad/s");
    }
}
