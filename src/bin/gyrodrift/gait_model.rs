//! `gyrodrift gait-model`: regenerates the built-in gait models
//! (src/signal/gait/models.json) by the typical-stride pipeline from the
//! IPOL recordings (`foot`, `lower-back`) and the Moving Reality MT Manager
//! exports (`shank`, `lumbar`).

use anyhow::{Context, Result};
use gyrodrift::signal::gait::models;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct GaitModelArgs {
    /// Folder of the IPOL gait data set (N-1.json, N-1_lb.txt, N-1_rf.txt).
    #[arg(long, value_name = "DIR", default_value = "../shared/data/gait-ipol")]
    ipol: PathBuf,
    /// Folder of the Moving Reality exports (pp12_1Reg_rightshank.txt, pp12_1Reg_lumbar.txt).
    #[arg(
        long,
        value_name = "DIR",
        default_value = "../shared/data/gait-movingreality"
    )]
    movingreality: PathBuf,
    /// Write the JSON here (default: standard output).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
}

pub fn main(a: GaitModelArgs) -> Result<()> {
    let f = models::derive(&a.ipol, &a.movingreality)?;
    let text = serde_json::to_string_pretty(&f).expect("json") + "\n";
    match a.out {
        Some(p) => {
            std::fs::write(&p, text).with_context(|| format!("cannot write {}", p.display()))?
        }
        None => print!("{text}"),
    }
    for (name, m) in &f.models {
        eprintln!(
            "gait:{name}: {} strides, T = {:.3} ± {:.3} s, mean |ω| {:.4} rad/s",
            m.report.strides,
            m.report.stride_time_mean,
            m.report.stride_time_sd,
            m.report.mean_magnitude
        );
    }
    Ok(())
}
