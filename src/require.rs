//! Requirements — the inverse question: for a movement, a time t* and a
//! target ("θ ≤ 5° at 60 s for 95 % of runs"), the largest level of one
//! error type alone that meets it, with its interval, in simulation units
//! and in datasheet units.
//!
//! A [`Knob`] is one error type in one parametrisation (white noise σ per
//! sample; scale factor s; residual bias as the per-axis σ of a bias drawn
//! per run or as |b| along a fixed direction; bias instability as K of a
//! random walk or σ_B of a Gauss–Markov process at τ). f(x) is the
//! `quantile` of the [`Metric`] over runs of the signal (its duration is
//! t*) with the knob at level x. Every evaluation uses the same seed
//! (common random numbers: run r draws the same normals at every x, and
//! its error scales with them), so f is monotone and smooth in x.
//!
//! ```text
//! bracket: x₀, ×10 or ÷10 until f(lo) < target ≤ f(hi)
//! refine:  regula falsi (Illinois) on (ln x, ln f/target), kept a thousandth of
//!          the bracket inside it
//! stop:    deterministic knob (1 run): hi/lo − 1 < 1e-10
//!          random knob: the bracket is narrower than a tenth of the level's
//!          statistical interval (below), or 60 evaluations
//! interval: the quantile's 95 % order-statistic interval [θ_(j), θ_(k)],
//!          j, k = n·q ∓ 1.96·√(n·q·(1−q)), mapped to levels through the
//!          local slope p = d ln f / d ln x: x·(target/θ_(k))^{1/p} …
//!          x·(target/θ_(j))^{1/p}, joined with the bracket
//! ```
//!
//! The datasheet figures come from the core's conversions: the figure is
//! written as a [`GyroSpec`] quantity and converted back with
//! [`GyroSpec::convert`] (so the page's and `spec`'s rules apply) —
//! noise density ND = σ/√fs and ARW; B from σ_B by the spec's
//! Gauss–Markov rule; residual bias σ and the bias-capture time
//! T = (N/σ_rb)² that reaches it for a given noise density (the spec's
//! σ_rb = N/√T); sensitivity error in %.
//!
//! ```
//! use gyrodrift::require::{Knob, Metric, Target, search};
//! use gyrodrift::signal::SignalSource;
//! let signal = SignalSource::Constant { omega: [0.0, 0.0, 2.0].into() }
//!     .build(Some(10.0), Some(100.0)).unwrap();
//! let target = Target { deg: 5.0, at: 10.0, quantile: 0.95, metric: Metric::Final };
//! let r = search(&signal, &Knob::ScaleFactor, &target, 1, 1, &mut |p, n| {
//!     Ok(p.simulate(0..p.effective_runs(n), &mut |_| {}))
//! }).unwrap();
//! let closed = 5f64.to_radians() / (2.0 * 10.0); // θ = s·|ω|·t
//! assert!((r.level / closed - 1.0).abs() < 1e-6);
//! ```

use crate::error::{Error, Result};
use crate::noise::spec::{flicker_floor_factor, BiasCapture, GyroSpec, GAUSS_MARKOV_ADEV_PEAK};
use crate::noise::units::{self, Dimension, Quantity};
use crate::noise::{BiasInstability, NoiseKind, NoiseModel, PerAxis, ResidualBias};
use crate::scenario::{NoiseInput, Part, Scenario};
use crate::signal::{Signal, SignalSource};
use crate::sim::{Prepared, RunSet, Summary};
use crate::stats::descriptive::percentile_sorted;
use serde::{Deserialize, Serialize};

/// θ points kept per run during the search (only the run's metrics are used).
const CURVE_POINTS: usize = 2;
/// z of a two-sided 95 % interval.
const Z95: f64 = 1.959_963_984_540_054;
/// Most simulations one search runs.
const MAX_EVALUATIONS: u32 = 60;
/// Relative width at which a deterministic search stops.
const DETERMINISTIC_TOL: f64 = 1e-10;

/// What is compared with the target.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Metric {
    /// θ at t* (the end of the run).
    #[default]
    Final,
    /// RMS of θ(t) over 0..t*.
    Rms,
}

/// The target: `quantile` of `metric` over runs ≤ `deg` at `at`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Target {
    /// Largest acceptable error, degrees.
    pub deg: f64,
    /// Time t* (the simulated duration), s.
    pub at: f64,
    /// Share of runs that must meet it, fraction in (0, 1).
    pub quantile: f64,
    /// θ at t* or the RMS up to it.
    pub metric: Metric,
}

