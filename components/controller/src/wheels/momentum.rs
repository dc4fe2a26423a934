//! Momentum management on the flight side: the cross-product desaturation
//! law for magnetorquers.
//!
//! The wheels' net momentum (relative to the body, body frame) from the
//! tachometers and the flight model's wheel inertia is
//! h_w = J_w Σ Ω_j a_j (the null-space bias of a 4-wheel set adds nothing:
//! A n = 0). The dipole is
//!
//! m = k (h_w × B̃) / |B̃|²,
//!
//! B̃ the magnetometer's field in the body frame, so the magnetic torque is
//! m × B̃ = k ((h_w × B̃) × B̃)/|B̃|² = −k (h_w − B̂ (B̂·h_w)) = −k h_w⊥: it
//! opposes the momentum across the field and has no component along B̃ (the
//! part along the field cannot be dumped at that instant; the field turns
//! over the orbit, so every direction is dumped on average). The wheels
//! carry the body torque the controller wants *less* this torque, so the
//! body still gets `torque_b_nm` while the wheels put +k h_w⊥ on it; their
//! momentum then obeys dh_w/dt = −τ_body − k h_w⊥ (the dumping, plus what
//! the controller asks of the body).
//!
//! **Clipping.** If a component exceeds its per-axis dipole limit the whole
//! dipole is scaled by min_i limit_i/|m_i| (direction kept, so the torque
//! stays ∥ −h_w⊥ and ⊥ B̃, only smaller). A second uniform scaling keeps
//! every component of m × B̃ within [`super::torque_box::magnetic_torque_bound_nm`]
//! (the margin the controller's torque box reserves); it acts only for a
//! field stronger than [`super::torque_box::FIELD_BOUND_T`], never in orbit.
//! Without a valid magnetometer sample (`magnetic_field_valid == 0`), a
//! field weaker than 1 nT, or no magnetorquer, the dipole is zero.
//!
//! **Default gain** k = 1e-3 /s. Measured with the ideal torquer on
//! lqr-baseline over two ISS-like orbits (11,140 s): the command's integral
//! — the momentum wheels would store — grows by 3.8e-4 N·m·s per orbit
//! (7.5e-4 after two; the disturbance torque's median is 1.4e-7 N·m), a
//! secular torque of ≈ 6.8e-8 N·m. With the field across the momentum on
//! average over 2/3 of it, the law holds |h_w| near
//! 6.8e-8 / (2/3 · 1e-3) ≈ 1e-4 N·m·s (0.2 % of one RW400's 0.05 N·m·s)
//! with a 1000 s time constant, 0.18 orbit: an orbit's build-up is dumped
//! within that orbit. tests/wheel_desaturation_orbit.rs flies it (that
//! torque, the plant's dipole field along the orbit, ideal wheels): 1.25e-4
//! N·m·s after two orbits against 7.6e-4 undumped, and 1.25e-2 N·m·s (25 %
//! of capacity) at 100× the torque. The dipole this takes, k|h_w⊥|/|B̃| ≈ 1e-3 · 1e-4 /
//! 2.5e-5 T ≈ 4e-3 A·m², is 1 % of the 0.4 A·m² limit.
//!
//! ```
//! use finepoint_controller::wheels::Desaturation;
//! use nalgebra::Vector3;
//! let d = Desaturation::new(1e-3, [0.4; 3]);
//! // h along x, B along z: m = k h × B / |B|² points along −y, the torque along −x.
//! let b = Vector3::new(0.0, 0.0, 3e-5);
//! let m = d.dipole_b_am2(&Vector3::new(2e-3, 0.0, 0.0), &b, true);
//! assert!((m.dipole_b_am2 - Vector3::new(0.0, -1e-3 * 2e-3 / 3e-5, 0.0)).norm() < 1e-15);
//! assert!((m.dipole_b_am2.cross(&b) - Vector3::new(-2e-6, 0.0, 0.0)).norm() < 1e-18);
//! assert!(d.dipole_b_am2(&Vector3::new(2e-3, 0.0, 0.0), &b, false).dipole_b_am2 == Vector3::zeros());
//! ```

use super::torque_box::magnetic_torque_bound_nm;
use nalgebra::Vector3;

/// Weakest field the law divides by, T (1 nT; orbit fields are ≥ 18 µT).
pub const MIN_FIELD_T: f64 = 1e-9;

/// The wheels' net momentum h_w = J_w Σ Ω_j a_j, body frame, N·m·s, from
/// the rotor inertia, spin axes and measured speeds (relative to the body).
pub fn wheel_momentum_b_nms(inertia_kg_m2: f64, axes_b: &[Vector3<f64>], speed_rad_s: &[f64]) -> Vector3<f64> {
    axes_b.iter().zip(speed_rad_s).map(|(a, om)| a * (inertia_kg_m2 * om)).sum()
}

/// A dipole command and how it was limited.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DipoleCommand {
    /// Dipole, body frame, A·m².
    pub dipole_b_am2: Vector3<f64>,
    /// Uniform factor the law's dipole was scaled by (1 = unclipped).
    pub scale: f64,
}

impl DipoleCommand {
    fn zero() -> Self {
        Self { dipole_b_am2: Vector3::zeros(), scale: 1.0 }
    }
}

/// The cross-product desaturation law with per-axis dipole limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Desaturation {
    gain_per_s: f64,
    limit_am2: [f64; 3],
    torque_bound_nm: f64,
}

impl Desaturation {
    /// The law with gain `gain_per_s` (1/s) and per-axis dipole limits
    /// `limit_am2` (A·m², each > 0).
    pub fn new(gain_per_s: f64, limit_am2: [f64; 3]) -> Self {
        Self { gain_per_s, limit_am2, torque_bound_nm: magnetic_torque_bound_nm(&limit_am2) }
    }

    /// Gain k, 1/s.
    pub fn gain_per_s(&self) -> f64 {
        self.gain_per_s
    }

    /// Per-axis dipole limits, A·m².
    pub fn limit_am2(&self) -> [f64; 3] {
        self.limit_am2
    }

    /// The dipole for wheel momentum `h_w_b_nms` in the measured field
    /// `field_b_t` (`field_valid`: the magnetometer sample is valid).
    pub fn dipole_b_am2(&self, h_w_b_nms: &Vector3<f64>, field_b_t: &Vector3<f64>, field_valid: bool) -> DipoleCommand {
        let b2 = field_b_t.norm_squared();
        let usable = field_valid && b2.is_finite() && b2 >= MIN_FIELD_T * MIN_FIELD_T;
        if !usable || !h_w_b_nms.iter().all(|h| h.is_finite()) {
            return DipoleCommand::zero();
        }
        let m = h_w_b_nms.cross(field_b_t) * (self.gain_per_s / b2);
        let mut scale: f64 = 1.0;
        for (mi, lim) in m.iter().zip(&self.limit_am2) {
            if mi.abs() > *lim {
                scale = scale.min(lim / mi.abs());
            }
        }
        let peak = (m * scale).cross(field_b_t).amax();
        if peak > self.torque_bound_nm {
            scale *= self.torque_bound_nm / peak;
        }
        DipoleCommand { dipole_b_am2: m * scale, scale }
    }
}
