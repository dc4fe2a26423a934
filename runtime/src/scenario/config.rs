//! The scenario's typed structure: the sections of a scenario file and
//! the checks that span sections (each section's type is in its own module).

use super::actuator::{is_default, ActuatorConfig, ActuatorKind};
use super::clock::ClockConfig;
use super::flight_model_config::FlightModelConfig;
use super::pointing::{orbit_error, InitialConfig, OrbitConfig, TargetConfig};
use super::report::ReportConfig;
use super::requirements::RequirementsConfig;
use super::timing::TimingConfig;
use super::true_spacecraft::TrueSpacecraftConfig;
use finepoint_controller::ControllerConfig;
use finepoint_estimator::MekfConfig;
use finepoint_plant::environment::EnvironmentConfig;
use finepoint_plant::spacecraft::SpacecraftConfig;
use finepoint_plant::time::Epoch;
use finepoint_plant::validate::{in_range, positive, ConfigError};
use finepoint_sensors::budget::SensingBudget;
use finepoint_sensors::gyro::GyroConfig;
use finepoint_sensors::magnetometer::MagnetometerConfig;
use finepoint_sensors::star_tracker::StarTrackerConfig;
use finepoint_sensors::tachometer::TachometerConfig;
use finepoint_sensors::telescope::TelescopeConfig;
use serde::{Deserialize, Serialize};

/// A closed-loop scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Short name, used in reports.
    pub name: String,
    /// One line on what the scenario is for.
    #[serde(default)]
    pub description: String,
    /// Seed of every random stream of the run.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// The `--set section.key=value` overrides this scenario was resolved
    /// with, in order (written by finepoint when it applies them, so the log
    /// header and the resolved text say what was changed; the values are
    /// already in the other keys).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub overrides: Vec<String>,
    /// Clock: duration, control period, plant step.
    #[serde(default)]
    pub clock: ClockConfig,
    /// Start epoch, UTC `YYYY-MM-DDTHH:MM:SSZ`.
    pub epoch: String,
    /// Orbit at the epoch.
    pub orbit: OrbitConfig,
    /// The pointing target (and guide star).
    #[serde(default)]
    pub target: TargetConfig,
    /// Initial pointing error.
    #[serde(default)]
    pub initial: InitialConfig,
    /// Spacecraft properties (nominal: what the flight model defaults to).
    #[serde(default)]
    pub spacecraft: SpacecraftConfig,
    /// How the true spacecraft the plant simulates differs from `[spacecraft]`.
    #[serde(default, skip_serializing_if = "TrueSpacecraftConfig::is_nominal")]
    pub true_spacecraft: TrueSpacecraftConfig,
    /// Actuator.
    #[serde(default)]
    pub actuator: ActuatorConfig,
    /// Gyro.
    #[serde(default)]
    pub gyro: GyroConfig,
    /// Star tracker.
    #[serde(default)]
    pub star_tracker: StarTrackerConfig,
    /// Telescope guide-star sensor.
    #[serde(default)]
    pub telescope: TelescopeConfig,
    /// Magnetometer (sampled only with reaction wheels).
    #[serde(default, skip_serializing_if = "is_default")]
    pub magnetometer: MagnetometerConfig,
    /// Wheel tachometers (reaction wheels only).
    #[serde(default, skip_serializing_if = "is_default")]
    pub tachometer: TachometerConfig,
    /// Sensing-budget constants (for telescope noise of kind "budget").
    #[serde(default)]
    pub sensing_budget: SensingBudget,
    /// How often the plant evaluates the slowly varying environment.
    #[serde(default)]
    pub environment: EnvironmentConfig,
    /// Estimator tuning.
    #[serde(default)]
    pub estimator: MekfConfig,
    /// Controller.
    #[serde(default)]
    pub controller: ControllerConfig,
    /// What the flight software believes (estimator and controller).
    #[serde(default)]
    pub flight_model: FlightModelConfig,
    /// Deadlines, computational delay and test knobs of the real-time runtime.
    #[serde(default)]
    pub timing: TimingConfig,
    /// How the summary judges the pointing (settled window, settling threshold).
    #[serde(default)]
    pub report: ReportConfig,
    /// What the run must achieve to pass (absent: no requirement; the run
    /// passes when it completes without losing the guide star).
    #[serde(default, skip_serializing_if = "RequirementsConfig::is_empty")]
    pub requirements: RequirementsConfig,
}

