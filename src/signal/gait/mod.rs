//! The paper's typical stride (Pasciuto et al. 2015, §2.1): from a walking
//! recording to a few harmonic coefficients, and back to a signal of any
//! duration and rate.
//!
//! ```text
//! Signal ─► walking part(s) (given [start, end) sample ranges, or detected)
//!        ─► stride period T (autocorrelation, lags 0.5–2.5 s)
//!        ─► segmentation axis (given, or the axis whose variance is most at the stride frequency 1/T)
//!        ─► that axis band-passed to its fundamental (moving means of T/2 minus T, each twice); its upward zero crossings
//!           (with hysteresis) 0.6·T–1.6·T apart bound the strides; the first and the last stride of each part (gait
//!           initiation and termination) are dropped from parts of 4 strides or more, and so are strides more than 15 % off
//!           the median length, and strides whose mean |ω| is more than 25 % off the median stride's
//!        ─► strides that turn (net rotation over the stride, integrated with exact quaternion steps, above 30°) are dropped:
//!           a straight stride ends in the orientation it began with, a turn or a stop does not
//!        ─► per stride and axis, DFT coefficients c_h = (1/L)·Σ_j ω_j e^{−2πi·h·j/L}, h = 0..H
//!        ─► align the strides in time: c_h ← c_h·e^{i·h·θ}, θ maximising the correlation with the mean stride
//!        ─► average over strides: mean c_0, amplitudes 2|c_h| in power (root mean square), circular mean of the phases, stride time
//!        ─► HarmonicModel: ω(t) = c_0 + Σ_h a_h cos(2π·h·t/T + φ_h)  ─► synthesize(duration, fs)
//! ```
//!
//! Harmonics H: the paper keeps 15. On the shared 100 Hz recordings 15
//! harmonics lose 4–10 % of the foot's mean |ω| (heel strike and toe-off
//! are sharp), and the error a gyro makes depends on |ω|. So unless H is
//! given, H starts at the paper's 15 and grows until the typical stride's
//! mean |ω| is within 2 % of the mean |ω| of the strides it averages
//! (the first H that is; if none up to 50 or the strides' Nyquist limit
//! is, the H that comes closest). The report says which H was used;
//! `harmonics: 15` gives the paper's method exactly.
//!
//! Walking detection (when no ranges are given): the stretches where the
//! 1 s moving mean of |ω| exceeds 30 % of its 95th percentile, each at
//! least half as long as the longest (a walk and the walk back). The
//! report carries the paper's Fig. 2 quantities: stride count, stride time
//! mean and SD, mean |ω| and the direction centroid.
//!
//! The vertical at phase 0 ([`phase_zero_vertical`]): each averaged
//! stride's phase 0 is where the typical stride's t = 0 falls in it — its
//! start moved by the time shift θ/(2π) of a stride that aligned it
//! ([`TypicalStride::phase_zero`]). The recording's accelerometer is
//! low-pass filtered (a centred moving mean of 0.1 s, twice: a triangle of
//! 0.2 s, which keeps the stride's slow swing and drops heel-strike jolts),
//! read at each stride's phase 0 (linear interpolation between samples),
//! and the readings are averaged over the steady strides and normalised:
//! the world's up in the sensor frame at phase 0, with the stride's mean
//! acceleration at that phase left in (it does not average out over
//! strides, so it is a few degrees at most for the trunk, more for a limb).
//!
//! Built-in models (`gait:lower-back`, `gait:foot`, `gait:shank`,
//! `gait:lumbar`) and their shipped verticals are in [`models`].
//!
//! ```
//! use gyrodrift::signal::{gait, Signal};
//! use std::f64::consts::PI;
//! // 20 strides of 1.2 s at 100 Hz of a 2-harmonic signal; the strides near the
//! // part's ends may be a sample off (truncated moving means), hence 1 %
//! let fs = 100.0;
//! let omega = (0..2400).map(|k| {
//!     let t = k as f64 / fs;
//!     [0.3 + 1.5 * (2.0 * PI * t / 1.2).cos(), 0.4 * (4.0 * PI * t / 1.2 + 0.3).cos(), 0.1].into()
//! }).collect();
//! let s = Signal::from_samples(fs, omega).unwrap();
//! let ts = gait::typical_stride(&s, &gait::StrideOptions::default()).unwrap();
//! assert_eq!(ts.report.axis, 0);
//! assert!((ts.model.stride_time - 1.2).abs() < 0.012); // s
//! assert!((ts.model.axes[0].amplitude[0] - 1.5).abs() < 0.015); // rad/s
//! ```

pub mod models;

use super::Signal;
use crate::error::{Error, Result};
use crate::quat;
use crate::stats::{percentile_sorted, Stats};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::ops::RangeInclusive;

/// Harmonics kept (the paper's 15).
pub const HARMONICS: usize = 15;
/// Stride periods searched, s.
pub const STRIDE_RANGE: [f64; 2] = [0.5, 2.5];

/// How to find the strides.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StrideOptions {
    /// Walking parts as [start, end) sample ranges; detected when absent.
    pub walking: Option<Vec<[usize; 2]>>,
    /// Segmentation axis 0, 1, 2 (x, y, z); the most periodic one when absent.
    pub axis: Option<usize>,
    /// Harmonics kept; when absent, from the paper's 15 up until the
    /// typical stride keeps the strides' mean |ω| (see the module doc).
    pub harmonics: Option<usize>,
}

/// Most harmonics the adaptive choice goes to.
pub const MAX_HARMONICS: usize = 50;
/// The adaptive choice stops at the first H whose typical stride keeps
/// the strides' mean |ω| within this fraction.
pub const MAGNITUDE_TOLERANCE: f64 = 0.02;
/// Strides whose net rotation exceeds this are turns or stops, not strides, degrees.
pub const TURN_LIMIT_DEG: f64 = 30.0;

/// One axis of a typical stride: ω(t) = mean + Σ_h amplitude[h−1]·cos(2π·h·t/T + phase[h−1]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AxisHarmonics {
    /// Mean over a stride, rad/s.
    pub mean: f64,
    /// Amplitude of harmonics 1..=H, rad/s.
    pub amplitude: Vec<f64>,
    /// Phase of harmonics 1..=H, rad.
    pub phase: Vec<f64>,
}

/// A typical stride as harmonics: what `gait:` signals are made of.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HarmonicModel {
    /// Stride time T, s (stride frequency 1/T).
    pub stride_time: f64,
    /// x, y, z (sensor frame).
    pub axes: [AxisHarmonics; 3],
}

