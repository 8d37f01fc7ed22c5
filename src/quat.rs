//! The two quaternion primitives of the integrator, exact to double
//! precision and identical on every platform (pure-Rust `libm`, plus short
//! Taylor series where they are exact to the last bit or so).
//!
//! Quaternions are `[w, x, y, z]`, Hamilton convention.
//!
//! ```
//! use gyrodrift::quat::{exp_half, error_angle};
//! // A rotation of 0.1 rad about z: half-angle vector (0, 0, 0.05).
//! let q = exp_half([0.0, 0.0, 0.05]);
//! assert!((error_angle(q) - 0.1).abs() < 1e-16);
//! ```

/// Below this half angle φ (rad) the series for cos φ and sin φ / φ are used.
pub const SERIES_HALF_ANGLE: f64 = 0.25;
/// Below this argument the series for atan is used.
pub const SERIES_TAN: f64 = 0.125;

/// exp of the pure quaternion (0, h): a unit quaternion rotating by 2|h|
/// about h/|h|. For a body rate ω held over Δt, h = ω·Δt/2.
#[inline(always)]
pub fn exp_half(h: [f64; 3]) -> [f64; 4] {
    let p2 = h[0] * h[0] + h[1] * h[1] + h[2] * h[2];
    let (c, s) = cos_sinc(p2);
    [c, s * h[0], s * h[1], s * h[2]]
}

/// (cos φ, sin φ / φ) from φ². Taylor series up to φ¹² (cos) and φ¹⁰ (sinc)
/// for φ < 0.25: the first omitted terms are < 5e-20 and < 1e-17.
#[inline(always)]
pub fn cos_sinc(p2: f64) -> (f64, f64) {
    if p2 < SERIES_HALF_ANGLE * SERIES_HALF_ANGLE {
        cos_sinc_series(p2)
    } else {
        let p = libm::sqrt(p2);
        (libm::cos(p), libm::sin(p) / p)
    }
}

/// The series of [`cos_sinc`] alone (exact to double precision for φ < 0.25).
#[inline(always)]
pub fn cos_sinc_series(p2: f64) -> (f64, f64) {
    {
        let c = 1.0
            - p2 * (1.0 / 2.0
                - p2 * (1.0 / 24.0
                    - p2 * (1.0 / 720.0
                        - p2 * (1.0 / 40320.0
                            - p2 * (1.0 / 3628800.0 - p2 * (1.0 / 479001600.0))))));
        let s = 1.0
            - p2 * (1.0 / 6.0
                - p2 * (1.0 / 120.0
                    - p2 * (1.0 / 5040.0 - p2 * (1.0 / 362880.0 - p2 * (1.0 / 39916800.0)))));
        (c, s)
    }
}

/// Rotation angle of a quaternion (any norm), θ = 2·atan2(|vec|, |w|) ∈ [0, π], rad.
/// Accurate for tiny angles, where acos(w) would lose every digit.
#[inline(always)]
pub fn error_angle(q: [f64; 4]) -> f64 {
    let s2 = q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    angle_from_parts(s2, q[0].abs())
}

/// θ from |vec|² and |w| (w ≥ 0). Uses the half-angle form
/// tan(θ/4) = |vec| / (|q| + |w|), exact for any norm |q|, and the atan
/// series below t = 1/8 (θ < 0.5 rad); `libm::atan2` beyond.
#[inline(always)]
pub fn angle_from_parts(s2: f64, w: f64) -> f64 {
    let s = s2.sqrt();
    let t = s / ((s2 + w * w).sqrt() + w);
    if t < SERIES_TAN {
        4.0 * atan_series(t)
    } else {
        2.0 * libm::atan2(s, w)
    }
}

/// atan2(s, w) for s, w ≥ 0 (series for s/w < 1/8).
#[inline(always)]
pub fn atan2_pos(s: f64, w: f64) -> f64 {
    if s < SERIES_TAN * w {
        atan_series(s / w)
    } else {
        libm::atan2(s, w)
    }
}

/// atan t by its Taylor series up to t¹⁷, exact to double precision for
/// t < 1/8 (the first omitted term is below 2⁻⁵⁴ relative). Generic so the
/// kernel evaluates it on all its lanes at once (`T` = `V<L>`) with the
/// same operations as on one `f64`.
#[inline(always)]
pub fn atan_series<T>(t: T) -> T
where
    T: Copy + std::ops::Mul<Output = T> + std::ops::Mul<f64, Output = T>,
    f64: std::ops::Sub<T, Output = T>,
{
    let t2 = t * t;
    t * (1.0
        - t2 * (1.0 / 3.0
            - t2 * (1.0 / 5.0
                - t2 * (1.0 / 7.0
                    - t2 * (1.0 / 9.0
                        - t2 * (1.0 / 11.0
                            - t2 * (1.0 / 13.0 - t2 * (1.0 / 15.0 - t2 * (1.0 / 17.0)))))))))
}

/// Hamilton product a ⊗ b.
#[inline(always)]
pub fn mul(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
}

/// Conjugate (the inverse of a unit quaternion).
#[inline(always)]
pub fn conj(q: [f64; 4]) -> [f64; 4] {
    [q[0], -q[1], -q[2], -q[3]]
}

/// q / |q|.
#[inline(always)]
pub fn normalize(q: [f64; 4]) -> [f64; 4] {
    let n = libm::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    [q[0] / n, q[1] / n, q[2] / n, q[3] / n]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_match_libm_at_the_threshold() {
        for &p in &[1e-9, 1e-4, 0.01, 0.1, 0.2, 0.2499, 0.25, 0.3] {
            let (c, s) = cos_sinc(p * p);
            assert!((c - libm::cos(p)).abs() <= 2e-16, "cos at {p}");
            assert!((s - libm::sin(p) / p).abs() <= 2e-16, "sinc at {p}");
        }
        for &t in &[1e-12, 1e-5, 0.01, 0.05, 0.1, 0.1249, 0.1251, 0.5] {
            let a = atan2_pos(t, 1.0);
            assert!(
                ((a - libm::atan(t)) / libm::atan(t)).abs() <= 3e-16,
                "atan at {t}"
            );
        }
        // The half-angle form agrees with atan2 across the threshold and for
        // any norm, up to just below π.
        let below_pi = std::f64::consts::PI - 2.65e-6;
        for &th in &[1e-9, 0.01, 0.3, 0.4999, 0.5001, 1.0, 3.0, below_pi] {
            for &norm in &[1.0, 1.0 + 1e-12, 0.5] {
                let (s, w) = (norm * libm::sin(th / 2.0), norm * libm::cos(th / 2.0));
                let a = angle_from_parts(s * s, w);
                assert!(((a - th) / th).abs() <= 1e-15, "θ={th} |q|={norm}: {a}");
            }
        }
    }

    #[test]
    fn angle_of_tiny_rotation_is_resolved() {
        let q = exp_half([0.5e-8, 0.0, 0.0]);
        let th = error_angle(q);
        assert!((th - 1e-8).abs() < 1e-22, "{th}");
    }

    #[test]
    fn product_composes_rotations_about_one_axis() {
        let a = exp_half([0.0, 0.0, 0.1]);
        let b = exp_half([0.0, 0.0, 0.2]);
        let c = mul(a, b);
        assert!((error_angle(c) - 0.6).abs() < 1e-15);
        let i = mul(conj(a), a);
        // conj(a)⊗a is the identity up to rounding (a few ulp).
        assert!(
            (i[0] - 1.0).abs() < 4e-16 && error_angle(i) < 1e-15,
            "{i:?}"
        );
    }
}
