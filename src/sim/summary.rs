//! What every front end shows: per-metric statistics over the Monte Carlo
//! runs and the θ(t) curve with its band, in degrees.
//!
//! Statistics ([`Stats`], see [`crate::stats::descriptive`]) are computed
//! from runs in run order, so the summary of a merged [`RunSet`] is
//! bit-identical however the runs were split.
//!
//! Warnings: θ is the smallest angle between the true and the computed
//! orientation, so it never exceeds 180°; a run whose θ passes
//! [`QUARTER_TURN_DEG`] is counted, and one whose θ comes within
//! [`WRAP_MARGIN_DEG`] of 180° has (or nearly has) wrapped, after which its
//! RMS no longer measures drift. [`Summary::warnings`] says both in words,
//! with the share of runs.
//!
//! ```
//! use gyrodrift::{noise::NoiseModel, signal::Signal, sim::Prepared};
//! let signal = Signal::constant([0.0, 0.0, 1.0].into(), 1.0, 100.0).unwrap();
//! let noise = NoiseModel { white_noise: Some(0.01.into()), ..Default::default() };
//! let p = Prepared::new(&signal, &noise, 42, 10).unwrap();
//! let s = p.summarize(&p.simulate(0..8, &mut |_| {}));
//! assert_eq!((s.runs, s.samples, s.curve.t.len()), (8, 100, 10));
//! ```

use super::runs::{RunMetrics, RunSet};
use crate::stats::{percentile_sorted, Stats};
use serde::{Deserialize, Serialize};

/// θ(t) over runs at the kept points.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Curve {
    /// Time of each point, s.
    pub t: Vec<f64>,
    /// Mean θ over runs, degrees.
    pub mean_deg: Vec<f64>,
    /// 5th percentile of θ over runs, degrees.
    pub p5_deg: Vec<f64>,
    /// 95th percentile of θ over runs, degrees.
    pub p95_deg: Vec<f64>,
    /// Median of θ over runs, degrees.
    pub p50_deg: Vec<f64>,
}

/// θ beyond which a run is counted as having passed a quarter turn, degrees.
pub const QUARTER_TURN_DEG: f64 = 90.0;
/// A run whose largest θ is within this of 180° has wrapped (or nearly), degrees.
pub const WRAP_MARGIN_DEG: f64 = 1.0;

/// The result of one scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Monte Carlo runs summarised (1 for a deterministic model).
    pub runs: u64,
    /// Samples per run N.
    pub samples: usize,
    /// Sampling rate, Hz.
    pub fs: f64,
    /// Duration N/fs, s.
    pub duration: f64,
    /// RMS of θ_k over k = 1..N, degrees.
    pub rms_deg: Stats,
    /// Final θ_N, degrees.
    pub final_deg: Stats,
    /// Largest θ_k, degrees.
    pub max_deg: Stats,
    /// θ(t), degrees.
    pub curve: Curve,
    /// Runs whose θ passed 90°.
    pub runs_past_90_deg: u64,
    /// Runs whose θ came within 1° of 180°, where θ wraps.
    pub runs_near_180_deg: u64,
    /// The warnings of those counts and of `clipped_samples`, in words
    /// (empty when all are 0).
    pub warnings: Vec<String>,
    /// Samples whose true rate, through misalignment and scale factor, is
    /// beyond the full scale ([`crate::noise::MeasurementStage::clips`]);
    /// None without a full scale. With no additive error these are the
    /// samples the measurement clips.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clipped_samples: Option<u64>,
    /// The tilt part of θ (angle between the true and the estimated
    /// vertical), when the scenario gives the world's vertical.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tilt: Option<SplitSummary>,
    /// The heading part of θ (the error's twist about the vertical).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heading: Option<SplitSummary>,
}

/// Tilt or heading over the runs, shaped as [`Summary`]'s θ fields, degrees.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SplitSummary {
    /// RMS over k = 1..N, degrees.
    pub rms_deg: Stats,
    /// Final value, degrees.
    pub final_deg: Stats,
    /// Largest value, degrees.
    pub max_deg: Stats,
    /// Over time, degrees.
    pub curve: Curve,
}

impl Summary {
    /// Summarises a complete set of runs. `t` are the curve times (s).
    pub fn from_runs(set: &RunSet, samples: usize, fs: f64, t: Vec<f64>) -> Summary {
        let r = set.len();
        let split = |metrics: &[RunMetrics], curves: &[f64]| {
            let stats = |f: fn(&RunMetrics) -> f64| {
                let values: Vec<f64> = metrics.iter().map(f).collect();
                Stats::of(&values).scaled(180.0 / std::f64::consts::PI)
            };
            SplitSummary {
                rms_deg: stats(|m| m.rms),
                final_deg: stats(|m| m.last),
                max_deg: stats(|m| m.max),
                curve: curve(curves, r, set.curve_len, t.clone()),
            }
        };
        let tilt = set.split.as_ref().map(|s| split(&s.tilt, &s.tilt_curves));
        let heading = set
            .split
            .as_ref()
            .map(|s| split(&s.heading, &s.heading_curves));
        let count = |deg_min: f64| {
            let rad = deg_min.to_radians();
            set.metrics.iter().filter(|m| m.max >= rad).count() as u64
        };
        let runs_past_90_deg = count(QUARTER_TURN_DEG);
        let runs_near_180_deg = count(180.0 - WRAP_MARGIN_DEG);
        Summary {
            runs: r as u64,
            samples,
            fs,
            duration: samples as f64 / fs,
            rms_deg: set.stats_deg(|m| m.rms),
            final_deg: set.stats_deg(|m| m.last),
            max_deg: set.stats_deg(|m| m.max),
            curve: curve(&set.curves, r, set.curve_len, t),
            runs_past_90_deg,
            runs_near_180_deg,
            warnings: warnings(runs_past_90_deg, runs_near_180_deg, r as u64),
            clipped_samples: None,
            tilt,
            heading,
        }
    }

