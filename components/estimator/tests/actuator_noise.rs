//! Guards how the actuators' white torque noise enters the filter: a body
//! torque noise of density S (N·m)²/Hz is an angular-acceleration noise of
//! density J⁻¹ S J⁻¹ (rad/s)²/s — a full 3×3 matrix, largest about the
//! smallest moment — so one period of propagation at rest with no
//! measurement adds exactly J⁻¹ S J⁻¹ dt to the rate covariance (F's rate
//! block is zero at rest, so nothing else depends on S there).
//!
//! The reference is the closed form of the standard pyramid: four wheels at
//! the cant arctan √2 have every spin-axis component ±1/√3, so
//! S = ρ² Σ a_j a_jᵀ = (4/3) ρ² I, and J⁻¹ S J⁻¹ = (4/3) ρ² J⁻². An isotropic
//! stand-in (the largest per-axis density over the smallest moment, as the
//! filter had before) gives (4/3) ρ² / J_min² on every axis: 4–7 times too
//! much across the boresight of the 6U, and this test fails.

use finepoint_estimator::{Measurements, Mekf, MekfConfig, SensorModel, TorqueInput};
use finepoint_plant::wheels::{WheelLayout, WheelSetConfig};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

const DT: f64 = 1.0;

/// A full (non-diagonal) flight inertia, so that J⁻² is not diagonal.
fn inertia() -> Matrix3<f64> {
    Matrix3::new(0.0417, 0.002, -0.001, 0.002, 0.0833, 0.0015, -0.001, 0.0015, 0.1083)
}

/// The rate block of P after initialising at rest and one period with no
/// measurement, for actuator torque noise density `s`.
fn rate_covariance_after_one_period(s: Matrix3<f64>) -> Matrix3<f64> {
    let model = SensorModel { actuator_torque_noise_b: s, ..SensorModel::paper_default(inertia(), Vector3::x()) };
    let mut f = Mekf::new(model, MekfConfig::default(), DT).unwrap();
    let still = |gyro: Option<Vector3<f64>>, st: Option<UnitQuaternion<f64>>| Measurements {
        gyro_rad_s: gyro,
        star_tracker_q_bn: st,
        telescope_los_rad: None,
        commanded_torque: TorqueInput::held(Vector3::zeros()),
    };
    f.step(&still(Some(Vector3::zeros()), Some(UnitQuaternion::identity()))).unwrap();
    f.step(&still(None, None)).unwrap();
    f.covariance().fixed_view::<3, 3>(3, 3).into_owned()
}

#[test]
fn wheel_torque_noise_adds_j_inverse_s_j_inverse_to_the_rate_covariance() {
    let rho_nm_rt_hz: f64 = 1e-8;
    // The default pyramid: cant arctan √2 from body +z.
    let pyramid = WheelSetConfig { layout: WheelLayout::Pyramid, ..WheelSetConfig::default() };
    assert!((pyramid.cant_deg.to_radians() - 2f64.sqrt().atan()).abs() < 1e-12, "the closed form needs cant arctan √2");
    let axes = pyramid.spin_axes_b();
    let s: Matrix3<f64> = axes.iter().map(|a| a * a.transpose() * rho_nm_rt_hz.powi(2)).sum();
    let added = rate_covariance_after_one_period(s) - rate_covariance_after_one_period(Matrix3::zeros());
    let j_inv = inertia().try_inverse().unwrap();
    let want = j_inv * j_inv * (4.0 / 3.0 * rho_nm_rt_hz.powi(2) * DT);
    let rel = (added - want).norm() / want.norm();
    assert!(rel < 1e-6, "added rate covariance {added:.4e}\nclosed form {want:.4e}\nrelative error {rel:.2e}");
    // Anisotropic: about the smallest moment (x) ≈ 4× the variance across y.
    assert!(added[(0, 0)] > 3.5 * added[(1, 1)], "{added:.4e}");
}
