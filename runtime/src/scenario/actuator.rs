//! The actuator (TOML `[actuator]`): the ideal torquer or reaction wheels
//! (with optional magnetorquers), and which keys apply to which — a key
//! that does nothing for the chosen actuator is refused by name
//! ([`check_applicable`]) rather than silently ignored.

use super::clock::ClockConfig;
use finepoint_controller::ControllerConfig;
use finepoint_plant::actuator::DEFAULT_TORQUE_LIMIT_NM;
use finepoint_plant::magnetic::MagnetorquerConfig;
use finepoint_plant::validate::{positive, ConfigError};
use finepoint_plant::wheels::{WheelLayout, WheelSetConfig};
use finepoint_sensors::magnetometer::MagnetometerConfig;
use finepoint_sensors::tachometer::TachometerConfig;
use serde::{Deserialize, Serialize};

/// Which actuator turns the spacecraft (TOML `[actuator] kind`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ActuatorKind {
    /// An ideal body torquer with a per-axis limit (the study's choice; default).
    #[default]
    Ideal,
    /// Reaction wheels (`[actuator.wheels]`), optionally with magnetorquers
    /// for momentum dumping (`[actuator.magnetorquer]`).
    ReactionWheels,
}

pub(super) fn is_default<T: Default + PartialEq>(v: &T) -> bool {
    *v == T::default()
}

/// Actuator configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ActuatorConfig {
    /// `"ideal"` (default) or `"reaction_wheels"`.
    pub kind: ActuatorKind,
    /// The ideal torquer's per-axis torque limit, N·m (absent: 2e-3). Only
    /// with `kind = "ideal"`: reaction wheels have their limits in
    /// `[actuator.wheels]`, and a scenario that sets this key with them is
    /// refused (the controller's limit is `flight_model.torque_limit_nm`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub torque_limit_nm: Option<f64>,
    /// The reaction-wheel set (only with `kind = "reaction_wheels"`;
    /// defaults: the RW400 class of `finepoint_plant::wheels`, with the
    /// friction, resolution, noise and imbalance a file leaves out scaled to
    /// the wheel's inertia and limits — `finepoint_plant::wheels::scaled_defaults`).
    #[serde(skip_serializing_if = "is_default")]
    pub wheels: WheelSetConfig,
    /// Magnetorquers for momentum dumping (reaction wheels only; absent =
    /// none, the wheels' momentum is not managed).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub magnetorquer: Option<MagnetorquerConfig>,
}

impl Default for ActuatorConfig {
    fn default() -> Self {
        Self { kind: ActuatorKind::Ideal, torque_limit_nm: None, wheels: WheelSetConfig::default(), magnetorquer: None }
    }
}

impl ActuatorConfig {
    /// The ideal torquer's per-axis limit, N·m (`torque_limit_nm` or its
    /// default, 2e-3).
    pub fn ideal_torque_limit_nm(&self) -> f64 {
        self.torque_limit_nm.unwrap_or(DEFAULT_TORQUE_LIMIT_NM)
    }

    /// With reaction wheels: every `actuator.wheels` key, the plant step
    /// against the fastest wheel, and `actuator.magnetorquer`; with the
    /// ideal torquer: no magnetorquer (it would dump momentum the ideal
    /// torquer does not store).
    pub fn validate(&self, clock: &ClockConfig) -> Result<(), ConfigError> {
        match self.kind {
            ActuatorKind::Ideal => {
                if let Some(t) = self.torque_limit_nm {
                    positive("actuator.torque_limit_nm", t)?;
                }
                if let Some(m) = &self.magnetorquer {
                    return Err(ConfigError::new(
                        "actuator.magnetorquer",
                        format!("{:?}", m.dipole_limit_am2),
                        "no [actuator.magnetorquer] with kind = \"ideal\" (magnetorquers dump reaction-wheel momentum: set actuator.kind = \"reaction_wheels\", or remove the section)",
                    ));
                }
            }
            ActuatorKind::ReactionWheels => {
                if let Some(t) = self.torque_limit_nm {
                    return Err(ConfigError::new(
                        "actuator.torque_limit_nm",
                        t,
                        "no actuator.torque_limit_nm with kind = \"reaction_wheels\" (it is the ideal torquer's limit and does nothing for wheels): \
                         set each wheel's motor limit with actuator.wheels.torque_limit_nm, or the controller's per-axis limit with \
                         flight_model.torque_limit_nm",
                    ));
                }
                self.wheels.validate().map_err(|e| e.under("actuator.wheels"))?;
                // The phases do not matter to the step limit.
                let max = self.wheels.build(&mut crate::seeds::trial_rng(0, 0))?.max_step_s();
                if clock.plant_step_s > max {
                    return Err(ConfigError::new(
                        "clock.plant_step_s",
                        clock.plant_step_s,
                        format!(
                            "a step ≤ {max:.3e} s with reaction wheels: at least {} steps per revolution of a wheel at actuator.wheels.speed_limit_rpm = {} (a step that also divides clock.period_s, e.g. {})",
                            finepoint_plant::wheels::MIN_STEPS_PER_REVOLUTION,
                            self.wheels.speed_limit_rpm,
                            suggested_step_s(clock.period_s, max)
                        ),
                    ));
                }
                if let Some(m) = &self.magnetorquer {
                    m.build().map_err(|e| e.under("actuator.magnetorquer"))?;
                }
            }
        }
        Ok(())
    }
}

