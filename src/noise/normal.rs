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

use crate::rng::{Generator, GeneratorLanes};
use rand_core::RngCore;
use std::sync::OnceLock;

/// Layers of the ziggurat.
const LAYERS: usize = 256;
/// Start of the tail, R (Marsaglia & Tsang's 256-layer value).
const R: f64 = 3.654_152_885_361_009;
/// Area of each layer, V.
const V: f64 = 0.004_928_673_233_99;

/// The ziggurat's layer tables (built once, with `libm`).
#[derive(Debug)]
pub struct Tables {
    x: [f64; LAYERS + 1],
    f: [f64; LAYERS + 1], // pdf(x_i) = exp(z_i)
    z: [f64; LAYERS + 1], // z_i = −x_i²/2, as pdf computes it
    chord: [f64; LAYERS], // (f_{i+1} − f_i) / (z_{i+1} − z_i)
}

/// What the wedge test's bounds leave to exp: more than their rounding
/// (a few ulps of numbers ≤ 1) plus libm's exp error (< 1 ulp).
const WEDGE_MARGIN: f64 = 1e-14;

#[inline(always)]
fn pdf(x: f64) -> f64 {
    libm::exp(exponent(x))
}

/// z = −x²/2, the exponent of [`pdf`].
#[inline(always)]
fn exponent(x: f64) -> f64 {
    -0.5 * x * x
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
        let z = x.map(exponent);
        let f = z.map(libm::exp);
        let chord = std::array::from_fn(|i| (f[i + 1] - f[i]) / (z[i + 1] - z[i]));
        Tables { x, f, z, chord }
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
    let bits = rng.next_u64();
    match layer_draw(t, bits) {
        (x, true) => x,
        _ => finish(t, rng, bits),
    }
}

/// As [`sample`], but only the first word comes from `rng`; the rare
/// further words (≈ 1 draw in 100: wedge, tail, new tries) come from `aux`.
/// So every normal takes exactly one word of `rng`, and the words of many
/// draws can be made ahead, together ([`sample_lanes`]).
#[inline(always)]
pub fn sample_split<G: RngCore, A: RngCore>(t: &Tables, rng: &mut G, aux: &mut A) -> f64 {
    let bits = rng.next_u64();
    match layer_draw(t, bits) {
        (x, true) => x,
        _ => finish(t, aux, bits),
    }
}

/// The fast path from one 64-bit draw: x = u·x_i with layer i from the low
/// 8 bits and u uniform in [−1, 1) from the high 52; `true` when x lies
/// inside the layer's rectangle and is the draw (≈ 99 % of draws).
#[inline(always)]
fn layer_draw(t: &Tables, bits: u64) -> (f64, bool) {
    let i = (bits & 0xff) as usize;
    // 52 high bits → u uniform in [−1, 1).
    let u = f64::from_bits((bits >> 12) | 0x4000_0000_0000_0000) - 3.0;
    let x = u * t.x[i];
    (x, x.abs() < t.x[i + 1])
}

