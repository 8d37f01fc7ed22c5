//! `gyrodrift bench`: cost of one run-step (one noisy sample integrated and
//! compared) for each error type on a 60 s, 128 Hz constant signal, on one
//! thread and on all cores, with the instruction set the kernel chose
//! ([`Isa::detect`]). A quick check; the criterion benchmark
//! (`cargo bench --bench run_step`) is the reference.

use anyhow::Result;
use gyrodrift::sim::{parallel, workload, Isa, Prepared};
use std::sync::atomic::AtomicU64;
use std::time::Instant;

#[derive(clap::Args)]
pub struct BenchArgs {
    /// Monte Carlo runs per measurement.
    #[arg(long, default_value_t = 500)]
    runs: u64,
    /// Repetitions (the fastest is reported).
    #[arg(long, default_value_t = 5)]
    repeat: usize,
    /// Print JSON.
    #[arg(long)]
    json: bool,
    /// Instruction set of the kernel: avx512, avx2 or portable (default:
    /// the best this CPU has). The numbers are the same with each.
    #[arg(long)]
    isa: Option<String>,
}

pub fn main(a: BenchArgs) -> Result<()> {
    let signal = workload::signal();
    let cores = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    let chosen = match &a.isa {
        None => Isa::detect(),
        Some(name) => Isa::from_name(name).ok_or_else(|| {
            anyhow::anyhow!("--isa {name}: expected avx512, avx2, simd128 or portable")
        })?,
    };
    let isa = chosen.describe();
    let mut rows = Vec::new();
    for w in workload::models() {
        let p = Prepared::new(&signal, &w.noise, 1, 1000)?.with_isa(chosen)?;
        let steps = (a.runs * p.samples() as u64) as f64;
        let time = |threads: usize| {
            (0..a.repeat.max(1))
                .map(|_| {
                    let t0 = Instant::now();
                    let done = AtomicU64::new(0);
                    std::hint::black_box(
                        parallel::simulate(&p, 0..a.runs, threads, &done).expect("threads"),
                    );
                    t0.elapsed().as_secs_f64()
                })
                .fold(f64::INFINITY, f64::min)
        };
        let one = time(1);
        let all = time(cores);
        rows.push((w.name, one * 1e9 / steps, all * 1e9 / steps, one / all));
    }
    if a.json {
        let v: Vec<_> = rows
            .iter()
            .map(|(n, one, all, sp)| serde_json::json!({"noise": n, "ns_per_run_step_1_thread": one, "ns_per_run_step_all_cores": all, "cores": cores, "speedup": sp, "instruction_set": isa}))
            .collect();
        println!("{}", serde_json::to_string_pretty(&v).expect("json"));
    } else {
        println!(
            "run-step cost, 60 s at 128 Hz, {} runs, best of {} ({} cores, {isa})",
            a.runs, a.repeat, cores
        );
        println!(
            "{:<18} {:>14} {:>16} {:>8}",
            "noise", "ns/step 1 thr", "ns/step all cores", "speedup"
        );
        for (n, one, all, sp) in rows {
            println!("{n:<18} {one:>14.2} {all:>16.2} {sp:>8.2}");
        }
    }
    Ok(())
}