impl HarmonicModel {
    /// ω at time t (s), rad/s (as [`Stride::at`]; for many times, make the
    /// [`Stride`] once).
    pub fn at(&self, t: f64) -> Vector3<f64> {
        Stride::new(self).at(t)
    }

    /// The typical stride repeated for `duration` (s) at `fs` (Hz): a signal
    /// that stores only the coefficients and makes its samples as they are read.
    pub fn synthesize(&self, duration: f64, fs: f64) -> Result<Signal> {
        self.validate()?;
        let n = super::sample_count(duration, fs)?;
        crate::error::positive("fs", fs)?;
        Ok(Signal::synthesized(Stride::new(self), n, fs))
    }

    /// Checks T > 0, finite coefficients and matching lengths.
    pub fn validate(&self) -> Result<()> {
        crate::error::positive("stride_time", self.stride_time)?;
        for (a, ax) in self.axes.iter().enumerate() {
            let ok = ax.amplitude.len() == ax.phase.len()
                && std::iter::once(&ax.mean)
                    .chain(&ax.amplitude)
                    .chain(&ax.phase)
                    .all(|v| v.is_finite());
            if !ok {
                return Err(Error::param(
                    format!("axes[{a}]"),
                    "…",
                    "amplitude and phase must be finite and of equal length",
                ));
            }
            let bound = ax.mean.abs() + ax.amplitude.iter().map(|a| a.abs()).sum::<f64>();
            if bound > super::MAX_RATE {
                return Err(Error::param(
                    format!("axes[{a}]"),
                    bound,
                    format!(
                        "|mean| + Σ|amplitude| must be within {:e} rad/s (the signal's rate limit)",
                        super::MAX_RATE
                    ),
                ));
            }
        }
        Ok(())
    }

    /// One stride sampled at `n` points.
    fn one_stride(&self, n: usize) -> Vec<Vector3<f64>> {
        let stride = Stride::new(self);
        (0..n)
            .map(|k| stride.at(k as f64 * self.stride_time / n as f64))
            .collect()
    }

    /// Mean |ω| over a stride, rad/s.
    pub fn mean_magnitude(&self) -> f64 {
        mean_norm(&self.one_stride(2000))
    }

    /// Direction centroid over a stride: the mean of ω/|ω| (normalised) and
    /// the length of that mean (1: one direction, 0: spread evenly).
    pub fn direction_centroid(&self) -> ([f64; 3], f64) {
        let s = self.one_stride(2000);
        let m: Vector3<f64> = s
            .iter()
            .filter(|w| w.norm() > 0.0)
            .map(|w| w.normalize())
            .sum::<Vector3<f64>>()
            / s.len() as f64;
        let r = m.norm();
        let c = if r > 0.0 { m / r } else { m };
        ([c.x, c.y, c.z], r)
    }

    /// The paper's Fig. 2 quantities over one stride (2000 points).
    pub fn shape(&self) -> StrideShape {
        StrideShape::of(&self.one_stride(2000))
    }
}

/// The paper's Fig. 2 quantities of a signal: how fast and how steadily
/// directed it turns.
///
/// ```
/// use gyrodrift::signal::gait::StrideShape;
/// let s = StrideShape::of(&[[1.0, 0.0, 0.0].into(), [0.0, 3.0, 0.0].into()]);
/// assert_eq!((s.mean_magnitude, s.peak_to_peak_magnitude), (2.0, 2.0)); // rad/s
/// assert!((s.centroid_norm - 0.5f64.sqrt()).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StrideShape {
    /// Mean |ω|, rad/s.
    pub mean_magnitude: f64,
    /// max |ω| − min |ω|, rad/s.
    pub peak_to_peak_magnitude: f64,
    /// The unweighted mean of the unit vectors ω/|ω| (samples with ω = 0
    /// count as zero vectors), sensor frame, dimensionless.
    pub centroid: [f64; 3],
    /// Norm of `centroid` (0–1: 1 is one direction throughout).
    pub centroid_norm: f64,
}

impl StrideShape {
    /// The quantities over the samples `w` (rad/s); all zero without samples.
    pub fn of(w: &[Vector3<f64>]) -> StrideShape {
        let n = w.len().max(1) as f64;
        let norms = || w.iter().map(|v| v.norm());
        let (lo, hi) = norms().fold((f64::INFINITY, 0.0f64), |(a, b), x| (a.min(x), b.max(x)));
        let m: Vector3<f64> = w
            .iter()
            .filter(|v| v.norm() > 0.0)
            .map(|v| v.normalize())
            .sum::<Vector3<f64>>()
            / n;
        StrideShape {
            mean_magnitude: norms().sum::<f64>() / n,
            peak_to_peak_magnitude: if w.is_empty() { 0.0 } else { hi - lo },
            centroid: [m.x, m.y, m.z],
            centroid_norm: m.norm(),
        }
    }
}

/// A [`HarmonicModel`] ready to be evaluated at many times: per harmonic
/// h and axis, (a_h·cos φ_h, a_h·sin φ_h), so that
/// ω(t) = c_0 + Σ_h a_h cos φ_h·cos(h·f) − a_h sin φ_h·sin(h·f), f = 2πt/T,
/// with cos(h·f) and sin(h·f) by the angle-addition recurrence from one
/// `libm` cos and sin of f (about 3·H multiply–adds per axis instead of H
/// cosines). What a synthesised [`Signal`] holds.
#[derive(Debug, Clone, PartialEq)]
pub struct Stride {
    stride_time: f64,          // T, s
    mean: [f64; 3],            // c_0 per axis, rad/s
    terms: Vec<[[f64; 2]; 3]>, // per harmonic, per axis: (a cos φ, a sin φ), rad/s
}

impl Stride {
    /// The evaluator of `m` (axes with fewer harmonics get zero terms).
    pub fn new(m: &HarmonicModel) -> Self {
        let h = m.axes.iter().map(|a| a.amplitude.len()).max().unwrap_or(0);
        let terms = (0..h)
            .map(|i| {
                std::array::from_fn(|a| {
                    let ax = &m.axes[a];
                    match (ax.amplitude.get(i), ax.phase.get(i)) {
                        (Some(am), Some(ph)) => [am * libm::cos(*ph), am * libm::sin(*ph)],
                        _ => [0.0, 0.0],
                    }
                })
            })
            .collect();
        Stride {
            stride_time: m.stride_time,
            mean: std::array::from_fn(|a| m.axes[a].mean),
            terms,
        }
    }

