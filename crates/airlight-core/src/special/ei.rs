//! The principal-value complex exponential integral.
//!
//! **Definition.** `Ei(z) = -E1(-z) + i pi sgn(Im z)` for `Im z != 0`, with
//! `E1(z) = Int_z^inf e^{-t}/t dt` (cut on the negative real axis). On the
//! negative real axis the sign of a zero imaginary part picks the side:
//! `Ei(x + 0i) = -E1(|x|) + i pi`, `Ei(x - 0i) = -E1(|x|) - i pi`. For real
//! `x > 0` it is the real principal value `Ei(x)`.
//!
//! **Accuracy** (relative, against the 25-digit mpmath values of
//! `tests/data/ei.jsonl`, measured by `special_ei_matches_reference` in
//! `tests/reference_ei.rs`; the figures are printed there):
//!
//! | region | where | peak | median |
//! |---|---|---|---|
//! | root | `|z - 0.3725...| < 0.08` | 1.8e-16 | 6.8e-22 |
//! | power series | `|z| <= 2`, or `Im(z)^2 <= 5 Re z` (near the positive real axis) | 5.4e-16 | 3.9e-17 |
//! | continued fraction | the rest of `|z| < 40` | 3.4e-16 | 5.5e-19 |
//! | asymptotic | `|z| >= 40` | 5.3e-16 | 0 |
//!
//! (609 points, median over all 1.1e-21 because most values are dominated by
//! an exact `+- i pi`; the error is `|computed - ref| / |ref|`.)
//!
//! **Implementation.**
//! - Power series `Ei(z) = gamma + ln z + sum_{k>=1} z^k/(k k!)`. In the left
//!   half-plane its terms (size `e^|z|`) cancel to `e^{-|z|}`, so it is used
//!   only for `|z| <= 2`, and in the wedge `Im(z)^2 <= 5 Re(z)` around the
//!   positive real axis (where its terms share a sign up to a factor `e^{2.5}`)
//!   out to `|z| < 40`.
//! - Near the real root `x0 = 0.372507410781366634...` the sum
//!   `gamma + ln x + ...` cancels; there the Taylor series about `x0` (28
//!   coefficients from mpmath, `x0` split hi + lo) gives full relative accuracy.
//! - Continued fraction for `e^z E1(z)` (the even form, `1/(z+1- 1/(z+3- 4/(z+5- ...)))`,
//!   modified Lentz), as in Pegoraro and Slusallek (JGT 2011) and QuantLib.
//! - Asymptotic series `e^z E1(z) ~ (1/z) sum (-1)^k k!/z^k` for `|z| >= 40`
//!   (the paper's switching radius, `2 - 1.035 ln(eps)` = 39.3 in f64),
//!   truncated at its smallest term; the error is below `e^{-|z|}`.
//! - The `+- i pi` term is kept apart from the scaled part: [`e1_scaled`]
//!   (`e^z E1(z)`) is what the evaluators use, so nothing overflows and no
//!   `i pi` is ever subtracted from a nearly equal number.

use num_complex::Complex64 as C;

use crate::math::{self, EULER_GAMMA, PI};

/// The real root of Ei, split so that `X0_HI + X0_LO` is it to 1e-33.
const X0_HI: f64 = 0.372_507_410_781_366_6;
const X0_LO: f64 = 1.314_018_341_438_602_8e-17;
/// Taylor coefficients of Ei about its root (mpmath, 50 digits, rounded).
const ROOT_TAYLOR: [f64; 28] = [
    0.0,
    3.896_215_733_907_167_2,
    -3.281_607_866_398_561_5,
    6.522_376_145_438_925,
    -12.969_697_383_536_516,
    27.886_297_962_942_05,
    -62.378_801_528_915_42,
    143.534_948_809_675_1,
    -337.155_827_178_746_9,
    804.531_839_982_138_2,
    -1_943.796_645_723_498_8,
    4_743.765_650_402_431,
    -11_673.463_991_167_164,
    28_926.955_305_435_45,
    -72_107.945_868_371_6,
    180_669.558_589_391_96,
    -454_696.218_854_466_57,
    1_148_834.546_817_744_4,
    -2_912_721.663_850_837_4,
    7_407_692.958_000_587,
    -18_891_727.000_381_533,
    48_300_034.930_860_244,
    -123_768_219.002_491_71,
    317_811_105.666_362_17,
    -817_618_569.318_492_8,
    2_107_109_291.864_363_7,
    -5_438_996_831.077_285,
    14_060_263_909.955_85,
];
const ROOT_RADIUS: f64 = 0.08;
const SERIES_RADIUS: f64 = 2.0;
/// `|z|` from which the asymptotic series is used (f64).
pub const ASYMPTOTIC_RADIUS: f64 = 40.0;

