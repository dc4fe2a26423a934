//! `disturbances` reports name what they show: per-source peaks as named
//! fields with the trial that makes them, the envelope peak's trial, units on
//! every text line, perigee and semi-major-axis altitude per trial.

use std::process::Command;

#[test]
fn peaks_name_their_trial_and_trials_carry_both_altitudes() {
    let dir = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_finepoint"))
        .args(["disturbances", "--trials", "6", "--periods", "2", "--ecc-max", "0.03", "--out", dir.path().to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    let s: serde_json::Value = serde_json::from_slice(&std::fs::read(dir.path().join("summary.json")).unwrap()).unwrap();
    let mut rows = csv::Reader::from_path(dir.path().join("trials.csv")).unwrap();
    let head = rows.headers().unwrap().clone();
    let col = |name: &str| head.iter().position(|h| h == name).unwrap_or_else(|| panic!("no {name} in {head:?}"));
    let (sma, perigee, ecc, trial, peak) = (
        col("semi_major_axis_altitude_km"),
        col("perigee_altitude_km"),
        col("eccentricity"),
        col("trial"),
        col("peak_asd_unm_per_rthz"),
    );
    let r_earth_km = 6378.1363;
    let mut peaks = Vec::new();
    for r in rows.records() {
        let r = r.unwrap();
        let f = |i: usize| r[i].parse::<f64>().unwrap();
        // Perigee altitude = a(1 − e) − R.
        let expect = (r_earth_km + f(sma)) * (1.0 - f(ecc)) - r_earth_km;
        assert!((f(perigee) - expect).abs() < 1e-6, "trial {}: perigee {} vs {expect}", &r[trial], f(perigee));
        assert!(f(perigee) <= f(sma));
        peaks.push((r[trial].parse::<u64>().unwrap(), f(peak)));
    }
    // The envelope is the max over trials: the peak's trial is the one whose
    // own spectrum reaches it, and no trial goes above it.
    let env_peak = s["peak_asd_unm_per_rthz"].as_f64().unwrap();
    let by = s["peak_trial"].as_u64().unwrap();
    let own = peaks.iter().find(|p| p.0 == by).unwrap().1;
    assert!((own - env_peak).abs() <= 1e-12 * env_peak, "trial {by}: {own} vs envelope {env_peak}");
    assert!(peaks.iter().all(|p| p.1 <= env_peak * (1.0 + 1e-12)));
    for source in ["gravity_gradient", "drag", "solar"] {
        let p = &s["peak_by_source"][source];
        for k in ["frequency_hz", "harmonic", "asd_study_unm_per_rthz", "trial"] {
            assert!(p[k].is_number(), "{source}.{k}: {p}");
        }
        let h = p["frequency_hz"].as_f64().unwrap() / s["orbital_frequency_hz"].as_f64().unwrap();
        assert!((p["harmonic"].as_f64().unwrap() - h).abs() < 1e-12);
    }
    let peak_lines: Vec<&str> =
        text.lines().filter(|l| l.trim_start().starts_with("peak,") || l.contains("envelope peak")).collect();
    assert_eq!(peak_lines.len(), 4, "{text}");
    for line in peak_lines {
        assert!(line.contains(" Hz (") && line.contains("µN·m/√Hz"), "no unit: {line}");
    }
    assert!(text.contains(&format!("from trial {by}")), "{text}");
}
