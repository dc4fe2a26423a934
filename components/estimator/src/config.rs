//! Filter tuning and the sensor noise models the filter assumes.

use finepoint_plant::constants::ARCSEC_RAD;
use finepoint_plant::validate::{non_negative, positive, ConfigError};
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// Tuning of the MEKF (TOML `[estimator]`). Sensor noise comes from the
/// sensor models ([`SensorModel`]); these are the process noises of the
/// states no sensor defines, and the initial uncertainties.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MekfConfig {
    /// White angular-acceleration noise on the rate state (unmodelled
    /// dynamics), (rad/s)/√s. Default 1e-9.
    pub rate_noise_rad_s_per_rts: f64,
    /// Random-walk density of the torque state itself, N·m/√s. Default 1e-11.
    pub torque_noise_nm_per_rts: f64,
    /// Random-walk density of the torque rate, (N·m/s)/√s. Default 5e-12,
    /// i.e. q = 2.5e-23 (N·m)²/s³. The disturbance spectrum alone gives the
    /// order of magnitude (≈0.2 µN·m at 2 f_orb has τ̈ ≈ 1e-12 N·m/s², so
    /// q ≈ 1e-24), but with the 2 cm CG offset at ISS altitude, where drag
    /// moves the torque faster, q = 1e-24 left the filter overconfident
    /// (NEES 49 for 15 states) and 9e-24 (3e-12) was consistent there
    /// (NEES 15.8). Over the campaign dispersion (altitude 400–600 km,
    /// e ≤ 0.03: near perigee the drag torque grows tenfold within a
    /// run), 3e-12 was overconfident — pointing-vs-sensing seed 2021, every
    /// fourth trial: mean NEES 23.8, 5e-12 20.0, 1e-11 18.0 — and let the
    /// filter explain a growing torque as an effectiveness error (seed 1
    /// trial 33: 0.0147″ at 3e-12, 0.0090″ at 1e-11). 1e-11 costs the
    /// nominal scenarios more than 5 % (paper-demo 0.314″ → 0.332″,
    /// fine-guidance-85mm 0.0207″ → 0.0234″ after 60 s); 5e-12 keeps them
    /// (0.316″, 0.0210″). PHYSICS.md, "Estimator: MEKF".
    pub torque_rate_noise_nm_s_per_rts: f64,
    /// Initial 1σ of the gyro bias, °/h (default 0.2: twice the 0.1 °/h spec).
    pub initial_bias_sigma_deg_h: f64,
    /// Initial 1σ of the external torque, N·m (default 1e-6).
    pub initial_torque_sigma_nm: f64,
    /// Initial 1σ of the torque rate, N·m/s (default 1e-9).
    pub initial_torque_rate_sigma_nm_s: f64,
    /// RK4 sub-steps of the nominal-state propagation per period (default 10).
    pub propagation_substeps: u32,
    /// χ² gate of the telescope's two line-of-sight residuals: the
    /// probability that a good sample passes (default 0.999, so a consistent
    /// filter rejects 0.1 % of good samples; threshold χ²₂ quantile = 13.8).
    /// Allowed (0, 1]; 1 means never reject.
    pub telescope_gate_probability: f64,
    /// χ² gate of the star tracker's three attitude residuals: the
    /// probability that a good sample passes (default 0.999; threshold χ²₃
    /// quantile = 16.3). Allowed (0, 1]; 1 means never reject. The gyro is
    /// not gated.
    pub star_tracker_gate_probability: f64,
    /// 1σ relative error of the modelled acceleration J⁻¹u of the commanded
    /// torque, % (default 0: the flight model is trusted). Set it to what
    /// the flight model's inertia and actuator scale are known to — each
    /// period adds a constant unmodelled acceleration of 1σ
    /// pct/100 · |J⁻¹ū| per axis (ū the period's mean command) to the rate
    /// and attitude covariance. Without it an inertia error makes the
    /// filter overconfident, and its χ² gates then reject good samples.
    pub torque_model_uncertainty_pct: f64,
    /// Lock-out recovery: after this many consecutive rejections of one
    /// sensor, its next sample is fused whatever its innovation (default
    /// 10; 0 = never). A filter that has drifted from a sensor — an
    /// unknown misalignment, an overconfident covariance — otherwise rejects
    /// that sensor for good.
    pub gate_recovery_after: u32,
    /// Below this estimated body rate (norm, rad/s) the period's Φ and
    /// Q_d are the first-order expansion in ω̂ about ω = 0, precomputed
    /// when the filter is built, instead of Van Loan's 30 × 30 matrix
    /// exponential every period (module `transition`); above it, the exact
    /// discretisation. Default 1e-4 (≈ 21″/s at 1 s): the neglected term is
    /// of relative size (‖ω̂‖·dt)² ≤ 1e-8, and ≈ 1e-11 in fine pointing
    /// (‖ω̂‖ ≈ 2e-6 rad/s); its measured effect on the pointing metrics is
    /// in the README. 0 = Van Loan every period (the discretisation as before,
    /// bit for bit).
    pub transition_linear_max_rate_rad_s: f64,
    /// Acquisition: the first valid telescope sample (and the first after
    /// `acquisition_reset_after_s` without one) is not gated and fused but
    /// sets the two cross-boresight attitude errors from the telescope alone
    /// (their prior knowledge, star-tracker class, discarded; variance
    /// σ²_tel for an instantaneous sample on the boresight, module
    /// `acquisition`). Default true. Measured on pointing-vs-sensing it
    /// changes nothing there (the first sample's update already takes the
    /// line of sight to σ_tel; the whole-run floor comes from telescope
    /// rejections in the first minute, README); it matters after a loss,
    /// when the gate would reject the returning star.
    pub acquisition_reset: bool,
    /// Guide-star loss that makes the next valid telescope sample an
    /// acquisition reset again: this long without a valid telescope sample,
    /// s (default 10). Samples the χ² gate rejects do not count as a loss
    /// (the gate's recovery, `gate_recovery_after`, handles those): a reset
    /// after 5 s of rejections, tried, made the 1e-3″ level of
    /// pointing-vs-sensing lose the star (README).
    pub acquisition_reset_after_s: f64,
    /// After an acquisition reset, for this long the telescope's χ² gate
    /// allows for `acquisition_gate_floor_arcsec` more per angle, s
    /// (default 60; 0 = the plain gate at once). In the first minute the
    /// filter's rate and bias are gyro class and its covariance too small
    /// for them, so the plain 0.999 gate rejected good fine samples in runs
    /// of ten and the line of sight drifted away between the gate's
    /// recoveries: the whole-run floor of pointing-vs-sensing (README).
    pub acquisition_window_s: f64,
    /// The acquisition window's extra 1σ per telescope angle in the gate's
    /// test (not in the fusion), arcsec (default 1: a good sample within
    /// ≈ 3.7″ of the prediction passes, a 30″ outlier does not). Tried
    /// ungated instead: the same floor, but outliers in the first minute
    /// were fused.
    pub acquisition_gate_floor_arcsec: f64,
    /// The disturbance-jump hypothesis of the χ² gate: the largest 1σ per
    /// axis of a step in the external torque the smooth random-walk model
    /// does not expect, N·m (default 3e-8; 0 = off). A star-tracker or
    /// telescope sample that fails its gate is tested again with the
    /// covariance of the smallest such step that explains it (module
    /// `jump`); if one up to this size does, the dynamics model was wrong,
    /// not the sensor: the sample is fused with that covariance kept, so the
    /// torque is re-learnt at once; otherwise it is an outlier and rejected.
    /// The default is the
    /// solar-pressure torque a shadow crossing switches on or off (the 6U's
    /// ≈ 0.07 m² × 4.56e-6 N/m² × 1.3 × 2 cm CG ≈ 8e-9 N·m): measured on
    /// pointing-vs-sensing, a penumbra's torque ramp (≈ 1.3e-10 N·m/s, 40×
    /// the τ̇ random walk's 1σ over its ≈ 10 s) made the plain gate reject
    /// 1e-3″ samples in runs of ten while the line of sight drifted 0.25″
    /// (README). A 30″ outlier fails the gate under this hypothesis too.
    /// Raised from 1e-8 to 3e-8 after the same campaign at 5 trials per
    /// level showed a second kind of jump the first did not cover: a low
    /// perigee's drag torque (≈ 3e-7 N·m) whose rate turns by ≈ 5e-10
    /// N·m/s within seconds (Harris–Priester's piecewise-exponential density
    /// changes slope at its table heights); with 1e-8 the filter fed the
    /// stale torque rate forward, the line of sight ran 2″ off and the gate
    /// rejected 112 samples in 4 trials at 5.4e-2…9.2e-2″ (worst 5.4×
    /// sensing); with 3e-8 one sample, worst 1.23× (README). A 3e-8 N·m step
    /// moves the line of sight ≈ 0.1″ in 2 s, so outliers of a few tenths
    /// of an arcsecond and more are still rejected; paper-demo is bit-identical.
    pub disturbance_jump_nm: f64,
    /// Duration of the torque ramp in the jump hypothesis, s (default 10,
    /// a LEO penumbra crossing): the step's torque-rate part is
    /// `disturbance_jump_nm / disturbance_jump_ramp_s`.
    pub disturbance_jump_ramp_s: f64,
    /// Slow-drift detection: the number of telescope samples whose
    /// normalised innovations are summed and tested against the χ² quantile
    /// with twice as many degrees of freedom at `drift_probability` (module
    /// `drift`); above it the smallest jump of the jump hypothesis that
    /// brings the newest sample to its mean d² is added. Default 10; 0 =
    /// off; at most 100. Needs `disturbance_jump_nm` > 0.
    pub drift_window: u32,
    /// The probability that a consistent filter's window passes the drift
    /// test (default 0.99999). Measured on pointing-vs-sensing (3 seeds, 2
    /// trials per level): at 0.999 — the sample gate's — false alarms
    /// cost a little everywhere (mean ratio to Fig. 8 0.851 → 0.876 on the
    /// file's seed); at 0.99999 the two seeds without a torque-rate kink
    /// are as without the test (0.855, 0.857) and the one with kinks
    /// improves (0.944 → 0.902, worst level 2.66 → 1.34). Allowed (0, 1].
    pub drift_probability: f64,
}

