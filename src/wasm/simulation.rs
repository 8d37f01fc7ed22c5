//! The calculator's simulation in workers: a scenario's parts planned in
//! one worker, ranges of runs simulated in any worker, the parts merged and
//! summarised exactly as `gyrodrift simulate --breakdown`.
//!
//! ```text
//! every worker: b = new Breakdown(scenario) (once per scenario: read, signal built)
//! one worker:   b.plan() ─► parts (each error type alone, the measurement stage, combined:
//!               Scenario::breakdown); b.preview(points) ─► the signal for the chart
//! any worker:   b.simulation(part) (once per part) ─► simulate(a, b, progress)
//!               ─► {first_run, count, curve_len, metrics: Float64Array, curves: Float64Array
//!                   [, tilt_metrics, heading_metrics, tilt_curves, heading_curves]}  (the split: with a vertical only)
//! one worker:   b.summarize(part, [partials…]) ─► RunSet::merge ─► Summary (degrees)
//! (while the rest run: b.estimate(part, [partials of runs 0..r]) ─► Summary of r runs)
//! ```
//!
//! Runs are summarised in run order, so the runs 0..r are themselves a
//! Monte Carlo estimate (standard error sd/√r), and the final summary is
//! the same bits as a one-shot run however the runs were cut. A scenario
//! with a `vertical` splits θ into tilt and heading (`crate::sim::split`):
//! its partials carry the split's per-run metrics and curves beside θ's, and
//! its summaries gain `tilt` and `heading`, as the CLI's JSON.

use super::marshal::{
    flat_samples, from_js, get_f64s, get_num, take_samples, to_js, usage, Obj, OrJs,
};
use crate::noise::NoiseModel;
use crate::scenario::{NoiseInput, Part, Scenario};
use crate::signal::{Signal, SignalSource};
use crate::sim::split::SplitRuns;
use crate::sim::{Prepared, RunMetrics, RunSet};
use js_sys::{Array, Function, Reflect};
use serde::Serialize;
use std::cell::OnceCell;
use std::hash::{DefaultHasher, Hasher};
use wasm_bindgen::prelude::*;

/// Where a scenario holds a recording's samples.
const SAMPLES: [&str; 3] = ["signal", "samples", "omega"];

/// A scenario as the CLI reads it, validated. A recording's
/// `signal.samples.omega` may also be one Float64Array (x, y, z per
/// sample, rad/s), as the page holds a recording (`take_samples`).
pub(crate) fn scenario_from(value: JsValue) -> Result<Scenario, JsValue> {
    let (value, flat) = take_samples(value, &SAMPLES)?;
    let mut sc: Scenario = from_js(value, "scenario", false)?;
    if let (Some(flat), SignalSource::Samples { omega, .. }) = (flat, &mut sc.signal) {
        *omega = flat;
    }
    sc.validate().js()?;
    Ok(sc)
}

/// `sc` as a JS value, a recording's samples as one Float64Array (as
/// [`scenario_from`] reads them, and the page holds them).
pub(crate) fn scenario_to_js(mut sc: Scenario) -> Result<JsValue, JsValue> {
    let samples = match &mut sc.signal {
        SignalSource::Samples { omega, .. } => Some(std::mem::take(omega)),
        _ => None,
    };
    let v = to_js(&sc)?;
    if let Some(samples) = samples {
        let holder = Reflect::get(&Reflect::get(&v, &SAMPLES[0].into())?, &SAMPLES[1].into())?;
        Reflect::set(&holder, &SAMPLES[2].into(), &flat_samples(&samples))?;
    }
    Ok(v)
}

#[derive(Serialize)]
struct PartPlan {
    kind: &'static str, // rb | sf | wn | bi | ms | combined (Part::code)
    name: &'static str, // the paper's name
    runs: u64,          // effective Monte Carlo runs (1 when deterministic)
    noise: NoiseInput,  // this part's noise (as the CLI's breakdown)
    key: String,        // this part's scenario, for the page's cache (part_key)
}

#[derive(Serialize)]
struct Plan {
    scenario: Scenario, // as read, defaults filled in (what the CLI echoes)
    samples: usize,     // N
    fs: f64,            // Hz
    duration: f64,      // s
    parts: Vec<PartPlan>,
}

/// Validates `scenario` and lists its parts ([`Breakdown::plan`]).
#[wasm_bindgen]
pub fn plan(scenario: JsValue) -> Result<JsValue, JsValue> {
    Breakdown::new(scenario)?.plan()
}