impl Target {
    /// Checks the target; errors name `target_deg`, `at`, `quantile`.
    pub fn validate(&self) -> Result<()> {
        crate::error::positive("target_deg", self.deg)?;
        crate::error::positive("at", self.at)?;
        if !(self.quantile > 0.0 && self.quantile < 1.0) {
            return Err(Error::param(
                "quantile",
                self.quantile,
                "must be a fraction strictly between 0 and 1 (0.95: 95 % of runs)",
            ));
        }
        Ok(())
    }
}

/// One error type alone, in one parametrisation; the level x is in [`Knob::unit`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Knob {
    /// White noise: per-sample σ on every axis, rad/s.
    WhiteNoise,
    /// Scale factor s on every axis, fraction.
    ScaleFactor,
    /// Residual bias drawn per run: per-axis σ, rad/s (as after a bias capture).
    ResidualBiasDrawn,
    /// Residual bias fixed along `direction` (any length): |b|, rad/s.
    ResidualBiasFixed {
        /// Direction of b in the sensor frame (normalised here).
        direction: [f64; 3],
    },
    /// Bias instability as a random walk: rate random walk K, rad/s/√s.
    RateRandomWalk,
    /// Bias instability as a Gauss–Markov process: σ_B, rad/s, at τ.
    GaussMarkov {
        /// Correlation time τ, s.
        tau: f64,
    },
}

impl Knob {
    /// The paper's error type this knob sets.
    pub fn kind(&self) -> NoiseKind {
        match self {
            Knob::WhiteNoise => NoiseKind::WhiteNoise,
            Knob::ScaleFactor => NoiseKind::ScaleFactor,
            Knob::ResidualBiasDrawn | Knob::ResidualBiasFixed { .. } => NoiseKind::ResidualBias,
            Knob::RateRandomWalk | Knob::GaussMarkov { .. } => NoiseKind::BiasInstability,
        }
    }

