//! `gyrodrift simulate`: one scenario (or each error type alone plus all
//! combined, with `--breakdown`), from a JSON file or from flags.

use crate::args::{pair, per_axis, vector3};
use crate::output;
use crate::signal_flags::SignalFlags;
use anyhow::{Context, Result};

use gyrodrift::noise::{BiasInstability, NoiseModel, ResidualBias};
use gyrodrift::scenario::Part;
use gyrodrift::signal::import::import_file;
use gyrodrift::signal::SignalSource;
use gyrodrift::sim::{parallel, Summary};
use gyrodrift::Scenario;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Duration;

#[derive(clap::Args)]
#[command(
    after_help = "Units: rad/s for rates and biases, s for times, Hz for rates, fractions for scale \
factors (0.01 = 1 %). White noise and random-walk steps are per-sample standard deviations at the signal's fs. \
Results are in degrees."
)]
pub struct SimulateArgs {
    /// Scenario JSON file (signal, duration, fs, noise, runs, seed); the flags below override
    /// duration, fs, runs and seed.
    #[arg(long, value_name = "FILE")]
    scenario: Option<PathBuf>,
    /// The signal: --omega, --signal gait:NAME or --csv FILE with its import options, and --fs.
    #[command(flatten)]
    signal: SignalFlags,
    /// Duration of a synthetic signal (constant ω, built-in gait, a typical stride), s
    /// [default: 60]; a recording runs its whole length.
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    duration: Option<f64>,
    /// Residual bias b, rad/s per axis (constant, the same in every run).
    #[arg(long, value_name = "X,Y,Z", value_parser = vector3, allow_hyphen_values = true)]
    rb: Option<[f64; 3]>,
    /// Scale factor s, fraction (0.01 = 1 %); one value or one per axis.
    #[arg(long, value_name = "S", value_parser = per_axis, allow_hyphen_values = true)]
    sf: Option<[f64; 3]>,
    /// White noise: per-sample standard deviation σ, rad/s per axis.
    #[arg(long, value_name = "SIGMA", value_parser = per_axis, allow_hyphen_values = true)]
    wn: Option<[f64; 3]>,
    /// Bias instability as a Gaussian random walk: per-sample step σ, rad/s.
    #[arg(long, value_name = "SIGMA", value_parser = per_axis, allow_hyphen_values = true, conflicts_with_all = ["bi_rrw", "bi_gm"])]
    bi_step: Option<[f64; 3]>,
    /// Bias instability as rate random walk K, rad/s/√s (step σ = K·√Δt).
    #[arg(long, value_name = "K", value_parser = per_axis, allow_hyphen_values = true, conflicts_with = "bi_gm")]
    bi_rrw: Option<[f64; 3]>,
    /// Bias instability as first-order Gauss–Markov: σ_B (rad/s), τ (s).
    #[arg(long, value_name = "SIGMA,TAU", value_parser = pair, allow_hyphen_values = true)]
    bi_gm: Option<[f64; 2]>,
    /// A device preset (see `gyrodrift spec --list`) as the errors, calibrated by a 5 s bias
    /// capture at rest unless --uncalibrated.
    #[arg(long, value_name = "NAME", conflicts_with_all = ["rb", "sf", "wn", "bi_step", "bi_rrw", "bi_gm"])]
    device: Option<String>,
    /// With --device: the datasheet's zero-rate offset as is (no bias capture).
    #[arg(long, requires = "device")]
    uncalibrated: bool,
    /// The world's vertical (up) in the sensor frame at t = 0: X,Y,Z (any length, e.g. the
    /// accelerometer at rest) or an axis (x, y, z, -x, -y, -z). The JSON gains `tilt` and
    /// `heading`: θ split into the tilt of the vertical and the twist about it.
    #[arg(long, value_name = "X,Y,Z|AXIS", value_parser = crate::vertical::parse, allow_hyphen_values = true)]
    vertical: Option<[f64; 3]>,
    /// The vertical from the accelerometer: with --csv, the mean of the recording's
    /// accelerometer columns over its first still second (|ω| ≤ 0.1 rad/s, |a| within 10 %
    /// of g throughout), carried back to the first sample by the recording's own rotation
    /// (stderr says which second and by how much); with --signal gait:NAME, the model's shipped vertical at its
    /// typical stride's phase 0. As --vertical with that vector.
    #[arg(long, conflicts_with_all = ["vertical", "scenario"])]
    vertical_from_acc: bool,
    /// A threshold of θ, degrees: the JSON gains, per part, when the mean, median and p95 of
    /// θ(t) first reach it (linear interpolation between curve points; null: not within the
    /// duration).
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    threshold_deg: Option<f64>,
    #[command(flatten)]
    run: crate::args::RunArgs,
    /// Simulate each error type alone, then all combined.
    #[arg(long)]
    breakdown: bool,
    /// Print one JSON object (degrees) instead of a table.
    #[arg(long)]
    json: bool,
    /// Leave the θ(t) curve out of the JSON output.
    #[arg(long)]
    no_curve: bool,
    /// Print the scenario as JSON and exit (no simulation).
    #[arg(long)]
    print_scenario: bool,
}