/// The rest of a draw whose first word `bits` missed the rectangle: the
/// tail or wedge test, drawing further from `rng`, and new tries.
#[cold]
#[inline(never)]
fn finish<G: RngCore>(t: &Tables, rng: &mut G, mut bits: u64) -> f64 {
    loop {
        let i = (bits & 0xff) as usize;
        let u = f64::from_bits((bits >> 12) | 0x4000_0000_0000_0000) - 3.0;
        let (x, inside) = layer_draw(t, bits);
        if inside {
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
        if wedge_accepts(t, i, x, open01(rng)) {
            return x;
        }
        bits = rng.next_u64();
    }
}

/// The wedge test of layer i ≥ 1 (between x_{i+1} ≤ |x| ≤ x_i): whether
/// y = f_{i+1} + (f_i − f_{i+1})·v lies under pdf(x) = exp(z), z = −x²/2.
/// exp is convex, so on the layer's span z_i ≤ z ≤ z_{i+1} it lies above
/// its tangents at both ends and below their chord; a y farther than
/// [`WEDGE_MARGIN`] from both bounds is decided without exp (nearly every
/// y: the layers are thin), the rest by exp. The answer is exp's always.
#[inline(always)]
fn wedge_accepts(t: &Tables, i: usize, x: f64, v: f64) -> bool {
    let y = t.f[i + 1] + (t.f[i] - t.f[i + 1]) * v;
    let z = exponent(x);
    let (below, above) = wedge_bounds(t, i, z);
    if y < below - WEDGE_MARGIN {
        return true;
    }
    if y > above + WEDGE_MARGIN {
        return false;
    }
    y < libm::exp(z)
}

/// exp(z) on layer i's span lies between these: the larger of its
/// tangents at the layer's ends, and their chord.
#[inline(always)]
fn wedge_bounds(t: &Tables, i: usize, z: f64) -> (f64, f64) {
    let (za, zb) = (t.z[i], t.z[i + 1]);
    let below = (t.f[i] * (1.0 + (z - za))).max(t.f[i + 1] * (1.0 + (z - zb)));
    (below, t.f[i] + t.chord[i] * (z - za))
}

/// Most draws [`sample_lanes`] makes in one call.
pub const LANE_DRAWS: usize = 96;

/// `out.len()` (≤ [`LANE_DRAWS`]) N(0, 1) draws per lane of `g`: lane l's
/// j-th value is exactly the j-th [`sample_split`] draw from lane l's
/// generator with `aux[l]`. The generators first make all the words
/// together (SIMD over lanes, kept in `out` as bit patterns), then the
/// rectangle test runs over all of them; the draws that missed it keep
/// their word and are finished one by one, in order.
#[inline(always)]
pub fn sample_lanes<const L: usize>(
    t: &Tables,
    g: &mut GeneratorLanes<L>,
    aux: &mut [Generator; L],
    out: &mut [[f64; L]],
) {
    assert!(out.len() <= LANE_DRAWS && L <= 8);
    // Bit l of missed[j]: draw j of lane l missed the rectangle.
    let mut missed = [0u8; LANE_DRAWS];
    #[cfg(target_arch = "x86_64")]
    let any = {
        use std::any::Any;
        let words = g.words_mut() as &mut dyn Any;
        if let (Some(s), true) = (
            words.downcast_mut::<[[u64; 8]; 4]>(),
            std::arch::is_x86_feature_detected!("avx512f"),
        ) {
            // SAFETY: the CPU supports AVX-512F, checked just above.
            unsafe { words_and_rectangles_avx512(t, s, out.as_flattened_mut(), &mut missed) }
        } else if let (Some(s), true) = (
            (g.words_mut() as &mut dyn Any).downcast_mut::<[[u64; 4]; 4]>(),
            std::arch::is_x86_feature_detected!("avx2"),
        ) {
            // SAFETY: the CPU supports AVX2, checked just above.
            unsafe { words_and_rectangles_avx2(t, s, out.as_flattened_mut(), &mut missed) }
        } else {
            words_and_rectangles(t, g, out, &mut missed)
        }
    };
    #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
    let any = {
        use std::any::Any;
        match (g.words_mut() as &mut dyn Any).downcast_mut::<[[u64; 4]; 4]>() {
            Some(s) => words_and_rectangles_simd128(t, s, out.as_flattened_mut(), &mut missed),
            None => words_and_rectangles(t, g, out, &mut missed),
        }
    };
    #[cfg(not(any(
        target_arch = "x86_64",
        all(target_arch = "wasm32", target_feature = "simd128")
    )))]
    let any = words_and_rectangles(t, g, out, &mut missed);
    if any != 0 {
        finish_lanes(t, aux, out, &missed);
    }
}

