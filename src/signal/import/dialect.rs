//! Dialect sniffing: where the header and the data start, which delimiter,
//! whether numbers use a decimal comma, and what the preamble says.
//!
//! Looks at the first lines of the file only ([`SNIFF_LINES`]). A UTF-8 BOM
//! is skipped, lines end in LF or CRLF. The data start is the first line
//! that splits (with the delimiter tried) into at least two fields, mostly
//! numbers, and is followed by another such line (or is the last line).
//! Delimiters are tried in the order tab, semicolon, comma, whitespace; the
//! first that finds a data start wins (so `0,1;0,2` reads as two numbers
//! with decimal commas). The header is the last non-blank, non-comment line
//! before the data; a non-numeric line with as many fields just above it is
//! a sensor row (two-row header: sensor, then axis). Everything above is
//! the preamble, searched for a sampling rate (`Acquisition frequency:
//! 100 Hz`, `// Update Rate: 100.0Hz`, `Sample rate,128`) and read for its
//! `key: value` lines ([`Fact`]s: an MT Manager export's device id, filter
//! profile and coordinate system). A column whose cells are all empty in
//! the examined data lines is blank (an MT Manager export's
//! `SampleTimeFine` when the device does not send it).
//!
//! ```
//! use gyrodrift::signal::import::sniff_dialect;
//! let d = sniff_dialect(b"// Update Rate: 100.0Hz\nt;gx;gy;gz\n0;0,1;0,2;0,3\n0,01;0,1;0,2;0,3\n").unwrap();
//! assert_eq!(d.delimiter, ';');
//! assert!(d.decimal_comma);
//! assert_eq!(d.header_line, Some(2));
//! assert_eq!(d.preamble_fs, Some(100.0));
//! let mt = sniff_dialect(b"//  DeviceId: 00B47795\nPacketCounter\tSampleTimeFine\tGyr_X\n1\t\t0.1\n2\t\t0.2\n").unwrap();
//! assert_eq!(mt.blank_columns, [2]); // SampleTimeFine, 1-based
//! assert_eq!((mt.facts[0].key.as_str(), mt.facts[0].value.as_str()), ("DeviceId", "00B47795"));
//! ```

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// Lines examined by the sniffer.
pub const SNIFF_LINES: usize = 400;

/// What the sniffer found (line numbers are 1-based, as an editor shows them).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Dialect {
    /// Field delimiter: `\t`, `;`, `,` or ` ` (any run of spaces).
    pub delimiter: char,
    /// Numbers written with a decimal comma (`0,25`).
    pub decimal_comma: bool,
    /// The file starts with a UTF-8 byte-order mark.
    pub bom: bool,
    /// Lines end in CRLF.
    pub crlf: bool,
    /// Line of the header (column names), if any.
    pub header_line: Option<usize>,
    /// Line of the sensor row of a two-row header, if any.
    pub sensor_line: Option<usize>,
    /// First data line.
    pub data_line: usize,
    /// Column names from the header (`column N` without a header).
    pub names: Vec<String>,
    /// Sensor of each column from the sensor row (forward-filled; empty without one).
    pub sensors: Vec<String>,
    /// Lines above the header (and comment lines), as text.
    pub preamble: Vec<String>,
    /// Sampling rate stated in the preamble, Hz.
    pub preamble_fs: Option<f64>,
    /// The preamble's `key: value` lines, in order.
    #[serde(default)]
    pub facts: Vec<Fact>,
    /// Columns (1-based) whose cells are all empty in the examined data lines.
    #[serde(default)]
    pub blank_columns: Vec<usize>,
    /// Byte offset of the first data line (after the BOM).
    #[serde(skip)]
    pub data_offset: usize,
}

/// A `key: value` line of the preamble (`DeviceId: 00B47795`,
/// `Filter Profile: human(46.1)`, `Coordinate system: ENU`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Fact {
    /// The text before the colon.
    pub key: String,
    /// The text after it.
    pub value: String,
}

/// Most facts kept from a preamble.
const MAX_FACTS: usize = 40;

/// The facts of preamble lines: `key: value` (or `key = value`, or
/// `key<delimiter>value` when that makes exactly two fields), comment marks
/// and surrounding delimiters trimmed; lines without a value are headings.
fn facts(preamble: &[String], delim: char) -> Vec<Fact> {
    let trim = |t: &str| {
        t.trim_matches(|c: char| c.is_whitespace() || c == delim || c == '"')
            .to_string()
    };
    preamble
        .iter()
        .filter_map(|l| {
            let l = l.trim_start_matches(['#', '/', '%']).trim();
            let (k, v) = l
                .split_once(':')
                .or_else(|| l.split_once('='))
                .or_else(|| {
                    let f = split(l, delim);
                    (f.len() == 2).then(|| l.split_once(delim)).flatten()
                })?;
            let (key, value) = (trim(k), trim(v));
            (!key.is_empty() && !value.is_empty() && key.chars().count() <= 60)
                .then_some(Fact { key, value })
        })
        .take(MAX_FACTS)
        .collect()
}

