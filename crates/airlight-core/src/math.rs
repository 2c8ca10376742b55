//! The one std/libm switch: every transcendental function the crate uses goes
//! through here, so that `#![no_std]` builds (feature `libm`) and `std` builds
//! compute with the same names. With both features on, `std` wins.

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!("airlight-core needs either the `std` or the `libm` feature for its math functions");

macro_rules! unary {
    ($($name:ident => $libm:ident),* $(,)?) => {$(
        #[inline(always)]
        /// The `f64` function of the same name (`std`, or its `libm` namesake).
        pub fn $name(x: f64) -> f64 {
            #[cfg(feature = "std")]
            { x.$name() }
            #[cfg(all(not(feature = "std"), feature = "libm"))]
            { libm::$libm(x) }
        }
    )*};
}

unary!(
    sqrt => sqrt, exp => exp, ln => log, sin => sin, cos => cos, exp_m1 => expm1,
    ln_1p => log1p, abs => fabs, floor => floor, ceil => ceil, log2 => log2, log10 => log10,
    acos => acos, tan => tan, cbrt => cbrt,
);

/// Below this `e^x` rounds to 0 in f64 (`e^x < 2^-1075` for `x < ln 2^-1075 =
/// -745.1332...`); a little below it, with margin for the argument's own rounding.
const EXP_ZERO_BELOW: f64 = -745.2;

#[inline(always)]
/// [`exp`] with arguments below `-745.2` answered 0 without the call: the
/// correctly rounded value there is 0 either way, and glibc's `exp` takes its
/// errno-setting slow path for them (24 ns against 6 ns on the bench
/// machine). For the call sites that underflow often (the closed forms'
/// damping of the far end, `e^{-H (v_b - v_a)}`, in a thick medium; not their
/// prefactor, which underflows only where the value does); not for [`exp`] itself, whose
/// extra branch cost the stage's Gauss nodes loop 3% more instructions
/// (callgrind, 160x90, auto 1e-2: 850.5M to 876.2M).
pub fn exp_flush(x: f64) -> f64 {
    if x < EXP_ZERO_BELOW {
        return 0.0;
    }
    exp(x)
}

#[inline(always)]
/// `x^y` (`std` or `libm::pow`).
pub fn powf(x: f64, y: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.powf(y)
    }
    #[cfg(all(not(feature = "std"), feature = "libm"))]
    {
        libm::pow(x, y)
    }
}

#[inline(always)]
/// `x^n` for an integer `n`.
pub fn powi(x: f64, n: i32) -> f64 {
    #[cfg(feature = "std")]
    {
        x.powi(n)
    }
    #[cfg(all(not(feature = "std"), feature = "libm"))]
    {
        libm::pow(x, n as f64)
    }
}

/// Whether `x` is an integer: `floor(x) == x` (infinities count, NaN does
/// not) without the `floor` call (a libm call on the baseline x86-64
/// target: it was 2% of `auto`'s instructions on the stage, in `cos^e`'s
/// test for an integer exponent at every node).
#[inline(always)]
pub fn is_integer(x: f64) -> bool {
    if abs(x) < 4_503_599_627_370_496.0 {
        // below 2^52 the truncating conversion is exact on integers
        (x as i64) as f64 == x
    } else {
        // from 2^52 on every finite double is an integer
        !x.is_nan()
    }
}

/// `x * y + z` with one rounding.
#[inline(always)]
pub fn fma(x: f64, y: f64, z: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.mul_add(y, z)
    }
    #[cfg(all(not(feature = "std"), feature = "libm"))]
    {
        libm::fma(x, y, z)
    }
}

/// `a - b` as an unevaluated sum `hi + lo` (Knuth's TwoSum): exact.
#[inline(always)]
pub fn two_diff(a: f64, b: f64) -> (f64, f64) {
    let s = a - b;
    let bb = s - a;
    let err = (a - (s - bb)) - (b + bb);
    (s, err)
}

/// `a b - c d` to nearly full relative accuracy (Kahan's algorithm with FMA).
#[inline(always)]
pub fn diff_of_products(a: f64, b: f64, c: f64, d: f64) -> f64 {
    let w = c * d;
    let e = fma(-c, d, w);
    let f = fma(a, b, -w);
    f + e
}

