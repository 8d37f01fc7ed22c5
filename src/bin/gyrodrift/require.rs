//! `gyrodrift require`: the inverse question — for a movement, a time and
//! a target, the largest level of each error type alone that meets it
//! ([`gyrodrift::require`]), in simulation units (as `simulate`'s flags
//! take them) with its interval and in datasheet units; with `--device`,
//! which of the device's figures to improve first and by how much.
//!
//! ```text
//! gyrodrift require --target-deg 5 --at 60 --quantile 0.95 --signal gait:shank --json
//! gyrodrift require --target-deg 2 --at 30 --kinds rb --rb-direction 0,0,1 --omega 0,0,1
//! gyrodrift require --target-deg 5 --at 60 --device mpu-6050 --signal gait:lumbar
//! ```

use crate::signal_flags::SignalFlags;
use anyhow::{Context, Result};
use gyrodrift::noise::units::{Dimension, Quantity};
use gyrodrift::noise::{NoiseKind, NoiseModel};
use gyrodrift::require::{self, Knob, Metric, Requirement, Target};
use gyrodrift::signal::Signal;
use gyrodrift::sim::parallel;
use gyrodrift::{NoiseInput, Scenario};
use serde_json::json;
use std::sync::atomic::AtomicU64;

#[derive(clap::ValueEnum, Clone, Copy, PartialEq, Debug)]
enum MetricArg {
    /// θ at --at.
    Final,
    /// RMS of θ(t) up to --at.
    Rms,
}

#[derive(clap::ValueEnum, Clone, Copy, PartialEq, Debug)]
enum BiForm {
    /// Gauss–Markov σ_B at --tau.
    Gm,
    /// Random walk: rate random walk K.
    Rrw,
}

#[derive(clap::Args)]
#[command(
    after_help = "Levels are in simulation units, as simulate's flags take them: white noise σ per sample (rad/s), \
scale factor (fraction), residual bias (rad/s), K (rad/s/√s), σ_B (rad/s). Each type is searched alone with the same \
seed at every level (common random numbers); the interval is 95 % (the quantile's order statistics)."
)]
pub struct RequireArgs {
    /// The target: the largest acceptable error, degrees.
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    target_deg: f64,
    /// The time the target applies at, s (the simulated duration).
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    at: f64,
    /// Share of runs that must meet the target (0.95: 95 %).
    #[arg(
        long,
        value_name = "Q",
        default_value_t = 0.95,
        allow_hyphen_values = true
    )]
    quantile: f64,
    /// final: θ at --at; rms: the RMS of θ(t) up to it.
    #[arg(long, value_enum, default_value = "final")]
    metric: MetricArg,
    /// Error types to search, comma-separated: wn, bi, sf, rb.
    #[arg(
        long,
        value_name = "LIST",
        value_delimiter = ',',
        default_value = "wn,bi,sf,rb"
    )]
    kinds: Vec<String>,
    /// Residual bias as a fixed vector along this direction (|b| is searched)
    /// [default: drawn per run, per-axis σ].
    #[arg(long, value_name = "X,Y,Z", value_parser = crate::args::vector3, allow_hyphen_values = true)]
    rb_direction: Option<[f64; 3]>,
    /// Bias instability as Gauss–Markov σ_B (at --tau) or as a random walk K.
    #[arg(long, value_enum, default_value = "gm")]
    bi_form: BiForm,
    /// Correlation time τ of the Gauss–Markov bias instability, s.
    #[arg(
        long,
        value_name = "S",
        default_value_t = 100.0,
        allow_hyphen_values = true
    )]
    tau: f64,
    /// Noise density for the bias-capture time of a drawn residual bias, e.g. 0.005dps/rtHz
    /// [default with --device: the device's].
    #[arg(long, value_name = "Q")]
    nd: Option<Quantity>,
    /// A device preset: which of its figures to improve first, and by how much.
    #[arg(long, value_name = "NAME")]
    device: Option<String>,
    /// With --device: the zero-rate offset as is (no bias capture).
    #[arg(long, requires = "device")]
    uncalibrated: bool,
    #[command(flatten)]
    signal: SignalFlags,
    #[command(flatten)]
    run: crate::args::RunArgs,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
}

