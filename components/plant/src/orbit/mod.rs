//! Orbit: Keplerian elements, Earth two-body + J2 gravity, fixed-step RK4
//! propagation in ECI, and the campaign dispersion of orbits and epochs.

mod dispersion;
mod elements;
mod propagator;

pub use dispersion::OrbitDispersion;
pub use elements::{j2_nodal_rate_rad_s, KeplerElements};
pub use propagator::{gravity_accel_eci_m_s2, OrbitPropagator, OrbitState};
