//! The default desaturation gain over two ISS-like orbits (the paper-demo
//! orbit: circular 6795 km, 51.6°, epoch 2020-05-01, the plant's tilted
//! IGRF-14 dipole field, an inertially fixed body): ideal wheels store what
//! the controller cancels, a constant secular disturbance torque (6.8e-8 N·m,
//! the build-up measured on lqr-baseline with the ideal torquer: 3.8e-4 N·m·s
//! per orbit), and the law dumps it through magnetorquers.
//!
//! * without dumping (k = 0) the momentum grows linearly, |h| = |τ| t
//!   (closed form);
//! * with the default k = 1e-3 /s it stays below a quarter of that after two
//!   orbits and at the 1e-4 N·m·s level the gain's doc derives
//!   (τ / (⅔ k) ≈ 1e-4; measured 1.25e-4), far under half the wheels'
//!   capacity, with the dipole never clipped;
//! * at 100× that torque it still stays below half of one RW400's
//!   0.05 N·m·s (measured 1.25e-2, 25 %);
//! * the pyramid's wheels never cross zero meanwhile.

use finepoint_controller::wheels::WheelCommander;
use finepoint_controller::ControllerConfig;
use finepoint_plant::constants::MU_EARTH_M3_S2;
use finepoint_plant::magnetic::{DipoleField, MagnetorquerConfig};
use finepoint_plant::wheels::{WheelLayout, WheelSetConfig};
use nalgebra::Vector3;

const A_M: f64 = 6_795_000.0;
const JD0: f64 = 2_458_970.5 + 1.0 / 24.0; // 2020-05-01T01:00:00Z

struct Outcome {
    final_h: f64,
    max_h_second_orbit: f64,
    min_speed: f64,
    /// Steps at which a wheel's speed had left the sign of its bias (a zero crossing).
    sign_flips: usize,
    clipped_steps: usize,
}

/// Two orbits at 1 s steps: the controller cancels `dist` (τ_body = −dist),
/// the wheels and torquers give it, ideal rotors integrate their torque.
fn fly(layout: WheelLayout, dist: Vector3<f64>, gain: f64) -> Outcome {
    let set = WheelSetConfig { layout, ..WheelSetConfig::ideal(layout) };
    let cfg = ControllerConfig { desaturation_gain_per_s: gain, ..ControllerConfig::default() };
    let w = WheelCommander::new(&set, Some(&MagnetorquerConfig::default()), &cfg).unwrap();
    let field = DipoleField::igrf14_at_jd(JD0).unwrap();
    let n = (MU_EARTH_M3_S2 / A_M.powi(3)).sqrt();
    let period = std::f64::consts::TAU / n;
    let inc = 51.6f64.to_radians();
    // Start at the bias (4 wheels) or at rest (3): zero net momentum.
    let mut speeds = w.allocator().bias_speeds_rad_s();
    let (dt, steps) = (1.0, (2.0 * period).round() as usize);
    let mut out = Outcome { final_h: 0.0, max_h_second_orbit: 0.0, min_speed: f64::INFINITY, sign_flips: 0, clipped_steps: 0 };
    let bias = speeds;
    for k in 0..steps {
        let t = k as f64 * dt;
        let u = n * t;
        let r = Vector3::new(u.cos(), u.sin() * inc.cos(), u.sin() * inc.sin()) * A_M;
        let b = field.field_eci_t(&r, JD0 + t / 86_400.0); // body = inertial
        let c = w.command(&-dist, &speeds, &b, true, &Vector3::zeros());
        if c.dipole_scale < 1.0 {
            out.clipped_steps += 1;
        }
        for (j, (s, tau)) in speeds.iter_mut().zip(c.wheel_torque_nm).enumerate().take(set.count()) {
            *s += tau / set.inertia_kg_m2 * dt;
            if layout == WheelLayout::Pyramid {
                out.min_speed = out.min_speed.min(s.abs());
                if s.signum() != bias[j].signum() {
                    out.sign_flips += 1;
                }
            }
        }
        let h = w.wheel_momentum_b_nms(&speeds).norm();
        if t > period {
            out.max_h_second_orbit = out.max_h_second_orbit.max(h);
        }
        out.final_h = h;
    }
    out
}

#[test]
fn default_gain_dumps_the_secular_build_up_over_an_orbit() {
    let dist = Vector3::new(1.0, -1.0, 1.0).normalize() * 6.8e-8;
    // Integrated over every 1 s step: |h| = |τ| · steps.
    let t_end = (2.0 * std::f64::consts::TAU / (MU_EARTH_M3_S2 / A_M.powi(3)).sqrt()).round();
    let capacity = WheelSetConfig::default().inertia_kg_m2 * 5000.0 * std::f64::consts::TAU / 60.0;
    for layout in [WheelLayout::Orthogonal, WheelLayout::Pyramid] {
        let free = fly(layout, dist, 0.0);
        let closed_form = dist.norm() * t_end;
        assert!((free.final_h - closed_form).abs() < 1e-6 * closed_form, "{layout:?}: {} vs {closed_form}", free.final_h);
        let dumped = fly(layout, dist, ControllerConfig::default().desaturation_gain_per_s);
        eprintln!(
            "{layout:?}: undumped {:.3e} N·m·s after two orbits, dumped {:.3e} (max over orbit 2 {:.3e})",
            free.final_h, dumped.final_h, dumped.max_h_second_orbit
        );
        assert!(dumped.final_h < 0.25 * free.final_h, "{layout:?}: {:.3e}", dumped.final_h);
        assert!(dumped.max_h_second_orbit < 2.5e-4, "{layout:?}: {:.3e}", dumped.max_h_second_orbit);
        assert_eq!(dumped.clipped_steps, 0);
        // 100× the measured torque: the dipole clips at times, the momentum stays under half the capacity.
        let hard = fly(layout, dist * 100.0, ControllerConfig::default().desaturation_gain_per_s);
        eprintln!(
            "{layout:?} ×100: max over orbit 2 {:.3e} N·m·s ({:.1} % of capacity), dipole clipped on {} steps",
            hard.max_h_second_orbit,
            100.0 * hard.max_h_second_orbit / capacity,
            hard.clipped_steps
        );
        assert!(hard.max_h_second_orbit < 0.5 * capacity, "{layout:?}: {:.3e}", hard.max_h_second_orbit);
        if layout == WheelLayout::Pyramid {
            assert!(dumped.min_speed > 0.9 * 1000.0 * std::f64::consts::TAU / 60.0, "min speed {}", dumped.min_speed);
            assert_eq!(hard.sign_flips, 0, "no zero crossing");
        }
    }
}
