//! One joint of the double integrator: q̈ = a with |q̇| <= v_max and |a| <= a_max.
//!
//! Every profile used here has at most three phases in a *canonical frame*, where the
//! joint first accelerates at +a, may coast at the peak velocity, then decelerates at
//! -a. The other orientation (decelerate first) is the same problem with d, v0, v1
//! negated; `sigma = ±1` names the frame.
//!
//! * **Minimum time** (bang-bang, or bang-coast-bang when the peak would exceed v_max):
//!   with a = a_max the peak obeys vp² = a_max d + (v0² + v1²)/2, and a profile exists
//!   for a root vp >= max(v0, v1). The positive root of either frame gives a candidate
//!   time; the smaller is the minimum.
//! * **Infeasible interval** (Kunz & Stilman 2014, section IV-B): when the *negative*
//!   root of a frame is also valid (v0 and v1 share a sign), the two roots of that frame
//!   bound an open interval (t_a, t_b) of durations that no profile achieves: the joint
//!   would have to slow down more than it can without reversing.
//! * **Fixed time** (section IV-C): for a duration T outside the infeasible interval,
//!   the profile of least acceleration magnitude a <= a_max, either two-phase
//!   (T² a² + (2 T (v0 + v1) - 4 d) a - (v0 - v1)² = 0) or velocity-limited
//!   (a = ((v_max - v0)² + (v_max - v1)²) / (2 (v_max T - d))).

/// Relative tolerance on the limits when a profile sits exactly on a bound.
pub(crate) const REL_TOL: f64 = 1e-9;

/// A phase of constant acceleration.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Segment {
    /// Duration of the phase, seconds (>= 0).
    pub duration_s: f64,
    /// Constant acceleration during the phase, rad/s².
    pub acceleration: f64,
}

/// A one-joint boundary-value problem: from (0, v0) to (d, v1).
#[derive(Debug, Clone, Copy)]
pub(crate) struct OneDof {
    /// Displacement q1 - q0, rad.
    pub d: f64,
    pub v0: f64,
    pub v1: f64,
    pub v_max: f64,
    pub a_max: f64,
}

/// The minimum time of one joint and the durations it cannot achieve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OneDofTiming {
    /// Shortest duration of any admissible profile, seconds.
    pub min_time_s: f64,
    /// Open interval (t_a, t_b) of durations no admissible profile has, if any.
    pub infeasible_s: Option<(f64, f64)>,
}

impl OneDofTiming {
    /// True when `t` lies strictly inside the infeasible interval (beyond a tolerance).
    pub fn blocks(&self, t: f64) -> Option<f64> {
        let (a, b) = self.infeasible_s?;
        let tol = REL_TOL * (1.0 + t);
        (t > a + tol && t < b - tol).then_some(b)
    }
}

/// The problem seen in frame `sigma`: (d, v0, v1) multiplied by sigma.
#[derive(Debug, Clone, Copy)]
struct Frame {
    sigma: f64,
    d: f64,
    v0: f64,
    v1: f64,
}

impl OneDof {
    fn frames(&self) -> [Frame; 2] {
        [1.0, -1.0].map(|sigma| Frame {
            sigma,
            d: sigma * self.d,
            v0: sigma * self.v0,
            v1: sigma * self.v1,
        })
    }

    fn vel_tol(&self) -> f64 {
        REL_TOL * self.v_max
    }

    /// Duration of the full-acceleration canonical profile with peak `vp` (coasting at
    /// v_max if `vp` exceeds it).
    fn full_accel_time(&self, f: &Frame, vp: f64) -> f64 {
        let (vm, am) = (self.v_max, self.a_max);
        if vp <= vm {
            (2.0 * vp - f.v0 - f.v1) / am
        } else {
            let coast = (am * f.d + 0.5 * (f.v0 * f.v0 + f.v1 * f.v1) - vm * vm) / (am * vm);
            (2.0 * vm - f.v0 - f.v1) / am + coast
        }
    }

    /// The valid full-acceleration roots of frame `f`: (peak velocity, duration) for
    /// the positive root and, when valid too, the negative root.
    fn full_accel_roots(&self, f: &Frame) -> [Option<(f64, f64)>; 2] {
        let disc = self.a_max * f.d + 0.5 * (f.v0 * f.v0 + f.v1 * f.v1);
        if disc < -self.vel_tol() * self.v_max {
            return [None, None];
        }
        let root = disc.max(0.0).sqrt();
        let lowest = f.v0.max(f.v1);
        if root < lowest - self.vel_tol() {
            return [None, None];
        }
        let vp = root.max(lowest);
        let pos = Some((vp, self.full_accel_time(f, vp).max(0.0)));
        let neg = (-root >= lowest - self.vel_tol()).then(|| {
            let vn = (-root).max(lowest);
            (vn, ((2.0 * vn - f.v0 - f.v1) / self.a_max).max(0.0))
        });
        [pos, neg]
    }

    /// The phases of the full-acceleration profile of frame `f` with peak `vp`.
    fn full_accel_phases(&self, f: &Frame, vp: f64) -> Phases {
        let (vm, am) = (self.v_max, self.a_max);
        let acc = f.sigma * am;
        if vp <= vm {
            Phases::two((vp - f.v0) / am, acc, (vp - f.v1) / am, -acc)
        } else {
            let coast = (am * f.d + 0.5 * (f.v0 * f.v0 + f.v1 * f.v1) - vm * vm) / (am * vm);
            Phases::three((vm - f.v0) / am, acc, coast, (vm - f.v1) / am, -acc)
        }
    }

