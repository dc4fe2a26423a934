//! The actuator: an ideal body torque with a per-axis limit |τ_i| ≤ τ_max,
//! held over the control period. No jitter by default (as in the study).

use crate::validate::{positive, ConfigError};
use nalgebra::Vector3;

/// Default per-axis torque limit, N·m.
pub const DEFAULT_TORQUE_LIMIT_NM: f64 = 2e-3;

/// An ideal torquer with per-axis saturation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueActuator {
    limit_nm: f64,
}

impl TorqueActuator {
    /// A torquer saturating at `limit_nm` on each axis (must be > 0).
    pub fn new(limit_nm: f64) -> Result<Self, ConfigError> {
        Ok(Self { limit_nm: positive("torque_limit_nm", limit_nm)? })
    }

    /// The per-axis limit, N·m.
    pub fn limit_nm(&self) -> f64 {
        self.limit_nm
    }

    /// The torque actually applied for a command (each axis clamped; a
    /// non-finite component applies zero on that axis).
    pub fn apply(&self, command_b_nm: &Vector3<f64>) -> Vector3<f64> {
        command_b_nm.map(|c| if c.is_finite() { c.clamp(-self.limit_nm, self.limit_nm) } else { 0.0 })
    }
}

impl Default for TorqueActuator {
    fn default() -> Self {
        Self { limit_nm: DEFAULT_TORQUE_LIMIT_NM }
    }
}
