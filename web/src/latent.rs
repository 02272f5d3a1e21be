//! The latent-space scatter: bounds of the projected codes and a uniform grid that
//! finds the point under the cursor among up to 90 000 in constant expected time.

use crate::plot::{Axes, Range};

/// Points of the scatter in data coordinates with a bucket grid over their bounds.
#[derive(Debug, Clone, PartialEq)]
pub struct PointIndex {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub axes: Axes,
    cells: usize,
    buckets: Vec<Vec<u32>>,
}

impl PointIndex {
    /// Indexes the points on a `cells` x `cells` grid (about 4 points per cell is
    /// typical; 150 cells for 90 000 points).
    pub fn new(x: Vec<f64>, y: Vec<f64>) -> Self {
        let n = x.len().min(y.len());
        let rx = Range::of(x[..n].iter().copied()).unwrap_or(Range { lo: -1.0, hi: 1.0 });
        let ry = Range::of(y[..n].iter().copied()).unwrap_or(Range { lo: -1.0, hi: 1.0 });
        let axes = Axes {
            x: rx.padded(0.05),
            y: ry.padded(0.05),
        };
        let cells = ((n as f64 / 4.0).sqrt().ceil() as usize).clamp(1, 512);
        let mut idx = Self {
            x,
            y,
            axes,
            cells,
            buckets: vec![Vec::new(); cells * cells],
        };
        for i in 0..n {
            if let Some(c) = idx.cell_of(idx.x[i], idx.y[i]) {
                idx.buckets[c.1 * cells + c.0].push(i as u32);
            }
        }
        idx
    }

    fn cell_of(&self, x: f64, y: f64) -> Option<(usize, usize)> {
        let (u, v) = (self.axes.x.unit(x), self.axes.y.unit(y));
        if !(0.0..=1.0).contains(&u) || !(0.0..=1.0).contains(&v) {
            return None;
        }
        let c = |t: f64| ((t * self.cells as f64) as usize).min(self.cells - 1);
        Some((c(u), c(v)))
    }

    /// The point nearest to (x, y) within `radius` (data units, measured after scaling
    /// x by `x_scale` so that the radius is round on screen), if any.
    pub fn nearest(&self, x: f64, y: f64, radius: f64, x_scale: f64) -> Option<usize> {
        let cw = (self.axes.x.hi - self.axes.x.lo) / self.cells as f64;
        let ch = (self.axes.y.hi - self.axes.y.lo) / self.cells as f64;
        let reach_x = (radius / x_scale / cw).ceil() as i64;
        let reach_y = (radius / ch).ceil() as i64;
        let cu = ((self.axes.x.unit(x) * self.cells as f64).floor()) as i64;
        let cv = ((self.axes.y.unit(y) * self.cells as f64).floor()) as i64;
        let mut best: Option<(f64, usize)> = None;
        for j in (cv - reach_y).max(0)..=(cv + reach_y).min(self.cells as i64 - 1) {
            for i in (cu - reach_x).max(0)..=(cu + reach_x).min(self.cells as i64 - 1) {
                for &p in &self.buckets[j as usize * self.cells + i as usize] {
                    let p = p as usize;
                    let d = ((self.x[p] - x) * x_scale).hypot(self.y[p] - y);
                    if d <= radius && best.is_none_or(|b| d < b.0) {
                        best = Some((d, p));
                    }
                }
            }
        }
        best.map(|b| b.1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    fn brute(x: &[f64], y: &[f64], qx: f64, qy: f64, r: f64, s: f64) -> Option<usize> {
        let mut best: Option<(f64, usize)> = None;
        for i in 0..x.len() {
            let d = ((x[i] - qx) * s).hypot(y[i] - qy);
            if d <= r && best.is_none_or(|b| d < b.0) {
                best = Some((d, i));
            }
        }
        best.map(|b| b.1)
    }

    #[test]
    fn grid_lookup_matches_brute_force() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let n = 5000;
        let x: Vec<f64> = (0..n).map(|_| rng.random_range(-3.0..5.0)).collect();
        let y: Vec<f64> = (0..n).map(|_| rng.random::<f64>().powi(3) * 2.0).collect();
        let idx = PointIndex::new(x.clone(), y.clone());
        for _ in 0..500 {
            let (qx, qy) = (rng.random_range(-3.5..5.5), rng.random_range(-0.2..2.2));
            let r = rng.random_range(0.001..0.3);
            let s = rng.random_range(0.3..3.0);
            assert_eq!(idx.nearest(qx, qy, r, s), brute(&x, &y, qx, qy, r, s));
        }
    }

    #[test]
    fn empty_and_single_point_sets() {
        let idx = PointIndex::new(vec![], vec![]);
        assert_eq!(idx.nearest(0.0, 0.0, 1.0, 1.0), None);
        let one = PointIndex::new(vec![2.0], vec![3.0]);
        assert_eq!(one.nearest(2.1, 3.0, 0.2, 1.0), Some(0));
        assert_eq!(one.nearest(2.5, 3.0, 0.2, 1.0), None);
    }
}
