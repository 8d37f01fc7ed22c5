//! The answer a user reads (src/answer.rs, the warnings of src/sim/summary.rs,
//! presets' default calibration, Scenario::cost) against closed forms and
//! against the CLI that prints and writes it.

use crate::util::{assert_close, gyrodrift};
use gyrodrift::answer;
use gyrodrift::noise::NoiseKind;
use gyrodrift::scenario::Part;
use gyrodrift::{Scenario, Summary};
use serde_json::Value;

fn json(args: &[&str]) -> Value {
    let (ok, out, err) = gyrodrift(args);
    assert!(ok, "{err}");
    serde_json::from_str(&out).expect("one JSON object")
}

/// The uncalibrated MPU-6050 at rest (the issue's saw-tooth): a fixed bias
/// of 20 °/s on every axis, |b| = 20·√3 °/s, at ω = 0 turns the error about
/// one axis at a constant rate, so θ_k = tri(|b|·k·Δt) exactly, with
/// tri(φ) = the angle of φ folded into [0°, 180°]. Its RMS is far from
/// |b|·t's, and the warnings say θ passed 90° and wrapped at 180°.
#[test]
fn an_uncalibrated_offset_wraps_and_the_warnings_say_so() {
    let sc = Scenario::from_json(
        r#"{"signal": {"constant": {"omega": [0, 0, 0]}}, "duration": 60, "fs": 128,
            "noise": {"device": "mpu-6050", "calibration": "uncalibrated",
                      "spec": {"noise_density": "0 deg/s/rtHz", "sensitivity_tolerance": "0 %",
                               "cross_axis": "0 %"}}, "runs": 3}"#,
    )
    .unwrap();
    // Quantisation and saturation stay (16.4 LSB/(°/s), ±2000 °/s): 20 °/s is 328 LSB exactly.
    let s = sc.run().unwrap();
    assert_eq!(s.runs, 1, "nothing random is left");
    let rate = 20.0 * 3f64.sqrt(); // °/s
    let tri = |phi: f64| {
        let p = phi.rem_euclid(360.0);
        p.min(360.0 - p)
    };
    let n = 7680;
    let sum: f64 = (1..=n).map(|k| tri(rate * k as f64 / 128.0).powi(2)).sum();
    assert_close!(s.rms_deg.mean, (sum / n as f64).sqrt(), rel = 1e-9);
    assert_close!(s.final_deg.mean, tri(rate * 60.0), rel = 1e-9);
    assert!(s.max_deg.mean > 179.0);
    assert_eq!((s.runs_past_90_deg, s.runs_near_180_deg), (1, 1));
    assert_eq!(s.warnings.len(), 2);
    assert!(
        s.warnings[1].contains("RMS no longer measures drift"),
        "{:?}",
        s.warnings
    );
}

/// `simulate --breakdown --json`'s headline is answer::headline of its parts:
/// the median and p95 of the combined part's final θ, and shares that are
/// the types' mean squares (mean² + population variance, from the JSON).
#[test]
fn the_cli_headline_is_the_combined_final_error_and_mean_square_shares() {
    let v = json(&[
        "simulate",
        "--signal",
        "gait:lower-back",
        "--device",
        "opal-v2",
        "--runs",
        "40",
        "--duration",
        "20",
        "--breakdown",
        "--json",
        "--no-curve",
    ]);
    let h = &v["headline"];
    let combined = &v["parts"]["combined"]["final_deg"];
    assert_eq!(h["median_deg"], combined["p50"]);
    assert_eq!(h["p95_deg"], combined["p95"]);
    let ms = |k: &str| {
        let f = &v["parts"][k]["final_deg"];
        let (m, sd) = (f["mean"].as_f64().unwrap(), f["sd"].as_f64().unwrap());
        m * m + sd * sd * 39.0 / 40.0
    };
    let total = ms("rb") + ms("wn") + ms("bi");
    for s in h["shares"].as_array().unwrap() {
        let code = match s["kind"].as_str().unwrap() {
            "residual_bias" => "rb",
            "white_noise" => "wn",
            "bias_instability" => "bi",
            k => panic!("{k}"),
        };
        assert_close!(s["share"].as_f64().unwrap(), ms(code) / total, rel = 1e-12);
    }
    // The default calibration: the residual bias is drawn per run, σ = N/√5 s,
    // N = 0.009 °/s/√Hz (the Opal's two-sided density).
    let sigma = v["parts"]["rb"]["noise"]["residual_bias"]["per_run_sigma"][0]
        .as_f64()
        .unwrap();
    assert_close!(sigma, 0.009f64.to_radians() / 5f64.sqrt(), rel = 1e-15);
    let text = h["text"].as_str().unwrap();
    assert!(text.starts_with("After 20 s: typically "), "{text}");
}