    /// ω at time t (s), rad/s.
    pub fn at(&self, t: f64) -> Vector3<f64> {
        let f = 2.0 * PI * t / self.stride_time;
        let (s1, c1) = (libm::sin(f), libm::cos(f));
        let (mut c, mut s) = (c1, s1); // cos(h·f), sin(h·f)
        let mut w = self.mean;
        for term in &self.terms {
            for a in 0..3 {
                w[a] += term[a][0] * c - term[a][1] * s;
            }
            (c, s) = (c * c1 - s * s1, s * c1 + c * s1);
        }
        w.into()
    }
}

/// The paper's Fig. 2 quantities and how the strides were found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StrideReport {
    /// Strides averaged.
    pub strides: usize,
    /// Mean stride time, s.
    pub stride_time_mean: f64,
    /// Standard deviation of the stride time, s.
    pub stride_time_sd: f64,
    /// Segmentation axis (0, 1, 2 = x, y, z).
    pub axis: usize,
    /// Walking parts used, [start, end) samples (of each recording, in order).
    pub walking: Vec<[usize; 2]>,
    /// The walking parts were detected (not given).
    pub walking_detected: bool,
    /// Mean |ω| of the typical stride, rad/s.
    pub mean_magnitude: f64,
    /// Mean |ω| over the recording's strides, rad/s.
    pub strides_mean_magnitude: f64,
    /// Direction centroid of ω over the typical stride (unit vector, sensor frame).
    pub direction_centroid: [f64; 3],
    /// Length of the mean direction (0–1).
    pub direction_concentration: f64,
    /// Harmonics kept.
    pub harmonics: usize,
    /// Strides the segmentation bounded, before initiation, termination,
    /// odd lengths, turns and odd intensities were dropped.
    #[serde(default)]
    pub strides_bounded: usize,
    /// Strides dropped because they turn (net rotation above [`TURN_LIMIT_DEG`]).
    #[serde(default)]
    pub turning_strides_dropped: usize,
}

/// A typical stride and its report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TypicalStride {
    /// The harmonics.
    pub model: HarmonicModel,
    /// What was found.
    pub report: StrideReport,
    /// The steady strides averaged, [start, end) samples (of each pooled
    /// recording, in order), e.g. to mark them on a plot.
    #[serde(default)]
    pub strides: Vec<[usize; 2]>,
    /// Where the typical stride's phase 0 falls in each stride averaged:
    /// (pooled recording, 0-based; sample from its start, fractional), the
    /// stride's start moved by the time shift that aligned it.
    #[serde(default)]
    pub phase_zero: Vec<(usize, f64)>,
}

/// The walking parts: the stretches where the 1 s moving mean of |ω|
/// exceeds 30 % of its 95th percentile, keeping each that lasts at least
/// half as long as the longest (a walk, a U-turn that slows the walker, the
/// walk back: both walks), in order.
pub fn detect_walking(s: &Signal) -> Vec<[usize; 2]> {
    let n = s.len();
    if n == 0 {
        return vec![];
    }
    let win = (s.fs.round() as usize).clamp(1, n);
    let mag: Vec<f64> = s.samples().iter().map(|w| w.norm()).collect();
    let mut pre = vec![0.0; n + 1];
    for k in 0..n {
        pre[k + 1] = pre[k] + mag[k];
    }
    let smooth: Vec<f64> = (0..n)
        .map(|k| {
            let a = k.saturating_sub(win / 2);
            let b = (k + win / 2 + 1).min(n);
            (pre[b] - pre[a]) / (b - a) as f64
        })
        .collect();
    let mut sorted = smooth.clone();
    sorted.sort_by(f64::total_cmp);
    let thr = 0.3 * percentile_sorted(&sorted, 95.0);
    let mut stretches: Vec<[usize; 2]> = Vec::new();
    let mut start = None;
    for k in 0..=n {
        let on = k < n && smooth[k] > thr;
        match (on, start) {
            (true, None) => start = Some(k),
            (false, Some(a)) => {
                stretches.push([a, k]);
                start = None;
            }
            _ => {}
        }
    }
    let longest = stretches.iter().map(|[a, b]| b - a).max().unwrap_or(0);
    stretches.retain(|[a, b]| 2 * (b - a) >= longest);
    stretches
}

/// `x` less its mean.
fn centred(x: &[f64]) -> Vec<f64> {
    let m = x.iter().sum::<f64>() / x.len() as f64;
    x.iter().map(|v| v - m).collect()
}

/// Mean square of `d` (its variance when it is [`centred`]).
fn mean_square(d: &[f64]) -> f64 {
    d.iter().map(|v| v * v).sum::<f64>() / d.len() as f64
}

/// Autocorrelation (per overlapping pair) of `d`, a series less its mean
/// ([`centred`]), at every lag 0..=max: `r[l] = Σ_{j+l<n} d[j]·d[j+l] / (n−l)`.
///
/// The stride period tries a thousand lags of a recording that may last
/// half an hour: summed lag by lag that is n·max products (2.7·10⁹ for
/// 900,000 samples at 500 Hz, three axes). Instead each block of `block`
/// samples is correlated with its next block + max samples through FFTs of
/// a length ≥ both (no wrap-around reaches lags ≤ max), and the blocks'
/// correlations are summed: O(n·log) and a buffer of a few blocks. The
/// FFT's rounding moves the sums' last bits; only the lag chosen is kept.
fn autocorrs(d: &[f64], max: usize) -> Vec<f64> {
    // Radix4 alone (a power of two), not the planner: the planner would
    // link every algorithm of rustfft into the page's module.
    use rustfft::{algorithm::Radix4, num_complex::Complex, Fft, FftDirection};
    let n = d.len();
    let size = (8 * (max + 1)).next_power_of_two();
    let block = size - max;
    let forward = Radix4::new(size, FftDirection::Forward);
    let inverse = Radix4::new(size, FftDirection::Inverse);
    let (mut a, mut b) = (
        vec![Complex::default(); size],
        vec![Complex::default(); size],
    );
    let mut sums = vec![0.0; max + 1];
    for start in (0..n).step_by(block) {
        let fill = |buf: &mut [Complex<f64>], len: usize| {
            let part = &d[start..(start + len).min(n)];
            buf.fill(Complex::default());
            buf.iter_mut().zip(part).for_each(|(c, &v)| c.re = v);
        };
        fill(&mut a, block);
        fill(&mut b, block + max);
        forward.process(&mut a);
        forward.process(&mut b);
        a.iter_mut().zip(&b).for_each(|(x, y)| *x = x.conj() * y);
        inverse.process(&mut a);
        sums.iter_mut().zip(&a).for_each(|(s, c)| *s += c.re);
    }
    let scale = size as f64; // rustfft's inverse is unnormalised
    sums.iter()
        .enumerate()
        .map(|(l, s)| s / scale / (n - l) as f64)
        .collect()
}

