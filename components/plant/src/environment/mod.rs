//! The environment along the orbit: Harris–Priester atmospheric density,
//! low-precision Sun position and the conical Earth-shadow factor.

mod atmosphere;
mod eclipse;
mod sun;

pub use atmosphere::{geodetic_height_m, HarrisPriester};
pub use eclipse::shadow_factor;
pub use sun::sun_position_eci_m;
