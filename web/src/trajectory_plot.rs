//! Trajectory plots: q and q̇ of the six joints over time, planned against executed,
//! with the joint limits and the release step. Twelve panels (a column for q, one for
//! q̇, a row per joint) are laid out in the canvas's normalised device coordinates and
//! drawn as one line mesh; labels are placed by the page from `Panel::rect_ndc`.

use crate::api::Trajectory;
use crate::mesh::Mesh;
use crate::plot::{Axes, Range};

/// Colours of the plot lines.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotStyle {
    pub planned: [f32; 4],
    pub executed: [f32; 4],
    pub limit: [f32; 4],
    pub release: [f32; 4],
    pub frame: [f32; 4],
    /// Gap between panels as a fraction of the canvas (NDC units / 2).
    pub gap: f64,
}

impl Default for PlotStyle {
    fn default() -> Self {
        Self {
            planned: [0.35, 0.65, 1.0, 1.0],
            executed: [1.0, 0.55, 0.2, 1.0],
            limit: [0.85, 0.25, 0.25, 1.0],
            release: [0.4, 0.9, 0.4, 1.0],
            frame: [0.45, 0.48, 0.55, 1.0],
            gap: 0.035,
        }
    }
}

/// One panel: what it shows, its data axes and where it sits in NDC.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    pub joint: usize,
    /// false: position q (rad); true: velocity q̇ (rad/s).
    pub velocity: bool,
    pub axes: Axes,
    /// (x0, y0, x1, y1) in NDC, y up.
    pub rect_ndc: [f64; 4],
}

impl Panel {
    fn to_ndc(&self, t: f64, v: f64) -> [f64; 3] {
        let u = self.axes.ndc(t, v);
        let [x0, y0, x1, y1] = self.rect_ndc;
        [
            x0 + (u[0] + 1.0) / 2.0 * (x1 - x0),
            y0 + (u[1] + 1.0) / 2.0 * (y1 - y0),
            0.0,
        ]
    }
}

/// Joint limits shown in the plots: position (lower, upper) and speed per joint.
#[derive(Debug, Clone, PartialEq)]
pub struct Limits {
    pub lower: [f64; 6],
    pub upper: [f64; 6],
    pub velocity: [f64; 6],
}

fn rect(col: usize, row: usize, gap: f64) -> [f64; 4] {
    // Two columns and six rows over the NDC square [-1, 1]^2.
    let w = 1.0;
    let h = 2.0 / 6.0;
    let x0 = -1.0 + col as f64 * w + gap;
    let y1 = 1.0 - row as f64 * h - gap;
    [
        x0,
        1.0 - (row + 1) as f64 * h + gap,
        -1.0 + (col + 1) as f64 * w - gap / 2.0,
        y1,
    ]
}

fn series(tr: &Trajectory, joint: usize, velocity: bool) -> impl Iterator<Item = (f64, f64)> + '_ {
    let dt = 1.0 / tr.rate_hz.max(1.0);
    let rows = if velocity { &tr.qd } else { &tr.q };
    rows.iter()
        .enumerate()
        .map(move |(k, r)| (k as f64 * dt, r[joint]))
}

/// The twelve panels and their line mesh for the planned and (optional) executed
/// trajectories.
pub fn build(
    planned: &Trajectory,
    executed: Option<&Trajectory>,
    limits: &Limits,
    style: &PlotStyle,
) -> (Vec<Panel>, Mesh) {
    let mut panels = Vec::new();
    let mut m = Mesh::default();
    let all: Vec<&Trajectory> = std::iter::once(planned).chain(executed).collect();
    let t_max = all
        .iter()
        .map(|t| t.duration_s())
        .fold(0.0, f64::max)
        .max(1e-3);
    for velocity in [false, true] {
        for joint in 0..6 {
            let (lo, hi) = if velocity {
                (-limits.velocity[joint], limits.velocity[joint])
            } else {
                (limits.lower[joint], limits.upper[joint])
            };
            let mut yr = Range { lo, hi };
            for tr in &all {
                for (_, v) in series(tr, joint, velocity) {
                    yr = yr.include(v);
                }
            }
            let p = Panel {
                joint,
                velocity,
                axes: Axes {
                    x: Range { lo: 0.0, hi: t_max },
                    y: yr.padded(0.05),
                },
                rect_ndc: rect(usize::from(velocity), joint, style.gap),
            };
            draw_panel(&mut m, &p, planned, executed, (lo, hi), style);
            panels.push(p);
        }
    }
    (panels, m)
}

