//! A gyro datasheet, in datasheet units, and its conversion to a
//! [`NoiseModel`] (simulation units) at a given sampling rate.
//!
//! Every figure is a [`Quantity`] (a number with its unit, see
//! [`super::units`]); absent figures are error-free. The conversion
//! ([`GyroSpec::convert`]) returns the model together with every
//! intermediate value and the rule that produced it, so a user can check
//! each step against the datasheet:
//!
//! | datasheet figure | model field | rule |
//! |---|---|---|
//! | noise density ND (°/s/√Hz) or angle random walk ARW (°/√h) | `white_noise` | N = ND (two-sided reading: angle STD = ND·√t, ARW = ND·60) or N = ND/√2 (one-sided, Analog Devices: ARW = ND·60/√2); ARW given: N = ARW. Per-sample σ = N·√fs (Kalibr, gnss-ins-sim). MATLAB's default √(fs/2) is shown beside it. |
//! | bias capture of N_cap samples or S seconds | `residual_bias` drawn per run | per-axis σ_rb = σ/√N_cap = N/√S |
//! | residual bias (fixed vector) | `residual_bias` fixed | as given |
//! | zero-rate offset z (no bias capture) | `residual_bias` fixed (z, z, z) | an uncalibrated gyro, worst case on every axis |
//! | bias instability B (°/h), correlation time τ (default 100 s) | `bias_instability` Gauss–Markov | σ_B = √(2 ln 2/π)·B / 0.61736: the Gauss–Markov Allan deviation peaks at 0.61736·σ_B (at 1.89 τ), set equal to the flicker floor 0.664·B |
//! | rate random walk K (°/h/√h), no B | `bias_instability` rate random walk | K |
//! | sensitivity tolerance t (%) | `scale_factor` | s = t on every axis (worst case) |
//! | cross-axis sensitivity c (%, or an angle α: c = sin α) | `misalignment` | M = I + c·(J − I) (every axis picks up c of each other axis) |
//! | resolution (LSB/(°/s) or mdps/LSB) | `resolution` | q = 1/sensitivity |
//! | full scale (°/s) | `full_scale` | FS |
//!
//! Note on B → σ_B: gnss-ins-sim uses σ_B = B directly (7.6 % below the
//! mapping above); the Allan deviation of noise simulated with this mapping
//! has its floor at 0.664·B, which is what a datasheet's B means.
//!
//! ```
//! use gyrodrift::noise::spec::{GyroSpec, DensityReading};
//! let spec: GyroSpec = serde_json::from_str(r#"{
//!     "noise_density": "0.005 deg/s/rtHz",
//!     "bias_instability": "8 deg/h",
//!     "correlation_time": "100 s"
//! }"#).unwrap();
//! let c = spec.convert(100.0).unwrap();
//! let sigma = c.model.white_noise.unwrap().0[0];
//! assert!((sigma - 0.005f64.to_radians() * 10.0).abs() < 1e-15); // ND·√fs, rad/s
//! assert!((c.arw_deg_rt_h().unwrap() - 0.30).abs() < 1e-12);      // °/√h, two-sided
//! ```

use super::units::Dimension::{
    Angle, Fraction, NoiseDensity, Rate, RateRandomWalk, Resolution, Sensitivity, Time,
};
use super::units::{Dimension, Quantity};
use super::{BiasInstability, NoiseModel, PerAxis, ResidualBias};
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// Ratio of the largest Allan deviation of a first-order Gauss–Markov
/// process to its stationary σ_B: max over T of
/// √((τ/T)[2 − (τ/T)(3 − 4e^{−T/τ} + e^{−2T/τ})]), reached at T = 1.8926 τ.
pub const GAUSS_MARKOV_ADEV_PEAK: f64 = 0.617_364_283;

/// The Allan-deviation floor of flicker (bias instability) noise in units
/// of B: √(2 ln 2 / π) ≈ 0.664.
pub fn flicker_floor_factor() -> f64 {
    libm::sqrt(2.0 * core::f64::consts::LN_2 / core::f64::consts::PI)
}

/// Correlation time used when a spec gives B but no τ, s (gnss-ins-sim's).
pub const DEFAULT_CORRELATION_TIME: f64 = 100.0;

const RAD_TO_DEG: f64 = 180.0 / core::f64::consts::PI;

/// How a datasheet's noise density is to be read.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DensityReading {
    /// The density that gives angle STD = ND·√t; ARW (°/√h) = ND (°/s/√Hz)·60.
    #[default]
    TwoSided,
    /// A one-sided density (Analog Devices): ARW = ND·60/√2.
    OneSided,
}

/// A bias capture: the gyro averaged at rest before use, leaving a
/// residual bias of per-axis STD σ/√N_cap.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BiasCapture {
    /// Samples averaged (taken at the scenario's fs).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub samples: Option<u64>,
    /// Or: the capture's duration (a time, e.g. "5 s").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<Quantity>,
}

