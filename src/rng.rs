//! Random streams: one independent, portable stream per (seed, run, source).
//!
//! Run r of a scenario with seed S draws each of its noise sources from its
//! own generator, derived from (S, r, source) and nothing else. So a run's
//! numbers do not depend on which thread or web worker computes it, on how
//! the runs are split, or on the platform (native or wasm32), and the white
//! noise of a combined scenario is the very same draw as in white noise
//! alone.
//!
//! Derivation: ChaCha8 keyed by `seed_from_u64(S)`, stream r, word position
//! 16·source → 32 bytes → a Xoshiro256++ generator, which does the fast
//! drawing. Both algorithms are specified bit for bit (rand_chacha,
//! rand_xoshiro), independent of endianness and pointer width.
//!
//! ```
//! use gyrodrift::rng::{stream, Source};
//! use rand::RngCore;
//! let a = stream(7, 3, Source::WhiteNoise).next_u64();
//! let b = stream(7, 3, Source::WhiteNoise).next_u64();
//! let c = stream(7, 4, Source::WhiteNoise).next_u64();
//! assert_eq!(a, b);
//! assert_ne!(a, c);
//! ```

use rand_chacha::ChaCha8Rng;
use rand_core::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;

/// The generator every noise source draws from.
pub type Generator = Xoshiro256PlusPlus;

/// Noise sources with a stream of their own inside a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum Source {
    /// The per-run residual-bias draw.
    ResidualBias = 0,
    /// White noise n_k.
    WhiteNoise = 1,
    /// Bias-instability increments.
    BiasInstability = 2,
    /// Reserved for further error models (misalignment, quantisation dither, …).
    Other3 = 3,
    /// Reserved.
    Other4 = 4,
    /// Reserved.
    Other5 = 5,
}

/// The generator of `source` in run `run` of a scenario seeded with `seed`.
pub fn stream(seed: u64, run: u64, source: Source) -> Generator {
    let mut key = ChaCha8Rng::seed_from_u64(seed);
    key.set_stream(run);
    key.set_word_pos(16 * source as u128);
    Xoshiro256PlusPlus::from_rng(&mut key).expect("ChaCha never fails")
}
