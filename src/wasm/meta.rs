//! The core's facts for the page, so that it reads them instead of keeping
//! copies: the error kinds and the units of their levels, the datasheet
//! fields with their dimensions and units, the built-in gait models, the
//! presets, the studies, and the scenario defaults and limits.

use super::marshal::to_js;
use crate::noise::spec::FIELDS;
use crate::noise::units::Dimension;
use crate::noise::NoiseKind;
use crate::scenario::Part;
use serde_json::{json, Value};
use wasm_bindgen::prelude::*;

/// `{version, kinds, parts, dimensions, spec_fields, gait_models, presets,
/// studies, defaults}` — see [`meta_json`].
#[wasm_bindgen]
pub fn meta() -> Result<JsValue, JsValue> {
    to_js(&meta_json())
}

/// The facts as JSON:
/// - `kinds`: `[{code, name, field}]` in table order (`rb`, `sf`, `wn`, `bi`);
///   `field` is the kind's key in a scenario's `noise` and a study's
///   `kinds` (`white_noise`), and the first part of an error's `field`;
/// - `parts`: `[{code, name}]` of a breakdown's parts that are not one
///   kind alone (`ms`, the measurement stage; `combined`);
/// - `dimensions`: `{NAME: {si_unit, describe, units: [spellings]}}`;
/// - `spec_fields`: `[{name, label, dimensions, typical: [{dimension, min, max, unit}]}]` of `GyroSpec`;
/// - `gait_models`: `[{name, description, attribution, mean_magnitude (rad/s), stride_time (s), harmonics,
///   vertical}]`, `vertical` the world's up in the sensor frame at the typical stride's phase 0
///   (unit vector `[x, y, z]`, or null when the model ships none);
/// - `presets`: as `presets()`;
/// - `studies`: `[{name, about}]`;
/// - `defaults`: `{duration (s), fs (Hz), runs, seed, max_runs,
///   max_samples, max_run_steps,
///   device (the preset a page opens on), calibration: {bias_capture (a
///   preset's default), describe}}`: `max_samples` bounds a stored signal (a
///   recording), `max_run_steps` the work of one part (runs × samples).
pub fn meta_json() -> Value {
    json!({
        "version": env!("CARGO_PKG_VERSION"),
        "kinds": NoiseKind::ALL.map(|k| json!({"code": k.code(), "name": k.name(), "field": k})),
        "parts": parts(),
        "dimensions": dimensions(),
        "spec_fields": FIELDS,
        "gait_models": gait_models(),
        "presets": super::spec::presets_json(),
        "studies": crate::study::names()
            .into_iter()
            .map(|(name, about)| json!({"name": name, "about": about}))
            .collect::<Vec<_>>(),
        "defaults": {
            "duration": crate::signal::DEFAULT_DURATION,
            "fs": crate::signal::DEFAULT_FS,
            "runs": crate::scenario::DEFAULT_RUNS,
            "seed": crate::scenario::DEFAULT_SEED,
            "max_runs": crate::scenario::MAX_RUNS,
            "max_samples": crate::signal::MAX_SAMPLES,
            "max_run_steps": crate::signal::MAX_RUN_STEPS,
            "device": crate::noise::presets::DEFAULT_DEVICE,
            "calibration": {
                "bias_capture": crate::noise::presets::default_capture(),
                "describe": crate::noise::presets::Calibration::default().describe(),
            },
        },
    })
}

/// The parts of a breakdown that are not one kind alone, `[{code, name}]`.
fn parts() -> Vec<Value> {
    [Part::MeasurementStage, Part::Combined]
        .map(|p| json!({"code": p.code(), "name": p.name()}))
        .to_vec()
}

fn dimensions() -> Value {
    let map: serde_json::Map<String, Value> = Dimension::ALL
        .into_iter()
        .map(|d| {
            let name = serde_json::to_value(d).expect("a dimension serialises");
            let v = json!({
                "si_unit": d.si_unit(),
                "describe": d.describe(),
                "units": d.common_units(),
            });
            (name.as_str().expect("a name").to_string(), v)
        })
        .collect();
    Value::Object(map)
}

fn gait_models() -> Vec<Value> {
    crate::signal::gait::models::shipped()
        .models
        .iter()
        .map(|(name, b)| {
            json!({
                "name": name,
                "description": b.description,
                "attribution": b.attribution,
                "mean_magnitude": b.report.mean_magnitude,
                "stride_time": b.model.stride_time,
                "harmonics": b.report.harmonics,
                "vertical": b.vertical,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::*;

    /// meta() states what the core holds: every kind, every spec field with
    /// units that parse to its dimension, every gait model, every study.
    #[wasm_bindgen_test]
    fn meta_lists_the_cores_facts() {
        let m: Value = serde_wasm_bindgen::from_value(meta().unwrap()).unwrap();
        assert_eq!(m["kinds"].as_array().unwrap().len(), 4);
        assert_eq!(m["kinds"][2]["code"], "wn");
        assert_eq!(m["kinds"][2]["field"], "white_noise");
        assert_eq!(m["parts"][0]["code"], Part::MeasurementStage.code());
        assert_eq!(m["parts"][1]["name"], "all combined");
        assert_eq!(m["spec_fields"].as_array().unwrap().len(), FIELDS.len());
        let nd = &m["dimensions"]["noise_density"];
        assert_eq!(nd["si_unit"], "rad/s/√Hz");
        for u in nd["units"].as_array().unwrap() {
            let text = format!("1 {}", u.as_str().unwrap());
            assert!(crate::noise::units::parse(&text, &[Dimension::NoiseDensity]).is_ok());
        }
        let names: Vec<&str> = m["gait_models"]
            .as_array()
            .unwrap()
            .iter()
            .map(|g| g["name"].as_str().unwrap())
            .collect();
        assert_eq!(names, crate::signal::gait::models::names());
        for g in m["gait_models"].as_array().unwrap() {
            let name = g["name"].as_str().unwrap();
            let shipped = crate::signal::gait::models::vertical(name).ok();
            assert_eq!(
                serde_json::to_value(shipped).unwrap(),
                g["vertical"],
                "{name}"
            );
        }
        assert_eq!(
            m["studies"].as_array().unwrap().len(),
            crate::study::names().len()
        );
        assert_eq!(m["defaults"]["fs"], 128.0);
        assert!(crate::noise::presets::find(m["defaults"]["device"].as_str().unwrap()).is_some());
        assert_eq!(
            m["defaults"]["calibration"]["bias_capture"]["duration"],
            "5 s"
        );
        assert_eq!(m["spec_fields"][0]["typical"][0]["unit"], "°/s/√Hz");
    }
}
