//! Allan deviation and noise identification: from a static recording (or
//! simulated noise, [`crate::noise::static_output`]) to the datasheet
//! figures N, B and K.
//!
//! Data flow:
//!
//! ```text
//! rate samples y_k (rad/s) at fs ─► phase x_k = Σ (y − ȳ)·τ0 (x_0 = 0)
//!   ─► overlapping ADEV at τ = m·τ0, m = 1, 2, 4, …, 2m ≤ len − 1     (octave grid)
//!      σ²(τ) = Σ_i (x_{i+2m} − 2x_{i+m} + x_i)² / (2 τ² (len+1−2m))
//!   ─► noise type α per τ from the local slope (α = 2 only at the short-τ end), edf (NIST SP 1065 Table 5 "simple"),
//!      confidence interval [√(ν σ²/χ²_{(1+c)/2}(ν)), √(ν σ²/χ²_{(1−c)/2}(ν))]   (statrs)
//!   ─► fits on the log–log curve (MATLAB's "Inertial sensor noise analysis using Allan variance"):
//!      N: line of slope −½ read at τ = 1 s; K: line of slope +½ read at τ = 3 s
//!      (fitted after removing the −½ line); B: the flat part (slope 0) / √(2 ln 2/π)
//! ```
//!
//! Removing the mean rate first does not change the ADEV (second
//! differences cancel a constant) and keeps the phase small. The fits pick
//! the run of consecutive τ intervals whose local slopes lie within ±0.25
//! of the target slope and whose points carry the most degrees of freedom
//! (MATLAB's example takes the single interval closest to the slope, which
//! on an octave grid is easily a noisy long-τ one), and average
//! ln σ − μ ln τ over those points weighted by their edf. No interval
//! within 0.25 of the slope leaves that coefficient unidentified.
//! K is fitted after subtracting the white-noise line N²/τ from σ²: the
//! random walk dominates only at long τ, where a 2 h recording has few
//! independent intervals, and the points where both contribute carry most
//! of the information (a flicker floor in that range still raises K). B is
//! read at the flattest part of the curve; with white noise and a random
//! walk alone that is the valley between them (an upper bound for B).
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

use crate::error::{positive, Error, Result};
use crate::noise::spec::{flicker_floor_factor, Conversion, GyroSpec};
use crate::noise::units::Quantity;
use serde::{Deserialize, Serialize};
use statrs::distribution::{ChiSquared, ContinuousCDF};

const RAD_TO_DEG: f64 = 180.0 / core::f64::consts::PI;

/// Default two-sided confidence of the intervals (1 σ).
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
    /// Power-law noise exponent α used for the edf (0 white rate, −1 flicker, −2 random walk, 2 white angle).
    pub alpha: i32,
    /// Equivalent degrees of freedom.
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

/// A fitted noise coefficient.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Coefficient {
    /// Value in SI units (`unit`).
    pub value: f64,
    /// SI unit.
    pub unit: String,
    /// Value in datasheet units (`datasheet_unit`).
    pub datasheet: f64,
    /// Datasheet unit.
    pub datasheet_unit: String,
    /// The τ range (s) of the points the line was fitted on.
    pub tau_range: [f64; 2],
}

/// N, B and K read off an Allan deviation (absent: not identified).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct NoiseFit {
    /// Angle random walk N: the −½ line at τ = 1 s (rad/√s; °/√h).
    pub n: Option<Coefficient>,
    /// Bias instability B: flat part / 0.664 (rad/s; °/h).
    pub b: Option<Coefficient>,
    /// Rate random walk K: the +½ line at τ = 3 s (rad/s/√s; °/h/√h).
    pub k: Option<Coefficient>,
}

impl NoiseFit {
    /// The fitted figures as a datasheet spec (ARW, B, K; B's correlation time is not identified).
    pub fn to_spec(&self) -> GyroSpec {
        let q = |c: &Option<Coefficient>| {
            c.as_ref()
                .map(|c| Quantity::new(c.datasheet, &c.datasheet_unit.replace('√', "rt")))
        };
        GyroSpec {
            angle_random_walk: q(&self.n),
            bias_instability: q(&self.b),
            rate_random_walk: q(&self.k),
            ..Default::default()
        }
    }
}