/// Stride period (samples) of a walking part.
fn period(part: &[Vector3<f64>], fs: f64) -> Option<usize> {
    let lo = (STRIDE_RANGE[0] * fs).round().max(2.0) as usize;
    let hi = ((STRIDE_RANGE[1] * fs).round() as usize).min(part.len() / 2);
    if hi <= lo {
        return None;
    }
    let axes: Vec<Vec<f64>> = (0..3)
        .map(|a| centred(&part.iter().map(|w| w[a]).collect::<Vec<_>>()))
        .collect();
    // each axis's autocorrelation coefficient, summed: an axis that repeats
    // every step (vertical) and one that repeats every stride (mediolateral)
    // both count, so the stride — where all axes repeat — wins over the step
    let r: Vec<Vec<f64>> = axes.iter().map(|x| autocorrs(x, hi)).collect();
    let total: Vec<f64> = (lo..=hi)
        .map(|l| r.iter().map(|r| r[l] / r[0].max(1e-300)).sum())
        .collect();
    // the shortest lag whose local peak of the summed autocorrelation is
    // within 10 % of the highest (a periodic signal peaks again at 2T, 3T)
    let peaks: Vec<(usize, f64)> = (1..total.len().saturating_sub(1))
        .filter(|&i| total[i] >= total[i - 1] && total[i] >= total[i + 1])
        .map(|i| (i, total[i]))
        .collect();
    let best = peaks.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
    let &(i, _) = peaks.iter().find(|p| p.1 >= best - 0.1 * best.abs())?;
    Some(lo + i)
}

/// Centred moving mean of width w (samples), applied twice (a triangular
/// filter): with w = T/2 it removes the second harmonic of a stride of T
/// samples entirely and keeps 41 % of the fundamental.
fn smooth(x: &[f64], w: usize) -> Vec<f64> {
    let once = |x: &[f64]| {
        let n = x.len();
        let mut pre = vec![0.0; n + 1];
        for k in 0..n {
            pre[k + 1] = pre[k] + x[k];
        }
        (0..n)
            .map(|k| {
                let a = k.saturating_sub(w / 2);
                let b = (k + w - w / 2).min(n);
                (pre[b] - pre[a]) / (b - a) as f64
            })
            .collect::<Vec<f64>>()
    };
    once(&once(x))
}

/// The fundamental of a stride of `t` samples: smooth(x, t/2) − smooth(x, t)
/// (the second removes the fundamental and keeps the slow drift).
fn fundamental(x: &[f64], t: usize) -> Vec<f64> {
    let a = smooth(x, (t / 2).max(1));
    let b = smooth(x, t.max(1));
    a.iter().zip(&b).map(|(p, q)| p - q).collect()
}

/// Stride boundaries (sample indices into `x`) on a segmentation signal
/// smoothed to its fundamental, stride period `t` (samples): its upward
/// crossings of the mean, with hysteresis (the signal must dip below
/// −¼ SD between crossings); consecutive crossings 0.6·t–1.6·t apart bound
/// a stride.
fn stride_bounds(y: &[f64], t: usize) -> Vec<[usize; 2]> {
    let n = y.len();
    if n < 3 {
        return vec![];
    }
    let m = y.iter().sum::<f64>() / n as f64;
    let sd = (y.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / n as f64).sqrt();
    let h = 0.25 * sd;
    let mut ups = Vec::new();
    let mut armed = false;
    for k in 1..n {
        if y[k] - m < -h {
            armed = true;
        }
        if armed && y[k - 1] - m < 0.0 && y[k] - m >= 0.0 {
            ups.push(k);
            armed = false;
        }
    }
    ups.windows(2)
        .filter(|w| {
            let d = (w[1] - w[0]) as f64;
            d >= 0.6 * t as f64 && d <= 1.6 * t as f64
        })
        .map(|w| [w[0], w[1]])
        .collect()
}

/// The DFT's e^{−2πi·h·j/L} for one stride length L (samples), h =
/// 0..=H, j = 0..L, as (cos, sin): strides of a long walk share a few
/// dozen lengths, so each length's table serves many strides.
struct DftTable {
    len: usize,
    terms: Vec<Vec<(f64, f64)>>, // per h, per j
}

impl DftTable {
    fn new(len: usize, h_max: usize) -> Self {
        let l = len as f64;
        let terms = (0..=h_max)
            .map(|h| {
                (0..len)
                    .map(|j| {
                        let a = -2.0 * PI * (h * j) as f64 / l;
                        (libm::cos(a), libm::sin(a))
                    })
                    .collect()
            })
            .collect();
        DftTable { len, terms }
    }

    /// DFT coefficients c_h, h = 0..=H, of one stride of one axis `x`
    /// (`len` samples): (re, im).
    fn dft(&self, x: impl Iterator<Item = f64> + Clone) -> Vec<(f64, f64)> {
        let l = self.len as f64;
        self.terms
            .iter()
            .map(|row| {
                let (mut re, mut im) = (0.0, 0.0);
                for (v, (cs, sn)) in x.clone().zip(row) {
                    re += v * cs;
                    im += v * sn;
                }
                (re / l, im / l)
            })
            .collect()
    }
}

/// The DFT coefficients (re, im) of one stride, per axis, h = 0..=H (see [`DftTable::dft`]).
type Harmonics = [Vec<(f64, f64)>; 3];

/// Coefficients of a stride whose time origin moves by θ/(2π) of a stride: c_h·e^{i·h·θ}.
fn rotate(c: &mut Harmonics, theta: f64) {
    for ax in c.iter_mut() {
        for (h, (re, im)) in ax.iter_mut().enumerate() {
            let (sn, cs) = (libm::sin(h as f64 * theta), libm::cos(h as f64 * theta));
            (*re, *im) = (*re * cs - *im * sn, *re * sn + *im * cs);
        }
    }
}

/// The shifts [`best_shift`] tries, θ_k = 2πk/720 (rad), each with
/// sin h·θ_k and cos h·θ_k for h = 0..=`hmax`: the same for every stride,
/// so made once for them all; by harmonic, then shift, so that one
/// harmonic's terms of every shift are one pass over two rows.
struct ShiftGrid {
    theta: [f64; ShiftGrid::STEPS],    // rad
    sin: Vec<[f64; ShiftGrid::STEPS]>, // per h, per θ_k: sin h·θ_k
    cos: Vec<[f64; ShiftGrid::STEPS]>, // per h, per θ_k: cos h·θ_k
}

