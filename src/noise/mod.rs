//! Gyro error models in simulation units, and the per-run generators that
//! draw them.
//!
//! A [`NoiseModel`] says which of the paper's error types corrupt the
//! reference signal and how strongly; all may be combined. Units are
//! simulation units: rad/s, per sample, fractions. Datasheet units are
//! converted to these by [`spec::GyroSpec`] (values with units parsed by
//! [`units`]; device figures in [`presets`]). The measured rate at sample k
//! is built in this fixed order:
//!
//! ```text
//! ω̃_k = Q( clip( (1 + s) ⊙ (M·ω_k)     misalignment M (3×3, identity = aligned), then scale factor s
//!                + b_rb                residual bias (constant over a run; fixed or drawn per run)
//!                + b_bi,k              bias instability: random walk or Gauss–Markov, b_bi,0 = 0
//!                + σ ⊙ n_k ,           white noise, n_k ~ N(0, I), per-sample σ per axis
//!            ±FS ) )                   saturation: each axis clipped to the full scale FS
//!                                      quantisation: Q(x) = q·round(x/q), resolution q
//! ```
//!
//! Misalignment, saturation and quantisation are optional; without them the
//! kernel folds (1+s)⊙ω + additive noise straight into its half-angle
//! vector (the fast path). With any of them it runs the same loop on the
//! output of [`MeasurementStage`], which builds ω̃ for a block of samples.
//!
//! [`NoiseModel::validate`] rejects negative σ, τ ≤ 0 and non-finite values,
//! naming the parameter. [`NoiseModel::components`] splits a combined model
//! into each type alone on an ideal measurement (the per-type tables of the
//! calculator); [`NoiseModel::measurement_stage`] is what is left.
//!
//! ```
//! use gyrodrift::noise::{NoiseModel, BiasInstability, NoiseKind};
//! let noise: NoiseModel = serde_json::from_str(r#"{
//!     "residual_bias": [0.001, 0.0, 0.0],
//!     "white_noise": 0.05,
//!     "bias_instability": {"rate_random_walk": {"k": 1e-4}}
//! }"#).unwrap();
//! noise.validate().unwrap();
//! assert!(noise.is_stochastic());
//! let kinds: Vec<NoiseKind> = noise.components().iter().map(|(k, _)| *k).collect();
//! assert_eq!(kinds, [NoiseKind::ResidualBias, NoiseKind::WhiteNoise, NoiseKind::BiasInstability]);
//! ```

pub mod formats;
mod generators;
mod measurement;
pub mod normal;
mod per_axis;
pub mod presets;
pub mod spec;
pub mod units;

pub use generators::{static_output, LaneNoise, LaneNormals, RunNoise};
pub use measurement::MeasurementStage;
pub use per_axis::PerAxis;

use crate::error::{non_negative, positive, Result};
use serde::{Deserialize, Serialize};

/// One of the paper's four gyro error types.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NoiseKind {
    /// Constant offset b (rad/s).
    ResidualBias,
    /// Relative sensitivity error s (fraction).
    ScaleFactor,
    /// Uncorrelated per-sample noise σ (rad/s).
    WhiteNoise,
    /// Slowly wandering bias (random walk or Gauss–Markov).
    BiasInstability,
}

impl NoiseKind {
    /// All kinds in the order used for tables.
    pub const ALL: [NoiseKind; 4] = [
        NoiseKind::ResidualBias,
        NoiseKind::ScaleFactor,
        NoiseKind::WhiteNoise,
        NoiseKind::BiasInstability,
    ];

    /// Short code used by the CLI and the page (`rb`, `sf`, `wn`, `bi`).
    pub fn code(self) -> &'static str {
        match self {
            NoiseKind::ResidualBias => "rb",
            NoiseKind::ScaleFactor => "sf",
            NoiseKind::WhiteNoise => "wn",
            NoiseKind::BiasInstability => "bi",
        }
    }

    /// The paper's name.
    pub fn name(self) -> &'static str {
        match self {
            NoiseKind::ResidualBias => "residual bias",
            NoiseKind::ScaleFactor => "scale factor",
            NoiseKind::WhiteNoise => "white noise",
            NoiseKind::BiasInstability => "bias instability",
        }
    }
}

/// Residual bias: what is left of the gyro offset after calibration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ResidualBias {
    /// The same bias vector b in every run, rad/s.
    Fixed(nalgebra::Vector3<f64>),
    /// A bias drawn per run, b ~ N(0, diag(σ²)); σ per axis, rad/s
    /// (after a bias capture of N samples, σ = σ_wn/√N).
    Drawn {
        /// Per-axis standard deviation of the drawn bias, rad/s.
        per_run_sigma: PerAxis,
    },
}

