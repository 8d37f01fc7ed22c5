//! Every quantitative statement of the paper's Results (§3.1–3.2) beside
//! our numbers: one [`Finding`] per id, with the rule that turns the
//! numbers into the verdict, and the per-run samples ([`samples`]) behind
//! each test.
//!
//! Rules, by kind of statement: a test is reproduced when ours reaches the
//! same conclusion at the same α (0.05 unless the paper states a bound;
//! Bonferroni over a family of tests); a comparison when the direction and
//! ordering agree; a magnitude of the signals themselves (our walkers are
//! not the paper's) within a factor of 1.5; a fit when R² rounds to the
//! paper's 0.99 (≥ 0.985). Each row states its own rule.
//!
//! Readings where the paper is ambiguous: an "RMS difference" between two
//! curves is the root mean square over the 11 levels of the difference of
//! the mean RMS errors; the directions of Fig. 5 are β = 0, 30, 60, 90°
//! (0 aligned, 90 orthogonal, 30 and 60 intermediate); the sites' tests are
//! Student's t on the per-run RMS (t(998) for 2 × 500 runs).

use super::{Sample, Tables, BETAS, SITES};
use crate::error::Result;
use crate::noise::NoiseKind;
use crate::stats::{kruskal_wallis, mann_whitney_u, polyfit, student_t, TestResult};
use crate::study::{levels, magnitude, max_level, JobOutput};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// A test behind a finding: which, its statistic, p and the sample groups
/// (in `samples_<id>.csv` beside the report).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TestReport {
    /// `student_t`, `mann_whitney_u` or `kruskal_wallis`.
    pub name: String,
    /// t, U or H.
    pub statistic: f64,
    /// p-value (two-sided; upper tail for H).
    pub p_value: f64,
    /// Degrees of freedom (t, H).
    pub df: Option<f64>,
    /// The groups compared, in order.
    pub groups: Vec<String>,
}

/// One statement of the paper beside ours.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Finding {
    /// Stable id (`f3.bi.sites`, …).
    pub id: String,
    /// The paper's statement.
    pub statement: String,
    /// The paper's numbers, as stated.
    pub paper: String,
    /// Our numbers, by name (units in the names: `_deg`, `_rad_s`).
    pub ours: BTreeMap<String, f64>,
    /// Our numbers in words.
    pub ours_text: String,
    /// The test behind it, when it is a test.
    pub test: Option<TestReport>,
    /// How `reproduced` follows from `ours` and `test`.
    pub rule: String,
    /// The verdict.
    pub reproduced: bool,
    /// The same statement with `gait:lower-back` (IPOL) as the pelvis.
    pub second_reading: Option<Box<Finding>>,
}

fn finding(id: &str, statement: &str, paper: &str, rule: &str) -> Finding {
    Finding {
        id: id.into(),
        statement: statement.into(),
        paper: paper.into(),
        ours: BTreeMap::new(),
        ours_text: String::new(),
        test: None,
        rule: rule.into(),
        reproduced: false,
        second_reading: None,
    }
}

impl Finding {
    fn with(mut self, values: &[(&str, f64)]) -> Self {
        self.ours
            .extend(values.iter().map(|(k, v)| (k.to_string(), *v)));
        self
    }
    fn text(mut self, t: String) -> Self {
        self.ours_text = t;
        self
    }
    fn verdict(mut self, ok: bool) -> Self {
        self.reproduced = ok;
        self
    }
    fn tested(mut self, name: &str, r: &TestResult, groups: Vec<String>) -> Self {
        self.test = Some(TestReport {
            name: name.into(),
            statistic: r.statistic,
            p_value: r.p_value,
            df: r.df,
            groups,
        });
        self
    }
}

const KINDS: [NoiseKind; 4] = NoiseKind::ALL;
const LEVELS: usize = 11;

/// Group name of a level sample.
fn level_group(site: &str, level: usize) -> String {
    format!("{site} level {level}")
}

/// Group name of a magnitude sample.
fn magnitude_group(kind: NoiseKind, beta: f64, m: f64) -> String {
    format!("{} β = {beta}° |ω| = {m}", kind.code())
}

