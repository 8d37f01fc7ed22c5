//! `budget` (new): all error types combined vs each alone, and the
//! root-sum-square of the parts — how far the usual "add the parts in
//! quadrature" estimate is from the combined simulation. Every part keeps
//! the study seed, so a type draws the same noise alone and combined
//! (as [`crate::Scenario::breakdown`], whose parts these are: each type
//! alone, and a measurement stage alone when the model has one).
//!
//! ```
//! use gyrodrift::study::Study as _;
//! use gyrodrift::study::{budget, run_plan};
//! let p = budget::Params { runs: 20, ..Default::default() };
//! let plan = budget::Budget::plan(&p).unwrap();
//! let t = budget::Budget::reduce(&p, &plan, &run_plan(&plan, 1, &Default::default()).unwrap()).unwrap();
//! assert_eq!(t.rows.len(), 5); // rb, sf, wn, bi, combined
//! assert!(t.rss_deg > 0.0 && t.combined_deg > 0.0);
//! ```

use super::{check_outputs, homogeneous, max_level, Job, JobOutput, Plan, SignalSpec};
use crate::error::{Error, Result};
use crate::noise::{BiasInstability, NoiseModel, ResidualBias};
use crate::scenario::Part;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Parameters of the budget study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Params {
    /// The signal.
    pub signal: SignalSpec,
    /// The combined error model (simulation units); default the paper's largest level of each type.
    pub noise: NoiseModel,
    /// Monte Carlo runs.
    pub runs: u64,
    /// Seed, shared by every part.
    pub seed: u64,
}

impl Default for Params {
    fn default() -> Self {
        use crate::noise::NoiseKind as K;
        Params {
            signal: SignalSpec::constant("constant", Vector3::new(0.3, 0.2, 0.1), 60.0, 128.0),
            noise: NoiseModel {
                residual_bias: Some(ResidualBias::Fixed(
                    homogeneous() * max_level(K::ResidualBias),
                )),
                scale_factor: Some(max_level(K::ScaleFactor).into()),
                white_noise: Some(max_level(K::WhiteNoise).into()),
                bias_instability: Some(BiasInstability::RateRandomWalk {
                    k: max_level(K::BiasInstability).into(),
                }),
                ..Default::default()
            },
            runs: 500,
            seed: 1,
        }
    }
}

/// One part.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// Part: rb, sf, wn, bi, ms (the measurement stage) or combined.
    pub part: String,
    /// Runs simulated.
    pub runs: u64,
    /// Mean RMS error, degrees.
    pub rms_mean_deg: f64,
    /// SD over runs, degrees.
    pub rms_sd_deg: f64,
    /// 5th percentile, degrees.
    pub rms_p5_deg: f64,
    /// 95th percentile, degrees.
    pub rms_p95_deg: f64,
    /// Share of the parts' sum of squares (mean²/Σ mean²), fraction; empty for combined.
    pub share: Option<f64>,
}

/// The budget table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Table {
    /// The parts, then the combined model.
    pub rows: Vec<Row>,
    /// √Σ(mean RMS of each part)², degrees.
    pub rss_deg: f64,
    /// Mean RMS of the combined model, degrees.
    pub combined_deg: f64,
    /// combined / rss.
    pub combined_over_rss: f64,
}

/// The `budget` study, by name (see [`super::registry`]).
pub struct Budget;

impl super::Study for Budget {
    const NAME: &'static str = "budget";
    const ABOUT: &'static str = "All types combined vs each alone and their root-sum-square.";
    type Params = Params;
    type Table = Table;

    /// One job per part, then the combined one, all with the study seed.
    fn plan(p: &Params) -> Result<Plan> {
        p.noise.validate()?;
        let parts = alone(&p.noise);
        if parts.is_empty() {
            return Err(Error::param("noise", "{}", "name at least one error type"));
        }
        let mut plan = Plan {
            signals: vec![p.signal.clone()],
            jobs: vec![],
        };
        for (_, m) in parts {
            plan.jobs.push(Job {
                signal: 0,
                noise: m,
                runs: p.runs,
                seed: p.seed,
            });
        }
        plan.jobs.push(Job {
            signal: 0,
            noise: p.noise.clone(),
            runs: p.runs,
            seed: p.seed,
        });
        plan.checked()
    }

    /// Parts, combined, RSS.
    fn reduce(p: &Params, plan: &Plan, out: &[JobOutput]) -> Result<Table> {
        check_outputs(plan, out)?;
        let names: Vec<&str> = alone(&p.noise)
            .iter()
            .map(|(part, _)| part.code())
            .chain(["combined"])
            .collect();
        let parts = &out[..out.len() - 1];
        let ss: f64 = parts.iter().map(|o| o.rms_deg.mean.powi(2)).sum();
        let rows = names
            .iter()
            .zip(out)
            .enumerate()
            .map(|(i, (n, o))| Row {
                part: n.to_string(),
                runs: o.runs,
                rms_mean_deg: o.rms_deg.mean,
                rms_sd_deg: o.rms_deg.sd,
                rms_p5_deg: o.rms_deg.p5,
                rms_p95_deg: o.rms_deg.p95,
                share: (i < parts.len() && ss > 0.0).then(|| o.rms_deg.mean.powi(2) / ss),
            })
            .collect();
        let combined = out[out.len() - 1].rms_deg.mean;
        let rss = ss.sqrt();
        Ok(Table {
            rows,
            rss_deg: rss,
            combined_deg: combined,
            combined_over_rss: combined / rss,
        })
    }

    fn csv(t: &Table) -> Result<String> {
        super::rows_csv(&t.rows)
    }

    fn summary(t: &Table) -> serde_json::Value {
        serde_json::to_value(t).expect("tables serialise")
    }

    fn apply(p: &mut Params, o: &super::Overrides) {
        use super::registry::set;
        p.signal = o.signal_or(&p.signal);
        if let Some(w) = o.white_noise {
            p.noise.white_noise = Some(w.into());
        }
        set(&mut p.runs, &o.runs);
        set(&mut p.seed, &o.seed);
    }
}

/// The parts of `noise` alone, as [`crate::Scenario::breakdown`] lists them
/// before the combined one.
fn alone(noise: &NoiseModel) -> Vec<(Part, NoiseModel)> {
    Part::split(noise.clone())
        .into_iter()
        .filter(|(part, _)| *part != Part::Combined)
        .collect()
}