    /// The unit of the level (simulation units, as `simulate`'s flags take them).
    pub fn unit(&self) -> &'static str {
        match self {
            Knob::ScaleFactor => "(fraction)",
            Knob::RateRandomWalk => "rad/s/√s",
            _ => "rad/s",
        }
    }

    /// What the level is, in words.
    pub fn describe(&self) -> String {
        match self {
            Knob::WhiteNoise => "white noise σ per sample, every axis".into(),
            Knob::ScaleFactor => "scale factor s, every axis".into(),
            Knob::ResidualBiasDrawn => "residual bias drawn per run, σ per axis".into(),
            Knob::ResidualBiasFixed { direction: d } => {
                format!("residual bias |b| along ({}, {}, {})", d[0], d[1], d[2])
            }
            Knob::RateRandomWalk => "bias instability: rate random walk K, every axis".into(),
            Knob::GaussMarkov { tau } => {
                format!("bias instability: Gauss–Markov σ_B at τ = {tau} s, every axis")
            }
        }
    }

    /// Checks the knob's own parameters (direction, τ).
    pub fn validate(&self) -> Result<()> {
        match self {
            Knob::ResidualBiasFixed { direction: d } => {
                let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                if !(n.is_finite() && n > 0.0) {
                    return Err(Error::param(
                        "rb_direction",
                        format!("{d:?}"),
                        "must be a non-zero, finite direction X,Y,Z",
                    ));
                }
                Ok(())
            }
            Knob::GaussMarkov { tau } => crate::error::positive("tau", *tau),
            _ => Ok(()),
        }
    }

    /// The noise model with this knob at level `x` and nothing else.
    pub fn model(&self, x: f64) -> NoiseModel {
        let all = PerAxis([x; 3]);
        let mut m = NoiseModel::default();
        match self {
            Knob::WhiteNoise => m.white_noise = Some(all),
            Knob::ScaleFactor => m.scale_factor = Some(all),
            Knob::ResidualBiasDrawn => {
                m.residual_bias = Some(ResidualBias::Drawn { per_run_sigma: all })
            }
            Knob::ResidualBiasFixed { direction: d } => {
                let v = nalgebra::Vector3::from(*d);
                m.residual_bias = Some(ResidualBias::Fixed(v * (x / v.norm())));
            }
            Knob::RateRandomWalk => {
                m.bias_instability = Some(BiasInstability::RateRandomWalk { k: all })
            }
            Knob::GaussMarkov { tau } => {
                m.bias_instability = Some(BiasInstability::GaussMarkov {
                    sigma: all,
                    tau: *tau,
                })
            }
        }
        m
    }

    /// This knob's level in `model` (the largest axis): 0 when the model
    /// lacks this error type; None when it holds it in another
    /// parametrisation (drawn versus fixed bias, random walk versus
    /// Gauss–Markov, another τ).
    pub fn level_in(&self, model: &NoiseModel) -> Option<f64> {
        let max = |p: &PerAxis| p.0.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let present = model.components().iter().any(|(k, _)| *k == self.kind());
        if !present {
            return Some(0.0);
        }
        match (self, model) {
            (
                Knob::WhiteNoise,
                NoiseModel {
                    white_noise: Some(s),
                    ..
                },
            ) => Some(max(s)),
            (
                Knob::ScaleFactor,
                NoiseModel {
                    scale_factor: Some(s),
                    ..
                },
            ) => Some(max(s)),
            (
                Knob::ResidualBiasDrawn,
                NoiseModel {
                    residual_bias: Some(ResidualBias::Drawn { per_run_sigma }),
                    ..
                },
            ) => Some(max(per_run_sigma)),
            (
                Knob::ResidualBiasFixed { .. },
                NoiseModel {
                    residual_bias: Some(ResidualBias::Fixed(b)),
                    ..
                },
            ) => Some(b.norm()),
            (
                Knob::RateRandomWalk,
                NoiseModel {
                    bias_instability: Some(BiasInstability::RateRandomWalk { k }),
                    ..
                },
            ) => Some(max(k)),
            (
                Knob::GaussMarkov { tau },
                NoiseModel {
                    bias_instability: Some(BiasInstability::GaussMarkov { sigma, tau: t }),
                    ..
                },
            ) if t == tau => Some(max(sigma)),
            _ => None,
        }
    }

    /// A first level to try, in [`Knob::unit`]: the deterministic small-angle
    /// answer for a typical |ω| of 1 rad/s, for white noise and the bias
    /// instabilities the same in their units (the bracket widens from it).
    fn start(&self, target: &Target, fs: f64) -> f64 {
        let rad = target.deg.to_radians();
        let t = target.at;
        match self {
            Knob::WhiteNoise => rad / (3.0 * (t / fs).sqrt()),
            Knob::RateRandomWalk => rad / t.powf(1.5),
            _ => rad / t,
        }
    }

    /// Largest level the core accepts, in [`Knob::unit`].
    fn max_level(&self) -> f64 {
        match self {
            Knob::ScaleFactor => crate::noise::MAX_SCALE_FACTOR,
            _ => crate::noise::MAX_NOISE,
        }
    }
}

/// The knob that searches `kind`: a residual bias drawn per run, or fixed
/// along `rb_direction`; a bias instability as Gauss–Markov σ_B at `tau`
/// (s), or as a random walk K when `random_walk`.
///
/// ```
/// use gyrodrift::noise::NoiseKind;
/// use gyrodrift::require::{knob_for, Knob};
/// assert_eq!(knob_for(NoiseKind::BiasInstability, None, false, 100.0), Knob::GaussMarkov { tau: 100.0 });
/// ```
pub fn knob_for(
    kind: NoiseKind,
    rb_direction: Option<[f64; 3]>,
    random_walk: bool,
    tau: f64,
) -> Knob {
    match kind {
        NoiseKind::WhiteNoise => Knob::WhiteNoise,
        NoiseKind::ScaleFactor => Knob::ScaleFactor,
        NoiseKind::ResidualBias => match rb_direction {
            Some(direction) => Knob::ResidualBiasFixed { direction },
            None => Knob::ResidualBiasDrawn,
        },
        NoiseKind::BiasInstability if random_walk => Knob::RateRandomWalk,
        NoiseKind::BiasInstability => Knob::GaussMarkov { tau },
    }
}

/// One datasheet figure of a requirement: the value at the level and at
/// the ends of its interval, in `unit`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Figure {
    /// At the level, in `unit`.
    pub value: f64,
    /// At the interval's ends, in `unit` (low, high).
    pub interval: [f64; 2],
    /// The unit (`°/s/√Hz`, `°/√h`, `°/h`, `°/h/√h`, `°/s`, `%`, `s`).
    pub unit: String,
}

