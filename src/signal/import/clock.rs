//! The time axis of a recording: which time column (tried in order, an
//! unusable one skipped for the next or for a known rate), or a packet
//! counter at a given rate; the sampling rate; the segments long gaps
//! leave; and the samples on a uniform grid.
//!
//! ```text
//! time columns by preference (blank ones ignored) ─► rows::read ─► seconds from the first row
//!   └─ a cell that is not a number, time that does not increase, an unusable step:
//!      skipped (listed as ignored, with a warning) for the next, or for a given or stated rate
//! no time column: the packet counter, at the rate, is the time axis (dropped packets = gaps)
//! rate: given │ preamble │ time axis │ Xsens VelInc / Acc (`increments`)
//! segments: split at gaps > 0.1 s and > 3 median steps
//! the chosen segment (default: the longest) ─► as read when regular, else linear resampling
//! ```
//!
//! Messages name the import options that would fix them (`fs`, `segment`,
//! `time_col`) as words, and `field` names them; front ends add their own
//! control or flag names.

use super::columns::{self, TimeUnit};
use super::rows::{self, Rows};
use super::timing::{self, Segment, Timing};
use super::{resolve, ColumnInfo, Dialect, Found, IgnoredColumn, ImportOptions, MIN_SAMPLES};
use crate::error::{Error, Result};
use nalgebra::Vector3;

/// A time column as read: its column, unit and regularity.
pub(super) struct TimeAxis {
    pub col: usize,               // 1-based
    pub unit: TimeUnit,           // of its cells
    pub unit_guessed: bool,       // the unit was read off the step size
    pub timing: Timing,           // regularity, s
    pub epoch_start: Option<f64>, // first value, s since 1970, when it counts from the epoch
}

/// The rows of a recording with the time column (if any) that could be read.
pub(super) struct Read {
    pub rows: Rows,                  // used cells; time in s from the first row
    pub time: Option<TimeAxis>,      // the time column used
    pub counter: Option<usize>,      // the packet counter read, 1-based
    pub skipped: Vec<IgnoredColumn>, // time columns that could not be used
}

/// Where the cells are and what the user said.
pub(super) struct Ask<'a> {
    pub d: &'a Dialect,
    pub names: &'a [String], // every column, `sensor/axis` for two-row headers
    pub gyro: [usize; 3],    // gyro x, y, z columns, 1-based
    pub opts: &'a ImportOptions,
    pub header_line: usize,
    pub progress: &'a dyn Fn(f64), // the fraction of the bytes read, as rows::read tells it
}

/// Reads the rows with the first usable time column (see the module doc),
/// or with the packet counter when there is none.
pub(super) fn read_rows(bytes: &[u8], a: &Ask, warnings: &mut Vec<String>) -> Result<Read> {
    let (mut cands, explicit) = time_candidates(a)?;
    let mut counter = counter_candidate(a, &cands);
    let mut skipped: Vec<(IgnoredColumn, Error)> = Vec::new();
    loop {
        let time = cands.first().copied();
        let layout = rows::Layout {
            names: a.names,
            gyro: a.gyro,
            time: time.map(|t| t.0),
            wraps: time.is_some_and(|t| a.d.names[t.0 - 1].eq_ignore_ascii_case("SampleTimeFine")),
            counter: counter.filter(|_| time.is_none()),
            header_line: a.header_line,
            progress: a.progress,
        };
        let mut notes = Vec::new();
        let attempt = rows::read(bytes, a.d, &layout).and_then(|mut rows| {
            if rows.omega.len() < MIN_SAMPLES {
                return Ok((rows, None)); // too little data: read_table says so
            }
            let axis = match time {
                Some((tc, unit)) => Some(time_axis(&mut rows.time, unit, tc, a, &mut notes)?),
                None => None,
            };
            Ok((rows, axis))
        });
        let e = match attempt {
            Ok((rows, time)) => {
                warnings.append(&mut notes);
                return Ok(finish(rows, time, layout.counter, skipped, warnings));
            }
            Err(e) => e,
        };
        match (time, layout.counter) {
            (Some((tc, _)), _) if explicit && e.column == Some(tc) => {
                return Err(e.with_field("time_col"))
            }
            (Some((tc, _)), _) if e.column == Some(tc) => {
                let reason = format!("unusable as time: {e}");
                skipped.push((ignored(a, tc, reason), e));
                cands.remove(0);
                if cands.is_empty() && a.opts.fs.is_none() && a.d.preamble_fs.is_none() {
                    let (_, mut first) = skipped.swap_remove(0);
                    first.message += "; or give fs to use a rate instead";
                    first.field = Some("fs".into());
                    return Err(first);
                }
            }
            (None, Some(cc)) if e.column == Some(cc) => {
                warnings.push(format!(
                    "packet counter `{}` not used: {e}",
                    a.names[cc - 1]
                ));
                counter = None;
            }
            _ => return Err(e),
        }
    }
}

