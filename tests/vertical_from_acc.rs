//! The world's vertical from the accelerometer: the importer's mean over
//! the first still second against a mean computed here from the file's
//! text, the still rule's refusals, `simulate --vertical-from-acc` against
//! `--vertical` with the same vector (bit for bit), and the built-in
//! models' shipped vertical. Tests on the shared recordings are
//! `#[ignore = "needs ../shared/data"]` as in gait_recordings.rs.

use crate::util;
use gyrodrift::signal::gait::models;
use gyrodrift::signal::import::{import_bytes, import_file, AccUnit, Found, ImportOptions};
use std::path::PathBuf;

fn asked() -> ImportOptions {
    ImportOptions {
        accelerometer: true,
        ..Default::default()
    }
}

/// A CSV at 100 Hz: time, gyro (rad/s), accelerometer `acc(k)`.
fn csv(rows: usize, gyro: impl Fn(usize) -> f64, acc: impl Fn(usize) -> [f64; 3]) -> String {
    let mut t = String::from("time,gx,gy,gz,FreeAcc_X,FreeAcc_Y,FreeAcc_Z,acc_x,acc_y,acc_z\n");
    for k in 0..rows {
        let a = acc(k);
        t += &format!(
            "{:.2},{},0,0,0,0,0,{},{},{}\n",
            k as f64 / 100.0,
            gyro(k),
            a[0],
            a[1],
            a[2]
        );
    }
    t
}

/// The mean over exactly the first second's 100 rows (not the 101st at
/// t = 1 s), by hand; gravity-free FreeAcc columns are not used; units
/// read off the magnitude (m/s²).
#[test]
fn the_first_second_is_averaged() {
    let acc = |k: usize| [0.01 * k as f64, -0.3, 9.7];
    let im = import_bytes(csv(300, |_| 0.01, acc).as_bytes(), &asked()).unwrap();
    let a = im.report.accelerometer.unwrap();
    let names: Vec<&str> = a.columns.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["acc_x", "acc_y", "acc_z"]);
    assert_eq!((a.rows, a.lines), (100, [2, 101]));
    assert_eq!((a.units, a.units_from), (AccUnit::MPerS2, Found::Heuristic));
    let mean_x = (0..100).map(|k| 0.01 * k as f64).sum::<f64>() / 100.0; // 0.495
    let n = (mean_x * mean_x + 0.09 + 9.7 * 9.7).sqrt();
    let v = a.vertical().unwrap();
    for (got, want) in v.iter().zip([mean_x / n, -0.3 / n, 9.7 / n]) {
        assert!((got - want).abs() < 1e-12, "{v:?}");
    }
    // without the option nothing is read
    let plain = import_bytes(
        csv(300, |_| 0.01, acc).as_bytes(),
        &ImportOptions::default(),
    )
    .unwrap();
    assert!(plain.report.accelerometer.is_none());
}

/// Readings in g are told from their magnitude; a header unit wins.
#[test]
fn units_in_g() {
    let text = csv(200, |_| 0.0, |_| [0.0, 0.6, 0.8]);
    let a = import_bytes(text.as_bytes(), &asked())
        .unwrap()
        .report
        .accelerometer
        .unwrap();
    assert_eq!((a.units, a.units_from), (AccUnit::G, Found::Heuristic));
    // The mean is a floating-point sum of 100 readings (relative error up
    // to 100·2⁻⁵³ ≈ 1.1e-14), then normalised: 1e-13 bounds both.
    let v = a.vertical().unwrap();
    assert!(
        v[0] == 0.0 && (v[1] - 0.6).abs() < 1e-13 && (v[2] - 0.8).abs() < 1e-13,
        "{v:?}"
    );
    let stated = text.replace("acc_x,acc_y,acc_z", "acc_x (g),acc_y (g),acc_z (g)");
    let a = import_bytes(stated.as_bytes(), &asked())
        .unwrap()
        .report
        .accelerometer
        .unwrap();
    assert_eq!((a.units, a.units_from), (AccUnit::G, Found::Header));
}

