//! The flight model (TOML `[flight_model]`): what the flight software — the
//! estimator and the controller — believes about the spacecraft, kept apart
//! from the true spacecraft the plant simulates. Nothing of the plant's
//! truth reaches the flight side except through sensor samples.
//!
//! The mismatch knobs are seeded from the scenario seed (each on its own
//! random stream), so a scenario is one fixed, reproducible mismatch:
//!
//! * `inertia_error_pct`, `inertia_error_deg`: the believed inertia is the
//!   nominal one with each principal moment scaled by (1 + pct/100 · N(0,1))
//!   and the principal frame rotated by a small rotation of σ = deg per axis
//!   (the spacecraft dispersion's sampler; unphysical draws are redrawn).
//! * `star_tracker_misalignment_arcsec`, `telescope_misalignment_arcsec`:
//!   the true sensor frame is rotated from where the flight software
//!   believes it is mounted by exactly this angle about a uniformly random
//!   axis. The filter does not know it. The science boresight is body +x, so
//!   a guide-star-sensor misalignment becomes a pointing bias of up to its
//!   size — as on a spacecraft whose fine-guidance sensor is not calibrated
//!   against its instrument.
//!
//! With `[actuator] kind = "reaction_wheels"` the flight model also holds
//! the wheel set the flight software allocates to — the scenario's nominal
//! `[actuator.wheels]` (spin axes, rotor inertia, torque limit; never a
//! dispersed plant set) — and its magnetorquers, and the controller's
//! torque limit defaults to the box the wheel allocation can always reach
//! (`finepoint_controller::wheels::torque_box`; an explicit
//! `torque_limit_nm` still wins).

use super::actuator::ActuatorKind;
use super::Scenario;
use crate::seeds::trial_rng;
use finepoint_controller::wheels::WheelCommander;
use finepoint_controller::ControllerConfig;
use finepoint_plant::constants::ARCSEC_RAD;
use finepoint_plant::magnetic::MagnetorquerConfig;
use finepoint_plant::spacecraft::InertiaDispersion;
use finepoint_plant::validate::ConfigError;
use finepoint_plant::wheels::WheelSetConfig;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use rand_distr::{Distribution, UnitSphere};

/// Random streams of the mismatch draws under the scenario seed (the plant's
/// sensor streams are 1–3, the telescope outliers 7).
pub mod streams {
    /// The believed inertia's error.
    pub const INERTIA_ERROR: u64 = 4;
    /// The star tracker's true mounting.
    pub const STAR_TRACKER_MISALIGNMENT: u64 = 5;
    /// The telescope's true mounting.
    pub const TELESCOPE_MISALIGNMENT: u64 = 6;
}

/// The flight model resolved for one run: what the flight side is built from.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightModel {
    /// Inertia the estimator and controller use, body frame, kg·m².
    pub inertia_b_kg_m2: Matrix3<f64>,
    /// Torque limit the controller assumes, N·m.
    pub torque_limit_nm: f64,
    /// The reaction-wheel set the flight side allocates to (the nominal
    /// `[actuator.wheels]`), with `kind = "reaction_wheels"`; None with the
    /// ideal torquer.
    pub wheels: Option<WheelSetConfig>,
    /// The magnetorquers the desaturation law commands (reaction wheels with
    /// `[actuator.magnetorquer]` only).
    pub magnetorquer: Option<MagnetorquerConfig>,
}

impl FlightModel {
    /// The flight side's wheel commander (allocation, null-space law,
    /// friction compensation, desaturation) for this flight model's wheel
    /// set under the `[controller]` keys, planning within this model's
    /// torque limit; None with the ideal torquer.
    pub fn wheel_commander(&self, controller: &ControllerConfig) -> Result<Option<WheelCommander>, ConfigError> {
        let Some(set) = &self.wheels else { return Ok(None) };
        let mut cfg = controller.clone();
        cfg.torque_limit_nm = self.torque_limit_nm;
        WheelCommander::new(set, self.magnetorquer.as_ref(), &cfg).map(Some)
    }
}

/// The sensors' true mountings, which the flight side does not know: only
/// the plant uses them.
#[derive(Debug, Clone, PartialEq)]
pub struct SensorMountings {
    /// True star-tracker frame relative to the believed one (body frame rotation).
    pub star_tracker_misalignment: UnitQuaternion<f64>,
    /// True telescope frame relative to the believed one (body frame rotation).
    pub telescope_misalignment: UnitQuaternion<f64>,
}

fn misalignment(seed: u64, stream: u64, angle_arcsec: f64) -> UnitQuaternion<f64> {
    if angle_arcsec == 0.0 {
        return UnitQuaternion::identity();
    }
    let axis: [f64; 3] = UnitSphere.sample(&mut trial_rng(seed, stream));
    UnitQuaternion::from_scaled_axis(Vector3::from(axis) * angle_arcsec * ARCSEC_RAD)
}

impl Scenario {
    /// The flight model of this scenario (deterministic in the seed).
    pub fn flight_model(&self) -> Result<FlightModel, ConfigError> {
        let cfg = &self.flight_model;
        let mut nominal = self.spacecraft.build()?;
        if let Some(m) = cfg.inertia_kg_m2 {
            nominal.inertia_b_kg_m2 = Matrix3::from_row_slice(&m.concat());
        }
        let inertia_b_kg_m2 = if cfg.inertia_error_pct > 0.0 || cfg.inertia_error_deg > 0.0 {
            let d = InertiaDispersion {
                moment_sigma: cfg.inertia_error_pct / 100.0,
                axis_sigma_deg: cfg.inertia_error_deg,
                cg_offset_m: 0.0,
            };
            // The sampler takes the inertia as principal: rotate into the
            // principal frame, disperse there, rotate back.
            let eig = nominal.inertia_b_kg_m2.symmetric_eigen();
            let mut principal = nominal.clone();
            principal.inertia_b_kg_m2 = Matrix3::from_diagonal(&eig.eigenvalues);
            let drawn = d.sample(&principal, &mut trial_rng(self.seed, streams::INERTIA_ERROR)).inertia_b_kg_m2;
            let r = eig.eigenvectors;
            let j = r * drawn * r.transpose();
            0.5 * (j + j.transpose())
        } else {
            nominal.inertia_b_kg_m2
        };
        let (wheels, magnetorquer) = match self.actuator.kind {
            ActuatorKind::Ideal => (None, None),
            ActuatorKind::ReactionWheels => (Some(self.actuator.wheels.clone()), self.actuator.magnetorquer.clone()),
        };
        let default_limit = match &wheels {
            Some(set) => WheelCommander::new(set, magnetorquer.as_ref(), &self.controller)?.torque_box_nm(),
            None => self.actuator.ideal_torque_limit_nm(),
        };
        Ok(FlightModel { inertia_b_kg_m2, torque_limit_nm: cfg.torque_limit_nm.unwrap_or(default_limit), wheels, magnetorquer })
    }

    /// The true sensor mountings of this scenario (for the plant only).
    pub fn sensor_mountings(&self) -> SensorMountings {
        let cfg = &self.flight_model;
        SensorMountings {
            star_tracker_misalignment: misalignment(
                self.seed,
                streams::STAR_TRACKER_MISALIGNMENT,
                cfg.star_tracker_misalignment_arcsec,
            ),
            telescope_misalignment: misalignment(self.seed, streams::TELESCOPE_MISALIGNMENT, cfg.telescope_misalignment_arcsec),
        }
    }
}
