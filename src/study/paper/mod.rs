//! The paper, reproduced: its studies as one design ([`Design`] → the
//! parts' plans), their tables and the per-run samples behind its tests
//! ([`Tables`]), and every quantitative statement of its Results set
//! beside ours ([`findings()`]). The CLI (`reproduce`) runs the parts on its
//! threads and draws the figures; the page runs the same plans in workers.
//!
//! ```text
//! Design {runs, seed, paper_scale} ─► parts(): [(name, Part)] ─► Part::plan() ─► Plan per part
//!   ─► JobOutput per job (any front end, any split) ─► Tables::reduce(design, outputs per part)
//!   ─► findings(&Tables) ─► [Finding {id, statement, paper, ours, test, rule, reproduced}]
//! ```
//!
//! Designs: the paper's where it states them — 11 levels per type (Fig. 3),
//! 500 runs, 11 magnitudes 0…10 rad/s (χ²(10) in Fig. 5), all four types on
//! the four paradigmatic directions β = 0, 30, 60, 90° of ω to b (Fig. 5).
//! The sites are the two sensors of one walk, `gait:lumbar` (pelvis) and
//! `gait:shank`; `gait:lower-back` (IPOL) is run beside them as a second
//! reading of the pelvis. Bias instability is read as a rate random walk
//! (level K in rad/s/√s; the paper does not state its discretisation).
//!
//! ```
//! use gyrodrift::study::paper::{Design, parts};
//! let d = Design { runs: 5, ..Design::default() };
//! let names: Vec<&str> = parts(&d).iter().map(|(n, _)| *n).collect();
//! assert_eq!(names[0], "fig3 levels");
//! ```

pub mod findings;

pub use findings::{findings, Finding, TestReport};

use crate::error::Result;
use crate::noise::NoiseKind;
use crate::signal::SignalSource;
use crate::study::{levels, magnitude, sphere, JobOutput, Plan, SignalSpec, Study};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Ring and equator spacing of the fine sphere grids, degrees: 881
/// directions, the paper's ≈ 900, with rings at β = 0, 90° and 180°.
pub const FINE_STEP: f64 = 6.8;
/// The pelvis and shank of one walk, and the IPOL pelvis (second reading).
pub const SITES: [&str; 3] = ["gait:lumbar", "gait:shank", "gait:lower-back"];
/// The paradigmatic directions of ω relative to b, degrees.
pub const BETAS: [f64; 4] = [0.0, 30.0, 60.0, 90.0];

/// How big a reproduction.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Design {
    /// Monte Carlo runs of the stochastic types (the paper's 500).
    pub runs: u64,
    /// Seed; each part's seed is derived from it.
    pub seed: u64,
    /// The paper's scale: white noise and bias instability on the fine
    /// sphere too (≈ 900 directions × 500 runs).
    pub paper_scale: bool,
}

impl Default for Design {
    fn default() -> Self {
        Design {
            runs: 500,
            seed: 1,
            paper_scale: false,
        }
    }
}

/// One part of the design: a study and its parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Part {
    /// A levels study (Fig. 3, Fig. 6).
    Levels(levels::Params),
    /// A sphere study (Fig. 4, Fig. 7).
    Sphere(sphere::Params),
    /// A magnitude study (Fig. 5, eq. A9).
    Magnitude(magnitude::Params),
}

impl Part {
    /// The part's plan.
    pub fn plan(&self) -> Result<Plan> {
        match self {
            Part::Levels(p) => levels::Levels::plan(p),
            Part::Sphere(p) => sphere::Sphere::plan(p),
            Part::Magnitude(p) => magnitude::Magnitude::plan(p),
        }
    }
}

/// A built-in gait signal, 60 s at 128 Hz.
pub fn gait(name: &str) -> SignalSpec {
    SignalSpec {
        name: name.to_string(),
        source: SignalSource::Gait {
            model: name.trim_start_matches("gait:").into(),
        },
        duration: Some(60.0),
        fs: Some(128.0),
    }
}

