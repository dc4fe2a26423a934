//! Rate-integrating gyro, Farrenkopf model in the discrete form of Crassidis
//! & Junkins ("Optimal Estimation of Dynamic Systems", §7.2.1):
//!
//! b_k+1 = b_k + σ_u √Δt · N(0,I)
//! ω̃_k   = ω_k + ½(b_k+1 + b_k) + √(σ_v²/Δt + σ_u²Δt/12) · N(0,I)
//!
//! σ_v is the angle random walk (rate white noise), σ_u the rate random walk
//! (bias drift). The Allan variance of the output is σ_v²/τ + σ_u²τ/3.

use crate::noise::normal3;
use finepoint_plant::validate::{non_negative, ConfigError};
use nalgebra::Vector3;
use rand::Rng;
use serde::{Deserialize, Serialize};

/// Degrees per root-hour to radians per root-second.
pub const DEG_PER_RTHR_TO_RAD_PER_RTS: f64 = std::f64::consts::PI / 180.0 / 60.0;
/// Degrees per hour to radians per second.
pub const DEG_PER_H_TO_RAD_PER_S: f64 = std::f64::consts::PI / 180.0 / 3600.0;

/// MEMS preset angle random walk, °/√h: the Analog Devices ADIS16475-1
/// MEMS IMU's gyro, 0.15 °/√h (ADIS16475 data sheet, Rev. D, Features).
pub const MEMS_ARW_DEG_PER_RTHR: f64 = 0.15;

/// MEMS preset in-run bias stability, °/h: the ADIS16475-1's gyro,
/// 2 °/h (ADIS16475 data sheet, Rev. D, Features) — the minimum of its
/// Allan deviation.
pub const MEMS_BIAS_INSTABILITY_DEG_PER_H: f64 = 2.0;

/// The rate random walk σ_u (rad/s^1.5) whose Farrenkopf Allan deviation,
/// √(σ_v²/τ + σ_u²τ/3), has its minimum √(2σ_vσ_u/√3) (at τ = √3 σ_v/σ_u)
/// equal to a data sheet's bias instability: σ_u = √3 B² / (2σ_v), with σ_v
/// in rad/√s and B in rad/s.
///
/// A two-term model cannot show the flat flicker floor of a real Allan
/// curve; matching the minimum makes the model's curve lie at or above the
/// floor at every τ, i.e. it overbounds the bias drift (conservative) where
/// a data sheet gives no rate random walk of its own.
pub fn rrw_from_bias_instability(sigma_v_rad_per_rts: f64, bias_instability_rad_s: f64) -> f64 {
    3f64.sqrt() * bias_instability_rad_s.powi(2) / (2.0 * sigma_v_rad_per_rts)
}

/// Named gyro grades.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum GyroPreset {
    /// Navigation grade, the study's code: σ_v = 0.0035 °/√h, σ_u = 3.16e-10
    /// rad/s^1.5, initial bias 0.1 °/h per axis.
    #[default]
    Navigation,
    /// MEMS grade, the Analog Devices ADIS16475-1 class:
    /// * σ_v = 0.15 °/√h, the data sheet's angle random walk
    ///   ([`MEMS_ARW_DEG_PER_RTHR`]);
    /// * σ_u = 1.87e-6 rad/s^1.5, converted from the data sheet's 2 °/h
    ///   in-run bias stability ([`MEMS_BIAS_INSTABILITY_DEG_PER_H`]) by
    ///   [`rrw_from_bias_instability`] (the data sheet gives no rate random
    ///   walk; this overbounds it, with the Allan minimum at τ ≈ 40 s);
    /// * initial bias 2 °/h per axis: what is left after the part's at-rest
    ///   bias null (the data sheet's bias correction control), since an
    ///   average at rest cannot know the bias better than the Allan floor,
    ///   the 2 °/h in-run bias stability. (The raw turn-on bias of a MEMS
    ///   gyro is far larger and is nulled before flight.)
    ///
    /// A filter flying this gyro needs its `[estimator]
    /// initial_bias_sigma_deg_h` raised to match (about 4: twice the bias,
    /// as the default 0.2 is for the navigation gyro's 0.1 °/h).
    Mems,
}

/// Gyro configuration (TOML `[gyro]`): a preset, each value overridable.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct GyroConfig {
    /// The grade whose values apply where no override is given.
    pub preset: GyroPreset,
    /// Angle random walk σ_v, °/√h.
    pub arw_deg_per_rthr: Option<f64>,
    /// Rate random walk σ_u, rad/s^1.5.
    pub rrw_rad_per_s1p5: Option<f64>,
    /// Initial bias per axis, °/h (default: the preset's, 0.1 on each axis
    /// for navigation, 2 for MEMS).
    pub initial_bias_deg_per_h: Option<[f64; 3]>,
    /// A rate-integrating gyro: each sample is the mean body rate over the
    /// sample interval (the angle increment over the period, as a fibre-
    /// optic or ring-laser gyro outputs it), not the rate at the sample
    /// instant (default false). The flight estimator models it as such.
    /// With reaction wheels it matters: a wheel's imbalance shakes the body
    /// at the wheel frequency (≈ 17 Hz at 1000 rpm, rate amplitude ≈ 3e-5
    /// rad/s at the RW400 default imbalance), which an instantaneous 1 Hz
    /// sample aliases into a rate error 30× the navigation-grade noise.
    pub integrating: bool,
}

