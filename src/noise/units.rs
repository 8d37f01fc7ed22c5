//! Values with units, as datasheets write them: `0.005 °/s/√Hz`,
//! `5 mdps/rtHz`, `0.3 deg/rth`, `8 °/h`, `±3 %`, `131 LSB/(°/s)`.
//!
//! A unit is parsed into a scale to SI (rad, s, LSB) and a dimension
//! (exponents of angle, time and LSB). The caller says which dimensions it
//! accepts, so `0.3 °/√h` and `0.005 °/s/√Hz` both read as a noise
//! density (both are angle·time^−½; converting one into the other by the
//! units alone is the "two-sided" reading ARW = ND·60, see
//! [`super::spec`]). ASCII spellings work everywhere: `deg` for °, `rt` or
//! `sqrt` for √ (`rtHz`, `sqrt(Hz)`, `rth`), `dps` for °/s, `hr` for h.
//!
//! Accepted atoms: `rad mrad urad deg ° mdeg udeg` (angle), `s sec ms min h hr
//! hour` (time), `Hz kHz` (1/time), `dps mdps udps` (°/s), `LSB digit`,
//! `% ppm`; operators `/`, `*`, `·`, a space (multiplies), parentheses,
//! `^n` (n a multiple of ½) and `√`/`sqrt`/`rt`. Units are case-insensitive.
//!
//! ```
//! use gyrodrift::noise::units::{parse, Dimension};
//! let nd = parse("0.005 deg/s/rtHz", &[Dimension::NoiseDensity]).unwrap();
//! assert!((nd.si - 0.005f64.to_radians()).abs() < 1e-15); // rad/s/√Hz
//! let b = parse("8 °/h", &[Dimension::Rate]).unwrap();
//! assert!((b.si - 3.8785e-5).abs() < 1e-9);                // rad/s
//! let err = parse("8 deg", &[Dimension::Rate]).unwrap_err();
//! assert!(err.contains("angular rate"), "{err}");
//! ```

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Kinds of quantity a datasheet gives, by their dimension.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Dimension {
    /// angle·time^−½: noise density (°/s/√Hz) or angle random walk (°/√h); SI rad/√s.
    NoiseDensity,
    /// angle·time^−3/2: rate random walk (°/h/√h, °/s/√s); SI rad/s/√s.
    RateRandomWalk,
    /// angle/time: rates, biases, offsets (°/s, °/h, dps); SI rad/s.
    Rate,
    /// time (s, min, h); SI s.
    Time,
    /// 1/time (Hz); SI Hz.
    Frequency,
    /// No dimension (%, ppm, a bare number); SI fraction.
    Fraction,
    /// LSB per angular rate (LSB/(°/s)); SI LSB/(rad/s).
    Sensitivity,
    /// Angular rate per LSB (mdps/LSB); SI rad/s/LSB.
    Resolution,
    /// An angle (deg, rad); SI rad.
    Angle,
}

impl Dimension {
    /// Exponents ×2 of (angle, time, LSB).
    fn exponents(self) -> [i32; 3] {
        match self {
            Dimension::NoiseDensity => [2, -1, 0],
            Dimension::RateRandomWalk => [2, -3, 0],
            Dimension::Rate => [2, -2, 0],
            Dimension::Time => [0, 2, 0],
            Dimension::Frequency => [0, -2, 0],
            Dimension::Fraction => [0, 0, 0],
            Dimension::Sensitivity => [-2, 2, 2],
            Dimension::Resolution => [2, -2, -2],
            Dimension::Angle => [2, 0, 0],
        }
    }

    fn from_exponents(e: [i32; 3]) -> Option<Dimension> {
        Dimension::ALL.into_iter().find(|d| d.exponents() == e)
    }

