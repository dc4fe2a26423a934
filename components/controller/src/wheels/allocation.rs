//! Wheel allocation: body torque → wheel motor torques, from the flight
//! model's wheel geometry.
//!
//! **Sign convention** (the wire contract's, `Command.wheel_torque_nm`): a
//! positive motor torque τ_j accelerates wheel j about its spin axis a_j, so
//! the body feels −τ_j a_j. With A = [a_1 … a_n] (3 × n) the wheels put
//! −A τ on the body.
//!
//! **Range part.** τ_r = −A⁺ τ_body with A⁺ = Aᵀ (A Aᵀ)⁻¹, the Moore–Penrose
//! pseudo-inverse of a full-row-rank A (the minimum-norm solution of
//! −A τ = τ_body), so −A τ_r = τ_body exactly (to round-off).
//!
//! **Null-space part (4 wheels).** With n the unit null vector of A
//! (A n = 0; closed form n_j = (−1)^j det A_(j), A_(j) being A without
//! column j, normalised, sign chosen so n_1 > 0) and the bias speeds
//! Ω_bias,j = sign(n_j)·Ω_b, the law is
//!
//! τ_ns = −k_ns J_w (nᵀ(Ω − Ω_bias)) n,  then |τ_ns,j| capped at τ_ns,max
//! (the scalar k_ns J_w nᵀ(Ω − Ω_bias) is clamped to ±τ_ns,max / max_j |n_j|,
//! so the cap keeps the direction n).
//!
//! It never changes the body torque: −A τ_ns = k_ns J_w s (A n) = 0. It
//! moves only the null-space coordinate of the speeds: J_w Ω̇ = τ (the
//! body's reaction on the relative speeds, a_j·ω̇, comes from the body
//! torque alone and is the same with or without τ_ns) and nᵀA⁺ = 0 (A⁺'s
//! columns lie in the row space of A, orthogonal to n), so
//! d/dt nᵀΩ = nᵀτ_ns/J_w = −k_ns nᵀ(Ω − Ω_bias): the coordinate relaxes to
//! the bias's with rate k_ns while the wheels' net momentum (A Ω J_w)
//! follows the body torque only. For the standard pyramid
//! n = ½(1, −1, 1, −1) at any cant angle, so at zero net momentum the
//! wheels spin at ±Ω_b (alternating), far from zero; a wheel then crosses
//! zero only once its share of the net momentum, J_w (A⁺h/J_w)_j, exceeds
//! J_w Ω_b. Bearing friction at the bias speeds points along n as well
//! (equal speeds, alternating signs), so it cancels on the body; the
//! proportional law holds the bias against it with a droop of
//! τ_f/(k_ns J_w) per wheel (RW400 at 1000 rpm: τ_f = 3.0e-5 N·m, so
//! 3.2 rad/s = 3 % of the bias at the default k_ns = 0.1/s).
//!
//! **Saturation.** If any |τ_j| of τ_r + τ_ns exceeds the torque limit, the
//! whole vector is scaled by limit / max_j |τ_j| (direction kept: the body
//! torque is then the wanted one shrunk by the same factor, and the
//! null-space part shrinks with it) and [`WheelTorques::scale`] says by how
//! much. Inside the controller's torque box ([`super::torque_box`]) this
//! never happens.
//!
//! ```
//! use finepoint_controller::wheels::WheelAllocator;
//! use finepoint_plant::wheels::{WheelLayout, WheelSetConfig};
//! use nalgebra::Vector3;
//! // Three orthogonal wheels: A = I, so τ = −τ_body.
//! let set = WheelSetConfig::ideal(WheelLayout::Orthogonal);
//! let alloc = WheelAllocator::new(&set, 1000.0, 0.1, 0.0).unwrap();
//! let t = alloc.allocate(&Vector3::new(1e-4, -2e-4, 3e-4), &[0.0; 4]);
//! assert_eq!(t.torque_nm, [-1e-4, 2e-4, -3e-4, 0.0]);
//! assert_eq!(t.scale, 1.0);
//! // The pyramid's null vector is ½(1, −1, 1, −1) at any cant angle.
//! let p = WheelAllocator::new(&WheelSetConfig::ideal(WheelLayout::Pyramid), 1000.0, 0.1, 4e-4).unwrap();
//! let n = p.null_vector().unwrap();
//! for (nj, e) in n.iter().zip([0.5, -0.5, 0.5, -0.5]) {
//!     assert!((nj - e).abs() < 1e-15);
//! }
//! ```

