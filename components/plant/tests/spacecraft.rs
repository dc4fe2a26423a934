//! The 6U description and its dispersion: box inertia from PHYSICS.md, face
//! areas, config validation that names the key, and the statistics of the
//! inertia / CG sampler over a seeded population.

use finepoint_plant::spacecraft::{InertiaDispersion, Spacecraft, SpacecraftConfig};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

#[test]
fn default_6u_matches_physics_values() {
    let sc = Spacecraft::default();
    let d = sc.inertia_b_kg_m2.diagonal();
    for (got, want) in d.iter().zip([0.041667, 0.083333, 0.108333]) {
        assert!((got - want).abs() < 1e-6, "{got} vs {want}");
    }
    let areas: Vec<f64> = sc.faces.iter().map(|f| f.area_m2).collect();
    for (got, want) in areas.iter().zip([0.02, 0.02, 0.03, 0.03, 0.06, 0.06]) {
        assert!((got - want).abs() < 1e-15);
    }
    assert_eq!(sc.drag_coefficient, 2.3);
}

#[test]
fn bad_config_names_the_key() {
    let cfg = SpacecraftConfig { mass_kg: -1.0, ..Default::default() };
    let e = cfg.build().unwrap_err();
    assert_eq!(e.key, "spacecraft.mass_kg");
    let cfg = SpacecraftConfig { inertia_diag_kg_m2: Some([0.01, 0.01, 0.5]), ..Default::default() };
    assert_eq!(cfg.build().unwrap_err().key, "spacecraft.inertia_diag_kg_m2");
    let cfg = SpacecraftConfig { specular: 0.9, ..Default::default() };
    assert!(cfg.build().unwrap_err().to_string().contains("sum to 1"));
    let cfg = SpacecraftConfig { size_m: [0.3, f64::NAN, 0.1], ..Default::default() };
    assert_eq!(cfg.build().unwrap_err().key, "spacecraft.size_m[1]");
}

#[test]
fn dispersion_statistics() {
    let nominal = Spacecraft::default();
    let disp = InertiaDispersion::default();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let n = 4000;
    let mut trace_rel = Vec::with_capacity(n);
    for _ in 0..n {
        let sc = disp.sample(&nominal, &mut rng);
        let j = sc.inertia_b_kg_m2;
        assert!((j - j.transpose()).norm() < 1e-15);
        let eig = j.symmetric_eigenvalues();
        let m = [eig[0], eig[1], eig[2]];
        assert!(m.iter().all(|v| *v > 0.0));
        assert!(m[0] + m[1] >= m[2] - 1e-12 && m[1] + m[2] >= m[0] - 1e-12 && m[0] + m[2] >= m[1] - 1e-12);
        assert!((sc.cg_offset_b_m.norm() - 0.02).abs() < 1e-12);
        trace_rel.push(j.trace() / nominal.inertia_b_kg_m2.trace() - 1.0);
    }
    // Trace is rotation-invariant: its relative spread is
    // p·√(ΣI_i²)/ΣI_i for independent 10 % scalings.
    let d = nominal.inertia_b_kg_m2.diagonal();
    let expect_sd = 0.1 * d.norm() / d.sum();
    let mean = trace_rel.iter().sum::<f64>() / n as f64;
    let sd = (trace_rel.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt();
    assert!(mean.abs() < 4.0 * expect_sd / (n as f64).sqrt(), "mean {mean}");
    assert!((sd / expect_sd - 1.0).abs() < 0.06, "sd {sd} vs {expect_sd}");
}
