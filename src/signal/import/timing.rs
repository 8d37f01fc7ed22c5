//! Sampling from a time axis (a time column, or a packet counter at a
//! given rate): the unit when the header does not say it, the rate, jitter
//! and gaps, the segments long gaps leave, and resampling onto a uniform grid.
//!
//! Unit heuristic (flagged as guessed): the median step d of the raw time
//! values is read in the largest of s, ms, µs, ns that makes d ≤ 1 s, i.e.
//! a rate of at least 1 Hz. Irregular sampling: the jitter is the standard
//! deviation of the steps over their median; a gap is a step longer than
//! 1.5 medians. A long gap — longer than [`LONG_GAP`] = 0.1 s and than 3
//! medians — is never interpolated across: it splits the recording into
//! [`Segment`]s, of which one is used. A segment with jitter above 1 % or
//! any (short) gap is resampled by linear interpolation onto
//! t_0 + k/fs, k = 0..⌊(t_end − t_0)·fs⌋.
//!
//! ```
//! use gyrodrift::signal::import::timing::{analyse, split};
//! let mut t: Vec<f64> = (0..100).map(|k| k as f64 * 0.01).collect();
//! let a = analyse(&t);
//! assert!((1.0 / a.median_dt - 100.0).abs() < 1e-9);
//! assert_eq!(a.gaps, 0);
//! assert!(!a.irregular());
//! t.extend((0..50).map(|k| 2.0 + k as f64 * 0.01)); // 1.01 s without samples
//! assert_eq!(split(&t, analyse(&t).median_dt), [[0, 100], [100, 150]]); // row ranges
//! ```

use super::columns::TimeUnit;
use crate::stats::percentile_sorted;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Jitter (SD of steps / median step) above which a recording is resampled.
pub const MAX_JITTER: f64 = 0.01;
/// A step longer than this many median steps is a gap.
pub const GAP_FACTOR: f64 = 1.5;
/// A gap longer than this (s) and than [`LONG_GAP_FACTOR`] median steps
/// splits the recording into segments.
pub const LONG_GAP: f64 = 0.1;
/// A long gap is also longer than this many median steps.
pub const LONG_GAP_FACTOR: f64 = 3.0;

/// A part of a recording between long gaps.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Segment {
    /// Start, s from the recording's first sample.
    pub start: f64,
    /// Duration of its signal (samples / fs), s.
    pub duration: f64,
    /// Rows of the file in it.
    pub rows: usize,
    /// Samples of its signal at the recording's rate.
    pub samples: usize,
}

/// Regularity of a time axis (seconds).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Timing {
    /// Median step, s.
    pub median_dt: f64,
    /// Mean step (span over steps), s.
    pub mean_dt: f64,
    /// Standard deviation of the steps over the median step (fraction).
    pub jitter: f64,
    /// Steps longer than 1.5 median steps.
    pub gaps: usize,
    /// Of those, steps longer than [`LONG_GAP`] and 3 median steps.
    #[serde(default)]
    pub long_gaps: usize,
    /// Longest step, s.
    pub largest_step: f64,
    /// The samples were resampled onto a uniform grid.
    pub resampled: bool,
    /// The time axis is the packet counter at the given rate.
    #[serde(default)]
    pub from_counter: bool,
    /// The segments long gaps leave (empty without long gaps).
    #[serde(default)]
    pub segments: Vec<Segment>,
    /// The segment used, 1-based (when there are segments).
    #[serde(default)]
    pub segment: Option<usize>,
}

impl Timing {
    /// Jitter above [`MAX_JITTER`] or a gap.
    pub fn irregular(&self) -> bool {
        self.jitter > MAX_JITTER || self.gaps > 0
    }
}

/// Steps of an increasing time axis `t` (s, at least two values).
pub fn analyse(t: &[f64]) -> Timing {
    let mut d: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let n = d.len() as f64;
    let mean = d.iter().sum::<f64>() / n;
    let sd = (d.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n).sqrt();
    let largest_step = d.iter().cloned().fold(0.0, f64::max);
    d.sort_by(f64::total_cmp);
    let median_dt = percentile_sorted(&d, 50.0);
    let gaps = d.iter().filter(|&&x| x > GAP_FACTOR * median_dt).count();
    let long_gaps = d.iter().filter(|&&x| is_long(x, median_dt)).count();
    Timing {
        median_dt,
        mean_dt: mean,
        jitter: sd / median_dt,
        gaps,
        long_gaps,
        largest_step,
        resampled: false,
        from_counter: false,
        segments: Vec::new(),
        segment: None,
    }
}

/// A step `dt` (s) is a long gap for a median step `median_dt` (s).
fn is_long(dt: f64, median_dt: f64) -> bool {
    dt > LONG_GAP && dt > LONG_GAP_FACTOR * median_dt
}

/// The row ranges [start, end) between the long gaps of the time axis `t`
/// (s, increasing) whose median step is `median_dt` (s).
pub fn split(t: &[f64], median_dt: f64) -> Vec<[usize; 2]> {
    let mut out = Vec::new();
    let mut start = 0;
    for k in 1..t.len() {
        if is_long(t[k] - t[k - 1], median_dt) {
            out.push([start, k]);
            start = k;
        }
    }
    out.push([start, t.len()]);
    out
}

