//! Matrix products of the fused MLP on the `gemm` crate's kernels (the ones candle's
//! CPU backend calls), with the work split into one column (or row) block per thread of
//! the learning pool, and a row-sweep kernel for products of up to four rows.
//!
//! Each output element is computed by exactly one thread, in the same order whatever
//! the split, so a product is deterministic for a given machine and thread count.
//!
//! The workspace denies `unsafe`; this module is the one exception, for the `gemm`
//! crate's raw-pointer entry point. Every call is preceded by a bounds check of all
//! three operands, and parallel calls write disjoint blocks of the output.

#![allow(unsafe_code)]

use rayon::prelude::*;

use super::pool;
use super::simd::vectorized;

/// A read-only matrix: element (i, j) is `data[i * rs + j * cs]`.
#[derive(Debug, Clone, Copy)]
pub struct View<'a> {
    pub data: &'a [f32],
    pub rs: usize,
    pub cs: usize,
}

impl<'a> View<'a> {
    /// A row-major matrix with `cols` columns.
    pub fn rows(data: &'a [f32], cols: usize) -> Self {
        Self {
            data,
            rs: cols,
            cs: 1,
        }
    }

    /// The transpose of a row-major matrix with `cols` columns.
    pub fn transposed(data: &'a [f32], cols: usize) -> Self {
        Self {
            data,
            rs: 1,
            cs: cols,
        }
    }

    fn fits(&self, rows: usize, cols: usize) -> bool {
        rows == 0 || cols == 0 || (rows - 1) * self.rs + (cols - 1) * self.cs < self.data.len()
    }
}

/// Products below this many multiply-adds run on one thread.
const PARALLEL_MIN: usize = 1 << 16;

/// `c` (m x n, row-major) = a (m x k) b (k x n), or `c += a b` with `accumulate`.
pub fn matmul(m: usize, n: usize, k: usize, a: View, b: View, c: &mut [f32], accumulate: bool) {
    assert!(
        a.fits(m, k) && b.fits(k, n) && c.len() >= m * n,
        "matmul {m}x{k} by {k}x{n}: operand too small"
    );
    if m == 0 || n == 0 {
        return;
    }
    if k == 0 {
        if !accumulate {
            c[..m * n].fill(0.0);
        }
        return;
    }
    if m <= SMALL && b.cs == 1 {
        return small_rows(m, n, k, a, b, c, accumulate);
    }
    let parts = if m * n * k >= PARALLEL_MIN {
        pool::threads().min(n.max(m) / 16).max(1)
    } else {
        1
    };
    let c_addr = c.as_mut_ptr() as usize;
    // Row blocks share the right operand's packing and win unless the output is much
    // wider than tall (timed on the paper's layer shapes on a 2-core machine).
    let split_n = n >= 2 * m;
    let len = if split_n { n } else { m };
    pool::for_each_part(parts, |p| {
        let (lo, hi) = (p * len / parts, (p + 1) * len / parts);
        if lo == hi {
            return;
        }
        let c = c_addr as *mut f32;
        // SAFETY: the views were bounds-checked above; the parts write disjoint
        // column (or row) blocks of c.
        unsafe {
            if split_n {
                kernel(
                    m,
                    hi - lo,
                    k,
                    c.add(lo),
                    n,
                    a.data.as_ptr(),
                    a.rs,
                    a.cs,
                    b.data.as_ptr().add(lo * b.cs),
                    b.rs,
                    b.cs,
                    accumulate,
                );
            } else {
                kernel(
                    hi - lo,
                    n,
                    k,
                    c.add(lo * n),
                    n,
                    a.data.as_ptr().add(lo * a.rs),
                    a.rs,
                    a.cs,
                    b.data.as_ptr(),
                    b.rs,
                    b.cs,
                    accumulate,
                );
            }
        }
    });
}

/// One block on the calling thread.
#[allow(clippy::too_many_arguments)]
unsafe fn kernel(
    m: usize,
    n: usize,
    k: usize,
    c: *mut f32,
    ldc: usize,
    a: *const f32,
    a_rs: usize,
    a_cs: usize,
    b: *const f32,
    b_rs: usize,
    b_cs: usize,
    accumulate: bool,
) {
    gemm::gemm(
        m,
        n,
        k,
        c,
        1,
        ldc as isize,
        accumulate,
        a,
        a_cs as isize,
        a_rs as isize,
        b,
        b_cs as isize,
        b_rs as isize,
        1.0,
        1.0,
        false,
        false,
        false,
        gemm::Parallelism::None,
    );
}

