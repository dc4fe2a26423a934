//! The disturbance campaign's physics and bookkeeping. Gravity gradient is
//! quadratic in the nadir direction, which turns once per orbit at fixed
//! attitude, so its spectrum can only peak at 2 f_orb; the drag torque of a
//! CG offset, −d × F with F along the (once-per-orbit) wind, peaks at
//! f_orb. Trials depend only on (seed, index), so one reruns alone and the
//! whole campaign is repeatable bit for bit.

use finepoint_runtime::disturbance_campaign::{run_campaign, run_trial, CampaignOptions, TrialSetup};

fn opts(trials: u64, seed: u64) -> CampaignOptions {
    CampaignOptions { trials, seed, ..Default::default() }
}

#[test]
fn source_peaks_sit_on_their_harmonics_and_energy_is_in_band() {
    let r = run_campaign(&opts(8, 42), false).unwrap();
    let s = &r.summary;
    let gg = s.peak_by_source.gravity_gradient.0 / s.orbital_frequency_hz;
    let drag = s.peak_by_source.drag.0 / s.orbital_frequency_hz;
    assert!((gg - 2.0).abs() < 0.1, "gravity-gradient peak at {gg} f_orb");
    assert!((drag - 1.0).abs() < 0.05, "drag peak at {drag} f_orb");
    // The study: essentially all the energy between 0.1 and 10 mHz.
    assert!(s.band_fraction_0p1_to_10_mhz > 0.9, "{}", s.band_fraction_0p1_to_10_mhz);
    // Every trial's orbital frequency is that of a 400–600 km orbit.
    for t in &r.trials {
        assert!((1.72e-4..1.81e-4).contains(&t.orbital_frequency_hz), "{}", t.orbital_frequency_hz);
        assert!(t.shadow_fraction < 0.45);
    }
    // Gravity-gradient RMS is bounded by 3μ/r³·(I_max − I_min)/2 (+dispersion).
    for t in &r.trials {
        let r_m = t.setup.elements.semi_major_axis_m * (1.0 - t.setup.elements.eccentricity);
        let bound = 3.0 * 3.986004415e14 / r_m.powi(3) * 0.5 * 0.12;
        assert!(t.rms_by_source_nm[0] < bound, "{} vs {bound}", t.rms_by_source_nm[0]);
    }
}

#[test]
fn a_trial_reruns_alone_and_a_campaign_repeats_exactly() {
    let o = opts(3, 7);
    let a = run_campaign(&o, false).unwrap();
    let b = run_campaign(&o, false).unwrap();
    assert_eq!(a.envelopes, b.envelopes);
    let alone = run_trial(&TrialSetup::draw(&o, 2), o.periods, o.sample_rate_hz);
    assert_eq!(alone.spectra, a.trials[2].spectra);
    // A different seed draws different orbits.
    let c = run_campaign(&opts(3, 8), false).unwrap();
    assert_ne!(c.trials[0].setup.elements, a.trials[0].setup.elements);
}

#[test]
fn bad_options_name_the_option() {
    let e = run_campaign(&CampaignOptions { trials: 0, ..Default::default() }, false).unwrap_err();
    assert_eq!(e.key, "--trials");
    let e = run_campaign(&CampaignOptions { periods: f64::NAN, ..Default::default() }, false).unwrap_err();
    assert_eq!(e.key, "--periods");
}