/// Which algorithm [`ei`] uses at `z`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Region {
    /// Taylor series about the real root `x0 = 0.3725...`.
    Root,
    /// The power series `gamma + ln z + sum z^k/(k k!)`.
    PowerSeries,
    /// The continued fraction for `e^z E1(z)`.
    ContinuedFraction,
    /// The asymptotic series, `|z| >= ASYMPTOTIC_RADIUS`.
    Asymptotic,
}

/// The region [`ei`] evaluates `z` in.
pub fn region(z: C) -> Region {
    let az = z.norm();
    if (z - C::new(X0_HI, 0.0)).norm() < ROOT_RADIUS {
        Region::Root
    } else if az >= ASYMPTOTIC_RADIUS {
        Region::Asymptotic
    } else if az <= SERIES_RADIUS || (z.re > 0.0 && z.im * z.im <= 5.0 * z.re) {
        Region::PowerSeries
    } else {
        Region::ContinuedFraction
    }
}

/// `sgn(Im z)` as `+-1`, honouring the sign of a zero.
#[inline]
fn im_sign(z: C) -> f64 {
    if z.im.is_sign_negative() {
        -1.0
    } else {
        1.0
    }
}

/// `i pi sgn(Im z)`, or 0 on the positive real axis (the real principal value).
#[inline]
fn i_pi_term(z: C) -> C {
    if z.im == 0.0 && z.re > 0.0 {
        C::new(0.0, 0.0)
    } else {
        C::new(0.0, PI * im_sign(z))
    }
}

/// `w e^z`, rotating first and scaling by the real `e^{Re z}` last, so that
/// an overflow gives infinities of the right signs instead of NaN.
#[inline]
fn times_exp(w: C, z: C) -> C {
    let (s, c) = math::sin_cos(z.im);
    let rot = w * C::new(c, s);
    let e = math::exp(z.re);
    let m = |a: f64| if a == 0.0 { 0.0 } else { a * e };
    C::new(m(rot.re), m(rot.im))
}

/// `sum_{k>=1} z^k/(k k!)`.
fn power_sum(z: C) -> C {
    let mut term = z;
    let mut sum = z;
    for k in 2..200 {
        term = term * z / k as f64;
        let add = term / k as f64;
        sum += add;
        if add.norm() <= 1e-17 * sum.norm() {
            break;
        }
    }
    sum
}

/// `gamma + ln z + sum`; the imaginary part of `ln z` keeps the side of the cut.
fn ei_power(z: C) -> C {
    let ln = C::new(math::ln(z.norm()), math::atan2(z.im, z.re));
    C::new(EULER_GAMMA, 0.0) + ln + power_sum(z)
}

fn ei_root(z: C) -> C {
    let e = (z - C::new(X0_HI, 0.0)) - C::new(X0_LO, 0.0);
    let mut acc = C::new(0.0, 0.0);
    for &c in ROOT_TAYLOR.iter().rev() {
        acc = acc * e + C::new(c, 0.0);
    }
    acc
}

/// `e^z E1(z)` by the continued fraction `1/(z+1 - 1/(z+3 - 4/(z+5 - ...)))`:
/// modified Lentz finds the number of terms, then the fraction is evaluated
/// backward over them (stable; no accumulated product rounding).
/// Converges for `|arg z| < pi`; fast where `Re z` is large.
fn e1s_cf(z: C) -> C {
    let tiny = 1e-300;
    let mut b = z + 1.0;
    let mut c = C::new(1.0 / tiny, 0.0);
    let mut d = C::new(1.0, 0.0) / b;
    let mut terms = 5000;
    for i in 1..5000 {
        let an = -((i * i) as f64);
        b += 2.0;
        d = C::new(1.0, 0.0) / (d * an + b);
        c = b + C::new(an, 0.0) / c;
        if c.norm() < tiny {
            c = C::new(tiny, 0.0);
        }
        let del = c * d;
        if (del - 1.0).norm() < 2.3e-16 {
            terms = i;
            break;
        }
    }
    let last = terms + 8;
    let mut f = z + (2 * last + 1) as f64;
    for i in (1..=last).rev() {
        let an = -((i * i) as f64);
        f = (z + (2 * i - 1) as f64) + C::new(an, 0.0) / f;
    }
    C::new(1.0, 0.0) / f
}