/// The answer for one knob.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Requirement {
    /// The knob searched.
    pub knob: Knob,
    /// The largest level that meets the target, in `unit`.
    pub level: f64,
    /// Its 95 % interval (Monte Carlo and bracket), in `unit`.
    pub interval: [f64; 2],
    /// The level's unit (simulation units).
    pub unit: String,
    /// The metric's quantile at the level, degrees.
    pub value_deg: f64,
    /// Its 95 % order-statistic interval at the level, degrees.
    pub value_interval_deg: [f64; 2],
    /// Runs per evaluation (1 for a deterministic knob).
    pub runs: u64,
    /// Simulations run.
    pub evaluations: u32,
    /// The level in datasheet units, by figure name.
    pub datasheet: std::collections::BTreeMap<String, Figure>,
}

/// One evaluation: the quantile and its order-statistic interval, degrees.
#[derive(Debug, Clone, Copy)]
struct Point {
    x: f64,
    value: f64,
    lo: f64,
    hi: f64,
}

/// The quantile `q` of `values` (rad; sorted here) and its 95 %
/// order-statistic interval, degrees.
fn quantile_with_interval(mut values: Vec<f64>, q: f64) -> (f64, f64, f64) {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    let value = percentile_sorted(&values, q * 100.0).to_degrees();
    let nf = n as f64;
    let half = Z95 * (nf * q * (1.0 - q)).sqrt();
    let at = |r: f64| values[(r.max(1.0).min(nf) as usize) - 1].to_degrees();
    (
        value,
        at((nf * q - half).floor()),
        at((nf * q + half).ceil()),
    )
}

/// Runs `runs` runs (of `Prepared`) and returns their results: the caller
/// picks threads or workers; results must not depend on the split.
pub type Runner<'a> = dyn FnMut(&Prepared, u64) -> Result<RunSet> + 'a;

struct Search<'a, 'b> {
    signal: &'a Signal,
    knob: &'a Knob,
    target: &'a Target,
    runs: u64,
    seed: u64,
    run: &'a mut Runner<'b>,
    evaluations: u32,
}

impl Search<'_, '_> {
    fn eval(&mut self, x: f64) -> Result<Point> {
        self.evaluations += 1;
        let p = Prepared::new(self.signal, &self.knob.model(x), self.seed, CURVE_POINTS)?;
        let set = (self.run)(&p, self.runs)?;
        let metric = metric_values(&set, self.target.metric);
        let (value, lo, hi) = quantile_with_interval(metric, self.target.quantile);
        Ok(Point { x, value, lo, hi })
    }

    /// lo, hi with f(lo) < target ≤ f(hi).
    fn bracket(&mut self) -> Result<(Point, Point)> {
        let fs = self.signal.fs();
        let max = self.knob.max_level();
        let x0 = self.knob.start(self.target, fs).min(max);
        let mut p = self.eval(x0)?;
        let goal = self.target.deg;
        if p.value < goal {
            loop {
                let x = (p.x * 10.0).min(max);
                let q = self.eval(x)?;
                if q.value >= goal {
                    return Ok((p, q));
                }
                if x >= max {
                    return Err(Error::param("target_deg", goal, format!(
                        "is met even at the largest {} the core accepts ({max:e} {}): this error type alone never reaches it on this movement",
                        self.knob.describe(), self.knob.unit())));
                }
                p = q;
            }
        }
        loop {
            let x = p.x / 10.0;
            let q = self.eval(x)?;
            if q.value < goal {
                return Ok((q, p));
            }
            if x < x0 * 1e-15 {
                return Err(Error::param(
                    "target_deg",
                    goal,
                    format!(
                    "is not met even at {x:e} {} of {}: is the target too small for this movement?",
                    self.knob.unit(), self.knob.describe()),
                ));
            }
            p = q;
        }
    }

    /// ln(f/target) of a point; −∞ for f = 0.
    fn g(&self, p: &Point) -> f64 {
        (p.value / self.target.deg).ln()
    }

    fn done(&self, lo: &Point, hi: &Point) -> bool {
        let width = (hi.x / lo.x).ln();
        if self.runs == 1 {
            return width < DETERMINISTIC_TOL;
        }
        let slope = slope(lo, hi);
        let stat = ((hi.hi / hi.lo).ln() + (lo.hi / lo.lo).ln()) / 2.0 / slope;
        width < 0.1 * stat || self.evaluations >= MAX_EVALUATIONS
    }

