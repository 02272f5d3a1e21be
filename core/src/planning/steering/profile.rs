//! A joint's motion as a start state and a short list of constant-acceleration phases.

use super::one_dof::{Phases, Segment};

/// Position (rad), velocity (rad/s) and acceleration (rad/s²) of one joint.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct JointState {
    pub q: f64,
    pub v: f64,
    pub a: f64,
}

/// One joint's piecewise-parabolic motion: from (`q_start`, `v_start`) through
/// `segments()`, ending exactly at (`q_end`, `v_end`) (the steering target; integration
/// of the phases reaches it to rounding).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointProfile {
    pub q_start: f64,
    pub v_start: f64,
    pub q_end: f64,
    pub v_end: f64,
    phases: Phases,
}

impl JointProfile {
    pub(crate) fn new(q_start: f64, v_start: f64, q_end: f64, v_end: f64, phases: Phases) -> Self {
        Self {
            q_start,
            v_start,
            q_end,
            v_end,
            phases,
        }
    }

    /// The constant-acceleration phases in order.
    pub fn segments(&self) -> &[Segment] {
        self.phases.as_slice()
    }

    /// Sum of the phase durations, seconds.
    pub fn duration_s(&self) -> f64 {
        self.segments().iter().map(|s| s.duration_s).sum()
    }

    /// Times (from the start) at which the acceleration switches, ending with the
    /// total duration: the cumulative ends of the phases.
    pub fn switch_times_s(&self) -> Vec<f64> {
        let mut t = 0.0;
        self.segments()
            .iter()
            .map(|s| {
                t += s.duration_s;
                t
            })
            .collect()
    }

    /// State at time `t` (clamped to the profile; at or beyond its end, the exact end
    /// state).
    pub fn state_at(&self, t: f64) -> JointState {
        let (mut q, mut v) = (self.q_start, self.v_start);
        let mut rest = t.max(0.0);
        let segs = self.segments();
        for s in segs {
            if rest < s.duration_s {
                let a = s.acceleration;
                return JointState {
                    q: q + v * rest + 0.5 * a * rest * rest,
                    v: v + a * rest,
                    a,
                };
            }
            q += v * s.duration_s + 0.5 * s.acceleration * s.duration_s * s.duration_s;
            v += s.acceleration * s.duration_s;
            rest -= s.duration_s;
        }
        JointState {
            q: self.q_end,
            v: self.v_end,
            a: segs.last().map_or(0.0, |s| s.acceleration),
        }
    }

    /// The end state obtained by integrating the phases (equals (`q_end`, `v_end`) up
    /// to rounding).
    pub fn integrated_end(&self) -> (f64, f64) {
        self.segments()
            .iter()
            .fold((self.q_start, self.v_start), |(q, v), s| {
                let t = s.duration_s;
                (
                    q + v * t + 0.5 * s.acceleration * t * t,
                    v + s.acceleration * t,
                )
            })
    }

    /// Smallest and largest position reached, exactly (phase ends and the vertex of
    /// each parabola that falls inside its phase).
    pub fn position_range(&self) -> (f64, f64) {
        let (mut lo, mut hi) = (self.q_start, self.q_start);
        let (mut q, mut v) = (self.q_start, self.v_start);
        for s in self.segments() {
            let (t, a) = (s.duration_s, s.acceleration);
            if a != 0.0 {
                let t_vertex = -v / a;
                if t_vertex > 0.0 && t_vertex < t {
                    let qv = q + v * t_vertex + 0.5 * a * t_vertex * t_vertex;
                    lo = lo.min(qv);
                    hi = hi.max(qv);
                }
            }
            q += v * t + 0.5 * a * t * t;
            v += a * t;
            lo = lo.min(q);
            hi = hi.max(q);
        }
        lo = lo.min(self.q_end);
        hi = hi.max(self.q_end);
        (lo, hi)
    }

    /// Largest |velocity| along the profile (attained at phase ends).
    pub fn max_speed(&self) -> f64 {
        let mut v = self.v_start;
        let mut m = v.abs();
        for s in self.segments() {
            v += s.acceleration * s.duration_s;
            m = m.max(v.abs());
        }
        m
    }

    /// Largest |acceleration| of any phase.
    pub fn max_acceleration(&self) -> f64 {
        self.segments()
            .iter()
            .map(|s| s.acceleration.abs())
            .fold(0.0, f64::max)
    }

    /// A zero-length profile resting in time at the exact end state.
    pub(crate) fn at_end(&self) -> Self {
        Self::new(
            self.q_end,
            self.v_end,
            self.q_end,
            self.v_end,
            Phases::default(),
        )
    }

    /// The part of the profile between `t0` and `t1` (0 <= t0 <= t1 <= duration),
    /// re-timed to start at 0. With `to_end` the slice ends at the exact end state
    /// (callers pass it when `t1` is the end of the synchronised duration, which the
    /// phase durations may miss by rounding).
    pub fn slice(&self, t0: f64, t1: f64, to_end: bool) -> Self {
        let start = self.state_at(t0);
        let end = if to_end {
            JointState {
                q: self.q_end,
                v: self.v_end,
                a: 0.0,
            }
        } else {
            self.state_at(t1)
        };
        let mut phases = Phases::default();
        let mut seg_start = 0.0;
        for s in self.segments() {
            let seg_end = seg_start + s.duration_s;
            let lo = seg_start.max(t0);
            let hi = if to_end { seg_end } else { seg_end.min(t1) };
            if hi > lo {
                phases.push(hi - lo, s.acceleration);
            }
            seg_start = seg_end;
        }
        Self::new(start.q, start.v, end.q, end.v, phases)
    }
}
