//! Power-law noise identification at each τ, as Stable32 does it: the
//! lag-1 autocorrelation of the decimated phase where there are enough
//! points, the B1 ratio (with R(n) between the two phase noises) where
//! there are fewer, and the type of the shorter τ at the longest τ.
//!
//! - Lag-1 ACF (Riley & Greenhall, "Power law noise identification using
//!   the lag 1 autocorrelation", EFTF 2004; NIST SP 1065 §5.6): the phase
//!   decimated by m (x₀, x_m, x_2m, …; at least [`ACF_MIN_POINTS`]) less
//!   its quadratic trend; while δ = r₁/(1 + r₁) ≥ ¼ and fewer than 2
//!   differences were taken, difference once more (d + 1); then
//!   α = 2 − 2d − round(2δ) (allantools' `autocorr_noise_id` is the same
//!   method, with numpy's half-to-even rounding, used here too).
//! - B1 ratio (Barnes; Howe, Beard, Greenhalgh & Riley 2000, Table 3):
//!   n ≥ [`B1_MIN_AVERAGES`] averages ȳ of m rates; B1 = s²(ȳ) / the
//!   two-sample variance of the same ȳ, against its expected value for
//!   τ-exponents μ = 1, 0, −1, −2 (boundaries at their geometric means);
//!   μ = −2 (phase noise) is split by R(n) = Mod σ²/σ² against √(R_wpm·R_fpm)
//!   with R_wpm = 1/m and R_fpm from IEEE 1139 (f_h = 1/(2τ₀)).
//! - Fewer than [`B1_MIN_AVERAGES`] averages: the noise type of the
//!   previous (shorter) τ — the dominant power law at the longest τ that
//!   could be identified. Below ten averages the B1 ratio's sampling
//!   scatter (relative SD ≈ √(2/(n − 1)) ≥ 0.47) exceeds the spacing of
//!   its expected values (0.76, 1, 1.64 at n = 7); this rule also gives
//!   Stable32's types at the last points of both GPS tables
//!   (`../shared/data/allan-gps`).
//!
//! ```
//! use gyrodrift::allan::oadev;
//! // A rate random walk: α = −2 wherever the lag-1 ACF applies.
//! let mut y = Vec::new();
//! let (mut b, mut s) = (0.0, 12345u64);
//! for _ in 0..20_000 {
//!     s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
//!     b += (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
//!     y.push(b);
//! }
//! let a = oadev(&y, 1.0, 0.683).unwrap();
//! assert!(a.points.iter().take(6).all(|p| p.alpha == -2));
//! ```

use serde::{Deserialize, Serialize};

/// Fewest decimated phase points the lag-1 ACF is used on (Riley & Greenhall: about 30).
pub const ACF_MIN_POINTS: usize = 30;
/// Fewest averages of m rates the B1 ratio is used on.
pub const B1_MIN_AVERAGES: usize = 10;

/// How a point's noise type was identified.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NoiseId {
    /// Lag-1 autocorrelation of the decimated phase.
    Lag1Acf,
    /// B1 ratio (and R(n) between white and flicker phase noise).
    B1Ratio,
    /// The type of the previous τ: too few averages, or a phase noise
    /// found after a frequency noise (see `set_noise_types_and_intervals`).
    Previous,
}

/// The noise type α (−2…2) at averaging factor `m` of `phase` (rad; one
/// more point than the rate samples, spacing τ₀), `avar` the overlapping
/// Allan variance there ((rad/s)²), `previous` the type at the shorter τ.
pub fn identify(
    phase: &[f64],
    m: usize,
    tau0: f64,
    avar: f64,
    previous: Option<i32>,
) -> (i32, NoiseId) {
    let decimated = phase.len().div_ceil(m);
    let averages = (phase.len() - 1) / m;
    let fallback = previous.unwrap_or(0);
    if decimated >= ACF_MIN_POINTS {
        let x: Vec<f64> = phase.iter().step_by(m).copied().collect();
        (lag1_acf_alpha(x).unwrap_or(fallback), NoiseId::Lag1Acf)
    } else if averages >= B1_MIN_AVERAGES {
        let alpha = b1_alpha(phase, m, tau0, avar).unwrap_or(fallback);
        (alpha, NoiseId::B1Ratio)
    } else {
        (fallback, NoiseId::Previous)
    }
}

