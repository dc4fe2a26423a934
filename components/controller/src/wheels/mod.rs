//! The flight side of reaction wheels: the body torque the control law
//! wants becomes wheel motor torques and a magnetorquer dipole, from the
//! *flight model's* wheel set (the nominal `[actuator.wheels]`: spin axes,
//! rotor inertia, torque limit), never the plant's.
//!
//! Per tick ([`WheelCommander::command`]):
//! 1. the desaturation law ([`momentum`]) turns the measured wheel momentum
//!    h_w and the magnetometer's field B̃ into a dipole m, whose expected
//!    torque is τ_mag = m × B̃ = −k h_w⊥;
//! 2. the wheels carry the rest plus the gyroscopic compensation,
//!    τ_w = τ_body − τ_mag + ω̂ × h_w, through the pseudo-inverse allocation
//!    plus, for 4 wheels, a null-space term that holds the speeds at a bias
//!    away from zero ([`allocation`]), so that −Σ τ_j a_j + m × B̃ − ω × h_w
//!    = τ_body up to (ω̂ − ω) × h_w (`τ_body` is the `Command`'s
//!    `torque_b_nm`, which the estimator learns the torque from);
//! 3. each wheel's command adds the flight model's bearing friction at its
//!    measured speed (the motor overcomes it: the rotor and the body then
//!    feel the allocated torque) and is rounded to the drive's LSB; the
//!    net torque these commands give ([`WheelCommand::achieved_b_nm`]) is
//!    what the `Command` reports, so a scaled or rounded command is what
//!    the estimator propagates with;
//! 4. the controller plans within a per-axis box the allocation can always
//!    reach ([`torque_box`]).
//!
//! **Gyroscopic coupling.** The stored momentum h_w turns the body into a
//! gyro: J ω̇ = τ − ω × (J ω + h_w), a coupling of the axes at the
//! nutation frequency |h_w|/J. The controller's and the estimator's model
//! (the rigid body without wheels) leave it out, so the wheels cancel it:
//! ω̂ × h_w is added to the body torque they produce (the estimate's rate,
//! the tachometers' momentum). What is left, (ω̂ − ω) × h_w, is the rate
//! knowledge error times h_w (≈ 1e-8 rad/s · 0.03 N·m·s = 3e-10 N·m in fine
//! pointing, under the disturbance the estimator learns). Measured without
//! it (configs/reaction-wheels.toml with three orthogonal wheels at
//! 1000 / −1000 / 1500 rpm, |h_w| = 0.02 N·m·s, nutation period ≈ 25 s):
//! the loop did not point (283″ RMS, NEES 5e7) even with friction, noise,
//! imbalance and quantization off, and with the wheels at rest it pointed
//! as the ideal torquer does (0.3156″ against 0.3159″).
//!
//! **Friction.** Uncompensated, the bearing friction of a wheel at speed
//! (3e-5 N·m at 1000 rpm for the RW400 class: 100× the environmental
//! disturbance) reached the body as an unknown torque step far beyond what
//! the estimator's torque model follows (1262″ RMS). The flight model's
//! friction law is the plant's ([`WheelSetConfig::friction_nm`]) with the
//! nominal `[actuator.wheels]` values.

pub mod allocation;
pub mod momentum;
pub mod torque_box;

pub use allocation::{WheelAllocator, WheelTorques};
pub use momentum::{wheel_momentum_b_nms, Desaturation, DipoleCommand};

use crate::ControllerConfig;
use finepoint_plant::magnetic::MagnetorquerConfig;
use finepoint_plant::validate::ConfigError;
use finepoint_plant::wheels::{WheelSetConfig, WheelVector};
use nalgebra::Vector3;

/// One tick's actuator commands with wheels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelCommand {
    /// The net body torque these commands give by the flight model —
    /// −Σ a_j (τ_j + τ_f,j) + m × B̃ − ω̂ × h_w: the wanted torque, unless
    /// the allocation scaled it or the LSB rounded it — what the `Command`
    /// reports as `torque_b_nm`, so the estimator learns from what acts.
    pub achieved_b_nm: Vector3<f64>,
    /// Wheel motor torques, N·m (the body feels −τ_j a_j).
    pub wheel_torque_nm: WheelVector,
    /// Magnetorquer dipole, body frame, A·m².
    pub dipole_b_am2: Vector3<f64>,
    /// The dipole's expected torque m × B̃, body frame, N·m.
    pub magnetic_torque_b_nm: Vector3<f64>,
    /// Saturation scale of the wheel torques (1 = none).
    pub wheel_scale: f64,
    /// Clipping scale of the dipole (1 = none).
    pub dipole_scale: f64,
}

/// Allocation, null-space law and desaturation for one flight-model wheel set.
#[derive(Debug, Clone, PartialEq)]
pub struct WheelCommander {
    allocator: WheelAllocator,
    desaturation: Option<Desaturation>,
    axes_b: [Vector3<f64>; 4],
    torque_box_nm: f64,
    /// The flight model's wheel set (its bearing friction law).
    set: WheelSetConfig,
}