    /// The SI unit values of this dimension are returned in.
    pub fn si_unit(self) -> &'static str {
        match self {
            Dimension::NoiseDensity => "rad/s/√Hz",
            Dimension::RateRandomWalk => "rad/s/√s",
            Dimension::Rate => "rad/s",
            Dimension::Time => "s",
            Dimension::Frequency => "Hz",
            Dimension::Fraction => "(fraction)",
            Dimension::Sensitivity => "LSB/(rad/s)",
            Dimension::Resolution => "rad/s/LSB",
            Dimension::Angle => "rad",
        }
    }

    /// Every dimension.
    pub const ALL: [Dimension; 9] = [
        Dimension::NoiseDensity,
        Dimension::RateRandomWalk,
        Dimension::Rate,
        Dimension::Time,
        Dimension::Frequency,
        Dimension::Fraction,
        Dimension::Sensitivity,
        Dimension::Resolution,
        Dimension::Angle,
    ];

    /// Units of this dimension as datasheets write them, the usual first
    /// (each parses with [`parse`]; a front end offers them in a picker).
    pub fn common_units(self) -> &'static [&'static str] {
        match self {
            Dimension::NoiseDensity => &["°/s/√Hz", "mdps/√Hz", "rad/s/√Hz", "°/√h", "rad/√s"],
            Dimension::RateRandomWalk => &["°/h/√h", "°/s/√s", "rad/s/√s"],
            Dimension::Rate => &["°/s", "mdps", "°/h", "rad/s"],
            Dimension::Time => &["s", "min", "h"],
            Dimension::Frequency => &["Hz", "kHz"],
            Dimension::Fraction => &["%", "ppm", ""],
            Dimension::Sensitivity => &["LSB/(°/s)"],
            Dimension::Resolution => &["mdps/LSB", "°/s/LSB"],
            Dimension::Angle => &["°", "mrad", "rad"],
        }
    }

    /// What a value of this dimension is, with examples (for error messages).
    pub fn describe(self) -> &'static str {
        match self {
            Dimension::NoiseDensity => {
                "a noise density or angle random walk (deg/s/rtHz, dps/rtHz, mdps/rtHz, rad/s/rtHz, deg/rth, rad/rts)"
            }
            Dimension::RateRandomWalk => "a rate random walk (deg/h/rth, deg/s/rts, rad/s/rts)",
            Dimension::Rate => "an angular rate (deg/s, dps, mdps, deg/h, rad/s)",
            Dimension::Time => "a time (s, min, h)",
            Dimension::Frequency => "a frequency (Hz)",
            Dimension::Fraction => "a fraction (%, ppm, or a bare number)",
            Dimension::Sensitivity => "a sensitivity (LSB/(deg/s))",
            Dimension::Resolution => "a resolution (mdps/LSB, deg/s/LSB)",
            Dimension::Angle => "an angle (deg, rad)",
        }
    }
}

/// A parsed value: in SI units of its dimension.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Parsed {
    /// The value in [`Dimension::si_unit`].
    pub si: f64,
    /// Which of the accepted dimensions it has.
    pub dim: Dimension,
}

/// A unit: scale to SI and exponents ×2 of (angle, time, LSB).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Unit {
    scale: f64,
    exp: [i32; 3],
}

impl Unit {
    const ONE: Unit = Unit {
        scale: 1.0,
        exp: [0, 0, 0],
    };
    fn mul(self, o: Unit) -> Unit {
        Unit {
            scale: self.scale * o.scale,
            exp: [0, 1, 2].map(|i| self.exp[i] + o.exp[i]),
        }
    }
    fn inv(self) -> Unit {
        Unit {
            scale: 1.0 / self.scale,
            exp: self.exp.map(|e| -e),
        }
    }
    /// self^(half/2). A resulting exponent beyond ±MAX_EXPONENT is refused
    /// (no physical unit has one; it keeps the integer arithmetic exact).
    fn pow_halves(self, half: i32) -> Result<Unit, String> {
        // unsigned_abs: a power beyond i32 arrives saturated at i32::MIN,
        // whose abs() overflows.
        const BOUND: u32 = 2 * MAX_EXPONENT as u32;
        let exp = self.exp.map(|e| {
            e.checked_mul(half)
                .filter(|x| x.unsigned_abs() <= BOUND && half.unsigned_abs() <= BOUND)
        });
        let Some(exp) = exp.into_iter().collect::<Option<Vec<i32>>>() else {
            return Err(format!(
                "a power gives an exponent beyond ±{MAX_EXPONENT}: no unit has one"
            ));
        };
        let exp = [exp[0], exp[1], exp[2]];
        if exp.iter().any(|e| e % 2 != 0) {
            return Err("a power gives a fractional exponent other than ½ (only √ of time units is meaningful)".into());
        }
        Ok(Unit {
            scale: libm::pow(self.scale, half as f64 / 2.0),
            exp: exp.map(|e| e / 2),
        })
    }
}