impl Default for MekfConfig {
    fn default() -> Self {
        Self {
            rate_noise_rad_s_per_rts: 1e-9,
            torque_noise_nm_per_rts: 1e-11,
            torque_rate_noise_nm_s_per_rts: 5e-12,
            initial_bias_sigma_deg_h: 0.2,
            initial_torque_sigma_nm: 1e-6,
            initial_torque_rate_sigma_nm_s: 1e-9,
            propagation_substeps: 10,
            telescope_gate_probability: 0.999,
            star_tracker_gate_probability: 0.999,
            torque_model_uncertainty_pct: 0.0,
            gate_recovery_after: 10,
            transition_linear_max_rate_rad_s: 1e-4,
            acquisition_reset: true,
            acquisition_reset_after_s: 10.0,
            acquisition_window_s: 60.0,
            acquisition_gate_floor_arcsec: 1.0,
            disturbance_jump_nm: 3e-8,
            disturbance_jump_ramp_s: 10.0,
            drift_window: 10,
            drift_probability: 0.99999,
        }
    }
}

impl MekfConfig {
    /// Reject negative or non-finite tuning values and gate probabilities
    /// outside (0, 1].
    pub fn validate(&self) -> Result<(), ConfigError> {
        non_negative("rate_noise_rad_s_per_rts", self.rate_noise_rad_s_per_rts)?;
        non_negative("torque_noise_nm_per_rts", self.torque_noise_nm_per_rts)?;
        non_negative("torque_rate_noise_nm_s_per_rts", self.torque_rate_noise_nm_s_per_rts)?;
        positive("initial_bias_sigma_deg_h", self.initial_bias_sigma_deg_h)?;
        positive("initial_torque_sigma_nm", self.initial_torque_sigma_nm)?;
        positive("initial_torque_rate_sigma_nm_s", self.initial_torque_rate_sigma_nm_s)?;
        if !(1..=1000).contains(&self.propagation_substeps) {
            return Err(ConfigError::new("propagation_substeps", self.propagation_substeps, "an integer in 1..=1000"));
        }
        gate_probability("telescope_gate_probability", self.telescope_gate_probability)?;
        gate_probability("star_tracker_gate_probability", self.star_tracker_gate_probability)?;
        finepoint_plant::validate::in_range("torque_model_uncertainty_pct", self.torque_model_uncertainty_pct, 0.0, 1000.0)?;
        finepoint_plant::validate::in_range("transition_linear_max_rate_rad_s", self.transition_linear_max_rate_rad_s, 0.0, 1.0)?;
        positive("acquisition_reset_after_s", self.acquisition_reset_after_s)?;
        non_negative("acquisition_window_s", self.acquisition_window_s)?;
        non_negative("acquisition_gate_floor_arcsec", self.acquisition_gate_floor_arcsec)?;
        finepoint_plant::validate::in_range("disturbance_jump_nm", self.disturbance_jump_nm, 0.0, 1.0)?;
        positive("disturbance_jump_ramp_s", self.disturbance_jump_ramp_s)?;
        gate_probability("drift_probability", self.drift_probability)?;
        finepoint_plant::validate::in_range("drift_window", f64::from(self.drift_window), 0.0, crate::drift::MAX_WINDOW as f64)?;
        Ok(())
    }
}

