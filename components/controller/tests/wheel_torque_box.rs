//! The controller's torque box with wheels: its closed-form values for the
//! RW400 orthogonal set and pyramid, and every corner of it reached within
//! the wheel torque limit — with the null-space term at its cap (speeds far
//! from the bias) and the magnetorquers' torque as large as the
//! desaturation law allows, in random directions.

use finepoint_controller::wheels::torque_box::{magnetic_torque_bound_nm, FIELD_BOUND_T};
use finepoint_controller::wheels::WheelCommander;
use finepoint_controller::ControllerConfig;
use finepoint_plant::magnetic::MagnetorquerConfig;
use finepoint_plant::wheels::{WheelLayout, WheelSetConfig};
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};

#[test]
fn box_has_the_closed_form_values() {
    let cfg = ControllerConfig::default();
    let mtq = MagnetorquerConfig::default();
    let tau_m = (3.0 * 0.4f64 * 0.4).sqrt() * FIELD_BOUND_T;
    assert!((magnetic_torque_bound_nm(&mtq.dipole_limit_am2) - tau_m).abs() < 1e-20);
    // The friction the commands compensate, at the 5000 rpm speed limit:
    // c_v Ω + τ_c tanh(Ω/Ω_s) with the RW400 assumptions.
    let om_max = 5000.0 * std::f64::consts::TAU / 60.0;
    let tau_f = 1e-7 * om_max + 2e-5 * (om_max / 1.0).tanh();
    let o = WheelCommander::new(&WheelSetConfig::default(), Some(&mtq), &cfg).unwrap();
    assert!((o.torque_box_nm() - (8e-3 - tau_f - tau_m)).abs() < 1e-17, "{}", o.torque_box_nm());
    let pyr = WheelSetConfig { layout: WheelLayout::Pyramid, ..WheelSetConfig::default() };
    let p = WheelCommander::new(&pyr, Some(&mtq), &cfg).unwrap();
    let expected = (0.95 * 8e-3 - tau_f) / (0.75 * 3f64.sqrt()) - tau_m;
    assert!((p.torque_box_nm() - expected).abs() < 1e-15, "{} vs {expected}", p.torque_box_nm());
    // Without magnetorquers there is no magnetic margin.
    let p0 = WheelCommander::new(&pyr, None, &cfg).unwrap();
    assert!((p0.torque_box_nm() - (0.95 * 8e-3 - tau_f) / (0.75 * 3f64.sqrt())).abs() < 1e-15);
}

#[test]
fn every_box_corner_is_reachable_within_the_torque_limit() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(3);
    let cfg = ControllerConfig::default();
    let mtq = MagnetorquerConfig::default();
    for layout in [WheelLayout::Orthogonal, WheelLayout::Pyramid] {
        // Frictionless and unquantized: the allocation's own reach (the
        // friction margin is in the closed form above).
        let set =
            WheelSetConfig { layout, viscous_nm_s_rad: 0.0, coulomb_nm: 0.0, torque_lsb_nm: 0.0, ..WheelSetConfig::default() };
        let axes = set.spin_axes_b();
        let w = WheelCommander::new(&set, Some(&mtq), &cfg).unwrap();
        let b = w.torque_box_nm();
        let om_max = set.speed_limit_rpm * std::f64::consts::TAU / 60.0;
        let mut peak_seen: f64 = 0.0;
        for trial in 0..4000 {
            let corner = Vector3::from_fn(|_, _| if rng.random_bool(0.5) { b } else { -b });
            // Speeds anywhere in the speed range (null term mostly at its cap),
            // the field up to the bound in any direction.
            let mut speeds = [0.0; 4];
            for s in speeds.iter_mut().take(set.count()) {
                *s = rng.random_range(-om_max..om_max);
            }
            let dir = Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0)).normalize();
            let field = dir * rng.random_range(1.8e-5..FIELD_BOUND_T) * if trial % 2 == 0 { 1.0 } else { 3.0 };
            let c = w.command(&corner, &speeds, &field, true, &Vector3::zeros());
            assert_eq!(c.wheel_scale, 1.0, "{layout:?}: corner {corner} saturated");
            for (j, t) in c.wheel_torque_nm.iter().enumerate() {
                assert!(t.abs() <= set.torque_limit_nm * (1.0 + 1e-12), "{layout:?} wheel {j}: {t}");
                peak_seen = peak_seen.max(t.abs());
            }
            // And the corner is what the body gets.
            let wheels: Vector3<f64> = -axes.iter().enumerate().map(|(j, a)| a * c.wheel_torque_nm[j]).sum::<Vector3<f64>>();
            assert!((wheels + c.dipole_b_am2.cross(&field) - corner).norm() < 1e-12 * corner.norm());
        }
        // Not vacuous: some corner uses most of a wheel's range.
        assert!(peak_seen > 0.9 * set.torque_limit_nm, "{layout:?}: peak {peak_seen}");
    }
}

#[test]
fn pyramid_corner_along_a_wheel_axis_is_exactly_at_the_limit_without_margins() {
    // Without the null-space cap, the friction and the magnetic margin, the corner
    // b·(1, 1, 1) points along wheel 1's axis (1, 1, 1)/√3 and takes it to
    // exactly its limit: the box is the largest cube the pseudo-inverse reaches.
    let cfg = ControllerConfig { wheel_null_torque_fraction: 0.0, ..ControllerConfig::default() };
    let set = WheelSetConfig {
        layout: WheelLayout::Pyramid,
        viscous_nm_s_rad: 0.0,
        coulomb_nm: 0.0,
        torque_lsb_nm: 0.0,
        ..WheelSetConfig::default()
    };
    let w = WheelCommander::new(&set, None, &cfg).unwrap();
    let b = w.torque_box_nm();
    let c = w.command(&Vector3::repeat(b), &w.allocator().bias_speeds_rad_s(), &Vector3::zeros(), false, &Vector3::zeros());
    assert!((c.wheel_torque_nm[0] + set.torque_limit_nm).abs() < 1e-15, "{:?}", c.wheel_torque_nm);
    let over = w.command(&Vector3::repeat(b * 1.001), &[0.0; 4], &Vector3::zeros(), false, &Vector3::zeros());
    assert!(over.wheel_scale < 1.0);
}