    /// Regula falsi (Illinois) in (ln x, ln f/target); the secant point is
    /// kept a thousandth of the bracket inside it, so a secant that lands
    /// on the root is followed by a bracket a thousand times narrower.
    fn refine(&mut self, mut lo: Point, mut hi: Point) -> Result<(Point, Point)> {
        let (mut glo_w, mut ghi_w) = (self.g(&lo), self.g(&hi));
        let mut side = 0i8;
        while !self.done(&lo, &hi) {
            if self.evaluations >= MAX_EVALUATIONS {
                break;
            }
            let (a, b) = (lo.x.ln(), hi.x.ln());
            let mut t = if glo_w.is_finite() {
                a + (b - a) * (-glo_w) / (ghi_w - glo_w)
            } else {
                (a + b) / 2.0
            };
            let margin = 1e-3 * (b - a);
            t = if t.is_finite() {
                t.clamp(a + margin, b - margin)
            } else {
                (a + b) / 2.0
            };
            let p = self.eval(t.exp())?;
            if p.value < self.target.deg {
                lo = p;
                glo_w = self.g(&p);
                if side == -1 {
                    ghi_w /= 2.0;
                }
                side = -1;
            } else {
                hi = p;
                ghi_w = self.g(&p);
                if side == 1 {
                    glo_w /= 2.0;
                }
                side = 1;
            }
        }
        Ok((lo, hi))
    }
}

/// d ln f / d ln x between two points (1 when it cannot be measured).
fn slope(lo: &Point, hi: &Point) -> f64 {
    let p = (hi.value / lo.value).ln() / (hi.x / lo.x).ln();
    if p.is_finite() && p > 0.0 {
        p
    } else {
        1.0
    }
}

/// The largest level of `knob` alone that meets `target` on `signal`
/// (whose duration is the target's time), `runs` runs per evaluation from
/// `seed`, simulated by `run`.
pub fn search(
    signal: &Signal,
    knob: &Knob,
    target: &Target,
    runs: u64,
    seed: u64,
    run: &mut Runner<'_>,
) -> Result<Requirement> {
    target.validate()?;
    knob.validate()?;
    let runs = knob.model(1.0).effective_runs(runs);
    let mut s = Search {
        signal,
        knob,
        target,
        runs,
        seed,
        run,
        evaluations: 0,
    };
    let (lo, hi) = s.bracket()?;
    let (lo, hi) = s.refine(lo, hi)?;
    let p = slope(&lo, &hi);
    let level = (lo.x.ln() + (hi.x / lo.x).ln() * (-s.g(&lo)) / (s.g(&hi) - s.g(&lo))).exp();
    let level = if level.is_finite() && level >= lo.x && level <= hi.x {
        level
    } else {
        (lo.x * hi.x).sqrt()
    };
    let at = s.eval(level)?;
    let goal = target.deg;
    let interval = [
        (level * (goal / at.hi).powf(1.0 / p)).min(lo.x),
        (level * (goal / at.lo).powf(1.0 / p)).max(hi.x),
    ];
    Ok(Requirement {
        knob: knob.clone(),
        level,
        interval,
        unit: knob.unit().into(),
        value_deg: at.value,
        value_interval_deg: [at.lo, at.hi],
        runs,
        evaluations: s.evaluations,
        datasheet: datasheet(knob, level, interval, signal.fs(), None)?,
    })
}

/// `si` (in `unit`'s SI unit) expressed in `unit`, by the core's unit parser.
fn in_unit(si: f64, unit: &str, dim: Dimension) -> f64 {
    let one = units::convert(1.0, unit, &[dim]).expect("a unit the core knows");
    si / one.si
}

