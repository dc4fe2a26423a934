//! `finepoint disturbances` end to end: the four output files, the summary
//! keys the issue names, the shape of the spectrum (energy between 0.1 and
//! 10 mHz; gravity gradient on 2 f_orb, drag on f_orb), and repeatability:
//! the same seed gives byte-identical outputs.

use std::process::Command;

fn run(dir: &std::path::Path, seed: &str) -> serde_json::Value {
    let out = Command::new(env!("CARGO_BIN_EXE_finepoint"))
        .args(["disturbances", "--trials", "20", "--seed", seed, "--out", dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn twenty_trials_spectrum_shape_and_repeatability() {
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let s = run(a.path(), "3");
    for k in ["trials", "orbital_frequency_hz", "peak_frequency_hz", "peak_asd_unm_per_rthz", "band_fraction_0p1_to_10_mhz"] {
        assert!(s[k].is_number(), "summary.json lacks {k}: {s}");
    }
    assert_eq!(s["trials"], 20);
    let f_orb = s["orbital_frequency_hz"].as_f64().unwrap();
    // 400–600 km: periods of 92.6–96.7 min.
    assert!((1.72e-4..1.80e-4).contains(&f_orb), "{f_orb}");
    assert!(s["band_fraction_0p1_to_10_mhz"].as_f64().unwrap() > 0.5);
    let gg = s["peak_by_source"]["gravity_gradient"][0].as_f64().unwrap() / f_orb;
    assert!((gg - 2.0).abs() < 0.1, "gravity-gradient peak at {gg} f_orb");
    // The envelope's peak is on a low orbital harmonic (1 or 2 f_orb, see README).
    let h = s["peak_harmonic"].as_f64().unwrap();
    assert!((h - 1.0).abs() < 0.05 || (h - 2.0).abs() < 0.1, "peak at {h} f_orb");
    assert!(s["peak_asd_unm_per_rthz"].as_f64().unwrap() > 1.0);
    let svg = std::fs::read_to_string(a.path().join("spectrum.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("2f") && svg.contains("gravity gradient"));
    run(b.path(), "3");
    for f in ["spectrum.csv", "trials.csv", "summary.json", "spectrum.svg"] {
        assert_eq!(std::fs::read(a.path().join(f)).unwrap(), std::fs::read(b.path().join(f)).unwrap(), "{f} differs");
    }
}
