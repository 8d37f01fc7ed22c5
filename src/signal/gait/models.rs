//! Built-in gait signals: typical strides shipped only as harmonic
//! coefficients (`models.json` beside this file), derived by
//! [`super::typical_stride_pooled`] from two public data sets. Only these
//! derived figures are shipped, each with its attribution; no recording is.
//!
//! From the six trials of the IPOL gait data set — Voisard et al., "A
//! Reference Data Set for the Study of Healthy Subject Gait with Inertial
//! Measurement Units", IPOL 2023, <https://www.ipol.im/pub/art/2023/497/>;
//! data under the AGPL-3.0 ([`ipol`]; each pools the straight-walking strides
//! of all six trials, trial boundaries without the U-turn):
//!
//! - `lower-back`: sensor at the fifth lumbar vertebra (the paper's pelvis site);
//! - `foot`: sensor on the right foot.
//!
//! From one treadmill walk of the Moving Reality study (participant pp12,
//! after stroke, symmetric gait) — Ensink et al., Sensors 2024, 24, 710;
//! data under the MIT licence ([`movingreality`]; MT Manager exports at
//! 100 Hz, the treadmill's start-up before [`movingreality::START`] left out):
//!
//! - `shank`: sensor on the right shank (the paper's shank site);
//! - `lumbar`: sensor at the lower back, worn in the same walk.
//!
//! `shank` and `lumbar` are two sensors of one walk, as the paper's pelvis
//! and shank were.
//!
//! Each model ships its vertical ([`vertical()`]): the world's up in the
//! sensor frame at the typical stride's phase 0, from the source
//! recordings' accelerometer columns, low-pass filtered and averaged over
//! the steady strides at phase 0 ([`super::phase_zero_vertical`]); it is
//! what `simulate --signal gait:NAME --vertical-from-acc` splits about,
//! and `meta().gait_models[].vertical` on the page. Regenerate with `gyrodrift gait-model --out
//! src/signal/gait/models.json` ([`derive()`]).
//!
//! ```
//! use gyrodrift::signal::gait::models;
//! let m = models::builtin("lower-back").unwrap();
//! let s = m.synthesize(60.0, 128.0).unwrap();
//! assert_eq!(s.len(), 7680);
//! assert!(models::builtin("knee").is_err());
//! ```

use super::{HarmonicModel, StrideReport};
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The shipped coefficients.
pub const MODELS_JSON: &str = include_str!("models.json");

/// The file of built-in models.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    /// Where the figures come from.
    pub attribution: String,
    /// How to regenerate them.
    pub regenerate: String,
    /// Models by name.
    pub models: BTreeMap<String, BuiltIn>,
}

/// One built-in model and the report of the pipeline that made it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BuiltIn {
    /// What it is.
    pub description: String,
    /// Where its figures come from (the recordings' authors and licence).
    pub attribution: String,
    /// The harmonics.
    pub model: HarmonicModel,
    /// Strides, stride time, mean |ω|, direction centroid.
    pub report: StrideReport,
    /// The world's vertical (up) in the sensor frame at the typical stride's phase 0, unit
    /// vector (see the module doc for how it is estimated).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertical: Option<[f64; 3]>,
}

impl BuiltIn {
    /// A typical stride with its description and attribution.
    pub fn of(description: String, attribution: &str, ts: super::TypicalStride) -> BuiltIn {
        BuiltIn {
            description,
            attribution: attribution.into(),
            model: ts.model,
            report: ts.report,
            vertical: None,
        }
    }
}

/// The shipped models, parsed once.
pub fn shipped() -> &'static ModelFile {
    static SHIPPED: std::sync::OnceLock<ModelFile> = std::sync::OnceLock::new();
    SHIPPED
        .get_or_init(|| serde_json::from_str(MODELS_JSON).expect("models.json is valid (tested)"))
}

/// Names of the built-in models.
pub fn names() -> Vec<String> {
    shipped().models.keys().cloned().collect()
}

/// A built-in model by name (`lower-back`, `foot`, `shank`, `lumbar`).
pub fn builtin(name: &str) -> Result<HarmonicModel> {
    let f = shipped();
    f.models.get(name).map(|b| b.model.clone()).ok_or_else(|| {
        Error::param(
            "gait",
            name,
            format!(
                "unknown gait model; expected one of {}",
                f.models.keys().cloned().collect::<Vec<_>>().join(", ")
            ),
        )
    })
}

/// The vertical (up) of a built-in model in the sensor frame at its typical
/// stride's phase 0, unit vector; `field` `vertical` when the model has none.
///
/// ```
/// let v = gyrodrift::signal::gait::models::vertical("shank").unwrap();
/// assert!(((v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt() - 1.0).abs() < 1e-12);
/// ```
pub fn vertical(name: &str) -> Result<[f64; 3]> {
    builtin(name)?;
    shipped().models[name].vertical.ok_or_else(|| {
        Error::param(
            "vertical",
            name,
            "this built-in model ships no vertical; give the vertical",
        )
    })
}

