//! `gyrodrift inspect FILE`: what the importer finds in a recording —
//! what the preamble says, columns (and the ignored ones), units (and
//! whether guessed), sampling rate and how it was found, duration, samples,
//! regularity, segments, warnings — and its strides (typical-stride
//! report). Exits non-zero when the file cannot be imported; the error
//! names the flag that answers it. [`notes`] are the lines `simulate --csv`
//! prints too.

use anyhow::Result;
use gyrodrift::signal::gait::{typical_stride, StrideOptions, StrideReport};
use gyrodrift::signal::import::{
    import_file, timing, ColumnRef, GyroUnit, ImportOptions, ImportReport, Imported,
};
use serde_json::json;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct InspectArgs {
    /// The recording (CSV, TSV or whitespace-separated text).
    file: PathBuf,
    /// The sensor whose gyro columns to use (files with several sensors).
    #[arg(long, value_name = "NAME")]
    sensor: Option<String>,
    /// Gyro x, y, z columns by name or 1-based number.
    #[arg(long, value_name = "A,B,C", value_parser = crate::args::gyro_cols)]
    gyro_cols: Option<[ColumnRef; 3]>,
    /// Gyro units of the file (rad/s, deg/s, mdps).
    #[arg(long, value_name = "UNIT")]
    units: Option<GyroUnit>,
    /// The file's sampling rate, Hz.
    #[arg(long, value_name = "HZ")]
    fs: Option<f64>,
    /// The segment to use (1-based) when gaps longer than 0.1 s split the recording [default: the longest].
    #[arg(long, value_name = "N")]
    segment: Option<usize>,
    /// Print one JSON object {import, strides}.
    #[arg(long)]
    json: bool,
}

pub fn main(a: InspectArgs) -> Result<()> {
    let opts = ImportOptions {
        sensor: a.sensor,
        gyro_cols: a.gyro_cols,
        units: a.units,
        fs: a.fs,
        segment: a.segment,
        time_col: None,
        accelerometer: false,
    };
    let im = import_file(&a.file, &opts).map_err(crate::args::flag_hint)?;
    let strides = typical_stride(&im.signal, &StrideOptions::default());
    if a.json {
        let s = match &strides {
            Ok(t) => json!({"report": t.report, "model": t.model}),
            Err(e) => json!({"error": e.to_string()}),
        };
        let doc = json!({"file": a.file, "import": im.report, "strides": s});
        println!("{}", serde_json::to_string_pretty(&doc)?);
        return Ok(());
    }
    println!("file:       {}", a.file.display());
    print_layout(&im.report);
    print_columns(&im.report);
    print_timing(&im);
    match &strides {
        Ok(t) => print_strides(&t.report),
        Err(e) => println!("strides:    none ({e})"),
    }
    for line in notes(&im.report) {
        println!("{line}");
    }
    Ok(())
}

/// What to check in an import: the ignored columns, the timing problems,
/// the segments and the warnings, one line each (`inspect` and
/// `simulate --csv` print them alike).
pub fn notes(r: &ImportReport) -> Vec<String> {
    let mut out: Vec<String> = r
        .ignored_columns
        .iter()
        .map(|c| format!("ignored:    {} (column {}): {}", c.name, c.index, c.reason))
        .collect();
    if let Some(t) = &r.timing {
        out.push(format!(
            "timing:     {}median step {:.6} s, jitter {:.3} %, {} gap(s) ({} longer than {} s), \
             longest step {:.4} s{}",
            if t.from_counter {
                "from the packet counter: "
            } else {
                ""
            },
            t.median_dt,
            100.0 * t.jitter,
            t.gaps,
            t.long_gaps,
            timing::LONG_GAP,
            t.largest_step,
            if t.resampled { ", RESAMPLED" } else { "" }
        ));
        if let Some(used) = t.segment {
            let list: Vec<String> = t
                .segments
                .iter()
                .enumerate()
                .map(|(i, s)| {
                    let mark = if i + 1 == used { " (used)" } else { "" };
                    format!(
                        "{}: {:.3} s from {:.3} s, {} samples{mark}",
                        i + 1,
                        s.duration,
                        s.start,
                        s.samples
                    )
                })
                .collect();
            out.push(format!("segments:   {}", list.join("; ")));
        }
    }
    if let (Some(c), Some(n)) = (&r.counter_column, r.dropped_packets) {
        out.push(format!(
            "counter:    {} (column {}), {n} dropped packet(s)",
            c.name, c.index
        ));
    }
    out.extend(r.warnings.iter().map(|w| format!("warning:    {w}")));
    out
}