/// The per-run samples behind the tests, from the outputs of the Fig. 3
/// levels part (`p3`, `o3`) and of the Fig. 5 stochastic part (`p5`, `o5`).
pub fn samples(
    p3: &levels::Params,
    o3: &[JobOutput],
    p5: &magnitude::Params,
    o5: &[JobOutput],
) -> Vec<Sample> {
    let mut v = Vec::new();
    let nk = p3.kinds.len();
    let lvl = |s: usize, k: NoiseKind, l: usize| {
        let ki = p3.kinds.iter().position(|x| *x == k).expect("kind in p3");
        o3[(s * nk + ki) * LEVELS + l].rms_runs_deg.clone()
    };
    for (s, site) in SITES.iter().enumerate() {
        v.push(Sample {
            test: "f3.bi.sites".into(),
            group: level_group(site, 10),
            rms_deg: lvl(s, NoiseKind::BiasInstability, 10),
        });
        for l in 1..LEVELS {
            v.push(Sample {
                test: "f3.wn.sites".into(),
                group: level_group(site, l),
                rms_deg: lvl(s, NoiseKind::WhiteNoise, l),
            });
        }
    }
    let nm = p5.magnitudes.len();
    let mag = |ki: usize, bi: usize, mi: usize| {
        o5[(ki * p5.betas_deg.len() + bi) * nm + mi]
            .rms_runs_deg
            .clone()
    };
    for (ki, k) in p5.kinds.iter().enumerate() {
        for (bi, b) in p5.betas_deg.iter().enumerate() {
            for (mi, m) in p5.magnitudes.iter().enumerate() {
                let g = magnitude_group(*k, *b, *m);
                if bi == 0 {
                    v.push(Sample {
                        test: format!("f5.{}.kw", k.code()),
                        group: g.clone(),
                        rms_deg: mag(ki, bi, mi),
                    });
                }
                if bi == 0 && mi <= 1 && *k == NoiseKind::BiasInstability {
                    v.push(Sample {
                        test: "f5.bi.mwu_first".into(),
                        group: g.clone(),
                        rms_deg: mag(ki, bi, mi),
                    });
                }
                if *b == 0.0 || *b == 90.0 {
                    v.push(Sample {
                        test: "f5.extremes".into(),
                        group: g,
                        rms_deg: mag(ki, bi, mi),
                    });
                }
            }
        }
    }
    v
}

/// Every finding, in the paper's order.
pub fn findings(t: &Tables) -> Result<Vec<Finding>> {
    let mut v = f2(t);
    v.extend(f3_linear(t));
    v.extend(f3_sites(t)?);
    v.extend(f4(t));
    v.extend(f5_tests(t)?);
    v.extend(f5_curves(t)?);
    v.extend(f6(t));
    v.extend(f7(t));
    v.push(spread(t));
    v.push(appendix_a9(t));
    Ok(v)
}

fn shape(site: &str) -> crate::signal::gait::StrideShape {
    crate::signal::gait::models::builtin(site.trim_start_matches("gait:"))
        .map(|m| m.shape())
        .expect("a built-in site model")
}

fn within_factor(ours: f64, paper: f64, f: f64) -> bool {
    ours / paper <= f && paper / ours <= f
}

fn f2(_t: &Tables) -> Vec<Finding> {
    let (pel, sha, ipol) = (shape(SITES[0]), shape(SITES[1]), shape(SITES[2]));
    let mean =
        |id: &str, what: &str, paper: f64, s: &crate::signal::gait::StrideShape, site: &str| {
            finding(
                id,
                &format!("Mean |ω| of the {what} signal"),
                &format!("{paper} rad/s"),
                "magnitude of our walker's signal: within a factor of 1.5 of the paper's",
            )
            .with(&[
                ("mean_rad_s", s.mean_magnitude),
                ("peak_to_peak_rad_s", s.peak_to_peak_magnitude),
            ])
            .text(format!(
                "{site}: mean |ω| {:.3} rad/s, peak-to-peak {:.3} rad/s",
                s.mean_magnitude, s.peak_to_peak_magnitude
            ))
            .verdict(within_factor(s.mean_magnitude, paper, 1.5))
        };
    let mut p = mean("f2.pelvis_mean", "pelvis", 0.53, &pel, SITES[0]);
    p.second_reading = Some(Box::new(mean(
        "f2.pelvis_mean",
        "pelvis",
        0.53,
        &ipol,
        SITES[2],
    )));
    let centroid = |pel: &crate::signal::gait::StrideShape, site: &str| {
        finding("f2.centroid", "The pelvis' direction centroid is shorter than the shank's (its ω turns more evenly over directions)", "pelvis norm < shank norm", "ordering: pelvis norm < shank norm")
            .with(&[("pelvis_norm", pel.centroid_norm), ("shank_norm", sha.centroid_norm)])
            .text(format!("{site} {:.3} against gait:shank {:.3}", pel.centroid_norm, sha.centroid_norm))
            .verdict(pel.centroid_norm < sha.centroid_norm)
    };
    let mut c = centroid(&pel, SITES[0]);
    c.second_reading = Some(Box::new(centroid(&ipol, SITES[2])));
    vec![p, mean("f2.shank_mean", "shank", 1.76, &sha, SITES[1]), c]
}

