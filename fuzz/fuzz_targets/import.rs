//! Fuzz target for the recording importer: any bytes, with options chosen
//! by the first byte, must give a signal or an error — never a panic.
//! Run: bash scripts/fuzz.sh import 1800 (installs cargo-fuzz if missing).
#![no_main]

use gyrodrift::signal::gait::{typical_stride, StrideOptions};
use gyrodrift::signal::import::{file_columns, import_bytes, ColumnRef, GyroUnit, ImportOptions};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let (flags, body) = match data.split_first() {
        Some((f, b)) => (*f, b),
        None => (0, data),
    };
    let mut opts = ImportOptions::default();
    if flags & 1 != 0 {
        opts.fs = Some(100.0);
    }
    if flags & 2 != 0 {
        opts.units = Some(GyroUnit::DegPerS);
    }
    if flags & 4 != 0 {
        opts.gyro_cols = Some([
            ColumnRef::Index(2),
            ColumnRef::Index(3),
            ColumnRef::Index(4),
        ]);
    }
    if flags & 8 != 0 {
        opts.sensor = Some("a".into());
    }
    if flags & 16 != 0 {
        opts.time_col = Some(ColumnRef::Index(1));
    }
    if flags & 64 != 0 {
        opts.segment = Some(2);
    }
    if flags & 128 != 0 {
        opts.sensor = None;
        opts.gyro_cols = Some([
            ColumnRef::Name("x".into()),
            ColumnRef::Index(1),
            ColumnRef::Name("gz".into()),
        ]);
    }
    // The page always asks for the accelerometer; half the inputs here do.
    opts.accelerometer = flags.count_ones() % 2 == 1;
    let _ = file_columns(body);
    if let Ok(im) = import_bytes(body, &opts) {
        assert!(im.signal.iter().all(|w| w.iter().all(|c| c.is_finite())));
        assert!(im.signal.fs() > 0.0 && im.signal.fs().is_finite());
        assert_eq!(im.report.samples, im.signal.len());
        if let Some(Ok(v)) = im.report.accelerometer.as_ref().map(|a| a.vertical()) {
            let norm = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            assert!(
                (norm - 1.0).abs() < 1e-9,
                "the vertical {v:?} is a unit vector"
            );
        }
        if flags & 32 != 0 && im.signal.len() < 20_000 {
            let _ = typical_stride(&im.signal, &StrideOptions::default());
        }
    }
});