/// The largest exponent of a base unit (angle, time, LSB) a power may give.
const MAX_EXPONENT: i32 = 100;

const DEG: f64 = PI / 180.0;

fn atom(name: &str) -> Option<Unit> {
    let u = |scale: f64, a: i32, t: i32, l: i32| {
        Some(Unit {
            scale,
            exp: [a, t, l],
        })
    };
    match name {
        "rad" | "radian" | "radians" => u(1.0, 2, 0, 0),
        "mrad" => u(1e-3, 2, 0, 0),
        "urad" => u(1e-6, 2, 0, 0),
        "deg" | "degree" | "degrees" | "°" => u(DEG, 2, 0, 0),
        "mdeg" | "m°" => u(1e-3 * DEG, 2, 0, 0),
        "udeg" | "u°" => u(1e-6 * DEG, 2, 0, 0),
        "s" | "sec" | "second" | "seconds" => u(1.0, 0, 2, 0),
        "ms" => u(1e-3, 0, 2, 0),
        "min" | "minute" | "minutes" => u(60.0, 0, 2, 0),
        "h" | "hr" | "hour" | "hours" => u(3600.0, 0, 2, 0),
        "hz" => u(1.0, 0, -2, 0),
        "khz" => u(1e3, 0, -2, 0),
        "dps" => u(DEG, 2, -2, 0),
        "mdps" => u(1e-3 * DEG, 2, -2, 0),
        "udps" => u(1e-6 * DEG, 2, -2, 0),
        "lsb" | "lsbs" | "digit" | "digits" | "count" | "counts" => u(1.0, 0, 0, 2),
        "%" => u(1e-2, 0, 0, 0),
        "ppm" => u(1e-6, 0, 0, 0),
        _ => None,
    }
}

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Ident(String),
    Num(f64),
    Div,
    Mul,
    Pow,
    Open,
    Close,
}

fn tokens(unit: &str) -> Result<Vec<Tok>, String> {
    let norm = unit
        .trim()
        .to_lowercase()
        .replace('√', " sqrt ")
        .replace(['·', '×', '⋅'], "*")
        .replace(['µ', 'μ'], "u")
        .replace('²', "^2")
        .replace('³', "^3");
    let mut out = Vec::new();
    let chars: Vec<char> = norm.chars().collect();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        match c {
            ' ' | '\t' => i += 1,
            '/' => {
                out.push(Tok::Div);
                i += 1
            }
            '*' => {
                out.push(Tok::Mul);
                i += 1
            }
            '^' => {
                out.push(Tok::Pow);
                i += 1
            }
            '(' | '[' => {
                out.push(Tok::Open);
                i += 1
            }
            ')' | ']' => {
                out.push(Tok::Close);
                i += 1
            }
            '%' | '°' => {
                out.push(Tok::Ident(c.to_string()));
                i += 1
            }
            c if c.is_ascii_digit() || c == '.' || c == '-' || c == '+' => {
                let j = (i + 1..chars.len())
                    .find(|&j| !(chars[j].is_ascii_digit() || chars[j] == '.'))
                    .unwrap_or(chars.len());
                let s: String = chars[i..j].iter().collect();
                out.push(Tok::Num(
                    s.parse().map_err(|_| format!("`{s}` is not a number"))?,
                ));
                i = j;
            }
            c if c.is_alphabetic() => {
                let j = (i..chars.len())
                    .find(|&j| !(chars[j].is_alphabetic() || chars[j] == '°'))
                    .unwrap_or(chars.len());
                out.push(Tok::Ident(chars[i..j].iter().collect()));
                i = j;
            }
            c => return Err(format!("unexpected character `{c}`")),
        }
    }
    Ok(out)
}

struct UnitParser {
    toks: Vec<Tok>,
    pos: usize,
}

