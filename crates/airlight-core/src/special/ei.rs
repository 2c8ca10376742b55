//! The principal-value complex exponential integral.
//!
//! **Definition.** `Ei(z) = -E1(-z) + i pi sgn(Im z)` for `Im z != 0`, with
//! `E1(z) = Int_z^inf e^{-t}/t dt` (cut on the negative real axis). On the
//! negative real axis the sign of a zero imaginary part picks the side:
//! `Ei(x + 0i) = -E1(|x|) + i pi`, `Ei(x - 0i) = -E1(|x|) - i pi`. For real
//! `x > 0` it is the real principal value `Ei(x)`. Below, `u = -z` is the
//! argument of `E1` and `S(u) = e^u E1(u)` its scaled form ([`e1_scaled`],
//! exported as `special::e1_scaled_c`), the function the evaluators call at
//! `u = H (v + i)`, `v > 0`.
//!
//! **Regions and formulas** ([`region`]; constants in `ei_table.rs`, generated
//! by `tests/data/generators/ei_tables.py` with mpmath):
//!
//! | region | where (`z`) | formula | bound on the formula's truncation |
//! |---|---|---|---|
//! | `PowerSeries` | `|z| <= 1` | `gamma + ln z + sum_{k=1}^n z^k/(k k!)`, `n` a priori from `|z|` (5 to 19 terms) | tail `< 4e-19` |
//! | `Table` | `Re z <= 0`, `1 < |z| <= e^2.25 = 9.49` | `S(u) = sum_{k<22} c_k (u - u_c)^k` about the centre `u_c` of a log-polar cell (9 cells in `ln|u|`, 10 in `t = |Im u|/(Re u + |Im u|)`) | `3.6e-18` (measured at cell corners and edges) |
//! | `FixedFraction` | `Re z <= 0`, `|z| > 9.49` | continued fraction `S(u) = 1/(u+1- 1/(u+3- 4/(u+5- ...)))`, `n` terms (26 at `|u| = 9.49` down to 4 at `|u| >= 2500`) from a table in `|u|` and `arg u`, forward recurrence of numerator and denominator; from `|u| = 2^20` `(1/u)(1 - 1/u + 2/u^2 - 6/u^3 + 24/u^4)` | `1e-17` (measured on a grid of each bin); `120/|u|^5` |
//! | `Root` | `|z - x0| < 0.08`, `x0 = 0.3725...` | Taylor series of Ei about its root (28 terms, `x0` split hi + lo) | `< 1e-17` |
//! | `PowerSeries` | `Re z > 0`, `|z| <= 2` or the wedge `Im(z)^2 <= 5 Re z` out to 40 | the same series, summed until the terms fall below `1e-17` of the sum | idem |
//! | `ContinuedFraction` | `Re z > 0`, the rest of `|z| < 40` | the same continued fraction, its length found by modified Lentz, evaluated backward | `2.3e-16` |
//! | `Asymptotic` | `Re z > 0`, `|z| >= 40` | `S(u) ~ (1/u) sum (-1)^k k!/u^k`, truncated at its smallest term | `< e^{-|z|}` |
//!
//! The first three are the fast path: the whole closed right half-plane of
//! `u` (`Re z <= 0`), where the method's arguments lie (math-notes: `z = -H (v + i)`,
//! `v` in (0, 1], and `z = H/w + i H`, `w` in [-1, 0)); no loop there has a
//! convergence test. The series is not used beyond `|z| = 1` on that side
//! because its terms cancel there (`e^{|u|}` summing to `e^{-|u|}`: a factor 75
//! at `u = 2`); the table replaces it out to where the fraction needs at most
//! 26 terms. The right half-plane of `z` keeps the wedge series (the
//! fraction crawls near the cut of `E1`), the Lentz fraction and the
//! asymptotic series.
//!
//! **Cancellation and the `i pi`.** In the series regions the imaginary part of
//! `ln z` (or of `ln u` for [`e1`]) is `atan2`, so no `i pi` is added to a sum
//! that nearly cancels it; elsewhere `Ei(z) = -e^z S(-z) + i pi sgn(Im z)` with
//! `|Im S|` well below `pi`. `e^z` multiplies by rotating first and scaling last
//! ([`times_exp`]), so nothing overflows into NaN; [`e1_scaled`] and [`ei_scaled`]
//! never form `e^{|z|}`.
//!
//! **Accuracy** (relative, `|computed - ref| / |ref|`, against 40-digit mpmath):
//! `tests/reference_ei.rs::ei_regions_match_reference` on 4182 points at and
//! around every region boundary above (series bins, table cell edges and
//! corners, the imaginary axis of `u`, the fraction's bins and angle classes,
//! `|z|` from 300 to 1e7, the root disc and within 5e-4 of the root, the
//! method's two lines; `tests/data/ei_regions.jsonl`, generator
//! `tests/data/generators/ei_regions.py`), asserting `<= 1e-14` for `Ei(z)` and
//! for `S(-z)` at every point:
//!
//! | region | `Ei(z)` peak | median | `S(u)` peak | median |
//! |---|---|---|---|---|
//! | `PowerSeries` | 9.3e-16 | 2.3e-17 | 1.6e-15 | 1.2e-16 |
//! | `Table` | 1.8e-16 | 2.2e-18 | 2.2e-16 | 2.1e-18 |
//! | `FixedFraction` | 1.4e-16 | 3.5e-68 | 1.5e-15 | 2.3e-16 |
//! | `Root` | 2.2e-16 | 0 | 2.3e-16 | 5.0e-20 |
//! | `ContinuedFraction` | 3.4e-16 | 7.4e-17 | 3.6e-16 | 1.2e-16 |
//! | `Asymptotic` | 9.9e-16 | 1.7e-16 | 1.0e-15 | 1.5e-16 |
//!
//! (Medians near 0 where an exact `+- i pi` dominates `Ei`.) Also
//! `ei_matches_reference` on the 609 points of `tests/data/ei.jsonl`: peak
//! 5.4e-16.
//!
//! **Speed** (`cargo run --release -p airlight-bench --example ei_speed`, which
//! times scipy's complex `exp1` / `expi` on the same points in the same run;
//! 1000 points on the method's lines, `H` from 1e-9 to 1e3): median 32 ns per
//! [`e1_scaled`] call (32 in the series, 63 in the table, 29 in the fraction;
//! 111 before), scipy's `exp1` 91 ns; [`ei`] 22 ns, scipy's `expi` 123. The
//! table of figures, with the run before and the disc `|u| <= 50`, is in
//! `docs/numerics.md`, section 4.