fn fit<'a>(t: &'a Tables, site: &str, k: NoiseKind) -> &'a levels::Fit {
    t.t3.fits
        .iter()
        .find(|f| f.signal == site && f.kind == k.code())
        .expect("a fit")
}

fn f3_linear(t: &Tables) -> Vec<Finding> {
    KINDS
        .iter()
        .map(|&k| {
            let (a, b) = (fit(t, SITES[0], k), fit(t, SITES[1], k));
            finding(&format!("f3.{}.linear", k.code()), &format!("{}: the RMS error grows linearly with the level at both sites", k.name()), "R² = 0.99", "R² of the straight line through the 11 levels' mean RMS against |level| rounds to 0.99 or more (≥ 0.985) at both sites")
                .with(&[("r2_pelvis", a.linear.r2), ("r2_shank", b.linear.r2), ("slope_pelvis", a.slope_deg_per_unit), ("slope_shank", b.slope_deg_per_unit)])
                .text(format!("R² {:.4} (pelvis, {}), {:.4} (shank); slopes {:.4} and {:.4} °/{}", a.linear.r2, SITES[0], b.linear.r2, a.slope_deg_per_unit, b.slope_deg_per_unit, a.unit))
                .verdict(a.linear.r2 >= 0.985 && b.linear.r2 >= 0.985)
        })
        .collect()
}

fn level_means(t: &Tables, site: &str, k: NoiseKind) -> Vec<f64> {
    t.t3.rows
        .iter()
        .filter(|r| r.signal == site && r.kind == k.code())
        .map(|r| r.rms_mean_deg)
        .collect()
}

/// The site statements for the pelvis `pel` (index into [`SITES`]) against the shank.
fn sites_for(t: &Tables, pel: usize) -> Result<Vec<Finding>> {
    let (ps, ss) = (SITES[pel], SITES[1]);
    // WN: Student t at every nonzero level, Bonferroni over the 10
    let mut worst: Option<(TestResult, usize)> = None;
    for l in 1..LEVELS {
        let r = student_t(
            t.sample("f3.wn.sites", &level_group(ps, l)),
            t.sample("f3.wn.sites", &level_group(ss, l)),
        )?;
        if worst.as_ref().is_none_or(|(w, _)| r.p_value < w.p_value) {
            worst = Some((r, l));
        }
    }
    let (w, wl) = worst.expect("ten levels");
    let wn = finding("f3.wn.sites", "White noise: no significant pelvis–shank difference at any level", "not significant at any level", "Student t at each of the 10 nonzero levels; reproduced when no p is below 0.05/10 (Bonferroni)")
        .with(&[("lowest_p", w.p_value), ("at_level", wl as f64)])
        .text(format!("lowest p = {:.3} (t = {:.3}, level {wl} of 10)", w.p_value, w.statistic))
        .tested("student_t", &w, vec![level_group(ps, wl), level_group(ss, wl)])
        .verdict(w.p_value >= 0.005);
    let (x, y) = (
        t.sample("f3.bi.sites", &level_group(ps, 10)),
        t.sample("f3.bi.sites", &level_group(ss, 10)),
    );
    let r = student_t(x, y)?;
    let (mx, my) = (mean(x), mean(y));
    let bi = finding(
        "f3.bi.sites",
        "Bias instability: the pelvis' error is larger than the shank's",
        "t(998) = 2.81, p < 0.01, pelvis > shank",
        "Student t at the largest level: p < 0.01 and pelvis mean > shank mean",
    )
    .with(&[
        ("t", r.statistic),
        ("p", r.p_value),
        ("pelvis_mean_deg", mx),
        ("shank_mean_deg", my),
    ])
    .text(format!(
        "t({}) = {:.2}, p = {:.3}; mean RMS {mx:.3}° (pelvis) vs {my:.3}° (shank)",
        r.df.unwrap_or(f64::NAN),
        r.statistic,
        r.p_value
    ))
    .tested(
        "student_t",
        &r,
        vec![level_group(ps, 10), level_group(ss, 10)],
    )
    .verdict(r.p_value < 0.01 && mx > my);
    let rms_diff = |k, paper, larger| site_gap(t, ps, ss, k, paper, larger);
    Ok(vec![
        wn,
        bi,
        rms_diff(
            NoiseKind::ScaleFactor,
            "RMS difference 2.4°, shank > pelvis",
            true,
        ),
        rms_diff(
            NoiseKind::ResidualBias,
            "RMS difference 0.5°, pelvis > shank",
            false,
        ),
    ])
}

