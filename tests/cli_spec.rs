//! The `spec` and `allan` subcommands end to end (the built binary).

use crate::util::{assert_close, gyrodrift};
use serde_json::Value;

#[test]
fn spec_device_json_carries_preset_and_conversion() {
    let (ok, out, err) = gyrodrift(&["spec", "--device", "MPU-6050", "--fs", "100", "--json"]);
    assert!(ok, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["preset"]["revision"], "rev 3.4, §6.1");
    // σ = 0.005 °/s/√Hz · √100 = 0.05 °/s per sample.
    let sigma = v["conversion"]["model"]["white_noise"][0].as_f64().unwrap();
    assert_close!(sigma, 0.05f64.to_radians(), abs = 1e-15);
    assert!(v["conversion"]["missing"]
        .as_array()
        .unwrap()
        .iter()
        .any(|m| m == "bias_instability"));
}

#[test]
fn spec_free_figures_convert_and_bad_units_are_named() {
    let (ok, out, err) = gyrodrift(&[
        "spec",
        "--nd",
        "0.008deg/s/rtHz",
        "--one-sided",
        "--bi",
        "8deg/h",
        "--fs",
        "100",
    ]);
    assert!(ok, "{err}");
    assert!(
        out.contains("ND·60/√2 (one-sided reading)") && out.contains("3.878509e-5"),
        "{out}"
    );
    let (ok, _, err) = gyrodrift(&["spec", "--bi", "8deg"]);
    assert!(
        !ok && err.contains("bias_instability") && err.contains("expected an angular rate"),
        "{err}"
    );
    let (ok, out, _) = gyrodrift(&["spec", "--list"]);
    assert!(ok && out.contains("gnss-ins-sim-high") && out.contains("adis16470"));
}

#[test]
fn allan_reads_a_text_recording() {
    let f = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/allan/rate.txt");
    let (ok, out, err) = gyrodrift(&["allan", f, "--fs", "100", "--json"]);
    assert!(ok, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(
        v["axes"].as_array().unwrap().len(),
        1,
        "one column, one axis"
    );
    let r: Value = serde_json::from_str(
        &std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/fixtures/allan/oadev_reference.json"
        ))
        .unwrap(),
    )
    .unwrap();
    let got = v["axes"][0]["adev"]["points"][3]["adev"].as_f64().unwrap();
    let want = r["oadev"][3].as_f64().unwrap();
    assert_close!(got, want, rel = 1e-10);
    let (ok, _, err) = gyrodrift(&["allan", f]);
    assert!(!ok && err.contains("--fs"), "{err}");
}

/// Recordings in any layout the CSV importer reads: the rate from the
/// preamble, the gyro columns by name; bad cells named by line and column,
/// as `inspect` and `simulate --csv` name them.
#[test]
fn allan_reads_recordings_through_the_csv_importer() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/csv/");
    let (ok, out, err) = gyrodrift(&["allan", &format!("{dir}ipol_xsens.txt"), "--json"]);
    assert!(ok, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(
        (
            v["fs"].as_f64(),
            v["samples"].as_u64(),
            v["axes"].as_array().unwrap().len()
        ),
        (Some(100.0), Some(400), 3)
    );
    // the same samples through the library's importer and ADEV
    let im = gyrodrift::signal::import::import_file(
        std::path::Path::new(&format!("{dir}ipol_xsens.txt")),
        &Default::default(),
    )
    .unwrap();
    let s: Vec<[f64; 3]> = im
        .signal
        .samples()
        .iter()
        .map(|w| [w.x, w.y, w.z])
        .collect();
    let r = gyrodrift::allan::analyze(&s, 100.0, gyrodrift::allan::DEFAULT_CONFIDENCE).unwrap();
    assert_eq!(
        v["axes"][2]["adev"]["points"][0]["adev"].as_f64(),
        Some(r.axes[2].adev.points[0].adev)
    );
    let (ok, _, err) = gyrodrift(&["allan", &format!("{dir}bad_non_numeric.csv")]);
    assert!(!ok && err.contains("line 12, column 3"), "{err}");
}

#[test]
fn scenario_with_a_device_preset_simulates() {
    let dir = std::env::temp_dir().join(format!("gyrodrift-cli-spec-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("sc.json");
    std::fs::write(
        &p,
        r#"{"signal": {"constant": {"omega": [0.3, 0.2, 0.1]}}, "duration": 10, "fs": 100, "runs": 8,
            "noise": {"device": "adis16470", "spec": {"bias_capture": {"duration": "5 s"}}}}"#,
    )
    .unwrap();
    let (ok, out, err) = gyrodrift(&[
        "simulate",
        "--scenario",
        p.to_str().unwrap(),
        "--json",
        "--no-curve",
    ]);
    assert!(ok, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["runs"], 8);
    assert!(
        v["noise"]["residual_bias"]["per_run_sigma"].is_array(),
        "{}",
        v["noise"]
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// What a preset's conversion leaves out is what its datasheet has no
/// figure for, field by field (the devices comparison marks those rows:
/// their θ is a lower bound).
#[test]
fn every_preset_lists_the_errors_its_datasheet_gives_no_figure_for() {
    use gyrodrift::noise::presets;
    for p in presets::all() {
        let s = &p.spec;
        let absent = [
            (
                s.zero_rate_offset.is_none()
                    && s.residual_bias.is_none()
                    && s.bias_capture.is_none(),
                "residual bias",
            ),
            (s.sensitivity_tolerance.is_none(), "scale factor"),
            (
                s.noise_density.is_none() && s.angle_random_walk.is_none(),
                "white noise",
            ),
            (
                s.bias_instability.is_none() && s.rate_random_walk.is_none(),
                "bias instability",
            ),
            (s.cross_axis.is_none(), "misalignment"),
            (s.full_scale.is_none(), "full scale"),
            (s.resolution.is_none(), "resolution"),
        ];
        let want: Vec<&str> = absent.iter().filter(|(a, _)| *a).map(|(_, n)| *n).collect();
        let c = s.convert(100.0).unwrap();
        assert_eq!(c.not_simulated, want, "{}", p.id);
    }
    let bmi = presets::get("bmi270").unwrap().spec.convert(100.0).unwrap();
    assert_eq!(
        bmi.not_simulated,
        ["scale factor", "bias instability", "misalignment"]
    );
}
