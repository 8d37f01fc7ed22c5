//! Tilt and heading: the error rotation split about the world's vertical
//! (DESIGN.md §5, "Tilt and heading").
//!
//! Given v₀, the world's vertical (up) in the sensor frame at t = 0, the
//! true vertical at step k is v_k = Q_kᵀ v₀ (Q_k the ideal orientation from
//! 0 to k). `VerticalTrack` makes v_k block by block from the ideal
//! increments (v_k = R(conj Δq_ideal,k) v_{k−1}, renormalised once a block),
//! shared by every run of a wave; every wave walks the same blocks from v₀,
//! so v_k has the same bits in every wave. With δq_k = (w, u) the kernel's
//! body-frame error, per lane (`SplitState`):
//!
//! ```text
//! tilt_k    = 2·atan2(|u × v_k|, √(w² + (u·v_k)²))   angle(v_k, δR_kᵀ v_k): the swing
//! heading_k = 2·atan2(|u · v_k|, |w|)                the twist of δq about the vertical
//! ```
//!
//! (u·v_k is also the world-frame error's vector part along the world's
//! vertical, so heading is the twist of the world-frame error.) Both are at
//! most θ_k. They run only in the kernel's `SPLIT = true` variant, chosen
//! when the scenario gives a vertical ([`crate::sim::Prepared::with_vertical`]);
//! the plain path is unchanged. The angles use the kernel's atan series per
//! lane (`libm`'s atan beyond it, chosen per lane, [`super::atan`]), so
//! every instruction set gives the same bits.
//!
//! ```
//! use gyrodrift::{noise::{NoiseModel, ResidualBias}, signal::Signal, sim::Prepared};
//! // A residual bias about the vertical at rest: all heading, no tilt.
//! let signal = Signal::constant([0.0; 3].into(), 10.0, 100.0).unwrap();
//! let noise = NoiseModel { residual_bias: Some(ResidualBias::Fixed([0.0, 0.0, 0.01].into())), ..Default::default() };
//! let p = Prepared::new(&signal, &noise, 1, 10).unwrap().with_vertical([0.0, 0.0, 1.0]).unwrap();
//! let s = p.summarize(&p.simulate(0..1, &mut |_| {}));
//! let (tilt, heading) = (s.tilt.unwrap(), s.heading.unwrap());
//! assert!(tilt.max_deg.max < 1e-9);
//! assert!((heading.final_deg.mean - s.final_deg.mean).abs() < 1e-9);
//! ```

use super::atan;
use super::ideal::IdealBlock;
use super::kernel::BLOCK;
use super::lanes::V;
use super::runs::RunMetrics;
use crate::error::{Error, Result};
use crate::quat::{angle_from_parts, atan_series, SERIES_TAN};
use serde::{Deserialize, Serialize};

/// The tilt and heading results of consecutive runs, in run order (as the
/// θ results of [`super::RunSet`] beside them).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct SplitRuns {
    /// Per-run metrics of tilt, rad.
    pub tilt: Vec<RunMetrics>,
    /// Per-run metrics of heading, rad.
    pub heading: Vec<RunMetrics>,
    /// Tilt at the curve points, rad: run-major, as `RunSet::curves`.
    pub tilt_curves: Vec<f64>,
    /// Heading at the curve points, rad: run-major.
    pub heading_curves: Vec<f64>,
}

impl SplitRuns {
    /// Appends `other` (the runs that follow).
    pub fn extend(&mut self, other: &SplitRuns) {
        self.tilt.extend_from_slice(&other.tilt);
        self.heading.extend_from_slice(&other.heading);
        self.tilt_curves.extend_from_slice(&other.tilt_curves);
        self.heading_curves.extend_from_slice(&other.heading_curves);
    }
}

/// `v` as a unit vector; an error (field `vertical`) when it is not finite
/// or has no length.
pub fn unit_vertical(v: [f64; 3]) -> Result<[f64; 3]> {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if !(n.is_finite() && n > 0.0) {
        return Err(Error::param(
            "vertical",
            format!("{},{},{}", v[0], v[1], v[2]),
            "must be a finite vector of non-zero length (the world's up in the sensor frame)",
        ));
    }
    Ok([v[0] / n, v[1] / n, v[2] / n])
}

