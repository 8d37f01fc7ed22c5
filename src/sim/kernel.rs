//! The run-step loop: integrates one noisy signal per run against the
//! shared ideal increments and measures the error angle at every step.
//!
//! Runs go in groups of `L` side by side in structure-of-arrays form (`L`
//! = 8 with AVX-512F, 4 with AVX2, simd128 or portable code), so the
//! compiler turns each operation into SIMD over runs and the CPU overlaps
//! their serial quaternion chains. A range's last runs that do not fill a
//! group go in groups of 4, 2 and 1: no lane computes a run that is not
//! asked for. Up to [`WAVE`] runs advance together, block by block, so
//! each block of ideal increments is made once for all of them:
//!
//! ```text
//! for each block of BLOCK samples:
//!     IdealIncrements::fill → ω_kΔt/2, (1+s)⊙ω_kΔt/2, conj(Δq_ideal,k)   (once per wave)
//!     for each group of the wave:
//!         LaneNoise::fill → additive noise a_k (rad/s) of all runs   (no allocation;
//!                           their generators step together in SIMD lanes)
//!         for each sample k, all runs at once:
//!             h  = (1+s)⊙ω_kΔt/2 + (b_rb + a_k)·Δt/2             half-angle vector
//!                  (the second term is formed while drawing the block)
//!             δq ← conj(Δq_ideal,k) ⊗ δq ⊗ exp(h)                 error propagation
//!             θ  = 2·atan2(|vec δq|, |w δq|)  → Σθ², max θ, curve point
//!         renormalise δq
//! ```
//!
//! With misalignment, saturation or quantisation in the model the same loop
//! runs as the `MEASURED = true` variant: while drawing each block,
//! [`MeasurementStage::measure`](crate::noise::MeasurementStage::measure)
//! (scaled by Δt/2) turns the true increment ω_kΔt/2 and the additive noise
//! into the full measured increment ω̃_kΔt/2, and `h` is that alone. The
//! `MEASURED = false` fast path is unchanged.
//!
//! The fast path uses short series (exact to double precision, see
//! [`crate::quat`]) for every lane; a lane outside their range is redone
//! with `libm` (exp), or, for the error angle, with the table-reduced atan
//! of [`super::atan::atan_sixteenths`] in all lanes at once. A run's
//! result depends only on the prepared signal, the noise model, the seed
//! and the run index — never on its lane, its group, the lane count or
//! the instruction set chosen at run time ([`Isa`]) — because every lane
//! performs the same IEEE operations in the same order (Rust never fuses
//! a·b + c).

use super::atan::atan_sixteenths;
use super::ideal::{IdealBlock, IdealIncrements};
use super::lanes::V;
use super::runs::RunMetrics;
use super::split::{SplitRuns, SplitState, VerticalTrack};
use crate::noise::{LaneNoise, LaneNormals, MeasurementStage, NoiseModel};
use crate::quat::{atan_series, cos_sinc, SERIES_HALF_ANGLE, SERIES_TAN};

/// Samples of noise drawn ahead per run (8 lanes × 128 × 24 B = 24 KiB, in L1).
pub const BLOCK: usize = 128;
/// Most runs advanced block by block together, sharing each block of
/// ideal increments (their state: ≈ 0.35 KB per run, 2.7 KB per group of 8).
pub const WAVE: usize = 256;
/// Blocks between two progress reports.
const REPORT_BLOCKS: usize = 16;

/// The instruction set the kernel runs with, and its lane count.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Isa {
    /// x86_64 AVX-512F, 8 lanes.
    Avx512,
    /// x86_64 AVX2, 4 lanes.
    Avx2,
    /// wasm32 simd128, 4 lanes.
    Simd128,
    /// Whatever the compiler makes of the portable code, 4 lanes.
    Portable,
}

impl Isa {
    /// Every instruction set, widest first.
    pub const ALL: [Isa; 4] = [Isa::Avx512, Isa::Avx2, Isa::Simd128, Isa::Portable];

    /// The instruction set named `name` (`avx512`, `avx2`, `simd128`, `portable`).
    pub fn from_name(name: &str) -> Option<Isa> {
        Isa::ALL.into_iter().find(|i| i.name() == name)
    }

