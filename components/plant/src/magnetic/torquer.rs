//! Magnetorquers: a commanded dipole m_b limited per axis, and the torque
//! τ = m × B it feels in the field (body frame).

use crate::frames::inertial_to_body;
use crate::validate::{positive, ConfigError};
use nalgebra::{UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// Default per-axis dipole limit, A·m²: a 6U-class torquer set (GomSpace
/// NanoTorque GST-600 datasheet DS 1062432 2.0: typical 0.50 A·m² on z,
/// 0.40 A·m² on x/y; the smaller figure on all three axes here).
pub const DEFAULT_DIPOLE_LIMIT_AM2: f64 = 0.4;

/// What a scenario may say about the magnetorquers (TOML `[actuator.magnetorquer]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MagnetorquerConfig {
    /// Per-axis dipole limit along body x, y, z, A·m² (default 0.4 each).
    pub dipole_limit_am2: [f64; 3],
}

impl Default for MagnetorquerConfig {
    fn default() -> Self {
        Self { dipole_limit_am2: [DEFAULT_DIPOLE_LIMIT_AM2; 3] }
    }
}

impl MagnetorquerConfig {
    /// Validate and build (errors name `dipole_limit_am2[i]`).
    pub fn build(&self) -> Result<Magnetorquer, ConfigError> {
        Magnetorquer::new(self.dipole_limit_am2)
    }
}

/// Three orthogonal magnetorquers along the body axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Magnetorquer {
    limit_am2: [f64; 3],
}

impl Magnetorquer {
    /// Torquers saturating at `limit_am2[i]` on body axis i (each > 0).
    pub fn new(limit_am2: [f64; 3]) -> Result<Self, ConfigError> {
        for (i, v) in limit_am2.iter().enumerate() {
            positive(&format!("dipole_limit_am2[{i}]"), *v)?;
        }
        Ok(Self { limit_am2 })
    }

    /// The per-axis limits, A·m².
    pub fn limit_am2(&self) -> [f64; 3] {
        self.limit_am2
    }

    /// The dipole produced for a command: each axis clamped to its limit,
    /// a non-finite component producing zero.
    pub fn apply(&self, command_b_am2: &Vector3<f64>) -> Vector3<f64> {
        Vector3::from_fn(|i, _| {
            let c = command_b_am2[i];
            if c.is_finite() {
                c.clamp(-self.limit_am2[i], self.limit_am2[i])
            } else {
                0.0
            }
        })
    }

    /// Torque on the body for a dipole command in the inertial field
    /// `b_eci_t` at attitude `q_bn`, body frame, N·m.
    pub fn torque_b_nm(&self, command_b_am2: &Vector3<f64>, q_bn: &UnitQuaternion<f64>, b_eci_t: &Vector3<f64>) -> Vector3<f64> {
        magnetic_torque_b_nm(&self.apply(command_b_am2), &inertial_to_body(q_bn, b_eci_t))
    }
}

impl Default for Magnetorquer {
    fn default() -> Self {
        Self { limit_am2: [DEFAULT_DIPOLE_LIMIT_AM2; 3] }
    }
}

/// τ = m × B: dipole `m_b_am2` (A·m²) in field `b_b_t` (T), both body frame, N·m.
pub fn magnetic_torque_b_nm(m_b_am2: &Vector3<f64>, b_b_t: &Vector3<f64>) -> Vector3<f64> {
    m_b_am2.cross(b_b_t)
}
