//! The one input format: a [`Scenario`] says which signal, which errors,
//! how many Monte Carlo runs and which seed. The CLI reads it from a JSON
//! file, the browser worker receives it as a message and the share link
//! carries it; all three produce the same [`Summary`].
//!
//! ```
//! use gyrodrift::Scenario;
//! let sc = Scenario::from_json(r#"{
//!     "signal": {"constant": {"omega": [0.3, 0.2, 0.1]}},
//!     "duration": 10, "fs": 128,
//!     "noise": {"white_noise": 0.05},
//!     "runs": 20, "seed": 1
//! }"#).unwrap();
//! let s = sc.run().unwrap();
//! assert_eq!(s.runs, 20);
//! assert_eq!(s.samples, 1280);
//! ```

use crate::error::{Error, Result};
use crate::noise::presets::Calibration;
use crate::noise::spec::GyroSpec;
use crate::noise::{NoiseKind, NoiseModel};
use crate::signal::{Signal, SignalSource, MAX_RUN_STEPS};
use crate::sim::{Prepared, Summary, MAX_CURVE_POINTS};
use serde::{Deserialize, Serialize};

/// Default number of Monte Carlo runs (the paper's 500).
pub const DEFAULT_RUNS: u64 = 500;
/// Default seed.
pub const DEFAULT_SEED: u64 = 1;
/// Largest number of runs a scenario may ask for.
pub const MAX_RUNS: u64 = 1_000_000;

fn default_runs() -> u64 {
    DEFAULT_RUNS
}
fn default_seed() -> u64 {
    DEFAULT_SEED
}
fn default_curve_points() -> usize {
    MAX_CURVE_POINTS
}

/// A complete simulation request.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Where the reference signal comes from.
    pub signal: SignalSource,
    /// Duration of synthetic signals, s (default 60).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
    /// Sampling rate of synthetic signals, Hz (default 128).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fs: Option<f64>,
    /// The gyro errors (empty: no error).
    #[serde(default)]
    pub noise: NoiseInput,
    /// Monte Carlo runs (default 500; 1 is used when nothing is random).
    #[serde(default = "default_runs")]
    pub runs: u64,
    /// Seed of every random stream (default 1).
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// θ(t) points kept, ≤ 1000 (default 1000).
    #[serde(default = "default_curve_points")]
    pub curve_points: usize,
    /// The world's vertical (up) in the sensor frame at t = 0, any length:
    /// θ is also split into tilt and heading (`sim::split`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertical: Option<[f64; 3]>,
}

impl Scenario {
    /// A scenario with defaults for everything but the signal.
    pub fn new(signal: SignalSource) -> Self {
        Scenario {
            signal,
            duration: None,
            fs: None,
            noise: NoiseInput::default(),
            runs: DEFAULT_RUNS,
            seed: DEFAULT_SEED,
            curve_points: MAX_CURVE_POINTS,
            vertical: None,
        }
    }

    /// Reads a scenario from JSON; errors say where the document is wrong.
    pub fn from_json(text: &str) -> Result<Self> {
        let sc: Scenario =
            crate::error::parse_json(text, crate::error::ErrorKind::InvalidScenario)?;
        sc.validate()?;
        Ok(sc)
    }

