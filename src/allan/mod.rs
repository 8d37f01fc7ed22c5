//! Allan deviation and noise identification: from a static recording (or
//! simulated noise, [`crate::noise::static_output`]) to the datasheet
//! figures N, B and K, each with its interval, and the warnings that say
//! when they cannot be trusted.
//!
//! Data flow:
//!
//! ```text
//! rate samples y_k (rad/s) at fs ─► phase x_k = Σ (y − ȳ)·τ0 (x_0 = 0)
//!   ─► overlapping ADEV at τ = m·τ0, m = 1, 2, 4, …, 2m ≤ len − 1     (octave grid)
//!      σ²(τ) = Σ_i (x_{i+2m} − 2x_{i+m} + x_i)² / (2 τ² (len+1−2m))
//!   ─► noise type α per τ (noise_id.rs: lag-1 ACF, B1/R(n), the previous τ's)
//!   ─► edf by Greenhall's algorithm (edf.rs), confidence interval
//!      [√(ν σ²/χ²_{(1+c)/2}(ν)), √(ν σ²/χ²_{(1−c)/2}(ν))]   (statrs)
//!   ─► fit.rs: σ² = 3Q²/τ² + N²/τ + floor² + K²τ/3 (or a Gauss–Markov bias),
//!      N, B, K with 95 % intervals and τ ranges; warnings (too short, filtered, no floor)
//!   ─► checks.rs: is the recording static (mean |ω|, steps)?
//! ```
//!
//! What it follows: NIST SP 1065 (Riley, *Handbook of Frequency Stability
//! Analysis*, 2008) for the estimator, the edf and the intervals; Riley &
//! Greenhall, "Power law noise identification using the lag 1
//! autocorrelation" (EFTF 2004) for the noise type; Greenhall & Riley,
//! "Uncertainty of stability variances based on finite differences" (PTTI
//! 2003) for the edf; IEEE Std 952 for the gyro terms. allantools
//! (`autocorr_noise_id`, `edf_greenhall`) implements the same methods and
//! its values are the tests' fixtures; on the GPS data of
//! `../shared/data/allan-gps` the result matches Stable32's tables
//! (tests/allan_stable32.rs). Removing the mean rate first does not change
//! the ADEV (second differences cancel a constant) and keeps the phase small.
//!
//! ```
//! use gyrodrift::allan::oadev;
//! use rand::SeedableRng;
//! use rand_distr::{Distribution, Normal};
//! let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(1);
//! let (fs, sigma) = (100.0, 0.01);
//! let y: Vec<f64> = (0..100_000).map(|_| Normal::new(0.0, sigma).unwrap().sample(&mut rng)).collect();
//! let a = oadev(&y, fs, 0.683).unwrap();
//! let p = &a.points[4]; // τ = 16 samples
//! let expected = sigma / (p.tau * fs).sqrt();
//! assert!(p.ci_low <= expected && expected <= p.ci_high);
//! let fit = a.fit();
//! let n = fit.n.unwrap().value; // rad/√s
//! assert!((n - sigma / fs.sqrt()).abs() < 0.02 * n);
//! ```

mod band;
mod checks;
mod covariance;
mod edf;
mod fit;
mod noise_id;

pub use band::{BAND_MARGIN, BAND_Z, LATER_OCTAVES};
pub use checks::{STATIC_RATE_LIMIT, STEP_BLOCK, STEP_LIMIT};
pub use edf::{edf_greenhall, edf_simple};
pub use fit::{BiasModel, Coefficient, NoiseFit, FIT_CONFIDENCE, GM_MARGIN, RESOLVED_RATIO};
pub use noise_id::{NoiseId, ACF_MIN_POINTS, B1_MIN_AVERAGES};

use crate::error::{positive, Error, Result};
use crate::noise::spec::{Conversion, GyroSpec};
use serde::{Deserialize, Serialize};
use statrs::distribution::{ChiSquared, Continuous, ContinuousCDF};

/// Default two-sided confidence of the intervals (1 σ, Stable32's 0.683).
pub const DEFAULT_CONFIDENCE: f64 = 0.683;

/// Fewest samples an Allan deviation is computed from.
pub const MIN_SAMPLES: usize = 8;

/// One τ of an Allan deviation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AllanPoint {
    /// Averaging time τ = m/fs, s.
    pub tau: f64,
    /// Averaging factor m (samples).
    pub m: usize,
    /// Overlapping Allan deviation σ(τ), rad/s.
    pub adev: f64,
    /// Second differences summed.
    pub terms: usize,
    /// Power-law noise exponent α of the edf (2 white angle, 1 flicker angle, 0 white rate, −1 flicker rate, −2 random-walk rate).
    pub alpha: i32,
    /// How α was identified.
    pub noise_id: NoiseId,
    /// Equivalent degrees of freedom (Greenhall's algorithm).
    pub edf: f64,
    /// Lower end of the confidence interval, rad/s.
    pub ci_low: f64,
    /// Upper end of the confidence interval, rad/s.
    pub ci_high: f64,
}

