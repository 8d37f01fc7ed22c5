//! Studies: the paper's experiments and the extensions, each many
//! scenarios reduced to a table.
//!
//! Every study is split in two pure steps so any front end can run it:
//!
//! ```text
//! Params ─► plan() ─► Plan { signals, jobs }        (what to simulate)
//!   each Job ─► run_job(&plan, job) ─► JobOutput      (independent; any thread or web worker)
//! Params + Plan + [JobOutput] ─► reduce() ─► Table    (pure; serde JSON, CSV rows)
//! ```
//!
//! A job is one scenario: a signal of the plan (by index, so a recording is
//! held once), a noise model in simulation units, a run count and a seed.
//! Job seeds are derived from the study seed and the job index
//! ([`job_seed`]), so jobs draw independent noise (the rank tests across
//! jobs need independent samples) and a job's numbers depend only on the
//! study seed and its place in the plan — never on threads or workers.
//! Natively, [`run_plan`] spreads the runs of each Monte Carlo job over
//! `threads` threads with [`crate::sim::parallel::simulate`], and runs
//! consecutive one-run (deterministic) jobs side by side.
//!
//! Studies: [`levels`] (Fig. 3), [`sphere`] (Fig. 4 and 7), [`magnitude`]
//! (Fig. 5), [`mounting`], [`rate`], [`budget`]; [`analytical`] holds the
//! closed forms the residual-bias results are set beside (eq. A9).
//!
//! ```
//! use gyrodrift::study::{magnitude, run_plan, Study as _};
//! let params = magnitude::Params { magnitudes: vec![0.0, 1.0], duration: 10.0, runs: 20,
//!     kinds: vec![gyrodrift::noise::NoiseKind::ScaleFactor], ..Default::default() };
//! let plan = magnitude::Magnitude::plan(&params).unwrap();
//! let out = run_plan(&plan, 1, &Default::default()).unwrap();
//! let table = magnitude::Magnitude::reduce(&params, &plan, &out).unwrap();
//! // scale factor on ω = 0 gives no error; on |ω| = 1 rad/s it drifts
//! assert_eq!(table.rows[0].rms_mean_deg, 0.0);
//! assert!(table.rows[1].rms_mean_deg > 1.0);
//! ```

pub mod analytical;
pub mod budget;
pub mod columns;
pub mod grid;
pub mod levels;
pub mod magnitude;
pub mod mounting;
pub mod paper;
pub mod rate;
pub mod registry;
pub mod sphere;

pub use registry::{configure, names, Configured, Overrides, Reduced, Study};

use crate::error::{Error, Result};
use crate::noise::{BiasInstability, NoiseKind, NoiseModel, ResidualBias};
use crate::signal::{Signal, SignalSource};
use crate::sim::{Prepared, RunSet, Stats};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// A signal used by a study's jobs: a source with the duration (s) and
/// sampling rate (Hz) of synthetic sources.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SignalSpec {
    /// A name for tables (e.g. `constant`, `gait:foot`, a file name).
    pub name: String,
    /// Where the signal comes from.
    pub source: SignalSource,
    /// Duration of synthetic sources, s.
    pub duration: Option<f64>,
    /// Sampling rate of synthetic sources, Hz.
    pub fs: Option<f64>,
}

impl SignalSpec {
    /// A constant ω (rad/s) for `duration` (s) at `fs` (Hz).
    pub fn constant(name: impl Into<String>, omega: Vector3<f64>, duration: f64, fs: f64) -> Self {
        SignalSpec {
            name: name.into(),
            source: SignalSource::Constant { omega },
            duration: Some(duration),
            fs: Some(fs),
        }
    }

    /// A recorded or synthesised signal held as samples.
    pub fn samples(name: impl Into<String>, signal: &Signal) -> Self {
        SignalSpec {
            name: name.into(),
            source: SignalSource::Samples {
                fs: signal.fs(),
                omega: signal.samples().to_vec(),
                stride_average: false,
            },
            duration: None,
            fs: None,
        }
    }

    /// Builds the signal.
    pub fn build(&self) -> Result<Signal> {
        self.source.build(self.duration, self.fs)
    }
}

/// One scenario of a study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Job {
    /// Index into [`Plan::signals`].
    pub signal: usize,
    /// Gyro errors, simulation units.
    pub noise: NoiseModel,
    /// Monte Carlo runs requested (1 is simulated when nothing is random).
    pub runs: u64,
    /// Seed of this job's random streams.
    pub seed: u64,
}

impl Job {
    /// Runs simulated for this job ([`NoiseModel::effective_runs`]).
    pub fn effective_runs(&self) -> u64 {
        self.noise.effective_runs(self.runs)
    }
}

