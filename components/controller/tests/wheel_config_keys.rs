//! The `[controller]` wheel keys: out-of-range values are refused naming the
//! key and what is allowed, including a bias speed the flight model's wheel
//! set cannot reach.

use finepoint_controller::wheels::WheelCommander;
use finepoint_controller::ControllerConfig;
use finepoint_plant::wheels::{WheelLayout, WheelSetConfig};

#[test]
fn bad_wheel_keys_name_the_key() {
    for (key, cfg) in [
        ("wheel_bias_speed_rpm", ControllerConfig { wheel_bias_speed_rpm: -1.0, ..Default::default() }),
        ("wheel_null_gain_per_s", ControllerConfig { wheel_null_gain_per_s: f64::NAN, ..Default::default() }),
        ("wheel_null_torque_fraction", ControllerConfig { wheel_null_torque_fraction: 0.9, ..Default::default() }),
        ("desaturation_gain_per_s", ControllerConfig { desaturation_gain_per_s: -1e-3, ..Default::default() }),
    ] {
        let e = cfg.validate().unwrap_err();
        assert_eq!(e.key, key, "{e}");
        assert!(e.allowed.contains('['), "{e}");
    }
    ControllerConfig::default().validate().unwrap();
    // A bias at or above the wheels' speed limit cannot be held.
    let pyr = WheelSetConfig { layout: WheelLayout::Pyramid, ..WheelSetConfig::default() };
    let cfg = ControllerConfig { wheel_bias_speed_rpm: 5000.0, ..Default::default() };
    let e = WheelCommander::new(&pyr, None, &cfg).unwrap_err();
    assert_eq!(e.key, "controller.wheel_bias_speed_rpm", "{e}");
    assert!(e.allowed.contains("speed_limit_rpm"), "{e}");
    // A wheel set the plant would refuse is refused here too, under its table.
    let bad = WheelSetConfig { torque_limit_nm: 0.0, ..WheelSetConfig::default() };
    let e = WheelCommander::new(&bad, None, &ControllerConfig::default()).unwrap_err();
    assert_eq!(e.key, "actuator.wheels.torque_limit_nm", "{e}");
}
