//! Equivalent degrees of freedom (edf) of the overlapping Allan variance:
//! Greenhall's algorithm (the one Stable32 uses) and NIST SP 1065's
//! "simple" formulae.
//!
//! Greenhall & Riley, "Uncertainty of stability variances based on finite
//! differences", PTTI 2003 (also C. A. Greenhall, "Spectral ambiguity of
//! Allan variance", and NIST SP 1065 §5.3): for a variance built from
//! d-th differences of phase with averaging factor m, filter factor F and
//! stride factor S (the overlapping ADEV: d = 2, F = m, S = m) of N phase
//! points under power-law noise α, 1/edf is a sum of squared
//! autocovariances of the filtered phase (eqs. 7–10, the "basic sum"),
//! computed exactly while the sum is short (J ≤ 100 terms) and from the
//! paper's Table 2/3 asymptotes beyond. The data flow:
//!
//! ```text
//! (α, m, N) ─► L = 1 + 2m, M = N − 2m terms, J = min(M, 3m), r = M/m
//!   J ≤ 100           ─► basic sum over j < J (m′ = m, or ∞ when 3m > 100)
//!   J > 100, r > 3    ─► (a₀ − a₁/r)/r                (Table 2; α = 1 also Table 3)
//!   J > 100, r ≤ 3    ─► basic sum of 100 terms at stride m′ = 100/r
//!   α = 2             ─► (a₀ − a₁/r)/M, a₀ = C(8,4)/C(4,2)², a₁ = 1 (exact sum when r ≤ 2)
//! ```
//!
//! ```
//! use gyrodrift::allan::{edf_greenhall, edf_simple};
//! // White rate noise, m = 8192 of 241 218 phase points: r = 27.4, Table 2.
//! // (Stable32's interval there, from this edf, is matched to 7·10⁻⁵:
//! // tests/allan_stable32.rs.)
//! let g = edf_greenhall(0, 8192, 241_218);
//! assert!((g - 41.93).abs() < 0.01, "{g}");
//! // NIST SP 1065 Table 5 agrees to a few percent there.
//! assert!((edf_simple(241_218, 8192, 0) / g - 1.0).abs() < 0.05);
//! ```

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

/// Differences of the Allan variance (second differences of phase).
const D: f64 = 2.0;
/// Longest basic sum computed term by term.
const J_MAX: f64 = 100.0;

/// edf of the overlapping ADEV by Greenhall's algorithm: noise exponent
/// `alpha` (2 white phase … −2 random-walk rate; clamped to that range),
/// averaging factor `m` ≥ 1, `n` phase points (n ≥ 2m + 2).
pub fn edf_greenhall(alpha: i32, m: usize, n: usize) -> f64 {
    let alpha = alpha.clamp(-2, 2);
    let (mf, nf) = (m as f64, n as f64);
    let big_m = nf - 2.0 * mf; // second differences (L = 1 + 2m, M = 1 + ⌊S(N − L)/m⌋)
    let j = big_m.min((D + 1.0) * mf);
    let r = big_m / mf;
    let inv = match alpha {
        2 => white_phase(big_m, j, r, mf),
        1 => flicker_phase(big_m, j, r, mf),
        _ => rate_noise(alpha, big_m, j, r, mf),
    };
    1.0 / inv
}

/// 1/edf for α ≤ 0 (the paper's case 2: unmodified variance, F = m).
fn rate_noise(alpha: i32, big_m: f64, j: f64, r: f64, m: f64) -> f64 {
    if j <= J_MAX {
        let f = if m * (D + 1.0) <= J_MAX {
            m
        } else {
            f64::INFINITY
        };
        basic_sum(j, big_m, m, f, alpha) / (sz(0.0, f, alpha).powi(2) * big_m)
    } else if r > D + 1.0 {
        let (a0, a1) = table2(alpha);
        (a0 - a1 / r) / r
    } else {
        let s = J_MAX / r;
        let inf = f64::INFINITY;
        basic_sum(J_MAX, J_MAX, s, inf, alpha) / (sz(0.0, inf, alpha).powi(2) * J_MAX)
    }
}