/// A site ordering of `k` (shank > pelvis when `shank_larger`), pelvis `ps`, shank `ss`.
fn site_gap(
    t: &Tables,
    ps: &str,
    ss: &str,
    k: NoiseKind,
    paper: &str,
    shank_larger: bool,
) -> Finding {
    let (a, b) = (level_means(t, ps, k), level_means(t, ss, k));
    let d: Vec<f64> = b.iter().zip(&a).map(|(s, p)| s - p).collect();
    let rms = (d.iter().map(|x| x * x).sum::<f64>() / d.len() as f64).sqrt();
    let sign = if shank_larger { 1.0 } else { -1.0 };
    // the zero level (index 5) has no error at either site
    let gap = d
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != 5)
        .map(|(_, x)| sign * x)
        .fold(f64::INFINITY, f64::min);
    let who = if shank_larger {
        "shank > pelvis"
    } else {
        "pelvis > shank"
    };
    finding(&format!("f3.{}.sites", k.code()), &format!("{}: the sites differ, {who}", k.name()), paper, &format!("ordering: {who} at every nonzero level (the smallest gap over the nonzero levels > 0); the RMS over the 11 levels of shank − pelvis mean RMS is reported beside the paper's"))
        .with(&[("rms_difference_deg", rms), ("smallest_gap_deg", gap)])
        .text(format!("RMS difference {rms:.3}° over the 11 levels; {who} at every nonzero level (smallest gap {gap:.4}°): {}", gap > 0.0))
        .verdict(gap > 0.0)
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len().max(1) as f64
}

fn f3_sites(t: &Tables) -> Result<Vec<Finding>> {
    let mut a = sites_for(t, 0)?;
    for (f, s) in a.iter_mut().zip(sites_for(t, 2)?) {
        f.second_reading = Some(Box::new(s));
    }
    Ok(a)
}

fn sphere_kind(
    t: &crate::study::sphere::Table,
    k: NoiseKind,
) -> &crate::study::sphere::KindSummary {
    t.summary
        .iter()
        .find(|s| s.kind == k.code())
        .expect("a sphere summary")
}

fn parallel(b: f64) -> bool {
    !(1e-6..=180.0 - 1e-6).contains(&b)
}

fn orthogonal(b: f64) -> bool {
    (b - 90.0).abs() < 1e-6
}

fn f4(t: &Tables) -> Vec<Finding> {
    let rb = sphere_kind(&t.t4d, NoiseKind::ResidualBias);
    let sf = sphere_kind(&t.t4d, NoiseKind::ScaleFactor);
    let (wn, bi) = (
        sphere_kind(&t.t4s, NoiseKind::WhiteNoise),
        sphere_kind(&t.t4s, NoiseKind::BiasInstability),
    );
    let rel = |s: &crate::study::sphere::KindSummary| s.spread_deg / s.mean_deg;
    let (pw, pb) = (
        wn.kruskal_p.unwrap_or(f64::NAN),
        bi.kruskal_p.unwrap_or(f64::NAN),
    );
    let only = finding("f4.only_rb", "Only the residual-bias error depends on the direction of ω", "RB varies over the sphere; SF, WN, BI do not", "RB spread > 10 % of its mean; SF spread < 10⁻⁶ of its mean; Kruskal–Wallis over directions p ≥ 0.05 for WN and BI")
        .with(&[("rb_relative_spread", rel(rb)), ("sf_relative_spread", rel(sf)), ("wn_kruskal_p", pw), ("bi_kruskal_p", pb)])
        .text(format!("spread / mean: RB {:.3}, SF {:.1e}; Kruskal–Wallis p: WN {pw:.3}, BI {pb:.3} ({} directions for WN, BI)", rel(rb), rel(sf), t.t4s.directions))
        .verdict(rel(rb) > 0.1 && rel(sf) < 1e-6 && pw >= 0.05 && pb >= 0.05);
    let max = finding(
        "f4.rb.max_aligned",
        "Residual bias: the error is largest with ω aligned with b, smallest orthogonal to it",
        "largest at ω ∥ b",
        "direction: β at the largest error 0 or 180°, at the smallest 90°",
    )
    .with(&[
        ("beta_at_max_deg", rb.beta_at_max_deg),
        ("beta_at_min_deg", rb.beta_at_min_deg),
        ("max_deg", rb.max_deg),
        ("min_deg", rb.min_deg),
    ])
    .text(format!(
        "{} directions, |ω| = 1 rad/s: largest {:.3}° at β = {:.0}°, smallest {:.3}° at β = {:.0}°",
        t.t4d.directions, rb.max_deg, rb.beta_at_max_deg, rb.min_deg, rb.beta_at_min_deg
    ))
    .verdict(parallel(rb.beta_at_max_deg) && orthogonal(rb.beta_at_min_deg));
    vec![only, max]
}

