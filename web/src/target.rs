//! Throw targets picked on the floor: polar coordinates and the range check the page
//! applies before asking the server (which checks again).

/// Where the page lets an operator aim.
#[derive(Debug, Clone, PartialEq)]
pub struct TargetRangeConfig {
    /// Polar distance limits from the arm's base axis, metres. Defaults are the
    /// planner's default dataset range (`dammp plan --r-min 1.0 --r-max 2.5`), so the
    /// learned models have seen throws like it.
    pub r_min_m: f64,
    pub r_max_m: f64,
    /// Largest |angle| from the +x throwing direction, radians. Joint 1 turns the whole
    /// throw; +-90 degrees keeps targets in front of the table.
    pub angle_max_rad: f64,
}

impl Default for TargetRangeConfig {
    fn default() -> Self {
        Self {
            r_min_m: dammp_shared::vocab::PLAN_RANGE_M.0,
            r_max_m: dammp_shared::vocab::PLAN_RANGE_M.1,
            angle_max_rad: std::f64::consts::FRAC_PI_2,
        }
    }
}

pub use dammp_shared::target::Target;

/// Why a floor spot cannot be picked as a target: outside the throwable range (the
/// server's own check, [`dammp_shared::target`]), or outside the page's pick range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PickError {
    #[error("{0}")]
    Throwable(#[from] dammp_shared::target::TargetError),
    #[error("{r_m:.2} m is closer than the nearest target distance {r_min_m:.2} m")]
    TooClose { r_m: f64, r_min_m: f64 },
    #[error("{r_m:.2} m is farther than the largest target distance {r_max_m:.2} m")]
    TooFar { r_m: f64, r_max_m: f64 },
    #[error("angle {angle_deg:.0} deg is outside +-{max_deg:.0} deg of the throwing direction")]
    BadAngle { angle_deg: f64, max_deg: f64 },
}

impl TargetRangeConfig {
    /// Accepts the point as a target or says why not: the pick range first (its
    /// reasons are the page's), then the throwable range every caller checks.
    pub fn check(&self, xy_m: [f64; 2]) -> Result<Target, PickError> {
        if !(xy_m[0].is_finite() && xy_m[1].is_finite()) {
            return Err(dammp_shared::target::TargetError::NotFinite.into());
        }
        let r_m = xy_m[0].hypot(xy_m[1]);
        let angle_rad = xy_m[1].atan2(xy_m[0]);
        if r_m < self.r_min_m {
            return Err(PickError::TooClose {
                r_m,
                r_min_m: self.r_min_m,
            });
        }
        if r_m > self.r_max_m {
            return Err(PickError::TooFar {
                r_m,
                r_max_m: self.r_max_m,
            });
        }
        if angle_rad.abs() > self.angle_max_rad {
            return Err(PickError::BadAngle {
                angle_deg: angle_rad.to_degrees(),
                max_deg: self.angle_max_rad.to_degrees(),
            });
        }
        Ok(Target::from_xy(xy_m)?)
    }
}

/// `n` targets for a batch of throws, spread uniformly over distances `r_m` and
/// angles within +-`angle_max_rad`, from a seeded generator (the same seed gives the
/// same batch). Draws outside the throwable range (a range reaching past it) are left
/// out.
pub fn batch_targets(n: usize, seed: u64, r_m: (f64, f64), angle_max_rad: f64) -> Vec<Target> {
    // splitmix64: a small, well-mixed generator; 53 bits per uniform draw.
    let mut state = seed ^ 0x9E37_79B9_7F4A_7C15;
    let mut uniform = || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .filter_map(|_| {
            let r = r_m.0 + (r_m.1 - r_m.0) * uniform();
            let a = angle_max_rad * (2.0 * uniform() - 1.0);
            Target::from_xy([r * a.cos(), r * a.sin()]).ok()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn range_limits_are_inclusive_and_reasons_are_specific() {
        let c = TargetRangeConfig::default();
        assert!(c.check([1.0, 0.0]).is_ok());
        assert!(c.check([2.5, 0.0]).is_ok());
        assert!(matches!(
            c.check([0.5, 0.0]),
            Err(PickError::TooClose { .. })
        ));
        assert!(matches!(c.check([2.0, 2.0]), Err(PickError::TooFar { .. })));
        assert!(matches!(
            c.check([-1.5, 0.1]),
            Err(PickError::BadAngle { .. })
        ));
        assert!(matches!(
            c.check([f64::NAN, 0.0]),
            Err(PickError::Throwable(_))
        ));
        let wide = TargetRangeConfig {
            r_min_m: 0.1,
            r_max_m: 5.0,
            angle_max_rad: 3.2,
        };
        assert!(matches!(
            wide.check([4.0, 0.0]),
            Err(PickError::Throwable(_))
        ));
        let msg = c.check([3.0, 0.0]).unwrap_err().to_string();
        assert!(msg.contains("3.00 m") && msg.contains("2.50 m"), "{msg}");
    }

    #[test]
    fn batch_targets_stay_in_range_and_repeat_by_seed() {
        let cfg = TargetRangeConfig::default();
        let band = dammp_shared::vocab::EVALUATION_RANGE_M;
        let a = batch_targets(200, 7, band, 0.5);
        assert_eq!(a.len(), 200);
        for t in &a {
            assert!((band.0..=band.1).contains(&t.r_m()), "{t:?}");
            assert!(t.angle_rad().abs() <= 0.5 + 1e-12);
            assert!(cfg.check(t.xy()).is_ok());
        }
        assert_eq!(a, batch_targets(200, 7, band, 0.5));
        assert_ne!(a[0], batch_targets(1, 8, band, 0.5)[0]);
        let spread = a.iter().map(|t| t.r_m()).fold(f64::INFINITY, f64::min);
        assert!(spread < 1.55, "distances cover the range");
    }
}
