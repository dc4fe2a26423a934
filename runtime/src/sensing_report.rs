//! `finepoint sensing` reports: the sensing budget at one operating point,
//! the error-versus-sample-rate sweep for three apertures, and the
//! all-starlight error-versus-grasp sweep.

use crate::output::{OutputDir, OutputError};
use crate::plot::{LogLogChart, RefLine, Series, PALETTE};
use finepoint_plant::constants::ARCSEC_RAD;
use finepoint_plant::validate::ConfigError;
use finepoint_sensors::budget::SensingBudget;
use serde::Serialize;
use std::path::PathBuf;

/// Apertures of the rate sweep, mm.
pub const RATE_SWEEP_APERTURES_MM: [f64; 3] = [8.5, 25.0, 85.0];

/// `n` log-spaced values from `lo` to `hi` inclusive.
pub fn logspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let (a, b) = (lo.log10(), hi.log10());
    (0..n).map(|i| 10f64.powf(a + (b - a) * i as f64 / (n - 1) as f64)).collect()
}

/// One row of rate_sweep.csv.
#[derive(Debug, Clone, Serialize)]
pub struct RateRow {
    /// Sample rate, Hz (exposure = 1/rate).
    pub rate_hz: f64,
    /// Aperture diameter, mm.
    pub aperture_mm: f64,
    /// Per-axis 1σ error, arcsec.
    pub sigma_arcsec: f64,
    /// Signal per exposure, e⁻.
    pub signal_e: f64,
    /// Signal-to-noise ratio.
    pub snr: f64,
}

/// One row of grasp_sweep.csv.
#[derive(Debug, Clone, Serialize)]
pub struct GraspRow {
    /// Aperture diameter, mm.
    pub aperture_mm: f64,
    /// Field half-angle, degrees.
    pub fov_half_angle_deg: f64,
    /// Grasp, cm²·deg².
    pub grasp_cm2_deg2: f64,
    /// Expected stars in the field.
    pub stars: f64,
    /// Signal per exposure, e⁻.
    pub signal_e: f64,
    /// Photon-noise-only per-axis error, arcsec.
    pub sigma_photon_arcsec: f64,
    /// With detector noise, arcsec.
    pub sigma_detector_arcsec: f64,
}

/// Sweep sample rate 0.01–1000 Hz for the three apertures at `mag_v`;
/// write rate_sweep.csv and rate_sweep.svg.
pub fn rate_sweep(budget: &SensingBudget, mag_v: f64, out: &OutputDir) -> Result<Vec<PathBuf>, SweepError> {
    let rates = logspace(0.01, 1000.0, 101);
    let mut rows = Vec::new();
    let mut series = Vec::new();
    for (i, d) in RATE_SWEEP_APERTURES_MM.iter().enumerate() {
        let mut pts = Vec::new();
        for &r in &rates {
            let e = budget.single_star(*d, mag_v, r)?;
            rows.push(RateRow { rate_hz: r, aperture_mm: *d, sigma_arcsec: e.sigma_arcsec(), signal_e: e.signal_e, snr: e.snr });
            pts.push((r, e.sigma_arcsec()));
        }
        series.push(Series { name: format!("D = {d} mm"), points: pts, color: PALETTE[i], dashed: false });
    }
    let chart = LogLogChart {
        title: format!("Guide-star centroid error vs sample rate (m_V = {mag_v})"),
        x_label: "sample rate [Hz]".into(),
        y_label: "per-axis 1σ error [arcsec]".into(),
        series,
        vlines: vec![],
        hlines: vec![RefLine { at: 1.0, label: "1″".into() }, RefLine { at: 0.1, label: "0.1″".into() }],
    };
    Ok(vec![out.write_csv("rate_sweep.csv", &rows)?, chart.write(out, "rate_sweep.svg")?])
}

/// Sweep aperture 5–500 mm in all-starlight mode at a fixed field; write
/// grasp_sweep.csv and grasp_sweep.svg (error vs grasp, photon-only and with
/// detector noise).
pub fn grasp_sweep(
    budget: &SensingBudget,
    fov_half_angle_deg: f64,
    limit_mag: f64,
    rate_hz: f64,
    out: &OutputDir,
) -> Result<Vec<PathBuf>, SweepError> {
    let mut rows = Vec::new();
    for d in logspace(5.0, 500.0, 81) {
        let g = budget.all_starlight(d, fov_half_angle_deg, limit_mag, rate_hz)?;
        rows.push(GraspRow {
            aperture_mm: d,
            fov_half_angle_deg,
            grasp_cm2_deg2: g.grasp_cm2_deg2,
            stars: g.stars,
            signal_e: g.photon_only.signal_e,
            sigma_photon_arcsec: g.photon_only.sigma_rad / ARCSEC_RAD,
            sigma_detector_arcsec: g.with_detector.sigma_rad / ARCSEC_RAD,
        });
    }
    let pts = |f: fn(&GraspRow) -> f64| rows.iter().map(|r| (r.grasp_cm2_deg2, f(r))).collect();
    let chart = LogLogChart {
        title: format!("All-starlight error vs grasp (field ±{fov_half_angle_deg}°, m ≤ {limit_mag}, {rate_hz} Hz)"),
        x_label: "grasp = aperture area × field solid angle [cm²·deg²]".into(),
        y_label: "per-axis 1σ error [arcsec]".into(),
        series: vec![
            Series { name: "photon noise only".into(), points: pts(|r| r.sigma_photon_arcsec), color: PALETTE[0], dashed: true },
            Series {
                name: "with detector noise".into(),
                points: pts(|r| r.sigma_detector_arcsec),
                color: PALETTE[1],
                dashed: false,
            },
        ],
        vlines: vec![],
        hlines: vec![RefLine { at: 1e-3, label: "1 mas".into() }],
    };
    Ok(vec![out.write_csv("grasp_sweep.csv", &rows)?, chart.write(out, "grasp_sweep.svg")?])
}

/// Why a sweep failed.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// An input was out of range.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// An output could not be written.
    #[error(transparent)]
    Output(#[from] OutputError),
}