/// `simulate --threshold-deg X` gives, per part, the first crossing of each
/// curve computed here from the curve in the same JSON (linear between
/// points, from θ = 0 at t = 0), and null where the curve stays below.
#[test]
fn threshold_crossings_in_the_json_follow_the_curve() {
    let v = json(&[
        "simulate",
        "--omega",
        "0.3,0.2,0.1",
        "--wn",
        "0.05",
        "--bi-step",
        "0.0005",
        "--runs",
        "50",
        "--duration",
        "30",
        "--breakdown",
        "--threshold-deg",
        "2",
        "--json",
    ]);
    let mut crossed = 0;
    for (kind, part) in v["parts"].as_object().unwrap() {
        let c = &part["curve"];
        let t: Vec<f64> = serde_json::from_value(c["t"].clone()).unwrap();
        for (series, key) in [
            ("mean_deg", "mean_s"),
            ("p50_deg", "median_s"),
            ("p95_deg", "p95_s"),
        ] {
            let y: Vec<f64> = serde_json::from_value(c[series].clone()).unwrap();
            let j = y.iter().position(|y| *y >= 2.0);
            let got = &part["threshold"][key];
            match j {
                None => assert!(got.is_null(), "{kind} {key}: {got}"),
                Some(j) => {
                    let (t0, y0) = if j == 0 {
                        (0.0, 0.0)
                    } else {
                        (t[j - 1], y[j - 1])
                    };
                    let want = t0 + (2.0 - y0) / (y[j] - y0) * (t[j] - t0);
                    assert_close!(got.as_f64().unwrap(), want, rel = 1e-12);
                    crossed += 1;
                }
            }
        }
        assert_eq!(part["threshold"]["threshold_deg"], 2.0);
    }
    assert!(crossed >= 3, "the test crosses somewhere ({crossed})");
    let (ok, _, err) = gyrodrift(&[
        "simulate",
        "--omega",
        "0,0,1",
        "--wn",
        "0.1",
        "--threshold-deg",
        "-1",
    ]);
    assert!(!ok && err.contains("--threshold-deg"), "{err}");
    // Through the library: the same numbers.
    let sc = Scenario::from_json(&v["scenario"].to_string()).unwrap();
    let (_, combined) = sc.breakdown().unwrap().pop().unwrap();
    let c = answer::crossings(&combined.run().unwrap().curve, 2.0).unwrap();
    assert_eq!(
        serde_json::to_value(c).unwrap(),
        v["parts"]["combined"]["threshold"]
    );
}

/// `spec --device` applies the default calibration and says so;
/// `--uncalibrated` keeps the zero-rate offset; figures far outside the
/// typical ranges are warned; a decimal comma is a decimal point.
#[test]
fn spec_states_the_calibration_and_warns_about_unusual_figures() {
    let v = json(&["spec", "--device", "mpu-6050", "--fs", "100", "--json"]);
    assert_eq!(v["calibration"], "bias_capture");
    let lines = v["conversion"]["lines"].as_array().unwrap();
    let line = |name: &str| {
        lines
            .iter()
            .find(|l| l["name"] == name)
            .map(|l| l["value"].as_f64().unwrap())
    };
    assert_eq!(line("bias capture"), Some(5.0));
    let (ok, out, _) = gyrodrift(&["spec", "--device", "mpu-6050"]);
    assert!(
        ok && out.contains("calibration: a 5 s bias capture at rest"),
        "{out}"
    );
    let v = json(&["spec", "--device", "mpu-6050", "--uncalibrated", "--json"]);
    assert_eq!(v["calibration"], "uncalibrated");
    assert_eq!(
        v["conversion"]["model"]["residual_bias"][0],
        20f64.to_radians()
    );
    let (ok, out, _) = gyrodrift(&["spec", "--nd", "5dps/rtHz"]);
    assert!(
        ok && out.contains("warning: noise_density: rate noise density of 5 °/s/√Hz is far above"),
        "{out}"
    );
    let a = json(&["spec", "--nd", "0,005dps/rtHz", "--json"]);
    let b = json(&["spec", "--nd", "0.005dps/rtHz", "--json"]);
    assert_eq!(a["conversion"]["model"], b["conversion"]["model"]);
    let (ok, _, err) = gyrodrift(&["spec", "--nd", "1,000mdps/rtHz"]);
    assert!(!ok && err.contains("thousands separator"), "{err}");
}

