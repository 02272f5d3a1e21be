//! A throw's target: the floor point the ring should land on, and the one check every
//! caller (the page, the HTTP API, the command line, reproduce) makes before a target
//! becomes a throw. A [`Target`] exists only inside the throwable range
//! ([`THROW_RANGE_M`]); narrower ranges (the page's pick range, a dataset's or an
//! evaluation's range) are choices made on top of it.

use crate::vocab::THROW_RANGE_M;

/// Why a point or a distance cannot be a target.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum TargetError {
    #[error("target coordinates must be finite numbers")]
    NotFinite,
    #[error("r is a distance and cannot be negative (got {0}); turn with the angle")]
    NegativeDistance(f64),
    #[error("the target angle must be within ±180 degrees (got {0})")]
    Angle(f64),
    #[error("target distance {r:.3} m is outside the throwable range {lo}..{hi} m")]
    OutOfRange { r: f64, lo: f64, hi: f64 },
}

/// A floor target in world metres, inside the throwable range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Target {
    xy: [f64; 2],
}

impl Target {
    /// The world point (x, y), if it is a target.
    pub fn from_xy(xy: [f64; 2]) -> Result<Self, TargetError> {
        if !(xy[0].is_finite() && xy[1].is_finite()) {
            return Err(TargetError::NotFinite);
        }
        check_distance(xy[0].hypot(xy[1]))?;
        Ok(Self { xy })
    }

    /// `r_m` from the base axis at `angle_deg` about it (0 is the throwing direction +x,
    /// positive to the left), if it is a target.
    pub fn from_polar_deg(r_m: f64, angle_deg: f64) -> Result<Self, TargetError> {
        if !(r_m.is_finite() && angle_deg.is_finite()) {
            return Err(TargetError::NotFinite);
        }
        if r_m < 0.0 {
            return Err(TargetError::NegativeDistance(r_m));
        }
        if angle_deg.abs() > 180.0 {
            return Err(TargetError::Angle(angle_deg));
        }
        check_distance(r_m)?;
        Ok(Self {
            xy: crate::task::target_xy(r_m, angle_deg.to_radians()),
        })
    }

    /// The world point (m).
    pub fn xy(self) -> [f64; 2] {
        self.xy
    }

    /// Distance from the base axis (m).
    pub fn r_m(self) -> f64 {
        self.xy[0].hypot(self.xy[1])
    }

    /// Angle about the base axis from +x (rad, -π..π).
    pub fn angle_rad(self) -> f64 {
        self.xy[1].atan2(self.xy[0])
    }

    /// Angle about the base axis from +x (degrees).
    pub fn angle_deg(self) -> f64 {
        self.angle_rad().to_degrees()
    }
}

/// Checks a target distance (a single target's, or a range's end) against
/// [`THROW_RANGE_M`].
pub fn check_distance(r: f64) -> Result<(), TargetError> {
    let (lo, hi) = THROW_RANGE_M;
    if !r.is_finite() {
        return Err(TargetError::NotFinite);
    }
    if (lo..=hi).contains(&r) {
        Ok(())
    } else {
        Err(TargetError::OutOfRange { r, lo, hi })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polar_and_cartesian_forms_are_one_target() {
        let t = Target::from_polar_deg(2.0, 30.0).unwrap();
        let u = Target::from_xy(t.xy()).unwrap();
        assert!((u.r_m() - 2.0).abs() < 1e-12);
        assert!((u.angle_deg() - 30.0).abs() < 1e-9);
        assert!((t.xy()[0] - 3f64.sqrt()).abs() < 1e-12 && (t.xy()[1] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn the_throwable_range_is_inclusive_and_everything_else_is_refused() {
        let (lo, hi) = THROW_RANGE_M;
        assert!(Target::from_xy([lo, 0.0]).is_ok() && Target::from_xy([0.0, -hi]).is_ok());
        assert!(matches!(
            Target::from_xy([hi + 0.01, 0.0]),
            Err(TargetError::OutOfRange { .. })
        ));
        assert!(matches!(
            Target::from_polar_deg(lo - 0.01, 0.0),
            Err(TargetError::OutOfRange { .. })
        ));
        assert_eq!(
            Target::from_xy([f64::NAN, 1.0]),
            Err(TargetError::NotFinite)
        );
        assert_eq!(
            Target::from_polar_deg(1.0, f64::INFINITY),
            Err(TargetError::NotFinite)
        );
        assert_eq!(
            Target::from_polar_deg(-1.0, 0.0),
            Err(TargetError::NegativeDistance(-1.0))
        );
        assert_eq!(
            Target::from_polar_deg(1.5, 180.5),
            Err(TargetError::Angle(180.5))
        );
        assert!(Target::from_polar_deg(1.5, -180.0).is_ok());
        assert!(check_distance(3.0).is_ok() && check_distance(3.01).is_err());
    }
}