/// An Allan deviation of one axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AllanDeviation {
    /// Sampling rate, Hz.
    pub fs: f64,
    /// Rate samples used.
    pub samples: usize,
    /// Two-sided confidence of the intervals (0.683 = 1 σ).
    pub confidence: f64,
    /// The octave grid.
    pub points: Vec<AllanPoint>,
}

/// What a warning is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WarningKind {
    /// Too few Allan deviation points to fit.
    TooFewPoints,
    /// The shortest τ lie below the white-noise line, or the first octave
    /// rises above −½ and bends down after it: filtered data.
    BandLimited,
    /// No τ where white noise dominates.
    NNotResolved,
    /// N's interval spans more than [`RESOLVED_RATIO`].
    NPoorlyResolved,
    /// No τ where a rate random walk dominates.
    KNotResolved,
    /// K's interval spans more than [`RESOLVED_RATIO`].
    KPoorlyResolved,
    /// No flat part: no bias instability.
    NoFlickerFloor,
    /// B's interval spans more than [`RESOLVED_RATIO`].
    BPoorlyResolved,
    /// The +½ rise is a Gauss–Markov bias, not a rate random walk.
    GaussMarkov,
    /// Mean |ω| above [`STATIC_RATE_LIMIT`].
    NotStatic,
    /// Steps or spikes in the rate.
    Steps,
}

/// Something a user needs to know before trusting the figures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Warning {
    /// What it is about.
    pub kind: WarningKind,
    /// What was found, with its numbers and what would resolve it.
    pub message: String,
}

impl Warning {
    fn new(kind: WarningKind, message: String) -> Self {
        Self { kind, message }
    }
}

/// Overlapping ADEV of `rate` (rad/s) sampled at `fs` (Hz) at averaging factors `ms` (unsorted ok).
pub fn oadev_at(rate: &[f64], fs: f64, ms: &[usize], confidence: f64) -> Result<AllanDeviation> {
    check_rate(rate, fs, confidence)?;
    let tau0 = 1.0 / fs;
    let phase = phase(rate, tau0);
    let mut ms: Vec<usize> = ms.to_vec();
    ms.sort_unstable();
    ms.dedup();
    let mut points = ms
        .iter()
        .map(|&m| deviation_at(&phase, m, tau0))
        .collect::<Result<Vec<_>>>()?;
    set_noise_types_and_intervals(&mut points, &phase, tau0, confidence)?;
    Ok(AllanDeviation {
        fs,
        samples: rate.len(),
        confidence,
        points,
    })
}

/// Checks the rate, the sampling rate and the confidence of [`oadev_at`].
fn check_rate(rate: &[f64], fs: f64, confidence: f64) -> Result<()> {
    positive("fs", fs)?;
    if !(confidence > 0.0 && confidence < 1.0) {
        return Err(Error::param(
            "confidence",
            confidence,
            "must be in (0, 1), e.g. 0.683",
        ));
    }
    if rate.len() < MIN_SAMPLES {
        return Err(Error::input(format!(
            "{} samples: the Allan deviation needs at least {MIN_SAMPLES}",
            rate.len()
        )));
    }
    if let Some(k) = rate.iter().position(|v| !v.is_finite()) {
        return Err(Error::input(format!(
            "sample {k} is not finite ({})",
            rate[k]
        )));
    }
    Ok(())
}

/// The phase x_k = Σ (y − ȳ)·τ0 (rad), x_0 = 0: one point more than `rate`.
fn phase(rate: &[f64], tau0: f64) -> Vec<f64> {
    let mean = rate.iter().sum::<f64>() / rate.len() as f64;
    let mut phase = Vec::with_capacity(rate.len() + 1);
    phase.push(0.0);
    let mut x = 0.0;
    for y in rate {
        x += (y - mean) * tau0;
        phase.push(x);
    }
    phase
}

/// The overlapping ADEV at averaging factor `m` from the second
/// differences of `phase` (noise type, edf and interval still unset).
fn deviation_at(phase: &[f64], m: usize, tau0: f64) -> Result<AllanPoint> {
    let np = phase.len();
    if m == 0 || 2 * m > np - 2 {
        return Err(Error::param(
            "m",
            m,
            format!("must be in 1..={} for {} samples", (np - 2) / 2, np - 1),
        ));
    }
    let terms = np - 2 * m;
    let s: f64 = (0..terms)
        .map(|i| {
            let d = phase[i + 2 * m] - 2.0 * phase[i + m] + phase[i];
            d * d
        })
        .sum();
    let tau = m as f64 * tau0;
    let adev = (s / (2.0 * terms as f64)).sqrt() / tau;
    Ok(AllanPoint {
        tau,
        m,
        adev,
        terms,
        alpha: 0,
        noise_id: NoiseId::Lag1Acf,
        edf: 0.0,
        ci_low: 0.0,
        ci_high: 0.0,
    })
}

