//! Per-run noise state: draws the random parts of a [`NoiseModel`] for one
//! Monte Carlo run, a block of samples at a time, with no allocation.
//!
//! ```
//! use gyrodrift::noise::{NoiseModel, RunNoise};
//! let model = NoiseModel { white_noise: Some(0.05.into()), ..Default::default() };
//! let mut run = RunNoise::new(&model, 1.0 / 128.0, 1, 0);
//! let mut block = [[0.0; 3]; 64];
//! run.fill(&mut block);
//! assert!(block.iter().any(|n| n[0] != 0.0));
//! ```

use super::{NoiseModel, ResidualBias};
use crate::rng::{stream, Generator, Source};
use super::normal::{sample, tables, Tables};

/// Noise state of one run.
#[derive(Debug, Clone)]
pub struct RunNoise {
    /// Residual bias of this run, rad/s.
    bias: [f64; 3],
    /// White noise: generator and per-sample σ (rad/s).
    white: Option<(Generator, [f64; 3])>,
    /// Bias instability: generator, (a, c) of b_{k+1} = a b_k + c n_k, state b_k (rad/s).
    instability: Option<(Generator, [f64; 3], [f64; 3], [f64; 3])>,
}

#[inline(always)]
fn normal3(t: &Tables, rng: &mut Generator) -> [f64; 3] {
    [sample(t, rng), sample(t, rng), sample(t, rng)]
}

impl RunNoise {
    /// State of run `run` for a model sampled at `dt` (s), seeded with `seed`.
    pub fn new(model: &NoiseModel, dt: f64, seed: u64, run: u64) -> Self {
        Self::scaled(model, dt, seed, run, 1.0)
    }

    /// As [`new`](Self::new), with every output (bias, white noise, bias
    /// instability) multiplied by `scale` — e.g. Δt/2 (s), so the kernel
    /// receives half-angle increments (rad) without a multiplication per sample.
    pub fn scaled(model: &NoiseModel, dt: f64, seed: u64, run: u64, scale: f64) -> Self {
        let bias = match &model.residual_bias {
            None => [0.0; 3],
            Some(ResidualBias::Fixed(b)) => [b.x, b.y, b.z],
            Some(ResidualBias::Drawn { per_run_sigma }) => {
                let n = normal3(tables(), &mut stream(seed, run, Source::ResidualBias));
                [0, 1, 2].map(|i| per_run_sigma.0[i] * n[i])
            }
        }
        .map(|b| b * scale);
        let white = model
            .white_noise
            .filter(|s| !s.is_zero())
            .map(|s| (stream(seed, run, Source::WhiteNoise), s.0.map(|s| s * scale)));
        let instability = model.bias_instability.as_ref().map(|bi| {
            let (a, c) = bi.recursion(dt);
            (stream(seed, run, Source::BiasInstability), a, c.map(|c| c * scale), [0.0; 3])
        });
        RunNoise { bias, white, instability }
    }

    /// The constant part: residual bias of this run, rad/s (times the scale).
    pub fn constant_bias(&self) -> [f64; 3] {
        self.bias
    }

    /// True when [`fill`](Self::fill) produces anything but zeros.
    pub fn varies(&self) -> bool {
        self.white.is_some() || self.instability.is_some()
    }

    /// Writes the time-varying additive noise (bias instability b_bi,k plus
    /// white noise σ⊙n_k, rad/s) of the next `out.len()` samples.
    pub fn fill(&mut self, out: &mut [[f64; 3]]) {
        self.fill_with(out.len(), |k, a| out[k] = a);
    }

    /// As [`fill`](Self::fill), handing each sample's noise (rad/s) to
    /// `put(k, a_k)` for k = 0..len, so callers choose their own layout.
    #[inline(always)]
    pub fn fill_with(&mut self, len: usize, mut put: impl FnMut(usize, [f64; 3])) {
        let t = tables();
        if let (Some((rng, s)), None) = (&mut self.white, &self.instability) {
            // The common case, white noise alone: no per-sample branching.
            for k in 0..len {
                let n = normal3(t, rng);
                put(k, [s[0] * n[0], s[1] * n[1], s[2] * n[2]]);
            }
        } else {
            for k in 0..len {
                put(k, self.next_sample_with(t));
            }
        }
    }

    /// Fills several runs at once, sample-major (`put(run, k, a_k)`), so the
    /// runs' independent generators overlap in the CPU.
    #[inline(always)]
    pub fn fill_runs<const L: usize>(runs: &mut [RunNoise; L], len: usize, mut put: impl FnMut(usize, usize, [f64; 3])) {
        for k in 0..len {
            for (l, r) in runs.iter_mut().enumerate() {
                put(l, k, r.next_sample());
            }
        }
    }

    /// The time-varying noise of the next sample, rad/s; advances the state.
    #[inline(always)]
    pub fn next_sample(&mut self) -> [f64; 3] {
        self.next_sample_with(tables())
    }

    #[inline(always)]
    fn next_sample_with(&mut self, t: &Tables) -> [f64; 3] {
        let mut a = match &mut self.white {
            Some((rng, s)) => {
                let n = normal3(t, rng);
                [s[0] * n[0], s[1] * n[1], s[2] * n[2]]
            }
            None => [0.0; 3],
        };
        if let Some((rng, ar, c, b)) = &mut self.instability {
            for i in 0..3 {
                a[i] += b[i];
            }
            let n = normal3(t, rng);
            for i in 0..3 {
                b[i] = ar[i] * b[i] + c[i] * n[i];
            }
        }
        a
    }
}

/// The output of a gyro at rest (ω = 0) under `model`: `samples` measured
/// rates (rad/s) at `fs` (Hz), drawn from the streams of run `run` of a
/// scenario seeded `seed` — the noise the simulation integrates, e.g. for
/// its Allan deviation. Saturation and quantisation apply (measurement stage).
pub fn static_output(model: &NoiseModel, fs: f64, samples: usize, seed: u64, run: u64) -> crate::Result<Vec<[f64; 3]>> {
    model.validate()?;
    crate::error::positive("fs", fs)?;
    let mut noise = RunNoise::new(model, 1.0 / fs, seed, run);
    let bias = noise.constant_bias();
    let mut out = vec![[0.0; 3]; samples];
    noise.fill(&mut out);
    let stage = super::MeasurementStage::of(model);
    for o in out.iter_mut() {
        let a = [o[0] + bias[0], o[1] + bias[1], o[2] + bias[2]];
        *o = match &stage {
            Some(s) => s.measure([0.0; 3], a),
            None => a,
        };
    }
    Ok(out)
}