fn curve(t: &magnitude::Table, k: NoiseKind, beta: f64) -> Vec<&magnitude::Row> {
    t.rows
        .iter()
        .filter(|r| r.kind == k.code() && r.beta_deg == Some(beta))
        .collect()
}

fn kw(t: &Tables, k: NoiseKind) -> Result<(TestResult, Vec<String>)> {
    let groups: Vec<String> = t
        .p5s
        .magnitudes
        .iter()
        .map(|m| magnitude_group(k, 0.0, *m))
        .collect();
    let id = format!("f5.{}.kw", k.code());
    let g: Vec<&[f64]> = groups.iter().map(|g| t.sample(&id, g)).collect();
    Ok((kruskal_wallis(&g)?, groups))
}

fn f5_tests(t: &Tables) -> Result<Vec<Finding>> {
    let (w, wg) = kw(t, NoiseKind::WhiteNoise)?;
    let (b, bg) = kw(t, NoiseKind::BiasInstability)?;
    let kwf = |id: &str, what: &str, paper: &str, r: &TestResult, g: Vec<String>, sig: bool| {
        let rule = if sig {
            "Kruskal–Wallis over the 11 magnitudes (β = 0): p < 0.001"
        } else {
            "Kruskal–Wallis over the 11 magnitudes (β = 0): p ≥ 0.05"
        };
        finding(id, what, paper, rule)
            .with(&[
                ("chi2", r.statistic),
                ("p", r.p_value),
                ("df", r.df.unwrap_or(f64::NAN)),
            ])
            .text(format!(
                "χ²({}) = {:.2}, p = {:.3}",
                r.df.unwrap_or(f64::NAN),
                r.statistic,
                r.p_value
            ))
            .tested("kruskal_wallis", r, g)
            .verdict(if sig {
                r.p_value < 0.001
            } else {
                r.p_value >= 0.05
            })
    };
    let kw_wn = kwf(
        "f5.wn.kw",
        "White noise: the error does not depend on |ω|",
        "χ²(10) = 6.93, p = 0.73",
        &w,
        wg,
        false,
    );
    let kw_bi = kwf(
        "f5.bi.kw",
        "Bias instability: the error depends on |ω|",
        "χ²(10) = 619.51, p < 0.001",
        &b,
        bg,
        true,
    );
    let bi = NoiseKind::BiasInstability;
    let (g0, g1) = (
        magnitude_group(bi, 0.0, t.p5s.magnitudes[0]),
        magnitude_group(bi, 0.0, t.p5s.magnitudes[1]),
    );
    let (x, y) = (
        t.sample("f5.bi.mwu_first", &g0),
        t.sample("f5.bi.mwu_first", &g1),
    );
    let u = mann_whitney_u(x, y)?;
    let first = finding(
        "f5.bi.mwu_first",
        "Bias instability: larger errors at low |ω| (first two magnitudes)",
        "U = 45058, p < 0.001, larger at low |ω|",
        "Mann–Whitney U between |ω| = 0 and 1 rad/s (β = 0): p < 0.001 and the mean at 0 larger",
    )
    .with(&[
        ("u", u.statistic),
        ("p", u.p_value),
        ("mean_low_deg", mean(x)),
        ("mean_high_deg", mean(y)),
    ])
    .text(format!(
        "U = {:.0}, p = {:.2e}; mean RMS {:.3}° at |ω| = 0, {:.3}° at 1 rad/s",
        u.statistic,
        u.p_value,
        mean(x),
        mean(y)
    ))
    .tested("mann_whitney_u", &u, vec![g0, g1])
    .verdict(u.p_value < 0.001 && mean(x) > mean(y));
    Ok(vec![kw_wn, kw_bi, first, extremes(t)?])
}

