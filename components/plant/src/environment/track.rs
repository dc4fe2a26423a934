//! The environment along the orbit, evaluated at knots and interpolated.
//!
//! Harris–Priester density, the Sun's position, the shadow factor and the
//! solar pressure change on orbital time scales (minutes), yet the plant
//! steps every 10 ms. [`EnvironmentTrack`] owns the orbit propagator and
//! evaluates those four at knots every `interval_s` (a whole number of
//! plant steps), ahead of the spacecraft on a second propagator that takes
//! one RK4 step per knot interval (at 0.1 s its position differs from the
//! 10 ms steps' by far less than a millimetre, nothing to the environment),
//! and interpolates them linearly in time between the knots around the
//! current step. What depends on the attitude
//! or changes fast — position, velocity relative to the atmosphere, the
//! body-frame directions — is exact at every step. With `interval_s` at or
//! below the plant step every step is a knot: exactly the per-step
//! evaluation of [`DisturbanceInputs::with_atmosphere`], bit for bit.

use crate::disturbances::{solar_pressure_n_m2, DisturbanceInputs};
use crate::environment::{shadow_factor, sun_position_eci_m, HarrisPriester};
use crate::frames::inertial_to_body;
use crate::orbit::{OrbitPropagator, OrbitState};
use crate::validate::{in_range, ConfigError};
use nalgebra::{UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// How often the slowly varying environment is evaluated (TOML `[environment]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EnvironmentConfig {
    /// Interval between evaluations of density, Sun position, shadow and
    /// solar pressure, s, rounded to a whole number (≥ 1) of plant steps;
    /// linear interpolation in between. Default 0.1 (10 plant steps).
    /// Measured along a 400 × 800 km orbit through an eclipse (the plant's
    /// environment_track test): density within 2.5e-6 relative (the error
    /// is first order in the interval, from the kinks of Harris–Priester's
    /// piecewise-exponential table at its node heights), shadow factor
    /// within 4e-4; at 1 s, 2.6e-5 and 1.1e-2. The effect on the pointing
    /// metrics is in the README. 0 = every plant step (exact, as before);
    /// at most 10.
    pub interval_s: f64,
}

impl Default for EnvironmentConfig {
    fn default() -> Self {
        Self { interval_s: 0.1 }
    }
}

impl EnvironmentConfig {
    /// Reject an interval outside [0, 10] s (the look-ahead takes one RK4
    /// step per interval; at 10 s its error is far below a metre).
    pub fn validate(&self) -> Result<(), ConfigError> {
        in_range("interval_s", self.interval_s, 0.0, 10.0)?;
        Ok(())
    }

    /// Plant steps between knots for plant step `step_s` (at least 1).
    pub fn steps_per_knot(&self, step_s: f64) -> usize {
        ((self.interval_s / step_s).round() as usize).max(1)
    }
}

/// The attitude-independent environment at one knot.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Knot {
    r_sun_eci_m: Vector3<f64>,
    density_kg_m3: f64,
    shadow: f64,
    solar_pressure_n_m2: f64,
}

impl Knot {
    fn at(orbit: &OrbitState, jd: f64, atm: &HarrisPriester) -> Self {
        let r = orbit.r_eci_m;
        let r_sun = sun_position_eci_m(jd);
        Self {
            r_sun_eci_m: r_sun,
            density_kg_m3: atm.density_kg_m3(&r, &r_sun),
            shadow: shadow_factor(&r, &r_sun),
            solar_pressure_n_m2: solar_pressure_n_m2((r_sun - r).norm()),
        }
    }

    fn lerp(&self, next: &Self, w: f64) -> Self {
        let mix = |a: f64, b: f64| a + w * (b - a);
        Self {
            r_sun_eci_m: self.r_sun_eci_m + (next.r_sun_eci_m - self.r_sun_eci_m) * w,
            density_kg_m3: mix(self.density_kg_m3, next.density_kg_m3),
            shadow: mix(self.shadow, next.shadow),
            solar_pressure_n_m2: mix(self.solar_pressure_n_m2, next.solar_pressure_n_m2),
        }
    }
}

/// The orbit, stepped at a fixed plant step, with its environment.
#[derive(Debug, Clone)]
pub struct EnvironmentTrack {
    orbit: OrbitPropagator,
    ahead: OrbitPropagator,
    atmosphere: HarrisPriester,
    jd0: f64,
    step_s: f64,
    steps_per_knot: usize,
    /// Plant steps since the last knot, < `steps_per_knot`.
    since_knot: usize,
    knots: [Knot; 2],
}

impl EnvironmentTrack {
    /// Start at `orbit` at Julian date `jd0`, stepped by `step_s`, with knots
    /// every `cfg.interval_s` (Harris–Priester's default shape parameters).
    pub fn new(orbit: OrbitPropagator, jd0: f64, step_s: f64, cfg: &EnvironmentConfig) -> Self {
        let atmosphere = HarrisPriester::default();
        let steps_per_knot = cfg.steps_per_knot(step_s);
        let mut ahead = orbit.clone();
        let first = Knot::at(ahead.state(), jd0 + ahead.t_s() / 86_400.0, &atmosphere);
        ahead.step(step_s * steps_per_knot as f64);
        let next = Knot::at(ahead.state(), jd0 + ahead.t_s() / 86_400.0, &atmosphere);
        Self { orbit, ahead, atmosphere, jd0, step_s, steps_per_knot, since_knot: 0, knots: [first, next] }
    }

    /// The current orbit state.
    pub fn state(&self) -> &OrbitState {
        self.orbit.state()
    }

    /// Time since the start, s.
    pub fn t_s(&self) -> f64 {
        self.orbit.t_s()
    }

    /// Interval between knots, s: one RK4 step of the look-ahead propagator.
    fn knot_s(&self) -> f64 {
        self.step_s * self.steps_per_knot as f64
    }

    /// Plant steps between knots.
    pub fn steps_per_knot(&self) -> usize {
        self.steps_per_knot
    }

    /// Advance one plant step (and the knots when one is reached).
    pub fn step(&mut self) {
        self.orbit.step(self.step_s);
        self.since_knot += 1;
        if self.since_knot == self.steps_per_knot {
            self.since_knot = 0;
            self.ahead.step(self.knot_s());
            let next = Knot::at(self.ahead.state(), self.jd0 + self.ahead.t_s() / 86_400.0, &self.atmosphere);
            self.knots = [self.knots[1], next];
        }
    }

    /// The disturbance models' inputs now, for attitude `q_bn`.
    pub fn inputs(&self, q_bn: &UnitQuaternion<f64>) -> DisturbanceInputs {
        let w = self.since_knot as f64 / self.steps_per_knot as f64;
        let env = self.knots[0].lerp(&self.knots[1], w);
        let orbit = self.orbit.state();
        let r = orbit.r_eci_m;
        let omega_earth = Vector3::new(0.0, 0.0, crate::constants::OMEGA_EARTH_RAD_S);
        let v_rel_n = orbit.v_eci_m_s - omega_earth.cross(&r);
        DisturbanceInputs {
            r_eci_m: r,
            zenith_b: inertial_to_body(q_bn, &r.normalize()),
            v_rel_b_m_s: inertial_to_body(q_bn, &v_rel_n),
            density_kg_m3: env.density_kg_m3,
            sun_b: inertial_to_body(q_bn, &(env.r_sun_eci_m - r).normalize()),
            solar_pressure_n_m2: env.solar_pressure_n_m2,
            shadow: env.shadow,
        }
    }
}
