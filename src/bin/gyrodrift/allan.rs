//! `gyrodrift allan`: the Allan deviation of a static recording (or of a
//! spec's simulated noise) with fitted N, B, K.
//!
//! Reading FILE: the library's CSV importer (`signal::import`), as
//! `simulate --csv` and the page read recordings: gyro columns found by
//! name (or `--gyro-cols`), units from the header (or `--units`), the rate
//! from a time column or rate line (or `--fs`); its warnings go to stderr.
//!
//! ```text
//! FILE ─► import_file ─► Signal (rad/s, fs) ─► allan::analyze ─► AllanReport (ADEV table, N, B, K)
//! --device NAME ─► preset GyroSpec ─► NoiseModel ─► static_output (simulated at rest) ─► allan::analyze
//! ```

use anyhow::{Context, Result};
use gyrodrift::allan::{analyze, AllanReport, Coefficient, NoiseFit, DEFAULT_CONFIDENCE};
use gyrodrift::noise::{presets, spec::GyroSpec, static_output};
use gyrodrift::signal::import::{import_file, ColumnRef, GyroUnit, ImportOptions};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct AllanArgs {
    /// Static recording (any layout the CSV importer reads: see `gyrodrift inspect FILE`).
    #[arg(value_name = "FILE", required_unless_present = "device")]
    file: Option<PathBuf>,
    /// Sampling rate, Hz: of FILE when it has neither a time column nor a rate line, and of the simulated noise.
    #[arg(long, value_name = "HZ")]
    fs: Option<f64>,
    /// Gyro units of FILE (rad/s, deg/s, dps, mdps) when its header does not say.
    #[arg(long, visible_alias = "unit", value_name = "UNIT", requires = "file")]
    units: Option<GyroUnit>,
    /// Gyro x, y, z columns of FILE by name or 1-based number, e.g. 2,3,4 [default: found by name].
    #[arg(long, visible_alias = "columns", value_name = "A,B,C", value_parser = crate::args::gyro_cols, requires = "file")]
    gyro_cols: Option<[ColumnRef; 3]>,
    /// Sensor of FILE whose gyro columns to use, for files with several sensors.
    #[arg(long, value_name = "NAME", requires = "file")]
    sensor: Option<String>,
    /// Instead of FILE: simulate the noise of a device preset at rest.
    #[arg(long, value_name = "NAME", conflicts_with = "file")]
    device: Option<String>,
    /// Duration of the simulated noise, s.
    #[arg(long, value_name = "S", default_value_t = 7200.0)]
    duration: f64,
    /// Seed of the simulated noise.
    #[arg(long, value_name = "S", default_value_t = 1)]
    seed: u64,
    /// Two-sided confidence of the intervals.
    #[arg(long, value_name = "C", default_value_t = DEFAULT_CONFIDENCE)]
    confidence: f64,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

/// A single-axis recording: every line (but `#` comments and blanks) one
/// number, in `units` (rad/s when not given). The importer wants x, y and
/// z; Allan deviation is often taken of one axis. `None` for anything else.
fn one_axis(path: &PathBuf, units: Option<GyroUnit>) -> Result<Option<Vec<[f64; 3]>>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let scale = units.unwrap_or(GyroUnit::RadPerS).to_rad_per_s();
    let mut out = Vec::new();
    for line in text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
    {
        match line.parse::<f64>() {
            Ok(v) if v.is_finite() => out.push([v * scale, 0.0, 0.0]),
            _ => return Ok(None),
        }
    }
    Ok(if out.is_empty() { None } else { Some(out) })
}