/// A first second that turns, that accelerates, or a file without an
/// accelerometer: no vertical, and an error naming why and the option.
#[test]
fn refusals_say_why() {
    // |ω| reaches 0.5 rad/s at row 50
    let turning = csv(
        200,
        |k| if k == 50 { 0.5 } else { 0.0 },
        |_| [0.0, 0.0, 9.8],
    );
    let a = import_bytes(turning.as_bytes(), &asked())
        .unwrap()
        .report
        .accelerometer
        .unwrap();
    assert!(a.vertical.is_none());
    let e = a.vertical().unwrap_err();
    assert_eq!(e.field.as_deref(), Some("accelerometer"));
    assert!(
        e.message.contains("not still") && e.message.contains("0.5000 rad/s"),
        "{e}"
    );
    // a jolt of 2 m/s² along x: |a| 12 % off g
    let jolt = csv(
        200,
        |_| 0.0,
        |k| [if k == 10 { 5.0 } else { 0.0 }, 0.0, 9.8],
    );
    let a = import_bytes(jolt.as_bytes(), &asked())
        .unwrap()
        .report
        .accelerometer
        .unwrap();
    let e = a.vertical().unwrap_err();
    assert!(e.message.contains("% off g"), "{e}");
    // no accelerometer columns: an import error at the header
    let none = "time,gx,gy,gz\n".to_string()
        + &(0..20)
            .map(|k| format!("{:.2},0,0,0\n", k as f64 / 100.0))
            .collect::<String>();
    let e = import_bytes(none.as_bytes(), &asked()).unwrap_err();
    assert_eq!(
        (e.field.as_deref(), e.line),
        (Some("accelerometer"), Some(1))
    );
    assert!(e.message.contains("no accelerometer"), "{e}");
    // a bad accelerometer cell in the first second names its line and column
    let bad = csv(200, |_| 0.0, |_| [0.0, 0.0, 9.8]).replacen("0,0,9.8\n", "0,x,9.8\n", 3);
    let e = import_bytes(bad.as_bytes(), &asked()).unwrap_err();
    assert_eq!((e.line, e.column), (Some(2), Some(9)), "{e}");
}

/// Folder `name` of ../shared/data.
fn shared(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/data")
        .join(name);
    assert!(
        d.exists(),
        "{} is absent: this test needs the shared recordings",
        d.display()
    );
    d
}

/// The mean of `Acc_X/Y/Z` over the data rows `rows` of a tab-separated
/// export, parsed here from the text, normalised.
fn hand_vertical(path: &PathBuf, rows: std::ops::Range<usize>) -> [f64; 3] {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines().skip_while(|l| !l.starts_with("PacketCounter"));
    let header: Vec<&str> = lines.next().unwrap().split('\t').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let cols = [col("Acc_X"), col("Acc_Y"), col("Acc_Z")];
    let mut sum = [0.0; 3];
    let n = rows.len() as f64;
    for l in lines.skip(rows.start).take(rows.len()) {
        let cells: Vec<&str> = l.split('\t').collect();
        for a in 0..3 {
            sum[a] += cells[cols[a]].parse::<f64>().unwrap();
        }
    }
    let m = sum.map(|s| s / n);
    let norm = (m[0] * m[0] + m[1] * m[1] + m[2] * m[2]).sqrt();
    m.map(|x| x / norm)
}

fn angle_deg(a: [f64; 3], b: [f64; 3]) -> f64 {
    let dot: f64 = (0..3).map(|i| a[i] * b[i]).sum();
    let cross = [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ];
    let c = (cross[0] * cross[0] + cross[1] * cross[1] + cross[2] * cross[2]).sqrt();
    c.atan2(dot).to_degrees()
}

/// IPOL trials standing still at the start (100 Hz, one row per sample):
/// the vertical is the mean of the first 100 rows' Acc columns, to 1e-12;
/// trials whose first second sways (2-1, 4-1 lower back) are refused.
#[test]
#[ignore = "needs ../shared/data"]
fn ipol_first_still_second() {
    let d = shared("gait-ipol");
    for name in ["1-1_lb", "1-1_rf", "3-1_lb", "6-1_rf"] {
        let p = d.join(format!("{name}.txt"));
        let a = import_file(&p, &asked())
            .unwrap()
            .report
            .accelerometer
            .unwrap();
        assert_eq!((a.rows, a.lines), (100, [3, 102]), "{name}");
        let v = a.vertical().unwrap();
        let want = hand_vertical(&p, 0..100);
        for i in 0..3 {
            assert!((v[i] - want[i]).abs() < 1e-12, "{name}: {v:?} vs {want:?}");
        }
    }
    for name in ["2-1_lb", "4-1_lb"] {
        let a = import_file(&d.join(format!("{name}.txt")), &asked())
            .unwrap()
            .report
            .accelerometer
            .unwrap();
        assert!(
            a.vertical().unwrap_err().message.contains("not still"),
            "{name}"
        );
    }
}