/// The read, with a warning for each time column skipped.
fn finish(
    rows: Rows,
    time: Option<TimeAxis>,
    counter: Option<usize>,
    skipped: Vec<(IgnoredColumn, Error)>,
    warnings: &mut Vec<String>,
) -> Read {
    for (c, _) in &skipped {
        warnings.push(format!("time column `{}` skipped, {}", c.name, c.reason));
    }
    Read {
        rows,
        time,
        counter,
        skipped: skipped.into_iter().map(|(c, _)| c).collect(),
    }
}

fn ignored(a: &Ask, index: usize, reason: String) -> IgnoredColumn {
    IgnoredColumn {
        index,
        name: a.names[index - 1].clone(),
        reason,
    }
}

/// A time column to try: its number (1-based) and the unit its name states.
type Candidate = (usize, Option<TimeUnit>);

/// The time columns to try, and whether the options gave the one: given,
/// else every time-named column that is neither a gyro column nor blank,
/// best first.
fn time_candidates(a: &Ask) -> Result<(Vec<Candidate>, bool)> {
    let d = a.d;
    if let Some(c) = &a.opts.time_col {
        let i = resolve(c, a.names, "time", "time_col", a.header_line)?;
        if d.blank_columns.contains(&i) {
            return Err(Error::input(format!(
                "the time column {i} (`{}`) is empty; expected times in it",
                a.names[i - 1]
            ))
            .at_line(a.header_line)
            .with_field("time_col"));
        }
        let unit = columns::time_column(&d.names[i - 1]).and_then(|t| t.1);
        return Ok((vec![(i, unit)], true));
    }
    let mut found: Vec<(u8, usize, Option<TimeUnit>)> = d
        .names
        .iter()
        .enumerate()
        .map(|(i, n)| (i + 1, n))
        .filter(|(i, _)| !a.gyro.contains(i) && !d.blank_columns.contains(i))
        .filter_map(|(i, n)| columns::time_column(n).map(|(p, u)| (p, i, u)))
        .collect();
    found.sort_by_key(|&(p, i, _)| (p, i));
    Ok((found.into_iter().map(|(_, i, u)| (i, u)).collect(), false))
}

/// The packet counter column (1-based): the first counter-named column
/// that is neither a gyro nor a time candidate nor blank.
fn counter_candidate(a: &Ask, times: &[Candidate]) -> Option<usize> {
    (1..=a.d.names.len()).find(|i| {
        !a.gyro.contains(i)
            && !times.iter().any(|t| t.0 == *i)
            && !a.d.blank_columns.contains(i)
            && columns::counter_column(&a.d.names[i - 1])
    })
}

/// Converts the time column `time` (column `tc`) to seconds from its first
/// row (its unit guessed from the median step when its name does not state
/// it, with a warning) and analyses its regularity.
fn time_axis(
    time: &mut [f64],
    unit: Option<TimeUnit>,
    tc: usize,
    a: &Ask,
    warnings: &mut Vec<String>,
) -> Result<TimeAxis> {
    let name = &a.names[tc - 1];
    let field = if a.opts.time_col.is_some() {
        "time_col"
    } else {
        "fs"
    };
    let at_column = |e: Error| e.at_cell(a.d.data_line, tc, name).with_field(field);
    let (unit, unit_guessed) = match unit {
        Some(u) => (u, false),
        None => (
            guess_time_unit(time, name, warnings).map_err(at_column)?,
            true,
        ),
    };
    let s = unit.to_s();
    let t0 = time[0];
    time.iter_mut().for_each(|t| *t = (*t - t0) * s);
    let timing = timing::analyse(time);
    if !(timing.median_dt > 0.0 && 1.0 / timing.median_dt <= 1e6) {
        return Err(at_column(Error::input(format!(
            "median time step {} s is not a usable sampling interval; expected a rate ≤ 1 MHz",
            timing.median_dt
        ))));
    }
    // 1e8 s after 1970 is 1973, 1e10 s is 2286: such a start counts from the epoch
    let epoch_start = Some(t0 * s).filter(|t| (1e8..1e10).contains(t));
    Ok(TimeAxis {
        col: tc,
        unit,
        unit_guessed,
        timing,
        epoch_start,
    })
}