/// The columns (1-based) of `width` whose cells are empty in every data
/// line from `lines[data]` on (never with spaces as the delimiter: runs of
/// spaces leave no empty cell).
fn blank_columns(lines: &[Line], data: usize, width: usize, delim: char) -> Vec<usize> {
    if delim == ' ' {
        return Vec::new();
    }
    let mut filled = vec![false; width];
    for l in lines[data..].iter().filter(|l| usable(l)) {
        for (j, f) in split(l.text, delim).iter().enumerate().take(width) {
            filled[j] |= !f.is_empty();
        }
    }
    (1..=width).filter(|&j| !filled[j - 1]).collect()
}

#[derive(Clone, Copy)]
struct Line<'a> {
    start: usize, // byte offset
    text: &'a str,
}

fn is_comment(t: &str) -> bool {
    let t = t.trim_start();
    t.starts_with('#') || t.starts_with("//") || t.starts_with('%')
}

/// Splits a line into trimmed, unquoted fields.
pub(crate) fn split(text: &str, delim: char) -> Vec<&str> {
    fn clean(f: &str) -> &str {
        let f = f.trim();
        f.strip_prefix('"')
            .and_then(|g| g.strip_suffix('"'))
            .unwrap_or(f)
            .trim()
    }
    let mut v: Vec<&str> = if delim == ' ' {
        text.split_whitespace().map(clean).collect()
    } else {
        text.split(delim).map(clean).collect()
    };
    if v.len() > 1 && v.last().is_some_and(|f| f.is_empty()) {
        v.pop(); // trailing delimiter
    }
    v
}

pub(crate) fn parse_number(f: &str, decimal_comma: bool) -> Option<f64> {
    if decimal_comma && f.contains(',') {
        f.replace(',', ".").parse().ok()
    } else {
        f.parse().ok()
    }
}

/// (fields, numeric fields) of a line.
fn numeric_share(text: &str, delim: char, decimal_comma: bool) -> (usize, usize) {
    let f = split(text, delim);
    let num = f
        .iter()
        .filter(|x| !x.is_empty() && parse_number(x, decimal_comma).is_some())
        .count();
    (f.len(), num)
}

fn is_numeric_row(text: &str, delim: char, decimal_comma: bool) -> bool {
    let (n, num) = numeric_share(text, delim, decimal_comma);
    n >= 2 && num >= 2 && 2 * num >= n
}

/// The sampling rate in a preamble line like `Acquisition frequency: 100 Hz`.
fn rate_in(line: &str) -> Option<f64> {
    let l = line.to_lowercase();
    if !(l.contains("freq") || l.contains("rate") || l.contains("sampling") || l.contains("fs"))
        || l.contains("baud")
    {
        return None;
    }
    // the first number after a separator
    let pos = l.find([':', '=', ',', '\t', ';'])?;
    let rest = &l[pos + 1..];
    let start = rest.find(|c: char| c.is_ascii_digit())?;
    let num: String = rest[start..]
        .chars()
        .take_while(|c| c.is_ascii_digit() || *c == '.')
        .collect();
    let v: f64 = num.parse().ok()?;
    let after = rest[start + num.len()..].trim_start();
    let v = if after.starts_with("khz") {
        v * 1000.0
    } else {
        v
    };
    (v.is_finite() && v > 0.0).then_some(v)
}

/// Delimiters in the order they are tried.
const DELIMITERS: [char; 4] = ['\t', ';', ',', ' '];

/// Sniffs the dialect of `bytes` (the whole file or its beginning).
pub fn sniff_dialect(bytes: &[u8]) -> Result<Dialect> {
    let bom = bytes.starts_with(&[0xEF, 0xBB, 0xBF]);
    let body = if bom { &bytes[3..] } else { bytes };
    if body.iter().all(|b| b.is_ascii_whitespace()) {
        return Err(
            Error::input("the file is empty; expected a header and rows of gyro samples")
                .at_line(1),
        );
    }
    let window = sniff_window(body)?;
    let crlf = window.contains("\r\n");
    let lines = split_lines(window);
    for delim in DELIMITERS {
        if let Some(mut d) = dialect_with(&lines, delim) {
            d.bom = bom;
            d.crlf = crlf;
            d.data_offset += if bom { 3 } else { 0 };
            return Ok(d);
        }
    }
    Err(no_data(&lines))
}