use num_complex::Complex64 as C;

use super::ei_table::{
    CF_LEVELS, CF_RMAX, CF_TERMS, CF_TERMS_LOOSE, SERIES_COEF, SERIES_TERMS, TAYLOR_CENTRE, TAYLOR_COEF, TAYLOR_DRHO,
    TAYLOR_RHO_CELLS, TAYLOR_RMAX, TAYLOR_TERMS, TAYLOR_TERMS_LOOSE, TAYLOR_T_CELLS,
};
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
/// `|z|` up to which the power series has an a-priori term count (every side).
const SMALL_RADIUS: f64 = 1.0;
const SERIES_RADIUS: f64 = 2.0;
/// `|z|` from which the asymptotic series is used in the right half-plane of
/// `z` (f64).
pub const ASYMPTOTIC_RADIUS: f64 = 40.0;

/// Which algorithm [`ei`] uses at `z` (and [`e1`], [`e1_scaled`] at `-z`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Region {
    /// Taylor series about the real root of Ei, `|z - 0.3725...| < 0.08`.
    Root,
    /// `gamma + ln z + sum z^k/(k k!)`: `|z| <= 1` (a-priori term count), and
    /// for `Re z > 0` also `|z| <= 2` or the wedge `Im(z)^2 <= 5 Re z` out to 40.
    PowerSeries,
    /// `Re z <= 0`, `1 < |z| <= 9.49`: Taylor polynomials of `e^u E1(u)`,
    /// `u = -z`, about the centres of a log-polar table (22 terms).
    Table,
    /// `Re z <= 0`, `|z| > 9.49`: the continued fraction for `e^u E1(u)` with a
    /// tabulated number of terms (26 down to 4), and beyond `|z| = 2^20` its
    /// asymptotic series to `24/u^5`.
    FixedFraction,
    /// `Re z > 0`, the rest of `|z| < 40`: the continued fraction, terms found
    /// by modified Lentz.
    ContinuedFraction,
    /// `Re z > 0`, `|z| >= 40`: the asymptotic series, truncated at its smallest term.
    Asymptotic,
}

