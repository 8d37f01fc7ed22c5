//! N, B and K read off an Allan deviation, each with its interval and the
//! τ range it was read on, and the warnings a user needs to trust them.
//!
//! The Allan variance of independent noises adds (IEEE Std 952 Annex C):
//!
//! ```text
//! σ²(τ) = 3Q²/τ² + N²/τ + B_f² + K²τ/3            quantisation, white, flicker floor, random walk
//!    or = 3Q²/τ² + N²/τ + σ_B²·g(τ/T_c)           … a Gauss–Markov bias instead of floor and walk
//! g(x) = (2/x)[1 − (3 − 4e^{−x} + e^{−2x})/(2x)]   (peaks at 0.61736² at x = 1.8926)
//! ```
//!
//! 1. The model: the coefficients ≥ 0 by weighted least squares in σ²
//!    (every subset of the terms; weights edf/(2σ²_model²), iterated), the
//!    Q term only where the shortest τ is identified as phase noise. The
//!    Gauss–Markov form (T_c on a quarter-octave grid whose peak has an
//!    octave of points after it) replaces the floor and walk when it fits
//!    clearly better (χ² lower by [`GM_MARGIN`]): its rise is not a rate
//!    random walk, the curve falls again after it.
//! 2. Leading points below the white-noise line (outside their 95 %
//!    interval and by more than 5 %) are band-limited or filtered data:
//!    dropped, with a warning, and the model fitted again. Where the
//!    model has no white-noise line there (a filter over white noise is a
//!    Gauss–Markov process of correlation time a few samples, and fits as
//!    one), the shape says it: a first octave rising above −½ that bends
//!    down after it (`band.rs`, its rule and false-alarm probability).
//! 3. Each coefficient from the τ range where its term is at least half
//!    of σ²: each point there gives c_i = (σ̂²_i − the other terms)/basis_i,
//!    and the points are combined by generalized least squares with the
//!    full covariance of the overlapping estimates across τ under the
//!    fitted mixture of noises (`covariance.rs`: exact for sampled white
//!    and random-walk noise; adjacent octaves of a random walk are
//!    correlated by 0.89, so they are far from independent, and a point
//!    where two noises mix has the degrees of freedom of the mixture).
//!    Relative to c², Cov(c_i, c_k) = Cov(σ̂²_i, σ̂²_k)/(σ²_i σ²_k share_i share_k).
//!    The combination's variance gives its edf ν, and the interval is
//!    [ĉν/χ²_{0.975}(ν), ĉν/χ²_{0.025}(ν)] — 95 %, for the coefficient as
//!    a χ² variable with the edf of its τ range, the other terms held at
//!    their fitted values. Steps 1–3 are repeated three times. This is
//!    the interval of the linear estimator itself, where a parametric
//!    bootstrap (simulate the fitted model, refit) would estimate the same
//!    spread by Monte Carlo at hundreds of refits' cost. On white noise
//!    the combination reaches the edf of the sample variance (≈ the sample
//!    count: N of 2 h at 100 Hz to ±0.083 % at 1 σ, the spread of N̂ over
//!    30 seeds 0.087 %).
//! 4. B only where the floor's range has two points or more whose values
//!    c_i agree within their 95 % intervals (a flat part) and its interval
//!    excludes 0; otherwise "no flicker floor found" with the largest B the
//!    curve allows. B = floor / 0.664 (the flicker bias instability,
//!    √(2 ln 2/π) = 0.664) is what "use this spec" takes; the floor itself
//!    (the ADEV minimum datasheets quote) is reported beside it.
//! 5. A coefficient whose interval spans more than [`RESOLVED_RATIO`] is
//!    poorly resolved, one with no range is not resolved: the warning says
//!    at which τ it dominates and how long a recording resolves it.
//!
//! ```
//! use gyrodrift::allan::oadev;
//! use rand::SeedableRng;
//! use rand_distr::{Distribution, Normal};
//! let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(2);
//! let (fs, sigma) = (100.0, 0.01); // white rate noise, rad/s per sample
//! let y: Vec<f64> = (0..200_000).map(|_| Normal::new(0.0, sigma).unwrap().sample(&mut rng)).collect();
//! let fit = oadev(&y, fs, 0.683).unwrap().fit();
//! let n = fit.n.unwrap();
//! let truth = sigma / fs.sqrt(); // rad/√s
//! assert!(n.interval[0] <= truth && truth <= n.interval[1]);
//! assert!(fit.k.is_none() && fit.b.is_none());
//! ```