fn gate_probability(key: &str, p: f64) -> Result<f64, ConfigError> {
    if p > 0.0 && p <= 1.0 {
        Ok(p)
    } else {
        Err(ConfigError::new(key, p, "a probability in (0, 1] (1 never rejects)"))
    }
}

/// What the filter knows of the spacecraft and its sensors.
#[derive(Debug, Clone, PartialEq)]
pub struct SensorModel {
    /// Inertia, body frame, kg·m².
    pub inertia_b_kg_m2: Matrix3<f64>,
    /// Gyro angle random walk σ_v, rad/√s.
    pub gyro_sigma_v: f64,
    /// Gyro rate random walk σ_u, rad/s^1.5.
    pub gyro_sigma_u: f64,
    /// Star tracker noise covariance in body axes, rad².
    pub star_tracker_cov_b: Matrix3<f64>,
    /// Telescope per-axis 1σ, rad.
    pub telescope_sigma_rad: f64,
    /// Guide star unit direction, inertial frame.
    pub guide_star_n: Vector3<f64>,
    /// The gyro outputs the mean rate over the period (a rate-integrating
    /// gyro, `[gyro] integrating`), not the rate at the sample instant.
    pub gyro_integrating: bool,
    /// The stated 1σ error of each principal moment of `inertia_b_kg_m2`,
    /// as a fraction (what the designers believe; module `inertia`).
    pub inertia_moment_sigma: f64,
    /// The stated 1σ rotation of the principal frame of
    /// `inertia_b_kg_m2`, per axis, rad.
    pub inertia_axis_sigma_rad: f64,
    /// The stated 1σ per axis of the star tracker's alignment relative to
    /// the telescope, rad (the filter estimates it; 0: believed exact).
    pub star_tracker_alignment_sigma_rad: f64,
    /// Spectral density of the actuators' white torque noise in body axes,
    /// (N·m)²/Hz, as the flight model states it: reaction wheels of noise
    /// density ρ on spin axes a_j give ρ² Σ_j a_j a_jᵀ; the ideal torquer 0.
    /// The filter's rate noise gains J⁻¹ S J⁻¹ (anisotropic: a small
    /// moment feels the noise most).
    pub actuator_torque_noise_b: Matrix3<f64>,
}

impl SensorModel {
    /// The PHYSICS.md defaults: navigation gyro, 10″/10″/60″ tracker along
    /// −z, 0.5″ telescope, for the given inertia and guide star, the
    /// inertia believed exact.
    pub fn paper_default(inertia_b_kg_m2: Matrix3<f64>, guide_star_n: Vector3<f64>) -> Self {
        let c = (10.0 * ARCSEC_RAD).powi(2);
        Self {
            inertia_b_kg_m2,
            gyro_sigma_v: 0.0035 * std::f64::consts::PI / 180.0 / 60.0,
            gyro_sigma_u: 3.16e-10,
            star_tracker_cov_b: Matrix3::from_diagonal(&Vector3::new(c, c, (60.0 * ARCSEC_RAD).powi(2))),
            telescope_sigma_rad: 0.5 * ARCSEC_RAD,
            guide_star_n: guide_star_n.normalize(),
            gyro_integrating: false,
            inertia_moment_sigma: 0.0,
            inertia_axis_sigma_rad: 0.0,
            star_tracker_alignment_sigma_rad: 0.0,
            actuator_torque_noise_b: Matrix3::zeros(),
        }
    }
}
