//! Plot panels with axes people can read: a panel maps data axes onto a rectangle of
//! the canvas (normalised device coordinates), draws its frame and grid at "nice" tick
//! values into a line mesh, and names the ticks as HTML labels placed in percent of
//! the canvas (the page lays them over it). Used by the trajectory plots, the loss
//! curves and the latent and landing scatters.

use crate::mesh::Mesh;
use crate::plot::{ticks, Axes, Range};

/// Colours of a panel's frame and grid.
pub const FRAME: [f32; 4] = [0.45, 0.48, 0.55, 1.0];
pub const GRID: [f32; 4] = [0.22, 0.24, 0.29, 1.0];

/// A data panel: its axes and where it sits on the canvas, (x0, y0, x1, y1) in NDC with
/// y up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Panel {
    pub axes: Axes,
    pub rect_ndc: [f64; 4],
}

/// Where a label sits against its anchor point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Anchor {
    /// Right-aligned, vertically centred (y tick labels left of the frame).
    Left,
    /// Centred, hanging below (x tick labels under the frame).
    Below,
    /// Left-aligned, hanging below the point (titles in a panel's corner).
    Corner,
}

/// A text label at a canvas position in percent (left, top; y down like CSS).
#[derive(Debug, Clone, PartialEq)]
pub struct Label {
    pub left_pct: f64,
    pub top_pct: f64,
    pub text: String,
    pub anchor: Anchor,
}

impl Label {
    /// The label as an absolutely positioned HTML element (text escaped).
    pub fn html(&self) -> String {
        let transform = match self.anchor {
            Anchor::Left => "translate(-100%,-50%)",
            Anchor::Below => "translate(-50%,0)",
            Anchor::Corner => "none",
        };
        format!(
            "<div class=\"plot-label\" style=\"left:{:.2}%;top:{:.2}%;transform:{transform}\">{}</div>",
            self.left_pct,
            self.top_pct,
            crate::markdown::escape(&self.text)
        )
    }
}

/// Canvas percent (left, top) of an NDC point.
pub fn pct(ndc: [f64; 2]) -> (f64, f64) {
    ((ndc[0] + 1.0) * 50.0, (1.0 - ndc[1]) * 50.0)
}

/// Which ticks a panel labels and how.
#[derive(Debug, Clone, Copy)]
pub struct TickStyle {
    pub x_labels: bool,
    pub y_labels: bool,
    /// Rough number of ticks per axis.
    pub x_ticks: usize,
    pub y_ticks: usize,
    /// y values are log10 of the quantity: label them as powers of ten.
    pub y_log10: bool,
}

impl Default for TickStyle {
    fn default() -> Self {
        Self {
            x_labels: true,
            y_labels: true,
            x_ticks: 6,
            y_ticks: 4,
            y_log10: false,
        }
    }
}

/// A tick value as short text: as few decimals as the step needs.
pub fn tick_text(v: f64, step: f64) -> String {
    let decimals = if step >= 1.0 {
        0
    } else {
        (-step.log10()).ceil().clamp(0.0, 6.0) as usize
    };
    let v = if v.abs() < step * 1e-6 { 0.0 } else { v };
    format!("{v:.decimals$}")
}

