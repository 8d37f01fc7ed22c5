//! The signal options shared by `simulate`, `require` and `compare`
//! (flattened into their arguments): `--omega`, `--signal gait:NAME` or `--csv FILE` with
//! its import options, and `--fs`. Each command gives the duration itself
//! (`simulate --duration`, `require --at`, `compare --duration`).
//!
//! ```text
//! gyrodrift compare --devices mpu-6050,bmi270 --signal gait:shank
//! gyrodrift require --target-deg 5 --at 60 --csv walk.csv --units dps
//! ```

use crate::args::vector3;
use anyhow::{Context, Result};
use gyrodrift::signal::import::{ColumnRef, GyroUnit, ImportOptions};
use gyrodrift::signal::SignalSource;
use std::path::PathBuf;

#[derive(clap::Args, Debug, Clone)]
pub struct SignalFlags {
    /// Constant angular velocity ω, rad/s (sensor frame).
    #[arg(long, value_name = "X,Y,Z", value_parser = vector3, allow_hyphen_values = true, conflicts_with_all = ["signal", "csv"])]
    omega: Option<[f64; 3]>,
    /// A built-in signal: gait:NAME (typical strides at 128 Hz by default).
    #[arg(long, value_name = "gait:NAME", conflicts_with = "csv")]
    signal: Option<String>,
    /// A recording (CSV/TSV/whitespace text), used sample for sample at its own rate
    /// (see `gyrodrift inspect FILE` for what is detected).
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// With --csv: the sensor whose gyro columns to use (files with several sensors).
    #[arg(long, value_name = "NAME", requires = "csv")]
    sensor: Option<String>,
    /// With --csv: gyro x, y, z columns by name or 1-based number.
    #[arg(long, value_name = "A,B,C", value_parser = crate::args::gyro_cols, requires = "csv")]
    gyro_cols: Option<[ColumnRef; 3]>,
    /// With --csv: gyro units of the file (rad/s, deg/s, mdps) when the header does not say.
    #[arg(long, value_name = "UNIT", requires = "csv")]
    units: Option<GyroUnit>,
    /// With --csv: the segment to use (1-based) when gaps longer than 0.1 s split the recording
    /// [default: the longest].
    #[arg(long, value_name = "N", requires = "csv")]
    segment: Option<usize>,
    /// With --csv: use the recording's typical stride (15 harmonics or more averaged over the
    /// steady strides), resynthesised at 128 Hz, instead of the samples.
    #[arg(long, requires = "csv")]
    stride_average: bool,
    /// Sampling rate, Hz [default: 128]. With --csv: the file's rate (when it has no time column).
    #[arg(long, value_name = "HZ", allow_hyphen_values = true)]
    pub fs: Option<f64>,
}

impl SignalFlags {
    /// The signal the flags name (as `simulate` builds it from the same flags).
    pub fn source(&self) -> Result<SignalSource> {
        if let Some(path) = &self.csv {
            let import = ImportOptions {
                sensor: self.sensor.clone(),
                gyro_cols: self.gyro_cols.clone(),
                units: self.units,
                fs: self.fs,
                segment: self.segment,
                time_col: None,
                accelerometer: false,
            };
            return Ok(SignalSource::Csv {
                path: path.display().to_string(),
                import,
                stride_average: self.stride_average,
            });
        }
        if let Some(s) = &self.signal {
            let names = gyrodrift::signal::gait::models::names()
                .iter()
                .map(|n| format!("gait:{n}"))
                .collect::<Vec<_>>()
                .join(", ");
            let name = s
                .strip_prefix("gait:")
                .with_context(|| format!("--signal `{s}`: expected gait:NAME ({names})"))?;
            gyrodrift::signal::gait::models::builtin(name)?;
            return Ok(SignalSource::Gait {
                model: name.to_string(),
            });
        }
        let omega = self
            .omega
            .context("give a signal: --omega X,Y,Z (rad/s), --signal gait:NAME or --csv FILE")?;
        Ok(SignalSource::Constant {
            omega: omega.into(),
        })
    }

    /// The world's vertical (up) in the sensor frame at t = 0 from the
    /// accelerometer (`simulate --vertical-from-acc`): a recording's mean
    /// accelerometer over its first still second, carried back to the first
    /// sample by its own rotation (`gyrodrift::signal::import::Accelerometer`;
    /// where it came from is printed to stderr), a built-in's shipped
    /// vertical at its typical stride's phase 0 (`Model::vertical`).
    pub fn vertical_from_acc(&self) -> Result<[f64; 3]> {
        let source = self.source()?;
        match source {
            SignalSource::Csv {
                path,
                mut import,
                stride_average,
            } => {
                if stride_average {
                    anyhow::bail!("--vertical-from-acc gives the vertical at the recording's first sample; with --stride-average the signal starts at the typical stride's phase 0 instead: give --vertical");
                }
                import.accelerometer = true;
                let im = gyrodrift::signal::import::import_file(std::path::Path::new(&path), &import)
                    .map_err(crate::args::flag_hint)?;
                let acc = im.report.accelerometer.expect("asked for");
                let v = acc.vertical().map_err(|e| e.in_file(path))?;
                eprintln!("vertical from the accelerometer: {}", acc.describe());
                Ok(v)
            }
            SignalSource::Gait { model } => {
                Ok(gyrodrift::signal::gait::models::vertical(&model)?)
            }
            _ => anyhow::bail!(
                "--vertical-from-acc needs --csv FILE (its accelerometer columns) or --signal gait:NAME (the model's vertical); with --omega give --vertical"
            ),
        }
    }

    /// Whether a signal flag (--omega, --signal or --csv) is given.
    pub fn given(&self) -> bool {
        self.omega.is_some() || self.signal.is_some() || self.csv.is_some()
    }

    /// Whether the signal is a recording (--csv).
    pub fn is_csv(&self) -> bool {
        self.csv.is_some()
    }

    /// Says on stderr that `duration` (s) is not used when the signal is a
    /// recording, which runs its whole length (a typical stride of one is
    /// repeated for the duration, so there it is used).
    pub fn warn_unused_duration(&self, duration: Option<f64>) {
        if let (Some(d), Some(path), false) = (duration, &self.csv, self.stride_average) {
            eprintln!(
                "warning: --duration {d} is not used: the recording {} runs its whole length (the duration is a synthetic signal's; --stride-average repeats the recording's typical stride for it)",
                path.display()
            );
        }
    }

    /// The scenario's fs from the flags (a recording keeps its own rate).
    pub fn scenario_fs(&self) -> Option<f64> {
        self.fs.filter(|_| self.csv.is_none())
    }
}
