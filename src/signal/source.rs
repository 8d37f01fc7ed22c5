//! Where a signal comes from, as written in a scenario.
//!
//! A [`SignalSource`] is the serialisable description (JSON, share link,
//! worker message); [`SignalSource::build`] turns it into a [`Signal`]
//! given the scenario's duration and sampling rate.
//!
//! Sources: `constant`, `samples`, `gait` (a built-in typical stride),
//! `harmonics` (a typical stride's coefficients) and `csv` (a recording;
//! reading files is native only).
//!
//! ```
//! use gyrodrift::signal::SignalSource;
//! let g: SignalSource = serde_json::from_str(r#"{"gait": {"model": "foot"}}"#).unwrap();
//! assert_eq!(g.build(Some(60.0), Some(128.0)).unwrap().len(), 7680);
//! let src: SignalSource = serde_json::from_str(r#"{"constant": {"omega": [0, 0, 1]}}"#).unwrap();
//! let s = src.build(Some(10.0), Some(100.0)).unwrap();
//! assert_eq!(s.len(), 1000);
//! ```

use super::gait::{models, typical_stride, HarmonicModel, StrideOptions};
use super::import::ImportOptions;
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
    /// A built-in typical stride (`lower-back`, `foot`; see
    /// [`crate::signal::gait::models`]), repeated for the scenario's duration
    /// at its fs.
    Gait {
        /// Model name.
        model: String,
    },
    /// A typical stride given as harmonics (e.g. made by the browser from an
    /// uploaded recording), repeated for the scenario's duration at its fs.
    Harmonics(HarmonicModel),
    /// A recording in a text file (native only; in the browser, import the
    /// bytes with [`crate::signal::import::import_bytes`] and pass `samples`).
    /// Used sample for sample at its own rate, or, with `stride_average`, as
    /// its typical stride resynthesised for the scenario's duration and fs.
    Csv {
        /// File path (relative to the working directory).
        path: String,
        /// What the importer should not detect by itself.
        #[serde(default)]
        import: ImportOptions,
        /// Use the recording's typical stride instead of the samples.
        #[serde(default)]
        stride_average: bool,
    },
    /// Explicit samples at their own rate (the scenario's duration and fs
    /// are ignored), or, with `stride_average`, their typical stride
    /// resynthesised for the scenario's duration and fs (as `csv` does: the
    /// page sends an upload's samples so).
    Samples {
        /// Sampling rate, Hz.
        fs: f64,
        /// ω_k, rad/s.
        omega: Vec<Vector3<f64>>,
        /// Use the samples' typical stride instead of the samples.
        #[serde(default, skip_serializing_if = "std::ops::Not::not")]
        stride_average: bool,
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
            SignalSource::Gait { model } => models::builtin(model)?.synthesize(
                duration.unwrap_or(DEFAULT_DURATION),
                fs.unwrap_or(DEFAULT_FS),
            ),
            SignalSource::Harmonics(m) => m.synthesize(
                duration.unwrap_or(DEFAULT_DURATION),
                fs.unwrap_or(DEFAULT_FS),
            ),
            SignalSource::Csv {
                path,
                import,
                stride_average,
            } => {
                let rec = read_recording(path, import)?;
                stride_averaged(rec, *stride_average, duration, fs)
            }
            SignalSource::Samples {
                fs: rate,
                omega,
                stride_average,
            } => samples_signal(*rate, omega.clone(), *stride_average, duration, fs),
        }
    }

    /// As [`SignalSource::build`], moving explicit samples into the signal
    /// instead of copying them (`self` keeps an empty `omega`): a recording
    /// held once.
    ///
    /// # Example
    ///
    /// ```
    /// use gyrodrift::signal::SignalSource;
    /// use nalgebra::Vector3;
    /// let omega = (0..5).map(|k| Vector3::new(0.0, 0.1 * k as f64, 1.0)).collect();
    /// let mut src = SignalSource::Samples { fs: 100.0, omega, stride_average: false };
    /// let built = src.build(None, None).unwrap();
    /// let taken = src.take_signal(None, None).unwrap();
    /// assert_eq!((taken.len(), taken.sample(3)), (built.len(), built.sample(3)));
    /// assert!(matches!(src, SignalSource::Samples { omega, .. } if omega.is_empty()));
    /// ```
    pub fn take_signal(&mut self, duration: Option<f64>, fs: Option<f64>) -> Result<Signal> {
        match self {
            SignalSource::Samples {
                fs: rate,
                omega,
                stride_average,
            } => samples_signal(*rate, std::mem::take(omega), *stride_average, duration, fs),
            _ => self.build(duration, fs),
        }
    }

    /// A short human description, e.g. `constant ω = (0, 0, 1) rad/s`.
    pub fn describe(&self) -> String {
        match self {
            SignalSource::Constant { omega } => {
                format!("constant ω = ({}, {}, {}) rad/s", omega.x, omega.y, omega.z)
            }
            SignalSource::Samples {
                fs,
                omega,
                stride_average,
            } => format!(
                "{}{} samples at {fs} Hz",
                if *stride_average {
                    "typical stride of "
                } else {
                    ""
                },
                omega.len()
            ),
            SignalSource::Gait { model } => format!("typical stride gait:{model}"),
            SignalSource::Harmonics(m) => format!(
                "typical stride of {:.3} s given as harmonics",
                m.stride_time
            ),
            SignalSource::Csv {
                path,
                stride_average: false,
                ..
            } => format!("recording {path}"),
            SignalSource::Csv {
                path,
                stride_average: true,
                ..
            } => format!("typical stride of recording {path}"),
        }
    }
}

/// Explicit samples `omega` (rad/s) at `rate` (Hz) as a signal, through
/// [`stride_averaged`].
fn samples_signal(
    rate: f64,
    omega: Vec<Vector3<f64>>,
    stride_average: bool,
    duration: Option<f64>,
    fs: Option<f64>,
) -> Result<Signal> {
    if omega.is_empty() {
        return Err(Error::signal("`samples.omega` is empty"));
    }
    stride_averaged(
        Signal::from_samples(rate, omega)?,
        stride_average,
        duration,
        fs,
    )
}

/// A recording as it is, or (`average`) its typical stride resynthesised
/// for `duration` (s, default 60) at `fs` (Hz, default 128).
fn stride_averaged(
    rec: Signal,
    average: bool,
    duration: Option<f64>,
    fs: Option<f64>,
) -> Result<Signal> {
    if !average {
        return Ok(rec);
    }
    typical_stride(&rec, &StrideOptions::default())?
        .model
        .synthesize(
            duration.unwrap_or(DEFAULT_DURATION),
            fs.unwrap_or(DEFAULT_FS),
        )
}

#[cfg(not(target_arch = "wasm32"))]
fn read_recording(path: &str, opts: &ImportOptions) -> Result<Signal> {
    Ok(super::import::import_file(std::path::Path::new(path), opts)?.signal)
}

#[cfg(target_arch = "wasm32")]
fn read_recording(path: &str, _opts: &ImportOptions) -> Result<Signal> {
    Err(Error::input(format!(
        "cannot read the file `{path}` in the browser; import its bytes with signal::import::import_bytes and pass the samples"
    )))
}