use super::band;
use super::covariance::{Covariances, Noise};
use super::{chi_square_quantile, AllanPoint, Warning, WarningKind};
use crate::noise::spec::{flicker_floor_factor, GyroSpec, GAUSS_MARKOV_ADEV_PEAK};
use crate::noise::units::Quantity;
use serde::{Deserialize, Serialize};

/// Two-sided confidence of the fitted coefficients' intervals.
pub const FIT_CONFIDENCE: f64 = 0.95;
/// A coefficient is read where its term is at least this share of σ².
const DOMINANT: f64 = 0.5;
/// A coefficient whose interval's ends differ by more than this factor
/// (≈ ±40 % about its value) is poorly resolved: K of 2 h of
/// N = 0.3 °/√h, K = 20 °/h/√h spans 1.55–1.9 on 54 of 60 fits, of 30 min 2.3 or more on all.
pub const RESOLVED_RATIO: f64 = 2.0;
/// How much lower the Gauss–Markov model's χ² must be to replace flicker and random walk.
pub const GM_MARGIN: f64 = 10.0;
/// Where the Gauss–Markov Allan deviation peaks, in units of its correlation time.
const GM_PEAK_AT: f64 = 1.8926;
const RAD_TO_DEG: f64 = 180.0 / core::f64::consts::PI;

/// A fitted noise coefficient.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Coefficient {
    /// Value in SI units (`unit`).
    pub value: f64,
    /// SI unit.
    pub unit: String,
    /// Value in datasheet units (`datasheet_unit`).
    pub datasheet: f64,
    /// Datasheet unit.
    pub datasheet_unit: String,
    /// Its interval at [`FIT_CONFIDENCE`], SI units.
    pub interval: [f64; 2],
    /// The interval in datasheet units.
    pub datasheet_interval: [f64; 2],
    /// The τ range (s) of the points the value was read on.
    pub tau_range: [f64; 2],
    /// Effective degrees of freedom of the value (of its square, a χ² variable).
    pub edf: f64,
}

/// What the bias instability was read from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum BiasModel {
    /// A flicker floor: a flat part of the curve.
    Flicker,
    /// A first-order Gauss–Markov bias: the curve rises as +½, peaks and falls as −½.
    GaussMarkov {
        /// Its correlation time, s (the peak is at 1.8926 of it).
        correlation_time: f64,
    },
}

/// N, B and K read off an Allan deviation (absent: not identified; the
/// warnings say why).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct NoiseFit {
    /// Angle random walk N: the −½ line N/√τ (rad/√s; °/√h).
    pub n: Option<Coefficient>,
    /// Bias instability B = floor / 0.664 (rad/s; °/h): what "use this spec" takes.
    pub b: Option<Coefficient>,
    /// The Allan deviation at the flat part (or the Gauss–Markov peak), 0.664·B (rad/s; °/h).
    pub floor: Option<Coefficient>,
    /// Rate random walk K: the +½ line K·√(τ/3) (rad/s/√s; °/h/√h).
    pub k: Option<Coefficient>,
    /// What B was read from.
    pub bias_model: Option<BiasModel>,
    /// Two-sided confidence of the intervals.
    pub confidence: f64,
    /// How B and the floor relate, and which one "use this spec" takes.
    pub convention: String,
    /// What limits the fit (too short, band-limited, no floor, …).
    pub warnings: Vec<Warning>,
}

impl NoiseFit {
    /// The fitted figures as a datasheet spec: ARW, B (= floor / 0.664),
    /// its correlation time when B is a Gauss–Markov bias, K.
    pub fn to_spec(&self) -> GyroSpec {
        let q = |c: &Option<Coefficient>| {
            c.as_ref()
                .map(|c| Quantity::new(c.datasheet, &c.datasheet_unit.replace('√', "rt")))
        };
        let correlation_time = match self.bias_model {
            Some(BiasModel::GaussMarkov { correlation_time }) => {
                Some(Quantity::new(correlation_time, "s"))
            }
            _ => None,
        };
        GyroSpec {
            angle_random_walk: q(&self.n),
            bias_instability: q(&self.b),
            correlation_time,
            rate_random_walk: q(&self.k),
            ..Default::default()
        }
    }
}

/// One term of the model σ²(τ) = Σ c_j·basis_j(τ).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Term {
    /// 3Q²/τ² (c = Q², rad²).
    Quantization,
    /// N²/τ (c = N²).
    White,
    /// The flicker floor (c = floor², (rad/s)²).
    Flicker,
    /// K²τ/3 (c = K²).
    RandomWalk,
    /// σ_B²·g(τ/T) with T the correlation time, s (c = σ_B²).
    GaussMarkov(f64),
}

