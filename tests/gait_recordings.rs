//! Real recordings (../shared/data/gait-ipol and gait-movingreality, not in a fresh clone: every
//! test here is `#[ignore = "needs ../shared/data"]`, and
//! scripts/test.d/10-native.sh runs them with `--include-ignored` when the
//! folder exists): the importer's detection with no options, residual-bias and
//! scale-factor results on a recording used as is against an independent
//! quaternion loop, the typical stride against the trial's own strides,
//! and the shipped built-in models against a fresh derivation.

use crate::util::{self, assert_close};

use gyrodrift::noise::{NoiseModel, ResidualBias};
use gyrodrift::signal::gait::{self, models, models::ipol, StrideOptions};
use gyrodrift::signal::import::{import_file, Found, GyroUnit, ImportOptions};
use gyrodrift::signal::Signal;
use nalgebra::{UnitQuaternion, Vector3};
use std::path::PathBuf;

/// The shared gait recordings. Asked for with `--include-ignored`, they must be there.
fn data() -> PathBuf {
    shared("gait-ipol", "1-1_lb.txt")
}

/// Folder `name` of ../shared/data, which must hold `probe`.
fn shared(name: &str, probe: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/data")
        .join(name);
    assert!(
        d.join(probe).exists(),
        "{} is absent: this test needs the shared gait recordings beside the repo",
        d.display()
    );
    d
}

/// The Moving Reality MT Manager exports (shank and lumbar of one walk).
fn movingreality_data() -> PathBuf {
    shared("gait-movingreality", "pp12_1Reg_rightshank.txt")
}

#[test]
#[ignore = "needs ../shared/data"]
fn lower_back_file_detected_with_no_options() {
    let d = data();
    let im = import_file(&d.join("1-1_lb.txt"), &ImportOptions::default()).unwrap();
    let r = &im.report;
    let cols: Vec<&str> = r.gyro_columns.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(cols, ["Gyr_X", "Gyr_Y", "Gyr_Z"]);
    assert_eq!(r.units, GyroUnit::RadPerS);
    assert_eq!((r.fs, r.fs_from), (100.0, Found::Preamble));
    assert_eq!(r.samples, 2913); // 2915 lines: the rate line, the header, 2913 rows
                                 // the first row, read by hand: 0.0 8.225546 0.091094 5.899778 -0.003527 0.005281 0.000665 …
    assert_eq!(
        im.signal.samples()[0],
        Vector3::new(-0.003527, 0.005281, 0.000665)
    );
}

#[test]
#[ignore = "needs ../shared/data"]
fn residual_bias_and_scale_factor_on_a_recording_match_a_quaternion_loop() {
    let d = data();
    for site in ["lb", "rf"] {
        let s = import_file(
            &d.join(format!("2-1_{site}.txt")),
            &ImportOptions::default(),
        )
        .unwrap()
        .signal;
        let b = Vector3::new(0.0023, -0.0011, 0.0031); // rad/s
        let rb = NoiseModel {
            residual_bias: Some(ResidualBias::Fixed(b)),
            ..Default::default()
        };
        let got = gyrodrift::sim::run(&s, &rb, 1, 1, 1000).unwrap();
        let (rms, fin, max) = util::reference_metrics(&s, |_, w| w + b);
        for (g, r) in [
            (got.rms_deg.mean, rms),
            (got.final_deg.mean, fin),
            (got.max_deg.mean, max),
        ] {
            assert_close!(g, util::deg(r), rel = 1e-9, "{site} RB");
        }
        let sf = Vector3::new(0.025, -0.01, 0.015);
        let m = NoiseModel {
            scale_factor: Some([sf.x, sf.y, sf.z].into()),
            ..Default::default()
        };
        let got = gyrodrift::sim::run(&s, &m, 1, 1, 1000).unwrap();
        let (rms, fin, max) = util::reference_metrics(&s, |_, w| w + w.component_mul(&sf));
        for (g, r) in [
            (got.rms_deg.mean, rms),
            (got.final_deg.mean, fin),
            (got.max_deg.mean, max),
        ] {
            assert_close!(g, util::deg(r), rel = 1e-9, "{site} SF");
        }
    }
}

