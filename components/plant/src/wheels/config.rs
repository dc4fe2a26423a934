//! Typed reaction-wheel configuration (TOML `[actuator.wheels]`), with
//! defaults from one real 6U wheel class.
//!
//! **Wheel class: AAC Clyde Space RW400, 50 mN·m·s variant** ("designed for
//! 6 – 12U CubeSat platforms"; datasheet "RW400", release 15 November 2021,
//! <https://www.aac-clyde.space/wp-content/uploads/2021/11/RW400.pdf>).
//!
//! | value | default | source |
//! |---|---|---|
//! | momentum capacity | 0.050 N·m·s | datasheet (±50 mN·m·s variant) |
//! | torque limit | 8 mN·m | datasheet table (±8 mN·m; "> 12 mN·m braking" is not used) |
//! | speed limit | 5000 rpm | datasheet (assumed to hold for the 50 mN·m·s variant) |
//! | mass | 0.375 kg | datasheet (not used by the dynamics) |
//! | rotor inertia J_w | 9.549e-5 kg·m² | derived: 0.050 N·m·s / (5000 rpm = 523.6 rad/s) |
//! | viscous friction c_v | 1e-7 N·m·s/rad | assumption (5.2e-5 N·m drag at the speed limit) |
//! | Coulomb friction τ_c | 2e-5 N·m | assumption (a few % of the torque limit) |
//! | Coulomb smoothing Ω_s | 1 rad/s | assumption (τ_c·tanh(Ω/Ω_s), ≈ 10 rpm) |
//! | torque LSB | 2.441e-7 N·m | assumption: a 16-bit command over ±8 mN·m |
//! | torque noise | 1e-8 N·m/√Hz | assumption (current-loop noise); 1e-6 was the first default: a body-rate random walk of 1.2e-5 (rad/s)/√s, 2.7″ RMS on the pyramid loop with the noise in the estimator's model (0.49″ at 1e-8, 0.36″ at 0) |
//! | static imbalance U_s | 5e-7 kg·m (0.5 g·mm) | assumption: ISO 1940-1 grade G2.5 for a ≈0.1 kg rotor at 5000 rpm (e = 2.5 mm/s ÷ 523.6 rad/s = 4.8 µm) |
//! | dynamic imbalance U_d | 5e-9 kg·m² (5 g·mm²) | assumption: U_s times a ≈1 cm rotor half-height |
//!
//! The friction, resolution, noise and imbalance rows are this wheel's: a
//! scenario that describes another wheel (its inertia and limits) and leaves
//! them out gets them scaled to its size ([`super::scaling`]).
//!
//! With these values the spin-down from the speed limit takes
//! (J_w/c_v)·ln(1 + c_v Ω_max/τ_c) ≈ 1230 s, and the static imbalance at
//! 5000 rpm is a 0.13 N force.

use super::scaling::{scaled_defaults, REFERENCE_INERTIA_KG_M2, REFERENCE_SPEED_LIMIT_RPM, REFERENCE_TORQUE_LIMIT_NM};
use crate::validate::{in_range, non_negative, positive, ConfigError};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use std::f64::consts::{PI, TAU};

/// Revolutions per minute to rad/s.
pub const RPM_TO_RAD_S: f64 = TAU / 60.0;

/// Most wheels a set can have (a 4-wheel pyramid).
pub const MAX_WHEELS: usize = 4;

/// How the wheels' spin axes sit in the body frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WheelLayout {
    /// Three wheels on body +x, +y, +z.
    Orthogonal,
    /// Four wheels in a pyramid about body +z: spin axis j is
    /// (sin β cos φ_j, sin β sin φ_j, cos β), φ_j = 45° + 90° j, β the cant
    /// angle from +z (`cant_deg`).
    Pyramid,
}