    /// The scenario as pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a scenario always serialises")
    }

    /// Checks runs, curve points and the noise model.
    pub fn validate(&self) -> Result<()> {
        if self.runs == 0 || self.runs > MAX_RUNS {
            return Err(Error::param(
                "runs",
                self.runs,
                format!("must be in 1..={MAX_RUNS}"),
            ));
        }
        if self.curve_points == 0 || self.curve_points > MAX_CURVE_POINTS {
            return Err(Error::param(
                "curve_points",
                self.curve_points,
                format!("must be in 1..={MAX_CURVE_POINTS}"),
            ));
        }
        if let Some(d) = self.duration {
            crate::error::positive("duration", d)?;
        }
        if let Some(f) = self.fs {
            crate::error::positive("fs", f)?;
        }
        if let Some(v) = self.vertical {
            crate::sim::split::unit_vertical(v)?;
        }
        self.noise.validate()
    }

    /// The noise model in simulation units at sampling rate `fs` (Hz).
    pub fn noise_model(&self, fs: f64) -> Result<NoiseModel> {
        self.noise.resolve(fs)
    }

    /// Builds the reference signal.
    pub fn build_signal(&self) -> Result<Signal> {
        self.validate()?;
        self.signal.build(self.duration, self.fs)
    }

    /// As [`Scenario::build_signal`], moving a recording's samples into the
    /// signal ([`SignalSource::take_signal`]): the scenario keeps none.
    pub fn take_signal(&mut self) -> Result<Signal> {
        self.validate()?;
        self.signal.take_signal(self.duration, self.fs)
    }

    /// Builds the signal and prepares the simulation.
    pub fn prepare(&self) -> Result<Prepared> {
        let signal = self.build_signal()?;
        self.prepare_with(&signal)
    }

    /// Prepares the simulation on an already built signal.
    pub fn prepare_with(&self, signal: &Signal) -> Result<Prepared> {
        let p = Prepared::new(
            signal,
            &self.noise_model(signal.fs())?,
            self.seed,
            self.curve_points,
        )?;
        let p = match self.vertical {
            Some(v) => p.with_vertical(v)?,
            None => p,
        };
        check_work(p.effective_runs(self.runs), signal.len())?;
        Ok(p)
    }

    /// Checks that every part of the scenario on `signal` stays within the
    /// work limit (runs × samples ≤ [`MAX_RUN_STEPS`]).
    pub fn check_work(&self, signal: &Signal) -> Result<()> {
        let model = self.noise_model(signal.fs())?;
        check_work(model.effective_runs(self.runs), signal.len())
    }

    /// Simulates on the calling thread and summarises.
    pub fn run(&self) -> Result<Summary> {
        let signal = self.build_signal()?;
        let p = self.prepare_with(&signal)?;
        let set = p.simulate(0..p.effective_runs(self.runs), &mut |_| {});
        Ok(p.summarize(&set))
    }

    /// One scenario per error type present in the noise model (each alone,
    /// on an ideal measurement: [`NoiseModel::components`]); then, when
    /// the model also has a measurement stage, the stage alone; then the
    /// combined one when it differs from the only part (more than one
    /// part, or none). Each keeps the seed, so a type's draws are the same
    /// alone and combined. The noise is resolved at the signal's rate.
    ///
    /// # Example
    ///
    /// ```
    /// use gyrodrift::scenario::Part;
    /// use gyrodrift::noise::NoiseKind;
    /// use gyrodrift::Scenario;
    /// let sc = Scenario::from_json(r#"{"signal": {"constant": {"omega": [0, 0, 1]}},
    ///     "noise": {"white_noise": 0.01, "resolution": 0.001}}"#).unwrap();
    /// let parts: Vec<Part> = sc.breakdown().unwrap().into_iter().map(|(p, _)| p).collect();
    /// assert_eq!(parts, [Part::Alone(NoiseKind::WhiteNoise), Part::MeasurementStage, Part::Combined]);
    /// ```
    pub fn breakdown(&self) -> Result<Vec<(Part, Scenario)>> {
        let fs = self.build_signal()?.fs();
        let model = self.noise_model(fs)?;
        Ok(Part::split(model)
            .into_iter()
            .map(|(part, noise)| (part, self.with_noise(noise)))
            .collect())
    }

    /// This scenario with `noise` in place of its own (a part of its
    /// [`Scenario::breakdown`]).
    pub fn with_noise(&self, noise: NoiseModel) -> Scenario {
        Scenario {
            noise: noise.into(),
            ..self.clone()
        }
    }
}

/// A part of a scenario's [`Scenario::breakdown`]; in JSON its
/// [`code`](Part::code).
///
/// # Example
///
/// ```
/// use gyrodrift::{noise::NoiseKind, scenario::Part};
/// let p = Part::Alone(NoiseKind::WhiteNoise);
/// assert_eq!(serde_json::to_string(&p).unwrap(), r#""wn""#);
/// assert_eq!(serde_json::from_str::<Part>(r#""ms""#).unwrap(), Part::MeasurementStage);
/// let e = serde_json::from_str::<Part>(r#""xx""#).unwrap_err();
/// assert!(e.to_string().contains("expected rb, sf, wn, bi, ms or combined"), "{e}");
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(into = "String", try_from = "String")]
pub enum Part {
    /// One error type alone, on an ideal measurement.
    Alone(NoiseKind),
    /// The model's misalignment, full scale and resolution alone, with no
    /// error type ([`NoiseModel::measurement_stage`]): one run.
    MeasurementStage,
    /// Everything in the model.
    Combined,
}