impl ShiftGrid {
    const STEPS: usize = 720;

    fn new(hmax: usize) -> Self {
        let theta = std::array::from_fn(|k| 2.0 * PI * k as f64 / Self::STEPS as f64);
        let row = |f: fn(f64) -> f64, h: usize| theta.map(|th| f(h as f64 * th));
        ShiftGrid {
            theta,
            sin: (0..=hmax).map(|h| row(libm::sin, h)).collect(),
            cos: (0..=hmax).map(|h| row(libm::cos, h)).collect(),
        }
    }
}

/// The θ (rad, on `grid`) that maximises the correlation of a stride with
/// a reference: Σ_axes Σ_h Re(c_h·e^{i·h·θ}·conj(r_h)), summed for every θ
/// at once in the order of one θ's sum (axes, then h), so the same bits.
fn best_shift(grid: &ShiftGrid, r: &Harmonics, c: &Harmonics) -> f64 {
    let mut sums = [0.0; ShiftGrid::STEPS];
    for a in 0..3 {
        for h in 1..c[a].len() {
            let ((c_re, c_im), (r_re, r_im)) = (c[a][h], r[a][h]);
            let rows = grid.sin[h].iter().zip(&grid.cos[h]);
            for (sum, (&sn, &cs)) in sums.iter_mut().zip(rows) {
                let (re, im) = (c_re * cs - c_im * sn, c_re * sn + c_im * cs);
                *sum += re * r_re + im * r_im;
            }
        }
    }
    grid.theta
        .iter()
        .zip(&sums)
        .max_by(|x, y| x.1.total_cmp(y.1))
        .map_or(0.0, |b| *b.0)
}

/// Mean |ω| of samples, rad/s.
fn mean_norm(seg: &[Vector3<f64>]) -> f64 {
    seg.iter().map(|w| w.norm()).sum::<f64>() / seg.len() as f64
}

/// Keeps the strides whose `value` is within `fraction` of the strides' median value.
fn retain_near_median(
    strides: &mut Vec<[usize; 2]>,
    value: impl Fn(&[usize; 2]) -> f64,
    fraction: f64,
) {
    if strides.is_empty() {
        return;
    }
    let mut v: Vec<f64> = strides.iter().map(&value).collect();
    v.sort_by(f64::total_cmp);
    let med = percentile_sorted(&v, 50.0);
    strides.retain(|r| (value(r) - med).abs() <= fraction * med);
}

/// Net rotation over a stride, rad: ω integrated with exact quaternion
/// steps (the integrator's own primitives).
fn net_rotation(seg: &[Vector3<f64>], fs: f64) -> f64 {
    let dt2 = 0.5 / fs;
    let q = seg.iter().fold([1.0, 0.0, 0.0, 0.0], |q, w| {
        quat::mul(q, quat::exp_half([w.x * dt2, w.y * dt2, w.z * dt2]))
    });
    quat::error_angle(q)
}

/// The paper's average of strides (each a slice of ω): per-stride DFT up
/// to `hmax`, time alignment, mean c_0, amplitudes averaged in power,
/// circular mean phases; `stride_time` in s. The paper averages the
/// amplitudes; their arithmetic mean is below their root mean square by
/// the strides' spread: on the shared recordings the arithmetic mean loses
/// 3–5 % of the lower back's mean |ω|, the root mean square keeps it within 2 %.
fn average_strides(strides: &[&[Vector3<f64>]], stride_time: f64, hmax: usize) -> HarmonicModel {
    let (mut coef, mean) = stride_harmonics(strides, hmax);
    align_in_time(&mut coef, hmax);
    let axes = average_harmonics(&coef, mean, strides.len() as f64, hmax);
    HarmonicModel { stride_time, axes }
}

/// The harmonics of every stride and the sum of their means per axis, rad/s.
fn stride_harmonics(strides: &[&[Vector3<f64>]], hmax: usize) -> (Vec<Harmonics>, [f64; 3]) {
    let mut by_len: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for (i, seg) in strides.iter().enumerate() {
        by_len.entry(seg.len()).or_default().push(i);
    }
    let mut coef: Vec<Option<Harmonics>> = vec![None; strides.len()];
    for (len, members) in by_len {
        let table = DftTable::new(len, hmax);
        for i in members {
            coef[i] = Some([0, 1, 2].map(|a| table.dft(strides[i].iter().map(move |w| w[a]))));
        }
    }
    let coef: Vec<Harmonics> = coef.into_iter().flatten().collect();
    let mut mean = [0.0; 3];
    for c in &coef {
        for a in 0..3 {
            mean[a] += c[a][0].0;
        }
    }
    (coef, mean)
}

/// Aligns the strides in time (the peaks that bound them need not be the
/// same gait event in every walking part): each stride's time origin is
/// shifted by the θ that best matches a reference, twice (first stride,
/// then the mean of the aligned strides).
/// Returns each stride's total shift θ (rad).
fn align_in_time(coef: &mut [Harmonics], hmax: usize) -> Vec<f64> {
    let grid = ShiftGrid::new(hmax);
    let mut reference = coef[0].clone();
    let mut shifts = vec![0.0; coef.len()];
    for _ in 0..2 {
        for (c, total) in coef.iter_mut().zip(shifts.iter_mut()) {
            let th = best_shift(&grid, &reference, c);
            rotate(c, th);
            *total += th;
        }
        reference = [0, 1, 2].map(|a| {
            (0..=hmax)
                .map(|h| {
                    let (re, im) = coef
                        .iter()
                        .fold((0.0, 0.0), |(x, y), c| (x + c[a][h].0, y + c[a][h].1));
                    (re / coef.len() as f64, im / coef.len() as f64)
                })
                .collect()
        });
    }
    shifts
}