/// α from the lag-1 ACF of the decimated phase `x` (None when it is constant).
fn lag1_acf_alpha(mut x: Vec<f64>) -> Option<i32> {
    remove_quadratic(&mut x);
    let mut d = 0;
    loop {
        let r1 = lag1_autocorrelation(&x)?;
        let delta = r1 / (1.0 + r1);
        if delta < 0.25 || d >= 2 {
            let alpha = 2 - 2 * d - (2.0 * delta).round_ties_even() as i32;
            return Some(alpha.clamp(-2, 2));
        }
        for k in 0..x.len() - 1 {
            x[k] = x[k + 1] - x[k];
        }
        x.pop();
        d += 1;
    }
}

/// r₁ = Σ (x_k − x̄)(x_{k+1} − x̄) / Σ (x_k − x̄)² (None for a constant or too short series).
fn lag1_autocorrelation(x: &[f64]) -> Option<f64> {
    if x.len() < 3 {
        return None;
    }
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let den: f64 = x.iter().map(|v| (v - mean) * (v - mean)).sum();
    let num: f64 = x.windows(2).map(|w| (w[0] - mean) * (w[1] - mean)).sum();
    let r = num / den;
    r.is_finite().then_some(r)
}

/// Subtracts the least-squares quadratic in k (a frequency offset and
/// drift), on t = (2k − (n−1))/(n−1) ∈ [−1, 1] so the normal equations
/// stay well conditioned.
fn remove_quadratic(x: &mut [f64]) {
    let n = x.len();
    if n < 3 {
        return;
    }
    let h = (n - 1) as f64;
    let t = |k: usize| (2.0 * k as f64 - h) / h;
    let (mut s, mut b) = ([0.0; 5], [0.0; 3]);
    for (k, v) in x.iter().enumerate() {
        let tk = t(k);
        let mut p = 1.0;
        for (j, sj) in s.iter_mut().enumerate() {
            *sj += p;
            if j < 3 {
                b[j] += p * v;
            }
            p *= tk;
        }
    }
    let a = nalgebra::Matrix3::new(s[0], s[1], s[2], s[1], s[2], s[3], s[2], s[3], s[4]);
    let Some(c) = a.lu().solve(&nalgebra::Vector3::from(b)) else {
        return;
    };
    for (k, v) in x.iter_mut().enumerate() {
        let tk = t(k);
        *v -= c[0] + tk * (c[1] + tk * c[2]);
    }
}

/// α from the B1 ratio of the averages of m rates (and R(n) for phase noise).
fn b1_alpha(phase: &[f64], m: usize, tau0: f64, avar: f64) -> Option<i32> {
    let n = (phase.len() - 1) / m;
    let ybar: Vec<f64> = (0..n)
        .map(|k| (phase[(k + 1) * m] - phase[k * m]) / (m as f64 * tau0))
        .collect();
    let mean = ybar.iter().sum::<f64>() / n as f64;
    let var = ybar.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1) as f64;
    let two_sample =
        ybar.windows(2).map(|w| (w[1] - w[0]).powi(2)).sum::<f64>() / (2.0 * (n - 1) as f64);
    let b1 = var / two_sample;
    if !b1.is_finite() {
        return None;
    }
    let mu = [1, 0, -1]
        .into_iter()
        .find(|&mu| b1 > (b1_expected(n, mu) * b1_expected(n, mu - 1)).sqrt())
        .unwrap_or(-2);
    if mu > -2 {
        return Some(-mu - 1); // μ = 1, 0, −1 ↔ α = −2, −1, 0
    }
    let rn = modified_avar(phase, m, tau0)? / avar;
    let boundary = (1.0 / m as f64 * rn_flicker_phase(m)).sqrt();
    Some(if rn > boundary { 1 } else { 2 })
}

