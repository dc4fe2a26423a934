//! DARE and discretisation against closed forms: the scalar Riccati
//! equation's positive root, the DARE residual on the 6-state model, and
//! the exact ZOH of a double integrator.

use finepoint_controller::{solve_dare, ControllerConfig, Lqr, PointingModel};
use nalgebra::{Matrix3, SMatrix, Vector3};

#[test]
fn scalar_dare_matches_quadratic_root() {
    // x⁺ = a x + b u: b²P² + (r − a²r − qb²)P − qr = 0.
    let (a, b, q, r) = (1.2, 0.5, 2.0, 0.3);
    let m = |v: f64| SMatrix::<f64, 1, 1>::new(v);
    let p = solve_dare(&m(a), &m(b), &m(q), &m(r)).unwrap();
    let (qa, qb, qc) = (b * b, r - a * a * r - q * b * b, -q * r);
    let root = (-qb + (qb * qb - 4.0 * qa * qc).sqrt()) / (2.0 * qa);
    assert!((p[(0, 0)] - root).abs() < 1e-12 * root);
}

#[test]
fn zoh_of_double_integrator_is_exact() {
    let j = Matrix3::from_diagonal(&Vector3::new(0.04, 0.08, 0.1));
    let dt = 0.5;
    let m = PointingModel::new(&j, dt);
    for i in 0..3 {
        assert!((m.a[(i, i)] - 1.0).abs() < 1e-15 && (m.a[(i, 3 + i)] - dt).abs() < 1e-15);
        assert!((m.b[(i, i)] - 0.5 * dt * dt / j[(i, i)]).abs() < 1e-13);
        assert!((m.b[(3 + i, i)] - dt / j[(i, i)]).abs() < 1e-13);
    }
}

#[test]
fn dare_residual_and_stable_closed_loop() {
    let m = PointingModel::new(&Matrix3::from_diagonal(&Vector3::new(0.0417, 0.0833, 0.1083)), 1.0);
    let cfg = ControllerConfig::default();
    let lqr = Lqr::new(&m, &cfg).unwrap();
    let (q, r, p) = (cfg.q(), cfg.r(), lqr.p);
    let btp = m.b.transpose() * p;
    let resid =
        q + m.a.transpose() * p * m.a - m.a.transpose() * p * m.b * (r + btp * m.b).try_inverse().unwrap() * btp * m.a - p;
    assert!(resid.norm() < 1e-9 * p.norm(), "{}", resid.norm() / p.norm());
    let acl = m.a - m.b * lqr.k;
    let eig = acl.complex_eigenvalues();
    assert!(eig.iter().all(|e| e.norm() < 1.0), "{eig}");
}

#[test]
fn finite_horizon_recursion_matches_its_first_steps_by_hand() {
    use finepoint_controller::finite_horizon_gain;
    let m = PointingModel::new(&Matrix3::from_diagonal(&Vector3::new(0.0417, 0.0833, 0.1083)), 1.0);
    let cfg = ControllerConfig::default();
    let (q, r) = (cfg.q(), cfg.r());
    let zero = SMatrix::<f64, 6, 6>::zeros();
    // No terminal cost, one stage: nothing to gain from acting.
    assert_eq!(finite_horizon_gain(&m, &q, &r, &zero, 1).unwrap(), SMatrix::<f64, 3, 6>::zeros());
    // Two stages: P_1 = Q, so K_0 = (R + BᵀQB)⁻¹ BᵀQA.
    let k2 = (r + m.b.transpose() * q * m.b).try_inverse().unwrap() * m.b.transpose() * q * m.a;
    let got = finite_horizon_gain(&m, &q, &r, &zero, 2).unwrap();
    assert!((got - k2).norm() < 1e-12 * k2.norm(), "{got} vs {k2}");
    // Long horizons converge to the infinite-horizon LQR gain (the soft
    // 10″ roll loop is the slowest mode: 400 stages).
    let lqr = Lqr::new(&m, &cfg).unwrap();
    let k400 = finite_horizon_gain(&m, &q, &r, &zero, 400).unwrap();
    assert!((k400 - lqr.k).norm() < 1e-6 * lqr.k.norm(), "{}", (k400 - lqr.k).norm() / lqr.k.norm());
}
