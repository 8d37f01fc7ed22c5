//! Band-limited or filtered data seen in the shape of the Allan deviation
//! at its shortest τ: the first octave rises above the −½ slope of white
//! rate noise, and the curve bends down again within a few octaves (a
//! Gauss–Markov-like peak at τ of a few samples).
//!
//! A sum of power-law noises (white angle, white rate, flicker, random
//! walk) has σ²(τ) = Σ c_j τ^{p_j}, whose log is convex in log τ: its octave
//! slopes never decrease with τ. A filter (moving average, low-pass, an
//! anti-alias stage, a sensor's internal averaging) removes the variance
//! of the shortest τ only, so the curve there lies below the τ^−½ line it
//! follows later, and the slope first rises and then falls — which no sum
//! of power laws does. The rule, with ŝ_j the slope of octave j (from τ_j
//! to τ_{j+1}) of the Allan deviation, ŝ_j = ln(σ̂²_{j+1}/σ̂²_j)/(2 ln(τ_{j+1}/τ_j)):
//!
//! 1. ŝ_0 + ½ > max(z·sd(ŝ_0), [`BAND_MARGIN`]): the first octave rises
//!    above −½ beyond its interval and by more than the slope that puts
//!    the shortest-τ point 5 % below the line;
//! 2. for some octave j in 1..=[`LATER_OCTAVES`], ŝ_0 − ŝ_j >
//!    max(z·sd(ŝ_0 − ŝ_j), [`BAND_MARGIN`]): the curve bends down after it.
//!
//! z = [`BAND_Z`] (one-sided 5·10⁻⁴). The standard deviations come from the
//! covariance of the octave points under the fitted mixture of noises
//! (`covariance.rs`; the relative covariance of two σ̂² is that of their
//! logs to first order). A false alarm needs both tests to fail: on data
//! whose shortest τ is white rate noise (slope −½) test 1 alone fires with
//! probability ≤ 5·10⁻⁴ — and far less on long recordings, where the 5 %
//! margin is many standard deviations (200 000 samples: sd(ŝ_0) ≈ 0.003,
//! the margin 27 sd); on data whose shortest τ is flicker or random walk
//! (slope ≥ −½, test 1 may hold) test 2 fires with probability ≤ 4 × 5·10⁻⁴
//! (Bonferroni over the later octaves). A moving average of 4 samples over
//! white noise gives ŝ_0 ≈ +0.29, a first-order low-pass y_k = 0.7·y_{k−1} +
//! 0.3·x_k ≈ +0.1; both bend down by the third octave.

use super::covariance::{Covariances, Noise};

/// z of the rule's two one-sided tests (probability 5·10⁻⁴ each).
pub const BAND_Z: f64 = 3.29;
/// The smallest rise that counts: log₂(1/0.95) ≈ 0.074, a first octave whose
/// shortest-τ point lies 5 % below the −½ line through the next point.
pub const BAND_MARGIN: f64 = 0.074;
/// The octaves after the first searched for the bend.
pub const LATER_OCTAVES: usize = 4;

/// An Allan variance point as the rule reads it.
#[derive(Debug, Clone, Copy)]
pub(super) struct Point {
    pub tau: f64,  // s
    pub m: usize,  // samples
    pub avar: f64, // (rad/s)²
}

/// What the rule found on band-limited data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Rise {
    /// The first octave's slope of the Allan deviation.
    pub slope: f64,
    /// Its standard deviation under the fitted mixture.
    pub sd: f64,
    /// The τ (s) of the first octave.
    pub tau: [f64; 2],
    /// The first τ (s) from which an octave falls as τ^−½ again (slope ≤ −½ + margin), if any.
    pub white_from: Option<f64>,
}

/// The octave slopes ŝ_j and, per slope, its weights on ln σ̂² of points j, j + 1.
fn slopes(points: &[Point]) -> Vec<(f64, f64)> {
    points
        .windows(2)
        .map(|w| {
            let d = 2.0 * (w[1].tau / w[0].tau).ln();
            ((w[1].avar / w[0].avar).ln() / d, 1.0 / d)
        })
        .collect()
}

/// The rule of the module doc on `points` (the octave grid from the
/// shortest τ), the covariances from `mix` (the fitted noises and their
/// coefficients): Some when the data look band-limited.
pub(super) fn first_octave_rise(
    points: &[Point],
    mix: &[(Noise, f64)],
    cov: &mut Covariances,
) -> Option<Rise> {
    if points.len() < 3 || mix.is_empty() {
        return None;
    }
    let s = slopes(points);
    // Var(Σ w_i ln σ̂²_i) = Σ w_i w_k Cov_rel(i, k) over the points `idx`.
    let mut var = |terms: &[(usize, f64)]| -> f64 {
        let mut v = 0.0;
        for &(i, wi) in terms {
            for &(k, wk) in terms {
                v += wi * wk * cov.relative(mix, points[i].m, points[k].m);
            }
        }
        v.max(0.0)
    };
    let sd0 = var(&[(0, -s[0].1), (1, s[0].1)]).sqrt();
    if s[0].0 + 0.5 <= (BAND_Z * sd0).max(BAND_MARGIN) {
        return None;
    }
    let bends = (1..s.len().min(LATER_OCTAVES + 1)).any(|j| {
        let d = var(&[(0, -s[0].1), (1, s[0].1), (j, s[j].1), (j + 1, -s[j].1)]).sqrt();
        s[0].0 - s[j].0 > (BAND_Z * d).max(BAND_MARGIN)
    });
    bends.then(|| Rise {
        slope: s[0].0,
        sd: sd0,
        tau: [points[0].tau, points[1].tau],
        white_from: (1..s.len())
            .find(|&j| s[j].0 <= -0.5 + BAND_MARGIN)
            .map(|j| points[j].tau),
    })
}