/// Rows of a few-row product that [`small_rows`] takes.
const SMALL: usize = 4;

/// Up to [`SMALL`] rows times a row-major matrix (b.cs == 1): each output row is a
/// sum of b's rows scaled by the input's entries, one sweep of b for all rows, with
/// the output columns split across the pool.
fn small_rows(m: usize, n: usize, k: usize, a: View, b: View, c: &mut [f32], accumulate: bool) {
    let x: Vec<f32> = (0..m)
        .flat_map(|i| (0..k).map(move |p| (i, p)))
        .map(|(i, p)| a.data[i * a.rs + p * a.cs])
        .collect();
    let parts = if n * k >= PARALLEL_MIN {
        pool::threads().min(n / 64).max(1)
    } else {
        1
    };
    let chunk = n.div_ceil(parts).div_ceil(8) * 8;
    let blocks: Vec<(usize, usize)> = (0..n)
        .step_by(chunk)
        .map(|lo| (lo, (lo + chunk).min(n)))
        .collect();
    let mut out: Vec<Vec<f32>> = vec![Vec::new(); blocks.len()];
    pool::install(|| {
        out.par_iter_mut().zip(&blocks).for_each(|(o, &(lo, hi))| {
            o.resize(m * (hi - lo), 0.0);
            axpy_rows(&x, m, k, &b.data[lo..], b.rs, hi - lo, o);
        })
    });
    for (o, &(lo, hi)) in out.iter().zip(&blocks) {
        for i in 0..m {
            let dst = &mut c[i * n + lo..i * n + hi];
            let src = &o[i * (hi - lo)..(i + 1) * (hi - lo)];
            if accumulate {
                dst.iter_mut().zip(src).for_each(|(d, s)| *d += *s);
            } else {
                dst.copy_from_slice(src);
            }
        }
    }
}

vectorized! {
    /// out[i, j] = sum over p of x[i, p] b[p, j] for m <= 4 rows of x (m x k) and the
    /// `width` columns of b starting at `b[0]` (row stride `rs`); out is m x width.
    fn axpy_rows<'a>(x: &'a [f32], m: usize, k: usize, b: &'a [f32], rs: usize, width: usize, out: &'a mut [f32]) {
        out.fill(0.0);
        for p in 0..k {
            let row = &b[p * rs..p * rs + width];
            for i in 0..m {
                let s = x[i * k + p];
                let o = &mut out[i * width..(i + 1) * width];
                for (d, w) in o.iter_mut().zip(row) {
                    *d += s * *w;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn naive(m: usize, n: usize, k: usize, a: View, b: View) -> Vec<f64> {
        let mut c = vec![0.0; m * n];
        for i in 0..m {
            for j in 0..n {
                for p in 0..k {
                    c[i * n + j] +=
                        a.data[i * a.rs + p * a.cs] as f64 * b.data[p * b.rs + j * b.cs] as f64;
                }
            }
        }
        c
    }

    #[test]
    fn products_match_the_definition_for_every_layout_and_size() {
        let val = |i: usize| ((i * 7919 % 997) as f32) / 997.0 - 0.5;
        for &(m, n, k) in &[
            (1, 70, 33),
            (2, 300, 260),
            (3, 5, 7),
            (40, 300, 260),
            (300, 40, 260),
            (64, 64, 0),
        ] {
            let a_rows: Vec<f32> = (0..m * k).map(val).collect();
            let w: Vec<f32> = (0..n * k).map(|i| val(i + 5)).collect();
            let b_rows: Vec<f32> = (0..k * n).map(|i| val(i + 11)).collect();
            let a_t: Vec<f32> = (0..k * m).map(|i| a_rows[(i % m) * k + i / m]).collect();
            let cases = [
                (View::rows(&a_rows, k), View::transposed(&w, k)),
                (View::rows(&a_rows, k), View::rows(&b_rows, n)),
                (View::transposed(&a_t, m), View::rows(&b_rows, n)),
            ];
            for (a, b) in cases {
                let want = naive(m, n, k, a, b);
                let mut c = vec![0.5f32; m * n];
                matmul(m, n, k, a, b, &mut c, false);
                let mut acc = vec![0.5f32; m * n];
                matmul(m, n, k, a, b, &mut acc, true);
                for i in 0..m * n {
                    assert!((c[i] as f64 - want[i]).abs() < 1e-4, "{m}x{n}x{k} at {i}");
                    assert!(
                        (acc[i] as f64 - want[i] - 0.5).abs() < 1e-4,
                        "accumulate {m}x{n}x{k}"
                    );
                }
            }
        }
    }
}