/// The datasheet figures of `knob` at each of `levels`, by name:
/// (figure, value in unit, unit).
fn figures(
    knob: &Knob,
    x: f64,
    fs: f64,
    density: Option<f64>,
) -> Result<Vec<(&'static str, f64, &'static str)>> {
    Ok(match knob {
        Knob::WhiteNoise => {
            let nd = in_unit(x / fs.sqrt(), "°/s/√Hz", Dimension::NoiseDensity);
            let spec = GyroSpec {
                noise_density: Some(Quantity::new(nd, "°/s/√Hz")),
                ..Default::default()
            };
            let arw = spec.convert(fs)?.arw_deg_rt_h().unwrap_or(f64::NAN);
            vec![
                ("noise_density", nd, "°/s/√Hz"),
                ("angle_random_walk", arw, "°/√h"),
            ]
        }
        Knob::ScaleFactor => vec![(
            "sensitivity_error",
            in_unit(x, "%", Dimension::Fraction),
            "%",
        )],
        Knob::ResidualBiasDrawn => {
            let mut v = vec![(
                "residual_bias_sigma",
                in_unit(x, "°/s", Dimension::Rate),
                "°/s",
            )];
            if let Some(n) = density {
                v.push(("bias_capture_time", capture_time(n, x, fs)?, "s"));
            }
            v
        }
        Knob::ResidualBiasFixed { .. } => {
            vec![("residual_bias", in_unit(x, "°/s", Dimension::Rate), "°/s")]
        }
        Knob::RateRandomWalk => vec![(
            "rate_random_walk",
            in_unit(x, "°/h/√h", Dimension::RateRandomWalk),
            "°/h/√h",
        )],
        Knob::GaussMarkov { .. } => {
            let b = x * GAUSS_MARKOV_ADEV_PEAK / flicker_floor_factor();
            vec![(
                "bias_instability",
                in_unit(b, "°/h", Dimension::Rate),
                "°/h",
            )]
        }
    })
}

/// The bias-capture time (s) whose residual bias has per-axis σ `sigma_rb`
/// (rad/s) for a gyro of noise density `density` (rad/s/√Hz, two-sided):
/// T = (N/σ_rb)², checked against the spec's own rule σ_rb = N/√T.
fn capture_time(density: f64, sigma_rb: f64, fs: f64) -> Result<f64> {
    let t = (density / sigma_rb).powi(2);
    let spec = GyroSpec {
        noise_density: Some(Quantity::new(density, "rad/s/√Hz")),
        bias_capture: Some(BiasCapture {
            samples: None,
            duration: Some(Quantity::new(t, "s")),
        }),
        ..Default::default()
    };
    let model = spec.convert(fs)?.model;
    debug_assert!(matches!(model.residual_bias,
        Some(ResidualBias::Drawn { per_run_sigma }) if (per_run_sigma.0[0] / sigma_rb - 1.0).abs() < 1e-9));
    Ok(t)
}

/// The datasheet figures at the level and at the interval's ends;
/// `density` (rad/s/√Hz) adds the bias-capture time of a drawn residual bias.
pub fn datasheet(
    knob: &Knob,
    level: f64,
    interval: [f64; 2],
    fs: f64,
    density: Option<f64>,
) -> Result<std::collections::BTreeMap<String, Figure>> {
    let at = figures(knob, level, fs, density)?;
    let lo = figures(knob, interval[0], fs, density)?;
    let hi = figures(knob, interval[1], fs, density)?;
    Ok(at
        .into_iter()
        .zip(lo.into_iter().zip(hi))
        .map(|((name, value, unit), ((_, a, _), (_, b, _)))| {
            (
                name.to_string(),
                Figure {
                    value,
                    interval: [a.min(b), a.max(b)],
                    unit: unit.into(),
                },
            )
        })
        .collect())
}

/// The first `at` seconds of `signal` when it is longer (a recording;
/// a synthetic signal is made for the target's time and comes back as
/// None), an error naming `at` when it is shorter by more than a sample.
pub fn until(signal: &Signal, at: f64) -> Result<Option<Signal>> {
    let n = (at * signal.fs()).round() as usize;
    if n > signal.len() {
        return Err(Error::param(
            "at",
            at,
            format!(
                "is beyond the signal's {} s ({} samples at {} Hz)",
                signal.duration(),
                signal.len(),
                signal.fs()
            ),
        ));
    }
    if n == signal.len() {
        return Ok(None);
    }
    Signal::from_samples(signal.fs(), signal.samples()[..n.max(1)].to_vec()).map(Some)
}

/// The `quantile` of `target`'s metric over `runs` runs of `model` on
/// `signal` from `seed`, with its 95 % order-statistic interval, degrees
/// (value, low, high): the device's combined error in the same terms as
/// the search.
pub fn evaluate(
    signal: &Signal,
    model: &NoiseModel,
    target: &Target,
    runs: u64,
    seed: u64,
    run: &mut Runner<'_>,
) -> Result<[f64; 3]> {
    target.validate()?;
    let p = Prepared::new(signal, model, seed, CURVE_POINTS)?;
    let set = run(&p, p.effective_runs(runs))?;
    Ok(in_target_terms(&set, target))
}

