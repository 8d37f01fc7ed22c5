//! atan for every lane of a [`V`] at once, two ways:
//!
//! - [`atan_sixteenths`], for the kernel's error angles beyond the short
//!   atan series (large errors, as bias instability makes them): a table
//!   of atan(j/16) and a short series about the nearest sixteenth, one
//!   division, within 1 ulp of the true value.
//! - [`atan`] and [`atan2`], exactly `libm`'s bits: the same fdlibm
//!   algorithm (the reduction of x to one of five intervals, the same odd
//!   and even polynomials, the same constants, the same IEEE operations in
//!   the same order), with the interval chosen per lane by selects instead
//!   of branches — for the tilt and heading angles, whose scalar form is
//!   `libm::atan2`.
//!
//! ```
//! use gyrodrift::sim::atan::{atan, atan_sixteenths, IN_RANGE};
//! use gyrodrift::sim::lanes::V;
//! let x = V([0.3, 0.6, 1.0, 2.0]);
//! assert!(IN_RANGE.contains(&0.3) && IN_RANGE.contains(&2.0));
//! let a = atan(x);
//! for l in 0..4 {
//!     assert_eq!(a.0[l].to_bits(), libm::atan(x.0[l]).to_bits());
//! }
//! let t = V([0.125, 0.4, 0.77, 1.0]);
//! let b = atan_sixteenths(t);
//! for l in 0..4 {
//!     assert!((b.0[l] - libm::atan(t.0[l])).abs() <= 2e-16 * b.0[l]);
//! }
//! ```

use super::lanes::V;

/// The arguments [`atan`] takes: 2⁻²⁷ ≤ x < 2⁶⁶, where `libm::atan` goes
/// through its reduction and polynomial (below, it returns x; beyond, π/2).
pub const IN_RANGE: std::ops::Range<f64> = 7.450_580_596_923_828e-9..7.378_697_629_483_821e19;

/// atan of the reduction's centres 0.5, 1, 1.5, ∞: high parts (fdlibm's
/// bits, as `libm` spells them in hex).
const ATANHI: [f64; 4] = bits([
    0x3fdd_ac67_0561_bb4f,
    0x3fe9_21fb_5444_2d18,
    0x3fef_730b_d281_f69b,
    0x3ff9_21fb_5444_2d18,
]);

/// Their low parts (fdlibm's).
const ATANLO: [f64; 4] = bits([
    0x3c7a_2b7f_222f_65e2,
    0x3c81_a626_3314_5c07,
    0x3c70_0788_7af0_cbbd,
    0x3c91_a626_3314_5c07,
]);

/// The polynomial's coefficients (fdlibm's).
const AT: [f64; 11] = bits([
    0x3fd5_5555_5555_550d,
    0xbfc9_9999_9998_ebc4,
    0x3fc2_4924_9200_83ff,
    0xbfbc_71c6_fe23_1671,
    0x3fb7_45cd_c54c_206e,
    0xbfb3_b0f2_af74_9a6d,
    0x3fb1_0d66_a0d0_3d51,
    0xbfad_de2d_52de_fd9a,
    0x3fa9_7b4b_2476_0deb,
    0xbfa2_b444_2c6a_6c2f,
    0x3f90_ad3a_e322_da11,
]);

/// The doubles with these bit patterns.
const fn bits<const N: usize>(b: [u64; N]) -> [f64; N] {
    let mut f = [0.0; N];
    let mut i = 0;
    while i < N {
        f[i] = f64::from_bits(b[i]);
        i += 1;
    }
    f
}

