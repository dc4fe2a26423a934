//! Wheel defaults that fit the wheel (issue 26): a 3U with small reaction
//! wheels that gives only their size (rotor inertia, torque and speed
//! limits) gets friction, torque LSB, noise and imbalance scaled to them
//! (`finepoint_plant::wheels::scaled_defaults`) and points within 3× of the
//! same 3U on the ideal torquer — the reference; with the RW400-class values
//! it kept before, it pointed 10.6× worse (4.95″ against 0.465″ over 300 s).
//! A wheel given only part of its size is warned about, key by key; keys
//! that do nothing for the chosen actuator exit 2 naming the key.
//!
//! Seen failing: with `WheelSetConfig`'s file reading the RW400 values
//! instead of the scaled ones, the pointing test went red at the resolved
//! LSB (the RW400's 2.441e-7 N·m); that wheel points at 4.95″, above the
//! 3 × 0.465″ allowed. With `check_applicable` disabled, the refusal test
//! went red at `actuator.wheels.inertia_kg_m2` on the ideal torquer.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn finepoint(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_finepoint")).args(args).output().unwrap()
}

fn text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

fn repo(p: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p).to_str().unwrap().to_string()
}

/// A 3U (10 × 10 × 34 cm, 4 kg) at paper-demo's orbit, target and noise,
/// 300 s; `actuator` is its whole `[actuator]` part.
fn three_u(dir: &Path, name: &str, actuator: &str, plant_step_s: f64) -> PathBuf {
    let text = format!(
        "name = \"{name}\"\nseed = 1\nepoch = \"2020-05-01T01:00:00Z\"\n\
         [clock]\nduration_s = 300.0\nperiod_s = 1.0\nplant_step_s = {plant_step_s}\n\
         [orbit]\nsemi_major_axis_km = 6795.0\neccentricity = 0.0011\ninclination_deg = 51.6\n\
         [target]\nra_deg = 83.63\ndec_deg = 22.01\n\
         [spacecraft]\nsize_m = [0.1, 0.1, 0.34]\nmass_kg = 4.0\ncg_offset_m = [0.005, -0.005, 0.005]\n\
         [gyro]\nintegrating = true\n\
         [telescope]\nfov_half_angle_deg = 0.5\nnoise = {{ kind = \"direct\", sigma_arcsec = 0.5 }}\n\
         [environment]\ninterval_s = 1.0\n\
         [controller]\nkind = \"mpc\"\nhorizon = 20\n{actuator}"
    );
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

/// Small wheels for a 3U: 10 mN·m·s at 5000 rpm, 1 mN·m, a pyramid spun to ±1000 rpm.
const SMALL_WHEELS: &str = "[actuator]\nkind = \"reaction_wheels\"\n[actuator.wheels]\nlayout = \"pyramid\"\n\
    inertia_kg_m2 = 1.91e-5\ntorque_limit_nm = 1e-3\nspeed_limit_rpm = 5000.0\n\
    initial_speed_rpm = [1000.0, -1000.0, 1000.0, -1000.0]\n\
    [actuator.magnetorquer]\ndipole_limit_am2 = [0.2, 0.2, 0.2]\n";

fn rms_los(scenario: &Path, out: &Path) -> f64 {
    let o = finepoint(&["run", scenario.to_str().unwrap(), "--transport", "inproc", "--json", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    let s: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    s["rms_los_arcsec"].as_f64().unwrap()
}

#[test]
fn a_3u_with_small_wheels_points_near_its_ideal_torquer() {
    let tmp = tempfile::tempdir().unwrap();
    let wheels = three_u(tmp.path(), "wheels", SMALL_WHEELS, 0.001);
    let ideal = three_u(tmp.path(), "ideal", "", 0.01);
    // The resolved wheel: a 16-bit command over ±1 mN·m, Coulomb friction
    // 0.25 % of the limit (the RW400 class's share): not the RW400's values.
    let o = finepoint(&["scenario", "--resolve", wheels.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    let resolved: toml::Table = toml::from_str(&String::from_utf8_lossy(&o.stdout)).unwrap();
    let w = &resolved["actuator"]["wheels"];
    assert_eq!(w["torque_lsb_nm"].as_float(), Some(2.0 * 1e-3 / 65_536.0));
    assert!((w["coulomb_nm"].as_float().unwrap() - 2.5e-6).abs() < 1e-18, "{w}");
    assert!(!text(&o).contains("warning"), "a wheel given its whole size needs no warning: {}", text(&o));
    let (with_wheels, reference) = (rms_los(&wheels, &tmp.path().join("w")), rms_los(&ideal, &tmp.path().join("i")));
    assert!(with_wheels < 3.0 * reference, "3U on small wheels: {with_wheels}″ RMS, on the ideal torquer {reference}″");
}

#[test]
fn a_wheel_given_part_of_its_size_is_warned_about_key_by_key() {
    let tmp = tempfile::tempdir().unwrap();
    let partial = SMALL_WHEELS.replace("torque_limit_nm = 1e-3\nspeed_limit_rpm = 5000.0\n", "");
    let path = three_u(tmp.path(), "partial", &partial, 0.001);
    let o = finepoint(&["scenario", "--resolve", path.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    let err = String::from_utf8_lossy(&o.stderr);
    for key in ["actuator.wheels.torque_limit_nm", "actuator.wheels.speed_limit_rpm"] {
        assert!(err.contains(&format!("`{key}` stays at the RW400-class wheel's")), "no warning for {key}: {err}");
    }
    assert!(!err.contains("`actuator.wheels.inertia_kg_m2` stays"), "{err}");
}

#[test]
fn keys_that_do_nothing_for_the_actuator_exit_2_naming_the_key() {
    let cases = [
        ("configs/reaction-wheels.toml", "actuator.torque_limit_nm=1e-9", "actuator.torque_limit_nm"),
        ("configs/paper-demo.toml", "actuator.wheels.inertia_kg_m2=1e-5", "actuator.wheels.inertia_kg_m2"),
        ("configs/paper-demo.toml", "magnetometer.noise_t=2e-8", "magnetometer.noise_t"),
        ("configs/paper-demo.toml", "controller.desaturation_gain_per_s=1e-2", "controller.desaturation_gain_per_s"),
    ];
    for (file, set, key) in cases {
        let o = finepoint(&["scenario", "--resolve", &repo(file), "--set", set]);
        assert_eq!(o.status.code(), Some(2), "{file} --set {set}: {}", text(&o));
        assert!(text(&o).contains(&format!("`{key}`")), "{file} --set {set} does not name {key}: {}", text(&o));
    }
    // The ideal torquer's own limit is still its key.
    let o = finepoint(&["scenario", "--resolve", &repo("configs/paper-demo.toml"), "--set", "actuator.torque_limit_nm=1e-3"]);
    assert!(o.status.success(), "{}", text(&o));
}