impl Term {
    fn basis(self, tau: f64) -> f64 {
        match self {
            Term::Quantization => 3.0 / (tau * tau),
            Term::White => 1.0 / tau,
            Term::Flicker => 1.0,
            Term::RandomWalk => tau / 3.0,
            Term::GaussMarkov(t) => gauss_markov_avar(tau / t),
        }
    }

    /// The noise whose covariances (`covariance.rs`) the term contributes.
    fn noise(self) -> Noise {
        match self {
            Term::Quantization => Noise::WhitePhase,
            Term::White => Noise::White,
            Term::Flicker => Noise::Flicker,
            Term::RandomWalk => Noise::RandomWalk,
            Term::GaussMarkov(t) => Noise::GaussMarkov(t),
        }
    }
}

/// The Allan variance of a unit first-order Gauss–Markov bias at x = τ/T
/// (its series below x = 0.05, where the closed form cancels).
fn gauss_markov_avar(x: f64) -> f64 {
    if x < 0.05 {
        return x * (2.0 / 3.0 - x * (0.5 - x * (7.0 / 30.0 - x / 12.0)));
    }
    let e = -4.0 * libm::expm1(-x) + libm::expm1(-2.0 * x);
    (2.0 / x) * (1.0 - e / (2.0 * x))
}

/// A point as the fit sees it.
#[derive(Debug, Clone, Copy)]
struct Obs {
    tau: f64,  // s
    m: usize,  // samples
    avar: f64, // (rad/s)²
    edf: f64,
    alpha: i32,
    lo: f64, // (rad/s)², 95 % lower bound of avar
    hi: f64, // (rad/s)², 95 % upper bound
}

fn observations(points: &[AllanPoint]) -> Vec<Obs> {
    let q = |p: f64, nu: f64| chi_square_quantile(nu, p).unwrap_or(f64::NAN);
    points
        .iter()
        .filter(|p| p.adev.is_finite() && p.adev > 0.0 && p.edf > 0.0)
        .map(|p| {
            let avar = p.adev * p.adev;
            Obs {
                tau: p.tau,
                m: p.m,
                avar,
                edf: p.edf,
                alpha: p.alpha,
                lo: p.edf * avar / q(0.5 + FIT_CONFIDENCE / 2.0, p.edf),
                hi: p.edf * avar / q(0.5 - FIT_CONFIDENCE / 2.0, p.edf),
            }
        })
        .collect()
}

/// The model: its terms, coefficients (0 = absent) and weighted χ².
#[derive(Debug, Clone)]
struct Model {
    terms: Vec<Term>,
    coef: Vec<f64>,
    chi2: f64,
}

impl Model {
    fn value(&self, tau: f64) -> f64 {
        self.terms
            .iter()
            .zip(&self.coef)
            .map(|(t, c)| c * t.basis(tau))
            .sum()
    }

    fn index(&self, f: impl Fn(Term) -> bool) -> Option<usize> {
        self.terms.iter().position(|t| f(*t))
    }

    /// The noises present and their coefficients, for `covariance.rs`.
    fn mix(&self) -> Vec<(Noise, f64)> {
        self.terms
            .iter()
            .zip(&self.coef)
            .filter(|(_, c)| **c > 0.0)
            .map(|(t, c)| (t.noise(), *c))
            .collect()
    }

    fn gauss_markov(&self) -> Option<(usize, f64)> {
        self.terms.iter().enumerate().find_map(|(j, t)| match t {
            Term::GaussMarkov(tc) if self.coef[j] > 0.0 => Some((j, *tc)),
            _ => None,
        })
    }
}

/// Weighted least squares of `obs`' σ² on `terms` with weights
/// edf/(2σ²_model²), iterated from the observed σ²: the coefficients and
/// χ², or None when one comes out negative.
fn irls(obs: &[Obs], terms: &[Term]) -> Option<(Vec<f64>, f64)> {
    let mut var: Vec<f64> = obs.iter().map(|o| o.avar).collect();
    let mut coef = vec![0.0; terms.len()];
    for _ in 0..10 {
        let a = nalgebra::DMatrix::from_fn(obs.len(), terms.len(), |i, j| {
            terms[j].basis(obs[i].tau) * (obs[i].edf / 2.0).sqrt() / var[i]
        });
        let b = nalgebra::DVector::from_fn(obs.len(), |i, _| {
            obs[i].avar * (obs[i].edf / 2.0).sqrt() / var[i]
        });
        let scale: Vec<f64> = a.column_iter().map(|c| c.norm()).collect();
        if scale.iter().any(|s| s.is_nan() || *s <= 0.0) {
            return None;
        }
        let scaled = nalgebra::DMatrix::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)] / scale[j]);
        let x = scaled.svd(true, true).solve(&b, 1e-14).ok()?;
        coef = (0..terms.len()).map(|j| x[j] / scale[j]).collect();
        if coef.iter().any(|c| c.is_nan() || *c < 0.0) {
            return None;
        }
        var = obs
            .iter()
            .map(|o| {
                terms
                    .iter()
                    .zip(&coef)
                    .map(|(t, c)| c * t.basis(o.tau))
                    .sum()
            })
            .collect();
        if var.iter().any(|v: &f64| v.is_nan() || *v <= 0.0) {
            return None;
        }
    }
    let chi2 = obs
        .iter()
        .zip(&var)
        .map(|(o, v)| o.edf * (o.avar - v).powi(2) / (2.0 * v * v))
        .sum();
    Some((coef, chi2))
}