/// A log10 tick as a power of ten ("1e-3", "0.01", "10").
pub fn power_text(log10: f64) -> String {
    let p = log10.round();
    if (log10 - p).abs() < 1e-9 && !(-2.0..=3.0).contains(&p) {
        format!("1e{p:.0}")
    } else {
        let v = 10f64.powf(log10);
        let s = format!("{v:.3}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    }
}

impl Panel {
    /// NDC of a data point.
    pub fn to_ndc(&self, x: f64, y: f64) -> [f64; 2] {
        let u = self.axes.ndc(x, y);
        let [x0, y0, x1, y1] = self.rect_ndc;
        [
            x0 + (u[0] + 1.0) / 2.0 * (x1 - x0),
            y0 + (u[1] + 1.0) / 2.0 * (y1 - y0),
        ]
    }

    /// Data point under an NDC position (inverse of `to_ndc`).
    pub fn from_ndc(&self, ndc: [f64; 2]) -> [f64; 2] {
        let [x0, y0, x1, y1] = self.rect_ndc;
        self.axes.data([
            2.0 * (ndc[0] - x0) / (x1 - x0) - 1.0,
            2.0 * (ndc[1] - y0) / (y1 - y0) - 1.0,
        ])
    }

    /// Whether an NDC position lies inside the panel.
    pub fn contains(&self, ndc: [f64; 2]) -> bool {
        let [x0, y0, x1, y1] = self.rect_ndc;
        (x0..=x1).contains(&ndc[0]) && (y0..=y1).contains(&ndc[1])
    }

    /// Column-major matrix taking data (x, y, 0) to clip space inside the panel.
    pub fn clip_from_data(&self) -> [f32; 16] {
        let [x0, y0, x1, y1] = self.rect_ndc;
        let (ax, ay) = (self.axes.x, self.axes.y);
        let sx = (x1 - x0) / (ax.hi - ax.lo);
        let sy = (y1 - y0) / (ay.hi - ay.lo);
        let mut m = [0f32; 16];
        m[0] = sx as f32;
        m[5] = sy as f32;
        m[12] = (x0 - ax.lo * sx) as f32;
        m[13] = (y0 - ay.lo * sy) as f32;
        m[14] = 0.5;
        m[15] = 1.0;
        m
    }

    /// A point of the panel in NDC with z = 0 (for meshes drawn in NDC).
    pub fn point(&self, x: f64, y: f64) -> [f64; 3] {
        let p = self.to_ndc(x, y);
        [p[0], p[1], 0.0]
    }

    /// The frame, grid lines at the ticks and the tick labels.
    pub fn decorate(&self, m: &mut Mesh, style: &TickStyle) -> Vec<Label> {
        let [x0, y0, x1, y1] = self.rect_ndc;
        let mut labels = Vec::new();
        let (ax, ay) = (self.axes.x, self.axes.y);
        let xs = ticks(ax, style.x_ticks);
        let x_step = crate::plot::nice_step(ax.hi - ax.lo, style.x_ticks);
        for x in &xs {
            let n = self.to_ndc(*x, ay.lo)[0];
            m.line([n, y0, 0.0], [n, y1, 0.0], GRID);
            if style.x_labels {
                let (l, t) = pct([n, y0]);
                labels.push(Label {
                    left_pct: l,
                    top_pct: t,
                    text: tick_text(*x, x_step),
                    anchor: Anchor::Below,
                });
            }
        }
        let ys = if style.y_log10 {
            log_ticks(ay, style.y_ticks)
        } else {
            ticks(ay, style.y_ticks)
        };
        let y_step = crate::plot::nice_step(ay.hi - ay.lo, style.y_ticks);
        for y in &ys {
            let n = self.to_ndc(ax.lo, *y)[1];
            m.line([x0, n, 0.0], [x1, n, 0.0], GRID);
            if style.y_labels {
                let (l, t) = pct([x0, n]);
                labels.push(Label {
                    left_pct: l,
                    top_pct: t,
                    text: if style.y_log10 {
                        power_text(*y)
                    } else {
                        tick_text(*y, y_step)
                    },
                    anchor: Anchor::Left,
                });
            }
        }
        m.polyline(
            &[
                [x0, y0, 0.0],
                [x1, y0, 0.0],
                [x1, y1, 0.0],
                [x0, y1, 0.0],
                [x0, y0, 0.0],
            ],
            FRAME,
        );
        labels
    }

    /// Data units per CSS pixel along x and y on a `width` x `height` canvas.
    pub fn units_per_px(&self, width: f64, height: f64) -> (f64, f64) {
        let [x0, y0, x1, y1] = self.rect_ndc;
        (
            (self.axes.x.hi - self.axes.x.lo) / ((x1 - x0) / 2.0 * width),
            (self.axes.y.hi - self.axes.y.lo) / ((y1 - y0) / 2.0 * height),
        )
    }

    /// A label in the panel's top-left corner.
    pub fn title(&self, text: impl Into<String>) -> Label {
        let (l, t) = pct([self.rect_ndc[0], self.rect_ndc[3]]);
        Label {
            left_pct: l,
            top_pct: t,
            text: text.into(),
            anchor: Anchor::Corner,
        }
    }
}

/// The x axis's title, centred under the tick labels at the bottom of a canvas
/// `height_px` tall.
pub fn x_title(text: impl Into<String>, height_px: f64) -> Label {
    Label {
        left_pct: 50.0,
        top_pct: 100.0 - 100.0 * 14.0 / height_px.max(1.0),
        text: text.into(),
        anchor: Anchor::Below,
    }
}

/// Ticks of a log10 axis: whole decades when the range spans at least one, else the
/// linear ticks of the log values.
pub fn log_ticks(r: Range, target: usize) -> Vec<f64> {
    if r.hi - r.lo >= 1.0 {
        let step = crate::plot::nice_step(r.hi - r.lo, target).max(1.0).round();
        ticks(r, target)
            .into_iter()
            .filter(|v| (v / step - (v / step).round()).abs() < 1e-9)
            .collect()
    } else {
        ticks(r, target)
    }
}

/// Inner rectangle of the canvas in NDC after margins given in pixels (left, right,
/// top, bottom) of a `width` x `height` canvas.
pub fn inset(width: f64, height: f64, margins_px: [f64; 4]) -> [f64; 4] {
    let (w, h) = (width.max(1.0), height.max(1.0));
    let [l, r, t, b] = margins_px;
    [
        -1.0 + 2.0 * l / w,
        -1.0 + 2.0 * b / h,
        1.0 - 2.0 * r / w,
        1.0 - 2.0 * t / h,
    ]
}

/// Dashed polyline: segments of `dash` (NDC units of arc length) drawn, then skipped.
pub fn dashed(m: &mut Mesh, points: &[[f64; 3]], dash: f64, rgba: [f32; 4]) {
    let mut along = 0.0;
    for w in points.windows(2) {
        let len = ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt();
        let on = ((along / dash) as i64) % 2 == 0;
        if on {
            m.line(w[0], w[1], rgba);
        }
        along += len;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn panel() -> Panel {
        Panel {
            axes: Axes {
                x: Range { lo: 0.0, hi: 2.0 },
                y: Range { lo: -1.0, hi: 1.0 },
            },
            rect_ndc: [-0.5, 0.0, 0.5, 0.8],
        }
    }

    #[test]
    fn data_round_trips_and_the_matrix_agrees() {
        let p = panel();
        let n = p.to_ndc(1.5, 0.25);
        let d = p.from_ndc(n);
        assert!((d[0] - 1.5).abs() < 1e-12 && (d[1] - 0.25).abs() < 1e-12);
        assert_eq!(p.to_ndc(0.0, -1.0), [-0.5, 0.0]);
        assert_eq!(p.to_ndc(2.0, 1.0), [0.5, 0.8]);
        let m = p.clip_from_data();
        let (cx, cy) = (
            m[0] as f64 * 1.5 + m[12] as f64,
            m[5] as f64 * 0.25 + m[13] as f64,
        );
        assert!((cx - n[0]).abs() < 1e-6 && (cy - n[1]).abs() < 1e-6);
        assert!(p.contains(n) && !p.contains([0.9, 0.5]));
        // The panel spans 1.0 x 0.8 NDC: 500 x 200 pixels of a 1000 x 500 canvas.
        let (ux, uy) = p.units_per_px(1000.0, 500.0);
        assert!((ux - 2.0 / 500.0).abs() < 1e-12 && (uy - 2.0 / 200.0).abs() < 1e-12);
    }

    #[test]
    fn ticks_are_labelled_at_their_grid_lines() {
        let p = panel();
        let mut m = Mesh::default();
        let labels = p.decorate(&mut m, &TickStyle::default());
        let below: Vec<&Label> = labels
            .iter()
            .filter(|l| l.anchor == Anchor::Below)
            .collect();
        assert!(below.iter().any(|l| l.text == "1.0"));
        // x = 1.0 sits at NDC 0 -> 50 % of the canvas; the bottom edge at NDC 0 -> 50 %.
        let one = below.iter().find(|l| l.text == "1.0").unwrap();
        assert!((one.left_pct - 50.0).abs() < 1e-9 && (one.top_pct - 50.0).abs() < 1e-9);
        let left: Vec<&str> = labels
            .iter()
            .filter(|l| l.anchor == Anchor::Left)
            .map(|l| l.text.as_str())
            .collect();
        assert!(left.contains(&"0.0") && left.contains(&"-1.0"), "{left:?}");
        // Every line stays inside the panel.
        for v in &m.lines {
            assert!(v.pos[0] >= -0.5 - 1e-6 && v.pos[0] <= 0.5 + 1e-6);
            assert!(v.pos[1] >= -1e-6 && v.pos[1] <= 0.8 + 1e-6);
        }
        assert!(one.html().contains("translate(-50%,0)"));
    }

    #[test]
    fn tick_and_power_texts() {
        assert_eq!(tick_text(0.5, 0.1), "0.5");
        assert_eq!(tick_text(2.0, 1.0), "2");
        assert_eq!(tick_text(-1e-17, 0.2), "0.0");
        assert_eq!(tick_text(0.25, 0.05), "0.25");
        assert_eq!(power_text(-3.0), "1e-3");
        assert_eq!(power_text(-1.0), "0.1");
        assert_eq!(power_text(1.0), "10");
        assert_eq!(power_text(5.0), "1e5");
        let decades = log_ticks(Range { lo: -4.3, hi: -0.2 }, 4);
        assert!(
            decades.iter().all(|v| (v - v.round()).abs() < 1e-9),
            "{decades:?}"
        );
        assert!(!decades.is_empty());
    }

    #[test]
    fn inset_keeps_pixel_margins() {
        let r = inset(1000.0, 500.0, [50.0, 10.0, 20.0, 25.0]);
        assert_eq!(r, [-0.9, -0.9, 0.98, 0.92]);
    }

    #[test]
    fn dashes_skip_every_other_stretch() {
        let pts: Vec<[f64; 3]> = (0..=100).map(|i| [i as f64 * 0.01, 0.0, 0.0]).collect();
        let mut m = Mesh::default();
        dashed(&mut m, &pts, 0.1, [1.0; 4]);
        let drawn = m.lines.len() / 2;
        assert!((45..=55).contains(&drawn), "{drawn} of 100 segments drawn");
    }
}
