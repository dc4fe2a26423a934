//! Guards the interpolated environment (`EnvironmentTrack`) against the
//! direct per-step evaluation (`DisturbanceInputs::with_atmosphere` on an
//! independently stepped propagator) along an eccentric orbit through an
//! eclipse: with knots at every step it is that evaluation bit for bit;
//! with 0.1 s knots the density is within 5e-6 relative and the shadow
//! factor within 1e-3 (1 s knots: 5e-5 and 2e-2).

use finepoint_plant::disturbances::DisturbanceInputs;
use finepoint_plant::environment::{EnvironmentConfig, EnvironmentTrack, HarrisPriester};
use finepoint_plant::orbit::{KeplerElements, OrbitPropagator, OrbitState};
use finepoint_plant::time::Epoch;
use nalgebra::UnitQuaternion;

const STEP_S: f64 = 0.01;

/// A 400 × 800 km orbit (e ≈ 0.03) at an epoch whose first hour crosses
/// the Earth's shadow, and a fixed attitude.
fn setup() -> (OrbitPropagator, f64, UnitQuaternion<f64>) {
    let mut el = KeplerElements::circular(6_978_137.0, 51.6_f64.to_radians());
    el.eccentricity = 0.0287;
    let jd0 = Epoch::from_utc(2015, 3, 20, 0, 0, 0.0).unwrap().jd_utc();
    (OrbitPropagator::new(OrbitState::from_elements(&el)), jd0, UnitQuaternion::from_euler_angles(0.1, -0.2, 0.3))
}

/// Worst density (relative) and shadow (absolute) errors over `seconds`,
/// and whether the run saw umbra and penumbra.
fn compare(interval_s: f64, seconds: f64) -> (f64, f64, bool) {
    let (orbit, jd0, q) = setup();
    let mut track = EnvironmentTrack::new(orbit.clone(), jd0, STEP_S, &EnvironmentConfig { interval_s });
    let mut reference = orbit;
    let atm = HarrisPriester::default();
    let (mut rho_err, mut shadow_err, mut umbra, mut penumbra) = (0.0_f64, 0.0_f64, false, false);
    for _ in 0..(seconds / STEP_S) as usize {
        let want = DisturbanceInputs::with_atmosphere(reference.state(), jd0 + reference.t_s() / 86_400.0, &q, &atm);
        let got = track.inputs(&q);
        if interval_s == 0.0 {
            assert_eq!(got, want);
        }
        assert_eq!((got.r_eci_m, got.v_rel_b_m_s), (want.r_eci_m, want.v_rel_b_m_s), "position and velocity exact");
        rho_err = rho_err.max((got.density_kg_m3 / want.density_kg_m3 - 1.0).abs());
        shadow_err = shadow_err.max((got.shadow - want.shadow).abs());
        umbra |= want.shadow == 0.0;
        penumbra |= want.shadow > 0.0 && want.shadow < 1.0;
        track.step();
        reference.step(STEP_S);
    }
    (rho_err, shadow_err, umbra && penumbra)
}

#[test]
fn knots_at_every_step_are_the_direct_evaluation() {
    compare(0.0, 200.0);
}

#[test]
fn interpolated_environment_is_within_its_bounds() {
    // (knot interval s, density bound relative, shadow bound absolute):
    // the density's error is first order in the interval, from the kinks of
    // the piecewise-exponential table at its node heights (≈ ḣ·Δt·Δ(1/H)/4);
    // the shadow's comes from the penumbra's ends.
    for (interval_s, rho_bound, shadow_bound) in [(0.1, 5e-6, 1e-3), (1.0, 5e-5, 2e-2)] {
        let (rho_err, shadow_err, eclipse) = compare(interval_s, 5400.0);
        println!("interval {interval_s} s: density {rho_err:.2e} relative, shadow {shadow_err:.2e}");
        assert!(eclipse, "the test orbit must cross the shadow");
        assert!(rho_err < rho_bound, "density error {rho_err:e} at {interval_s} s knots");
        assert!(shadow_err < shadow_bound, "shadow error {shadow_err:e} at {interval_s} s knots");
        assert!(rho_err > 0.0, "interpolated, not exact");
    }
}

#[test]
fn the_interval_is_validated_by_name() {
    for bad in [-0.1, 10.5, f64::NAN] {
        let e = EnvironmentConfig { interval_s: bad }.validate().unwrap_err().to_string();
        assert!(e.contains("interval_s") && e.contains("[0, 10]"), "{e}");
    }
    assert!(EnvironmentConfig { interval_s: 10.0 }.validate().is_ok());
}