/// The knobs of `--kinds`, in the order given.
fn knobs(a: &RequireArgs) -> Result<Vec<Knob>> {
    a.kinds
        .iter()
        .map(|k| {
            let kind = NoiseKind::ALL
                .into_iter()
                .find(|n| n.code() == k.trim())
                .ok_or_else(|| {
                    anyhow::anyhow!("--kinds: `{k}` is not an error type (wn, bi, sf, rb)")
                })?;
            Ok(require::knob_for(
                kind,
                a.rb_direction,
                a.bi_form == BiForm::Rrw,
                a.tau,
            ))
        })
        .collect()
}

/// The scenario of the movement for `noise`, lasting `--at`.
fn scenario(a: &RequireArgs, noise: NoiseInput) -> Result<Scenario> {
    let mut sc = Scenario {
        noise,
        duration: Some(a.at),
        fs: a.signal.scenario_fs(),
        ..Scenario::new(a.signal.source()?)
    };
    a.run.apply(&mut sc);
    sc.validate()?;
    Ok(sc)
}

/// The noise density (rad/s/√Hz) a bias-capture time is given for: --nd, else the device's.
fn density(a: &RequireArgs, device: Option<&NoiseModel>, fs: f64) -> Result<Option<f64>> {
    if let Some(q) = &a.nd {
        let p = q
            .si(&[Dimension::NoiseDensity])
            .map_err(|e| anyhow::anyhow!("--nd {q}: {e}"))?;
        return Ok(Some(p.si));
    }
    Ok(device.and_then(|m| require::noise_density(m, fs)))
}

fn runner(
    threads: usize,
) -> impl FnMut(&gyrodrift::sim::Prepared, u64) -> gyrodrift::Result<gyrodrift::sim::RunSet> {
    move |p, n| parallel::simulate(p, 0..n, threads, &AtomicU64::new(0))
}

pub fn main(a: RequireArgs) -> Result<()> {
    let target = Target {
        deg: a.target_deg,
        at: a.at,
        quantile: a.quantile,
        metric: match a.metric {
            MetricArg::Final => Metric::Final,
            MetricArg::Rms => Metric::Rms,
        },
    };
    target.validate().map_err(flag_error)?;
    let knobs = knobs(&a)?;
    let (plain, signal, name) = movement(&a)?;
    let fs = signal.fs();
    let device = match &a.device {
        Some(name) => {
            let sc = Scenario {
                noise: crate::args::device_input(name, a.uncalibrated)?,
                ..plain.clone()
            };
            let model = sc.noise_model(fs)?;
            Some((name.clone(), sc, model))
        }
        None => None,
    };
    let nd = density(&a, device.as_ref().map(|d| &d.2), fs)?;
    let mut reqs = Vec::new();
    for knob in &knobs {
        let mut r = require::search(
            &signal,
            knob,
            &target,
            plain.runs,
            plain.seed,
            &mut runner(a.run.threads),
        )
        .map_err(flag_error)
        .with_context(|| knob.describe())?;
        r.datasheet = require::datasheet(knob, r.level, r.interval, fs, nd)?;
        reqs.push(r);
    }
    let advice = match &device {
        Some((name, sc, _)) => Some((
            name,
            require::device_advice(sc, &signal, &reqs, &target, &mut runner(a.run.threads))?,
        )),
        None => None,
    };
    if a.json {
        let doc = Doc {
            target: &target,
            plain: &plain,
            signal: &signal,
            name: &name,
            nd,
            reqs: &reqs,
        };
        println!(
            "{}",
            doc.json(advice.as_ref().map(|(n, a)| (n.as_str(), a)))
        );
        return Ok(());
    }
    print!(
        "{}",
        text(
            &target,
            &plain,
            &name,
            fs,
            &reqs,
            advice.as_ref().map(|(n, a)| (n.as_str(), a))
        )
    );
    Ok(())
}

/// The movement's scenario (no noise), its signal for the target's time
/// ([`require::movement`]) and its name.
fn movement(a: &RequireArgs) -> Result<(Scenario, Signal, String)> {
    let sc = scenario(a, NoiseModel::default().into())?;
    let name = sc.signal.describe();
    let (plain, signal) = require::movement(&sc, a.at).map_err(flag_error)?;
    Ok((plain, signal, name))
}

/// What `--json` prints.
struct Doc<'a> {
    target: &'a Target,
    plain: &'a Scenario,
    signal: &'a Signal,
    name: &'a str,
    nd: Option<f64>, // rad/s/√Hz
    reqs: &'a [Requirement],
}

