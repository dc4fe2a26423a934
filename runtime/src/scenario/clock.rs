//! The simulation clock (TOML `[clock]`): run length, control period and
//! the plant's integration step.

use serde::{Deserialize, Serialize};

/// Simulation clock.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ClockConfig {
    /// Run length, s (default 600).
    pub duration_s: f64,
    /// Control period (one tick), s (default 1).
    pub period_s: f64,
    /// Plant internal integration step, s (default 0.01).
    pub plant_step_s: f64,
}

impl ClockConfig {
    /// Plant steps per control period (validation makes the step divide it).
    pub fn steps_per_tick(&self) -> usize {
        (self.period_s / self.plant_step_s).round() as usize
    }
}

impl Default for ClockConfig {
    fn default() -> Self {
        Self { duration_s: 600.0, period_s: 1.0, plant_step_s: 0.01 }
    }
}
