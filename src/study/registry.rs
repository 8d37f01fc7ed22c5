//! The studies by name: one [`Study`] trait that each study implements, and
//! the one list of them ([`names`], [`configure`]) that the CLI, the
//! browser and `reproduce` use instead of matching on names.
//!
//! A front end turns a name and parameters (JSON: the library's
//! `study::NAME::Params`, as `gyrodrift study NAME --params FILE` and the
//! study page send them) plus the CLI's common flags ([`Overrides`]) into a
//! [`Configured`] study, plans it, runs the plan's jobs its own way, and
//! reduces the outputs to a [`Reduced`] table:
//!
//! ```
//! use gyrodrift::study::{configure, run_plan, Overrides};
//! let params = serde_json::json!({"magnitudes": [0.0, 1.0], "duration": 5.0, "kinds": ["scale_factor"]});
//! let study = configure("magnitude", Some(params), &Overrides::default()).unwrap();
//! let plan = study.plan().unwrap();
//! let r = study.reduce(&plan, &run_plan(&plan, 1, &Default::default()).unwrap()).unwrap();
//! assert_eq!(r.csv.lines().count(), 1 + 2); // a header and a row per |ω|
//! assert!(configure("spheres", None, &Overrides::default()).is_err());
//! ```

use super::{BiReading, JobOutput, Plan, SignalSpec};
use crate::error::{json_error, Error, ErrorKind, Result};
use crate::noise::NoiseKind;
use nalgebra::Vector3;
use serde::de::DeserializeOwned;
use serde::Serialize;

/// One study: parameters, a plan of jobs, and the reduction of the jobs'
/// outputs to a table.
pub trait Study: 'static {
    /// The name front ends use (`levels`, `sphere`, …).
    const NAME: &'static str;
    /// What it computes, in one line.
    const ABOUT: &'static str;
    /// Its parameters; missing JSON fields take the defaults.
    type Params: Serialize + DeserializeOwned + Default + Clone + Send + Sync + 'static;
    /// Its result.
    type Table: Serialize;

    /// The jobs to simulate.
    fn plan(params: &Self::Params) -> Result<Plan>;
    /// The table from the plan's outputs (one per job, plan order).
    fn reduce(params: &Self::Params, plan: &Plan, out: &[JobOutput]) -> Result<Self::Table>;
    /// The table's rows as CSV (a header from the field names).
    fn csv(table: &Self::Table) -> Result<String>;
    /// The short summary the CLI prints when asked for neither JSON nor CSV.
    fn summary(table: &Self::Table) -> serde_json::Value;
    /// Sets the parameters that `o` gives and this study has.
    fn apply(params: &mut Self::Params, o: &Overrides);
}

/// Parameters that front ends set across studies (the CLI's common flags);
/// each study takes the ones it has.
#[derive(Debug, Clone, Default)]
pub struct Overrides {
    /// The signal (replaces a study's signal or signals).
    pub signal: Option<SignalSpec>,
    /// Duration of synthetic signals, s.
    pub duration: Option<f64>,
    /// Sampling rate of synthetic signals, Hz.
    pub fs: Option<f64>,
    /// Error types.
    pub kinds: Option<Vec<NoiseKind>>,
    /// Residual-bias direction, sensor frame.
    pub bias_direction: Option<Vector3<f64>>,
    /// Residual-bias magnitude (`mounting`), rad/s.
    pub bias_magnitude: Option<f64>,
    /// |ω| of `sphere`, rad/s.
    pub magnitude: Option<f64>,
    /// |ω| values of `magnitude`, rad/s.
    pub magnitudes: Option<Vec<f64>>,
    /// β values of `magnitude`, degrees.
    pub betas_deg: Option<Vec<f64>>,
    /// Sampling rates of `rate`, Hz.
    pub rates: Option<Vec<f64>>,
    /// Polar ring spacing of sphere grids, degrees.
    pub ring_step_deg: Option<f64>,
    /// Azimuth spacing on the equator of sphere grids, degrees.
    pub equator_step_deg: Option<f64>,
    /// How the bias-instability level is read.
    pub bi: Option<BiReading>,
    /// White-noise σ per sample of `budget`, rad/s per axis.
    pub white_noise: Option<[f64; 3]>,
    /// Monte Carlo runs.
    pub runs: Option<u64>,
    /// Study seed.
    pub seed: Option<u64>,
}

