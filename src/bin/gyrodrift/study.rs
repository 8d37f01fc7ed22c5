//! `gyrodrift study NAME`: one of the library's studies (levels, sphere,
//! magnitude, mounting, rate, budget) from flags or a parameter JSON file,
//! printed as JSON (`--json`), as CSV rows (`--csv`) or as a short summary.

use crate::args::{per_axis, vector3};
use anyhow::{Context, Result};
use gyrodrift::noise::NoiseKind;
use gyrodrift::study::{self, BiReading, JobOutput, Overrides, Plan, Reduced, SignalSpec};
use gyrodrift::Scenario;
use indicatif::{ProgressBar, ProgressStyle};
use nalgebra::Vector3;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Duration;

#[derive(clap::Args)]
#[command(
    after_help = "Units: rad/s, s, Hz, fractions; results in degrees. Levels of the sphere and \
magnitude studies are the paper's largest: RB |b| = 0.004 rad/s, SF 2.5 %, WN σ = 0.05 rad/s per sample, \
BI 0.002 (rate random walk K in rad/s/√s unless --bi step). --params FILE gives every parameter as JSON \
(the library's study::NAME::Params); flags then override."
)]
pub struct StudyArgs {
    /// The study: levels, sphere, magnitude, mounting, rate, budget or paper.
    #[arg(value_parser = study_name)]
    name: String,
    /// Study parameters as JSON (fields of study::NAME::Params; missing fields take defaults).
    #[arg(long, value_name = "FILE")]
    params: Option<PathBuf>,
    /// Signal: a scenario JSON file whose signal (and duration, fs) is used.
    #[arg(long, value_name = "FILE", conflicts_with = "omega")]
    scenario: Option<PathBuf>,
    /// Signal: a constant ω, rad/s.
    #[arg(long, value_name = "X,Y,Z", value_parser = vector3, allow_hyphen_values = true)]
    omega: Option<[f64; 3]>,
    /// Duration of synthetic signals, s.
    #[arg(long, value_name = "S")]
    duration: Option<f64>,
    /// Sampling rate of synthetic signals, Hz.
    #[arg(long, value_name = "HZ")]
    fs: Option<f64>,
    /// Error types, comma-separated: rb, sf, wn, bi.
    #[arg(long, value_name = "LIST", value_delimiter = ',', value_parser = kind)]
    kinds: Option<Vec<NoiseKind>>,
    /// Residual-bias direction (sensor frame).
    #[arg(long, value_name = "X,Y,Z", value_parser = vector3, allow_hyphen_values = true)]
    bias_direction: Option<[f64; 3]>,
    /// Residual-bias magnitude for `mounting`, rad/s.
    #[arg(long, value_name = "RAD_S")]
    bias: Option<f64>,
    /// |ω| for `sphere`, rad/s.
    #[arg(long, value_name = "RAD_S")]
    magnitude: Option<f64>,
    /// |ω| values for `magnitude`, rad/s, comma-separated.
    #[arg(long, value_name = "LIST", value_delimiter = ',')]
    magnitudes: Option<Vec<f64>>,
    /// β values (angle ω–b) for `magnitude`, degrees, comma-separated.
    #[arg(long, value_name = "LIST", value_delimiter = ',')]
    betas: Option<Vec<f64>>,
    /// Sampling rates for `rate`, Hz, comma-separated.
    #[arg(long, value_name = "LIST", value_delimiter = ',')]
    rates: Option<Vec<f64>>,
    /// Polar ring spacing of sphere grids, degrees.
    #[arg(long, value_name = "DEG")]
    ring_step: Option<f64>,
    /// Azimuth spacing on the equator of sphere grids, degrees.
    #[arg(long, value_name = "DEG")]
    equator_step: Option<f64>,
    /// How the bias-instability level is read: rrw (K, rad/s/√s) or step (per sample).
    #[arg(long, value_name = "READING", value_parser = bi_reading)]
    bi: Option<BiReading>,
    /// White-noise σ per sample for `budget`, rad/s (its other parts: --help of the library's budget::Params).
    #[arg(long, value_name = "SIGMA", value_parser = per_axis)]
    wn: Option<[f64; 3]>,
    #[command(flatten)]
    run: crate::args::RunArgs,
    /// Print the whole table as JSON.
    #[arg(long, conflicts_with = "csv")]
    json: bool,
    /// Print the rows as CSV.
    #[arg(long)]
    csv: bool,
}

