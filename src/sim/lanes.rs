//! `V<L>`: one f64 per Monte Carlo run of a group of `L` runs (8 with
//! AVX-512F, 4 with AVX2, simd128 or portable code; 2 and 1 for the last
//! runs of a range), with element-wise arithmetic written as fixed-length
//! loops that the compiler turns into SIMD. Each element is computed with
//! exactly the scalar IEEE operation, so lanes never mix and results do
//! not depend on the lane count or the instruction set.
//!
//! ```
//! use gyrodrift::sim::lanes::V;
//! let a = V::splat(2.0) * V([1.0, 2.0, 3.0, 4.0]) + 1.0;
//! assert_eq!(a.0, [3.0, 5.0, 7.0, 9.0]);
//! let b: V<8> = V::splat(1.5).max(V([2.0; 8]));
//! assert_eq!(b.0, [2.0; 8]);
//! ```

use std::ops::{Add, Mul, Sub};

/// Lanes of the portable, AVX2 and simd128 paths.
pub const N: usize = 4;
/// Lanes of the AVX-512F path.
pub const WIDE: usize = 8;

/// One value per lane.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(64))]
pub struct V<const L: usize = N>(pub [f64; L]);

macro_rules! binop {
    ($tr:ident, $f:ident, $op:tt) => {
        impl<const L: usize> $tr for V<L> {
            type Output = V<L>;
            #[inline(always)]
            fn $f(self, o: V<L>) -> V<L> {
                let mut r = [0.0; L];
                for l in 0..L {
                    r[l] = self.0[l] $op o.0[l];
                }
                V(r)
            }
        }
        impl<const L: usize> $tr<f64> for V<L> {
            type Output = V<L>;
            #[inline(always)]
            fn $f(self, o: f64) -> V<L> {
                let mut r = [0.0; L];
                for l in 0..L {
                    r[l] = self.0[l] $op o;
                }
                V(r)
            }
        }
        impl<const L: usize> $tr<V<L>> for f64 {
            type Output = V<L>;
            #[inline(always)]
            fn $f(self, o: V<L>) -> V<L> {
                let mut r = [0.0; L];
                for l in 0..L {
                    r[l] = self $op o.0[l];
                }
                V(r)
            }
        }
    };
}
binop!(Add, add, +);
binop!(Sub, sub, -);
binop!(Mul, mul, *);

impl<const L: usize> std::ops::Div for V<L> {
    type Output = V<L>;
    #[inline(always)]
    fn div(self, o: V<L>) -> V<L> {
        let mut r = [0.0; L];
        for l in 0..L {
            r[l] = self.0[l] / o.0[l];
        }
        V(r)
    }
}

impl<const L: usize> V<L> {
    /// The same value in every lane.
    #[inline(always)]
    pub fn splat(v: f64) -> V<L> {
        V([v; L])
    }
    /// √ per lane (IEEE, correctly rounded everywhere).
    #[inline(always)]
    pub fn sqrt(self) -> V<L> {
        let mut r = [0.0; L];
        for l in 0..L {
            r[l] = self.0[l].sqrt();
        }
        V(r)
    }
    /// |x| per lane.
    #[inline(always)]
    pub fn abs(self) -> V<L> {
        let mut r = [0.0; L];
        for l in 0..L {
            r[l] = self.0[l].abs();
        }
        V(r)
    }
    /// max per lane (the larger of the two; `self` when equal).
    #[inline(always)]
    pub fn max(self, o: V<L>) -> V<L> {
        let mut r = [0.0; L];
        for l in 0..L {
            r[l] = if o.0[l] > self.0[l] {
                o.0[l]
            } else {
                self.0[l]
            };
        }
        V(r)
    }
    /// True when some lane is ≥ `t`.
    #[inline(always)]
    pub fn any_ge(self, t: f64) -> bool {
        let mut any = false;
        for l in 0..L {
            any |= self.0[l] >= t;
        }
        any
    }
    /// True when every lane is ≥ `t`.
    #[inline(always)]
    pub fn all_ge(self, t: f64) -> bool {
        let mut all = true;
        for l in 0..L {
            all &= self.0[l] >= t;
        }
        all
    }
}
