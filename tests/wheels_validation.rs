//! Reaction-wheel scenario validation: a bad `[actuator.wheels]` value, a
//! plant step too coarse for the fastest wheel, and magnetorquers with the
//! ideal torquer each exit 2 with a message naming the key and what is
//! allowed; the shipped configs/reaction-wheels.toml is accepted.

use std::path::Path;
use std::process::{Command, Output};

fn finepoint(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_finepoint")).args(args).current_dir(env!("CARGO_MANIFEST_DIR")).output().unwrap()
}

fn resolve(sets: &[&str]) -> Output {
    let mut args = vec!["scenario", "--resolve", "configs/reaction-wheels.toml"];
    for s in sets {
        args.extend(["--set", s]);
    }
    finepoint(&args)
}

fn refused(sets: &[&str]) -> String {
    let o = resolve(sets);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(2), "{sets:?} should be refused with exit 2: {err}");
    assert!(!err.contains("panicked"), "{err}");
    err
}

#[test]
fn the_shipped_wheel_scenario_is_accepted() {
    assert!(Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/reaction-wheels.toml").exists());
    let o = resolve(&[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("reaction_wheels"), "{text}");
}

#[test]
fn a_bad_wheel_value_is_named_under_actuator_wheels() {
    let err = refused(&["actuator.wheels.torque_limit_nm=-0.001"]);
    assert!(err.contains("`actuator.wheels.torque_limit_nm`"), "{err}");
    // The shipped set is the 4-wheel pyramid.
    let err = refused(&["actuator.wheels.initial_speed_rpm=[100.0, 200.0]"]);
    assert!(err.contains("`actuator.wheels.initial_speed_rpm`") && err.contains("4 speeds"), "{err}");
    let err = refused(&["actuator.wheels.initial_speed_rpm=[100.0, 200.0, 9000.0, 0.0]"]);
    assert!(err.contains("`actuator.wheels.initial_speed_rpm[2]`"), "{err}");
    // The flight side's wheel keys are checked before any process starts.
    let err = refused(&["controller.wheel_bias_speed_rpm=6000.0"]);
    assert!(err.contains("`controller.wheel_bias_speed_rpm`"), "{err}");
    // Magnetorquers so strong that their torque margin eats the wheels' box:
    // the dipole limit is named, not the null-space share.
    let err = refused(&["actuator.magnetorquer.dipole_limit_am2=[100.0, 100.0, 100.0]"]);
    assert!(err.contains("`actuator.magnetorquer.dipole_limit_am2`"), "{err}");
    let err = refused(&["actuator.wheels.layout=\"hexagon\""]);
    assert!(err.contains("layout") && err.contains("orthogonal"), "{err}");
}

#[test]
fn a_step_too_coarse_for_the_fastest_wheel_names_the_step_and_the_largest_allowed() {
    // 10 steps per revolution at 5000 rpm: 2π / (10 · 523.6 rad/s) = 1.2e-3 s.
    let err = refused(&["clock.plant_step_s=0.002"]);
    assert!(err.contains("`clock.plant_step_s`"), "{err}");
    assert!(err.contains("1.200e-3 s") && err.contains("speed_limit_rpm = 5000"), "{err}");
    // A slower wheel class allows a coarser step: 1000 rpm → 6 ms.
    let o = resolve(&[
        "clock.plant_step_s=0.005",
        "actuator.wheels.speed_limit_rpm=1000.0",
        "actuator.wheels.initial_speed_rpm=[500.0, -500.0, 500.0, -500.0]",
        "controller.wheel_bias_speed_rpm=300.0",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // The ideal torquer has no such requirement.
    let o = finepoint(&["scenario", "--resolve", "configs/paper-demo.toml", "--set", "clock.plant_step_s=0.05"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn magnetorquers_without_wheels_are_refused_by_name() {
    let err = refused(&["actuator.kind=\"ideal\""]);
    assert!(err.contains("`actuator.magnetorquer`") && err.contains("reaction_wheels"), "{err}");
    let err = refused(&["actuator.magnetorquer.dipole_limit_am2=[0.4, 0.0, 0.4]"]);
    assert!(err.contains("`actuator.magnetorquer.dipole_limit_am2[1]`"), "{err}");
}

#[test]
fn a_bad_magnetometer_or_tachometer_is_named() {
    let err = refused(&["magnetometer.noise_t=-1e-9"]);
    assert!(err.contains("`magnetometer.noise_t`"), "{err}");
    let err = refused(&["tachometer.lsb_rpm=1000.0"]);
    assert!(err.contains("`tachometer.lsb_rpm`"), "{err}");
}