const DETERMINISTIC: [NoiseKind; 2] = [NoiseKind::ResidualBias, NoiseKind::ScaleFactor];
const STOCHASTIC: [NoiseKind; 2] = [NoiseKind::WhiteNoise, NoiseKind::BiasInstability];

/// The shank's direction centroid (sensor frame): Fig. 6's bias direction.
pub fn shank_direction() -> Result<Vector3<f64>> {
    let c = crate::signal::gait::models::builtin("shank")?
        .shape()
        .centroid;
    Ok(Vector3::from(c).normalize())
}

fn sphere_of(d: &Design, kinds: &[NoiseKind], step: f64, seed: u64) -> sphere::Params {
    sphere::Params {
        kinds: kinds.to_vec(),
        ring_step_deg: step,
        equator_step_deg: step,
        runs: d.runs,
        seed,
        ..Default::default()
    }
}

/// Fig. 5's design: every type in `kinds` on the four directions, 500 runs.
fn fig5(d: &Design, kinds: &[NoiseKind], magnitudes: Vec<f64>, seed: u64) -> magnitude::Params {
    magnitude::Params {
        kinds: kinds.to_vec(),
        magnitudes,
        betas_deg: BETAS.to_vec(),
        all_directions: true,
        runs: d.runs,
        seed,
        ..Default::default()
    }
}

/// The parts, in order, by name.
pub fn parts(d: &Design) -> Vec<(&'static str, Part)> {
    let (runs, seed) = (d.runs, d.seed);
    let sites: Vec<SignalSpec> = SITES.iter().map(|s| gait(s)).collect();
    let p5 = |kinds: &[NoiseKind], magnitudes, seed| fig5(d, kinds, magnitudes, seed);
    let stochastic_step = if d.paper_scale { FINE_STEP } else { 30.0 };
    vec![
        (
            "fig3 levels",
            Part::Levels(levels::Params {
                signals: sites.clone(),
                runs,
                seed,
                ..Default::default()
            }),
        ),
        (
            "fig4 sphere rb,sf",
            Part::Sphere(sphere_of(d, &DETERMINISTIC, FINE_STEP, seed)),
        ),
        (
            "fig4 sphere wn,bi",
            Part::Sphere(sphere_of(d, &STOCHASTIC, stochastic_step, seed + 1)),
        ),
        (
            "fig5 magnitude rb,sf",
            Part::Magnitude(p5(
                &DETERMINISTIC,
                (0..=40).map(|i| i as f64 * 0.25).collect(),
                seed + 2,
            )),
        ),
        (
            "fig5 magnitude wn,bi",
            Part::Magnitude(p5(&STOCHASTIC, (0..=10).map(f64::from).collect(), seed + 3)),
        ),
        (
            "fig6 rb along the shank",
            Part::Levels(levels::Params {
                signals: sites,
                kinds: vec![NoiseKind::ResidualBias],
                bias_direction: shank_direction().unwrap_or_else(|_| crate::study::homogeneous()),
                runs,
                seed,
                ..Default::default()
            }),
        ),
        (
            "appendix a9",
            Part::Magnitude(magnitude::Params {
                kinds: vec![NoiseKind::ResidualBias],
                betas_deg: (0..=18).map(|i| i as f64 * 10.0).collect(),
                magnitudes: vec![0.5, 1.0, 2.0, 5.0, 10.0],
                seed,
                ..Default::default()
            }),
        ),
        (
            "fig7 sphere rb along x",
            Part::Sphere(sphere::Params {
                bias_direction: Vector3::x(),
                ..sphere_of(d, &[NoiseKind::ResidualBias], FINE_STEP, seed)
            }),
        ),
        (
            "fig7 magnitude rb along x",
            Part::Magnitude(magnitude::Params {
                bias_direction: Vector3::x(),
                ..p5(
                    &[NoiseKind::ResidualBias],
                    (0..=40).map(|i| i as f64 * 0.25).collect(),
                    seed + 2,
                )
            }),
        ),
    ]
}

/// One set of per-run RMS errors behind a test: `test` names the finding,
/// `group` the sample (e.g. `gait:lumbar`, `|ω| = 0`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Finding id.
    pub test: String,
    /// Which group of the test.
    pub group: String,
    /// Per-run RMS error, degrees (run order).
    pub rms_deg: Vec<f64>,
}

