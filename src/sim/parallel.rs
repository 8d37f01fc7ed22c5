//! Native multi-threaded Monte Carlo (rayon). Runs are cut into chunks
//! (about four per thread, at least [`CHUNK`] runs each, whole groups of
//! the widest lane count; each chunk's runs share the ideal increments it
//! makes block by block), simulated on
//! any thread, and merged in run order, so the result is bit-identical for
//! every thread count and chunk size.
//!
//! ```
//! use gyrodrift::{noise::NoiseModel, signal::Signal, sim::{Prepared, parallel}};
//! use std::sync::atomic::AtomicU64;
//! let signal = Signal::constant([0.3, 0.2, 0.1].into(), 1.0, 128.0).unwrap();
//! let noise = NoiseModel { white_noise: Some(0.05.into()), ..Default::default() };
//! let p = Prepared::new(&signal, &noise, 1, 100).unwrap();
//! let done = AtomicU64::new(0);
//! let one = parallel::simulate(&p, 0..40, 1, &done).unwrap();
//! let two = parallel::simulate(&p, 0..40, 2, &done).unwrap();
//! assert_eq!(one, two);
//! ```

use super::{Prepared, RunSet};
use crate::error::{Error, Result};
use rayon::prelude::*;
use std::ops::Range;
use std::sync::atomic::{AtomicU64, Ordering};

/// Fewest runs per unit of parallel work.
pub const CHUNK: u64 = 16;

/// Stack of each simulating thread, bytes. The kernel keeps a block of
/// ideal increments and its lanes' state on the stack (≈ 120 KB); an
/// unoptimised build copies them several times over and overflows the
/// 2 MiB default (`cargo run` without `--release`).
pub const STACK: usize = 16 << 20;

/// A pool of `threads` simulating threads (0 = one per core).
pub fn pool(threads: usize) -> Result<rayon::ThreadPool> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .stack_size(STACK)
        .build()
        .map_err(|e| Error::resource(format!("cannot start {threads} threads: {e}")))
}

/// Simulates `runs` on `threads` threads (0 = all cores); adds to `done`
/// the runs' worth of run-steps finished (run-steps / samples, for a
/// progress bar in runs).
pub fn simulate(
    p: &Prepared,
    runs: Range<u64>,
    threads: usize,
    done: &AtomicU64,
) -> Result<RunSet> {
    let pool = pool(threads)?;
    let count = runs.end.saturating_sub(runs.start);
    // Whole groups of the widest lane count: only the range's last chunk
    // ends in a partial group (whose runs cost nearly a full group each).
    let size = count
        .div_ceil(4 * pool.current_num_threads() as u64)
        .max(CHUNK)
        .next_multiple_of(super::lanes::WIDE as u64);
    let chunks: Vec<Range<u64>> = (runs.start..runs.end)
        .step_by(size as usize)
        .map(|a| a..(a + size).min(runs.end))
        .collect();
    let n = p.samples() as u64;
    let parts: Vec<RunSet> = pool.install(|| {
        chunks
            .into_par_iter()
            .map(|c| {
                let mut last = 0;
                p.simulate(c, &mut |steps| {
                    let runs = steps / n;
                    done.fetch_add(runs - last, Ordering::Relaxed);
                    last = runs;
                })
            })
            .collect()
    });
    if runs.is_empty() {
        return Ok(RunSet {
            first_run: runs.start,
            metrics: vec![],
            curve_len: p.curve_steps().len(),
            curves: vec![],
            split: p.vertical().map(|_| Default::default()),
        });
    }
    RunSet::merge(parts)
}