impl WheelCommander {
    /// Build from the flight model's wheel set, its magnetorquers (None:
    /// no momentum dumping) and the `[controller]` wheel keys. Errors name
    /// the key whose value this set cannot use.
    pub fn new(
        set: &WheelSetConfig,
        magnetorquer: Option<&MagnetorquerConfig>,
        cfg: &ControllerConfig,
    ) -> Result<Self, ConfigError> {
        set.validate().map_err(|e| e.under("actuator.wheels"))?;
        let allocator = WheelAllocator::new(
            set,
            cfg.wheel_bias_speed_rpm,
            cfg.wheel_null_gain_per_s,
            cfg.wheel_null_torque_fraction * set.torque_limit_nm,
        )?;
        if let Some(m) = magnetorquer {
            m.build().map_err(|e| e.under("actuator.magnetorquer"))?;
        }
        let desaturation = magnetorquer.map(|m| Desaturation::new(cfg.desaturation_gain_per_s, m.dipole_limit_am2));
        let tau_m = magnetorquer.map_or(0.0, |m| torque_box::magnetic_torque_bound_nm(&m.dipole_limit_am2));
        let friction_max_nm = -set.friction_nm(set.speed_limit_rpm * finepoint_plant::wheels::RPM_TO_RAD_S);
        let torque_box_nm = torque_box::torque_box_nm(&allocator, tau_m, friction_max_nm);
        if torque_box_nm <= 0.0 {
            // Name what eats the limit: the magnetorquers' torque margin on
            // its own, else the null-space share.
            let without_mtq = torque_box::torque_box_nm(&allocator, 0.0, friction_max_nm);
            return Err(match magnetorquer {
                Some(m) if without_mtq > 0.0 => ConfigError::new(
                    "actuator.magnetorquer.dipole_limit_am2",
                    format!("{:?}", m.dipole_limit_am2),
                    format!(
                        "dipoles whose largest torque |m|·70 µT ({tau_m:.3e} N·m) leaves the wheels torque for the controller (below {without_mtq:.3e} N·m)"
                    ),
                ),
                _ => ConfigError::new(
                    "controller.wheel_null_torque_fraction",
                    cfg.wheel_null_torque_fraction,
                    "a share that leaves the wheels torque for the controller (the box (limit − null-space cap − friction)/r − magnetic margin must be > 0)",
                ),
            });
        }
        let mut axes_b = [Vector3::zeros(); 4];
        for (j, a) in axes_b.iter_mut().enumerate().take(allocator.count()) {
            *a = allocator.axis_b(j);
        }
        Ok(Self { allocator, desaturation, axes_b, torque_box_nm, set: set.clone() })
    }

    /// The allocation.
    pub fn allocator(&self) -> &WheelAllocator {
        &self.allocator
    }

    /// The desaturation law (None without magnetorquers).
    pub fn desaturation(&self) -> Option<&Desaturation> {
        self.desaturation.as_ref()
    }

    /// The per-axis torque box the controller may plan with, N·m ([`torque_box`]).
    pub fn torque_box_nm(&self) -> f64 {
        self.torque_box_nm
    }

    /// The wheels' net momentum from measured speeds, body frame, N·m·s.
    pub fn wheel_momentum_b_nms(&self, speed_rad_s: &WheelVector) -> Vector3<f64> {
        let n = self.allocator.count();
        wheel_momentum_b_nms(self.allocator.inertia_kg_m2(), &self.axes_b[..n], &speed_rad_s[..n])
    }

    /// Wheel torques and dipole for the wanted body torque `torque_b_nm`,
    /// measured speeds, magnetometer field and estimated body rate
    /// `omega_b_rad_s` (for the gyroscopic compensation; allocation-free).
    pub fn command(
        &self,
        torque_b_nm: &Vector3<f64>,
        speed_rad_s: &WheelVector,
        field_b_t: &Vector3<f64>,
        field_valid: bool,
        omega_b_rad_s: &Vector3<f64>,
    ) -> WheelCommand {
        let h_w_b_nms = self.wheel_momentum_b_nms(speed_rad_s);
        let dipole = match &self.desaturation {
            Some(d) => d.dipole_b_am2(&h_w_b_nms, field_b_t, field_valid),
            None => DipoleCommand { dipole_b_am2: Vector3::zeros(), scale: 1.0 },
        };
        let magnetic =
            if dipole.dipole_b_am2 == Vector3::zeros() { Vector3::zeros() } else { dipole.dipole_b_am2.cross(field_b_t) };
        let gyroscopic = omega_b_rad_s.cross(&h_w_b_nms);
        let wheels = self.allocator.allocate(&(torque_b_nm - magnetic + gyroscopic), speed_rad_s);
        let mut wheel_torque_nm = wheels.torque_nm;
        let limit = self.set.torque_limit_nm;
        let mut achieved_b_nm = magnetic - gyroscopic;
        for (j, (t, w)) in wheel_torque_nm.iter_mut().zip(speed_rad_s).enumerate().take(self.allocator.count()) {
            // The motor also overcomes the bearing (the box leaves room for
            // it), in the drive's own resolution (the flight model's LSB).
            let friction = self.set.friction_nm(*w);
            *t = self.set.quantize_nm((*t - friction).clamp(-limit, limit));
            achieved_b_nm -= self.axes_b[j] * (*t + friction);
        }
        WheelCommand {
            achieved_b_nm,
            wheel_torque_nm,
            dipole_b_am2: dipole.dipole_b_am2,
            magnetic_torque_b_nm: magnetic,
            wheel_scale: wheels.scale,
            dipole_scale: dipole.scale,
        }
    }
}