/// The scenario described by the arguments.
fn scenario(a: &SimulateArgs) -> Result<Scenario> {
    let flags_noise = a.rb.is_some()
        || a.sf.is_some()
        || a.wn.is_some()
        || a.bi_step.is_some()
        || a.bi_rrw.is_some()
        || a.bi_gm.is_some()
        || a.device.is_some();
    let mut sc = match &a.scenario {
        Some(path) => {
            if a.signal.given() || flags_noise {
                anyhow::bail!("--scenario gives the signal and noise; do not combine it with --omega/--signal/--csv/--rb/--sf/--wn/--bi-*/--device");
            }
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("cannot read {}", path.display()))?;
            Scenario::from_json(&text).with_context(|| path.display().to_string())?
        }
        None if !a.signal.given() => anyhow::bail!(
            "give --scenario FILE or a signal (--omega X,Y,Z in rad/s, --signal gait:NAME or --csv FILE)"
        ),
        None => {
            let signal = a.signal.source()?;
            let bias_instability = match (a.bi_step, a.bi_rrw, a.bi_gm) {
                (Some(s), _, _) => Some(BiasInstability::RandomWalk { step: s.into() }),
                (_, Some(k), _) => Some(BiasInstability::RateRandomWalk { k: k.into() }),
                (_, _, Some([sigma, tau])) => Some(BiasInstability::GaussMarkov {
                    sigma: sigma.into(),
                    tau,
                }),
                _ => None,
            };
            let noise = NoiseModel {
                residual_bias: a.rb.map(|b| ResidualBias::Fixed(b.into())),
                scale_factor: a.sf.map(Into::into),
                white_noise: a.wn.map(Into::into),
                bias_instability,
                ..Default::default()
            };
            let noise = match &a.device {
                Some(device) => crate::args::device_input(device, a.uncalibrated)?,
                None => noise.into(),
            };
            Scenario {
                noise,
                ..Scenario::new(signal)
            }
        }
    };
    if a.duration.is_some() {
        a.signal.warn_unused_duration(a.duration);
        sc.duration = a.duration;
    }
    if let Some(fs) = a.signal.scenario_fs() {
        sc.fs = Some(fs);
    }
    a.run.apply(&mut sc);
    if a.vertical.is_some() {
        sc.vertical = a.vertical;
    }
    if a.vertical_from_acc {
        sc.vertical = Some(a.signal.vertical_from_acc()?);
    }
    sc.validate()?;
    Ok(sc)
}

/// Simulates `sc` on `threads` threads with a progress bar on a terminal.
pub fn simulate(sc: &Scenario, threads: usize, label: &str) -> Result<Summary> {
    let signal = sc.build_signal()?;
    let p = sc.prepare_with(&signal)?;
    let runs = p.effective_runs(sc.runs);
    let done = AtomicU64::new(0);
    let show = std::io::stderr().is_terminal();
    let set = std::thread::scope(|scope| {
        let worker = scope.spawn(|| parallel::simulate(&p, 0..runs, threads, &done));
        if show {
            let bar = ProgressBar::new(runs);
            bar.set_style(
                ProgressStyle::with_template(
                    "{msg} [{bar:30}] {pos}/{len} runs, {elapsed} (ETA {eta})",
                )
                .expect("valid template")
                .progress_chars("=> "),
            );
            bar.set_message(label.to_string());
            while !worker.is_finished() {
                bar.set_position(done.load(Ordering::Relaxed));
                std::thread::sleep(Duration::from_millis(50));
            }
            bar.finish_and_clear();
        }
        worker.join().expect("simulation thread panicked")
    });
    let set = set?;
    Ok(p.summarize(&set))
}

pub fn main(a: SimulateArgs) -> Result<()> {
    let sc = scenario(&a)?;
    if let SignalSource::Csv { path, import, .. } = &sc.signal {
        // the import's notes on stderr (stdout stays the table or the JSON); an
        // error names the flag that answers it when the flags gave the import
        let im = import_file(std::path::Path::new(path), import).map_err(|e| {
            if a.signal.is_csv() {
                crate::args::flag_hint(e)
            } else {
                e.into()
            }
        })?;
        for line in crate::inspect::notes(&im.report) {
            eprintln!("{line}");
        }
    }
    if a.print_scenario {
        println!("{}", sc.to_json());
        return Ok(());
    }
    if let Some(t) = a.threshold_deg.filter(|t| !(t.is_finite() && *t > 0.0)) {
        anyhow::bail!("--threshold-deg {t}: must be a number of degrees > 0");
    }
    let parts = if a.breakdown {
        let mut parts = Vec::new();
        for (kind, part) in sc.breakdown()? {
            let summary = simulate(&part, a.run.threads, kind.code())?;
            parts.push((kind, part, summary));
        }
        parts
    } else {
        let s = simulate(&sc, a.run.threads, "simulating")?;
        vec![(Part::Combined, sc.clone(), s)]
    };
    let out = output::Results {
        scenario: &sc,
        parts: &parts,
        threshold_deg: a.threshold_deg,
    };
    match (a.json, a.breakdown) {
        (true, true) => println!("{}", out.breakdown_json(!a.no_curve)),
        (true, false) => println!("{}", out.summary_json(!a.no_curve)),
        (false, _) => print!("{}", out.text()),
    }
    Ok(())
}
