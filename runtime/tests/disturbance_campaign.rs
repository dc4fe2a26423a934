//! The disturbance campaign's physics and bookkeeping. Gravity gradient is
//! quadratic in the nadir direction, which turns once per orbit at fixed
//! attitude, so its spectrum can only peak at 2 f_orb; the drag torque of a
//! CG offset, −d × F with F along the (once-per-orbit) wind, peaks at
//! f_orb. Trials depend only on (seed, index), so one reruns alone and the
//! whole campaign is repeatable bit for bit.
//!
//! The study's check (issue 11) is guarded here too: with `--trials 20` and
//! the default dispersion (400–600 km, e ≤ 0.03, 10 %/10°, 2 cm CG) the
//! envelope peaks within ±5 % of f_orb or 2 f_orb with ≥ 90 % of its energy
//! in 0.1–10 mHz; with the settings of the study's figure (550 km, e ≤ 2e-5,
//! 20 %/20°, 2 cm CG, fixed random inertial attitude) it peaks within ±5 % of
//! 2 f_orb and gravity gradient dominates there, at the height a closed form
//! gives for each trial's own inertia, attitude and orbit plane.

use finepoint_plant::constants::{J2_EARTH, MU_EARTH_M3_S2, R_EARTH_M};
use finepoint_plant::frames::inertial_to_body;
use finepoint_plant::orbit::OrbitDispersion;
use finepoint_plant::spacecraft::InertiaDispersion;
use finepoint_runtime::disturbance_campaign::{
    run_campaign, CampaignOptions, CampaignResult, Source, SpectrumNumbers, SpectrumPlan, TrialResult,
};
use nalgebra::Vector3;

fn opts(trials: u64, seed: u64) -> CampaignOptions {
    CampaignOptions { trials, seed, ..Default::default() }
}

/// The envelope's numbers of a campaign in which trials succeeded.
fn numbers(r: &CampaignResult) -> &SpectrumNumbers {
    r.summary.spectrum.as_ref().expect("trials succeeded")
}

#[test]
fn source_peaks_sit_on_their_harmonics_and_energy_is_in_band() {
    let r = run_campaign(&opts(8, 42), false).unwrap();
    let s = numbers(&r);
    let gg = s.peak_by_source.gravity_gradient.frequency_hz / s.orbital_frequency_hz;
    let drag = s.peak_by_source.drag.frequency_hz / s.orbital_frequency_hz;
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
    let plan = o.plan().unwrap();
    let alone = SpectrumPlan::new(&plan).run_trial(2, None).result.unwrap();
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
    let inertia = |moment_sigma, axis_sigma_deg| InertiaDispersion { moment_sigma, axis_sigma_deg, cg_offset_m: 0.02 };
    let e = run_campaign(&CampaignOptions { inertia: inertia(0.6, 10.0), ..Default::default() }, false).unwrap_err();
    assert_eq!(e.key, "--inertia-pct");
    assert!(e.to_string().contains("60"), "{e}");
    let e = run_campaign(&CampaignOptions { inertia: inertia(0.1, -1.0), ..Default::default() }, false).unwrap_err();
    assert_eq!(e.key, "--inertia-deg");
}

/// The settings of the study's published figure: 550 km, e < 2·10⁻⁵,
/// inertia 20 % / 20°, the 2 cm CG offset; attitude inertially fixed and
/// uniformly random per trial, as every campaign trial is.
fn figure_settings(trials: u64, seed: u64) -> CampaignOptions {
    CampaignOptions {
        trials,
        seed,
        orbit: OrbitDispersion { altitude_min_km: 550.0, altitude_max_km: 550.0, eccentricity_max: 2e-5, ..Default::default() },
        inertia: InertiaDispersion { moment_sigma: 0.20, axis_sigma_deg: 20.0, cg_offset_m: 0.02 },
        ..Default::default()
    }
}

/// The envelope peak over the mean orbital frequency, from the envelopes
/// and trials themselves (not from the summary under test).
fn peak_ratio(r: &CampaignResult) -> f64 {
    let f_orb = r.trials.iter().map(|t| t.orbital_frequency_hz).sum::<f64>() / r.trials.len() as f64;
    r.envelopes.total.peak().0 / f_orb
}

#[test]
fn default_dispersion_peaks_on_f_orb_or_2f_orb_with_the_energy_in_band() {
    for seed in [1, 2] {
        let r = run_campaign(&opts(20, seed), false).unwrap();
        let ratio = peak_ratio(&r);
        let on_1 = (ratio - 1.0).abs() <= 0.05;
        let on_2 = (ratio / 2.0 - 1.0).abs() <= 0.05;
        assert!(on_1 || on_2, "seed {seed}: envelope peak at {ratio} f_orb");
        let c = &numbers(&r).study_check;
        assert!((c.peak_to_orbital_ratio - ratio).abs() < 1e-12);
        assert_eq!(c.nearest_harmonic, if on_1 { 1 } else { 2 });
        assert!(c.peak_on_f_orb_or_2f_orb && c.passed, "seed {seed}: {c:?}");
        assert!(c.band_fraction_0p1_to_10_mhz >= 0.9, "seed {seed}: {c:?}");
        // At f_orb the CG offset's drag is the largest source (PHYSICS.md).
        let h1 = numbers(&r).dominant_source_by_harmonic.at(1).unwrap();
        assert_eq!(h1.dominant, Source::Drag, "seed {seed}: {h1:?}");
    }
}

