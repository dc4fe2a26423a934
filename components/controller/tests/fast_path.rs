//! The exact fast path (`exact_fast_path = true`) against the QP it skips:
//! a controller-only closed loop on the flight model from a 2° error (the
//! box active for the first ticks) down to fine pointing, at 1 Hz and 10 Hz.
//! Every tick the fast-path controller's command is compared with a tight
//! QP solve (`solve_qp`, the QP itself, tolerances 1e-11) of the same
//! input: where the fast path is taken the two agree to 1e-9 of |u|; where
//! the tight QP's horizon touches a torque bound the fast path is never
//! taken (its roll-out cannot be feasible there); both kinds of tick occur.

use finepoint_controller::{ControlInput, ControllerConfig, Mpc, MpcStatus, PointingModel, SolverPreset};
use nalgebra::{Matrix3, SMatrix, Vector3};

#[test]
fn fast_path_equals_the_qp_whenever_taken_and_is_not_taken_at_the_limit() {
    let inertia = Matrix3::new(0.0417, 0.002, -0.001, 0.002, 0.0833, 0.003, -0.001, 0.003, 0.1083);
    for dt_s in [1.0, 0.1] {
        let model = PointingModel::new(&inertia, dt_s);
        // Isotropic attitude weights: with the default 10″ roll reference the
        // QP's weights span 1e4 more and its Tight tolerance no longer
        // resolves 1e-9 of the fast path at Δt 0.1 s.
        let cfg = ControllerConfig { exact_fast_path: true, torque_limit_nm: 1e-4, roll_ref_arcsec: 0.1, ..Default::default() };
        let limit = cfg.torque_limit_nm;
        let mut fast = Mpc::new(&model, &cfg).unwrap();
        let mut qp = Mpc::new(&model, &ControllerConfig { solver: SolverPreset::Tight, ..cfg.clone() }).unwrap();
        let tau = Vector3::new(2e-6, -1e-6, 3e-6);
        let mut x = SMatrix::<f64, 6, 1>::zeros();
        x.fixed_rows_mut::<3>(0).copy_from(&(Vector3::new(1.0, -0.7, 0.4) * 2f64.to_radians()));
        let (mut taken, mut at_limit, mut worst) = (0, 0, 0.0f64);
        for tick in 0..300 {
            let inp = ControlInput {
                theta_err_rad: x.fixed_rows::<3>(0).into_owned(),
                omega_b_rad_s: x.fixed_rows::<3>(3).into_owned(),
                torque_hat_b_nm: tau,
                torque_rate_hat_b_nm_s: Vector3::new(1e-9, 0.0, -1e-9),
            };
            let out = fast.control(&inp);
            let reference = qp.solve_qp(&inp);
            assert_eq!(reference.status, MpcStatus::Solved, "Δt {dt_s} s tick {tick}");
            let touches = qp.raw_solution().unwrap().torque_b_nm.iter().any(|u| u.amax() >= limit * (1.0 - 1e-6));
            if out.status == MpcStatus::FastPath {
                taken += 1;
                let err = (out.torque_b_nm - reference.torque_b_nm).norm() / reference.torque_b_nm.norm();
                worst = worst.max(err);
                assert!(
                    err <= 1e-9,
                    "Δt {dt_s} s tick {tick}: fast path {} vs QP {} (rel {err:.2e})",
                    out.torque_b_nm,
                    reference.torque_b_nm
                );
                assert!(!touches, "Δt {dt_s} s tick {tick}: taken although the QP's horizon is at the limit");
                assert_eq!(out.iterations, 0);
                // Its horizon is the QP's too.
                let (h, hq) = (fast.raw_solution().unwrap(), qp.raw_solution().unwrap());
                assert_eq!(h.status, MpcStatus::FastPath);
                for (a, b) in h.torque_b_nm.iter().zip(&hq.torque_b_nm) {
                    assert!((a - b).norm() <= 1e-8 * limit, "Δt {dt_s} s tick {tick}: horizon {a} vs {b}");
                }
            } else {
                assert_eq!(out.status, MpcStatus::Solved, "Δt {dt_s} s tick {tick}");
            }
            at_limit += usize::from(touches);
            x = model.a * x + model.b * (out.torque_b_nm + tau);
        }
        println!("Δt {dt_s} s: fast path taken on {taken}/300 ticks (worst rel. difference {worst:.2e}); QP at the limit on {at_limit}");
        assert_eq!(fast.fast_path_taken(), taken as u64);
        assert!(taken >= 100 && at_limit >= 5, "Δt {dt_s} s: taken {taken}, at the limit {at_limit}");
    }
}
