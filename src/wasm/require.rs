//! The page's "What spec do I need?": the inverse search of
//! [`crate::require`] on the calculator's movement, in one worker (the
//! search runs its evaluations one after another, each on the calling
//! thread), the same calls as `gyrodrift require --json`.
//!
//! ```text
//! requirements(scenario, {target: {deg, at, quantile, metric}, kinds: ["wn", …],
//!         rb_direction?, random_walk?, tau?, nd?, device?, calibration?}, progress?)
//!   ─► require::movement ─► require::search per kind (+ datasheet) [─► require::device_advice]
//!   ─► {duration, fs, runs, seed, noise_density_for_capture, kinds: {code: Requirement},
//!       device: {device, advice} | null}          (the CLI's --json, the same keys)
//! ```
//!
//! `progress(evaluations)` is called after each simulation. Errors keep
//! their field: `target_deg`, `at`, `quantile`, `tau`, `rb_direction`,
//! `kinds`, `device`.
//!
//! `movementAt(scenario, at)` is the same movement for the device
//! comparison: the scenario lasting `at` s, a recording cut to its first
//! `at` seconds ([`require::lasting`]; beyond it, an error with field `at`).

use super::marshal::{from_js, js_error, to_js, OrJs};
use super::simulation::{scenario_from, scenario_to_js};
use crate::error::Error;
use crate::noise::presets::{self, Calibration};
use crate::noise::NoiseKind;
use crate::require::{self, Target};
use crate::scenario::{NoiseInput, Scenario};
use crate::sim::{Prepared, RunSet};
use js_sys::Function;
use serde::Deserialize;
use serde_json::json;
use wasm_bindgen::prelude::*;

fn default_tau() -> f64 {
    100.0
}

/// What to search, as `gyrodrift require`'s flags.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Request {
    target: Target,
    kinds: Vec<String>, // codes: wn | bi | sf | rb, searched in this order
    #[serde(default)]
    rb_direction: Option<[f64; 3]>, // a fixed residual bias along it (any length); none: drawn per run
    #[serde(default)]
    random_walk: bool, // bias instability as K (rad/s/√s); else Gauss–Markov σ_B at tau
    #[serde(default = "default_tau")]
    tau: f64, // s
    #[serde(default)]
    nd: Option<f64>, // rad/s/√Hz, for the bias-capture time [default: the device's]
    #[serde(default)]
    device: Option<String>, // a preset: its advice
    #[serde(default)]
    calibration: Option<Calibration>, // the device's (default: the bias capture)
}

fn knobs(r: &Request) -> Result<Vec<require::Knob>, JsValue> {
    r.kinds
        .iter()
        .map(|code| {
            let kind = NoiseKind::ALL
                .into_iter()
                .find(|k| k.code() == code)
                .ok_or_else(|| {
                    js_error(&Error::param(
                        "kinds",
                        code,
                        "is not an error type (wn, bi, sf, rb)",
                    ))
                })?;
            Ok(require::knob_for(
                kind,
                r.rb_direction,
                r.random_walk,
                r.tau,
            ))
        })
        .collect()
}

/// The largest level of each of `request.kinds` alone meeting
/// `request.target` on `scenario`'s movement (its signal, fs, runs and
/// seed; its noise is not used), with a device's advice when
/// `request.device` names one. See the module doc for the shapes. (Not
/// exported as `require`: in Node's CommonJS glue that name shadows
/// `require` itself and the module cannot load.)
#[wasm_bindgen(js_name = requirements)]
pub fn require_levels(
    scenario: JsValue,
    request: JsValue,
    progress: Option<Function>,
) -> Result<JsValue, JsValue> {
    let sc = scenario_from(scenario)?;
    let r: Request = from_js(request, "requirement", false)?;
    r.target.validate().js()?;
    let knobs = knobs(&r)?;
    if knobs.is_empty() {
        return Err(js_error(
            &Error::input("choose at least one error type to search").with_field("kinds"),
        ));
    }
    let (plain, signal) = require::movement(&sc, r.target.at).js()?;
    let fs = signal.fs();
    let device = match &r.device {
        Some(name) => {
            presets::get(name).js()?;
            let d = Scenario {
                noise: NoiseInput::Device {
                    device: name.clone(),
                    spec: None,
                    calibration: r.calibration.unwrap_or_default(),
                },
                ..plain.clone()
            };
            let model = d.noise_model(fs).js()?;
            Some((name.clone(), d, model))
        }
        None => None,
    };
    let nd = r.nd.or_else(|| {
        device
            .as_ref()
            .and_then(|d| require::noise_density(&d.2, fs))
    });
    let mut evaluations = 0u32;
    let mut run = |p: &Prepared, n: u64| -> crate::Result<RunSet> {
        let set = p.simulate(0..n, &mut |_| {});
        evaluations += 1;
        if let Some(f) = &progress {
            let _ = f.call1(&JsValue::NULL, &JsValue::from_f64(evaluations as f64));
        }
        Ok(set)
    };
    let mut reqs = Vec::with_capacity(knobs.len());
    for knob in &knobs {
        let mut q =
            require::search(&signal, knob, &r.target, plain.runs, plain.seed, &mut run).js()?;
        q.datasheet = require::datasheet(knob, q.level, q.interval, fs, nd).js()?;
        reqs.push(q);
    }
    let advice = match &device {
        Some((name, d, _)) => Some(json!({
            "device": name,
            "advice": require::device_advice(d, &signal, &reqs, &r.target, &mut run).js()?,
        })),
        None => None,
    };
    let kinds: serde_json::Map<String, serde_json::Value> = reqs
        .iter()
        .map(|q| (q.knob.kind().code().to_string(), json!(q)))
        .collect();
    to_js(&json!({
        "target": r.target,
        "duration": signal.duration(),
        "fs": fs,
        "runs": plain.runs,
        "seed": plain.seed,
        "noise_density_for_capture": nd,
        "kinds": kinds,
        "device": advice,
        "evaluations": evaluations,
    }))
}