/// What a study simulates.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// The signals, each built once per job that uses it.
    pub signals: Vec<SignalSpec>,
    /// The jobs, independent of one another.
    pub jobs: Vec<Job>,
}

impl Plan {
    /// Adds a job on signal `signal` with seed [`job_seed`]`(seed, index)`; returns its index.
    pub fn push(&mut self, signal: usize, noise: NoiseModel, runs: u64, seed: u64) -> usize {
        let i = self.jobs.len();
        self.jobs.push(Job {
            signal,
            noise,
            runs,
            seed: job_seed(seed, i as u64),
        });
        i
    }

    /// The plan, once every job asks for at least one run (each study's
    /// `plan()` ends with this, so no front end reaches a run with no runs).
    pub fn checked(self) -> Result<Plan> {
        match self.jobs.iter().find(|j| j.runs == 0) {
            Some(_) => Err(Error::param(
                "runs",
                0,
                "must be at least 1 (Monte Carlo runs per scenario)",
            )),
            None => Ok(self),
        }
    }

    /// Run-steps this plan costs (Σ simulated runs × samples), for sizing and progress.
    pub fn run_steps(&self) -> Result<u64> {
        let lens: Vec<u64> = self
            .signals
            .iter()
            .map(|s| s.build().map(|s| s.len() as u64))
            .collect::<Result<_>>()?;
        Ok(self
            .jobs
            .iter()
            .map(|j| lens[j.signal] * j.effective_runs())
            .sum())
    }
}

/// What one job yields: the statistics of its runs (degrees) and each
/// run's RMS error (degrees, run order) for the statistical tests.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JobOutput {
    /// Runs simulated.
    pub runs: u64,
    /// RMS of θ over time, over runs, degrees.
    pub rms_deg: Stats,
    /// Final θ, over runs, degrees.
    pub final_deg: Stats,
    /// Largest θ, over runs, degrees.
    pub max_deg: Stats,
    /// Per-run RMS θ, degrees.
    pub rms_runs_deg: Vec<f64>,
}

impl JobOutput {
    /// Summarises the complete run set of a job.
    pub fn from_runs(set: &RunSet) -> JobOutput {
        JobOutput {
            runs: set.len() as u64,
            rms_deg: set.stats_deg(|m| m.rms),
            final_deg: set.stats_deg(|m| m.last),
            max_deg: set.stats_deg(|m| m.max),
            rms_runs_deg: set.metrics.iter().map(|m| m.rms.to_degrees()).collect(),
        }
    }
}

/// A job's seed: SplitMix64 of the study seed and the job index, so that
/// jobs are independent and a study seed names the whole study.
pub fn job_seed(seed: u64, index: u64) -> u64 {
    let mut z = seed
        ^ index
            .wrapping_mul(0x9E37_79B9_7F4A_7C15)
            .wrapping_add(0x632B_E59B_D9B4_E019);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The job's signal built and prepared with one curve point (a study keeps
/// only the per-run metrics).
pub fn prepare(plan: &Plan, job: &Job) -> Result<Prepared> {
    let spec = plan.signals.get(job.signal).ok_or_else(|| {
        Error::param(
            "job.signal",
            job.signal,
            format!("the plan has {} signals", plan.signals.len()),
        )
    })?;
    Prepared::new(&spec.build()?, &job.noise, job.seed, 1)
}

/// Runs one job on the calling thread (what a web worker does).
pub fn run_job(plan: &Plan, job: &Job) -> Result<JobOutput> {
    let p = prepare(plan, job)?;
    let set = p.simulate(0..job.effective_runs(), &mut |_| {});
    Ok(JobOutput::from_runs(&set))
}

/// Runs every job of `plan` on `threads` threads (0 = all cores); adds
/// finished runs to `done`. Jobs of many runs are simulated one after
/// another, their runs spread over the threads by
/// [`crate::sim::parallel::simulate`]; consecutive jobs of few runs (the
/// deterministic ones) are spread over the threads whole. Outputs are in
/// plan order and bit-identical for every thread count.
#[cfg(not(target_arch = "wasm32"))]
pub fn run_plan(
    plan: &Plan,
    threads: usize,
    done: &std::sync::atomic::AtomicU64,
) -> Result<Vec<JobOutput>> {
    use rayon::prelude::*;
    use std::sync::atomic::Ordering;
    let small = |job: &Job| job.effective_runs() <= crate::sim::parallel::CHUNK;
    let pool = crate::sim::parallel::pool(threads)?;
    let mut out = Vec::with_capacity(plan.jobs.len());
    let mut i = 0;
    while i < plan.jobs.len() {
        if small(&plan.jobs[i]) {
            let end = (i..plan.jobs.len())
                .find(|j| !small(&plan.jobs[*j]))
                .unwrap_or(plan.jobs.len());
            let part: Vec<Result<JobOutput>> = pool.install(|| {
                plan.jobs[i..end]
                    .par_iter()
                    .map(|job| {
                        let o = run_job(plan, job)?;
                        done.fetch_add(o.runs, Ordering::Relaxed);
                        Ok(o)
                    })
                    .collect()
            });
            for o in part {
                out.push(o?);
            }
            i = end;
        } else {
            let job = &plan.jobs[i];
            let p = prepare(plan, job)?;
            let set = crate::sim::parallel::simulate(&p, 0..job.effective_runs(), threads, done)?;
            out.push(JobOutput::from_runs(&set));
            i += 1;
        }
    }
    Ok(out)
}

/// Checks that `outputs` answer `plan` (one per job).
pub fn check_outputs(plan: &Plan, outputs: &[JobOutput]) -> Result<()> {
    if outputs.len() != plan.jobs.len() {
        return Err(Error::param(
            "outputs",
            outputs.len(),
            format!("the plan has {} jobs", plan.jobs.len()),
        ));
    }
    Ok(())
}

/// How the bias-instability level of a study is read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BiReading {
    /// Level = rate-random-walk coefficient K, rad/s/√s (σ_step = K·√Δt):
    /// the same physical noise at every sampling rate. The reproduction's choice.
    #[default]
    RateRandomWalk,
    /// Level = per-sample step σ_step, rad/s.
    Step,
}