impl Part {
    /// Short code used by the CLI's JSON and the page: the type's (`rb`,
    /// `sf`, `wn`, `bi`), `ms` or `combined`.
    pub fn code(self) -> &'static str {
        match self {
            Part::Alone(k) => k.code(),
            Part::MeasurementStage => "ms",
            Part::Combined => "combined",
        }
    }

    /// In words: the paper's name of the type, `measurement stage`, or
    /// `all combined`.
    pub fn name(self) -> &'static str {
        match self {
            Part::Alone(k) => k.name(),
            Part::MeasurementStage => "measurement stage",
            Part::Combined => "all combined",
        }
    }

    /// The parts of `model` and each one's noise, in the order of
    /// [`Scenario::breakdown`] (which says what they are).
    pub fn split(model: NoiseModel) -> Vec<(Part, NoiseModel)> {
        let mut out: Vec<(Part, NoiseModel)> = model
            .components()
            .into_iter()
            .map(|(k, noise)| (Part::Alone(k), noise))
            .collect();
        if model.has_measurement_stage() && !out.is_empty() {
            out.push((Part::MeasurementStage, model.measurement_stage()));
        }
        if out.len() != 1 {
            out.push((Part::Combined, model));
        }
        out
    }

    /// The part of code `code` ([`Part::code`]), if any.
    pub fn from_code(code: &str) -> Option<Part> {
        match code {
            "ms" => Some(Part::MeasurementStage),
            "combined" => Some(Part::Combined),
            c => NoiseKind::ALL
                .into_iter()
                .find(|k| k.code() == c)
                .map(Part::Alone),
        }
    }

    /// The error type of a part alone.
    pub fn kind(self) -> Option<NoiseKind> {
        match self {
            Part::Alone(k) => Some(k),
            _ => None,
        }
    }
}

impl From<Part> for String {
    fn from(p: Part) -> String {
        p.code().into()
    }
}

impl TryFrom<String> for Part {
    type Error = String;

    fn try_from(code: String) -> std::result::Result<Part, String> {
        Part::from_code(&code).ok_or_else(|| {
            let codes: Vec<&str> = NoiseKind::ALL.iter().map(|k| k.code()).collect();
            format!(
                "unknown part `{code}`: expected {}, {} or {}",
                codes.join(", "),
                Part::MeasurementStage.code(),
                Part::Combined.code()
            )
        })
    }
}

fn check_work(runs: u64, samples: usize) -> Result<()> {
    let steps = runs as u128 * samples as u128;
    if steps > MAX_RUN_STEPS as u128 {
        return Err(Error::param(
            "runs",
            runs,
            format!(
                "{runs} runs × {samples} samples = {steps:e} run-steps exceed the limit of \
                 {MAX_RUN_STEPS:e}: fewer runs, a shorter duration or a lower sampling rate"
            ),
        ));
    }
    Ok(())
}

/// The noise part of a scenario, in one of three forms (picked by the keys
/// of the JSON object, so each form keeps its own precise error messages):
///
/// - a [`NoiseModel`] in simulation units: `{"white_noise": 0.05, …}`;
/// - a datasheet spec, tagged: `{"spec": {"noise_density": "0.005 dps/rtHz", …}}`
///   ([`GyroSpec`]);
/// - a device preset, optionally with figures overridden and a calibration
///   ([`Calibration`]; absent: a 5 s bias capture):
///   `{"device": "mpu-6050", "spec": {"bias_capture": {"samples": 500}}}`,
///   `{"device": "mpu-6050", "calibration": "uncalibrated"}`.
///
/// Specs and presets are converted at the signal's sampling rate by
/// [`NoiseInput::resolve`]. (A tagged form rather than an untagged enum:
/// serde's untagged enums report only "did not match any variant".) An
/// error inside a spec keeps its path (`noise.spec.noise_density`), in
/// the JSON and in validation, so a front end marks that field.
///
/// ```
/// use gyrodrift::Scenario;
/// let sc = Scenario::from_json(r#"{"signal": {"constant": {"omega": [0, 0, 1]}}, "fs": 100,
///     "noise": {"spec": {"noise_density": "0.005 deg/s/rtHz"}}}"#).unwrap();
/// let m = sc.noise_model(100.0).unwrap();
/// assert!((m.white_noise.unwrap().0[0] - 0.005f64.to_radians() * 10.0).abs() < 1e-15);
/// let e = Scenario::from_json(r#"{"signal": {"constant": {"omega": [0, 0, 1]}},
///     "noise": {"noise_density": "0.005 deg/s/rtHz"}}"#).unwrap_err();
/// assert!(e.to_string().contains(r#"{"spec": {…}}"#), "{e}");
/// ```
#[derive(Debug, Clone, PartialEq)]
pub enum NoiseInput {
    /// Simulation units (rad/s, per sample, fractions).
    Model(NoiseModel),
    /// Datasheet figures with units.
    Spec(GyroSpec),
    /// A device preset ([`crate::noise::presets`]) with optional overrides.
    Device {
        /// Preset id or name, e.g. `mpu-6050`.
        device: String,
        /// Figures replacing the preset's.
        spec: Option<GyroSpec>,
        /// The bias before the movement: the default capture, or none.
        calibration: Calibration,
    },
}

