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
/// t = 1 s), each carried back to the first sample by the rotation about
/// x at 0.01 rad/s, by hand with rotation matrices; gravity-free FreeAcc
/// columns are not used; units read off the magnitude (m/s²).
#[test]
fn the_first_second_is_carried_back_and_averaged() {
    let acc = |k: usize| [0.01 * k as f64, -0.3, 9.7];
    let im = import_bytes(csv(300, |_| 0.01, acc).as_bytes(), &asked()).unwrap();
    let a = im.report.accelerometer.unwrap();
    let names: Vec<&str> = a.columns.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["acc_x", "acc_y", "acc_z"]);
    assert_eq!((a.rows, a.lines, a.start), (100, [2, 101], 0.0));
    assert_eq!((a.units, a.units_from), (AccUnit::MPerS2, Found::Heuristic));
    // Q_k turns by 0.01 rad/s · k · 0.01 s about x: a_k carried = R_x(φ_k) a_k
    let mut sum = [0.0; 3];
    for k in 0..100 {
        let [x, y, z] = acc(k);
        let (s, c) = (1e-4 * k as f64).sin_cos();
        let carried = [x, c * y - s * z, s * y + c * z];
        (0..3).for_each(|i| sum[i] += carried[i]);
    }
    let n = (sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2]).sqrt();
    let v = a.vertical().unwrap();
    for (got, want) in v.iter().zip(sum.map(|x| x / n)) {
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

/// A recording that turns about z at 1 rad/s for 1.5 s, then stands still:
/// the still second is the first after the turn (row 150: sample 149 still
/// turns), and its readings are carried back by the 1.5 rad turned,
/// R_z(1.5)·a/|a|; with a dropped row the time column places the rows.
#[test]
fn the_first_still_second_later_in_the_recording() {
    let a_still = [0.5, -1.2, 9.6];
    let gyro = |k: usize| if k < 150 { 1.0 } else { 0.0 };
    let acc = |k: usize| if k < 150 { [0.0, 9.8, 0.0] } else { a_still };
    // csv() puts the gyro on x: put it on z for this test
    let text: String = csv(400, gyro, acc)
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i == 0 {
                return format!("{l}\n");
            }
            let mut c: Vec<&str> = l.split(',').collect();
            c.swap(1, 3);
            format!("{}\n", c.join(","))
        })
        .collect();
    let (s, c) = 1.5f64.sin_cos();
    let n = (a_still.iter().map(|x| x * x).sum::<f64>()).sqrt();
    let [x, y, z] = a_still.map(|v| v / n);
    let want = [c * x - s * y, s * x + c * y, z];
    let check = |text: &str, lines: [usize; 2]| {
        let a = import_bytes(text.as_bytes(), &asked())
            .unwrap()
            .report
            .accelerometer
            .unwrap();
        assert_eq!((a.rows, a.lines), (100, lines));
        assert!((a.start - 1.5).abs() < 1e-12, "{}", a.start);
        assert!(
            (a.carried_deg - 1.5f64.to_degrees()).abs() < 1e-9,
            "{}",
            a.carried_deg
        );
        let v = a.vertical().unwrap();
        for i in 0..3 {
            assert!((v[i] - want[i]).abs() < 1e-12, "{v:?} vs {want:?}");
        }
    };
    check(&text, [152, 251]);
    // drop the row at t = 0.50 s: the time column still places row 150 at 1.5 s
    let dropped: String = text
        .lines()
        .filter(|l| !l.starts_with("0.50,"))
        .map(|l| format!("{l}\n"))
        .collect();
    check(&dropped, [151, 250]);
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

