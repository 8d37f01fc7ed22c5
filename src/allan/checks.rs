//! Is the recording static? An Allan analysis of a sensor that moved (or
//! was bumped) measures the motion, not the noise: two checks on the rate
//! samples, each a warning in the report.
//!
//! - Mean |ω|: the mean of the rate vector's magnitude above
//!   [`STATIC_RATE_LIMIT`] (3 °/s, more than a calibrated MEMS gyro's
//!   zero-rate offset) — a moving sensor or a large uncorrected offset.
//! - Steps: means over blocks of [`STEP_BLOCK`] s (at least 10 samples)
//!   per axis; a jump between adjacent blocks larger than [`STEP_LIMIT`]
//!   times the robust spread of those jumps (1.4826·MAD, the SD for
//!   Gaussian noise, of which 8 SD occur by chance once in 10¹⁵ jumps) is
//!   a step or spike.
//!
//! ```
//! use gyrodrift::allan::analyze;
//! let fs = 100.0;
//! let mut s = 1u64;
//! let y: Vec<[f64; 3]> = (0..60_000)
//!     .map(|k| {
//!         s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
//!         let n = ((s >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 1e-3;
//!         let step = if k > 30_000 { 0.01 } else { 0.0 }; // rad/s
//!         [n + step, n, n]
//!     })
//!     .collect();
//! let r = analyze(&y, fs, 0.683).unwrap();
//! assert!(r.warnings.iter().any(|w| w.message.contains("axis x") && w.message.contains("step")));
//! ```

use super::{Warning, WarningKind};

/// Mean |ω| above which the recording is flagged as not static, rad/s (3 °/s).
pub const STATIC_RATE_LIMIT: f64 = 3.0 * core::f64::consts::PI / 180.0;
/// Block length of the step check, s.
pub const STEP_BLOCK: f64 = 1.0;
/// A block-to-block jump this many robust SDs is a step.
pub const STEP_LIMIT: f64 = 8.0;

const RAD_TO_DEG: f64 = 180.0 / core::f64::consts::PI;

/// The warnings of `samples` (rad/s, `axes` of each used) at `fs` Hz.
pub fn static_warnings(samples: &[[f64; 3]], axes: usize, fs: f64) -> Vec<Warning> {
    let mut out = Vec::new();
    let names = ["x", "y", "z"];
    let mean_rate = samples
        .iter()
        .map(|s| s[..axes].iter().map(|v| v * v).sum::<f64>().sqrt())
        .sum::<f64>()
        / samples.len() as f64;
    if mean_rate > STATIC_RATE_LIMIT {
        out.push(Warning::new(
            WarningKind::NotStatic,
            format!(
                "the recording may not be static: mean |ω| = {:.3} °/s, above {:.0} °/s (a moving sensor or a large zero-rate offset); the Allan deviation of a moving sensor is not its noise",
                mean_rate * RAD_TO_DEG,
                STATIC_RATE_LIMIT * RAD_TO_DEG
            ),
        ));
    }
    for (axis, name) in names.iter().enumerate().take(axes) {
        if let Some(w) = steps(samples, axis, fs, name) {
            out.push(w);
        }
    }
    out
}

/// The largest block-to-block jump of axis `axis`, when it is a step.
fn steps(samples: &[[f64; 3]], axis: usize, fs: f64, name: &str) -> Option<Warning> {
    let block = ((STEP_BLOCK * fs).round() as usize).max(10);
    let means: Vec<f64> = samples
        .chunks_exact(block)
        .map(|c| c.iter().map(|s| s[axis]).sum::<f64>() / block as f64)
        .collect();
    if means.len() < 10 {
        return None;
    }
    let jumps: Vec<f64> = means.windows(2).map(|w| w[1] - w[0]).collect();
    let spread = robust_sd(&jumps);
    if spread.is_nan() || spread <= 0.0 {
        return None;
    }
    let big: Vec<usize> = (0..jumps.len())
        .filter(|&i| jumps[i].abs() > STEP_LIMIT * spread)
        .collect();
    let &worst = big
        .iter()
        .max_by(|&&a, &&b| jumps[a].abs().total_cmp(&jumps[b].abs()))?;
    Some(Warning::new(
        WarningKind::Steps,
        format!(
            "axis {name}: {} step{} or spike{} in the rate, the largest {:.3} °/s at t ≈ {:.1} s ({:.0} times the spread of {}-sample block means); the Allan deviation there shows the step, not the noise",
            big.len(),
            if big.len() == 1 { "" } else { "s" },
            if big.len() == 1 { "" } else { "s" },
            jumps[worst] * RAD_TO_DEG,
            ((worst + 1) * block) as f64 / fs,
            jumps[worst].abs() / spread,
            block
        ),
    ))
}

/// 1.4826 × the median absolute deviation from the median.
fn robust_sd(x: &[f64]) -> f64 {
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        let n = v.len();
        if n % 2 == 1 {
            v[n / 2]
        } else {
            0.5 * (v[n / 2 - 1] + v[n / 2])
        }
    };
    let mut v = x.to_vec();
    let med = median(&mut v);
    let mut dev: Vec<f64> = x.iter().map(|a| (a - med).abs()).collect();
    1.4826 * median(&mut dev)
}