/// 1/edf for α = 1 (case 3: flicker phase noise, F = m, Table 3's b₀ + b₁ ln m).
fn flicker_phase(big_m: f64, j: f64, r: f64, m: f64) -> f64 {
    let (b0, b1) = (15.23, 12.0); // Table 3, d = 2
    if j <= J_MAX {
        basic_sum(j, big_m, m, m, 1) / (sz(0.0, m, 1).powi(2) * big_m)
    } else if r > D + 1.0 {
        let (a0, a1) = table2(1);
        (a0 - a1 / r) / ((b0 + b1 * m.ln()).powi(2) * r)
    } else {
        let s = J_MAX / r;
        basic_sum(J_MAX, J_MAX, s, s, 1) / ((b0 + b1 * m.ln()).powi(2) * J_MAX)
    }
}

/// 1/edf for α = 2 (case 4: white phase noise, whose filtered phase is
/// uncorrelated beyond (d + 1)·S, so the basic sum is exact).
fn white_phase(big_m: f64, j: f64, r: f64, m: f64) -> f64 {
    if r.ceil() > D {
        let a0 = 70.0 / 36.0; // C(4d, 2d) / C(2d, d)²
        let a1 = D / 2.0;
        (a0 - a1 / r) / big_m
    } else {
        basic_sum(j, big_m, m, m, 2) / (sz(0.0, m, 2).powi(2) * big_m)
    }
}

/// Table 2 of the paper, d = 2: the asymptote (a₀, a₁) of 1/edf for noise exponent `alpha`.
fn table2(alpha: i32) -> (f64, f64) {
    match alpha {
        2 => (35.0 / 18.0, 1.0),
        1 => (790.0, 410.0),
        0 => (2.0 / 3.0, 1.0 / 3.0),
        -1 => (0.852, 0.375),
        _ => (1.079, 0.368),
    }
}

/// The basic sum (eq. 10): s_z(0)² + (1 − J/M)·s_z(J/S)² + 2 Σ_{j<J} (1 − j/M)·s_z(j/S)².
fn basic_sum(j_terms: f64, big_m: f64, s: f64, f: f64, alpha: i32) -> f64 {
    let first = sz(0.0, f, alpha).powi(2);
    let last = (1.0 - j_terms / big_m) * sz(j_terms / s, f, alpha).powi(2);
    let mut mid = 0.0;
    let mut j = 1.0;
    while j < j_terms {
        mid += 2.0 * (1.0 - j / big_m) * sz(j / s, f, alpha).powi(2);
        j += 1.0;
    }
    first + last + mid
}

/// s_z (eq. 9, d = 2): the autocovariance of the second difference at lag t (units of τ).
fn sz(t: f64, f: f64, alpha: i32) -> f64 {
    let x = |u: f64| sx(u, f, alpha);
    6.0 * x(t) - 4.0 * x(t - 1.0) - 4.0 * x(t + 1.0) + x(t - 2.0) + x(t + 2.0)
}

/// s_x (eq. 8): the phase's generalized autocovariance, averaged over 1/F.
fn sx(t: f64, f: f64, alpha: i32) -> f64 {
    if f.is_infinite() {
        return sw(t, alpha + 2);
    }
    let h = 1.0 / f;
    f * f * (2.0 * sw(t, alpha) - sw(t - h, alpha) - sw(t + h, alpha))
}

/// s_w (eq. 7): the generalized autocovariance of the power-law noise of exponent `alpha`.
fn sw(t: f64, alpha: i32) -> f64 {
    let a = t.abs();
    let log_term = |p: i32| if t == 0.0 { 0.0 } else { t.powi(p) * a.ln() };
    match alpha {
        2 => -a,
        1 => log_term(2),
        0 => a.powi(3),
        -1 => log_term(4),
        -2 => a.powi(5),
        -3 => log_term(6),
        _ => a.powi(7),
    }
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

    /// White phase noise's basic sum is exact: where both branches apply
    /// (r just above 2) the closed form (a₀ − a₁/r)/M equals the sum.
    #[test]
    fn white_phase_closed_form_equals_its_basic_sum() {
        let (m, n) = (40.0, 40.0 * 2.5 + 2.0 * 40.0); // r = M/m = 2.5
        let big_m: f64 = n - 2.0 * m;
        let j = big_m.min(3.0 * m);
        let sum = basic_sum(j, big_m, m, m, 2) / (sz(0.0, m, 2).powi(2) * big_m);
        let closed = white_phase(big_m, j, big_m / m, m);
        assert!((sum / closed - 1.0).abs() < 1e-9, "{sum} vs {closed}");
    }
}