/// The unit of the time column `name` from its median step, with a warning.
fn guess_time_unit(time: &[f64], name: &str, warnings: &mut Vec<String>) -> Result<TimeUnit> {
    let med = {
        let mut dd: Vec<f64> = time.windows(2).map(|w| w[1] - w[0]).collect();
        dd.sort_by(f64::total_cmp);
        crate::stats::percentile_sorted(&dd, 50.0)
    };
    let Some(u) = timing::guess_unit(med) else {
        return Err(Error::input(format!(
            "median time step {med} is too long for any unit; expected s, ms, µs or ns"
        )));
    };
    warnings.push(format!(
        "time unit of `{name}` guessed: {} (median step {med} → {:.6} Hz)",
        u.label(),
        1.0 / (med * u.to_s())
    ));
    Ok(u)
}

/// Where a sampling rate may come from, in the order they are used.
pub(super) struct RateSources<'a> {
    pub given: Option<f64>,         // Hz, the options' fs
    pub preamble: Option<f64>,      // Hz, stated above the header
    pub timing: Option<&'a Timing>, // the time column's
    // Hz read off VelInc / Acc (`increments`), or why it could not be
    pub increments: Option<std::result::Result<f64, String>>,
}

/// The sampling rate: given, else stated in the preamble, else read off
/// the time column, else off the increments; an error without any (naming
/// the time columns that were `ignored`, and why the increments did not
/// answer).
pub(super) fn choose_rate(
    s: RateSources,
    header_line: usize,
    ignored: &[IgnoredColumn],
) -> Result<(f64, Found)> {
    match s {
        RateSources { given: Some(f), .. } => Ok((f, Found::Explicit)),
        RateSources {
            preamble: Some(f), ..
        } => Ok((f, Found::Preamble)),
        RateSources {
            timing: Some(t), ..
        } => Ok((timing::rate_of(t), Found::TimeColumn)),
        RateSources {
            increments: Some(Ok(f)),
            ..
        } => Ok((f, Found::Heuristic)),
        RateSources { increments, .. } => {
            let why: Vec<String> = ignored
                .iter()
                .filter(|c| columns::time_column(&c.name).is_some())
                .map(|c| format!("; `{}` is {}", c.name, c.reason))
                .collect();
            let velinc = increments
                .and_then(|r| r.err())
                .map_or(String::new(), |e| format!("; {e}"));
            Err(Error::input(format!(
                "no sampling rate: no time column (looked for SampleTimeFine, time…, timestamp, \
                 …_time, seconds_elapsed, t{}) and no rate in the lines above the header{velinc}; give fs",
                why.concat()
            ))
            .at_line(header_line)
            .with_field("fs"))
        }
    }
}

/// The time axis of a packet counter `counts` at `fs` (Hz): seconds from
/// the first row, its regularity, and the packets missing.
pub(super) fn counter_axis(counts: &[f64], fs: f64) -> (Vec<f64>, Timing, usize) {
    let c0 = counts[0];
    let time: Vec<f64> = counts.iter().map(|c| (c - c0) / fs).collect();
    let mut t = timing::analyse(&time);
    t.from_counter = true;
    (time, t, dropped(counts))
}

/// Packets missing from increasing counts.
pub(super) fn dropped(counts: &[f64]) -> usize {
    let span = counts[counts.len() - 1] - counts[0] + 1.0;
    (span as usize).saturating_sub(counts.len())
}

