//! What a scenario will cost before it runs: its run-steps per part, the
//! memory the current layout needs, and a time from a speed per run-step.
//! Computed from the scenario alone — the signal is not built (a synthetic
//! signal's length is duration × fs), so it is cheap enough to show while
//! the user types.
//!
//! ```text
//! Scenario ─ cost() ─► Cost {samples, parts: [{kind, runs, run_steps}], prepared_bytes, results_bytes}
//!          ─ peak_bytes(copies), seconds(workers, ns per run-step)
//! ```
//!
//! **Memory**, following the layout of `sim::prepared`, `sim::ideal` and
//! `sim::kernel`:
//!
//! - one part made ready (a `Prepared`) keeps its signal's samples only when
//!   they are stored: 24 B per sample (3 × f64) for a recording, and for a
//!   synthesised gait of at most [`KEEP_SYNTHESIZED`] samples (kept once
//!   made); nothing per sample for a constant ω or a longer gait, which is
//!   synthesised block by block. The ideal increments are made a block of
//!   [`BLOCK`](crate::sim::BLOCK) samples at a time and shared by a wave of [`WAVE`] runs, so a
//!   working copy needs a fixed [`WORKING_SET_BYTES`] (the wave's run states
//!   and the block's increments and noise draws, ≈ 0.5 KB per run plus 80 KB;
//!   read from the struct sizes, approximate) —
//!   `prepared_bytes = 24 · N_kept + WORKING_SET_BYTES`;
//! - each run keeps its metrics (3 × f64) and its curve (curve points ×
//!   f64): `results_bytes = Σ_parts runs · (24 + 8·min(curve_points, N))`;
//! - the peak holds `copies` prepared parts at once (the page: one per
//!   worker plus the one that summarises; the CLI: 1 per thread) and the
//!   results twice (the partial results and their merge):
//!   `peak_bytes(copies) = copies · prepared_bytes + 2 · results_bytes`.
//!
//! **Time** = Σ_parts run_steps · ns per run-step / workers. Without a
//! measured speed, [`PartCost::ns_per_run_step`] is a built-in figure per
//! error type: one wasm worker's ns per run-step measured with
//! `node scripts/bench-wasm.mjs` (60 s at 128 Hz, 200 runs, best of 3) on
//! the project's 2-core machine under load (load average ≈ 5): rb 30, sf
//! 32, wn 43, bi 67, combined 82, and 20 more when a misalignment,
//! saturation or quantisation stage runs (the stage alone: rb's 30 and
//! those 20). They err on the slow side.
//!
//! ```
//! use gyrodrift::Scenario;
//! let sc = Scenario::from_json(r#"{"signal": {"gait": {"model": "lower-back"}},
//!     "duration": 36000, "fs": 1000, "noise": {"white_noise": 0.05}, "runs": 10}"#).unwrap();
//! let c = sc.cost().unwrap();
//! assert_eq!(c.samples, 36_000_000);
//! assert_eq!(c.run_steps, 360_000_000);
//! // The 10 h at 1000 Hz of the issue: the gait is synthesised block by block.
//! assert_eq!(c.prepared_bytes, gyrodrift::cost::WORKING_SET_BYTES);
//! ```

use crate::error::Result;
use crate::noise::{NoiseKind, NoiseModel};
use crate::scenario::{Part, Scenario};
use crate::signal::{sample_count, SignalSource, DEFAULT_DURATION, DEFAULT_FS, KEEP_SYNTHESIZED};
use crate::sim::WAVE;
use serde::Serialize;

/// Bytes per sample of a signal that keeps its samples.
pub const SIGNAL_BYTES_PER_SAMPLE: u64 = 24;
/// Bytes of one working copy of a part beside its signal: a wave's run
/// states (≈ 0.5 KB per run) and one block's ideal increments and noise
/// draws (≈ 80 KB); approximate.
pub const WORKING_SET_BYTES: u64 = WAVE as u64 * 512 + 80 * 1024;
/// Bytes per run of its metrics (RMS, final, max θ).
pub const METRICS_BYTES_PER_RUN: u64 = 24;
/// Bytes per curve point per run.
pub const CURVE_BYTES_PER_POINT: u64 = 8;

