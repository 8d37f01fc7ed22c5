//! The one input format: a [`Scenario`] says which signal, which errors,
//! how many Monte Carlo runs and which seed. The CLI reads it from a JSON
//! file, the browser worker receives it as a message and the share link
//! carries it; all three produce the same [`Summary`].
//!
//! ```
//! use gyrodrift::Scenario;
//! let sc = Scenario::from_json(r#"{
//!     "signal": {"constant": {"omega": [0.3, 0.2, 0.1]}},
//!     "duration": 10, "fs": 128,
//!     "noise": {"white_noise": 0.05},
//!     "runs": 20, "seed": 1
//! }"#).unwrap();
//! let s = sc.run().unwrap();
//! assert_eq!(s.runs, 20);
//! assert_eq!(s.samples, 1280);
//! ```

use crate::error::{Error, Result};
use crate::noise::{NoiseKind, NoiseModel};
use crate::signal::{Signal, SignalSource};
use crate::sim::{Prepared, Summary, MAX_CURVE_POINTS};
use serde::{Deserialize, Serialize};

/// Default number of Monte Carlo runs (the paper's 500).
pub const DEFAULT_RUNS: u64 = 500;
/// Default seed.
pub const DEFAULT_SEED: u64 = 1;
/// Largest number of runs a scenario may ask for.
pub const MAX_RUNS: u64 = 1_000_000;

fn default_runs() -> u64 {
    DEFAULT_RUNS
}
fn default_seed() -> u64 {
    DEFAULT_SEED
}
fn default_curve_points() -> usize {
    MAX_CURVE_POINTS
}

/// A complete simulation request.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Where the reference signal comes from.
    pub signal: SignalSource,
    /// Duration of synthetic signals, s (default 60).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
    /// Sampling rate of synthetic signals, Hz (default 128).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fs: Option<f64>,
    /// The gyro errors (empty: no error).
    #[serde(default)]
    pub noise: NoiseInput,
    /// Monte Carlo runs (default 500; 1 is used when nothing is random).
    #[serde(default = "default_runs")]
    pub runs: u64,
    /// Seed of every random stream (default 1).
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// θ(t) points kept, ≤ 1000 (default 1000).
    #[serde(default = "default_curve_points")]
    pub curve_points: usize,
}

impl Scenario {
    /// A scenario with defaults for everything but the signal.
    pub fn new(signal: SignalSource) -> Self {
        Scenario {
            signal,
            duration: None,
            fs: None,
            noise: NoiseInput::default(),
            runs: DEFAULT_RUNS,
            seed: DEFAULT_SEED,
            curve_points: MAX_CURVE_POINTS,
        }
    }

    /// Reads a scenario from JSON; errors say where the document is wrong.
    pub fn from_json(text: &str) -> Result<Self> {
        let sc: Scenario = serde_json::from_str(text).map_err(|e| Error::InvalidScenario(e.to_string()))?;
        sc.validate()?;
        Ok(sc)
    }

    /// The scenario as pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a scenario always serialises")
    }

    /// Checks runs, curve points and the noise model.
    pub fn validate(&self) -> Result<()> {
        if self.runs == 0 || self.runs > MAX_RUNS {
            return Err(Error::param("runs", self.runs, format!("must be in 1..={MAX_RUNS}")));
        }
        if self.curve_points == 0 || self.curve_points > MAX_CURVE_POINTS {
            return Err(Error::param("curve_points", self.curve_points, format!("must be in 1..={MAX_CURVE_POINTS}")));
        }
        if let Some(d) = self.duration {
            crate::error::positive("duration", d)?;
        }
        if let Some(f) = self.fs {
            crate::error::positive("fs", f)?;
        }
        self.noise.validate()
    }

    /// The noise model in simulation units at sampling rate `fs` (Hz).
    pub fn noise_model(&self, fs: f64) -> Result<NoiseModel> {
        self.noise.resolve(fs)
    }

    /// Builds the reference signal.
    pub fn build_signal(&self) -> Result<Signal> {
        self.validate()?;
        self.signal.build(self.duration, self.fs)
    }

    /// Builds the signal and prepares the simulation.
    pub fn prepare(&self) -> Result<Prepared> {
        let signal = self.build_signal()?;
        self.prepare_with(&signal)
    }

    /// Prepares the simulation on an already built signal.
    pub fn prepare_with(&self, signal: &Signal) -> Result<Prepared> {
        Prepared::new(signal, &self.noise_model(signal.fs)?, self.seed, self.curve_points)
    }

    /// Simulates on the calling thread and summarises.
    pub fn run(&self) -> Result<Summary> {
        let signal = self.build_signal()?;
        let p = self.prepare_with(&signal)?;
        let set = p.simulate(0..p.effective_runs(self.runs), &mut |_| {});
        Ok(Summary::from_runs(&set, p.samples(), signal.fs, p.curve_times()))
    }

    /// One scenario per error type present in the noise model (each alone),
    /// followed by the combined one when more than one type is present (or
    /// when none is). Each keeps the seed, so a type's draws are the same
    /// alone and combined. The noise is resolved at the signal's rate.
    pub fn breakdown(&self) -> Result<Vec<(Option<NoiseKind>, Scenario)>> {
        let fs = self.build_signal()?.fs;
        let model = self.noise_model(fs)?;
        let parts = model.components();
        let combined = parts.len() > 1;
        let mut out: Vec<(Option<NoiseKind>, Scenario)> = parts
            .into_iter()
            .map(|(k, noise)| (Some(k), Scenario { noise: noise.into(), ..self.clone() }))
            .collect();
        if combined || out.is_empty() {
            out.push((None, Scenario { noise: model.into(), ..self.clone() }));
        }
        Ok(out)
    }
}

/// The noise part of a scenario: a model in simulation units. (Datasheet
/// specs, resolved at the signal's sampling rate, join here.)
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum NoiseInput {
    /// Simulation units (rad/s, per sample, fractions).
    Model(NoiseModel),
}

impl Default for NoiseInput {
    fn default() -> Self {
        NoiseInput::Model(NoiseModel::default())
    }
}

impl From<NoiseModel> for NoiseInput {
    fn from(m: NoiseModel) -> Self {
        NoiseInput::Model(m)
    }
}

impl NoiseInput {
    /// The model in simulation units at sampling rate `fs` (Hz).
    pub fn resolve(&self, _fs: f64) -> Result<NoiseModel> {
        match self {
            NoiseInput::Model(m) => Ok(m.clone()),
        }
    }

    /// Checks what can be checked without knowing the sampling rate.
    pub fn validate(&self) -> Result<()> {
        match self {
            NoiseInput::Model(m) => m.validate(),
        }
    }
}
