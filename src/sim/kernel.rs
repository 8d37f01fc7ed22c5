//! The run-step loop: integrates one noisy signal per run against the
//! shared ideal increments and measures the error angle at every step.
//!
//! Data flow per group of [`LANES`] runs, computed side by side in
//! structure-of-arrays form so the compiler turns each operation into SIMD
//! over runs and the CPU overlaps their serial quaternion chains:
//!
//! ```text
//! for each block of BLOCK samples:
//!     RunNoise::fill → additive noise a_k (rad/s), per run       (no allocation)
//!     for each sample k, all runs at once:
//!         h  = (1+s)⊙ω_kΔt/2 + (b_rb + a_k)·Δt/2                 half-angle vector
//!         δq ← conj(Δq_ideal,k) ⊗ δq ⊗ exp(h)                     error propagation
//!         θ  = 2·atan2(|vec δq|, |w δq|)  → Σθ², max θ, curve point
//!     renormalise δq
//! ```
//!
//! With misalignment, saturation or quantisation in the model the same loop
//! runs as the `MEASURED = true` variant: once per block,
//! [`MeasurementStage::half_angles`](crate::noise::MeasurementStage::half_angles)
//! turns the additive noise into the full measured half-angle vector
//! ω̃_kΔt/2, and `h` is read from it. The `MEASURED = false` fast path is
//! unchanged.
//!
//! The fast path uses short series (exact to double precision, see
//! [`super::quat`]) for every lane; a lane outside their range is redone
//! with `libm`. A run's result depends only on the prepared signal, the
//! noise model, the seed and the run index — never on its lane, its group
//! or the instruction set chosen at run time — because every lane performs
//! the same IEEE operations in the same order (Rust never fuses a·b + c).

use super::prepared::{Prepared, RunMetrics};
use super::quat::{atan2_pos, atan_series, cos_sinc, cos_sinc_series, SERIES_HALF_ANGLE, SERIES_TAN};
use crate::noise::RunNoise;

/// Runs integrated side by side.
pub const LANES: usize = 4;
/// Samples of noise drawn ahead per run (4 lanes × 128 × 24 B = 12 KiB, in L1).
pub const BLOCK: usize = 128;

type Lanes = [f64; LANES];

/// Integrates runs `runs` (at most [`LANES`]); appends one [`RunMetrics`]
/// per run and, per run, `prepared.curve_steps().len()` curve values (rad).
pub(crate) fn run_group(p: &Prepared, runs: &[u64], metrics: &mut Vec<RunMetrics>, curves: &mut Vec<f64>) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2, checked just above.
            return unsafe { run_group_avx2(p, runs, metrics, curves) };
        }
    }
    if p.measurement().is_some() {
        return run_group_generic::<true>(p, runs, metrics, curves);
    }
    run_group_generic::<false>(p, runs, metrics, curves)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn run_group_avx2(p: &Prepared, runs: &[u64], metrics: &mut Vec<RunMetrics>, curves: &mut Vec<f64>) {
    if p.measurement().is_some() {
        return run_group_generic::<true>(p, runs, metrics, curves);
    }
    run_group_generic::<false>(p, runs, metrics, curves)
}

#[inline(always)]
fn lanes(f: impl FnMut(usize) -> f64) -> Lanes {
    std::array::from_fn(f)
}

