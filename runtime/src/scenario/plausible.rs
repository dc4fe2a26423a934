//! Values that validation allows but that are unlikely for their unit: a
//! warning says what the user may have meant (a value written in another
//! unit is the usual cause).

use super::Scenario;
use finepoint_sensors::telescope::TelescopeNoise;

/// A warning about one key.
#[derive(Debug, Clone, PartialEq)]
pub struct Warning {
    /// The dotted key, as in the file.
    pub key: String,
    /// What is unlikely and what may have been meant.
    pub message: String,
}

fn warn(out: &mut Vec<Warning>, key: &str, message: String) {
    out.push(Warning { key: key.to_string(), message: format!("`{key}` {message}") });
}

/// The `[controller]` keys that only the MPC reads.
pub const MPC_ONLY_KEYS: [&str; 6] =
    ["horizon", "solver", "max_iterations", "accept_almost_solved", "exact_fast_path", "solve_time_limit_s"];

/// Keys the file (or a `--set`) gives that do not apply to what runs: the
/// MPC's settings under `controller.kind = "lqr"`. `resolved` is the TOML
/// table after overrides.
pub fn inapplicable(scn: &Scenario, resolved: &toml::Table) -> Vec<Warning> {
    let mut out = Vec::new();
    if scn.controller.kind != finepoint_controller::ControllerKind::Lqr {
        return out;
    }
    let Some(ctl) = resolved.get("controller").and_then(|c| c.as_table()) else { return out };
    for key in MPC_ONLY_KEYS.iter().filter(|k| ctl.contains_key(**k)) {
        warn(
            &mut out,
            &format!("controller.{key}"),
            "applies to the MPC only: `controller.kind` = \"lqr\" runs the LQR law (no QP), so it is ignored; remove it or set kind = \"mpc\"".to_string(),
        );
    }
    out
}

/// Every unlikely value of `scn`.
pub fn warnings(scn: &Scenario) -> Vec<Warning> {
    let mut out = Vec::new();
    if scn.report.settled_after_s >= scn.clock.duration_s {
        warn(
            &mut out,
            "report.settled_after_s",
            format!(
                "= {} s is not before the end of the run (clock.duration_s = {} s): the settled figures will be empty (null)",
                scn.report.settled_after_s, scn.clock.duration_s
            ),
        );
    }
    if let TelescopeNoise::Budget { aperture_mm, .. } = scn.telescope.noise {
        if aperture_mm < 5.0 {
            warn(
                &mut out,
                "telescope.noise.aperture_mm",
                format!(
                    "= {aperture_mm} mm is smaller than any guide telescope (the study's range is 8.5–85 mm); \
                     if {aperture_mm} is in m write {}, if in cm write {}",
                    aperture_mm * 1000.0,
                    aperture_mm * 10.0
                ),
            );
        }
    }
    for (key, v) in [
        ("star_tracker.cross_sigma_arcsec", scn.star_tracker.cross_sigma_arcsec),
        ("star_tracker.roll_sigma_arcsec", scn.star_tracker.roll_sigma_arcsec),
    ] {
        if v < 1.0 {
            warn(
                &mut out,
                key,
                format!(
                    "= {v}″ is finer than any nanosatellite star tracker (1–100″ 1σ); \
                     if {v} is in arcmin write {}, if in degrees write {}",
                    v * 60.0,
                    v * 3600.0
                ),
            );
        }
    }
    let outlier = scn.telescope.outlier_arcsec;
    if scn.telescope.outlier_probability > 0.0 && outlier > 0.0 && outlier < 1.0 {
        warn(
            &mut out,
            "telescope.outlier_arcsec",
            format!(
                "= {outlier}″ is a displacement within the noise, not an outlier; if {outlier} is in arcmin write {}",
                outlier * 60.0
            ),
        );
    }
    let fov = scn.telescope.fov_half_angle_deg;
    if fov > 10.0 {
        warn(
            &mut out,
            "telescope.fov_half_angle_deg",
            format!("= {fov}° is a wide-field camera, not a guide telescope; if {fov} is in arcmin write {}", fov / 60.0),
        );
    }
    if let Some((axis, s)) = scn.spacecraft.size_m.iter().enumerate().find(|(_, s)| **s > 3.0) {
        warn(
            &mut out,
            &format!("spacecraft.size_m[{axis}]"),
            format!("= {s} m is large for a nanosatellite; if {s} is in cm write {}", s / 100.0),
        );
    }
    if scn.sensing_budget.wavelength_nm < 100.0 {
        let w = scn.sensing_budget.wavelength_nm;
        warn(
            &mut out,
            "sensing_budget.wavelength_nm",
            format!("= {w} nm is far ultraviolet; if {w} is in µm write {}", w * 1000.0),
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::reference::default_scenario;

    #[test]
    fn a_defaulted_scenario_has_no_warnings_and_unit_slips_do() {
        let mut scn = default_scenario();
        assert_eq!(warnings(&scn), []);
        scn.telescope.noise = TelescopeNoise::Budget { aperture_mm: 0.025, mag_v: 11.0 };
        scn.star_tracker.cross_sigma_arcsec = 0.3;
        let w = warnings(&scn);
        assert_eq!(w.len(), 2, "{w:?}");
        assert!(w[0].message.contains("if 0.025 is in m write 25"), "{}", w[0].message);
        assert!(w[1].message.contains("if 0.3 is in arcmin write 18"), "{}", w[1].message);
    }
}
