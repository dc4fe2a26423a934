//! The wheel allocation reproduces the wanted body torque exactly:
//! −Σ τ_j a_j = τ_body to 1e-15 relative, the spin axes a_j taken from the
//! plant's wheel-set geometry (`WheelSetConfig::spin_axes_b`), for three
//! orthogonal wheels and 4-wheel pyramids, the speeds at the bias (so the
//! null-space term is zero and only the pseudo-inverse acts).

use finepoint_controller::wheels::WheelAllocator;
use finepoint_plant::wheels::{WheelLayout, WheelSetConfig};
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};

fn body_torque(set: &WheelSetConfig, tau: &[f64; 4]) -> Vector3<f64> {
    -set.spin_axes_b().iter().zip(tau).map(|(a, t)| a * *t).sum::<Vector3<f64>>()
}

#[test]
fn pseudo_inverse_allocation_reproduces_the_body_torque() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(10);
    let sets = [
        WheelSetConfig::ideal(WheelLayout::Orthogonal),
        WheelSetConfig::ideal(WheelLayout::Pyramid),
        WheelSetConfig { cant_deg: 30.0, ..WheelSetConfig::ideal(WheelLayout::Pyramid) },
        WheelSetConfig { cant_deg: 70.0, ..WheelSetConfig::ideal(WheelLayout::Pyramid) },
    ];
    for set in &sets {
        let alloc = WheelAllocator::new(set, 1000.0, 0.1, 4e-4).unwrap();
        let bias = alloc.bias_speeds_rad_s();
        let mut worst: f64 = 0.0;
        for _ in 0..1000 {
            let scale = 10f64.powf(rng.random_range(-9.0..-3.0));
            let t = Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0)) * scale;
            let a = alloc.allocate(&t, &bias);
            assert_eq!(a.scale, 1.0, "no saturation below 1 mN·m");
            for j in set.count()..4 {
                assert_eq!(a.torque_nm[j], 0.0);
            }
            worst = worst.max((body_torque(set, &a.torque_nm) - t).norm() / t.norm());
        }
        assert!(worst < 1e-15, "{:?} cant {}: relative error {worst:e}", set.layout, set.cant_deg);
    }
}

#[test]
fn orthogonal_allocation_is_minus_the_torque_and_pyramid_is_three_quarters_a_transpose() {
    // Closed forms: A = I for the orthogonal set; A Aᵀ = (4/3) I for the
    // 54.7356° pyramid, so A⁺ = ¾ Aᵀ and τ_j = −¾ a_j·τ_body.
    let o = WheelAllocator::new(&WheelSetConfig::ideal(WheelLayout::Orthogonal), 1000.0, 0.1, 0.0).unwrap();
    let t = Vector3::new(3e-6, -1e-6, 2e-6);
    assert_eq!(o.allocate(&t, &[0.0; 4]).torque_nm, [-3e-6, 1e-6, -2e-6, 0.0]);
    let set = WheelSetConfig::ideal(WheelLayout::Pyramid);
    let p = WheelAllocator::new(&set, 1000.0, 0.1, 0.0).unwrap();
    let got = p.allocate(&t, &p.bias_speeds_rad_s()).torque_nm;
    for (j, a) in set.spin_axes_b().iter().enumerate() {
        let expected = -0.75 * a.dot(&t);
        assert!((got[j] - expected).abs() < 1e-15 * t.norm(), "wheel {j}: {} vs {expected}", got[j]);
    }
}