/// One part of a scenario (a type alone, or combined).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PartCost {
    /// The part's code ([`Part::code`]): `rb`, `sf`, `wn`, `bi`, `ms` or `combined`.
    pub kind: &'static str,
    /// Effective Monte Carlo runs.
    pub runs: u64,
    /// runs × samples.
    pub run_steps: u64,
    /// Built-in speed of one wasm worker on this part, ns per run-step.
    pub ns_per_run_step: f64,
}

/// A scenario's cost ([`Scenario::cost`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Cost {
    /// Samples per run N.
    pub samples: usize,
    /// Sampling rate, Hz.
    pub fs: f64,
    /// The parts in the order of [`Scenario::breakdown`].
    pub parts: Vec<PartCost>,
    /// Run-steps of every part.
    pub run_steps: u64,
    /// One prepared part: the samples it keeps and its working set, bytes.
    pub prepared_bytes: u64,
    /// Every run's metrics and curve, every part, bytes.
    pub results_bytes: u64,
}

impl Cost {
    /// Peak memory with `copies` prepared parts alive at once, bytes.
    pub fn peak_bytes(&self, copies: u64) -> u64 {
        copies * self.prepared_bytes + 2 * self.results_bytes
    }

    /// Time on `workers` workers at the built-in speeds, s.
    pub fn seconds(&self, workers: u64) -> f64 {
        let ns: f64 = self
            .parts
            .iter()
            .map(|p| p.run_steps as f64 * p.ns_per_run_step)
            .sum();
        ns * 1e-9 / workers.max(1) as f64
    }
}

impl Scenario {
    /// The scenario's run-steps, memory and built-in time, without
    /// building its signal (a recording file is read, natively).
    pub fn cost(&self) -> Result<Cost> {
        self.validate()?;
        let (samples, fs, kept) = self.extent()?;
        let model = self.noise_model(fs)?;
        let parts = part_costs(&model, self.runs, samples);
        let points = self.curve_points.min(samples) as u64;
        let results_bytes = parts
            .iter()
            .map(|p| p.runs * (METRICS_BYTES_PER_RUN + CURVE_BYTES_PER_POINT * points))
            .sum();
        Ok(Cost {
            samples,
            fs,
            run_steps: parts.iter().map(|p| p.run_steps).sum(),
            parts,
            prepared_bytes: SIGNAL_BYTES_PER_SAMPLE * kept as u64 + WORKING_SET_BYTES,
            results_bytes,
        })
    }

    /// (samples N, fs in Hz, samples the signal keeps).
    fn extent(&self) -> Result<(usize, f64, usize)> {
        let synthetic = |constant: bool| {
            let fs = self.fs.unwrap_or(DEFAULT_FS);
            let n = sample_count(self.duration.unwrap_or(DEFAULT_DURATION), fs)?;
            let kept = if constant || n > KEEP_SYNTHESIZED {
                0
            } else {
                n
            };
            Ok((n, fs, kept))
        };
        match &self.signal {
            SignalSource::Constant { .. } => synthetic(true),
            SignalSource::Gait { .. } | SignalSource::Harmonics(_) => synthetic(false),
            SignalSource::Csv {
                stride_average: true,
                ..
            }
            | SignalSource::Samples {
                stride_average: true,
                ..
            } => synthetic(false),
            SignalSource::Samples { fs, omega, .. } => Ok((omega.len(), *fs, omega.len())),
            SignalSource::Csv { .. } => {
                let s = self.build_signal()?;
                Ok((s.len(), s.fs(), s.len()))
            }
        }
    }
}

