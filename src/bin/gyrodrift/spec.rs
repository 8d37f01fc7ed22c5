//! `gyrodrift spec`: a device preset or free datasheet figures converted to
//! the simulation's noise model at a sampling rate, with every step shown.

use super::spec_formats;
use anyhow::{Context, Result};
use gyrodrift::noise::formats::{Format, Read};
use gyrodrift::noise::presets::{self, Calibration, Preset};
use gyrodrift::noise::spec::{BiasCapture, Conversion, DensityReading, GyroSpec};
use gyrodrift::noise::units::Quantity;
use serde_json::json;
use std::path::PathBuf;

#[derive(clap::Args)]
#[command(
    after_help = "Figures take their unit, written with or without a space: 0.005dps/rtHz, '0.005 °/s/√Hz', \
5mdps/rtHz, 0.3deg/rth, 8deg/h, 3%, 16.4LSB/(deg/s), 8.75mdps/LSB, 2000dps. ASCII spellings: deg for °, rt or sqrt \
for √, dps for °/s; a decimal comma reads as a point (0,005dps/rtHz). With --device the flags override the preset's \
figures, and the preset is calibrated by a 5 s bias capture at rest unless --uncalibrated or a capture is given. \
Figures far outside what datasheets give are warned about, with the usual range."
)]
pub struct SpecArgs {
    /// A device preset (see --list), e.g. mpu-6050.
    #[arg(long, value_name = "NAME")]
    device: Option<String>,
    /// With --device: no bias capture, the datasheet's zero-rate offset as is
    /// [default: a 5 s bias capture at rest].
    #[arg(long, requires = "device", conflicts_with_all = ["capture", "capture_samples"])]
    uncalibrated: bool,
    /// List the device presets.
    #[arg(long)]
    list: bool,
    /// A GyroSpec JSON file.
    #[arg(long, value_name = "FILE", conflicts_with = "device")]
    file: Option<PathBuf>,
    /// Sampling rate of the conversion, Hz [default: the file's rate with
    /// --from-format, else 128].
    #[arg(long, value_name = "HZ")]
    fs: Option<f64>,
    /// Rate noise density ND, e.g. 0.005dps/rtHz.
    #[arg(long, value_name = "Q")]
    nd: Option<Quantity>,
    /// Read ND as a one-sided density (Analog Devices: ARW = ND·60/√2).
    #[arg(long)]
    one_sided: bool,
    /// Angle random walk, e.g. 0.3deg/rth (wins over --nd).
    #[arg(long, value_name = "Q")]
    arw: Option<Quantity>,
    /// Bias instability B, e.g. 8deg/h.
    #[arg(long, value_name = "Q")]
    bi: Option<Quantity>,
    /// Correlation time τ of the Gauss–Markov bias, e.g. 100s [default: 100 s].
    #[arg(long, value_name = "Q")]
    tau: Option<Quantity>,
    /// Rate random walk K, e.g. 2deg/h/rth (used without --bi).
    #[arg(long, value_name = "Q")]
    rrw: Option<Quantity>,
    /// Bias capture of N samples at --fs → residual bias drawn per run.
    #[arg(long, value_name = "N", conflicts_with = "capture")]
    capture_samples: Option<u64>,
    /// Bias capture of a duration, e.g. 5s.
    #[arg(long, value_name = "Q")]
    capture: Option<Quantity>,
    /// Zero-rate offset, e.g. 20dps (used without a bias capture).
    #[arg(long, value_name = "Q")]
    zro: Option<Quantity>,
    /// Sensitivity tolerance, e.g. 3%.
    #[arg(long, value_name = "Q")]
    sens_tol: Option<Quantity>,
    /// Cross-axis sensitivity, e.g. 2% (or a misalignment angle, 0.25deg).
    #[arg(long, value_name = "Q")]
    cross_axis: Option<Quantity>,
    /// Resolution, e.g. 16.4LSB/(deg/s) or 8.75mdps/LSB.
    #[arg(long, value_name = "Q")]
    resolution: Option<Quantity>,
    /// Full scale, e.g. 2000dps.
    #[arg(long, value_name = "Q")]
    full_scale: Option<Quantity>,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
    /// Write the noise in another tool's format instead: kalibr (also
    /// OpenVINS), vins, orbslam3, matlab, gnss-ins-sim.
    #[arg(long, value_name = "FORMAT", value_parser = spec_formats::parse_format, conflicts_with = "json")]
    format: Option<Format>,
    /// Read the figures from FILE, written in FORMAT (kalibr, vins,
    /// orbslam3, matlab, gnss-ins-sim); flags override them.
    #[arg(long, num_args = 2, value_names = ["FORMAT", "FILE"], conflicts_with_all = ["device", "file"])]
    from_format: Option<Vec<String>>,
}

/// Sampling rate of a conversion without --fs or a file's rate, Hz.
const DEFAULT_SPEC_FS: f64 = 128.0;

