//! Trajectory plots: position q, velocity q̇ and acceleration q̈ of the six joints over
//! time, the planned motion dashed and the executed one solid, with the joint limits
//! where they come near the motion and the release step. Eighteen panels (a column per
//! quantity, a row per joint) with ticks and units; a time range can be zoomed.
//! Panels are laid out in the canvas's normalised device coordinates and drawn as one
//! line mesh; tick labels and titles are HTML labels (see `chart`).

use crate::api::Trajectory;
use crate::chart::{dashed, Label, Panel, TickStyle};
use crate::mesh::Mesh;
use crate::plot::{Axes, Range};

/// Colours of the plot lines.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotStyle {
    pub planned: [f32; 4],
    pub executed: [f32; 4],
    pub limit: [f32; 4],
    pub release: [f32; 4],
    /// Margins around each panel, pixels: left (tick labels), right, top, bottom.
    pub margins_px: [f64; 4],
}

impl Default for PlotStyle {
    fn default() -> Self {
        Self {
            planned: [0.35, 0.65, 1.0, 1.0],
            executed: [1.0, 0.55, 0.2, 1.0],
            limit: [0.85, 0.25, 0.25, 1.0],
            release: [0.4, 0.9, 0.4, 1.0],
            margins_px: [44.0, 8.0, 4.0, 6.0],
        }
    }
}

/// What a panel shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    Position,
    Velocity,
    Acceleration,
}

impl Quantity {
    pub const ALL: [Quantity; 3] = [
        Quantity::Position,
        Quantity::Velocity,
        Quantity::Acceleration,
    ];

    pub fn label(&self) -> &'static str {
        match self {
            Quantity::Position => "q [rad]",
            Quantity::Velocity => "q̇ [rad/s]",
            Quantity::Acceleration => "q̈ [rad/s²]",
        }
    }
}

/// One panel: which joint and quantity, its axes and where it sits.
#[derive(Debug, Clone, PartialEq)]
pub struct JointPanel {
    pub joint: usize,
    pub quantity: Quantity,
    pub panel: Panel,
}

/// Joint limits shown in the plots: position (lower, upper), speed and acceleration.
#[derive(Debug, Clone, PartialEq)]
pub struct Limits {
    pub lower: [f64; 6],
    pub upper: [f64; 6],
    pub velocity: [f64; 6],
    pub acceleration: [f64; 6],
}

impl Limits {
    fn of(&self, q: Quantity, joint: usize) -> (f64, f64) {
        match q {
            Quantity::Position => (self.lower[joint], self.upper[joint]),
            Quantity::Velocity => (-self.velocity[joint], self.velocity[joint]),
            Quantity::Acceleration => (-self.acceleration[joint], self.acceleration[joint]),
        }
    }
}

/// (t, value) of one joint's quantity; accelerations by central differences of q̇.
pub fn series(tr: &Trajectory, joint: usize, q: Quantity) -> Vec<(f64, f64)> {
    let dt = 1.0 / tr.rate_hz.max(1.0);
    match q {
        Quantity::Position => {
            tr.q.iter()
                .enumerate()
                .map(|(k, r)| (k as f64 * dt, r[joint]))
                .collect()
        }
        Quantity::Velocity => tr
            .qd
            .iter()
            .enumerate()
            .map(|(k, r)| (k as f64 * dt, r[joint]))
            .collect(),
        Quantity::Acceleration => {
            let n = tr.qd.len();
            (0..n)
                .map(|k| {
                    let (a, b) = (k.saturating_sub(1), (k + 1).min(n - 1));
                    let span = (b - a).max(1) as f64 * dt;
                    (k as f64 * dt, (tr.qd[b][joint] - tr.qd[a][joint]) / span)
                })
                .collect()
        }
    }
}

/// The value range of a panel: the motion within the shown time range, widened to a
/// limit that lies within a quarter span of it (a limit far away would flatten the
/// curve; it is named in the title instead).
fn value_range(values: &[f64], lim: (f64, f64)) -> Range {
    let data = Range::of(values.iter().copied()).unwrap_or(Range {
        lo: lim.0,
        hi: lim.1,
    });
    let span = (data.hi - data.lo).max(1e-3);
    let mut r = data;
    if lim.0 >= data.lo - 0.25 * span {
        r = r.include(lim.0);
    }
    if lim.1 <= data.hi + 0.25 * span {
        r = r.include(lim.1);
    }
    r.padded(0.08)
}

