//! Validation of configuration values: every rejection names the key, the
//! value and what is allowed, so the message says what to change.

use std::fmt;

/// A configuration value that is out of range or not finite.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("`{key}` = {value} is not allowed: {allowed}")]
pub struct ConfigError {
    /// The configuration key, dotted (`spacecraft.mass_kg`).
    pub key: String,
    /// The rejected value as written.
    pub value: String,
    /// What would be accepted.
    pub allowed: String,
}

impl ConfigError {
    /// A new error for `key` holding `value`; `allowed` says what is accepted.
    pub fn new(key: impl Into<String>, value: impl fmt::Display, allowed: impl Into<String>) -> Self {
        Self { key: key.into(), value: value.to_string(), allowed: allowed.into() }
    }

    /// The same error with `prefix.` put before its key (for nested configs).
    pub fn under(mut self, prefix: &str) -> Self {
        self.key = format!("{prefix}.{}", self.key);
        self
    }
}

/// Reject a non-finite value.
pub fn finite(key: &str, v: f64) -> Result<f64, ConfigError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(ConfigError::new(key, v, "a finite number"))
    }
}

/// Require a finite value strictly greater than zero.
pub fn positive(key: &str, v: f64) -> Result<f64, ConfigError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(ConfigError::new(key, v, "a finite number > 0"))
    }
}

/// Require a finite value that is zero or more.
pub fn non_negative(key: &str, v: f64) -> Result<f64, ConfigError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(ConfigError::new(key, v, "a finite number >= 0"))
    }
}

/// Require a finite value in the closed range `[lo, hi]`.
pub fn in_range(key: &str, v: f64, lo: f64, hi: f64) -> Result<f64, ConfigError> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(v)
    } else {
        Err(ConfigError::new(key, v, format!("a finite number in [{lo}, {hi}]")))
    }
}
