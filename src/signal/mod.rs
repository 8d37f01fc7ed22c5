//! Reference angular-velocity signals: what the gyro would read if it were
//! perfect.
//!
//! A [`Signal`] is a sampling rate and samples ω_k (rad/s, sensor frame),
//! k = 0..N-1, held piecewise constant over each Δt = 1/fs. Sources
//! ([`SignalSource`]) build signals: a constant vector of any duration, a
//! built-in or given typical stride (synthesised from its harmonics as it
//! is read), or stored samples (a recording, explicit arrays). The
//! simulation ([`crate::sim`]) only ever sees a `Signal`, and reads it a
//! [`block`](Signal::block) at a time, so a constant or synthesised signal
//! costs the same memory for one minute or ten hours; cloning one shares
//! its stored samples.
//!
//! ```
//! use gyrodrift::signal::Signal;
//! let s = Signal::constant([0.0, 0.0, 1.0].into(), 60.0, 128.0).unwrap();
//! assert_eq!(s.len(), 7680);
//! assert_eq!(s.duration(), 60.0); // s
//! let mut block = [nalgebra::Vector3::zeros(); 4];
//! s.block(7676, &mut block);
//! assert_eq!(block[3], nalgebra::Vector3::new(0.0, 0.0, 1.0)); // rad/s
//! ```

pub mod gait;
pub mod import;
mod source;

pub use source::{SignalSource, DEFAULT_DURATION, DEFAULT_FS};

use crate::error::{positive, Error, Result};
use gait::Stride;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use std::sync::{Arc, OnceLock};

/// Largest number of samples a signal may store (a recording or explicit
/// samples: 24 bytes each, so 1.2 GB at the limit). Constant and
/// synthesised signals store none; their length is bounded by the work
/// limit [`MAX_RUN_STEPS`].
pub const MAX_SAMPLES: usize = 50_000_000;

/// Largest amount of work one simulation may ask for: runs × samples
/// (10¹², about 2 h of one core at 8 ns per run-step); also the most
/// samples a constant or synthesised signal may have.
pub const MAX_RUN_STEPS: u64 = 1_000_000_000_000;

/// A synthesised signal of at most this many samples keeps them once read
/// (≤ 6.3 MB): a sample costs a few hundred ns to make (≈ 3·H multiply–adds
/// per axis), and a short signal is read again by every wave of runs.
/// Longer signals are made block by block each time, so memory stays
/// bounded whatever the duration.
pub const KEEP_SYNTHESIZED: usize = 1 << 18;

/// Largest |ω| component a signal may have, rad/s (≈ 1.6·10⁵ turns per
/// second): beyond it the half-angle increments of coarse sampling rates
/// could overflow.
pub const MAX_RATE: f64 = 1e6;

/// A uniformly sampled angular-velocity signal: a rate and samples ω_k
/// (rad/s, sensor frame). Opaque, so that a signal may hold its samples or
/// only what generates them (a constant ω holds one vector); read it with
/// [`sample`](Signal::sample), [`iter`](Signal::iter), [`block`](Signal::block)
/// or [`samples`](Signal::samples).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(into = "SignalData", try_from = "SignalData")]
pub struct Signal {
    fs: f64, // Hz
    samples: Samples,
}

#[derive(Debug, Clone, PartialEq)]
enum Samples {
    /// Every sample, rad/s (shared by the clones of the signal).
    Stored(Arc<Vec<Vector3<f64>>>),
    /// One ω (rad/s) held for `len` samples; every sample is made only when
    /// [`Signal::samples`] asks for them.
    Constant {
        omega: Vector3<f64>,
        len: usize,
        made: OnceLock<Vec<Vector3<f64>>>,
    },
    /// A typical stride repeated: sample k is ω(k/fs), made when read.
    Synthesized {
        stride: Arc<Stride>,
        len: usize,
        made: OnceLock<Vec<Vector3<f64>>>,
    },
}

/// The serialised form of a signal: `{"fs": Hz, "omega": [[x, y, z], …] (rad/s)}`.
#[derive(Serialize, Deserialize)]
struct SignalData {
    fs: f64,                  // Hz
    omega: Vec<Vector3<f64>>, // rad/s
}