impl Default for NoiseInput {
    fn default() -> Self {
        NoiseInput::Model(NoiseModel::default())
    }
}

impl From<NoiseModel> for NoiseInput {
    fn from(m: NoiseModel) -> Self {
        NoiseInput::Model(m)
    }
}

impl From<GyroSpec> for NoiseInput {
    fn from(s: GyroSpec) -> Self {
        NoiseInput::Spec(s)
    }
}

impl Serialize for NoiseInput {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        match self {
            NoiseInput::Model(m) => m.serialize(s),
            NoiseInput::Spec(spec) => {
                let mut map = s.serialize_map(Some(1))?;
                map.serialize_entry("spec", spec)?;
                map.end()
            }
            NoiseInput::Device {
                device,
                spec,
                calibration,
            } => {
                let mut map = s.serialize_map(None)?;
                map.serialize_entry("device", device)?;
                if let Some(spec) = spec {
                    map.serialize_entry("spec", spec)?;
                }
                if *calibration != Calibration::default() {
                    map.serialize_entry("calibration", calibration)?;
                }
                map.end()
            }
        }
    }
}

impl<'de> Deserialize<'de> for NoiseInput {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        d.deserialize_map(NoiseInputVisitor)
    }
}

/// Reads `noise` key by key: `device`, `spec` and `calibration` are read
/// in place (so an error inside them keeps its path), the other keys are
/// the model's, read once the form is known.
struct NoiseInputVisitor;

impl<'de> serde::de::Visitor<'de> for NoiseInputVisitor {
    type Value = NoiseInput;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("an object: a noise model, {\"spec\": …} or {\"device\": …}")
    }

    fn visit_map<A: serde::de::MapAccess<'de>>(
        self,
        mut map: A,
    ) -> std::result::Result<NoiseInput, A::Error> {
        use serde::de::Error as _;
        let (mut device, mut spec, mut calibration) = (None, None, None);
        let mut model = serde_json::Map::new();
        while let Some(key) = map.next_key::<String>()? {
            let twice = || A::Error::custom(format!("noise: `{key}` is given twice"));
            match key.as_str() {
                "device" if device.is_some() => return Err(twice()),
                "spec" if spec.is_some() => return Err(twice()),
                "calibration" if calibration.is_some() => return Err(twice()),
                "device" => device = Some(map.next_value::<String>()?),
                "spec" => {
                    let inner = map.next_value::<GyroSpec>();
                    spec = Some(inner.map_err(|e| {
                        A::Error::custom(format!(
                            "noise.spec: {}",
                            without_position(&e.to_string())
                        ))
                    })?)
                }
                "calibration" => calibration = Some(map.next_value::<Calibration>()?),
                _ => {
                    let v = map.next_value::<serde_json::Value>()?;
                    if model.insert(key.clone(), v).is_some() {
                        return Err(twice());
                    }
                }
            }
        }
        let other = model.keys().next().cloned();
        match (device, spec, calibration, other) {
            (Some(_), _, _, Some(k)) => Err(A::Error::custom(format!(
                "noise: unknown field `{k}` beside `device` (expected `spec` for overrides or `calibration`)"
            ))),
            (None, Some(_), _, Some(k)) => Err(A::Error::custom(format!(
                "noise: unknown field `{k}` beside `spec` (a spec goes inside {{\"spec\": {{…}}}})"
            ))),
            (None, _, Some(_), _) => Err(A::Error::custom(
                "noise: `calibration` belongs to a device preset ({\"device\": …}); own figures give spec.bias_capture",
            )),
            (Some(device), spec, calibration, None) => Ok(NoiseInput::Device {
                device,
                spec,
                calibration: calibration.unwrap_or_default(),
            }),
            (None, Some(spec), None, None) => Ok(NoiseInput::Spec(spec)),
            (None, None, None, _) => model_form(model).map_err(A::Error::custom),
        }
    }
}