/// Mean |ω| over the trial's steady straight-walking strides: right-foot
/// event starts bound the strides; strides that reach into the U-turn or
/// leave the trial are dropped, and so are the first and the last stride
/// of each straight part (gait initiation and termination, the usual
/// steady-state rule of gait analysis: there the subject speeds up from
/// rest, or slows and turns to stop), and any stride in which the pelvis
/// turns by more than 30° (in trials 4-1 and 5-1 the subject turns over
/// the last two strides: 36–143° of net lower-back rotation, against
/// 0–15° for the straight strides). The net rotation is integrated here
/// with nalgebra, independently of the pipeline's own turn check; `lb` is
/// the trial's lower-back recording.
/// Also returns the steady strides counted and all event strides inside the straight parts.
fn straight_strides_mean(s: &Signal, lb: &Signal, t: &ipol::Trial) -> (f64, usize, usize) {
    let turn = |a: usize, b: usize| {
        lb.samples()[a..b]
            .iter()
            .fold(UnitQuaternion::identity(), |q, w| {
                q * UnitQuaternion::from_scaled_axis(w / lb.fs())
            })
            .angle()
            .to_degrees()
    };
    let starts: Vec<usize> = t.right.iter().map(|e| e[0]).collect();
    let (mut sum, mut n, mut count, mut all) = (0.0, 0usize, 0, 0);
    for [a, b] in t.walking() {
        let inside: Vec<[usize; 2]> = starts
            .windows(2)
            .filter(|w| w[0] >= a && w[1] <= b)
            .map(|w| [w[0], w[1]])
            .collect();
        all += inside.len();
        for [p, q] in inside
            .iter()
            .skip(1)
            .take(inside.len().saturating_sub(2))
            .filter(|[p, q]| turn(*p, *q) <= 30.0)
        {
            sum += s.samples()[*p..*q].iter().map(|x| x.norm()).sum::<f64>();
            n += q - p;
            count += 1;
        }
    }
    (sum / n as f64, count, all)
}

// The paper's 15 harmonics alone lose 4–10 % of the foot's mean |ω| on
// these recordings, so this holds with the pipeline's default harmonic
// count (15 and up until the typical stride keeps its strides' mean |ω|,
// see `gait` module doc); the tolerance is the 5 %.
#[test]
#[ignore = "needs ../shared/data"]
fn typical_stride_mean_magnitude_within_5_percent_of_the_trial() {
    let d = data();
    for name in ipol::trials(&d).unwrap() {
        let t = ipol::read_trial(&d, &name).unwrap();
        let lb = ipol::read_signal(&d, &name, "lb").unwrap();
        for site in ["lb", "rf"] {
            let s = ipol::read_signal(&d, &name, site).unwrap();
            let ts = gait::typical_stride(
                &s,
                &StrideOptions {
                    walking: Some(t.walking()),
                    ..Default::default()
                },
            )
            .unwrap();
            let (reference, count, all) = straight_strides_mean(&s, &lb, &t);
            let r = &ts.report;
            eprintln!(
                "{name} {site}: {} strides of {} bounded (events: {count} steady of {all}), T = {:.3} ± {:.3} s, axis {}, {} harmonics, {} turning dropped, mean |ω| typical {:.4} vs strides {:.4} rad/s ({:+.2} %)",
                r.strides,
                r.strides_bounded,
                r.stride_time_mean,
                r.stride_time_sd,
                r.axis,
                r.harmonics,
                r.turning_strides_dropped,
                r.mean_magnitude,
                reference,
                100.0 * (r.mean_magnitude / reference - 1.0)
            );
            assert_close!(r.mean_magnitude, reference, rel = 0.05, "{name} {site}");
            // and with the walking parts detected (no options: what `inspect` and
            // `--stride-average` do with a user's file)
            let auto = gait::typical_stride(&s, &StrideOptions::default())
                .unwrap()
                .report;
            eprintln!(
                "    detected {:?}: {} strides, mean |ω| {:.4} ({:+.2} %)",
                auto.walking,
                auto.strides,
                auto.mean_magnitude,
                100.0 * (auto.mean_magnitude / reference - 1.0)
            );
            assert_close!(
                auto.mean_magnitude,
                reference,
                rel = 0.05,
                "{name} {site} detected"
            );
            // the segmentation bounds about the strides the events bound in the straight parts
            assert!(
                r.strides_bounded + 6 >= all && r.strides_bounded <= all + 3,
                "{name} {site}: {} strides bounded vs {all}",
                r.strides_bounded
            );
            // and keeps the steady ones (initiation and termination dropped) but 3 at most
            assert!(
                r.strides + 3 >= count && r.strides <= count + 2,
                "{name} {site}: {} strides vs {count} steady",
                r.strides
            );
        }
    }
}

#[test]
#[ignore = "needs ../shared/data"]
fn shipped_models_match_a_fresh_derivation() {
    let d = data();
    // through JSON text, as the shipped file was (serde_json's float parsing
    // may differ from the computed value in the last bit)
    let fresh = models::derive(&d, &movingreality_data()).unwrap();
    let fresh: models::ModelFile =
        serde_json::from_str(&serde_json::to_string(&fresh).unwrap()).unwrap();
    let names: Vec<&str> = fresh.models.keys().map(|k| k.as_str()).collect();
    assert_eq!(names, ["foot", "lower-back", "lumbar", "shank"]);
    assert_eq!(
        &fresh,
        models::shipped(),
        "src/signal/gait/models.json is stale: run `{}`",
        models::REGENERATE
    );
}