/// Whether the rows of `t` (s) need resampling onto a uniform grid: jitter
/// above [`MAX_JITTER`] or a gap, measured against the median step
/// `median_dt` (s) of the whole recording.
pub fn needs_resampling(t: &[f64], median_dt: f64) -> bool {
    if t.len() < 2 {
        return false;
    }
    let n = (t.len() - 1) as f64;
    let mean = (t[t.len() - 1] - t[0]) / n;
    let var = t
        .windows(2)
        .map(|w| (w[1] - w[0] - mean) * (w[1] - w[0] - mean))
        .sum::<f64>()
        / n;
    let gap = t.windows(2).any(|w| w[1] - w[0] > GAP_FACTOR * median_dt);
    gap || var.sqrt() / median_dt > MAX_JITTER
}

/// Samples on a uniform grid at `fs` (Hz) over the rows of `t` (s): the
/// rows themselves when regular, else ⌊(t_end − t_0)·fs⌋ + 1.
pub fn grid_samples(t: &[f64], fs: f64, median_dt: f64) -> usize {
    if needs_resampling(t, median_dt) {
        ((t[t.len() - 1] - t[0]) * fs + 1e-9).floor() as usize + 1
    } else {
        t.len()
    }
}

/// The unit that makes the median raw step `d` at most 1 s (rate ≥ 1 Hz).
pub fn guess_unit(d: f64) -> Option<TimeUnit> {
    [TimeUnit::S, TimeUnit::Ms, TimeUnit::Us, TimeUnit::Ns]
        .into_iter()
        .find(|u| d * u.to_s() <= 1.0)
}

/// The rate a time axis shows: 1/mean step when regular (robust to
/// timestamps rounded to a few decimals), 1/median step when irregular
/// (robust to gaps); snapped to the nearest integer Hz when within 0.01 %.
pub fn rate_of(t: &Timing) -> f64 {
    let fs = 1.0
        / if t.irregular() {
            t.median_dt
        } else {
            t.mean_dt
        };
    if (fs - fs.round()).abs() < 1e-4 * fs {
        fs.round()
    } else {
        fs
    }
}

/// Linear interpolation of samples `w` at times `t` (s, increasing) onto
/// t_0 + k/fs.
pub fn resample(t: &[f64], w: &[Vector3<f64>], fs: f64) -> Vec<Vector3<f64>> {
    let t0 = t[0];
    let n = ((t[t.len() - 1] - t0) * fs + 1e-9).floor() as usize + 1;
    let mut out = Vec::with_capacity(n);
    let mut j = 0;
    for k in 0..n {
        let tk = t0 + k as f64 / fs;
        while j + 2 < t.len() && t[j + 1] < tk {
            j += 1;
        }
        let (ta, tb) = (t[j], t[j + 1]);
        let a = ((tk - ta) / (tb - ta)).clamp(0.0, 1.0);
        out.push(w[j] + (w[j + 1] - w[j]) * a);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_guess_by_step_size() {
        assert_eq!(guess_unit(0.01), Some(TimeUnit::S));
        assert_eq!(guess_unit(10.0), Some(TimeUnit::Ms));
        assert_eq!(guess_unit(10_000.0), Some(TimeUnit::Us));
        assert_eq!(guess_unit(5e6), Some(TimeUnit::Ns));
    }

    #[test]
    fn long_gaps_split_short_gaps_do_not() {
        // 100 Hz with a 35 ms gap (short) and a 0.5 s gap (long)
        let mut t: Vec<f64> = (0..50).map(|k| k as f64 * 0.01).collect();
        t.extend((0..50).map(|k| 0.525 + k as f64 * 0.01));
        t.extend((0..30).map(|k| 1.5 + k as f64 * 0.01));
        let a = analyse(&t);
        assert_eq!((a.gaps, a.long_gaps), (2, 1));
        assert_eq!(split(&t, a.median_dt), [[0, 100], [100, 130]]);
        assert!(needs_resampling(&t[0..100], a.median_dt));
        assert!(!needs_resampling(&t[100..130], a.median_dt));
        assert_eq!(grid_samples(&t[100..130], 100.0, a.median_dt), 30);
        // rows over 1.015 s at 100 Hz → 102 grid samples
        assert_eq!(grid_samples(&t[0..100], 100.0, a.median_dt), 102);
        // at 1 kHz a 5 ms step is 5 medians but shorter than 0.1 s: not long
        let fast: Vec<f64> = (0..20)
            .map(|k| k as f64 * 0.001 + if k > 9 { 0.004 } else { 0.0 })
            .collect();
        assert_eq!(analyse(&fast).long_gaps, 0);
    }

    #[test]
    fn resampling_a_line_is_exact() {
        // ω linear in t is reproduced exactly by linear interpolation
        let t = [0.0, 0.011, 0.019, 0.032, 0.04, 0.05];
        let w: Vec<Vector3<f64>> = t.iter().map(|&x| Vector3::new(x, 2.0 * x, -x)).collect();
        let r = resample(&t, &w, 100.0);
        assert_eq!(r.len(), 6);
        for (k, v) in r.iter().enumerate() {
            let tk = k as f64 / 100.0;
            assert!((v - Vector3::new(tk, 2.0 * tk, -tk)).norm() < 1e-12);
        }
        let a = analyse(&t);
        assert!(a.irregular());
    }
}