impl UnitParser {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.pos)
    }
    fn next(&mut self) -> Option<Tok> {
        let t = self.toks.get(self.pos).cloned();
        self.pos += 1;
        t
    }
    fn expr(&mut self) -> Result<Unit, String> {
        let mut u = self.factor()?;
        loop {
            match self.peek() {
                Some(Tok::Div) => {
                    self.pos += 1;
                    u = u.mul(self.factor()?.inv());
                }
                Some(Tok::Mul) => {
                    self.pos += 1;
                    u = u.mul(self.factor()?);
                }
                Some(Tok::Ident(_)) | Some(Tok::Open) => u = u.mul(self.factor()?),
                _ => return Ok(u),
            }
        }
    }
    fn factor(&mut self) -> Result<Unit, String> {
        let mut u = self.primary()?;
        if self.peek() == Some(&Tok::Pow) {
            self.pos += 1;
            let (num, den) = match self.next() {
                Some(Tok::Num(n)) => (n, 1.0),
                Some(Tok::Open) => {
                    let a = match self.next() {
                        Some(Tok::Num(n)) => n,
                        _ => return Err("expected an exponent after `^(`".into()),
                    };
                    let b = if self.peek() == Some(&Tok::Div) {
                        self.pos += 1;
                        match self.next() {
                            Some(Tok::Num(n)) => n,
                            _ => return Err("expected a denominator in `^(a/b)`".into()),
                        }
                    } else {
                        1.0
                    };
                    if self.next() != Some(Tok::Close) {
                        return Err("expected `)` after the exponent".into());
                    }
                    (a, b)
                }
                _ => return Err("expected an exponent after `^`".into()),
            };
            let halves = 2.0 * num / den;
            if (halves - halves.round()).abs() > 1e-9 {
                return Err(format!("exponent {} is not a multiple of ½", num / den));
            }
            u = u.pow_halves(halves.round() as i32)?;
        }
        Ok(u)
    }
    fn primary(&mut self) -> Result<Unit, String> {
        match self.next() {
            Some(Tok::Open) => {
                let u = self.expr()?;
                if self.next() != Some(Tok::Close) {
                    return Err("missing `)`".into());
                }
                Ok(u)
            }
            Some(Tok::Ident(name)) => {
                if name == "sqrt" || name == "rt" {
                    return self.primary()?.pow_halves(1);
                }
                if let Some(u) = atom(&name) {
                    return Ok(u);
                }
                for prefix in ["sqrt", "rt"] {
                    if let Some(u) = name.strip_prefix(prefix).and_then(atom) {
                        return u.pow_halves(1);
                    }
                }
                Err(format!("unknown unit `{name}`"))
            }
            Some(Tok::Num(1.0)) => Ok(Unit::ONE),
            Some(t) => Err(format!("unexpected `{t:?}`")),
            None => Err("the unit ends too early".into()),
        }
    }
}

fn parse_unit(unit: &str) -> Result<Unit, String> {
    let toks = tokens(unit)?;
    if toks.is_empty() {
        return Ok(Unit::ONE);
    }
    let mut p = UnitParser { toks, pos: 0 };
    let u = p.expr()?;
    if p.pos < p.toks.len() {
        return Err(format!("unexpected `{:?}` after the unit", p.toks[p.pos]));
    }
    Ok(u)
}

/// Splits `"0.005 deg/s/rtHz"` (or `"0.005dps/rtHz"`, `"±3 %"`) into the number and the unit text.
/// A decimal comma reads as a decimal point (`"0,005"` is 0.005); a number
/// that could also be read with a thousands separator (`"1,000"`), or mixes
/// commas and points, is refused with a message saying how to write it.
pub fn split(text: &str) -> Result<(f64, &str), String> {
    let t = text.trim();
    let t = t
        .strip_prefix('±')
        .or_else(|| t.strip_prefix("+/-"))
        .unwrap_or(t)
        .trim_start();
    let b = t.as_bytes();
    let mut j = 0;
    if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
        j += 1;
    }
    while j < b.len() && (b[j].is_ascii_digit() || b[j] == b'.' || b[j] == b',') {
        j += 1;
    }
    // An exponent only when e/E is followed by a digit or a signed digit.
    if j < b.len() && (b[j] == b'e' || b[j] == b'E') {
        let k = if j + 1 < b.len() && (b[j + 1] == b'+' || b[j + 1] == b'-') {
            j + 2
        } else {
            j + 1
        };
        if k < b.len() && b[k].is_ascii_digit() {
            j = k;
            while j < b.len() && b[j].is_ascii_digit() {
                j += 1;
            }
        }
    }
    let num = decimal_point(text, &t[..j])?;
    let value: f64 = num.parse().map_err(|_| {
        format!("`{text}` does not start with a number (expected e.g. `0.005 deg/s/rtHz`)")
    })?;
    if !value.is_finite() {
        return Err(format!("`{text}`: the number is not finite"));
    }
    Ok((value, t[j..].trim()))
}