/// A recording's samples in a few bytes: their count and a 64-bit hash of
/// their bits; None for a synthetic signal.
fn samples_fingerprint(signal: &SignalSource) -> Option<String> {
    let SignalSource::Samples { omega, .. } = signal else {
        return None;
    };
    let mut h = DefaultHasher::new();
    for w in omega {
        w.iter().for_each(|c| h.write_u64(c.to_bits()));
    }
    Some(format!("{} samples, hash {:016x}", omega.len(), h.finish()))
}

/// The key the page caches a part's summary under: the part's scenario as
/// JSON (a recording's samples left out) and the samples' `fingerprint` (as
/// JSON they are megabytes per part, which the page would copy and compare).
fn part_key(sc: &Scenario, fingerprint: Option<&str>) -> Result<String, JsValue> {
    serde_json::to_string(&(fingerprint, sc)).map_err(|e| usage(e.to_string()))
}

/// The world's vertical read from the page's text, `X,Y,Z` (any length) or
/// an axis (`x`, `-z`, …), as the CLI's `--vertical` reads it
/// ([`crate::sim::split::parse_vertical`]): `[x, y, z]`, or an error with
/// field `vertical`.
#[wasm_bindgen(js_name = parseVertical)]
pub fn parse_vertical(text: &str) -> Result<Vec<f64>, JsValue> {
    Ok(crate::sim::split::parse_vertical(text).js()?.to_vec())
}

/// A scenario read and its signal built once, in a worker, for the
/// simulations and summaries of its parts (`Scenario::breakdown`'s, in its
/// order). The parts share the signal: a recording's samples are held once.
///
/// ```text
/// new Breakdown(scenario) ─► plan(), preview(points)
///                         ─► simulation(part) ─► Simulation ─► simulate(a, b, progress)
///                         ─► summarize(part, partials) / estimate(part, partials)
/// ```
#[wasm_bindgen]
pub struct Breakdown {
    scenario: Scenario, // as read, a recording's samples moved into `signal`
    signal: Signal,
    samples: Option<String>, // a recording's samples_fingerprint
    parts: Vec<(Part, NoiseModel)>,
    prepared: Vec<OnceCell<Prepared>>, // per part, made when first asked for
}

#[wasm_bindgen]
impl Breakdown {
    /// Reads and validates `scenario` (see `scenario_from`), builds its
    /// signal and resolves its parts' noise at the signal's rate.
    #[wasm_bindgen(constructor)]
    pub fn new(scenario: JsValue) -> Result<Breakdown, JsValue> {
        let mut scenario = scenario_from(scenario)?;
        let samples = samples_fingerprint(&scenario.signal);
        let signal = scenario.take_signal().js()?;
        let parts = Part::split(scenario.noise_model(signal.fs()).js()?);
        let prepared = parts.iter().map(|_| OnceCell::new()).collect();
        Ok(Breakdown {
            scenario,
            signal,
            samples,
            parts,
            prepared,
        })
    }

    /// Lists the parts in the order of `Scenario::breakdown` (each error
    /// type alone, then combined), each with its effective number of runs
    /// and its cache key, after checking the work is within the limits. The
    /// echoed scenario leaves a recording's samples out (`omega: []`): the
    /// caller sent them, and they would cost more to send back than the
    /// plan itself.
    pub fn plan(&self) -> Result<JsValue, JsValue> {
        self.scenario.check_work(&self.signal).js()?;
        let mut parts = Vec::new();
        for (i, (kind, noise)) in self.parts.iter().enumerate() {
            let s = self.part(i)?;
            parts.push(PartPlan {
                kind: kind.code(),
                name: kind.name(),
                runs: noise.effective_runs(s.runs),
                key: part_key(&s, self.samples.as_deref())?,
                noise: s.noise,
            });
        }
        to_js(&Plan {
            scenario: self.scenario.clone(),
            samples: self.signal.len(),
            fs: self.signal.fs(),
            duration: self.signal.duration(),
            parts,
        })
    }