/// What a scenario may say about the reaction wheels. Every field has the
/// RW400 default of the module table; read from a scenario, the friction,
/// resolution, noise and imbalance a scenario leaves out are scaled to the
/// wheel's size instead ([`super::scaling`], read through `WheelSetFile`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(from = "WheelSetFile")]
pub struct WheelSetConfig {
    /// `"orthogonal"` (3 wheels) or `"pyramid"` (4 wheels); default orthogonal.
    pub layout: WheelLayout,
    /// Pyramid only: angle between each spin axis and body +z, degrees, in
    /// (0, 90); default 54.7356 (arccos 1/√3, equal capacity on every axis).
    pub cant_deg: f64,
    /// Rotor inertia about its spin axis, kg·m².
    pub inertia_kg_m2: f64,
    /// Motor torque limit |τ_m| ≤ τ_max, N·m.
    pub torque_limit_nm: f64,
    /// Speed limit |Ω| ≤ Ω_max (relative to the body), rpm.
    pub speed_limit_rpm: f64,
    /// Viscous friction coefficient c_v, N·m·s/rad.
    pub viscous_nm_s_rad: f64,
    /// Coulomb friction τ_c, N·m.
    pub coulomb_nm: f64,
    /// Speed Ω_s of the Coulomb smoothing τ_c tanh(Ω/Ω_s), rad/s.
    pub coulomb_smoothing_rad_s: f64,
    /// Torque-command quantum (LSB), N·m; 0 = no quantization.
    pub torque_lsb_nm: f64,
    /// White motor-torque noise density, N·m/√Hz: the noise averaged over a
    /// time T has standard deviation density/√T. 0 = none.
    pub torque_noise_nm_rt_hz: f64,
    /// Static imbalance U_s (rotor mass × offset of its centre of mass), kg·m.
    pub static_imbalance_kg_m: f64,
    /// Dynamic imbalance U_d (product of inertia about the spin axis), kg·m².
    pub dynamic_imbalance_kg_m2: f64,
    /// Wheel centres relative to the spacecraft's centre of mass, body frame,
    /// m, one per wheel; absent = 5 cm along each spin axis from a point
    /// 8 cm behind the centre of mass (−x).
    pub positions_m: Option<Vec<[f64; 3]>>,
    /// Initial speeds relative to the body, rpm, one per wheel; absent = 0.
    pub initial_speed_rpm: Option<Vec<f64>>,
}

impl Default for WheelSetConfig {
    fn default() -> Self {
        Self {
            layout: WheelLayout::Orthogonal,
            cant_deg: (1.0 / 3f64.sqrt()).acos().to_degrees(),
            inertia_kg_m2: REFERENCE_INERTIA_KG_M2,
            torque_limit_nm: REFERENCE_TORQUE_LIMIT_NM,
            speed_limit_rpm: REFERENCE_SPEED_LIMIT_RPM,
            viscous_nm_s_rad: 1e-7,
            coulomb_nm: 2e-5,
            coulomb_smoothing_rad_s: 1.0,
            torque_lsb_nm: 2.0 * 8e-3 / 65_536.0,
            torque_noise_nm_rt_hz: 1e-8,
            static_imbalance_kg_m: 5e-7,
            dynamic_imbalance_kg_m2: 5e-9,
            positions_m: None,
            initial_speed_rpm: None,
        }
    }
}

/// `[actuator.wheels]` as a file writes it: the size-dependent values may
/// be absent and are then scaled to the wheel ([`super::scaling`]).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct WheelSetFile {
    layout: Option<WheelLayout>,
    cant_deg: Option<f64>,
    inertia_kg_m2: Option<f64>,
    torque_limit_nm: Option<f64>,
    speed_limit_rpm: Option<f64>,
    viscous_nm_s_rad: Option<f64>,
    coulomb_nm: Option<f64>,
    coulomb_smoothing_rad_s: Option<f64>,
    torque_lsb_nm: Option<f64>,
    torque_noise_nm_rt_hz: Option<f64>,
    static_imbalance_kg_m: Option<f64>,
    dynamic_imbalance_kg_m2: Option<f64>,
    positions_m: Option<Vec<[f64; 3]>>,
    initial_speed_rpm: Option<Vec<f64>>,
}