/// The 18 panels, their line mesh and labels for the planned and (optional) executed
/// trajectories on a `width_px` x `height_px` canvas, showing `time` (the whole motion
/// when None).
pub fn build(
    planned: &Trajectory,
    executed: Option<&Trajectory>,
    limits: &Limits,
    time: Option<Range>,
    size_px: (f64, f64),
    style: &PlotStyle,
) -> (Vec<JointPanel>, Mesh, Vec<Label>) {
    let (w, h) = (size_px.0.max(100.0), size_px.1.max(100.0));
    let all: Vec<&Trajectory> = std::iter::once(planned).chain(executed).collect();
    let t_max = all
        .iter()
        .map(|t| t.duration_s())
        .fold(0.0, f64::max)
        .max(1e-3);
    let t = time.unwrap_or(Range { lo: 0.0, hi: t_max });
    let mut panels = Vec::new();
    let mut m = Mesh::default();
    let mut labels = Vec::new();
    let bottom_px = 16.0; // x tick labels under the last row
    let [ml, mr, mt, mb] = style.margins_px;
    let col_w = w / 3.0;
    let row_h = (h - bottom_px) / 6.0;
    for (c, quantity) in Quantity::ALL.into_iter().enumerate() {
        for joint in 0..6 {
            let lim = limits.of(quantity, joint);
            let curves: Vec<Vec<(f64, f64)>> = all
                .iter()
                .map(|tr| {
                    series(tr, joint, quantity)
                        .into_iter()
                        .filter(|(s, _)| *s >= t.lo && *s <= t.hi)
                        .collect()
                })
                .collect();
            let values: Vec<f64> = curves.iter().flatten().map(|(_, v)| *v).collect();
            let x0 = c as f64 * col_w + ml;
            let x1 = (c + 1) as f64 * col_w - mr;
            let y_top = joint as f64 * row_h + mt;
            let y_bot = (joint + 1) as f64 * row_h - mb;
            let panel = Panel {
                axes: Axes {
                    x: t,
                    y: value_range(&values, lim),
                },
                rect_ndc: [
                    -1.0 + 2.0 * x0 / w,
                    1.0 - 2.0 * y_bot / h,
                    -1.0 + 2.0 * x1 / w,
                    1.0 - 2.0 * y_top / h,
                ],
            };
            labels.extend(panel.decorate(
                &mut m,
                &TickStyle {
                    x_labels: joint == 5,
                    y_ticks: 3,
                    ..Default::default()
                },
            ));
            let mut title = format!("J{} {}", joint + 1, quantity.label());
            for (v, side) in [(lim.0, "min"), (lim.1, "max")] {
                if v >= panel.axes.y.lo && v <= panel.axes.y.hi {
                    m.line(panel.point(t.lo, v), panel.point(t.hi, v), style.limit);
                } else if side == "max" {
                    title.push_str(&format!(" · limit ±{:.3}", lim.1.abs().max(lim.0.abs())));
                }
            }
            labels.push(panel.title(title));
            let t_rel = planned.release_step as f64 / planned.rate_hz.max(1.0);
            if t_rel >= t.lo && t_rel <= t.hi {
                m.line(
                    panel.point(t_rel, panel.axes.y.lo),
                    panel.point(t_rel, panel.axes.y.hi),
                    style.release,
                );
            }
            // Executed solid first, the plan dashed over it: both stay visible where
            // they coincide.
            for (k, curve) in curves.iter().enumerate().rev() {
                let pts: Vec<[f64; 3]> = curve.iter().map(|(s, v)| panel.point(*s, *v)).collect();
                if k == 0 && executed.is_some() {
                    dashed(&mut m, &pts, 0.012, style.planned);
                } else if k == 0 {
                    m.polyline(&pts, style.planned);
                } else {
                    m.polyline(&pts, style.executed);
                }
            }
            panels.push(JointPanel {
                joint,
                quantity,
                panel,
            });
        }
    }
    if let Some(p) = panels
        .iter()
        .find(|p| p.joint == 5 && p.quantity == Quantity::Position)
    {
        let (l, tp) = crate::chart::pct([p.panel.rect_ndc[0], -1.0]);
        labels.push(Label {
            left_pct: l,
            top_pct: tp - 100.0 * 14.0 / h,
            text: "t [s]".into(),
            anchor: crate::chart::Anchor::Corner,
        });
    }
    (panels, m, labels)
}

/// The playhead at time `t_s` across every panel, as a line mesh in NDC.
pub fn playhead(panels: &[JointPanel], t_s: f64, rgba: [f32; 4]) -> Mesh {
    let mut m = Mesh::default();
    for p in panels {
        let x = p.panel.axes.x;
        if t_s >= x.lo && t_s <= x.hi {
            let y = p.panel.axes.y;
            m.line(p.panel.point(t_s, y.lo), p.panel.point(t_s, y.hi), rgba);
        }
    }
    m
}

