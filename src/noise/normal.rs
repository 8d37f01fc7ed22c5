//! Standard normal draws that are bit-identical on every platform.
//!
//! The ziggurat method (Marsaglia & Tsang 2000, 256 layers, as in
//! rand_distr) with its tables built from the pure-Rust `libm` crate and
//! `libm` for the rare wedge and tail tests. rand_distr's own sampler calls
//! the platform's `exp`/`ln` there (glibc natively, a musl port in wasm32),
//! which differ in the last bit now and then — enough to break "the CLI and
//! the browser give the same numbers". This sampler is the one exception
//! to "use the crate": same algorithm, platform-independent arithmetic.
//!
//! ```
//! use gyrodrift::noise::normal::standard_normal;
//! use rand_core::SeedableRng;
//! let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(1);
//! let n = 100_000;
//! let (mut s, mut s2) = (0.0, 0.0);
//! for _ in 0..n { let x = standard_normal(&mut rng); s += x; s2 += x * x; }
//! assert!((s / n as f64).abs() < 0.02 && (s2 / n as f64 - 1.0).abs() < 0.02);
//! ```

use rand_core::RngCore;
use std::sync::OnceLock;

/// Layers of the ziggurat.
const LAYERS: usize = 256;
/// Start of the tail, R (Marsaglia & Tsang's 256-layer value).
const R: f64 = 3.654_152_885_361_008_8;
/// Area of each layer, V.
const V: f64 = 0.004_928_673_233_99;

/// The ziggurat's layer tables (built once, with `libm`).
#[derive(Debug)]
pub struct Tables {
    x: [f64; LAYERS + 1],
    f: [f64; LAYERS + 1],
}

#[inline(always)]
fn pdf(x: f64) -> f64 {
    libm::exp(-0.5 * x * x)
}

/// The tables, built on first use.
pub fn tables() -> &'static Tables {
    static T: OnceLock<Tables> = OnceLock::new();
    T.get_or_init(|| {
        let mut x = [0.0; LAYERS + 1];
        x[0] = V / pdf(R);
        x[1] = R;
        for i in 1..LAYERS - 1 {
            x[i + 1] = libm::sqrt(-2.0 * libm::log(V / x[i] + pdf(x[i])));
        }
        x[LAYERS] = 0.0;
        let mut f = [0.0; LAYERS + 1];
        for i in 0..=LAYERS {
            f[i] = pdf(x[i]);
        }
        Tables { x, f }
    })
}

/// A uniform in (0, 1) from 52 random bits.
#[inline(always)]
fn open01<G: RngCore>(rng: &mut G) -> f64 {
    ((rng.next_u64() >> 12) as f64 + 0.5) * (1.0 / (1u64 << 52) as f64)
}

/// One N(0, 1) draw.
#[inline(always)]
pub fn standard_normal<G: RngCore>(rng: &mut G) -> f64 {
    sample(tables(), rng)
}

/// One N(0, 1) draw with tables fetched once by the caller (a hot loop
/// hoists [`tables`] out of its iterations).
#[inline(always)]
pub fn sample<G: RngCore>(t: &Tables, rng: &mut G) -> f64 {
    loop {
        let bits = rng.next_u64();
        let i = (bits & 0xff) as usize;
        // 52 high bits → u uniform in [−1, 1).
        let u = f64::from_bits((bits >> 12) | 0x4000_0000_0000_0000) - 3.0;
        let x = u * t.x[i];
        if x.abs() < t.x[i + 1] {
            return x;
        }
        if i == 0 {
            // The tail beyond R (Marsaglia 1964).
            loop {
                let xt = libm::log(open01(rng)) / R;
                let y = libm::log(open01(rng));
                if -2.0 * y >= xt * xt {
                    return if u < 0.0 { xt - R } else { R - xt };
                }
            }
        }
        // The wedge between layers i and i + 1.
        if t.f[i + 1] + (t.f[i] - t.f[i + 1]) * open01(rng) < pdf(x) {
            return x;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_core::SeedableRng;

    #[test]
    fn the_tables_close() {
        let t = tables();
        // The last computed layer edge is small and positive, and the layers shrink.
        assert!(t.x[LAYERS - 1] > 0.0 && t.x[LAYERS - 1] < 0.3, "{}", t.x[LAYERS - 1]);
        assert!(t.x.windows(2).all(|w| w[0] > w[1]));
        // Layer 255's area matches V (the recursion closes).
        let top = t.x[LAYERS - 1] * (1.0 - t.f[LAYERS - 1]);
        assert!((top / V - 1.0).abs() < 1e-6, "{top} vs {V}");
    }

    #[test]
    fn draws_have_the_moments_and_tails_of_a_standard_normal() {
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(12);
        let n = 2_000_000usize;
        let (mut m1, mut m2, mut m4, mut tail3, mut tail4) = (0.0, 0.0, 0.0, 0usize, 0usize);
        for _ in 0..n {
            let x = standard_normal(&mut rng);
            m1 += x;
            m2 += x * x;
            m4 += x * x * x * x;
            tail3 += (x.abs() > 3.0) as usize;
            tail4 += (x.abs() > R) as usize;
        }
        let nf = n as f64;
        // Standard errors: mean 1/√n, variance √2/√n, 4th moment √96/√n; 5 SE bounds.
        assert!((m1 / nf).abs() < 5.0 / nf.sqrt());
        assert!((m2 / nf - 1.0).abs() < 5.0 * 2f64.sqrt() / nf.sqrt());
        assert!((m4 / nf - 3.0).abs() < 5.0 * 96f64.sqrt() / nf.sqrt());
        // P(|x| > 3) = 2.6998e-3, P(|x| > R) = 2.5806e-4 (binomial 5 SE).
        for (count, p) in [(tail3, 2.6998e-3), (tail4, 2.5806e-4)] {
            let se = (p * (1.0 - p) / nf).sqrt();
            assert!((count as f64 / nf - p).abs() < 5.0 * se, "{count} vs {}", p * nf);
        }
    }
}
