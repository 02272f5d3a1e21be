//! 2-D plot scaling: data ranges with padding, "nice" tick steps, and the mapping from
//! data coordinates to a panel's normalised device coordinates.

/// A closed interval of data values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    pub lo: f64,
    pub hi: f64,
}

impl Range {
    /// Smallest range containing every finite value, or None if there is none.
    pub fn of(values: impl IntoIterator<Item = f64>) -> Option<Range> {
        let mut r: Option<Range> = None;
        for v in values.into_iter().filter(|v| v.is_finite()) {
            r = Some(match r {
                None => Range { lo: v, hi: v },
                Some(r) => Range {
                    lo: r.lo.min(v),
                    hi: r.hi.max(v),
                },
            });
        }
        r
    }

    pub fn include(self, v: f64) -> Range {
        if !v.is_finite() {
            return self;
        }
        Range {
            lo: self.lo.min(v),
            hi: self.hi.max(v),
        }
    }

    /// Widened by `frac` of its span on each side; a zero-width range gets +-0.5.
    pub fn padded(self, frac: f64) -> Range {
        let span = self.hi - self.lo;
        if span <= 0.0 {
            return Range {
                lo: self.lo - 0.5,
                hi: self.hi + 0.5,
            };
        }
        Range {
            lo: self.lo - frac * span,
            hi: self.hi + frac * span,
        }
    }

    /// Position of `v` as a fraction of the range (0 at lo, 1 at hi).
    pub fn unit(&self, v: f64) -> f64 {
        (v - self.lo) / (self.hi - self.lo)
    }

    /// Value at fraction `u` of the range.
    pub fn at(&self, u: f64) -> f64 {
        self.lo + u * (self.hi - self.lo)
    }
}

/// Tick step of 1, 2 or 5 times a power of ten giving about `target` ticks over `span`.
pub fn nice_step(span: f64, target: usize) -> f64 {
    let raw = span.abs() / target.max(1) as f64;
    if raw <= 0.0 || !raw.is_finite() {
        return 1.0;
    }
    let p = 10f64.powf(raw.log10().floor());
    let m = raw / p;
    let k = if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    };
    k * p
}

