//! Wheel tachometers: each wheel's speed relative to the body.
//!
//! **Exact by default.** A reaction wheel's tachometer counts the motor's
//! Hall-sensor commutations over its control period; at a few kHz of
//! commutation and the wheel's own controller averaging, its error is a
//! fraction of an rpm (≈ 1e-4 of the RW400's 5000 rpm range). The flight
//! side uses the speeds only for the allocation's null space and for the
//! desaturation law, where such an error is invisible, so the default
//! reads the plant's speed exactly; `lsb_rpm` rounds each reading to a
//! resolution when a scenario wants to see one.

use finepoint_plant::validate::{in_range, ConfigError};
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// Tachometer configuration (TOML `[tachometer]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct TachometerConfig {
    /// Reading resolution, rpm: each speed is rounded to the nearest
    /// multiple; 0 (default) = exact.
    pub lsb_rpm: f64,
}

impl TachometerConfig {
    /// A resolution in [0, 100] rpm.
    pub fn validate(&self) -> Result<(), ConfigError> {
        in_range("lsb_rpm", self.lsb_rpm, 0.0, 100.0).map(|_| ())
    }
}

/// The tachometers of a wheel set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tachometer {
    lsb_rad_s: f64,
}

impl Tachometer {
    /// Tachometers from a configuration (errors name `tachometer.*`).
    pub fn new(cfg: &TachometerConfig) -> Result<Self, ConfigError> {
        cfg.validate().map_err(|e| e.under("tachometer"))?;
        Ok(Self { lsb_rad_s: cfg.lsb_rpm * TAU / 60.0 })
    }

    /// The readings of true speeds `speed_rad_s`, rad/s.
    pub fn read<const N: usize>(&self, speed_rad_s: &[f64; N]) -> [f64; N] {
        if self.lsb_rad_s == 0.0 {
            return *speed_rad_s;
        }
        speed_rad_s.map(|w| (w / self.lsb_rad_s).round() * self.lsb_rad_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_by_default_and_rounded_to_the_resolution_otherwise() {
        let w = [100.123_456, -3.0, 0.0, 523.0];
        assert_eq!(Tachometer::new(&TachometerConfig::default()).unwrap().read(&w), w);
        let t = Tachometer::new(&TachometerConfig { lsb_rpm: 1.0 }).unwrap();
        let lsb = TAU / 60.0;
        for (r, v) in t.read(&w).iter().zip(w) {
            assert!((r - v).abs() <= 0.5 * lsb + 1e-12 && ((r / lsb) - (r / lsb).round()).abs() < 1e-9);
        }
        assert_eq!(Tachometer::new(&TachometerConfig { lsb_rpm: -1.0 }).unwrap_err().key, "tachometer.lsb_rpm");
    }
}