/// The first part of [`sample_lanes`]: one word per lane and draw, and the
/// rectangle test of each; a draw that passes holds its value, one that
/// misses holds its word (as f64 bits) and is marked in `missed`. Returns
/// the OR of all marks.
#[inline(always)]
fn words_and_rectangles<const L: usize>(
    t: &Tables,
    g: &mut GeneratorLanes<L>,
    out: &mut [[f64; L]],
    missed: &mut [u8; LANE_DRAWS],
) -> u8 {
    for o in out.iter_mut() {
        *o = g.next_u64s().map(f64::from_bits);
    }
    let mut any = 0u8;
    for (o, m) in out.iter_mut().zip(missed.iter_mut()) {
        // layer_draw on every lane, written lane-parallel (no branches) so
        // it becomes SIMD: the same IEEE operations on each lane.
        let bits = o.map(f64::to_bits);
        let xi: [f64; L] = std::array::from_fn(|l| t.x[(bits[l] & 0xff) as usize]);
        let xo: [f64; L] = std::array::from_fn(|l| t.x[(bits[l] & 0xff) as usize + 1]);
        for l in 0..L {
            let u = f64::from_bits((bits[l] >> 12) | 0x4000_0000_0000_0000) - 3.0;
            let x = u * xi[l];
            let inside = x.abs() < xo[l];
            o[l] = if inside { x } else { o[l] };
            *m |= (!inside as u8) << l;
        }
        any |= *m;
    }
    any
}

/// x_i and x_{i+1} of each lane's layer `i` (≤ 255), by scalar loads: on
/// the AVX-512 CPUs measured, the loads of 8 lanes cost less than half of
/// an 8-wide gather; with 4 lanes (AVX2) they cost what a gather does.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn edges<const L: usize>(t: &Tables, i: &[u64; L]) -> ([f64; L], [f64; L]) {
    debug_assert!(i.iter().all(|&i| i < LAYERS as u64));
    // SAFETY: every i ≤ 255 (masked by the callers) and `t.x` has
    // LAYERS + 1 = 257 entries, so both x_i and x_{i+1} are in bounds.
    unsafe {
        (
            std::array::from_fn(|l| *t.x.get_unchecked(i[l] as usize)),
            std::array::from_fn(|l| *t.x.get_unchecked(i[l] as usize + 1)),
        )
    }
}

