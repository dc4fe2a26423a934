//! Sensing budget of a centroiding guide-star sensor (Lindegren):
//! σ = λ / (π D · SNR), SNR = S / √(S + N_pix (R_N² + D_N t)),
//! S = A · BW · τ · f₀ · 10^(−0.4 m) · t, with t = 1 / sample rate.

use finepoint_plant::constants::ARCSEC_RAD;
use finepoint_plant::validate::{finite, positive, ConfigError};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Optics, passband and detector of the sensing budget (PHYSICS.md values).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensingBudget {
    /// Central wavelength λ, nm.
    pub wavelength_nm: f64,
    /// Passband BW, Å.
    pub bandwidth_angstrom: f64,
    /// Johnson V zero-magnitude photon flux f₀, photons s⁻¹ cm⁻² Å⁻¹.
    pub zero_point_ph_s_cm2_a: f64,
    /// Throughput × quantum efficiency τ.
    pub throughput: f64,
    /// Read noise R_N, e⁻ per pixel (MT9P031).
    pub read_noise_e: f64,
    /// Dark current D_N, e⁻/s per pixel.
    pub dark_current_e_s: f64,
    /// Pixels per star image N_pix.
    pub pixels_per_star: f64,
}

impl Default for SensingBudget {
    fn default() -> Self {
        Self {
            wavelength_nm: 550.0,
            bandwidth_angstrom: 1000.0,
            zero_point_ph_s_cm2_a: 948.0,
            throughput: 0.25,
            read_noise_e: 2.6,
            dark_current_e_s: 25.0,
            pixels_per_star: 4.0,
        }
    }
}

/// One centroid error estimate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CentroidError {
    /// Per-axis 1σ error, rad.
    pub sigma_rad: f64,
    /// Signal S, e⁻ per exposure.
    pub signal_e: f64,
    /// Signal-to-noise ratio.
    pub snr: f64,
}

impl CentroidError {
    /// Per-axis 1σ error, arcsec.
    pub fn sigma_arcsec(&self) -> f64 {
        self.sigma_rad / ARCSEC_RAD
    }
}

/// Check the three user-facing inputs of a budget query.
pub fn validate_inputs(aperture_mm: f64, mag_v: f64, rate_hz: f64) -> Result<(), ConfigError> {
    positive("aperture_mm", aperture_mm)?;
    finite("mag_v", mag_v)?;
    positive("rate_hz", rate_hz)?;
    Ok(())
}

impl SensingBudget {
    /// Reject non-physical budget parameters.
    pub fn validate(&self) -> Result<(), ConfigError> {
        positive("wavelength_nm", self.wavelength_nm)?;
        positive("bandwidth_angstrom", self.bandwidth_angstrom)?;
        positive("zero_point_ph_s_cm2_a", self.zero_point_ph_s_cm2_a)?;
        finepoint_plant::validate::in_range("throughput", self.throughput, 1e-6, 1.0)?;
        finepoint_plant::validate::non_negative("read_noise_e", self.read_noise_e)?;
        finepoint_plant::validate::non_negative("dark_current_e_s", self.dark_current_e_s)?;
        positive("pixels_per_star", self.pixels_per_star)?;
        Ok(())
    }

    /// Aperture area, cm², of a circular aperture of diameter `aperture_mm`.
    pub fn aperture_area_cm2(aperture_mm: f64) -> f64 {
        PI * (aperture_mm / 20.0).powi(2)
    }

    /// Photo-electrons collected in `exposure_s` from a flux equivalent to a
    /// single star of magnitude `mag_v`.
    pub fn signal_e(&self, aperture_mm: f64, mag_v: f64, exposure_s: f64) -> f64 {
        Self::aperture_area_cm2(aperture_mm)
            * self.bandwidth_angstrom
            * self.throughput
            * self.zero_point_ph_s_cm2_a
            * 10f64.powf(-0.4 * mag_v)
            * exposure_s
    }

    /// Detector noise variance per exposure for `pixels` pixels, e⁻².
    pub fn detector_variance_e2(&self, pixels: f64, exposure_s: f64) -> f64 {
        pixels * (self.read_noise_e * self.read_noise_e + self.dark_current_e_s * exposure_s)
    }

    /// Lindegren's centroid error for signal `signal_e` and noise variance
    /// `detector_var_e2` (shot noise added here) at aperture `aperture_mm`.
    pub fn centroid(&self, aperture_mm: f64, signal_e: f64, detector_var_e2: f64) -> CentroidError {
        let snr = signal_e / (signal_e + detector_var_e2).sqrt();
        let sigma_rad = self.wavelength_nm * 1e-9 / (PI * aperture_mm * 1e-3 * snr);
        CentroidError { sigma_rad, signal_e, snr }
    }

    /// The per-axis error of one guide star of magnitude `mag_v` sampled at
    /// `rate_hz` (exposure 1/rate) through an aperture of `aperture_mm`.
    pub fn single_star(&self, aperture_mm: f64, mag_v: f64, rate_hz: f64) -> Result<CentroidError, ConfigError> {
        validate_inputs(aperture_mm, mag_v, rate_hz)?;
        let t = 1.0 / rate_hz;
        let s = self.signal_e(aperture_mm, mag_v, t);
        Ok(self.centroid(aperture_mm, s, self.detector_variance_e2(self.pixels_per_star, t)))
    }
}
