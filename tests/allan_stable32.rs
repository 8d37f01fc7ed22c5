//! `gyrodrift allan` against Stable32, the reference program of the
//! time-and-frequency field, on the GPS 1PPS phase data of
//! ../shared/data/allan-gps (README there): the fractional frequency
//! y_k = (x_{k+1} − x_k)/τ₀ (τ₀ = 1 s) through the CLI, compared with
//! Stable32 1.60's overlapping-ADEV octave table — deviations, noise
//! types (α) and 68.3 % intervals — and the noise types of its ADEV decade
//! table (the identification does not depend on the estimator).

use crate::util::gyrodrift;
use serde_json::Value;
use std::io::Read;
use std::path::PathBuf;

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/data/allan-gps")
        .join(name)
}

/// The phase samples (s) of the gzipped file, `#` comment lines skipped.
fn phase() -> Vec<f64> {
    let f = std::fs::File::open(data("gps_1pps_phase_data.txt.gz")).expect("the GPS phase data");
    let mut text = String::new();
    flate2::read::GzDecoder::new(f)
        .read_to_string(&mut text)
        .unwrap();
    text.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
        .map(|l| l.parse().unwrap())
        .collect()
}

/// One row of a Stable32 table.
struct Row {
    m: usize,
    terms: usize,
    alpha: i32,
    min: f64,
    sigma: f64,
    max: f64,
}

fn table(name: &str) -> Vec<Row> {
    std::fs::read_to_string(data(name))
        .unwrap()
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .map(|l| {
            let c: Vec<&str> = l.split_whitespace().collect();
            Row {
                m: c[0].parse().unwrap(),
                terms: c[2].parse().unwrap(),
                alpha: c[3].parse().unwrap(),
                min: c[4].parse().unwrap(),
                sigma: c[5].parse().unwrap(),
                max: c[6].parse().unwrap(),
            }
        })
        .collect()
}

fn fractional_frequency(x: &[f64]) -> Vec<f64> {
    x.windows(2).map(|w| w[1] - w[0]).collect() // τ₀ = 1 s
}

/// Acceptance: deviations within 1e-4 relative, the noise type equal at
/// ≥ 90 % of the τ, the interval bounds within 1e-3 where it is. The
/// table prints 5 significant digits (a rounding of ≤ 1e-4 relative);
/// Stable32's confidence factor is 0.683, the CLI's default. The noise
/// types agree at all 16 τ (the last, m = 32768, has 7 averages: the
/// previous τ's type, as Stable32 gives).
#[test]
#[ignore = "needs ../shared/data"]
fn cli_matches_stable32_overlapping_adev_table() {
    let y = fractional_frequency(&phase());
    assert_eq!(y.len(), 241_217);
    let dir = std::env::temp_dir().join(format!("gyrodrift-stable32-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("gps_y.txt");
    let text: String = y.iter().map(|v| format!("{v:e}\n")).collect();
    std::fs::write(&file, text).unwrap();
    let (ok, out, err) = gyrodrift(&["allan", file.to_str().unwrap(), "--fs", "1", "--json"]);
    std::fs::remove_dir_all(&dir).ok();
    assert!(ok, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let points = v["axes"][0]["adev"]["points"].as_array().unwrap();
    let rows = table("stable32_OADEV_octave.txt");
    let mut same = Vec::new();
    let mut differ = Vec::new();
    for r in &rows {
        let p = points
            .iter()
            .find(|p| p["m"].as_u64() == Some(r.m as u64))
            .unwrap_or_else(|| panic!("no point at m = {}", r.m));
        let f = |k: &str| p[k].as_f64().unwrap();
        let rel = |a: f64, b: f64| (a / b - 1.0).abs();
        assert_eq!(
            p["terms"].as_u64(),
            Some(r.terms as u64),
            "terms at m = {}",
            r.m
        );
        assert!(
            rel(f("adev"), r.sigma) < 1e-4,
            "m = {}: {} vs Stable32 {}",
            r.m,
            f("adev"),
            r.sigma
        );
        let alpha = p["alpha"].as_i64().unwrap() as i32;
        println!(
            "m = {:>5}: α {alpha:>2} ({}) vs Stable32 {:>2}; interval {:.5e}–{:.5e} vs {:.4e}–{:.4e}",
            r.m, p["noise_id"], r.alpha, f("ci_low"), f("ci_high"), r.min, r.max
        );
        if alpha != r.alpha {
            differ.push(r.m);
            continue;
        }
        same.push(r.m);
        assert!(
            rel(f("ci_low"), r.min) < 1e-3,
            "m = {}: low {} vs {}",
            r.m,
            f("ci_low"),
            r.min
        );
        assert!(
            rel(f("ci_high"), r.max) < 1e-3,
            "m = {}: high {} vs {}",
            r.m,
            f("ci_high"),
            r.max
        );
    }
    assert!(
        same.len() * 10 >= rows.len() * 9,
        "noise type differs from Stable32's at m = {differ:?}"
    );
    assert!(
        differ.is_empty(),
        "noise type differs from Stable32's at m = {differ:?}"
    );
}

/// The decade table's noise types (non-overlapping ADEV in Stable32; the
/// identification is the same): lag-1 ACF up to m = 4000, B1 with R(n) at
/// m = 10000 (24 averages: flicker phase) and 20000 (12: white rate), the
/// previous τ's type at m = 40000 (6 averages) — all 15 as Stable32.
#[test]
#[ignore = "needs ../shared/data"]
fn noise_types_match_stable32_decade_table() {
    let y = fractional_frequency(&phase());
    let rows = table("stable32_ADEV_decade.txt");
    let ms: Vec<usize> = rows.iter().map(|r| r.m).collect();
    let a = gyrodrift::allan::oadev_at(&y, 1.0, &ms, 0.683).unwrap();
    let got: Vec<(usize, i32, String)> = a
        .points
        .iter()
        .map(|p| (p.m, p.alpha, format!("{:?}", p.noise_id)))
        .collect();
    let want: Vec<(usize, i32)> = rows.iter().map(|r| (r.m, r.alpha)).collect();
    assert_eq!(
        got.iter().map(|g| (g.0, g.1)).collect::<Vec<_>>(),
        want,
        "{got:?}"
    );
}