    /// Its short name, as [`from_name`](Isa::from_name) reads it.
    pub fn name(self) -> &'static str {
        match self {
            Isa::Avx512 => "avx512",
            Isa::Avx2 => "avx2",
            Isa::Simd128 => "simd128",
            Isa::Portable => "portable",
        }
    }

    /// The best this CPU (or wasm engine) has.
    pub fn detect() -> Isa {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                return Isa::Avx512;
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                return Isa::Avx2;
            }
        }
        if cfg!(all(target_arch = "wasm32", target_feature = "simd128")) {
            return Isa::Simd128;
        }
        Isa::Portable
    }

    /// True when this CPU can run it.
    pub fn available(self) -> bool {
        match self {
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => std::arch::is_x86_feature_detected!("avx512f"),
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => std::arch::is_x86_feature_detected!("avx2"),
            Isa::Simd128 => cfg!(all(target_arch = "wasm32", target_feature = "simd128")),
            Isa::Portable => true,
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }

    /// Runs integrated side by side.
    pub fn lanes(self) -> usize {
        match self {
            Isa::Avx512 => super::lanes::WIDE,
            _ => super::lanes::N,
        }
    }

    /// Its name, e.g. `AVX-512F (8 lanes)`.
    pub fn describe(self) -> String {
        let name = match self {
            Isa::Avx512 => "AVX-512F",
            Isa::Avx2 => "AVX2",
            Isa::Simd128 => "wasm simd128",
            Isa::Portable => "portable",
        };
        format!("{name} ({} lanes)", self.lanes())
    }
}

/// What every group of runs of one scenario shares.
pub(crate) struct Group<'a> {
    /// The signal's ideal increments, made a block at a time.
    pub ideal: &'a IdealIncrements,
    /// The validated noise model, simulation units.
    pub noise: &'a NoiseModel,
    /// Sample interval Δt, s.
    pub dt: f64,
    /// Seed of the runs' random streams.
    pub seed: u64,
    /// Steps k (1..=N) at which θ_k is kept.
    pub curve_steps: &'a [usize],
    /// Misalignment, saturation, quantisation on half-angle increments.
    pub measurement: Option<&'a MeasurementStage>,
    /// The world's vertical in the sensor frame at t = 0 (unit): runs the
    /// `SPLIT` variant, which also measures tilt and heading.
    pub vertical: Option<[f64; 3]>,
}

/// Where the results of a range of runs go: one [`RunMetrics`] per run and
/// `curve_steps.len()` curve values (rad) per run, in run order, and
/// `progress(run-steps done)`; with a vertical, tilt and heading in `split`.
pub(crate) struct Out<'a> {
    pub metrics: &'a mut Vec<RunMetrics>,
    pub curves: &'a mut Vec<f64>,
    pub split: Option<&'a mut SplitRuns>,
    pub progress: &'a mut dyn FnMut(u64),
}

