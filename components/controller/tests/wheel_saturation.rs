//! Saturation: a body torque beyond what the wheels can give is scaled as a
//! whole — the motor-torque vector keeps its direction, the largest wheel
//! sits exactly at its limit, the body torque is the wanted one shrunk by
//! the reported factor.

use finepoint_controller::wheels::WheelAllocator;
use finepoint_plant::wheels::{WheelLayout, WheelSetConfig};
use nalgebra::{Vector3, Vector4};

#[test]
fn saturation_scales_the_whole_vector_and_keeps_the_direction() {
    for layout in [WheelLayout::Orthogonal, WheelLayout::Pyramid] {
        let set = WheelSetConfig::ideal(layout);
        let axes = set.spin_axes_b();
        let lim = set.torque_limit_nm;
        // Unit gain-free reference: the pseudo-inverse direction at a small torque.
        let alloc = WheelAllocator::new(&set, 1000.0, 0.1, 0.0).unwrap();
        let dir = Vector3::new(0.3, -1.0, 0.6).normalize();
        let bias = alloc.bias_speeds_rad_s();
        let small = Vector4::from(alloc.allocate(&(dir * 1e-6), &bias).torque_nm);
        let big = alloc.allocate(&(dir * 0.05), &bias);
        let tau = Vector4::from(big.torque_nm);
        assert!(big.scale < 1.0, "{layout:?}: 50 mN·m must saturate");
        assert!((tau.amax() - lim).abs() < 1e-15, "{layout:?}: peak {} vs limit {lim}", tau.amax());
        // Same direction as the unsaturated allocation.
        let cos = tau.dot(&small) / (tau.norm() * small.norm());
        assert!((cos - 1.0).abs() < 1e-14, "{layout:?}: cos {cos}");
        // The body torque is the wanted one times the scale.
        let body: Vector3<f64> = -axes.iter().enumerate().map(|(j, a)| a * tau[j]).sum::<Vector3<f64>>();
        assert!((body - dir * 0.05 * big.scale).norm() < 1e-14 * body.norm(), "{layout:?}: {body}");
        // The scale is limit / peak of the unscaled vector (closed form: the
        // allocation is linear, so peak_unscaled = peak(1e-6) · 0.05/1e-6).
        let expected = lim / (small.amax() * 0.05 / 1e-6);
        assert!((big.scale - expected).abs() < 1e-12 * expected, "{} vs {expected}", big.scale);
    }
}

#[test]
fn saturation_with_the_null_space_term_keeps_the_full_vector_direction() {
    let set = WheelSetConfig::ideal(WheelLayout::Pyramid);
    let alloc = WheelAllocator::new(&set, 1000.0, 0.1, 4e-4).unwrap();
    let speeds = [0.0; 4]; // far from the bias: the null-space term at its cap
    let t = Vector3::new(0.02, 0.01, -0.03);
    let unscaled = -(alloc.pseudo_inverse() * t) + alloc.null_space_torque_nm(&speeds);
    let a = alloc.allocate(&t, &speeds);
    let tau = Vector4::from(a.torque_nm);
    assert!((tau - unscaled * (set.torque_limit_nm / unscaled.amax())).norm() < 1e-15 * tau.norm());
    assert!((a.scale - set.torque_limit_nm / unscaled.amax()).abs() < 1e-15);
}
