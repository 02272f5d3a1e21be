//! The ring in flight: its state at release, the air-drag laws, a drag-aware point
//! integrator and the landing detection.
//!
//! # Drag
//!
//! Every law here acts along the velocity relative to the air, u = v - wind:
//! `du/dt = -(a + b |u|) u` (and the same for the angular velocity with its own
//! coefficients, wind zero). The damping rule (PyBullet's multibody damping) is
//! `a = b = d = 0.1`; quadratic drag is `a = 0`. With gravity split off, the speed
//! obeys `ds/dt = -(a s + b s^2)`, a Bernoulli equation with the exact solution
//! `1/s(t) = (1/s0 + b/a) e^(a t) - b/a` (`1/s0 + b t` when a = 0), so a drag update
//! over any step is exact; only the splitting with gravity introduces (second-order)
//! error.
//!
//! # Integration
//!
//! One step of length h is Strang-split: drag h/2, gravity kick h/2, drift h, gravity
//! kick h/2, drag h/2. Without drag this is velocity Verlet, exact for a parabola.
//! The rapier backends use the same split around rapier's own drift (the ring's
//! gravity scale is zero and the kicks are applied by the backend), so a rapier flight
//! is exact at the steps too.
//!
//! # Landing
//!
//! The landing is where the ring centre crosses z = peg height going down, linearly
//! interpolated between the two steps that bracket the crossing (the chord of a
//! parabola sampled at 240 Hz is within g dt^2 / 8 = 21 µm of it, and the crossing
//! point shifts far less). If it never crosses (it hit something first), the landing
//! is the first point where the centre is within ring radius + tube radius of the
//! floor, else the last point of the path.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Position, velocity and angular velocity of the ring centre (world frame, SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RingState {
    pub position: Vector3<f64>,
    pub velocity: Vector3<f64>,
    pub angular_velocity: Vector3<f64>,
}

/// `du/dt = -(a + b |u|) u` on u = v - wind (linear) and on w (angular).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DragLaw {
    /// a, 1/s.
    pub linear_a: f64,
    /// b, 1/m.
    pub linear_b: f64,
    /// a for the angular velocity, 1/s.
    pub angular_a: f64,
    /// b for the angular velocity, 1/rad.
    pub angular_b: f64,
    /// Air velocity, world frame, m/s.
    pub wind_m_per_s: [f64; 3],
}

impl DragLaw {
    /// No air.
    pub const NONE: DragLaw = DragLaw {
        linear_a: 0.0,
        linear_b: 0.0,
        angular_a: 0.0,
        angular_b: 0.0,
        wind_m_per_s: [0.0; 3],
    };

    /// The damping rule: dv/dt = -d v (1 + |v|), dw/dt = -d w (1 + |w|).
    pub fn damping(d: f64) -> Self {
        Self {
            linear_a: d,
            linear_b: d,
            angular_a: d,
            angular_b: d,
            wind_m_per_s: [0.0; 3],
        }
    }

    pub fn is_none(&self) -> bool {
        self.linear_a == 0.0
            && self.linear_b == 0.0
            && self.angular_a == 0.0
            && self.angular_b == 0.0
    }

    /// Exact drag-only update of the linear velocity over `dt` seconds.
    pub fn decay_linear(&self, v: Vector3<f64>, dt: f64) -> Vector3<f64> {
        let wind = Vector3::from(self.wind_m_per_s);
        wind + decay(v - wind, self.linear_a, self.linear_b, dt)
    }

    /// Exact drag-only update of the angular velocity over `dt` seconds.
    pub fn decay_angular(&self, w: Vector3<f64>, dt: f64) -> Vector3<f64> {
        decay(w, self.angular_a, self.angular_b, dt)
    }
}

/// Solves ds/dt = -(a s + b s^2) exactly for the magnitude, keeping the direction.
fn decay(u: Vector3<f64>, a: f64, b: f64, dt: f64) -> Vector3<f64> {
    let s0 = u.norm();
    if s0 == 0.0 || (a == 0.0 && b == 0.0) {
        return u;
    }
    let inv = if a > 0.0 {
        (1.0 / s0 + b / a) * (a * dt).exp() - b / a
    } else {
        1.0 / s0 + b * dt
    };
    u * (1.0 / inv / s0)
}

/// Settings of a point flight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightConfig {
    /// Gravity magnitude, m/s^2, along -z.
    pub gravity_m_per_s2: f64,
    /// Recording period (the control period), s.
    pub dt_s: f64,
    /// Integration substeps per recorded step.
    pub substeps: usize,
    /// Longest flight simulated, s.
    pub max_flight_s: f64,
    /// Height of the landing plane (peg top), m.
    pub plane_z_m: f64,
    /// Centre height below which the ring touches the floor (radius + tube), m.
    pub floor_contact_z_m: f64,
}

/// One Strang-split step of a point under gravity and drag (module docs).
pub fn split_step(state: &mut RingState, law: &DragLaw, g: f64, h: f64) {
    let kick = Vector3::new(0.0, 0.0, -g * h * 0.5);
    state.velocity = law.decay_linear(state.velocity, h * 0.5) + kick;
    state.angular_velocity = law.decay_angular(state.angular_velocity, h);
    state.position += state.velocity * h;
    state.velocity = law.decay_linear(state.velocity + kick, h * 0.5);
}