/// Delimiter, decimal mark, BOM, line ends, where the header and data are.
fn print_layout(r: &ImportReport) {
    let d = &r.dialect;
    let delim = match d.delimiter {
        '\t' => "tab".to_string(),
        ' ' => "spaces".to_string(),
        c => format!("`{c}`"),
    };
    let comma = if d.decimal_comma {
        ", decimal comma"
    } else {
        ""
    };
    let bom = if d.bom { ", UTF-8 BOM" } else { "" };
    let crlf = if d.crlf { ", CRLF" } else { "" };
    println!(
        "layout:     {delim}-separated{comma}{bom}{crlf}, header on line {}, data from line {}",
        d.header_line.map_or("-".into(), |l| l.to_string()),
        d.data_line
    );
    if !d.facts.is_empty() {
        let f: Vec<String> = d
            .facts
            .iter()
            .map(|f| format!("{} {}", f.key, f.value))
            .collect();
        println!("recording:  {}", f.join("; "));
    }
}

/// The columns, sensors, gyro columns and their units, the time column.
fn print_columns(r: &ImportReport) {
    println!("columns:    {}", r.columns.join(", "));
    if !r.sensors.is_empty() {
        println!(
            "sensors:    {} (using {})",
            r.sensors.join(", "),
            r.sensor.as_deref().unwrap_or("-")
        );
    }
    let g: Vec<String> = r
        .gyro_columns
        .iter()
        .map(|c| format!("{} (column {})", c.name, c.index))
        .collect();
    println!("gyro:       {}", g.join(", "));
    let guessed = if r.units_guessed { ", GUESSED" } else { "" };
    println!(
        "units:      {} ({:?}{guessed})",
        r.units.label(),
        r.units_from
    );
    match &r.time_column {
        Some(c) => println!(
            "time:       {} (column {}), unit {}{}{}",
            c.name,
            c.index,
            r.time_unit.map_or("?", |u| u.label()),
            if r.time_unit_guessed {
                " (GUESSED)"
            } else {
                ""
            },
            r.time_epoch_start.map_or(String::new(), |t| format!(
                ", since the epoch (first {t:.3} s)"
            ))
        ),
        None => println!("time:       no time column"),
    }
}

/// Rate, regularity, samples and duration.
fn print_timing(im: &Imported) {
    let r = &im.report;
    println!("rate:       {} Hz ({:?})", r.fs, r.fs_from);
    println!(
        "samples:    {} ({} rows), duration {:.3} s, mean |ω| {:.4} rad/s, largest component \
         {:.4} rad/s",
        r.samples,
        r.rows,
        r.duration,
        im.signal.mean_magnitude(),
        r.max_abs
    );
}

/// The steady strides found and the typical stride made of them.
fn print_strides(s: &StrideReport) {
    println!(
        "strides:    {} steady of {} bounded ({} turning; initiation, termination and odd ones \
         dropped) on axis {} in {:?}{}, stride time {:.3} ± {:.3} s",
        s.strides,
        s.strides_bounded,
        s.turning_strides_dropped,
        ["x", "y", "z"][s.axis],
        s.walking,
        if s.walking_detected {
            " (detected)"
        } else {
            ""
        },
        s.stride_time_mean,
        s.stride_time_sd
    );
    let c = s.direction_centroid;
    println!(
        "            typical stride ({} harmonics): mean |ω| {:.4} rad/s (strides {:.4}), \
         direction centroid ({:.3}, {:.3}, {:.3}), concentration {:.3}",
        s.harmonics,
        s.mean_magnitude,
        s.strides_mean_magnitude,
        c[0],
        c[1],
        c[2],
        s.direction_concentration
    );
}