/// [`words_and_rectangles`] for 4 lanes in AVX2 registers: the same
/// Xoshiro256++ step and the same IEEE operations per lane (two table
/// lookups, u·x_i, |x| < x_{i+1}), so the same bits. `out` holds 4 values
/// per draw; `s` is the lanes' state (word j of lane l at `s[j][l]`).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn words_and_rectangles_avx2(
    t: &Tables,
    s: &mut [[u64; 4]; 4],
    out: &mut [f64],
    missed: &mut [u8; LANE_DRAWS],
) -> u8 {
    use std::arch::x86_64::*;
    // SAFETY: each `[u64; 4]` is 32 readable bytes; the load is unaligned.
    let load = |w: &[u64; 4]| unsafe { _mm256_loadu_si256(w.as_ptr() as *const __m256i) };
    let (mut s0, mut s1, mut s2, mut s3) = (load(&s[0]), load(&s[1]), load(&s[2]), load(&s[3]));
    let exponent = _mm256_set1_epi64x(0x4000_0000_0000_0000);
    let layer = _mm256_set1_epi64x(0xff);
    let three = _mm256_set1_pd(3.0);
    let sign = _mm256_set1_pd(-0.0);
    let mut any = 0u8;
    for (o, m) in out.chunks_exact_mut(4).zip(missed.iter_mut()) {
        // Xoshiro256++: out = rotl(s0 + s3, 23) + s0, then the state update.
        let a = _mm256_add_epi64(s0, s3);
        let bits = _mm256_add_epi64(
            _mm256_or_si256(_mm256_slli_epi64::<23>(a), _mm256_srli_epi64::<41>(a)),
            s0,
        );
        let t17 = _mm256_slli_epi64::<17>(s1);
        s2 = _mm256_xor_si256(s2, s0);
        s3 = _mm256_xor_si256(s3, s1);
        s1 = _mm256_xor_si256(s1, s2);
        s0 = _mm256_xor_si256(s0, s3);
        s2 = _mm256_xor_si256(s2, t17);
        s3 = _mm256_or_si256(_mm256_slli_epi64::<45>(s3), _mm256_srli_epi64::<19>(s3));
        // The rectangle test, x_i and x_{i+1} by scalar loads (see `edges`).
        let mut i = [0u64; 4];
        // SAFETY: `i` is 32 writable bytes; the store is unaligned.
        unsafe {
            _mm256_storeu_si256(
                i.as_mut_ptr() as *mut __m256i,
                _mm256_and_si256(bits, layer),
            )
        };
        let (xi, xo) = edges(t, &i);
        // SAFETY: each array is 32 readable bytes; the loads are unaligned.
        let (xi, xo) = unsafe { (_mm256_loadu_pd(xi.as_ptr()), _mm256_loadu_pd(xo.as_ptr())) };
        let u = _mm256_sub_pd(
            _mm256_castsi256_pd(_mm256_or_si256(_mm256_srli_epi64::<12>(bits), exponent)),
            three,
        );
        let x = _mm256_mul_pd(u, xi);
        let inside = _mm256_cmp_pd::<_CMP_LT_OQ>(_mm256_andnot_pd(sign, x), xo);
        let draws = _mm256_blendv_pd(_mm256_castsi256_pd(bits), x, inside);
        // SAFETY: `o` is a chunk of exactly 4 f64 (chunks_exact_mut(4)).
        unsafe { _mm256_storeu_pd(o.as_mut_ptr(), draws) };
        *m = (!_mm256_movemask_pd(inside) & 0xf) as u8;
        any |= *m;
    }
    // SAFETY: each `[u64; 4]` is 32 writable bytes; the store is unaligned.
    let store = |w: &mut [u64; 4], v: __m256i| unsafe {
        _mm256_storeu_si256(w.as_mut_ptr() as *mut __m256i, v)
    };
    store(&mut s[0], s0);
    store(&mut s[1], s1);
    store(&mut s[2], s2);
    store(&mut s[3], s3);
    any
}

/// [`words_and_rectangles`] for 8 lanes in AVX-512F registers: the same
/// Xoshiro256++ step and the same IEEE operations per lane as the portable
/// code (two table lookups, u·x_i, |x| < x_{i+1}), so the same bits. `out`
/// holds 8 values per draw; `s` is the lanes' state (word j of lane l at `s[j][l]`).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn words_and_rectangles_avx512(
    t: &Tables,
    s: &mut [[u64; 8]; 4],
    out: &mut [f64],
    missed: &mut [u8; LANE_DRAWS],
) -> u8 {
    use std::arch::x86_64::*;
    // SAFETY: each `[u64; 8]` is 64 readable bytes; the load is unaligned.
    let load = |w: &[u64; 8]| unsafe { _mm512_loadu_si512(w.as_ptr() as *const _) };
    let (mut s0, mut s1, mut s2, mut s3) = (load(&s[0]), load(&s[1]), load(&s[2]), load(&s[3]));
    let exponent = _mm512_set1_epi64(0x4000_0000_0000_0000);
    let layer = _mm512_set1_epi64(0xff);
    let three = _mm512_set1_pd(3.0);
    let mut any = 0u8;
    for (o, m) in out.chunks_exact_mut(8).zip(missed.iter_mut()) {
        // Xoshiro256++: out = rotl(s0 + s3, 23) + s0, then the state update.
        let bits = _mm512_add_epi64(_mm512_rol_epi64::<23>(_mm512_add_epi64(s0, s3)), s0);
        let t17 = _mm512_slli_epi64::<17>(s1);
        s2 = _mm512_xor_si512(s2, s0);
        s3 = _mm512_xor_si512(s3, s1);
        s1 = _mm512_xor_si512(s1, s2);
        s0 = _mm512_xor_si512(s0, s3);
        s2 = _mm512_xor_si512(s2, t17);
        s3 = _mm512_rol_epi64::<45>(s3);
        // The rectangle test, x_i and x_{i+1} by scalar loads (see `edges`).
        let mut i = [0u64; 8];
        // SAFETY: `i` is 64 writable bytes; the store is unaligned.
        unsafe { _mm512_storeu_si512(i.as_mut_ptr() as *mut _, _mm512_and_si512(bits, layer)) };
        let (xi, xo) = edges(t, &i);
        // SAFETY: each array is 64 readable bytes; the loads are unaligned.
        let (xi, xo) = unsafe { (_mm512_loadu_pd(xi.as_ptr()), _mm512_loadu_pd(xo.as_ptr())) };
        let u = _mm512_sub_pd(
            _mm512_castsi512_pd(_mm512_or_si512(_mm512_srli_epi64::<12>(bits), exponent)),
            three,
        );
        let x = _mm512_mul_pd(u, xi);
        let inside = _mm512_cmp_pd_mask::<_CMP_LT_OQ>(_mm512_abs_pd(x), xo);
        let draws = _mm512_mask_blend_pd(inside, _mm512_castsi512_pd(bits), x);
        // SAFETY: `o` is a chunk of exactly 8 f64 (chunks_exact_mut(8)).
        unsafe { _mm512_storeu_pd(o.as_mut_ptr(), draws) };
        *m = !inside;
        any |= *m;
    }
    // SAFETY: each `[u64; 8]` is 64 writable bytes; the store is unaligned.
    let store =
        |w: &mut [u64; 8], v: __m512i| unsafe { _mm512_storeu_si512(w.as_mut_ptr() as *mut _, v) };
    store(&mut s[0], s0);
    store(&mut s[1], s1);
    store(&mut s[2], s2);
    store(&mut s[3], s3);
    any
}