/// `scenario` lasting `at` (s): a synthetic signal is made for `at`, a
/// recording (samples) longer than `at` is cut to its first `at` seconds
/// and one shorter is an error naming `at` and the recording's length
/// ([`require::lasting`], as the requirements' movement). Its noise,
/// runs, seed and vertical are kept; a recording's samples come back as
/// one Float64Array (x, y, z per sample), as the page holds them.
#[wasm_bindgen(js_name = movementAt)]
pub fn movement_at(scenario: JsValue, at: f64) -> Result<JsValue, JsValue> {
    let sc = scenario_from(scenario)?;
    crate::error::positive("at", at).js()?;
    let (sc, _) = require::lasting(sc, at).js()?;
    scenario_to_js(sc)
}

#[cfg(test)]
mod tests {
    //! Run with `cargo test --target wasm32-unknown-unknown --lib` (scripts/test.d/50-browser-wasm.sh).
    use super::*;
    use crate::signal::SignalSource;
    use nalgebra::Vector3;
    use wasm_bindgen_test::*;

    /// A recording of 50 samples at 10 Hz whose sample k is (k, 0, 0) rad/s.
    fn recording() -> Scenario {
        Scenario {
            runs: 9,
            seed: 4,
            ..Scenario::new(SignalSource::Samples {
                fs: 10.0,
                omega: (0..50).map(|k| Vector3::new(k as f64, 0.0, 0.0)).collect(),
                stride_average: false,
            })
        }
    }

    /// A recording at t = 2.04 s keeps its first round(2.04·10) = 20 samples
    /// unchanged (one Float64Array, x, y, z per sample), its runs and seed;
    /// at its own 5 s it is whole; beyond it
    /// the error names `at` and the recording's 5 s; a constant signal is
    /// made for t.
    #[wasm_bindgen_test]
    fn a_recording_is_cut_to_its_first_t_seconds() {
        let cut = movement_at(to_js(&recording()).unwrap(), 2.04).unwrap();
        let omega = js_sys::Reflect::get(
            &js_sys::Reflect::get(
                &js_sys::Reflect::get(&cut, &"signal".into()).unwrap(),
                &"samples".into(),
            )
            .unwrap(),
            &"omega".into(),
        )
        .unwrap();
        assert_eq!(
            js_sys::Float64Array::from(omega).length(),
            60,
            "x, y, z of 20 samples"
        );
        let sc = scenario_from(cut).unwrap();
        let SignalSource::Samples { fs, omega, .. } = &sc.signal else {
            panic!("samples expected, got {:?}", sc.signal)
        };
        assert_eq!(*fs, 10.0);
        assert_eq!(omega.len(), 20);
        assert!(omega
            .iter()
            .enumerate()
            .all(|(k, w)| *w == Vector3::new(k as f64, 0.0, 0.0)));
        assert_eq!((sc.runs, sc.seed, sc.duration), (9, 4, Some(2.04)));
        let whole = scenario_from(movement_at(to_js(&recording()).unwrap(), 5.0).unwrap()).unwrap();
        assert_eq!(whole.signal, recording().signal);
        let e = movement_at(to_js(&recording()).unwrap(), 6.0)
            .err()
            .unwrap();
        let field = js_sys::Reflect::get(&e, &"field".into()).unwrap();
        assert_eq!(field.as_string().as_deref(), Some("at"));
        let msg = js_sys::Error::from(e).message().as_string().unwrap();
        assert!(msg.contains("beyond the signal's 5 s"), "{msg}");
        let constant = Scenario::new(SignalSource::Constant {
            omega: Vector3::new(0.0, 0.0, 1.0),
        });
        let c: Scenario = from_js(
            movement_at(to_js(&constant).unwrap(), 3.0).unwrap(),
            "sc",
            false,
        )
        .unwrap();
        assert_eq!((c.signal, c.duration), (constant.signal, Some(3.0)));
    }
}