impl From<Signal> for SignalData {
    fn from(s: Signal) -> Self {
        let omega = s.samples().to_vec();
        SignalData { fs: s.fs, omega }
    }
}

impl TryFrom<SignalData> for Signal {
    type Error = Error;
    fn try_from(d: SignalData) -> Result<Self> {
        Signal::from_samples(d.fs, d.omega)
    }
}

impl Signal {
    /// A signal from samples; checks fs > 0, at least one sample and finite values.
    pub fn from_samples(fs: f64, omega: Vec<Vector3<f64>>) -> Result<Self> {
        positive("fs", fs)?;
        check_len(omega.len())?;
        if let Some((k, w)) = omega
            .iter()
            .enumerate()
            .find(|(_, w)| !w.iter().all(|c| c.is_finite()))
        {
            return Err(Error::signal(format!(
                "sample {k} is not finite: ({}, {}, {}) rad/s",
                w.x, w.y, w.z
            )));
        }
        if let Some((k, w)) = omega.iter().enumerate().find(|(_, w)| w.amax() > MAX_RATE) {
            return Err(Error::signal(format!(
                "sample {k} = ({}, {}, {}) rad/s exceeds the limit of {MAX_RATE:e} rad/s per axis",
                w.x, w.y, w.z
            )));
        }
        Ok(Signal {
            fs,
            samples: Samples::Stored(Arc::new(omega)),
        })
    }

    /// A constant ω (rad/s) held for `duration` (s) at `fs` (Hz):
    /// N = round(duration·fs) samples. Stores one vector, whatever N.
    pub fn constant(omega: Vector3<f64>, duration: f64, fs: f64) -> Result<Self> {
        positive("duration", duration)?;
        positive("fs", fs)?;
        for (name, c) in ["omega.x", "omega.y", "omega.z"].iter().zip(omega.iter()) {
            crate::error::finite(name, *c)?;
            if c.abs() > MAX_RATE {
                return Err(Error::param(
                    *name,
                    c,
                    format!("must be within ±{MAX_RATE:e} rad/s"),
                ));
            }
        }
        let len = sample_count(duration, fs)?;
        Ok(Signal {
            fs,
            samples: Samples::Constant {
                omega,
                len,
                made: Default::default(),
            },
        })
    }

    /// The typical stride `stride` repeated for `len` samples at `fs` (Hz);
    /// stores only the stride's coefficients.
    pub(crate) fn synthesized(stride: Stride, len: usize, fs: f64) -> Self {
        Signal {
            fs,
            samples: Samples::Synthesized {
                stride: Arc::new(stride),
                len,
                made: Default::default(),
            },
        }
    }

    /// Sampling rate fs, Hz.
    pub fn fs(&self) -> f64 {
        self.fs
    }

    /// Number of samples N.
    pub fn len(&self) -> usize {
        match &self.samples {
            Samples::Stored(w) => w.len(),
            Samples::Constant { len, .. } | Samples::Synthesized { len, .. } => *len,
        }
    }

    /// True when the signal has no samples (never, for a validated signal).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Sample interval Δt = 1/fs, s.
    pub fn dt(&self) -> f64 {
        1.0 / self.fs
    }

    /// Duration T = N·Δt, s.
    pub fn duration(&self) -> f64 {
        self.len() as f64 / self.fs
    }

    /// Sample ω_k, rad/s; panics when k ≥ N.
    pub fn sample(&self, k: usize) -> Vector3<f64> {
        match &self.samples {
            Samples::Stored(w) => w[k],
            Samples::Constant { omega, len, .. } => {
                assert!(k < *len, "sample {k} of a signal of {len} samples");
                *omega
            }
            Samples::Synthesized { stride, len, .. } => {
                assert!(k < *len, "sample {k} of a signal of {len} samples");
                stride.at(k as f64 / self.fs)
            }
        }
    }

