//! The wheel values a scenario may leave out and that depend on the wheel's
//! size — bearing friction, torque resolution and noise, imbalance — scaled
//! from the RW400-class reference of [`super::config`] to the wheel the
//! scenario describes (its rotor inertia J_w, torque limit τ_max and speed
//! limit Ω_max). A small 3U wheel given only its inertia and limits must
//! not carry a 6U wheel's imbalance or a 16-bit LSB of ±8 mN·m.
//!
//! The laws (subscript `ref`: the RW400 class, J_ref = 9.549e-5 kg·m²,
//! τ_ref = 8 mN·m, Ω_ref = 5000 rpm; each is exactly the reference value
//! for the reference wheel):
//!
//! | value | law | why |
//! |---|---|---|
//! | torque LSB | 2 τ_max / 2¹⁶ | a 16-bit command over ±τ_max (the reference's own assumption) |
//! | Coulomb friction τ_c | 2e-5 N·m · τ_max/τ_ref | a fixed share (0.25 %) of the torque limit, as the reference's "a few % of the torque limit" |
//! | viscous friction c_v | 1e-7 N·m·s/rad · (τ_max/τ_ref)(Ω_ref/Ω_max) | the drag at the speed limit, c_v Ω_max, a fixed share (0.65 %) of τ_max |
//! | torque noise | 1e-8 N·m/√Hz · τ_max/τ_ref | current-loop noise, a fixed share of the full-scale current |
//! | static imbalance U_s | 5e-7 kg·m · (J_w/J_ref)^(3/5) (Ω_ref/Ω_max) | ISO 1940-1 balance grade G2.5: U_s = m_rotor · 2.5 mm/s ÷ Ω_max, with the rotor mass of a geometrically similar rotor, m ∝ J_w^(3/5) (J ∝ m r², m ∝ r³) |
//! | dynamic imbalance U_d | 5e-9 kg·m² · (J_w/J_ref)^(4/5) (Ω_ref/Ω_max) | U_s times the rotor's half-height, ∝ r ∝ J_w^(1/5) |
//!
//! These are the defaults when a scenario leaves a key out; a key the
//! scenario writes is used as written. Values built in code
//! (`WheelSetConfig { .., ..Default::default() }`) keep the reference
//! values: only reading a scenario scales.
//!
//! ```
//! use finepoint_plant::wheels::{scaled_defaults, WheelSetConfig};
//! let rw400 = WheelSetConfig::default();
//! let same = scaled_defaults(rw400.inertia_kg_m2, rw400.torque_limit_nm, rw400.speed_limit_rpm);
//! assert_eq!(same.torque_lsb_nm, rw400.torque_lsb_nm);
//! assert_eq!(same.static_imbalance_kg_m, rw400.static_imbalance_kg_m);
//! // An eighth of the torque limit: an eighth of the LSB and of the Coulomb friction.
//! let small = scaled_defaults(rw400.inertia_kg_m2, 1e-3, rw400.speed_limit_rpm);
//! assert!((small.torque_lsb_nm - 2e-3 / 65_536.0).abs() < 1e-20);
//! assert!((small.coulomb_nm - 2.5e-6).abs() < 1e-18);
//! ```

use super::config::RPM_TO_RAD_S;

/// The reference wheel's rotor inertia, kg·m² (RW400: 0.050 N·m·s at 5000 rpm).
pub const REFERENCE_INERTIA_KG_M2: f64 = 0.050 / (REFERENCE_SPEED_LIMIT_RPM * RPM_TO_RAD_S);
/// The reference wheel's torque limit, N·m (RW400 datasheet: ±8 mN·m).
pub const REFERENCE_TORQUE_LIMIT_NM: f64 = 8e-3;
/// The reference wheel's speed limit, rpm (RW400 datasheet).
pub const REFERENCE_SPEED_LIMIT_RPM: f64 = 5000.0;

/// The reference wheel's Coulomb friction, N·m.
const REFERENCE_COULOMB_NM: f64 = 2e-5;
/// The reference wheel's viscous friction, N·m·s/rad.
const REFERENCE_VISCOUS_NM_S_RAD: f64 = 1e-7;
/// The reference wheel's torque-noise density, N·m/√Hz.
const REFERENCE_TORQUE_NOISE_NM_RT_HZ: f64 = 1e-8;
/// The reference wheel's static imbalance, kg·m.
const REFERENCE_STATIC_IMBALANCE_KG_M: f64 = 5e-7;
/// The reference wheel's dynamic imbalance, kg·m².
const REFERENCE_DYNAMIC_IMBALANCE_KG_M2: f64 = 5e-9;

/// The size-dependent wheel values of one wheel, by the module's laws.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScaledWheelDefaults {
    /// Viscous friction c_v, N·m·s/rad.
    pub viscous_nm_s_rad: f64,
    /// Coulomb friction τ_c, N·m.
    pub coulomb_nm: f64,
    /// Torque-command quantum, N·m.
    pub torque_lsb_nm: f64,
    /// White motor-torque noise density, N·m/√Hz.
    pub torque_noise_nm_rt_hz: f64,
    /// Static imbalance U_s, kg·m.
    pub static_imbalance_kg_m: f64,
    /// Dynamic imbalance U_d, kg·m².
    pub dynamic_imbalance_kg_m2: f64,
}

/// The size-dependent defaults of a wheel with rotor inertia
/// `inertia_kg_m2`, torque limit `torque_limit_nm` and speed limit
/// `speed_limit_rpm` (the module's table). Non-positive sizes give
/// non-finite or zero values, which validation then refuses by name.
pub fn scaled_defaults(inertia_kg_m2: f64, torque_limit_nm: f64, speed_limit_rpm: f64) -> ScaledWheelDefaults {
    let torque = torque_limit_nm / REFERENCE_TORQUE_LIMIT_NM;
    let slower = REFERENCE_SPEED_LIMIT_RPM / speed_limit_rpm;
    let inertia = inertia_kg_m2 / REFERENCE_INERTIA_KG_M2;
    ScaledWheelDefaults {
        viscous_nm_s_rad: REFERENCE_VISCOUS_NM_S_RAD * torque * slower,
        coulomb_nm: REFERENCE_COULOMB_NM * torque,
        torque_lsb_nm: 2.0 * torque_limit_nm / 65_536.0,
        torque_noise_nm_rt_hz: REFERENCE_TORQUE_NOISE_NM_RT_HZ * torque,
        static_imbalance_kg_m: REFERENCE_STATIC_IMBALANCE_KG_M * inertia.powf(0.6) * slower,
        dynamic_imbalance_kg_m2: REFERENCE_DYNAMIC_IMBALANCE_KG_M2 * inertia.powf(0.8) * slower,
    }
}