/// Flies a point from `start` until it has crossed the landing plane going down (or
/// touched the floor, or `max_flight_s` passed). Returns the positions at every
/// recorded step, starting with the release position.
pub fn fly_point(start: &RingState, law: &DragLaw, config: &FlightConfig) -> Vec<[f64; 3]> {
    let mut state = *start;
    let h = config.dt_s / config.substeps.max(1) as f64;
    let steps = (config.max_flight_s / config.dt_s).ceil() as usize;
    let mut path = vec![super::to_array(&state.position)];
    for _ in 0..steps {
        let before = state.position.z;
        for _ in 0..config.substeps.max(1) {
            split_step(&mut state, law, config.gravity_m_per_s2, h);
        }
        path.push(super::to_array(&state.position));
        let crossed = before >= config.plane_z_m && state.position.z < config.plane_z_m;
        if crossed || state.position.z < config.floor_contact_z_m {
            break;
        }
    }
    path
}

pub use dammp_shared::vocab::LandingKind;

/// Where the ring landed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Landing {
    /// World x, y, m.
    pub xy: [f64; 2],
    pub kind: LandingKind,
    /// Seconds after release (interpolated for `PegPlane`).
    pub time_after_release_s: f64,
}

/// Finds the landing on a path sampled every `dt_s` from release (module docs).
pub fn find_landing(
    path: &[[f64; 3]],
    dt_s: f64,
    plane_z_m: f64,
    floor_contact_z_m: f64,
) -> Option<Landing> {
    for k in 1..path.len() {
        let (a, b) = (path[k - 1], path[k]);
        if a[2] >= plane_z_m && b[2] < plane_z_m {
            let f = (a[2] - plane_z_m) / (a[2] - b[2]);
            return Some(Landing {
                xy: [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])],
                kind: LandingKind::PegPlane,
                time_after_release_s: (k as f64 - 1.0 + f) * dt_s,
            });
        }
    }
    if let Some(k) = path.iter().position(|p| p[2] < floor_contact_z_m) {
        return Some(Landing {
            xy: [path[k][0], path[k][1]],
            kind: LandingKind::Floor,
            time_after_release_s: k as f64 * dt_s,
        });
    }
    path.last().map(|p| Landing {
        xy: [p[0], p[1]],
        kind: LandingKind::LastPoint,
        time_after_release_s: (path.len() - 1) as f64 * dt_s,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn config() -> FlightConfig {
        FlightConfig {
            gravity_m_per_s2: 9.81,
            dt_s: 1.0 / 240.0,
            substeps: 1,
            max_flight_s: 3.0,
            plane_z_m: 0.1,
            floor_contact_z_m: 0.08,
        }
    }

    #[test]
    fn drag_decay_matches_the_closed_form_and_small_steps() {
        // ds/dt = -(a s + b s^2) from s0 = 4 over 0.5 s, a = b = 0.1:
        // 1/s = (1/4 + 1) e^0.05 - 1 = 0.314088... -> s = 3.18382...
        let law = DragLaw::damping(0.1);
        let v = law.decay_linear(Vector3::new(4.0, 0.0, 0.0), 0.5);
        let expected = 1.0 / (1.25 * 0.05f64.exp() - 1.0);
        assert!((v.x - expected).abs() < 1e-12, "{v} vs {expected}");
        // Many small exact steps compose to the same (the flow property).
        let mut w = Vector3::new(0.0, 3.0, 4.0);
        for _ in 0..500 {
            w = law.decay_angular(w, 0.001);
        }
        let one = law.decay_angular(Vector3::new(0.0, 3.0, 4.0), 0.5);
        assert!((w - one).norm() < 1e-12);
        // Quadratic law (a = 0): 1/s = 1/s0 + b t.
        let quad = DragLaw {
            linear_b: 0.2,
            ..DragLaw::NONE
        };
        let v = quad.decay_linear(Vector3::new(0.0, 0.0, -5.0), 1.0);
        assert!((v.z + 1.0 / (0.2 + 0.2)).abs() < 1e-12);
    }

    #[test]
    fn point_flight_without_drag_is_the_exact_parabola() {
        let start = RingState {
            position: Vector3::new(0.3, -0.6, 1.05),
            velocity: Vector3::new(3.0, 0.8, 0.0),
            angular_velocity: Vector3::new(0.0, 0.0, 6.0),
        };
        let path = fly_point(&start, &DragLaw::NONE, &config());
        for (k, p) in path.iter().enumerate() {
            let t = k as f64 / 240.0;
            let z = 1.05 - 0.5 * 9.81 * t * t;
            assert!((p[2] - z).abs() < 1e-12, "step {k}");
            assert!((p[0] - (0.3 + 3.0 * t)).abs() < 1e-12);
        }
        let landing = find_landing(&path, 1.0 / 240.0, 0.1, 0.08).unwrap();
        let exact =
            dammp_shared::task::ballistic_crossing(start.position, start.velocity, 0.1, 9.81)
                .unwrap();
        assert_eq!(landing.kind, LandingKind::PegPlane);
        let err = ((landing.xy[0] - exact[0]).powi(2) + (landing.xy[1] - exact[1]).powi(2)).sqrt();
        // The chord between two samples sags at most g dt^2 / 8 = 21 µm below the
        // parabola; horizontally that is |v_xy| / |v_z| (about 0.7 here) times as much.
        assert!(err < 2e-5, "interpolated crossing off by {err} m");
    }

    #[test]
    fn landing_falls_back_to_floor_and_last_point() {
        let path = [[0.0, 0.0, 0.05], [0.1, 0.0, 0.04]];
        let l = find_landing(&path, 0.1, 0.1, 0.08).unwrap();
        assert_eq!(l.kind, LandingKind::Floor);
        assert_eq!(l.xy, [0.0, 0.0]);
        let rest = [[0.0, 0.0, 0.8], [0.2, 0.1, 0.76]];
        let l = find_landing(&rest, 0.1, 0.1, 0.08).unwrap();
        assert_eq!((l.kind, l.xy), (LandingKind::LastPoint, [0.2, 0.1]));
        assert!(find_landing(&[], 0.1, 0.1, 0.08).is_none());
    }
}