/// The parts of `model` as [`Scenario::breakdown`] lists them.
fn part_costs(model: &NoiseModel, runs: u64, samples: usize) -> Vec<PartCost> {
    Part::split(model.clone())
        .into_iter()
        .map(|(part, m)| {
            let runs = m.effective_runs(runs);
            let stage = if m.has_measurement_stage() { 20.0 } else { 0.0 };
            PartCost {
                kind: part.code(),
                runs,
                run_steps: runs * samples as u64,
                ns_per_run_step: builtin_ns(part) + stage,
            }
        })
        .collect()
}

/// One wasm worker's ns per run-step by type (see the module's doc).
fn builtin_ns(part: Part) -> f64 {
    match part {
        Part::Alone(NoiseKind::ResidualBias) | Part::MeasurementStage => 30.0,
        Part::Alone(NoiseKind::ScaleFactor) => 32.0,
        Part::Alone(NoiseKind::WhiteNoise) => 43.0,
        Part::Alone(NoiseKind::BiasInstability) => 67.0,
        Part::Combined => 82.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scenario(text: &str) -> Scenario {
        Scenario::from_json(text).unwrap()
    }

    /// The parts and their runs are those of breakdown and of each part's
    /// prepared simulation; run-steps are runs × samples of the built signal.
    #[test]
    fn parts_and_run_steps_follow_breakdown() {
        let sc = scenario(
            r#"{"signal": {"gait": {"model": "foot"}}, "duration": 7, "fs": 90, "runs": 13,
                "noise": {"residual_bias": [0.001, 0, 0], "white_noise": 0.01,
                          "bias_instability": {"random_walk": {"step": 1e-4}}}}"#,
        );
        let c = sc.cost().unwrap();
        let signal = sc.build_signal().unwrap();
        assert_eq!((c.samples, c.fs), (signal.len(), signal.fs()));
        let parts = sc.breakdown().unwrap();
        assert_eq!(c.parts.len(), parts.len());
        for (pc, (kind, part)) in c.parts.iter().zip(&parts) {
            let p = part.prepare().unwrap();
            assert_eq!(pc.kind, kind.code());
            assert_eq!(pc.runs, p.effective_runs(part.runs));
            assert_eq!(pc.run_steps, pc.runs * signal.len() as u64);
        }
        assert_eq!(
            c.run_steps,
            c.parts.iter().map(|p| p.run_steps).sum::<u64>()
        );
        // rb is deterministic (1 run), wn, bi and combined 13: 1 + 3·13 runs of 630 samples.
        assert_eq!(c.run_steps, 40 * 630);
        assert_eq!(c.results_bytes, 40 * (24 + 8 * 630));
        // A short gait is kept once synthesised.
        assert_eq!(c.prepared_bytes, 24 * 630 + WORKING_SET_BYTES);
        assert_eq!(
            c.peak_bytes(3),
            3 * (24 * 630 + WORKING_SET_BYTES) + 2 * 40 * (24 + 8 * 630)
        );
    }

    /// A constant ω keeps no samples; a single type has no combined part;
    /// time scales with the workers.
    #[test]
    fn a_constant_signal_costs_its_working_set_only() {
        let sc = scenario(
            r#"{"signal": {"constant": {"omega": [0, 0, 1]}}, "duration": 100, "fs": 100,
                "noise": {"white_noise": 0.01}, "runs": 8, "curve_points": 50}"#,
        );
        let c = sc.cost().unwrap();
        assert_eq!(c.parts.len(), 1);
        assert_eq!(c.prepared_bytes, WORKING_SET_BYTES);
        assert_eq!(c.results_bytes, 8 * (24 + 8 * 50));
        assert!((c.seconds(1) - 80_000.0 * 43e-9).abs() < 1e-12);
        assert!((c.seconds(4) - c.seconds(1) / 4.0).abs() < 1e-15);
        let e = scenario(r#"{"signal": {"constant": {"omega": [0, 0, 1]}}, "duration": 1e12}"#)
            .cost()
            .unwrap_err();
        assert_eq!(e.field.as_deref(), Some("duration"));
    }
}