/// Bias instability: a slowly varying bias that starts at zero in each run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum BiasInstability {
    /// Gaussian random walk b_{k+1} = b_k + σ_step ⊙ n_k; σ_step per sample, rad/s.
    RandomWalk {
        /// Per-sample step standard deviation, rad/s.
        step: PerAxis,
    },
    /// Random walk given by its rate-random-walk coefficient K (rad/s/√s):
    /// σ_step = K·√Δt.
    RateRandomWalk {
        /// Rate random walk coefficient, rad/s/√s.
        k: PerAxis,
    },
    /// First-order Gauss–Markov b_{k+1} = e^{−Δt/τ} b_k + σ_B √(1−e^{−2Δt/τ}) n_k.
    GaussMarkov {
        /// Stationary standard deviation σ_B, rad/s.
        sigma: PerAxis,
        /// Correlation time τ, s.
        tau: f64,
    },
}

impl BiasInstability {
    /// (a, c): b_{k+1} = a ⊙ b_k + c ⊙ n_k at sampling interval `dt` (s).
    pub fn recursion(&self, dt: f64) -> ([f64; 3], [f64; 3]) {
        match self {
            BiasInstability::RandomWalk { step } => ([1.0; 3], step.0),
            BiasInstability::RateRandomWalk { k } => ([1.0; 3], k.0.map(|k| k * dt.sqrt())),
            BiasInstability::GaussMarkov { sigma, tau } => {
                let a = libm::exp(-dt / tau);
                let g = libm::sqrt(1.0 - libm::exp(-2.0 * dt / tau));
                ([a; 3], sigma.0.map(|s| s * g))
            }
        }
    }

    fn validate(&self) -> Result<()> {
        match self {
            BiasInstability::RandomWalk { step } => {
                step.validate_level("bias_instability.random_walk.step", "rad/s")
            }
            BiasInstability::RateRandomWalk { k } => {
                k.validate_level("bias_instability.rate_random_walk.k", "rad/s/√s")
            }
            BiasInstability::GaussMarkov { sigma, tau } => {
                sigma.validate_level("bias_instability.gauss_markov.sigma", "rad/s")?;
                positive("bias_instability.gauss_markov.tau", *tau)
            }
        }
    }

    fn is_zero(&self) -> bool {
        match self {
            BiasInstability::RandomWalk { step: v } | BiasInstability::RateRandomWalk { k: v } => {
                v.is_zero()
            }
            BiasInstability::GaussMarkov { sigma, .. } => sigma.is_zero(),
        }
    }
}

/// Which errors corrupt the signal, in simulation units. Absent fields are
/// error-free.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseModel {
    /// Residual bias, rad/s (fixed vector, or drawn per run).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub residual_bias: Option<ResidualBias>,
    /// Scale factor s, fraction (0.01 = 1 %); a number or one per axis.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scale_factor: Option<PerAxis>,
    /// White noise, per-sample σ per axis, rad/s; a number or one per axis.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub white_noise: Option<PerAxis>,
    /// Bias instability.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bias_instability: Option<BiasInstability>,
    /// Misalignment matrix M, rows = sensor axes, applied as M·ω before the
    /// scale factor; identity = aligned (fractions: 0.02 off the diagonal
    /// = 2 % cross-axis sensitivity).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub misalignment: Option<[[f64; 3]; 3]>,
    /// Full scale (measurement range) per axis, rad/s: each axis of the
    /// measured rate is clipped to ±full_scale.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub full_scale: Option<PerAxis>,
    /// Resolution (one LSB) per axis, rad/s: the measured rate is rounded
    /// to the nearest multiple (quantisation).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub resolution: Option<PerAxis>,
}

/// The measurement stage's saturation in words
/// ([`NoiseModel::measurement_stage_names`]).
pub const FULL_SCALE: &str = "full scale";

impl NoiseModel {
    /// Checks every parameter; the error names the first bad one.
    pub fn validate(&self) -> Result<()> {
        self.validate_bias_and_scale()?;
        if let Some(s) = &self.white_noise {
            s.validate_level("white_noise", "rad/s")?;
        }
        if let Some(b) = &self.bias_instability {
            b.validate()?;
        }
        self.validate_misalignment()?;
        self.validate_measurement()
    }

