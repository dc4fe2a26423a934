//! The controller's torque box with reaction wheels: a per-axis limit b
//! such that every body torque with |τ_i| ≤ b is produced by the wheel
//! allocation without any wheel exceeding its torque limit — whatever the
//! wheel speeds (null-space term) and the magnetorquers' torque.
//!
//! **Derivation.** The wheels carry τ_w = τ_body − τ_mag; wheel j's torque
//! is τ_j = −(A⁺ τ_w)_j + τ_ns,j. With |τ_body,i| ≤ b, every component of
//! the magnetic torque bounded by τ_m (enforced by the desaturation law,
//! [`magnetic_torque_bound_nm`]) and |τ_ns,j| ≤ τ_ns,max (the null-space cap),
//!
//! |τ_j| ≤ Σ_i |A⁺_ji| (b + τ_m) + τ_ns,max + τ_f,max ≤ r (b + τ_m) + τ_ns,max + τ_f,max,
//! r = max_j Σ_i |A⁺_ji|, τ_f,max the bearing friction the command
//! compensates at the speed limit,
//!
//! which stays within the limit τ_max for
//!
//! b = (τ_max − τ_ns,max − τ_f,max) / r − τ_m.
//!
//! (The gyroscopic compensation ω̂ × h_w is not in the box: it has no bound
//! without one on the rate; the allocation scales when it is exceeded.)
//!
//! Values (RW400, τ_max = 8 mN·m; 0.4 A·m² torquers, τ_m = 0.693 A·m² ×
//! 70 µT = 4.85e-5 N·m; friction at 5000 rpm τ_f,max = 1e-7 · 523.6 + 2e-5
//! = 7.24e-5 N·m): three orthogonal wheels, A⁺ = I, r = 1,
//! b = 8e-3 − 7.24e-5 − 4.85e-5 = 7.88e-3 N·m; the 54.74° pyramid,
//! A Aᵀ = (4/3) I so A⁺ = ¾ Aᵀ and r = ¾ √3 = 1.299, with the default 5 %
//! null-space cap b = (0.95 · 8e-3 − 7.24e-5) / 1.299 − 4.85e-5 = 5.75e-3 N·m. It is conservative:
//! the allocation's reachable set (a zonotope) is larger, and the corner
//! b·(1, 1, 1) of the pyramid is exactly at one wheel's limit only when the
//! null-space and magnetic torques take their worst signs as well.
//!
//! ```
//! use finepoint_controller::wheels::{torque_box::torque_box_nm, WheelAllocator};
//! use finepoint_plant::wheels::{WheelLayout, WheelSetConfig};
//! let set = WheelSetConfig::default(); // orthogonal RW400 set
//! let alloc = WheelAllocator::new(&set, 1000.0, 0.1, 0.0).unwrap();
//! assert!((torque_box_nm(&alloc, 0.0, 0.0) - 8e-3).abs() < 1e-18);
//! let pyr = WheelSetConfig { layout: WheelLayout::Pyramid, ..WheelSetConfig::default() };
//! let alloc = WheelAllocator::new(&pyr, 1000.0, 0.1, 0.0).unwrap();
//! assert!((torque_box_nm(&alloc, 0.0, 0.0) - 8e-3 / (0.75 * 3f64.sqrt())).abs() < 1e-15);
//! ```

use super::allocation::WheelAllocator;

/// Field strength the flight side assumes a magnetometer can read, T: above
/// the strongest field at the Earth's surface (≈ 66 µT, south of
/// Australia, IGRF/WMM), so never reached in orbit (the tilted dipole of
/// the plant is ≤ 2 · 29.8 µT · (6371.2 / 6771)³ = 50 µT at 400 km).
pub const FIELD_BOUND_T: f64 = 7e-5;

/// Bound on every component of the magnetic torque m × B̃ the desaturation
/// law allows, N·m: |m_lim| · [`FIELD_BOUND_T`] (|(m × B)_i| ≤ |m| |B|).
pub fn magnetic_torque_bound_nm(dipole_limit_am2: &[f64; 3]) -> f64 {
    dipole_limit_am2.iter().map(|m| m * m).sum::<f64>().sqrt() * FIELD_BOUND_T
}

/// r = max_j Σ_i |A⁺_ji|: the largest wheel torque per unit per-axis body torque.
pub fn worst_row_sum(alloc: &WheelAllocator) -> f64 {
    alloc.pseudo_inverse().row_iter().map(|r| r.iter().map(|v| v.abs()).sum::<f64>()).fold(0.0, f64::max)
}

/// The per-axis box b = (τ_max − τ_ns,max − τ_f,max)/r − τ_m, N·m, for an
/// allocation, the magnetic-torque bound `magnetic_torque_nm` (0 without
/// magnetorquers) and the largest compensated friction `friction_nm`.
/// Non-positive when the margins eat the whole limit.
pub fn torque_box_nm(alloc: &WheelAllocator, magnetic_torque_nm: f64, friction_nm: f64) -> f64 {
    (alloc.torque_limit_nm() - alloc.null_torque_max_nm() - friction_nm) / worst_row_sum(alloc) - magnetic_torque_nm
}