/// The average over `n` strides: the mean from the summed means `mean`,
/// amplitudes in power (root mean square: the typical stride keeps the
/// strides' mean power at every harmonic) and phases on the circle.
fn average_harmonics(
    coef: &[Harmonics],
    mean: [f64; 3],
    n: f64,
    hmax: usize,
) -> [AxisHarmonics; 3] {
    let mut amp = vec![[0.0; 3]; hmax];
    let mut phasor = vec![[(0.0, 0.0); 3]; hmax];
    for c in coef {
        for a in 0..3 {
            for h in 1..=hmax {
                let (re, im) = c[a][h];
                let r = (re * re + im * im).sqrt();
                amp[h - 1][a] += 4.0 * r * r;
                if r > 0.0 {
                    phasor[h - 1][a].0 += re / r;
                    phasor[h - 1][a].1 += im / r;
                }
            }
        }
    }
    [0, 1, 2].map(|a| AxisHarmonics {
        mean: mean[a] / n,
        amplitude: (0..hmax).map(|h| (amp[h][a] / n).sqrt()).collect(),
        phase: (0..hmax)
            .map(|h| libm::atan2(phasor[h][a].1, phasor[h][a].0))
            .collect(),
    })
}

/// The typical stride of one recording.
pub fn typical_stride(signal: &Signal, opts: &StrideOptions) -> Result<TypicalStride> {
    typical_stride_pooled(&[(signal, opts.walking.clone())], opts)
}

/// The typical stride of the strides of several recordings pooled (each
/// with its walking parts, or detected). `opts.walking` is ignored here.
pub fn typical_stride_pooled(
    recordings: &[(&Signal, Option<Vec<[usize; 2]>>)],
    opts: &StrideOptions,
) -> Result<TypicalStride> {
    check_options(opts)?;
    let (mut parts, detected) = walking_parts(recordings)?;
    let power = stride_periods(&mut parts);
    let axis = opts.axis.unwrap_or_else(|| {
        (0..3)
            .max_by(|&i, &j| power[i].total_cmp(&power[j]))
            .unwrap_or(0)
    });
    let found = steady_strides(recordings, &parts, axis);
    let strides = &found.strides;
    if strides.len() < 2 {
        return Err(Error::signal(format!(
            "found {} stride(s) in the walking part(s) {:?}; need at least 2 (walk for longer, or give the walking ranges)",
            strides.len(),
            parts.iter().map(|p| p.range).collect::<Vec<_>>()
        )));
    }
    let (st, strides_mean) = stride_times_and_magnitude(strides);
    let segments: Vec<&[Vector3<f64>]> = strides
        .iter()
        .map(|(s, [p, q])| &s.samples()[*p..*q])
        .collect();
    let counts = harmonic_counts(opts.harmonics, &segments);
    let (model, magnitude) = closest_model(&segments, st.mean, strides_mean, counts);
    let hmax = model.axes[0].amplitude.len();
    let (centroid, concentration) = model.direction_centroid();
    let report = StrideReport {
        strides: strides.len(),
        stride_time_mean: st.mean,
        stride_time_sd: st.sd,
        axis,
        walking: parts.iter().map(|p| p.range).collect(),
        walking_detected: detected,
        mean_magnitude: magnitude,
        strides_mean_magnitude: strides_mean,
        direction_centroid: centroid,
        direction_concentration: concentration,
        harmonics: hmax,
        strides_bounded: found.bounded,
        turning_strides_dropped: found.turning,
    };
    Ok(TypicalStride {
        phase_zero: phase_zero(recordings, strides, &segments, hmax),
        model,
        report,
        strides: strides.iter().map(|(_, r)| *r).collect(),
    })
}

/// The typical stride's phase 0 in each of the `strides` (of `segments`,
/// aligned with `hmax` harmonics as the model was): (recording, sample).
fn phase_zero(
    recordings: &[(&Signal, Option<Vec<[usize; 2]>>)],
    strides: &[(&Signal, [usize; 2])],
    segments: &[&[Vector3<f64>]],
    hmax: usize,
) -> Vec<(usize, f64)> {
    let (mut coef, _) = stride_harmonics(segments, hmax);
    let shifts = align_in_time(&mut coef, hmax);
    strides
        .iter()
        .zip(shifts)
        .map(|((sig, [p, q]), th)| {
            let rec = recordings
                .iter()
                .position(|(r, _)| std::ptr::eq(*r, *sig))
                .unwrap_or(0);
            let frac = (th / (2.0 * PI)).rem_euclid(1.0);
            (rec, *p as f64 + frac * (q - p) as f64)
        })
        .collect()
}

/// The world's vertical (up, unit vector) in the sensor frame at the
/// typical stride's phase 0: the accelerometer of each recording (`acc`,
/// one reading per sample at `fs` Hz, any unit) low-pass filtered (a
/// centred moving mean of 0.1 s, twice), read at each stride's phase 0
/// (`phase_zero`, linear interpolation) and averaged over the strides;
/// `None` when the readings cancel.
pub fn phase_zero_vertical(
    acc: &[&[Vector3<f64>]],
    fs: f64,
    phase_zero: &[(usize, f64)],
) -> Option<[f64; 3]> {
    let half = ((0.1 * fs).round() as usize / 2).max(1);
    let smooth: Vec<Vec<Vector3<f64>>> = acc
        .iter()
        .map(|a| moving_mean(&moving_mean(a, half), half))
        .collect();
    let mut sum = Vector3::zeros();
    for &(r, x) in phase_zero {
        let a = smooth.get(r)?;
        let i = (x.floor() as usize).min(a.len().checked_sub(1)?);
        let j = (i + 1).min(a.len() - 1);
        let f = x - i as f64;
        sum += a[i] * (1.0 - f) + a[j] * f;
    }
    let n = sum.norm();
    (n > 0.0 && n.is_finite()).then(|| (sum / n).into())
}

/// The centred moving mean of `a` over 2·`half` + 1 samples (fewer at the ends).
fn moving_mean(a: &[Vector3<f64>], half: usize) -> Vec<Vector3<f64>> {
    let mut prefix = Vec::with_capacity(a.len() + 1);
    prefix.push(Vector3::zeros());
    for v in a {
        let last = *prefix.last().expect("pushed");
        prefix.push(last + v);
    }
    (0..a.len())
        .map(|i| {
            let (lo, hi) = (i.saturating_sub(half), (i + half + 1).min(a.len()));
            (prefix[hi] - prefix[lo]) / (hi - lo) as f64
        })
        .collect()
}

fn check_options(opts: &StrideOptions) -> Result<()> {
    if let Some(h) = opts.harmonics.filter(|&h| h == 0 || h > 100) {
        return Err(Error::param("harmonics", h, "must be in 1..=100"));
    }
    if let Some(a) = opts.axis.filter(|&a| a > 2) {
        return Err(Error::param("axis", a, "must be 0, 1 or 2 (x, y, z)"));
    }
    Ok(())
}

