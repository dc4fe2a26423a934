//! What a scenario says about the flight software's model (TOML
//! `[flight_model]`): the believed inertia and torque limit, the mismatch
//! knobs and the designers' stated uncertainties. [`super::flight_model`]
//! resolves it, with the rest of the scenario, into what the flight side is
//! built from.

use finepoint_plant::attitude::RigidBody;
use finepoint_plant::spacecraft::is_physical_inertia;
use finepoint_plant::validate::{in_range, positive, ConfigError};
use nalgebra::Matrix3;
use serde::{Deserialize, Serialize};

/// What a scenario says about the flight software's model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FlightModelConfig {
    /// The inertia the flight software believes, body frame, kg·m², row by
    /// row (default: the nominal spacecraft's — `[spacecraft]` without any
    /// dispersion — never the dispersed truth).
    pub inertia_kg_m2: Option<[[f64; 3]; 3]>,
    /// Per-axis torque limit the controller assumes, N·m (default: the
    /// actuator's `actuator.torque_limit_nm`; with reaction wheels the
    /// allocation's conservative box, `finepoint_controller::wheels::torque_box`).
    pub torque_limit_nm: Option<f64>,
    /// 1σ error of each believed principal moment, % (default 0).
    pub inertia_error_pct: f64,
    /// 1σ rotation of the believed principal frame per axis, degrees (default 0).
    pub inertia_error_deg: f64,
    /// Angle of the star tracker's unknown mounting error, arcsec (default 0).
    pub star_tracker_misalignment_arcsec: f64,
    /// Angle of the telescope's unknown mounting error, arcsec (default 0).
    pub telescope_misalignment_arcsec: f64,
    /// What the designers believe of their inertia: the 1σ error of each
    /// principal moment of the flight model's inertia, % (default 10). The
    /// estimator carries it as states with this prior (the estimator's
    /// `inertia` module); it is a belief, never the truth, and is not drawn.
    pub inertia_uncertainty_pct: f64,
    /// The believed 1σ rotation of the flight model's principal frame, per
    /// axis, degrees (default 10): the products of inertia the designers do
    /// not know.
    pub inertia_uncertainty_deg: f64,
    /// The believed 1σ per axis of the star tracker's alignment relative to
    /// the telescope, arcsec (default 30: "tens of arcseconds"). The
    /// estimator carries the alignment as three states with this prior; a
    /// belief, never the truth (`star_tracker_misalignment_arcsec`).
    pub star_tracker_alignment_sigma_arcsec: f64,
}

impl Default for FlightModelConfig {
    fn default() -> Self {
        Self {
            inertia_kg_m2: None,
            torque_limit_nm: None,
            inertia_error_pct: 0.0,
            inertia_error_deg: 0.0,
            star_tracker_misalignment_arcsec: 0.0,
            telescope_misalignment_arcsec: 0.0,
            inertia_uncertainty_pct: DEFAULT_INERTIA_UNCERTAINTY_PCT,
            inertia_uncertainty_deg: DEFAULT_INERTIA_UNCERTAINTY_DEG,
            star_tracker_alignment_sigma_arcsec: 30.0,
        }
    }
}

/// Default of `inertia_uncertainty_pct`: the campaigns' default dispersion
/// of the true principal moments (PHYSICS: 10 %).
pub const DEFAULT_INERTIA_UNCERTAINTY_PCT: f64 = 10.0;
/// Default of `inertia_uncertainty_deg`: the campaigns' default dispersion
/// of the true principal axes (10°).
pub const DEFAULT_INERTIA_UNCERTAINTY_DEG: f64 = 10.0;

impl FlightModelConfig {
    /// Reject out-of-range knobs (keys relative to `[flight_model]`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        if let Some(m) = self.inertia_kg_m2 {
            let j = Matrix3::from_row_slice(&m.concat());
            for (i, v) in m.concat().iter().enumerate() {
                finepoint_plant::validate::finite(&format!("inertia_kg_m2[{}][{}]", i / 3, i % 3), *v)?;
            }
            // The same test the rigid body applies, then the triangle
            // inequality of the principal moments (a real body; also what the
            // inertia-error draw needs to terminate).
            let moments = j.symmetric_eigen().eigenvalues;
            if RigidBody::new(j).is_err() || !is_physical_inertia([moments[0], moments[1], moments[2]]) {
                return Err(ConfigError::new(
                    "inertia_kg_m2",
                    format!("{m:?}"),
                    "a symmetric (to 1e-12) positive-definite 3×3 matrix whose principal moments obey the triangle inequality",
                ));
            }
        }
        if let Some(t) = self.torque_limit_nm {
            positive("torque_limit_nm", t)?;
        }
        in_range("inertia_error_pct", self.inertia_error_pct, 0.0, 50.0)?;
        in_range("inertia_error_deg", self.inertia_error_deg, 0.0, 90.0)?;
        in_range("star_tracker_misalignment_arcsec", self.star_tracker_misalignment_arcsec, 0.0, 36_000.0)?;
        in_range("telescope_misalignment_arcsec", self.telescope_misalignment_arcsec, 0.0, 3_600.0)?;
        in_range("inertia_uncertainty_pct", self.inertia_uncertainty_pct, 0.0, 50.0)?;
        in_range("inertia_uncertainty_deg", self.inertia_uncertainty_deg, 0.0, 45.0)?;
        in_range("star_tracker_alignment_sigma_arcsec", self.star_tracker_alignment_sigma_arcsec, 0.0, 3_600.0)?;
        Ok(())
    }
}
