//! The plant's zero-order hold with a computational delay, against the
//! closed form: from rest, with a single-axis torque (no gyroscopic
//! coupling) and negligible environment (geostationary radius, centred
//! mass), holding u₀ for d and then u₁ for T − d gives ω(T) = (u₀ d + u₁ (T − d)) / J_xx.

use finepoint_runtime::plant_sim::PlantSim;
use finepoint_runtime::scenario::load_scenario;
use nalgebra::Vector3;
use std::path::Path;

#[test]
fn the_previous_command_acts_for_exactly_the_delay() {
    let mut scn = load_scenario(&Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/paper-demo.toml")).unwrap();
    scn.initial.attitude_error_arcsec = [0.0; 3];
    scn.initial.rate_arcsec_s = [0.0; 3];
    scn.spacecraft.cg_offset_m = [0.0; 3];
    scn.orbit.semi_major_axis_km = 42_164.0;
    let j_xx = 10.0 / 12.0 * (0.2f64.powi(2) + 0.1f64.powi(2));
    let (t, d) = (1.0, 0.3);
    let (u0, u1) = (1e-3, -4e-4);
    let mut plant = PlantSim::new(&scn).unwrap();
    plant.advance(&Vector3::new(u0, 0.0, 0.0).into(), 0); // u₀ held over the first period
    let (_, before) = plant.sample();
    let (_, interval) = plant.advance(&Vector3::new(u1, 0.0, 0.0).into(), 30);
    assert_eq!(interval.switch_steps, 30);
    let (s, after) = plant.sample();
    let expected = (u0 * d + u1 * (t - d)) / j_xx;
    let got = after.omega_b_rad_s.x - before.omega_b_rad_s.x;
    // Gravity gradient at GEO and the tiny rates' coupling: ≪ 1e-4 relative.
    assert!((got / expected - 1.0).abs() < 1e-4, "Δω {got:e} vs closed form {expected:e}");
    // Not the undelayed answer u₁ T / J (which differs by 0.7 here).
    assert!((got - u1 * t / j_xx).abs() > 0.5 * (u0 - u1).abs() * d / j_xx);
    // The actuator's report: previous u₀, current u₁, switched 0.3 s in.
    assert_eq!(s.command_previous_b_nm, [u0, 0.0, 0.0]);
    assert_eq!(s.command_current_b_nm, [u1, 0.0, 0.0]);
    assert_eq!(s.command_switch_ns, 300_000_000);
}