/// The 2 f_orb gravity-gradient line of one trial in the study's
/// normalisation, in closed form. With n̂ = cos u p̂ + sin u q̂ (p̂, q̂ the
/// orbit plane's node and its normal-cross-node in the body frame),
/// n̂ × J n̂ = ½(p̂×Jp̂ + q̂×Jq̂) + ½ cos 2u (p̂×Jp̂ − q̂×Jq̂) + ½ sin 2u (p̂×Jq̂ + q̂×Jp̂);
/// a per-axis sinusoid of amplitude a on a bin has A = a·√(N/F_s), and the
/// axes add in quadrature.
fn gg_2f_closed_form_unm_per_rthz(t: &TrialResult, fs_hz: f64) -> f64 {
    let el = &t.setup.elements;
    // J2 turns the node at Ω̇ = −3/2 n J2 (R⊕/p)² cos i (a few degrees over
    // the 10 orbits): take the plane at mid-run.
    let a = el.semi_major_axis_m;
    let n = (MU_EARTH_M3_S2 / a.powi(3)).sqrt();
    let p_m = a * (1.0 - el.eccentricity * el.eccentricity);
    let raan_rate = -1.5 * n * J2_EARTH * (R_EARTH_M / p_m).powi(2) * el.inclination_rad.cos();
    let raan_mid = el.raan_rad + raan_rate * 0.5 * t.samples as f64 / fs_hz;
    let (so, co) = raan_mid.sin_cos();
    let (si, ci) = el.inclination_rad.sin_cos();
    let node_n = Vector3::new(co, so, 0.0);
    let normal_n = Vector3::new(so * si, -co * si, ci);
    let p = inertial_to_body(&t.setup.q_bn, &node_n);
    let q = inertial_to_body(&t.setup.q_bn, &normal_n.cross(&node_n));
    let j = t.setup.spacecraft.inertia_b_kg_m2;
    let k = 3.0 * MU_EARTH_M3_S2 / el.semi_major_axis_m.powi(3);
    let cos_part = 0.5 * k * (p.cross(&(j * p)) - q.cross(&(j * q)));
    let sin_part = 0.5 * k * (p.cross(&(j * q)) + q.cross(&(j * p)));
    (cos_part.norm_squared() + sin_part.norm_squared()).sqrt() * (t.samples as f64 / fs_hz).sqrt() * 1e6
}

#[test]
fn figure_settings_peak_on_2f_orb_where_gravity_gradient_dominates() {
    let o = figure_settings(20, 1);
    let r = run_campaign(&o, false).unwrap();
    let ratio = peak_ratio(&r);
    assert!((ratio / 2.0 - 1.0).abs() <= 0.05, "envelope peak at {ratio} f_orb");
    let c = &numbers(&r).study_check;
    assert!(c.passed && c.nearest_harmonic == 2, "{c:?}");
    let h2 = numbers(&r).dominant_source_by_harmonic.at(2).unwrap();
    assert_eq!(h2.dominant, Source::GravityGradient, "{h2:?}");
    let a = h2.asd_study_unm_per_rthz;
    assert!(a.gravity_gradient > a.drag && a.gravity_gradient > a.solar, "{a:?}");
    // Each trial's gravity-gradient line at 2 f_orb (bin 2·periods of its own
    // grid) has the closed-form height, for the orbit plane at mid-run (J2
    // turns it a few degrees over 10 orbits; the initial plane missed by
    // 5.4 % on trial 4 after the trial seeds became 63-bit and the
    // attitudes changed).
    let mut closed_max = 0.0f64;
    for t in &r.trials {
        let expect = gg_2f_closed_form_unm_per_rthz(t, o.sample_rate_hz);
        let s = &t.spectra.gravity_gradient;
        let k = (2.0 * t.orbital_frequency_hz / s.df_hz).round() as usize;
        let got = s.asd[k - 1];
        assert!((got / expect - 1.0).abs() < 0.05, "trial {}: {got} vs closed form {expect}", t.setup.index);
        closed_max = closed_max.max(expect);
    }
    // The envelope at 2 f_orb is the largest of those lines.
    assert!((a.gravity_gradient / closed_max - 1.0).abs() < 0.05, "{} vs {closed_max}", a.gravity_gradient);
}
