//! `simulate --vertical`: the world's vertical (up) in the sensor frame at
//! t = 0, read as a vector `X,Y,Z` (any length, e.g. an accelerometer
//! reading at rest, 0,0,9.81) or an axis name (`x`, `y`, `z`, `-x`, `-y`,
//! `-z`). It goes into the scenario's `vertical` field; the library splits
//! θ into tilt and heading about it (`gyrodrift::sim::split`).
//!
//! ```text
//! gyrodrift simulate --signal gait:shank --wn 0.01 --vertical z --json   # JSON gains tilt, heading
//! ```

/// Parses `X,Y,Z` or an axis name into a vector of non-zero, finite length
/// (`gyrodrift::sim::split::parse_vertical`, the page's reader too).
pub fn parse(s: &str) -> Result<[f64; 3], String> {
    gyrodrift::sim::split::parse_vertical(s).map_err(|e| e.message.clone())
}

#[cfg(test)]
mod tests {
    #[test]
    fn axes_and_vectors() {
        assert_eq!(super::parse("z"), Ok([0.0, 0.0, 1.0]));
        assert_eq!(super::parse("-Y"), Ok([0.0, -1.0, 0.0]));
        assert_eq!(super::parse("0.1,0,-9.8"), Ok([0.1, 0.0, -9.8]));
        assert!(super::parse("0,0,0").is_err());
        assert!(super::parse("up").is_err());
    }
}
