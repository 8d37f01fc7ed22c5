//! A signal and a noise model made ready for Monte Carlo: the ideal
//! increments computed once and shared by every run ([`IdealIncrements`]),
//! the validated noise model and the seed; [`Prepared::simulate`] runs any
//! range of runs and [`Prepared::summarize`] turns a complete [`RunSet`]
//! into the [`Summary`] every front end shows.
//!
//! ```
//! use gyrodrift::{noise::NoiseModel, signal::Signal, sim::Prepared};
//! let signal = Signal::constant([0.0, 0.0, 1.0].into(), 1.0, 100.0).unwrap();
//! let noise = NoiseModel { white_noise: Some(0.01.into()), ..Default::default() };
//! let p = Prepared::new(&signal, &noise, 42, 100).unwrap();
//! let all = p.simulate(0..8, &mut |_| {});
//! let parts = vec![p.simulate(5..8, &mut |_| {}), p.simulate(0..5, &mut |_| {})];
//! assert_eq!(gyrodrift::sim::RunSet::merge(parts).unwrap(), all);
//! ```

use super::ideal::IdealIncrements;
use super::kernel::{Group, Isa, Out, BLOCK};
use super::runs::RunSet;
use super::summary::Summary;
use crate::error::{Error, Result};
use crate::noise::{MeasurementStage, NoiseModel};
use crate::signal::Signal;
use std::ops::Range;
use std::sync::OnceLock;

/// Largest number of θ(t) points kept per run.
pub const MAX_CURVE_POINTS: usize = 1000;

/// A signal with its ideal increments, a validated noise model and a seed.
#[derive(Debug, Clone)]
pub struct Prepared {
    fs: f64, // Hz
    ideal: IdealIncrements,
    curve_steps: Vec<usize>, // k at which θ_k is kept, 1..=N
    noise: NoiseModel,
    seed: u64,
    /// Misalignment / saturation / quantisation, acting on half-angle
    /// increments (scaled by Δt/2); `None` on the fast path.
    measurement: Option<MeasurementStage>,
    isa: Isa, // the kernel's instruction set (the numbers do not depend on it)
    /// Samples beyond the full scale ([`MeasurementStage::clips`]), None
    /// without a full scale: counted by the first summary, the only reader,
    /// so preparing a part (in each worker, at each search step) does not
    /// pass over the signal for it.
    clipped_samples: OnceLock<Option<u64>>,
    /// The world's vertical (up) in the sensor frame at t = 0, unit: the
    /// runs are also split into tilt and heading.
    vertical: Option<[f64; 3]>,
}

impl Prepared {
    /// Prepares `signal` for `noise` (validated here); keeps θ at up to
    /// `curve_points` (≤ 1000) evenly spaced steps.
    pub fn new(
        signal: &Signal,
        noise: &NoiseModel,
        seed: u64,
        curve_points: usize,
    ) -> Result<Self> {
        noise.validate()?;
        check_signal(signal)?;
        if curve_points == 0 || curve_points > MAX_CURVE_POINTS {
            return Err(Error::param(
                "curve_points",
                curve_points,
                format!("must be in 1..={MAX_CURVE_POINTS}"),
            ));
        }
        let gain = match &noise.scale_factor {
            Some(s) => s.0.map(|s| 1.0 + s),
            None => [1.0; 3],
        };
        let n = signal.len();
        let m = curve_points.min(n);
        Ok(Prepared {
            fs: signal.fs(),
            ideal: IdealIncrements::new(signal, gain),
            curve_steps: (1..=m).map(|j| j * n / m).collect(),
            noise: noise.clone(),
            seed,
            measurement: MeasurementStage::of(noise).map(|m| m.scaled(0.5 * signal.dt())),
            isa: Isa::detect(),
            clipped_samples: OnceLock::new(),
            vertical: None,
        })
    }

    /// The same, simulated with instruction set `isa` (for benchmarks and
    /// tests: every instruction set gives the same bits); an error when
    /// this CPU lacks it.
    pub fn with_isa(mut self, isa: Isa) -> Result<Self> {
        if !isa.available() {
            return Err(Error::resource(format!(
                "this CPU cannot run the kernel's {} path",
                isa.describe()
            )));
        }
        self.isa = isa;
        Ok(self)
    }

    /// The same, also splitting each run's error into tilt and heading about
    /// `vertical`, the world's up in the sensor frame at t = 0 (any length;
    /// see [`super::split`]); an error when it is zero or not finite.
    pub fn with_vertical(mut self, vertical: [f64; 3]) -> Result<Self> {
        self.vertical = Some(super::split::unit_vertical(vertical)?);
        Ok(self)
    }