/// Reading the IPOL data set (native only: it reads files).
#[cfg(not(target_arch = "wasm32"))]
pub mod ipol {
    use super::*;
    use crate::signal::gait::{phase_zero_vertical, typical_stride_pooled, StrideOptions};
    use crate::signal::import::{import_file, ImportOptions};
    use crate::signal::Signal;
    use nalgebra::Vector3;
    use std::path::Path;

    /// One trial's metadata (`N-1.json`), sample indices.
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    pub struct Trial {
        /// Start and end of the trial.
        #[serde(rename = "TrialBoundaries")]
        pub trial: [usize; 2],
        /// Start and end of the U-turn.
        #[serde(rename = "UTurnBoundaries")]
        pub uturn: [usize; 2],
        /// Left-foot stride events, [start, end].
        #[serde(rename = "LeftFootEvents")]
        pub left: Vec<[usize; 2]>,
        /// Right-foot stride events, [start, end].
        #[serde(rename = "RightFootEvents")]
        pub right: Vec<[usize; 2]>,
    }

    impl Trial {
        /// The straight-walking parts: trial start to U-turn start, U-turn end to trial end.
        pub fn walking(&self) -> Vec<[usize; 2]> {
            vec![
                [self.trial[0], self.uturn[0]],
                [self.uturn[1], self.trial[1]],
            ]
        }
    }

    /// Trial names (`1-1`, …) with a JSON file in `dir`, sorted.
    pub fn trials(dir: &Path) -> Result<Vec<String>> {
        let rd = std::fs::read_dir(dir)
            .map_err(|e| Error::input(format!("cannot read {}: {e}", dir.display())))?;
        let mut v: Vec<String> = rd
            .filter_map(|e| e.ok())
            .filter_map(|e| {
                e.file_name()
                    .to_str()
                    .and_then(|n| n.strip_suffix(".json"))
                    .map(String::from)
            })
            .collect();
        v.sort();
        Ok(v)
    }

    /// A trial's metadata.
    pub fn read_trial(dir: &Path, name: &str) -> Result<Trial> {
        let p = dir.join(format!("{name}.json"));
        let t = std::fs::read_to_string(&p)
            .map_err(|e| Error::input(format!("cannot read {}: {e}", p.display())))?;
        // the files are written by Python's json, which spells a missing weight `NaN`
        serde_json::from_str(&t.replace("NaN", "null"))
            .map_err(|e| Error::input(format!("{}: {e}", p.display())))
    }

    /// A trial's recording at `site` (`lb` lower back, `rf` right foot).
    pub fn read_signal(dir: &Path, name: &str, site: &str) -> Result<Signal> {
        Ok(import_file(
            &dir.join(format!("{name}_{site}.txt")),
            &ImportOptions::default(),
        )?
        .signal)
    }

    /// The data set's attribution, as shipped beside each model.
    pub const ATTRIBUTION: &str = "Derived from the IPOL gait data set: C. Voisard et al., \
        \"A Reference Data Set for the Study of Healthy Subject Gait with Inertial Measurement Units\", \
        Image Processing On Line (2023), https://www.ipol.im/pub/art/2023/497/ (data under the AGPL-3.0). \
        Xsens MTw Awinda, 100 Hz. Only harmonic coefficients are shipped.";

    /// Derives `foot` and `lower-back` from the data set in `dir`.
    pub fn derive(dir: &Path) -> Result<BTreeMap<String, BuiltIn>> {
        let names = trials(dir)?;
        if names.is_empty() {
            return Err(Error::input(format!(
                "{}: no trial JSON files",
                dir.display()
            )));
        }
        let mut models = BTreeMap::new();
        for (key, site, what) in [
            ("foot", "rf", "right foot"),
            (
                "lower-back",
                "lb",
                "lower back (L5, the paper's pelvis site)",
            ),
        ] {
            let mut sigs = Vec::new();
            let mut accs = Vec::new();
            for n in &names {
                let path = dir.join(format!("{n}_{site}.txt"));
                let (s, acc) = read_with_acc(&path, &ImportOptions::default())?;
                sigs.push((s, read_trial(dir, n)?.walking()));
                accs.push(acc);
            }
            let recs: Vec<(&Signal, Option<Vec<[usize; 2]>>)> =
                sigs.iter().map(|(s, w)| (s, Some(w.clone()))).collect();
            let ts = typical_stride_pooled(&recs, &StrideOptions::default())?;
            let acc: Vec<&[Vector3<f64>]> = accs.iter().map(|a| a.as_slice()).collect();
            let vertical = phase_zero_vertical(&acc, sigs[0].0.fs(), &ts.phase_zero);
            let description = format!(
                "typical stride of healthy over-ground walking, {what}, straight-walking strides of IPOL trials {} pooled; first {} harmonics",
                names.join(", "),
                ts.report.harmonics
            );
            let mut b = BuiltIn::of(description, ATTRIBUTION, ts);
            b.vertical = vertical;
            models.insert(key.to_string(), b);
        }
        Ok(models)
    }
}