/// edf of the overlapping ADEV, NIST SP 1065 Table 5 ("simple" formulae);
/// `n` phase points, averaging factor `m`, noise exponent `alpha`.
pub fn edf_simple(n: usize, m: usize, alpha: i32) -> f64 {
    let (n, m) = (n as f64, m as f64);
    match alpha {
        2 => (n + 1.0) * (n - 2.0 * m) / (2.0 * (n - m)),
        1 => {
            let a = (n - 1.0) / (2.0 * m);
            let b = (2.0 * m + 1.0) * (n - 1.0) / 4.0;
            libm::exp(libm::sqrt(libm::log(a) * libm::log(b)))
        }
        0 => {
            (3.0 * (n - 1.0) / (2.0 * m) - 2.0 * (n - 2.0) / n)
                * (4.0 * m * m / (4.0 * m * m + 5.0))
        }
        -1 => {
            if m == 1.0 {
                2.0 * (n - 2.0) / (2.3 * n - 4.9)
            } else {
                5.0 * n * n / (4.0 * m * (n + 3.0 * m))
            }
        }
        _ => {
            let a = (n - 2.0) / (m * (n - 3.0) * (n - 3.0));
            a * ((n - 1.0) * (n - 1.0) - 3.0 * m * (n - 1.0) + 4.0 * m * m)
        }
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
    set_noise_types_and_intervals(&mut points, phase.len(), confidence)?;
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
        edf: 0.0,
        ci_low: 0.0,
        ci_high: 0.0,
    })
}

/// Noise type from the local slope, then edf and interval, per point
/// (`np` phase points).
///
/// Phase-noise types (α = 2: white angle noise, e.g. quantisation) are
/// accepted only at the short-τ end, before any frequency-noise type:
/// at long τ a steep local slope is the estimator's scatter, and the
/// white-phase edf would claim a precision the point does not have.
fn set_noise_types_and_intervals(
    points: &mut [AllanPoint],
    np: usize,
    confidence: f64,
) -> Result<()> {
    let slopes: Vec<f64> = points.windows(2).map(|w| slope(&w[0], &w[1])).collect();
    let mut seen_frequency_noise = false;
    for (i, p) in points.iter_mut().enumerate() {
        let alpha = noise_exponent(local_slope(&slopes, i));
        let alpha = if alpha > 0 && seen_frequency_noise {
            0
        } else {
            alpha
        };
        seen_frequency_noise |= alpha <= 0;
        p.alpha = alpha;
        // At least one degree of freedom: the simple formulae can fall below it at the longest τ.
        p.edf = edf_simple(np, p.m, alpha).max(1.0);
        let var = p.adev * p.adev;
        p.ci_low = (p.edf * var / chi_square_quantile(p.edf, 0.5 + confidence / 2.0)?).sqrt();
        p.ci_high = (p.edf * var / chi_square_quantile(p.edf, 0.5 - confidence / 2.0)?).sqrt();
    }
    Ok(())
}

/// The slope at point `i`: the mean of the slopes of its intervals on
/// either side (one at the ends; −½ for a single point).
fn local_slope(slopes: &[f64], i: usize) -> f64 {
    match (i.checked_sub(1).and_then(|j| slopes.get(j)), slopes.get(i)) {
        (Some(a), Some(b)) => 0.5 * (a + b),
        (Some(a), None) => *a,
        (None, Some(b)) => *b,
        (None, None) => -0.5,
    }
}

/// The power-law exponent α whose ADEV slope (−1, −½, 0, +½) is nearest `mu`.
fn noise_exponent(mu: f64) -> i32 {
    if mu < -0.75 {
        2
    } else if mu < -0.25 {
        0
    } else if mu < 0.25 {
        -1
    } else {
        -2
    }
}