/// Datasheet figures of one gyroscope (every field optional, with units).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GyroSpec {
    /// Rate noise density ND, e.g. "0.005 deg/s/rtHz".
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub noise_density: Option<Quantity>,
    /// How ND is to be read (default two-sided).
    #[serde(default, skip_serializing_if = "is_default")]
    pub density_reading: DensityReading,
    /// Angle random walk, e.g. "0.34 deg/rth"; wins over ND when both are given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle_random_walk: Option<Quantity>,
    /// Bias instability B (the Allan floor / 0.664), e.g. "8 deg/h".
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bias_instability: Option<Quantity>,
    /// Correlation time τ of the Gauss–Markov bias, e.g. "100 s".
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub correlation_time: Option<Quantity>,
    /// Rate random walk K, e.g. "0.5 deg/h/rth" (used when B is absent).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate_random_walk: Option<Quantity>,
    /// Bias capture before use → residual bias drawn per run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bias_capture: Option<BiasCapture>,
    /// A fixed residual bias vector, e.g. ["0.1 deg/s", "0 deg/s", "-0.05 deg/s"].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub residual_bias: Option<[Quantity; 3]>,
    /// Zero-rate offset (uncalibrated), e.g. "20 deg/s"; used only without
    /// a bias capture or a residual bias.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub zero_rate_offset: Option<Quantity>,
    /// Sensitivity tolerance, e.g. "3 %".
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensitivity_tolerance: Option<Quantity>,
    /// Cross-axis sensitivity, e.g. "2 %", or a misalignment angle "0.25 deg".
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cross_axis: Option<Quantity>,
    /// Resolution, e.g. "16.4 LSB/(deg/s)" or "8.75 mdps/LSB".
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub resolution: Option<Quantity>,
    /// Full scale (measurement range), e.g. "2000 deg/s".
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub full_scale: Option<Quantity>,
}

/// A datasheet figure of [`GyroSpec`]: its field name, what it is, the
/// dimensions its value may have (a front end offers their units) and the
/// range datasheets give it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Field {
    /// The serde name of the field (`noise_density`, …).
    pub name: &'static str,
    /// What the figure is, in a datasheet's words.
    pub label: &'static str,
    /// The dimensions its value may have, the usual one first.
    pub dimensions: &'static [Dimension],
    /// What datasheets hold, per dimension (one range each; none: no check).
    pub typical: &'static [Typical],
}

/// The range of a figure across datasheets, from consumer MEMS to
/// navigation grade (PRESETS.md and the gnss-ins-sim grades, widened by an
/// order of magnitude or more): a value outside it is far more likely a
/// wrong unit than a real gyro. Magnitudes are compared (a bias may be
/// negative); 0 (error-free) is always accepted.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Typical {
    /// The dimension the range is for.
    pub dimension: Dimension,
    /// Smallest usual magnitude, in `unit` (0: no lower bound).
    pub min: f64,
    /// Largest usual magnitude, in `unit`.
    pub max: f64,
    /// The unit of `min` and `max` (a common unit of the dimension).
    pub unit: &'static str,
}

impl Typical {
    /// The range in SI: (min, max).
    pub fn si(&self) -> (f64, f64) {
        let one = super::units::convert(1.0, self.unit, &[self.dimension])
            .expect("a typical range's unit parses")
            .si;
        (self.min * one, self.max * one)
    }
}

impl Field {
    /// The field called `name` (`residual_bias[2]` is `residual_bias`).
    pub fn named(name: &str) -> Option<&'static Field> {
        let base = name.split(['[', '.']).next().unwrap_or(name);
        FIELDS.iter().find(|f| f.name == base)
    }

    /// A warning when `si` (a value of dimension `dim`, in SI) lies outside
    /// what datasheets give this figure, saying the usual range; None inside
    /// it, at 0, or for a dimension without a range.
    pub fn check(&self, si: f64, dim: Dimension) -> Option<String> {
        let t = self.typical.iter().find(|t| t.dimension == dim)?;
        let (lo, hi) = t.si();
        let v = si.abs();
        if v == 0.0 || (v >= lo && v <= hi) {
            return None;
        }
        let side = if v > hi { "above" } else { "below" };
        let shown = super::units::round_significant(v * t.max / hi, 3);
        let range = if t.min > 0.0 {
            format!("{}–{} {}", t.min, t.max, t.unit)
        } else {
            format!("up to {} {}", t.max, t.unit)
        };
        Some(format!(
            "{} of {shown} {} is far {side} what datasheets give (usually {range}): check the number and its unit",
            self.label, t.unit
        ))
    }
}

