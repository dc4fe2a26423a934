//! Orbit propagation against conservation laws and closed forms: two-body
//! energy and angular momentum, the Keplerian period, J2 energy, and the
//! J2 secular nodal regression rate.

use finepoint_plant::constants::{J2_EARTH, MU_EARTH_M3_S2, R_EARTH_M};
use finepoint_plant::orbit::*;

fn iss_like() -> KeplerElements {
    KeplerElements {
        semi_major_axis_m: 6_795_000.0,
        eccentricity: 0.0011,
        inclination_rad: 51.6f64.to_radians(),
        raan_rad: 0.3,
        arg_perigee_rad: 1.0,
        mean_anomaly_rad: 2.0,
    }
}

#[test]
fn elements_to_state_matches_vis_viva_and_radius() {
    let el = KeplerElements { eccentricity: 0.02, ..iss_like() };
    let s = OrbitState::from_elements(&el);
    let r = s.r_eci_m.norm();
    let ecc = el.eccentric_anomaly_rad();
    assert!((r - el.semi_major_axis_m * (1.0 - el.eccentricity * ecc.cos())).abs() < 1e-6);
    let v2 = MU_EARTH_M3_S2 * (2.0 / r - 1.0 / el.semi_major_axis_m);
    assert!((s.v_eci_m_s.norm_squared() - v2).abs() / v2 < 1e-13);
    // Angular momentum along the orbit normal of inclination i.
    let h = s.r_eci_m.cross(&s.v_eci_m_s).normalize();
    assert!((h.z - el.inclination_rad.cos()).abs() < 1e-12);
    assert!((s.raan_rad() - el.raan_rad).abs() < 1e-12);
}

#[test]
fn two_body_conserves_energy_and_returns_after_one_period() {
    let el = iss_like();
    let s0 = OrbitState::from_elements(&el);
    let mut p = OrbitPropagator::two_body(s0);
    let period = el.period_s();
    p.advance(period, 1.0);
    let de = (p.state().specific_energy_j_kg() - s0.specific_energy_j_kg()).abs() / s0.specific_energy_j_kg().abs();
    assert!(de < 1e-10, "relative energy drift {de}");
    let dr = (p.state().r_eci_m - s0.r_eci_m).norm();
    assert!(dr < 1e-3, "position after one period differs by {dr} m");
}

#[test]
fn j2_gravity_conserves_its_energy() {
    let s0 = OrbitState::from_elements(&iss_like());
    let mut p = OrbitPropagator::new(s0);
    p.advance(86_400.0, 5.0);
    let e0 = s0.specific_energy_j2_j_kg();
    let de = (p.state().specific_energy_j2_j_kg() - e0).abs() / e0.abs();
    assert!(de < 1e-9, "relative J2 energy drift over a day {de}");
    // ...while the two-body energy alone is not conserved (J2 is really there).
    let de2 = (p.state().specific_energy_j_kg() - s0.specific_energy_j_kg()).abs() / e0.abs();
    assert!(de2 > 1e-6);
}

#[test]
fn j2_nodal_regression_matches_closed_form_within_one_percent() {
    for (i_deg, e) in [(51.6, 0.0011), (28.5, 0.02), (97.5, 0.001)] {
        let el = KeplerElements { inclination_rad: f64::to_radians(i_deg), eccentricity: e, ..iss_like() };
        let mut p = OrbitPropagator::new(OrbitState::from_elements(&el));
        // Least-squares slope of the (unwrapped) node over 5 days, sampled
        // every 60 s, averages out the short-period terms.
        let (mut t, mut raan) = (vec![], vec![]);
        let mut last = el.raan_rad;
        let mut offset = 0.0;
        for k in 0..7200 {
            let mut r = p.state().raan_rad() + offset;
            if r - last > std::f64::consts::PI {
                offset -= std::f64::consts::TAU;
                r -= std::f64::consts::TAU;
            } else if last - r > std::f64::consts::PI {
                offset += std::f64::consts::TAU;
                r += std::f64::consts::TAU;
            }
            last = r;
            t.push(k as f64 * 60.0);
            raan.push(r);
            p.advance(60.0, 10.0);
        }
        let n = t.len() as f64;
        let (mt, mr) = (t.iter().sum::<f64>() / n, raan.iter().sum::<f64>() / n);
        let slope =
            t.iter().zip(&raan).map(|(a, b)| (a - mt) * (b - mr)).sum::<f64>() / t.iter().map(|a| (a - mt).powi(2)).sum::<f64>();
        // Independent closed form, written out here: −(3/2) n J2 (R/p)² cos i.
        let a = el.semi_major_axis_m;
        let mean_motion = (MU_EARTH_M3_S2 / a.powi(3)).sqrt();
        let expect = -1.5 * mean_motion * J2_EARTH * (R_EARTH_M / (a * (1.0 - e * e))).powi(2) * el.inclination_rad.cos();
        assert!((j2_nodal_rate_rad_s(&el) - expect).abs() < 1e-18);
        let rel = (slope - expect).abs() / expect.abs();
        println!("i = {i_deg}°: measured {slope:e} rad/s vs closed form {expect:e} (relative {rel:.5})");
        assert!(rel < 0.01, "i = {i_deg}°: measured {slope:e} rad/s vs closed form {expect:e} ({rel:.4})");
    }
}
