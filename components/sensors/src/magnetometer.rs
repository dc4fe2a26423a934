//! Three-axis magnetometer: the true field in the body frame plus a
//! constant bias and white noise per axis.
//!
//! **Default noise: 15 nT (1σ per axis)**, the PNI RM3100 geomagnetic
//! sensor at its cycle count 200 (PNI Sensor Corp., "RM3100 Geomagnetic
//! Sensor" datasheet, table "Characteristics": noise 15 nT at CC = 200),
//! a magneto-inductive sensor flown on many CubeSats. Against the ≈ 20–50 µT
//! of the field in low Earth orbit that is a direction error of ≈ 0.1–0.3
//! mrad: nothing next to the tilted-dipole model's own error of ≈ 25 % of |B|
//! (finepoint_plant::magnetic). The bias (default 0) stands for an
//! uncalibrated hard-iron residual.

use crate::noise::normal3;
use finepoint_plant::validate::{in_range, ConfigError};
use nalgebra::Vector3;
use rand::Rng;
use serde::{Deserialize, Serialize};

/// Default white noise per axis, T (PNI RM3100 at cycle count 200).
pub const DEFAULT_MAGNETOMETER_NOISE_T: f64 = 15e-9;

/// Magnetometer configuration (TOML `[magnetometer]`; sampled only with
/// reaction wheels).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MagnetometerConfig {
    /// 1σ white noise per axis, T (default 15e-9).
    pub noise_t: f64,
    /// Constant bias per body axis, T (default 0).
    pub bias_t: [f64; 3],
}

impl Default for MagnetometerConfig {
    fn default() -> Self {
        Self { noise_t: DEFAULT_MAGNETOMETER_NOISE_T, bias_t: [0.0; 3] }
    }
}

impl MagnetometerConfig {
    /// Noise ≥ 0 and below 1e-4 T; each bias within ±1e-4 T (twice the
    /// strongest geomagnetic field at the surface).
    pub fn validate(&self) -> Result<(), ConfigError> {
        in_range("noise_t", self.noise_t, 0.0, 1e-4)?;
        for (i, b) in self.bias_t.iter().enumerate() {
            in_range(&format!("bias_t[{i}]"), *b, -1e-4, 1e-4)?;
        }
        Ok(())
    }
}

/// A magnetometer aligned with the body axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Magnetometer {
    noise_t: f64,
    bias_b_t: Vector3<f64>,
}

impl Magnetometer {
    /// A magnetometer from a configuration (errors name `magnetometer.*`).
    pub fn new(cfg: &MagnetometerConfig) -> Result<Self, ConfigError> {
        cfg.validate().map_err(|e| e.under("magnetometer"))?;
        Ok(Self { noise_t: cfg.noise_t, bias_b_t: Vector3::from(cfg.bias_t) })
    }

    /// 1σ noise per axis, T.
    pub fn noise_t(&self) -> f64 {
        self.noise_t
    }

    /// One reading of the true body-frame field `b_b_t`, T: field + bias +
    /// N(0, σ²) per axis (three draws from `rng`).
    pub fn sample<R: Rng + ?Sized>(&self, b_b_t: &Vector3<f64>, rng: &mut R) -> Vector3<f64> {
        b_b_t + self.bias_b_t + normal3(rng) * self.noise_t
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn readings_scatter_about_field_plus_bias_with_the_configured_sigma() {
        let cfg = MagnetometerConfig { noise_t: 20e-9, bias_t: [1e-7, 0.0, -2e-7] };
        let m = Magnetometer::new(&cfg).unwrap();
        let b = Vector3::new(2e-5, -1e-5, 3e-5);
        let mut rng = rand::rngs::StdRng::seed_from_u64(3);
        let n = 20_000;
        let (mut sum, mut sq) = (Vector3::zeros(), Vector3::zeros());
        for _ in 0..n {
            let e = m.sample(&b, &mut rng) - b;
            sum += e;
            sq += e.component_mul(&e);
        }
        let mean = sum / n as f64;
        assert!((mean - Vector3::from(cfg.bias_t)).norm() < 5.0 * 20e-9 / (n as f64).sqrt() * 3f64.sqrt());
        for i in 0..3 {
            let sd = (sq[i] / n as f64 - mean[i] * mean[i]).sqrt();
            assert!((sd / 20e-9 - 1.0).abs() < 0.03, "axis {i}: sd {sd}");
        }
    }

    #[test]
    fn bad_values_are_refused_by_name() {
        let e = Magnetometer::new(&MagnetometerConfig { noise_t: -1.0, ..Default::default() }).unwrap_err();
        assert_eq!(e.key, "magnetometer.noise_t");
        let e = Magnetometer::new(&MagnetometerConfig { bias_t: [0.0, 1.0, 0.0], ..Default::default() }).unwrap_err();
        assert_eq!(e.key, "magnetometer.bias_t[1]");
    }
}