use finepoint_plant::validate::ConfigError;
use finepoint_plant::wheels::{WheelSetConfig, WheelVector, MAX_WHEELS, RPM_TO_RAD_S};
use nalgebra::{Matrix3, Matrix3x4, Matrix4x3, Vector3, Vector4};

/// Wheel motor torques for one tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelTorques {
    /// Motor torque per wheel, N·m (0 beyond the set's wheel count).
    pub torque_nm: WheelVector,
    /// Factor the whole vector was scaled by to meet the torque limit
    /// (1 = no saturation, < 1 = scaled).
    pub scale: f64,
}

/// The allocation of one wheel set (fixed-size, allocation-free per call).
#[derive(Debug, Clone, PartialEq)]
pub struct WheelAllocator {
    count: usize,
    /// A, 3 × 4 (columns beyond `count` zero).
    axes_b: Matrix3x4<f64>,
    /// A⁺, 4 × 3 (rows beyond `count` zero).
    pinv: Matrix4x3<f64>,
    /// Unit null vector of A (4 wheels) or zero (3 wheels).
    null: Vector4<f64>,
    bias_rad_s: Vector4<f64>,
    null_gain_per_s: f64,
    null_torque_max_nm: f64,
    inertia_kg_m2: f64,
    torque_limit_nm: f64,
}

/// Determinant of the 3 × 3 matrix of A's columns other than `skip`.
fn minor(a: &Matrix3x4<f64>, skip: usize) -> f64 {
    let cols: Vec<Vector3<f64>> = (0..4).filter(|&j| j != skip).map(|j| a.column(j).into_owned()).collect();
    Matrix3::from_columns(&cols).determinant()
}

impl WheelAllocator {
    /// The allocation for `set`'s geometry (spin axes from
    /// [`WheelSetConfig::spin_axes_b`]), with the null-space law's bias
    /// speed (rpm), gain (1/s) and per-wheel torque cap (N·m). Errors name
    /// the `[controller]` key that is out of range for this set, or the
    /// geometry when its axes do not span 3-D.
    pub fn new(
        set: &WheelSetConfig,
        bias_speed_rpm: f64,
        null_gain_per_s: f64,
        null_torque_max_nm: f64,
    ) -> Result<Self, ConfigError> {
        let axes = set.spin_axes_b();
        let count = axes.len();
        debug_assert!(count <= MAX_WHEELS);
        let mut a = Matrix3x4::zeros();
        for (j, ax) in axes.iter().enumerate() {
            a.set_column(j, ax);
        }
        let gram = a * a.transpose();
        let gram_inv = gram
            .try_inverse()
            .filter(|_| gram.determinant() > 1e-9)
            .ok_or_else(|| ConfigError::new("actuator.wheels.layout", format!("{:?}", set.layout), "spin axes that span 3-D"))?;
        let pinv = a.transpose() * gram_inv;
        let mut null = Vector4::zeros();
        if count == 4 {
            for j in 0..4 {
                null[j] = if j % 2 == 0 { minor(&a, j) } else { -minor(&a, j) };
            }
            null /= null.norm();
            if null[0] < 0.0 {
                null = -null;
            }
        }
        let om_max = set.speed_limit_rpm;
        if count == 4 && !(0.0..om_max).contains(&bias_speed_rpm) {
            return Err(ConfigError::new(
                "controller.wheel_bias_speed_rpm",
                bias_speed_rpm,
                format!("a speed in [0, {om_max}) rpm, below actuator.wheels.speed_limit_rpm"),
            ));
        }
        if !(0.0..=set.torque_limit_nm * 0.5).contains(&null_torque_max_nm) {
            return Err(ConfigError::new(
                "controller.wheel_null_torque_fraction",
                null_torque_max_nm / set.torque_limit_nm,
                "a fraction in [0, 0.5] of the wheel torque limit",
            ));
        }
        let bias_rad_s = null.map(|n| if n == 0.0 { 0.0 } else { n.signum() * bias_speed_rpm * RPM_TO_RAD_S });
        Ok(Self {
            count,
            axes_b: a,
            pinv,
            null,
            bias_rad_s,
            null_gain_per_s,
            null_torque_max_nm: if count == 4 { null_torque_max_nm } else { 0.0 },
            inertia_kg_m2: set.inertia_kg_m2,
            torque_limit_nm: set.torque_limit_nm,
        })
    }

