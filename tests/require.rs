//! `gyrodrift require` and `gyrodrift compare` (issue 15, points 1–2):
//! the inverse search against closed forms on constant signals, and the
//! comparison against separate `simulate --device` runs, bit for bit.
//!
//! Deterministic types (a fixed residual bias parallel to ω, the scale
//! factor) run once per evaluation and must hit their closed forms to
//! 1e-6 relative. The random types are checked against the small-angle
//! closed form of their 95 % quantile with a tolerance of 4 standard
//! errors of a Monte Carlo quantile (stated in each test).

use crate::util::{assert_close, gyrodrift};
use serde_json::Value;

fn json(args: &[&str]) -> Value {
    let (ok, out, err) = gyrodrift(args);
    assert!(ok, "gyrodrift {args:?} failed: {err}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("{e}: {out}"))
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// q95 of χ with 3 degrees of freedom: √(χ²₃(0.95)) = √7.814728 (scipy.stats.chi2.ppf(0.95, 3)).
const CHI3_Q95: f64 = 2.795_483_0;

/// Relative standard error of a sample 95 % quantile of χ₃ over `runs`
/// runs: √(q(1−q)/R) / (pdf(x_q)·x_q), pdf(x) = √(2/π) x² e^{−x²/2}.
fn chi3_q95_rel_se(runs: f64) -> f64 {
    let x = CHI3_Q95;
    let pdf = (2.0 / std::f64::consts::PI).sqrt() * x * x * (-x * x / 2.0).exp();
    (0.95f64 * 0.05 / runs).sqrt() / (pdf * x)
}

#[test]
fn fixed_residual_bias_parallel_to_omega_meets_theta_equals_b_t() {
    // θ(t) = |b|·t for b ∥ ω: |b| = 5° / 10 s
    let v = json(&[
        "require",
        "--target-deg",
        "5",
        "--at",
        "10",
        "--omega",
        "0.3,-0.4,1.2",
        "--kinds",
        "rb",
        "--rb-direction",
        "0.6,-0.8,2.4",
        "--json",
    ]);
    let rb = &v["kinds"]["rb"];
    let closed = 5f64.to_radians() / 10.0;
    assert_close!(f(&rb["level"]), closed, rel = 1e-6);
    assert_eq!(rb["unit"], "rad/s");
    assert_eq!(rb["runs"], 1);
    assert!(f(&rb["interval"][0]) <= f(&rb["level"]) && f(&rb["level"]) <= f(&rb["interval"][1]));
    assert_close!(f(&rb["interval"][1]), f(&rb["interval"][0]), rel = 1e-6);
    assert_close!(
        f(&rb["datasheet"]["residual_bias"]["value"]),
        0.5,
        rel = 1e-6
    ); // °/s
    assert_eq!(rb["datasheet"]["residual_bias"]["unit"], "°/s");
}

#[test]
fn scale_factor_meets_theta_equals_s_omega_t() {
    // θ(t) = s·|ω|·t: s = 5° / (1.3 rad/s · 10 s)
    let v = json(&[
        "require",
        "--target-deg",
        "5",
        "--at",
        "10",
        "--omega",
        "0.3,-0.4,1.2",
        "--kinds",
        "sf",
        "--json",
    ]);
    let sf = &v["kinds"]["sf"];
    let closed = 5f64.to_radians() / (1.3 * 10.0);
    assert_close!(f(&sf["level"]), closed, rel = 1e-6);
    assert_close!(
        f(&sf["datasheet"]["sensitivity_error"]["value"]),
        100.0 * closed,
        rel = 1e-6
    );
    assert_eq!(sf["datasheet"]["sensitivity_error"]["unit"], "%");
}

#[test]
fn rms_metric_of_a_fixed_bias_meets_the_linear_rms() {
    // θ_k = |b|·k·Δt, RMS over k = 1..N = |b|·Δt·√((N+1)(2N+1)/6)
    let v = json(&[
        "require",
        "--target-deg",
        "2",
        "--at",
        "20",
        "--fs",
        "50",
        "--omega",
        "0,0,0",
        "--kinds",
        "rb",
        "--rb-direction",
        "1,0,0",
        "--metric",
        "rms",
        "--json",
    ]);
    let closed = 2f64.to_radians() / crate::util::linear_rms(1.0, 1000, 50.0);
    assert_close!(f(&v["kinds"]["rb"]["level"]), closed, rel = 1e-6);
}

#[test]
fn white_noise_q95_meets_the_chi3_closed_form() {
    // small angle at ω = 0: θ_k = σΔt·|Σ n_j| = σΔt√k·χ₃, so q95(θ_k) = 2.7955·σΔt√k and
    // σ = 5° / (2.7955·Δt·√k). With R = 2000 runs the sample q95 has a relative standard
    // error of 1.4 % (chi3_q95_rel_se); the tolerance is 4 of them (5.6 %). The small-angle
    // approximation is good to ~θ²/6 ≈ 0.13 % at 5°.
    let runs = 2000.0;
    let v = json(&[
        "require",
        "--target-deg",
        "5",
        "--at",
        "60",
        "--fs",
        "50",
        "--omega",
        "0,0,0",
        "--kinds",
        "wn",
        "--runs",
        "2000",
        "--quantile",
        "0.95",
        "--metric",
        "final",
        "--json",
    ]);
    let wn = &v["kinds"]["wn"];
    let (dt, k) = (1.0 / 50.0, 3000.0f64);
    let closed = 5f64.to_radians() / (CHI3_Q95 * dt * k.sqrt());
    let se = chi3_q95_rel_se(runs);
    assert!((0.013..0.015).contains(&se), "{se}");
    assert_close!(f(&wn["level"]), closed, rel = 4.0 * se);
    let (lo, hi) = (f(&wn["interval"][0]), f(&wn["interval"][1]));
    assert!(lo < closed && closed < hi, "{lo} … {hi} misses {closed}");
    // the interval is the quantile's 95 % interval: ±1.96 SE, within a factor 2
    let half = (hi / lo).ln() / 2.0;
    assert!(
        half > 0.5 * 1.96 * se && half < 2.0 * 1.96 * se,
        "{half} vs {se}"
    );
    // datasheet: ND = σ/√fs in °/s/√Hz, ARW = 60·ND (two-sided) in °/√h
    let nd = f(&wn["level"]).to_degrees() / 50f64.sqrt();
    assert_close!(
        f(&wn["datasheet"]["noise_density"]["value"]),
        nd,
        rel = 1e-12
    );
    assert_close!(
        f(&wn["datasheet"]["angle_random_walk"]["value"]),
        60.0 * nd,
        rel = 1e-12
    );
}

#[test]
fn rate_random_walk_q95_meets_its_closed_form() {
    // at ω = 0 the angle is ∫ b dt with b a random walk of coefficient K: per axis a
    // normal of variance K²t³/3 (the discrete sum differs by < 0.1 % at 3000 samples),
    // so q95(θ) = 2.7955·K·√(t³/3). Tolerance 4 standard errors of the q95 (5.6 %).
    let v = json(&[
        "require",
        "--target-deg",
        "5",
        "--at",
        "60",
        "--fs",
        "50",
        "--omega",
        "0,0,0",
        "--kinds",
        "bi",
        "--bi-form",
        "rrw",
        "--runs",
        "2000",
        "--json",
    ]);
    let bi = &v["kinds"]["bi"];
    let closed = 5f64.to_radians() / (CHI3_Q95 * (60f64.powi(3) / 3.0).sqrt());
    assert_close!(f(&bi["level"]), closed, rel = 4.0 * chi3_q95_rel_se(2000.0));
    assert_eq!(bi["unit"], "rad/s/√s");
    // K in °/h/√h: rad/s/√s × (180/π) × 3600 × 60
    let k = f(&bi["level"]).to_degrees() * 3600.0 * 60.0;
    assert_close!(
        f(&bi["datasheet"]["rate_random_walk"]["value"]),
        k,
        rel = 1e-12
    );
}

#[test]
fn drawn_residual_bias_gives_the_capture_time_for_a_noise_density() {
    // σ_rb = N/√T (the spec's bias-capture rule), so T = (N/σ_rb)²
    let v = json(&[
        "require",
        "--target-deg",
        "5",
        "--at",
        "30",
        "--omega",
        "0,0,1",
        "--kinds",
        "rb",
        "--nd",
        "0.005dps/rtHz",
        "--runs",
        "300",
        "--json",
    ]);
    let rb = &v["kinds"]["rb"];
    let n = 0.005f64.to_radians();
    let t = (n / f(&rb["level"])).powi(2);
    assert_close!(
        f(&rb["datasheet"]["bias_capture_time"]["value"]),
        t,
        rel = 1e-12
    );
    assert_close!(
        f(&rb["datasheet"]["residual_bias_sigma"]["value"]),
        f(&rb["level"]).to_degrees(),
        rel = 1e-12
    );
    assert!(rb["knob"] == "residual_bias_drawn", "{}", rb["knob"]);
}

#[test]
fn device_advice_names_the_type_furthest_beyond_its_requirement() {
    let v = json(&[
        "require",
        "--target-deg",
        "1",
        "--at",
        "20",
        "--signal",
        "gait:shank",
        "--device",
        "bmi270",
        "--runs",
        "200",
        "--json",
    ]);
    let adv = &v["device"]["advice"];
    let kinds = adv["kinds"].as_array().unwrap();
    assert_eq!(kinds.len(), 4);
    for k in kinds {
        let code = match k["kind"].as_str().unwrap() {
            "white_noise" => "wn",
            "scale_factor" => "sf",
            "residual_bias" => "rb",
            _ => "bi",
        };
        let req = f(&v["kinds"][code]["level"]);
        assert_eq!(f(&k["required_level"]), req);
        if let Some(d) = k["device_level"].as_f64() {
            assert_eq!(f(&k["factor"]), d / req);
        }
    }
    let meets = adv["meets"].as_bool().unwrap();
    assert_eq!(meets, f(&adv["value_deg"]) <= 1.0);
    if !meets {
        let worst = kinds
            .iter()
            .filter_map(|k| k["factor"].as_f64().map(|x| (x, &k["kind"])))
            .max_by(|a, b| a.0.total_cmp(&b.0))
            .unwrap();
        if worst.0 > 1.0 {
            assert_eq!(&adv["improve_first"], worst.1);
            assert_eq!(f(&adv["improve_by"]), worst.0);
        }
    }
}

#[test]
fn require_errors_name_its_flags() {
    let (ok, _, err) = gyrodrift(&[
        "require",
        "--target-deg",
        "5",
        "--at",
        "10",
        "--omega",
        "0,0,1",
        "--quantile",
        "1.5",
    ]);
    assert!(!ok && err.contains("--quantile"), "{err}");
    let (ok, _, err) = gyrodrift(&[
        "require",
        "--target-deg",
        "-1",
        "--at",
        "10",
        "--omega",
        "0,0,1",
    ]);
    assert!(!ok && err.contains("--target-deg"), "{err}");
    let (ok, _, err) = gyrodrift(&[
        "require",
        "--target-deg",
        "5",
        "--at",
        "10",
        "--omega",
        "0,0,1",
        "--kinds",
        "xx",
    ]);
    assert!(
        !ok && err.contains("--kinds") && err.contains("wn, bi, sf, rb"),
        "{err}"
    );
    // a scale factor cannot move a gyro at rest: the target is met at any level
    let (ok, _, err) = gyrodrift(&[
        "require",
        "--target-deg",
        "5",
        "--at",
        "10",
        "--omega",
        "0,0,0",
        "--kinds",
        "sf",
    ]);
    assert!(
        !ok && err.contains("--target-deg") && err.contains("never reaches it"),
        "{err}"
    );
}

#[test]
fn compare_equals_separate_simulate_device_runs_bit_for_bit() {
    let devices = ["mpu-6050", "bmi270", "adis16470"];
    let common = [
        "--signal",
        "gait:shank",
        "--duration",
        "10",
        "--runs",
        "60",
        "--seed",
        "7",
        "--json",
    ];
    let mut args = vec!["compare", "--devices", "mpu-6050,bmi270,adis16470"];
    args.extend(common);
    let cmp = json(&args);
    let docs = cmp["devices"].as_array().unwrap();
    assert_eq!(docs.len(), 3);
    for (doc, name) in docs.iter().zip(devices) {
        let mut args = vec!["simulate", "--device", name];
        args.extend(common);
        let sim = json(&args);
        let mut doc = doc.clone();
        assert_eq!(doc.as_object_mut().unwrap().remove("device").unwrap(), name);
        // serde_json reads floats exactly (float_roundtrip): equal Values are equal bits
        assert!(doc == sim, "{name}: compare differs from simulate --device");
    }
    // the rankings order the devices by the median and the p95 of the final θ
    let entries = cmp["ranking"]["devices"].as_array().unwrap();
    for (key, order) in [("median_deg", "by_median"), ("p95_deg", "by_p95")] {
        let ranked: Vec<f64> = cmp["ranking"][order]
            .as_array()
            .unwrap()
            .iter()
            .map(|d| f(&entries.iter().find(|e| e["device"] == *d).unwrap()[key]))
            .collect();
        assert!(
            ranked.windows(2).all(|w| w[0] <= w[1]),
            "{order}: {ranked:?}"
        );
    }
    for (e, doc) in entries.iter().zip(docs) {
        assert_eq!(f(&e["median_deg"]), f(&doc["final_deg"]["p50"]));
        assert_eq!(f(&e["p95_deg"]), f(&doc["final_deg"]["p95"]));
        // the dominant part is the largest share: a type's, or the measurement stage's (`ms`)
        let top = &e["shares"][0];
        let stage = e["measurement_stage"]["share"].as_f64();
        let want = if stage.is_some_and(|s| s > f(&top["share"])) {
            Some("ms")
        } else {
            top["kind"].as_str().map(|k| match k {
                "white_noise" => "wn",
                "scale_factor" => "sf",
                "residual_bias" => "rb",
                _ => "bi",
            })
        };
        assert_eq!(e["dominant"].as_str(), want, "{}", e["device"]);
        if e["device"] == "mpu-6050" {
            // its 2 % cross-axis sensitivity on the shank outweighs every type alone
            assert_eq!(want, Some("ms"));
        }
        assert!(e["conversion"]["lines"]
            .as_array()
            .is_some_and(|l| !l.is_empty()));
    }
}

#[test]
fn a_recording_is_cut_to_the_target_time() {
    // the recording lasts longer than --at: the search runs on its first --at seconds;
    // a time beyond the recording is refused at --at
    let v = json(&[
        "require",
        "--target-deg",
        "0.5",
        "--at",
        "0.5",
        "--csv",
        "tests/fixtures/csv/ipol_xsens.txt",
        "--kinds",
        "sf",
        "--json",
    ]);
    assert_eq!(f(&v["duration"]), 0.5);
    assert_eq!(f(&v["fs"]), 100.0);
    let (ok, _, err) = gyrodrift(&[
        "require",
        "--target-deg",
        "5",
        "--at",
        "1e6",
        "--csv",
        "tests/fixtures/csv/ipol_xsens.txt",
        "--kinds",
        "sf",
    ]);
    assert!(
        !ok && err.contains("--at") && err.contains("beyond the signal"),
        "{err}"
    );
}

/// The page's worker runs each evaluation serially on one thread, the CLI
/// on threads: `search` and `device_advice` must give the same bits either
/// way (a run's numbers depend on (seed, run) only), so the page equals the
/// CLI. A gait (random types drawn per run) and a device with all four types.
#[test]
fn serial_and_threaded_requirements_and_advice_are_the_same_bits() {
    use gyrodrift::require::{self, Knob, Metric, Target};
    use gyrodrift::signal::SignalSource;
    use gyrodrift::sim::{parallel, Prepared, RunSet};
    use gyrodrift::{NoiseInput, Scenario};
    use std::sync::atomic::AtomicU64;
    let sc = Scenario {
        duration: Some(20.0),
        fs: Some(50.0),
        runs: 40,
        seed: 3,
        ..Scenario::new(SignalSource::Gait {
            model: "shank".into(),
        })
    };
    let target = Target {
        deg: 5.0,
        at: 8.0,
        quantile: 0.9,
        metric: Metric::Final,
    };
    let (plain, signal) = require::movement(&sc, target.at).unwrap();
    assert_eq!(signal.len(), 400, "the movement lasts the target's time");
    let mut serial =
        |p: &Prepared, n: u64| -> gyrodrift::Result<RunSet> { Ok(p.simulate(0..n, &mut |_| {})) };
    let mut threaded = |p: &Prepared, n: u64| parallel::simulate(p, 0..n, 3, &AtomicU64::new(0));
    let knobs = [
        Knob::WhiteNoise,
        Knob::GaussMarkov { tau: 100.0 },
        Knob::ScaleFactor,
    ];
    let mut reqs = Vec::new();
    for knob in &knobs {
        let a =
            require::search(&signal, knob, &target, plain.runs, plain.seed, &mut serial).unwrap();
        let b = require::search(
            &signal,
            knob,
            &target,
            plain.runs,
            plain.seed,
            &mut threaded,
        )
        .unwrap();
        assert_eq!(a, b, "{knob:?}");
        reqs.push(a);
    }
    let device = Scenario {
        noise: NoiseInput::Device {
            device: "mpu-6050".into(),
            spec: None,
            calibration: Default::default(),
        },
        ..plain.clone()
    };
    let a = require::device_advice(&device, &signal, &reqs, &target, &mut serial).unwrap();
    let b = require::device_advice(&device, &signal, &reqs, &target, &mut threaded).unwrap();
    assert_eq!(a, b);
    // The shares are fractions summing to 1 over the types present.
    let total: f64 = a.kinds.iter().map(|k| k.share).sum();
    assert!(
        a.kinds.iter().all(|k| (0.0..=1.0).contains(&k.share)),
        "{a:?}"
    );
    assert!(total <= 1.0 + 1e-12, "{total}");
    // The advice reads the breakdown's combined and `ms` parts in the
    // target's terms: the same runs as evaluating the device's model and
    // its stage alone, so the same bits (the MPU-6050 has a cross-axis
    // figure, so both paths are compared).
    let model = device.noise_model(signal.fs()).unwrap();
    let stage = model.measurement_stage();
    assert!(stage.has_measurement_stage());
    let e = require::evaluate(
        &signal,
        &model,
        &target,
        plain.runs,
        plain.seed,
        &mut serial,
    );
    let e = e.unwrap();
    assert_eq!(
        [
            a.value_deg,
            a.value_interval_deg[0],
            a.value_interval_deg[1]
        ],
        e
    );
    let m = require::evaluate(&signal, &stage, &target, 1, plain.seed, &mut serial).unwrap();
    assert_eq!(a.measurement_deg, Some(m[0]));
}