fn default_seed() -> u64 {
    1
}

impl Scenario {
    /// The `--set` overrides the scenario was resolved with (`controller.horizon=50`), in order.
    pub fn overrides(&self) -> &[String] {
        &self.overrides
    }

    /// Number of ticks in the run.
    pub fn ticks(&self) -> u64 {
        (self.clock.duration_s / self.clock.period_s).round() as u64
    }

    /// The parsed epoch.
    pub fn epoch(&self) -> Result<Epoch, ConfigError> {
        Epoch::parse(&self.epoch).map_err(|e| ConfigError::new("epoch", format!("\"{}\"", self.epoch), e.to_string()))
    }

    /// Check every section; keys are dotted paths into the file.
    pub fn validate(&self) -> Result<(), ConfigError> {
        if self.name.trim().is_empty() {
            return Err(ConfigError::new("name", "\"\"", "a non-empty name"));
        }
        let c = &self.clock;
        in_range("clock.period_s", c.period_s, 1e-3, 60.0)?;
        in_range("clock.duration_s", c.duration_s, c.period_s, 1e7)?;
        super::timing::check_tick_count(c)?;
        in_range("clock.plant_step_s", c.plant_step_s, 1e-5, c.period_s)?;
        let steps = c.period_s / c.plant_step_s;
        if (steps - steps.round()).abs() > 1e-9 * steps {
            return Err(ConfigError::new("clock.plant_step_s", c.plant_step_s, "a step that divides clock.period_s exactly"));
        }
        self.epoch()?;
        let o = &self.orbit;
        positive("orbit.semi_major_axis_km", o.semi_major_axis_km)?;
        o.elements().validate().map_err(|e| orbit_error(e, o))?;
        in_range("target.ra_deg", self.target.ra_deg, -360.0, 360.0)?;
        in_range("target.dec_deg", self.target.dec_deg, -90.0, 90.0)?;
        in_range("target.roll_deg", self.target.roll_deg, -360.0, 360.0)?;
        for (i, v) in self.initial.attitude_error_arcsec.iter().enumerate() {
            in_range(&format!("initial.attitude_error_arcsec[{i}]"), *v, -36_000.0, 36_000.0)?;
        }
        for (i, v) in self.initial.rate_arcsec_s.iter().enumerate() {
            in_range(&format!("initial.rate_arcsec_s[{i}]"), *v, -3_600.0, 3_600.0)?;
        }
        self.spacecraft.validate().map_err(|e| e.under("spacecraft"))?;
        self.true_spacecraft.validate(self.spacecraft.size_m).map_err(|e| e.under("true_spacecraft"))?;
        self.actuator.validate(c)?;
        super::actuator::check_applicable(&self.actuator, &self.controller, &self.magnetometer, &self.tachometer)?;
        self.magnetometer.validate().map_err(|e| e.under("magnetometer"))?;
        self.tachometer.validate().map_err(|e| e.under("tachometer"))?;
        self.gyro.validate().map_err(|e| e.under("gyro"))?;
        self.star_tracker.validate().map_err(|e| e.under("star_tracker"))?;
        self.telescope.validate().map_err(|e| e.under("telescope"))?;
        self.sensing_budget.validate().map_err(|e| e.under("sensing_budget"))?;
        self.environment.validate().map_err(|e| e.under("environment"))?;
        self.estimator.validate().map_err(|e| e.under("estimator"))?;
        self.controller.validate().map_err(|e| e.under("controller"))?;
        self.flight_model.validate().map_err(|e| e.under("flight_model"))?;
        self.timing.validate(&self.clock).map_err(|e| e.under("timing"))?;
        self.report.validate().map_err(|e| e.under("report"))?;
        self.requirements.validate().map_err(|e| e.under("requirements"))?;
        if self.actuator.kind == ActuatorKind::ReactionWheels {
            // The flight side's wheel keys (bias speed, null-space share, the
            // torque box) are checked where the allocation is built: here,
            // before any node process starts, so a bad one exits 2 on every
            // transport.
            self.flight_model()?;
        }
        Ok(())
    }
}