/// Scenario::cost of a scenario the CLI runs: its run-steps are the sum
/// over the JSON's parts of runs × samples.
#[test]
fn cost_counts_the_run_steps_the_cli_simulates() {
    let v = json(&[
        "simulate",
        "--signal",
        "gait:foot",
        "--rb",
        "0.001,0,0",
        "--wn",
        "0.02",
        "--runs",
        "9",
        "--duration",
        "5",
        "--breakdown",
        "--json",
        "--no-curve",
    ]);
    let steps: u64 = v["parts"]
        .as_object()
        .unwrap()
        .values()
        .map(|p| p["runs"].as_u64().unwrap() * p["samples"].as_u64().unwrap())
        .sum();
    let sc = Scenario::from_json(&v["scenario"].to_string()).unwrap();
    assert_eq!(sc.cost().unwrap().run_steps, steps);
}

/// The parts of `sc` simulated (each type alone, the measurement stage
/// alone, then combined) and their headline.
fn headline_of(sc: &Scenario) -> (Vec<(Part, Summary)>, answer::Headline) {
    let parts: Vec<_> = sc
        .breakdown()
        .unwrap()
        .into_iter()
        .map(|(k, s)| (k, s.run().unwrap()))
        .collect();
    let refs: Vec<_> = parts.iter().map(|(k, s)| (*k, s)).collect();
    let stage = sc
        .noise_model(parts[0].1.fs)
        .unwrap()
        .measurement_stage_names();
    let h = answer::headline(&refs, &stage).unwrap();
    (parts, h)
}

/// A misalignment M = diag(1, 1, 1 + ε) on ω = (0, 0, 1) rad/s measures
/// |ω̃| = 1 + ε about the same axis: alone, θ = ε·t exactly, so the stage's
/// final mean square is (ε·T)², and its share beside white noise is that
/// over the sum with white noise's. The sentence names the stage. The
/// shares rest on mean squares adding: the combined mean square is the
/// sum within Monte Carlo error (the white noise's error along ω adds to
/// ε·T; the cross term 2·ε·T·mean(θ_z) has SD 2·ε·T·(θ_WN,rms/√3)/√R ≈
/// 2.2 % of (ε·T)² here, θ_WN,rms ≈ √(3σ²Δt²N) = 0.44°, R = 400: 10 % is
/// 4.5 SD).
#[test]
fn a_misalignment_that_outweighs_white_noise_is_named_as_the_measurement_stage() {
    let eps: f64 = 1e-3;
    let sc = Scenario::from_json(&format!(
        r#"{{"signal": {{"constant": {{"omega": [0, 0, 1]}}}}, "duration": 20, "fs": 100,
            "runs": 400, "seed": 11, "noise": {{"white_noise": 0.01,
            "misalignment": [[1, 0, 0], [0, 1, 0], [0, 0, {}]]}}}}"#,
        1.0 + eps
    ))
    .unwrap();
    let want = (eps * 20.0).to_degrees().powi(2);
    let (parts, h) = headline_of(&sc);
    let codes: Vec<&str> = parts.iter().map(|(p, _)| p.code()).collect();
    assert_eq!(codes, ["wn", "ms", "combined"]);
    assert_eq!(parts[1].1.runs, 1, "the stage alone is deterministic");
    let st = h.measurement_stage.as_ref().expect("the model has a stage");
    assert_eq!(st.names, ["misalignment"]);
    assert_close!(st.mean_square_deg2, want, rel = 1e-9);
    let wn = &h.shares[0];
    assert_close!(st.share, want / (want + wn.mean_square_deg2), rel = 1e-12);
    assert_close!(st.share + wn.share, 1.0, rel = 1e-12);
    assert!(st.share > 0.8, "{st:?}");
    let f = &parts[2].1.final_deg;
    let combined = f.mean * f.mean + f.sd * f.sd * 399.0 / 400.0;
    let sum = want + wn.mean_square_deg2;
    assert!((combined - sum).abs() < 0.1 * want, "{combined} vs {sum}");
    assert!(
        h.text
            .contains("; mostly the measurement stage: misalignment ("),
        "{}",
        h.text
    );
    // The segments are the stage's share and the type's, largest first:
    // what the sentence names first is what a share bar shows first.
    let segs: Vec<(&str, f64)> = h
        .segments
        .iter()
        .map(|s| (s.part.code(), s.share))
        .collect();
    assert_eq!(segs, [("ms", st.share), ("wn", wn.share)]);
    assert_eq!(h.segments[0].kind, None);
    assert_eq!(h.segments[0].stage, ["misalignment"]);
    assert_eq!(h.segments[1].kind, Some(wn.kind));
}