/// atan x per lane, bit for bit `libm::atan(x)`, for lanes with x in
/// [`IN_RANGE`] (x ≥ 0); other lanes get a meaningless value.
#[inline(always)]
pub fn atan<const L: usize>(x: V<L>) -> V<L> {
    // The reduction: x' = num/den about the centre c = `id` (fdlibm's
    // intervals, by the high word of x); below 7/16, x' = x/1 = x.
    let (mut num, mut den, mut hi, mut lo) = ([0.0; L], [0.0; L], [0.0; L], [0.0; L]);
    let mut direct = [false; L];
    for l in 0..L {
        let x = x.0[l];
        let ix = (x.to_bits() >> 32) as u32 & 0x7fff_ffff;
        let id = if ix < 0x3fdc_0000 {
            direct[l] = true;
            (num[l], den[l]) = (x, 1.0);
            0
        } else if ix < 0x3fe6_0000 {
            (num[l], den[l]) = (2.0 * x - 1.0, 2.0 + x);
            0
        } else if ix < 0x3ff3_0000 {
            (num[l], den[l]) = (x - 1.0, x + 1.0);
            1
        } else if ix < 0x4003_8000 {
            (num[l], den[l]) = (x - 1.5, 1.0 + 1.5 * x);
            2
        } else {
            (num[l], den[l]) = (-1.0, x);
            3
        };
        (hi[l], lo[l]) = (ATANHI[id], ATANLO[id]);
    }
    let x = V(num) / V(den);
    let z = x * x;
    let w = z * z;
    let s1 = z * (AT[0] + w * (AT[2] + w * (AT[4] + w * (AT[6] + w * (AT[8] + w * AT[10])))));
    let s2 = w * (AT[1] + w * (AT[3] + w * (AT[5] + w * (AT[7] + w * AT[9]))));
    let poly = x * (s1 + s2);
    let near = x - poly;
    let far = V(hi) - ((poly - V(lo)) - x);
    V(std::array::from_fn(|l| {
        if direct[l] {
            near.0[l]
        } else {
            far.0[l]
        }
    }))
}

/// atan(j/16), j = 0..32, as hi + lo (hi the double nearest, lo the
/// double nearest the rest), from 200-bit arithmetic (mpmath:
/// `h = float(atan(mpf(j)/16)); lo = float(atan(mpf(j)/16) - h)`).
const SIXTEENTHS_HI: [f64; 32] = bits([
    0x0000000000000000,
    0x3faff55bb72cfdea,
    0x3fbfd5ba9aac2f6e,
    0x3fc7b97b4bce5b02,
    0x3fcf5b75f92c80dd,
    0x3fd362773707ebcc,
    0x3fd6f61941e4def1,
    0x3fda64eec3cc23fd,
    0x3fddac670561bb4f,
    0x3fe0657e94db30d0,
    0x3fe1e00babdefeb4,
    0x3fe345f01cce37bb,
    0x3fe4978fa3269ee1,
    0x3fe5d58987169b18,
    0x3fe700a7c5784634,
    0x3fe819d0b7158a4d,
    0x3fe921fb54442d18,
    0x3fea1a25f2c82506,
    0x3feb034f38649c88,
    0x3febde70ed439fe7,
    0x3fecac7c57846f9e,
    0x3fed6e57cf4f0aca,
    0x3fee24dd44c855d1,
    0x3feed0d97c9041c9,
    0x3fef730bd281f69b,
    0x3ff006132e34d617,
    0x3ff04e67277a01d7,
    0x3ff092ce471853cc,
    0x3ff0d38f2c5ba09f,
    0x3ff110eb007f39f7,
    0x3ff14b1dd5f90ce1,
    0x3ff1825f074030d9,
]);

/// The low parts of [`SIXTEENTHS_HI`].
const SIXTEENTHS_LO: [f64; 32] = bits([
    0x0000000000000000,
    0xbc3c934d86d23f1d,
    0xbc4cd37686760c17,
    0x3c5347b0b4f881ca,
    0x3c68ab6e3cf7afbd,
    0xbc6963a544b672d8,
    0xbc7c63aae6f6e918,
    0xbc724dec1b50b7ff,
    0x3c7a2b7f222f65e2,
    0xbc7d5b495f6349e6,
    0xbc5928df287a668f,
    0x3c81021137c71102,
    0x3c72419a87f2a458,
    0x3c60028e4bc5e7ca,
    0xbc78c34d25aadef6,
    0xbc7bf76229d3b917,
    0x3c81a62633145c07,
    0xbc68b4c3611182fc,
    0xbc8be88d6936f833,
    0xbc7a2b56372c05ef,
    0x3c80dae13ad18a6b,
    0xbc8763b9456ae66e,
    0x3c8f7ac612ab33d8,
    0xbc52629e3b5da490,
    0x3c7007887af0cbbd,
    0x3c9b343dfa868d93,
    0x3c67115496c13eb6,
    0x3c8269f9b3e200c2,
    0xbc9bd0dc231bfd70,
    0xbc912b2ff85e5500,
    0xbc7212d570a63fa2,
    0xbc59523f0af0d3b5,
]);

/// 1.5·2⁵²: x + ROUND − ROUND rounds 0 ≤ x < 2⁵¹ to an integer, which is
/// also the low bits of x + ROUND.
const ROUND: f64 = 6_755_399_441_055_744.0;

