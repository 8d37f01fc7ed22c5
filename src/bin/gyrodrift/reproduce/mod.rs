//! `gyrodrift reproduce --out DIR`: runs the paper's design (the library's
//! [`gyrodrift::study::paper`]), writes each figure's data (CSV) and plot (SVG),
//! `findings.json` (every quantitative statement of the Results beside
//! ours, with its rule and verdict), `report.md` (the same table) and the
//! per-run samples behind each test (`samples_<id>.csv`).
//!
//! ```text
//! ReproduceArgs ─► Design ─► paper::parts ─► each part: plan, run with progress (timed)
//!   ─► paper::Tables::reduce ─► figures::write (CSV, SVG)
//!   ─► paper::findings ─► findings.json, report::markdown (report.md), samples_*.csv
//! ```
//!
//! Sizing: residual bias and scale factor are deterministic (one run per
//! scenario), so they get the fine grids (881 sphere directions, |ω| every
//! 0.25 rad/s); white noise and bias instability get 500 runs on a 30°
//! sphere of 46 directions (`--paper-scale`: the fine sphere too, ≈ 7·10⁹
//! run-steps) and 11 magnitudes × 4 directions.
//!
//! Bias instability is read as a rate random walk, level = K in rad/s/√s
//! (σ_step = K·√Δt): DESIGN.md notes the paper does not state its
//! discretisation; K is the datasheet's own figure, independent of the
//! sampling rate, and keeps the largest level's error below the π where the
//! error angle saturates.

mod figures;
mod report;

use crate::study::run_with_progress;
use anyhow::{Context, Result};
use gyrodrift::study::paper::{self, Design, Tables};
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(clap::Args)]
pub struct ReproduceArgs {
    /// Output directory (created).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Monte Carlo runs of the stochastic types (the paper's 500).
    #[arg(long, value_name = "N", default_value_t = 500)]
    runs: u64,
    /// Seed of every study.
    #[arg(long, value_name = "S", default_value_t = 1)]
    seed: u64,
    /// Worker threads (0 = one per core). Results do not depend on it.
    #[arg(long, value_name = "N", default_value_t = 0)]
    threads: usize,
    /// Print the time and run-steps of each part on stderr.
    #[arg(long)]
    timing: bool,
    /// The paper's scale: white noise and bias instability on the ≈ 900-direction sphere too.
    #[arg(long)]
    paper_scale: bool,
}

/// Runs studies on the CLI's threads and keeps each one's time and run-steps.
struct Runner {
    threads: usize,
    parts: Vec<(String, f64, u64)>, // name, s, run-steps
}

impl Runner {
    /// Plans, runs (with a progress bar) and reduces every part of `d`.
    fn paper(&mut self, d: &Design) -> Result<Tables> {
        let (mut plans, mut outs) = (vec![], vec![]);
        for (name, part) in paper::parts(d) {
            let plan = part.plan()?;
            let steps = plan.run_steps()?;
            let t0 = Instant::now();
            outs.push(run_with_progress(&plan, self.threads, name)?);
            self.parts
                .push((name.to_string(), t0.elapsed().as_secs_f64(), steps));
            plans.push(plan);
        }
        Ok(Tables::reduce(d, &plans, &outs)?)
    }
}

/// One CSV per test: group, run, rms_deg.
fn write_samples(dir: &Path, t: &Tables) -> Result<()> {
    let mut files: std::collections::BTreeMap<&str, String> = Default::default();
    for s in &t.samples {
        let f = files
            .entry(&s.test)
            .or_insert_with(|| "group,run,rms_deg\n".to_string());
        for (r, v) in s.rms_deg.iter().enumerate() {
            f.push_str(&format!("{},{r},{v}\n", s.group));
        }
    }
    for (test, text) in files {
        write(dir, &format!("samples_{test}.csv"), &text)?;
    }
    Ok(())
}

fn write(dir: &Path, name: &str, text: &str) -> Result<()> {
    std::fs::write(dir.join(name), text)
        .with_context(|| format!("cannot write {}", dir.join(name).display()))
}

pub fn main(a: ReproduceArgs) -> Result<()> {
    let t_all = Instant::now();
    std::fs::create_dir_all(&a.out)
        .with_context(|| format!("cannot create {}", a.out.display()))?;
    let mut runner = Runner {
        threads: a.threads,
        parts: vec![],
    };
    let design = Design {
        runs: a.runs,
        seed: a.seed,
        paper_scale: a.paper_scale,
    };
    let t = runner.paper(&design)?;
    figures::write(&a.out, &t)?;
    write_samples(&a.out, &t)?;
    let f = paper::findings(&t)?;
    write(
        &a.out,
        "findings.json",
        &(serde_json::to_string_pretty(&f).expect("findings serialise") + "\n"),
    )?;
    let total = t_all.elapsed().as_secs_f64();
    write(
        &a.out,
        "report.md",
        &report::markdown(&a, &t, &f, &runner.parts, total),
    )?;
    if a.timing {
        report::print_timing(&runner.parts, total);
    }
    let ok = f.iter().filter(|x| x.reproduced).count();
    println!(
        "wrote {} ({ok} of {} findings reproduced, {total:.1} s)",
        a.out.join("report.md").display(),
        f.len()
    );
    Ok(())
}
