//! `magnitude` (the paper's Fig. 5): the error vs |ω| = 0…10 rad/s of a
//! constant ω, each type at its largest paper level. The residual bias is
//! swept for the paradigmatic directions of ω relative to b — aligned
//! (β = 0), orthogonal (90°) and in between (30°, 60° by default), with the
//! exact closed form and eq. A9 beside it; scale factor, white noise and
//! bias instability do not depend on the direction of ω (isotropic models),
//! so they are swept along one direction (β column left empty) unless
//! `all_directions` asks for every type along every β (the paper's design).
//!
//! Summaries per curve: the value at |ω| = 0 and at the largest |ω|, a
//! straight-line fit (R²; the scale-factor error is linear in |ω|) and,
//! for the stochastic types, the Kruskal–Wallis p over magnitudes.
//!
//! ```
//! use gyrodrift::study::Study as _;
//! use gyrodrift::study::{magnitude, run_plan};
//! use gyrodrift::noise::NoiseKind;
//! let p = magnitude::Params { kinds: vec![NoiseKind::ScaleFactor], magnitudes: vec![0.0, 1.0, 2.0], ..Default::default() };
//! let plan = magnitude::Magnitude::plan(&p).unwrap();
//! let t = magnitude::Magnitude::reduce(&p, &plan, &run_plan(&plan, 1, &Default::default()).unwrap()).unwrap();
//! assert!((t.rows[1].rms_mean_deg - 49.624).abs() < 1e-3); // s = 2.5 %, |ω| = 1 rad/s
//! assert!(t.summary[0].linear_r2 > 0.999999);
//! ```

use super::analytical::{rb_exact_rms, rb_first_order_rms};
use super::{
    check_outputs, homogeneous, max_level, noise_at, parse_kinds, BiReading, JobOutput, Plan,
    SignalSpec,
};
use crate::error::{Error, Result};
use crate::noise::NoiseKind;
use crate::stats::{kruskal_wallis, polyfit};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Parameters of the magnitude study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Params {
    /// |ω| values, rad/s.
    pub magnitudes: Vec<f64>,
    /// Angles β between ω and b for the residual bias, degrees.
    pub betas_deg: Vec<f64>,
    /// Error types.
    pub kinds: Vec<NoiseKind>,
    /// Residual-bias direction, sensor frame (default equal components).
    pub bias_direction: Vector3<f64>,
    /// Sweep every type (not only the residual bias) along each β of
    /// `betas_deg`, as the paper's Fig. 5 does (default: the isotropic
    /// types along one direction).
    pub all_directions: bool,
    /// How the bias-instability level is read.
    pub bi: BiReading,
    /// Duration, s.
    pub duration: f64,
    /// Sampling rate, Hz.
    pub fs: f64,
    /// Monte Carlo runs of the stochastic types.
    pub runs: u64,
    /// Study seed.
    pub seed: u64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            magnitudes: (0..=40).map(|i| i as f64 * 0.25).collect(),
            betas_deg: vec![0.0, 30.0, 60.0, 90.0],
            kinds: NoiseKind::ALL.to_vec(),
            bias_direction: homogeneous(),
            all_directions: false,
            bi: BiReading::default(),
            duration: 60.0,
            fs: 128.0,
            runs: 500,
            seed: 1,
        }
    }
}

/// One point of one curve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// Error type code.
    pub kind: String,
    /// β, degrees (residual bias only).
    pub beta_deg: Option<f64>,
    /// |ω|, rad/s.
    pub magnitude: f64,
    /// Runs simulated.
    pub runs: u64,
    /// Mean RMS error, degrees.
    pub rms_mean_deg: f64,
    /// SD over runs, degrees.
    pub rms_sd_deg: f64,
    /// 5th percentile, degrees.
    pub rms_p5_deg: f64,
    /// 95th percentile, degrees.
    pub rms_p95_deg: f64,
    /// RB only: exact closed form, degrees.
    pub exact_deg: Option<f64>,
    /// RB only: first-order expression (eq. A9), degrees.
    pub a9_deg: Option<f64>,
}

/// One curve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CurveSummary {
    /// Error type code.
    pub kind: String,
    /// β, degrees (residual bias only).
    pub beta_deg: Option<f64>,
    /// Mean RMS at the first |ω|, degrees.
    pub first_deg: f64,
    /// Mean RMS at the last |ω|, degrees.
    pub last_deg: f64,
    /// Smallest mean RMS, degrees.
    pub min_deg: f64,
    /// Largest mean RMS, degrees.
    pub max_deg: f64,
    /// Slope of a straight-line fit against |ω|, degrees per rad/s.
    pub linear_slope: f64,
    /// R² of that fit.
    pub linear_r2: f64,
    /// Kruskal–Wallis p over magnitudes of the per-run RMS (stochastic types).
    pub kruskal_p: Option<f64>,
}

/// The magnitude table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Table {
    /// One row per point.
    pub rows: Vec<Row>,
    /// One summary per curve.
    pub summary: Vec<CurveSummary>,
}

/// A unit vector at angle β (rad) from b̂, turned toward a fixed perpendicular.
pub fn direction_at(bias_direction: Vector3<f64>, beta: f64) -> Vector3<f64> {
    let b = bias_direction.normalize();
    let helper = if b.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let u = (helper - b * b.dot(&helper)).normalize();
    (b * libm::cos(beta) + u * libm::sin(beta)).normalize()
}

