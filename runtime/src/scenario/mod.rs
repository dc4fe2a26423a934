//! Scenario files: one TOML document describing a closed-loop run — clock,
//! orbit and epoch, target, initial error, spacecraft, actuator, sensors,
//! estimator and controller. Typed with `deny_unknown_fields`, defaults for
//! everything but what makes a scenario itself, and validated with errors
//! that name the file and the key.

mod config;
mod load;

pub use config::{ClockConfig, InitialConfig, OrbitConfig, Scenario, TargetConfig, TimingConfig};
pub use load::{load_scenario, parse_scenario, ScenarioError};