/// Noise type (noise_id.rs), edf (Greenhall) and interval, per point.
///
/// Once a frequency noise (α ≤ 0) is identified, a phase-noise result
/// (α > 0) at a longer τ is replaced by the previous type: phase noise
/// falls as τ⁻¹, faster than any frequency noise, so it cannot dominate
/// again at a longer τ. There such a result is the scatter of the ACF or
/// B1 on few points, and white phase's edf (≈ M/1.94) would claim a
/// precision the point does not have. (Stable32 reports the raw type; on
/// the GPS tables the two agree, phase noise dominating to m = 4096.)
fn set_noise_types_and_intervals(
    points: &mut [AllanPoint],
    phase: &[f64],
    tau0: f64,
    confidence: f64,
) -> Result<()> {
    let mut previous = None;
    for p in points.iter_mut() {
        let (mut alpha, mut how) = noise_id::identify(phase, p.m, tau0, p.adev * p.adev, previous);
        if let Some(prev) = previous.filter(|&a| a <= 0 && alpha > 0) {
            (alpha, how) = (prev, NoiseId::Previous);
        }
        previous = Some(alpha);
        p.alpha = alpha;
        p.noise_id = how;
        p.edf = edf_greenhall(alpha, p.m, phase.len());
        let var = p.adev * p.adev;
        p.ci_low = (p.edf * var / chi_square_quantile(p.edf, 0.5 + confidence / 2.0)?).sqrt();
        p.ci_high = (p.edf * var / chi_square_quantile(p.edf, 0.5 - confidence / 2.0)?).sqrt();
    }
    Ok(())
}

/// The chi-square quantile at probability `p` for `nu` degrees of freedom:
/// Newton's method on statrs' CDF (density from its log, which does not
/// overflow for large ν), kept inside a bracket [lo, hi] of the root and
/// bisecting (geometrically) when a step would leave it. It starts from
/// statrs' quantile, or where that is not a positive number (NaN for
/// ν ≳ 10⁵ at p = 0.005; NaN for ν < 1 in the lower tail) from the
/// Wilson–Hilferty approximation ν(1 − 2/(9ν) + z_p√(2/(9ν)))³ when that is
/// positive, else from 1. statrs 0.18's own quantile stops short for some
/// ν (ν = 297.475, p = 0.8415: 321.373 for scipy's 321.856, which moves
/// an interval by 10⁻³); this one matches scipy's to 10⁻¹² from ν = 0.7
/// to 2.5·10⁶ (tests/allan.rs, values recorded by
/// scripts/allantools_reference.py).
pub fn chi_square_quantile(nu: f64, p: f64) -> Result<f64> {
    let chi = ChiSquared::new(nu).map_err(|e| Error::param("edf", nu, e.to_string()))?;
    if !(p > 0.0 && p < 1.0) {
        return Err(Error::param("p", p, "must be in (0, 1)"));
    }
    let mut x = chi.inverse_cdf(p);
    if !(x.is_finite() && x > 0.0) {
        let z = statrs::distribution::Normal::new(0.0, 1.0)
            .expect("standard normal")
            .inverse_cdf(p);
        let a = 2.0 / (9.0 * nu);
        x = nu * (1.0 - a + z * a.sqrt()).powi(3);
        if !(x.is_finite() && x > 0.0) {
            x = 1.0;
        }
    }
    let (mut lo, mut hi) = (0.0, f64::INFINITY);
    for _ in 0..200 {
        let f = chi.cdf(x) - p;
        if f == 0.0 {
            break;
        }
        if f < 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        let newton = x - f / chi.ln_pdf(x).exp();
        let next = if newton > lo && newton < hi {
            newton
        } else if hi.is_finite() {
            if lo > 0.0 {
                (lo * hi).sqrt()
            } else {
                0.5 * hi
            }
        } else {
            2.0 * lo
        };
        let done = (next - x).abs() <= 1e-15 * x;
        x = next;
        if done {
            break;
        }
    }
    Ok(x)
}

/// The octave grid m = 1, 2, 4, … with 2m ≤ samples − 1 (at least two
/// second differences, as allantools keeps) for `samples` rate samples.
pub fn octave_grid(samples: usize) -> Vec<usize> {
    let mut out = Vec::new();
    let mut m = 1usize;
    while 2 * m < samples {
        out.push(m);
        m *= 2;
    }
    out
}