    /// The same, with `clipped` samples of `self.samples` beyond the full
    /// scale (None: no full scale), and a warning when there are any.
    pub fn with_clipped_samples(mut self, clipped: Option<u64>) -> Summary {
        if let Some(n) = clipped.filter(|n| *n > 0) {
            let pct =
                crate::noise::units::round_significant(100.0 * n as f64 / self.samples as f64, 3);
            self.warnings.push(format!(
                "the movement is beyond the full scale on {pct} % of samples ({n} of {}): \
                 the measured rate clips there",
                self.samples
            ));
        }
        self.clipped_samples = clipped;
        self
    }
}

/// Mean, 5th, 50th and 95th percentile over `r` runs of `curves` (rad,
/// run-major, `m` points per run) at times `t`, in degrees.
fn curve(curves: &[f64], r: usize, m: usize, t: Vec<f64>) -> Curve {
    let deg = 180.0 / std::f64::consts::PI;
    let mut column = vec![0.0; r];
    let (mut mean_deg, mut p5_deg, mut p95_deg, mut p50_deg) = (
        Vec::with_capacity(m),
        Vec::with_capacity(m),
        Vec::with_capacity(m),
        Vec::with_capacity(m),
    );
    for j in 0..m {
        for (i, c) in column.iter_mut().enumerate() {
            *c = curves[i * m + j];
        }
        mean_deg.push(column.iter().sum::<f64>() / r as f64 * deg);
        column.sort_by(f64::total_cmp);
        p5_deg.push(percentile_sorted(&column, 5.0) * deg);
        p95_deg.push(percentile_sorted(&column, 95.0) * deg);
        p50_deg.push(percentile_sorted(&column, 50.0) * deg);
    }
    Curve {
        t,
        mean_deg,
        p5_deg,
        p95_deg,
        p50_deg,
    }
}

/// The warnings of `past_90` and `near_180` runs out of `runs`.
fn warnings(past_90: u64, near_180: u64, runs: u64) -> Vec<String> {
    let share = |n: u64| {
        let pct = crate::noise::units::round_significant(100.0 * n as f64 / runs as f64, 3);
        format!("{pct} % of runs ({n} of {runs})")
    };
    let mut out = Vec::new();
    if past_90 > 0 {
        out.push(format!(
            "θ passed {QUARTER_TURN_DEG}° in {}: the computed orientation is then off by more than a quarter turn",
            share(past_90)
        ));
    }
    if near_180 > 0 {
        out.push(format!(
            "θ reached 180° (within {WRAP_MARGIN_DEG}°) in {}: θ is the smallest angle between the true and the \
             computed orientation, so it wraps at 180° and falls again; past 180° the RMS no longer measures drift",
            share(near_180)
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Counts and shares of runs past 90° and near 180° from the runs'
    /// largest θ; the median curve is each point's middle run.
    #[test]
    fn warnings_count_the_runs_past_a_quarter_turn_and_near_a_half_turn() {
        let m = |max_deg: f64| RunMetrics {
            rms: 0.0,
            last: 0.0,
            max: max_deg.to_radians(),
        };
        let set = RunSet {
            first_run: 0,
            metrics: vec![m(10.0), m(95.0), m(179.5), m(120.0)],
            curve_len: 1,
            curves: vec![0.1, 0.4, 0.3, 0.2],
            split: None,
        };
        let s = Summary::from_runs(&set, 10, 10.0, vec![1.0]);
        assert_eq!((s.runs_past_90_deg, s.runs_near_180_deg), (3, 1));
        assert_eq!(s.warnings.len(), 2);
        assert!(
            s.warnings[0].contains("75 % of runs (3 of 4)"),
            "{}",
            s.warnings[0]
        );
        assert!(
            s.warnings[1].contains("25 % of runs (1 of 4)")
                && s.warnings[1].contains("RMS no longer")
        );
        assert!((s.curve.p50_deg[0] - 0.25f64.to_degrees()).abs() < 1e-12);
        let calm = RunSet {
            metrics: vec![m(89.9)],
            curves: vec![0.1],
            ..set
        };
        assert!(Summary::from_runs(&calm, 10, 10.0, vec![1.0])
            .warnings
            .is_empty());
    }
}
