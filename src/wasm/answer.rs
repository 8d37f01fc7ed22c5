//! The answer the calculator shows, from the core on the main thread (cheap
//! calls, no simulation): the headline of a run's parts, the first
//! crossings of a threshold, a scenario's cost before it runs, and a
//! figure's typical-range warning.
//!
//! ```text
//! headline([{kind, summary}, …], noise)     ─► answer::Headline   (as `simulate --breakdown --json`'s "headline")
//! crossings(curve, threshold_deg)           ─► answer::Crossings  (as `simulate --threshold-deg`)
//! cost(scenario)                            ─► cost::Cost + {peak_bytes_per_copy…}
//! checkTypical(field, si, dimension)        ─► a warning, or undefined (spec::Field::check)
//! ```

use super::marshal::{from_js, to_js, usage, OrJs};
use crate::answer;
use crate::noise::spec::Field;
use crate::noise::units::Dimension;
use crate::scenario::{NoiseInput, Part};
use crate::sim::{Curve, Summary};
use serde::Deserialize;
use wasm_bindgen::prelude::*;

#[derive(Deserialize)]
struct PartSummary {
    kind: String,     // rb | sf | wn | bi | ms | combined (the plan's kinds)
    summary: Summary, // degrees
}

/// The headline of a run's parts `[{kind, summary}]` (the plan's kinds and
/// the summaries `summarize` returned) of a scenario whose `noise` (its
/// `noise` field; undefined: none) says whether there is a measurement
/// stage: median and p95 of the final θ, each type's mean-square share and
/// the stage's, their segments, the sentence. Only the noise crosses, not
/// the scenario: a recording's samples are not copied for a sentence.
#[wasm_bindgen]
pub fn headline(parts: JsValue, noise: JsValue) -> Result<JsValue, JsValue> {
    let parts: Vec<PartSummary> = from_js(parts, "headline parts", false)?;
    let noise: NoiseInput = from_js(noise, "scenario noise", true)?;
    let fs = parts.first().map_or(0.0, |p| p.summary.fs);
    let mut kinds = Vec::with_capacity(parts.len());
    for p in &parts {
        match Part::from_code(&p.kind) {
            Some(part) => kinds.push(part),
            None => return Err(usage(format!("unknown part kind `{}`", p.kind))),
        }
    }
    let refs: Vec<(Part, &Summary)> = kinds
        .into_iter()
        .zip(parts.iter().map(|p| &p.summary))
        .collect();
    if refs.is_empty() {
        return Err(usage("headline: no part"));
    }
    let stage = noise.resolve(fs).js()?.measurement_stage_names();
    match answer::headline(&refs, &stage) {
        Some(h) => to_js(&h),
        None => Err(usage("headline: no part")),
    }
}

/// When the mean, median and p95 of `curve` (a summary's `curve`, degrees)
/// first reach `threshold_deg`: `{threshold_deg, mean_s, median_s, p95_s}`
/// (null: not within the duration). Errors name `threshold_deg`.
#[wasm_bindgen]
pub fn crossings(curve: JsValue, threshold_deg: f64) -> Result<JsValue, JsValue> {
    let curve: Curve = from_js(curve, "curve", false)?;
    to_js(&answer::crossings(&curve, threshold_deg).js()?)
}

/// A scenario's cost before it runs (`Scenario::cost`): samples, parts
/// with runs, run-steps and built-in ns per run-step, `prepared_bytes`,
/// `results_bytes`, and `peak_bytes` for `copies` prepared parts alive at
/// once (the page: workers + 1) and `seconds` on `workers` at the
/// built-in speeds.
#[wasm_bindgen]
pub fn cost(scenario: JsValue, workers: u32) -> Result<JsValue, JsValue> {
    let c = super::simulation::scenario_from(scenario)?.cost().js()?;
    let copies = u64::from(workers) + 1;
    let mut v = serde_json::to_value(&c).expect("a cost serialises");
    v["peak_bytes"] = c.peak_bytes(copies).into();
    v["seconds"] = c.seconds(u64::from(workers)).into();
    to_js(&v)
}

/// The warning of spec field `field` (`noise_density`, `residual_bias[1]`)
/// for a value `si` of `dimension` (its serde name), when it lies far
/// outside what datasheets give; `undefined` inside the usual range.
#[wasm_bindgen(js_name = checkTypical)]
pub fn check_typical(field: &str, si: f64, dimension: JsValue) -> Result<Option<String>, JsValue> {
    let dim: Dimension = from_js(dimension, "dimension", false)?;
    let f = Field::named(field).ok_or_else(|| usage(format!("no spec field `{field}`")))?;
    Ok(f.check(si, dim))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Scenario;
    use wasm_bindgen_test::*;

    fn json(v: JsValue) -> serde_json::Value {
        serde_wasm_bindgen::from_value(v).unwrap()
    }

    /// The wasm headline is answer::headline on the same parts; the
    /// crossings are answer::crossings; the cost is Scenario::cost.
    #[wasm_bindgen_test]
    fn answers_through_wasm_equal_the_core() {
        let sc = Scenario::from_json(
            r#"{"signal": {"constant": {"omega": [0.3, 0.2, 0.1]}}, "duration": 5, "fs": 64,
                "noise": {"residual_bias": [0.002, 0, 0], "white_noise": 0.05, "resolution": 0.001},
                "runs": 12}"#,
        )
        .unwrap();
        let parts: Vec<(Part, Summary)> = sc
            .breakdown()
            .unwrap()
            .into_iter()
            .map(|(k, s)| (k, s.run().unwrap()))
            .collect();
        let js_parts: Vec<serde_json::Value> = parts
            .iter()
            .map(|(k, s)| serde_json::json!({"kind": k.code(), "summary": s}))
            .collect();
        let refs: Vec<(Part, &Summary)> = parts.iter().map(|(k, s)| (*k, s)).collect();
        let stage = sc.noise_model(64.0).unwrap().measurement_stage_names();
        assert_eq!(stage, ["resolution"]);
        let want = answer::headline(&refs, &stage).unwrap();
        assert!(want.measurement_stage.is_some());
        let got: answer::Headline = serde_json::from_value(json(
            headline(to_js(&js_parts).unwrap(), to_js(&sc.noise).unwrap()).unwrap(),
        ))
        .unwrap();
        assert_eq!(got, want);
        let curve = &parts.last().unwrap().1.curve;
        let c: answer::Crossings =
            serde_json::from_value(json(crossings(to_js(curve).unwrap(), 0.5).unwrap())).unwrap();
        assert_eq!(c, answer::crossings(curve, 0.5).unwrap());
        assert!(crossings(to_js(curve).unwrap(), -1.0).is_err());
        let v = json(cost(to_js(&sc).unwrap(), 2).unwrap());
        let want = sc.cost().unwrap();
        assert_eq!(v["run_steps"], want.run_steps);
        assert_eq!(v["peak_bytes"], want.peak_bytes(3));
        let dim = to_js(&"noise_density").unwrap();
        let w = check_typical("noise_density", 5f64.to_radians(), dim.clone()).unwrap();
        assert!(w.unwrap().contains("usually"));
        assert_eq!(
            check_typical("noise_density", 0.005f64.to_radians(), dim).unwrap(),
            None
        );
    }
}