/// Overlapping ADEV on the octave grid.
pub fn oadev(rate: &[f64], fs: f64, confidence: f64) -> Result<AllanDeviation> {
    oadev_at(rate, fs, &octave_grid(rate.len()), confidence)
}

impl AllanDeviation {
    /// Fits N, B and K with their intervals (see fit.rs).
    pub fn fit(&self) -> NoiseFit {
        fit::fit(&self.points, self.samples + 1, 1.0 / self.fs)
    }
}

/// Allan deviation and fit of one axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AxisAllan {
    /// `x`, `y` or `z`.
    pub axis: String,
    /// The Allan deviation.
    pub adev: AllanDeviation,
    /// The fitted N, B, K.
    pub fit: NoiseFit,
}

/// A static recording's (or simulated noise's) analysis, per axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AllanReport {
    /// Sampling rate, Hz.
    pub fs: f64,
    /// Samples per axis.
    pub samples: usize,
    /// x, y, z.
    pub axes: Vec<AxisAllan>,
    /// Whether the recording looks static (mean |ω|, steps; checks.rs).
    pub warnings: Vec<Warning>,
}

/// ADEV on the octave grid and the fit of each axis of `samples` (rad/s) at `fs` (Hz).
pub fn analyze(samples: &[[f64; 3]], fs: f64, confidence: f64) -> Result<AllanReport> {
    let mut axes = Vec::new();
    for (i, name) in ["x", "y", "z"].iter().enumerate() {
        let y: Vec<f64> = samples.iter().map(|s| s[i]).collect();
        let adev = oadev(&y, fs, confidence).map_err(|e| e.context(format!("axis {name}")))?;
        let fit = adev.fit();
        axes.push(AxisAllan {
            axis: name.to_string(),
            adev,
            fit,
        });
    }
    Ok(AllanReport {
        fs,
        samples: samples.len(),
        axes,
        warnings: checks::static_warnings(samples, 3, fs),
    })
}

/// "Check my spec": the Allan analysis of `spec`'s noise simulated at rest
/// for `duration` (s) at `fs` (Hz) — run 0 of `seed`'s streams — beside the
/// conversion that produced the noise model, so a user sees the datasheet's
/// lines against the simulated deviation.
///
/// ```
/// use gyrodrift::noise::spec::GyroSpec;
/// let spec: GyroSpec = serde_json::from_str(r#"{"noise_density": "0.01 deg/s/rtHz"}"#).unwrap();
/// let (_, report) = gyrodrift::allan::check_spec(&spec, 50.0, 60.0, 3).unwrap();
/// assert_eq!(report.samples, 3000);
/// ```
pub fn check_spec(
    spec: &GyroSpec,
    fs: f64,
    duration: f64,
    seed: u64,
) -> Result<(Conversion, AllanReport)> {
    let c = spec.convert(fs)?;
    let n = crate::signal::stored_sample_count(duration, fs)?;
    let y = crate::noise::static_output(&c.model, fs, n, seed, 0)?;
    let report = analyze(&y, fs, DEFAULT_CONFIDENCE)?;
    Ok((c, report))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The JSON side of "check my spec" (a request naming neither a device
    /// nor a spec; unknown fields) is tested where it lives, in src/wasm/spec.rs.
    #[test]
    fn check_my_spec_fits_the_datasheet_arw() {
        let spec = crate::noise::presets::get("adis16470").unwrap().spec;
        let (_, report) = check_spec(&spec, 100.0, 600.0, 3).unwrap();
        let v = serde_json::to_value(&report).unwrap();
        // ARW 0.34 °/√h given; 10 min is enough for N within 5 %.
        let n = v["axes"][0]["fit"]["n"]["datasheet"].as_f64().unwrap();
        assert!((n - 0.34).abs() < 0.017, "{n}");
    }

    #[test]
    fn bad_input_is_reported_not_panicked() {
        assert!(oadev(&[0.0; 4], 100.0, 0.683)
            .unwrap_err()
            .to_string()
            .contains("at least"));
        let mut y = vec![0.0; 100];
        y[7] = f64::NAN;
        assert!(oadev(&y, 100.0, 0.683)
            .unwrap_err()
            .to_string()
            .contains("sample 7"));
        assert!(oadev(&[0.0; 100], 100.0, 1.5)
            .unwrap_err()
            .to_string()
            .contains("confidence"));
        assert!(oadev_at(&[0.0; 100], 100.0, &[60], 0.683)
            .unwrap_err()
            .to_string()
            .contains("`m`"));
    }
}
