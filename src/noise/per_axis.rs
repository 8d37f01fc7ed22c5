//! A quantity given per sensor axis, written in JSON either as one number
//! (the same on x, y and z) or as `[x, y, z]`.
//!
//! ```
//! use gyrodrift::noise::PerAxis;
//! let a: PerAxis = serde_json::from_str("0.05").unwrap();
//! let b: PerAxis = serde_json::from_str("[0.05, 0.05, 0.05]").unwrap();
//! assert_eq!(a, b);
//! ```

use crate::error::Result;
use serde::{Deserialize, Serialize};

/// Per-axis values (x, y, z), in the unit of the field that holds it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(from = "Repr", into = "[f64; 3]")]
pub struct PerAxis(pub [f64; 3]);

#[derive(Deserialize)]
#[serde(untagged)]
enum Repr {
    Scalar(f64),
    Vector([f64; 3]),
}

impl From<Repr> for PerAxis {
    fn from(r: Repr) -> Self {
        match r {
            Repr::Scalar(v) => PerAxis([v; 3]),
            Repr::Vector(v) => PerAxis(v),
        }
    }
}

impl From<PerAxis> for [f64; 3] {
    fn from(p: PerAxis) -> Self {
        p.0
    }
}

impl From<f64> for PerAxis {
    fn from(v: f64) -> Self {
        PerAxis([v; 3])
    }
}

impl From<[f64; 3]> for PerAxis {
    fn from(v: [f64; 3]) -> Self {
        PerAxis(v)
    }
}

impl PerAxis {
    /// True when all three values are zero.
    pub fn is_zero(&self) -> bool {
        self.0.iter().all(|v| *v == 0.0)
    }

    /// Euclidean norm of (x, y, z).
    pub fn norm(&self) -> f64 {
        self.0.iter().map(|v| v * v).sum::<f64>().sqrt()
    }

    /// Checks each value is finite and ≥ 0, naming `name[i]` otherwise.
    pub fn validate_non_negative(&self, name: &str) -> Result<()> {
        for (i, v) in self.0.iter().enumerate() {
            super::check_non_negative(&format!("{name}[{i}]"), *v)?;
        }
        Ok(())
    }

    /// Checks each value is finite, ≥ 0 and ≤ [`super::MAX_NOISE`] (in
    /// `unit`), naming `name[i]` otherwise.
    pub fn validate_level(&self, name: &str, unit: &str) -> Result<()> {
        self.validate_non_negative(name)?;
        for (i, v) in self.0.iter().enumerate() {
            super::check_level(&format!("{name}[{i}]"), *v, unit)?;
        }
        Ok(())
    }
}
