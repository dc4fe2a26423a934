//! How a run's pointing is judged in its summary (TOML `[report]`): where
//! the settled window starts and the line-of-sight threshold that defines
//! the settling time. Reporting only: nothing here changes the run.

use finepoint_plant::validate::{in_range, ConfigError};
use serde::{Deserialize, Serialize};

/// Reporting settings (TOML `[report]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ReportConfig {
    /// Simulated time after which the "settled" figures are taken, s
    /// (default 60: the study's demo settles in well under a minute).
    pub settled_after_s: f64,
    /// Line-of-sight error the settling time is measured against, arcsec
    /// (default 1.0, the study's 1″ circle): the settling time is the first
    /// instant after which the LOS error stays below it to the end.
    pub settle_threshold_arcsec: f64,
}

impl Default for ReportConfig {
    fn default() -> Self {
        Self { settled_after_s: 60.0, settle_threshold_arcsec: 1.0 }
    }
}

impl ReportConfig {
    /// Reject negative, non-finite or absurd values (keys relative to `[report]`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        in_range("settled_after_s", self.settled_after_s, 0.0, 1e9)?;
        in_range("settle_threshold_arcsec", self.settle_threshold_arcsec, 1e-9, 1.3e6)?;
        Ok(())
    }
}
