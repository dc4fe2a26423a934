//! The estimator node hands the filter the wheels' motor-torque noise as
//! the flight model states it: on the default 4-wheel pyramid (cant
//! arctan √2, every spin-axis component ±1/√3) independent motor noises of
//! density ρ give the body torque density ρ² Σ a_j a_jᵀ = (4/3) ρ² I; with
//! the ideal torquer the filter gets none. (How the filter uses it:
//! components/estimator/tests/actuator_noise.rs.) Fails if the node drops
//! the noise, uses the plant's truth instead of the flight model, or sums
//! the axes wrongly.

use finepoint_runtime::nodes::EstimatorNode;
use finepoint_runtime::scenario::{parse_scenario, Scenario};
use nalgebra::Matrix3;
use std::path::Path;

fn scenario(name: &str, extra: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs").join(name);
    let text = format!("{}\n{extra}", std::fs::read_to_string(&path).unwrap());
    parse_scenario(&text, &path).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_pyramid_gives_four_thirds_rho_squared_per_axis() {
    let scn = scenario("reaction-wheels.toml", "");
    let rho = scn.flight_model().unwrap().wheels.expect("reaction-wheels.toml flies wheels").torque_noise_nm_rt_hz;
    assert!(rho > 0.0, "the shipped wheels have motor noise");
    let node = EstimatorNode::from_scenario(&scn).unwrap();
    let s = node.filter().model().actuator_torque_noise_b;
    let want = Matrix3::identity() * (4.0 / 3.0 * rho * rho);
    assert!((s - want).norm() <= 1e-9 * want.norm(), "S = {s:.4e}, want {want:.4e}");
}

#[test]
fn the_ideal_torquer_gives_none() {
    let node = EstimatorNode::from_scenario(&scenario("paper-demo.toml", "")).unwrap();
    assert_eq!(node.filter().model().actuator_torque_noise_b, Matrix3::zeros());
}
