//! The campaign file's typed structure (TOML, unknown keys rejected) and its
//! validation, including the keys each kind takes; keys in errors are
//! dotted paths into the campaign file. The dispersions and the sweep axes
//! are typed in their own modules.

pub use super::dispersion::{FlightMismatchConfig, InitialDispersionConfig, OrbitDispersionConfig, SpacecraftDispersionConfig};
pub use super::kind::{Kind, SpectrumConfig};
pub use super::sweep::{Geometric, LinkedKey, SweepAxis};
use crate::scenario::RequirementsConfig;
use finepoint_plant::validate::{in_range, non_negative, ConfigError};
use serde::{Deserialize, Serialize};

/// A campaign: a base scenario, the dispersions of the true spacecraft and
/// world, flight-model mismatch knobs and sweep axes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CampaignFile {
    /// Short name, used in reports.
    pub name: String,
    /// What the trials are: `"closed_loop"` (default) or `"spectrum"`.
    #[serde(default)]
    pub kind: Kind,
    /// One line on what the campaign is for.
    #[serde(default)]
    pub description: String,
    /// Base scenario file, relative to the campaign file.
    pub scenario: String,
    /// Overrides of the base scenario, each `SECTION.KEY=VALUE` exactly as
    /// `--set` takes it (applied first; the command line's `--set` after, so
    /// it wins), e.g. `set = ["controller.exact_fast_path=true"]`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub set: Vec<String>,
    /// Campaign seed: trial i's seed and draws derive from (seed, i) alone.
    pub seed: u64,
    /// Trials per level (default 4; `--trials` overrides).
    #[serde(default = "default_trials")]
    pub trials_per_level: u64,
    /// Simulated seconds run before the measured window, s (default 0).
    #[serde(default)]
    pub warmup_s: f64,
    /// Measured window, s (default: the base scenario's duration − warmup_s);
    /// each trial runs warmup_s + measure_s.
    #[serde(default)]
    pub measure_s: Option<f64>,
    /// Dispersion of the true orbit and epoch (absent: the scenario's).
    #[serde(default)]
    pub orbit: Option<OrbitDispersionConfig>,
    /// Dispersion of the true mass properties (absent: nominal).
    #[serde(default)]
    pub spacecraft: Option<SpacecraftDispersionConfig>,
    /// Dispersion of the initial attitude and rate error (absent: the scenario's).
    #[serde(default)]
    pub initial: Option<InitialDispersionConfig>,
    /// Flight-model mismatch knobs set on every trial (drawn per trial seed).
    #[serde(default)]
    pub flight_model: FlightMismatchConfig,
    /// Sweep axes; the levels are their Cartesian product (first axis outermost).
    #[serde(default)]
    pub sweep: Vec<SweepAxis>,
    /// Kind `"spectrum"`: record length and sample rate (absent: 10 periods at 1 Hz).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spectrum: Option<SpectrumConfig>,
    /// Requirements set on every trial (each key over the base scenario's
    /// own; a sweep axis over `requirements.KEY` sets one per level).
    #[serde(default, skip_serializing_if = "RequirementsConfig::is_empty")]
    pub requirements: RequirementsConfig,
}

fn default_trials() -> u64 {
    4
}

/// The most levels a campaign may sweep.
pub const MAX_LEVELS: u64 = 100_000;
/// The most trials a campaign may hold.
pub const MAX_TRIALS: u64 = 100_000_000;