/// atan t per lane for 0 ≤ t < 1.95 (the error angle's t = tan(θ/4) ≤ 1),
/// within 1 ulp: about the nearest centre c = j/16, atan t = atan c +
/// atan u with u = (t − c)/(1 + t·c), |u| ≤ 1/32, atan c from the table
/// (hi + lo) and atan u by its series to u¹¹ (the first omitted term,
/// u¹³/13, is below 2⁻⁶⁸ of atan c for j ≥ 1). t − c is exact (Sterbenz)
/// for j ≥ 2, i.e. t ≥ 3/32. Every lane does the same IEEE operations, so
/// a lane's bits depend on its t alone, whatever the lane count or the
/// instruction set.
#[inline(always)]
pub fn atan_sixteenths<const L: usize>(t: V<L>) -> V<L> {
    let big = 16.0 * t + ROUND;
    let c = (big - ROUND) * (1.0 / 16.0);
    let u = (t - c) / (1.0 + t * c);
    let u2 = u * u;
    let p = u
        * (1.0
            - u2 * (1.0 / 3.0
                - u2 * (1.0 / 5.0 - u2 * (1.0 / 7.0 - u2 * (1.0 / 9.0 - u2 * (1.0 / 11.0))))));
    let mut hi = [0.0; L];
    let mut lo = [0.0; L];
    for l in 0..L {
        let j = (big.0[l].to_bits() & 31) as usize;
        (hi[l], lo[l]) = (SIXTEENTHS_HI[j], SIXTEENTHS_LO[j]);
    }
    V(hi) + (p + V(lo))
}

/// Smallest w for which [`atan2`] takes a lane: `libm::atan2(s, w)` is
/// `atan(s/w)` there for every 0 < s < 2 (far from its |s/w| > 2⁶⁴ case).
const MIN_W: f64 = 8.673_617_379_884_035e-19; // 2⁻⁶⁰

