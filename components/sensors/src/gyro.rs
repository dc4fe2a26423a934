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

/// Named gyro grades.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum GyroPreset {
    /// Navigation grade, the study's code: σ_v = 0.0035 °/√h, σ_u = 3.16e-10 rad/s^1.5.
    #[default]
    Navigation,
    /// MEMS grade: σ_v = 0.15 °/√h (σ_u and initial bias as navigation unless set).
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
    /// Initial bias per axis, °/h (default 0.1 on each axis).
    pub initial_bias_deg_per_h: Option<[f64; 3]>,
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
            GyroPreset::Mems => 0.15,
        });
        deg_rthr * DEG_PER_RTHR_TO_RAD_PER_RTS
    }

    /// σ_u in rad/s^1.5.
    pub fn sigma_u_rad_per_s1p5(&self) -> f64 {
        self.rrw_rad_per_s1p5.unwrap_or(3.16e-10)
    }

    /// Initial bias, rad/s.
    pub fn initial_bias_rad_s(&self) -> Vector3<f64> {
        Vector3::from(self.initial_bias_deg_per_h.unwrap_or([0.1; 3])) * DEG_PER_H_TO_RAD_PER_S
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