/// A recording's signal and its accelerometer, one reading per sample
/// (native only); an error when its rows are not its samples (resampled).
#[cfg(not(target_arch = "wasm32"))]
pub fn read_with_acc(
    path: &std::path::Path,
    opts: &crate::signal::import::ImportOptions,
) -> Result<(crate::signal::Signal, Vec<nalgebra::Vector3<f64>>)> {
    use crate::signal::import::{accelerometer_rows, import_bytes};
    let bytes = std::fs::read(path)
        .map_err(|e| Error::input(format!("cannot read {}: {e}", path.display())))?;
    let im = import_bytes(&bytes, opts)?;
    let acc = accelerometer_rows(&bytes, opts)?;
    if acc.len() != im.signal.len() || im.report.timing.as_ref().is_some_and(|t| t.resampled) {
        return Err(Error::input(format!(
            "{}: {} accelerometer rows for {} samples; expected one row per sample",
            path.display(),
            acc.len(),
            im.signal.len()
        )));
    }
    Ok((im.signal, acc))
}

/// Reading the Moving Reality MT Manager exports (native only: it reads files).
#[cfg(not(target_arch = "wasm32"))]
pub mod movingreality {
    use super::*;
    use crate::signal::gait::{phase_zero_vertical, typical_stride, StrideOptions};
    use crate::signal::import::{import_file, ImportOptions};
    use crate::signal::Signal;
    use std::path::Path;

    /// Sampling rate of the exports, Hz (not in the files: VelInc / Acc = 0.01 s).
    pub const FS: f64 = 100.0;
    /// Start of the steady walk, s: the treadmill starts up before it.
    pub const START: f64 = 15.0;
    /// The recordings' attribution, as shipped beside each model.
    pub const ATTRIBUTION: &str = "Derived from the Moving Reality data set \
        (github.com/SintMaartenskliniek/MovingReality, commit a7d943f, participant pp12, trial 1Reg; MIT licence): \
        B. Ensink, C. Hofstad, M. Theunissen, N. Keijsers, \"Assessment of Foot Strike Angle and Forward Propulsion \
        with Wearable Sensors in People with Stroke\", Sensors 24 (2024) 710, doi 10.3390/s24020710. \
        Xsens MTw Awinda, 100 Hz. Only harmonic coefficients are shipped.";

    /// The export of `site` (`rightshank`, `leftshank`, `lumbar`) in `dir`, at [`FS`].
    pub fn read_signal(dir: &Path, site: &str) -> Result<Signal> {
        let opts = ImportOptions {
            fs: Some(FS),
            ..ImportOptions::default()
        };
        Ok(import_file(&dir.join(format!("pp12_1Reg_{site}.txt")), &opts)?.signal)
    }

    /// The steady walk of a recording: from [`START`] to its end, samples.
    pub fn walking(s: &Signal) -> Vec<[usize; 2]> {
        vec![[(START * FS) as usize, s.len()]]
    }

    /// Derives `shank` (right shank) and `lumbar` from the exports in `dir`.
    pub fn derive(dir: &Path) -> Result<BTreeMap<String, BuiltIn>> {
        let mut models = BTreeMap::new();
        for (key, site, what) in [
            (
                "shank",
                "rightshank",
                "right shank (the paper's shank site)",
            ),
            (
                "lumbar",
                "lumbar",
                "lower back (lumbar; the pelvis of the same walk as `shank`)",
            ),
        ] {
            let import = ImportOptions {
                fs: Some(FS),
                ..ImportOptions::default()
            };
            let path = dir.join(format!("pp12_1Reg_{site}.txt"));
            let (s, acc) = super::read_with_acc(&path, &import)?;
            let opts = StrideOptions {
                walking: Some(walking(&s)),
                ..StrideOptions::default()
            };
            let ts = typical_stride(&s, &opts)?;
            let vertical = phase_zero_vertical(&[&acc], FS, &ts.phase_zero);
            let description = format!(
                "typical stride of treadmill walking after stroke (symmetric gait; Moving Reality participant pp12, trial 1Reg), {what}, \
                 strides from {START} s on (treadmill start-up left out); first {} harmonics",
                ts.report.harmonics
            );
            let mut b = BuiltIn::of(description, ATTRIBUTION, ts);
            b.vertical = vertical;
            models.insert(key.to_string(), b);
        }
        Ok(models)
    }
}

/// Derives every built-in model: [`ipol`] from `ipol_dir`, [`movingreality`] from `mr_dir`.
#[cfg(not(target_arch = "wasm32"))]
pub fn derive(ipol_dir: &std::path::Path, mr_dir: &std::path::Path) -> Result<ModelFile> {
    let mut models = ipol::derive(ipol_dir)?;
    models.extend(movingreality::derive(mr_dir)?);
    Ok(ModelFile {
        attribution:
            "Each model carries its source: `foot` and `lower-back` the IPOL gait data set \
            (Voisard et al. 2023, AGPL-3.0), `shank` and `lumbar` the Moving Reality data set \
            (Ensink et al. 2024, MIT). Only harmonic coefficients are shipped."
                .into(),
        regenerate: REGENERATE.into(),
        models,
    })
}

/// The command that regenerates `models.json`.
pub const REGENERATE: &str = "gyrodrift gait-model --ipol ../shared/data/gait-ipol \
    --movingreality ../shared/data/gait-movingreality --out src/signal/gait/models.json";
