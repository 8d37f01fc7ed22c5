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

use super::normal::{sample, sample_lanes, sample_split, tables, Tables, LANE_DRAWS};
use super::{NoiseModel, ResidualBias};
use crate::rng::{stream, streams, Generator, GeneratorLanes, Source};

/// Samples whose normals [`LaneNoise::fill`] draws ahead at a time (3 per sample).
const CHUNK: usize = LANE_DRAWS / 3;

/// The bias-instability recursion b_{k+1} = a·b_k + c·n_k per axis (and
/// per lane): its coefficients a and c and its state b_k (rad/s).
type Recursion<T> = (T, T, T);

/// Noise state of one run.
#[derive(Debug, Clone)]
pub struct RunNoise {
    /// Residual bias of this run, rad/s.
    bias: [f64; 3],
    /// White noise: per-sample σ (rad/s).
    white: Option<(Draws, [f64; 3])>,
    /// Bias instability: (a, c) of b_{k+1} = a b_k + c n_k, state b_k (rad/s).
    instability: Option<(Draws, Recursion<[f64; 3]>)>,
}

/// The normal draws of one source: one word of `main` per normal, the rare
/// extra words from `aux` ([`sample_split`]).
#[derive(Debug, Clone)]
struct Draws {
    main: Generator,
    aux: Generator,
}

impl Draws {
    fn new(seed: u64, run: u64, source: Source) -> Self {
        let (main, aux) = streams(seed, run, source);
        Draws { main, aux }
    }
    #[inline(always)]
    fn normal3(&mut self, t: &Tables) -> [f64; 3] {
        let Draws { main, aux } = self;
        [
            sample_split(t, main, aux),
            sample_split(t, main, aux),
            sample_split(t, main, aux),
        ]
    }
}

/// The [`Draws`] of one source in `L` runs, main generators side by side.
struct LaneDraws<const L: usize> {
    main: GeneratorLanes<L>,
    aux: [Generator; L],
}

impl<const L: usize> LaneDraws<L> {
    fn gather(d: [&Draws; L]) -> Self {
        LaneDraws {
            main: GeneratorLanes::gather(d.map(|d| &d.main)),
            aux: d.map(|d| d.aux.clone()),
        }
    }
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
        let white = model.white_noise.filter(|s| !s.is_zero()).map(|s| {
            (
                Draws::new(seed, run, Source::WhiteNoise),
                s.0.map(|s| s * scale),
            )
        });
        let instability = model.bias_instability.as_ref().map(|bi| {
            let (a, c) = bi.recursion(dt);
            (
                Draws::new(seed, run, Source::BiasInstability),
                (a, c.map(|c| c * scale), [0.0; 3]),
            )
        });
        RunNoise {
            bias,
            white,
            instability,
        }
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
        if let (Some((draws, s)), None) = (&mut self.white, &self.instability) {
            // The common case, white noise alone: no per-sample branching.
            for k in 0..len {
                let n = draws.normal3(t);
                put(k, [s[0] * n[0], s[1] * n[1], s[2] * n[2]]);
            }
        } else {
            for k in 0..len {
                put(k, self.next_sample_with(t));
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
            Some((draws, s)) => {
                let n = draws.normal3(t);
                [s[0] * n[0], s[1] * n[1], s[2] * n[2]]
            }
            None => [0.0; 3],
        };
        if let Some((draws, (ar, c, b))) = &mut self.instability {
            for i in 0..3 {
                a[i] += b[i];
            }
            let n = draws.normal3(t);
            for i in 0..3 {
                b[i] = ar[i] * b[i] + c[i] * n[i];
            }
        }
        a
    }
}

/// The noise state of `L` runs of one model side by side, for the kernel:
/// the runs' generators step together in SIMD lanes and the normals of
/// `CHUNK` samples are drawn ahead ([`sample_lanes`]). Each run gets
/// exactly what its own [`RunNoise::fill`] would give.
pub struct LaneNoise<const L: usize> {
    /// Residual bias per run, rad/s (times the scale).
    bias: [[f64; 3]; L],
    /// White noise: draws and per-sample σ of each run (rad/s).
    white: Option<(LaneDraws<L>, [[f64; L]; 3])>,
    /// Bias instability: draws, (a, c) and state b_k of each run.
    instability: Option<(LaneDraws<L>, Recursion<[[f64; L]; 3]>)>,
}

/// The normals [`LaneNoise::fill`] draws ahead (white noise, bias
/// instability): row 3k + c holds component c of sample k. Scratch space,
/// shared by every group of runs a thread advances (2 × 96 × L × 8 bytes).
pub struct LaneNormals<const L: usize> {
    white: [[f64; L]; LANE_DRAWS],
    bi: [[f64; L]; LANE_DRAWS],
}

impl<const L: usize> Default for LaneNormals<L> {
    fn default() -> Self {
        LaneNormals {
            white: [[0.0; L]; LANE_DRAWS],
            bi: [[0.0; L]; LANE_DRAWS],
        }
    }
}