/// Reads the world's vertical from text: a vector `X,Y,Z` (any length, e.g.
/// an accelerometer reading at rest, `0,0,9.81`) or an axis `x`, `y`, `z`,
/// `-x`, `-y`, `-z` (`+x` … too, any case). The vector is returned as read
/// (not normalised); an error has field `vertical`. The CLI's `--vertical`
/// and the page read it here.
///
/// # Example
///
/// ```
/// use gyrodrift::sim::split::parse_vertical;
/// assert_eq!(parse_vertical("-Y").unwrap(), [0.0, -1.0, 0.0]);
/// assert_eq!(parse_vertical("0.1, 0, 9.8").unwrap(), [0.1, 0.0, 9.8]);
/// assert_eq!(parse_vertical("0,0,0").unwrap_err().field.as_deref(), Some("vertical"));
/// ```
pub fn parse_vertical(text: &str) -> Result<[f64; 3]> {
    let t = text.trim().to_ascii_lowercase();
    let (sign, axis) = match t.strip_prefix('-') {
        Some(a) => (-1.0, a),
        None => (1.0, t.strip_prefix('+').unwrap_or(&t)),
    };
    let fail = |why: String| {
        Error::param(
            "vertical",
            text.trim(),
            format!("{why}; give the world's up in the sensor frame as X,Y,Z or an axis (x, y, z, -x, -y, -z)"),
        )
    };
    let v = match axis.trim() {
        "x" => [sign, 0.0, 0.0],
        "y" => [0.0, sign, 0.0],
        "z" => [0.0, 0.0, sign],
        _ => {
            let items: Vec<&str> = text.split(',').map(str::trim).collect();
            if items.len() != 3 {
                return Err(fail(format!(
                    "expected three numbers X,Y,Z, got {}",
                    items.len()
                )));
            }
            let mut v = [0.0; 3];
            for (i, (out, item)) in v.iter_mut().zip(&items).enumerate() {
                *out = item
                    .parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| {
                        fail(format!("item {} `{item}` is not a finite number", i + 1))
                    })?;
            }
            v
        }
    };
    unit_vertical(v)?;
    Ok(v)
}

/// v ← R(q) v for a unit quaternion q = (w, x, y, z).
#[inline(always)]
fn rotate(q: [f64; 4], v: [f64; 3]) -> [f64; 3] {
    let [w, x, y, z] = q;
    // t = 2 u × v; v' = v + w t + u × t
    let t = [
        2.0 * (y * v[2] - z * v[1]),
        2.0 * (z * v[0] - x * v[2]),
        2.0 * (x * v[1] - y * v[0]),
    ];
    [
        v[0] + w * t[0] + (y * t[2] - z * t[1]),
        v[1] + w * t[1] + (z * t[0] - x * t[2]),
        v[2] + w * t[2] + (x * t[1] - y * t[0]),
    ]
}

/// The true vertical v_k in the sensor frame after each step of a block.
pub(crate) struct VerticalTrack {
    v: [f64; 3],               // v after the last step made, unit
    pub at: [[f64; 3]; BLOCK], // v_k after step i of the block
}

impl VerticalTrack {
    /// Starts at v₀ (unit).
    pub fn new(v0: [f64; 3]) -> Self {
        VerticalTrack {
            v: v0,
            at: [[0.0; 3]; BLOCK],
        }
    }

    /// Advances through `block` (the blocks in order from sample 0).
    pub fn fill(&mut self, block: &IdealBlock) {
        let mut v = self.v;
        for i in 0..block.len() {
            v = rotate(block.inverse_increments[i], v);
            self.at[i] = v;
        }
        let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        self.v = [v[0] / n, v[1] / n, v[2] / n];
    }
}

/// Tilt and heading of every lane and their running metrics.
#[derive(Clone, Copy)]
pub(crate) struct SplitState<const L: usize> {
    pub tilt: V<L>,    // rad
    pub heading: V<L>, // rad
    tilt_sq: V<L>,     // Σ tilt², rad²
    heading_sq: V<L>,  // Σ heading², rad²
    tilt_max: V<L>,    // rad
    heading_max: V<L>, // rad
}