/// `omega` on a uniform grid at `fs` (Hz) over the time axis `time` (s):
/// the segment asked for (1-based; default the longest) when long gaps
/// split the recording, as read when regular, else resampled by linear
/// interpolation (with a warning). Warns too when the time axis's rate
/// differs from `fs`. Returns the samples and the rows `[lo, hi)` of the
/// segment used.
pub(super) fn on_uniform_grid(
    t: &mut Timing,
    time: &[f64],
    omega: Vec<Vector3<f64>>,
    (fs, fs_from): (f64, Found),
    want: Option<usize>,
    warnings: &mut Vec<String>,
) -> Result<(Vec<Vector3<f64>>, [usize; 2])> {
    let from_time = 1.0 / t.median_dt;
    if fs_from != Found::TimeColumn && ((from_time - fs) / fs).abs() > 0.02 {
        warnings.push(format!(
            "the time column says {from_time:.4} Hz, using {fs} Hz ({fs_from:?})"
        ));
    }
    let ranges = timing::split(time, t.median_dt);
    let [lo, hi] = if ranges.len() > 1 {
        t.segments = ranges
            .iter()
            .map(|&[a, b]| segment(&time[a..b], fs, t.median_dt))
            .collect();
        let i = choose_segment(&t.segments, want)?;
        t.segment = Some(i + 1);
        warnings.push(split_warning(t, i, want.is_none()));
        ranges[i]
    } else {
        one_segment(want)?;
        [0, time.len()]
    };
    let (tt, ww) = (&time[lo..hi], &omega[lo..hi]);
    if !timing::needs_resampling(tt, t.median_dt) {
        let kept = if hi - lo == omega.len() {
            omega
        } else {
            ww.to_vec()
        };
        return Ok((kept, [lo, hi]));
    }
    let seg = if hi - lo == time.len() {
        t.clone()
    } else {
        timing::analyse(tt)
    };
    warnings.push(format!(
        "irregular sampling{} (jitter {:.2} %, {} gap(s), longest step {:.4} s): resampled to a uniform {fs} Hz grid by linear interpolation",
        t.segment.map_or(String::new(), |i| format!(" in segment {i}")),
        100.0 * seg.jitter,
        seg.gaps,
        seg.largest_step
    ));
    t.resampled = true;
    Ok((timing::resample(tt, ww, fs), [lo, hi]))
}

/// The segment of the rows at times `t` (s from the recording's start).
fn segment(t: &[f64], fs: f64, median_dt: f64) -> Segment {
    let samples = timing::grid_samples(t, fs, median_dt);
    Segment {
        start: t[0],
        duration: samples as f64 / fs,
        rows: t.len(),
        samples,
    }
}

/// The segment (0-based) asked for (1-based), else the longest (the first
/// of equals); an error when it does not exist or is too short.
fn choose_segment(segments: &[Segment], want: Option<usize>) -> Result<usize> {
    let i = match want {
        Some(n) if (1..=segments.len()).contains(&n) => n - 1,
        Some(n) => {
            return Err(Error::input(format!(
                "segment {n} does not exist; gaps split the recording into {} segments, 1 to {}",
                segments.len(),
                segments.len()
            ))
            .with_field("segment"))
        }
        None => (0..segments.len()).fold(0, |best, k| {
            if segments[k].duration > segments[best].duration {
                k
            } else {
                best
            }
        }),
    };
    if segments[i].samples < MIN_SAMPLES {
        return Err(Error::input(format!(
            "segment {} holds {} sample(s) ({:.3} s from {:.3} s); expected at least {MIN_SAMPLES}: choose a longer segment",
            i + 1,
            segments[i].samples,
            segments[i].duration,
            segments[i].start
        ))
        .with_field("segment"));
    }
    Ok(i)
}

/// Checks that a recording no gap splits is asked for no segment but the first.
pub(super) fn one_segment(want: Option<usize>) -> Result<()> {
    match want {
        Some(n) if n != 1 => Err(Error::input(format!(
            "segment {n} does not exist; no gap longer than {} s splits the recording (1 segment)",
            timing::LONG_GAP
        ))
        .with_field("segment")),
        _ => Ok(()),
    }
}

/// What the long gaps did and which segment `i` (0-based) is used, the
/// longest when `default`.
fn split_warning(t: &Timing, i: usize, default: bool) -> String {
    let s = &t.segments[i];
    let longest = if default { ", the longest" } else { "" };
    format!(
        "{} gap(s) longer than {} s (the longest {:.3} s) split the recording into {} segments; \
         using segment {} ({:.3} s from {:.3} s, {} samples{longest}): choose another with segment",
        t.long_gaps,
        timing::LONG_GAP,
        t.largest_step,
        t.segments.len(),
        i + 1,
        s.duration,
        s.start,
        s.samples
    )
}

/// The column report of `index` (1-based).
pub(super) fn column(names: &[String], index: usize) -> ColumnInfo {
    ColumnInfo {
        index,
        name: names[index - 1].clone(),
    }
}