/// `e^z E1(z) ~ (1/z) sum_k (-1)^k k!/z^k`, truncated at the smallest term.
fn e1s_asymptotic(z: C) -> C {
    let inv = C::new(1.0, 0.0) / z;
    let mut term = C::new(1.0, 0.0);
    let mut sum = term;
    let mut prev = f64::INFINITY;
    for k in 1..200 {
        let next = -term * inv * k as f64;
        let n = next.norm();
        if n >= prev {
            break;
        }
        prev = n;
        term = next;
        sum += term;
        if n <= 1e-17 * sum.norm() {
            break;
        }
    }
    sum * inv
}

/// `e^z E1(z)` for every `z` except 0 (principal branch, cut on the negative
/// real axis, side chosen by the sign of a zero imaginary part). This is the
/// function the evaluators call: it is `O(1/|z|)` for large `|z|`.
pub fn e1_scaled(z: C) -> C {
    match region(-z) {
        Region::Asymptotic => e1s_asymptotic(z),
        Region::ContinuedFraction => e1s_cf(z),
        // E1(z) = -Ei(-z) + i pi sgn(Im(-z))... written through Ei of -z:
        // E1(z) = -Ei(-z) - i pi sgn(Im z) for z off the positive real axis,
        // and on the positive real axis E1(x) = -Ei(-x) (real part of either side).
        Region::PowerSeries | Region::Root => times_exp(e1_near_origin(z), z),
    }
}

/// `E1(z)` where `-z` is in Ei's series or root region. Away from the root
/// of `Ei(-z)`: the E1 series `-gamma - ln z - sum (-z)^k/(k k!)` with the
/// principal `ln z`, which keeps `Im E1 = -arg z + ...` exact; going through
/// `-Ei(-z) - i pi` instead subtracts `pi` from `pi - arg`, losing every digit
/// of a small imaginary part near the positive real axis (found by the stress
/// tests: 2.7e-5 relative error at `z = 0.0029 + 1.3e-14 i`). Near the root
/// (`z` near -0.3725) the root expansion of `Ei(-z)` gives the real part.
fn e1_near_origin(z: C) -> C {
    let w = -z;
    if region(w) == Region::Root {
        let ei_w = ei_root(w);
        return if z.im == 0.0 && z.re > 0.0 {
            C::new(-ei_w.re, 0.0)
        } else {
            -ei_w - C::new(0.0, PI * im_sign(z))
        };
    }
    let ln = C::new(math::ln(z.norm()), math::atan2(z.im, z.re));
    // sum_{k>=1} (-1)^{k+1} z^k / (k k!) = -power_sum(-z)
    C::new(-EULER_GAMMA, 0.0) - ln - power_sum(w)
}

/// `E1(z)`.
pub fn e1(z: C) -> C {
    match region(-z) {
        Region::Asymptotic | Region::ContinuedFraction => times_exp(e1_scaled(z), -z),
        // near the origin E1 directly, not through the scaled form
        _ => e1_near_origin(z),
    }
}

/// The principal-value `Ei(z)` (see the module docs for the conventions).
pub fn ei(z: C) -> C {
    if z.re.is_nan() || z.im.is_nan() {
        return C::new(f64::NAN, f64::NAN);
    }
    if z.re == 0.0 && z.im == 0.0 {
        return C::new(f64::NEG_INFINITY, 0.0);
    }
    match region(z) {
        Region::Root => ei_root(z),
        Region::PowerSeries => ei_power(z),
        Region::ContinuedFraction | Region::Asymptotic => {
            // Ei(z) = -e^{z} [e^{-z} E1(-z)] + i pi sgn(Im z)
            let s = if region(z) == Region::Asymptotic {
                e1s_asymptotic(-z)
            } else {
                e1s_cf(-z)
            };
            -times_exp(s, z) + i_pi_term(z)
        }
    }
}