/// The best non-negative fit over every subset of `terms` (absent terms get 0).
fn nnls(obs: &[Obs], terms: &[Term]) -> Option<Model> {
    let mut best: Option<Model> = None;
    for mask in 1u32..(1 << terms.len()) {
        let sub: Vec<Term> = (0..terms.len())
            .filter(|j| mask & (1 << j) != 0)
            .map(|j| terms[j])
            .collect();
        let Some((c, chi2)) = irls(obs, &sub) else {
            continue;
        };
        if best.as_ref().is_some_and(|b| b.chi2 <= chi2) {
            continue;
        }
        let mut coef = vec![0.0; terms.len()];
        let mut it = c.into_iter();
        for j in (0..terms.len()).filter(|j| mask & (1 << j) != 0) {
            coef[j] = it.next().unwrap_or(0.0);
        }
        best = Some(Model {
            terms: terms.to_vec(),
            coef,
            chi2,
        });
    }
    best
}

/// Flicker floor and random walk, or a Gauss–Markov bias when it fits clearly better.
fn select_model(obs: &[Obs]) -> Option<Model> {
    let mut base = vec![Term::White];
    if obs[0].alpha >= 1 {
        base.insert(0, Term::Quantization);
    }
    let with = |extra: &[Term]| [base.as_slice(), extra].concat();
    let a = nnls(obs, &with(&[Term::Flicker, Term::RandomWalk]));
    let (first, last) = (obs[0].tau, obs[obs.len() - 1].tau);
    let gm = (0..)
        .map(|i| 2.0 * first * 2f64.powf(i as f64 / 4.0))
        .take_while(|peak| *peak <= last / 2.0)
        .filter_map(|peak| nnls(obs, &with(&[Term::GaussMarkov(peak / GM_PEAK_AT)])))
        .filter(|m| m.gauss_markov().is_some())
        .min_by(|x, y| x.chi2.total_cmp(&y.chi2));
    match (a, gm) {
        (Some(a), Some(g)) if g.chi2 + GM_MARGIN < a.chi2 => Some(g),
        (None, g) => g,
        (a, _) => a,
    }
}

/// A coefficient's combination over its τ range (see the module doc).
#[derive(Debug, Clone)]
struct Estimate {
    c: f64, // the coefficient (its basis' unit)
    interval: [f64; 2],
    nu: f64,         // effective degrees of freedom
    idx: Vec<usize>, // the points of its range
    flat: bool,      // the points' own values agree within their 95 % intervals
}

/// Term `j`'s coefficient from the points where it is at least half of the model (None: no such point).
fn combine(obs: &[Obs], model: &Model, j: usize, cov: &mut Covariances) -> Option<Estimate> {
    let term = model.terms[j];
    let share = |o: &Obs| model.coef[j] * term.basis(o.tau) / model.value(o.tau);
    let idx: Vec<usize> = (0..obs.len())
        .filter(|&i| share(&obs[i]) >= DOMINANT)
        .collect();
    if idx.is_empty() {
        return None;
    }
    let own =
        |i: usize, v: f64| (v - model.value(obs[i].tau)) / term.basis(obs[i].tau) + model.coef[j];
    let ci: Vec<f64> = idx.iter().map(|&i| own(i, obs[i].avar)).collect();
    let mix = model.mix();
    let p = idx.len();
    let sigma = nalgebra::DMatrix::from_fn(p, p, |u, v| {
        let (a, b) = (&obs[idx[u]], &obs[idx[v]]);
        cov.relative(&mix, a.m, b.m) / (share(a) * share(b))
    });
    let ones = nalgebra::DVector::from_element(p, 1.0);
    let w = match sigma.clone().cholesky() {
        Some(ch) => ch.solve(&ones),
        None => nalgebra::DVector::from_fn(p, |u, _| 1.0 / sigma[(u, u)]),
    };
    let var = 1.0 / w.sum();
    let c: f64 = (0..p).map(|u| w[u] * var * ci[u]).sum();
    let nu = 2.0 / var;
    let conf = FIT_CONFIDENCE;
    let q = |pr: f64| chi_square_quantile(nu, pr).unwrap_or(f64::NAN);
    let interval = [c * nu / q(0.5 + conf / 2.0), c * nu / q(0.5 - conf / 2.0)];
    let lo = idx
        .iter()
        .map(|&i| own(i, obs[i].lo))
        .fold(f64::MIN, f64::max);
    let hi = idx
        .iter()
        .map(|&i| own(i, obs[i].hi))
        .fold(f64::MAX, f64::min);
    Some(Estimate {
        c,
        interval,
        nu,
        flat: p >= 2 && lo <= hi,
        idx,
    })
}

