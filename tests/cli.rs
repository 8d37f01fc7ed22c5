//! The `gyrodrift` binary: the acceptance commands of issue 2, error
//! reporting and units in `--help`.

use crate::util::{self, assert_close, gyrodrift};

fn json(args: &[&str]) -> serde_json::Value {
    let (ok, out, err) = gyrodrift(args);
    assert!(ok, "{err}");
    serde_json::from_str(&out).expect("one JSON object")
}

#[test]
fn residual_bias_at_rest_reports_the_paper_value() {
    let v = json(&[
        "simulate",
        "--omega",
        "0,0,0",
        "--rb",
        "0.0023094011,0.0023094011,0.0023094011",
        "--duration",
        "60",
        "--fs",
        "128",
        "--json",
    ]);
    let rms = v["rms_deg"]["mean"].as_f64().unwrap();
    assert_eq!(format!("{rms:.4}"), "7.9399");
    for key in ["rms_deg", "final_deg", "max_deg"] {
        for stat in ["mean", "sd", "min", "max", "p5", "p50", "p95"] {
            assert!(v[key][stat].is_f64(), "{key}.{stat}");
        }
    }
    assert_eq!(v["runs"], 1);
    assert_eq!(v["samples"], 7680);
}

#[test]
fn thread_count_does_not_change_the_output() {
    let base = [
        "simulate",
        "--omega",
        "0.3,0.2,0.1",
        "--wn",
        "0.05",
        "--runs",
        "500",
        "--seed",
        "1",
        "--json",
    ];
    let (ok1, one, _) = gyrodrift(&[&base[..], &["--threads", "1"]].concat());
    let (ok2, two, _) = gyrodrift(&[&base[..], &["--threads", "2"]].concat());
    assert!(ok1 && ok2);
    assert_eq!(one, two, "byte-identical JSON for 1 and 2 threads");
    let v: serde_json::Value = serde_json::from_str(&one).unwrap();
    assert_eq!(v["runs"], 500);
    // And it is random: runs differ.
    assert!(v["rms_deg"]["sd"].as_f64().unwrap() > 0.0);
}

