//! The data rows of a recording: a `csv` reader over the bytes from the
//! first data line, and of each row only the used cells (gyro x, y, z, the
//! time column, the packet counter) parsed, as numbers in the file's units.
//!
//! ```text
//! bytes[data_offset..] ─► csv::Reader (delimiter, `#` comments, trimmed)
//!   ─► per row: its fields (a trailing delimiter or runs of spaces dropped), width checked
//!   ─► cells ─► ω (file units), time (file units, SampleTimeFine unwrapped, increasing),
//!               counter (whole numbers, unwrapped where they wrap to 0, increasing)
//! ```
//!
//! Errors carry the line of the row and, for a cell, its column and name.

use super::Dialect;
use crate::error::{Error, Result};
use nalgebra::Vector3;

/// Where the used cells of a row are (column numbers are 1-based).
pub(super) struct Layout<'a> {
    pub names: &'a [String], // every column's name, `sensor/axis` for two-row headers
    pub gyro: [usize; 3],    // gyro x, y, z columns
    pub time: Option<usize>, // time column
    pub wraps: bool,         // the time column is SampleTimeFine (µs, wraps at 2³²)
    pub counter: Option<usize>, // packet counter column
    pub header_line: usize,  // line of the header (or of the first row without one)
    pub progress: &'a dyn Fn(f64), // told the fraction of the bytes read (see `read`)
}

/// Rows between two calls of a layout's `progress`.
const PROGRESS_ROWS: usize = 1 << 16;

/// The used cells of every data row, in the file's units.
pub(super) struct Rows {
    pub omega: Vec<Vector3<f64>>, // gyro x, y, z per row, file units
    pub time: Vec<f64>,           // time per row, file units (empty without a time column)
    pub counter: Vec<f64>,        // packet count per row, unwrapped (empty without a counter)
    pub last_line: usize,         // line of the last row read
}

/// The period of SampleTimeFine, µs.
const SAMPLE_TIME_FINE_WRAP: f64 = 4_294_967_296.0; // 2³²

/// Reads the data rows of `bytes` (the whole file) as `d` and `layout`
/// say, telling `layout.progress` the fraction of the bytes read every
/// [`PROGRESS_ROWS`] rows.
pub(super) fn read(bytes: &[u8], d: &Dialect, layout: &Layout) -> Result<Rows> {
    let (mut rdr, delim, line0) = data_reader(bytes, d);
    let width = layout.names.len();
    let mut rec = csv::ByteRecord::new();
    let mut fields: Vec<usize> = Vec::with_capacity(width + 1);
    let mut rows = Rows::with_capacity(bytes.len(), width, layout);
    let mut clock = Clock {
        wraps: layout.wraps,
        offset: 0.0,
    };
    let mut count = Counter { offset: 0.0 };
    rows.last_line = line0 + 1;
    while next_record(&mut rdr, &mut rec, line0, rows.last_line)? {
        let line = line0 + rec.position().map_or(1, |p| p.line() as usize);
        rows.last_line = line;
        used_fields(&rec, delim, width, &mut fields);
        if fields.is_empty() {
            continue;
        }
        check_row(
            fields.len(),
            width,
            rows.omega.len(),
            line,
            layout.header_line,
        )?;
        let get = |c: usize| {
            cell(&rec[fields[c - 1]], d.decimal_comma)
                .map_err(|e| e.at_cell(line, c, &layout.names[c - 1]))
        };
        let g = layout.gyro;
        let w = Vector3::new(get(g[0])?, get(g[1])?, get(g[2])?);
        if let Some(tc) = layout.time {
            let t = clock
                .next(get(tc)?, rows.time.last().copied())
                .map_err(|e| e.at_cell(line, tc, &layout.names[tc - 1]))?;
            rows.time.push(t);
        }
        if let Some(cc) = layout.counter {
            let c = count
                .next(get(cc)?, rows.counter.last().copied())
                .map_err(|e| e.at_cell(line, cc, &layout.names[cc - 1]))?;
            rows.counter.push(c);
        }
        rows.omega.push(w);
        if rows.omega.len().is_multiple_of(PROGRESS_ROWS) {
            let at = rec.position().map_or(0, |p| p.byte()) as f64;
            (layout.progress)(at / bytes.len() as f64);
        }
    }
    Ok(rows)
}