/// The terms whose coefficients are reported.
fn reported(t: Term) -> bool {
    !matches!(t, Term::Quantization)
}

/// Replaces each reported coefficient by its combination over its range, three times.
fn refine(obs: &[Obs], model: &mut Model, cov: &mut Covariances) {
    for _ in 0..3 {
        for j in 0..model.terms.len() {
            if reported(model.terms[j]) && model.coef[j] > 0.0 {
                if let Some(e) = combine(obs, model, j, cov) {
                    model.coef[j] = e.c.max(0.0);
                }
            }
        }
    }
}

/// The points before the first one on or above the white-noise line
/// (band-limited or filtered data): how many, and the model without them.
fn drop_band_limited(obs: &[Obs], cov: &mut Covariances) -> Option<(usize, Model)> {
    let mut start = 0;
    loop {
        let rest = &obs[start..];
        let mut model = select_model(rest)?;
        refine(rest, &mut model, cov);
        let w = model.index(|t| t == Term::White)?;
        let line = model.coef[w] / rest[0].tau;
        let low = rest[0].hi < line && rest[0].avar < 0.95f64.powi(2) * line;
        if !low || rest.len() <= 4 || start >= obs.len() / 2 {
            return Some((start, model));
        }
        start += 1;
    }
}

/// Fits N, B and K to an Allan deviation's points (`np` phase points of
/// spacing `tau0` s); see the module doc.
pub(super) fn fit(points: &[AllanPoint], np: usize, tau0: f64) -> NoiseFit {
    let mut out = NoiseFit {
        confidence: FIT_CONFIDENCE,
        ..Default::default()
    };
    let all = observations(points);
    let mut cov = Covariances::new(np, tau0);
    let Some((start, model)) = (all.len() >= 3)
        .then(|| drop_band_limited(&all, &mut cov))
        .flatten()
    else {
        out.warnings.push(Warning::new(
            WarningKind::TooFewPoints,
            format!(
                "{} usable Allan deviation points: too few to fit N, B, K",
                all.len()
            ),
        ));
        return out;
    };
    let obs = &all[start..];
    let ctx = Context {
        obs,
        model: &model,
        duration: (np - 1) as f64 * tau0,
        fs: 1.0 / tau0,
    };
    if start > 0 {
        out.warnings.push(ctx.band_limited(&all, start));
    } else {
        let pts: Vec<band::Point> = all
            .iter()
            .map(|o| band::Point {
                tau: o.tau,
                m: o.m,
                avar: o.avar,
            })
            .collect();
        if let Some(rise) = band::first_octave_rise(&pts, &model.mix(), &mut cov) {
            out.warnings.push(band_limited_rise(&rise));
        }
    }
    ctx.white(&mut out, &mut cov);
    ctx.random_walk(&mut out, &mut cov);
    ctx.bias(&mut out, &mut cov);
    out
}

/// What the reports of the coefficients need.
struct Context<'a> {
    obs: &'a [Obs],
    model: &'a Model,
    duration: f64, // s, of the recording
    fs: f64,       // Hz
}

/// How a coefficient's square c maps to its value and datasheet figure.
struct Units {
    scale: f64, // value = scale·√c
    unit: &'static str,
    datasheet: f64, // datasheet figure = datasheet·value
    datasheet_unit: &'static str,
}

const N_UNITS: Units = Units {
    scale: 1.0,
    unit: "rad/√s",
    datasheet: RAD_TO_DEG * 60.0,
    datasheet_unit: "°/√h",
};
const K_UNITS: Units = Units {
    scale: 1.0,
    unit: "rad/s/√s",
    datasheet: RAD_TO_DEG * 3600.0 * 60.0,
    datasheet_unit: "°/h/√h",
};
const FLOOR_UNITS: Units = Units {
    scale: 1.0,
    unit: "rad/s",
    datasheet: RAD_TO_DEG * 3600.0,
    datasheet_unit: "°/h",
};