/// `libm::atan2(s, w)` per lane, bit for bit, for s, w ≥ 0, and which lanes
/// that holds for: those with s < 2, w ≥ 2⁻⁶⁰ and s/w in [`IN_RANGE`],
/// where `libm` computes atan(s/w) by [`atan`]. The caller does the other
/// lanes with `libm` itself.
#[inline(always)]
pub fn atan2<const L: usize>(s: V<L>, w: V<L>) -> (V<L>, [bool; L]) {
    let x = s / w;
    let exact =
        std::array::from_fn(|l| s.0[l] < 2.0 && w.0[l] >= MIN_W && IN_RANGE.contains(&x.0[l]));
    (atan(x), exact)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every lane's bits against `libm::atan` on `xs` (4 at a time).
    fn check(xs: &[f64]) {
        for c in xs.chunks_exact(4) {
            let a = atan(V([c[0], c[1], c[2], c[3]]));
            for l in 0..4 {
                assert_eq!(
                    a.0[l].to_bits(),
                    libm::atan(c[l]).to_bits(),
                    "x = {:e}",
                    c[l]
                );
            }
        }
    }

    /// The distance of `a` from `b` in units in the last place of `b`.
    fn ulps(a: f64, b: f64) -> f64 {
        let ulp = f64::from_bits(b.to_bits() + 1) - b;
        (a - b).abs() / ulp
    }

    #[test]
    fn the_sixteenths_are_atans_of_sixteenths() {
        for j in 1..32 {
            let (hi, lo) = (SIXTEENTHS_HI[j], SIXTEENTHS_LO[j]);
            let libm = libm::atan(j as f64 / 16.0);
            assert!(
                ulps(hi, libm) <= 1.0,
                "atan({j}/16): {hi:e} vs libm {libm:e}"
            );
            assert!(
                ulps(hi + 2.0 * lo, hi) <= 1.0,
                "lo of {j}/16 is below half an ulp"
            );
        }
        assert_eq!((SIXTEENTHS_HI[0], SIXTEENTHS_LO[0]), (0.0, 0.0));
    }

    #[test]
    fn sixteenths_are_within_an_ulp_of_libm_on_every_lane_count() {
        // 400 000 uniform t over the kernel's range [1/8, 1], then each
        // centre j/16 and the midpoints between centres with neighbours.
        let mut rng = crate::rng::stream(7, 0, crate::rng::Source::WhiteNoise);
        use rand_core::RngCore;
        let mut ts: Vec<f64> = (0..400_000)
            .map(|_| 0.125 + 0.875 * ((rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64))
            .collect();
        for j in 2..=16 {
            for x in [j as f64 / 16.0, (j as f64 + 0.5) / 16.0] {
                for d in [-1i64, 0, 1] {
                    ts.push(f64::from_bits((x.to_bits() as i64 + d) as u64));
                }
            }
        }
        ts.retain(|&t| (0.125..=1.0).contains(&t));
        while !ts.len().is_multiple_of(8) {
            ts.push(1.0);
        }
        let mut worst = 0.0f64;
        for c in ts.chunks_exact(8) {
            let eight = atan_sixteenths(V::<8>(c.try_into().unwrap()));
            let four = atan_sixteenths(V::<4>(c[..4].try_into().unwrap()));
            for l in 0..8 {
                let one = atan_sixteenths(V([c[l]])).0[0];
                assert_eq!(eight.0[l].to_bits(), one.to_bits(), "t = {:e}", c[l]);
                if l < 4 {
                    assert_eq!(four.0[l].to_bits(), one.to_bits(), "t = {:e}", c[l]);
                }
                worst = worst.max(ulps(one, libm::atan(c[l])));
            }
        }
        // libm's atan is itself within 1 ulp of the truth; in these draws
        // the two never differ by more than one.
        assert!(worst <= 1.0, "{worst} ulp from libm");
        println!("atan_sixteenths: at most {worst} ulp from libm::atan");
    }

    #[test]
    fn lanes_give_libms_bits_across_every_interval() {
        // 400 000 log-uniform arguments over the whole range (every one of
        // the five intervals), then the interval edges and their neighbours.
        let mut rng = crate::rng::stream(5, 0, crate::rng::Source::WhiteNoise);
        use rand_core::RngCore;
        let (a, b) = (IN_RANGE.start.ln(), IN_RANGE.end.ln());
        let xs: Vec<f64> = (0..400_000)
            .map(|_| {
                let u = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
                (a + u * (b - a)).exp()
            })
            .filter(|x| IN_RANGE.contains(x))
            .collect();
        check(&xs[..xs.len() / 4 * 4]);
        let mut edges = vec![];
        for hi in [
            0x3e40_0000u64,
            0x3fdc_0000,
            0x3fe6_0000,
            0x3ff3_0000,
            0x4003_8000,
        ] {
            let e = f64::from_bits(hi << 32);
            for d in [-2i64, -1, 0, 1, 2] {
                let x = f64::from_bits((e.to_bits() as i64 + d) as u64);
                if IN_RANGE.contains(&x) {
                    edges.push(x);
                }
            }
        }
        edges.extend([0.25, 0.5, 1.0, 1.5, 2.0, 1e10, IN_RANGE.start]);
        while !edges.len().is_multiple_of(4) {
            edges.push(0.7);
        }
        check(&edges);
    }

    #[test]
    fn atan2_gives_libms_bits_where_it_says_so() {
        // Error-angle-like arguments: s in (0, 1], w in [0, 1], with w down
        // to 0 (libm's π/2 cases, which atan2 must not claim).
        let mut rng = crate::rng::stream(6, 0, crate::rng::Source::WhiteNoise);
        use rand_core::RngCore;
        let mut u = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        let mut claimed = 0usize;
        for k in 0..100_000 {
            let s = V([u(), 1.0 - u() * 1e-3, u() * 1e-3, u()]);
            let w = V([u(), u() * 1e-20, [0.0, 1.0, MIN_W][k % 3], u() * u()]);
            let (a, exact) = atan2(s, w);
            for l in 0..4 {
                if exact[l] {
                    claimed += 1;
                    let b = libm::atan2(s.0[l], w.0[l]);
                    assert_eq!(a.0[l].to_bits(), b.to_bits(), "{:e}, {:e}", s.0[l], w.0[l]);
                }
            }
            assert!(!exact[1] && (w.0[2] != 0.0 || !exact[2]));
        }
        assert!(claimed > 250_000, "{claimed}");
    }

    #[test]
    fn the_range_is_libms() {
        // Just inside the range libm reduces; just outside it returns x or π/2.
        assert_eq!(IN_RANGE.start.to_bits(), 0x3e40_0000u64 << 32);
        assert_eq!(IN_RANGE.end.to_bits(), 0x4410_0000u64 << 32);
        let below = f64::from_bits(IN_RANGE.start.to_bits() - 1);
        assert_eq!(libm::atan(below), below);
    }
}