/// `(l - o) x d` accurate to a few ulps of its own length, even when `l`
/// lies within rounding distance of the line `o + t d` (where the plain
/// formula loses `|l - o| / |(l - o) x d|` in relative accuracy).
///
/// Error, per component (to first order in `u = 2^-53`): `l - o` is exact as
/// `x + ex` (TwoDiff, `|ex| <= u |x|`); Kahan's `diff_of_products` is within
/// `2 u` of `y d_z - z d_y` (Jeannerod, Louvet and Muller 2013); the
/// correction `ey d_z - ez d_y` is within `2 u^2 (|y d_z| + |z d_y|)` of its
/// exact value; the last sum rounds once more: within
/// `3 u |c_k| + 4 u^2 (|y d_z| + |z d_y|)` of the exact component `c_k` of
/// `(l - o) x d`, whatever the cancellation.
///
/// (`fma` is the runtime's call without `target-cpu`; a copy of this body
/// compiled for the FMA instruction behind a run-time check, the same
/// numbers, measured no faster on the closed form's path: `iso_cost`, 2026-12-16.)
#[inline]
pub fn accurate_offset_cross(l: Vec3, o: Vec3, d: Vec3) -> Vec3 {
    let (x, ex) = two_diff(l[0], o[0]);
    let (y, ey) = two_diff(l[1], o[1]);
    let (z, ez) = two_diff(l[2], o[2]);
    [
        diff_of_products(y, d[2], z, d[1]) + (ey * d[2] - ez * d[1]),
        diff_of_products(z, d[0], x, d[2]) + (ez * d[0] - ex * d[2]),
        diff_of_products(x, d[1], y, d[0]) + (ex * d[1] - ey * d[0]),
    ]
}

#[inline(always)]
/// `sqrt(x^2 + y^2)` without overflow or underflow.
pub fn hypot(x: f64, y: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.hypot(y)
    }
    #[cfg(all(not(feature = "std"), feature = "libm"))]
    {
        libm::hypot(x, y)
    }
}

#[inline(always)]
/// The angle of `(x, y)` in `(-pi, pi]`.
pub fn atan2(y: f64, x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        y.atan2(x)
    }
    #[cfg(all(not(feature = "std"), feature = "libm"))]
    {
        libm::atan2(y, x)
    }
}

/// `(sin x, cos x)`.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    (sin(x), cos(x))
}

/// `pi`.
pub const PI: f64 = core::f64::consts::PI;
/// `1 / (4 pi)`: the isotropic phase function.
pub const FRAC_1_4PI: f64 = 1.0 / (4.0 * core::f64::consts::PI);
/// Euler-Mascheroni constant.
#[allow(clippy::excessive_precision)] // the digits as published (rounded to f64 by the compiler)
pub const EULER_GAMMA: f64 = 0.577_215_664_901_532_860_6;

/// 3-vector helpers on plain arrays (the core has no vector dependency).
pub type Vec3 = [f64; 3];

