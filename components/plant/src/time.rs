//! Epochs: a UTC calendar instant as a Julian date.
//!
//! The low-precision models that use it (Sun position, atmosphere bulge) are
//! insensitive to the ≈69 s between UTC and TT, so UTC stands for both.
//!
//! ```
//! use finepoint_plant::time::Epoch;
//! // J2000.0 is 2000-01-01 12:00 (JD 2451545.0).
//! let e = Epoch::from_utc(2000, 1, 1, 12, 0, 0.0).unwrap();
//! assert_eq!(e.jd_utc(), 2_451_545.0);
//! assert_eq!(Epoch::parse("2000-01-01T12:00:00Z").unwrap(), e);
//! ```

use serde::{Deserialize, Serialize};

/// Why a calendar instant was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EpochError {
    /// A calendar field is out of range.
    #[error("{field} = {value} is out of range ({allowed})")]
    OutOfRange {
        /// Which field (year, month, day, hour, minute, second).
        field: &'static str,
        /// The rejected value.
        value: f64,
        /// What is allowed.
        allowed: String,
    },
    /// The text is not `YYYY-MM-DDTHH:MM[:SS[.fff]]Z`.
    #[error("`{0}` is not a UTC instant of the form YYYY-MM-DDTHH:MM:SSZ")]
    Format(String),
}

/// A UTC instant held as a Julian date.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Epoch {
    jd_utc: f64,
}

fn days_in_month(year: i32, month: u32) -> u32 {
    let leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
    match month {
        1 | 3 | 5 | 7 | 8 | 10 | 12 => 31,
        4 | 6 | 9 | 11 => 30,
        _ if leap => 29,
        _ => 28,
    }
}

fn check(field: &'static str, value: f64, lo: f64, hi_exclusive: f64) -> Result<(), EpochError> {
    if value.is_finite() && value >= lo && value < hi_exclusive {
        Ok(())
    } else {
        Err(EpochError::OutOfRange { field, value, allowed: format!("{lo} ≤ {field} < {hi_exclusive}") })
    }
}

impl Epoch {
    /// The Julian date of a Gregorian UTC calendar instant (Meeus, ch. 7).
    pub fn from_utc(year: i32, month: u32, day: u32, hour: u32, minute: u32, second: f64) -> Result<Self, EpochError> {
        check("year", f64::from(year), 1583.0, 10000.0)?;
        check("month", f64::from(month), 1.0, 13.0)?;
        check("day", f64::from(day), 1.0, f64::from(days_in_month(year, month)) + 1.0)?;
        check("hour", f64::from(hour), 0.0, 24.0)?;
        check("minute", f64::from(minute), 0.0, 60.0)?;
        check("second", second, 0.0, 61.0)?;
        let (y, m) = if month <= 2 { (year - 1, month + 12) } else { (year, month) };
        let a = (f64::from(y) / 100.0).floor();
        let b = 2.0 - a + (a / 4.0).floor();
        let jd_midnight =
            (365.25 * (f64::from(y) + 4716.0)).floor() + (30.6001 * (f64::from(m) + 1.0)).floor() + f64::from(day) + b - 1524.5;
        let frac = (f64::from(hour) * 3600.0 + f64::from(minute) * 60.0 + second) / 86_400.0;
        Ok(Self { jd_utc: jd_midnight + frac })
    }

    /// Parse `YYYY-MM-DDTHH:MM[:SS[.fff]]Z` (UTC).
    pub fn parse(text: &str) -> Result<Self, EpochError> {
        let bad = || EpochError::Format(text.to_string());
        let body = text.trim().strip_suffix('Z').ok_or_else(bad)?;
        let (date, time) = body.split_once('T').ok_or_else(bad)?;
        let d: Vec<&str> = date.split('-').collect();
        let t: Vec<&str> = time.split(':').collect();
        if d.len() != 3 || !(2..=3).contains(&t.len()) {
            return Err(bad());
        }
        let year = d[0].parse::<i32>().map_err(|_| bad())?;
        let month = d[1].parse::<u32>().map_err(|_| bad())?;
        let day = d[2].parse::<u32>().map_err(|_| bad())?;
        let hour = t[0].parse::<u32>().map_err(|_| bad())?;
        let minute = t[1].parse::<u32>().map_err(|_| bad())?;
        let second = match t.get(2) {
            Some(s) => s.parse::<f64>().map_err(|_| bad())?,
            None => 0.0,
        };
        Self::from_utc(year, month, day, hour, minute, second)
    }

    /// An epoch given directly as a Julian date (UTC).
    pub fn from_jd_utc(jd_utc: f64) -> Self {
        Self { jd_utc }
    }

    /// The Julian date (UTC).
    pub fn jd_utc(&self) -> f64 {
        self.jd_utc
    }

    /// This epoch plus `dt_s` seconds.
    pub fn plus_seconds(&self, dt_s: f64) -> Self {
        Self { jd_utc: self.jd_utc + dt_s / 86_400.0 }
    }
}
