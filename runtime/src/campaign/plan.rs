//! A loaded campaign: the file, its base scenario, the levels of its sweep
//! (each a validated scenario, or the reason it is not one), the trial
//! numbering and the campaign digest that identifies it across shards.

use super::config::{CampaignFile, Kind};
use super::dotted::set_dotted;
use super::report::{sha256_hex, PlanSource};
use super::CampaignError;
use crate::scenario::{load_scenario_with, resolve_table, Override, Scenario};
use finepoint_plant::constants::ARCSEC_RAD;
use finepoint_plant::orbit::OrbitDispersion;
use finepoint_plant::spacecraft::InertiaDispersion;
use finepoint_sensors::telescope::{Telescope, TelescopeNoise};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// What a level is, as reported (and stored in every shard's manifest).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LevelInfo {
    /// The sweep values of this level, by dotted key: one per axis, in axis order.
    pub values: Vec<(String, f64)>,
    /// The linked keys the axes set from those values (`[[sweep]] also`),
    /// with the value each got, in axis and file order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub linked: Vec<(String, f64)>,
    /// The telescope's per-axis 1σ at this level, arcsec (null if the level is invalid).
    pub sensing_per_axis_arcsec: Option<f64>,
}

impl LevelInfo {
    /// Every scenario key the level's sweep set and its value: the axes'
    /// keys, then the linked keys.
    pub fn set_values(&self) -> impl Iterator<Item = (&str, f64)> {
        self.values.iter().chain(&self.linked).map(|(k, v)| (k.as_str(), *v))
    }
}

/// One level: its description and its scenario (or why it has none).
#[derive(Debug, Clone)]
pub struct Level {
    /// What the level is.
    pub info: LevelInfo,
    /// The level's scenario before the per-trial draws, or the validation
    /// message that fails every trial of the level.
    pub scenario: Result<Scenario, String>,
}

/// A campaign ready to run.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The campaign file's path.
    pub path: PathBuf,
    /// The parsed campaign file.
    pub file: CampaignFile,
    /// The base scenario.
    pub base: Scenario,
    /// The levels, in order.
    pub levels: Vec<Level>,
    /// Trials per level (the file's, or `--trials`).
    pub trials_per_level: u64,
    /// Orbit and epoch sampler, if the orbit is dispersed.
    pub orbit: Option<OrbitDispersion>,
    /// Mass-property sampler, if the spacecraft is dispersed.
    pub inertia: Option<InertiaDispersion>,
    /// SHA-256 over the campaign file, the base scenario and the trial count.
    pub digest: String,
}

fn cartesian(axes: &[(String, Vec<f64>)]) -> Vec<Vec<(String, f64)>> {
    let mut out = vec![vec![]];
    for (key, values) in axes {
        out = out
            .into_iter()
            .flat_map(|prefix| {
                values.iter().map(move |v| {
                    let mut p = prefix.clone();
                    p.push((key.clone(), *v));
                    p
                })
            })
            .collect();
    }
    out
}

/// The campaign file's name of key `j` of sweep axis `i` (0: the axis's own key).
fn sweep_key_name(i: usize, j: usize) -> String {
    if j == 0 {
        format!("sweep[{i}].key")
    } else {
        format!("sweep[{i}].also[{}].key", j - 1)
    }
}

/// The first sweep key (its campaign-file name, `key = value`, toml's message)
/// that the scenario refuses when it alone is set on `base` at its level
/// value `values` — an unknown key or one of another type.
fn refused_sweep_key(file: &CampaignFile, base: &toml::Value, values: &[(String, f64)]) -> Option<(String, String, String)> {
    file.sweep.iter().zip(values).enumerate().find_map(|(i, (axis, (_, x)))| {
        axis.assignments(*x).enumerate().find_map(|(j, (key, value))| {
            let mut v = base.clone();
            set_dotted(&mut v, key, value).ok()?;
            let refused = toml::Value::try_into::<Scenario>(v).err()?;
            Some((sweep_key_name(i, j), format!("{key} = {value}"), refused.message().to_string()))
        })
    })
}

impl Plan {
    /// Read, parse and validate `path` and its base scenario.
    pub fn load(path: &Path, trials_override: Option<u64>) -> Result<Self, CampaignError> {
        Self::load_with(path, trials_override, &[])
    }