/// The number `num` (the start of `text`) with a decimal comma made a
/// point; refuses the forms a reader could take two ways.
fn decimal_point(text: &str, num: &str) -> Result<String, String> {
    let commas = num.matches(',').count();
    if commas == 0 {
        return Ok(num.to_string());
    }
    let how = "write the number with a decimal point and no thousands separator";
    if commas > 1 || num.contains('.') {
        return Err(format!(
            "`{text}`: the number has a thousands separator or several decimal marks; {how} (e.g. `1000.5`)"
        ));
    }
    let mantissa = num.split(['e', 'E']).next().unwrap_or(num);
    let (int, frac) = mantissa.split_once(',').expect("one comma");
    let digits = int.trim_start_matches(['+', '-']);
    if frac.len() == 3 && !digits.is_empty() && digits != "0" {
        return Err(format!(
            "`{text}`: `{mantissa}` may be {digits}.{frac} (a decimal comma) or {digits}{frac} (a thousands separator); {how}"
        ));
    }
    Ok(num.replacen(',', ".", 1))
}

/// A value read from a form's value box `text` with the unit chosen
/// beside it (`unit_box`): see [`read`].
#[derive(Debug, Clone, PartialEq)]
pub struct Reading {
    /// The figure as it goes into a spec: the number and the unit it is in
    /// (the typed one, or the unit box's).
    pub quantity: Quantity,
    /// The value in SI and its dimension.
    pub parsed: Parsed,
    /// Whether the unit was typed in the value box.
    pub typed_unit: bool,
}

/// Reads a value box: a bare number is in `unit_box`; a number typed with
/// its unit (`"5 mdps/rtHz"`) is in that unit, which must be of one of
/// `expected` and of the unit box's kind whenever the unit box holds a
/// known unit (a unit box of another kind than the typed unit is a
/// contradiction, not an override). Decimal commas as [`split`].
///
/// ```
/// use gyrodrift::noise::units::{read, Dimension};
/// let nd = [Dimension::NoiseDensity];
/// let r = read("5 mdps/rtHz", "deg/s/rtHz", &nd).unwrap();
/// assert_eq!((r.quantity.value, r.quantity.unit.as_str()), (5.0, "mdps/rtHz"));
/// assert!((r.parsed.si - 0.005f64.to_radians()).abs() < 1e-18);
/// assert_eq!(read("0,005", "deg/s/rtHz", &nd).unwrap().quantity.value, 0.005);
/// let e = read("5 mdps/rtHz", "deg/h", &nd).unwrap_err();
/// assert!(e.contains("unit box"), "{e}");
/// ```
pub fn read(text: &str, unit_box: &str, expected: &[Dimension]) -> Result<Reading, String> {
    let (value, typed) = split(text)?;
    let unit_box = unit_box.trim();
    if typed.is_empty() {
        let parsed = convert(value, unit_box, expected)?;
        return Ok(Reading {
            quantity: Quantity::new(value, unit_box),
            parsed,
            typed_unit: false,
        });
    }
    let parsed = convert(value, typed, expected)?;
    let boxed = parse_unit(unit_box)
        .ok()
        .filter(|_| !unit_box.is_empty())
        .and_then(|u| Dimension::from_exponents(u.exp));
    if let Some(d) = boxed.filter(|d| *d != parsed.dim) {
        return Err(format!(
            "`{}` is {}, but the unit box beside it says `{unit_box}` ({}); clear the unit typed in the value or choose its kind beside it",
            text.trim(),
            kind(parsed.dim),
            kind(d)
        ));
    }
    Ok(Reading {
        quantity: Quantity::new(value, typed),
        parsed,
        typed_unit: true,
    })
}

/// A dimension's kind in words: "a noise density or angle random walk".
fn kind(d: Dimension) -> &'static str {
    d.describe().split(" (").next().unwrap_or_default()
}