impl From<WheelSetFile> for WheelSetConfig {
    fn from(f: WheelSetFile) -> Self {
        let d = Self::default();
        let inertia_kg_m2 = f.inertia_kg_m2.unwrap_or(d.inertia_kg_m2);
        let torque_limit_nm = f.torque_limit_nm.unwrap_or(d.torque_limit_nm);
        let speed_limit_rpm = f.speed_limit_rpm.unwrap_or(d.speed_limit_rpm);
        let s = scaled_defaults(inertia_kg_m2, torque_limit_nm, speed_limit_rpm);
        Self {
            layout: f.layout.unwrap_or(d.layout),
            cant_deg: f.cant_deg.unwrap_or(d.cant_deg),
            inertia_kg_m2,
            torque_limit_nm,
            speed_limit_rpm,
            viscous_nm_s_rad: f.viscous_nm_s_rad.unwrap_or(s.viscous_nm_s_rad),
            coulomb_nm: f.coulomb_nm.unwrap_or(s.coulomb_nm),
            coulomb_smoothing_rad_s: f.coulomb_smoothing_rad_s.unwrap_or(d.coulomb_smoothing_rad_s),
            torque_lsb_nm: f.torque_lsb_nm.unwrap_or(s.torque_lsb_nm),
            torque_noise_nm_rt_hz: f.torque_noise_nm_rt_hz.unwrap_or(s.torque_noise_nm_rt_hz),
            static_imbalance_kg_m: f.static_imbalance_kg_m.unwrap_or(s.static_imbalance_kg_m),
            dynamic_imbalance_kg_m2: f.dynamic_imbalance_kg_m2.unwrap_or(s.dynamic_imbalance_kg_m2),
            positions_m: f.positions_m,
            initial_speed_rpm: f.initial_speed_rpm,
        }
    }
}

impl WheelSetConfig {
    /// An ideal wheel set of this layout: no friction, quantization, noise
    /// or imbalance (the limits stay).
    pub fn ideal(layout: WheelLayout) -> Self {
        Self {
            layout,
            viscous_nm_s_rad: 0.0,
            coulomb_nm: 0.0,
            torque_lsb_nm: 0.0,
            torque_noise_nm_rt_hz: 0.0,
            static_imbalance_kg_m: 0.0,
            dynamic_imbalance_kg_m2: 0.0,
            ..Self::default()
        }
    }

    /// Number of wheels the layout has.
    pub fn count(&self) -> usize {
        match self.layout {
            WheelLayout::Orthogonal => 3,
            WheelLayout::Pyramid => 4,
        }
    }

    /// Spin axes of the layout, body frame (unit vectors).
    pub fn spin_axes_b(&self) -> Vec<Vector3<f64>> {
        match self.layout {
            WheelLayout::Orthogonal => vec![Vector3::x(), Vector3::y(), Vector3::z()],
            WheelLayout::Pyramid => {
                let b = self.cant_deg.to_radians();
                (0..4)
                    .map(|j| {
                        let phi = PI / 4.0 + PI / 2.0 * j as f64;
                        Vector3::new(b.sin() * phi.cos(), b.sin() * phi.sin(), b.cos())
                    })
                    .collect()
            }
        }
    }

    /// Bearing friction on a rotor at relative speed Ω, N·m, for these
    /// parameters: −(c_v Ω + τ_c tanh(Ω/Ω_s)) ([`WheelSet::friction_nm`](crate::wheels::WheelSet::friction_nm)
    /// is this law; the flight side compensates it with the flight model's
    /// values).
    pub fn friction_nm(&self, speed_rad_s: f64) -> f64 {
        bearing_friction_nm(self.viscous_nm_s_rad, self.coulomb_nm, self.coulomb_smoothing_rad_s, speed_rad_s)
    }