fn extremes(t: &Tables) -> Result<Finding> {
    let mut lowest: Option<(TestResult, String, String)> = None;
    let mut count = 0;
    for k in [NoiseKind::WhiteNoise, NoiseKind::BiasInstability] {
        for m in &t.p5s.magnitudes {
            let (a, b) = (magnitude_group(k, 0.0, *m), magnitude_group(k, 90.0, *m));
            let r = mann_whitney_u(t.sample("f5.extremes", &a), t.sample("f5.extremes", &b))?;
            count += 1;
            if lowest
                .as_ref()
                .is_none_or(|(l, _, _)| r.p_value < l.p_value)
            {
                lowest = Some((r, a, b));
            }
        }
    }
    let (r, a, b) = lowest.expect("comparisons");
    let alpha = 0.05 / count as f64;
    Ok(finding("f5.extremes", "White noise and bias instability: no difference between the extreme directions (ω ∥ b and ω ⊥ b)", "lowest p = 0.1, U = 117036", &format!("Mann–Whitney U between β = 0 and 90° at each magnitude, WN and BI ({count} tests): reproduced when no p is below 0.05/{count} (Bonferroni)"))
        .with(&[("lowest_p", r.p_value), ("u", r.statistic), ("tests", count as f64)])
        .text(format!("lowest p = {:.3}, U = {:.0} ({a} vs {b})", r.p_value, r.statistic))
        .tested("mann_whitney_u", &r, vec![a, b])
        .verdict(r.p_value >= alpha))
}

/// "Falls to an asymptote": (start, end, the share of the fall in the last 20 % of the |ω| range).
fn tail(rows: &[&magnitude::Row]) -> (f64, f64, f64) {
    let y0 = rows[0].rms_mean_deg;
    let yl = rows[rows.len() - 1].rms_mean_deg;
    let top = rows[rows.len() - 1].magnitude;
    let y8 = rows
        .iter()
        .rev()
        .find(|r| r.magnitude <= 0.8 * top)
        .expect("rows")
        .rms_mean_deg;
    (y0, yl, (yl - y8).abs() / (y0 - yl).abs().max(1e-300))
}