/// Without a measurement stage nothing is added: the headline is the
/// types' shares alone (their sum is 1), with `measurement_stage` absent.
#[test]
fn without_a_measurement_stage_the_shares_are_the_types_alone() {
    let sc = Scenario::from_json(
        r#"{"signal": {"constant": {"omega": [0.3, 0.2, 0.1]}}, "duration": 10, "fs": 100,
            "runs": 64, "noise": {"white_noise": 0.05, "residual_bias": [0.001, 0, 0]}}"#,
    )
    .unwrap();
    let (_, h) = headline_of(&sc);
    assert!(h.measurement_stage.is_none());
    assert_close!(
        h.shares.iter().map(|s| s.share).sum::<f64>(),
        1.0,
        rel = 1e-12
    );
    let segs: Vec<(Option<NoiseKind>, f64)> =
        h.segments.iter().map(|s| (s.kind, s.share)).collect();
    let shares: Vec<(Option<NoiseKind>, f64)> =
        h.shares.iter().map(|s| (Some(s.kind), s.share)).collect();
    assert_eq!(
        segs, shares,
        "without a stage the segments are the types' shares"
    );
    assert!(h.segments.iter().all(|s| s.stage.is_empty()));
}

/// A ramp ω_z,k = c·(k+1), k = 0..N−1, through misalignment M = diag(1, 1,
/// g) passes a full scale FS on the samples with g·c·(k+1) > FS: N −
/// ⌊FS/(g·c)⌋ of them (closed form). Each part with the full scale counts
/// them and warns; the headline names the full scale only when the stage
/// part clips, since a range the movement never reaches adds nothing.
#[test]
fn the_full_scale_is_named_only_when_the_movement_passes_it() {
    use gyrodrift::noise::{NoiseModel, FULL_SCALE};
    use gyrodrift::signal::SignalSource;
    use nalgebra::Vector3;
    let (n, c, g) = (200usize, 0.01, 1.1);
    let omega: Vec<Vector3<f64>> = (0..n)
        .map(|k| Vector3::new(0.0, 0.0, c * (k + 1) as f64))
        .collect();
    let with_full_scale = |fs_rad: f64| Scenario {
        runs: 40,
        noise: NoiseModel {
            white_noise: Some(0.01.into()),
            misalignment: Some([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, g]]),
            full_scale: Some(fs_rad.into()),
            ..Default::default()
        }
        .into(),
        ..Scenario::new(SignalSource::Samples {
            fs: 100.0,
            omega: omega.clone(),
            stride_average: false,
        })
    };
    // Reached: 1.005 / (1.1 · 0.01) = 91.4, so samples k + 1 = 92..200 clip.
    let (parts, h) = headline_of(&with_full_scale(1.005));
    let want = (n - (1.005 / (g * c)).floor() as usize) as u64;
    assert_eq!(want, 109);
    for (p, s) in &parts {
        let expected = if p.kind().is_some() { None } else { Some(want) };
        assert_eq!(s.clipped_samples, expected, "{p:?}");
    }
    let ms = &parts[1].1;
    assert!(
        ms.warnings
            .iter()
            .any(|w| w.contains("beyond the full scale on 54.5 % of samples (109 of 200)")),
        "{:?}",
        ms.warnings
    );
    let st = h.measurement_stage.expect("a stage");
    assert_eq!(st.names, ["misalignment", FULL_SCALE]);
    // Never reached (largest measured rate 1.1 · 2 = 2.2 rad/s): counted as
    // 0, no warning, and not named.
    let (parts, h) = headline_of(&with_full_scale(2.25));
    assert_eq!(parts[1].1.clipped_samples, Some(0));
    assert!(parts.iter().all(|(_, s)| s.warnings.is_empty()));
    let st = h.measurement_stage.expect("a stage");
    assert_eq!(st.names, ["misalignment"]);
    assert!(!h.text.contains(FULL_SCALE), "{}", h.text);
}