fn print_report(r: &AllanReport, axes: usize, label: &str) {
    println!(
        "Allan deviation of {label}: {} samples at {} Hz ({:.0} s)",
        r.samples,
        r.fs,
        r.samples as f64 / r.fs
    );
    let conf = r
        .axes
        .first()
        .map_or(DEFAULT_CONFIDENCE, |a| a.adev.confidence);
    for ax in r.axes.iter().take(axes) {
        println!(
            "\naxis {}  (ADEV and its {:.1} % interval, °/h)",
            ax.axis,
            conf * 100.0
        );
        println!(
            "{:>10} {:>9} {:>12} {:>12} {:>12} {:>10} {:>3}",
            "τ (s)", "m", "ADEV rad/s", "ADEV °/h", "interval °/h", "edf", "α"
        );
        let h = 180.0 / std::f64::consts::PI * 3600.0;
        for p in &ax.adev.points {
            println!(
                "{:>10.3} {:>9} {:>12.4e} {:>12.4} {:>5.3}–{:<6.3} {:>10.1} {:>3}",
                p.tau,
                p.m,
                p.adev,
                p.adev * h,
                p.ci_low * h,
                p.ci_high * h,
                p.edf,
                p.alpha
            );
        }
        print_fit(&ax.fit);
    }
    for w in &r.warnings {
        println!("\nwarning: {}", w.message);
    }
}

/// N, B (with its floor and convention), K with their intervals, and the fit's warnings.
fn print_fit(fit: &NoiseFit) {
    println!(
        "\n  fitted, with {:.0} % intervals:",
        fit.confidence * 100.0
    );
    let show = |name: &str, c: &Option<Coefficient>| {
        match c {
        Some(c) => println!(
            "  {name} = {:.4} {}  [{:.4}, {:.4}]  = {:.4e} {}   (τ = {:.3}…{:.1} s, {:.1} degrees of freedom)",
            c.datasheet,
            c.datasheet_unit,
            c.datasheet_interval[0],
            c.datasheet_interval[1],
            c.value,
            c.unit,
            c.tau_range[0],
            c.tau_range[1],
            c.edf
        ),
        None => println!("  {name}: not identified"),
    }
    };
    show("N (angle random walk, −½ line at τ = 1 s)", &fit.n);
    show("B (bias instability, floor / 0.664)     ", &fit.b);
    show("  floor (ADEV at the flat part, 0.664·B)", &fit.floor);
    show("K (rate random walk, +½ line at τ = 3 s)", &fit.k);
    if !fit.convention.is_empty() {
        println!("  convention: {}", fit.convention);
    }
    for w in &fit.warnings {
        println!("  warning: {}", w.message);
    }
}

pub fn main(a: AllanArgs) -> Result<()> {
    let (samples, fs, axes, label) = match (&a.file, &a.device) {
        (Some(path), _) => match one_axis(path, a.units)? {
            Some(s) => (
                s,
                a.fs.context("give --fs HZ, the sampling rate of FILE (one number per line)")?,
                1,
                path.display().to_string(),
            ),
            None => {
                let opts = ImportOptions {
                    sensor: a.sensor.clone(),
                    gyro_cols: a.gyro_cols.clone(),
                    units: a.units,
                    fs: a.fs,
                    ..Default::default()
                };
                let im = import_file(path, &opts).map_err(crate::args::flag_hint)?;
                for w in &im.report.warnings {
                    eprintln!("warning: {w}");
                }
                let s: Vec<[f64; 3]> = im
                    .signal
                    .samples()
                    .iter()
                    .map(|w| [w.x, w.y, w.z])
                    .collect();
                (s, im.signal.fs(), 3, path.display().to_string())
            }
        },
        (None, Some(name)) => {
            let p = presets::get(name)?;
            let fs = a.fs.unwrap_or(100.0);
            // The preset as every front end simulates it (its default calibration).
            let spec = presets::with_overrides(name, None, presets::Calibration::default())?;
            let model = GyroSpec::convert(&spec, fs)?.model;
            let n = gyrodrift::signal::stored_sample_count(a.duration, fs)?;
            let s = static_output(&model, fs, n, a.seed, 0)?;
            (
                s,
                fs,
                3,
                format!("{}'s simulated noise at rest (seed {})", p.name, a.seed),
            )
        }
        (None, None) => anyhow::bail!("give FILE or --device NAME"),
    };
    let mut r = analyze(&samples, fs, a.confidence)?;
    r.axes.truncate(axes.max(1));
    if a.json {
        println!("{}", serde_json::to_string_pretty(&r).expect("json"));
    } else {
        print_report(&r, axes, &label);
    }
    Ok(())
}
