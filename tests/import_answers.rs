//! Real-export shapes that need an answer (a sensor, a rate, the gyro
//! columns, a segment) or hold something to skip (a blank column, an
//! unusable time column, long gaps), on fixtures written by
//! tests/fixtures/make_csv_fixtures.py from its known signal: what is
//! asked for (the error's `field`, a message that names the option as a
//! word, never a flag), what the answer gives (the signal against the
//! generator's ω), and the CLI's flags for the same answers.

use crate::util::{assert_close, gyrodrift};
use gyrodrift::error::Error;
use gyrodrift::signal::import::{
    import_bytes, import_file, ColumnRef, Found, GyroUnit, ImportOptions, Imported, TimeUnit,
};
use gyrodrift::signal::SignalSource;
use gyrodrift::Scenario;
use std::f64::consts::PI;

fn fixture(name: &str) -> Vec<u8> {
    std::fs::read(path(name)).unwrap()
}

fn path(name: &str) -> String {
    format!("{}/tests/fixtures/csv/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// The generator's signal, rad/s.
fn omega(t: f64) -> [f64; 3] {
    let f = 1.0 / 1.1;
    [
        0.8 * (2.0 * PI * f * t).sin() + 0.1,
        2.5 * (2.0 * PI * 2.0 * f * t + 0.4).sin(),
        0.5 * (2.0 * PI * f * t + 1.1).cos() - 0.2,
    ]
}

/// Sample k matches scale·ω(t0 + k/fs) to `tol` rad/s (except the samples `loose` allows `loose_tol`).
fn assert_signal(im: &Imported, t0: f64, scale: f64, tol: f64, loose: &[usize], loose_tol: f64) {
    let fs = im.signal.fs();
    for (k, w) in im.signal.samples().iter().enumerate() {
        let e = omega(t0 + k as f64 / fs);
        let t = if loose.contains(&k) { loose_tol } else { tol };
        for a in 0..3 {
            assert_close!(w[a], scale * e[a], abs = t, "sample {k} axis {a}");
        }
    }
}

/// The import's error, checked to be about option `field` and to name no
/// command-line flag.
fn asks_for(bytes: &[u8], opts: &ImportOptions, field: &str) -> Error {
    let e = import_bytes(bytes, opts).unwrap_err();
    assert_eq!(e.field.as_deref(), Some(field), "{e}");
    assert_names_no_flag(&e.to_string());
    e
}

fn assert_names_no_flag(m: &str) {
    let b = m.as_bytes();
    let flag = (0..b.len().saturating_sub(2))
        .any(|i| b[i] == b'-' && b[i + 1] == b'-' && b[i + 2].is_ascii_alphabetic());
    assert!(!flag, "names a command-line flag: {m}");
}

fn opts(f: impl FnOnce(&mut ImportOptions)) -> ImportOptions {
    let mut o = ImportOptions::default();
    f(&mut o);
    o
}

fn import(name: &str, o: &ImportOptions) -> Imported {
    import_bytes(&fixture(name), o).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn two_sensors_without_a_time_column_ask_for_a_sensor_then_a_rate() {
    let bytes = fixture("two_sensors_no_time.csv");
    let e = asks_for(&bytes, &ImportOptions::default(), "sensor");
    let m = e.to_string();
    assert!(
        m.contains("`left_sensor`") && m.contains("`right_sensor`") && m.contains("line 2"),
        "{m}"
    );
    let right = opts(|o| o.sensor = Some("right".into()));
    let e = asks_for(&bytes, &right, "fs");
    assert!(e.to_string().contains("give fs"), "{e}");
    let im = import(
        "two_sensors_no_time.csv",
        &opts(|o| {
            o.sensor = Some("right".into());
            o.fs = Some(128.0);
        }),
    );
    let r = &im.report;
    assert_eq!(r.sensors, ["left_sensor", "right_sensor"]);
    assert_eq!(r.sensor.as_deref(), Some("right_sensor"));
    assert_eq!(
        (r.units, r.units_from),
        (GyroUnit::DegPerS, Found::Heuristic)
    );
    assert_eq!((r.fs, r.fs_from, r.samples), (128.0, Found::Explicit, 1024));
    // the file rounds deg/s to 4 decimals
    assert_signal(&im, 0.0, 1.0, 0.5e-4 * PI / 180.0 + 1e-12, &[], 0.0);
    let left = import(
        "two_sensors_no_time.csv",
        &opts(|o| {
            o.sensor = Some("left_sensor".into());
            o.fs = Some(128.0);
        }),
    );
    assert_signal(&left, 0.0, 0.5, 0.5e-4 * PI / 180.0 + 1e-12, &[], 0.0);
}

#[test]
fn mt_manager_export_with_an_empty_sample_time_fine_column() {
    let bytes = fixture("mtmanager_empty_sampletimefine.txt");
    // Without VelInc nothing states the rate: it is asked for, at the header.
    let text = String::from_utf8(bytes.clone()).unwrap();
    let e = asks_for(
        text.replace("VelInc_", "dV_").as_bytes(),
        &ImportOptions::default(),
        "fs",
    );
    let m = e.to_string();
    assert!(
        m.contains("line 13") && m.contains("`SampleTimeFine` is empty") && m.contains("give fs"),
        "{m}"
    );
    // Increments that are not Acc × one interval: asked for, saying why.
    let e = asks_for(
        text.replacen("\t0.098100\t", "\t0.2\t", 100).as_bytes(),
        &ImportOptions::default(),
        "fs",
    );
    assert!(
        e.to_string()
            .contains("VelInc / Acc is not one sample interval"),
        "{e}"
    );
    // With them, 0.0981 m/s over 9.81 m/s² is 0.01 s: the rate typed below, flagged as guessed.
    let guessed = import_bytes(&bytes, &ImportOptions::default()).unwrap();
    assert_eq!(
        (guessed.report.fs, guessed.report.fs_from),
        (100.0, Found::Heuristic)
    );
    let w = guessed
        .report
        .warnings
        .iter()
        .find(|w| w.contains("VelInc"));
    assert!(
        w.is_some_and(|w| w.contains("100 Hz")
            && w.contains("over 800 rows")
            && w.contains("give fs")),
        "{:?}",
        guessed.report.warnings
    );
    let im = import(
        "mtmanager_empty_sampletimefine.txt",
        &opts(|o| o.fs = Some(100.0)),
    );
    assert!(
        im.signal.samples() == guessed.signal.samples(),
        "the same samples"
    );
    let r = &im.report;
    assert_eq!(r.fs_from, Found::Explicit);
    assert_eq!(
        r.ignored_columns
            .iter()
            .map(|c| (c.index, c.name.as_str(), c.reason.as_str()))
            .collect::<Vec<_>>(),
        [(2, "SampleTimeFine", "empty")]
    );
    assert!(r.time_column.is_none());
    assert_eq!(r.counter_column.as_ref().unwrap().name, "PacketCounter");
    // packets 300 and 301 are lost; the counter wraps from 65535 to 0 without a gap
    assert_eq!(r.dropped_packets, Some(2));
    let t = r.timing.as_ref().unwrap();
    assert!(
        t.from_counter && t.resampled && t.gaps == 1 && t.long_gaps == 0,
        "{t:?}"
    );
    assert_eq!((r.rows, r.samples), (800, 802));
    // rows land on their own times; the two lost ones are interpolated over 30 ms:
    // within |ω''|·h²/8 = 2.5·(4π/1.1)²·0.03²/8 ≈ 0.037 rad/s
    assert_signal(&im, 0.0, 1.0, 1e-6, &[300, 301], 0.04);
    let facts: Vec<(&str, &str)> = r
        .dialect
        .facts
        .iter()
        .map(|f| (f.key.as_str(), f.value.as_str()))
        .collect();
    for kv in [
        ("DeviceId", "00B4F00D"),
        ("Filter Profile", "human(46.1)"),
        ("Coordinate system", "ENU"),
    ] {
        assert!(facts.contains(&kv), "{kv:?} not in {facts:?}");
    }
}

#[test]
fn phone_export_with_long_gaps_uses_the_longest_segment() {
    let bytes = fixture("phone_attr.csv");
    let e = asks_for(&bytes, &ImportOptions::default(), "gyro_cols");
    assert!(e.to_string().contains("`attr_x`"), "{e}");
    let cols = |o: &mut ImportOptions| {
        o.gyro_cols = Some(["attr_x", "attr_y", "attr_z"].map(|c| ColumnRef::Name(c.into())))
    };
    let im = import("phone_attr.csv", &opts(cols));
    let r = &im.report;
    assert_eq!(r.time_column.as_ref().unwrap().name, "attr_time");
    assert_eq!(
        (r.time_unit, r.time_unit_guessed),
        (Some(TimeUnit::Ms), true)
    );
    assert_eq!(r.time_epoch_start, Some(1_716_900_000.0));
    assert_eq!((r.fs, r.fs_from), (50.0, Found::TimeColumn)); // median step 20 ms
    let t = r.timing.as_ref().unwrap();
    assert_eq!((t.long_gaps, t.segments.len()), (47, 48));
    assert!(t.largest_step > 1.5 && t.largest_step < 1.53, "{t:?}");
    // the generator's 21st segment lasts 10 s; nothing is interpolated across a gap
    assert_eq!(t.segment, Some(21));
    let s = &t.segments[20];
    assert_eq!((s.samples, im.signal.len()), (500, 500));
    assert!(t.resampled);
    // times are whole ms (|ω'| ≤ 28.6 rad/s² × 0.5 ms) and steps up to 23 ms are
    // interpolated (|ω''|·h²/8 ≤ 0.022 rad/s)
    assert_signal(&im, s.start, 1.0, 0.05, &[], 0.0);
    assert!(r.warnings.iter().any(|w| w.contains("48 segments")));
    // another segment, by number
    let third = import(
        "phone_attr.csv",
        &opts(|o| {
            cols(o);
            o.segment = Some(3);
        }),
    );
    let t3 = third.report.timing.as_ref().unwrap();
    assert_eq!(t3.segment, Some(3));
    assert_eq!(third.signal.len(), t3.segments[2].samples);
    assert_signal(&third, t3.segments[2].start, 1.0, 0.05, &[], 0.0);
    let e = asks_for(
        &bytes,
        &opts(|o| {
            cols(o);
            o.segment = Some(49);
        }),
        "segment",
    );
    assert!(e.to_string().contains("48 segments"), "{e}");
}

#[test]
fn segments_too_short_or_absent_are_errors_about_the_segment() {
    // 20 rows at 100 Hz, a 0.5 s gap, 5 rows
    let mut text = String::from("time,gx,gy,gz\n");
    for k in 0..20 {
        text += &format!("{:.2},1,2,3\n", k as f64 * 0.01);
    }
    for k in 0..5 {
        text += &format!("{:.2},1,2,3\n", 0.69 + k as f64 * 0.01);
    }
    let im = import_bytes(text.as_bytes(), &ImportOptions::default()).unwrap();
    assert_eq!(im.report.timing.as_ref().unwrap().segment, Some(1));
    assert_eq!(im.signal.len(), 20);
    let e = asks_for(text.as_bytes(), &opts(|o| o.segment = Some(2)), "segment");
    assert!(e.to_string().contains("5 sample(s)"), "{e}");
    let e = asks_for(
        &fixture("generic_deg.csv"),
        &opts(|o| o.segment = Some(2)),
        "segment",
    );
    assert!(e.to_string().contains("1 segment"), "{e}");
    let e = import_bytes(text.as_bytes(), &opts(|o| o.segment = Some(0))).unwrap_err();
    assert_eq!(e.field.as_deref(), Some("segment"));
}

#[test]
fn an_unusable_time_column_gives_way_to_the_next_or_to_a_rate() {
    let rows = |time: &dyn Fn(usize) -> String| {
        (0..16)
            .map(|k| format!("{},{:.3},{}\n", time(k), k as f64 * 0.01, "0.1,0.2,0.3"))
            .collect::<String>()
    };
    // `time` holds clock text; `clock_time` (the next candidate) holds seconds
    let text = "time,clock_time,gx,gy,gz\n".to_string() + &rows(&|k| format!("10:00:{k:02}"));
    let im = import_bytes(text.as_bytes(), &ImportOptions::default()).unwrap();
    let r = &im.report;
    assert_eq!(r.time_column.as_ref().unwrap().name, "clock_time");
    assert_eq!((r.fs, r.fs_from), (100.0, Found::TimeColumn));
    let skipped = &r.ignored_columns[0];
    assert_eq!((skipped.index, skipped.name.as_str()), (1, "time"));
    assert!(
        skipped.reason.contains("line 2, column 1") && skipped.reason.contains("`10:00:00`"),
        "{}",
        skipped.reason
    );
    assert!(r
        .warnings
        .iter()
        .any(|w| w.contains("time column `time` skipped")));
    // the only time column repeats itself: the preamble's rate answers
    let stuck = "Sample rate: 50\ntime,x_ignored,gx,gy,gz\n".to_string() + &rows(&|_| "7".into());
    let im = import_bytes(stuck.as_bytes(), &ImportOptions::default()).unwrap();
    assert_eq!((im.report.fs, im.report.fs_from), (50.0, Found::Preamble));
    assert!(im.report.time_column.is_none());
    assert_eq!(im.signal.len(), 16);
    // nothing answers: the time column's own error, which says a rate would
    let bare = "time,x_ignored,gx,gy,gz\n".to_string() + &rows(&|_| "7".into());
    let e = asks_for(bare.as_bytes(), &ImportOptions::default(), "fs");
    let m = e.to_string();
    assert!(
        m.contains("line 3, column 1 (`time`)") && m.contains("give fs"),
        "{m}"
    );
    // a time column the options name is not skipped
    let named = opts(|o| {
        o.time_col = Some(ColumnRef::Name("time".into()));
        o.fs = Some(50.0);
    });
    let e = import_bytes(stuck.as_bytes(), &named).unwrap_err();
    assert_eq!((e.line, e.column), (Some(4), Some(1)), "{e}");
    assert_eq!(e.field.as_deref(), Some("time_col"));
}

/// Found by the fuzz target: a named time column over one row is too
/// little data (an error), not a median of no steps (a panic).
#[test]
fn a_named_time_column_over_one_row_is_too_little_data() {
    let o = opts(|o| {
        o.time_col = Some(ColumnRef::Index(1));
        o.gyro_cols = Some([2, 3, 4].map(ColumnRef::Index));
    });
    let e = import_bytes(
        b"ime,gx,gy0.97355,0.02680\n0.01, .14567,1.22966979,-0.02502548\n",
        &o,
    )
    .unwrap_err();
    assert!(e.to_string().contains("too little data"), "{e}");
}

#[test]
fn blank_columns_are_ignored_and_listed() {
    let mut text = String::from("time,gx,gy,gz,notes,\n");
    for k in 0..12 {
        text += &format!("{:.2},1,2,3,,\n", k as f64 * 0.01);
    }
    let im = import_bytes(text.as_bytes(), &ImportOptions::default()).unwrap();
    assert_eq!(im.report.ignored_columns.len(), 1);
    assert_eq!(im.report.ignored_columns[0].name, "notes");
    let o = opts(|o| {
        o.gyro_cols = Some([2, 3, 5].map(ColumnRef::Index));
    });
    let e = asks_for(text.as_bytes(), &o, "gyro_cols");
    assert!(e.to_string().contains("column 5 (`notes`) is empty"), "{e}");
}

#[test]
fn a_counter_beside_a_stated_rate_reports_dropped_packets() {
    let mut text =
        String::from("Acquisition frequency: 100 Hz\nPacketCounter\tGyr_X\tGyr_Y\tGyr_Z\n");
    for k in (0..30).filter(|k| *k != 10 && *k != 11) {
        text += &format!("{k}\t{}\t0\t0\n", k as f64 * 0.01);
    }
    // the preamble's rate: rows one per sample, the drop said
    let im = import_bytes(text.as_bytes(), &ImportOptions::default()).unwrap();
    assert_eq!((im.signal.len(), im.report.dropped_packets), (28, Some(2)));
    assert!(im.report.timing.is_none());
    assert!(im
        .report
        .warnings
        .iter()
        .any(|w| w.contains("2 dropped packet(s)")));
    // a given rate: the counter places the rows; ω linear in t is interpolated exactly
    let im = import_bytes(text.as_bytes(), &opts(|o| o.fs = Some(100.0))).unwrap();
    assert_eq!(im.signal.len(), 30);
    for (k, w) in im.signal.samples().iter().enumerate() {
        assert_close!(w.x, k as f64 * 0.01, abs = 1e-12, "sample {k}");
    }
}

#[test]
fn the_cli_names_its_flags_for_the_answers() {
    let f = path("two_sensors_no_time.csv");
    let (ok, _, err) = gyrodrift(&["inspect", &f]);
    assert!(
        !ok && err.contains("choose one with sensor (--sensor NAME)"),
        "{err}"
    );
    let (ok, _, err) = gyrodrift(&["inspect", &f, "--sensor", "right"]);
    assert!(!ok && err.contains("give fs (--fs HZ)"), "{err}");
    let (ok, out, err) = gyrodrift(&["inspect", &f, "--sensor", "right", "--fs", "128"]);
    assert!(ok, "{err}");
    assert!(
        out.contains("using right_sensor") && out.contains("128 Hz (Explicit)"),
        "{out}"
    );
    let mt = path("mtmanager_empty_sampletimefine.txt");
    let (ok, out, err) = gyrodrift(&["inspect", &mt, "--fs", "100"]);
    assert!(ok, "{err}");
    for line in [
        "ignored:    SampleTimeFine (column 2): empty",
        "counter:    PacketCounter (column 1), 2 dropped packet(s)",
        "DeviceId 00B4F00D",
        "Coordinate system ENU",
        "from the packet counter",
    ] {
        assert!(out.contains(line), "`{line}` not in {out}");
    }
}

#[test]
fn simulate_csv_reports_the_segments_and_uses_the_one_asked_for() {
    let f = path("phone_attr.csv");
    let base = [
        "simulate",
        "--csv",
        &f,
        "--gyro-cols",
        "attr_x,attr_y,attr_z",
        "--rb",
        "0.002,0,0",
        "--json",
        "--no-curve",
    ];
    let (ok, out, err) = gyrodrift(&base);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["samples"], 500);
    assert!(
        err.contains("segments:   1: ") && err.contains("(used)"),
        "{err}"
    );
    let (ok, out, err) = gyrodrift(&[&base[..], &["--segment", "3"]].concat());
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let third = import(
        "phone_attr.csv",
        &opts(|o| {
            o.gyro_cols = Some(["attr_x", "attr_y", "attr_z"].map(|c| ColumnRef::Name(c.into())));
            o.segment = Some(3);
        }),
    );
    assert_eq!(v["samples"], third.signal.len());
    let (ok, _, err) = gyrodrift(&[&base[..], &["--segment", "49"]].concat());
    assert!(!ok && err.contains("(--segment N)"), "{err}");
}

/// The page sends an upload's samples with `stride_average: true`; the CLI
/// reads the file with `--stride-average`: the same signal, bit for bit.
#[test]
fn stride_average_of_samples_equals_that_of_the_file() {
    let f = path("mtmanager_empty_sampletimefine.txt");
    let o = opts(|o| o.fs = Some(100.0));
    let im = import_file(std::path::Path::new(&f), &o).unwrap();
    let csv = Scenario::new(SignalSource::Csv {
        path: f.clone(),
        import: o,
        stride_average: true,
    });
    let samples = Scenario::new(SignalSource::Samples {
        fs: im.signal.fs(),
        omega: im.signal.samples().to_vec(),
        stride_average: true,
    });
    let (a, b) = (csv.build_signal().unwrap(), samples.build_signal().unwrap());
    assert_eq!((a.len(), a.fs()), (7680, 128.0)); // 60 s at 128 Hz, the defaults
    assert_eq!(a, b);
    // and it is the typical stride, not the samples: periodic with the stride time
    let ts = gyrodrift::signal::gait::typical_stride(&im.signal, &Default::default()).unwrap();
    assert_close!(ts.model.stride_time, 1.1, abs = 0.01);
    assert_eq!(ts.strides.len(), ts.report.strides);
    let text = serde_json::to_string(&samples).unwrap();
    assert!(text.contains("\"stride_average\":true"), "{text}");
}

/// The real MT Manager exports (Moving Reality, pp12): no time, an empty
/// SampleTimeFine, no rate above the header; their README gives 100 Hz,
/// which VelInc / Acc says, and at it the 14,789 rows import as they are.
#[test]
#[ignore = "needs ../shared/data"]
fn the_shared_mt_manager_exports_import_at_the_rate_of_their_increments() {
    let dir = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../shared/data/gait-movingreality"
    );
    let read = |site: &str| {
        std::fs::read(format!("{dir}/pp12_1Reg_{site}.txt"))
            .expect("../shared/data/gait-movingreality is there")
    };
    let typed = opts(|o| o.fs = Some(100.0));
    for site in ["leftshank", "lumbar", "rightshank"] {
        let bytes = read(site);
        let guessed = import_bytes(&bytes, &ImportOptions::default()).unwrap();
        let r = &guessed.report;
        assert_eq!((r.fs, r.fs_from), (100.0, Found::Heuristic), "{site}");
        let im = import_bytes(&bytes, &typed).unwrap();
        assert!(
            im.signal.samples() == guessed.signal.samples(),
            "{site}: the same samples"
        );
    }
    let f = format!("{dir}/pp12_1Reg_rightshank.txt");
    let f = f.as_str();
    let im = import_bytes(&read("rightshank"), &typed).unwrap();
    let r = &im.report;
    assert_eq!(
        (r.rows, r.samples, r.dropped_packets),
        (14789, 14789, Some(0))
    );
    assert_eq!(r.ignored_columns[0].name, "SampleTimeFine");
    assert!(r
        .dialect
        .facts
        .iter()
        .any(|f| f.key == "DeviceId" && f.value == "00B47795"));
    // the first row, read by hand: 33340 <empty> 9.675596 … Gyr 0.211293 0.095086 0.031080
    assert_eq!(
        im.signal.samples()[0],
        nalgebra::Vector3::new(0.211293, 0.095086, 0.031080)
    );
    let (ok, _, err) = gyrodrift(&["inspect", f, "--fs", "100"]);
    assert!(ok, "{err}");
}
