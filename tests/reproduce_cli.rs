//! `gyrodrift reproduce` end to end with few runs: every CSV, plot and the
//! report are written, each finding is marked, and the deterministic
//! findings (which do not depend on the number of runs) are reproduced;
//! findings.json is complete, its verdicts follow their rules, and its
//! tests equal scipy's on the per-run samples.

use crate::util::gyrodrift;
use serde_json::Value;
use std::path::PathBuf;

#[test]
fn reproduce_writes_every_figure_and_the_report() {
    let dir = std::env::temp_dir().join(format!("gyrodrift-reproduce-test-{}", std::process::id()));
    let (ok, _, err) = gyrodrift(&[
        "reproduce",
        "--out",
        dir.to_str().unwrap(),
        "--runs",
        "20",
        "--threads",
        "2",
    ]);
    assert!(ok, "{err}");
    for f in [
        "fig3_levels.csv",
        "fig3_fits.csv",
        "fig3_levels.svg",
        "fig4_sphere.csv",
        "fig4_sphere_rb.svg",
        "fig4_sphere_sf.svg",
        "fig4_sphere_wn.svg",
        "fig4_sphere_bi.svg",
        "fig5_magnitude.csv",
        "fig5_magnitude.svg",
        "appendix_a9.csv",
        "appendix_a9.svg",
        "fig6_sites.csv",
        "findings.json",
        "fig7_sphere_directional.csv",
        "fig7_sphere_rb.svg",
        "report.md",
    ] {
        let meta = std::fs::metadata(dir.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert!(meta.len() > 200, "{f} is nearly empty");
    }
    let svg = std::fs::read_to_string(dir.join("fig5_magnitude.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("</svg>"));
    let csv = std::fs::read_to_string(dir.join("fig4_sphere.csv")).unwrap();
    assert_eq!(
        csv.lines().count(),
        1 + 2 * 881 + 2 * 46,
        "header + rb, sf on 881 directions + wn, bi on 46"
    );
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    let rows: Vec<&str> = report
        .lines()
        .filter(|l| l.starts_with("| ") && (l.ends_with("| yes |") || l.ends_with("| **no** |")))
        .collect();
    assert_eq!(rows.len(), IDS.len(), "{report}");
    // the deterministic findings do not depend on the number of runs
    for id in [
        "f5.sf.linear",
        "f4.rb.max_aligned",
        "d.spread",
        "a9",
        "f5.rb.asymptote",
        "f7.same_as_fig5d",
    ] {
        let row = rows
            .iter()
            .find(|r| r.starts_with(&format!("| {id} |")))
            .unwrap_or_else(|| panic!("no row for {id}"));
        assert!(row.ends_with("| yes |"), "{row}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// Every id of issue 14, in the paper's order.
const IDS: [&str; 28] = [
    "f2.pelvis_mean",
    "f2.shank_mean",
    "f2.centroid",
    "f3.rb.linear",
    "f3.sf.linear",
    "f3.wn.linear",
    "f3.bi.linear",
    "f3.wn.sites",
    "f3.bi.sites",
    "f3.sf.sites",
    "f3.rb.sites",
    "f4.only_rb",
    "f4.rb.max_aligned",
    "f5.wn.kw",
    "f5.bi.kw",
    "f5.bi.mwu_first",
    "f5.extremes",
    "f5.sf.linear",
    "f5.sf.dist_diff",
    "f5.rb.dist_diff",
    "f5.rb.asymptote",
    "f5.bi.asymptote",
    "f6.pelvis",
    "f6.shank",
    "f7.max_aligned",
    "f7.same_as_fig5d",
    "d.spread",
    "a9",
];

fn num(f: &Value, k: &str) -> f64 {
    f["ours"][k]
        .as_f64()
        .unwrap_or_else(|| panic!("{}: no number `{k}`", f["id"]))
}

fn test_p(f: &Value) -> f64 {
    f["test"]["p_value"]
        .as_f64()
        .unwrap_or_else(|| panic!("{}: no test", f["id"]))
}

/// The verdict of finding `f` by the rule its row states, from its numbers.
fn verdict_by_rule(f: &Value) -> bool {
    let n = |k| num(f, k);
    let parallel = |b: f64| b.abs() < 1e-6 || (b - 180.0).abs() < 1e-6;
    match f["id"].as_str().unwrap() {
        "f2.pelvis_mean" => (n("mean_rad_s") / 0.53).max(0.53 / n("mean_rad_s")) <= 1.5,
        "f2.shank_mean" => (n("mean_rad_s") / 1.76).max(1.76 / n("mean_rad_s")) <= 1.5,
        "f2.centroid" => n("pelvis_norm") < n("shank_norm"),
        id if id.ends_with(".linear") && id.starts_with("f3.") => {
            n("r2_pelvis") >= 0.985 && n("r2_shank") >= 0.985
        }
        "f3.wn.sites" => test_p(f) >= 0.05 / 10.0 && n("lowest_p") == test_p(f),
        "f3.bi.sites" => test_p(f) < 0.01 && n("pelvis_mean_deg") > n("shank_mean_deg"),
        "f3.sf.sites" | "f3.rb.sites" => n("smallest_gap_deg") > 0.0,
        "f4.only_rb" => {
            n("rb_relative_spread") > 0.1
                && n("sf_relative_spread") < 1e-6
                && n("wn_kruskal_p") >= 0.05
                && n("bi_kruskal_p") >= 0.05
        }
        "f4.rb.max_aligned" | "f7.max_aligned" => {
            parallel(n("beta_at_max_deg")) && (n("beta_at_min_deg") - 90.0).abs() < 1e-6
        }
        "f5.wn.kw" => test_p(f) >= 0.05 && n("df") == 10.0,
        "f5.bi.kw" => test_p(f) < 0.001 && n("df") == 10.0,
        "f5.bi.mwu_first" => test_p(f) < 0.001 && n("mean_low_deg") > n("mean_high_deg"),
        "f5.extremes" => test_p(f) >= 0.05 / n("tests"),
        "f5.sf.linear" => n("lowest_r2") > 0.999,
        "f5.sf.dist_diff" => n("largest_difference_deg") < 1e-6,
        "f5.rb.dist_diff" => n("difference_deg") > 0.0 && (n("difference_deg") - 7.25).abs() <= 1.0,
        "f5.rb.asymptote" => n("largest_tail_share") < 0.1,
        "f5.bi.asymptote" => n("last_deg") < n("first_deg") && n("tail_share") < 0.1,
        "f6.pelvis" => {
            n("relative_change").abs() < 0.01
                && (n("along_shank_deg") / n("homogeneous_deg") - 1.0 - n("relative_change")).abs()
                    < 1e-12
        }
        "f6.shank" => {
            n("shank_along_deg") > n("shank_homogeneous_deg")
                && n("gap_along_deg") < n("gap_homogeneous_deg")
        }
        "f7.same_as_fig5d" => n("average_difference_deg") < 1e-6,
        "d.spread" => (n("spread_deg") - 8.0).abs() <= 1.0,
        "a9" => n("a9_worst_deg") < 0.01 * n("largest_deg") && n("exact_worst_deg") < 1e-6,
        id => panic!("no rule for {id}"),
    }
}

/// `reproduce --runs 50` (the committed run of tests/fixtures/paper50):
/// findings.json holds every id of the issue with the paper's value and
/// ours, each verdict follows from its numbers by its rule (the second
/// readings too), the per-run samples equal the committed ones bit for bit,
/// and every test statistic and p-value equals scipy's on those samples
/// (recorded by `scripts/scipy_reference.py --paper tests/fixtures/paper50`)
/// to 1e-6 (relative above 1).
#[test]
fn findings_are_complete_follow_their_rules_and_match_scipy() {
    let dir = std::env::temp_dir().join(format!("gyrodrift-findings-test-{}", std::process::id()));
    let (ok, _, err) = gyrodrift(&["reproduce", "--out", dir.to_str().unwrap(), "--runs", "50"]);
    assert!(ok, "{err}");
    let f: Vec<Value> =
        serde_json::from_str(&std::fs::read_to_string(dir.join("findings.json")).unwrap()).unwrap();
    let ids: Vec<&str> = f.iter().map(|x| x["id"].as_str().unwrap()).collect();
    assert_eq!(ids, IDS);
    for x in &f {
        for k in ["statement", "paper", "ours_text", "rule"] {
            assert!(!x[k].as_str().unwrap().is_empty(), "{}: empty {k}", x["id"]);
        }
        assert!(
            !x["ours"].as_object().unwrap().is_empty(),
            "{}: no numbers",
            x["id"]
        );
        assert_eq!(
            x["reproduced"].as_bool().unwrap(),
            verdict_by_rule(x),
            "{}",
            x["id"]
        );
        if !x["second_reading"].is_null() {
            let s = &x["second_reading"];
            assert_eq!(
                s["reproduced"].as_bool().unwrap(),
                verdict_by_rule(s),
                "{} (second reading)",
                x["id"]
            );
        }
    }
    let fixtures = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/paper50");
    for e in std::fs::read_dir(&fixtures).unwrap() {
        let name = e.unwrap().file_name().into_string().unwrap();
        if name.starts_with("samples_") {
            let ours = std::fs::read_to_string(dir.join(&name)).unwrap();
            assert!(
                ours == std::fs::read_to_string(fixtures.join(&name)).unwrap(),
                "{name} differs from the committed run"
            );
        }
    }
    let scipy: Value =
        serde_json::from_str(&std::fs::read_to_string(fixtures.join("scipy.json")).unwrap())
            .unwrap();
    let mut checked = 0;
    for x in f.iter().chain(
        f.iter()
            .filter_map(|x| x.get("second_reading").filter(|s| !s.is_null())),
    ) {
        let Some(t) = x["test"].as_object() else {
            continue;
        };
        let key = format!("{} {}", x["id"].as_str().unwrap(), t["groups"]);
        let want = &scipy["tests"][&key];
        assert!(want.is_object(), "no scipy value for {key}");
        for (ours, theirs) in [("statistic", "statistic"), ("p_value", "p")] {
            let (a, b) = (t[ours].as_f64().unwrap(), want[theirs].as_f64().unwrap());
            assert!(
                (a - b).abs() <= 1e-6 * b.abs().max(1.0),
                "{key} {ours}: {a} vs scipy {b}"
            );
        }
        checked += 1;
    }
    assert_eq!(
        checked,
        6 + 2,
        "every test: 6 findings and 2 second readings"
    );
    std::fs::remove_dir_all(&dir).ok();
}