    /// [`Plan::load`] with `--set` overrides applied to the base scenario
    /// (before the campaign's own keys and sweeps).
    pub fn load_with(path: &Path, trials_override: Option<u64>, overrides: &[Override]) -> Result<Self, CampaignError> {
        let text = std::fs::read_to_string(path).map_err(|source| CampaignError::Read { path: path.to_path_buf(), source })?;
        let file: CampaignFile = toml::from_str(&text).map_err(|e| {
            let message = match toml::from_str::<toml::Table>(&text) {
                Ok(t) if !t.contains_key("scenario") && (t.contains_key("epoch") || t.contains_key("orbit")) => {
                    "this is a scenario file (it has `epoch`/`[orbit]` and no `scenario = ...`), not a campaign: run it with \
                     `finepoint run`, or write a campaign file whose `scenario` key names it"
                        .to_string()
                }
                _ => e.to_string().trim_end().to_string(),
            };
            CampaignError::Parse { path: path.to_path_buf(), message }
        })?;
        file.validate().map_err(|source| CampaignError::Invalid { path: path.to_path_buf(), source })?;
        let scenario_path = path.parent().unwrap_or(Path::new(".")).join(&file.scenario);
        let mut all = Vec::with_capacity(file.set.len() + overrides.len());
        for (i, arg) in file.set.iter().enumerate() {
            let o = Override::parse(arg).map_err(|message| CampaignError::Key {
                path: path.to_path_buf(),
                key: format!("set[{i}]"),
                message: format!("{message} (allowed: a scenario key as `finepoint scenario --defaults` lists it)"),
            })?;
            all.push(o);
        }
        all.extend_from_slice(overrides);
        let overrides = &all[..];
        let base = load_scenario_with(&scenario_path, overrides)?;
        let base_text = std::fs::read_to_string(&scenario_path)
            .map_err(|source| CampaignError::Read { path: scenario_path.clone(), source })?;
        let base_value = toml::Value::Table(resolve_table(&base_text, &scenario_path, overrides)?);
        Self::build(path, file, base, base_value, trials_override)
    }