fn kind(s: &str) -> Result<NoiseKind, String> {
    NoiseKind::ALL
        .into_iter()
        .find(|k| k.code() == s.trim())
        .ok_or_else(|| format!("`{s}` is not an error type; expected rb, sf, wn or bi"))
}

fn bi_reading(s: &str) -> Result<BiReading, String> {
    match s {
        "rrw" | "rate_random_walk" => Ok(BiReading::RateRandomWalk),
        "step" => Ok(BiReading::Step),
        _ => Err(format!("`{s}`: expected rrw or step")),
    }
}

/// Runs `plan` on `threads` threads with a progress bar on a terminal.
pub fn run_with_progress(plan: &Plan, threads: usize, label: &str) -> Result<Vec<JobOutput>> {
    let total: u64 = plan.jobs.iter().map(|j| j.effective_runs()).sum();
    let done = AtomicU64::new(0);
    let bar = if std::io::stderr().is_terminal() {
        let b = ProgressBar::new(total);
        b.set_style(
            ProgressStyle::with_template("{prefix} [{bar:40}] {pos}/{len} runs {eta}")
                .expect("template")
                .progress_chars("=> "),
        );
        b.set_prefix(label.to_string());
        b
    } else {
        ProgressBar::hidden()
    };
    let out = std::thread::scope(|s| {
        let h = s.spawn(|| study::run_plan(plan, threads, &done));
        while !h.is_finished() {
            bar.set_position(done.load(Ordering::Relaxed));
            std::thread::sleep(Duration::from_millis(100));
        }
        h.join().expect("study thread")
    });
    bar.finish_and_clear();
    Ok(out?)
}

fn study_name(s: &str) -> Result<String, String> {
    let names = study::names();
    match names.iter().find(|(n, _)| *n == s) {
        Some(_) => Ok(s.to_string()),
        None => Err(format!(
            "expected one of {}",
            names.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ")
        )),
    }
}

/// Reads a JSON file (study parameters, a scenario).
pub fn read_json(path: &Path) -> Result<serde_json::Value> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    serde_json::from_str(&text).with_context(|| format!("{} is not JSON", path.display()))
}

/// The signal the flags give, if any: a scenario's signal or a constant ω.
fn signal(a: &StudyArgs) -> Result<Option<SignalSpec>> {
    if let Some(path) = &a.scenario {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        let sc = Scenario::from_json(&text).with_context(|| path.display().to_string())?;
        let name = path
            .file_stem()
            .map_or("scenario".into(), |s| s.to_string_lossy().to_string());
        return Ok(Some(SignalSpec {
            name,
            source: sc.signal,
            duration: sc.duration,
            fs: sc.fs,
        }));
    }
    Ok(a.omega.map(|w| {
        SignalSpec::constant(
            format!("constant ({}, {}, {}) rad/s", w[0], w[1], w[2]),
            w.into(),
            a.duration.unwrap_or(60.0),
            a.fs.unwrap_or(128.0),
        )
    }))
}

fn overrides(a: &StudyArgs) -> Result<Overrides> {
    Ok(Overrides {
        signal: signal(a)?,
        duration: a.duration,
        fs: a.fs,
        kinds: a.kinds.clone(),
        bias_direction: a.bias_direction.map(Vector3::from),
        bias_magnitude: a.bias,
        magnitude: a.magnitude,
        magnitudes: a.magnitudes.clone(),
        betas_deg: a.betas.clone(),
        rates: a.rates.clone(),
        ring_step_deg: a.ring_step,
        equator_step_deg: a.equator_step,
        bi: a.bi,
        white_noise: a.wn,
        runs: a.run.runs,
        seed: a.run.seed,
    })
}

fn print(a: &StudyArgs, r: &Reduced) -> Result<()> {
    if a.json {
        println!("{}", serde_json::to_string_pretty(&r.table)?);
    } else if a.csv {
        print!("{}", r.csv);
    } else {
        println!("{}", serde_json::to_string_pretty(&r.summary)?);
        let rows = r.csv.lines().count().saturating_sub(1);
        eprintln!("({rows} rows; --csv for the rows, --json for everything)");
    }
    Ok(())
}

pub fn main(a: StudyArgs) -> Result<()> {
    let params = a.params.as_deref().map(read_json).transpose()?;
    let s = study::configure(&a.name, params, &overrides(&a)?)?;
    let plan = s.plan()?;
    let out = run_with_progress(&plan, a.run.threads, s.name())?;
    print(&a, &s.reduce(&plan, &out)?)
}
