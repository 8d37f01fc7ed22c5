//! Fuzz target for the scenario JSON and the unit parser: any text must
//! give a scenario or an error — never a panic — and every accepted
//! scenario must simulate to finite statistics (or be refused with an
//! error naming the parameter): no silent NaN, no `null` in the output.
//! The text is also read as a datasheet quantity (`0.005 deg/s/rtHz`).
//! Run: bash scripts/fuzz.sh scenario 1800 (installs cargo-fuzz if missing).
#![no_main]

use gyrodrift::noise::units::{parse, Dimension};
use gyrodrift::signal::SignalSource;
use gyrodrift::sim::Stats;
use gyrodrift::Scenario;
use libfuzzer_sys::fuzz_target;

/// Most run-steps simulated per input (keeps each input fast).
const BUDGET: u64 = 200_000;

fn finite(s: &Stats, what: &str) {
    for (name, v) in [
        ("mean", s.mean),
        ("sd", s.sd),
        ("min", s.min),
        ("max", s.max),
        ("p5", s.p5),
        ("p50", s.p50),
        ("p95", s.p95),
    ] {
        assert!((0.0..=180.0).contains(&v), "{what}.{name} = {v}°");
    }
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let _ = parse(text, &Dimension::ALL);
    let Ok(mut sc) = Scenario::from_json(text) else {
        return;
    };
    if matches!(sc.signal, SignalSource::Csv { .. }) {
        return; // reads a file: the importer has its own target
    }
    sc.runs = sc.runs.min(4);
    let Ok(signal) = sc.build_signal() else {
        return;
    };
    if (signal.len() as u64) * sc.runs > BUDGET {
        return;
    }
    let Ok(parts) = sc.breakdown() else {
        return;
    };
    for (_, part) in parts {
        let Ok(s) = part.run() else {
            continue;
        };
        finite(&s.rms_deg, "rms_deg");
        finite(&s.final_deg, "final_deg");
        finite(&s.max_deg, "max_deg");
        for v in s
            .curve
            .mean_deg
            .iter()
            .chain(&s.curve.p5_deg)
            .chain(&s.curve.p95_deg)
        {
            assert!(v.is_finite(), "curve value {v}");
        }
    }
});