/// The region [`ei`] evaluates `z` in.
#[inline]
pub fn region(z: C) -> Region {
    let r2 = z.re * z.re + z.im * z.im;
    if z.re <= 0.0 {
        // u = -z in the closed right half-plane: the fast path
        if r2 <= SMALL_RADIUS * SMALL_RADIUS {
            Region::PowerSeries
        } else if r2 <= TAYLOR_RMAX * TAYLOR_RMAX {
            Region::Table
        } else {
            Region::FixedFraction
        }
    } else {
        let dr = z.re - X0_HI;
        if dr * dr + z.im * z.im < ROOT_RADIUS * ROOT_RADIUS {
            Region::Root
        } else if r2 >= ASYMPTOTIC_RADIUS * ASYMPTOTIC_RADIUS {
            Region::Asymptotic
        } else if r2 <= SERIES_RADIUS * SERIES_RADIUS || z.im * z.im <= 5.0 * z.re {
            Region::PowerSeries
        } else {
            Region::ContinuedFraction
        }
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

/// `1/u` by Smith's algorithm: no overflow of `|u|^2`, and `1/(inf + i y) = 0`.
#[inline]
fn recip(u: C) -> C {
    if math::abs(u.re) >= math::abs(u.im) {
        let r = u.im / u.re;
        let d = u.re + u.im * r;
        C::new(1.0 / d, -r / d)
    } else {
        let r = u.re / u.im;
        let d = u.re * r + u.im;
        C::new(r / d, -1.0 / d)
    }
}

/// `sum_{k>=1} z^k/(k k!)`: for `|z| <= 1` with the tabulated term count
/// (Horner on the correctly rounded `1/(k k!)`), beyond it summed until the
/// terms fall below `1e-17` of the sum.
fn power_sum(z: C) -> C {
    let r2 = z.re * z.re + z.im * z.im;
    if r2 <= SMALL_RADIUS * SMALL_RADIUS {
        let mut n = SERIES_TERMS[SERIES_TERMS.len() - 1].1;
        for &(r, k) in SERIES_TERMS.iter() {
            if r2 <= r * r {
                n = k;
                break;
            }
        }
        let mut acc = C::new(SERIES_COEF[n - 1], 0.0);
        for k in (0..n - 1).rev() {
            acc = acc * z + SERIES_COEF[k];
        }
        return acc * z;
    }
    let mut term = z;
    let mut sum = z;
    for k in 2..200 {
        term = term * z / k as f64;
        let add = term / k as f64;
        sum += add;
        // |add| <= 1e-17 |sum|, compared squared (no hypot per term)
        if add.norm_sqr() <= 1e-34 * sum.norm_sqr() {
            break;
        }
    }
    sum
}

/// The divided difference `(Q(b) - Q(a)) / (b - a)` of the E1 series' sum
/// `Q(u) = sum_{k>=1} (-u)^k / (k k!)` (`E1(u) = -gamma - ln u - Q(u)`), for
/// `|a| <= |b| <= 1`: Horner's scheme for `Q(b)` with the synthetic division
/// by `x - a` alongside, `n` terms a priori from `|b|` (truncation below
/// `4e-19`, as [`power_sum`]). Its terms are `(-1)^k (b^k - a^k)/((b - a) k k!)`,
/// led by `-1`, so it is accurate to a few ulps of itself however close `a`
/// and `b` are, where `Q(b) - Q(a)` would cancel; for the closed form's
/// difference of two `E1` (`eval/closed_form.rs`).
#[inline]
pub(crate) fn e1_series_divided_difference(a: C, b: C) -> C {
    let r2 = b.re * b.re + b.im * b.im;
    let mut n = SERIES_TERMS[SERIES_TERMS.len() - 1].1;
    for &(r, k) in SERIES_TERMS.iter() {
        if r2 <= r * r {
            n = k;
            break;
        }
    }
    // P(x) = sum_{k=1}^n p_k x^k with p_k = (-1)^k SERIES_COEF[k - 1]
    let coef = |k: usize| -> f64 {
        let c = SERIES_COEF[k - 1];
        if k % 2 == 1 {
            -c
        } else {
            c
        }
    };
    let mut pb = C::new(coef(n), 0.0);
    let mut dd = C::new(0.0, 0.0);
    for k in (1..n).rev() {
        dd = dd * a + pb;
        pb = pb * b + coef(k);
    }
    // the last step, p_0 = 0: only the divided difference is needed
    dd * a + pb
}

/// `ln z` with `Im ln z = arg z` (the side of the cut from the sign of a zero).
#[inline]
fn ln_c(z: C) -> C {
    let r2 = z.re * z.re + z.im * z.im;
    // 0.5 ln(|z|^2) is exact enough where |z|^2 neither under- nor overflows
    let ln_r = if r2 > 1e-300 && r2 < 1e300 {
        0.5 * math::ln(r2)
    } else {
        math::ln(math::hypot(z.re, z.im))
    };
    C::new(ln_r, math::atan2(z.im, z.re))
}

/// `gamma + ln z + sum`; the imaginary part of `ln z` keeps the side of the cut.
fn ei_power(z: C) -> C {
    C::new(EULER_GAMMA, 0.0) + ln_c(z) + power_sum(z)
}

fn ei_root(z: C) -> C {
    let e = (z - C::new(X0_HI, 0.0)) - C::new(X0_LO, 0.0);
    let mut acc = C::new(0.0, 0.0);
    for &c in ROOT_TAYLOR.iter().rev() {
        acc = acc * e + C::new(c, 0.0);
    }
    acc
}

/// `e^u E1(u)` for `Re u >= 0`, `1 < |u| <= TAYLOR_RMAX`: the Taylor polynomial
/// of the log-polar cell holding `u` (its upper-half-plane mirror for
/// `Im u < 0`, then conjugated). Cells: `ln|u|` in steps of 0.25, the angle
/// through `t = |Im u| / (Re u + |Im u|)` in tenths; every point is within
/// `0.17 |u_c|` of its centre `u_c`, so 22 terms leave a truncation error below
/// `3.6e-18` (measured by the generator at the cells' corners and edges).
fn e1s_table(u: C) -> C {
    e1s_table_terms::<TAYLOR_TERMS>(u)
}

/// [`e1s_table`] with the first `N <= TAYLOR_TERMS` terms of each cell's
/// polynomial (`TAYLOR_TERMS_LOOSE` for [`e1_scaled_to`]'s levels).
#[inline(always)]
fn e1s_table_terms<const N: usize>(u: C) -> C {
    let (x, y) = (u.re, math::abs(u.im));
    let r2 = x * x + y * y;
    let i = ((0.5 * math::ln(r2) * (1.0 / TAYLOR_DRHO)) as usize).min(TAYLOR_RHO_CELLS - 1);
    let t = y / (x + y);
    let j = ((t * TAYLOR_T_CELLS as f64) as usize).min(TAYLOR_T_CELLS - 1);
    let cell = i * TAYLOR_T_CELLS + j;
    let c = &TAYLOR_COEF[cell];
    let d = C::new(x - TAYLOR_CENTRE[cell][0], y - TAYLOR_CENTRE[cell][1]);
    let last = N - 1;
    let mut acc = C::new(c[last][0], c[last][1]);
    for k in (0..last).rev() {
        acc = acc * d + C::new(c[k][0], c[k][1]);
    }
    if u.im == 0.0 {
        C::new(acc.re, 0.0)
    } else if u.im < 0.0 {
        acc.conj()
    } else {
        acc
    }
}

/// `e^u E1(u)` for `Re u >= 0`, `|u| > TAYLOR_RMAX`: the continued fraction
/// `1/(u+1 - 1/(u+3 - 4/(u+5 - ...)))` to the tabulated number of terms
/// (`CF_TERMS`: truncation error below `1e-17` relative, measured by the
/// generator), evaluated by the forward three-term recurrence of its
/// numerator and denominator (multiplications only, one division); from
/// `|u| = 2^20` the asymptotic series `(1/u)(1 - 1/u + 2/u^2 - 6/u^3 + 24/u^4)`.
fn e1s_fixed_cf(u: C) -> C {
    en_fixed_cf::<1>(u, &CF_TERMS)
}

/// How far [`e1_scaled_to`] may truncate its continued fraction: the
/// truncation error allowed, relative.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Truncation {
    /// [`e1_scaled`] itself (truncation below `1e-17`).
    Full,
    /// Below `1e-12` (`CF_TERMS_LOOSE[0]`).
    Rel1e12,
    /// Below `1e-9` (`CF_TERMS_LOOSE[1]`).
    Rel1e9,
}

impl Truncation {
    /// The loosest level at most a millionth of a relative `tolerance`
    /// (`Rel1e9` from 1e-3, `Rel1e12` from 1e-6, else `Full`): `auto`'s
    /// closed form at that tolerance. Its estimate then leaves room for a
    /// cancellation of 1e5 between the two ends within a tenth of the
    /// tolerance, and the mpmath lines' figures of `auto` stay what they were
    /// with full accuracy (with a thousandth, `Rel1e9` at 1e-6, `auto`'s
    /// median error there went from 2.0e-12 to 2.7e-12, its maximum unchanged).
    #[inline]
    pub fn for_tolerance(tolerance: f64) -> Truncation {
        if tolerance >= 1e-3 {
            Truncation::Rel1e9
        } else if tolerance >= 1e-6 {
            Truncation::Rel1e12
        } else {
            Truncation::Full
        }
    }

    /// The level's index in `CF_LEVELS`, `CF_TERMS_LOOSE` and
    /// `TAYLOR_TERMS_LOOSE`; `None` for `Full`.
    #[inline]
    fn loose(self) -> Option<usize> {
        match self {
            Truncation::Full => None,
            Truncation::Rel1e12 => Some(0),
            Truncation::Rel1e9 => Some(1),
        }
    }
}

/// `e^z E1(z)` as [`e1_scaled`], but in the regions of its fixed continued
/// fraction (`Re z >= 0`, `|z| > 9.49`) and of its Taylor table (`Re z >= 0`,
/// `1 < |z| <= 9.49`) with the fewer terms of `level` (`CF_TERMS_LOOSE`,
/// `TAYLOR_TERMS_LOOSE`, from the same generator and rules as the full
/// tables: the smallest count whose truncation error is below the level on
/// each bin's grid, or below half of it at each cell's corners and edge
/// midpoints, plus one), and the relative bound of that truncation (0
/// elsewhere, and for `Full`: [`e1_scaled`]'s value). At `|z| = 10` the
/// fraction takes 8 to 10 terms for 1e-9 where the full table takes 20 to
/// 26; the Taylor polynomials 13 (1e-9) and 17 (1e-12) of their 22. For `auto`'s closed form at loose tolerances
/// (`eval/closed_form.rs`); tested against 40-digit values over the whole
/// region, the term table's rows and `pi/4 -+ 1e-9` included
/// (`tests/reference_ei.rs::loose_e1_is_within_its_level`).
#[inline]
pub fn e1_scaled_to(z: C, level: Truncation) -> (C, f64) {
    let Some(i) = level.loose() else {
        return (e1_scaled(z), 0.0);
    };
    match region(-z) {
        Region::FixedFraction => (en_fixed_cf::<1>(z, &CF_TERMS_LOOSE[i]), CF_LEVELS[i]),
        Region::Table => {
            let s = if i == 0 {
                e1s_table_terms::<{ TAYLOR_TERMS_LOOSE[0] }>(z)
            } else {
                e1s_table_terms::<{ TAYLOR_TERMS_LOOSE[1] }>(z)
            };
            (s, CF_LEVELS[i])
        }
        _ => (e1_scaled(z), 0.0),
    }
}

/// `e^u E3(u)` for `Re u >= 0`, `|u| > TAYLOR_RMAX`: the continued fraction
/// `1/(u+3 - 3/(u+5 - 8/(u+7 - ...)))` to [`e1s_fixed_cf`]'s tabulated number
/// of terms plus 3 (`tests/data/generators/en3_cf_terms.py`: `n = 3` needs at
/// most 3 terms more than `n = 1` for a truncation error below `1e-17`
/// relative, measured at each row's lower radius); from `|u| = 2^20` the
/// asymptotic series `(1/u)(1 - 3/u + 12/u^2 - 60/u^3 + 360/u^4)` (error below
/// `2520/|u|^5`).
fn e3s_fixed_cf(u: C) -> C {
    en_fixed_cf::<3>(u, &CF_TERMS)
}

/// `e^u E_N(u)` (`N` = 1 or 3) for `Re u >= 0`, `|u| > TAYLOR_RMAX`: the
/// continued fraction `1/(u+N - 1 N/(u+N+2 - 2 (N+1)/(u+N+4 - ...)))` (DLMF
/// 8.19.17 contracted, `a_k = -(k-1)(N+k-2)`) to `table`'s count (`CF_TERMS`, or a level of `CF_TERMS_LOOSE`; plus 3 for
/// `N = 3`), by the forward three-term recurrence of its numerator and
/// denominator; from `|u| = 2^20` the asymptotic series `(1/u) sum_{j<5}
/// (-1)^j (N)_j / u^j`.
#[inline(always)]
fn en_fixed_cf<const N: usize>(u: C, table: &[(f64, usize, usize); 20]) -> C {
    // (N)_j, j = 0..5, the asymptotic series' coefficients
    let asym: [f64; 5] = if N == 1 {
        [1.0, 1.0, 2.0, 6.0, 24.0]
    } else {
        [1.0, 3.0, 12.0, 60.0, 360.0]
    };
    let extra = if N == 1 { 0 } else { 3 };
    let r2 = u.re * u.re + u.im * u.im;
    if !(r2 < CF_RMAX * CF_RMAX) {
        let w = recip(u);
        return w * (((((w * asym[4]) - asym[3]) * w + asym[2]) * w - asym[1]) * w + asym[0]);
    }
    let wide = math::abs(u.im) > u.re;
    let mut n = 0;
    for &(r, n0, n1) in table.iter().rev() {
        if r2 >= r * r {
            n = extra + if wide { n1 } else { n0 };
            break;
        }
    }
    // A_1 = 1, B_1 = u + N; A_k = b_k A_{k-1} + a_k A_{k-2}, b_k = u + N + 2(k-1), a_k = -(k-1)(N+k-2)
    let (mut pa, mut a) = (C::new(0.0, 0.0), C::new(1.0, 0.0));
    let (mut pb, mut b) = (C::new(1.0, 0.0), u + N as f64);
    for k in 2..=n {
        let bk = u + (N + 2 * (k - 1)) as f64;
        let ak = -(((k - 1) * (N + k - 2)) as f64);
        let na = bk * a + pa * ak;
        let nb = bk * b + pb * ak;
        pa = a;
        a = na;
        pb = b;
        b = nb;
    }
    let s = a * recip(b);
    if N == 1 && u.im == 0.0 {
        // (E1 on the real axis: no rounding residue in the imaginary part)
        C::new(s.re, 0.0)
    } else {
        s
    }
}

/// `|Re z| + |Im z|`.
#[inline(always)]
fn l1(z: C) -> f64 {
    math::abs(z.re) + math::abs(z.im)
}

/// The scaled generalised exponential integrals `[S_1, S_2, S_3]`, `S_n(u) =
/// e^u E_n(u) = Int_0^inf e^{-u t} (1 + t)^{-n} dt`, for `Re u >= 0`, `u != 0`
/// (the closed forms' arguments `u = H (v + i)`; [`crate::eval`]'s Rayleigh
/// closed form), with an absolute error bound of each (as `|Re| + |Im|`).
///
/// - `|u| <= 9.49` (the Taylor table's radius): `S_1` by [`e1_scaled`], then
///   upward `S_2 = 1 - u S_1`, `S_3 = (1 - u S_2)/2` (the recurrence `n S_{n+1}
///   = 1 - u S_n`). Upward the error grows by `|u|/n` a step where `u S_n` is
///   near 1, so the bound carries it: `e_{n+1} = (|u| e_n + 2 eps (1 + |u S_n|))/n`,
///   `e_1 = 4 eps |S_1|`; at `|u| = 9.49` about `50 eps` relative for `S_3`.
/// - `|u| > 9.49`: `S_3` by its continued fraction (`e3s_fixed_cf`), then
///   downward `S_2 = (1 - 2 S_3)/u`, `S_1 = (1 - S_2)/u`, where the error
///   shrinks by `n/|u| < 1/3` a step: each within `8 eps |S_n|`.
///
/// Tests: `tests/reference_ei.rs::e123_matches_reference` (1154 mpmath points
/// of `tests/data/en_scaled.jsonl`: the method's lines, the switch at 9.49,
/// every row of the fraction's term table, `|u|` to 1e12): every value within
/// its bound and within `1e-14` relative (`S_3` `2e-14`). Measured peaks:
/// `S_1` 5.4e-16, `S_2` 2.4e-15, `S_3` 1.1e-14 at the switch (upward side),
/// 6.4e-15 below `|u| = 9`, 5.2e-15 on the method's lines, 3.0e-16 beyond.
pub fn e123_scaled(u: C) -> ([C; 3], [f64; 3]) {
    e123_scaled_to(u, Truncation::Full)
}

/// [`e123_scaled`] with `S_3`'s continued fraction (`|u| > 9.49`) truncated
/// at `level` ([`Truncation`]): `CF_TERMS_LOOSE`'s count plus 3, as the
/// full table's (`tests/data/generators/en3_cf_terms.py`: at 1e-12 and 1e-9
/// `n = 3` needs at most 2 and 1 terms more than `n = 1`), the level's bound
/// of `|S_3|` added to each bound (downward the truncation error of `S_3`
/// shrinks by `2/|u|` and `1/|u|`, below 0.22). Inside `|u| <= 9.49`, `S_1`
/// by [`e1_scaled_to`] at `level` (its Taylor table truncated beyond
/// `|u| = 1`), its bound carried up the recurrence with the rounding's. For
/// `auto`'s Rayleigh and Schlick closed forms at loose tolerances; tests as
/// [`e1_scaled_to`]'s.
pub fn e123_scaled_to(u: C, level: Truncation) -> ([C; 3], [f64; 3]) {
    let eps = f64::EPSILON;
    let r2 = u.re * u.re + u.im * u.im;
    if r2 > TAYLOR_RMAX * TAYLOR_RMAX {
        let (s3, t) = match level.loose() {
            None => (e3s_fixed_cf(u), 0.0),
            Some(i) => (en_fixed_cf::<3>(u, &CF_TERMS_LOOSE[i]), CF_LEVELS[i]),
        };
        let w = recip(u);
        let s2 = (C::new(1.0, 0.0) - s3 * 2.0) * w;
        let s1 = (C::new(1.0, 0.0) - s2) * w;
        let s = [s1, s2, s3];
        let tr = t * l1(s3);
        return (
            s,
            [
                8.0 * eps * l1(s1) + tr,
                8.0 * eps * l1(s2) + tr,
                8.0 * eps * l1(s3) + tr,
            ],
        );
    }
    // (Re u >= 0: e1_scaled_to's Taylor table at level beyond |u| = 1)
    let (s1, t1) = e1_scaled_to(u, level);
    let us1 = u * s1;
    let s2 = C::new(1.0, 0.0) - us1;
    let us2 = u * s2;
    let s3 = (C::new(1.0, 0.0) - us2) * 0.5;
    let au = l1(u);
    let e1 = (4.0 * eps + t1) * l1(s1);
    let e2 = au * e1 + 2.0 * eps * (1.0 + l1(us1));
    let e3 = 0.5 * (au * e2 + 2.0 * eps * (1.0 + l1(us2)));
    ([s1, s2, s3], [e1, e2, e3])
}

/// `e^z E1(z)` by the continued fraction `1/(z+1 - 1/(z+3 - 4/(z+5 - ...)))`:
/// modified Lentz finds the number of terms, then the fraction is evaluated
/// backward over them (stable; no accumulated product rounding).
/// Converges for `|arg z| < pi`; used here for `Re z < 0`, where no fixed
/// term count fits (it grows without bound towards the cut).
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
        if math::abs(c.re) + math::abs(c.im) < tiny {
            c = C::new(tiny, 0.0);
        }
        let del = c * d;
        // |del - 1| < 2.3e-16, compared squared
        if (del - 1.0).norm_sqr() < 2.3e-16 * 2.3e-16 {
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
    let inv = recip(z);
    let mut term = C::new(1.0, 0.0);
    let mut sum = term;
    let mut prev = f64::INFINITY;
    for k in 1..200 {
        let next = -term * inv * k as f64;
        // |next| against the previous term and 1e-17 |sum|, compared squared
        let n = next.norm_sqr();
        if n >= prev {
            break;
        }
        prev = n;
        term = next;
        sum += term;
        if n <= 1e-34 * sum.norm_sqr() {
            break;
        }
    }
    sum * inv
}

/// `e^z E1(z)` for every `z` except 0 (principal branch, cut on the negative
/// real axis, side chosen by the sign of a zero imaginary part). This is the
/// function the evaluators call: it is `O(1/|z|)` for large `|z|`.
pub fn e1_scaled(z: C) -> C {
    if z.re.is_nan() || z.im.is_nan() {
        return C::new(f64::NAN, f64::NAN);
    }
    match region(-z) {
        Region::Table => e1s_table(z),
        Region::FixedFraction => e1s_fixed_cf(z),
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
    // sum_{k>=1} (-1)^{k+1} z^k / (k k!) = -power_sum(-z)
    C::new(-EULER_GAMMA, 0.0) - ln_c(z) - power_sum(w)
}

/// `E1(z)`.
pub fn e1(z: C) -> C {
    if z.re.is_nan() || z.im.is_nan() {
        return C::new(f64::NAN, f64::NAN);
    }
    match region(-z) {
        // near the origin E1 directly, not through the scaled form
        Region::PowerSeries | Region::Root => e1_near_origin(z),
        _ => times_exp(e1_scaled(z), -z),
    }
}

/// `e^{-u} E1(u)`'s scaled part `e^u E1(u)` at `u = -z` for the regions that
/// compute it directly (not the series or root regions).
#[inline]
fn scaled_at_minus(z: C, reg: Region) -> C {
    let u = -z;
    match reg {
        Region::Table => e1s_table(u),
        Region::FixedFraction => e1s_fixed_cf(u),
        Region::Asymptotic => e1s_asymptotic(u),
        _ => e1s_cf(u),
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
        // Ei(z) = -e^{z} [e^{-z} E1(-z)] + i pi sgn(Im z)
        reg => -times_exp(scaled_at_minus(z, reg), z) + i_pi_term(z),
    }
}

/// `e^{-z} Ei(z)`: bounded by `O(1/|z|)` plus the `i pi e^{-z}` term.
pub fn ei_scaled(z: C) -> C {
    match region(z) {
        Region::Root | Region::PowerSeries => times_exp(ei(z), -z),
        reg => {
            let s = scaled_at_minus(z, reg);
            let ipi = i_pi_term(z);
            if ipi.im == 0.0 {
                -s
            } else {
                -s + times_exp(ipi, -z)
            }
        }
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
    fn fast_path_extremes() {
        // u = H v + i H with v = f64::MAX (the closed form's far end at x = 0): 0, not NaN
        for u in [C::new(f64::INFINITY, 2.0), C::new(1e300, 1e3), C::new(f64::MAX, 1e-9)] {
            let s = e1_scaled(u);
            assert!(s.re == 0.0 || (s.re > 0.0 && s.re <= 1e-299), "{u}: {s}");
            assert!(!s.im.is_nan(), "{u}: {s}");
        }
        // just inside and outside 2^20: 1/u (1 - 1/u + ...) either side
        for r in [1048575.9, 1048576.1] {
            let u = C::new(r * 0.6, r * 0.8);
            let w = C::new(1.0, 0.0) / u;
            let want = w * (C::new(1.0, 0.0) - w + w * w * 2.0);
            assert!((e1_scaled(u) - want).norm() <= 2e-16 * want.norm(), "{u}");
        }
        // conjugate symmetry, exact in the table and the fraction
        for u in [C::new(2.0, 3.0), C::new(20.0, 7.0), C::new(0.5, 0.25)] {
            assert_eq!(e1_scaled(u.conj()), e1_scaled(u).conj());
        }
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