/// Parses `gyrodrift signal … --format csv` output: t,wx,wy,wz rows.
fn signal_csv(out: &str) -> Vec<[f64; 4]> {
    let mut lines = out.lines();
    assert_eq!(lines.next(), Some("t,wx,wy,wz"));
    lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2], v[3]]
        })
        .collect()
}

/// `gyrodrift signal gait:shank` and `gait:lumbar` write 60 s at 128 Hz
/// whose mean |ω| is within 5 % of the raw recording's from 15 s on (the
/// recording read here by the importer, not through the stride pipeline).
#[test]
#[ignore = "needs ../shared/data"]
fn shank_and_lumbar_signals_keep_the_recordings_mean_rate() {
    let d = movingreality_data();
    for (name, site) in [("gait:shank", "rightshank"), ("gait:lumbar", "lumbar")] {
        let (ok, out, err) = util::gyrodrift(&["signal", name, "--format", "csv"]);
        assert!(ok, "{err}");
        let rows = signal_csv(&out);
        assert_eq!(rows.len(), 7680, "{name}: 60 s at 128 Hz");
        assert_close!(rows[1][0] - rows[0][0], 1.0 / 128.0, rel = 1e-12);
        let mean = rows
            .iter()
            .map(|r| (r[1] * r[1] + r[2] * r[2] + r[3] * r[3]).sqrt())
            .sum::<f64>()
            / rows.len() as f64;
        let raw = models::movingreality::read_signal(&d, site).unwrap();
        assert_eq!(raw.fs(), 100.0);
        let from15 = &raw.samples()[1500..];
        let raw_mean = from15.iter().map(|w| w.norm()).sum::<f64>() / from15.len() as f64;
        eprintln!("{name}: signal {mean:.4} rad/s, recording from 15 s {raw_mean:.4} rad/s");
        assert_close!(mean, raw_mean, rel = 0.05);
    }
    // the README's figures of the recording
    let raw = models::movingreality::read_signal(&d, "rightshank").unwrap();
    let from15 = &raw.samples()[1500..];
    let m = from15.iter().map(|w| w.norm()).sum::<f64>() / from15.len() as f64;
    assert_close!(m, 2.22, abs = 0.005);
}

/// The shared right-shank walk (148 s at 100 Hz, fast: mean |ω| 2.1 rad/s)
/// with the MPU-9250 preset (2 % cross-axis sensitivity, 3 % scale factor,
/// 16.4 LSB/(°/s), ±2000 °/s): white noise alone follows its closed form
/// E[θ_N²] ≈ Σ_i σ_i²·Δt²·N (independent of ω; 200 runs: the mean square of 600
/// squared normal components has a relative SD of √(2/600) ≈ 6 %, so 20 %
/// is > 3 SD), two orders below the combined error, and the headline names
/// the measurement stage (alone: misalignment and resolution; the walk
/// never reaches ±2000 °/s, so its full scale clips nothing and is not
/// named), which has most of the parts' mean square.
#[test]
#[ignore = "needs ../shared/data"]
fn on_the_shank_walk_the_mpu_9250s_cross_axis_sensitivity_is_named_not_its_white_noise() {
    let path = movingreality_data().join("pp12_1Reg_rightshank.txt");
    let (ok, out, err) = util::gyrodrift(&[
        "simulate",
        "--csv",
        path.to_str().unwrap(),
        "--device",
        "mpu-9250",
        "--breakdown",
        "--runs",
        "200",
        "--json",
        "--no-curve",
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let wn = &v["parts"]["wn"];
    let sigma2: f64 = wn["noise"]["white_noise"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_f64().unwrap().powi(2))
        .sum();
    let (n, fs) = (wn["samples"].as_f64().unwrap(), wn["fs"].as_f64().unwrap());
    let want = (sigma2 * n / (fs * fs)).sqrt().to_degrees().powi(2);
    let f = &wn["final_deg"];
    let (m, sd) = (f["mean"].as_f64().unwrap(), f["sd"].as_f64().unwrap());
    let ms = m * m + sd * sd * 199.0 / 200.0;
    assert!(
        (ms / want - 1.0).abs() < 0.2,
        "white noise alone: {ms} deg² vs {want}"
    );
    let h = &v["headline"];
    let st = &h["measurement_stage"];
    assert!(st["share"].as_f64().unwrap() > 0.5, "{h}");
    let combined = v["parts"]["combined"]["final_deg"]["p50"].as_f64().unwrap();
    assert!(combined > 50.0 * ms.sqrt(), "{combined}° combined");
    assert_eq!(
        v["parts"]["ms"]["runs"], 1,
        "the stage alone is deterministic"
    );
    assert_eq!(v["parts"]["ms"]["clipped_samples"], 0);
    let text = h["text"].as_str().unwrap();
    assert!(
        text.contains("; mostly the measurement stage: misalignment, resolution ("),
        "{text}"
    );
}