/// The first [`SNIFF_LINES`] lines of `body`, cut at a line end, as text.
fn sniff_window(body: &[u8]) -> Result<&str> {
    let mut end = 0;
    let mut count = 0;
    while end < body.len() && count < SNIFF_LINES {
        end = body[end..]
            .iter()
            .position(|&b| b == b'\n')
            .map_or(body.len(), |p| end + p + 1);
        count += 1;
    }
    std::str::from_utf8(&body[..end]).map_err(|e| {
        let line = body[..e.valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1;
        Error::input("the text is not UTF-8; expected a UTF-8 or ASCII text file").at_line(line)
    })
}

/// The lines of the window, without their line ends.
fn split_lines(window: &str) -> Vec<Line<'_>> {
    let mut lines = Vec::new();
    let mut start = 0;
    for l in window.split_inclusive('\n') {
        lines.push(Line {
            start,
            text: l.trim_end_matches(['\n', '\r']),
        });
        start += l.len();
    }
    lines
}

fn usable(l: &Line) -> bool {
    !l.text.trim().is_empty() && !is_comment(l.text)
}

/// The dialect if `delim` finds a data start (BOM and CRLF not yet set;
/// `data_offset` from the start of the text after the BOM).
fn dialect_with(lines: &[Line], delim: char) -> Option<Dialect> {
    let dc = decimal_comma(lines, delim);
    let usable_idx: Vec<usize> = (0..lines.len()).filter(|&i| usable(&lines[i])).collect();
    let p = data_start(lines, &usable_idx, delim, dc)?;
    let data = usable_idx[p];
    let width = split(lines[data].text, delim).len();
    let header = header_above(lines, &usable_idx, p, width, delim, dc);
    let (sensor_line, sensors) = match &header {
        Some((h, names)) => sensor_row(lines, &usable_idx, *h, names.len(), delim, dc),
        None => (None, Vec::new()),
    };
    let top = sensor_line.or(header.as_ref().map(|h| h.0)).unwrap_or(data);
    let preamble: Vec<String> = lines[..top]
        .iter()
        .chain(lines[top..data].iter().filter(|l| is_comment(l.text)))
        .map(|l| l.text.trim().to_string())
        .filter(|t| !t.is_empty())
        .collect();
    let preamble_fs = preamble.iter().find_map(|l| rate_in(l));
    let facts = facts(&preamble, delim);
    let header_idx = header.as_ref().map(|h| h.0);
    let names = match header {
        Some((_, n)) => n,
        None => (1..=width).map(|i| format!("column {i}")).collect(),
    };
    Some(Dialect {
        delimiter: delim,
        decimal_comma: dc,
        bom: false,
        crlf: false,
        header_line: header_idx.map(|h| h + 1),
        sensor_line: sensor_line.map(|s| s + 1),
        data_line: data + 1,
        names,
        sensors,
        preamble,
        preamble_fs,
        facts,
        blank_columns: blank_columns(lines, data, width, delim),
        data_offset: lines[data].start,
    })
}

/// Decimal comma: a data-looking field like 0,25 in the first 50 usable
/// lines while the delimiter is not a comma.
fn decimal_comma(lines: &[Line], delim: char) -> bool {
    delim != ','
        && lines.iter().filter(|l| usable(l)).take(50).any(|l| {
            split(l.text, delim)
                .iter()
                .any(|f| f.contains(',') && f.replace(',', ".").parse::<f64>().is_ok())
        })
}

/// The position in `usable_idx` of the first numeric row followed by
/// another (or last).
fn data_start(lines: &[Line], usable_idx: &[usize], delim: char, dc: bool) -> Option<usize> {
    (0..usable_idx.len()).find(|&p| {
        is_numeric_row(lines[usable_idx[p]].text, delim, dc)
            && usable_idx
                .get(p + 1)
                .is_none_or(|&q| is_numeric_row(lines[q].text, delim, dc))
    })
}