/// Level of one error type, in its own unit: RB |b| rad/s (signed: along −d
/// when negative), SF fraction, WN per-sample σ rad/s, BI see [`BiReading`].
pub fn noise_at(
    kind: NoiseKind,
    level: f64,
    bias_direction: Vector3<f64>,
    bi: BiReading,
) -> NoiseModel {
    let mut m = NoiseModel::default();
    match kind {
        NoiseKind::ResidualBias => {
            m.residual_bias = Some(ResidualBias::Fixed(bias_direction.normalize() * level))
        }
        NoiseKind::ScaleFactor => m.scale_factor = Some(level.into()),
        NoiseKind::WhiteNoise => m.white_noise = Some(level.into()),
        NoiseKind::BiasInstability => {
            m.bias_instability = Some(match bi {
                BiReading::RateRandomWalk => BiasInstability::RateRandomWalk { k: level.into() },
                BiReading::Step => BiasInstability::RandomWalk { step: level.into() },
            })
        }
    }
    m
}

/// The unit of a level of `kind`.
pub fn level_unit(kind: NoiseKind, bi: BiReading) -> &'static str {
    match (kind, bi) {
        (NoiseKind::ResidualBias, _) => "rad/s",
        (NoiseKind::ScaleFactor, _) => "fraction",
        (NoiseKind::WhiteNoise, _) => "rad/s per sample",
        (NoiseKind::BiasInstability, BiReading::RateRandomWalk) => "rad/s/sqrt(s)",
        (NoiseKind::BiasInstability, BiReading::Step) => "rad/s per sample",
    }
}

/// The paper's largest level of each type (RB 0.004 rad/s, SF 2.5 %, WN 0.05 rad/s, BI 0.002).
pub fn max_level(kind: NoiseKind) -> f64 {
    match kind {
        NoiseKind::ResidualBias => 0.004,
        NoiseKind::ScaleFactor => 0.025,
        NoiseKind::WhiteNoise => 0.05,
        NoiseKind::BiasInstability => 0.002,
    }
}

/// The homogeneous residual-bias direction (equal components), unit vector.
pub fn homogeneous() -> Vector3<f64> {
    Vector3::new(1.0, 1.0, 1.0).normalize()
}

/// Writes `rows` as CSV with a header from the field names.
pub fn rows_csv<R: Serialize>(rows: &[R]) -> Result<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r)
            .map_err(|e| Error::input(format!("cannot write CSV: {e}")))?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| Error::input(format!("cannot write CSV: {e}")))?;
    String::from_utf8(bytes).map_err(|e| Error::input(e.to_string()))
}

pub(crate) fn parse_kinds(kinds: &[NoiseKind]) -> Result<()> {
    if kinds.is_empty() {
        return Err(Error::param(
            "kinds",
            "[]",
            "name at least one error type (rb, sf, wn, bi)",
        ));
    }
    Ok(())
}
