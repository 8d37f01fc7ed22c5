//! Value parsers shared by the subcommands: vectors `X,Y,Z`, pairs `A,B`.

/// Parses `X,Y,Z` (three numbers) or a single number (the same on every axis).
pub fn per_axis(s: &str) -> Result<[f64; 3], String> {
    let v = numbers(s)?;
    match v.len() {
        1 => Ok([v[0]; 3]),
        3 => Ok([v[0], v[1], v[2]]),
        n => Err(format!("expected one number or three (X,Y,Z), got {n}")),
    }
}

/// Parses `X,Y,Z` (exactly three numbers).
pub fn vector3(s: &str) -> Result<[f64; 3], String> {
    let v = numbers(s)?;
    match v.len() {
        3 => Ok([v[0], v[1], v[2]]),
        n => Err(format!("expected three numbers X,Y,Z, got {n}")),
    }
}

/// Parses `A,B` (exactly two numbers).
pub fn pair(s: &str) -> Result<[f64; 2], String> {
    let v = numbers(s)?;
    match v.len() {
        2 => Ok([v[0], v[1]]),
        n => Err(format!("expected two numbers A,B, got {n}")),
    }
}

fn numbers(s: &str) -> Result<Vec<f64>, String> {
    s.split(',')
        .enumerate()
        .map(|(i, t)| {
            let t = t.trim();
            let v: f64 = t.parse().map_err(|_| format!("item {} `{t}` is not a number", i + 1))?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(format!("item {} `{t}` is not finite", i + 1))
            }
        })
        .collect()
}
