//! `finepoint disturbances` end to end: the four output files, the summary
//! keys the issue names, the shape of the spectrum (energy between 0.1 and
//! 10 mHz; gravity gradient on 2 f_orb, drag on f_orb), and repeatability:
//! the same seed gives byte-identical outputs (summary.json apart from its
//! wall-clock `throughput`). Also the study's check
//! (issue 11) through the binary: `--trials 20` with the figure's settings
//! (`--alt-min-km 550 --alt-max-km 550 --ecc-max 2e-5 --inertia-pct 20
//! --inertia-deg 20`) peaks within 5 % of 2 f_orb with gravity gradient
//! dominant there; the ASD is labelled as the study's normalisation; bad
//! `--inertia-*` values exit 1 naming the option.

use std::process::{Command, Output};

fn finepoint(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_finepoint")).args(args).output().unwrap()
}

fn run(dir: &std::path::Path, seed: &str, extra: &[&str]) -> serde_json::Value {
    let mut args = vec!["disturbances", "--trials", "20", "--seed", seed, "--out", dir.to_str().unwrap()];
    args.extend_from_slice(extra);
    let out = finepoint(&args);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn twenty_trials_spectrum_shape_and_repeatability() {
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let s = run(a.path(), "3", &[]);
    for k in ["trials", "orbital_frequency_hz", "peak_frequency_hz", "peak_asd_unm_per_rthz", "band_fraction_0p1_to_10_mhz"] {
        assert!(s[k].is_number(), "summary.json lacks {k}: {s}");
    }
    assert_eq!(s["trials"], 20);
    let f_orb = s["orbital_frequency_hz"].as_f64().unwrap();
    // 400–600 km: periods of 92.6–96.7 min.
    assert!((1.72e-4..1.80e-4).contains(&f_orb), "{f_orb}");
    // The study: almost all the energy between 0.1 and 10 mHz.
    assert!(s["band_fraction_0p1_to_10_mhz"].as_f64().unwrap() >= 0.9);
    let gg = s["peak_by_source"]["gravity_gradient"]["frequency_hz"].as_f64().unwrap() / f_orb;
    assert!((gg - 2.0).abs() < 0.1, "gravity-gradient peak at {gg} f_orb");
    // The envelope's peak is on f_orb or 2 f_orb, ±5 % (see docs/disturbance-spectrum.md).
    let h = s["peak_frequency_hz"].as_f64().unwrap() / f_orb;
    assert!((h - 1.0).abs() <= 0.05 || (h - 2.0).abs() <= 0.1, "peak at {h} f_orb");
    assert_eq!(s["study_check"]["passed"], true, "{s}");
    assert!(s["peak_asd_unm_per_rthz"].as_f64().unwrap() > 1.0);
    let svg = std::fs::read_to_string(a.path().join("spectrum.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("2f") && svg.contains("gravity gradient"));
    let t = run(b.path(), "3", &[]);
    for f in ["spectrum.csv", "trials.csv", "trials.jsonl", "envelope.bin", "spectrum.svg"] {
        assert_eq!(std::fs::read(a.path().join(f)).unwrap(), std::fs::read(b.path().join(f)).unwrap(), "{f} differs");
    }
    // summary.json: identical but for the wall-clock throughput.
    let drop = |mut v: serde_json::Value| {
        v.as_object_mut().unwrap().remove("throughput").expect("summary.json has throughput");
        v
    };
    assert_eq!(drop(s), drop(t));
}

#[test]
fn figure_settings_peak_on_2f_orb_with_gravity_gradient_dominant() {
    let dir = tempfile::tempdir().unwrap();
    let figure =
        ["--alt-min-km", "550", "--alt-max-km", "550", "--ecc-max", "2e-5", "--inertia-pct", "20", "--inertia-deg", "20"];
    let s = run(dir.path(), "1", &figure);
    // A 550 km circular orbit: T = 2π √(a³/μ) = 5739.6 s.
    let a_m: f64 = 6_378_136.3 + 550e3;
    let f_orb_expect = 1.0 / (std::f64::consts::TAU * (a_m.powi(3) / 3.986004415e14).sqrt());
    let f_orb = s["orbital_frequency_hz"].as_f64().unwrap();
    assert!((f_orb / f_orb_expect - 1.0).abs() < 1e-4, "{f_orb} vs {f_orb_expect}");
    let h = s["peak_frequency_hz"].as_f64().unwrap() / f_orb;
    assert!((h / 2.0 - 1.0).abs() <= 0.05, "peak at {h} f_orb");
    let harmonics = s["dominant_source_by_harmonic"]["harmonics"].as_array().unwrap();
    let second = harmonics.iter().find(|x| x["harmonic"] == 2).unwrap();
    assert_eq!(second["dominant"], "gravity_gradient", "{second}");
    let units = s["dominant_source_by_harmonic"]["units"].as_str().unwrap();
    assert!(units.contains("µN·m/√Hz") && units.contains("√2"), "{units}");
    // spectrum.csv says what its ASD is before the header.
    let csv = std::fs::read_to_string(dir.path().join("spectrum.csv")).unwrap();
    let mut lines = csv.lines();
    let comment = lines.next().unwrap();
    assert!(comment.starts_with('#') && comment.contains("2|X_k|/sqrt(F_s N)") && comment.contains("sqrt(2)"), "{comment}");
    assert!(lines.next().unwrap().starts_with("frequency_hz,asd_study_total_unm_per_rthz,"));
}

#[test]
fn bad_inertia_options_exit_2_and_name_the_option() {
    for (args, key) in [
        (["--inertia-pct", "60"], "--inertia-pct"),
        (["--inertia-pct", "-5"], "--inertia-pct"),
        (["--inertia-pct", "NaN"], "--inertia-pct"),
        (["--inertia-deg", "91"], "--inertia-deg"),
        (["--inertia-deg", "inf"], "--inertia-deg"),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let mut all = vec!["disturbances", "--trials", "1", "--out", dir.path().to_str().unwrap()];
        all.extend_from_slice(&args);
        let out = finepoint(&all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "a bad option is a usage error: {args:?}: {err}");
        assert!(err.contains(key) && err.contains("is not allowed"), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}