/// Integrates runs `runs` (any run indices, in order) with the
/// instruction set `isa` (which must be available).
pub(crate) fn simulate_on(isa: Isa, p: &Group, runs: &[u64], out: Out) {
    assert!(isa.available(), "{isa:?} is not available on this CPU");
    match isa {
        // SAFETY: the CPU supports AVX-512F, checked just above.
        #[cfg(target_arch = "x86_64")]
        Isa::Avx512 => unsafe { simulate_avx512(p, runs, out) },
        // SAFETY: the CPU supports AVX2, checked just above.
        #[cfg(target_arch = "x86_64")]
        Isa::Avx2 => unsafe { simulate_avx2(p, runs, out) },
        _ => simulate_lanes::<4>(p, runs, out),
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn simulate_avx512(p: &Group, runs: &[u64], out: Out) {
    simulate_lanes::<8>(p, runs, out)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn simulate_avx2(p: &Group, runs: &[u64], out: Out) {
    simulate_lanes::<4>(p, runs, out)
}

/// The runs in waves of at most [`WAVE`], each advanced block by block.
#[inline(always)]
fn simulate_lanes<const L: usize>(p: &Group, runs: &[u64], out: Out) {
    let m = p.curve_steps.len();
    let grow = |c: &mut Vec<f64>| {
        let base = c.len();
        c.resize(base + runs.len() * m, 0.0);
        base
    };
    let base = grow(out.curves);
    // Only with a vertical: the split's curves and where this range's begin.
    let mut split = out.split.map(|s| {
        let (tilt, heading) = (grow(&mut s.tilt_curves), grow(&mut s.heading_curves));
        (s, tilt, heading)
    });
    let n = p.ideal.len() as u64;
    let mut ideal = IdealBlock::new();
    let mut done = 0u64;
    for (w, wave) in runs.chunks(WAVE).enumerate() {
        let span = |b: usize| b + w * WAVE * m..b + (w * WAVE + wave.len()) * m;
        let mut sink = Sink {
            theta: &mut out.curves[span(base)],
            metrics: out.metrics,
            split: split.as_mut().map(|(s, tilt, heading)| SplitSink {
                tilt: &mut s.tilt_curves[span(*tilt)],
                heading: &mut s.heading_curves[span(*heading)],
                tilt_metrics: &mut s.tilt,
                heading_metrics: &mut s.heading,
            }),
        };
        let progress = &mut |steps: u64| (out.progress)(done + steps);
        let sink = &mut sink;
        match (p.measurement.is_some(), sink.split.is_some()) {
            (true, true) => run_wave::<L, true, true>(p, wave, &mut ideal, sink, progress),
            (true, false) => run_wave::<L, true, false>(p, wave, &mut ideal, sink, progress),
            (false, true) => run_wave::<L, false, true>(p, wave, &mut ideal, sink, progress),
            (false, false) => run_wave::<L, false, false>(p, wave, &mut ideal, sink, progress),
        }
        done += wave.len() as u64 * n;
    }
}

/// Where one wave's results go: its rows of θ curve points (`m` per run),
/// the per-run metrics and, with a vertical only, the split's.
struct Sink<'a> {
    theta: &'a mut [f64], // rad
    metrics: &'a mut Vec<RunMetrics>,
    split: Option<SplitSink<'a>>,
}

/// Where one wave's tilt and heading go: rows of curve points as
/// [`Sink::theta`] and the per-run metrics.
struct SplitSink<'a> {
    tilt: &'a mut [f64],    // rad
    heading: &'a mut [f64], // rad
    tilt_metrics: &'a mut Vec<RunMetrics>,
    heading_metrics: &'a mut Vec<RunMetrics>,
}

/// The groups of one wave: as many full groups of `L` as fit, then groups
/// of 4, 2 and 1 (smaller than `L`) for the rest.
struct Wave<const L: usize> {
    full: Vec<GroupRun<L>>,
    four: Option<GroupRun<4>>,
    two: Option<GroupRun<2>>,
    one: Option<GroupRun<1>>,
}

impl<const L: usize> Wave<L> {
    fn new(p: &Group, runs: &[u64]) -> Self {
        let full = runs.len() / L * L;
        let mut row = full;
        let mut part = |size: usize| {
            let rest = runs.len() - row;
            (size < L && rest >= size).then(|| {
                row += size;
                (row - size, &runs[row - size..row])
            })
        };
        let (four, two, one) = (part(4), part(2), part(1));
        Wave {
            full: (0..full / L)
                .map(|g| GroupRun::new(p, &runs[g * L..(g + 1) * L], g * L))
                .collect(),
            four: four.map(|(r, ids)| GroupRun::new(p, ids, r)),
            two: two.map(|(r, ids)| GroupRun::new(p, ids, r)),
            one: one.map(|(r, ids)| GroupRun::new(p, ids, r)),
        }
    }
}

/// Noise of one block for each group size (so a block of the wave's
/// groups shares these buffers), and the normals drawn for it.
struct Buffers<const L: usize> {
    full: Scratch<L>,
    four: Scratch<4>,
    two: Scratch<2>,
    one: Scratch<1>,
}

/// The scratch space of one block of a group of `L` runs: its noise, the
/// normals drawn for it, and its quaternions ([`BlockSteps`]).
type Scratch<const L: usize> = (BlockNoise<L>, LaneNormals<L>, BlockSteps<L>);

impl<const L: usize> Buffers<L> {
    fn new() -> Self {
        fn scratch<const L: usize>() -> Scratch<L> {
            (
                [[[0.0; L]; BLOCK]; 3],
                LaneNormals::default(),
                [[[0.0; L]; 4]; BLOCK],
            )
        }
        Buffers {
            full: scratch(),
            four: scratch(),
            two: scratch(),
            one: scratch(),
        }
    }
}

#[inline(always)]
fn run_wave<const L: usize, const MEASURED: bool, const SPLIT: bool>(
    p: &Group,
    runs: &[u64],
    ideal: &mut IdealBlock,
    sink: &mut Sink,
    progress: &mut dyn FnMut(u64),
) {
    let mut wave = Wave::<L>::new(p, runs);
    // On the stack (≈ 120 KB with the ideal block): the heap holds results only.
    let mut buf = Buffers::<L>::new();
    // The vertical after each step of the block (the SPLIT variant only).
    let mut vertical = p.vertical.filter(|_| SPLIT).map(VerticalTrack::new);
    let (n, m) = (p.ideal.len(), p.curve_steps.len());
    let mut start = 0usize;
    let mut blocks = 0usize;
    while start < n {
        p.ideal.fill(start, ideal);
        if let Some(track) = &mut vertical {
            track.fill(ideal);
        }
        let v = vertical.as_ref().map_or(&[][..], |track| &track.at[..]);
        for g in wave.full.iter_mut() {
            g.advance::<MEASURED, SPLIT>(p, ideal, v, &mut buf.full, sink, m);
        }
        if let Some(g) = &mut wave.four {
            g.advance::<MEASURED, SPLIT>(p, ideal, v, &mut buf.four, sink, m);
        }
        if let Some(g) = &mut wave.two {
            g.advance::<MEASURED, SPLIT>(p, ideal, v, &mut buf.two, sink, m);
        }
        if let Some(g) = &mut wave.one {
            g.advance::<MEASURED, SPLIT>(p, ideal, v, &mut buf.one, sink, m);
        }
        start += ideal.len();
        blocks += 1;
        if blocks.is_multiple_of(REPORT_BLOCKS) || start == n {
            progress((start * runs.len()) as u64);
        }
    }
    for g in wave.full {
        g.finish::<SPLIT>(n, sink);
    }
    if let Some(g) = wave.four {
        g.finish::<SPLIT>(n, sink);
    }
    if let Some(g) = wave.two {
        g.finish::<SPLIT>(n, sink);
    }
    if let Some(g) = wave.one {
        g.finish::<SPLIT>(n, sink);
    }
}

/// Per block, per axis, per sample: (b_rb + a_k)·Δt/2 for every lane (rad)
/// — or, with a measurement stage, the whole measured increment ω̃_kΔt/2 —
/// laid out so one sample of all lanes is one SIMD load.
type BlockNoise<const L: usize> = [[[f64; L]; BLOCK]; 3];

/// Per sample of a block, a quaternion (w, x, y, z) of every lane: first
/// exp(h_k) of the noisy increment, then, in place, δq_k.
type BlockSteps<const L: usize> = [[[f64; L]; 4]; BLOCK];

/// One group of `L` runs in a wave: their noise, their error state and
/// where their curve points go.
struct GroupRun<const L: usize> {
    noise: LaneNoise<L>,
    bias: [[f64; L]; 3], // residual bias per axis and lane, times Δt/2: rad
    state: ErrorState<L>,
    split: Option<SplitState<L>>, // tilt and heading, with a vertical only
    row: usize,                   // the group's first run in the wave (curve rows)
    next: usize,                  // index of the next curve point to keep
}

impl<const L: usize> GroupRun<L> {
    fn new(p: &Group, runs: &[u64], row: usize) -> Self {
        let noise = LaneNoise::<L>::scaled(
            p.noise,
            p.dt,
            p.seed,
            std::array::from_fn(|l| runs[l]),
            0.5 * p.dt,
        );
        let bias = std::array::from_fn(|c| std::array::from_fn(|l| noise.constant_bias()[l][c]));
        GroupRun {
            noise,
            bias,
            state: ErrorState::new(),
            split: p.vertical.map(|_| SplitState::new()),
            row,
            next: 0,
        }
    }

    /// Integrates the block `ideal` (using `add` for its noise; with
    /// `SPLIT`, measuring tilt and heading about the verticals `v`); keeps
    /// the curve points (`m` per run) that fall in it in `sink`. Three
    /// passes over the block: the exponentials of the noisy increments and
    /// the error angles are independent from sample to sample (so the CPU
    /// overlaps many samples), leaving the serial quaternion chain alone in
    /// the middle pass. Each lane does the same operations in the same
    /// order as a sample-by-sample loop would.
    #[inline(always)]
    fn advance<const MEASURED: bool, const SPLIT: bool>(
        &mut self,
        p: &Group,
        ideal: &IdealBlock,
        v: &[[f64; 3]],
        (add, normals, steps): &mut Scratch<L>,
        sink: &mut Sink,
        m: usize,
    ) {
        if MEASURED {
            measure_block(p, &mut self.noise, normals, &self.bias, ideal, add);
        } else if self.noise.varies() {
            additive_block(&mut self.noise, normals, &self.bias, ideal.len(), add);
        } else {
            for c in 0..3 {
                add[c][..ideal.len()].fill(self.bias[c]);
            }
        }
        let len = ideal.len();
        for (i, step) in steps[..len].iter_mut().enumerate() {
            *step = exp_quat(noisy_half_angle::<L, MEASURED>(ideal, add, i)).map(|v| v.0);
        }
        self.state
            .propagate(&mut steps[..len], &ideal.inverse_increments[..len]);
        let rows = self.row * m..(self.row + L) * m;
        // The metrics in locals (registers) through the block; the plain
        // path (no SPLIT) has no split state to carry.
        let (mut state, mut next) = (self.state, self.next);
        let mut split = if SPLIT { self.split } else { None };
        for (i, q) in steps[..len].iter().enumerate() {
            let q = q.map(V);
            state.measure(q);
            if let Some(split) = &mut split {
                split.step(&q, v[i]);
            }
            let k = ideal.start + i + 1;
            if next < m && p.curve_steps[next] == k {
                keep(&mut sink.theta[rows.clone()], m, next, state.theta);
                if let (Some(split), Some(to)) = (&split, &mut sink.split) {
                    keep(&mut to.tilt[rows.clone()], m, next, split.tilt);
                    keep(&mut to.heading[rows.clone()], m, next, split.heading);
                }
                next += 1;
            }
        }
        state.renormalise();
        (self.state, self.next) = (state, next);
        if SPLIT {
            self.split = split;
        }
    }

    /// Appends the group's metrics after `n` steps.
    fn finish<const SPLIT: bool>(&self, n: usize, sink: &mut Sink) {
        self.state.finish(n, sink.metrics);
        if let (true, Some(split), Some(to)) = (SPLIT, &self.split, &mut sink.split) {
            split.finish(n, to.tilt_metrics, to.heading_metrics);
        }
    }
}

/// rows[l·m + j] ← value of lane l, for the `L` runs' rows of `m` points.
#[inline(always)]
fn keep<const L: usize>(rows: &mut [f64], m: usize, j: usize, value: V<L>) {
    for (l, row) in rows.chunks_exact_mut(m).enumerate() {
        row[j] = value.0[l];
    }
}

/// The error quaternion δq of every lane and the running metrics of θ.
#[derive(Clone, Copy)]
struct ErrorState<const L: usize> {
    q: [V<L>; 4], // δq as (w, x, y, z)
    sum_sq: V<L>, // Σθ_k², rad²
    max: V<L>,    // max θ_k, rad
    theta: V<L>,  // θ_k, rad
}

impl<const L: usize> ErrorState<L> {
    #[inline(always)]
    fn new() -> Self {
        let zero = V::splat(0.0);
        ErrorState {
            q: [V::splat(1.0), zero, zero, zero],
            sum_sq: zero,
            max: zero,
            theta: zero,
        }
    }

    /// δq_k ← conj(Δq_ideal,k) ⊗ δq_{k−1} ⊗ Δq_noisy,k for the block's
    /// samples: `steps[k]` holds Δq_noisy,k = exp(h_k) and receives δq_k.
    #[inline(always)]
    fn propagate(&mut self, steps: &mut [[[f64; L]; 4]], inverse_ideal: &[[f64; 4]]) {
        let [mut qw, mut qx, mut qy, mut qz] = self.q;
        for (step, &[cw, cx, cy, cz]) in steps.iter_mut().zip(inverse_ideal) {
            let [nw, nx, ny, nz] = step.map(V);
            // t = δq ⊗ Δq_noisy
            let tw = qw * nw - qx * nx - qy * ny - qz * nz;
            let tx = qw * nx + qx * nw + qy * nz - qz * ny;
            let ty = qw * ny - qx * nz + qy * nw + qz * nx;
            let tz = qw * nz + qx * ny - qy * nx + qz * nw;
            // δq = conj(Δq_ideal) ⊗ t
            qw = cw * tw - cx * tx - cy * ty - cz * tz;
            qx = cw * tx + cx * tw + cy * tz - cz * ty;
            qy = cw * ty - cx * tz + cy * tw + cz * tx;
            qz = cw * tz + cx * ty - cy * tx + cz * tw;
            *step = [qw.0, qx.0, qy.0, qz.0];
        }
        self.q = [qw, qx, qy, qz];
    }

    /// θ_k of δq_k and its metrics (Σθ², max θ).
    #[inline(always)]
    fn measure(&mut self, q: [V<L>; 4]) {
        self.theta = angle(q[0], q[1], q[2], q[3]);
        self.sum_sq = self.sum_sq + self.theta * self.theta;
        self.max = self.max.max(self.theta);
    }

    /// δq ← δq/|δq| (once a block keeps |δq| within 1e-12 of 1).
    #[inline(always)]
    fn renormalise(&mut self) {
        let [qw, qx, qy, qz] = self.q;
        let norm = (qw * qw + qx * qx + qy * qy + qz * qz).sqrt();
        self.q = [qw / norm, qx / norm, qy / norm, qz / norm];
    }

    /// Appends the metrics of every lane after `n` steps.
    fn finish(&self, n: usize, metrics: &mut Vec<RunMetrics>) {
        metrics.extend((0..L).map(|l| RunMetrics {
            rms: (self.sum_sq.0[l] / n as f64).sqrt(),
            last: self.theta.0[l],
            max: self.max.0[l],
        }));
    }
}

/// The noisy half-angle vector of sample `i` of the block, all lanes.
#[inline(always)]
fn noisy_half_angle<const L: usize, const MEASURED: bool>(
    block: &IdealBlock,
    add: &BlockNoise<L>,
    i: usize,
) -> [V<L>; 3] {
    if MEASURED {
        [V(add[0][i]), V(add[1][i]), V(add[2][i])]
    } else {
        let h = block.scaled_half_angles[i];
        [
            h[0] + V(add[0][i]),
            h[1] + V(add[1][i]),
            h[2] + V(add[2][i]),
        ]
    }
}

/// add ← (b_rb + a_k)·Δt/2 for the block's `len` samples.
#[inline(always)]
fn additive_block<const L: usize>(
    noise: &mut LaneNoise<L>,
    normals: &mut LaneNormals<L>,
    bias: &[[f64; L]; 3],
    len: usize,
    add: &mut BlockNoise<L>,
) {
    noise.fill(normals, len, |i, a| {
        for c in 0..3 {
            add[c][i] = (V(bias[c]) + V(a[c])).0;
        }
    });
}

/// add ← ω̃_kΔt/2, the whole measured increment: the measurement stage
/// applied to the true increment and the additive noise of each lane.
#[inline(always)]
fn measure_block<const L: usize>(
    p: &Group,
    noise: &mut LaneNoise<L>,
    normals: &mut LaneNormals<L>,
    bias: &[[f64; L]; 3],
    block: &IdealBlock,
    add: &mut BlockNoise<L>,
) {
    let stage = p
        .measurement
        .expect("MEASURED runs have a measurement stage");
    let mut put = |i: usize, a: [[f64; L]; 3]| {
        for l in 0..L {
            let b = |c: usize| bias[c][l] + a[c][l];
            let m = stage.measure(block.half_angles[i], [b(0), b(1), b(2)]);
            for c in 0..3 {
                add[c][i][l] = m[c];
            }
        }
    };
    if noise.varies() {
        noise.fill(normals, block.len(), put);
    } else {
        (0..block.len()).for_each(|i| put(i, [[0.0; L]; 3]));
    }
}

/// exp(h) = (cos φ, sin φ · h/φ), φ = |h|, per lane.
#[inline(always)]
fn exp_quat<const L: usize>([hx, hy, hz]: [V<L>; 3]) -> [V<L>; 4] {
    let (c, s) = exp_parts(hx * hx + hy * hy + hz * hz);
    [c, s * hx, s * hy, s * hz]
}

/// (cos φ, sin φ / φ) per lane from φ² = |h|²: the Taylor series of
/// [`crate::quat::cos_sinc`] below φ = 1/4, `libm` beyond. Which formula a
/// lane gets depends on that lane's value alone, never on its neighbours,
/// so a run's bits do not depend on the runs it is grouped with.
#[inline(always)]
fn exp_parts<const L: usize>(p2: V<L>) -> (V<L>, V<L>) {
    let mut c = 1.0
        - p2 * (1.0 / 2.0
            - p2 * (1.0 / 24.0
                - p2 * (1.0 / 720.0
                    - p2 * (1.0 / 40320.0 - p2 * (1.0 / 3628800.0 - p2 * (1.0 / 479001600.0))))));
    let mut s = 1.0
        - p2 * (1.0 / 6.0
            - p2 * (1.0 / 120.0
                - p2 * (1.0 / 5040.0 - p2 * (1.0 / 362880.0 - p2 * (1.0 / 39916800.0)))));
    if p2.any_ge(SERIES_HALF_ANGLE * SERIES_HALF_ANGLE) {
        exp_parts_beyond(&p2, &mut c, &mut s);
    }
    (c, s)
}

/// The lanes of [`exp_parts`] beyond the series, by `libm`. Out of line:
/// written in place in the hot loop, the single-lane stores made the
/// compiler split the cosine series into scalar and half-width pieces.
#[cold]
#[inline(never)]
fn exp_parts_beyond<const L: usize>(p2: &V<L>, c: &mut V<L>, s: &mut V<L>) {
    for l in 0..L {
        if p2.0[l] >= SERIES_HALF_ANGLE * SERIES_HALF_ANGLE {
            (c.0[l], s.0[l]) = cos_sinc(p2.0[l]);
        }
    }
}

/// θ = 2·atan2(|vec|, |w|) = 4·atan(t), t = |vec| / (|q| + |w|), per lane.
/// |q| = √(1 + e) is taken as 1 + e/2 (exact to double precision: δq is
/// renormalised every block, so |e| < 1e-12 and e²/8 vanishes). atan t by
/// its series below t = 1/8 (θ < 0.5 rad), by [`atan_sixteenths`] beyond —
/// chosen per lane from that lane's t, as in [`exp_parts`]; a block of
/// steps whose lanes all lie on one side computes only that side.
#[inline(always)]
fn angle<const L: usize>(qw: V<L>, qx: V<L>, qy: V<L>, qz: V<L>) -> V<L> {
    let s2 = qx * qx + qy * qy + qz * qz;
    let aw = qw.abs();
    let norm = 1.0 + 0.5 * ((s2 + aw * aw) - 1.0);
    let t = s2.sqrt() / (norm + aw);
    if !t.any_ge(SERIES_TAN) {
        return 4.0 * atan_series(t);
    }
    let far = 4.0 * atan_sixteenths(t);
    if t.all_ge(SERIES_TAN) {
        return far;
    }
    let near = 4.0 * atan_series(t);
    V(std::array::from_fn(|l| {
        if t.0[l] >= SERIES_TAN {
            far.0[l]
        } else {
            near.0[l]
        }
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::noise::{BiasInstability, NoiseModel, ResidualBias};
    use crate::signal::Signal;
    use crate::sim::Prepared;

    /// Runs `runs` of `p` with `isa`: (metrics, curves).
    fn on(isa: Isa, p: &Prepared, runs: &[u64]) -> (Vec<RunMetrics>, Vec<f64>) {
        let (mut m, mut c) = (vec![], vec![]);
        let out = Out {
            metrics: &mut m,
            curves: &mut c,
            split: None,
            progress: &mut |_| {},
        };
        simulate_on(isa, &p.group(), runs, out);
        (m, c)
    }

    #[test]
    fn a_run_does_not_depend_on_the_runs_beside_it() {
        // A calm run (θ < 0.5 rad: atan series throughout) computed alone and
        // beside runs whose error passes 0.5 rad (the reduced atan in their lanes),
        // in a group of 4 and, where the CPU has AVX-512F, of 8.
        let signal = Signal::constant(nalgebra::Vector3::new(0.0, 0.0, 0.3), 20.0, 128.0).unwrap();
        let noise = NoiseModel {
            residual_bias: Some(ResidualBias::Drawn {
                per_run_sigma: 0.015.into(),
            }),
            ..Default::default()
        };
        let p = Prepared::new(&signal, &noise, 3, 100).unwrap();
        let all = p.simulate(0..64, &mut |_| {});
        let calm: Vec<u64> = (0..64)
            .filter(|&r| all.metrics[r as usize].max < 0.4)
            .collect();
        let wild: Vec<u64> = (0..64)
            .filter(|&r| all.metrics[r as usize].max > 0.6)
            .collect();
        assert!(
            calm.len() >= 2 && wild.len() >= 3,
            "calm {calm:?}, wild {wild:?}"
        );
        let isa = Isa::detect();
        for &r in &calm {
            let beside: Vec<u64> = std::iter::once(r)
                .chain(wild.iter().copied().cycle().take(isa.lanes() - 1))
                .collect();
            for (runs, what) in [
                (&[r, wild[0], wild[1], wild[2]][..], "beside wild runs"),
                (&beside[..], "beside wild runs, a full group"),
                (&[r][..], "alone"),
            ] {
                let (m, c) = on(isa, &p, runs);
                assert_eq!(m[0], all.metrics[r as usize], "run {r} {what}");
                assert_eq!(&c[..100], all.curve(r as usize));
            }
        }
    }

    #[test]
    fn every_instruction_set_gives_the_same_bits() {
        // Rates across every series tier (|ω|Δt/2 below 1/32, below 1/4, beyond)
        // and errors large enough to leave the short atan series; 13 runs make
        // a group of 8 (AVX-512F) or 4, then groups of 4, 1 or 1.
        let omega = (0..3000)
            .map(|k| {
                let t = k as f64 / 128.0;
                nalgebra::Vector3::new(40.0 * (0.3 * t).sin(), 3.0 * (1.1 * t).cos(), 0.2)
            })
            .collect();
        let signal = Signal::from_samples(128.0, omega).unwrap();
        let noise = NoiseModel {
            residual_bias: Some(ResidualBias::Drawn {
                per_run_sigma: 0.01.into(),
            }),
            scale_factor: Some([0.02, -0.01, 0.0].into()),
            white_noise: Some(0.05.into()),
            bias_instability: Some(BiasInstability::RandomWalk { step: 1e-3.into() }),
            ..Default::default()
        };
        let p = Prepared::new(&signal, &noise, 3, 100).unwrap();
        let runs: Vec<u64> = (0..13).collect();
        let portable = on(Isa::Portable, &p, &runs);
        assert!(
            portable.0.iter().any(|m| m.max > 0.5),
            "the test reaches the reduced atan of wide angles"
        );
        for isa in [Isa::Avx2, Isa::Avx512, Isa::Simd128] {
            if !isa.available() {
                println!("SKIP {isa:?}: this CPU has no {}", isa.describe());
                continue;
            }
            assert_eq!(on(isa, &p, &runs), portable, "{isa:?}");
        }
    }
}
