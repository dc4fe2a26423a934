//! What a run actually used, resolved from presets and budgets the way the
//! plant and the nodes resolve them: the telescope's per-axis σ and where it
//! came from, the gyro preset's numbers, the control law in words.

use super::summary_parts::{GyroSummary, SensorsSummary, TelescopeSummary};
use crate::scenario::Scenario;
use finepoint_controller::ControllerKind;
use finepoint_plant::constants::ARCSEC_RAD;
use finepoint_plant::validate::ConfigError;
use finepoint_sensors::gyro::{GyroPreset, DEG_PER_H_TO_RAD_PER_S, DEG_PER_RTHR_TO_RAD_PER_RTS};
use finepoint_sensors::telescope::{Telescope, TelescopeNoise};

/// The sensors of `scn` as the plant builds them.
pub fn sensors_summary(scn: &Scenario) -> Result<SensorsSummary, ConfigError> {
    let rate_hz = 1.0 / scn.clock.period_s;
    let telescope = Telescope::new(&scn.telescope, &scn.sensing_budget, rate_hz)?;
    let (origin, aperture_mm, mag_v, rate) = match scn.telescope.noise {
        TelescopeNoise::Direct { .. } => ("direct", None, None, None),
        TelescopeNoise::Budget { aperture_mm, mag_v } => ("budget", Some(aperture_mm), Some(mag_v), Some(rate_hz)),
    };
    let g = &scn.gyro;
    let bias = g.initial_bias_rad_s() / DEG_PER_H_TO_RAD_PER_S;
    Ok(SensorsSummary {
        telescope: TelescopeSummary {
            sigma_per_axis_arcsec: telescope.sigma_rad() / ARCSEC_RAD,
            sigma_origin: origin.to_string(),
            aperture_mm,
            mag_v,
            rate_hz: rate,
            fov_half_angle_deg: scn.telescope.fov_half_angle_deg,
        },
        gyro: GyroSummary {
            preset: match g.preset {
                GyroPreset::Navigation => "navigation",
                GyroPreset::Mems => "mems",
            }
            .to_string(),
            arw_deg_per_rthr: g.sigma_v_rad_per_rts() / DEG_PER_RTHR_TO_RAD_PER_RTS,
            rrw_rad_per_s1p5: g.sigma_u_rad_per_s1p5(),
            initial_bias_deg_per_h: [bias.x, bias.y, bias.z],
        },
    })
}

/// The control law of `scn` in words.
pub fn controller_law(scn: &Scenario) -> String {
    match scn.controller.kind {
        ControllerKind::Mpc => match scn.controller.solver {
            finepoint_controller::SolverPreset::ActiveSet => format!("MPC (active-set QP, horizon {})", scn.controller.horizon),
            preset => format!("MPC (clarabel QP, {} preset, horizon {})", preset.name(), scn.controller.horizon),
        },
        ControllerKind::Lqr => "LQR (no QP)".to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::load_scenario;
    use std::path::Path;

    fn config(name: &str) -> Scenario {
        load_scenario(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../configs").join(name)).unwrap()
    }

    #[test]
    fn the_85mm_budget_resolves_to_the_published_sigma() {
        // PHYSICS.md: D = 85 mm, m_V = 11, 1 Hz gives σ ≈ 0.0204″.
        let t = sensors_summary(&config("fine-guidance-85mm.toml")).unwrap().telescope;
        assert_eq!(t.sigma_origin, "budget");
        assert!((t.sigma_per_axis_arcsec - 0.0204).abs() < 0.0005, "{}", t.sigma_per_axis_arcsec);
        assert_eq!(t.rate_hz, Some(1.0));
    }

    #[test]
    fn the_navigation_gyro_reads_back_in_its_own_units() {
        // PHYSICS.md: σ_v = 0.0035 °/√h, σ_u = 3.16e-10 rad/s^1.5, bias 0.1 °/h.
        let s = sensors_summary(&config("paper-demo.toml")).unwrap();
        assert_eq!(s.telescope.sigma_origin, "direct");
        assert!((s.telescope.sigma_per_axis_arcsec - 0.5).abs() < 1e-12);
        assert!((s.gyro.arw_deg_per_rthr - 0.0035).abs() < 1e-12, "{}", s.gyro.arw_deg_per_rthr);
        assert!((s.gyro.rrw_rad_per_s1p5 - 3.16e-10).abs() < 1e-22);
        assert!(s.gyro.initial_bias_deg_per_h.iter().all(|b| (b - 0.1).abs() < 1e-12));
    }
}
