//! The flight side of reaction wheels: the body torque the control law
//! wants becomes wheel motor torques and a magnetorquer dipole, from the
//! *flight model's* wheel set (the nominal `[actuator.wheels]`: spin axes,
//! rotor inertia, torque limit), never the plant's.
//!
//! Per tick ([`WheelCommander::command`]):
//! 1. the desaturation law ([`momentum`]) turns the measured wheel momentum
//!    h_w and the magnetometer's field B̃ into a dipole m, whose expected
//!    torque is τ_mag = m × B̃ = −k h_w⊥;
//! 2. the wheels carry the rest, τ_w = τ_body − τ_mag, through the
//!    pseudo-inverse allocation plus, for 4 wheels, a null-space term that
//!    holds the speeds at a bias away from zero ([`allocation`]), so that
//!    −Σ τ_j a_j + m × B̃ = τ_body (the `Command`'s `torque_b_nm`, which the
//!    estimator learns the torque from);
//! 3. the controller plans within a per-axis box the allocation can always
//!    reach ([`torque_box`]).
//!
//! **Gyroscopic coupling.** The controller's model (the linearised rigid
//! body, and the MPC built on it) leaves out the wheels' ω × h_w. Only the
//! net momentum enters it (the null-space bias has A n = 0, so it stores
//! none). Numbers for paper-demo pointing with the LQR law: the true body
//! rate, differenced at the 1 s tick after settling, is 0.25″/s rms
//! (1.2e-6 rad/s; 0.93″/s at most) over two orbits, and the net momentum
//! the default desaturation gain holds is ≈ 1e-4 N·m·s (7.5e-4 N·m·s after
//! two orbits with no dumping at all): |ω × h_w| ≲ 1.2e-6 · 7.5e-4 =
//! 9e-10 N·m, 0.6 % of the median disturbance torque (1.4e-7 N·m) and
//! 0.03 % of the largest command (3.5e-6 N·m); even at half the wheels'
//! capacity (0.025 N·m·s) it is 3e-8 N·m, slowly varying, and what the
//! estimator's disturbance state already absorbs. It is therefore not fed
//! forward (which would add the rate estimate's noise times h_w to the
//! command instead).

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
        let torque_box_nm = torque_box::torque_box_nm(&allocator, tau_m);
        if torque_box_nm <= 0.0 {
            return Err(ConfigError::new(
                "controller.wheel_null_torque_fraction",
                cfg.wheel_null_torque_fraction,
                "a share that leaves the wheels torque for the controller (the box (limit − null-space cap)/r − magnetic margin must be > 0)",
            ));
        }
        let mut axes_b = [Vector3::zeros(); 4];
        for (j, a) in axes_b.iter_mut().enumerate().take(allocator.count()) {
            *a = allocator.axis_b(j);
        }
        Ok(Self { allocator, desaturation, axes_b, torque_box_nm })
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
    /// measured speeds and magnetometer field (allocation-free).
    pub fn command(
        &self,
        torque_b_nm: &Vector3<f64>,
        speed_rad_s: &WheelVector,
        field_b_t: &Vector3<f64>,
        field_valid: bool,
    ) -> WheelCommand {
        let dipole = match &self.desaturation {
            Some(d) => d.dipole_b_am2(&self.wheel_momentum_b_nms(speed_rad_s), field_b_t, field_valid),
            None => DipoleCommand { dipole_b_am2: Vector3::zeros(), scale: 1.0 },
        };
        let magnetic =
            if dipole.dipole_b_am2 == Vector3::zeros() { Vector3::zeros() } else { dipole.dipole_b_am2.cross(field_b_t) };
        let wheels = self.allocator.allocate(&(torque_b_nm - magnetic), speed_rad_s);
        WheelCommand {
            wheel_torque_nm: wheels.torque_nm,
            dipole_b_am2: dipole.dipole_b_am2,
            magnetic_torque_b_nm: magnetic,
            wheel_scale: wheels.scale,
            dipole_scale: dipole.scale,
        }
    }
}
