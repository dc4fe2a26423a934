//! The desaturation law m = k (h_w × B̃)/|B̃|²: unclipped its torque is
//! −k h_w⊥ (closed form), it never has a component along B̃, clipping to the
//! per-axis limit keeps the dipole's direction, no valid field or no
//! magnetorquer means no dipole, and with it the wheels still give the body
//! exactly the wanted torque.

use finepoint_controller::wheels::{Desaturation, WheelCommander};
use finepoint_controller::ControllerConfig;
use finepoint_plant::magnetic::MagnetorquerConfig;
use finepoint_plant::wheels::{WheelLayout, WheelSetConfig};
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};

fn random_vec(rng: &mut impl Rng, scale: f64) -> Vector3<f64> {
    Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0)) * scale
}

#[test]
fn unclipped_torque_is_minus_k_h_perp_and_never_along_the_field() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(5);
    let k = 1e-3;
    let d = Desaturation::new(k, [0.4; 3]);
    for _ in 0..1000 {
        let h = random_vec(&mut rng, 1e-3);
        let b = random_vec(&mut rng, 3e-5);
        let m = d.dipole_b_am2(&h, &b, true);
        assert_eq!(m.scale, 1.0, "small momentum: unclipped");
        let torque = m.dipole_b_am2.cross(&b);
        let bh = b.normalize();
        let h_perp = h - bh * bh.dot(&h);
        assert!((torque + h_perp * k).norm() < 1e-12 * (h_perp.norm() * k), "{torque} vs {}", -h_perp * k);
        assert!(torque.dot(&bh).abs() < 1e-12 * torque.norm());
        // The dipole itself is ⊥ B (so no wasted dipole along the field).
        assert!(m.dipole_b_am2.dot(&bh).abs() < 1e-12 * m.dipole_b_am2.norm());
    }
}

#[test]
fn clipping_keeps_the_direction_and_meets_the_limit() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(6);
    let lim = [0.4, 0.3, 0.5];
    let d = Desaturation::new(1e-2, lim);
    let unclipped = Desaturation::new(1e-2, [1e9; 3]);
    let mut clipped = 0;
    for _ in 0..1000 {
        let h = random_vec(&mut rng, 0.05);
        let b = random_vec(&mut rng, 3e-5);
        let raw = unclipped.dipole_b_am2(&h, &b, true).dipole_b_am2;
        let m = d.dipole_b_am2(&h, &b, true);
        for (i, (mi, li)) in m.dipole_b_am2.iter().zip(&lim).enumerate() {
            assert!(mi.abs() <= li * (1.0 + 1e-12), "axis {i}: {mi}");
        }
        if m.scale < 1.0 {
            clipped += 1;
            let cos = m.dipole_b_am2.dot(&raw) / (m.dipole_b_am2.norm() * raw.norm());
            assert!((cos - 1.0).abs() < 1e-14, "direction changed: cos {cos}");
            // One axis sits at its limit.
            assert!((0..3).any(|i| (m.dipole_b_am2[i].abs() - lim[i]).abs() < 1e-12 * lim[i]));
            // Still no torque along the field.
            let t = m.dipole_b_am2.cross(&b);
            assert!(t.dot(&b.normalize()).abs() < 1e-12 * t.norm());
        } else {
            assert_eq!(m.dipole_b_am2, raw);
        }
    }
    assert!(clipped > 100, "the sample exercises clipping ({clipped})");
}

#[test]
fn no_dipole_without_a_valid_field_or_without_magnetorquers() {
    let d = Desaturation::new(1e-3, [0.4; 3]);
    let h = Vector3::new(1e-3, 2e-3, -1e-3);
    let b = Vector3::new(2e-5, -1e-5, 3e-5);
    assert!(d.dipole_b_am2(&h, &b, true).dipole_b_am2.norm() > 0.0);
    assert_eq!(d.dipole_b_am2(&h, &b, false).dipole_b_am2, Vector3::zeros());
    assert_eq!(d.dipole_b_am2(&h, &Vector3::zeros(), true).dipole_b_am2, Vector3::zeros());
    assert_eq!(d.dipole_b_am2(&h, &Vector3::new(f64::NAN, 0.0, 0.0), true).dipole_b_am2, Vector3::zeros());
    let set = WheelSetConfig { layout: WheelLayout::Pyramid, ..WheelSetConfig::default() };
    let speeds = [900.0, -300.0, 700.0, -500.0];
    let cfg = ControllerConfig::default();
    let none = WheelCommander::new(&set, None, &cfg).unwrap();
    assert_eq!(none.command(&Vector3::zeros(), &speeds, &b, true, &Vector3::zeros()).dipole_b_am2, Vector3::zeros());
    let with = WheelCommander::new(&set, Some(&MagnetorquerConfig::default()), &cfg).unwrap();
    assert!(with.command(&Vector3::zeros(), &speeds, &b, true, &Vector3::zeros()).dipole_b_am2.norm() > 0.0);
    assert_eq!(with.command(&Vector3::zeros(), &speeds, &b, false, &Vector3::zeros()).dipole_b_am2, Vector3::zeros());
}

#[test]
fn wheels_carry_the_body_torque_less_the_magnetic_torque() {
    // h_w = J_w Σ Ω_j a_j from the plant geometry; the body gets
    // −Σ τ_j a_j + m × B̃ = τ_body, so the wheels' momentum changes by
    // −(their body torque) = −τ_body − k h_w⊥: the dumping.
    // Frictionless, unquantized wheels: the allocation alone (friction
    // compensation and the LSB: wheels_flight_command.rs).
    let set = WheelSetConfig {
        layout: WheelLayout::Pyramid,
        viscous_nm_s_rad: 0.0,
        coulomb_nm: 0.0,
        torque_lsb_nm: 0.0,
        ..WheelSetConfig::default()
    };
    let axes = set.spin_axes_b();
    let cfg = ControllerConfig::default();
    let w = WheelCommander::new(&set, Some(&MagnetorquerConfig::default()), &cfg).unwrap();
    let speeds = [150.0, -60.0, 120.0, -90.0];
    let h: Vector3<f64> = axes.iter().zip(speeds).map(|(a, s)| a * (set.inertia_kg_m2 * s)).sum();
    assert!((w.wheel_momentum_b_nms(&speeds) - h).norm() < 1e-15 * h.norm());
    let b = Vector3::new(1.2e-5, -2.5e-5, 1.9e-5);
    let tau = Vector3::new(4e-7, -2e-7, 1e-7);
    let c = w.command(&tau, &speeds, &b, true, &Vector3::zeros());
    let wheels: Vector3<f64> = -axes.iter().enumerate().map(|(j, a)| a * c.wheel_torque_nm[j]).sum::<Vector3<f64>>();
    assert!((wheels + c.dipole_b_am2.cross(&b) - tau).norm() < 1e-12 * tau.norm());
    let bh = b.normalize();
    let h_perp = h - bh * bh.dot(&h);
    assert!((c.magnetic_torque_b_nm + h_perp * cfg.desaturation_gain_per_s).norm() < 1e-12 * h_perp.norm() * 1e-3);
    assert!((-wheels - (-tau - h_perp * cfg.desaturation_gain_per_s)).norm() < 1e-12 * tau.norm());
}