/// `e^{-z} Ei(z)`: bounded by `O(1/|z|)` plus the `i pi e^{-z}` term.
pub fn ei_scaled(z: C) -> C {
    match region(z) {
        Region::ContinuedFraction | Region::Asymptotic => {
            let s = if region(z) == Region::Asymptotic {
                e1s_asymptotic(-z)
            } else {
                e1s_cf(-z)
            };
            let ipi = i_pi_term(z);
            if ipi.im == 0.0 {
                -s
            } else {
                -s + times_exp(ipi, -z)
            }
        }
        _ => times_exp(ei(z), -z),
    }
}

#[cfg(test)]
#[allow(clippy::excessive_precision, clippy::approx_constant)] // mpmath reference values, digits as printed
mod tests {
    use super::*;

    #[test]
    fn sides_of_the_cut() {
        let up = ei(C::new(-1.0, 0.0));
        let down = ei(C::new(-1.0, -0.0));
        // Ei(-1 +- i0) = -E1(1) +- i pi, E1(1) = 0.21938393439552027
        // the series cancels by a factor 6 here: 2 ulp
        assert!((up.re + 0.219_383_934_395_520_273_68).abs() < 3e-16, "{up}");
        assert!((up.im - PI).abs() < 1e-15);
        assert!((down.im + PI).abs() < 1e-15);
        // real Ei(1) = 1.8951178163559368
        let r = ei(C::new(1.0, 0.0));
        assert!((r.re - 1.895_117_816_355_936_8).abs() < 4e-16 && r.im == 0.0);
    }

    #[test]
    fn region_borders_match_mpmath() {
        // mpmath 30-digit values at points on and near the region borders
        let cases = [
            ((-1.9, 0.5), (-0.042182203941337736005, 3.1062779313105562364)),
            ((0.0, 2.01), (0.42088265694687420376, 3.1807340177331938715)),
            ((-39.9, 1.0), (-5.9658451433744525928e-20, 3.1415926535897932384)),
            ((-40.1, 1.0), (-4.8615937847024702934e-20, 3.1415926535897932384)),
            ((10.0, 7.0), (1931.0302983318337696, 94.041807964390178054)),
            ((10.0, 7.2), (1860.0276830509545941, 445.6225313043023014)),
            ((2.0, 0.1), (4.9450018856230809644, 0.36914508141968204301)),
            ((5.0, -12.0), (-2.8588262322447815618, 8.1702984507638123759)),
            ((30.0, 20.0), (259335105914.16858866, 157538078936.60216608)),
            ((-3.0, -0.0001), (-0.013048380983559107906, -3.1415909940208528676)),
        ];
        for ((re, im), (wr, wi)) in cases {
            let z = C::new(re, im);
            let got = ei(z);
            let want = C::new(wr, wi);
            assert!(
                (got - want).norm() <= 4e-15 * want.norm(),
                "{z} ({:?}): {got} vs {want}",
                region(z)
            );
            // and the real part alone where it is not swamped by i pi
            if want.re.abs() > 1e-3 * want.norm() {
                assert!(
                    (got.re - want.re).abs() <= 1e-13 * want.re.abs(),
                    "{z}: re {} vs {}",
                    got.re,
                    want.re
                );
            }
        }
    }

    #[test]
    fn e1_keeps_a_tiny_imaginary_part() {
        // stress-test find: E1(H v + i H) with H v = 0.0029, H = 1.3e-14
        let (h, v) = (1.3392038906994245e-14f64, 2.13e11f64);
        let z = C::new(h * v, h);
        // E1(z) = -gamma - ln z + sum (-1)^{k+1} z^k/(k k!); to first order in
        // Im z, Im z^k = k Re^{k-1} Im, so Im E1 = -arg z + Im z (1 - e^{-Re z})/Re z
        let arg = (1.0f64 / v).atan();
        let want_im = -arg + z.im * (-(-z.re).exp_m1()) / z.re;
        let got = e1(z);
        assert!(((got.im - want_im) / want_im).abs() < 1e-12, "{} vs {want_im}", got.im);
    }

    #[test]
    fn scaled_e1_does_not_overflow() {
        let z = C::new(800.0, 3.0);
        let s = e1_scaled(z);
        assert!(s.norm().is_finite() && (s * z - 1.0).norm() < 1e-2);
        let far = ei_scaled(C::new(1000.0, 0.0));
        assert!((far.re - 1.0e-3 * (1.0 + 1e-3)).abs() < 1e-8);
    }
}