/// The time range after zooming `range` by `factor` (< 1 zooms in) about `at_s`,
/// kept inside [0, duration] and at least 20 ms wide.
pub fn zoom(range: Range, at_s: f64, factor: f64, duration_s: f64) -> Range {
    let span = ((range.hi - range.lo) * factor).clamp(0.02, duration_s.max(0.02));
    let u = ((at_s - range.lo) / (range.hi - range.lo)).clamp(0.0, 1.0);
    let mut lo = at_s - u * span;
    lo = lo.clamp(0.0, (duration_s - span).max(0.0));
    Range { lo, hi: lo + span }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ramp_traj(n: usize) -> Trajectory {
        // q = 0.01 k, q̇ = 2.4 t² (so q̈ = 4.8 t)
        let q = (0..n).map(|k| [k as f64 * 0.01; 6]).collect();
        let qd = (0..n)
            .map(|k| [2.4 * (k as f64 / 240.0).powi(2); 6])
            .collect();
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
            acceleration: [5.0; 6],
        }
    }

    #[test]
    fn eighteen_panels_tile_the_canvas_without_overlap() {
        let (panels, _, labels) = build(
            &ramp_traj(50),
            None,
            &limits(),
            None,
            (900.0, 600.0),
            &PlotStyle::default(),
        );
        assert_eq!(panels.len(), 18);
        for (i, a) in panels.iter().enumerate() {
            let r = a.panel.rect_ndc;
            assert!(r[0] >= -1.0 && r[2] <= 1.0 && r[1] >= -1.0 && r[3] <= 1.0);
            assert!(r[0] < r[2] && r[1] < r[3]);
            for b in &panels[i + 1..] {
                let s = b.panel.rect_ndc;
                let overlap = r[0] < s[2] && s[0] < r[2] && r[1] < s[3] && s[1] < r[3];
                assert!(!overlap, "{r:?} {s:?}");
            }
        }
        assert!(labels.iter().any(|l| l.text.starts_with("J1 q̈ [rad/s²]")));
        assert!(labels.iter().any(|l| l.text == "t [s]"));
    }

    #[test]
    fn accelerations_are_the_derivative_of_velocity() {
        let tr = ramp_traj(241);
        let a = series(&tr, 2, Quantity::Acceleration);
        // Central differences are exact for a quadratic: q̈(t) = 4.8 t inside.
        for (t, v) in &a[1..240] {
            assert!((v - 4.8 * t).abs() < 1e-9, "t {t}: {v}");
        }
    }

    #[test]
    fn axes_follow_the_motion_and_show_near_limits() {
        let planned = ramp_traj(241); // q reaches 2.4 rad, q̇ 2.4 rad/s, q̈ 4.8 rad/s²
        let (panels, m, labels) = build(
            &planned,
            Some(&ramp_traj(100)),
            &limits(),
            None,
            (900.0, 600.0),
            &PlotStyle::default(),
        );
        let q0 = &panels[0].panel;
        assert!(q0.axes.y.hi >= 2.4 && q0.axes.y.lo <= 0.0);
        // The upper position limit 1.0 lies inside the data: drawn, not named.
        assert!(
            q0.axes.y.lo > -1.0,
            "a far lower limit does not stretch the axis"
        );
        let acc = panels
            .iter()
            .find(|p| p.quantity == Quantity::Acceleration && p.joint == 0)
            .unwrap();
        assert!(
            acc.panel.axes.y.hi >= 5.0,
            "the near acceleration limit is shown"
        );
        assert!((q0.axes.x.hi - 1.0).abs() < 1e-12);
        for v in &m.lines {
            assert!(v.pos[0].abs() <= 1.0 && v.pos[1].abs() <= 1.0);
        }
        assert!(labels.iter().any(|l| l.text.starts_with("J1 q̇ [rad/s]")));
    }

    #[test]
    fn zoom_keeps_the_cursor_time_and_the_bounds() {
        let r = Range { lo: 0.0, hi: 2.0 };
        let z = zoom(r, 0.5, 0.5, 2.0);
        assert!((z.hi - z.lo - 1.0).abs() < 1e-12);
        assert!((z.unit(0.5) - r.unit(0.5)).abs() < 1e-12);
        let out = zoom(z, 1.0, 10.0, 2.0);
        assert_eq!(out, Range { lo: 0.0, hi: 2.0 });
        let tiny = zoom(r, 1.9, 1e-6, 2.0);
        assert!((tiny.hi - tiny.lo - 0.02).abs() < 1e-12 && tiny.hi <= 2.0);
        let (panels, _, _) = build(
            &ramp_traj(241),
            None,
            &limits(),
            Some(Range { lo: 0.2, hi: 0.4 }),
            (900.0, 600.0),
            &PlotStyle::default(),
        );
        assert_eq!(panels[0].panel.axes.x, Range { lo: 0.2, hi: 0.4 });
        assert_eq!(playhead(&panels, 0.3, [1.0; 4]).lines.len(), 36);
        assert!(playhead(&panels, 0.5, [1.0; 4]).lines.is_empty());
    }
}
