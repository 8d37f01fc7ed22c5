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
use rand_distr::{Distribution, StandardNormal};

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
fn normal3(rng: &mut Generator) -> [f64; 3] {
    [StandardNormal.sample(rng), StandardNormal.sample(rng), StandardNormal.sample(rng)]
}

impl RunNoise {
    /// State of run `run` for a model sampled at `dt` (s), seeded with `seed`.
    pub fn new(model: &NoiseModel, dt: f64, seed: u64, run: u64) -> Self {
        let bias = match &model.residual_bias {
            None => [0.0; 3],
            Some(ResidualBias::Fixed(b)) => [b.x, b.y, b.z],
            Some(ResidualBias::Drawn { per_run_sigma }) => {
                let n = normal3(&mut stream(seed, run, Source::ResidualBias));
                [0, 1, 2].map(|i| per_run_sigma.0[i] * n[i])
            }
        };
        let white = model
            .white_noise
            .filter(|s| !s.is_zero())
            .map(|s| (stream(seed, run, Source::WhiteNoise), s.0));
        let instability = model.bias_instability.as_ref().map(|bi| {
            let (a, c) = bi.recursion(dt);
            (stream(seed, run, Source::BiasInstability), a, c, [0.0; 3])
        });
        RunNoise { bias, white, instability }
    }

    /// The constant part: residual bias of this run, rad/s.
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
        match &mut self.white {
            Some((rng, s)) => {
                for o in out.iter_mut() {
                    let n = normal3(rng);
                    *o = [s[0] * n[0], s[1] * n[1], s[2] * n[2]];
                }
            }
            None => out.fill([0.0; 3]),
        }
        if let Some((rng, a, c, b)) = &mut self.instability {
            for o in out.iter_mut() {
                for i in 0..3 {
                    o[i] += b[i];
                }
                let n = normal3(rng);
                for i in 0..3 {
                    b[i] = a[i] * b[i] + c[i] * n[i];
                }
            }
        }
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
