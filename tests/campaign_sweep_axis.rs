//! Campaign sweeps of any key (issue 10 item 5): a linked sweep axis
//! (`[[sweep]] also = [{ key, scale }]`) sets every key it names in every
//! trial (read back from the trial's own run report, not from the line);
//! a sweep that leaves the sensing error unchanged is summarised and
//! plotted against the swept value (its key and unit on the x axis, log
//! beyond a decade, no pointing = sensing line) while a sensing sweep keeps
//! its pointing-vs-sensing figure; linked keys are validated naming the
//! key; and the shipped wheel-imbalance campaign is the issue's sweep.

use finepoint_plant::wheels::WheelSetConfig;
use finepoint_runtime::campaign::{CampaignError, CampaignFile, Plan};
use std::path::{Path, PathBuf};
mod campaign_common;
use campaign_common::*;

/// The linked axis of these tests: the gyro's angle random walk, its rate
/// random walk moving with it (both absent from paper-demo: the preset's).
const GYRO_AXIS: &str = r#"[[sweep]]
key = "gyro.arw_deg_per_rthr"
values = VALUES
also = [{ key = "gyro.rrw_rad_per_s1p5", scale = 1e-7 }]
"#;

/// A short paper-demo campaign (5 s warmup + 10 s measured, one trial per
/// level) with `sweep` as its sweep section.
fn campaign(dir: &Path, sweep: &str) -> PathBuf {
    let file = dir.join("linked.toml");
    let body = format!(
        r#"name = "linked"
scenario = "{}"
set = ["controller.exact_fast_path=true"]
seed = 11
trials_per_level = 1
warmup_s = 5.0
measure_s = 10.0
[orbit]
[spacecraft]
{sweep}"#,
        repo("configs/paper-demo.toml").display()
    );
    std::fs::write(&file, body).unwrap();
    file
}

/// Whether the SVG holds a text element reading exactly `t` (plotters
/// writes each text on its own line).
fn has_text(svg: &str, t: &str) -> bool {
    svg.lines().any(|l| l.trim() == t)
}

fn records(dir: &Path) -> Vec<serde_json::Value> {
    lines(dir).iter().map(|l| serde_json::from_str(l).unwrap()).collect()
}

#[test]
fn a_linked_axis_sets_every_key_it_names_in_every_trial() {
    let tmp = tempfile::tempdir().unwrap();
    let values = [0.001, 0.0035, 0.01, 0.035];
    let file = campaign(tmp.path(), &GYRO_AXIS.replace("VALUES", &format!("{values:?}")));
    let out = tmp.path().join("out");
    let o = run_campaign(&file, &out, &["--jobs", "2"]);
    assert!(o.status.success(), "{}", text(&o));
    let rec = records(&out);
    assert_eq!(rec.len(), values.len());
    for (r, arw) in rec.iter().zip(values) {
        let set = r["sweep"].as_object().unwrap_or_else(|| panic!("no `sweep` in {r}"));
        assert_eq!(set.len(), 2, "{r}");
        assert_eq!(set["gyro.arw_deg_per_rthr"].as_f64(), Some(arw));
        assert_eq!(set["gyro.rrw_rad_per_s1p5"].as_f64(), Some(1e-7 * arw));
    }
    // Read back what trial 2 ran with from its own run report: both keys
    // reached the gyro (the preset would give 0.0035 °/√h and 3.16e-10).
    let one = tmp.path().join("one");
    let o = run_campaign(&file, &one, &["--trial", "2"]);
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(lines(&one), vec![lines(&out)[2].clone()], "--trial 2 does not reproduce line 2");
    let gyro = &json(&one.join("trial-2/summary.json"))["sensors"]["gyro"];
    let arw = gyro["arw_deg_per_rthr"].as_f64().unwrap();
    let rrw = gyro["rrw_rad_per_s1p5"].as_f64().unwrap();
    assert!((arw - 0.01).abs() < 1e-12 * 0.01, "the trial's gyro ran with ARW {arw} °/√h, not 0.01");
    assert!((rrw - 1e-9).abs() < 1e-12 * 1e-9, "the trial's gyro ran with RRW {rrw} rad/s^1.5, not 1e-7 × 0.01");
}