impl Context<'_> {
    fn coefficient(&self, e: &Estimate, u: &Units) -> Coefficient {
        let v = |c: f64| u.scale * c.max(0.0).sqrt();
        let (lo, hi) = (v(e.interval[0]), v(e.interval[1]));
        Coefficient {
            value: v(e.c),
            unit: u.unit.into(),
            datasheet: v(e.c) * u.datasheet,
            datasheet_unit: u.datasheet_unit.into(),
            interval: [lo, hi],
            datasheet_interval: [lo * u.datasheet, hi * u.datasheet],
            tau_range: [self.obs[e.idx[0]].tau, self.obs[e.idx[e.idx.len() - 1]].tau],
            edf: e.nu,
        }
    }

    fn band_limited(&self, all: &[Obs], start: usize) -> Warning {
        let w = self
            .model
            .index(|t| t == Term::White)
            .map_or(0.0, |j| self.model.coef[j]);
        let deficit = 1.0 - (all[0].avar * all[0].tau / w).sqrt();
        Warning::new(
            WarningKind::BandLimited,
            format!(
                "the data look band-limited or filtered: at τ = {} s the Allan deviation is {:.0} % below the τ^−½ line of white noise; N is read from τ ≥ {} s",
                sig(all[0].tau),
                100.0 * deficit,
                sig(all[start].tau)
            ),
        )
    }

    fn white(&self, out: &mut NoiseFit, cov: &mut Covariances) {
        let e = self
            .model
            .index(|t| t == Term::White)
            .and_then(|j| combine(self.obs, self.model, j, cov));
        match e {
            Some(e) if e.c > 0.0 => {
                let c = self.coefficient(&e, &N_UNITS);
                self.poorly_resolved(out, WarningKind::NPoorlyResolved, "N", &c);
                out.n = Some(c);
            }
            _ => out.warnings.push(Warning::new(
                WarningKind::NNotResolved,
                "N not resolved: white rate noise does not dominate the Allan variance at any τ"
                    .into(),
            )),
        }
    }
}

/// The warning of [`band::first_octave_rise`].
fn band_limited_rise(r: &band::Rise) -> Warning {
    let read = r.white_from.map_or_else(
        || "record unfiltered data (no τ here where the curve falls as τ^−½ again)".to_string(),
        |t| {
            format!(
                "record unfiltered data, or read N at τ ≥ {} s, where the curve falls as τ^−½ again",
                sig(t)
            )
        },
    );
    Warning::new(
        WarningKind::BandLimited,
        format!(
            "the data look band-limited or filtered (the Allan deviation does not fall as τ^−½ at the shortest τ: slope {:+.3} ± {:.3} at τ = {}–{} s, and it bends down after it); N read from the shortest τ is biased low — {read}",
            r.slope,
            r.sd,
            sig(r.tau[0]),
            sig(r.tau[1]),
        ),
    )
}

/// `x` to 3 significant digits, as text (in exponent form below 10⁻³ and from 10⁶).
fn sig(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    if !(1e-3..1e6).contains(&x.abs()) {
        return format!("{x:.2e}");
    }
    let d = 2 - x.abs().log10().floor() as i32;
    let p = 10f64.powi(d);
    format!("{}", (x * p).round() / p)
}

/// The conventions of B and its floor, and what "use this spec" takes.
const FLICKER_CONVENTION: &str = "B = floor / 0.664, the flicker bias instability (IEEE Std 952: a flicker floor lies at √(2 ln 2/π)·B = 0.664·B); the floor is the Allan deviation at the flat part, the minimum some datasheets quote as bias instability. \"use this spec\" takes B = floor / 0.664, the spec's bias instability.";
const GAUSS_MARKOV_CONVENTION: &str = "B = peak / 0.664: the Allan deviation of this Gauss–Markov bias peaks at 0.664·B (the spec's bias instability with its correlation time); the floor is the peak. \"use this spec\" takes B = peak / 0.664 and the correlation time.";

