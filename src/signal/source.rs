//! Where a signal comes from, as written in a scenario.
//!
//! A [`SignalSource`] is the serialisable description (JSON, share link,
//! worker message); [`SignalSource::build`] turns it into a [`Signal`]
//! given the scenario's duration and sampling rate.
//!
//! ```
//! use gyrodrift::signal::SignalSource;
//! let src: SignalSource = serde_json::from_str(r#"{"constant": {"omega": [0, 0, 1]}}"#).unwrap();
//! let s = src.build(Some(10.0), Some(100.0)).unwrap();
//! assert_eq!(s.len(), 1000);
//! ```

use super::Signal;
use crate::error::{Error, Result};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Default duration of synthetic signals, s (the paper's 60 s).
pub const DEFAULT_DURATION: f64 = 60.0;
/// Default sampling rate of synthetic signals, Hz (the paper's 128 Hz).
pub const DEFAULT_FS: f64 = 128.0;

/// The signal part of a scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum SignalSource {
    /// A constant angular velocity.
    Constant {
        /// ω, rad/s, sensor frame.
        omega: Vector3<f64>,
    },
    /// Explicit samples at their own rate (the scenario's duration and fs are ignored).
    Samples {
        /// Sampling rate, Hz.
        fs: f64,
        /// ω_k, rad/s.
        omega: Vec<Vector3<f64>>,
    },
}

impl SignalSource {
    /// Builds the signal. `duration` (s) and `fs` (Hz) apply to synthetic
    /// sources and default to 60 s and 128 Hz.
    pub fn build(&self, duration: Option<f64>, fs: Option<f64>) -> Result<Signal> {
        match self {
            SignalSource::Constant { omega } => Signal::constant(
                *omega,
                duration.unwrap_or(DEFAULT_DURATION),
                fs.unwrap_or(DEFAULT_FS),
            ),
            SignalSource::Samples { fs: rate, omega } => {
                if omega.is_empty() {
                    return Err(Error::InvalidSignal("`samples.omega` is empty".into()));
                }
                Signal::from_samples(*rate, omega.clone())
            }
        }
    }

    /// A short human description, e.g. `constant ω = (0, 0, 1) rad/s`.
    pub fn describe(&self) -> String {
        match self {
            SignalSource::Constant { omega } => {
                format!("constant ω = ({}, {}, {}) rad/s", omega.x, omega.y, omega.z)
            }
            SignalSource::Samples { fs, omega } => format!("{} samples at {fs} Hz", omega.len()),
        }
    }
}