/// A recording that turns, or jolts, in every second: no vertical, and an
/// error naming why (the first second's figures) and the option.
#[test]
fn refusals_say_why() {
    // |ω| reaches 0.5 rad/s at every 50th row
    let turning = csv(
        300,
        |k| if k % 50 == 10 { 0.5 } else { 0.0 },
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
        e.message.contains("no second of the recording is still")
            && e.message.contains("0.5000 rad/s"),
        "{e}"
    );
    // a jolt of 5 m/s² along x at every 60th row: |a| 12 % off g
    let jolt = csv(
        300,
        |_| 0.0,
        |k| [if k % 60 == 10 { 5.0 } else { 0.0 }, 0.0, 9.8],
    );
    let a = import_bytes(jolt.as_bytes(), &asked())
        .unwrap()
        .report
        .accelerometer
        .unwrap();
    let e = a.vertical().unwrap_err();
    assert!(e.message.contains("% off g"), "{e}");
    // one turn in the first second only: the second after it is still
    let once = csv(
        300,
        |k| if k == 50 { 0.5 } else { 0.0 },
        |_| [0.0, 0.0, 9.8],
    );
    let a = import_bytes(once.as_bytes(), &asked())
        .unwrap()
        .report
        .accelerometer
        .unwrap();
    assert_eq!(a.lines[0], 53, "row 51, after the turning sample 50");
    assert!(a.vertical.is_some());
    // no accelerometer columns: the gyro imports, and the vertical's error
    // is at the header
    let none = "time,gx,gy,gz\n".to_string()
        + &(0..200)
            .map(|k| format!("{:.2},0,0,0\n", k as f64 / 100.0))
            .collect::<String>();
    let im = import_bytes(none.as_bytes(), &asked()).unwrap();
    assert_eq!(im.signal.len(), 200);
    let e = im.report.accelerometer.unwrap().vertical().unwrap_err();
    assert_eq!(
        (e.field.as_deref(), e.line),
        (Some("accelerometer"), Some(1))
    );
    assert!(
        e.message.contains("no accelerometer x, y, z columns"),
        "{e}"
    );
    // a bad accelerometer cell in the first second: the gyro imports, and
    // the vertical's error names its line and column
    let bad = csv(200, |_| 0.0, |_| [0.0, 0.0, 9.8]).replacen("0,0,9.8\n", "0,x,9.8\n", 3);
    let im = import_bytes(bad.as_bytes(), &asked()).unwrap();
    assert_eq!(im.signal.len(), 200);
    let e = im.report.accelerometer.unwrap().vertical().unwrap_err();
    assert_eq!(e.line, Some(2), "{e}");
    assert!(e.message.contains("column 9 (`acc_y`)"), "{e}");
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

/// The `Acc_X/Y/Z` and `Gyr_X/Y/Z` (rad/s) columns of a tab-separated
/// export's data rows, parsed here from the text.
fn acc_and_gyro(path: &PathBuf) -> Vec<([f64; 3], [f64; 3])> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines().skip_while(|l| !l.starts_with("PacketCounter"));
    let header: Vec<&str> = lines.next().unwrap().split('\t').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let acc = [col("Acc_X"), col("Acc_Y"), col("Acc_Z")];
    let gyr = [col("Gyr_X"), col("Gyr_Y"), col("Gyr_Z")];
    lines
        .map(|l| {
            let cells: Vec<&str> = l.split('\t').collect();
            let num = |i: usize| cells[i].parse::<f64>().unwrap();
            (acc.map(num), gyr.map(num))
        })
        .collect()
}

/// The vertical at the first row from the rows `rows` (one per sample at
/// `fs`, Hz): each Acc reading carried back by the orientation integrated
/// here with nalgebra's `from_scaled_axis` steps, the mean normalised.
fn hand_vertical(data: &[([f64; 3], [f64; 3])], rows: std::ops::Range<usize>, fs: f64) -> [f64; 3] {
    use nalgebra::{UnitQuaternion, Vector3};
    let mut q = UnitQuaternion::identity();
    let mut sum = Vector3::zeros();
    for (k, (a, w)) in data.iter().enumerate().take(rows.end) {
        if k >= rows.start {
            sum += q * Vector3::from(*a);
        }
        q *= UnitQuaternion::from_scaled_axis(Vector3::from(*w) / fs);
    }
    sum.normalize().into()
}

