//! Unix seconds as a UTC calendar time (proleptic Gregorian). Pure arithmetic: the
//! caller reads the clock (the server) or gets the seconds from an answer (the page).

/// A UTC calendar time to the second.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UtcTime {
    pub year: i64,
    pub month: u32,
    pub day: u32,
    pub hour: u32,
    pub minute: u32,
    pub second: u32,
}

impl UtcTime {
    /// The calendar time `unix_s` seconds after 1970-01-01 00:00:00 UTC.
    pub fn from_unix(unix_s: u64) -> Self {
        let days = (unix_s / 86_400) as i64;
        let rem = (unix_s % 86_400) as u32;
        // Days since 1970-01-01 to a civil date (eras of 400 years, March-based year).
        let z = days + 719_468;
        let era = z.div_euclid(146_097);
        let doe = z.rem_euclid(146_097);
        let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
        let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
        let mp = (5 * doy + 2) / 153;
        let day = (doy - (153 * mp + 2) / 5 + 1) as u32;
        let month = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
        Self {
            year: yoe + era * 400 + i64::from(month <= 2),
            month,
            day,
            hour: rem / 3600,
            minute: rem % 3600 / 60,
            second: rem % 60,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unix_seconds_read_as_civil_dates() {
        let t = |y, mo, d, h, mi, s| UtcTime {
            year: y,
            month: mo,
            day: d,
            hour: h,
            minute: mi,
            second: s,
        };
        assert_eq!(UtcTime::from_unix(0), t(1970, 1, 1, 0, 0, 0));
        // A leap day, and a date after it in the same era.
        assert_eq!(UtcTime::from_unix(951_827_640), t(2000, 2, 29, 12, 34, 0));
        assert_eq!(
            UtcTime::from_unix(1_797_505_059),
            t(2026, 12, 17, 10, 57, 39)
        );
    }
}
