//! Criterion benchmark of the importer: a 10⁶-row file (IPOL layout, tab-
//! separated, rate line, 10 columns; generated here) imported from memory.
//! Targets (issue 3): under 2 s native, peak allocation ≤ about 3× the
//! file's size — measured with a counting global allocator and printed.

#![allow(missing_docs)] // criterion_group! defines an undocumented pub fn

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use gyrodrift::signal::import::{import_bytes, ImportOptions};

mod peak;

#[global_allocator]
static A: peak::Counting = peak::Counting;

fn file(rows: usize) -> Vec<u8> {
    let mut s = String::with_capacity(rows * 90);
    s.push_str("Acquisition frequency: 100 Hz\nPacketCounter\tAcc_X\tAcc_Y\tAcc_Z\tGyr_X\tGyr_Y\tGyr_Z\tMag_X\tMag_Y\tMag_Z\n");
    for k in 0..rows {
        let t = k as f64 / 100.0;
        s.push_str(&format!(
            "{k}.0\t8.225546\t0.091094\t5.899778\t{:.6}\t{:.6}\t{:.6}\t-0.289795\t0.073486\t-0.801758\n",
            (t * 5.7).sin(),
            (t * 11.4).cos() * 2.5,
            -0.2 + 0.5 * (t * 5.7 + 1.1).cos()
        ));
    }
    s.into_bytes()
}

fn import(c: &mut Criterion) {
    let bytes = file(1_000_000);
    let (peak, im) = peak::peak_of(|| import_bytes(&bytes, &ImportOptions::default()).unwrap());
    println!(
        "import of {} rows, {:.1} MB: peak allocation {:.1} MB = {:.2}× the file (target ≤ 3×)",
        im.signal.len(),
        bytes.len() as f64 / 1e6,
        peak as f64 / 1e6,
        peak as f64 / bytes.len() as f64
    );
    drop(im);
    let mut g = c.benchmark_group("import");
    g.throughput(Throughput::Bytes(bytes.len() as u64));
    g.sample_size(10);
    g.bench_function("1e6_rows_ipol_layout", |b| {
        b.iter(|| import_bytes(std::hint::black_box(&bytes), &ImportOptions::default()).unwrap())
    });
    g.finish();
}

criterion_group!(benches, import);
criterion_main!(benches);