/// Every figure of [`GyroSpec`] that is a value with a unit, in the order a
/// datasheet gives them (`residual_bias` is three of these, one per axis;
/// `bias_capture.duration` a time).
pub const FIELDS: &[Field] = {
    use Dimension::*;
    const fn range(dimension: Dimension, min: f64, max: f64, unit: &'static str) -> Typical {
        Typical {
            dimension,
            min,
            max,
            unit,
        }
    }
    &[
        Field {
            name: "noise_density",
            label: "rate noise density",
            dimensions: &[NoiseDensity],
            typical: &[range(NoiseDensity, 1e-5, 1.0, "°/s/√Hz")],
        },
        Field {
            name: "angle_random_walk",
            label: "angle random walk",
            dimensions: &[NoiseDensity],
            typical: &[range(NoiseDensity, 5e-4, 60.0, "°/√h")],
        },
        Field {
            name: "bias_instability",
            label: "bias instability",
            dimensions: &[Rate],
            typical: &[range(Rate, 1e-3, 1000.0, "°/h")],
        },
        Field {
            name: "correlation_time",
            label: "bias correlation time",
            dimensions: &[Time],
            typical: &[range(Time, 0.1, 100_000.0, "s")],
        },
        Field {
            name: "rate_random_walk",
            label: "rate random walk",
            dimensions: &[RateRandomWalk],
            typical: &[range(RateRandomWalk, 1e-4, 1000.0, "°/h/√h")],
        },
        Field {
            name: "residual_bias",
            label: "residual bias (per axis)",
            dimensions: &[Rate],
            typical: &[range(Rate, 0.0, 10.0, "°/s")],
        },
        Field {
            name: "zero_rate_offset",
            label: "zero-rate offset",
            dimensions: &[Rate],
            typical: &[range(Rate, 0.0, 50.0, "°/s")],
        },
        Field {
            name: "sensitivity_tolerance",
            label: "sensitivity tolerance",
            dimensions: &[Fraction],
            typical: &[range(Fraction, 0.0, 10.0, "%")],
        },
        Field {
            name: "cross_axis",
            label: "cross-axis sensitivity",
            dimensions: &[Fraction, Angle],
            typical: &[range(Fraction, 0.0, 10.0, "%"), range(Angle, 0.0, 5.0, "°")],
        },
        Field {
            name: "resolution",
            label: "resolution",
            dimensions: &[Resolution, Sensitivity, Rate],
            typical: &[
                range(Resolution, 1e-3, 1000.0, "mdps/LSB"),
                range(Sensitivity, 1.0, 1e6, "LSB/(°/s)"),
                range(Rate, 1e-3, 1000.0, "mdps"),
            ],
        },
        Field {
            name: "full_scale",
            label: "full scale",
            dimensions: &[Rate],
            typical: &[range(Rate, 10.0, 10_000.0, "°/s")],
        },
    ]
};

/// A figure outside the range datasheets give it ([`Field::check`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FieldWarning {
    /// The spec field (`noise_density`, `residual_bias[1]`).
    pub field: String,
    /// What is unusual, with the usual range.
    pub message: String,
}

fn is_default<T: Default + PartialEq>(v: &T) -> bool {
    *v == T::default()
}

/// One step of a conversion: a derived value, its unit and how it was obtained.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Line {
    /// What the value is.
    pub name: String,
    /// The value, in `unit`.
    pub value: f64,
    /// Its unit.
    pub unit: String,
    /// The rule or source.
    pub note: String,
}

/// A spec converted at one sampling rate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Conversion {
    /// The sampling rate of the conversion, Hz.
    pub fs: f64,
    /// The spec as given.
    pub spec: GyroSpec,
    /// The model in simulation units.
    pub model: NoiseModel,
    /// Every derived value with its unit and rule.
    pub lines: Vec<Line>,
    /// Datasheet figures absent from the spec (left error-free).
    pub missing: Vec<String>,
    /// The errors the model leaves out for want of a figure
    /// ([`NoiseModel::not_simulated`]).
    #[serde(default)]
    pub not_simulated: Vec<String>,
    /// Assumptions made and figures not used.
    pub notes: Vec<String>,
    /// Figures far outside what datasheets give ([`GyroSpec::warnings`]).
    #[serde(default)]
    pub warnings: Vec<FieldWarning>,
}

impl Conversion {
    /// The line called `name`, if any.
    pub fn line(&self, name: &str) -> Option<&Line> {
        self.lines.iter().find(|l| l.name == name)
    }
    /// Angle random walk N as simulated, °/√h.
    pub fn arw_deg_rt_h(&self) -> Option<f64> {
        self.line("angle random walk N").map(|l| l.value)
    }
}

fn get(name: &str, q: &Option<Quantity>, dims: &[Dimension]) -> Result<Option<(f64, Dimension)>> {
    match q {
        None => Ok(None),
        Some(q) => {
            let p = q.si(dims).map_err(|e| Error::param(name, q, e))?;
            Ok(Some((p.si, p.dim)))
        }
    }
}

fn non_negative(name: &str, q: &Option<Quantity>, v: f64) -> Result<()> {
    if v < 0.0 {
        return Err(Error::param(
            name,
            q.as_ref().map(|q| q.to_string()).unwrap_or_default(),
            "must be ≥ 0",
        ));
    }
    Ok(())
}

/// Checks that the figure `q` of field `name`, `v` in SI, is > 0 (not NaN).
fn positive(name: &str, q: &Option<Quantity>, v: f64) -> Result<()> {
    if v.is_nan() || v <= 0.0 {
        return Err(Error::param(
            name,
            q.as_ref().map(|q| q.to_string()).unwrap_or_default(),
            "must be > 0",
        ));
    }
    Ok(())
}

impl GyroSpec {
    /// The spec from JSON; errors name the field.
    pub fn from_json(text: &str) -> Result<Self> {
        serde_json::from_str(text).map_err(|e| Error::input(format!("gyro spec: {e}")))
    }