fn curves(p: &Params) -> Vec<(NoiseKind, Option<f64>)> {
    let mut c = Vec::new();
    for &k in &p.kinds {
        if k == NoiseKind::ResidualBias || p.all_directions {
            c.extend(p.betas_deg.iter().map(|b| (k, Some(*b))));
        } else {
            c.push((k, None));
        }
    }
    c
}

/// The `magnitude` study, by name (see [`super::registry`]).
pub struct Magnitude;

impl super::Study for Magnitude {
    const NAME: &'static str = "magnitude";
    const ABOUT: &'static str = "Error vs |ω| for directions relative to the bias (Fig. 5).";
    type Params = Params;
    type Table = Table;

    /// One constant signal per (direction, |ω|); one job per point.
    fn plan(p: &Params) -> Result<Plan> {
        parse_kinds(&p.kinds)?;
        if p.magnitudes.is_empty() {
            return Err(Error::param(
                "magnitudes",
                "[]",
                "give at least one |ω| (rad/s)",
            ));
        }
        for (i, m) in p.magnitudes.iter().enumerate() {
            crate::error::non_negative(&format!("magnitudes[{i}]"), *m)?;
        }
        let mut plan = Plan {
            signals: vec![],
            jobs: vec![],
        };
        for (kind, beta) in curves(p) {
            let d = direction_at(p.bias_direction, beta.unwrap_or(0.0).to_radians());
            for &m in &p.magnitudes {
                plan.signals.push(SignalSpec::constant(
                    format!("|ω| = {m}"),
                    d * m,
                    p.duration,
                    p.fs,
                ));
                let s = plan.signals.len() - 1;
                plan.push(
                    s,
                    noise_at(kind, max_level(kind), p.bias_direction, p.bi),
                    p.runs,
                    p.seed,
                );
            }
        }
        plan.checked()
    }

    /// Rows and curve summaries.
    fn reduce(p: &Params, plan: &Plan, out: &[JobOutput]) -> Result<Table> {
        check_outputs(plan, out)?;
        let n = crate::signal::sample_count(p.duration, p.fs)?;
        let b = p.bias_direction.normalize() * max_level(NoiseKind::ResidualBias);
        let mut rows = Vec::new();
        let mut summary = Vec::new();
        let mut it = out.iter();
        for (kind, beta) in curves(p) {
            let d = direction_at(p.bias_direction, beta.unwrap_or(0.0).to_radians());
            let outs: Vec<&JobOutput> = (0..p.magnitudes.len())
                .map(|_| it.next().expect("checked length"))
                .collect();
            let start = rows.len();
            for (&m, o) in p.magnitudes.iter().zip(&outs) {
                let rb = kind == NoiseKind::ResidualBias;
                rows.push(Row {
                    kind: kind.code().into(),
                    beta_deg: beta,
                    magnitude: m,
                    runs: o.runs,
                    rms_mean_deg: o.rms_deg.mean,
                    rms_sd_deg: o.rms_deg.sd,
                    rms_p5_deg: o.rms_deg.p5,
                    rms_p95_deg: o.rms_deg.p95,
                    exact_deg: rb.then(|| rb_exact_rms(d * m, b, n, p.fs).to_degrees()),
                    a9_deg: rb.then(|| {
                        rb_first_order_rms(m, b.norm(), beta.unwrap_or(0.0).to_radians(), n, p.fs)
                            .to_degrees()
                    }),
                });
            }
            let r = &rows[start..];
            let y: Vec<f64> = r.iter().map(|r| r.rms_mean_deg).collect();
            let fit = if p.magnitudes.len() >= 2 {
                polyfit(&p.magnitudes, &y, 1).ok()
            } else {
                None
            };
            let groups: Vec<&[f64]> = outs.iter().map(|o| o.rms_runs_deg.as_slice()).collect();
            summary.push(CurveSummary {
                kind: kind.code().into(),
                beta_deg: beta,
                first_deg: y[0],
                last_deg: y[y.len() - 1],
                min_deg: y.iter().copied().fold(f64::INFINITY, f64::min),
                max_deg: y.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                linear_slope: fit.as_ref().map_or(f64::NAN, |f| f.coefficients[1]),
                linear_r2: fit.as_ref().map_or(f64::NAN, |f| f.r2),
                kruskal_p: if outs.iter().all(|o| o.runs > 1) && outs.len() > 1 {
                    kruskal_wallis(&groups).ok().map(|k| k.p_value)
                } else {
                    None
                },
            });
        }
        Ok(Table { rows, summary })
    }

    fn csv(t: &Table) -> Result<String> {
        super::rows_csv(&t.rows)
    }

    fn summary(t: &Table) -> serde_json::Value {
        serde_json::to_value(&t.summary).expect("summaries serialise")
    }

    fn apply(p: &mut Params, o: &super::Overrides) {
        use super::registry::set;
        set(&mut p.kinds, &o.kinds);
        set(&mut p.bias_direction, &o.bias_direction);
        set(&mut p.magnitudes, &o.magnitudes);
        set(&mut p.betas_deg, &o.betas_deg);
        set(&mut p.duration, &o.duration);
        set(&mut p.fs, &o.fs);
        set(&mut p.bi, &o.bi);
        set(&mut p.runs, &o.runs);
        set(&mut p.seed, &o.seed);
    }
}