    /// The world's vertical the runs are split about (unit), if any.
    pub fn vertical(&self) -> Option<[f64; 3]> {
        self.vertical
    }

    /// The kernel's instruction set.
    pub fn isa(&self) -> Isa {
        self.isa
    }

    /// Sampling interval Δt, s.
    pub fn dt(&self) -> f64 {
        1.0 / self.fs
    }

    /// Number of samples N (= steps per run).
    pub fn samples(&self) -> usize {
        self.ideal.len()
    }

    /// Steps k (1..=N) at which θ_k is kept for the curve.
    pub fn curve_steps(&self) -> &[usize] {
        &self.curve_steps
    }

    /// Times of the curve points, s.
    pub fn curve_times(&self) -> Vec<f64> {
        let dt = self.dt();
        self.curve_steps.iter().map(|k| *k as f64 * dt).collect()
    }

    /// How many runs a request for `requested` runs becomes (see
    /// [`NoiseModel::effective_runs`]).
    pub fn effective_runs(&self, requested: u64) -> u64 {
        self.noise.effective_runs(requested)
    }

    /// Simulates runs `runs`; calls `progress(done)` now and then with the
    /// run-steps finished so far in this call (runs × samples at the end).
    pub fn simulate(&self, runs: Range<u64>, progress: &mut dyn FnMut(u64)) -> RunSet {
        let count = runs.end.saturating_sub(runs.start) as usize;
        let mut metrics = Vec::with_capacity(count);
        let mut curves = Vec::with_capacity(count * self.curve_steps.len());
        let ids: Vec<u64> = runs.clone().collect();
        let mut split = self.vertical.map(|_| super::split::SplitRuns::default());
        let out = Out {
            metrics: &mut metrics,
            curves: &mut curves,
            split: split.as_mut(),
            progress,
        };
        super::kernel::simulate_on(self.isa, &self.group(), &ids, out);
        RunSet {
            first_run: runs.start,
            metrics,
            curve_len: self.curve_steps.len(),
            curves,
            split,
        }
    }

    /// The summary (degrees) of a complete set of runs of this scenario.
    pub fn summarize(&self, set: &RunSet) -> Summary {
        Summary::from_runs(set, self.samples(), self.fs, self.curve_times())
            .with_clipped_samples(self.clipped_samples())
    }

    /// The samples whose true rate lies beyond the noise model's full
    /// scale ([`MeasurementStage::clips`]); None without a full scale.
    /// Counted once, on the first call.
    pub fn clipped_samples(&self) -> Option<u64> {
        *self.clipped_samples.get_or_init(|| {
            let stage =
                MeasurementStage::of(&self.noise).filter(|_| self.noise.full_scale.is_some())?;
            Some(count_clipped(self.ideal.signal(), &stage))
        })
    }

    pub(crate) fn group(&self) -> Group<'_> {
        Group {
            ideal: &self.ideal,
            noise: &self.noise,
            dt: self.dt(),
            seed: self.seed,
            curve_steps: &self.curve_steps,
            measurement: self.measurement.as_ref(),
            vertical: self.vertical,
        }
    }
}

/// The samples of `signal` that `stage` clips, in one pass block by block
/// (a built-in model is synthesised as it goes).
fn count_clipped(signal: &Signal, stage: &MeasurementStage) -> u64 {
    let mut block = [nalgebra::Vector3::zeros(); BLOCK];
    let mut clipped = 0;
    for start in (0..signal.len()).step_by(BLOCK) {
        let b = &mut block[..(signal.len() - start).min(BLOCK)];
        signal.block(start, b);
        clipped += b.iter().filter(|w| stage.clips([w.x, w.y, w.z])).count() as u64;
    }
    clipped
}

/// Sampling rates the simulation takes, Hz: with the rate limits of the
/// signal and the noise model they keep every increment finite.
pub const FS_RANGE: [f64; 2] = [1e-3, 1e9];

fn check_signal(signal: &Signal) -> Result<()> {
    let fs = signal.fs();
    if !(fs.is_finite() && fs > 0.0) {
        return Err(Error::param("fs", fs, "must be > 0"));
    }
    if !(FS_RANGE[0]..=FS_RANGE[1]).contains(&fs) {
        return Err(Error::param(
            "fs",
            fs,
            format!("must be within {:e}..{:e} Hz", FS_RANGE[0], FS_RANGE[1]),
        ));
    }
    if signal.is_empty() {
        return Err(Error::signal("the signal has no samples"));
    }
    Ok(())
}