fn draw_panel(
    m: &mut Mesh,
    p: &Panel,
    planned: &Trajectory,
    executed: Option<&Trajectory>,
    lim: (f64, f64),
    s: &PlotStyle,
) {
    let [x0, y0, x1, y1] = p.rect_ndc;
    m.polyline(
        &[
            [x0, y0, 0.0],
            [x1, y0, 0.0],
            [x1, y1, 0.0],
            [x0, y1, 0.0],
            [x0, y0, 0.0],
        ],
        s.frame,
    );
    let t_max = p.axes.x.hi;
    for v in [lim.0, lim.1] {
        m.line(p.to_ndc(0.0, v), p.to_ndc(t_max, v), s.limit);
    }
    let zero = p.axes.y.lo.max(0.0).min(p.axes.y.hi);
    m.line(p.to_ndc(0.0, zero), p.to_ndc(t_max, zero), s.frame);
    let t_rel = planned.release_step as f64 / planned.rate_hz.max(1.0);
    m.line(
        p.to_ndc(t_rel, p.axes.y.lo),
        p.to_ndc(t_rel, p.axes.y.hi),
        s.release,
    );
    for (tr, col) in std::iter::once((planned, s.planned)).chain(executed.map(|e| (e, s.executed)))
    {
        let pts: Vec<[f64; 3]> = series(tr, p.joint, p.velocity)
            .map(|(t, v)| p.to_ndc(t, v))
            .collect();
        m.polyline(&pts, col);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ramp_traj(n: usize) -> Trajectory {
        let q = (0..n).map(|k| [k as f64 * 0.01; 6]).collect();
        let qd = (0..n).map(|_| [2.4; 6]).collect();
        Trajectory {
            rate_hz: 240.0,
            release_step: n / 2,
            q,
            qd,
        }
    }

    fn limits() -> Limits {
        Limits {
            lower: [-1.0; 6],
            upper: [1.0; 6],
            velocity: [3.0; 6],
        }
    }

    #[test]
    fn panels_tile_the_canvas_without_overlap() {
        let (panels, _) = build(&ramp_traj(50), None, &limits(), &PlotStyle::default());
        assert_eq!(panels.len(), 12);
        for (i, a) in panels.iter().enumerate() {
            let r = a.rect_ndc;
            assert!(
                r[0] >= -1.0
                    && r[2] <= 1.0
                    && r[1] >= -1.0
                    && r[3] <= 1.0
                    && r[0] < r[2]
                    && r[1] < r[3]
            );
            for b in &panels[i + 1..] {
                let s = b.rect_ndc;
                let overlap = r[0] < s[2] && s[0] < r[2] && r[1] < s[3] && s[1] < r[3];
                assert!(!overlap, "{r:?} {s:?}");
            }
        }
    }

    #[test]
    fn axes_contain_limits_and_data_and_lines_stay_in_their_panel() {
        let planned = ramp_traj(241); // q reaches 2.4 rad, above the 1 rad limit
        let (panels, m) = build(
            &planned,
            Some(&ramp_traj(100)),
            &limits(),
            &PlotStyle::default(),
        );
        let q0 = &panels[0];
        assert!(q0.axes.y.lo <= -1.0 && q0.axes.y.hi >= 2.4);
        assert!((q0.axes.x.hi - 1.0).abs() < 1e-12);
        let qd0 = &panels[6];
        assert!(qd0.velocity && qd0.axes.y.lo <= -3.0 && qd0.axes.y.hi >= 3.0);
        // The curve's last point (t = 1 s, q = 2.4) sits inside panel 0's rectangle.
        let p = q0.to_ndc(1.0, 2.4);
        let r = q0.rect_ndc;
        assert!(p[0] <= r[2] + 1e-12 && p[1] <= r[3] && p[1] >= r[1]);
        for v in &m.lines {
            assert!(v.pos[0].abs() <= 1.0 && v.pos[1].abs() <= 1.0);
        }
    }
}