/// Tick values (multiples of the nice step) inside the range.
pub fn ticks(r: Range, target: usize) -> Vec<f64> {
    let step = nice_step(r.hi - r.lo, target);
    let first = (r.lo / step).ceil() as i64;
    let last = (r.hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// A rectangular panel: x, y ranges mapped to NDC [-1, 1] of a viewport.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axes {
    pub x: Range,
    pub y: Range,
}

impl Axes {
    /// NDC of a data point.
    pub fn ndc(&self, x: f64, y: f64) -> [f64; 2] {
        [2.0 * self.x.unit(x) - 1.0, 2.0 * self.y.unit(y) - 1.0]
    }

    /// Data point under an NDC position (inverse of `ndc`).
    pub fn data(&self, ndc: [f64; 2]) -> [f64; 2] {
        [
            self.x.at((ndc[0] + 1.0) / 2.0),
            self.y.at((ndc[1] + 1.0) / 2.0),
        ]
    }

    /// The axes scaled by `factor` (< 1 zooms in) about the data point `at`, which keeps
    /// its place on screen.
    pub fn zoomed(self, at: [f64; 2], factor: f64) -> Axes {
        let z = |r: Range, c: f64| Range {
            lo: c + (r.lo - c) * factor,
            hi: c + (r.hi - c) * factor,
        };
        Axes {
            x: z(self.x, at[0]),
            y: z(self.y, at[1]),
        }
    }

    /// The axes moved by (dx, dy) data units.
    pub fn shifted(self, dx: f64, dy: f64) -> Axes {
        Axes {
            x: Range {
                lo: self.x.lo + dx,
                hi: self.x.hi + dx,
            },
            y: Range {
                lo: self.y.lo + dy,
                hi: self.y.hi + dy,
            },
        }
    }

    /// Same scale on both axes (metres in a landing map): widens the narrower range
    /// about its centre so that one data unit spans the same pixels in x and y.
    pub fn equal_aspect(self, width_px: f64, height_px: f64) -> Axes {
        let sx = (self.x.hi - self.x.lo) / width_px;
        let sy = (self.y.hi - self.y.lo) / height_px;
        let s = sx.max(sy);
        let widen = |r: Range, px: f64| {
            let c = (r.lo + r.hi) / 2.0;
            Range {
                lo: c - s * px / 2.0,
                hi: c + s * px / 2.0,
            }
        };
        Axes {
            x: widen(self.x, width_px),
            y: widen(self.y, height_px),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn range_of_skips_non_finite_and_pads() {
        let r = Range::of([1.0, f64::NAN, -2.0, 3.0]).unwrap();
        assert_eq!(r, Range { lo: -2.0, hi: 3.0 });
        assert_eq!(r.padded(0.1), Range { lo: -2.5, hi: 3.5 });
        assert_eq!(Range::of([f64::NAN]), None);
        assert_eq!(
            Range { lo: 1.0, hi: 1.0 }.padded(0.1),
            Range { lo: 0.5, hi: 1.5 }
        );
    }

    #[test]
    fn nice_steps_are_1_2_5_decades() {
        assert_eq!(nice_step(10.0, 5), 2.0);
        assert_eq!(nice_step(1.0, 4), 0.2);
        assert_eq!(nice_step(700.0, 5), 100.0);
        assert_eq!(nice_step(0.03, 3), 0.01);
        let t: Vec<f64> = ticks(Range { lo: -0.3, hi: 1.05 }, 5)
            .iter()
            .map(|v| (v * 10.0).round() / 10.0)
            .collect();
        assert_eq!(t, vec![-0.2, 0.0, 0.2, 0.4, 0.6, 0.8, 1.0]);
    }

    #[test]
    fn ndc_round_trips_and_maps_corners() {
        let a = Axes {
            x: Range { lo: 0.0, hi: 4.0 },
            y: Range { lo: -1.0, hi: 1.0 },
        };
        assert_eq!(a.ndc(0.0, -1.0), [-1.0, -1.0]);
        assert_eq!(a.ndc(4.0, 1.0), [1.0, 1.0]);
        let d = a.data(a.ndc(1.3, 0.25));
        assert!((d[0] - 1.3).abs() < 1e-12 && (d[1] - 0.25).abs() < 1e-12);
    }

    #[test]
    fn equal_aspect_gives_equal_metres_per_pixel() {
        let a = Axes {
            x: Range { lo: 0.0, hi: 2.0 },
            y: Range { lo: 0.0, hi: 0.5 },
        }
        .equal_aspect(400.0, 300.0);
        let sx = (a.x.hi - a.x.lo) / 400.0;
        let sy = (a.y.hi - a.y.lo) / 300.0;
        assert!((sx - sy).abs() < 1e-12);
        assert!(a.x.lo <= 0.0 && a.x.hi >= 2.0 && a.y.lo <= 0.0 && a.y.hi >= 0.5);
    }

    #[test]
    fn zoom_keeps_the_point_under_the_cursor_and_shift_moves() {
        let a = Axes {
            x: Range { lo: 0.0, hi: 4.0 },
            y: Range { lo: -1.0, hi: 1.0 },
        };
        let at = [1.0, 0.5];
        let z = a.zoomed(at, 0.5);
        assert_eq!(z.ndc(at[0], at[1]), a.ndc(at[0], at[1]));
        assert!(((z.x.hi - z.x.lo) - 2.0).abs() < 1e-12);
        assert_eq!(z.zoomed(at, 2.0), a);
        let s = a.shifted(1.0, -0.5);
        assert_eq!(s.x, Range { lo: 1.0, hi: 5.0 });
        assert_eq!(s.y, Range { lo: -1.5, hi: 0.5 });
    }
}