impl Context<'_> {
    fn random_walk(&self, out: &mut NoiseFit, cov: &mut Covariances) {
        if let Some((_, tc)) = self.model.gauss_markov() {
            out.warnings.push(Warning::new(
                WarningKind::GaussMarkov,
                format!(
                    "K not identified: the +½ rise to the peak at τ ≈ {} s is a correlated (Gauss–Markov) bias with correlation time ≈ {} s, not a rate random walk: the curve falls again after it",
                    sig(GM_PEAK_AT * tc),
                    sig(tc)
                ),
            ));
            return;
        }
        let e = self
            .model
            .index(|t| t == Term::RandomWalk)
            .filter(|&j| self.model.coef[j] > 0.0)
            .and_then(|j| combine(self.obs, self.model, j, cov));
        match e {
            Some(e) if e.c > 0.0 => {
                let c = self.coefficient(&e, &K_UNITS);
                self.poorly_resolved(out, WarningKind::KPoorlyResolved, "K", &c);
                out.k = Some(c);
            }
            _ => out.warnings.push(self.k_not_resolved()),
        }
    }

    /// No rate random walk dominates anywhere: the largest K every point
    /// allows (K²τ/3 ≤ its 95 % upper bound), where a K that large would
    /// dominate and how long a recording would resolve it.
    fn k_not_resolved(&self) -> Warning {
        let k2 = self
            .obs
            .iter()
            .map(|o| 3.0 * o.hi / o.tau)
            .fold(f64::INFINITY, f64::min);
        let k = k2.sqrt() * K_UNITS.datasheet;
        let last = self.obs[self.obs.len() - 1].tau;
        let rest = |tau: f64| self.value_without(tau, |t| t == Term::RandomWalk);
        let at = self.dominates_from(|tau| k2 * tau / 3.0, rest);
        let needed = at
            .and_then(|tau| self.duration_for(tau, -2))
            .map(|(tau, d)| {
                format!(
                    "; a K that large dominates from τ ≈ {} s: record ≥ {} to resolve it",
                    sig(tau),
                    duration_text(d)
                )
            })
            .unwrap_or_default();
        Warning::new(
            WarningKind::KNotResolved,
            format!(
                "K not resolved: no τ up to {} s where a rate random walk dominates (K < {} °/h/√h at 95 %){needed}",
                sig(last),
                sig(k)
            ),
        )
    }

    fn bias(&self, out: &mut NoiseFit, cov: &mut Covariances) {
        let (j, units_scale, model, convention) = match self.model.gauss_markov() {
            Some((j, tc)) => (
                Some(j),
                GAUSS_MARKOV_ADEV_PEAK,
                BiasModel::GaussMarkov {
                    correlation_time: tc,
                },
                GAUSS_MARKOV_CONVENTION,
            ),
            None => (
                self.model.index(|t| t == Term::Flicker),
                1.0,
                BiasModel::Flicker,
                FLICKER_CONVENTION,
            ),
        };
        out.convention = convention.into();
        let e = j
            .filter(|&j| self.model.coef[j] > 0.0)
            .and_then(|j| combine(self.obs, self.model, j, cov));
        let Some(e) = e.filter(|e| e.c > 0.0 && e.flat && e.interval[0] > 0.0) else {
            out.warnings.push(self.no_floor(out.k.is_some()));
            return;
        };
        let floor = Units {
            scale: units_scale,
            ..FLOOR_UNITS
        };
        let b = Units {
            scale: units_scale / flicker_floor_factor(),
            ..FLOOR_UNITS
        };
        let c = self.coefficient(&e, &b);
        self.poorly_resolved(out, WarningKind::BPoorlyResolved, "B", &c);
        out.floor = Some(self.coefficient(&e, &floor));
        out.b = Some(c);
        out.bias_model = Some(model);
    }

    /// No flat part: the largest B every point allows (its floor ≤ the
    /// point's 95 % upper bound), and, while the curve still falls, where
    /// a floor that high would show.
    fn no_floor(&self, rises: bool) -> Warning {
        let floor2 = self.obs.iter().map(|o| o.hi).fold(f64::INFINITY, f64::min);
        let b = floor2.sqrt() / flicker_floor_factor() * FLOOR_UNITS.datasheet;
        let last = self.obs[self.obs.len() - 1].tau;
        let shape = if rises {
            "the curve goes from −½ to +½".to_string()
        } else {
            format!("the curve falls to τ = {} s", sig(last))
        };
        let needed = (!rises)
            .then(|| {
                let rest = |tau: f64| self.value_without(tau, |t| t == Term::Flicker);
                self.dominates_from(|_| floor2, rest)
            })
            .flatten()
            .and_then(|tau| self.duration_for(tau, -1))
            .map(|(tau, d)| {
                format!(
                    "; a floor that high shows from τ ≈ {} s: record ≥ {} to resolve it",
                    sig(tau),
                    duration_text(d)
                )
            })
            .unwrap_or_default();
        Warning::new(
            WarningKind::NoFlickerFloor,
            format!(
                "no flicker floor found ({shape}): B < {} °/h at 95 %{needed}",
                sig(b)
            ),
        )
    }

    /// Warns when `c`'s interval spans more than [`RESOLVED_RATIO`]: where it
    /// is read, and how long a recording narrows it (edf grows with the
    /// duration at a fixed τ).
    fn poorly_resolved(&self, out: &mut NoiseFit, kind: WarningKind, name: &str, c: &Coefficient) {
        let ratio = c.interval[1] / c.interval[0];
        if ratio <= RESOLVED_RATIO {
            return;
        }
        let needed = self.duration * edf_for_ratio(RESOLVED_RATIO) / c.edf;
        let ratio = if ratio.is_finite() {
            format!("a factor {}", sig(ratio))
        } else {
            "down to 0".into()
        };
        out.warnings.push(Warning::new(
            kind,
            format!(
                "{name} poorly resolved: its 95 % interval {}–{} {} spans {ratio} ({name} read on τ = {}–{} s, {:.1} degrees of freedom); {name} needs τ ≥ {} s: record ≥ {} to narrow it to a factor {RESOLVED_RATIO} (this recording: {})",
                sig(c.datasheet_interval[0]),
                sig(c.datasheet_interval[1]),
                c.datasheet_unit,
                sig(c.tau_range[0]),
                sig(c.tau_range[1]),
                c.edf,
                sig(c.tau_range[0]),
                duration_text(needed),
                duration_text(self.duration)
            ),
        ));
    }

    /// The model's σ² at `tau` without the terms `skip` names.
    fn value_without(&self, tau: f64, skip: impl Fn(Term) -> bool) -> f64 {
        let m = self.model;
        m.terms
            .iter()
            .zip(&m.coef)
            .filter(|(t, _)| !skip(**t))
            .map(|(t, c)| c * t.basis(tau))
            .sum()
    }

    /// The first τ (quarter octaves from the shortest, up to 10⁹ s) where
    /// `term` is at least twice `rest`, i.e. ⅔ of σ².
    fn dominates_from(&self, term: impl Fn(f64) -> f64, rest: impl Fn(f64) -> f64) -> Option<f64> {
        let first = self.obs[0].tau;
        (0..200)
            .map(|i| first * 2f64.powf(i as f64 / 4.0))
            .take_while(|t| *t < 1e9)
            .find(|&t| term(t) >= 2.0 * rest(t))
    }

    /// The shortest recording whose point at `tau` (noise `alpha`, its term
    /// ⅔ of σ²) has the edf that narrows a coefficient to [`RESOLVED_RATIO`]:
    /// (τ on the octave grid at or above `tau`, duration), s.
    fn duration_for(&self, tau: f64, alpha: i32) -> Option<(f64, f64)> {
        let m = (tau * self.fs).ceil().max(1.0) as usize;
        let m = m.next_power_of_two();
        let need = edf_for_ratio(RESOLVED_RATIO) / (2.0f64 / 3.0).powi(2);
        let edf = |np: usize| super::edf_greenhall(alpha, m, np);
        let mut hi = 4 * m + 2;
        while edf(hi) < need {
            hi = hi.checked_mul(2)?;
        }
        let mut lo = 2 * m + 2;
        while hi - lo > 1 + hi / 1000 {
            let mid = lo + (hi - lo) / 2;
            if edf(mid) >= need {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Some((m as f64 / self.fs, (hi - 1) as f64 / self.fs))
    }
}

/// The edf ν at which the 95 % interval of a coefficient read as √(χ²_ν/ν) spans `ratio`.
fn edf_for_ratio(ratio: f64) -> f64 {
    let span = |nu: f64| {
        let q = |p: f64| chi_square_quantile(nu, p).unwrap_or(f64::NAN);
        (q(0.5 + FIT_CONFIDENCE / 2.0) / q(0.5 - FIT_CONFIDENCE / 2.0)).sqrt()
    };
    let (mut lo, mut hi) = (0.5f64, 1e6f64);
    for _ in 0..100 {
        let mid = (lo * hi).sqrt();
        if span(mid) > ratio {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    hi
}

/// A duration in s for reading: s, min, h or days, rounded up.
fn duration_text(s: f64) -> String {
    let up = |x: f64| {
        let p = 10f64.powi(1 - x.log10().floor() as i32);
        (x * p).ceil() / p
    };
    if s < 120.0 {
        format!("{} s", up(s))
    } else if s < 7200.0 {
        format!("{} min", up(s / 60.0))
    } else if s < 172_800.0 {
        format!("{} h", up(s / 3600.0))
    } else {
        format!("{} days", up(s / 86_400.0))
    }
}