fn overlay(a: &SpecArgs, mut s: GyroSpec) -> GyroSpec {
    fn set(dst: &mut Option<Quantity>, src: &Option<Quantity>) {
        if src.is_some() {
            dst.clone_from(src);
        }
    }
    set(&mut s.noise_density, &a.nd);
    set(&mut s.angle_random_walk, &a.arw);
    set(&mut s.bias_instability, &a.bi);
    set(&mut s.correlation_time, &a.tau);
    set(&mut s.rate_random_walk, &a.rrw);
    set(&mut s.zero_rate_offset, &a.zro);
    set(&mut s.sensitivity_tolerance, &a.sens_tol);
    set(&mut s.cross_axis, &a.cross_axis);
    set(&mut s.resolution, &a.resolution);
    set(&mut s.full_scale, &a.full_scale);
    if a.one_sided {
        s.density_reading = DensityReading::OneSided;
    }
    if a.capture_samples.is_some() || a.capture.is_some() {
        s.bias_capture = Some(BiasCapture {
            samples: a.capture_samples,
            duration: a.capture.clone(),
        });
    }
    s
}

fn list(json: bool) {
    let all = presets::all();
    if json {
        println!("{}", serde_json::to_string_pretty(&all).expect("json"));
        return;
    }
    println!("{:<18} {:<44} source, revision", "device", "name");
    for p in all {
        println!("{:<18} {:<44} {}, {}", p.id, p.name, p.source, p.revision);
    }
}

pub fn main(a: SpecArgs) -> Result<()> {
    if a.list {
        list(a.json);
        return Ok(());
    }
    let preset: Option<Preset> = match &a.device {
        Some(name) => Some(presets::get(name)?),
        None => None,
    };
    let calibration = crate::args::calibration(a.uncalibrated);
    let from = from_format(&a)?;
    let spec = match (&preset, &a.file) {
        (None, None) if from.is_some() => overlay(&a, from.as_ref().expect("some").2.spec.clone()),
        (Some(p), _) => {
            let flags = overlay(&a, GyroSpec::default());
            presets::with_overrides(&p.id, Some(&flags), calibration)?
        }
        (None, Some(path)) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("cannot read {}", path.display()))?;
            overlay(
                &a,
                GyroSpec::from_json(&text).with_context(|| path.display().to_string())?,
            )
        }
        (None, None) => overlay(&a, GyroSpec::default()),
    };
    if spec == GyroSpec::default() {
        anyhow::bail!("give --device NAME (see --list), --file SPEC.json or datasheet figures (--nd, --bi, …; see --help)");
    }
    let fs =
        a.fs.or(from.as_ref().and_then(|f| f.2.fs))
            .unwrap_or(DEFAULT_SPEC_FS);
    let c = spec.convert(fs)?;
    if let Some(format) = a.format {
        return spec_formats::print(format, &c);
    }
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&json!({
                "preset": preset,
                "calibration": preset.as_ref().map(|_| calibration),
                "read": from.as_ref().map(|(f, file, r)| json!({
                    "format": f, "file": file, "fs": r.fs, "notes": r.notes,
                })),
                "conversion": c,
            }))
            .expect("json")
        );
        return Ok(());
    }
    if let Some((f, file, r)) = &from {
        spec_formats::print_read(*f, file, r);
    }
    print_text(preset.as_ref(), calibration, &spec, &c, fs);
    Ok(())
}

/// The file of `--from-format FORMAT FILE`, read: (format, file, figures).
fn from_format(a: &SpecArgs) -> Result<Option<(Format, PathBuf, Read)>> {
    let Some([format, file]) = a.from_format.as_deref() else {
        return Ok(None);
    };
    let format = spec_formats::parse_format(format)
        .map_err(|e| anyhow::anyhow!("--from-format: `{format}` {e}"))?;
    let file = PathBuf::from(file);
    let read = spec_formats::read_file(format, &file)?;
    Ok(Some((format, file, read)))
}

/// The conversion as text: the preset and its calibration, the figures,
/// every conversion line, what is missing, notes and warnings, the model.
fn print_text(
    preset: Option<&Preset>,
    calibration: Calibration,
    spec: &GyroSpec,
    c: &Conversion,
    fs: f64, // Hz
) {
    if let Some(p) = preset {
        println!(
            "{} ({})\nsource: {}, {}",
            p.name, p.id, p.source, p.revision
        );
        for n in &p.notes {
            println!("  note: {n}");
        }
        println!("calibration: {}\n", calibration.describe());
    }
    println!("datasheet figures:");
    let v = serde_json::to_value(spec).expect("json");
    for (k, x) in v.as_object().expect("object") {
        println!("  {k:<22} {}", x.to_string().trim_matches('"'));
    }
    println!("\nconversion at fs = {fs} Hz:");
    for l in &c.lines {
        println!(
            "  {:<52} {:>14.6e} {:<12} {}",
            l.name, l.value, l.unit, l.note
        );
    }
    if !c.missing.is_empty() {
        println!(
            "\nmissing (left error-free; give them to include them): {}",
            c.missing.join(", ")
        );
    }
    for n in &c.notes {
        println!("note: {n}");
    }
    for w in &c.warnings {
        println!("warning: {}: {}", w.field, w.message);
    }
    println!(
        "\nnoise model (simulation units, scenario JSON \"noise\"):\n{}",
        serde_json::to_string_pretty(&c.model).expect("json")
    );
}