/// Every table of the reproduction, with its parameters and samples.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Tables {
    /// The design.
    pub design: Design,
    /// Fig. 3 parameters.
    pub p3: levels::Params,
    /// Fig. 3: levels on the three site signals.
    pub t3: levels::Table,
    /// Fig. 4: RB, SF on the fine grid.
    pub t4d: sphere::Table,
    /// Fig. 4: WN, BI.
    pub t4s: sphere::Table,
    /// Fig. 5 (RB, SF) parameters.
    pub p5d: magnitude::Params,
    /// Fig. 5: RB, SF on the four directions.
    pub t5d: magnitude::Table,
    /// Fig. 5 (WN, BI) parameters.
    pub p5s: magnitude::Params,
    /// Fig. 5: WN, BI on the four directions, 11 magnitudes.
    pub t5s: magnitude::Table,
    /// Fig. 6: RB along the shank's direction centroid on the site signals.
    pub t6: levels::Table,
    /// Eq. A9 parameters.
    pub pa9: magnitude::Params,
    /// Eq. A9: RB vs β beside the first-order expression.
    pub ta9: magnitude::Table,
    /// Fig. 7: the sphere with RB along x.
    pub t7: sphere::Table,
    /// Fig. 7: RB along x on the four directions (against Fig. 5d).
    pub t7m: magnitude::Table,
    /// Per-run samples behind the tests.
    pub samples: Vec<Sample>,
}

fn reduce_part<S: Study>(p: &S::Params, plan: &Plan, out: &[JobOutput]) -> Result<S::Table> {
    S::reduce(p, plan, out)
}

impl Tables {
    /// The tables of `d` from each part's plan and outputs, in [`parts`] order.
    pub fn reduce(d: &Design, plans: &[Plan], outputs: &[Vec<JobOutput>]) -> Result<Tables> {
        let ps = parts(d);
        if plans.len() != ps.len() || outputs.len() != ps.len() {
            return Err(crate::Error::param(
                "outputs",
                outputs.len(),
                format!("expected {} parts", ps.len()),
            ));
        }
        macro_rules! part {
            ($i:expr, $v:ident, $s:ty) => {
                match &ps[$i].1 {
                    Part::$v(p) => (p.clone(), reduce_part::<$s>(p, &plans[$i], &outputs[$i])?),
                    _ => unreachable!("parts() order"),
                }
            };
        }
        let (p3, t3) = part!(0, Levels, levels::Levels);
        let (_, t4d) = part!(1, Sphere, sphere::Sphere);
        let (_, t4s) = part!(2, Sphere, sphere::Sphere);
        let (p5d, t5d) = part!(3, Magnitude, magnitude::Magnitude);
        let (p5s, t5s) = part!(4, Magnitude, magnitude::Magnitude);
        let (_, t6) = part!(5, Levels, levels::Levels);
        let (pa9, ta9) = part!(6, Magnitude, magnitude::Magnitude);
        let (_, t7) = part!(7, Sphere, sphere::Sphere);
        let (_, t7m) = part!(8, Magnitude, magnitude::Magnitude);
        let samples = findings::samples(&p3, &outputs[0], &p5s, &outputs[4]);
        Ok(Tables {
            design: *d,
            p3,
            t3,
            t4d,
            t4s,
            p5d,
            t5d,
            p5s,
            t5s,
            t6,
            pa9,
            ta9,
            t7,
            t7m,
            samples,
        })
    }

    /// The per-run samples of finding `test`, group `group`.
    pub fn sample(&self, test: &str, group: &str) -> &[f64] {
        self.samples
            .iter()
            .find(|s| s.test == test && s.group == group)
            .map(|s| s.rms_deg.as_slice())
            .unwrap_or(&[])
    }
}

