//! The correlation between overlapping Allan variance estimates at two
//! averaging factors of the same recording, for one power-law noise: what
//! the fits need to combine the points of a τ range (adjacent octaves of
//! a rate random walk are correlated by ≈ 0.89, of white rate noise by
//! ≈ 0.53), the same way Greenhall's edf combines the terms of one τ.
//!
//! For Gaussian noise, Cov(Σ_a z_a², Σ_b w_b²) = 2 Σ_{a,b} Cov(z_a, w_b)²,
//! where z, w are the second differences of the phase at lags m and n. With
//! G the generalized autocovariance of the sampled phase x (Cov(Σ c_p x_p,
//! Σ d_q x_q) = Σ c_p d_q G(p − q) for filters that annihilate linear
//! trends), Cov(z_a, w_b) = R(a − b) = Σ_{p,q} c_p d_q G(a − b + p − q)
//! with taps c = (1, −2, 1) at (0, m, 2m) and d at (0, n, 2n):
//!
//! ```text
//! white rate noise (y iid):           G(k) = −|k|/2
//! random-walk rate (y a random walk): G(k) = (|k|³ − |k|)/12
//! flicker rate (continuous limit):    G(k) = k² ln|k|
//! Cov(σ̂²_m, σ̂²_n) ∝ Σ_k pairs(k)·R(k)²,  pairs(k) = #{(a, b): a − b = k}
//! ```
//!
//! R vanishes beyond |k| = 2(m + n) for white and random-walk rate noise;
//! flicker's R decays as k⁻², and its sum is cut at 16(m + n) (the rest is
//! below 10⁻⁴ of it). Long sums are taken at a stride (≤ 4096 terms of a
//! piecewise-polynomial R, a relative error near 10⁻⁶). The variances
//! these give reproduce Greenhall's edf at large m (white rate: 189.75 at
//! m = 1024 of 2¹⁷ + 1 points, both). Example:
//!
//! ```text
//! correlation(RandomWalk, 1024, 2048, 131_073) ≈ 0.887
//! ```

/// The power-law noise whose correlations are computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Noise {
    /// White rate noise (angle random walk).
    White,
    /// Flicker rate noise (bias instability).
    Flicker,
    /// Random-walk rate noise (rate random walk).
    RandomWalk,
}

impl Noise {
    /// Its power-law exponent α of the rate (the edf's noise type).
    pub fn alpha(self) -> i32 {
        match self {
            Noise::White => 0,
            Noise::Flicker => -1,
            Noise::RandomWalk => -2,
        }
    }
}

/// Most lags summed term by term; longer sums are strided.
const MAX_TERMS: i64 = 4096;

/// Correlation of the overlapping AVAR estimates at averaging factors `m`
/// and `n` of `np` phase points under `noise` (1 when m = n).
pub fn correlation(noise: Noise, m: usize, n: usize, np: usize) -> f64 {
    if m == n {
        return 1.0;
    }
    let c = covariance(noise, m, n, np);
    let v = (covariance(noise, m, m, np) * covariance(noise, n, n, np)).sqrt();
    (c / v).clamp(-1.0, 1.0)
}

/// Σ_k pairs(k)·R(k)² / (M_m·M_n): the covariance up to a factor common to
/// every pair of one noise and recording.
fn covariance(noise: Noise, m: usize, n: usize, np: usize) -> f64 {
    let (mm, mn) = ((np - 2 * m) as i64, (np - 2 * n) as i64);
    let reach = 2 * (m + n) as i64 + 1;
    let reach = if noise == Noise::Flicker {
        8 * reach
    } else {
        reach
    };
    let (lo, hi) = ((-reach).max(1 - mm), reach.min(mn - 1));
    let stride = ((hi - lo + 1) / MAX_TERMS).max(1);
    let mut sum = 0.0;
    let mut k = lo;
    while k <= hi {
        let pairs = (mm.min(mn + k) - k.max(0)).max(0) as f64;
        sum += pairs * r(noise, k, m as i64, n as i64).powi(2);
        k += stride;
    }
    sum * stride as f64 / (mm as f64 * mn as f64)
}

/// R(k) = Cov(z_{a}, w_{a−k}): the taps (1, −2, 1) at (0, m, 2m) and (0, n, 2n) applied to G.
fn r(noise: Noise, k: i64, m: i64, n: i64) -> f64 {
    const TAPS: [f64; 3] = [1.0, -2.0, 1.0];
    let mut s = 0.0;
    for (p, cp) in TAPS.iter().enumerate() {
        for (q, dq) in TAPS.iter().enumerate() {
            s += cp * dq * g(noise, (k + p as i64 * m - q as i64 * n) as f64);
        }
    }
    s
}

/// The generalized autocovariance G(k) of the sampled phase.
fn g(noise: Noise, k: f64) -> f64 {
    let a = k.abs();
    match noise {
        Noise::White => -a / 2.0,
        Noise::RandomWalk => (a * a * a - a) / 12.0,
        Noise::Flicker if a == 0.0 => 0.0,
        Noise::Flicker => a * a * a.ln(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The variance of the AVAR estimate from G gives Greenhall's edf at
    /// large m: 2·E[σ̂²]²/Var(σ̂²) with E[σ̂²] ∝ R(0) (edf_greenhall: white
    /// rate 189.75, random walk 117.09, flicker 148.41 at m = 1024 of
    /// 2¹⁷ + 1 phase points).
    #[test]
    fn variances_reproduce_greenhalls_edf() {
        let np = (1 << 17) + 1;
        for (noise, alpha) in [
            (Noise::White, 0),
            (Noise::RandomWalk, -2),
            (Noise::Flicker, -1),
        ] {
            let m = 1024;
            let mean = r(noise, 0, m as i64, m as i64);
            let edf = 2.0 * mean * mean / (2.0 * covariance(noise, m, m, np));
            let want = crate::allan::edf_greenhall(alpha, m, np);
            assert!(
                (edf / want - 1.0).abs() < 0.006,
                "{noise:?}: {edf} vs {want}"
            );
        }
    }

    /// Adjacent octaves: ρ ≈ 0.53 (white rate), 0.89 (random walk), 0.69
    /// (flicker), independent of m while m ≪ N (Monte Carlo over 300 series
    /// of 2¹⁷ samples gave 0.50, 0.87 for the logs of the estimates).
    #[test]
    fn adjacent_octaves_are_correlated() {
        let np = (1 << 17) + 1;
        for (noise, want) in [
            (Noise::White, 0.530),
            (Noise::RandomWalk, 0.887),
            (Noise::Flicker, 0.689),
        ] {
            for m in [16, 256] {
                let c = correlation(noise, m, 2 * m, np);
                assert!((c - want).abs() < 0.003, "{noise:?} m = {m}: {c}");
            }
        }
    }
}