    /// Minimum time and infeasible interval.
    pub fn timing(&self) -> OneDofTiming {
        let mut min_time_s = f64::INFINITY;
        let mut infeasible_s = None;
        for f in self.frames() {
            let [pos, neg] = self.full_accel_roots(&f);
            if let Some((_, t_pos)) = pos {
                min_time_s = min_time_s.min(t_pos);
                if let Some((_, t_neg)) = neg {
                    if t_pos > t_neg {
                        infeasible_s = Some((t_neg, t_pos));
                    }
                }
            }
        }
        OneDofTiming {
            min_time_s,
            infeasible_s,
        }
    }

    /// The least-acceleration profile of exactly `duration_s`, or None when there is
    /// none (inside the infeasible interval or below the minimum time).
    pub fn fixed_time(&self, duration_s: f64) -> Option<Phases> {
        let t = duration_s;
        if t <= f64::EPSILON {
            let at_rest = self.d.abs() <= 1e-12 && (self.v0 - self.v1).abs() <= self.vel_tol();
            return at_rest.then(Phases::default);
        }
        // At one of its own boundary times (the usual case: the common duration is
        // this joint's minimum or an interval end) the profile is the full-acceleration
        // one, built from the peak velocity; solving for the acceleration from T and d
        // would cancel catastrophically there.
        for f in self.frames() {
            for (vp, t_root) in self.full_accel_roots(&f).into_iter().flatten() {
                if (t_root - t).abs() <= 1e-12 * (1.0 + t) {
                    return Some(self.full_accel_phases(&f, vp));
                }
            }
        }
        let mut best: Option<(f64, Phases)> = None;
        for f in self.frames() {
            let candidates = [self.two_phase(&f, t), self.velocity_limited(&f, t)];
            for (a, phases) in candidates.into_iter().flatten() {
                if best.as_ref().is_none_or(|(b, _)| a < *b) {
                    best = Some((a, phases));
                }
            }
        }
        best.map(|(_, phases)| phases)
    }

    /// Accelerate at +a, then decelerate at -a (canonical frame), total `t`.
    fn two_phase(&self, f: &Frame, t: f64) -> Option<(f64, Phases)> {
        let b = 2.0 * t * (f.v0 + f.v1) - 4.0 * f.d;
        let c = -(f.v0 - f.v1).powi(2);
        let a = positive_root(t * t, b, c);
        // NaN (degenerate input) fails this test too.
        if a.is_nan() || a > self.a_max * (1.0 + REL_TOL) {
            return None;
        }
        let a_tiny = 1e-12 * self.a_max;
        if a <= a_tiny {
            // Constant velocity: only when it already covers d.
            let ok = (f.v0 - f.v1).abs() <= self.vel_tol()
                && (f.d - f.v0 * t).abs() <= 1e-9 * (1.0 + f.d.abs());
            return ok.then(|| (0.0, Phases::one(t, 0.0)));
        }
        let t1 = (a * t + f.v1 - f.v0) / (2.0 * a);
        let time_tol = REL_TOL * (1.0 + t);
        if t1 < -time_tol || t1 > t + time_tol {
            return None;
        }
        let t1 = t1.clamp(0.0, t);
        let peak = f.v0 + a * t1;
        if peak > self.v_max + self.vel_tol() || peak < -self.v_max - self.vel_tol() {
            return None;
        }
        let acc = f.sigma * a;
        Some((a, Phases::two(t1, acc, t - t1, -acc)))
    }

    /// Accelerate at +a to v_max, coast, decelerate at -a (canonical frame), total `t`.
    fn velocity_limited(&self, f: &Frame, t: f64) -> Option<(f64, Phases)> {
        let vm = self.v_max;
        let den = vm * t - f.d;
        if den <= 0.0 {
            return None;
        }
        let a = ((vm - f.v0).powi(2) + (vm - f.v1).powi(2)) / (2.0 * den);
        if !(a > 0.0 && a <= self.a_max * (1.0 + REL_TOL)) {
            return None;
        }
        let t1 = (vm - f.v0) / a;
        let t3 = (vm - f.v1) / a;
        let coast = t - t1 - t3;
        if coast < -REL_TOL * (1.0 + t) {
            return None;
        }
        let acc = f.sigma * a;
        Some((a, Phases::three(t1, acc, coast.max(0.0), t3, -acc)))
    }
}

/// The root >= 0 of A x² + B x + C = 0 with A > 0 and C <= 0, computed without
/// cancellation.
fn positive_root(a: f64, b: f64, c: f64) -> f64 {
    let disc = (b * b - 4.0 * a * c).max(0.0).sqrt();
    if b >= 0.0 {
        if disc + b == 0.0 {
            0.0
        } else {
            -2.0 * c / (b + disc)
        }
    } else {
        (-b + disc) / (2.0 * a)
    }
}

/// Up to three constant-acceleration phases, stored inline (steering is hot).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Phases {
    items: [Segment; 3],
    len: u8,
}

impl Phases {
    pub(crate) fn one(t: f64, a: f64) -> Self {
        let mut p = Self::default();
        p.push(t, a);
        p
    }

    fn two(t1: f64, a1: f64, t2: f64, a2: f64) -> Self {
        let mut p = Self::one(t1, a1);
        p.push(t2, a2);
        p
    }

    fn three(t1: f64, a1: f64, t2: f64, t3: f64, a3: f64) -> Self {
        let mut p = Self::two(t1, a1, t2, 0.0);
        p.push(t3, a3);
        p
    }

    /// Appends a phase; zero-length phases are dropped. Panics beyond three phases
    /// (no profile or slice of one has more).
    pub(crate) fn push(&mut self, duration_s: f64, acceleration: f64) {
        if duration_s > 0.0 {
            self.items[self.len as usize] = Segment {
                duration_s,
                acceleration,
            };
            self.len += 1;
        }
    }

    pub fn as_slice(&self) -> &[Segment] {
        &self.items[..self.len as usize]
    }
}