/// `message` without serde_json's " at line L column C" suffix (the
/// document's error gets its own position).
fn without_position(message: &str) -> &str {
    match message.rfind(" at line ") {
        Some(i)
            if message[i + 9..]
                .split(" column ")
                .all(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit())) =>
        {
            &message[..i]
        }
        _ => message,
    }
}

/// The model form of `noise` from its keys; an error names the key path
/// inside `noise` and points datasheet figures to `{"spec": …}`.
fn model_form(
    model: serde_json::Map<String, serde_json::Value>,
) -> std::result::Result<NoiseInput, String> {
    let looks_like_spec = model.keys().any(|k| {
        crate::noise::spec::Field::named(k).is_some()
            || ["bias_capture", "density_reading"].contains(&k.as_str())
    });
    serde_path_to_error::deserialize(serde_json::Value::Object(model))
        .map(NoiseInput::Model)
        .map_err(|e| {
            let path = e.path().to_string();
            let at = if path == "." {
                String::new()
            } else {
                format!(".{path}")
            };
            let hint = if looks_like_spec {
                "; datasheet figures go inside {\"spec\": {…}}"
            } else {
                ""
            };
            format!("noise{at}: {}{hint}", e.inner())
        })
}

impl NoiseInput {
    /// The spec this input stands for (a preset merged with its overrides), if any.
    pub fn spec(&self) -> Result<Option<GyroSpec>> {
        match self {
            NoiseInput::Model(_) => Ok(None),
            NoiseInput::Spec(s) => Ok(Some(s.clone())),
            NoiseInput::Device {
                device,
                spec,
                calibration,
            } => crate::noise::presets::with_overrides(device, spec.as_ref(), *calibration)
                .map(Some)
                .map_err(|e| e.under("noise")),
        }
    }

    /// The model in simulation units at sampling rate `fs` (Hz); errors
    /// name the field under `noise` (`noise.spec.noise_density`).
    pub fn resolve(&self, fs: f64) -> Result<NoiseModel> {
        match self {
            NoiseInput::Model(m) => Ok(m.clone()),
            _ => self.spec_error(
                self.spec()?
                    .expect("spec or device")
                    .convert(fs)
                    .map(|c| c.model),
            ),
        }
    }

    /// Checks what can be checked without knowing the sampling rate;
    /// errors name the field under `noise` (`noise.white_noise[0]`,
    /// `noise.spec.noise_density`).
    pub fn validate(&self) -> Result<()> {
        match self {
            NoiseInput::Model(m) => m.validate().map_err(|e| e.under("noise")),
            _ => self.spec_error(self.spec()?.expect("spec or device").validate()),
        }
    }