/// The movement of `sc` for a target at `at` (s), without noise: its
/// scenario lasting `at` and its signal ([`lasting`]).
pub fn movement(sc: &Scenario, at: f64) -> Result<(Scenario, Signal)> {
    let plain = Scenario {
        noise: NoiseInput::default(),
        duration: Some(at),
        vertical: None,
        ..sc.clone()
    };
    plain.validate()?;
    lasting(plain, at)
}

/// `sc` lasting `at` (s) and its signal. A recording longer than `at` is
/// cut to its first `at` seconds and carried as samples (so a device's
/// parts run on the same samples); one shorter is an error naming `at`
/// ([`until`]). The requirements' movement and the page's device
/// comparison at t both come from here.
pub fn lasting(mut sc: Scenario, at: f64) -> Result<(Scenario, Signal)> {
    sc.duration = Some(at);
    let mut signal = sc.build_signal()?;
    if let Some(first) = until(&signal, at)? {
        sc.signal = SignalSource::Samples {
            fs: first.fs(),
            omega: first.samples().to_vec(),
            stride_average: false,
        };
        signal = first;
    }
    Ok((sc, signal))
}

/// The noise density (rad/s/√Hz) of `model`'s white noise at `fs` (Hz),
/// its largest axis: what a bias-capture time is given for by default.
pub fn noise_density(model: &NoiseModel, fs: f64) -> Option<f64> {
    model
        .white_noise
        .map(|s| s.0.iter().fold(0.0f64, |a, v| a.max(*v)) / fs.sqrt())
}

/// The advice for the device of `sc` (its noise; the movement's scenario
/// and `signal` from [`movement`]) given the requirements `reqs`: each
/// part of its breakdown simulated once by `run`, the types alone for the
/// shares, the combined part and the measurement stage alone in the
/// target's terms (the same runs as [`evaluate`] of the model and of the
/// stage: same seed, same signal, so the same bits).
pub fn device_advice(
    sc: &Scenario,
    signal: &Signal,
    reqs: &[Requirement],
    target: &Target,
    run: &mut Runner<'_>,
) -> Result<Advice> {
    target.validate()?;
    let model = sc.noise_model(signal.fs())?;
    let mut parts: Vec<(Part, Summary)> = Vec::new();
    let mut at_target: Vec<[f64; 3]> = Vec::new();
    for (kind, part) in sc.breakdown()? {
        let p = part.prepare_with(signal)?;
        let set = run(&p, p.effective_runs(part.runs))?;
        at_target.push(in_target_terms(&set, target));
        parts.push((kind, p.summarize(&set)));
    }
    let refs: Vec<(Part, &Summary)> = parts.iter().map(|(k, s)| (*k, s)).collect();
    let shares = crate::answer::headline(&refs, &model.measurement_stage_names())
        .map(|h| h.shares)
        .unwrap_or_default();
    // The combined part is the last (a lone type is its own combined); a
    // model with only a stage has no `ms` part: its combined is the stage.
    let combined = *at_target.last().expect("a breakdown has a part");
    let measurement = model.has_measurement_stage().then(|| {
        let i = parts.iter().position(|(k, _)| *k == Part::MeasurementStage);
        i.map_or(combined, |i| at_target[i])[0]
    });
    Ok(advise(&model, combined, measurement, &shares, reqs, target))
}

/// The target's quantile of `set`'s runs (final θ or RMS) and its 95 %
/// order-statistic interval, degrees.
fn in_target_terms(set: &RunSet, target: &Target) -> [f64; 3] {
    let (value, lo, hi) =
        quantile_with_interval(metric_values(set, target.metric), target.quantile);
    [value, lo, hi]
}

fn metric_values(set: &RunSet, metric: Metric) -> Vec<f64> {
    set.metrics
        .iter()
        .map(|m| match metric {
            Metric::Final => m.last,
            Metric::Rms => m.rms,
        })
        .collect()
}

/// For a device: how its level of one type compares with the requirement.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KindAdvice {
    /// The error type.
    pub kind: NoiseKind,
    /// Its mean-square share of the device's combined final error, fraction (0–1).
    pub share: f64,
    /// The device's level in the knob's parametrisation, in the knob's unit
    /// (None: the device has this type in another parametrisation or not at all).
    pub device_level: Option<f64>,
    /// The largest level that meets the target alone, in the knob's unit.
    pub required_level: f64,
    /// device_level / required_level: the factor by which the figure must
    /// shrink for this type alone to meet the target (≤ 1: it does).
    pub factor: Option<f64>,
}

