//! Colour maps: a perceptually ordered ramp for continuous values (target distance in
//! the latent view) and a fixed palette for categories (methods, backends, joints).

/// Control points of the ramp (dark blue, teal, green, yellow), evenly spaced in [0, 1];
/// close to matplotlib's viridis.
const RAMP: [[f32; 3]; 5] = [
    [0.267, 0.005, 0.329],
    [0.229, 0.322, 0.546],
    [0.128, 0.567, 0.551],
    [0.369, 0.789, 0.383],
    [0.993, 0.906, 0.144],
];

/// Colour of `t` in [0, 1] (clamped) on the ramp, piecewise linear.
pub fn ramp(t: f64) -> [f32; 3] {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (RAMP.len() - 1) as f64;
    let i = (x.floor() as usize).min(RAMP.len() - 2);
    let f = (x - i as f64) as f32;
    let (a, b) = (RAMP[i], RAMP[i + 1]);
    [
        a[0] + (b[0] - a[0]) * f,
        a[1] + (b[1] - a[1]) * f,
        a[2] + (b[2] - a[2]) * f,
    ]
}

/// Colour of `v` on the ramp over [lo, hi].
pub fn ramp_in(v: f64, lo: f64, hi: f64) -> [f32; 3] {
    ramp(if hi > lo { (v - lo) / (hi - lo) } else { 0.5 })
}

/// Distinct colours for up to eight categories (cycled after that).
pub fn category(i: usize) -> [f32; 3] {
    const P: [[f32; 3]; 8] = [
        [0.12, 0.47, 0.71],
        [1.00, 0.50, 0.05],
        [0.17, 0.63, 0.17],
        [0.84, 0.15, 0.16],
        [0.58, 0.40, 0.74],
        [0.55, 0.34, 0.29],
        [0.89, 0.47, 0.76],
        [0.74, 0.74, 0.13],
    ];
    P[i % P.len()]
}

/// CSS `rgb(..)` of a colour, for HTML legends next to the canvas.
pub fn css(c: [f32; 3]) -> String {
    let b = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    format!("rgb({},{},{})", b(c[0]), b(c[1]), b(c[2]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ramp_hits_control_points_and_clamps() {
        let close = |a: [f32; 3], b: [f32; 3]| (0..3).all(|k| (a[k] - b[k]).abs() < 1e-6);
        assert!(close(ramp(0.0), RAMP[0]));
        assert!(close(ramp(1.0), RAMP[4]));
        assert!(close(ramp(0.5), RAMP[2]));
        assert_eq!(ramp(-3.0), RAMP[0]);
        assert_eq!(ramp(f64::NAN), RAMP[0]);
        let mid = ramp(0.125);
        for k in 0..3 {
            assert!((mid[k] - (RAMP[0][k] + RAMP[1][k]) / 2.0).abs() < 1e-6);
        }
    }

    #[test]
    fn ramp_brightness_increases() {
        let lum = |c: [f32; 3]| 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
        let mut last = -1.0;
        for i in 0..=20 {
            let l = lum(ramp(i as f64 / 20.0));
            assert!(l > last);
            last = l;
        }
        assert_eq!(ramp_in(2.0, 1.0, 3.0), ramp(0.5));
    }

    #[test]
    fn css_formats_bytes() {
        assert_eq!(css([1.0, 0.0, 0.5]), "rgb(255,0,128)");
        assert_ne!(category(0), category(1));
    }
}
