//! Device presets: the datasheet figures of common gyroscopes (from
//! /work/shared/PRESETS.md) as [`GyroSpec`]s, each with its source and
//! revision. A figure the datasheet lacks stays empty and is listed by
//! [`Preset::missing`], so the user can fill it in; choices made where a
//! datasheet gives a range (full scale, a density quoted differently by two
//! sources) are written in [`Preset::notes`].
//!
//! The presets are data: `presets.json` beside this file, one object per
//! device with the fields of [`Preset`] (`spec` holds the figures with their
//! units, as [`GyroSpec`] reads them: `"0.005 deg/s/rtHz"`). It is compiled
//! into the crate and parsed once, on first use; [`all`], [`find`] and
//! [`get`] hand out copies of the parsed presets.
//!
//! Resolution: where the datasheet gives only "16 bit" and a full-scale
//! range, the preset takes the ±2000 °/s range (human motion reaches
//! ±1000 °/s at the shank) and its LSB, 2·2000/2¹⁶ °/s = 1/16.384 °/s.
//!
//! Calibration: a preset is simulated after a bias capture at rest of
//! [`DEFAULT_CAPTURE_SECONDS`] (5 s) unless the scenario says otherwise
//! ([`Calibration`]): the residual bias is then drawn per run with σ/√N_cap
//! (the datasheet's zero-rate offset is what the capture removes). This one
//! rule serves the page, `gyrodrift spec --device`, `gyrodrift simulate
//! --device` and every scenario with `{"device": …}`; `"calibration":
//! "uncalibrated"` keeps the zero-rate offset as is.
//!
//! ```
//! use gyrodrift::noise::presets::{self, Calibration};
//! let s = presets::with_overrides("mpu-6050", None, Calibration::default()).unwrap();
//! assert_eq!(s.bias_capture, Some(presets::default_capture()));
//! let raw = presets::with_overrides("mpu-6050", None, Calibration::Uncalibrated).unwrap();
//! assert_eq!(raw.bias_capture, None); // the zero-rate offset, 20 °/s, as is
//! ```
//!
//! ```
//! use gyrodrift::noise::presets;
//! let p = presets::find("MPU-6050").unwrap();
//! assert_eq!(p.revision, "rev 3.4, §6.1");
//! let c = p.spec.convert(100.0).unwrap();
//! assert!((c.arw_deg_rt_h().unwrap() - 0.30).abs() < 1e-12);
//! assert!(p.missing().contains(&"bias_instability".to_string()));
//! assert_eq!(presets::all().len(), 21);
//! ```

use super::spec::{BiasCapture, GyroSpec};
use super::units::Quantity;
use serde::{Deserialize, Serialize};
use std::sync::OnceLock;

/// One device's datasheet figures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Preset {
    /// Short name used on the command line, e.g. `mpu-6050`.
    pub id: String,
    /// Maker and device.
    pub name: String,
    /// Document the figures come from.
    pub source: String,
    /// Its revision (and table), or why none is known.
    pub revision: String,
    /// The figures.
    pub spec: GyroSpec,
    /// Choices made and figures not modelled.
    pub notes: Vec<String>,
}

impl Preset {
    /// Datasheet figures this preset leaves empty.
    pub fn missing(&self) -> Vec<String> {
        self.spec.missing()
    }
}

/// The presets of `presets.json`, parsed on first use.
static PRESETS: OnceLock<Vec<Preset>> = OnceLock::new();

/// The presets, parsed once (the file is part of the crate, so a parse
/// error is a bug caught by the tests, not an input error).
fn presets() -> &'static [Preset] {
    PRESETS.get_or_init(|| {
        serde_json::from_str(include_str!("presets.json")).expect("presets.json parses")
    })
}

/// Every preset, in PRESETS.md's order, then the gnss-ins-sim grades.
pub fn all() -> Vec<Preset> {
    presets().to_vec()
}

fn key(s: &str) -> String {
    s.chars()
        .filter(|c| c.is_ascii_alphanumeric())
        .collect::<String>()
        .to_ascii_lowercase()
}

/// The preset whose id or name matches `name` (case, spaces and dashes ignored).
pub fn find(name: &str) -> Option<Preset> {
    let k = key(name);
    presets()
        .iter()
        .find(|p| key(&p.id) == k || key(&p.name) == k)
        .cloned()
}

/// The preset `name`, or an error listing the known ids.
pub fn get(name: &str) -> crate::Result<Preset> {
    find(name).ok_or_else(|| {
        crate::Error::param(
            "device",
            name,
            format!(
                "unknown device; known: {}",
                presets()
                    .iter()
                    .map(|p| p.id.clone())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        )
    })
}

/// The preset a front end opens on: the paper's sensor (APDM Opal v2),
/// whose place on the lower back matches the built-in lower-back gait.
pub const DEFAULT_DEVICE: &str = "opal-v2";

/// Length of the bias capture a preset is simulated with by default, s.
pub const DEFAULT_CAPTURE_SECONDS: f64 = 5.0;

/// The default calibration of a preset: a bias capture of
/// [`DEFAULT_CAPTURE_SECONDS`] at rest before the movement.
pub fn default_capture() -> BiasCapture {
    BiasCapture {
        samples: None,
        duration: Some(Quantity::new(DEFAULT_CAPTURE_SECONDS, "s")),
    }
}

/// How a preset's bias is treated before the movement starts.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Calibration {
    /// A bias capture at rest ([`default_capture`], unless the spec gives
    /// its own capture or a fixed residual bias): the residual bias is
    /// drawn per run, σ/√N_cap.
    #[default]
    BiasCapture,
    /// No calibration: the datasheet's zero-rate offset as is, on every axis.
    Uncalibrated,
}