#[inline]
/// `a . b`.
pub fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
#[inline]
/// `a - b`.
pub fn sub(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
#[inline]
/// `a + b`.
pub fn add(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
#[inline]
/// `s a`.
pub fn scale(a: Vec3, s: f64) -> Vec3 {
    [a[0] * s, a[1] * s, a[2] * s]
}
#[inline]
/// `a x b`.
pub fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
#[inline]
/// `|a|`: `sqrt(a.a)` where the sum of squares cannot have under- or
/// overflowed (finite and `>= 1e-289`, as [`hypot_plain`]), else two
/// [`hypot`] calls. Relative error at most `5/2 u` (`u = 2^-53`: three squares and two
/// sums `<= 2 u`, halved by the root, and its own rounding) where the
/// nested `hypot` is within `2 u`; a square root where glibc's two `hypot`
/// calls measured about 30 ns (perf, the stage at 240x135: `norm` in the cone
/// cull, the surface shading and the frame were a tenth of the frame time).
pub fn norm(a: Vec3) -> f64 {
    let s = a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
    if (PLAIN_MIN..=f64::MAX).contains(&s) {
        sqrt(s)
    } else {
        hypot(hypot(a[0], a[1]), a[2])
    }
}

/// Below this a sum of squares may have lost digits to underflow (`2^-960`
/// rounded down: the largest square is then `>= 2^-962`, a normal number, and
/// a subnormal one is off by at most `2^-1075`, `2^-113` of the sum).
pub(crate) const PLAIN_MIN: f64 = 1e-289;

/// `sqrt(x^2 + y^2)` by the plain formula where that cannot under- or
/// overflow (the sum of squares finite and `>= 1e-289`), else [`hypot`]:
/// relative error at most `2 u` (`u = 2^-53`; the two squares and their sum
/// `<= 2 u`, halved by the root, and its own rounding), where [`hypot`] is
/// within `1 u`; a square root (a few ns) where glibc's correctly rounded
/// `hypot` measured about 15 ns a call (perf, on the closed form's path).
#[inline]
pub fn hypot_plain(x: f64, y: f64) -> f64 {
    let s = x * x + y * y;
    if (PLAIN_MIN..=f64::MAX).contains(&s) {
        sqrt(s)
    } else {
        hypot(x, y)
    }
}

/// Normalised copy, or `None` for a zero or non-finite vector.
#[inline]
pub fn normalize(a: Vec3) -> Option<Vec3> {
    let n = norm(a);
    if n > 0.0 && n.is_finite() {
        Some(scale(a, 1.0 / n))
    } else {
        None
    }
}

#[cfg(test)]
#[allow(clippy::excessive_precision)] // reference values as printed
mod tests {
    #[test]
    fn is_integer_is_floor_equal() {
        let mut xs = vec![
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.5,
            64.0,
            64.000000000000014,
            63.99999999999999,
            1e-300,
            2.5e15,
            4503599627370495.5,
            4503599627370496.0,
            4503599627370497.0,
            9007199254740993.0,
            1e300,
            f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            9.3e18,
            9.3e18 + 2048.0,
            -9.3e18,
        ];
        let mut r = 0x2545_f491_4f6c_dd1du64;
        for _ in 0..100_000 {
            r ^= r << 13;
            r ^= r >> 7;
            r ^= r << 17;
            xs.push(f64::from_bits(r));
            xs.push((r % 200) as f64 * 0.25 - 25.0);
        }
        for x in xs {
            assert_eq!(is_integer(x), floor(x) == x, "{x:e}");
        }
    }

    use super::*;

    /// `exp_flush`'s early zero answers exactly what the library's `exp` does:
    /// 0 below the cut, the smallest subnormals just above it, NaN for NaN.
    #[test]
    fn exp_flush_is_the_library_value() {
        let lib = |x: f64| -> f64 {
            #[cfg(feature = "std")]
            {
                x.exp()
            }
            #[cfg(all(not(feature = "std"), feature = "libm"))]
            {
                libm::exp(x)
            }
        };
        // the cut's neighbourhood: exp(-745.1332) is the last nonzero value
        let mut x = -746.0;
        while x < -744.0 {
            assert_eq!(exp_flush(x).to_bits(), lib(x).to_bits(), "exp({x})");
            x += 1.0 / 1024.0;
        }
        for x in [
            f64::NEG_INFINITY,
            -1e300,
            -745.2,
            -745.133_219_101_941_1,
            -745.133,
            -708.5,
            0.0,
            700.0,
        ] {
            assert_eq!(exp_flush(x).to_bits(), lib(x).to_bits(), "exp({x})");
        }
        assert!(exp_flush(-745.133) > 0.0);
        assert!(exp_flush(f64::NAN).is_nan());
    }

    #[test]
    fn offset_cross_is_accurate_for_a_light_near_the_line() {
        // l = o + 1e3 d + 1e-9 n exactly representable? Build l from exact
        // pieces and compare with the cross product done in exact rationals:
        // here the perpendicular offset is a power of two, so the exact answer
        // is known: |(l - o) x d| = 2^-30 |d| for d along x.
        let o = [0.3, -0.7, 12.5];
        let d = [1.0, 0.0, 0.0];
        let off = 2f64.powi(-30);
        let l = [o[0] + 1000.0, o[1] + off, o[2]];
        // o[1] + off is rounded: the true offset is l[1] - o[1], computed exactly by two_diff
        let (dy, ey) = two_diff(l[1], o[1]);
        let c = accurate_offset_cross(l, o, d);
        let want = dy + ey; // c = (0, dz, -dy) with dz = 0
        assert!(
            (norm(c) - want.abs()).abs() <= 1e-15 * want.abs(),
            "{} vs {}",
            norm(c),
            want
        );
        // a skew direction, where the plain formula loses |l - o| / h = 1e12
        // of relative accuracy; the exact cross product of the f64 inputs
        // (Python fractions): [-7.450580596923829e-10, 5.587935447692871e-10,
        // 3.534950110406498e-14], norm 9.3132257528634557e-10
        let d = [0.6, 0.8, 0.0];
        let l = [o[0] + 600.0, o[1] + 800.0, o[2] + off];
        let c = accurate_offset_cross(l, o, d);
        let exact = [-7.450580596923829e-10, 5.587935447692871e-10, 3.534950110406498e-14];
        for k in 0..3 {
            assert!(
                (c[k] - exact[k]).abs() <= 4e-16 * exact[k].abs(),
                "component {k}: {} vs {}",
                c[k],
                exact[k]
            );
        }
        assert!((norm(c) - 9.313225752863455709e-10).abs() <= 2e-16 * 9.3e-10);
        // and the plain cross product of the rounded difference is far off
        let plain = cross(sub(l, o), d);
        assert!((plain[2] - exact[2]).abs() > 1e-3 * exact[2].abs());
    }
}