#[test]
fn scenario_file_and_flags_agree() {
    let dir = std::env::temp_dir().join(format!("gyrodrift-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let flags = [
        "simulate",
        "--omega",
        "0.1,-0.5,0.2",
        "--sf",
        "0.01",
        "--wn",
        "0.02",
        "--bi-gm",
        "0.001,30",
        "--runs",
        "40",
        "--seed",
        "9",
        "--duration",
        "20",
    ];
    let (ok, sc, _) = gyrodrift(&[&flags[..], &["--print-scenario"]].concat());
    assert!(ok);
    let path = dir.join("s.json");
    std::fs::write(&path, sc).unwrap();
    let a = json(&[&flags[..], &["--json"]].concat());
    let b = json(&["simulate", "--scenario", path.to_str().unwrap(), "--json"]);
    assert_eq!(a, b);
    // --breakdown: each type alone, then combined, each with its own numbers.
    let v = json(&[
        "simulate",
        "--scenario",
        path.to_str().unwrap(),
        "--breakdown",
        "--json",
        "--no-curve",
    ]);
    let parts = v["parts"].as_object().unwrap();
    let keys: Vec<&str> = parts.keys().map(|k| k.as_str()).collect();
    for k in ["sf", "wn", "bi", "combined"] {
        assert!(keys.contains(&k), "{keys:?}");
    }
    assert_eq!(parts["combined"]["rms_deg"], a["rms_deg"]);
    assert_eq!(parts["sf"]["runs"], 1);
}

#[test]
fn bad_input_is_an_error_that_names_the_parameter() {
    for (args, needle) in [
        (
            vec!["simulate", "--omega", "0,0,0", "--wn", "-0.1"],
            "white_noise",
        ),
        (
            vec!["simulate", "--omega", "0,0,0", "--bi-gm", "0.1,0"],
            "tau",
        ),
        (vec!["simulate", "--omega", "0,0,0", "--fs", "0"], "fs"),
        (
            vec!["simulate", "--omega", "0,0", "--wn", "0.1"],
            "three numbers",
        ),
        (vec!["simulate", "--omega", "0,0,x"], "not a number"),
        (
            vec!["simulate", "--omega", "0,0,0", "--runs", "0", "--wn", "0.1"],
            "runs",
        ),
        (vec!["simulate", "--wn", "0.1"], "--omega"),
        (
            vec!["simulate", "--scenario", "/nonexistent/s.json"],
            "cannot read",
        ),
    ] {
        let (ok, _, err) = gyrodrift(&args);
        assert!(!ok, "{args:?} should fail");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

#[test]
fn help_states_every_unit() {
    let (_, help, _) = gyrodrift(&["simulate", "--help"]);
    for unit in [
        "rad/s",
        "rad/s/√s",
        "Hz",
        "fraction",
        "per-sample",
        "degrees",
        "τ (s)",
        "s [default: 60]",
    ] {
        assert!(help.contains(unit), "--help lacks `{unit}`:\n{help}");
    }
}

#[test]
fn table_output_has_units() {
    let (_, text, _) = gyrodrift(&["simulate", "--omega", "0,0,1", "--sf", "0.025"]);
    assert!(
        text.contains("degrees") && text.contains("rad/s") && text.contains("Hz"),
        "{text}"
    );
    assert!(text.contains("49.62"), "{text}");
}

#[test]
fn an_input_that_cannot_stay_finite_is_refused_naming_the_parameter_and_its_limit() {
    // The issue's case: white noise 1e300 rad/s gave null statistics.
    let dir = std::env::temp_dir().join(format!("gyrodrift-finite-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("huge.json");
    std::fs::write(
        &path,
        r#"{"signal": {"constant": {"omega": [0.3, 0.2, 0.1]}}, "duration": 10, "fs": 128,
            "noise": {"white_noise": 1e300}, "runs": 8}"#,
    )
    .unwrap();
    let (ok, out, err) = gyrodrift(&["simulate", "--scenario", path.to_str().unwrap(), "--json"]);
    assert!(!ok, "refused, not {out}");
    assert!(err.contains("white_noise") && err.contains("1e6"), "{err}");
    // Each rate-like parameter has its limit; at the limit the statistics are finite.
    let base = r#""signal": {"constant": {"omega": [0.3, 0.2, 0.1]}}, "duration": 2, "fs": 128, "runs": 4"#;
    for (noise, field) in [
        (r#"{"white_noise": 1e300}"#, "white_noise[0]"),
        (r#"{"residual_bias": [1e300, 0, 0]}"#, "residual_bias.x"),
        (
            r#"{"residual_bias": {"per_run_sigma": 1e7}}"#,
            "residual_bias.per_run_sigma[0]",
        ),
        (r#"{"scale_factor": 1e300}"#, "scale_factor[0]"),
        (
            r#"{"bias_instability": {"random_walk": {"step": 1e300}}}"#,
            "bias_instability.random_walk.step[0]",
        ),
        (
            r#"{"bias_instability": {"gauss_markov": {"sigma": 1e300, "tau": 1}}}"#,
            "bias_instability.gauss_markov.sigma[0]",
        ),
        (
            r#"{"misalignment": [[1e300, 0, 0], [0, 1, 0], [0, 0, 1]]}"#,
            "misalignment[0][0]",
        ),
        (r#"{"resolution": 1e-300}"#, "resolution[0]"),
        (r#"{"full_scale": 1e300}"#, "full_scale[0]"),
    ] {
        let sc = gyrodrift::Scenario::from_json(&format!(r#"{{{base}, "noise": {noise}}}"#));
        let e = sc.and_then(|s| s.run()).unwrap_err();
        // A noise parameter's error names its path in the scenario.
        let path = format!("noise.{field}");
        assert_eq!(e.field.as_deref(), Some(path.as_str()), "{noise}: {e}");
    }
    for text in [
        r#"{"signal": {"constant": {"omega": [1e300, 0, 0]}}, "noise": {"white_noise": 0.1}}"#,
        r#"{"signal": {"constant": {"omega": [0, 0, 1]}}, "fs": 1e-300, "duration": 1e300, "noise": {"white_noise": 0.1}}"#,
    ] {
        let e = gyrodrift::Scenario::from_json(text)
            .and_then(|s| s.run())
            .unwrap_err();
        assert!(e.field.is_some(), "{text}: {e}");
    }
    let at_limit = format!(
        r#"{{{base}, "noise": {{"white_noise": 1e6, "residual_bias": [1e6, 1e6, 1e6], "scale_factor": 1000,
             "bias_instability": {{"random_walk": {{"step": 1e6}}}}}}}}"#
    );
    let s = gyrodrift::Scenario::from_json(&at_limit)
        .unwrap()
        .run()
        .unwrap();
    for st in [&s.rms_deg, &s.final_deg, &s.max_deg] {
        assert!(
            st.mean.is_finite() && st.sd.is_finite() && st.max <= 180.0,
            "{st:?}"
        );
    }
}

#[test]
fn the_work_limit_is_stated() {
    // 10¹² run-steps: 10 h at 1000 Hz is fine for 27 000 runs, not for 28 000.
    let sc = |runs: u64| {
        gyrodrift::Scenario::from_json(&format!(
            r#"{{"signal": {{"constant": {{"omega": [0, 0, 1]}}}}, "duration": 36000, "fs": 1000,
                "noise": {{"white_noise": 0.1}}, "runs": {runs}}}"#
        ))
        .unwrap()
    };
    let signal = sc(1).build_signal().unwrap();
    sc(27_000).check_work(&signal).unwrap();
    let e = sc(28_000).check_work(&signal).unwrap_err();
    assert_eq!(e.field.as_deref(), Some("runs"));
    assert!(e.to_string().contains("1e12"), "{e}");
}

/// `gyrodrift signal`: the CSV is the built-in model synthesised (the
/// library's samples, to the printed digits), the JSON carries the same
/// samples and Fig. 2's quantities, which agree with the samples over
/// whole strides (mean |ω| to 0.5 %, peak-to-peak to 2 %: the synthesised
/// samples hit the stride's peak only to within a sample).
#[test]
fn signal_writes_a_built_in_and_its_fig2_quantities() {
    use gyrodrift::signal::gait::{models, StrideShape};
    let (ok, out, err) =
        util::gyrodrift(&["signal", "gait:foot", "--duration", "10", "--fs", "100"]);
    assert!(ok, "{err}");
    let lib = models::builtin("foot")
        .unwrap()
        .synthesize(10.0, 100.0)
        .unwrap();
    let rows: Vec<Vec<f64>> = out
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 1000);
    for (k, r) in rows.iter().enumerate() {
        let w = lib.sample(k);
        assert_eq!((r[0], r[1], r[2], r[3]), (k as f64 / 100.0, w.x, w.y, w.z));
    }
    assert!(err.contains("mean |ω|") && err.contains("rad/s"), "{err}");
    let (ok, out, err) = util::gyrodrift(&[
        "signal",
        "gait:foot",
        "--duration",
        "10",
        "--fs",
        "100",
        "--format",
        "json",
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["samples"].as_array().unwrap().len(), 1000);
    assert_eq!(v["samples"][7][2].as_f64().unwrap(), rows[7][2]);
    let t = models::builtin("foot").unwrap().stride_time;
    let whole = ((10.0 / t).floor() * t * 100.0) as usize;
    let s = StrideShape::of(&lib.samples()[..whole]);
    let f = &v["fig2"];
    assert_close!(
        f["mean_magnitude"].as_f64().unwrap(),
        s.mean_magnitude,
        rel = 5e-3
    );
    assert_close!(
        f["peak_to_peak_magnitude"].as_f64().unwrap(),
        s.peak_to_peak_magnitude,
        rel = 2e-2
    );
    assert_close!(
        f["centroid_norm"].as_f64().unwrap(),
        s.centroid_norm,
        rel = 2e-2
    );
    let (ok, _, err) = util::gyrodrift(&["signal", "lower-back"]);
    assert!(!ok && err.contains("expected gait:NAME"), "{err}");
}

/// `--duration` with a recording says it is not used (the recording runs
/// its whole length: the same numbers as without it), and says nothing
/// for a synthetic signal or without the flag.
#[test]
fn duration_with_a_recording_is_said_to_be_unused() {
    let dir = std::env::temp_dir().join(format!("gyrodrift-duration-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("rec.csv");
    let rows: String = (0..300)
        .map(|k| format!("{:.2},0.1,0,-0.2\n", k as f64 / 100.0))
        .collect();
    std::fs::write(&file, format!("time,gx,gy,gz\n{rows}")).unwrap();
    let csv = file.to_str().unwrap();
    let run = |extra: &[&str]| {
        let mut args = vec!["simulate", "--wn", "0.001", "--runs", "4", "--json"];
        args.extend_from_slice(extra);
        let (ok, out, err) = util::gyrodrift(&args);
        assert!(ok, "{err}");
        (out, err)
    };
    let (with, err) = run(&["--csv", csv, "--duration", "1"]);
    assert!(err.contains("--duration 1 is not used"), "{err}");
    let (without, err) = run(&["--csv", csv]);
    assert!(!err.contains("is not used"), "{err}");
    let v = |s: &str| serde_json::from_str::<serde_json::Value>(s).unwrap();
    assert_eq!(v(&with)["final_deg"], v(&without)["final_deg"]);
    let (_, err) = run(&["--omega", "0,0,1", "--duration", "1"]);
    assert!(!err.contains("is not used"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}
