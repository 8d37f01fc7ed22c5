//! `rate` (new; the paper's future work): the error vs the sampling rate,
//! per error type, resampling the signal.
//!
//! The physical sensor is held fixed while the rate changes: residual bias
//! (rad/s) and scale factor are rate-free; white noise keeps its noise
//! density, σ(fs) = σ_ref·√(fs/fs_ref) (per-sample σ given at `reference_fs`);
//! bias instability is a rate random walk K (rad/s/√s, σ_step = K·√Δt).
//! Constant signals are rebuilt at each rate; sampled signals are resampled
//! by linear interpolation of ω over the same duration (a recording should
//! be sampled well above its content for rates above its own to mean much).
//!
//! ```
//! use gyrodrift::study::Study as _;
//! use gyrodrift::study::{rate, run_plan};
//! use gyrodrift::noise::NoiseKind;
//! let p = rate::Params { kinds: vec![NoiseKind::ResidualBias], rates: vec![64.0, 256.0], ..Default::default() };
//! let plan = rate::Rate::plan(&p).unwrap();
//! let t = rate::Rate::reduce(&p, &plan, &run_plan(&plan, 1, &Default::default()).unwrap()).unwrap();
//! assert_eq!(t.rows.len(), 2);
//! assert_eq!(t.rows[1].samples, 256 * 60);
//! ```

use super::{
    check_outputs, homogeneous, max_level, noise_at, parse_kinds, BiReading, JobOutput, Plan,
    SignalSpec,
};
use crate::error::{Error, Result};
use crate::noise::NoiseKind;
use crate::signal::{Signal, SignalSource};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Parameters of the rate study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Params {
    /// The signal.
    pub signal: SignalSpec,
    /// Sampling rates, Hz.
    pub rates: Vec<f64>,
    /// Rate at which the white-noise σ is given, Hz.
    pub reference_fs: f64,
    /// Error types.
    pub kinds: Vec<NoiseKind>,
    /// Residual-bias direction.
    pub bias_direction: Vector3<f64>,
    /// Monte Carlo runs of the stochastic types.
    pub runs: u64,
    /// Study seed.
    pub seed: u64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            signal: SignalSpec::constant("constant", Vector3::new(0.3, 0.2, 0.1), 60.0, 128.0),
            rates: vec![25.0, 50.0, 100.0, 128.0, 200.0, 400.0, 1000.0],
            reference_fs: 128.0,
            kinds: NoiseKind::ALL.to_vec(),
            bias_direction: homogeneous(),
            runs: 500,
            seed: 1,
        }
    }
}

/// One rate, one type.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// Error type code.
    pub kind: String,
    /// Sampling rate, Hz.
    pub fs: f64,
    /// Samples.
    pub samples: usize,
    /// Level used at this rate (WN per-sample σ rad/s; BI K rad/s/√s; RB rad/s; SF fraction).
    pub level: f64,
    /// Runs simulated.
    pub runs: u64,
    /// Mean RMS error, degrees.
    pub rms_mean_deg: f64,
    /// SD over runs, degrees.
    pub rms_sd_deg: f64,
}

/// The rate table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Table {
    /// Signal name.
    pub signal: String,
    /// One row per (type, rate).
    pub rows: Vec<Row>,
}

/// `signal` at `fs` (Hz) over the same duration, by linear interpolation of ω.
pub fn resample(signal: &Signal, fs: f64) -> Result<Signal> {
    crate::error::positive("fs", fs)?;
    let n = crate::signal::stored_sample_count(signal.duration(), fs)?;
    let last = signal.len() - 1;
    let omega = (0..n)
        .map(|j| {
            let x = j as f64 / fs * signal.fs();
            let i = (x.floor() as usize).min(last);
            let f = x - i as f64;
            let a = signal.sample(i);
            let b = signal.sample((i + 1).min(last));
            a + (b - a) * f
        })
        .collect();
    Signal::from_samples(fs, omega)
}

fn at_rate(spec: &SignalSpec, fs: f64) -> Result<SignalSpec> {
    Ok(match &spec.source {
        SignalSource::Constant { .. } => SignalSpec {
            fs: Some(fs),
            name: format!("{} at {fs} Hz", spec.name),
            ..spec.clone()
        },
        _ => SignalSpec::samples(
            format!("{} at {fs} Hz", spec.name),
            &resample(&spec.build()?, fs)?,
        ),
    })
}

fn level(p: &Params, kind: NoiseKind, fs: f64) -> f64 {
    match kind {
        NoiseKind::WhiteNoise => max_level(kind) * (fs / p.reference_fs).sqrt(),
        _ => max_level(kind),
    }
}

/// The `rate` study, by name (see [`super::registry`]).
pub struct Rate;

impl super::Study for Rate {
    const NAME: &'static str = "rate";
    const ABOUT: &'static str = "Error vs sampling rate.";
    type Params = Params;
    type Table = Table;

    /// One signal per rate; one job per (type, rate).
    fn plan(p: &Params) -> Result<Plan> {
        parse_kinds(&p.kinds)?;
        if p.rates.is_empty() {
            return Err(Error::param(
                "rates",
                "[]",
                "give at least one sampling rate (Hz)",
            ));
        }
        crate::error::positive("reference_fs", p.reference_fs)?;
        let signals = p
            .rates
            .iter()
            .map(|fs| at_rate(&p.signal, *fs))
            .collect::<Result<Vec<_>>>()?;
        let mut plan = Plan {
            signals,
            jobs: vec![],
        };
        for &kind in &p.kinds {
            for (i, &fs) in p.rates.iter().enumerate() {
                plan.push(
                    i,
                    noise_at(
                        kind,
                        level(p, kind, fs),
                        p.bias_direction,
                        BiReading::RateRandomWalk,
                    ),
                    p.runs,
                    p.seed,
                );
            }
        }
        plan.checked()
    }

    /// One row per job.
    fn reduce(p: &Params, plan: &Plan, out: &[JobOutput]) -> Result<Table> {
        check_outputs(plan, out)?;
        let lens: Vec<usize> = plan
            .signals
            .iter()
            .map(|s| s.build().map(|s| s.len()))
            .collect::<Result<_>>()?;
        let mut rows = Vec::new();
        let mut it = out.iter();
        for &kind in &p.kinds {
            for (i, &fs) in p.rates.iter().enumerate() {
                let o = it.next().expect("checked length");
                rows.push(Row {
                    kind: kind.code().into(),
                    fs,
                    samples: lens[i],
                    level: level(p, kind, fs),
                    runs: o.runs,
                    rms_mean_deg: o.rms_deg.mean,
                    rms_sd_deg: o.rms_deg.sd,
                });
            }
        }
        Ok(Table {
            signal: p.signal.name.clone(),
            rows,
        })
    }

    fn csv(t: &Table) -> Result<String> {
        super::rows_csv(&t.rows)
    }

    fn summary(t: &Table) -> serde_json::Value {
        serde_json::to_value(&t.rows).expect("rows serialise")
    }

    fn apply(p: &mut Params, o: &super::Overrides) {
        use super::registry::set;
        p.signal = o.signal_or(&p.signal);
        set(&mut p.kinds, &o.kinds);
        set(&mut p.bias_direction, &o.bias_direction);
        set(&mut p.rates, &o.rates);
        set(&mut p.runs, &o.runs);
        set(&mut p.seed, &o.seed);
    }
}