impl CampaignFile {
    /// Check every value; keys are dotted paths into the campaign file.
    pub fn validate(&self) -> Result<(), ConfigError> {
        if self.name.trim().is_empty() {
            return Err(ConfigError::new("name", "\"\"", "a non-empty name"));
        }
        if self.scenario.trim().is_empty() {
            return Err(ConfigError::new("scenario", "\"\"", "the base scenario's path"));
        }
        in_range("trials_per_level", self.trials_per_level as f64, 1.0, 1e6)?;
        self.validate_kind()?;
        in_range("warmup_s", self.warmup_s, 0.0, 1e6)?;
        if let Some(m) = self.measure_s {
            in_range("measure_s", m, 1e-3, 1e7)?;
        }
        if let Some(o) = &self.orbit {
            o.dispersion().map_err(|e| e.under("orbit"))?;
        }
        if let Some(s) = &self.spacecraft {
            s.dispersion(self.kind).map_err(|e| e.under("spacecraft"))?;
        }
        if let Some(i) = &self.initial {
            in_range("initial.attitude_sigma_arcsec", i.attitude_sigma_arcsec, 0.0, 3_600.0)?;
            in_range("initial.rate_sigma_arcsec_s", i.rate_sigma_arcsec_s, 0.0, 360.0)?;
        }
        for (k, v) in self.flight_model.set_knobs() {
            non_negative(&format!("flight_model.{k}"), v)?;
        }
        self.requirements.validate().map_err(|e| e.under("requirements"))?;
        let mut seen: Vec<(String, &str)> = Vec::new();
        for (i, axis) in self.sweep.iter().enumerate() {
            let key = |k: &str| format!("sweep[{i}].{k}");
            let named = std::iter::once((key("key"), axis.key.as_str()))
                .chain(axis.also.iter().enumerate().map(|(j, l)| (key(&format!("also[{j}].key")), l.key.as_str())));
            for (at, k) in named {
                if k.split('.').any(|s| s.trim().is_empty()) {
                    return Err(ConfigError::new(at, format!("\"{k}\""), "a dotted scenario key"));
                }
                if let Some((first, _)) = seen.iter().find(|(_, s)| *s == k) {
                    return Err(ConfigError::new(
                        at,
                        format!("\"{k}\""),
                        format!("a key no other sweep key sets (`{first}` sets it)"),
                    ));
                }
                seen.push((at, k));
            }
            for (j, l) in axis.also.iter().enumerate() {
                if !(l.scale.is_finite() && l.scale != 0.0) {
                    return Err(ConfigError::new(key(&format!("also[{j}].scale")), l.scale, "a finite non-zero number"));
                }
            }
            match (&axis.values, &axis.geometric) {
                (Some(_), Some(_)) | (None, None) => {
                    return Err(ConfigError::new(key("values"), "", "exactly one of `values` or `geometric`"));
                }
                (Some(v), None) if v.is_empty() => return Err(ConfigError::new(key("values"), "[]", "at least one value")),
                (Some(v), None) => {
                    if let Some(bad) = v.iter().find(|x| !x.is_finite()) {
                        return Err(ConfigError::new(key("values"), bad, "finite numbers"));
                    }
                }
                (None, Some(g)) => {
                    in_range(&key("geometric.count"), f64::from(g.count), 1.0, 10_000.0)?;
                    for (k, v) in [("first", g.first), ("ratio", g.ratio), ("scale", g.scale)] {
                        if !(v.is_finite() && v != 0.0) {
                            return Err(ConfigError::new(key(&format!("geometric.{k}")), v, "a finite non-zero number"));
                        }
                    }
                }
            }
        }
        // The levels are the sweep axes' Cartesian product: bound it (and the
        // trial count) before anything is built from it.
        let levels = self.sweep.iter().fold(1f64, |n, a| {
            n * a.values.as_ref().map(|v| v.len() as f64).or(a.geometric.as_ref().map(|g| f64::from(g.count))).unwrap_or(1.0)
        });
        if levels > MAX_LEVELS as f64 {
            return Err(ConfigError::new(
                "sweep",
                format!("{levels:e} levels"),
                format!("at most {MAX_LEVELS} levels (the product of the axes' lengths)"),
            ));
        }
        if levels * self.trials_per_level as f64 > MAX_TRIALS as f64 {
            return Err(ConfigError::new(
                "trials_per_level",
                self.trials_per_level,
                format!("at most {MAX_TRIALS} trials in all ({levels} levels × trials_per_level)"),
            ));
        }
        Ok(())
    }
}

impl CampaignFile {
    /// The keys each kind takes: a spectrum campaign has one level, no
    /// closed loop (no warm-up, window, initial error or flight model), and
    /// only it takes `[spectrum]`.
    fn validate_kind(&self) -> Result<(), ConfigError> {
        let only = |key: &str, value: String, kind: Kind| {
            let other = if kind == Kind::Spectrum { Kind::ClosedLoop } else { Kind::Spectrum };
            Err(ConfigError::new(
                key,
                value,
                format!("absent with kind = \"{}\" (only kind = \"{}\" takes it)", kind.name(), other.name()),
            ))
        };
        match self.kind {
            Kind::ClosedLoop => {
                if self.spectrum.is_some() {
                    return only("spectrum", "[spectrum]".into(), Kind::ClosedLoop);
                }
            }
            Kind::Spectrum => {
                if self.warmup_s != 0.0 {
                    return only("warmup_s", self.warmup_s.to_string(), Kind::Spectrum);
                }
                if let Some(m) = self.measure_s {
                    return only("measure_s", m.to_string(), Kind::Spectrum);
                }
                if self.initial.is_some() {
                    return only("initial", "[initial]".into(), Kind::Spectrum);
                }
                if let Some((k, v)) = self.flight_model.set_knobs().next() {
                    return only(&format!("flight_model.{k}"), v.to_string(), Kind::Spectrum);
                }
                if !self.sweep.is_empty() {
                    return only("sweep", format!("{} axes", self.sweep.len()), Kind::Spectrum);
                }
                if !self.requirements.is_empty() {
                    return only("requirements", "[requirements]".into(), Kind::Spectrum);
                }
                let s = self.spectrum.clone().unwrap_or_default();
                in_range("spectrum.periods", s.periods, 1.0, 1000.0)?;
                in_range("spectrum.sample_rate_hz", s.sample_rate_hz, 1e-3, 100.0)?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_physics_md_dispersions() {
        let o = OrbitDispersionConfig::default();
        assert_eq!((o.altitude_min_km, o.altitude_max_km, o.eccentricity_max, o.perigee_min_km), (400.0, 600.0, 0.03, 350.0));
        assert_eq!((o.epoch_first.as_str(), o.epoch_last.as_str()), ("2014-01-01T00:00:00Z", "2017-12-31T00:00:00Z"));
        let s = SpacecraftDispersionConfig::default();
        assert_eq!((s.moment_sigma_pct, s.axis_sigma_deg, s.cg_offset_m), (10.0, 10.0, 0.02));
    }
}