/// What a device needs to meet a target.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Advice {
    /// The device's combined error at the target's quantile, degrees.
    pub value_deg: f64,
    /// Its 95 % order-statistic interval, degrees.
    pub value_interval_deg: [f64; 2],
    /// True when the combined error meets the target.
    pub meets: bool,
    /// The quantile with only the device's misalignment, saturation and
    /// quantisation (none of the four types), degrees; None when it has
    /// none. Above the target, no level of the four types meets it.
    pub measurement_deg: Option<f64>,
    /// Each searched type, largest share first.
    pub kinds: Vec<KindAdvice>,
    /// The figure to improve first, None when the device meets the
    /// target: the type furthest beyond what meets the target alone (the
    /// largest factor > 1); else None when the measurement stage alone
    /// misses it (`measurement_deg`: misalignment, saturation or
    /// quantisation come first); else the largest share.
    pub improve_first: Option<NoiseKind>,
    /// By how much: that type's factor (its level must shrink by it for
    /// the type alone to meet the target); None without a factor > 1.
    pub improve_by: Option<f64>,
}

/// The advice for a device of noise `model` whose combined error is
/// `combined` (from [`evaluate`]), whose measurement stage alone gives
/// `measurement_deg` and whose types' shares are `shares`
/// ([`crate::answer::Headline::shares`]), given the requirements `reqs`.
pub fn advise(
    model: &NoiseModel,
    combined: [f64; 3],
    measurement_deg: Option<f64>,
    shares: &[crate::answer::Share],
    reqs: &[Requirement],
    target: &Target,
) -> Advice {
    let mut kinds: Vec<KindAdvice> = reqs
        .iter()
        .map(|r| {
            let device_level = r.knob.level_in(model);
            KindAdvice {
                kind: r.knob.kind(),
                share: shares
                    .iter()
                    .find(|s| s.kind == r.knob.kind())
                    .map_or(0.0, |s| s.share),
                device_level,
                required_level: r.level,
                factor: device_level.map(|d| d / r.level),
            }
        })
        .collect();
    kinds.sort_by(|a, b| b.share.total_cmp(&a.share));
    let meets = combined[0] <= target.deg;
    let worst = kinds
        .iter()
        .filter(|k| k.factor.is_some_and(|f| f > 1.0))
        .max_by(|a, b| a.factor.unwrap_or(0.0).total_cmp(&b.factor.unwrap_or(0.0)));
    let (improve_first, improve_by) = match (meets, worst) {
        (true, _) => (None, None),
        (false, Some(k)) => (Some(k.kind), k.factor),
        (false, None) if measurement_deg.is_some_and(|m| m > target.deg) => (None, None),
        (false, None) => (kinds.first().map(|k| k.kind), None),
    };
    Advice {
        value_deg: combined[0],
        value_interval_deg: [combined[1], combined[2]],
        meets,
        measurement_deg,
        kinds,
        improve_first,
        improve_by,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn order_statistic_interval_brackets_the_quantile() {
        let v: Vec<f64> = (1..=1000).map(|i| (i as f64).to_radians()).collect();
        let (q, lo, hi) = quantile_with_interval(v, 0.95);
        assert!((q - 950.05).abs() < 1e-9, "{q}");
        // n q = 950, half = 1.96·√(47.5) = 13.5: ranks 936 and 964
        assert!(
            (lo - 936.0).abs() < 1e-9 && (hi - 964.0).abs() < 1e-9,
            "{lo} {hi}"
        );
    }

    #[test]
    fn gauss_markov_figure_reads_back_through_the_spec() {
        let knob = Knob::GaussMarkov { tau: 100.0 };
        let f = figures(&knob, 1e-4, 100.0, None).unwrap();
        let spec = GyroSpec {
            bias_instability: Some(Quantity::new(f[0].1, "°/h")),
            correlation_time: Some(Quantity::new(100.0, "s")),
            ..Default::default()
        };
        let m = spec.convert(100.0).unwrap().model;
        let sigma = knob.level_in(&m).unwrap();
        assert!((sigma / 1e-4 - 1.0).abs() < 1e-12, "{sigma}");
    }
}
