//! `finepoint sensing` end to end: the PHYSICS.md reference point in text
//! and JSON, and the two sweeps writing CSV and SVG whose numbers follow
//! the budget's scaling laws.

use std::process::Command;

fn finepoint(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_finepoint")).args(args).output().expect("the binary runs")
}

#[test]
fn json_reference_point() {
    let out = finepoint(&["sensing", "--aperture-mm", "85", "--mag", "11", "--rate-hz", "1", "--json"]);
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let sigma = v["sigma_arcsec"].as_f64().unwrap();
    assert!((sigma - 0.0204).abs() < 0.0204 * 0.01, "{sigma}");
    assert!((v["signal_e"].as_f64().unwrap() - 535.0).abs() < 5.35);
    assert!(v["snr"].as_f64().unwrap() > 20.0);
    let text = finepoint(&["sensing"]);
    let t = String::from_utf8_lossy(&text.stdout);
    assert!(t.contains("0.0204") && t.contains("arcsec") && t.contains("SNR"), "{t}");
}

#[test]
fn sweeps_write_csv_and_svg() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().to_str().unwrap();
    let out = finepoint(&["sensing", "--rate-sweep", "--grasp-sweep", "--out", d]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    for f in ["rate_sweep.csv", "rate_sweep.svg", "grasp_sweep.csv", "grasp_sweep.svg"] {
        let p = dir.path().join(f);
        assert!(p.metadata().map(|m| m.len() > 500).unwrap_or(false), "{f} missing or empty");
    }
    let svg = std::fs::read_to_string(dir.path().join("rate_sweep.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("0.1″") && svg.contains("D = 85 mm"));
    // Rate sweep: at fixed rate, σ falls with aperture; at fixed aperture it rises with rate.
    let mut rd = csv::Reader::from_path(dir.path().join("rate_sweep.csv")).unwrap();
    let rows: Vec<(f64, f64, f64)> = rd
        .records()
        .map(|r| {
            let r = r.unwrap();
            (r[0].parse().unwrap(), r[1].parse().unwrap(), r[2].parse().unwrap())
        })
        .collect();
    assert_eq!(rows.len(), 3 * 101);
    let at = |rate: f64, d: f64| rows.iter().find(|r| (r.0 / rate - 1.0).abs() < 1e-9 && r.1 == d).unwrap().2;
    assert!(at(1.0, 8.5) > at(1.0, 25.0) && at(1.0, 25.0) > at(1.0, 85.0));
    assert!(at(100.0, 85.0) > at(1.0, 85.0));
    assert!((at(1.0, 85.0) - 0.0204).abs() < 0.0204 * 0.01);
    // Grasp sweep: detector noise never helps, and error falls with grasp.
    let mut gd = csv::Reader::from_path(dir.path().join("grasp_sweep.csv")).unwrap();
    let g: Vec<Vec<f64>> = gd.records().map(|r| r.unwrap().iter().map(|x| x.parse().unwrap()).collect()).collect();
    assert!(g.iter().all(|r| r[5] <= r[6]));
    assert!(g.windows(2).all(|w| w[1][2] > w[0][2] && w[1][6] < w[0][6]));
}