impl GyroConfig {
    /// The MEMS preset.
    pub fn mems() -> Self {
        Self { preset: GyroPreset::Mems, ..Default::default() }
    }

    /// σ_v in rad/√s.
    pub fn sigma_v_rad_per_rts(&self) -> f64 {
        let deg_rthr = self.arw_deg_per_rthr.unwrap_or(match self.preset {
            GyroPreset::Navigation => 0.0035,
            GyroPreset::Mems => MEMS_ARW_DEG_PER_RTHR,
        });
        deg_rthr * DEG_PER_RTHR_TO_RAD_PER_RTS
    }

    /// σ_u in rad/s^1.5.
    pub fn sigma_u_rad_per_s1p5(&self) -> f64 {
        self.rrw_rad_per_s1p5.unwrap_or(match self.preset {
            GyroPreset::Navigation => 3.16e-10,
            GyroPreset::Mems => rrw_from_bias_instability(
                MEMS_ARW_DEG_PER_RTHR * DEG_PER_RTHR_TO_RAD_PER_RTS,
                MEMS_BIAS_INSTABILITY_DEG_PER_H * DEG_PER_H_TO_RAD_PER_S,
            ),
        })
    }

    /// Initial bias, rad/s.
    pub fn initial_bias_rad_s(&self) -> Vector3<f64> {
        let preset = match self.preset {
            GyroPreset::Navigation => [0.1; 3],
            GyroPreset::Mems => [MEMS_BIAS_INSTABILITY_DEG_PER_H; 3],
        };
        Vector3::from(self.initial_bias_deg_per_h.unwrap_or(preset)) * DEG_PER_H_TO_RAD_PER_S
    }

    /// Reject negative or non-finite noise and bias values.
    pub fn validate(&self) -> Result<(), ConfigError> {
        if let Some(v) = self.arw_deg_per_rthr {
            non_negative("arw_deg_per_rthr", v)?;
        }
        if let Some(v) = self.rrw_rad_per_s1p5 {
            non_negative("rrw_rad_per_s1p5", v)?;
        }
        if let Some(b) = self.initial_bias_deg_per_h {
            for (i, v) in b.iter().enumerate() {
                finepoint_plant::validate::in_range(&format!("initial_bias_deg_per_h[{i}]"), *v, -3600.0, 3600.0)?;
            }
        }
        Ok(())
    }
}

/// A gyro with its current bias state.
#[derive(Debug, Clone, PartialEq)]
pub struct Gyro {
    sigma_v: f64,
    sigma_u: f64,
    bias_rad_s: Vector3<f64>,
}

impl Gyro {
    /// A gyro from a validated configuration.
    pub fn new(cfg: &GyroConfig) -> Result<Self, ConfigError> {
        cfg.validate().map_err(|e| e.under("gyro"))?;
        Ok(Self::from_values(cfg.sigma_v_rad_per_rts(), cfg.sigma_u_rad_per_s1p5(), cfg.initial_bias_rad_s()))
    }

    /// A gyro from σ_v (rad/√s), σ_u (rad/s^1.5) and an initial bias (rad/s).
    pub fn from_values(sigma_v_rad_per_rts: f64, sigma_u_rad_per_s1p5: f64, bias_rad_s: Vector3<f64>) -> Self {
        Self { sigma_v: sigma_v_rad_per_rts, sigma_u: sigma_u_rad_per_s1p5, bias_rad_s }
    }

    /// The current (true) bias, rad/s.
    pub fn bias_rad_s(&self) -> Vector3<f64> {
        self.bias_rad_s
    }

    /// σ_v, rad/√s.
    pub fn sigma_v(&self) -> f64 {
        self.sigma_v
    }

    /// σ_u, rad/s^1.5.
    pub fn sigma_u(&self) -> f64 {
        self.sigma_u
    }

    /// One measurement of the true body rate averaged over the last `dt_s`,
    /// advancing the bias by `dt_s`.
    pub fn sample<R: Rng + ?Sized>(&mut self, omega_b_rad_s: &Vector3<f64>, dt_s: f64, rng: &mut R) -> Vector3<f64> {
        let b_next = self.bias_rad_s + self.sigma_u * dt_s.sqrt() * normal3(rng);
        let white = (self.sigma_v * self.sigma_v / dt_s + self.sigma_u * self.sigma_u * dt_s / 12.0).sqrt();
        let out = omega_b_rad_s + 0.5 * (b_next + self.bias_rad_s) + white * normal3(rng);
        self.bias_rad_s = b_next;
        out
    }
}