/// Converts `value` in `unit` to SI, checking its dimension is one of `expected`.
pub fn convert(value: f64, unit: &str, expected: &[Dimension]) -> Result<Parsed, String> {
    let u =
        parse_unit(unit).map_err(|e| format!("unit `{unit}`: {e}; expected {}", list(expected)))?;
    match Dimension::from_exponents(u.exp).filter(|d| expected.contains(d)) {
        Some(dim) => Ok(Parsed {
            si: value * u.scale,
            dim,
        }),
        None => {
            let got = Dimension::from_exponents(u.exp)
                .map_or("a quantity of no known kind", kind)
                .to_string();
            let shown = if unit.is_empty() {
                "no unit".to_string()
            } else {
                format!("`{unit}`")
            };
            Err(format!("{shown} is {got}; expected {}", list(expected)))
        }
    }
}

/// Parses `"number unit"` and converts it to SI (see [`convert`]).
pub fn parse(text: &str, expected: &[Dimension]) -> Result<Parsed, String> {
    let (v, unit) = split(text)?;
    convert(v, unit, expected)
}

fn list(expected: &[Dimension]) -> String {
    expected
        .iter()
        .map(|d| d.describe())
        .collect::<Vec<_>>()
        .join(" or ")
}

/// `x` rounded to `digits` significant digits (as JavaScript's
/// `Number(x.toPrecision(digits))`): the figures people read.
///
/// ```
/// use gyrodrift::noise::units::round_significant;
/// assert_eq!(round_significant(7.84088762917, 3), 7.84);
/// assert_eq!(round_significant(0.000123456, 3), 0.000123);
/// assert_eq!(round_significant(283_000.4, 3), 283_000.0);
/// ```
pub fn round_significant(x: f64, digits: usize) -> f64 {
    if !x.is_finite() || x == 0.0 {
        return x;
    }
    format!("{:.*e}", digits.max(1) - 1, x).parse().unwrap_or(x)
}

/// A datasheet figure as written: a number and its unit. In JSON either
/// `"0.005 deg/s/rtHz"` or `{"value": 0.005, "unit": "deg/s/rtHz"}`; it is
/// written back as the string form.
#[derive(Debug, Clone, PartialEq)]
pub struct Quantity {
    /// The number as written.
    pub value: f64,
    /// The unit as written (may be empty for a fraction).
    pub unit: String,
}

impl Quantity {
    /// A quantity from a number and a unit.
    pub fn new(value: f64, unit: &str) -> Self {
        Quantity {
            value,
            unit: unit.to_string(),
        }
    }

    /// Parses `"0.005 deg/s/rtHz"`.
    pub fn parse(text: &str) -> Result<Self, String> {
        let (value, unit) = split(text)?;
        parse_unit(unit).map_err(|e| format!("unit `{unit}`: {e}"))?;
        Ok(Quantity {
            value,
            unit: unit.to_string(),
        })
    }

    /// The value in SI, checked to have one of the `expected` dimensions.
    pub fn si(&self, expected: &[Dimension]) -> Result<Parsed, String> {
        convert(self.value, &self.unit, expected)
    }
}

impl std::fmt::Display for Quantity {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.unit.is_empty() {
            write!(f, "{}", self.value)
        } else if self.unit == "%" {
            write!(f, "{} %", self.value)
        } else {
            write!(f, "{} {}", self.value, self.unit)
        }
    }
}

impl std::str::FromStr for Quantity {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Quantity::parse(s)
    }
}

impl Serialize for Quantity {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.to_string())
    }
}