    /// The residual bias and the scale factor (finite, within their limits).
    fn validate_bias_and_scale(&self) -> Result<()> {
        match &self.residual_bias {
            Some(ResidualBias::Fixed(b)) => {
                for (name, v) in ["residual_bias.x", "residual_bias.y", "residual_bias.z"]
                    .iter()
                    .zip(b.iter())
                {
                    crate::error::finite(name, *v)?;
                    check_level(name, *v, "rad/s")?;
                }
            }
            Some(ResidualBias::Drawn { per_run_sigma }) => {
                per_run_sigma.validate_level("residual_bias.per_run_sigma", "rad/s")?
            }
            None => {}
        }
        if let Some(s) = &self.scale_factor {
            for (i, v) in s.0.iter().enumerate() {
                crate::error::finite(&format!("scale_factor[{i}]"), *v)?;
                if *v <= -1.0 || *v > MAX_SCALE_FACTOR {
                    return Err(crate::Error::param(
                        format!("scale_factor[{i}]"),
                        v,
                        format!(
                            "must be > −1 and ≤ {MAX_SCALE_FACTOR} (a fraction: 0.01 means +1 %)"
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// The misalignment matrix: finite entries within ±MAX_MISALIGNMENT, determinant > 0.
    fn validate_misalignment(&self) -> Result<()> {
        if let Some(m) = &self.misalignment {
            for (i, row) in m.iter().enumerate() {
                for (j, v) in row.iter().enumerate() {
                    let name = format!("misalignment[{i}][{j}]");
                    crate::error::finite(&name, *v)?;
                    if v.abs() > MAX_MISALIGNMENT {
                        return Err(crate::Error::param(
                            name,
                            v,
                            format!(
                                "must be within ±{MAX_MISALIGNMENT} (M is close to the identity)"
                            ),
                        ));
                    }
                }
            }
            let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
                - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
            if det <= 0.0 {
                return Err(crate::Error::param(
                    "misalignment",
                    format!("{m:?}"),
                    "must be close to the identity (determinant > 0): it is the full matrix M, not M − I",
                ));
            }
        }
        Ok(())
    }

    /// Full scale and resolution: positive, within their limits, resolution ≤ full scale.
    fn validate_measurement(&self) -> Result<()> {
        for (name, v) in [
            ("full_scale", &self.full_scale),
            ("resolution", &self.resolution),
        ] {
            if let Some(v) = v {
                for (i, x) in v.0.iter().enumerate() {
                    positive(&format!("{name}[{i}]"), *x)?;
                    check_level(&format!("{name}[{i}]"), *x, "rad/s")?;
                }
            }
        }
        if let Some(q) = &self.resolution {
            for (i, x) in q.0.iter().enumerate() {
                if *x < MIN_RESOLUTION {
                    return Err(crate::Error::param(
                        format!("resolution[{i}]"),
                        x,
                        format!("must be ≥ {MIN_RESOLUTION:e} rad/s"),
                    ));
                }
            }
        }
        if let (Some(fs), Some(q)) = (&self.full_scale, &self.resolution) {
            for i in 0..3 {
                if q.0[i] > fs.0[i] {
                    return Err(crate::Error::param(
                        format!("resolution[{i}]"),
                        q.0[i],
                        format!("must not exceed full_scale[{i}] = {} rad/s", fs.0[i]),
                    ));
                }
            }
        }
        Ok(())
    }

    /// True when some error is random, so that Monte Carlo runs differ.
    pub fn is_stochastic(&self) -> bool {
        matches!(&self.residual_bias, Some(ResidualBias::Drawn { per_run_sigma }) if !per_run_sigma.is_zero())
            || self.white_noise.as_ref().is_some_and(|s| !s.is_zero())
            || self.bias_instability.as_ref().is_some_and(|b| !b.is_zero())
    }

    /// How many runs a request for `requested` runs becomes: 1 when the
    /// model draws nothing at random (every run would be the same). The one
    /// home of the rule "a deterministic model runs once".
    pub fn effective_runs(&self, requested: u64) -> u64 {
        if self.is_stochastic() {
            requested
        } else {
            requested.min(1)
        }
    }

    /// True when no error is present.
    pub fn is_empty(&self) -> bool {
        self.components().is_empty() && !self.has_measurement_stage()
    }

    /// True when the model has misalignment, saturation or quantisation.
    pub fn has_measurement_stage(&self) -> bool {
        self.misalignment.is_some() || self.full_scale.is_some() || self.resolution.is_some()
    }

    /// The model's misalignment, saturation and quantisation alone (none
    /// of the four error types): deterministic, so it runs once.
    pub fn measurement_stage(&self) -> NoiseModel {
        NoiseModel {
            misalignment: self.misalignment,
            full_scale: self.full_scale,
            resolution: self.resolution,
            ..Default::default()
        }
    }

    /// What the measurement stage has, in the datasheet's words and in the
    /// stage's order (empty without one): `misalignment`, `full scale`
    /// ([`FULL_SCALE`]: saturation), `resolution` (quantisation).
    /// Properties, not claims: a full scale the movement never reaches is
    /// listed too (the headline leaves it out, from the stage part's
    /// [`crate::sim::Summary::clipped_samples`]).
    ///
    /// # Example
    ///
    /// ```
    /// use gyrodrift::noise::NoiseModel;
    /// let m = NoiseModel { full_scale: Some(34.9.into()), resolution: Some(1e-3.into()), ..Default::default() };
    /// assert_eq!(m.measurement_stage_names(), ["full scale", "resolution"]);
    /// assert!(NoiseModel::default().measurement_stage_names().is_empty());
    /// ```
    pub fn measurement_stage_names(&self) -> Vec<&'static str> {
        [
            (self.misalignment.is_some(), "misalignment"),
            (self.full_scale.is_some(), FULL_SCALE),
            (self.resolution.is_some(), "resolution"),
        ]
        .into_iter()
        .filter_map(|(has, name)| has.then_some(name))
        .collect()
    }

    /// What the model leaves out, in the paper's and the datasheet's words:
    /// each of the four types it lacks ([`NoiseKind::name`]), then
    /// `misalignment`, `full scale`, `resolution` when absent. For a
    /// device, the figures its datasheet does not give: its θ holds none of
    /// these errors, so it is a lower bound beside a device that has them.
    ///
    /// # Example
    ///
    /// ```
    /// use gyrodrift::noise::NoiseModel;
    /// let m = NoiseModel { white_noise: Some(1e-3.into()), full_scale: Some(34.9.into()), ..Default::default() };
    /// assert_eq!(m.not_simulated(), ["residual bias", "scale factor", "bias instability", "misalignment", "resolution"]);
    /// ```
    pub fn not_simulated(&self) -> Vec<&'static str> {
        let has = |k: NoiseKind| match k {
            NoiseKind::ResidualBias => self.residual_bias.is_some(),
            NoiseKind::ScaleFactor => self.scale_factor.is_some(),
            NoiseKind::WhiteNoise => self.white_noise.is_some(),
            NoiseKind::BiasInstability => self.bias_instability.is_some(),
        };
        let types = NoiseKind::ALL
            .into_iter()
            .filter(|k| !has(*k))
            .map(NoiseKind::name);
        let stage = [
            (self.misalignment.is_none(), "misalignment"),
            (self.full_scale.is_none(), FULL_SCALE),
            (self.resolution.is_none(), "resolution"),
        ];
        types
            .chain(
                stage
                    .into_iter()
                    .filter_map(|(absent, n)| absent.then_some(n)),
            )
            .collect()
    }

    /// Each of the paper's error types present in the model, alone, in
    /// [`NoiseKind::ALL`] order, on an ideal measurement: misalignment,
    /// saturation and quantisation are left out of every part, so a part
    /// measures what its error source does. (With them in, a 2 % cross-axis
    /// sensitivity on a fast movement would make every part degrees worse
    /// than its source alone, and the shares would name the wrong type.)
    /// What [`Self::measurement_stage`] adds is its own share in
    /// [`crate::answer::Headline`].
    pub fn components(&self) -> Vec<(NoiseKind, NoiseModel)> {
        let mut out = Vec::new();
        if let Some(rb) = &self.residual_bias {
            out.push((
                NoiseKind::ResidualBias,
                NoiseModel {
                    residual_bias: Some(rb.clone()),
                    ..Default::default()
                },
            ));
        }
        if let Some(sf) = &self.scale_factor {
            out.push((
                NoiseKind::ScaleFactor,
                NoiseModel {
                    scale_factor: Some(*sf),
                    ..Default::default()
                },
            ));
        }
        if let Some(wn) = &self.white_noise {
            out.push((
                NoiseKind::WhiteNoise,
                NoiseModel {
                    white_noise: Some(*wn),
                    ..Default::default()
                },
            ));
        }
        if let Some(bi) = &self.bias_instability {
            out.push((
                NoiseKind::BiasInstability,
                NoiseModel {
                    bias_instability: Some(bi.clone()),
                    ..Default::default()
                },
            ));
        }
        out
    }
}

pub(crate) fn check_non_negative(name: &str, v: f64) -> Result<()> {
    non_negative(name, v)
}

/// Largest level of a rate-like error (white noise σ, residual bias, bias
/// instability step, σ_B and K, full scale), in its unit (rad/s, or
/// rad/s/√s for K): with the signal's rate limit and the sampling rate's
/// bounds it keeps every increment, and so every statistic, finite.
pub const MAX_NOISE: f64 = 1e6;
/// Largest scale factor s (fraction: 1000 = +100 000 %).
pub const MAX_SCALE_FACTOR: f64 = 1e3;
/// Largest |M_ij| of a misalignment matrix.
pub const MAX_MISALIGNMENT: f64 = 10.0;
/// Smallest resolution (quantisation step), rad/s.
pub const MIN_RESOLUTION: f64 = 1e-12;

pub(crate) fn check_level(name: &str, v: f64, unit: &str) -> Result<()> {
    if v.abs() > MAX_NOISE {
        return Err(crate::Error::param(
            name,
            v,
            format!("must be within ±{MAX_NOISE:e} {unit}: a larger error cannot be integrated to finite statistics"),
        ));
    }
    Ok(())
}