    /// The motor torque a command of `command_nm` gets ([`WheelSet::quantize_command`](crate::wheels::WheelSet::quantize_command)
    /// per wheel): clamped to the torque limit, rounded to the LSB.
    pub fn quantize_nm(&self, command_nm: f64) -> f64 {
        quantize_torque_nm(self.torque_limit_nm, self.torque_lsb_nm, command_nm)
    }

    /// Check every value; errors name the key (relative to this table).
    pub fn validate(&self) -> Result<(), ConfigError> {
        if self.layout == WheelLayout::Pyramid {
            let c = self.cant_deg;
            if !(c.is_finite() && c > 0.0 && c < 90.0) {
                return Err(ConfigError::new("cant_deg", c, "a finite angle in (0, 90) degrees"));
            }
        }
        positive("inertia_kg_m2", self.inertia_kg_m2)?;
        positive("torque_limit_nm", self.torque_limit_nm)?;
        in_range("speed_limit_rpm", self.speed_limit_rpm, 1.0, 100_000.0)?;
        non_negative("viscous_nm_s_rad", self.viscous_nm_s_rad)?;
        non_negative("coulomb_nm", self.coulomb_nm)?;
        positive("coulomb_smoothing_rad_s", self.coulomb_smoothing_rad_s)?;
        in_range("torque_lsb_nm", self.torque_lsb_nm, 0.0, self.torque_limit_nm)?;
        non_negative("torque_noise_nm_rt_hz", self.torque_noise_nm_rt_hz)?;
        non_negative("static_imbalance_kg_m", self.static_imbalance_kg_m)?;
        non_negative("dynamic_imbalance_kg_m2", self.dynamic_imbalance_kg_m2)?;
        let n = self.count();
        if let Some(p) = &self.positions_m {
            if p.len() != n {
                return Err(ConfigError::new("positions_m", p.len(), format!("{n} positions, one per wheel of the layout")));
            }
            for (j, r) in p.iter().enumerate() {
                for (i, v) in r.iter().enumerate() {
                    in_range(&format!("positions_m[{j}][{i}]"), *v, -1.0, 1.0)?;
                }
            }
        }
        if let Some(w) = &self.initial_speed_rpm {
            if w.len() != n {
                return Err(ConfigError::new("initial_speed_rpm", w.len(), format!("{n} speeds, one per wheel of the layout")));
            }
            for (j, v) in w.iter().enumerate() {
                let lim = self.speed_limit_rpm;
                in_range(&format!("initial_speed_rpm[{j}]"), *v, -lim, lim)?;
            }
        }
        Ok(())
    }

    /// Initial wheel speeds, rad/s (zeros beyond the wheel count).
    pub fn initial_speeds_rad_s(&self) -> [f64; MAX_WHEELS] {
        let mut out = [0.0; MAX_WHEELS];
        if let Some(w) = &self.initial_speed_rpm {
            for (o, v) in out.iter_mut().zip(w) {
                *o = v * RPM_TO_RAD_S;
            }
        }
        out
    }
}

/// Bearing friction at relative speed Ω, N·m: −(c_v Ω + τ_c tanh(Ω/Ω_s)).
pub fn bearing_friction_nm(viscous_nm_s_rad: f64, coulomb_nm: f64, smoothing_rad_s: f64, speed_rad_s: f64) -> f64 {
    -(viscous_nm_s_rad * speed_rad_s + coulomb_nm * (speed_rad_s / smoothing_rad_s).tanh())
}

/// A torque command clamped to ±`limit_nm` and rounded to the nearest
/// multiple of `lsb_nm` (0 = no rounding), never beyond the largest
/// multiple inside the limit; a non-finite command asks for zero.
pub fn quantize_torque_nm(limit_nm: f64, lsb_nm: f64, command_nm: f64) -> f64 {
    let c = if command_nm.is_finite() { command_nm.clamp(-limit_nm, limit_nm) } else { 0.0 };
    if lsb_nm > 0.0 {
        let top = (limit_nm / lsb_nm).floor();
        (c / lsb_nm).round().clamp(-top, top) * lsb_nm
    } else {
        c
    }
}