/// The first start row whose 100 rows are still by the rule, brute force:
/// |ω| ≤ 0.1 rad/s and ||a| − g| ≤ 10 % of g on every row.
fn first_still_row(data: &[([f64; 3], [f64; 3])]) -> Option<usize> {
    let norm = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let still =
        |(a, w): &([f64; 3], [f64; 3])| norm(*w) <= 0.1 && (norm(*a) - 9.80665).abs() <= 0.980665;
    (0..data.len().saturating_sub(99)).find(|&s| data[s..s + 100].iter().all(still))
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

/// IPOL trials (100 Hz, one row per sample): standing still at the start,
/// the vertical is the mean of the first 100 rows' Acc columns carried
/// back; where the first second sways (2-1, 4-1 lower back) the first
/// still second comes later — both the row a brute-force search finds and
/// the vertical computed here, to 1e-12.
#[test]
#[ignore = "needs ../shared/data"]
fn ipol_first_still_second() {
    let d = shared("gait-ipol");
    for (name, at_start) in [
        ("1-1_lb", true),
        ("1-1_rf", true),
        ("3-1_lb", true),
        ("6-1_rf", true),
        ("2-1_lb", false),
        ("4-1_lb", false),
    ] {
        let p = d.join(format!("{name}.txt"));
        let a = import_file(&p, &asked())
            .unwrap()
            .report
            .accelerometer
            .unwrap();
        let data = acc_and_gyro(&p);
        let s0 = first_still_row(&data).unwrap();
        assert_eq!(s0 == 0, at_start, "{name}: still from row {s0}");
        assert_eq!((a.rows, a.lines), (100, [s0 + 3, s0 + 102]), "{name}");
        assert!((a.start - s0 as f64 / 100.0).abs() < 1e-12, "{name}");
        let v = a.vertical().unwrap();
        let want = hand_vertical(&data, s0..s0 + 100, 100.0);
        for i in 0..3 {
            assert!((v[i] - want[i]).abs() < 1e-12, "{name}: {v:?} vs {want:?}");
        }
    }
}

/// The MT Manager exports (Moving Reality) find Acc_X/Y/Z, not FreeAcc_E/N/U;
/// they walk on the treadmill throughout (no 100 rows pass the rule, by
/// brute force): refused, with the first second's figures, in the
/// importer and in the CLI.
#[test]
#[ignore = "needs ../shared/data"]
fn mt_manager_export_has_no_still_second() {
    let d = shared("gait-movingreality");
    let opts = ImportOptions {
        fs: Some(100.0),
        ..asked()
    };
    let p = d.join("pp12_1Reg_rightshank.txt");
    assert_eq!(first_still_row(&acc_and_gyro(&p)), None);
    let a = import_file(&p, &opts)
        .unwrap()
        .report
        .accelerometer
        .unwrap();
    let names: Vec<&str> = a.columns.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["Acc_X", "Acc_Y", "Acc_Z"]);
    assert_eq!((a.rows, a.lines[0]), (100, 14));
    let e = a.vertical().unwrap_err().message.clone();
    assert!(e.contains("no second of the recording is still"), "{e}");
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
        !ok && err.contains("no second of the recording is still") && err.contains("accelerometer"),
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
        (out, err)
    };
    let (from_acc, said) = run(&["--vertical-from-acc"]);
    assert!(from_acc.contains("\"tilt\"") && from_acc.contains("\"heading\""));
    assert_eq!(from_acc, run(&["--vertical", &given]).0);
    // Where it came from, in the words the page's offer uses (its first
    // still second is its first second).
    assert!(
        said.contains("vertical from the accelerometer: the mean accelerometer over the first still second, at 0.00 s (lines ")
            && said.contains(" rows), carried back to the first sample by the recording's rotation of "),
        "{said}"
    );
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
/// trial's vertical from its first still second; 5.6° measured): walking leans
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
        let v = a.vertical().unwrap();
        (0..3).for_each(|i| sum[i] += v[i]);
    }
    let angle = angle_deg(model, sum);
    eprintln!("{angle:.2}° between the trials' standing vertical and gait:lower-back's");
    assert!(angle < 8.0, "{angle}°");
}