/// The header (its line index and names) of the data at `usable_idx[p]`:
/// the usable line just above, if it is not numeric and has ≥ 2 fields;
/// else a comment line just above with the data's `width` (`# t,gx,gy,gz`).
fn header_above(
    lines: &[Line],
    usable_idx: &[usize],
    p: usize,
    width: usize,
    delim: char,
    dc: bool,
) -> Option<(usize, Vec<String>)> {
    if p > 0 {
        let h = usable_idx[p - 1];
        let f = split(lines[h].text, delim);
        if f.len() >= 2 && !is_numeric_row(lines[h].text, delim, dc) {
            return Some((h, f.iter().map(|s| s.to_string()).collect()));
        }
    }
    let data = usable_idx[p];
    if data > 0 && is_comment(lines[data - 1].text) {
        let t = lines[data - 1]
            .text
            .trim_start()
            .trim_start_matches(['#', '/', '%']);
        let f = split(t, delim);
        if f.len() == width && !is_numeric_row(t, delim, dc) {
            return Some((data - 1, f.iter().map(|s| s.to_string()).collect()));
        }
    }
    None
}

/// A sensor row above the header at line index `h` (`width` names): the
/// usable line above it, not numeric, as wide and not all empty; its line
/// index and each column's sensor (forward-filled).
fn sensor_row(
    lines: &[Line],
    usable_idx: &[usize],
    h: usize,
    width: usize,
    delim: char,
    dc: bool,
) -> (Option<usize>, Vec<String>) {
    let Some(hp) = usable_idx.iter().position(|&i| i == h).filter(|&hp| hp > 0) else {
        return (None, Vec::new());
    };
    let s = usable_idx[hp - 1];
    let mut f = split(lines[s].text, delim);
    if f.len() + 1 == width && lines[s].text.trim_end().ends_with(delim) {
        f.push(""); // `left,,,right,,`: the last sensor's empty cells end the line
    }
    if f.len() != width
        || is_numeric_row(lines[s].text, delim, dc)
        || f.iter().all(|x| x.is_empty())
    {
        return (None, Vec::new());
    }
    let mut sensors = Vec::new();
    let mut last = String::new();
    for x in f {
        if !x.is_empty() {
            last = x.to_string();
        }
        sensors.push(last.clone());
    }
    (Some(s), sensors)
}

/// Why nothing numeric with two fields was found.
fn no_data(lines: &[Line]) -> Error {
    let first = lines.iter().position(usable).unwrap_or(0);
    let widest = DELIMITERS
        .iter()
        .map(|&d| split(lines[first].text, d).len())
        .max()
        .unwrap_or(1);
    if widest < 2 {
        return Error::input(
            "a single column; expected at least two columns separated by tab, `;`, `,` or spaces (time and gyro x, y, z)",
        )
        .at_line(first + 1);
    }
    Error::input(format!(
        "no rows of numbers found in the first {} lines; expected a header followed by numeric rows",
        lines.len()
    ))
    .at_line(first + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rates_in_preamble_lines() {
        assert_eq!(rate_in("Acquisition frequency: 100 Hz"), Some(100.0));
        assert_eq!(rate_in("// Update Rate: 100.0Hz"), Some(100.0));
        assert_eq!(rate_in("Sample rate,128"), Some(128.0));
        assert_eq!(rate_in("Sampling rate = 1.5 kHz"), Some(1500.0));
        assert_eq!(rate_in("DeviceTag: 3"), None);
        assert_eq!(rate_in("Baud rate: 921600"), None);
    }

    #[test]
    fn preamble_facts() {
        let pre: Vec<String> = [
            "// General information:",
            "//  DeviceId: 00B47795",
            "// Coordinate system: ENU",
            "Sample Rate:,128",
            "Test Name,Walk",
            "just text",
        ]
        .map(String::from)
        .to_vec();
        let f = facts(&pre, ',');
        let kv: Vec<(&str, &str)> = f
            .iter()
            .map(|f| (f.key.as_str(), f.value.as_str()))
            .collect();
        assert_eq!(
            kv,
            [
                ("DeviceId", "00B47795"),
                ("Coordinate system", "ENU"),
                ("Sample Rate", "128"),
                ("Test Name", "Walk")
            ]
        );
    }

    #[test]
    fn sensor_row_with_trailing_empty_cells() {
        let d = sniff_dialect(b"left,,,right,,\ngx,gy,gz,gx,gy,gz\n1,2,3,4,5,6\n1,2,3,4,5,6\n")
            .unwrap();
        assert_eq!(d.sensor_line, Some(1));
        assert_eq!(
            d.sensors,
            ["left", "left", "left", "right", "right", "right"]
        );
    }

    #[test]
    fn whitespace_and_comment_header() {
        let d = sniff_dialect(b"# t gx gy gz\n0  1 2 3\n0.1 1 2 3\n").unwrap();
        assert_eq!(d.delimiter, ' ');
        assert_eq!(d.names, ["t", "gx", "gy", "gz"]);
        assert_eq!(d.header_line, Some(1));
        assert_eq!(d.data_line, 2);
    }
}