/// [`words_and_rectangles`] for 4 lanes in wasm32 simd128 registers (two
/// lanes per register): the same Xoshiro256++ step and IEEE operations per
/// lane as the portable code, so the same bits (the browser e2e tests
/// compare with the CLI).
#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
#[inline(always)]
fn words_and_rectangles_simd128(
    t: &Tables,
    s: &mut [[u64; 4]; 4],
    out: &mut [f64],
    missed: &mut [u8; LANE_DRAWS],
) -> u8 {
    use std::arch::wasm32::*;
    // Lanes 0–1 in h = 0, lanes 2–3 in h = 1.
    let mut w: [[v128; 2]; 4] =
        std::array::from_fn(|j| std::array::from_fn(|h| u64x2(s[j][2 * h], s[j][2 * h + 1])));
    let exponent = u64x2_splat(0x4000_0000_0000_0000);
    let three = f64x2_splat(3.0);
    let mut any = 0u8;
    for (o, m) in out.chunks_exact_mut(4).zip(missed.iter_mut()) {
        *m = 0;
        for h in 0..2 {
            let [s0, s1, s2, s3] = [w[0][h], w[1][h], w[2][h], w[3][h]];
            // Xoshiro256++: out = rotl(s0 + s3, 23) + s0, then the state update.
            let a = i64x2_add(s0, s3);
            let bits = i64x2_add(v128_or(i64x2_shl(a, 23), u64x2_shr(a, 41)), s0);
            let t17 = i64x2_shl(s1, 17);
            let s2 = v128_xor(s2, s0);
            let s3 = v128_xor(s3, s1);
            let s1 = v128_xor(s1, s2);
            let s0 = v128_xor(s0, s3);
            let s2 = v128_xor(s2, t17);
            let s3 = v128_or(i64x2_shl(s3, 45), u64x2_shr(s3, 19));
            [w[0][h], w[1][h], w[2][h], w[3][h]] = [s0, s1, s2, s3];
            // The rectangle test.
            let (i0, i1) = (
                (u64x2_extract_lane::<0>(bits) & 0xff) as usize,
                (u64x2_extract_lane::<1>(bits) & 0xff) as usize,
            );
            let xi = f64x2(t.x[i0], t.x[i1]);
            let xo = f64x2(t.x[i0 + 1], t.x[i1 + 1]);
            let u = f64x2_sub(v128_or(u64x2_shr(bits, 12), exponent), three);
            let x = f64x2_mul(u, xi);
            let inside = f64x2_lt(f64x2_abs(x), xo);
            let r = v128_bitselect(x, bits, inside);
            o[2 * h] = f64x2_extract_lane::<0>(r);
            o[2 * h + 1] = f64x2_extract_lane::<1>(r);
            *m |= ((!i64x2_bitmask(inside)) as u8 & 0x3) << (2 * h);
        }
        any |= *m;
    }
    for j in 0..4 {
        for h in 0..2 {
            s[j][2 * h] = u64x2_extract_lane::<0>(w[j][h]);
            s[j][2 * h + 1] = u64x2_extract_lane::<1>(w[j][h]);
        }
    }
    any
}