#[inline(always)]
fn run_group_generic<const MEASURED: bool>(p: &Prepared, runs: &[u64], metrics: &mut Vec<RunMetrics>, curves: &mut Vec<f64>) {
    debug_assert!(!runs.is_empty() && runs.len() <= LANES);
    // Unused lanes repeat the last run; their results are dropped.
    let mut noise: [RunNoise; LANES] =
        std::array::from_fn(|l| RunNoise::new(p.noise(), p.dt(), p.seed(), runs[l.min(runs.len() - 1)]));
    let hdt = 0.5 * p.dt();
    let bias: [Lanes; 3] = std::array::from_fn(|c| lanes(|l| noise[l].constant_bias()[c]));
    let varies = noise[0].varies();
    let gain = p.gain();
    let h_ideal = p.half_angles();
    let inv_ideal = p.inverse_increments();
    let curve_steps = p.curve_steps();
    let n = h_ideal.len();
    let m = curve_steps.len();
    let curve_base = curves.len();
    curves.resize(curve_base + runs.len() * m, 0.0);
    let mut next_point = 0usize;

    let mut buf = [[[0.0f64; 3]; BLOCK]; LANES];
    let (mut qw, mut qx, mut qy, mut qz): (Lanes, Lanes, Lanes, Lanes) = ([1.0; LANES], [0.0; LANES], [0.0; LANES], [0.0; LANES]);
    let mut sum_sq: Lanes = [0.0; LANES];
    let mut max: Lanes = [0.0; LANES];
    let mut theta: Lanes = [0.0; LANES];

    let mut start = 0usize;
    while start < n {
        let len = BLOCK.min(n - start);
        if MEASURED {
            let (stage, omega) = p.measurement().expect("MEASURED runs have a measurement stage");
            for (l, b) in buf.iter_mut().enumerate() {
                noise[l].fill(&mut b[..len]);
                let rb = [bias[0][l], bias[1][l], bias[2][l]];
                stage.half_angles(&omega[start..start + len], rb, hdt, &mut b[..len]);
            }
        } else if varies {
            for (l, b) in buf.iter_mut().enumerate() {
                noise[l].fill(&mut b[..len]);
            }
        }
        for i in 0..len {
            let k = start + i;
            let hi = h_ideal[k];
            let [cw, cx, cy, cz] = inv_ideal[k];
            // Noisy half-angle vector and its exponential.
            let (hx, hy, hz) = if MEASURED {
                (lanes(|l| buf[l][i][0]), lanes(|l| buf[l][i][1]), lanes(|l| buf[l][i][2]))
            } else {
                (
                    lanes(|l| gain[0] * hi[0] + (bias[0][l] + buf[l][i][0]) * hdt),
                    lanes(|l| gain[1] * hi[1] + (bias[1][l] + buf[l][i][1]) * hdt),
                    lanes(|l| gain[2] * hi[2] + (bias[2][l] + buf[l][i][2]) * hdt),
                )
            };
            let p2 = lanes(|l| hx[l] * hx[l] + hy[l] * hy[l] + hz[l] * hz[l]);
            let mut c = lanes(|l| cos_sinc_series(p2[l]).0);
            let mut s = lanes(|l| cos_sinc_series(p2[l]).1);
            if p2.iter().any(|v| *v >= SERIES_HALF_ANGLE * SERIES_HALF_ANGLE) {
                for l in 0..LANES {
                    (c[l], s[l]) = cos_sinc(p2[l]);
                }
            }
            let (nw, nx, ny, nz) = (c, lanes(|l| s[l] * hx[l]), lanes(|l| s[l] * hy[l]), lanes(|l| s[l] * hz[l]));
            // t = δq ⊗ Δq_noisy
            let tw = lanes(|l| qw[l] * nw[l] - qx[l] * nx[l] - qy[l] * ny[l] - qz[l] * nz[l]);
            let tx = lanes(|l| qw[l] * nx[l] + qx[l] * nw[l] + qy[l] * nz[l] - qz[l] * ny[l]);
            let ty = lanes(|l| qw[l] * ny[l] - qx[l] * nz[l] + qy[l] * nw[l] + qz[l] * nx[l]);
            let tz = lanes(|l| qw[l] * nz[l] + qx[l] * ny[l] - qy[l] * nx[l] + qz[l] * nw[l]);
            // δq = conj(Δq_ideal) ⊗ t
            qw = lanes(|l| cw * tw[l] - cx * tx[l] - cy * ty[l] - cz * tz[l]);
            qx = lanes(|l| cw * tx[l] + cx * tw[l] + cy * tz[l] - cz * ty[l]);
            qy = lanes(|l| cw * ty[l] - cx * tz[l] + cy * tw[l] + cz * tx[l]);
            qz = lanes(|l| cw * tz[l] + cx * ty[l] - cy * tx[l] + cz * tw[l]);
            // θ = 2·atan2(|vec|, |w|)
            let sv = lanes(|l| (qx[l] * qx[l] + qy[l] * qy[l] + qz[l] * qz[l]).sqrt());
            let aw = lanes(|l| qw[l].abs());
            theta = lanes(|l| 2.0 * atan_series(sv[l] / aw[l]));
            if (0..LANES).any(|l| sv[l] >= SERIES_TAN * aw[l]) {
                for l in 0..LANES {
                    theta[l] = 2.0 * atan2_pos(sv[l], aw[l]);
                }
            }
            sum_sq = lanes(|l| sum_sq[l] + theta[l] * theta[l]);
            max = lanes(|l| if theta[l] > max[l] { theta[l] } else { max[l] });
            if next_point < m && curve_steps[next_point] == k + 1 {
                for (l, t) in theta.iter().enumerate().take(runs.len()) {
                    curves[curve_base + l * m + next_point] = *t;
                }
                next_point += 1;
            }
        }
        let norm = lanes(|l| (qw[l] * qw[l] + qx[l] * qx[l] + qy[l] * qy[l] + qz[l] * qz[l]).sqrt());
        qw = lanes(|l| qw[l] / norm[l]);
        qx = lanes(|l| qx[l] / norm[l]);
        qy = lanes(|l| qy[l] / norm[l]);
        qz = lanes(|l| qz[l] / norm[l]);
        start += len;
    }
    for l in 0..runs.len() {
        metrics.push(RunMetrics { rms: (sum_sq[l] / n as f64).sqrt(), last: theta[l], max: max[l] });
    }
}
