//! The sensing budget against the PHYSICS.md reference (85 mm, m_V 11, 1 Hz
//! → S ≈ 535 e⁻, σ ≈ 0.0204″), its scaling laws, and the all-starlight
//! integral against a hand trapezoid of the Bahcall & Soneira table.

use finepoint_sensors::budget::SensingBudget;
use finepoint_sensors::grasp::{field_solid_angle_deg2, star_density_per_mag_deg2, STAR_DENSITY};

#[test]
fn reference_case_85mm_mag11_1hz() {
    let e = SensingBudget::default().single_star(85.0, 11.0, 1.0).unwrap();
    assert!((e.signal_e - 535.0).abs() / 535.0 < 0.01, "S = {}", e.signal_e);
    assert!((e.sigma_arcsec() - 0.0204).abs() / 0.0204 < 0.01, "σ = {}″", e.sigma_arcsec());
    // Written out: SNR = 535.4 / √(535.4 + 4 (2.6² + 25)) ≈ 20.80.
    assert!((e.snr - 20.80).abs() < 0.05, "SNR = {}", e.snr);
}

#[test]
fn scaling_laws() {
    let b = SensingBudget::default();
    // Photon-dominated bright star: σ ∝ 1/(D · √S) ∝ D⁻² at fixed magnitude.
    let bright = |d| b.single_star(d, 2.0, 1.0).unwrap().sigma_rad;
    assert!((bright(50.0) / bright(100.0) - 4.0).abs() < 0.01);
    // Five magnitudes is a factor 100 in signal.
    let s = |m| b.single_star(85.0, m, 1.0).unwrap().signal_e;
    assert!((s(6.0) / s(11.0) - 100.0).abs() < 1e-9);
    // Faster sampling, shorter exposure, larger error.
    assert!(b.single_star(85.0, 11.0, 10.0).unwrap().sigma_rad > b.single_star(85.0, 11.0, 1.0).unwrap().sigma_rad);
}

#[test]
fn bad_inputs_name_the_option() {
    let b = SensingBudget::default();
    assert_eq!(b.single_star(0.0, 11.0, 1.0).unwrap_err().key, "aperture_mm");
    assert_eq!(b.single_star(85.0, f64::NAN, 1.0).unwrap_err().key, "mag_v");
    assert_eq!(b.single_star(85.0, 11.0, -1.0).unwrap_err().key, "rate_hz");
}

#[test]
fn star_counts_match_a_hand_trapezoid() {
    // A linear density integrates exactly by the trapezoid rule.
    let mut hand = 0.0;
    for w in STAR_DENSITY.windows(2) {
        if w[1].0 <= 12.6498 {
            hand += 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0);
        }
    }
    let omega = field_solid_angle_deg2(1.0);
    // Small-angle cone: π θ² deg².
    assert!((omega / std::f64::consts::PI - 1.0).abs() < 1e-4);
    let g = SensingBudget::default().all_starlight(85.0, 1.0, 12.6498, 1.0).unwrap();
    assert!((g.stars / (hand * omega) - 1.0).abs() < 1e-9, "{} vs {}", g.stars, hand * omega);
    assert!((star_density_per_mag_deg2(5.0402) - 0.028644).abs() < 1e-12);
}

#[test]
fn all_starlight_beats_one_star_and_detector_noise_only_hurts() {
    let b = SensingBudget::default();
    let g = b.all_starlight(85.0, 0.5, 13.0, 1.0).unwrap();
    let single = b.single_star(85.0, 11.0, 1.0).unwrap();
    assert!(g.with_detector.sigma_rad < single.sigma_rad);
    assert!(g.photon_only.sigma_rad <= g.with_detector.sigma_rad);
    // Photon-only is exactly λ/(πD√S).
    let expect = 550e-9 / (std::f64::consts::PI * 0.085 * g.photon_only.signal_e.sqrt());
    assert!((g.photon_only.sigma_rad / expect - 1.0).abs() < 1e-12);
    // The study: all available starlight gives attitude sensing of order a milliarcsecond.
    let mas = g.with_detector.sigma_rad / finepoint_plant::constants::ARCSEC_RAD * 1e3;
    assert!((0.3..10.0).contains(&mas), "{mas} mas");
}