/// The draws that missed the rectangle (`missed`, see [`sample_lanes`]),
/// finished from their words with each lane's auxiliary generator.
#[cold]
#[inline(never)]
fn finish_lanes<const L: usize>(
    t: &Tables,
    aux: &mut [Generator; L],
    out: &mut [[f64; L]],
    missed: &[u8; LANE_DRAWS],
) {
    // The marks 8 rows at a time (most rows have none); the rows in order,
    // so each lane draws from its aux stream in its own order.
    for (rows, marks) in out.chunks_mut(8).zip(missed.chunks_exact(8)) {
        if u64::from_ne_bytes(marks.try_into().expect("8 marks")) == 0 {
            continue;
        }
        for (o, &m) in rows.iter_mut().zip(marks).filter(|(_, &m)| m != 0) {
            for (l, x) in o.iter_mut().enumerate() {
                if m & (1 << l) != 0 {
                    *x = finish(t, &mut aux[l], x.to_bits());
                }
            }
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
        assert!(
            t.x[LAYERS - 1] > 0.0 && t.x[LAYERS - 1] < 0.3,
            "{}",
            t.x[LAYERS - 1]
        );
        assert!(t.x.windows(2).all(|w| w[0] > w[1]));
        // Layer 255's area matches V (the recursion closes).
        let top = t.x[LAYERS - 1] * (1.0 - t.f[LAYERS - 1]);
        assert!((top / V - 1.0).abs() < 1e-6, "{top} vs {V}");
    }

    #[test]
    fn the_wedge_bounds_decide_as_exp_does() {
        // Every layer 1..=255, x uniform over its span (both signs) and v
        // uniform, then y placed on pdf(x) itself and a few ulps either side
        // (the draws the bounds must leave to exp): the bounded test agrees
        // with y < pdf(x) on every one, and settles most uniform draws.
        use crate::rng::{stream, Source};
        let t = tables();
        let mut rng = stream(11, 0, Source::WhiteNoise);
        let mut u01 = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        let (mut settled, mut draws) = (0usize, 0usize);
        for i in 1..LAYERS {
            let (lo, hi) = (t.x[i + 1], t.x[i]);
            for k in 0..4_000 {
                let x = (lo + (hi - lo) * u01()) * if k % 2 == 0 { 1.0 } else { -1.0 };
                let v = u01();
                let y = t.f[i + 1] + (t.f[i] - t.f[i + 1]) * v;
                assert_eq!(
                    wedge_accepts(t, i, x, v),
                    y < pdf(x),
                    "layer {i}, x {x:e}, v {v}"
                );
                draws += 1;
                let (below, above) = wedge_bounds(t, i, exponent(x));
                settled += (y < below - WEDGE_MARGIN || y > above + WEDGE_MARGIN) as usize;
                // v putting y on pdf(x), then neighbours of that v.
                let on = (pdf(x) - t.f[i + 1]) / (t.f[i] - t.f[i + 1]);
                for d in [-64i64, -3, -1, 0, 1, 3, 64] {
                    let v = f64::from_bits((on.to_bits() as i64 + d) as u64).clamp(0.0, 1.0);
                    let y = t.f[i + 1] + (t.f[i] - t.f[i + 1]) * v;
                    assert_eq!(
                        wedge_accepts(t, i, x, v),
                        y < pdf(x),
                        "layer {i}, x {x:e}, v {v}"
                    );
                }
            }
            for x in [lo, hi] {
                for v in [0.0, 0.5, 1.0 - f64::EPSILON] {
                    let y = t.f[i + 1] + (t.f[i] - t.f[i + 1]) * v;
                    assert_eq!(wedge_accepts(t, i, x, v), y < pdf(x), "layer {i} edge");
                }
            }
        }
        let share = settled as f64 / draws as f64;
        assert!(
            share > 0.99,
            "the bounds settle {share} of uniform wedge draws"
        );
        println!("wedge bounds settle {share} of uniform wedge draws");
    }

    #[test]
    fn lanes_draw_what_each_lane_would_draw_alone() {
        use crate::rng::{streams, Source};
        let t = tables();
        let g: [(Generator, Generator); 4] =
            std::array::from_fn(|r| streams(9, r as u64, Source::WhiteNoise));
        let mut lanes = GeneratorLanes::gather([&g[0].0, &g[1].0, &g[2].0, &g[3].0]);
        let mut aux = g.clone().map(|g| g.1);
        let mut alone = g.clone();
        let mut slow = 0usize;
        let mut out = [[0.0; 4]; LANE_DRAWS];
        for n in (0..6_000).map(|k| k % LANE_DRAWS + 1) {
            sample_lanes(t, &mut lanes, &mut aux, &mut out[..n]);
            for x in &out[..n] {
                for l in 0..4 {
                    let (rng, aux) = &mut alone[l];
                    let y = sample_split(t, rng, aux);
                    assert_eq!(x[l].to_bits(), y.to_bits());
                    slow += (y.abs() > R) as usize;
                }
            }
        }
        // The draws went through the tail path (≈ 300 expected) too.
        assert!(slow > 150, "{slow}");
    }

    #[test]
    fn draws_have_the_moments_and_tails_of_a_standard_normal() {
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(12);
        moments_and_tails(|| standard_normal(&mut rng));
        // The split sampler the simulation uses (extra words from a second stream).
        let (mut rng, mut aux) = crate::rng::streams(12, 0, crate::rng::Source::WhiteNoise);
        moments_and_tails(|| sample_split(tables(), &mut rng, &mut aux));
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_avx2_words_and_rectangles_are_the_portable_ones() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            println!("SKIP: this CPU has no AVX2");
            return;
        }
        use crate::rng::{stream, Source};
        let t = tables();
        let g: [Generator; 4] = std::array::from_fn(|r| stream(2, r as u64, Source::WhiteNoise));
        let mut a = GeneratorLanes::gather([&g[0], &g[1], &g[2], &g[3]]);
        let mut b = a.clone();
        let (mut oa, mut ob) = ([[0.0; 4]; LANE_DRAWS], [[0.0; 4]; LANE_DRAWS]);
        let (mut ma, mut mb) = ([0u8; LANE_DRAWS], [0u8; LANE_DRAWS]);
        let mut marks = 0usize;
        for n in (0..3_000).map(|k| k % LANE_DRAWS + 1) {
            let any_a = words_and_rectangles(t, &mut a, &mut oa[..n], &mut ma);
            // SAFETY: AVX2 checked above.
            let any_b = unsafe {
                words_and_rectangles_avx2(t, b.words_mut(), ob[..n].as_flattened_mut(), &mut mb)
            };
            assert_eq!(any_a, any_b);
            assert_eq!(ma[..n], mb[..n]);
            assert_eq!(
                oa[..n]
                    .as_flattened()
                    .iter()
                    .map(|x| x.to_bits())
                    .collect::<Vec<_>>(),
                ob[..n]
                    .as_flattened()
                    .iter()
                    .map(|x| x.to_bits())
                    .collect::<Vec<_>>()
            );
            marks += ma[..n]
                .iter()
                .map(|m| m.count_ones() as usize)
                .sum::<usize>();
            (ma, mb) = ([0; LANE_DRAWS], [0; LANE_DRAWS]);
        }
        assert_eq!(a.words_mut(), b.words_mut());
        assert!(marks > 1000, "{marks}");
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_avx512_words_and_rectangles_are_the_portable_ones() {
        if !std::arch::is_x86_feature_detected!("avx512f") {
            println!("SKIP: this CPU has no AVX-512F");
            return;
        }
        use crate::rng::{stream, Source};
        let t = tables();
        let g: [Generator; 8] = std::array::from_fn(|r| stream(2, r as u64, Source::WhiteNoise));
        let mut a = GeneratorLanes::gather(g.each_ref());
        let mut b = a.clone();
        let (mut oa, mut ob) = ([[0.0; 8]; LANE_DRAWS], [[0.0; 8]; LANE_DRAWS]);
        let (mut ma, mut mb) = ([0u8; LANE_DRAWS], [0u8; LANE_DRAWS]);
        let mut marks = 0usize;
        for n in (0..3_000).map(|k| k % LANE_DRAWS + 1) {
            let any_a = words_and_rectangles(t, &mut a, &mut oa[..n], &mut ma);
            // SAFETY: AVX-512F checked above.
            let any_b = unsafe {
                words_and_rectangles_avx512(t, b.words_mut(), ob[..n].as_flattened_mut(), &mut mb)
            };
            assert_eq!(any_a, any_b);
            assert_eq!(ma[..n], mb[..n]);
            let bits = |o: &[[f64; 8]]| {
                o.as_flattened()
                    .iter()
                    .map(|x| x.to_bits())
                    .collect::<Vec<_>>()
            };
            assert_eq!(bits(&oa[..n]), bits(&ob[..n]));
            marks += ma[..n]
                .iter()
                .map(|m| m.count_ones() as usize)
                .sum::<usize>();
            (ma, mb) = ([0; LANE_DRAWS], [0; LANE_DRAWS]);
        }
        assert_eq!(a.words_mut(), b.words_mut());
        assert!(marks > 2000, "{marks}");
    }

    #[test]
    fn split_draws_pass_a_chi_square_test() {
        // 10^6 draws of the split sampler in 50 bins equiprobable under N(0, 1)
        // (edges from statrs' inverse normal cdf); X² has 49 degrees of
        // freedom; reject at p = 1e-4 (statrs' chi-square quantile), seed 4.
        use statrs::distribution::{ChiSquared, ContinuousCDF, Normal};
        let (bins, n) = (50usize, 1_000_000usize);
        let normal = Normal::new(0.0, 1.0).unwrap();
        let edges: Vec<f64> = (1..bins)
            .map(|b| normal.inverse_cdf(b as f64 / bins as f64))
            .collect();
        let (mut rng, mut aux) = crate::rng::streams(4, 0, crate::rng::Source::WhiteNoise);
        let mut count = vec![0usize; bins];
        for _ in 0..n {
            let x = sample_split(tables(), &mut rng, &mut aux);
            count[edges.partition_point(|&e| e < x)] += 1;
        }
        let e = n as f64 / bins as f64;
        let x2: f64 = count.iter().map(|&c| (c as f64 - e).powi(2) / e).sum();
        let critical = ChiSquared::new((bins - 1) as f64)
            .unwrap()
            .inverse_cdf(1.0 - 1e-4);
        assert!(x2 < critical, "X² = {x2} ≥ {critical}");
    }

    fn moments_and_tails(mut draw: impl FnMut() -> f64) {
        let n = 2_000_000usize;
        let (mut m1, mut m2, mut m4, mut tail3, mut tail4) = (0.0, 0.0, 0.0, 0usize, 0usize);
        for _ in 0..n {
            let x = draw();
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
            assert!(
                (count as f64 / nf - p).abs() < 5.0 * se,
                "{count} vs {}",
                p * nf
            );
        }
    }
}
