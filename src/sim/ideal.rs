//! The ideal increments of a signal: what every run of a scenario shares.
//!
//! Per sample k the kernel needs the ideal half-angle vector ω_kΔt/2, the
//! same with the scale factor applied, (1+s)⊙ω_kΔt/2, and the inverse of
//! the ideal increment, conj(exp(ω_kΔt/2)). [`IdealIncrements`] keeps the
//! signal (which stores its samples only when it is a recording) and makes
//! the increments of one block of samples at a time into an
//! [`IdealBlock`], which the kernel shares between every run it advances
//! through that block. So memory does not grow with the signal's length.
//!
//! ```
//! use gyrodrift::{signal::Signal, sim::{IdealBlock, IdealIncrements}};
//! let signal = Signal::constant([0.0, 0.0, 2.0].into(), 1.0, 100.0).unwrap();
//! let ideal = IdealIncrements::new(&signal, [1.0; 3]);
//! let mut b = IdealBlock::new();
//! ideal.fill(96, &mut b); // samples 96..100: the last 4
//! assert_eq!(b.len(), 4);
//! assert_eq!(b.half_angles[0], [0.0, 0.0, 0.01]); // ω·Δt/2, rad
//! ```

use super::kernel::BLOCK;
use crate::quat::{conj, exp_half};
use crate::signal::Signal;
use nalgebra::Vector3;

/// The source of the ideal increments of one signal, with the scale
/// factor's gain.
#[derive(Debug, Clone)]
pub struct IdealIncrements {
    signal: Signal, // cloning shares a recording's samples
    gain: [f64; 3], // 1 + s per axis
    half_step: f64, // Δt/2, s
}

/// The ideal increments of samples `start .. start + len()` (at most
/// [`BLOCK`]): one block's worth, made by [`IdealIncrements::fill`].
#[derive(Debug, Clone)]
pub struct IdealBlock {
    /// First sample of the block.
    pub start: usize,
    len: usize,
    omega: [Vector3<f64>; BLOCK], // ω_k, rad/s
    /// ω_k·Δt/2, rad.
    pub half_angles: [[f64; 3]; BLOCK],
    /// (1+s)⊙ω_k·Δt/2 (the scale factor applied), rad.
    pub scaled_half_angles: [[f64; 3]; BLOCK],
    /// conj(Δq_ideal,k) as (w, x, y, z).
    pub inverse_increments: [[f64; 4]; BLOCK],
}

impl Default for IdealBlock {
    fn default() -> Self {
        Self::new()
    }
}

impl IdealBlock {
    /// An empty block (about 13 KB, to be filled).
    pub fn new() -> Self {
        IdealBlock {
            start: 0,
            len: 0,
            omega: [Vector3::zeros(); BLOCK],
            half_angles: [[0.0; 3]; BLOCK],
            scaled_half_angles: [[0.0; 3]; BLOCK],
            inverse_increments: [[0.0; 4]; BLOCK],
        }
    }

    /// Samples in the block.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True for a block of no samples.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

impl IdealIncrements {
    /// The signal whose increments these are.
    pub(crate) fn signal(&self) -> &Signal {
        &self.signal
    }

    /// The increments of `signal` with the scale factor's gain 1 + s per axis.
    pub fn new(signal: &Signal, gain: [f64; 3]) -> Self {
        IdealIncrements {
            signal: signal.clone(),
            gain,
            half_step: 0.5 * signal.dt(),
        }
    }

    /// Number of samples N.
    pub fn len(&self) -> usize {
        self.signal.len()
    }

    /// True when the signal had no samples.
    pub fn is_empty(&self) -> bool {
        self.signal.is_empty()
    }

    /// Makes the increments of samples `start .. start + BLOCK` (clipped to
    /// N) in `b`.
    pub fn fill(&self, start: usize, b: &mut IdealBlock) {
        let len = BLOCK.min(self.len().saturating_sub(start));
        b.start = start;
        b.len = len;
        self.signal.block(start, &mut b.omega[..len]);
        let (h, g) = (self.half_step, self.gain);
        for i in 0..len {
            let w = b.omega[i];
            let a = [w.x * h, w.y * h, w.z * h];
            b.half_angles[i] = a;
            b.scaled_half_angles[i] = [g[0] * a[0], g[1] * a[1], g[2] * a[2]];
            b.inverse_increments[i] = conj(exp_half(a));
        }
    }
}