    /// The reference signal for the chart, thinned to at most `max_points`
    /// points: `{t (s), x, y, z, norm (rad/s), samples, fs (Hz),
    /// meanMagnitude (rad/s)}`, the arrays as Float64Arrays.
    pub fn preview(&self, max_points: usize) -> Result<JsValue, JsValue> {
        let signal = &self.signal;
        let n = signal.len();
        let m = max_points.clamp(2, 100_000).min(n);
        let idx: Vec<usize> = (0..m)
            .map(|j| if m == 1 { 0 } else { j * (n - 1) / (m - 1) })
            .collect();
        let pick = |f: &dyn Fn(usize) -> f64| idx.iter().map(|&k| f(k)).collect::<Vec<f64>>();
        Ok(Obj::new()
            .f64s("t", &pick(&|k| k as f64 / signal.fs()))?
            .f64s("x", &pick(&|k| signal.sample(k).x))?
            .f64s("y", &pick(&|k| signal.sample(k).y))?
            .f64s("z", &pick(&|k| signal.sample(k).z))?
            .f64s("norm", &pick(&|k| signal.sample(k).norm()))?
            .num("samples", n as f64)?
            .num("fs", signal.fs())?
            .num("meanMagnitude", signal.mean_magnitude())?
            .done())
    }

    /// Number of parts.
    #[wasm_bindgen(getter)]
    pub fn parts(&self) -> usize {
        self.parts.len()
    }

    /// Part `index` made ready to simulate.
    pub fn simulation(&self, index: usize) -> Result<Simulation, JsValue> {
        let prepared = self.prepared(index)?.clone();
        let runs = prepared.effective_runs(self.scenario.runs);
        Ok(Simulation { prepared, runs })
    }

    /// Merges the partial results of part `index` (any order; they must
    /// tile the part's runs 0..runs) and summarises them in degrees,
    /// exactly as the CLI does.
    pub fn summarize(&self, index: usize, partials: Array) -> Result<JsValue, JsValue> {
        self.summarize_prefix(index, partials, true)
    }

    /// As [`Breakdown::summarize`] for the first runs 0..r (r ≤ the part's
    /// runs): a progressive estimate, whose `runs` is r (standard error of
    /// a mean: sd/√r).
    pub fn estimate(&self, index: usize, partials: Array) -> Result<JsValue, JsValue> {
        self.summarize_prefix(index, partials, false)
    }
}

impl Breakdown {
    /// Part `index`'s scenario (without a recording's samples).
    fn part(&self, index: usize) -> Result<Scenario, JsValue> {
        let Some((_, noise)) = self.parts.get(index) else {
            return Err(usage(format!(
                "part {index} does not exist: the scenario has {} parts",
                self.parts.len()
            )));
        };
        Ok(self.scenario.with_noise(noise.clone()))
    }

    /// Part `index` prepared on the signal, once: its simulations, estimates
    /// and summary share it (and its count of samples beyond the full scale).
    fn prepared(&self, index: usize) -> Result<&Prepared, JsValue> {
        if let Some(p) = self.prepared.get(index).and_then(OnceCell::get) {
            return Ok(p);
        }
        let p = self.part(index)?.prepare_with(&self.signal).js()?;
        Ok(self.prepared[index].get_or_init(|| p))
    }

    fn summarize_prefix(
        &self,
        index: usize,
        partials: Array,
        all: bool,
    ) -> Result<JsValue, JsValue> {
        let p = self.prepared(index)?;
        let parts = partials
            .iter()
            .map(|v| partial_from_js(&v))
            .collect::<Result<Vec<_>, _>>()?;
        let set = RunSet::merge(parts).js()?;
        check_prefix(&set, p.effective_runs(self.scenario.runs), all)?;
        check_split(&set, p.vertical().is_some())?;
        to_js(&p.summarize(&set))
    }
}

/// One part of a scenario made ready in a worker ([`Breakdown::simulation`]):
/// any range of its runs can be simulated.
#[wasm_bindgen]
pub struct Simulation {
    prepared: Prepared,
    runs: u64,
}

#[wasm_bindgen]
impl Simulation {
    /// Effective number of runs of this part.
    #[wasm_bindgen(getter)]
    pub fn runs(&self) -> f64 {
        self.runs as f64
    }

    /// Simulates runs `start..end` (within the part's runs); calls
    /// `progress(done)` now and then when given, `done` the runs' worth of
    /// run-steps finished (fractional: the runs advance together). Returns
    /// `{first_run, count, curve_len, metrics, curves}` where `metrics`
    /// holds (rms, final, max) per run in rad and `curves` θ (rad) at the
    /// curve points, run-major; with a vertical also `tilt_metrics`,
    /// `heading_metrics`, `tilt_curves`, `heading_curves`, shaped the same.
    pub fn simulate(
        &self,
        start: f64,
        end: f64,
        progress: Option<Function>,
    ) -> Result<JsValue, JsValue> {
        let whole = start >= 0.0 && end >= start && start.fract() == 0.0 && end.fract() == 0.0;
        if !(whole && end as u64 <= self.runs) {
            return Err(usage(format!(
                "run range {start}..{end} is not within 0..{}",
                self.runs
            )));
        }
        let n = self.prepared.samples() as f64;
        let mut report = |steps: u64| {
            if let Some(f) = &progress {
                let _ = f.call1(&JsValue::NULL, &JsValue::from_f64(steps as f64 / n));
            }
        };
        let set = self
            .prepared
            .simulate(start as u64..end as u64, &mut report);
        partial_to_js(&set)
    }
}

