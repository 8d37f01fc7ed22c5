//! Ranks with ties (average ranks, scipy's `rankdata(method='average')`)
//! and the tie term Σ(t³ − t) over groups of equal values, shared by the
//! rank tests.
//!
//! ```
//! use gyrodrift::stats::ranks::{ranks, tie_term};
//! assert_eq!(ranks(&[3.0, 1.0, 3.0, 2.0]), vec![3.5, 1.0, 3.5, 2.0]);
//! assert_eq!(tie_term(&[3.0, 1.0, 3.0, 2.0]), 6.0); // one pair: 2³ − 2
//! ```

/// Average ranks (1-based) of `x` in its own order.
pub fn ranks(x: &[f64]) -> Vec<f64> {
    let mut idx: Vec<usize> = (0..x.len()).collect();
    idx.sort_by(|a, b| x[*a].total_cmp(&x[*b]));
    let mut r = vec![0.0; x.len()];
    let mut i = 0;
    while i < idx.len() {
        let mut j = i;
        while j + 1 < idx.len() && x[idx[j + 1]] == x[idx[i]] {
            j += 1;
        }
        let avg = (i + j) as f64 / 2.0 + 1.0;
        for k in &idx[i..=j] {
            r[*k] = avg;
        }
        i = j + 1;
    }
    r
}

/// Σ(t³ − t) over the groups of t equal values in `x`.
pub fn tie_term(x: &[f64]) -> f64 {
    let mut s = x.to_vec();
    s.sort_by(f64::total_cmp);
    let mut sum = 0.0;
    let mut i = 0;
    while i < s.len() {
        let mut j = i;
        while j + 1 < s.len() && s[j + 1] == s[i] {
            j += 1;
        }
        let t = (j - i + 1) as f64;
        sum += t * t * t - t;
        i = j + 1;
    }
    sum
}
