//! `gyrodrift allan`: the Allan deviation of a static recording (or of a
//! spec's simulated noise) with fitted N, B, K.
//!
//! Reading FILE: a plain text file of gyro samples, one sample per line, 1 or 3
//! numbers separated by commas, spaces or tabs (lines starting with `#` and a
//! non-numeric first line are skipped), at `--fs`. This small reader stands in
//! until the CSV importer (issue 3) lands in main.

use gyrodrift::allan::{analyze, AllanReport, DEFAULT_CONFIDENCE};
use gyrodrift::noise::units::{Dimension, Quantity};
use gyrodrift::noise::{presets, spec::GyroSpec, static_output};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct AllanArgs {
    /// Static recording: one sample per line, 1 or 3 columns (see --columns), at --fs.
    #[arg(value_name = "FILE", required_unless_present = "device")]
    file: Option<PathBuf>,
    /// Sampling rate of FILE, Hz (and of the simulated noise).
    #[arg(long, value_name = "HZ")]
    fs: Option<f64>,
    /// Unit of the samples in FILE, e.g. rad/s, dps, mdps.
    #[arg(long, value_name = "UNIT", default_value = "rad/s")]
    unit: String,
    /// Columns holding x[,y,z] (1-based), e.g. 2,3,4 [default: all, when 1 or 3].
    #[arg(long, value_name = "A,B,C", value_delimiter = ',')]
    columns: Option<Vec<usize>>,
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

/// Reads FILE's samples (rad/s after `scale`); errors name the line and column.
fn read_samples(path: &PathBuf, columns: &Option<Vec<usize>>, unit: &str, scale: f64) -> Result<(Vec<[f64; 3]>, usize), String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let mut out = Vec::new();
    let mut width = None;
    let mut first = true;
    for (i, line) in text.lines().enumerate() {
        let t = line.trim();
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = t.split(|c: char| c == ',' || c.is_whitespace()).filter(|f| !f.is_empty()).collect();
        let nums: Vec<Result<f64, usize>> =
            fields.iter().enumerate().map(|(j, f)| f.parse::<f64>().map_err(|_| j + 1)).collect();
        if first && nums.iter().all(|n| n.is_err()) {
            first = false; // a header line
            continue;
        }
        first = false;
        let pick: Vec<usize> = match columns {
            Some(c) => c.clone(),
            None => match fields.len() {
                1 => vec![1],
                3 => vec![1, 2, 3],
                n => {
                    return Err(format!(
                        "{} line {}: {n} columns; give --columns A,B,C (1-based) for the gyro's x, y, z (or one column)",
                        path.display(),
                        i + 1
                    ))
                }
            },
        };
        if pick.len() != 1 && pick.len() != 3 {
            return Err(format!("--columns: expected 1 or 3 column numbers, got {}", pick.len()));
        }
        if *width.get_or_insert(pick.len()) != pick.len() {
            return Err(format!("{} line {}: column count changed", path.display(), i + 1));
        }
        let mut s = [0.0; 3];
        for (k, c) in pick.iter().enumerate() {
            let v = match nums.get(c.wrapping_sub(1)) {
                Some(Ok(v)) if v.is_finite() => *v,
                Some(_) => {
                    return Err(format!(
                        "{} line {}, column {c}: `{}` is not a finite number (expected a rate in {unit})",
                        path.display(),
                        i + 1,
                        fields[c - 1],
                    ))
                }
                None => return Err(format!("{} line {}: no column {c} (the line has {})", path.display(), i + 1, fields.len())),
            };
            s[k] = v * scale;
        }
        out.push(s);
    }
    Ok((out, width.unwrap_or(0)))
}

fn print_report(r: &AllanReport, axes: usize, label: &str) {
    println!("Allan deviation of {label}: {} samples at {} Hz ({:.0} s)", r.samples, r.fs, r.samples as f64 / r.fs);
    let conf = r.axes.first().map_or(DEFAULT_CONFIDENCE, |a| a.adev.confidence);
    for ax in r.axes.iter().take(axes) {
        println!("\naxis {}  (ADEV and its {:.1} % interval, °/h)", ax.axis, conf * 100.0);
        println!("{:>10} {:>9} {:>12} {:>12} {:>12} {:>10} {:>3}", "τ (s)", "m", "ADEV rad/s", "ADEV °/h", "interval °/h", "edf", "α");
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
        let show = |name: &str, c: &Option<gyrodrift::allan::Coefficient>| match c {
            Some(c) => println!(
                "  {name} = {:.4} {} = {:.4e} {}   (fitted on τ = {:.3}…{:.1} s)",
                c.datasheet, c.datasheet_unit, c.value, c.unit, c.tau_range[0], c.tau_range[1]
            ),
            None => println!("  {name}: not identified"),
        };
        show("N (angle random walk, −½ line at τ = 1 s)", &ax.fit.n);
        show("B (bias instability, floor / 0.664)     ", &ax.fit.b);
        show("K (rate random walk, +½ line at τ = 3 s)", &ax.fit.k);
    }
}

pub fn main(a: AllanArgs) -> Result<(), String> {
    let (samples, fs, axes, label) = match (&a.file, &a.device) {
        (Some(path), _) => {
            let fs = a.fs.ok_or("give --fs HZ, the sampling rate of FILE")?;
            let scale = Quantity::new(1.0, &a.unit).si(&[Dimension::Rate]).map_err(|e| format!("--unit: {e}"))?.si;
            let (s, width) = read_samples(path, &a.columns, &a.unit, scale)?;
            (s, fs, width, path.display().to_string())
        }
        (None, Some(name)) => {
            let p = presets::get(name).map_err(|e| e.to_string())?;
            let fs = a.fs.unwrap_or(100.0);
            let model = GyroSpec::convert(&p.spec, fs).map_err(|e| e.to_string())?.model;
            let n = gyrodrift::signal::sample_count(a.duration, fs).map_err(|e| e.to_string())?;
            let s = static_output(&model, fs, n, a.seed, 0).map_err(|e| e.to_string())?;
            (s, fs, 3, format!("{}'s simulated noise at rest (seed {})", p.name, a.seed))
        }
        (None, None) => return Err("give FILE or --device NAME".into()),
    };
    let mut r = analyze(&samples, fs, a.confidence).map_err(|e| e.to_string())?;
    r.axes.truncate(axes.max(1));
    if a.json {
        println!("{}", serde_json::to_string_pretty(&r).expect("json"));
    } else {
        print_report(&r, axes, &label);
    }
    Ok(())
}