/// A walking part of one of the pooled recordings.
struct Part<'a> {
    recording: usize,      // index into the recordings
    signal: &'a Signal,    // that recording
    range: [usize; 2],     // [start, end), samples
    period: Option<usize>, // stride period, samples (None: no period found)
}

/// The walking parts of every recording, given or detected, in order; and
/// whether any was detected.
fn walking_parts<'a>(
    recordings: &[(&'a Signal, Option<Vec<[usize; 2]>>)],
) -> Result<(Vec<Part<'a>>, bool)> {
    let mut parts = Vec::new();
    let mut detected = false;
    for (r, (s, walk)) in recordings.iter().enumerate() {
        let ranges = match walk {
            Some(ranges) => {
                for &[a, b] in ranges {
                    if a >= b || b > s.len() {
                        return Err(Error::param(
                            "walking",
                            format!("[{a}, {b}]"),
                            format!("must be a range start < end ≤ {} samples", s.len()),
                        ));
                    }
                }
                ranges.clone()
            }
            None => {
                detected = true;
                let found = detect_walking(s);
                if found.is_empty() {
                    return Err(Error::signal(
                        "no walking found (|ω| never rises above its resting level)",
                    ));
                }
                found
            }
        };
        parts.extend(ranges.into_iter().map(|range| Part {
            recording: r,
            signal: s,
            range,
            period: None,
        }));
    }
    Ok((parts, detected))
}

/// Sets the stride period of every part and returns the power of each axis
/// at the stride frequency, summed over the parts: the fundamental's share
/// of the axis's variance (the axis most dominated by the stride rhythm
/// crosses zero most cleanly).
fn stride_periods(parts: &mut [Part]) -> [f64; 3] {
    let mut power = [0.0; 3];
    for part in parts.iter_mut() {
        let [a, b] = part.range;
        let seg = &part.signal.samples()[a..b];
        let Some(t) = period(seg, part.signal.fs) else {
            continue;
        };
        part.period = Some(t);
        for (k, pk) in power.iter_mut().enumerate() {
            let x: Vec<f64> = seg.iter().map(|w| w[k]).collect();
            let f = fundamental(&x, t);
            let var = mean_square(&centred(&x)).max(1e-300);
            *pk += f.iter().map(|v| v * v).sum::<f64>() / f.len() as f64 / var;
        }
    }
    power
}

/// The strides kept, and how many were bounded and dropped as turns.
struct Strides<'a> {
    strides: Vec<(&'a Signal, [usize; 2])>, // recording, [start, end) samples
    bounded: usize,                         // strides the segmentation bounded, count
    turning: usize,                         // of those, dropped as turns or stops, count
}

/// The steady strides, per recording (subjects differ in pace and vigour:
/// the median rules compare a stride with its own recording's).
fn steady_strides<'a>(
    recordings: &[(&'a Signal, Option<Vec<[usize; 2]>>)],
    parts: &[Part],
    axis: usize,
) -> Strides<'a> {
    let mut out = Strides {
        strides: Vec::new(),
        bounded: 0,
        turning: 0,
    };
    for (r, (s, _)) in recordings.iter().enumerate() {
        let mut own: Vec<[usize; 2]> = Vec::new();
        for part in parts.iter().filter(|p| p.recording == r) {
            out.bounded += bounded_strides(part, axis, &mut own);
        }
        out.turning += drop_odd_strides(s, &mut own);
        out.strides.extend(own.into_iter().map(|range| (*s, range)));
    }
    out
}

/// Adds the strides of a part, bounded on `axis`, to `own` (as sample
/// ranges of the recording); returns how many were bounded. Steady state:
/// the first and the last stride of a walking part are gait initiation
/// and termination (speeding up from rest, slowing to turn or stop);
/// parts of 4 strides or more lose them.
fn bounded_strides(part: &Part, axis: usize, own: &mut Vec<[usize; 2]>) -> usize {
    let Some(t) = part.period else { return 0 };
    let [a, b] = part.range;
    let x: Vec<f64> = part.signal.samples()[a..b]
        .iter()
        .map(|w| w[axis])
        .collect();
    let found = stride_bounds(&fundamental(&x, t), t);
    let keep = if found.len() >= 4 {
        &found[1..found.len() - 1]
    } else {
        &found[..]
    };
    own.extend(keep.iter().map(|[p, q]| [a + p, a + q]));
    found.len()
}

/// Drops the mis-segmented strides (beyond ±15 % of the median length),
/// the turns and stops, and the strides of unusual intensity (mean |ω|
/// more than 25 % off the median stride's); returns the turns dropped.
fn drop_odd_strides(s: &Signal, own: &mut Vec<[usize; 2]>) -> usize {
    retain_near_median(own, |[p, q]| (q - p) as f64, 0.15);
    let before = own.len();
    own.retain(|[p, q]| net_rotation(&s.samples()[*p..*q], s.fs) <= TURN_LIMIT_DEG.to_radians());
    let turning = before - own.len();
    retain_near_median(own, |[p, q]| mean_norm(&s.samples()[*p..*q]), 0.25);
    turning
}

/// Statistics of the stride times (s) and the strides' mean |ω| (rad/s,
/// over all their samples).
fn stride_times_and_magnitude(strides: &[(&Signal, [usize; 2])]) -> (Stats, f64) {
    let mut times = Vec::new();
    let (mut mag_sum, mut mag_n) = (0.0, 0usize);
    for (s, [p, q]) in strides {
        times.push((q - p) as f64 / s.fs);
        mag_sum += s.samples()[*p..*q].iter().map(|w| w.norm()).sum::<f64>();
        mag_n += q - p;
    }
    (Stats::of(&times), mag_sum / mag_n as f64)
}

/// The harmonic counts to try: the one given, or the paper's 15 up to
/// MAX_HARMONICS and the strides' Nyquist limit (H < L/2 for the shortest).
fn harmonic_counts(given: Option<usize>, segments: &[&[Vector3<f64>]]) -> RangeInclusive<usize> {
    match given {
        Some(h) => h..=h,
        None => {
            let shortest = segments.iter().map(|s| s.len()).min().unwrap_or(0);
            HARMONICS
                ..=MAX_HARMONICS
                    .min(shortest.saturating_sub(1) / 2)
                    .max(HARMONICS)
        }
    }
}

/// The model of the first count that keeps the strides' mean |ω|
/// (`strides_mean`, rad/s) within MAGNITUDE_TOLERANCE, else of the count
/// that comes closest; with its mean |ω| (rad/s).
fn closest_model(
    segments: &[&[Vector3<f64>]],
    stride_time: f64,
    strides_mean: f64,
    counts: RangeInclusive<usize>,
) -> (HarmonicModel, f64) {
    let mut best: Option<(HarmonicModel, f64, f64)> = None; // (model, mean |ω| rad/s, relative offset)
    for h in counts {
        let m = average_strides(segments, stride_time, h);
        let mm = m.mean_magnitude();
        let off = (mm / strides_mean - 1.0).abs();
        if best.as_ref().is_none_or(|b| off < b.2) {
            best = Some((m, mm, off));
        }
        if off <= MAGNITUDE_TOLERANCE {
            break;
        }
    }
    let (model, magnitude, _) = best.expect("at least one harmonic count is tried");
    (model, magnitude)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A stride-like series: a few harmonics and a slow drift, not periodic in its length.
    fn series(n: usize) -> Vec<f64> {
        (0..n)
            .map(|j| {
                let t = j as f64 / 97.3;
                0.4 + (2.0 * PI * t).sin() + 0.3 * (6.0 * PI * t + 0.5).cos() + 1e-3 * j as f64
            })
            .collect()
    }

    /// The DFT through a length's table is the direct sum, e^{−2πi·h·j/L}
    /// evaluated term by term, to the bit; the shift grid's correlation
    /// picks the shift the direct sines and cosines pick.
    #[test]
    fn tables_give_the_direct_sums_bits() {
        let x = series(113);
        let direct: Vec<(f64, f64)> = (0..=20)
            .map(|h| {
                let (mut re, mut im) = (0.0, 0.0);
                for (j, v) in x.iter().enumerate() {
                    let a = -2.0 * PI * (h * j) as f64 / 113.0;
                    re += v * libm::cos(a);
                    im += v * libm::sin(a);
                }
                (re / 113.0, im / 113.0)
            })
            .collect();
        let table = DftTable::new(113, 20);
        assert_eq!(table.dft(x.iter().copied()), direct);
        let c: Harmonics = [direct.clone(), direct.clone(), direct];
        let mut r = c.clone();
        rotate(&mut r, 2.0 * PI * 123.0 / 720.0);
        let got = best_shift(&ShiftGrid::new(20), &r, &c);
        assert_eq!(got, 2.0 * PI * 123.0 / 720.0);
    }

    /// The autocorrelation through blocks of FFTs is the pairwise sum at
    /// every lag, to 1e-12 of the variance (the FFT's rounding, about
    /// 1e-15·log₂ of its length, relative to the sum of squares), for a
    /// series of several blocks, lags across a block's edge, and a series
    /// shorter than one block.
    #[test]
    fn autocorrelation_by_fft_blocks_is_the_pairwise_sum() {
        // blocks of 7592, 120 and 472 samples: 2 blocks, 84, and one
        for (len, max) in [(10_003, 600), (10_003, 8), (97, 40)] {
            let d = centred(&series(len));
            let r = autocorrs(&d, max);
            assert_eq!(r.len(), max + 1);
            for lag in [0, 1, 7, max / 2, max - 1, max] {
                let n = d.len() - lag;
                let want = (0..n).map(|j| d[j] * d[j + lag]).sum::<f64>() / n as f64;
                assert!(
                    (r[lag] - want).abs() <= 1e-12 * r[0],
                    "{len} samples, lag {lag}: {} vs {want}",
                    r[lag]
                );
            }
        }
    }

    #[test]
    fn resynthesis_reproduces_a_band_limited_stride() {
        // a stride of 1.1 s with harmonics 1..4 on every axis, 12 strides at 128 Hz, still before and after
        let fs = 128.0;
        let tr = 1.1;
        let f = |t: f64| {
            Vector3::new(
                0.2 + 1.0 * (2.0 * PI * t / tr).cos() + 0.3 * (6.0 * PI * t / tr + 1.0).cos(),
                0.5 * (4.0 * PI * t / tr - 0.5).cos(),
                -0.1 + 0.2 * (8.0 * PI * t / tr + 2.0).cos(),
            )
        };
        let pad = 256;
        let walk = (12.0 * tr * fs) as usize;
        let omega: Vec<Vector3<f64>> = (0..pad)
            .map(|_| Vector3::zeros())
            .chain((0..walk).map(|k| f(k as f64 / fs)))
            .chain((0..pad).map(|_| Vector3::zeros()))
            .collect();
        let s = Signal::from_samples(fs, omega).unwrap();
        let ts = typical_stride(
            &s,
            &StrideOptions {
                walking: Some(vec![[pad, pad + walk]]),
                ..Default::default()
            },
        )
        .unwrap();
        // strides are whole samples (140 or 141 of 140.8): the stride time is their mean
        assert!(
            (ts.model.stride_time - tr).abs() < 0.01,
            "{}",
            ts.model.stride_time
        );
        // 12 strides: at least 10 bounded, and the first and last dropped as initiation and termination
        assert!(ts.report.strides_bounded >= 10, "{:?}", ts.report);
        assert_eq!(ts.report.strides, ts.report.strides_bounded - 2);
        // mean |ω| of the model vs the signal's over whole periods, within the sample-rounding error
        let exact: f64 = (0..10000)
            .map(|k| f(k as f64 * tr / 10000.0).norm())
            .sum::<f64>()
            / 10000.0;
        assert!(
            (ts.report.mean_magnitude - exact).abs() / exact < 0.01,
            "{} vs {exact}",
            ts.report.mean_magnitude
        );
        // detection finds the walking part within a second
        let auto = typical_stride(&s, &StrideOptions::default()).unwrap();
        let [a, b] = auto.report.walking[0];
        assert!(
            a.abs_diff(pad) < 128 && b.abs_diff(pad + walk) < 128,
            "{a} {b}"
        );
        // synthesize: N = duration·fs samples, periodic with T
        let sig = ts.model.synthesize(60.0, 128.0).unwrap();
        assert_eq!(sig.len(), 7680);
        let w0 = ts.model.at(0.3);
        let w1 = ts.model.at(0.3 + ts.model.stride_time);
        assert!((w0 - w1).norm() < 1e-12);
    }

    #[test]
    fn too_few_strides_is_an_error() {
        let s = Signal::constant([0.0, 0.0, 1.0].into(), 3.0, 100.0).unwrap();
        let e = typical_stride(
            &s,
            &StrideOptions {
                walking: Some(vec![[0, 300]]),
                ..Default::default()
            },
        )
        .unwrap_err();
        assert!(e.to_string().contains("stride"), "{e}");
    }
}