impl<const L: usize> LaneNoise<L> {
    /// The runs `runs`, each as [`RunNoise::scaled`]`(model, dt, seed, run, scale)`.
    pub fn scaled(model: &NoiseModel, dt: f64, seed: u64, runs: [u64; L], scale: f64) -> Self {
        let r = runs.map(|run| RunNoise::scaled(model, dt, seed, run, scale));
        let per_lane = |f: &dyn Fn(&RunNoise) -> [f64; 3]| -> [[f64; L]; 3] {
            std::array::from_fn(|c| std::array::from_fn(|l| f(&r[l])[c]))
        };
        let white = model.white_noise.filter(|s| !s.is_zero()).map(|_| {
            let w = r.each_ref().map(|r| r.white.as_ref().expect("same model"));
            (
                LaneDraws::gather(w.map(|w| &w.0)),
                per_lane(&|r| r.white.as_ref().expect("same model").1),
            )
        });
        let instability = model.bias_instability.as_ref().map(|_| {
            let bi = |r: &RunNoise| r.instability.clone().expect("same model");
            (
                LaneDraws::gather(
                    r.each_ref()
                        .map(|r| &r.instability.as_ref().expect("same model").0),
                ),
                (
                    per_lane(&|r| bi(r).1 .0),
                    per_lane(&|r| bi(r).1 .1),
                    per_lane(&|r| bi(r).1 .2),
                ),
            )
        });
        LaneNoise {
            bias: r.map(|r| r.bias),
            white,
            instability,
        }
    }

    /// The residual bias of each run, rad/s (times the scale).
    pub fn constant_bias(&self) -> [[f64; 3]; L] {
        self.bias
    }

    /// True when [`fill`](Self::fill) produces anything but zeros.
    pub fn varies(&self) -> bool {
        self.white.is_some() || self.instability.is_some()
    }

    /// The time-varying additive noise (rad/s) of the next `len` samples:
    /// `put(k, a)` with `a[c][l]` component c of run (lane) l at sample k;
    /// `n` is scratch space for the normals.
    #[inline(always)]
    pub fn fill(
        &mut self,
        n: &mut LaneNormals<L>,
        len: usize,
        mut put: impl FnMut(usize, [[f64; L]; 3]),
    ) {
        let t = tables();
        let mut start = 0;
        while start < len {
            let m = CHUNK.min(len - start);
            if let Some((d, _)) = &mut self.white {
                sample_lanes(t, &mut d.main, &mut d.aux, &mut n.white[..3 * m]);
            }
            if let Some((d, ..)) = &mut self.instability {
                sample_lanes(t, &mut d.main, &mut d.aux, &mut n.bi[..3 * m]);
            }
            for k in 0..m {
                let mut a = [[0.0; L]; 3];
                if let Some((_, s)) = &self.white {
                    for c in 0..3 {
                        for l in 0..L {
                            a[c][l] = s[c][l] * n.white[3 * k + c][l];
                        }
                    }
                }
                if let Some((_, (ar, cr, b))) = &mut self.instability {
                    for c in 0..3 {
                        for l in 0..L {
                            a[c][l] += b[c][l];
                            b[c][l] = ar[c][l] * b[c][l] + cr[c][l] * n.bi[3 * k + c][l];
                        }
                    }
                }
                put(start + k, a);
            }
            start += m;
        }
    }
}

/// The output of a gyro at rest (ω = 0) under `model`: `samples` measured
/// rates (rad/s) at `fs` (Hz), drawn from the streams of run `run` of a
/// scenario seeded `seed` — the noise the simulation integrates, e.g. for
/// its Allan deviation. Saturation and quantisation apply (measurement stage).
pub fn static_output(
    model: &NoiseModel,
    fs: f64,
    samples: usize,
    seed: u64,
    run: u64,
) -> crate::Result<Vec<[f64; 3]>> {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::noise::BiasInstability;

    #[test]
    fn runs_filled_together_get_what_each_gets_alone() {
        let models = [
            NoiseModel {
                white_noise: Some(0.05.into()),
                ..Default::default()
            },
            NoiseModel {
                bias_instability: Some(BiasInstability::RandomWalk { step: 1e-3.into() }),
                ..Default::default()
            },
            NoiseModel {
                white_noise: Some([0.05, 0.01, 0.02].into()),
                bias_instability: Some(BiasInstability::RandomWalk { step: 1e-3.into() }),
                ..Default::default()
            },
        ];
        for model in models {
            let runs = [3, 0, 17, 5];
            let mut together = LaneNoise::scaled(&model, 0.01, 8, runs, 0.5);
            let mut normals = LaneNormals::default();
            let mut alone = runs.map(|r| RunNoise::scaled(&model, 0.01, 8, r, 0.5));
            // Blocks of uneven length, so chunks end mid-block.
            for len in [1, 31, 32, 33, 128, 7, 500] {
                let mut a = vec![[[0.0; 4]; 3]; len];
                together.fill(&mut normals, len, |k, v| a[k] = v);
                for (l, run) in alone.iter_mut().enumerate() {
                    let mut b = vec![[0.0; 3]; len];
                    run.fill(&mut b);
                    for k in 0..len {
                        assert_eq!(
                            [0, 1, 2].map(|c| a[k][c][l].to_bits()),
                            b[k].map(f64::to_bits),
                            "run {l}, sample {k} of {len}"
                        );
                    }
                }
            }
        }
    }
}
