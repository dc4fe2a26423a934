//! Typed spacecraft configuration (TOML `[spacecraft]`), with the 6U defaults.

use super::{Optics, Spacecraft};
use crate::validate::{in_range, non_negative, positive, ConfigError};
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// What a scenario file may say about the spacecraft. Every field has the
/// PHYSICS.md 6U default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SpacecraftConfig {
    /// Box edge lengths along body x, y, z, m (default 0.3, 0.2, 0.1).
    pub size_m: [f64; 3],
    /// Mass, kg (default 10).
    pub mass_kg: f64,
    /// Principal moments, kg·m²; absent means the uniform box of `size_m`, `mass_kg`.
    pub inertia_diag_kg_m2: Option<[f64; 3]>,
    /// Centre of mass relative to the geometric centre, body frame, m (default 0).
    pub cg_offset_m: [f64; 3],
    /// Specular reflectance fraction (default 0.3).
    pub specular: f64,
    /// Diffuse reflectance fraction (default 0.23333).
    pub diffuse: f64,
    /// Absorbed fraction (default 0.46667).
    pub absorbed: f64,
    /// Drag coefficient Cd (default 2.3).
    pub drag_coefficient: f64,
}

impl Default for SpacecraftConfig {
    fn default() -> Self {
        Self {
            size_m: [0.3, 0.2, 0.1],
            mass_kg: 10.0,
            inertia_diag_kg_m2: None,
            cg_offset_m: [0.0; 3],
            specular: 0.3,
            diffuse: 0.23333,
            absorbed: 0.46667,
            drag_coefficient: 2.3,
        }
    }
}

/// Principal moments of a uniform box, kg·m².
pub fn uniform_box_inertia(size_m: [f64; 3], mass_kg: f64) -> [f64; 3] {
    let [x, y, z] = size_m;
    let k = mass_kg / 12.0;
    [k * (y * y + z * z), k * (x * x + z * z), k * (x * x + y * y)]
}

/// Whether principal moments satisfy the triangle inequalities of a real body.
pub fn is_physical_inertia(m: [f64; 3]) -> bool {
    m.iter().all(|v| v.is_finite() && *v > 0.0) && m[0] + m[1] >= m[2] && m[1] + m[2] >= m[0] && m[0] + m[2] >= m[1]
}

impl SpacecraftConfig {
    /// Check every value; errors name the key (`spacecraft.<key>`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        for (i, v) in self.size_m.iter().enumerate() {
            positive(&format!("size_m[{i}]"), *v)?;
        }
        positive("mass_kg", self.mass_kg)?;
        if let Some(m) = self.inertia_diag_kg_m2 {
            for (i, v) in m.iter().enumerate() {
                positive(&format!("inertia_diag_kg_m2[{i}]"), *v)?;
            }
            if !is_physical_inertia(m) {
                return Err(ConfigError::new(
                    "inertia_diag_kg_m2",
                    format!("{m:?}"),
                    "principal moments obeying the triangle inequality (each ≤ the sum of the other two)",
                ));
            }
        }
        for (i, v) in self.cg_offset_m.iter().enumerate() {
            in_range(&format!("cg_offset_m[{i}]"), *v, -self.size_m[i] / 2.0, self.size_m[i] / 2.0)?;
        }
        non_negative("specular", self.specular)?;
        non_negative("diffuse", self.diffuse)?;
        non_negative("absorbed", self.absorbed)?;
        let sum = self.specular + self.diffuse + self.absorbed;
        if (sum - 1.0).abs() > 1e-3 {
            return Err(ConfigError::new("specular + diffuse + absorbed", sum, "fractions that sum to 1 (within 0.001)"));
        }
        in_range("drag_coefficient", self.drag_coefficient, 0.0, 10.0)?;
        Ok(())
    }

    /// Validate and build the spacecraft.
    pub fn build(&self) -> Result<Spacecraft, ConfigError> {
        self.validate().map_err(|e| e.under("spacecraft"))?;
        let m = self.inertia_diag_kg_m2.unwrap_or_else(|| uniform_box_inertia(self.size_m, self.mass_kg));
        Ok(Spacecraft {
            mass_kg: self.mass_kg,
            inertia_b_kg_m2: Matrix3::from_diagonal(&Vector3::from(m)),
            faces: Spacecraft::box_faces(self.size_m),
            cg_offset_b_m: Vector3::from(self.cg_offset_m),
            optics: Optics { specular: self.specular, diffuse: self.diffuse, absorbed: self.absorbed },
            drag_coefficient: self.drag_coefficient,
        })
    }
}
