//! A campaign's kind — what its trials are — and the spectrum kind's
//! sampling (`[spectrum]`); which keys each kind takes is checked with the
//! campaign file (`CampaignFile::validate`).

use serde::{Deserialize, Serialize};

/// What a campaign's trials are.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    /// Each trial is a closed-loop SIL run of the base scenario (default).
    #[default]
    ClosedLoop,
    /// Each trial integrates the disturbance torques at inertially fixed
    /// attitude and takes their spectrum (PHYSICS.md's spectrum campaign).
    Spectrum,
}

impl Kind {
    /// The name as the campaign file spells it.
    pub fn name(self) -> &'static str {
        match self {
            Kind::ClosedLoop => "closed_loop",
            Kind::Spectrum => "spectrum",
        }
    }
}

/// The spectrum campaign's sampling (PHYSICS.md: F_s = 1 Hz over 10 orbital periods).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SpectrumConfig {
    /// Orbital periods integrated per trial.
    pub periods: f64,
    /// Torque sample rate F_s, Hz.
    pub sample_rate_hz: f64,
}

impl Default for SpectrumConfig {
    fn default() -> Self {
        Self { periods: 10.0, sample_rate_hz: 1.0 }
    }
}
