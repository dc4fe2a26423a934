//! The environment along the orbit: Harris–Priester atmospheric density,
//! low-precision Sun position and the conical Earth-shadow factor, and
//! their evaluation along the orbit at interpolated knots ([`EnvironmentTrack`]).

mod atmosphere;
mod eclipse;
mod sun;
mod track;

pub use atmosphere::{geodetic_height_m, HarrisPriester};
pub use eclipse::shadow_factor;
pub use sun::sun_position_eci_m;
pub use track::{EnvironmentConfig, EnvironmentTrack};