/// A round step ≤ `max_s` (1, 2 or 5 × 10ⁿ s) that divides `period_s`, for
/// the error message; the largest dividing step when none is round.
fn suggested_step_s(period_s: f64, max_s: f64) -> f64 {
    let divides = |h: f64| {
        let n = period_s / h;
        (n - n.round()).abs() <= 1e-9 * n
    };
    let top = max_s.log10().ceil() as i32;
    (top - 6..=top)
        .rev()
        .flat_map(|e| [5.0, 2.0, 1.0].map(|m| m * 10f64.powi(e)))
        .find(|h| *h <= max_s && divides(*h))
        .unwrap_or(period_s / (period_s / max_s).ceil())
}

/// Refuse a value that does nothing for the chosen actuator, naming its
/// key (the keys' defaults do nothing anywhere and pass): with the ideal
/// torquer any `[actuator.wheels]`, `[magnetometer]` or `[tachometer]` key
/// and the controller's wheel keys; with reaction wheels
/// `actuator.torque_limit_nm` (in [`ActuatorConfig::validate`]), the
/// pyramid-only keys (`actuator.wheels.cant_deg`, the null-space law's
/// `controller.wheel_*`) on three orthogonal wheels, and
/// `controller.desaturation_gain_per_s` without `[actuator.magnetorquer]`.
pub fn check_applicable(
    actuator: &ActuatorConfig,
    controller: &ControllerConfig,
    magnetometer: &MagnetometerConfig,
    tachometer: &TachometerConfig,
) -> Result<(), ConfigError> {
    let d = ControllerConfig::default();
    let null_space = [
        ("wheel_bias_speed_rpm", controller.wheel_bias_speed_rpm, d.wheel_bias_speed_rpm),
        ("wheel_null_gain_per_s", controller.wheel_null_gain_per_s, d.wheel_null_gain_per_s),
        ("wheel_null_torque_fraction", controller.wheel_null_torque_fraction, d.wheel_null_torque_fraction),
    ];
    let desaturation = ("desaturation_gain_per_s", controller.desaturation_gain_per_s, d.desaturation_gain_per_s);
    let changed =
        |keys: &[(&'static str, f64, f64)]| keys.iter().find(|(_, v, d)| v != d).map(|(k, v, _)| (format!("controller.{k}"), *v));
    let refuse = |key: String, value: String, allowed: &str| Err(ConfigError::new(key, value, allowed.to_string()));
    match actuator.kind {
        ActuatorKind::Ideal => {
            let ideal =
                "a key for the chosen actuator: kind = \"ideal\" (the default) has no reaction wheels, so it does nothing; \
                         set actuator.kind = \"reaction_wheels\", or remove it";
            if let Some((key, value)) = first_difference(&actuator.wheels, &WheelSetConfig::default()) {
                return refuse(format!("actuator.wheels.{key}"), value, ideal);
            }
            if let Some((key, value)) = first_difference(magnetometer, &MagnetometerConfig::default()) {
                return refuse(format!("magnetometer.{key}"), value, ideal);
            }
            if let Some((key, value)) = first_difference(tachometer, &TachometerConfig::default()) {
                return refuse(format!("tachometer.{key}"), value, ideal);
            }
            if let Some((key, value)) = changed(&null_space).or(changed(&[desaturation])) {
                return refuse(key, value.to_string(), ideal);
            }
        }
        ActuatorKind::ReactionWheels => {
            if actuator.wheels.layout == WheelLayout::Orthogonal {
                let pyramid = "a key for the chosen wheels: it acts on the 4-wheel pyramid only (actuator.wheels.layout = \"pyramid\"); \
                               three orthogonal wheels have no cant and no null space, so it does nothing; remove it or set the layout";
                let cant = actuator.wheels.cant_deg;
                if cant != WheelSetConfig::default().cant_deg {
                    return refuse("actuator.wheels.cant_deg".into(), cant.to_string(), pyramid);
                }
                if let Some((key, value)) = changed(&null_space) {
                    return refuse(key, value.to_string(), pyramid);
                }
            }
            if let (None, Some((key, value))) = (&actuator.magnetorquer, changed(&[desaturation])) {
                return refuse(
                    key,
                    value.to_string(),
                    "a key for the chosen actuator: it is the magnetorquers' momentum-dumping gain and there is no \
                     [actuator.magnetorquer], so it does nothing; add the section or remove the key",
                );
            }
        }
    }
    Ok(())
}

/// Wheel keys whose defaults follow the wheel's size: a difference there
/// comes from a size key, which is the one to name.
const SCALED_WHEEL_KEYS: [&str; 6] = [
    "viscous_nm_s_rad",
    "coulomb_nm",
    "torque_lsb_nm",
    "torque_noise_nm_rt_hz",
    "static_imbalance_kg_m",
    "dynamic_imbalance_kg_m2",
];

/// A key whose value differs between `a` and `b`, with `a`'s value: the
/// first in the serialised order, a scaled wheel key only when no other
/// key differs.
fn first_difference<T: Serialize>(a: &T, b: &T) -> Option<(String, String)> {
    let (a, b) = (toml::Table::try_from(a).ok()?, toml::Table::try_from(b).ok()?);
    let mut differ: Vec<_> = a.iter().filter(|(k, v)| b.get(*k) != Some(*v)).collect();
    differ.sort_by_key(|(k, _)| SCALED_WHEEL_KEYS.contains(&k.as_str()));
    differ.first().map(|(k, v)| (k.to_string(), v.to_string()))
}