    /// The single-quantity figures by field name: noise density and angle
    /// random walk first, then the others in the datasheet's order.
    fn quantities(&self) -> [(&'static str, &Option<Quantity>); 10] {
        [
            ("noise_density", &self.noise_density),
            ("angle_random_walk", &self.angle_random_walk),
            ("bias_instability", &self.bias_instability),
            ("correlation_time", &self.correlation_time),
            ("rate_random_walk", &self.rate_random_walk),
            ("zero_rate_offset", &self.zero_rate_offset),
            ("sensitivity_tolerance", &self.sensitivity_tolerance),
            ("cross_axis", &self.cross_axis),
            ("resolution", &self.resolution),
            ("full_scale", &self.full_scale),
        ]
    }

    /// Names of the datasheet figures that are absent.
    pub fn missing(&self) -> Vec<String> {
        let mut m = Vec::new();
        if self.noise_density.is_none() && self.angle_random_walk.is_none() {
            m.push("noise_density".to_string());
        }
        for (name, v) in self.quantities().into_iter().skip(2) {
            if v.is_none() && !(name == "correlation_time" && self.bias_instability.is_none()) {
                m.push(name.to_string());
            }
        }
        m
    }

    /// Checks every figure's unit and sign without a sampling rate.
    pub fn validate(&self) -> Result<()> {
        self.convert(100.0).map(|_| ())
    }

    /// The model at sampling rate `fs` (Hz) and every step of the conversion.
    pub fn convert(&self, fs: f64) -> Result<Conversion> {
        crate::error::positive("fs", fs)?;
        let mut st = Steps::default();
        let n = self.white_noise(fs, &mut st)?;
        self.residual_bias(fs, n, &mut st)?;
        self.bias_drift(fs, &mut st)?;
        self.scale_factor(&mut st)?;
        self.misalignment(&mut st)?;
        self.quantisation(&mut st)?;
        self.saturation(&mut st)?;
        st.model.validate()?;
        Ok(Conversion {
            fs,
            spec: self.clone(),
            model: st.model.clone(),
            lines: st.lines,
            missing: self.missing(),
            not_simulated: st
                .model
                .not_simulated()
                .into_iter()
                .map(String::from)
                .collect(),
            notes: st.notes,
            warnings: self.warnings(),
        })
    }

    /// The figures far outside what datasheets give them, each with the
    /// usual range (figures whose unit does not parse are left to
    /// [`GyroSpec::convert`]'s errors).
    pub fn warnings(&self) -> Vec<FieldWarning> {
        let mut figures: Vec<(String, &Quantity)> = self
            .quantities()
            .into_iter()
            .filter_map(|(n, q)| q.as_ref().map(|q| (n.to_string(), q)))
            .collect();
        if let Some(b) = &self.residual_bias {
            figures.extend(
                b.iter()
                    .enumerate()
                    .map(|(i, q)| (format!("residual_bias[{i}]"), q)),
            );
        }
        figures
            .into_iter()
            .filter_map(|(name, q)| {
                let field = Field::named(&name)?;
                let p = q.si(field.dimensions).ok()?;
                let message = field.check(p.si, p.dim)?;
                Some(FieldWarning {
                    field: name,
                    message,
                })
            })
            .collect()
    }

    /// White noise: N from the noise density (read as `density_reading`
    /// says) or from the angle random walk, which wins; σ = N·√fs per
    /// sample. Returns N, rad/√s.
    fn white_noise(&self, fs: f64, st: &mut Steps) -> Result<Option<f64>> {
        let nd = get("noise_density", &self.noise_density, &[NoiseDensity])?;
        let arw = get(
            "angle_random_walk",
            &self.angle_random_walk,
            &[NoiseDensity],
        )?;
        if let Some((v, _)) = nd {
            non_negative("noise_density", &self.noise_density, v)?;
        }
        if let Some((v, _)) = arw {
            non_negative("angle_random_walk", &self.angle_random_walk, v)?;
        }
        let mut n_density = nd.map(|(nd, _)| self.density_readings(nd, st));
        if let Some((a, _)) = arw {
            if let Some(from_nd) = n_density {
                self.compare_with_arw(a, from_nd, st);
            }
            n_density = Some(a);
        }
        if let Some(n) = n_density {
            self.white_noise_sigma(n, nd.map(|(nd, _)| nd), arw.is_some(), fs, st);
        }
        Ok(n_density)
    }

    /// The lines of a noise density `nd` (rad/s/√Hz) and its two readings;
    /// returns N as `density_reading` reads it, rad/√s.
    fn density_readings(&self, nd: f64, st: &mut Steps) -> f64 {
        let reading_factor = match self.density_reading {
            DensityReading::TwoSided => 1.0,
            DensityReading::OneSided => core::f64::consts::FRAC_1_SQRT_2,
        };
        st.line("noise density ND", nd * RAD_TO_DEG, "°/s/√Hz", "as given");
        st.line(
            "ARW, two-sided reading ND·60",
            nd * RAD_TO_DEG * 60.0,
            "°/√h",
            "angle STD = ND·√t",
        );
        st.line(
            "ARW, one-sided reading ND·60/√2",
            nd * RAD_TO_DEG * 60.0 * core::f64::consts::FRAC_1_SQRT_2,
            "°/√h",
            "Analog Devices' convention",
        );
        nd * reading_factor
    }

    /// A note when the given ARW `a` and the density's N `from_nd` (both
    /// rad/√s) differ by more than 5 %: the other reading may be meant.
    fn compare_with_arw(&self, a: f64, from_nd: f64, st: &mut Steps) {
        let rel = (from_nd - a).abs() / a.max(f64::MIN_POSITIVE);
        if rel <= 0.05 {
            return;
        }
        let other = if self.density_reading == DensityReading::TwoSided {
            "one_sided"
        } else {
            "two_sided"
        };
        st.notes.push(format!(
            "angle_random_walk ({}) is used; the noise density read {:?} gives {:.4} °/√h ({:.0} % off) — \
             density_reading \"{other}\" may be the datasheet's",
            self.angle_random_walk.as_ref().expect("given"),
            self.density_reading,
            from_nd * RAD_TO_DEG * 60.0,
            rel * 100.0
        ));
    }

    /// The white noise of N (rad/√s) at `fs`: σ = N·√fs, beside MATLAB's
    /// ND·√(fs/2) when a density `nd` (rad/s/√Hz) is given.
    fn white_noise_sigma(&self, n: f64, nd: Option<f64>, arw_given: bool, fs: f64, st: &mut Steps) {
        let how = if arw_given {
            "angle_random_walk as given"
        } else if self.density_reading == DensityReading::TwoSided {
            "ND·60 (two-sided reading)"
        } else {
            "ND·60/√2 (one-sided reading)"
        };
        st.line("angle random walk N", n * RAD_TO_DEG * 60.0, "°/√h", how);
        st.line("angle random walk N (SI)", n, "rad/√s", "= rad/s/√Hz");
        let sigma = n * libm::sqrt(fs);
        st.line(
            "white noise σ per sample",
            sigma,
            "rad/s",
            "N·√fs (preserves the angle random walk; Kalibr, gnss-ins-sim)",
        );
        st.line(
            "white noise σ per sample (°/s)",
            sigma * RAD_TO_DEG,
            "°/s",
            "N·√fs",
        );
        if let Some(nd) = nd {
            st.line(
                "MATLAB alternative σ = ND·√(fs/2)",
                nd * libm::sqrt(fs / 2.0),
                "rad/s",
                "not used: MATLAB imuSensor's default; halves the angle-random-walk variance",
            );
        }
        st.model.white_noise = Some(PerAxis::from(sigma));
    }

    /// Residual bias: drawn per run after a bias capture (sized by N,
    /// rad/√s), a fixed vector, or the zero-rate offset on every axis.
    fn residual_bias(&self, fs: f64, n_density: Option<f64>, st: &mut Steps) -> Result<()> {
        let fixed = self.fixed_residual_bias()?;
        let zro = get("zero_rate_offset", &self.zero_rate_offset, &[Rate])?;
        match (&self.bias_capture, fixed) {
            (Some(_), Some(_)) => {
                return Err(Error::param(
                    "bias_capture",
                    "given",
                    "give either a bias capture (residual bias drawn per run) or a fixed residual_bias, not both",
                ))
            }
            (Some(cap), None) => {
                captured_bias(cap, n_density, fs, st)?;
                if zro.is_some() {
                    st.notes
                        .push("zero_rate_offset is not used: the bias capture removes it".into());
                }
            }
            (None, Some(b)) => {
                let norm = (b[0] * b[0] + b[1] * b[1] + b[2] * b[2]).sqrt();
                st.line("residual bias |b| (fixed)", norm, "rad/s", "as given");
                st.model.residual_bias = Some(ResidualBias::Fixed(b.into()));
                if zro.is_some() {
                    st.notes
                        .push("zero_rate_offset is not used: residual_bias is given".into());
                }
            }
            (None, None) => {
                if let Some((z, _)) = zro {
                    uncalibrated_bias(z, st);
                }
            }
        }
        Ok(())
    }

    /// The fixed residual bias vector, rad/s, if given.
    fn fixed_residual_bias(&self) -> Result<Option<[f64; 3]>> {
        let Some(v) = &self.residual_bias else {
            return Ok(None);
        };
        let mut b = [0.0; 3];
        for (i, q) in v.iter().enumerate() {
            b[i] = q
                .si(&[Rate])
                .map_err(|e| Error::param(format!("residual_bias[{i}]"), q, e))?
                .si;
        }
        Ok(Some(b))
    }

    /// Bias drift: a Gauss–Markov process from B (and τ), else a rate
    /// random walk from K (one bias process: B wins).
    fn bias_drift(&self, fs: f64, st: &mut Steps) -> Result<()> {
        let b = get("bias_instability", &self.bias_instability, &[Rate])?;
        let tau = get("correlation_time", &self.correlation_time, &[Time])?;
        let k = get(
            "rate_random_walk",
            &self.rate_random_walk,
            &[RateRandomWalk],
        )?;
        if let Some((b, _)) = b {
            self.gauss_markov(b, tau.map(|(t, _)| t), k.is_some(), st)
        } else if let Some((k, _)) = k {
            self.rate_random_walk(k, tau.is_some(), fs, st)
        } else {
            Ok(())
        }
    }

    /// The Gauss–Markov bias of B (rad/s) and τ (s, default
    /// [`DEFAULT_CORRELATION_TIME`]): σ_B = 0.664·B / 0.61736.
    fn gauss_markov(&self, b: f64, tau: Option<f64>, k_given: bool, st: &mut Steps) -> Result<()> {
        non_negative("bias_instability", &self.bias_instability, b)?;
        let tau = match tau {
            Some(t) => {
                crate::error::positive("correlation_time", t)?;
                t
            }
            None => {
                st.notes.push(format!(
                    "correlation_time not given: {DEFAULT_CORRELATION_TIME} s assumed (gnss-ins-sim's)"
                ));
                DEFAULT_CORRELATION_TIME
            }
        };
        let sigma = flicker_floor_factor() * b / GAUSS_MARKOV_ADEV_PEAK;
        st.line(
            "bias instability B",
            b * RAD_TO_DEG * 3600.0,
            "°/h",
            "as given",
        );
        st.line("bias instability B (SI)", b, "rad/s", "");
        st.line(
            "Allan floor 0.664·B",
            flicker_floor_factor() * b,
            "rad/s",
            "√(2 ln 2/π)·B",
        );
        st.line(
            "Gauss–Markov σ_B",
            sigma,
            "rad/s",
            "0.664·B / 0.61736 (GM Allan deviation peak = floor); gnss-ins-sim uses σ_B = B",
        );
        st.line("Gauss–Markov τ", tau, "s", "correlation time");
        st.model.bias_instability = Some(BiasInstability::GaussMarkov {
            sigma: PerAxis::from(sigma),
            tau,
        });
        if k_given {
            st.notes.push(
                "rate_random_walk is not simulated: the model holds one bias process and bias_instability is given".into(),
            );
        }
        Ok(())
    }

    /// The rate random walk of K (rad/s/√s): a step of K·√Δt per sample.
    fn rate_random_walk(&self, k: f64, tau_given: bool, fs: f64, st: &mut Steps) -> Result<()> {
        non_negative("rate_random_walk", &self.rate_random_walk, k)?;
        st.line(
            "rate random walk K",
            k * RAD_TO_DEG * 3600.0 * 60.0,
            "°/h/√h",
            "as given",
        );
        st.line("rate random walk K (SI)", k, "rad/s/√s", "");
        st.line(
            "random-walk step σ per sample",
            k / libm::sqrt(fs),
            "rad/s",
            "K·√Δt",
        );
        st.model.bias_instability = Some(BiasInstability::RateRandomWalk {
            k: PerAxis::from(k),
        });
        if tau_given {
            st.notes
                .push("correlation_time is not used: it belongs to bias_instability".into());
        }
        Ok(())
    }

    /// Scale factor s = the sensitivity tolerance, on every axis.
    fn scale_factor(&self, st: &mut Steps) -> Result<()> {
        let Some((t, _)) = get(
            "sensitivity_tolerance",
            &self.sensitivity_tolerance,
            &[Fraction],
        )?
        else {
            return Ok(());
        };
        let t = t.abs();
        if t >= 1.0 {
            return Err(Error::param(
                "sensitivity_tolerance",
                self.sensitivity_tolerance.as_ref().expect("given"),
                "must be < 100 %",
            ));
        }
        st.line(
            "scale factor s",
            t,
            "(fraction)",
            "= sensitivity tolerance, every axis (worst case)",
        );
        st.model.scale_factor = Some(PerAxis::from(t));
        Ok(())
    }

    /// Misalignment M = I + c·(J − I) from the cross-axis sensitivity c (a
    /// fraction, or an angle α: c = sin α).
    fn misalignment(&self, st: &mut Steps) -> Result<()> {
        let Some((c, dim)) = get("cross_axis", &self.cross_axis, &[Fraction, Angle])? else {
            return Ok(());
        };
        let c = if dim == Angle {
            libm::sin(c.abs())
        } else {
            c.abs()
        };
        if c >= 0.5 {
            return Err(Error::param(
                "cross_axis",
                self.cross_axis.as_ref().expect("given"),
                "must be < 50 %",
            ));
        }
        let how = if dim == Angle {
            "sin(angle)"
        } else {
            "as given"
        };
        st.line("cross-axis sensitivity c", c, "(fraction)", how);
        st.model.misalignment = Some([[1.0, c, c], [c, 1.0, c], [c, c, 1.0]]);
        st.line("misalignment M", c, "off-diagonal", "M = I + c·(J − I)");
        Ok(())
    }

    /// Quantisation to the resolution q (1 LSB, rad/s; 1/sensitivity).
    fn quantisation(&self, st: &mut Steps) -> Result<()> {
        let Some((q, dim)) = get(
            "resolution",
            &self.resolution,
            &[Resolution, Sensitivity, Rate],
        )?
        else {
            return Ok(());
        };
        positive("resolution", &self.resolution, q)?;
        let q = if dim == Sensitivity { 1.0 / q } else { q };
        let how = if dim == Sensitivity {
            "1 / sensitivity"
        } else {
            "as given"
        };
        st.line("resolution q (1 LSB)", q, "rad/s", how);
        st.line(
            "resolution q (1 LSB, m°/s)",
            q * RAD_TO_DEG * 1e3,
            "mdps",
            "",
        );
        st.model.resolution = Some(PerAxis::from(q));
        Ok(())
    }

    /// Saturation at the full scale ±FS, rad/s.
    fn saturation(&self, st: &mut Steps) -> Result<()> {
        let Some((f, _)) = get("full_scale", &self.full_scale, &[Rate])? else {
            return Ok(());
        };
        positive("full_scale", &self.full_scale, f)?;
        st.line("full scale ±FS", f, "rad/s", "saturation");
        st.model.full_scale = Some(PerAxis::from(f));
        Ok(())
    }
}

/// A conversion being built: the model so far, its steps and notes.
#[derive(Default)]
struct Steps {
    model: NoiseModel,
    lines: Vec<Line>,
    notes: Vec<String>,
}

impl Steps {
    fn line(&mut self, name: &str, value: f64, unit: &str, note: &str) {
        self.lines.push(Line {
            name: name.into(),
            value,
            unit: unit.into(),
            note: note.into(),
        })
    }
}

/// The residual bias a bias capture leaves, drawn per run: per-axis
/// σ/√N_cap = N/√S for N (rad/√s) and a capture of S seconds.
fn captured_bias(cap: &BiasCapture, n_density: Option<f64>, fs: f64, st: &mut Steps) -> Result<()> {
    let n = n_density.ok_or_else(|| {
        Error::param(
            "bias_capture",
            "given",
            "needs the noise density (or angle random walk) to size the residual bias",
        )
    })?;
    let seconds = capture_seconds(cap, fs)?;
    let s = n / libm::sqrt(seconds);
    let samples = format!("{} samples at {fs} Hz", (seconds * fs).round());
    st.line("bias capture", seconds, "s", &samples);
    st.line(
        "residual bias σ per axis, drawn per run",
        s,
        "rad/s",
        "σ/√N_cap = N/√S",
    );
    st.model.residual_bias = Some(ResidualBias::Drawn {
        per_run_sigma: PerAxis::from(s),
    });
    Ok(())
}

/// The duration of a bias capture, s: its samples at `fs`, or its duration.
fn capture_seconds(cap: &BiasCapture, fs: f64) -> Result<f64> {
    match (cap.samples, &cap.duration) {
        (Some(k), None) if k > 0 => Ok(k as f64 / fs),
        (None, Some(d)) => {
            let s = d
                .si(&[Time])
                .map_err(|e| Error::param("bias_capture.duration", d, e))?
                .si;
            crate::error::positive("bias_capture.duration", s)?;
            Ok(s)
        }
        _ => Err(Error::param(
            "bias_capture",
            format!("{cap:?}"),
            "give `samples` (a positive count at the scenario's fs) or `duration` (e.g. \"5 s\"), one of them",
        )),
    }
}

/// An uncalibrated gyro's residual bias: the zero-rate offset z (rad/s)
/// on every axis.
fn uncalibrated_bias(z: f64, st: &mut Steps) {
    let z = z.abs();
    st.line(
        "residual bias per axis (fixed, = zero-rate offset)",
        z,
        "rad/s",
        "uncalibrated gyro: b = (z, z, z)",
    );
    st.model.residual_bias = Some(ResidualBias::Fixed([z; 3].into()));
    st.notes.push(
        "zero_rate_offset is simulated as an uncalibrated bias; give a bias_capture to simulate a calibrated gyro"
            .into(),
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(s: &str) -> Option<Quantity> {
        Some(Quantity::parse(s).unwrap())
    }

    #[test]
    fn mpu6050_density_gives_arw_0_30_two_sided() {
        // PRESETS.md: MPU-6050 0.005 °/s/√Hz → ARW 0.30 °/√h (two-sided reading).
        let spec = GyroSpec {
            noise_density: q("0.005 °/s/√Hz"),
            ..Default::default()
        };
        let c = spec.convert(100.0).unwrap();
        assert!((c.arw_deg_rt_h().unwrap() - 0.30).abs() < 1e-12);
    }

    #[test]
    fn adis16470_density_gives_arw_0_34_one_sided() {
        // PRESETS.md: ADIS16470 0.008 °/s/√Hz → 0.34 °/√h (one-sided: ND·60/√2 = 0.3394).
        let spec = GyroSpec {
            noise_density: q("0.008 deg/s/rtHz"),
            density_reading: DensityReading::OneSided,
            ..Default::default()
        };
        let c = spec.convert(100.0).unwrap();
        assert!(
            (c.arw_deg_rt_h().unwrap() - 0.34).abs() < 0.005,
            "{:?}",
            c.arw_deg_rt_h()
        );
        // σ per sample = N·√fs with N = ND/√2.
        let sigma = c.model.white_noise.unwrap().0[0];
        assert!((sigma - 0.008f64.to_radians() / 2f64.sqrt() * 10.0).abs() < 1e-15);
    }

    #[test]
    fn eight_deg_per_hour_is_3_88e_5_rad_per_s() {
        let spec = GyroSpec {
            bias_instability: q("8 deg/h"),
            correlation_time: q("100 s"),
            ..Default::default()
        };
        let c = spec.convert(100.0).unwrap();
        let b = c.line("bias instability B (SI)").unwrap().value;
        assert!((b - 3.88e-5).abs() < 5e-8, "{b}");
    }

    #[test]
    fn gauss_markov_peak_constant_is_the_maximum_of_the_closed_form() {
        // ADEV²/σ_B² of a first-order GM at T = xτ: (1/x)[2 − (1/x)(3 − 4e^{−x} + e^{−2x})].
        let f = |x: f64| ((2.0 - (3.0 - 4.0 * (-x).exp() + (-2.0 * x).exp()) / x) / x).sqrt();
        let best = (1..100_000).map(|i| f(i as f64 * 1e-4)).fold(0.0, f64::max);
        assert!((best - GAUSS_MARKOV_ADEV_PEAK).abs() < 1e-8, "{best}");
        assert!((f(1.8926) - GAUSS_MARKOV_ADEV_PEAK).abs() < 1e-8);
    }

    #[test]
    fn bias_capture_gives_the_papers_residual_bias() {
        // The paper: σ = 0.05 rad/s per sample, 500 samples → 0.05/√500 ≈ 0.0022 rad/s.
        // N = σ/√fs at fs = 128 Hz.
        let n = 0.05 / 128f64.sqrt();
        let spec = GyroSpec {
            noise_density: Some(Quantity::new(n, "rad/s/rtHz")),
            bias_capture: Some(BiasCapture {
                samples: Some(500),
                duration: None,
            }),
            zero_rate_offset: q("20 deg/s"),
            ..Default::default()
        };
        let c = spec.convert(128.0).unwrap();
        match c.model.residual_bias {
            Some(ResidualBias::Drawn { per_run_sigma }) => {
                assert!((per_run_sigma.0[0] - 0.05 / 500f64.sqrt()).abs() < 1e-15)
            }
            other => panic!("{other:?}"),
        }
        assert!(c
            .notes
            .iter()
            .any(|n| n.contains("zero_rate_offset is not used")));
    }

    #[test]
    fn sensor_figures_map_to_the_core_models() {
        let spec = GyroSpec {
            sensitivity_tolerance: q("3 %"),
            cross_axis: q("2 %"),
            resolution: q("16.4 LSB/(deg/s)"),
            full_scale: q("2000 dps"),
            rate_random_walk: q("1 deg/h/rth"),
            ..Default::default()
        };
        let m = spec.convert(100.0).unwrap().model;
        assert_eq!(m.scale_factor.unwrap().0, [0.03; 3]);
        assert_eq!(m.misalignment.unwrap()[1], [0.02, 1.0, 0.02]);
        assert!((m.resolution.unwrap().0[0] - 1.0f64.to_radians() / 16.4).abs() < 1e-15);
        assert!((m.full_scale.unwrap().0[0] - 2000f64.to_radians()).abs() < 1e-12);
        match m.bias_instability {
            Some(BiasInstability::RateRandomWalk { k }) => {
                assert!((k.0[0] - 1f64.to_radians() / 3600.0 / 60.0).abs() < 1e-18)
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn figures_far_outside_datasheets_are_warned_with_the_usual_range() {
        // The issue's mistake: "5 mdps/rtHz" read as 5 °/s/√Hz (300 °/√h).
        let spec = GyroSpec {
            noise_density: q("5 deg/s/rtHz"),
            bias_instability: q("2000 deg/h"),
            sensitivity_tolerance: q("12 %"),
            residual_bias: Some([
                q("0 deg/s").unwrap(),
                q("-30 deg/s").unwrap(),
                q("1 deg/s").unwrap(),
            ]),
            ..Default::default()
        };
        let w = spec.convert(100.0).unwrap().warnings;
        let fields: Vec<&str> = w.iter().map(|w| w.field.as_str()).collect();
        assert_eq!(
            fields,
            [
                "noise_density",
                "bias_instability",
                "sensitivity_tolerance",
                "residual_bias[1]"
            ]
        );
        assert!(
            w[0].message.contains("5 °/s/√Hz") && w[0].message.contains("0.00001–1 °/s/√Hz"),
            "{}",
            w[0].message
        );
        assert!(
            w[1].message.contains("above") && w[1].message.contains("1000 °/h"),
            "{}",
            w[1].message
        );
        assert!(w[3].message.contains("30 °/s"), "{}", w[3].message);
        // The same density written right is within the range, and so is 0.
        let ok = GyroSpec {
            noise_density: q("5 mdps/rtHz"),
            zero_rate_offset: q("0 deg/s"),
            ..Default::default()
        };
        assert!(ok.warnings().is_empty());
        let low = GyroSpec {
            noise_density: q("1e-9 deg/s/rtHz"),
            ..Default::default()
        };
        assert!(low.warnings()[0].message.contains("below"));
    }

    /// Every preset's figures are real datasheets' figures: none is outside
    /// the typical ranges (an independent check of the ranges' width), and
    /// every range's unit is of its dimension.
    #[test]
    fn no_preset_is_outside_the_typical_ranges() {
        for p in super::super::presets::all() {
            assert_eq!(p.spec.warnings(), [], "{}", p.id);
        }
        for f in FIELDS {
            for t in f.typical {
                let (lo, hi) = t.si();
                assert!(lo < hi && f.dimensions.contains(&t.dimension), "{}", f.name);
            }
        }
    }

    #[test]
    fn bad_figures_name_the_field_and_the_expected_unit() {
        let spec = GyroSpec {
            noise_density: q("0.005 deg/s"),
            ..Default::default()
        };
        let e = spec.convert(100.0).unwrap_err().to_string();
        assert!(
            e.contains("noise_density") && e.contains("expected a noise density"),
            "{e}"
        );
        let e = GyroSpec::from_json(r#"{"noise_density": 0.005}"#)
            .unwrap_err()
            .to_string();
        assert!(e.contains("has no unit"), "{e}");
        let e = GyroSpec::from_json(r#"{"noise_densty": "0.005 dps/rtHz"}"#)
            .unwrap_err()
            .to_string();
        assert!(e.contains("noise_densty"), "{e}");
    }
}