/// The design as one plan (every part's signals and jobs, in order) and
/// the number of jobs of each part: a front end runs it as one study and
/// splits the outputs back per part for [`Tables::reduce`].
pub fn combined_plan(d: &Design) -> Result<(Vec<Plan>, Plan)> {
    let plans: Vec<Plan> = parts(d)
        .iter()
        .map(|(_, p)| p.plan())
        .collect::<Result<_>>()?;
    let mut all = Plan {
        signals: vec![],
        jobs: vec![],
    };
    for p in &plans {
        let base = all.signals.len();
        all.signals.extend(p.signals.iter().cloned());
        all.jobs.extend(p.jobs.iter().cloned().map(|mut j| {
            j.signal += base;
            j
        }));
    }
    Ok((plans, all))
}

/// Splits the outputs of [`combined_plan`]'s plan back into parts.
pub fn split_outputs(plans: &[Plan], outputs: Vec<JobOutput>) -> Vec<Vec<JobOutput>> {
    let mut it = outputs.into_iter();
    plans
        .iter()
        .map(|p| it.by_ref().take(p.jobs.len()).collect())
        .collect()
}

/// One finding as a table row (the CSV and the page's table).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FindingRow {
    /// Finding id.
    pub id: String,
    /// The paper's statement.
    pub statement: String,
    /// The paper's numbers.
    pub paper: String,
    /// Ours, in words.
    pub ours: String,
    /// The test, when there is one (`name(df) = statistic`).
    pub test: String,
    /// Its p-value.
    pub p_value: Option<f64>,
    /// The rule.
    pub rule: String,
    /// The verdict.
    pub reproduced: bool,
    /// The verdict with `gait:lower-back` as the pelvis, when it applies.
    pub second_reading_reproduced: Option<bool>,
}

impl From<&Finding> for FindingRow {
    fn from(f: &Finding) -> Self {
        FindingRow {
            id: f.id.clone(),
            statement: f.statement.clone(),
            paper: f.paper.clone(),
            ours: f.ours_text.clone(),
            test: f.test.as_ref().map_or(String::new(), |t| {
                let df = t.df.map_or(String::new(), |d| format!("({d})"));
                format!("{}{df} = {}", t.name, t.statistic)
            }),
            p_value: f.test.as_ref().map(|t| t.p_value),
            rule: f.rule.clone(),
            reproduced: f.reproduced,
            second_reading_reproduced: f.second_reading.as_ref().map(|s| s.reproduced),
        }
    }
}

/// The `paper` study's table: the findings, and one row per finding.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PaperTable {
    /// Findings reproduced.
    pub reproduced: usize,
    /// Every finding, as `reproduce` writes them to findings.json.
    pub findings: Vec<Finding>,
    /// One row per finding.
    pub rows: Vec<FindingRow>,
}

/// "Reproduce the paper" as one study (see the module doc): every part's
/// jobs in one plan, reduced to the findings.
pub struct Paper;

impl Study for Paper {
    const NAME: &'static str = "paper";
    const ABOUT: &'static str =
        "Every quantitative statement of the paper's Results beside ours (as reproduce).";
    type Params = Design;
    type Table = PaperTable;

    fn plan(d: &Design) -> Result<Plan> {
        Ok(combined_plan(d)?.1)
    }

    fn reduce(d: &Design, plan: &Plan, out: &[JobOutput]) -> Result<PaperTable> {
        crate::study::check_outputs(plan, out)?;
        let (plans, _) = combined_plan(d)?;
        let t = Tables::reduce(d, &plans, &split_outputs(&plans, out.to_vec()))?;
        let findings = findings(&t)?;
        Ok(PaperTable {
            reproduced: findings.iter().filter(|f| f.reproduced).count(),
            rows: findings.iter().map(FindingRow::from).collect(),
            findings,
        })
    }

    fn csv(t: &PaperTable) -> Result<String> {
        crate::study::rows_csv(&t.rows)
    }

    fn summary(t: &PaperTable) -> serde_json::Value {
        serde_json::json!({"reproduced": t.reproduced, "findings": t.findings.len()})
    }

    fn apply(d: &mut Design, o: &crate::study::Overrides) {
        use crate::study::registry::set;
        set(&mut d.runs, &o.runs);
        set(&mut d.seed, &o.seed);
    }
}
