//! `gyrodrift signal`: writes a signal's samples and the paper's Fig. 2
//! quantities (mean and peak-to-peak |ω|, the direction centroid and its
//! norm), so a built-in signal can be checked or reused.
//!
//! ```text
//! gyrodrift signal gait:shank --format csv > shank.csv      # t,wx,wy,wz (s, rad/s); quantities on stderr
//! gyrodrift signal --csv walk.txt --csv-fs 100 --stride-average --format json
//! ```
//!
//! A typical stride (built-in or `--stride-average`) is synthesised for
//! `--duration` at `--fs` and its quantities are over one stride; a
//! recording used as is keeps its rate and its quantities are over all of it.

use anyhow::{Context, Result};
use gyrodrift::signal::gait::{models, typical_stride, HarmonicModel, StrideOptions, StrideShape};
use gyrodrift::signal::import::{import_file, ImportOptions};
use gyrodrift::signal::{Signal, DEFAULT_DURATION, DEFAULT_FS};
use std::io::Write;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct SignalArgs {
    /// A built-in signal: gait:NAME (gait:lower-back, gait:foot, gait:shank, gait:lumbar).
    #[arg(
        value_name = "gait:NAME",
        required_unless_present = "csv",
        conflicts_with = "csv"
    )]
    name: Option<String>,
    /// A recording (CSV/TSV/whitespace text) instead of a built-in signal.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// With --csv: the file's sampling rate, Hz (when it has no time column or rate line).
    #[arg(long, value_name = "HZ", requires = "csv")]
    csv_fs: Option<f64>,
    /// With --csv: the recording's typical stride, synthesised for --duration at --fs.
    #[arg(long, requires = "csv")]
    stride_average: bool,
    /// Duration of a synthesised stride signal, s [default: 60].
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    duration: Option<f64>,
    /// Sampling rate of a synthesised stride signal, Hz [default: 128].
    #[arg(long, value_name = "HZ", allow_hyphen_values = true)]
    fs: Option<f64>,
    /// csv: columns t,wx,wy,wz (s, rad/s), the quantities on stderr; json: one object with both.
    #[arg(long, value_enum, default_value = "csv")]
    format: Format,
    /// Write here instead of standard output.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
}

#[derive(clap::ValueEnum, Clone, Copy, PartialEq)]
enum Format {
    Csv,
    Json,
}

/// The signal, its name and its Fig. 2 quantities.
fn build(a: &SignalArgs) -> Result<(String, Signal, StrideShape)> {
    let (duration, fs) = (
        a.duration.unwrap_or(DEFAULT_DURATION),
        a.fs.unwrap_or(DEFAULT_FS),
    );
    let model: HarmonicModel;
    let name;
    if let Some(path) = &a.csv {
        let opts = ImportOptions {
            fs: a.csv_fs,
            ..ImportOptions::default()
        };
        let rec = import_file(path, &opts)
            .map_err(crate::args::flag_hint)?
            .signal;
        name = path.display().to_string();
        if !a.stride_average {
            if a.duration.is_some() || a.fs.is_some() {
                anyhow::bail!("--duration and --fs apply to a typical stride: add --stride-average, or leave them out to write the recording as is");
            }
            let shape = StrideShape::of(rec.samples());
            return Ok((name, rec, shape));
        }
        model = typical_stride(&rec, &StrideOptions::default())?.model;
    } else {
        let s = a.name.as_deref().expect("clap requires NAME or --csv");
        let m = s.strip_prefix("gait:").with_context(|| {
            format!("`{s}`: expected gait:NAME ({})", models::names().join(", "))
        })?;
        model = models::builtin(m)?;
        name = s.to_string();
    }
    let sig = model.synthesize(duration, fs)?;
    Ok((name, sig, model.shape()))
}

fn csv(sig: &Signal, w: &mut dyn Write) -> std::io::Result<()> {
    writeln!(w, "t,wx,wy,wz")?;
    for (k, v) in sig.iter().enumerate() {
        writeln!(w, "{},{},{},{}", k as f64 / sig.fs(), v.x, v.y, v.z)?;
    }
    Ok(())
}

fn json(name: &str, sig: &Signal, shape: &StrideShape) -> String {
    let samples: Vec<[f64; 4]> = sig
        .iter()
        .enumerate()
        .map(|(k, v)| [k as f64 / sig.fs(), v.x, v.y, v.z])
        .collect();
    serde_json::to_string(&serde_json::json!({
        "signal": name,
        "fs": sig.fs(),
        "duration": sig.duration(),
        "fig2": shape,
        "units": {"fs": "Hz", "duration": "s", "t": "s", "w": "rad/s",
                  "mean_magnitude": "rad/s", "peak_to_peak_magnitude": "rad/s"},
        "columns": ["t", "wx", "wy", "wz"],
        "samples": samples,
    }))
    .expect("json")
}

pub fn main(a: SignalArgs) -> Result<()> {
    let (name, sig, shape) = build(&a)?;
    let mut sink: Box<dyn Write> = match &a.out {
        Some(p) => Box::new(std::io::BufWriter::new(
            std::fs::File::create(p).with_context(|| format!("cannot write {}", p.display()))?,
        )),
        None => Box::new(std::io::BufWriter::new(std::io::stdout().lock())),
    };
    match a.format {
        Format::Csv => {
            csv(&sig, &mut sink)?;
            let c = shape.centroid;
            eprintln!(
                "{name}: {} samples at {} Hz ({} s); mean |ω| {:.4} rad/s, peak-to-peak |ω| {:.4} rad/s, \
                 direction centroid ({:.4}, {:.4}, {:.4}), norm {:.4}",
                sig.len(), sig.fs(), sig.duration(), shape.mean_magnitude,
                shape.peak_to_peak_magnitude, c[0], c[1], c[2], shape.centroid_norm
            );
        }
        Format::Json => writeln!(sink, "{}", json(&name, &sig, &shape))?,
    }
    sink.flush()?;
    Ok(())
}
