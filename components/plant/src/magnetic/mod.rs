//! The geomagnetic field as a tilted, Earth-fixed dipole rotating with the
//! Earth ([`DipoleField`]), and magnetorquers that put a dipole m into it
//! for a torque m × B ([`Magnetorquer`]); scenarios with reaction wheels
//! add them with `[actuator.magnetorquer]`.

mod dipole;
mod rotation;
mod torquer;

pub use dipole::{decimal_year, DipoleCoefficients, DipoleField, IGRF_RADIUS_M};
pub use rotation::{ecef_to_eci, eci_to_ecef, gmst_rad};
pub use torquer::{magnetic_torque_b_nm, Magnetorquer, MagnetorquerConfig, DEFAULT_DIPOLE_LIMIT_AM2};