#[test]
fn a_sweep_that_leaves_the_sensing_error_is_plotted_against_the_swept_value() {
    let tmp = tempfile::tempdir().unwrap();
    // 0.001 … 0.035: more than a decade, a log axis.
    let values = [0.001, 0.0035, 0.01, 0.035];
    let file = campaign(tmp.path(), &GYRO_AXIS.replace("VALUES", &format!("{values:?}")));
    let out = tmp.path().join("out");
    let o = run_campaign(&file, &out, &[]);
    assert!(o.status.success(), "{}", text(&o));
    let s = summary_without_throughput(&out);
    for (l, arw) in s["levels"].as_array().unwrap().iter().zip(values) {
        assert_eq!(l["sweep"]["key"], "gyro.arw_deg_per_rthr", "{l}");
        assert_eq!(l["sweep"]["value"].as_f64(), Some(arw));
        assert_eq!(l["sweep"]["set"]["gyro.rrw_rad_per_s1p5"].as_f64(), Some(1e-7 * arw));
        // The sensing fields stay, at paper-demo's 0.5″ per axis.
        assert_eq!(l["sensing_per_axis_arcsec"].as_f64(), Some(0.5));
        assert!((l["sensing_total_arcsec"].as_f64().unwrap() - 0.5 * 2f64.sqrt()).abs() < 1e-12);
        assert_eq!(l["n"], 1);
        assert!(l["rms_los_arcsec"]["mean"].as_f64().unwrap() > 0.0, "{l}");
    }
    let csv = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("no {name} in {header:?}"));
    let (k, v) = (col("sweep_key"), col("sweep_value"));
    for (row, arw) in csv.lines().skip(1).zip(values) {
        let cells: Vec<&str> = row.split(',').collect();
        assert_eq!((cells[k], cells[v].parse::<f64>().unwrap()), ("gyro.arw_deg_per_rthr", arw), "{row}");
    }
    let svg = std::fs::read_to_string(out.join("summary.svg")).unwrap();
    assert!(has_text(&svg, "gyro.arw_deg_per_rthr [°/√h] (log scale)"), "x axis label missing:\n{svg}");
    for legend in ["mean", "mean + 3σ", "min", "max"] {
        assert!(has_text(&svg, legend), "no {legend:?} curve");
    }
    assert!(!svg.contains("pointing = sensing") && !svg.contains("total sensing error"), "a sensing axis on a gyro sweep");

    // Within a decade the axis is linear.
    let narrow = tempfile::tempdir().unwrap();
    let file = campaign(narrow.path(), &GYRO_AXIS.replace("VALUES", "[0.002, 0.004, 0.008]"));
    let out = narrow.path().join("out");
    let o = run_campaign(&file, &out, &[]);
    assert!(o.status.success(), "{}", text(&o));
    let svg = std::fs::read_to_string(out.join("summary.svg")).unwrap();
    assert!(has_text(&svg, "gyro.arw_deg_per_rthr [°/√h]"), "x axis label missing:\n{svg}");
    assert!(!svg.contains("(log scale)"), "a log axis over less than a decade");
}

#[test]
fn a_sensing_sweep_keeps_the_pointing_vs_sensing_figure() {
    let tmp = tempfile::tempdir().unwrap();
    let sweep = "[[sweep]]\nkey = \"telescope.noise.sigma_arcsec\"\nvalues = [0.5, 0.05]\n";
    let out = tmp.path().join("out");
    let o = run_campaign(&campaign(tmp.path(), sweep), &out, &[]);
    assert!(o.status.success(), "{}", text(&o));
    let svg = std::fs::read_to_string(out.join("summary.svg")).unwrap();
    assert!(svg.contains("total sensing error, √2 × per-axis 1σ [arcsec]") && svg.contains("pointing = sensing"), "{svg}");
    assert!(!svg.contains("telescope.noise.sigma_arcsec ["), "a swept-value axis on a sensing sweep");
    let s = summary_without_throughput(&out);
    for (l, per_axis) in s["levels"].as_array().unwrap().iter().zip([0.5, 0.05]) {
        assert_eq!(l["sensing_per_axis_arcsec"].as_f64(), Some(per_axis));
        assert_eq!(
            (l["sweep"]["key"].as_str(), l["sweep"]["value"].as_f64()),
            (Some("telescope.noise.sigma_arcsec"), Some(per_axis))
        );
    }
    assert_eq!(records(&out)[1]["sweep"]["telescope.noise.sigma_arcsec"].as_f64(), Some(0.05));
}

#[test]
fn linked_keys_are_validated_naming_the_key() {
    let tmp = tempfile::tempdir().unwrap();
    let good = GYRO_AXIS.replace("VALUES", "[0.001]");
    let cases = [
        // Not a scenario key: refused by the scenario, named by the sweep.
        (good.replace("gyro.rrw_rad_per_s1p5", "gyro.no_such_key"), "sweep[0].also[0].key", "gyro.no_such_key"),
        // A key the base holds as a string.
        (good.replace("gyro.rrw_rad_per_s1p5", "controller.kind"), "sweep[0].also[0].key", "controller.kind"),
        // A key of another type the base does not hold (its default is a name).
        (good.replace("gyro.rrw_rad_per_s1p5", "timing.apply_command"), "sweep[0].also[0].key", "timing.apply_command"),
        // The axis's own key again.
        (good.replace("gyro.rrw_rad_per_s1p5", "gyro.arw_deg_per_rthr"), "sweep[0].also[0].key", "sets it"),
        (good.replace("scale = 1e-7", "scale = 0.0"), "sweep[0].also[0].scale", "non-zero"),
        (good.replace("scale = 1e-7", "factor = 2.0"), "unknown field `factor`", "also"),
        (good.replace("gyro.rrw_rad_per_s1p5", "gyro..x"), "sweep[0].also[0].key", "a dotted scenario key"),
    ];
    for (sweep, key, needle) in cases {
        let file = campaign(tmp.path(), &sweep);
        let o = run_campaign(&file, &tmp.path().join("o"), &[]);
        assert_eq!(o.status.code(), Some(2), "accepted or crashed on:\n{sweep}\n{}", text(&o));
        let t = text(&o);
        assert!(
            t.contains(key) && t.contains(needle) && t.contains("linked.toml"),
            "expected {key:?}, {needle:?} and the file in: {t}"
        );
        assert!(!t.contains("panicked"), "{t}");
    }
}