    /// A spec's error with its field put under `noise.spec` (the spec's
    /// own figure) or `noise` (`calibration`); the sampling rate's is the
    /// scenario's `fs`.
    fn spec_error<T>(&self, r: Result<T>) -> Result<T> {
        r.map_err(|e| match e.field.as_deref() {
            Some("fs") => e,
            Some("calibration") | None => e.under("noise"),
            Some(_) => e.under("spec").under("noise"),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_noise_form_round_trips_through_json() {
        for text in [
            r#"{"white_noise":[0.05,0.05,0.05]}"#,
            r#"{"spec":{"noise_density":"0.005 deg/s/rtHz","bias_instability":"8 deg/h"}}"#,
            r#"{"device":"mpu-6050"}"#,
            r#"{"device":"adis16470","spec":{"correlation_time":"50 s"}}"#,
            r#"{"device":"mpu-6050","calibration":"uncalibrated"}"#,
        ] {
            let n: NoiseInput = serde_json::from_str(text).unwrap();
            assert_eq!(serde_json::to_string(&n).unwrap(), text);
            n.validate().unwrap();
        }
    }

    #[test]
    fn a_device_with_overrides_resolves_at_the_signal_rate() {
        let n: NoiseInput = serde_json::from_str(
            r#"{"device": "ADIS16470", "spec": {"correlation_time": "50 s"}}"#,
        )
        .unwrap();
        let m = n.resolve(200.0).unwrap();
        match m.bias_instability {
            Some(crate::noise::BiasInstability::GaussMarkov { tau, .. }) => assert_eq!(tau, 50.0),
            other => panic!("{other:?}"),
        }
        // σ = N·√fs with N = ARW 0.34 °/√h.
        let sigma = m.white_noise.unwrap().0[0];
        assert!((sigma - (0.34f64 / 60.0).to_radians() * 200f64.sqrt()).abs() < 1e-15);
    }

    /// A bad figure inside `noise.spec` is reported at its own path, from
    /// the JSON (a unit that does not parse) and from validation (a unit of
    /// the wrong kind), not at `noise`.
    #[test]
    fn errors_inside_a_spec_keep_their_path() {
        let doc = |noise: &str| {
            format!(r#"{{"signal": {{"constant": {{"omega": [0, 0, 1]}}}}, "noise": {noise}}}"#)
        };
        for (noise, field) in [
            (
                r#"{"spec": {"noise_density": "5 furlongs"}}"#,
                "noise.spec.noise_density",
            ),
            (
                r#"{"spec": {"noise_density": "5 deg/h"}}"#,
                "noise.spec.noise_density",
            ),
            (
                r#"{"device": "mpu-6050", "spec": {"full_scale": "2000 deg"}}"#,
                "noise.spec.full_scale",
            ),
            (
                r#"{"device": "mpu-6050", "spec": {"residual_bias": ["1 dps", "x", "0 dps"]}}"#,
                "noise.spec.residual_bias[1]",
            ),
            (r#"{"device": "mpu-9999"}"#, "noise.device"),
            (
                r#"{"device": "mpu-6050", "calibration": "sometimes"}"#,
                "noise.calibration",
            ),
            (
                r#"{"device": "mpu-6050", "calibration": "uncalibrated", "spec": {"bias_capture": {"samples": 9}}}"#,
                "noise.calibration",
            ),
            (r#"{"white_noise": -1}"#, "noise.white_noise[0]"),
        ] {
            let e = Scenario::from_json(&doc(noise)).unwrap_err();
            assert_eq!(e.field.as_deref(), Some(field), "{noise}: {e}");
            assert!(!e.message.contains("line 1 column"), "{}", e.message);
        }
    }

    /// `{"device": …}` is the preset after the default 5 s bias capture:
    /// the residual bias is drawn per run with σ = N/√5 s; "uncalibrated"
    /// keeps the zero-rate offset as a fixed bias.
    #[test]
    fn a_device_is_calibrated_by_default() {
        let n: NoiseInput = serde_json::from_str(r#"{"device": "mpu-6050"}"#).unwrap();
        let nd = 0.005f64.to_radians(); // rad/s/√Hz, two-sided
        match n.resolve(100.0).unwrap().residual_bias {
            Some(crate::noise::ResidualBias::Drawn { per_run_sigma }) => {
                assert!((per_run_sigma.0[0] - nd / 5f64.sqrt()).abs() < 1e-15)
            }
            other => panic!("{other:?}"),
        }
        let raw: NoiseInput =
            serde_json::from_str(r#"{"device": "mpu-6050", "calibration": "uncalibrated"}"#)
                .unwrap();
        match raw.resolve(100.0).unwrap().residual_bias {
            Some(crate::noise::ResidualBias::Fixed(b)) => {
                assert!((b.x - 20f64.to_radians()).abs() < 1e-15)
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn errors_point_at_the_form() {
        let e = serde_json::from_str::<NoiseInput>(r#"{"device": "mpu-6050", "white_noise": 1}"#)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("white_noise") && e.contains("beside `device`"),
            "{e}"
        );
        let e = serde_json::from_str::<NoiseInput>(r#"{"spec": {"noise_density": "5 deg/s"}}"#)
            .unwrap();
        assert!(e
            .validate()
            .unwrap_err()
            .to_string()
            .contains("noise_density"));
        let e = serde_json::from_str::<NoiseInput>(r#"{"spec": {"noise_density": 0.005}}"#)
            .unwrap_err()
            .to_string();
        assert!(e.contains("noise.spec") && e.contains("has no unit"), "{e}");
        let e = serde_json::from_str::<NoiseInput>(r#"{"device": "mpu-9999"}"#)
            .unwrap()
            .validate()
            .unwrap_err()
            .to_string();
        assert!(e.contains("unknown device"), "{e}");
    }
}