/// The cells of columns `cols` (1-based) of the data rows from `from`
/// (0-based, counted as [`read`] counts them), in the file's units, each
/// given to `visit` with its line and row until it returns false or the
/// rows end: a second pass over `bytes` that parses nothing else and keeps
/// nothing. Errors name the cell and the `accelerometer` option.
pub(super) fn visit_cells(
    bytes: &[u8],
    d: &Dialect,
    names: &[String],
    cols: [usize; 3],
    from: usize,
    mut visit: impl FnMut(usize, usize, Vector3<f64>) -> bool,
) -> Result<()> {
    let (mut rdr, delim, line0) = data_reader(bytes, d);
    let mut rec = csv::ByteRecord::new();
    let mut fields: Vec<usize> = Vec::with_capacity(names.len() + 1);
    let (mut row, mut last_line) = (0, line0 + 1);
    while next_record(&mut rdr, &mut rec, line0, last_line)? {
        let line = line0 + rec.position().map_or(1, |p| p.line() as usize);
        last_line = line;
        used_fields(&rec, delim, names.len(), &mut fields);
        if fields.is_empty() {
            continue;
        }
        if row >= from {
            let get = |c: usize| {
                cell(&rec[fields[c - 1]], d.decimal_comma).map_err(|e| {
                    e.at_cell(line, c, &names[c - 1])
                        .with_field("accelerometer")
                })
            };
            let a = Vector3::new(get(cols[0])?, get(cols[1])?, get(cols[2])?);
            if !visit(line, row, a) {
                break;
            }
        }
        row += 1;
    }
    Ok(())
}

impl Rows {
    /// Room for the rows a file of `bytes` with `width` columns may hold
    /// (a guess from at least 4 bytes per cell), up to the signal's limit.
    fn with_capacity(bytes: usize, width: usize, layout: &Layout) -> Rows {
        let rows_hint = bytes / (width * 4 + 1).max(8);
        let omega: Vec<Vector3<f64>> =
            Vec::with_capacity(rows_hint.min(crate::signal::MAX_SAMPLES));
        let room = |used: bool| Vec::with_capacity(if used { omega.capacity() } else { 0 });
        Rows {
            time: room(layout.time.is_some()),
            counter: room(layout.counter.is_some()),
            omega,
            last_line: 0,
        }
    }
}

/// The reader over the data rows of `bytes` (from the first data line), the
/// delimiter byte, and the line before the first data line (records count
/// their lines from it).
fn data_reader<'a>(bytes: &'a [u8], d: &Dialect) -> (csv::Reader<&'a [u8]>, u8, usize) {
    let delim = if d.delimiter == ' ' {
        b' '
    } else {
        d.delimiter as u8
    };
    let rdr = reader(&bytes[d.data_offset.min(bytes.len())..], delim);
    (rdr, delim, d.data_line - 1)
}

/// A reader of delimited text without headers, rows of any width.
fn reader(data: &[u8], delim: u8) -> csv::Reader<&[u8]> {
    csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .delimiter(delim)
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(data)
}

/// Reads the next record into `rec`: false at the end of the data.
fn next_record(
    rdr: &mut csv::Reader<&[u8]>,
    rec: &mut csv::ByteRecord,
    line0: usize,
    last_line: usize,
) -> Result<bool> {
    rdr.read_byte_record(rec).map_err(|e| {
        let line = e
            .position()
            .map_or(last_line + 1, |p| line0 + p.line() as usize);
        Error::input(format!(
            "cannot read the row ({e}); expected delimited text"
        ))
        .at_line(line)
    })
}

/// The indices of the fields of `rec` that are cells: with spaces as the
/// delimiter, the non-empty ones (runs of spaces); else all, but for the
/// empty field a trailing delimiter leaves.
fn used_fields(rec: &csv::ByteRecord, delim: u8, width: usize, fields: &mut Vec<usize>) {
    fields.clear();
    if delim == b' ' {
        fields.extend((0..rec.len()).filter(|&i| !rec[i].is_empty()));
    } else {
        fields.extend(0..rec.len());
        if fields.len() == width + 1 && rec[width].is_empty() {
            fields.pop();
        }
    }
}