#[test]
fn the_wheel_imbalance_campaign_sweeps_both_imbalances_a_decade_each_way() {
    let shipped = repo("configs/campaigns/wheel-imbalance.toml");
    let text0 = std::fs::read_to_string(&shipped).unwrap();
    let file: CampaignFile = toml::from_str(&text0).unwrap();
    file.validate().unwrap();
    let rw = WheelSetConfig::default();
    let axis = &file.sweep[0];
    assert_eq!(file.sweep.len(), 1);
    assert_eq!(axis.key, "actuator.wheels.static_imbalance_kg_m");
    let u_s = axis.resolved();
    assert!(u_s.len() >= 7, "{} levels", u_s.len());
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs();
    assert!(
        close(u_s[0], rw.static_imbalance_kg_m / 10.0) && close(u_s[u_s.len() - 1], rw.static_imbalance_kg_m * 10.0),
        "{u_s:?}"
    );
    assert!(u_s.iter().any(|u| close(*u, rw.static_imbalance_kg_m)), "the RW400 default is not a level: {u_s:?}");
    assert!(u_s.windows(2).all(|w| close(w[1] / w[0], u_s[1] / u_s[0])), "not geometric: {u_s:?}");
    assert_eq!(axis.also.len(), 1);
    assert_eq!(axis.also[0].key, "actuator.wheels.dynamic_imbalance_kg_m2");
    assert!(close(axis.also[0].scale, rw.dynamic_imbalance_kg_m2 / rw.static_imbalance_kg_m), "U_d/U_s is not the default's");
    assert!(file.trials_per_level <= 4 && file.warmup_s > 0.0 && file.measure_s.is_some());
    assert!(file.orbit.is_some() && file.spacecraft.as_ref().is_some_and(|s| s.cg_offset_m == 0.02));

    // The base is paper-demo with wheels; until it exists, loading fails on
    // it alone — then the same campaign over a stand-in (paper-demo with
    // wheels and a plant step that resolves them) must build.
    let base = repo("configs/reaction-wheels.toml");
    let plan = if base.exists() {
        Plan::load(&shipped, None).unwrap_or_else(|e| panic!("{e}"))
    } else {
        match Plan::load(&shipped, None) {
            Err(CampaignError::Scenario(e)) if e.to_string().contains("reaction-wheels.toml") => {}
            other => panic!("expected only the missing base to fail, got {:?}", other.map(|p| p.levels.len())),
        }
        let mut v: toml::Value = toml::from_str(&text0).unwrap();
        v["scenario"] = toml::Value::String(repo("configs/paper-demo.toml").display().to_string());
        let set = v["set"].as_array_mut().unwrap();
        set.push("actuator.kind=reaction_wheels".into());
        set.push("clock.plant_step_s=0.001".into());
        let tmp = tempfile::tempdir().unwrap();
        let stand_in = tmp.path().join("wheel-imbalance.toml");
        std::fs::write(&stand_in, toml::to_string(&v).unwrap()).unwrap();
        Plan::load(&stand_in, None).unwrap_or_else(|e| panic!("{e}"))
    };
    assert_eq!(plan.levels.len(), u_s.len());
    for (level, u) in plan.levels.iter().zip(&u_s) {
        let scn = level.scenario.as_ref().unwrap_or_else(|e| panic!("{e}"));
        let w = &scn.actuator.wheels;
        assert_eq!(w.static_imbalance_kg_m, *u);
        assert!(close(w.dynamic_imbalance_kg_m2, u * rw.dynamic_imbalance_kg_m2 / rw.static_imbalance_kg_m));
        // 0.01″ total sensing error, the level the file's closed form argues for.
        let total = level.info.sensing_per_axis_arcsec.unwrap() * 2f64.sqrt();
        assert!((total - 0.01).abs() < 1e-12, "total sensing {total}″");
        assert!(scn.controller.exact_fast_path);
    }
}