impl Doc<'_> {
    fn json(&self, advice: Option<(&str, &require::Advice)>) -> String {
        let kinds: serde_json::Map<String, serde_json::Value> = self
            .reqs
            .iter()
            .map(|r| (r.knob.kind().code().to_string(), json!(r)))
            .collect();
        let v = json!({
            "target": self.target,
            "signal": self.name,
            "duration": self.signal.duration(),
            "fs": self.signal.fs(),
            "runs": self.plain.runs,
            "seed": self.plain.seed,
            "noise_density_for_capture": self.nd,
            "kinds": kinds,
            "device": advice.map(|(name, adv)| json!({"device": name, "advice": adv})),
            "units": {"fs": "Hz", "duration": "s", "noise_density_for_capture": "rad/s/√Hz",
                      "value_deg": "°", "target.deg": "°", "target.at": "s"},
        });
        serde_json::to_string_pretty(&v).expect("json")
    }
}

/// A core error with its field named as this command's flag.
fn flag_error(mut e: gyrodrift::Error) -> anyhow::Error {
    let flag = match e.field.as_deref() {
        Some("target_deg") => "--target-deg",
        Some("at") => "--at",
        Some("quantile") => "--quantile",
        Some("tau") => "--tau",
        Some("rb_direction") => "--rb-direction",
        _ => return e.into(),
    };
    e.field = Some(flag.trim_start_matches("--").to_string());
    e.message = e.message.replace("target_deg", "--target-deg");
    anyhow::anyhow!("{flag}: {}", e.message)
}

fn text(
    target: &Target,
    sc: &Scenario,
    name: &str,
    fs: f64,
    reqs: &[Requirement],
    advice: Option<(&str, &require::Advice)>,
) -> String {
    let metric = match target.metric {
        Metric::Final => "θ",
        Metric::Rms => "RMS θ",
    };
    let mut out = format!(
        "target: {metric} ≤ {}° at {} s for {} % of runs; signal {} at {fs} Hz; {} runs, seed {}\n\n",
        target.deg, target.at, target.quantile * 100.0, name, sc.runs, sc.seed
    );
    for r in reqs {
        out += &format!(
            "{}: ≤ {:.4e} {} (95 % interval {:.4e} … {:.4e}; {} runs × {} evaluations)\n",
            r.knob.describe(),
            r.level,
            r.unit,
            r.interval[0],
            r.interval[1],
            r.runs,
            r.evaluations
        );
        for (name, f) in &r.datasheet {
            out += &format!(
                "    {name}: {:.4} {} ({:.4} … {:.4})\n",
                f.value, f.unit, f.interval[0], f.interval[1]
            );
        }
    }
    if let Some((name, a)) = advice {
        out += &advice_text(target, metric, name, a);
    }
    out
}

/// The device's lines: its combined error, each type's share and factor,
/// the measurement stage alone, and what to improve first.
fn advice_text(target: &Target, metric: &str, name: &str, a: &require::Advice) -> String {
    let mut out = String::new();
    out += &format!(
        "\n{name}: {metric} = {:.4}° ({:.4} … {:.4}) at the {} % quantile — {}\n",
        a.value_deg,
        a.value_interval_deg[0],
        a.value_interval_deg[1],
        target.quantile * 100.0,
        if a.meets {
            "meets the target"
        } else {
            "misses the target"
        }
    );
    for k in &a.kinds {
        let factor = k.factor.map_or(
            "the device has it in another form than the one searched".to_string(),
            |f| format!("{f:.3}× the largest level that meets it alone"),
        );
        out += &format!(
            "    {}: {:.1} % of the combined mean square; {factor}\n",
            k.kind.name(),
            k.share * 100.0
        );
    }
    if let Some(m) = a.measurement_deg {
        out += &format!(
            "    misalignment, saturation and quantisation alone: {m:.4}°{}\n",
            if m > target.deg {
                " — above the target whatever the four types' levels"
            } else {
                ""
            }
        );
    }
    match (a.improve_first, a.improve_by) {
        (Some(k), Some(f)) => {
            out += &format!("    improve first: {}, by a factor of {f:.3}\n", k.name())
        }
        (Some(k), None) => out += &format!("    improve first: {} (the largest share)\n", k.name()),
        _ if !a.meets => out += "    improve first: the misalignment, saturation or quantisation (above the target alone)\n",
        _ => {}
    }
    out
}
