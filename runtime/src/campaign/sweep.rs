//! The campaign file's sweep axes (`[[sweep]]`): a scenario key and its
//! values (listed or geometric), and the keys linked to it.

use serde::{Deserialize, Serialize};

/// One sweep axis: a numeric scenario key and its values, and optionally
/// further keys set from the same value (`also`), so that one axis moves
/// several keys together — e.g. a wheel's static and dynamic imbalance:
///
/// ```toml
/// [[sweep]]
/// key = "actuator.wheels.static_imbalance_kg_m"
/// geometric = { first = 5e-8, ratio = 2.154434690031884, count = 7 }
/// also = [{ key = "actuator.wheels.dynamic_imbalance_kg_m2", scale = 0.01 }]
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepAxis {
    /// Dotted scenario key, e.g. `telescope.noise.sigma_arcsec`.
    pub key: String,
    /// The values, listed.
    #[serde(default)]
    pub values: Option<Vec<f64>>,
    /// Or generated: scale × first × ratio^k, k = 0 … count−1.
    #[serde(default)]
    pub geometric: Option<Geometric>,
    /// Linked keys: each is set to its `scale` × the axis's value at every
    /// level (absent: the axis sets its own key only).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub also: Vec<LinkedKey>,
}

/// A scenario key a sweep axis sets besides its own, from the same value.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkedKey {
    /// Dotted scenario key.
    pub key: String,
    /// The key's value is `scale` × the axis's value (default 1).
    #[serde(default = "one")]
    pub scale: f64,
}

/// A geometric sequence of sweep values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Geometric {
    /// First value before scaling.
    pub first: f64,
    /// Ratio between consecutive values.
    pub ratio: f64,
    /// Number of values.
    pub count: u32,
    /// Factor applied to every value (default 1; e.g. 1/√2 for total → per axis).
    #[serde(default = "one")]
    pub scale: f64,
}

fn one() -> f64 {
    1.0
}

impl SweepAxis {
    /// The axis's values in order.
    pub fn resolved(&self) -> Vec<f64> {
        match (&self.values, &self.geometric) {
            (Some(v), _) => v.clone(),
            (None, Some(g)) => (0..g.count).map(|k| g.scale * g.first * g.ratio.powi(k as i32)).collect(),
            (None, None) => vec![],
        }
    }

    /// Every key the axis sets at value `x`, with the value it sets: its
    /// own key (`x`), then each linked key (`scale × x`), in file order.
    pub fn assignments(&self, x: f64) -> impl Iterator<Item = (&str, f64)> {
        std::iter::once((self.key.as_str(), x)).chain(self.also.iter().map(move |l| (l.key.as_str(), l.scale * x)))
    }
}