impl Calibration {
    /// What the calibration does, in words (for front ends).
    pub fn describe(self) -> String {
        match self {
            Calibration::BiasCapture => format!(
                "a {DEFAULT_CAPTURE_SECONDS} s bias capture at rest before the movement (the default; \"calibration\": \"uncalibrated\" keeps the zero-rate offset as is)"
            ),
            Calibration::Uncalibrated => {
                "uncalibrated: the datasheet's zero-rate offset as is".to_string()
            }
        }
    }
}

/// The preset `name` with the figures given in `overrides` replacing its
/// own, calibrated as `calibration` says: with [`Calibration::BiasCapture`]
/// the default capture is added unless the figures give a capture or a
/// fixed residual bias; [`Calibration::Uncalibrated`] refuses both.
pub fn with_overrides(
    name: &str,
    overrides: Option<&GyroSpec>,
    calibration: Calibration,
) -> crate::Result<GyroSpec> {
    let base = get(name)?.spec;
    let mut spec = match overrides {
        None => base,
        Some(o) => {
            let mut v = serde_json::to_value(&base).expect("a spec serialises");
            let over = serde_json::to_value(o).expect("a spec serialises");
            for (k, x) in over.as_object().expect("a spec is an object") {
                v[k] = x.clone();
            }
            serde_json::from_value(v)
                .map_err(|e| crate::Error::input(format!("spec overrides: {e}")))?
        }
    };
    let calibrated = spec.bias_capture.is_some() || spec.residual_bias.is_some();
    match calibration {
        Calibration::BiasCapture if !calibrated => spec.bias_capture = Some(default_capture()),
        Calibration::Uncalibrated if calibrated => {
            return Err(crate::Error::param(
                "calibration",
                "uncalibrated",
                "contradicts the spec's bias_capture or residual_bias: give one of them",
            ))
        }
        _ => {}
    }
    Ok(spec)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The data file holds exactly the figures of the reference list in
    /// tests/fixtures (ids, texts, every figure's value and unit): a preset
    /// changes only by editing both.
    #[test]
    fn presets_equal_the_reference_list() {
        let reference: Vec<Preset> =
            serde_json::from_str(include_str!("../../tests/fixtures/presets_reference.json"))
                .unwrap();
        let ids = |l: &[Preset]| l.iter().map(|p| p.id.clone()).collect::<Vec<_>>();
        assert_eq!(ids(presets()), ids(&reference));
        for (got, want) in presets().iter().zip(&reference) {
            assert_eq!(got, want, "{}", want.id);
        }
    }

    #[test]
    fn every_preset_converts_and_names_its_source() {
        for p in all() {
            assert!(!p.source.is_empty() && !p.revision.is_empty(), "{}", p.id);
            let c = p
                .spec
                .convert(100.0)
                .unwrap_or_else(|e| panic!("{}: {e}", p.id));
            assert!(
                c.model.white_noise.is_some(),
                "{}: every device has a noise figure",
                p.id
            );
            assert_eq!(c.missing, p.missing());
        }
    }

    #[test]
    fn adis16470_figures_agree_under_the_one_sided_reading() {
        let c = get("ADIS16470").unwrap().spec.convert(100.0).unwrap();
        // ND 0.008 one-sided → 0.3394 °/s/√h vs the stated ARW 0.34: within 5 %, no note.
        assert!(!c.notes.iter().any(|n| n.contains("off")), "{:?}", c.notes);
        assert!((c.arw_deg_rt_h().unwrap() - 0.34).abs() < 1e-12);
    }

    /// The default calibration is a 5 s capture whatever the preset; the
    /// figures' own capture or fixed bias wins; "uncalibrated" keeps the
    /// zero-rate offset and refuses a capture.
    #[test]
    fn presets_are_calibrated_by_a_default_capture_unless_told_otherwise() {
        for p in all() {
            let s = with_overrides(&p.id, None, Calibration::default()).unwrap();
            assert_eq!(s.bias_capture, Some(default_capture()), "{}", p.id);
            let c = s.convert(100.0).unwrap();
            // σ_rb = N/√S with S = 5 s.
            let n = c.line("angle random walk N (SI)").unwrap().value;
            let rb = c
                .line("residual bias σ per axis, drawn per run")
                .unwrap()
                .value;
            assert!((rb - n / 5f64.sqrt()).abs() <= 1e-15 * n, "{}", p.id);
            assert_eq!(
                with_overrides(&p.id, None, Calibration::Uncalibrated).unwrap(),
                p.spec
            );
        }
        let own: GyroSpec = serde_json::from_str(r#"{"bias_capture": {"samples": 500}}"#).unwrap();
        let s = with_overrides("mpu-6050", Some(&own), Calibration::default()).unwrap();
        assert_eq!(s.bias_capture.unwrap().samples, Some(500));
        let e = with_overrides("mpu-6050", Some(&own), Calibration::Uncalibrated).unwrap_err();
        assert_eq!(e.field.as_deref(), Some("calibration"));
    }

    #[test]
    fn gnss_ins_sim_grades_are_present() {
        for (id, arw) in [
            ("gnss-ins-sim-low", 0.75),
            ("gnss-ins-sim-mid", 0.25),
            ("gnss-ins-sim-high", 0.002),
        ] {
            let c = get(id).unwrap().spec.convert(100.0).unwrap();
            assert!((c.arw_deg_rt_h().unwrap() - arw).abs() < 1e-12, "{id}");
        }
        assert!(get("nope").unwrap_err().to_string().contains("mpu-6050"));
    }
}