/// An error unless `set` covers the runs 0..r, r ≤ `runs` (= `runs` when `all`).
fn check_prefix(set: &RunSet, runs: u64, all: bool) -> Result<(), JsValue> {
    let n = set.len() as u64;
    if set.first_run == 0 && n <= runs && (n == runs || !all) {
        return Ok(());
    }
    let expected = if all {
        runs.to_string()
    } else {
        format!("r with r ≤ {runs}")
    };
    Err(usage(format!(
        "partial results cover runs {}..{}, expected 0..{expected}",
        set.first_run,
        set.first_run + n,
    )))
}

/// An error unless `set` carries tilt and heading exactly when the
/// scenario gives a vertical.
fn check_split(set: &RunSet, vertical: bool) -> Result<(), JsValue> {
    if set.split.is_some() == vertical {
        return Ok(());
    }
    Err(usage(format!(
        "partial results {} tilt and heading but the scenario {} a vertical",
        if set.split.is_some() { "carry" } else { "lack" },
        if vertical { "gives" } else { "gives no" }
    )))
}

/// For benchmarks only: simulates runs `0..runs` of the whole noise model
/// of `scenario` on the calling thread, even when the model is
/// deterministic (as `gyrodrift bench` does), and returns the run-steps
/// done. Time it from JavaScript.
#[wasm_bindgen(js_name = benchRunSteps)]
pub fn bench_run_steps(scenario: JsValue, runs: f64) -> Result<f64, JsValue> {
    let p = scenario_from(scenario)?.prepare().js()?;
    let set = p.simulate(0..runs as u64, &mut |_| {});
    Ok((set.len() * p.samples()) as f64)
}

/// (rms, final, max) per run, rad, flat.
pub(crate) fn flat_metrics(metrics: &[RunMetrics]) -> Vec<f64> {
    metrics
        .iter()
        .flat_map(|m| [m.rms, m.last, m.max])
        .collect()
}

/// Metrics from their flat form (three per run).
pub(crate) fn metrics_from_flat(flat: &[f64]) -> Vec<RunMetrics> {
    flat.chunks_exact(3)
        .map(|c| RunMetrics {
            rms: c[0],
            last: c[1],
            max: c[2],
        })
        .collect()
}

fn partial_to_js(set: &RunSet) -> Result<JsValue, JsValue> {
    let obj = Obj::new()
        .num("first_run", set.first_run as f64)?
        .num("count", set.len() as f64)?
        .num("curve_len", set.curve_len as f64)?
        .f64s("metrics", &flat_metrics(&set.metrics))?
        .f64s("curves", &set.curves)?;
    // Only a scenario with a vertical carries the split: the plain path sends θ alone.
    let Some(split) = &set.split else {
        return Ok(obj.done());
    };
    Ok(obj
        .f64s("tilt_metrics", &flat_metrics(&split.tilt))?
        .f64s("heading_metrics", &flat_metrics(&split.heading))?
        .f64s("tilt_curves", &split.tilt_curves)?
        .f64s("heading_curves", &split.heading_curves)?
        .done())
}

/// Metrics (three per run) and curves (`curve_len` per run) of `count` runs
/// read from fields `metrics_key` and `curves_key` of partial `v`.
fn metrics_and_curves(
    v: &JsValue,
    (metrics_key, curves_key): (&str, &str),
    first_run: u64,
    count: usize,
    curve_len: usize,
) -> Result<(Vec<RunMetrics>, Vec<f64>), JsValue> {
    let what = "partial result";
    let m = get_f64s(v, metrics_key, what)?;
    let curves = get_f64s(v, curves_key, what)?;
    if m.len() != 3 * count || curves.len() != count * curve_len {
        return Err(usage(format!(
            "partial result from run {first_run}: {count} runs need {} values in `{metrics_key}` \
             and {} in `{curves_key}`, got {} and {}",
            3 * count,
            count * curve_len,
            m.len(),
            curves.len()
        )));
    }
    Ok((metrics_from_flat(&m), curves))
}