/// The MT Manager exports (Moving Reality) find Acc_X/Y/Z, not FreeAcc_E/N/U;
/// their first second is already walking on the treadmill: refused.
#[test]
#[ignore = "needs ../shared/data"]
fn mt_manager_export_is_not_still_at_the_start() {
    let d = shared("gait-movingreality");
    let opts = ImportOptions {
        fs: Some(100.0),
        ..asked()
    };
    let p = d.join("pp12_1Reg_rightshank.txt");
    let a = import_file(&p, &opts)
        .unwrap()
        .report
        .accelerometer
        .unwrap();
    let names: Vec<&str> = a.columns.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["Acc_X", "Acc_Y", "Acc_Z"]);
    assert_eq!((a.rows, a.lines[0]), (100, 14));
    // the mean of the rows chosen, by hand, even though no vertical is given
    let m = hand_vertical(&p, 0..100);
    let norm = (a.mean[0] * a.mean[0] + a.mean[1] * a.mean[1] + a.mean[2] * a.mean[2]).sqrt();
    for i in 0..3 {
        assert!((a.mean[i] / norm - m[i]).abs() < 1e-12);
    }
    assert!(a.vertical().unwrap_err().message.contains("not still"));
    let (ok, _, err) = util::gyrodrift(&[
        "simulate",
        "--csv",
        p.to_str().unwrap(),
        "--fs",
        "100",
        "--vertical-from-acc",
        "--wn",
        "0.001",
        "--runs",
        "2",
        "--duration",
        "2",
        "--json",
    ]);
    assert!(
        !ok && err.contains("not still") && err.contains("accelerometer"),
        "{err}"
    );
}

/// `--vertical-from-acc` is `--vertical` with the vector it reads: the
/// same JSON, bit for bit (the vector printed exactly by `{:?}`).
#[test]
#[ignore = "needs ../shared/data"]
fn cli_vertical_from_acc_equals_vertical() {
    let p = shared("gait-ipol").join("1-1_lb.txt");
    let v = import_file(&p, &asked())
        .unwrap()
        .report
        .accelerometer
        .unwrap()
        .vertical()
        .unwrap();
    let given = format!("{:?},{:?},{:?}", v[0], v[1], v[2]);
    let run = |extra: &[&str]| {
        let mut args = vec![
            "simulate",
            "--csv",
            p.to_str().unwrap(),
            "--rb",
            "0.001,0.002,0.0",
            "--wn",
            "0.001",
            "--runs",
            "4",
            "--duration",
            "10",
            "--json",
        ];
        args.extend_from_slice(extra);
        let (ok, out, err) = util::gyrodrift(&args);
        assert!(ok, "{err}");
        out
    };
    let from_acc = run(&["--vertical-from-acc"]);
    assert!(from_acc.contains("\"tilt\"") && from_acc.contains("\"heading\""));
    assert_eq!(from_acc, run(&["--vertical", &given]));
}

/// The built-ins' vertical: shipped for every model, unit length, and for
/// a built-in `--vertical-from-acc` is `--vertical` with it, bit for bit.
#[test]
fn builtin_models_ship_a_unit_vertical() {
    for name in models::names() {
        let v = models::vertical(&name).unwrap();
        let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        assert!((n - 1.0).abs() < 1e-12, "{name}: |v| = {n}");
    }
    let v = models::vertical("shank").unwrap();
    let given = format!("{:?},{:?},{:?}", v[0], v[1], v[2]);
    let run = |extra: &[&str]| {
        let mut args = vec![
            "simulate",
            "--signal",
            "gait:shank",
            "--wn",
            "0.001",
            "--runs",
            "4",
            "--duration",
            "5",
            "--json",
        ];
        args.extend_from_slice(extra);
        let (ok, out, err) = util::gyrodrift(&args);
        assert!(ok, "{err}");
        out
    };
    assert_eq!(run(&["--vertical-from-acc"]), run(&["--vertical", &given]));
    let (ok, _, err) = util::gyrodrift(&[
        "simulate",
        "--omega",
        "0,0,1",
        "--vertical-from-acc",
        "--json",
    ]);
    assert!(!ok && err.contains("--vertical-from-acc needs"), "{err}");
}

/// The lower back's vertical at its typical stride's phase 0 is within 8°
/// of the standing vertical averaged over the six trials it pools (each
/// trial's first-second mean, normalised; 5.6° measured): walking leans
/// the trunk forward by a few degrees and the stride's phase-0
/// acceleration adds a little. Single trials differ more (3.6°–25°: the
/// sensor sits differently on each subject), hence the average.
#[test]
#[ignore = "needs ../shared/data"]
fn lower_back_vertical_is_near_the_standing_one() {
    let d = shared("gait-ipol");
    let model = models::vertical("lower-back").unwrap();
    let mut sum = [0.0; 3];
    for trial in ["1-1", "2-1", "3-1", "4-1", "5-1", "6-1"] {
        let a = import_file(&d.join(format!("{trial}_lb.txt")), &asked())
            .unwrap()
            .report
            .accelerometer
            .unwrap();
        let n = (a.mean[0] * a.mean[0] + a.mean[1] * a.mean[1] + a.mean[2] * a.mean[2]).sqrt();
        (0..3).for_each(|i| sum[i] += a.mean[i] / n);
    }
    let angle = angle_deg(model, sum);
    eprintln!("{angle:.2}° between the trials' standing vertical and gait:lower-back's");
    assert!(angle < 8.0, "{angle}°");
}
