//! Scenario files: one TOML document describing a closed-loop run — clock,
//! orbit and epoch, target, initial error, spacecraft, actuator, sensors,
//! estimator and controller. Typed with `deny_unknown_fields`, defaults for
//! everything but what makes a scenario itself, and validated with errors
//! that name the file, the line and the key. `--set` overrides apply to the
//! TOML before it is deserialised; [`reference`] documents every key.

mod actuator;
mod clock;
mod config;
mod flight_model;
mod flight_model_config;
mod load;
mod locate;
mod overrides;
mod plausible;
mod pointing;
pub mod reference;
mod report;
mod requirements;
mod timing;
mod true_spacecraft;
mod wheel_size;

pub use actuator::{check_applicable, ActuatorConfig, ActuatorKind};
pub use clock::ClockConfig;
pub use config::Scenario;
pub use flight_model::{streams as flight_model_streams, FlightModel, SensorMountings};
pub use flight_model_config::FlightModelConfig;
pub use load::{load_scenario, load_scenario_with, parse_scenario, parse_scenario_with, resolve_table, ScenarioError};
pub use locate::KeyMap;
pub use overrides::{apply_overrides, parse_overrides, Override};
pub use plausible::{inapplicable, warnings, Warning, MPC_ONLY_KEYS};
pub use pointing::{InitialConfig, OrbitConfig, TargetConfig};
pub use report::ReportConfig;
pub use requirements::{RequirementKey, RequirementsConfig, MAX_COUNT_LIMIT, REQUIREMENT_KEYS};
pub use timing::{check_tick_count, ApplyCommand, TimingConfig, MAX_TICKS};
pub use true_spacecraft::TrueSpacecraftConfig;
