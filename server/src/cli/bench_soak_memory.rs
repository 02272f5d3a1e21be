//! `dammp bench soak`'s memory verdict: does the server's resident memory grow the way a
//! leak does?
//!
//! A leak grows with the work served, so it shows as growth that goes on through the
//! whole run. Allocator arenas and caches fill in steps instead: a new worker thread or
//! a burst of concurrent throws lifts the resident size once, and it stays there. The
//! run after its first tenth (the warm-up) is cut into three equal windows; memory is
//! called flat unless the peak of each window is above the previous window's by more
//! than half the allowance (10 % of the first window's peak, at least 16 MB). One step,
//! however late, passes; steady growth of the allowance over the run fails.

use serde::Serialize;

/// One sample of the server process: seconds since the mixed phase began, resident
/// memory in kB, open files.
pub type Sample = (f64, u64, usize);

/// What the samples say about memory.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MemoryTrend {
    /// Peak resident memory (kB) in each of the three windows after the warm-up.
    pub window_peaks_kb: [u64; 3],
    /// Growth (kB) between consecutive windows that counts as a step of a leak.
    pub step_allowance_kb: u64,
    /// Both steps above the allowance: sustained growth.
    pub sustained_growth: bool,
}

/// Reads the trend from samples taken over `wall` seconds.
pub fn memory_trend(samples: &[Sample], wall: f64) -> MemoryTrend {
    let warm = 0.1 * wall;
    let width = (wall - warm) / 3.0;
    let mut peaks = [0u64; 3];
    for &(t, rss, _) in samples.iter().filter(|s| s.0 >= warm) {
        let w = (((t - warm) / width) as usize).min(2);
        peaks[w] = peaks[w].max(rss);
    }
    // A window without a sample (a very short run) holds its predecessor's peak.
    for w in 1..3 {
        if peaks[w] == 0 {
            peaks[w] = peaks[w - 1];
        }
    }
    let allowance = ((0.1 * peaks[0] as f64) as u64).max(16 * 1024);
    let step = allowance / 2;
    let sustained = peaks[1] > peaks[0] + step && peaks[2] > peaks[1] + step;
    MemoryTrend {
        window_peaks_kb: peaks,
        step_allowance_kb: step,
        sustained_growth: sustained,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Samples every 0.25 s over `wall` seconds, resident memory from `rss(t)` in kB.
    fn run(wall: f64, rss: impl Fn(f64) -> f64) -> Vec<Sample> {
        (0..(wall * 4.0) as usize)
            .map(|i| {
                let t = i as f64 * 0.25;
                (t, rss(t) as u64, 20)
            })
            .collect()
    }

    #[test]
    fn flat_memory_with_noise_is_flat() {
        let s = run(9.0, |t| 96_000.0 + 2_000.0 * (3.0 * t).sin());
        let m = memory_trend(&s, 9.0);
        assert!(!m.sustained_growth, "{m:?}");
        assert_eq!(m.step_allowance_kb, 8 * 1024);
    }

    #[test]
    fn one_late_step_is_an_arena_not_a_leak() {
        // 96 MB, then 127 MB for the last second (what a new allocator arena looks like).
        let s = run(9.0, |t| if t < 8.0 { 96_000.0 } else { 127_000.0 });
        let m = memory_trend(&s, 9.0);
        assert_eq!(m.window_peaks_kb, [96_000, 96_000, 127_000]);
        assert!(!m.sustained_growth, "{m:?}");
    }

    #[test]
    fn steady_growth_is_a_leak() {
        // 4 MB a second: 32 MB over the run, about 11 MB a window.
        let s = run(9.0, |t| 96_000.0 + 4_096.0 * t);
        let m = memory_trend(&s, 9.0);
        assert!(m.sustained_growth, "{m:?}");
        // The same leak in a long soak is caught at a far smaller rate.
        let s = run(300.0, |t| 200_000.0 + 150.0 * t);
        assert!(memory_trend(&s, 300.0).sustained_growth);
        let s = run(300.0, |t| 200_000.0 + 40.0 * t);
        assert!(!memory_trend(&s, 300.0).sustained_growth);
    }

    #[test]
    fn a_run_too_short_for_every_window_reads_as_flat() {
        let m = memory_trend(&[(0.5, 90_000, 10)], 1.0);
        assert_eq!(m.window_peaks_kb, [0, 90_000, 90_000]);
        assert!(!m.sustained_growth);
    }
}