    /// The samples ω_0, ω_1, … (rad/s) in order.
    pub fn iter(&self) -> impl ExactSizeIterator<Item = Vector3<f64>> + '_ {
        (0..self.len()).map(|k| self.sample(k))
    }

    /// Writes ω_start.. (rad/s) into `out` (as many as it holds); panics
    /// when that passes the end of the signal.
    pub fn block(&self, start: usize, out: &mut [Vector3<f64>]) {
        match &self.samples {
            Samples::Stored(w) => out.copy_from_slice(&w[start..start + out.len()]),
            Samples::Constant { omega, len, .. } => {
                assert!(start + out.len() <= *len, "block past the signal's end");
                out.fill(*omega);
            }
            Samples::Synthesized { len, .. } if *len <= KEEP_SYNTHESIZED => {
                out.copy_from_slice(&self.samples()[start..start + out.len()]);
            }
            Samples::Synthesized { stride, len, .. } => {
                assert!(start + out.len() <= *len, "block past the signal's end");
                make_block(stride, self.fs, start, out);
            }
        }
    }

    /// Every sample (rad/s); a signal that does not store them makes them
    /// on the first call (N·24 bytes: for analyses of recordings and
    /// strides, not for the simulation, which reads [`block`](Signal::block)s).
    pub fn samples(&self) -> &[Vector3<f64>] {
        match &self.samples {
            Samples::Stored(w) => w,
            Samples::Constant { omega, len, made } => made.get_or_init(|| vec![*omega; *len]),
            Samples::Synthesized { stride, len, made } => made.get_or_init(|| {
                let mut all = vec![Vector3::zeros(); *len];
                make_block(stride, self.fs, 0, &mut all);
                all
            }),
        }
    }

    /// The same samples with each one mapped by `f` (e.g. rotated).
    pub fn map(&self, f: impl Fn(Vector3<f64>) -> Vector3<f64>) -> Result<Signal> {
        match &self.samples {
            Samples::Constant { omega, len, .. } => Ok(Signal {
                fs: self.fs,
                samples: Samples::Constant {
                    omega: f(*omega),
                    len: *len,
                    made: Default::default(),
                },
            }),
            Samples::Stored(_) | Samples::Synthesized { .. } => {
                Signal::from_samples(self.fs, self.iter().map(f).collect())
            }
        }
    }

    /// Mean |ω| over the samples, rad/s.
    pub fn mean_magnitude(&self) -> f64 {
        self.iter().map(|w| w.norm()).sum::<f64>() / self.len() as f64
    }
}

/// ω_start.. of a typical stride repeated at `fs` (Hz), rad/s.
fn make_block(stride: &Stride, fs: f64, start: usize, out: &mut [Vector3<f64>]) {
    for (i, w) in out.iter_mut().enumerate() {
        *w = stride.at((start + i) as f64 / fs);
    }
}

fn check_len(n: usize) -> Result<()> {
    if n == 0 {
        return Err(Error::signal("the signal has no samples"));
    }
    if n > MAX_SAMPLES {
        return Err(Error::signal(format!(
            "{n} samples exceed the limit of {MAX_SAMPLES}"
        )));
    }
    Ok(())
}

/// N = round(duration·fs), checked to be ≥ 1 and ≤ [`MAX_RUN_STEPS`] (a
/// constant or synthesised signal stores no sample; the work it makes is
/// bounded by the same limit, see `Scenario::check_work`).
pub fn sample_count(duration: f64, fs: f64) -> Result<usize> {
    let n = (duration * fs).round();
    if n < 1.0 {
        return Err(Error::param(
            "duration",
            duration,
            format!(
                "duration × fs = {} gives no sample; need at least one",
                duration * fs
            ),
        ));
    }
    if n > MAX_RUN_STEPS as f64 {
        return Err(Error::param(
            "duration",
            duration,
            format!("duration × fs = {n} samples exceeds the limit of {MAX_RUN_STEPS:e} run-steps"),
        ));
    }
    Ok(n as usize)
}

/// As [`sample_count`], for samples that will be stored (a resampled
/// signal, simulated noise for an Allan deviation): also ≤ [`MAX_SAMPLES`].
pub fn stored_sample_count(duration: f64, fs: f64) -> Result<usize> {
    let n = sample_count(duration, fs)?;
    if n > MAX_SAMPLES {
        return Err(Error::param(
            "duration",
            duration,
            format!("duration × fs = {n} samples to store exceeds the limit of {MAX_SAMPLES}"),
        ));
    }
    Ok(n)
}
