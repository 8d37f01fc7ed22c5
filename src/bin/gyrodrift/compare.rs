//! `gyrodrift compare`: several device presets on one movement. Each
//! device's entry is exactly what `simulate --device NAME --json` prints
//! for the same signal options (the same scenario, so the same bits),
//! with `device` in front; `ranking` orders the devices by the median and
//! by the p95 of the final θ and gives each its dominant error type (the
//! first of the headline's segments, [`gyrodrift::answer::Headline`]: each
//! type simulated alone, by mean-square share; `ms`, the measurement
//! stage, when misalignment, full scale and resolution alone outweigh
//! every type) and its datasheet conversion at the signal's rate.
//!
//! ```text
//! gyrodrift compare --devices mpu-6050,bmi270,adis16470 --signal gait:shank --json
//! ```

use crate::output;
use crate::signal_flags::SignalFlags;
use crate::simulate::simulate;
use anyhow::Result;
use gyrodrift::answer;
use gyrodrift::noise::presets;
use gyrodrift::scenario::Part;
use gyrodrift::sim::Summary;
use gyrodrift::Scenario;
use serde_json::{json, Value};

#[derive(clap::Args)]
pub struct CompareArgs {
    /// Device presets to compare, comma-separated (see `gyrodrift spec --list`).
    #[arg(long, value_name = "A,B,C", value_delimiter = ',', required = true)]
    devices: Vec<String>,
    /// The datasheets' zero-rate offsets as they are (no bias capture)
    /// [default: a 5 s bias capture at rest].
    #[arg(long)]
    uncalibrated: bool,
    #[command(flatten)]
    signal: SignalFlags,
    /// Duration of a synthetic signal (the time the devices are ranked at), s [default: 60];
    /// a recording runs its whole length.
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    duration: Option<f64>,
    #[command(flatten)]
    run: crate::args::RunArgs,
    /// Print one JSON object (degrees) instead of a table.
    #[arg(long)]
    json: bool,
    /// Leave the θ(t) curves out of the JSON output.
    #[arg(long)]
    no_curve: bool,
}

/// The scenario `simulate --device NAME` builds from the same options.
fn scenario(a: &CompareArgs, device: &str) -> Result<Scenario> {
    let mut sc = Scenario {
        noise: crate::args::device_input(device, a.uncalibrated)?,
        ..Scenario::new(a.signal.source()?)
    };
    sc.duration = a.duration;
    sc.fs = a.signal.scenario_fs();
    a.run.apply(&mut sc);
    sc.validate()?;
    Ok(sc)
}

/// One device: simulate's document, and its ranking entry.
fn device(a: &CompareArgs, name: &str) -> Result<(Value, Value)> {
    let sc = scenario(a, name)?;
    let s = simulate(&sc, a.run.threads, name)?;
    let parts = [(Part::Combined, sc.clone(), s.clone())];
    let results = output::Results {
        scenario: &sc,
        parts: &parts,
        threshold_deg: None,
    };
    let mut doc = serde_json::Map::new();
    doc.insert("device".into(), json!(name));
    if let Value::Object(m) = results.summary_doc(!a.no_curve) {
        doc.extend(m);
    }
    let mut alone: Vec<(Part, Summary)> = Vec::new();
    for (p, part) in sc.breakdown()? {
        if p != Part::Combined {
            alone.push((p, simulate(&part, a.run.threads, p.code())?));
        }
    }
    let mut refs: Vec<(Part, &Summary)> = alone.iter().map(|(k, s)| (*k, s)).collect();
    refs.push((Part::Combined, &s));
    let fs = sc.build_signal()?.fs();
    let stage = sc.noise_model(fs)?.measurement_stage_names();
    let h = answer::headline(&refs, &stage);
    let dominant = h
        .as_ref()
        .and_then(|h| h.segments.first())
        .map(|s| s.part.code());
    let shares = h.as_ref().map(|h| h.shares.clone()).unwrap_or_default();
    let measurement_stage = h.and_then(|h| h.measurement_stage);
    let conversion = sc.noise.spec()?.map(|spec| spec.convert(fs)).transpose()?;
    let entry = json!({
        "device": name,
        "name": presets::get(name)?.name,
        "median_deg": s.final_deg.p50,
        "p95_deg": s.final_deg.p95,
        "dominant": dominant,
        "shares": shares,
        "measurement_stage": measurement_stage,
        "conversion": conversion,
    });
    Ok((Value::Object(doc), entry))
}

/// The entries sorted by `key` (ascending), each with its 1-based rank.
fn ranked(entries: &[Value], key: &str) -> Vec<Value> {
    let mut v: Vec<&Value> = entries.iter().collect();
    v.sort_by(|a, b| {
        a[key]
            .as_f64()
            .unwrap_or(f64::NAN)
            .total_cmp(&b[key].as_f64().unwrap_or(f64::NAN))
    });
    v.iter().map(|e| e["device"].clone()).collect()
}

pub fn main(a: CompareArgs) -> Result<()> {
    a.signal.warn_unused_duration(a.duration);
    let mut docs = Vec::new();
    let mut entries = Vec::new();
    for name in &a.devices {
        let (doc, entry) = device(&a, name)?;
        docs.push(doc);
        entries.push(entry);
    }
    let by_median = ranked(&entries, "median_deg");
    let by_p95 = ranked(&entries, "p95_deg");
    if a.json {
        let v = json!({
            "devices": docs,
            "ranking": {"by_median": by_median, "by_p95": by_p95, "devices": entries,
                        "units": {"median_deg": "°", "p95_deg": "°", "shares": "fraction of the mean-square final θ"}},
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    let duration = docs[0]["duration"].as_f64().unwrap_or_default();
    println!("final θ after {duration} s, ranked by median (p95 beside it)");
    println!(
        "{:<4} {:<18} {:>12} {:>12}  {:<20}  not simulated (no datasheet figure)",
        "rank", "device", "median (°)", "p95 (°)", "dominant error type"
    );
    for (i, d) in by_median.iter().enumerate() {
        let e = entries
            .iter()
            .find(|e| e["device"] == *d)
            .expect("ranked from the entries");
        let dominant = e["dominant"]
            .as_str()
            .and_then(Part::from_code)
            .map_or("none", Part::name);
        println!(
            "{:<4} {:<18} {:>12.4} {:>12.4}  {:<20}  {}",
            i + 1,
            d.as_str().unwrap_or_default(),
            e["median_deg"].as_f64().unwrap_or(f64::NAN),
            e["p95_deg"].as_f64().unwrap_or(f64::NAN),
            dominant,
            not_simulated(e)
        );
    }
    let p95: Vec<&str> = by_p95.iter().filter_map(|d| d.as_str()).collect();
    println!("by p95: {}", p95.join(" < "));
    println!(
        "a device is simulated without the errors its datasheet gives no figure for: \
         its θ is a lower bound beside a device that has them"
    );
    Ok(())
}

/// An entry's errors not simulated for want of a datasheet figure, in words.
fn not_simulated(entry: &Value) -> String {
    let names: Vec<&str> = entry["conversion"]["not_simulated"]
        .as_array()
        .map(|a| a.iter().filter_map(Value::as_str).collect())
        .unwrap_or_default();
    if names.is_empty() {
        "—".into()
    } else {
        names.join(", ")
    }
}