/// Checks that a row of `fields` cells has the header's `width` and that
/// the `rows` before it leave room for it.
fn check_row(
    fields: usize,
    width: usize,
    rows: usize,
    line: usize,
    header_line: usize,
) -> Result<()> {
    if fields != width {
        return Err(Error::input(format!(
            "{fields} fields, expected {width} as in the header (line {header_line}) — a ragged row"
        ))
        .at_line(line));
    }
    if rows >= crate::signal::MAX_SAMPLES {
        return Err(Error::input(format!(
            "more than {} samples; expected a shorter recording",
            crate::signal::MAX_SAMPLES
        ))
        .at_line(line));
    }
    Ok(())
}

/// Parses one cell as a finite number (`dc`: with a decimal comma).
fn cell(raw: &[u8], dc: bool) -> Result<f64> {
    let bad = |what: &str| {
        let shown = String::from_utf8_lossy(&raw[..raw.len().min(40)]).to_string();
        Error::input(format!("expected a number, found {what}`{shown}`"))
    };
    if raw.is_empty() {
        return Err(Error::input("expected a number, found an empty cell"));
    }
    let s = std::str::from_utf8(raw).map_err(|_| bad("non-UTF-8 text "))?;
    let v: f64 = if dc && s.contains(',') {
        let mut buf = [0u8; 64];
        if s.len() > buf.len() {
            return Err(bad(""));
        }
        for (b, c) in buf.iter_mut().zip(s.bytes()) {
            *b = if c == b',' { b'.' } else { c };
        }
        std::str::from_utf8(&buf[..s.len()])
            .ok()
            .and_then(|t| t.parse().ok())
            .ok_or_else(|| bad(""))?
    } else {
        s.parse().map_err(|_| bad(""))?
    };
    if !v.is_finite() {
        return Err(Error::input(format!(
            "expected a finite number, found `{s}`"
        )));
    }
    Ok(v)
}

/// The time column, row by row: unwraps SampleTimeFine and checks that
/// time increases.
struct Clock {
    wraps: bool, // the column wraps at 2³² (SampleTimeFine)
    offset: f64, // wraps so far × 2³², file units
}

impl Clock {
    /// The unwrapped time of a row whose cell reads `raw`, after `prev`
    /// (the previous row's unwrapped time).
    fn next(&mut self, raw: f64, prev: Option<f64>) -> Result<f64> {
        let mut t = raw + self.offset;
        let Some(prev) = prev else { return Ok(t) };
        if self.wraps && t < prev && prev - t > SAMPLE_TIME_FINE_WRAP / 2.0 {
            self.offset += SAMPLE_TIME_FINE_WRAP;
            t += SAMPLE_TIME_FINE_WRAP;
        }
        if t <= prev {
            return Err(Error::input(format!(
                "time {} is not after the previous row's {}; expected increasing time",
                t - self.offset,
                prev - self.offset
            )));
        }
        Ok(t)
    }
}

/// The packet counter, row by row: whole numbers, unwrapped where they
/// fall back (a 16-bit counter wraps from 65535 to 0: the period is the
/// power of two above the previous count), increasing.
struct Counter {
    offset: f64, // wraps so far × their periods, counts
}

impl Counter {
    /// The unwrapped count of a row whose cell reads `raw`, after `prev`
    /// (the previous row's unwrapped count).
    fn next(&mut self, raw: f64, prev: Option<f64>) -> Result<f64> {
        if raw < 0.0 || raw.fract() != 0.0 || raw > 9.0e15 {
            return Err(Error::input(format!(
                "packet count {raw} is not a whole number ≥ 0; expected a counter"
            )));
        }
        let Some(prev) = prev else { return Ok(raw) };
        let before = prev - self.offset; // the previous row's cell
        if raw < before {
            self.offset += ((before as u64) + 1).next_power_of_two().max(256) as f64;
        }
        let c = raw + self.offset;
        if c <= prev {
            return Err(Error::input(format!(
                "packet count {raw} repeats the previous row's {before}; expected increasing counts"
            )));
        }
        Ok(c)
    }
}
