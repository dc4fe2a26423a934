//! Two-body + J2 gravity and its fixed-step RK4 propagation in ECI.

use crate::constants::{J2_EARTH, MU_EARTH_M3_S2, R_EARTH_M};
use nalgebra::Vector3;

/// Position and velocity in ECI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitState {
    /// Position, m.
    pub r_eci_m: Vector3<f64>,
    /// Velocity, m/s.
    pub v_eci_m_s: Vector3<f64>,
}

impl OrbitState {
    /// Two-body specific orbital energy v²/2 − μ/r, J/kg.
    pub fn specific_energy_j_kg(&self) -> f64 {
        0.5 * self.v_eci_m_s.norm_squared() - MU_EARTH_M3_S2 / self.r_eci_m.norm()
    }

    /// Specific energy including the J2 potential term, J/kg (conserved
    /// under two-body + J2 gravity, which is axisymmetric and time-invariant).
    pub fn specific_energy_j2_j_kg(&self) -> f64 {
        let r = self.r_eci_m.norm();
        let s = self.r_eci_m.z / r;
        let u_j2 = MU_EARTH_M3_S2 / r * J2_EARTH * (R_EARTH_M / r).powi(2) * 0.5 * (3.0 * s * s - 1.0);
        self.specific_energy_j_kg() + u_j2
    }

    /// Right ascension of the ascending node from the angular momentum, rad.
    pub fn raan_rad(&self) -> f64 {
        let h = self.r_eci_m.cross(&self.v_eci_m_s);
        h.x.atan2(-h.y)
    }
}

/// Gravitational acceleration of a two-body Earth with J2, m/s².
pub fn gravity_accel_eci_m_s2(r_eci_m: &Vector3<f64>) -> Vector3<f64> {
    let r2 = r_eci_m.norm_squared();
    let r = r2.sqrt();
    let two_body = -MU_EARTH_M3_S2 / (r2 * r) * r_eci_m;
    let z2_r2 = r_eci_m.z * r_eci_m.z / r2;
    let k = -1.5 * J2_EARTH * MU_EARTH_M3_S2 * R_EARTH_M * R_EARTH_M / (r2 * r2 * r);
    let j2 = Vector3::new(
        k * r_eci_m.x * (1.0 - 5.0 * z2_r2),
        k * r_eci_m.y * (1.0 - 5.0 * z2_r2),
        k * r_eci_m.z * (3.0 - 5.0 * z2_r2),
    );
    two_body + j2
}

/// A fixed-step RK4 orbit propagator.
#[derive(Debug, Clone)]
pub struct OrbitPropagator {
    state: OrbitState,
    t_s: f64,
    gravity: fn(&Vector3<f64>) -> Vector3<f64>,
}

fn two_body_only(r: &Vector3<f64>) -> Vector3<f64> {
    -MU_EARTH_M3_S2 / r.norm().powi(3) * r
}

impl OrbitPropagator {
    /// A propagator under two-body + J2 gravity, starting from `state` at t = 0.
    pub fn new(state: OrbitState) -> Self {
        Self { state, t_s: 0.0, gravity: gravity_accel_eci_m_s2 }
    }

    /// A propagator under point-mass gravity only (for reference tests).
    pub fn two_body(state: OrbitState) -> Self {
        Self { state, t_s: 0.0, gravity: two_body_only }
    }

    /// The current state.
    pub fn state(&self) -> &OrbitState {
        &self.state
    }

    /// Time since the start, s.
    pub fn t_s(&self) -> f64 {
        self.t_s
    }

    /// Advance one RK4 step of `dt_s` seconds.
    pub fn step(&mut self, dt_s: f64) {
        let g = self.gravity;
        let (r0, v0) = (self.state.r_eci_m, self.state.v_eci_m_s);
        let a1 = g(&r0);
        let (r1, v1) = (r0 + 0.5 * dt_s * v0, v0 + 0.5 * dt_s * a1);
        let a2 = g(&r1);
        let (r2, v2) = (r0 + 0.5 * dt_s * v1, v0 + 0.5 * dt_s * a2);
        let a3 = g(&r2);
        let (r3, v3) = (r0 + dt_s * v2, v0 + dt_s * a3);
        let a4 = g(&r3);
        self.state.r_eci_m = r0 + dt_s / 6.0 * (v0 + 2.0 * v1 + 2.0 * v2 + v3);
        self.state.v_eci_m_s = v0 + dt_s / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
        self.t_s += dt_s;
    }

    /// Advance by `duration_s` in internal steps no longer than `max_step_s`.
    pub fn advance(&mut self, duration_s: f64, max_step_s: f64) {
        let n = (duration_s / max_step_s).ceil().max(1.0) as usize;
        let dt = duration_s / n as f64;
        for _ in 0..n {
            self.step(dt);
        }
    }
}