impl<const L: usize> SplitState<L> {
    #[inline(always)]
    pub fn new() -> Self {
        let zero = V::splat(0.0);
        SplitState {
            tilt: zero,
            heading: zero,
            tilt_sq: zero,
            heading_sq: zero,
            tilt_max: zero,
            heading_max: zero,
        }
    }

    /// Tilt and heading of the error quaternions `q` about the vertical `v`.
    #[inline(always)]
    pub fn step(&mut self, q: &[V<L>; 4], v: [f64; 3]) {
        let [w, x, y, z] = *q;
        let along = x * v[0] + y * v[1] + z * v[2];
        let cx = y * v[2] - z * v[1];
        let cy = z * v[0] - x * v[2];
        let cz = x * v[1] - y * v[0];
        let aw = w.abs();
        let along2 = along * along;
        self.tilt = half_atan2(cx * cx + cy * cy + cz * cz, (aw * aw + along2).sqrt());
        self.heading = half_atan2(along2, aw);
        self.tilt_sq = self.tilt_sq + self.tilt * self.tilt;
        self.heading_sq = self.heading_sq + self.heading * self.heading;
        self.tilt_max = self.tilt_max.max(self.tilt);
        self.heading_max = self.heading_max.max(self.heading);
    }

    /// Appends the metrics of every lane after `n` steps.
    pub fn finish(&self, n: usize, tilt: &mut Vec<RunMetrics>, heading: &mut Vec<RunMetrics>) {
        let m = |sq: V<L>, last: V<L>, max: V<L>, l: usize| RunMetrics {
            rms: (sq.0[l] / n as f64).sqrt(),
            last: last.0[l],
            max: max.0[l],
        };
        tilt.extend((0..L).map(|l| m(self.tilt_sq, self.tilt, self.tilt_max, l)));
        heading.extend((0..L).map(|l| m(self.heading_sq, self.heading, self.heading_max, l)));
    }
}

/// 2·atan2(√y2, x) for x ≥ 0, per lane: 4·atan(t), t = √y2 / (√(y2 + x²) + x),
/// by the atan series below t = 1/8 and [`angle_from_parts`] beyond (per
/// lane): there 2·atan2(√y2, x), for all lanes at once by [`atan::atan2`]
/// (`libm`'s bits), with `angle_from_parts` itself in the lanes it does
/// not cover.
#[inline(always)]
fn half_atan2<const L: usize>(y2: V<L>, x: V<L>) -> V<L> {
    let s = y2.sqrt();
    let t = s / ((y2 + x * x).sqrt() + x);
    let mut a = V::splat(0.0);
    for l in 0..L {
        a.0[l] = 4.0 * atan_series(t.0[l]);
    }
    if t.any_ge(SERIES_TAN) {
        let (b, exact) = atan::atan2(s, x);
        let wide = 2.0 * b;
        let mut slow = false;
        for l in 0..L {
            let beyond = t.0[l] >= SERIES_TAN;
            a.0[l] = if beyond { wide.0[l] } else { a.0[l] };
            slow |= beyond & !exact[l];
        }
        if slow {
            for l in 0..L {
                if t.0[l] >= SERIES_TAN && !exact[l] {
                    a.0[l] = angle_from_parts(y2.0[l], x.0[l]);
                }
            }
        }
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_atan2_is_twice_atan2() {
        for (y, x) in [(0.0, 1.0), (1e-9, 1.0), (0.1, 0.99), (0.7, 0.7), (1.0, 0.0)] {
            let a = half_atan2::<1>(V([y * y]), V([x])).0[0];
            assert!((a - 2.0 * f64::atan2(y, x)).abs() < 1e-15, "{y} {x}: {a}");
        }
    }

    #[test]
    fn rotate_turns_a_vector_about_the_axis() {
        // a quarter turn about z takes x to y
        let h = std::f64::consts::FRAC_PI_4;
        let v = rotate([h.cos(), 0.0, 0.0, h.sin()], [1.0, 0.0, 0.0]);
        assert!((v[0]).abs() < 1e-15 && (v[1] - 1.0).abs() < 1e-15 && v[2].abs() < 1e-15);
    }
}