/// The chi-square quantile at probability `p` for `nu` degrees of freedom
/// (statrs). statrs 0.18 returns NaN for very large ν (≳ 10⁵ at p = 0.005); there
/// the Wilson–Hilferty approximation ν(1 − 2/(9ν) + z_p√(2/(9ν)))³ is used,
/// whose relative error shrinks like 1/ν (far below the interval widths there).
pub fn chi_square_quantile(nu: f64, p: f64) -> Result<f64> {
    let chi = ChiSquared::new(nu).map_err(|e| Error::param("edf", nu, e.to_string()))?;
    let q = chi.inverse_cdf(p);
    if q.is_finite() && q > 0.0 {
        return Ok(q);
    }
    let z = statrs::distribution::Normal::new(0.0, 1.0)
        .expect("standard normal")
        .inverse_cdf(p);
    let a = 2.0 / (9.0 * nu);
    Ok(nu * (1.0 - a + z * a.sqrt()).powi(3))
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

fn slope(a: &AllanPoint, b: &AllanPoint) -> f64 {
    (b.adev / a.adev).ln() / (b.tau / a.tau).ln()
}

impl AllanDeviation {
    /// Fits N, B and K (see the module doc).
    pub fn fit(&self) -> NoiseFit {
        let n = power_law_line(&self.points, -0.5, 1.0);
        let k = match n {
            Some(n) => random_walk_above_white(&self.points, n),
            None => power_law_line(&self.points, 0.5, 3.0),
        };
        NoiseFit {
            n: coefficient(n, "rad/√s", RAD_TO_DEG * 60.0, "°/√h"),
            b: coefficient(
                power_law_line(&self.points, 0.0, 1.0)
                    .map(|(v, r)| (v / flicker_floor_factor(), r)),
                "rad/s",
                RAD_TO_DEG * 3600.0,
                "°/h",
            ),
            k: coefficient(k, "rad/s/√s", RAD_TO_DEG * 3600.0 * 60.0, "°/h/√h"),
        }
    }
}

/// The line of slope `mu` through the best-supported run of points (see
/// [`best_run`]), read at τ = `read_at` (s): its value there and the τ
/// range (s) of the points, or None when no interval has that slope.
fn power_law_line(p: &[AllanPoint], mu: f64, read_at: f64) -> Option<(f64, [f64; 2])> {
    if p.len() < 2 {
        return None;
    }
    let (lo, hi) = best_run(p, mu)?;
    let pts = &p[lo..=hi + 1];
    let w: f64 = pts.iter().map(|q| q.edf).sum();
    let c = pts
        .iter()
        .map(|q| q.edf * (q.adev.ln() - mu * q.tau.ln()))
        .sum::<f64>()
        / w;
    Some((
        (c + mu * read_at.ln()).exp(),
        [pts[0].tau, pts[pts.len() - 1].tau],
    ))
}

/// The run of consecutive intervals (first, last) whose slopes lie within
/// ±0.25 of `mu` and whose points carry the most degrees of freedom.
fn best_run(p: &[AllanPoint], mu: f64) -> Option<(usize, usize)> {
    let s: Vec<f64> = p.windows(2).map(|w| slope(&w[0], &w[1])).collect();
    let near = |i: usize| (s[i] - mu).abs() <= 0.25; // false for NaN (zero deviations)
    let mut best: Option<(usize, usize, f64)> = None;
    let mut i = 0;
    while i < s.len() {
        if !near(i) {
            i += 1;
            continue;
        }
        let lo = i;
        while i + 1 < s.len() && near(i + 1) {
            i += 1;
        }
        let dof: f64 = p[lo..=i + 1].iter().map(|q| q.edf).sum();
        if best.is_none_or(|b| dof > b.2) {
            best = Some((lo, i, dof));
        }
        i += 1;
    }
    best.map(|(lo, hi, _)| (lo, hi))
}

/// K: the +½ line K²τ/3 fitted to what is left of σ² once the −½ line
/// N²/τ (`n`: N and its τ range) is removed, on the points past N's range
/// where that remainder r is at least half of σ² and σ² lies above the
/// white line at 95 % one-sided confidence; ln(3r/τ) averaged with weights
/// edf·(r/σ²)² (its variance is 2/edf·(σ²/r)²).
fn random_walk_above_white(points: &[AllanPoint], n: (f64, [f64; 2])) -> Option<(f64, [f64; 2])> {
    let (nv, nr) = n;
    let (mut w, mut sum, mut lo, mut hi) = (0.0, 0.0, f64::INFINITY, 0.0f64);
    for p in points.iter().filter(|p| p.tau > nr[1]) {
        let var = p.adev * p.adev;
        let r = var - nv * nv / p.tau;
        let low95 = chi_square_quantile(p.edf, 0.95).map_or(0.0, |q| p.edf * var / q);
        if r >= 0.5 * var && low95 > nv * nv / p.tau {
            let wi = p.edf * (r / var) * (r / var);
            w += wi;
            sum += wi * (3.0 * r / p.tau).ln();
            lo = lo.min(p.tau);
            hi = hi.max(p.tau);
        }
    }
    (w > 0.0).then(|| ((0.5 * sum / w).exp(), [lo, hi]))
}

/// A fitted value `v` (in `unit`) with its τ range, and `v·f` in the
/// datasheet unit `du`.
fn coefficient(v: Option<(f64, [f64; 2])>, unit: &str, f: f64, du: &str) -> Option<Coefficient> {
    v.map(|(v, r)| Coefficient {
        value: v,
        unit: unit.into(),
        datasheet: v * f,
        datasheet_unit: du.into(),
        tau_range: r,
    })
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

    #[test]
    fn edf_white_frequency_matches_sp1065_table5() {
        // NIST SP 1065 Table 5, white FM: ((3(N−1)/(2m)) − 2(N−2)/N)·4m²/(4m²+5).
        // N = 1025 phase points, m = 1: (1536 − 1.99610)·4/9 = 681.780.
        assert!(
            (edf_simple(1025, 1, 0) - 681.7795).abs() < 1e-3,
            "{}",
            edf_simple(1025, 1, 0)
        );
    }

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