fn spread_over_directions(t: &magnitude::Table, k: NoiseKind) -> f64 {
    let curves: Vec<Vec<&magnitude::Row>> = BETAS.iter().map(|b| curve(t, k, *b)).collect();
    (0..curves[0].len())
        .map(|i| {
            let v = curves.iter().map(|c| c[i].rms_mean_deg);
            v.clone().fold(f64::NEG_INFINITY, f64::max) - v.fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
}

fn sf_linear(t: &Tables) -> Result<Finding> {
    let wrap = std::f64::consts::PI / (max_level(NoiseKind::ScaleFactor) * t.p5d.duration);
    let mut worst = f64::INFINITY;
    for b in BETAS {
        let (x, y): (Vec<f64>, Vec<f64>) = curve(&t.t5d, NoiseKind::ScaleFactor, b)
            .iter()
            .filter(|r| r.magnitude < wrap)
            .map(|r| (r.magnitude, r.rms_mean_deg))
            .unzip();
        worst = worst.min(polyfit(&x, &y, 1)?.r2);
    }
    Ok(finding("f5.sf.linear", "Scale factor: the error is linear in |ω|", "linear", "R² of a straight line > 0.999 on every direction, below |ω| = π/(sT) where the error angle wraps past 180°")
        .with(&[("lowest_r2", worst), ("wrap_rad_s", wrap)])
        .text(format!("lowest R² {worst:.9} over the 4 directions, |ω| < {wrap:.2} rad/s"))
        .verdict(worst > 0.999))
}

fn f5_curves(t: &Tables) -> Result<Vec<Finding>> {
    let sf = spread_over_directions(&t.t5d, NoiseKind::ScaleFactor);
    let sfd = finding(
        "f5.sf.dist_diff",
        "Scale factor: the curves of the four directions coincide",
        "largest difference 2·10⁻⁸°",
        "the largest difference between directions at any |ω| is below 10⁻⁶° (numerically none)",
    )
    .with(&[("largest_difference_deg", sf)])
    .text(format!("largest difference {sf:.1e}°"))
    .verdict(sf < 1e-6);
    let (a, o) = (
        curve(&t.t5d, NoiseKind::ResidualBias, 0.0),
        curve(&t.t5d, NoiseKind::ResidualBias, 90.0),
    );
    let d = a[a.len() - 1].rms_mean_deg - o[o.len() - 1].rms_mean_deg;
    let rbd = finding(
        "f5.rb.dist_diff",
        "Residual bias: the aligned and orthogonal directions differ most at high |ω|",
        "7.25°",
        "ordering: aligned > orthogonal at 10 rad/s, and the difference within ±1° of 7.25°",
    )
    .with(&[("difference_deg", d)])
    .text(format!(
        "β = 0° minus β = 90° at {} rad/s: {d:.3}°",
        a[a.len() - 1].magnitude
    ))
    .verdict(d > 0.0 && (d - 7.25).abs() <= 1.0);
    let mut shares = vec![];
    let mut ok = true;
    for b in &BETAS[1..] {
        let (y0, yl, share) = tail(&curve(&t.t5d, NoiseKind::ResidualBias, *b));
        ok &= yl < y0 && share < 0.1;
        shares.push(share);
    }
    let worst = shares.iter().copied().fold(0.0, f64::max);
    let rba = finding(
        "f5.rb.asymptote",
        "Residual bias: the error falls from |ω| = 0 to an asymptote (ω not aligned with b)",
        "falls to an asymptote",
        "every β > 0 falls, and the last 20 % of the |ω| range holds < 10 % of the fall",
    )
    .with(&[("largest_tail_share", worst)])
    .text(format!(
        "β = 30, 60, 90°: the last 20 % of the range holds at most {:.2} % of the fall",
        100.0 * worst
    ))
    .verdict(ok);
    let (y0, yl, share) = tail(&curve(&t.t5s, NoiseKind::BiasInstability, 0.0));
    let bia = finding("f5.bi.asymptote", "Bias instability: the error falls from |ω| = 0 to an asymptote", "falls to an asymptote", "the error at 10 rad/s is below that at 0, and the last 20 % of the range holds < 10 % of the fall")
        .with(&[("first_deg", y0), ("last_deg", yl), ("tail_share", share)])
        .text(format!("{y0:.3}° at 0 → {yl:.3}° at 10 rad/s; last 20 %: {:.1} % of the fall", 100.0 * share))
        .verdict(yl < y0 && share < 0.1);
    Ok(vec![sf_linear(t)?, sfd, rbd, rba, bia])
}

/// Mean RMS at the largest RB level (0.004 rad/s) of `site` in table `t`.
fn rb_top(t: &levels::Table, site: &str) -> f64 {
    t.rows
        .iter()
        .rfind(|r| r.signal == site && r.kind == "rb")
        .expect("rb rows")
        .rms_mean_deg
}

fn f6_for(t: &Tables, pel: &str) -> (Finding, Finding) {
    let (ph, pa) = (rb_top(&t.t3, pel), rb_top(&t.t6, pel));
    let (sh, sa) = (rb_top(&t.t3, SITES[1]), rb_top(&t.t6, SITES[1]));
    let change = (pa - ph) / ph;
    let p = finding(
        "f6.pelvis",
        "RB along the shank's mean direction barely changes the pelvis' error",
        "change ≈ 0.1 %",
        "the pelvis' RMS at |b| = 0.004 rad/s changes by less than 1 % from the homogeneous RB",
    )
    .with(&[
        ("relative_change", change),
        ("homogeneous_deg", ph),
        ("along_shank_deg", pa),
    ])
    .text(format!(
        "{pel}: {ph:.4}° → {pa:.4}° ({:+.3} %)",
        100.0 * change
    ))
    .verdict(change.abs() < 0.01);
    let s = finding("f6.shank", "RB along the shank's mean direction: the shank's error grows toward the pelvis'", "rises toward the pelvis", "ordering: the shank's RMS at |b| = 0.004 rad/s grows relative to the homogeneous RB and its gap to the pelvis' narrows")
        .with(&[("shank_homogeneous_deg", sh), ("shank_along_deg", sa), ("gap_homogeneous_deg", (ph - sh).abs()), ("gap_along_deg", (pa - sa).abs())])
        .text(format!("gait:shank {sh:.4}° → {sa:.4}°; gap to {pel} {:.4}° → {:.4}°", (ph - sh).abs(), (pa - sa).abs()))
        .verdict(sa > sh && (pa - sa).abs() < (ph - sh).abs());
    (p, s)
}

fn f6(t: &Tables) -> Vec<Finding> {
    let (mut p, mut s) = f6_for(t, SITES[0]);
    let (p2, s2) = f6_for(t, SITES[2]);
    p.second_reading = Some(Box::new(p2));
    s.second_reading = Some(Box::new(s2));
    vec![p, s]
}

fn f7(t: &Tables) -> Vec<Finding> {
    let rb = sphere_kind(&t.t7, NoiseKind::ResidualBias);
    let max = finding(
        "f7.max_aligned",
        "RB along x: the error is largest with ω along x (aligned with b)",
        "largest at ω ∥ b",
        "direction: β at the largest error 0 or 180°, at the smallest 90°",
    )
    .with(&[
        ("beta_at_max_deg", rb.beta_at_max_deg),
        ("beta_at_min_deg", rb.beta_at_min_deg),
    ])
    .text(format!(
        "largest {:.3}° at β = {:.0}°, smallest {:.3}° at β = {:.0}°",
        rb.max_deg, rb.beta_at_max_deg, rb.min_deg, rb.beta_at_min_deg
    ))
    .verdict(parallel(rb.beta_at_max_deg) && orthogonal(rb.beta_at_min_deg));
    let (mut sum, mut n) = (0.0, 0);
    for b in BETAS {
        for (x, y) in curve(&t.t7m, NoiseKind::ResidualBias, b).iter().zip(curve(
            &t.t5d,
            NoiseKind::ResidualBias,
            b,
        )) {
            sum += (x.rms_mean_deg - y.rms_mean_deg).abs();
            n += 1;
        }
    }
    let avg = sum / n.max(1) as f64;
    let same = finding("f7.same_as_fig5d", "RB along x gives the same error against β and |ω| as the homogeneous RB (Fig. 5d)", "average difference ~10⁻⁸°", "the average difference over the 4 directions × 41 magnitudes is below 10⁻⁶° (numerically none)")
        .with(&[("average_difference_deg", avg)])
        .text(format!("average |difference| {avg:.1e}° over {n} points"))
        .verdict(avg < 1e-6);
    vec![max, same]
}

fn spread(t: &Tables) -> Finding {
    let rb = sphere_kind(&t.t4d, NoiseKind::ResidualBias);
    finding(
        "d.spread",
        "Residual bias: up to 8° between ω ∥ b and ω ⊥ b",
        "up to 8°",
        "the spread over the sphere within ±1° of 8°",
    )
    .with(&[("spread_deg", rb.spread_deg)])
    .text(format!(
        "|b| = 0.004 rad/s, |ω| = 1 rad/s, 60 s: {:.3}° − {:.3}° = {:.3}°",
        rb.max_deg, rb.min_deg, rb.spread_deg
    ))
    .verdict((rb.spread_deg - 8.0).abs() <= 1.0)
}

fn appendix_a9(t: &Tables) -> Finding {
    let worst = |f: fn(&magnitude::Row) -> Option<f64>| {
        t.ta9
            .rows
            .iter()
            .map(|r| (f(r).unwrap_or(f64::NAN) - r.rms_mean_deg).abs())
            .fold(0.0, f64::max)
    };
    let (a9, exact) = (worst(|r| r.a9_deg), worst(|r| r.exact_deg));
    let top = t
        .ta9
        .rows
        .iter()
        .map(|r| r.rms_mean_deg)
        .fold(0.0, f64::max);
    finding("a9", "Eq. A9: the residual-bias error is driven by cos β", "eq. A9", "the first-order expression within 1 % of the largest error of the simulation, and the exact closed form within 10⁻⁶°")
        .with(&[("a9_worst_deg", a9), ("exact_worst_deg", exact), ("largest_deg", top)])
        .text(format!("{} points (β = 0…180° by 10°, |ω| = 0.5…10 rad/s): eq. A9 within {a9:.2e}° ({:.3} % of {top:.3}°), the exact form within {exact:.1e}°", t.ta9.rows.len(), 100.0 * a9 / top))
        .verdict(a9 < 0.01 * top && exact < 1e-6)
}
