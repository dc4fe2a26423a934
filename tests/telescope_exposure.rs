//! The telescope sample is the mean line of sight over its exposure
//! [t_k−1, t_k], not the instantaneous value at t_k: spinning at a constant
//! 10″/s about the body z axis, the guide star's yaw angle moves linearly,
//! so the exposure mean is the midpoint of the two instants' true angles —
//! 5″ away from the instantaneous value. Also: the substep RMS sees the
//! motion between ticks.

use finepoint_plant::constants::ARCSEC_RAD;
use finepoint_runtime::plant_sim::PlantSim;
use finepoint_runtime::scenario::load_scenario;
use finepoint_sensors::telescope::{los_angles_rad, TelescopeNoise};
use nalgebra::Vector3;
use std::path::Path;

#[test]
fn telescope_sample_is_the_exposure_mean() {
    let mut scn = load_scenario(&Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/paper-demo.toml")).unwrap();
    scn.initial.attitude_error_arcsec = [0.0; 3];
    scn.initial.rate_arcsec_s = [0.0, 0.0, 10.0];
    // No CG offset (no drag or solar torque) and a geostationary radius
    // (gravity gradient 240× weaker than in LEO): the rate stays constant.
    scn.spacecraft.cg_offset_m = [0.0; 3];
    scn.orbit.semi_major_axis_km = 42_164.0;
    scn.telescope.noise = TelescopeNoise::Direct { sigma_arcsec: 1e-4 };
    let star_n = scn.target.direction_n();
    let mut plant = PlantSim::new(&scn).unwrap();
    let yaw = |q: &nalgebra::UnitQuaternion<f64>| los_angles_rad(&q.inverse_transform_vector(&star_n))[0] / ARCSEC_RAD;
    let (_, mut before) = plant.sample();
    let (mut checked, mut sum_sq_ticks, mut sum_sq_steps) = (0, 0.0, 0.0);
    for _ in 0..30 {
        let (_, interval) = plant.advance(&Vector3::zeros().into(), 0);
        sum_sq_steps += interval.los_err_sq_mean_rad2;
        let (s, now) = plant.sample();
        let (y0, y1) = (yaw(&before.q_bn), yaw(&now.q_bn));
        let measured = s.telescope_los_rad[0] / ARCSEC_RAD;
        assert!((measured - 0.5 * (y0 + y1)).abs() < 0.01, "tick {}: {measured} vs midpoint {}", s.tick, 0.5 * (y0 + y1));
        assert!((measured - y1).abs() > 4.9, "tick {}: the instantaneous value was sampled", s.tick);
        sum_sq_ticks += (y1 * ARCSEC_RAD).powi(2);
        before = now;
        checked += 1;
    }
    assert_eq!(checked, 30);
    // The LOS error grows linearly, |e| = 10″/s · t: the substep figure is
    // the mean of e² over the 100 step ends of each interval (closed form
    // below), smaller than e² at the intervals' ends.
    let (n, h) = (100.0, 0.01);
    let mut expect_steps = 0.0;
    for k in 0..30 {
        for i in 1..=100 {
            let t = k as f64 + i as f64 * h;
            expect_steps += (10.0 * t * ARCSEC_RAD).powi(2) / n;
        }
    }
    assert!((sum_sq_steps / expect_steps - 1.0).abs() < 1e-3, "{sum_sq_steps} vs {expect_steps}");
    assert!(sum_sq_steps < sum_sq_ticks);
}
