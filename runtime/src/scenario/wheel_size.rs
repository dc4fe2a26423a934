//! The reaction wheels' size keys — rotor inertia, torque limit, speed
//! limit — describe one wheel; the friction, resolution, noise and
//! imbalance a scenario leaves out are scaled to that wheel
//! (`finepoint_plant::wheels::scaled_defaults`). A scenario that gives some
//! size keys and not the others keeps the RW400-class value for the others:
//! a warning names each, so no value silently stays at another wheel's.

use super::plausible::Warning;
use super::{ActuatorKind, Scenario};
use finepoint_plant::wheels::{REFERENCE_INERTIA_KG_M2, REFERENCE_SPEED_LIMIT_RPM, REFERENCE_TORQUE_LIMIT_NM};

/// The size keys of `[actuator.wheels]`, their RW400-class values and units.
const SIZE_KEYS: [(&str, f64, &str); 3] = [
    ("inertia_kg_m2", REFERENCE_INERTIA_KG_M2, "kg·m²"),
    ("torque_limit_nm", REFERENCE_TORQUE_LIMIT_NM, "N·m"),
    ("speed_limit_rpm", REFERENCE_SPEED_LIMIT_RPM, "rpm"),
];

/// One warning per size key that `resolved` (the scenario's TOML after
/// overrides) leaves at the RW400-class value while it sets another size
/// key: the wheel is then partly another wheel.
pub fn warnings(scn: &Scenario, resolved: &toml::Table) -> Vec<Warning> {
    if scn.actuator.kind != ActuatorKind::ReactionWheels {
        return Vec::new();
    }
    let wheels = resolved.get("actuator").and_then(|a| a.get("wheels")).and_then(|w| w.as_table());
    let given: Vec<&str> = SIZE_KEYS.iter().map(|k| k.0).filter(|k| wheels.is_some_and(|w| w.contains_key(*k))).collect();
    if given.is_empty() {
        return Vec::new();
    }
    let named = given.iter().map(|k| format!("actuator.wheels.{k}")).collect::<Vec<_>>().join(", ");
    SIZE_KEYS
        .iter()
        .filter(|(k, _, _)| !given.contains(k))
        .map(|(k, v, unit)| {
            let key = format!("actuator.wheels.{k}");
            Warning {
                message: format!(
                    "`{key}` stays at the RW400-class wheel's {v:.4e} {unit} while {named} describes another wheel: \
                     set it to your wheel's (it also scales the default friction, torque LSB and noise, and imbalance)"
                ),
                key,
            }
        })
        .collect()
}