impl Overrides {
    /// `signal` (or `default`) with the duration and rate given here.
    pub fn signal_or(&self, default: &SignalSpec) -> SignalSpec {
        let mut s = self.signal.clone().unwrap_or_else(|| default.clone());
        s.duration = self.duration.or(s.duration);
        s.fs = self.fs.or(s.fs);
        s
    }

    /// True when a signal, duration or rate is given.
    pub fn sets_signal(&self) -> bool {
        self.signal.is_some() || self.duration.is_some() || self.fs.is_some()
    }
}

/// Sets `field` when `v` is given.
pub(crate) fn set<T: Clone>(field: &mut T, v: &Option<T>) {
    if let Some(v) = v {
        *field = v.clone();
    }
}

/// A study by name, with its parameters: what front ends hold.
pub trait Configured: Send + Sync {
    /// The study's name.
    fn name(&self) -> &'static str;
    /// The parameters in full, as JSON (defaults filled in).
    fn params(&self) -> serde_json::Value;
    /// The jobs to simulate.
    fn plan(&self) -> Result<Plan>;
    /// The table from the plan's outputs.
    fn reduce(&self, plan: &Plan, out: &[JobOutput]) -> Result<Reduced>;
}

/// A reduced study: the table (the CLI's `--json`), its rows as CSV (`--csv`)
/// and its short summary.
#[derive(Debug, Clone, PartialEq)]
pub struct Reduced {
    /// The whole table.
    pub table: serde_json::Value,
    /// The rows as CSV.
    pub csv: String,
    /// The short summary.
    pub summary: serde_json::Value,
}

struct Typed<S: Study>(S::Params);

impl<S: Study> Configured for Typed<S> {
    fn name(&self) -> &'static str {
        S::NAME
    }

    fn params(&self) -> serde_json::Value {
        serde_json::to_value(&self.0).expect("parameters serialise")
    }

    fn plan(&self) -> Result<Plan> {
        S::plan(&self.0)
    }

    fn reduce(&self, plan: &Plan, out: &[JobOutput]) -> Result<Reduced> {
        let table = S::reduce(&self.0, plan, out)?;
        Ok(Reduced {
            table: serde_json::to_value(&table).expect("tables serialise"),
            csv: S::csv(&table)?,
            summary: S::summary(&table),
        })
    }
}

fn typed<S: Study>(
    params: Option<serde_json::Value>,
    o: &Overrides,
) -> Result<Box<dyn Configured>> {
    let mut p: S::Params = match params {
        None | Some(serde_json::Value::Null) => S::Params::default(),
        Some(v) => serde_path_to_error::deserialize(v).map_err(|e| {
            json_error(e, ErrorKind::InvalidScenario).context(format!("{} parameters", S::NAME))
        })?,
    };
    S::apply(&mut p, o);
    Ok(Box::new(Typed::<S>(p)))
}

type Entry = (
    &'static str,
    &'static str,
    fn(Option<serde_json::Value>, &Overrides) -> Result<Box<dyn Configured>>,
);

fn entry<S: Study>() -> Entry {
    (S::NAME, S::ABOUT, typed::<S>)
}

/// Every study, in the order front ends list them.
fn all() -> [Entry; 7] {
    use super::*;
    [
        entry::<levels::Levels>(),
        entry::<sphere::Sphere>(),
        entry::<magnitude::Magnitude>(),
        entry::<mounting::Mounting>(),
        entry::<rate::Rate>(),
        entry::<budget::Budget>(),
        entry::<paper::Paper>(),
    ]
}

/// The studies' names and one-line descriptions.
pub fn names() -> Vec<(&'static str, &'static str)> {
    all().iter().map(|(n, a, _)| (*n, *a)).collect()
}

/// Study `name` with `params` (JSON; `None` for the defaults) and the
/// overrides applied.
pub fn configure(
    name: &str,
    params: Option<serde_json::Value>,
    overrides: &Overrides,
) -> Result<Box<dyn Configured>> {
    match all().iter().find(|(n, ..)| *n == name) {
        Some((_, _, make)) => make(params, overrides),
        None => {
            let known: Vec<&str> = all().iter().map(|(n, ..)| *n).collect();
            Err(Error::param(
                "study",
                name,
                format!("no such study; expected one of {}", known.join(", ")),
            ))
        }
    }
}