    /// Number of wheels.
    pub fn count(&self) -> usize {
        self.count
    }

    /// Spin axis of wheel `j`, body frame.
    pub fn axis_b(&self, j: usize) -> Vector3<f64> {
        self.axes_b.column(j).into_owned()
    }

    /// A⁺ (rows beyond the wheel count zero).
    pub fn pseudo_inverse(&self) -> &Matrix4x3<f64> {
        &self.pinv
    }

    /// The unit null vector of A (4 wheels only).
    pub fn null_vector(&self) -> Option<[f64; 4]> {
        (self.count == 4).then(|| self.null.into())
    }

    /// The bias speeds the null-space law drives towards, rad/s.
    pub fn bias_speeds_rad_s(&self) -> [f64; 4] {
        self.bias_rad_s.into()
    }

    /// The cap of the null-space torque per wheel, N·m (0 for 3 wheels).
    pub fn null_torque_max_nm(&self) -> f64 {
        self.null_torque_max_nm
    }

    /// Motor torque limit of one wheel, N·m.
    pub fn torque_limit_nm(&self) -> f64 {
        self.torque_limit_nm
    }

    /// Rotor inertia J_w of the flight model, kg·m².
    pub fn inertia_kg_m2(&self) -> f64 {
        self.inertia_kg_m2
    }

    /// The body torque these motor torques put on the body, −A τ, N·m.
    pub fn body_torque_b_nm(&self, torque_nm: &WheelVector) -> Vector3<f64> {
        -(self.axes_b * Vector4::from(*torque_nm))
    }

    /// The null-space torque for measured speeds `speed_rad_s` (zero for
    /// 3 wheels), capped as the module says.
    pub fn null_space_torque_nm(&self, speed_rad_s: &WheelVector) -> Vector4<f64> {
        if self.count != 4 {
            return Vector4::zeros();
        }
        let s = self.null.dot(&(Vector4::from(*speed_rad_s) - self.bias_rad_s));
        let cap = self.null_torque_max_nm / self.null.amax();
        let mag = (self.null_gain_per_s * self.inertia_kg_m2 * s).clamp(-cap, cap);
        -self.null * mag
    }

    /// Motor torques that put `torque_b_nm` on the body, plus the
    /// null-space term for the measured speeds, scaled (direction kept)
    /// when a wheel would exceed its torque limit.
    pub fn allocate(&self, torque_b_nm: &Vector3<f64>, speed_rad_s: &WheelVector) -> WheelTorques {
        let tau = -(self.pinv * torque_b_nm) + self.null_space_torque_nm(speed_rad_s);
        let peak = tau.amax();
        let scale = if peak > self.torque_limit_nm { self.torque_limit_nm / peak } else { 1.0 };
        WheelTorques { torque_nm: (tau * scale).into(), scale }
    }
}