impl<'de> Deserialize<'de> for Quantity {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(deny_unknown_fields)]
        struct Parts {
            value: f64,
            #[serde(default)]
            unit: String,
        }
        match serde_json::Value::deserialize(d)? {
            serde_json::Value::String(s) => Quantity::parse(&s).map_err(serde::de::Error::custom),
            v @ serde_json::Value::Object(_) => {
                let p: Parts = serde_json::from_value(v).map_err(serde::de::Error::custom)?;
                parse_unit(&p.unit).map_err(|e| serde::de::Error::custom(format!("unit `{}`: {e}", p.unit)))?;
                Ok(Quantity { value: p.value, unit: p.unit })
            }
            serde_json::Value::Number(n) => Err(serde::de::Error::custom(format!(
                "{n} has no unit: write a value with its unit, e.g. \"0.005 deg/s/rtHz\" or {{\"value\": 0.005, \"unit\": \"deg/s/rtHz\"}}"
            ))),
            other => Err(serde::de::Error::custom(format!(
                "expected a value with its unit such as \"0.005 deg/s/rtHz\", got {other}"
            ))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use Dimension::*;

    fn si(text: &str, d: Dimension) -> f64 {
        parse(text, &[d])
            .unwrap_or_else(|e| panic!("{text}: {e}"))
            .si
    }

    #[test]
    fn every_common_unit_parses_to_its_dimension() {
        for d in Dimension::ALL {
            for u in d.common_units() {
                let p = convert(1.0, u, &[d]).unwrap_or_else(|e| panic!("{u}: {e}"));
                assert_eq!(p.dim, d, "{u}");
            }
        }
    }

    #[test]
    fn every_listed_spelling_converts_to_si() {
        let nd = 0.005 * DEG; // rad/s/√Hz
        for t in [
            "0.005 °/s/√Hz",
            "0.005 deg/s/rtHz",
            "0.005dps/rtHz",
            "5 mdps/√Hz",
            "5 mdps/rtHz",
            "0.005 deg/s/sqrt(Hz)",
            "0.005 deg/(s*sqrt(hz))",
            "0.005 deg/s/Hz^0.5",
            "0.005 dps/Hz^(1/2)",
        ] {
            assert!((si(t, NoiseDensity) - nd).abs() < 1e-18, "{t}");
        }
        // 1 °/√h = 2.9089e-4 rad/√s (PRESETS.md); rad/√s is rad/s/√Hz.
        assert!((si("1 °/√h", NoiseDensity) - 2.9089e-4).abs() < 1e-8);
        assert!((si("1 deg/rth", NoiseDensity) - 2.9089e-4).abs() < 1e-8);
        assert_eq!(si("2e-3 rad/√s", NoiseDensity), 2e-3);
        assert_eq!(si("2e-3 rad/s/rtHz", NoiseDensity), 2e-3);
        // 1 °/h = 4.8481e-6 rad/s, 1 °/s = 1.7453e-2 rad/s (PRESETS.md).
        assert!((si("1 °/h", Rate) - 4.8481e-6).abs() < 1e-10);
        assert!((si("1 deg/hr", Rate) - 4.8481e-6).abs() < 1e-10);
        assert!((si("1 °/s", Rate) - 1.7453e-2).abs() < 1e-6);
        assert!((si("1 dps", Rate) - 1.7453e-2).abs() < 1e-6);
        assert!((si("1000 mdps", Rate) - 1.7453e-2).abs() < 1e-6);
        assert_eq!(si("0.01 rad/s", Rate), 0.01);
        assert_eq!(si("±3 %", Fraction), 0.03);
        assert!((si("200 ppm", Fraction) - 2e-4).abs() < 1e-18);
        assert_eq!(si("0.02", Fraction), 0.02);
        assert!((si("131 LSB/(°/s)", Sensitivity) - 131.0 / DEG).abs() < 1e-9);
        assert!((si("8.75 mdps/LSB", Resolution) - 8.75e-3 * DEG).abs() < 1e-18);
        assert!((si("1 deg/h/rth", RateRandomWalk) - DEG / 3600.0 / 60.0).abs() < 1e-18);
        assert_eq!(si("100 s", Time), 100.0);
        assert_eq!(si("2 min", Time), 120.0);
        assert_eq!(si("100 Hz", Frequency), 100.0);
    }

    #[test]
    fn errors_say_what_was_expected() {
        let e = parse("0.005 deg/s", &[NoiseDensity]).unwrap_err();
        assert!(
            e.contains("angular rate") && e.contains("expected a noise density"),
            "{e}"
        );
        let e = parse("8 furlongs/h", &[Rate]).unwrap_err();
        assert!(
            e.contains("unknown unit `furlongs`") && e.contains("expected an angular rate"),
            "{e}"
        );
        let e = parse("deg/h", &[Rate]).unwrap_err();
        assert!(e.contains("does not start with a number"), "{e}");
        let e = parse("3", &[Rate]).unwrap_err();
        assert!(e.contains("no unit"), "{e}");
        let e = serde_json::from_str::<Quantity>("0.005")
            .unwrap_err()
            .to_string();
        assert!(e.contains("has no unit"), "{e}");
        // The fuzzer's find: a huge power overflowed the exponent arithmetic.
        // And a huge negative one, saturated at i32::MIN (the scenario fuzzer's
        // second find, fuzz/corpus/scenario keeps it).
        for text in [
            "7 hz^62212222222222222",
            "1 (s^64)^64 deg",
            "1 %^1000000",
            "1 %^-100000000000",
            "1445444447H^-00000200000001039549404e-0*",
            "1 s^-3000000000",
        ] {
            let e = parse(text, &Dimension::ALL).unwrap_err();
            assert!(e.contains("beyond ±100"), "{text}: {e}");
        }
        assert!(parse("0.1 deg/h^(1/2)", &Dimension::ALL).is_ok());
    }

    #[test]
    fn a_decimal_comma_is_a_decimal_point_and_ambiguous_numbers_are_refused() {
        assert_eq!(split("0,005").unwrap(), (0.005, ""));
        assert_eq!(split("0,005 deg/s/rtHz").unwrap(), (0.005, "deg/s/rtHz"));
        assert_eq!(split("12,5 %").unwrap(), (12.5, "%"));
        assert_eq!(split("-2,5e-3 rad/s").unwrap(), (-2.5e-3, "rad/s"));
        assert_eq!(split("0,0025").unwrap(), (0.0025, ""));
        assert!((si("0,005 °/s/√Hz", NoiseDensity) - 0.005 * DEG).abs() < 1e-18);
        for bad in ["1,000", "1,000.5", "1,000,000", "2,5.1"] {
            let e = split(bad).unwrap_err();
            assert!(e.contains("decimal point"), "{bad}: {e}");
        }
        // "0,005" is never read as 5 (a dropped comma) nor as 0.
        assert_ne!(split("0,005").unwrap().0, 5.0);
    }

    #[test]
    fn a_typed_unit_overrides_a_unit_box_of_its_kind_only() {
        let nd = [NoiseDensity];
        let r = read("5 mdps/rtHz", "deg/s/rtHz", &nd).unwrap();
        assert!(r.typed_unit);
        assert_eq!(r.quantity, Quantity::new(5.0, "mdps/rtHz"));
        let bare = read("0.3", "°/√h", &nd).unwrap();
        assert!(!bare.typed_unit);
        assert_eq!(bare.quantity, Quantity::new(0.3, "°/√h"));
        // 0.3 °/√h = 0.005 °/s/√Hz: the same SI value by the units alone.
        assert!((bare.parsed.si - r.parsed.si).abs() < 1e-18);
        // A typed unit of another kind than the unit box's is refused…
        let e = read("5 mdps/rtHz", "°/h", &[NoiseDensity, Rate]).unwrap_err();
        assert!(e.contains("unit box") && e.contains("angular rate"), "{e}");
        // (also when the field takes only the typed unit's kind: the unit box contradicts it)
        let e = read("5 mdps/rtHz", "°/h", &nd).unwrap_err();
        assert!(e.contains("unit box") && e.contains("noise density"), "{e}");
        // …and one of a kind the field does not take, whatever the unit box.
        let e = read("5 mdps/rtHz", "°/h", &[Rate]).unwrap_err();
        assert!(e.contains("expected an angular rate"), "{e}");
        let e = read("8 furlongs", "deg/h", &[Rate]).unwrap_err();
        assert!(e.contains("unknown unit `furlongs`"), "{e}");
        // A unit box that does not parse is overridden by a good typed unit.
        assert!(read("8 deg/h", "furlongs", &[Rate]).is_ok());
        assert!(read("8", "furlongs", &[Rate]).is_err());
        assert_eq!(read("2,5", "%", &[Fraction]).unwrap().parsed.si, 0.025);
    }

    #[test]
    fn quantity_reads_both_json_forms_and_writes_the_string() {
        let a: Quantity = serde_json::from_str(r#""0.005 deg/s/rtHz""#).unwrap();
        let b: Quantity =
            serde_json::from_str(r#"{"value": 0.005, "unit": "deg/s/rtHz"}"#).unwrap();
        assert_eq!(a, b);
        assert_eq!(serde_json::to_string(&a).unwrap(), r#""0.005 deg/s/rtHz""#);
    }
}
