//! The simulation: exact exp-map integration, error propagation, metrics,
//! Monte Carlo and summaries.
//!
//! Data flow:
//!
//! ```text
//! Signal + NoiseModel + seed ─► Prepared (ideal increments, once)
//!         ─► Prepared::simulate(runs a..b) ─► RunSet (per-run metrics + curves, rad)
//!         ─► RunSet::merge(parts) ─► Summary::from_runs ─► Summary (degrees)
//! ```
//!
//! Integration (DESIGN.md §1): q_{k+1} = q_k ⊗ exp(½ω_kΔt) for the ideal and
//! the noisy rate; the error δq_k = q_ideal,k⁻¹ ⊗ q_noisy,k is propagated
//! directly, δq_{k+1} = Δq_ideal,k⁻¹ ⊗ δq_k ⊗ Δq_noisy,k, and
//! θ_k = 2·atan2(|vec δq_k|, |w δq_k|). Metrics: RMS over k = 1..N, θ_N, max.
//!
//! ```
//! use gyrodrift::{noise::NoiseModel, signal::Signal, sim::run};
//! // Residual bias of 0.004 rad/s with ω = 0: θ_k = |b|·k·Δt exactly.
//! let signal = Signal::constant([0.0; 3].into(), 60.0, 128.0).unwrap();
//! let noise = NoiseModel { residual_bias: Some(gyrodrift::noise::ResidualBias::Fixed([0.004, 0.0, 0.0].into())), ..Default::default() };
//! let s = run(&signal, &noise, 500, 1, 1000).unwrap();
//! assert_eq!(s.runs, 1); // deterministic: one run
//! assert!((s.rms_deg.mean - 7.9399).abs() < 5e-5);
//! ```

pub mod atan;
mod ideal;
mod kernel;
pub mod lanes;
#[cfg(not(target_arch = "wasm32"))]
pub mod parallel;
mod prepared;
mod runs;
pub mod split;
mod summary;
pub mod workload;

pub use crate::stats::Stats;
pub use ideal::{IdealBlock, IdealIncrements};
pub use kernel::{Isa, BLOCK, WAVE};
pub use prepared::{Prepared, MAX_CURVE_POINTS};
pub use runs::{RunMetrics, RunSet};
pub use split::SplitRuns;
pub use summary::{Curve, SplitSummary, Summary};

use crate::error::Result;
use crate::noise::NoiseModel;
use crate::signal::Signal;

/// Simulates `runs` Monte Carlo runs (1 if nothing is random) on one thread
/// and summarises them.
pub fn run(
    signal: &Signal,
    noise: &NoiseModel,
    runs: u64,
    seed: u64,
    curve_points: usize,
) -> Result<Summary> {
    let p = Prepared::new(signal, noise, seed, curve_points)?;
    let set = p.simulate(0..p.effective_runs(runs), &mut |_| {});
    Ok(p.summarize(&set))
}