    /// A plan from a parsed campaign file and its loaded base scenario
    /// (`base_value`: the scenario's TOML tree, where sweeps set their keys);
    /// `path` names the campaign in errors.
    pub fn build(
        path: &Path,
        file: CampaignFile,
        base: Scenario,
        mut base_value: toml::Value,
        trials_override: Option<u64>,
    ) -> Result<Self, CampaignError> {
        let invalid = |source| CampaignError::Invalid { path: path.to_path_buf(), source };
        file.validate().map_err(invalid)?;
        if let Some(n) = trials_override {
            if n == 0 {
                return Err(CampaignError::Usage("`--trials` must be at least 1".into()));
            }
        }
        let mut common: Vec<(String, f64)> = Vec::new();
        if file.kind == Kind::ClosedLoop {
            let measure_s = match file.measure_s {
                Some(m) => m,
                None => base.clock.duration_s - file.warmup_s,
            };
            if measure_s < base.clock.period_s {
                return Err(invalid(finepoint_plant::validate::ConfigError::new(
                    "warmup_s",
                    file.warmup_s,
                    format!("less than the scenario's clock.duration_s = {} s by at least one tick", base.clock.duration_s),
                )));
            }
            common.push(("clock.duration_s".into(), file.warmup_s + measure_s));
        }
        common.extend(file.flight_model.set_knobs().map(|(k, v)| (format!("flight_model.{k}"), v)));
        common.extend(file.requirements.set().map(|(k, v)| (format!("requirements.{}", k.key), v)));
        for (key, v) in &common {
            set_dotted(&mut base_value, key, *v).map_err(|e| CampaignError::Key {
                path: path.to_path_buf(),
                key: key.clone(),
                message: e.to_string(),
            })?;
        }
        let axes: Vec<(String, Vec<f64>)> = file.sweep.iter().map(|a| (a.key.clone(), a.resolved())).collect();
        let mut levels = Vec::new();
        for (li, values) in cartesian(&axes).into_iter().enumerate() {
            let mut v = base_value.clone();
            let mut linked = Vec::new();
            for (i, (axis, (_, x))) in file.sweep.iter().zip(&values).enumerate() {
                for (j, (key, value)) in axis.assignments(*x).enumerate() {
                    set_dotted(&mut v, key, value).map_err(|e| CampaignError::Key {
                        path: path.to_path_buf(),
                        key: sweep_key_name(i, j),
                        message: e.to_string(),
                    })?;
                    if j > 0 {
                        linked.push((key.to_string(), value));
                    }
                }
            }
            // Unknown keys and wrong types are the campaign file's error,
            // named by the sweep key that the scenario refuses on its own.
            let scn: Scenario = v.try_into().map_err(|e: toml::de::Error| {
                let (key, message) = match refused_sweep_key(&file, &base_value, &values) {
                    Some((at, key, m)) => (at, format!("level {li}: the scenario does not accept `{key}`: {m}")),
                    None => (
                        if file.sweep.is_empty() { "flight_model".into() } else { "sweep".into() },
                        format!("level {li}: the scenario does not accept it: {}", e.message()),
                    ),
                };
                CampaignError::Key { path: path.to_path_buf(), key, message }
            })?;
            // Out-of-range values fail the level's trials, recorded.
            let scenario = scn.validate().map(|_| scn.clone()).map_err(|e| format!("invalid level {li}: {e}"));
            let sensing = match file.kind {
                Kind::Spectrum => None,
                Kind::ClosedLoop => scenario.as_ref().ok().and_then(|s| match s.telescope.noise {
                    // Set directly: the value itself (no round trip through radians).
                    TelescopeNoise::Direct { sigma_arcsec } => Some(sigma_arcsec),
                    TelescopeNoise::Budget { .. } => Telescope::new(&s.telescope, &s.sensing_budget, 1.0 / s.clock.period_s)
                        .ok()
                        .map(|t| t.sigma_rad() / ARCSEC_RAD),
                }),
            };
            levels.push(Level { info: LevelInfo { values, linked, sensing_per_axis_arcsec: sensing }, scenario });
        }
        let trials_per_level = trials_override.unwrap_or(file.trials_per_level);
        if levels.len() as u64 * trials_per_level > super::config::MAX_TRIALS {
            return Err(CampaignError::Usage(format!(
                "`--trials` = {trials_per_level} per level × {} levels is more than {} trials",
                levels.len(),
                super::config::MAX_TRIALS
            )));
        }
        let orbit = file.orbit.as_ref().map(|o| o.dispersion()).transpose().map_err(|e| invalid(e.under("orbit")))?;
        let inertia =
            file.spacecraft.as_ref().map(|s| s.dispersion(file.kind)).transpose().map_err(|e| invalid(e.under("spacecraft")))?;
        let identity = serde_json::to_string(&(&file, &base, trials_per_level)).expect("campaign types serialise");
        let digest = sha256_hex(identity.as_bytes());
        Ok(Self { path: path.to_path_buf(), file, base, levels, trials_per_level, orbit, inertia, digest })
    }

    /// Number of trials in the whole campaign.
    pub fn trials(&self) -> u64 {
        self.levels.len() as u64 * self.trials_per_level
    }

    /// The level of global trial `index`.
    pub fn level_of(&self, index: u64) -> usize {
        (index / self.trials_per_level) as usize
    }

    /// Measured window start, s.
    pub fn warmup_s(&self) -> f64 {
        self.file.warmup_s
    }

    /// What campaign.json carries of this plan ([`PlanSource`]).
    pub fn source(&self) -> Result<PlanSource, CampaignError> {
        let ser = |what: &str, r: Result<String, toml::ser::Error>| {
            r.map_err(|e| CampaignError::Usage(format!("cannot write the {what} into campaign.json as TOML: {e}")))
        };
        Ok(PlanSource {
            campaign_toml: ser("campaign file", toml::to_string(&self.file))?,
            scenario_toml: ser("base scenario", toml::to_string(&self.base))?,
            trials_per_level: self.trials_per_level,
        })
    }

    /// The plan `source` describes (`path` names it in errors); its digest
    /// is recomputed, so a caller compares it with the one it was given.
    pub fn from_source(source: &PlanSource, path: &Path) -> Result<Self, CampaignError> {
        let parse = |what: &str, e: toml::de::Error| CampaignError::Parse {
            path: path.to_path_buf(),
            message: format!("the {what} it carries: {}", e.message()),
        };
        let file: CampaignFile = toml::from_str(&source.campaign_toml).map_err(|e| parse("campaign file", e))?;
        let base: Scenario = toml::from_str(&source.scenario_toml).map_err(|e| parse("base scenario", e))?;
        let value: toml::Value = toml::from_str(&source.scenario_toml).map_err(|e| parse("base scenario", e))?;
        Self::build(path, file, base, value, Some(source.trials_per_level))
    }
}
