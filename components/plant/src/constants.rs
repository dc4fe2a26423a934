//! Physical constants (PHYSICS.md values), SI units.

/// Earth's gravitational parameter μ, m³/s².
pub const MU_EARTH_M3_S2: f64 = 3.986004415e14;
/// Earth's equatorial radius R⊕, m.
pub const R_EARTH_M: f64 = 6_378_136.3;
/// Earth's second zonal harmonic J2 (dimensionless).
pub const J2_EARTH: f64 = 1.08262668e-3;
/// Earth's rotation rate ω⊕, rad/s.
pub const OMEGA_EARTH_RAD_S: f64 = 7.292115146706979e-5;
/// Earth flattening used for geodetic height (WGS-84).
pub const FLATTENING_EARTH: f64 = 1.0 / 298.257_223_563;
/// Astronomical unit, m.
pub const AU_M: f64 = 1.495_978_707e11;
/// Solar radius, m (Montenbruck & Gill).
pub const R_SUN_M: f64 = 6.96e8;
/// Solar radiation pressure at 1 AU, N/m².
pub const SOLAR_PRESSURE_1AU_N_M2: f64 = 4.56e-6;
/// One arcsecond in radians.
pub const ARCSEC_RAD: f64 = 4.848_136_811_095_36e-6;
/// Julian date of the J2000.0 epoch.
pub const JD_J2000: f64 = 2_451_545.0;