/// The expected B1 ratio of `n` averages for τ-exponent `mu` of the Allan variance (Howe et al. 2000, Table 3).
fn b1_expected(n: usize, mu: i32) -> f64 {
    let n = n as f64;
    match mu {
        2 => n * (n + 1.0) / 6.0,
        1 => n / 2.0,
        0 => n * n.ln() / (2.0 * (n - 1.0) * std::f64::consts::LN_2),
        -1 => 1.0,
        _ => (n * n - 1.0) / (1.5 * n * (n - 1.0)),
    }
}

/// R(n) = Mod σ²/σ² of flicker phase noise at averaging factor `m` (IEEE 1139, f_h = 1/(2τ₀)).
fn rn_flicker_phase(m: usize) -> f64 {
    let pi2 = std::f64::consts::PI.powi(2);
    let avar = (1.038 + 3.0 * (std::f64::consts::PI * m as f64).ln()) / (4.0 * pi2);
    let mvar = 3.0 * (256.0f64 / 27.0).ln() / (8.0 * pi2);
    mvar / avar
}

/// The modified Allan variance at `m` from the phase ((rad/s)²; None when 3m ≥ points).
fn modified_avar(phase: &[f64], m: usize, tau0: f64) -> Option<f64> {
    let np = phase.len();
    if 3 * m >= np {
        return None;
    }
    let mut prefix = Vec::with_capacity(np + 1);
    prefix.push(0.0);
    for x in phase {
        prefix.push(prefix.last().unwrap() + x);
    }
    let block = |j: usize| prefix[j + m] - prefix[j];
    let terms = np - 3 * m + 1;
    let s: f64 = (0..terms)
        .map(|j| (block(j + 2 * m) - 2.0 * block(j + m) + block(j)).powi(2))
        .sum();
    let tau = m as f64 * tau0;
    Some(s / (2.0 * (m * m) as f64 * tau * tau * terms as f64))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The phase of white rate noise is a random walk: r₁ ≈ 1 on the
    /// phase, ≈ 0 on its first difference, so d = 1 and α = 0; the phase
    /// itself white (white phase noise) gives d = 0, α = 2.
    #[test]
    fn lag1_acf_identifies_white_rate_and_white_phase() {
        let mut s = 7u64;
        let mut u = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let white: Vec<f64> = (0..4000).map(|_| u()).collect();
        let mut walk = vec![0.0];
        for w in &white {
            walk.push(walk.last().unwrap() + w);
        }
        assert_eq!(lag1_acf_alpha(walk), Some(0));
        assert_eq!(lag1_acf_alpha(white), Some(2));
        assert_eq!(lag1_acf_alpha(vec![1.0; 50]), None);
    }

    #[test]
    fn quadratic_is_removed_exactly() {
        let mut x: Vec<f64> = (0..1000)
            .map(|k| 3.0 - 0.2 * k as f64 + 1e-4 * (k * k) as f64)
            .collect();
        remove_quadratic(&mut x);
        assert!(x.iter().all(|v| v.abs() < 1e-9), "{:?}", &x[..3]);
    }

    /// B1's expected values at n = 14 (Howe et al.): white rate 1, flicker
    /// rate n ln n/(2(n−1) ln 2) = 2.0501, random walk n/2 = 7.
    #[test]
    fn b1_expected_values() {
        assert_eq!(b1_expected(14, -1), 1.0);
        assert!((b1_expected(14, 0) - 2.050_114).abs() < 1e-5);
        assert_eq!(b1_expected(14, 1), 7.0);
    }
}
