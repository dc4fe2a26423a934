//! The 4-wheel null-space term: its null vector is the standard pyramid's
//! closed form ½(1, −1, 1, −1) at any cant angle, it changes no body torque,
//! and it drives the speeds to the bias ±Ω_b with rate k_ns (closed form
//! e^(−k_ns t) of the null coordinate's error while below the cap), the
//! torque capped per wheel.

use finepoint_controller::wheels::WheelAllocator;
use finepoint_plant::wheels::{WheelLayout, WheelSetConfig, RPM_TO_RAD_S};
use nalgebra::{Vector3, Vector4};

fn pyramid(cant_deg: f64) -> WheelSetConfig {
    WheelSetConfig { cant_deg, ..WheelSetConfig::ideal(WheelLayout::Pyramid) }
}

#[test]
fn pyramid_null_vector_is_the_closed_form_at_any_cant() {
    for cant in [20.0, 45.0, 54.7356, 80.0] {
        let set = pyramid(cant);
        let alloc = WheelAllocator::new(&set, 1000.0, 0.1, 4e-4).unwrap();
        let n = alloc.null_vector().unwrap();
        for (nj, e) in n.iter().zip([0.5, -0.5, 0.5, -0.5]) {
            assert!((nj - e).abs() < 1e-15, "cant {cant}: {n:?}");
        }
        // A n = 0 with the plant's axes.
        let an: Vector3<f64> = set.spin_axes_b().iter().zip(n).map(|(a, nj)| a * nj).sum();
        assert!(an.norm() < 1e-15, "cant {cant}: A n = {an}");
        // Bias: each wheel at ±1000 rpm, alternating.
        let b = alloc.bias_speeds_rad_s();
        for (bj, s) in b.iter().zip([1.0, -1.0, 1.0, -1.0]) {
            assert!((bj - s * 1000.0 * RPM_TO_RAD_S).abs() < 1e-12);
        }
    }
    assert!(WheelAllocator::new(&WheelSetConfig::ideal(WheelLayout::Orthogonal), 1000.0, 0.1, 0.0)
        .unwrap()
        .null_vector()
        .is_none());
}

#[test]
fn null_space_term_changes_no_body_torque() {
    let set = pyramid(54.7356);
    let axes = set.spin_axes_b();
    let alloc = WheelAllocator::new(&set, 1000.0, 0.1, 4e-4).unwrap();
    let t = Vector3::new(2e-6, -3e-6, 1e-6);
    let at_bias = alloc.allocate(&t, &alloc.bias_speeds_rad_s()).torque_nm;
    for speeds in [[0.0; 4], [300.0, -20.0, 5.0, 400.0], [-500.0, 500.0, -500.0, 500.0]] {
        let ns = alloc.null_space_torque_nm(&speeds);
        assert!(ns.amax() > 1e-5, "the term acts at {speeds:?}");
        let body: Vector3<f64> = -axes.iter().enumerate().map(|(j, a)| a * ns[j]).sum::<Vector3<f64>>();
        assert!(body.norm() < 1e-15 * ns.norm(), "null-space torque on the body {body}");
        let a = alloc.allocate(&t, &speeds).torque_nm;
        let diff = Vector4::from(a) - Vector4::from(at_bias);
        let on_body: Vector3<f64> = -axes.iter().enumerate().map(|(j, ax)| ax * diff[j]).sum::<Vector3<f64>>();
        assert!(on_body.norm() < 1e-15 * diff.norm(), "{on_body}");
    }
}

#[test]
fn null_space_law_drives_the_speeds_to_the_bias_at_rate_k() {
    // Ideal rotors with no body torque: J_w Ω̇ = τ_ns (the body reaction on
    // the relative speeds is zero because A τ_ns = 0).
    let set = pyramid(54.7356);
    let (k, jw) = (0.1, set.inertia_kg_m2);
    let alloc = WheelAllocator::new(&set, 1000.0, k, 4e-4).unwrap();
    let n = Vector4::from(alloc.null_vector().unwrap());
    let bias = Vector4::from(alloc.bias_speeds_rad_s());
    // Start near the bias, inside the cap: the error decays as e^(−k t).
    let mut om = bias * 0.9 + Vector4::new(3.0, 3.0, 3.0, 3.0); // + a net-momentum part (not along n)
    let e0 = n.dot(&(om - bias));
    let along_not_n = om - n * n.dot(&om);
    let dt = 1e-3;
    for _ in 0..20_000 {
        let tau = alloc.null_space_torque_nm(&om.into());
        om += tau * (dt / jw);
    }
    let e = n.dot(&(om - bias));
    let expected = e0 * (-k * 20.0f64).exp();
    assert!((e - expected).abs() < 1e-3 * e0.abs(), "error {e} vs closed form {expected}");
    // Only the null coordinate moved.
    assert!((om - n * n.dot(&om) - along_not_n).norm() < 1e-9);
    // From rest: capped spin-up (|τ_j| ≤ cap), then every wheel within 1 % of ±Ω_b.
    let mut om = Vector4::zeros();
    for _ in 0..600_000 {
        let tau = alloc.null_space_torque_nm(&om.into());
        assert!(tau.amax() <= 4e-4 * (1.0 + 1e-12));
        om += tau * (dt / jw);
    }
    for j in 0..4 {
        assert!((om[j] - bias[j]).abs() < 0.01 * bias[j].abs(), "wheel {j}: {} vs {}", om[j], bias[j]);
        assert!(om[j].abs() > 0.5 * bias[j].abs(), "wheel {j} stays away from zero");
    }
}