fn partial_from_js(v: &JsValue) -> Result<RunSet, JsValue> {
    let what = "partial result";
    let first_run = get_num(v, "first_run", what)? as u64;
    let count = get_num(v, "count", what)? as usize;
    let curve_len = get_num(v, "curve_len", what)? as usize;
    let read = |keys| metrics_and_curves(v, keys, first_run, count, curve_len);
    let (metrics, curves) = read(("metrics", "curves"))?;
    let split = if js_sys::Reflect::has(v, &"tilt_metrics".into())? {
        let (tilt, tilt_curves) = read(("tilt_metrics", "tilt_curves"))?;
        let (heading, heading_curves) = read(("heading_metrics", "heading_curves"))?;
        Some(SplitRuns {
            tilt,
            heading,
            tilt_curves,
            heading_curves,
        })
    } else {
        None
    };
    Ok(RunSet {
        first_run,
        metrics,
        curve_len,
        curves,
        split,
    })
}

#[cfg(test)]
mod tests {
    //! Run with `cargo test --target wasm32-unknown-unknown --lib` (scripts/test.d/50-browser-wasm.sh).
    use super::*;
    use crate::sim::Summary;
    use js_sys::Float64Array;
    use wasm_bindgen_test::*;

    fn scenario() -> Scenario {
        Scenario::from_json(
            r#"{"signal": {"constant": {"omega": [0.3, 0.2, 0.1]}}, "duration": 5, "fs": 128,
                "noise": {"residual_bias": [0.0023, 0.0023, 0.0023], "scale_factor": 0.025,
                          "white_noise": 0.05, "bias_instability": {"random_walk": {"step": 0.002}}},
                "runs": 37, "seed": 7, "curve_points": 50}"#,
        )
        .unwrap()
    }

    fn js(sc: &Scenario) -> JsValue {
        to_js(sc).unwrap()
    }

    /// Part `i`'s summary of `partials`, read back (a fresh Breakdown, as the worker that summarises).
    fn summarized(sc: &Scenario, i: usize, partials: Array) -> Summary {
        let b = Breakdown::new(js(sc)).unwrap();
        serde_wasm_bindgen::from_value(b.summarize(i, partials).unwrap()).unwrap()
    }

    /// Part `i`'s estimate from `partials`, read back.
    fn estimated(sc: &Scenario, i: usize, partials: Array) -> Summary {
        let b = Breakdown::new(js(sc)).unwrap();
        serde_wasm_bindgen::from_value(b.estimate(i, partials).unwrap()).unwrap()
    }

    fn message(e: JsValue) -> String {
        js_sys::Error::from(e).message().as_string().unwrap()
    }

    /// Splitting a part's runs into ranges simulated by separate
    /// `Simulation`s (as separate workers do) and merging gives the same
    /// summary as simulating all runs in one piece (Scenario::breakdown +
    /// Prepared natively, in this same wasm instance). The cut is at no
    /// multiple of the kernel's lane count: a run's bits do not depend on
    /// the runs that share its SIMD group.
    #[wasm_bindgen_test]
    fn split_runs_merge_to_the_unsplit_summary() {
        let sc = scenario();
        let expected: Vec<Summary> = sc
            .breakdown()
            .unwrap()
            .into_iter()
            .map(|(_, s)| s.run().unwrap())
            .collect();
        assert_eq!(expected.len(), 5);
        for (i, want) in expected.iter().enumerate() {
            let a = Breakdown::new(js(&sc)).unwrap().simulation(i).unwrap();
            let b = Breakdown::new(js(&sc)).unwrap().simulation(i).unwrap();
            let n = a.runs();
            let cut = (n / 3.0).floor();
            let parts = Array::new();
            parts.push(&b.simulate(cut, n, None).unwrap());
            parts.push(&a.simulate(0.0, cut, None).unwrap());
            let got = summarized(&sc, i, parts);
            assert_eq!(&got, want, "part {i}");
        }
    }

    /// The plan lists the parts in breakdown order with effective runs:
    /// deterministic types (rb, sf) need one run.
    #[wasm_bindgen_test]
    fn plan_follows_breakdown() {
        #[derive(serde::Deserialize)]
        struct P {
            kind: String,
            runs: u64,
        }
        #[derive(serde::Deserialize)]
        struct Pl {
            samples: usize,
            parts: Vec<P>,
        }
        let pl: Pl = serde_wasm_bindgen::from_value(plan(js(&scenario())).unwrap()).unwrap();
        assert_eq!(pl.samples, 640);
        let got: Vec<(String, u64)> = pl.parts.into_iter().map(|p| (p.kind, p.runs)).collect();
        let want = [
            ("rb", 1),
            ("sf", 1),
            ("wn", 37),
            ("bi", 37),
            ("combined", 37),
        ];
        assert_eq!(got, want.map(|(k, r)| (k.to_string(), r)));
    }

    /// A part's cache key is its scenario: the same for the same recording,
    /// another when one sample moves by one ulp or the seed changes, and a
    /// few hundred bytes however long the recording is.
    #[wasm_bindgen_test]
    fn part_keys_follow_the_samples_without_holding_them() {
        let keys = |omega: &[[f64; 3]], seed: u64| -> Vec<String> {
            let sc = Scenario::from_json(&format!(
                r#"{{"signal": {{"samples": {{"fs": 100, "omega": {}}}}},
                    "noise": {{"white_noise": 0.01, "scale_factor": 0.01}}, "runs": 4, "seed": {seed}}}"#,
                serde_json::to_string(omega).unwrap()
            ))
            .unwrap();
            let plan = plan(js(&sc)).unwrap();
            let parts = js_sys::Reflect::get(&plan, &"parts".into()).unwrap();
            Array::from(&parts)
                .iter()
                .map(|p| {
                    js_sys::Reflect::get(&p, &"key".into())
                        .unwrap()
                        .as_string()
                        .unwrap()
                })
                .collect()
        };
        let omega: Vec<[f64; 3]> = (0..5000)
            .map(|k| [0.3, (k as f64 * 0.01).sin(), 0.1])
            .collect();
        let base = keys(&omega, 1);
        assert_eq!(base.len(), 3, "sf, wn, combined");
        assert_eq!(base, keys(&omega, 1));
        let mut moved = omega.clone();
        moved[4321][1] = f64::from_bits(moved[4321][1].to_bits() + 1);
        let other = keys(&moved, 1);
        let reseeded = keys(&omega, 2);
        for i in 0..base.len() {
            assert_ne!(base[i], other[i], "part {i}: one sample moved");
            assert_ne!(base[i], reseeded[i], "part {i}: another seed");
            assert!(base[i].len() < 1000, "part {i}: {} bytes", base[i].len());
        }
        assert!(base.iter().all(|k| k.contains("5000 samples")), "{base:?}");
    }

    /// A recording's samples read as one Float64Array (x, y, z per sample,
    /// as the page sends them) give the scenario read from rows: the same
    /// summaries, bit for bit; the caller's object keeps its array; a
    /// length that is no whole number of samples is an error at the field.
    #[wasm_bindgen_test]
    fn flat_samples_read_as_rows() {
        let omega: Vec<[f64; 3]> = (0..700)
            .map(|k| [0.3, (k as f64 * 0.01).sin(), -0.1])
            .collect();
        let rows = Scenario::from_json(&format!(
            r#"{{"signal": {{"samples": {{"fs": 100, "omega": {}}}}},
                "noise": {{"white_noise": 0.01, "scale_factor": 0.01}}, "runs": 9, "seed": 3}}"#,
            serde_json::to_string(&omega).unwrap()
        ))
        .unwrap();
        let flat_js = || {
            let v = js(&rows);
            let samples = js_sys::Reflect::get(
                &js_sys::Reflect::get(&v, &"signal".into()).unwrap(),
                &"samples".into(),
            )
            .unwrap();
            let flat: Vec<f64> = omega.iter().flatten().copied().collect();
            js_sys::Reflect::set(&samples, &"omega".into(), &Float64Array::from(&flat[..]))
                .unwrap();
            (v, samples)
        };
        let summaries = |b: Breakdown| -> Vec<Summary> {
            (0..b.parts())
                .map(|i| {
                    let sim = b.simulation(i).unwrap();
                    let parts = Array::new();
                    parts.push(&sim.simulate(0.0, sim.runs(), None).unwrap());
                    serde_wasm_bindgen::from_value(b.summarize(i, parts).unwrap()).unwrap()
                })
                .collect()
        };
        let (v, samples) = flat_js();
        let want = summaries(Breakdown::new(js(&rows)).unwrap());
        assert_eq!(want.len(), 3);
        assert_eq!(summaries(Breakdown::new(v.clone()).unwrap()), want);
        let kept = js_sys::Reflect::get(&samples, &"omega".into()).unwrap();
        assert_eq!(
            Float64Array::from(kept).length(),
            2100,
            "the caller's array"
        );
        let (bad, samples) = flat_js();
        js_sys::Reflect::set(
            &samples,
            &"omega".into(),
            &Float64Array::new_with_length(2101),
        )
        .unwrap();
        let e = plan(bad).err().unwrap();
        let field = js_sys::Reflect::get(&e, &"field".into()).unwrap();
        assert_eq!(field.as_string().as_deref(), Some("signal.samples.omega"));
        assert!(message(e).contains("2101 values"));
    }

    /// Bad input is an error naming the parameter (as a message and as the
    /// error's `field`), not a panic.
    #[wasm_bindgen_test]
    fn bad_input_is_an_error_naming_the_parameter() {
        let mut sc = scenario();
        sc.runs = 0;
        let e = plan(js(&sc)).err().unwrap();
        let field = js_sys::Reflect::get(&e, &"field".into()).unwrap();
        assert_eq!(field.as_string().as_deref(), Some("runs"));
        let msg = message(e);
        assert!(msg.contains("runs"), "{msg}");
        let e = plan(JsValue::from_str("not a scenario")).err().unwrap();
        assert!(message(e).contains("invalid scenario"));
        let sim = Breakdown::new(js(&scenario()))
            .unwrap()
            .simulation(4)
            .unwrap();
        let e = sim.simulate(0.0, 38.0, None).err().unwrap();
        assert!(message(e).contains("0..37"));
        assert!(Breakdown::new(js(&scenario()))
            .unwrap()
            .simulation(5)
            .is_err());
    }

    /// With a vertical, every part's partials carry the split: ranges cut
    /// at no multiple of the lane count, simulated by separate
    /// `Simulation`s and merged, give the summary of one native shot, tilt
    /// and heading included (bits); an estimate of runs 0..r is the one-shot
    /// summary of r runs. The parts' split is not empty: heading and tilt
    /// are each > 0 and at most θ run by run is checked in tests/tilt_heading.rs.
    #[wasm_bindgen_test]
    fn split_ranges_merge_to_one_shot_for_tilt_and_heading() {
        let mut sc = scenario();
        sc.vertical = Some([0.3, -0.2, 9.8]);
        for (i, (_, one)) in sc.breakdown().unwrap().into_iter().enumerate() {
            let want = one.run().unwrap();
            let (tilt, heading) = (want.tilt.as_ref().unwrap(), want.heading.as_ref().unwrap());
            assert!(
                tilt.final_deg.max > 0.0 && heading.final_deg.max > 0.0,
                "part {i}"
            );
            let sims: Vec<Simulation> = (0..3)
                .map(|_| Breakdown::new(js(&sc)).unwrap().simulation(i).unwrap())
                .collect();
            let n = sims[0].runs();
            let (a, b) = ((n / 3.0).floor(), (2.0 * n / 3.0).floor());
            let parts = Array::new();
            parts.push(&sims[2].simulate(b, n, None).unwrap());
            parts.push(&sims[0].simulate(0.0, a, None).unwrap());
            parts.push(&sims[1].simulate(a, b, None).unwrap());
            let got = summarized(&sc, i, parts);
            assert_eq!(got, want, "part {i}");
        }
        let sim = Breakdown::new(js(&sc)).unwrap().simulation(4).unwrap();
        let parts = Array::new();
        parts.push(&sim.simulate(0.0, 13.0, None).unwrap());
        let got = estimated(&sc, 4, parts);
        let mut first = sc.breakdown().unwrap().swap_remove(4).1;
        first.runs = 13;
        assert_eq!(got, first.run().unwrap());
        assert!(got.tilt.is_some() && got.heading.is_some());
    }

    /// Without a vertical a partial carries θ alone (no split fields), and
    /// partials whose split does not match the scenario are refused rather
    /// than summarised without it.
    #[wasm_bindgen_test]
    fn the_split_travels_only_with_a_vertical() {
        let plain = scenario();
        let mut split = scenario();
        split.vertical = Some([0.0, 0.0, 1.0]);
        let p = Breakdown::new(js(&plain))
            .unwrap()
            .simulation(2)
            .unwrap()
            .simulate(0.0, 37.0, None)
            .unwrap();
        assert!(!js_sys::Reflect::has(&p, &"tilt_metrics".into()).unwrap());
        let parts = Array::new();
        parts.push(&p);
        let e = Breakdown::new(js(&split))
            .unwrap()
            .summarize(2, parts)
            .err()
            .unwrap();
        assert!(message(e).contains("lack tilt and heading"));
        let q = Breakdown::new(js(&split))
            .unwrap()
            .simulation(2)
            .unwrap()
            .simulate(0.0, 37.0, None)
            .unwrap();
        let parts = Array::new();
        parts.push(&q);
        let e = Breakdown::new(js(&plain))
            .unwrap()
            .summarize(2, parts)
            .err()
            .unwrap();
        assert!(message(e).contains("carry tilt and heading"));
    }

    /// The page's vertical is read as the CLI reads it; a bad one is an
    /// error at field `vertical`, as is a scenario's zero vertical at plan.
    #[wasm_bindgen_test]
    fn a_bad_vertical_is_an_error_at_its_field() {
        assert_eq!(parse_vertical(" -x ").unwrap(), vec![-1.0, 0.0, 0.0]);
        assert_eq!(
            parse_vertical("0, 0.5, 9.81").unwrap(),
            vec![0.0, 0.5, 9.81]
        );
        let field = |e: &JsValue| {
            js_sys::Reflect::get(e, &"field".into())
                .unwrap()
                .as_string()
        };
        for bad in ["up", "0,0", "0,0,0", "1,nan,0"] {
            let e = parse_vertical(bad).err().unwrap();
            assert_eq!(field(&e).as_deref(), Some("vertical"), "{bad}");
        }
        let mut sc = scenario();
        sc.vertical = Some([0.0; 3]);
        let e = plan(js(&sc)).err().unwrap();
        assert_eq!(field(&e).as_deref(), Some("vertical"));
    }

    /// A bad figure inside the scenario's spec is reported at its own field
    /// by plan() (the JS object read through the path tracker, then
    /// validation), so the page marks that control and not all of `noise`.
    #[wasm_bindgen_test]
    fn spec_errors_keep_their_path_through_plan() {
        for (noise, field) in [
            (
                serde_json::json!({"spec": {"noise_density": "5 furlongs"}}),
                "noise.spec.noise_density",
            ),
            (
                serde_json::json!({"spec": {"noise_density": "5 deg/h"}}),
                "noise.spec.noise_density",
            ),
            (
                serde_json::json!({"device": "opal-v2", "spec": {"full_scale": "1 deg"}}),
                "noise.spec.full_scale",
            ),
            (
                serde_json::json!({"device": "opal-v2", "calibration": "never"}),
                "noise.calibration",
            ),
        ] {
            let sc =
                serde_json::json!({"signal": {"constant": {"omega": [0, 0, 1]}}, "noise": noise});
            let e = plan(to_js(&sc).unwrap()).err().unwrap();
            let got = js_sys::Reflect::get(&e, &"field".into())
                .unwrap()
                .as_string();
            assert_eq!(got.as_deref(), Some(field), "{noise}: {}", message(e));
        }
    }

    /// An estimate from runs 0..r is the summary of a one-shot run of r
    /// runs (the same bits), and the final summary does not depend on it.
    #[wasm_bindgen_test]
    fn an_estimate_is_the_summary_of_its_first_runs() {
        let sc = scenario();
        let sim = Breakdown::new(js(&sc)).unwrap().simulation(2).unwrap();
        let parts = Array::new();
        parts.push(&sim.simulate(0.0, 12.0, None).unwrap());
        let got = estimated(&sc, 2, parts);
        let mut first = sc.breakdown().unwrap().swap_remove(2).1;
        first.runs = 12;
        assert_eq!(got, first.run().unwrap());
        assert_eq!(got.runs, 12);
        let parts = Array::new();
        parts.push(&sim.simulate(0.0, 38.0 - 1.0, None).unwrap());
        parts.push(&sim.simulate(0.0, 1.0, None).unwrap());
        assert!(
            Breakdown::new(js(&sc)).unwrap().estimate(2, parts).is_err(),
            "overlapping runs"
        );
    }

    /// Partial results that do not tile the runs are refused.
    #[wasm_bindgen_test]
    fn gaps_are_refused() {
        let sc = scenario();
        let sim = Breakdown::new(js(&sc)).unwrap().simulation(2).unwrap();
        let parts = Array::new();
        parts.push(&sim.simulate(0.0, 10.0, None).unwrap());
        parts.push(&sim.simulate(11.0, 37.0, None).unwrap());
        let e = Breakdown::new(js(&sc))
            .unwrap()
            .summarize(2, parts)
            .err()
            .unwrap();
        assert!(message(e).contains("do not tile"));
    }
}
