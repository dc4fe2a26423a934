//! What `finepoint scenario --defaults` says an absent `[actuator.wheels]`
//! key is must be what the wheel set gets: each "(absent: X)" number in
//! the scenario reference equals the field of `WheelSetConfig::default()`
//! (a new user was told 1e-6 N·m/√Hz of torque noise while the wheels
//! flew 1e-8). Fails on any wheel key whose documented default drifts
//! from the code's.

use finepoint_plant::wheels::WheelSetConfig;
use finepoint_runtime::scenario::reference::{Presence, KEYS};

/// The first number after "(absent: " in a key's doc, if any.
fn documented_default(doc: &str) -> Option<f64> {
    let rest = &doc[doc.find("(absent: ")? + "(absent: ".len()..];
    let end = rest.find(|c: char| !(c.is_ascii_digit() || ".e-+".contains(c))).unwrap_or(rest.len());
    rest[..end].parse().ok()
}

#[test]
fn every_documented_wheel_default_is_the_codes() {
    let defaults = toml::Value::try_from(WheelSetConfig::default()).unwrap();
    let mut checked = 0;
    for key in KEYS.iter().filter(|k| matches!(k.presence, Presence::Optional(_))) {
        let Some(field) = key.key.strip_prefix("actuator.wheels.") else { continue };
        let Some(doc_value) = documented_default(key.doc) else { continue };
        let Some(code_value) = defaults.get(field).and_then(|v| v.as_float().or(v.as_integer().map(|i| i as f64))) else {
            continue;
        };
        assert!(
            // The reference rounds to 4–6 significant digits.
            (doc_value - code_value).abs() <= 1e-3 * code_value.abs(),
            "{}: the reference says absent means {doc_value}, the code's default is {code_value}",
            key.key
        );
        checked += 1;
    }
    // cant, rotor inertia, torque and speed limits, friction (3), LSB, noise, imbalance (2).
    assert!(checked >= 10, "only {checked} wheel defaults compared");
}
