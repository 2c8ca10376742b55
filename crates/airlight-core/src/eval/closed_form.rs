//! `closed_form`: exact for a point light (uniform profile) in an isotropic
//! medium, where `f = 1/(4 pi)` is constant and the whole air-light is two
//! complex exponential integrals (math-notes, "Checked"):
//!
//! ```text
//! L_m = (2 sigma_s / h) (1 / 4 pi) e^{sigma_t (t_min - x_h)} Int_{v_a}^{v_b} e^{-H v} / (1 + v^2) dv
//!     = (sigma_s / (2 pi h)) e^{-sigma_t r_a} Im[ e^{-H (v_b - v_a)} S(H (v_b + i)) - S(H (v_a + i)) ]
//! ```
//!
//! with `S(z) = e^z E1(z)` ([`crate::special::e1_scaled_c`]), `v` over the whole
//! segment (the first reformulation's variable, `v_b = inf` for an unbounded
//! ray) and `e^{sigma_t (t_min - x_h) - H v_a} = e^{-sigma_t r(t_min)}`.
//! The `i pi` terms of Ei cancel between the two ends analytically and are
//! never formed; the exponent is folded, so a light far behind the origin
//! in a dense medium neither overflows nor underflows.
//!
//! Inside the Ei series' disc (`H |v_b + i| <= 1`) the same value as one
//! difference of two `E1` by their series, the logarithms' difference as the
//! logarithm of `(v_b + i)/(v_a + i)` (`value_of`, `series_value`).
//!
//! **Rayleigh** (`3 (1 + mu^2)/(16 pi)`, also Cornette-Shanks at `g = 0`):
//! with `mu = (1 - v^2)/(1 + v^2)` the integrand is `(3/(8 pi)) R(v)` times
//! the kernel, `R = (1 + v^4)/(1 + v^2)^3`, a rational function with poles
//! only at `+- i` (of order 3), so by partial fractions the whole air-light
//! is `E_1`, `E_2`, `E_3` of the same two arguments
//! ([`crate::special::e123_scaled`]; `rayleigh_ei_value`), and inside the
//! series disc one `E1` difference and elementary terms
//! (`rayleigh_series_value`). Same error estimate and the same fallback in
//! `auto`.
//!
//! **Schlick** (`(1 - k^2)/(4 pi (1 - k mu)^2)`): `f / (1 + v^2) = (1/(4 pi)) s^2
//! (1 + v^2)/(v^2 + s^2)^2`, `s = sqrt((1 - k)/(1 + k))`: double poles at `+- i
//! s`, so `E_1` and `E_2` of `H (v + i s)` at the two ends (`schlick_ei_value`,
//! `schlick_series_value`). Henyey-Greenstein's `(1 + g^2 - 2 g mu)^{-3/2}` has
//! branch points instead of poles and gets no closed form.
//!
//! Error: a few ulps of the two `e^z E1(z)` values, amplified by the
//! cancellation between them when the segment is short or far from the light
//! (the difference of the two is then much smaller than each): the estimate
//! `4 eps (|S_a| + |S_b|) / |S_b - S_a|` is returned as `error_estimate`, and
//! `auto` uses the adaptive method where it exceeds a tenth of the tolerance.

use crate::error::EvalError;
use crate::eval::{Estimate, Method, Work};
use crate::frame::{line_offset, on_line, Frame};
use crate::light::{Light, Profile};
use crate::math::{self, FRAC_1_4PI};
use crate::medium::{Medium, Ray};
use crate::phase::Phase;
use crate::special::{e1, e123_scaled_to, e1_scaled_to, e1_series_divided_difference, Truncation};
use num_complex::Complex64 as C;

/// `(v_a, v_b)`: the first reformulation's variable at `t_min` and `t_max`:
/// `v = x` on the `v` half and `1/x` on the `nu` half, from the halves' ends
/// (which [`Geometry::new`](crate::frame::Geometry::new) computed as
/// [`var_at`](crate::frame::var_at) of `t_min` and `t_max`: the same numbers,
/// without two more `hypot` calls); `v_b = inf` for an unbounded ray, and
/// for `x = 0` (`t` so far past the foot that `h / (r + dt)` underflows)
/// `v_a = f64::MAX`, `v_b = inf`.
pub(crate) fn v_range(f: &Frame) -> (f64, f64) {
    let inv = |x: f64, end: bool| -> f64 {
        if x == 0.0 {
            if end {
                f64::INFINITY
            } else {
                f64::MAX
            }
        } else {
            1.0 / x
        }
    };
    // t_min < x_h: the v half starts there; else the nu half ends there
    let va = match (f.v_half, f.nu_half) {
        (Some(v), _) => v.lo,
        (None, Some(nu)) => inv(nu.hi, false),
        (None, None) => f64::NAN, // no frame has neither half (t_min < t_max)
    };
    // t_max > x_h: the nu half starts there; else the v half ends there
    let vb = match (f.nu_half, f.v_half) {
        (Some(nu), _) => inv(nu.lo, true),
        (None, Some(v)) => v.hi,
        (None, None) => f64::NAN,
    };
    (va, vb)
}

/// True when the closed form is exact for this frame.
pub fn applies(f: &Frame) -> bool {
    applies_to(f.profile, &f.phase)
}

/// True when the closed form is exact for a light of this profile in a
/// medium of this phase: a point light (uniform profile) and an isotropic, a
/// Rayleigh ([`Phase::is_rayleigh`]) or a Schlick phase ([`Kind::of`]).
#[inline]
pub(crate) fn applies_to(profile: &Profile, phase: &Phase) -> bool {
    matches!(profile, Profile::Uniform) && Kind::of(phase).is_some()
}

/// The phases the closed form integrates exactly: those whose `f / (1 + v^2)`
/// is a rational function of `v` (`mu = (1 - v^2)/(1 + v^2)` on either half).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Kind {
    /// `1/(4 pi)`: poles `+- i`, simple.
    Isotropic,
    /// `3 (1 + mu^2)/(16 pi)`: poles `+- i` of order 3.
    Rayleigh,
    /// `(1 - k^2)/(4 pi (1 - k mu)^2)`: double poles `+- i s`, `s = sqrt((1 - k)/(1 + k))`.
    Schlick {
        /// `s`.
        s: f64,
    },
}

impl Kind {
    /// The kind of a phase, `None` where the closed form does not apply.
    #[inline]
    pub(crate) fn of(phase: &Phase) -> Option<Kind> {
        if phase.is_isotropic() {
            Some(Kind::Isotropic)
        } else if phase.is_rayleigh() {
            Some(Kind::Rayleigh)
        } else if let Phase::Schlick { k } = *phase {
            Some(Kind::Schlick {
                s: math::sqrt((1.0 - k) / (1.0 + k)),
            })
        } else {
            None
        }
    }

    /// `s`, the poles' distance from the real axis (`+- i s`): 1 but for Schlick's.
    #[inline]
    pub(crate) fn pole(self) -> f64 {
        match self {
            Kind::Schlick { s } => s,
            _ => 1.0,
        }
    }
}

/// What the closed form needs of a frame: `H`, the ends `v_a`, `v_b`
/// ([`v_range`]), `log_shift = sigma_t (t_min - x_h)`, `pre = 2 sigma_s / h`
/// and the phase's [`Kind`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct Ends {
    big_h: f64,
    va: f64,
    vb: f64,
    log_shift: f64,
    pre: f64,
    kind: Kind,
}

impl Ends {
    /// From a frame.
    #[inline]
    pub(crate) fn of(f: &Frame) -> Ends {
        let (va, vb) = v_range(f);
        Ends {
            big_h: f.big_h,
            va,
            vb,
            log_shift: f.log_shift,
            pre: f.pre,
            kind: Kind::of(&f.phase).unwrap_or(Kind::Isotropic),
        }
    }

    /// Straight from the ray, the medium and the light, with no [`Frame`]
    /// (`auto`'s and `closed_form`'s path for a point light in an isotropic
    /// medium): the numbers of `Ends::of` on the frame of `Geometry::new` with
    /// `h` by the plain root (`new_plain_h`), the same `x_h`, `h`, `H`,
    /// `log_shift` and `pre` bit for bit, `v_a`, `v_b` within a few ulps (each
    /// end in one root and one division from `|c|^2`, where the frame's
    /// [`var_at`](crate::frame::var_at) takes the root of `h` first), two ends where the frame makes
    /// up to four, and no frame to fill and copy. `None` where
    /// that frame would not be a [`Geometry::Frame`](crate::frame::Geometry::Frame)
    /// (`sigma_s = 0`, an empty segment, a light on the ray's line): the caller
    /// builds the [`Geometry`](crate::frame::Geometry) for those.
    #[inline]
    pub(crate) fn new(ray: &Ray, medium: &Medium, light: &Light, kind: Kind) -> Option<Ends> {
        let (t_min, t_max) = (ray.t_min(), ray.t_max());
        if medium.sigma_s() == 0.0 || t_min == t_max {
            return None;
        }
        let (x_h, c, h) = line_offset(ray, light, true);
        if on_line(x_h, h) {
            return None;
        }
        // v at dt = t - x_h: h / (r - dt) before the foot, (r + dt) / h after
        // it, r = sqrt(|c|^2 + dt^2) from the sum of squares h is the root of,
        // so that the roots of h and r run side by side, not one after the
        // other (var_at: h first, then hypot(h, dt), then the half's variable
        // and, after the foot, its reciprocal: two divisions). Within 4.5 u
        // like var_at's; dt = 0 gives r = h and v = 1 exactly.
        let s2 = math::dot(c, c);
        let v_at = |dt: f64| -> f64 {
            if dt == f64::INFINITY {
                return f64::INFINITY;
            }
            let q = s2 + dt * dt;
            let r = if (math::PLAIN_MIN..=f64::MAX).contains(&q) && (math::PLAIN_MIN..=f64::MAX).contains(&s2) {
                math::sqrt(q)
            } else {
                math::hypot(h, dt)
            };
            if dt < 0.0 {
                h / (r - dt)
            } else {
                (r + dt) / h
            }
        };
        // (v_a = inf only where (r + dt)/h overflows: f64::MAX, as v_range's
        // x = 0 case)
        let va = v_at(t_min - x_h).min(f64::MAX);
        let vb = v_at(t_max - x_h);
        let sigma_t = medium.sigma_t();
        Some(Ends {
            big_h: sigma_t * h,
            va,
            vb,
            log_shift: sigma_t * (t_min - x_h),
            pre: 2.0 * medium.sigma_s() / h,
            kind,
        })
    }
}

/// The closed-form value and an estimate of its rounding error (absolute),
/// without checking [`applies`]. The two `e^z E1(z)` values carry a few ulps
/// of their own size; their difference can be much smaller (a short segment,
/// or one far from the light), so the estimate is
/// `4 eps (|S_a| + |S_b|) / |S_b - S_a|` relative, formed as the absolute
/// `4 eps (|S_a| + |S_b|)` times the prefactor, so that a complete
/// cancellation (`S_b = S_a` in f64: a segment very short or very far from
/// the light) reports that error on a value of 0, not `0 * inf = NaN`
/// (the stress test's "known failure A" on the closed form). Each `|S|` (and
/// each size in [`value_of`]'s series form) is taken as `|Re S| + |Im S|`,
/// between `|S|` and `sqrt(2) |S|`, which saves a square root on the way out.
pub(crate) fn value(f: &Frame) -> (f64, f64) {
    value_of(&Ends::of(f))
}

/// [`value`] on the closed form's numbers. Where `e^{-H (v_b - v_a)} / (H v_b)`
/// is below `2^-56 |Im S_a|`, `S_b` is not computed (`|S(u)| <= 1/Re u` on
/// `Re u > 0`: the far end would move the value by at most a quarter of an ulp;
/// in thick media the kernel has died out before the segment's end).
///
/// Where both arguments lie in the Ei series' disc (`|u_b| = H |v_b + i| <= 1`,
/// so `|u_a| <= 1` too), [`series_value`] instead.
#[inline]
pub(crate) fn value_of(k: &Ends) -> (f64, f64) {
    value_of_to(k, Truncation::Full)
}

/// [`value_of`] with the Ei forms' continued fractions truncated at `level`
/// ([`e1_scaled_to`], [`e123_scaled_to`]: where an argument is in the fixed
/// fraction's region, its level's relative bound times `|S|` joins the
/// estimate): `auto`'s closed form at its tolerance's level
/// ([`Truncation::for_tolerance`]), which retries at `Full` where that
/// estimate is too large. The series forms (inside the disc) take `Full`
/// whatever the level.
#[inline]
pub(crate) fn value_of_to(k: &Ends, level: Truncation) -> (f64, f64) {
    let (va, vb, h) = (k.va, k.vb, k.big_h);
    // the disc of u = H (v + i s), s the poles' distance (1 but for Schlick)
    let s2 = k.kind.pole() * k.kind.pole();
    let rb2 = h * h * (vb * vb + s2);
    // (v_b <= 1e150: (v_b - v_a)(v_b + v_a) stays finite)
    let disc = (rb2 <= 1.0 && vb <= 1e150) || (vb == f64::INFINITY && h * h * (va * va + s2) <= 1.0);
    match (k.kind, disc) {
        (Kind::Isotropic, true) => series_value(k),
        (Kind::Isotropic, false) => ei_value(k, level),
        (Kind::Rayleigh, true) => rayleigh_series_value(k),
        (Kind::Rayleigh, false) => rayleigh_ei_value(k, level),
        (Kind::Schlick { s }, true) => schlick_series_value(k, s),
        (Kind::Schlick { s }, false) => schlick_ei_value(k, s, level),
    }
}

/// [`value_of`] by the two `e^z E1(z)` everywhere (the formula of the module
/// docs), truncated at `level` ([`value_of_to`]).
#[inline]
fn ei_value(k: &Ends, level: Truncation) -> (f64, f64) {
    let (va, vb, h) = (k.va, k.vb, k.big_h);
    let (wa, ta) = e1_scaled_to(C::new(h * va, h), level);
    let (wb, damp, tb) = if vb.is_finite() {
        let damp = math::exp_flush(-h * (vb - va));
        // |S(u)| <= 1/Re u on Re u > 0 (S(u) = Int_0^inf e^{-u t}/(1 + t) dt),
        // so |damp Im S_b| <= damp / (H v_b): where that is below 2^-56 |Im S_a|
        // the far end moves m0 by at most 2^-56 of itself (a quarter of an ulp)
        // and is not computed (a thick medium: the kernel has died out there)
        if damp <= f64::EPSILON * (1.0 / 16.0) * math::abs(wa.im) * (h * vb) {
            (C::new(0.0, 0.0), damp, 0.0)
        } else {
            let (w, t) = e1_scaled_to(C::new(h * vb, h), level);
            (w * damp, damp, t)
        }
    } else {
        (C::new(0.0, 0.0), 0.0, 0.0)
    };
    let m0 = (wb - wa).im;
    let log_front = k.log_shift - h * va; // = -sigma_t r(t_min)
    let scale = k.pre * FRAC_1_4PI * math::exp(log_front);
    let v = scale * m0;
    // (|S| by |Re S| + |Im S|, between |S| and sqrt(2) |S|: a square root on
    // the way out costs more than the value's own last steps)
    // (a truncated fraction: its level's bound of each |S| besides the rounding)
    let err = (4.0 * f64::EPSILON + ta) * l1(wa)
        + (4.0 * f64::EPSILON + tb) * l1(wb)
        + ends_rounding(va, vb, damp, |v| 1.0 / (1.0 + v * v));
    (v, math::abs(scale) * err)
}

/// The ends' own rounding in the units of the integral over `v` (the
/// prefactor's `e^{-H v_a}` taken out): `v_a` and `v_b` are within `4.5 u =
/// 2.25 eps` of the exact variable at `t_min`, `t_max` (`Ends::new`,
/// [`var_at`](crate::frame::var_at)), which moves the integral by at most
/// `2.25 eps v g(v)` at `v_a` and `2.25 eps v g(v) e^{-H (v_b - v_a)}` at
/// `v_b`, `g` the integrand without the kernel. On a short segment in a
/// thick medium this, not the `S` values' rounding, is the error: the
/// stress property `closed_form_meets_its_estimate` found an isotropic
/// segment of length `9e-5` in `v` at `H = 600`, 2.3e-12 off where the `S`
/// terms' estimate said 6.4e-14.
#[inline]
fn ends_rounding(va: f64, vb: f64, damp: f64, g: impl Fn(f64) -> f64) -> f64 {
    let b = if vb.is_finite() && damp > 0.0 {
        damp * vb * g(vb)
    } else {
        0.0
    };
    2.25 * f64::EPSILON * (va * g(va) + b)
}

/// [`value_of`] where `|u_b| <= 1` (or, for an unbounded ray, `|u_a| <= 1`),
/// `u = H (v + i)`: there `S(u) = e^u E1(u)` is `E1` by its series times
/// `e^u = e^{H v} e^{i H}`, and the `e^{H v}` cancel against the kernel's
/// factors, so the value is
///
/// ```text
/// L_m = (sigma_s / (2 pi h)) e^{sigma_t (t_min - x_h)} Im[ e^{i H} (E1(u_b) - E1(u_a)) ],
/// E1(u_b) - E1(u_a) = -ln((v_b + i)/(v_a + i)) - H (v_b - v_a) Q[u_a, u_b],
/// ln((v_b + i)/(v_a + i)) = (1/2) ln1p((v_b - v_a)(v_b + v_a)/(1 + v_a^2)) + i atan2(v_a - v_b, 1 + v_a v_b)
/// ```
///
/// with `Q(u) = sum (-u)^k/(k k!)` and `Q[u_a, u_b]` its divided difference
/// ([`e1_series_divided_difference`]; `gamma` cancels, `H` cancels in the
/// ratio, and `u_b - u_a = H (v_b - v_a)` is real). One `exp`, one
/// `sin`/`cos`, one `ln1p` and one `atan2`, where two `e^z E1(z)` by the
/// series and the two factors take two `ln`, two `atan2`, two `sin`/`cos` and
/// four `exp`; and neither the logarithms' difference nor the sums'
/// difference, which cancel on a short segment, is formed as a difference.
/// The exponent cannot overflow: `sigma_t (t_min - x_h) = -sigma_t r(t_min) + H v_a <= 1`.
/// For an unbounded ray `E1(u_b) = 0` and `E1(u_a)` is [`e1`] (the same series).
///
/// Error estimate (absolute, as [`value`]'s): `4 eps` times the prefactor
/// times `|ln| + |H (v_b - v_a) Q[u_a, u_b]| + v_a/(1 + v_a^2) + v_b/(1 + v_b^2)`
/// (the unbounded ray: `|E1(u_a)| + v_a/(1 + v_a^2)`). The first two parts
/// are computed to a few ulps of their own size (the ratio's logarithm to a
/// few ulps of itself; the divided difference, led by its term `-1` with the
/// others falling by at least `k^2/(k+1)` in `|u|`, to a few ulps of itself),
/// and `Im[e^{i H} D]` is within a few ulps of `|D|`, which they bound. The
/// last two are the ends' own rounding (`v_a`, `v_b` within `4.5 u` each, from
/// [`var_at`](crate::frame::var_at)), which moves the integral by at most `4.5 u v e^{-H v}/(1 + v^2)`
/// at each end: on a short segment far from the light that, not the formula,
/// limits the accuracy (`v_b - v_a` is known only to `4.5 u (v_a + v_b)`;
/// the Ei form's cancellation estimate, much larger, covered it).
fn series_value(k: &Ends) -> (f64, f64) {
    let (va, vb, h) = (k.va, k.vb, k.big_h);
    let (sh, ch) = math::sin_cos(h);
    // d = E1(u_b) - E1(u_a)
    let (dd, dsize) = e1_difference(va, vb, h, 1.0);
    let d = -dd;
    let size = if vb.is_finite() {
        dsize + va / (1.0 + va * va) + vb / (1.0 + vb * vb)
    } else {
        dsize + va / (1.0 + va * va)
    };
    let m = sh * d.re + ch * d.im;
    let scale = k.pre * FRAC_1_4PI * math::exp(k.log_shift);
    (scale * m, math::abs(scale) * 4.0 * f64::EPSILON * size)
}

/// `E1(u_a) - E1(u_b)`, `u = H (v + i s)`, inside the series disc (`|u_b| <=
/// 1`), and its size for the error estimates, for the three series forms:
/// `ln((v_b + i s)/(v_a + i s)) + H (v_b - v_a) Q[u_a, u_b]`, the ratio's
/// logarithm as `ln1p` and one `atan2` and the series' divided difference
/// ([`e1_series_divided_difference`]; `Q(u_b) - Q(u_a) = (u_b - u_a) Q[u_a,
/// u_b]`, `u_b - u_a = H (v_b - v_a)` real), so nothing cancels between the
/// ends; for an unbounded ray `E1(u_a)` ([`e1`]).
#[inline]
fn e1_difference(va: f64, vb: f64, h: f64, s: f64) -> (C, f64) {
    let ua = C::new(h * va, h * s);
    if vb.is_finite() {
        let s2 = s * s;
        let ub = C::new(h * vb, h * s);
        let ln_re = 0.5 * math::ln_1p((vb - va) * (vb + va) / (va * va + s2));
        let ln_im = math::atan2(s * (va - vb), va * vb + s2);
        let dq = e1_series_divided_difference(ua, ub) * (h * (vb - va));
        (C::new(ln_re, ln_im) + dq, math::abs(ln_re) + math::abs(ln_im) + l1(dq))
    } else {
        let e = e1(ua);
        (e, l1(e))
    }
}

/// `3 / (8 pi)`: Rayleigh's `f / (1 + v^2) = (3/(16 pi)) (1 + mu^2) / (1 + v^2)
/// = (3/(8 pi)) R(v)`.
const FRAC_3_8PI: f64 = 3.0 / (8.0 * core::f64::consts::PI);

/// Rayleigh's closed form outside the series disc (the analogue of
/// [`ei_value`]). With `mu = (1 - v^2)/(1 + v^2)` (the contract's scattering
/// cosine in `v`, either half), `1 + mu^2 = 2 (1 + v^4)/(1 + v^2)^2`, so the
/// integrand is `(3/(8 pi)) R(v)` times the kernel, `R(v) = (1 + v^4)/(1 +
/// v^2)^3 = 1/(1+v^2) - 2/(1+v^2)^2 + 2/(1+v^2)^3`, and by partial fractions at
/// `v = -i`
///
/// ```text
/// R(v) = 2 Re[ c_1/(v + i) + c_2/(v + i)^2 + c_3/(v + i)^3 ],  c_1 = 3i/8, c_2 = 1/8, c_3 = -i/4,
/// Int_v^inf e^{-H (t - v)} (t + i)^{-n} dt = (v + i)^{1-n} S_n(H (v + i)),  S_n(u) = e^u E_n(u),
/// ```
///
/// so `Int_{v_a}^{v_b} e^{-H (v - v_a)} R dv = T(v_a) - e^{-H (v_b - v_a)} T(v_b)`,
/// `T(v) = 2 Re sum_n c_n (v + i)^{1-n} S_n(H (v + i))` ([`crate::special::e123_scaled`]: one
/// continued fraction, or one `E1` and two recurrence steps, an end).
/// The far end is skipped as [`ei_value`]'s (`|S_n(u)| <= 1/Re u`, `|(v +
/// i)^{1-n}| <= 1`: `|T(v_b)| <= 1.5 / (H v_b)`). Error: the ends' `S_n`
/// bounds and `4 eps` of each term's size, times the prefactor; the
/// cancellation between the ends (a short segment far from the light)
/// shows in it as in the isotropic form's.
#[inline]
fn rayleigh_ei_value(k: &Ends, level: Truncation) -> (f64, f64) {
    // R = (1 + v^4)/(1 + v^2)^3 = (1 - 2 (v/q)^2)/q, finite for every v
    let r = |v: f64| {
        let q = 1.0 + v * v;
        let x = v / q;
        (1.0 - 2.0 * x * x) / q
    };
    rational_ei_value(k, level, 1.0, [0.375, 0.125, 0.25], FRAC_3_8PI, r)
}

/// The `S_n` form of the closed forms with poles at `+- i s` (Rayleigh's and
/// Schlick's): `T(v) = 2 Re[i a_1 S_1(u) + a_2 w S_2(u) - i a_3 w^2 S_3(u)]`
/// at each end, `u = H (v + i s)`, `w = 1/(v + i s)` (so `c_1 = i a_1`, `c_2 =
/// a_2`, `c_3 = -i a_3`), the value `pre pref e^{-sigma_t r(t_min)} (T(v_a) -
/// e^{-H (v_b - v_a)} T(v_b))`. The far end is skipped where its bound `2 (|a_1| +
/// |a_2|/s + |a_3|/s^2) e^{-H (v_b - v_a)}/(H v_b)` (`|S_n(u)| <= 1/Re u`, `|w|
/// <= 1/s`) is below `2^-56 |T(v_a)|`. Error: the `S_n` bounds through the
/// coefficients, `8 eps` of each term's size, and the ends' own rounding
/// ([`ends_rounding`] with `g`, the integrand without the kernel in `T`'s units).
#[inline]
fn rational_ei_value(
    k: &Ends,
    level: Truncation,
    s: f64,
    a: [f64; 3],
    pref: f64,
    g: impl Fn(f64) -> f64,
) -> (f64, f64) {
    let (va, vb, h) = (k.va, k.vb, k.big_h);
    let end = |v: f64| -> (f64, f64) {
        let (sn, e) = e123_scaled_to(C::new(h * v, h * s), level);
        let w = C::new(v, s).inv();
        let (ws, w2s) = (w * sn[1], w * w * sn[2]);
        let t = 2.0 * (-a[0] * sn[0].im + a[1] * ws.re + a[2] * w2s.im);
        let aw = l1(w);
        let (a1, a2) = (math::abs(a[1]), math::abs(a[2]));
        let size = a[0] * l1(sn[0]) + a1 * l1(ws) + a2 * l1(w2s);
        let err = 2.0 * (a[0] * e[0] + a1 * aw * e[1] + a2 * aw * aw * e[2]) + 8.0 * f64::EPSILON * size;
        (t, err)
    };
    let (ta, ea) = end(va);
    let (tb, eb, damp) = if vb.is_finite() {
        let damp = math::exp_flush(-h * (vb - va));
        let far = 2.0 * (a[0] + math::abs(a[1]) / s + math::abs(a[2]) / (s * s));
        if far * damp <= f64::EPSILON * (1.0 / 16.0) * math::abs(ta) * (h * vb) {
            (0.0, 0.0, damp)
        } else {
            let (t, e) = end(vb);
            (damp * t, damp * e, damp)
        }
    } else {
        (0.0, 0.0, 0.0)
    };
    let scale = k.pre * pref * math::exp(k.log_shift - h * va);
    let ends = ends_rounding(va, vb, damp, g);
    (scale * (ta - tb), math::abs(scale) * (ea + eb + ends))
}

/// Rayleigh's closed form in the series disc (`|u_b| <= 1`, or `|u_a| <= 1`
/// for an unbounded ray; the analogue of [`series_value`]). `E_2` and `E_3`
/// by `n E_{n+1}(u) = e^{-u} - u E_n(u)` turn [`rayleigh_ei_value`]'s sum
/// into `A E_1(u) + e^{-u} E(v)` at each end, `A = c_1 - c_2 H + c_3 H^2/2`,
/// `E(v) = c_2/(v + i) + c_3 (1 - u)/(2 (v + i)^2)`, so that
///
/// ```text
/// L_m = pre (3/(8 pi)) e^{sigma_t (t_min - x_h)} [ 2 Re(e^{i H} A (E1(u_a) - E1(u_b)))
///       + e^{-H v_a} P(v_a) - e^{-H v_b} P(v_b) ],
/// P(v) = 2 Re E(v) = v (v^2 - 1) / (4 (1 + v^2)^2) + H / (4 (1 + v^2)),
/// ```
///
/// with the difference of the two `E1` as in [`series_value`] (the ratio's
/// logarithm and the divided difference of the series: no cancellation
/// between the ends in it) and `P` elementary. Error estimate (absolute):
/// `8 eps` times the prefactor times the parts' sizes, plus the ends' own
/// rounding as in [`series_value`]. On a short segment neither part is a
/// difference of the ends' values: `P(v_a) - P(v_b)` by its divided
/// difference and `e^{-H (v_b - v_a)}` through `expm1` (the test
/// `rational_series_forms_agree_with_the_ei_forms`: segments of relative
/// length 1e-12 to 1e-6 within 7.4e-16 of Simpson's rule; 4.5e-8 when the two
/// `P` were subtracted).
fn rayleigh_series_value(k: &Ends) -> (f64, f64) {
    let (va, vb, h) = (k.va, k.vb, k.big_h);
    let (sh, ch) = math::sin_cos(h);
    // D = E1(u_a) - E1(u_b)
    let (d, dsize) = e1_difference(va, vb, h, 1.0);
    let a = C::new(-0.125 * h, 0.375 - 0.125 * h * h);
    let ad = a * d;
    // Re(e^{iH} A D)
    let m1 = ch * ad.re - sh * ad.im;
    let p = |v: f64| -> (f64, f64) {
        let q = 1.0 + v * v;
        // v (v^2 - 1)/(4 q^2) as (v/q)(1 - 2/q)/4: no overflow for a large v
        let r1 = 0.25 * (v / q) * (1.0 - 2.0 / q);
        let r2 = h / (4.0 * q);
        (r1 + r2, math::abs(r1) + r2)
    };
    let (pa, pa_size) = p(va);
    // e^{H v_a} (e^{-H v_a} P(v_a) - e^{-H v_b} P(v_b)) = (P(v_a) - P(v_b)) - P(v_b) expm1(-H (v_b - v_a)),
    // P(v_a) - P(v_b) by its divided difference (no cancellation on a short
    // segment): with q = 1 + v^2, (v_a^3 - v_a)/q_a^2 - (v_b^3 - v_b)/q_b^2 =
    // (v_a - v_b) N / (q_a q_b)^2, N = -(v_a v_b + 1)((v_a - 1)(v_b - 1) - 2)((v_a + 1)(v_b + 1) - 2),
    // and 1/q_a - 1/q_b = (v_b - v_a)(v_b + v_a)/(q_a q_b)
    let (dp, dp_size) = if vb.is_finite() {
        let (qa, qb) = (1.0 + va * va, 1.0 + vb * vb);
        let f1 = va * vb + 1.0;
        let f2 = (va - 1.0) * (vb - 1.0) - 2.0;
        let f3 = (va + 1.0) * (vb + 1.0) - 2.0;
        // (the products f1 f2 f3 and (q_a q_b)^2 as ratios: v_b <= 1e150 keeps
        // each factor finite, the products would overflow)
        let t1 = -(f1 / qa) * (f2 / qb) * ((f3 / qa) / qb);
        let t2 = h * ((va + vb) / qa) / qb;
        let diff = 0.25 * (va - vb) * (t1 - t2);
        let (pb, pb_size) = p(vb);
        let em = math::exp_m1(-h * (vb - va));
        let tail = -pb * em;
        let t1_size = (f1 / qa) * ((math::abs(f2) + 2.0) / qb) * (((math::abs(f3) + 2.0) / qa) / qb);
        let size = 0.25 * (vb - va) * (t1_size + t2) + math::abs(tail) + pb_size;
        (diff + tail, size)
    } else {
        (pa, pa_size)
    };
    let m = 2.0 * m1 + math::exp(-h * va) * dp;
    let size =
        2.0 * l1(a) * dsize + dp_size + va / (1.0 + va * va) + if vb.is_finite() { vb / (1.0 + vb * vb) } else { 0.0 };
    let scale = k.pre * FRAC_3_8PI * math::exp(k.log_shift);
    (scale * m, math::abs(scale) * 8.0 * f64::EPSILON * size)
}

/// Schlick's closed form outside the series disc of `u = H (v + i s)`. With
/// `mu = (1 - v^2)/(1 + v^2)`, `1 - k mu = (1 + k)(v^2 + s^2)/(1 + v^2)`, `s^2 =
/// (1 - k)/(1 + k)`, so `f / (1 + v^2) = (1/(4 pi)) s^2 (1 + v^2)/(v^2 + s^2)^2`,
/// and by partial fractions at `v = -i s`
///
/// ```text
/// s^2 (1 + v^2)/(v^2 + s^2)^2 = 2 Re[ b_1/(v + i s) + b_2/(v + i s)^2 ],  b_1 = i (1 + s^2)/(4 s), b_2 = (s^2 - 1)/4,
/// ```
///
/// (`k = 0`: `s = 1`, `b_1 = i/2`, `b_2 = 0`, the isotropic form), each term
/// integrated as in [`rayleigh_ei_value`]: `T(v) = 2 Re[b_1 S_1(u) + b_2 (v +
/// i s)^{-1} S_2(u)]` at each end, `u = H (v + i s)`. The far end is skipped
/// where `2 (|b_1| + |b_2|/s) e^{-H (v_b - v_a)}/(H v_b)` (its bound) is below
/// `2^-56 |T(v_a)|`. Near `k = +-1` the two terms are larger than their sum
/// (by about `1/s^2` or `s^2` where `v` is far from `s`): the estimate, `8 eps`
/// of each term's size plus the `S_n` bounds, says so and `auto` falls back.
#[inline]
fn schlick_ei_value(k: &Ends, s: f64, level: Truncation) -> (f64, f64) {
    let b1 = 0.25 * (1.0 + s * s) / s; // b_1 = i b1
    let b2 = 0.25 * (s * s - 1.0);
    // s^2 (1 + v^2)/(v^2 + s^2)^2 = s^2 (1 + (1 - s^2)/d)/d, finite for every v
    let g = |v: f64| {
        let d = v * v + s * s;
        s * s * (1.0 + (1.0 - s * s) / d) / d
    };
    rational_ei_value(k, level, s, [b1, b2, 0.0], FRAC_1_4PI, g)
}

/// Schlick's closed form in the series disc (`H |v_b + i s| <= 1`, or
/// `H |v_a + i s| <= 1` for an unbounded ray), as [`rayleigh_series_value`]:
/// `E_2 = e^{-u} - u E_1` turns each end's sum into `A E_1(u) + e^{-u} b_2/(v + i s)`,
/// `A = b_1 - b_2 H`, so
///
/// ```text
/// L_m = pre (1/(4 pi)) e^{sigma_t (t_min - x_h)} [ 2 Re(e^{i H s} A (E1(u_a) - E1(u_b)))
///       + e^{-H v_a} P(v_a) - e^{-H v_b} P(v_b) ],   P(v) = 2 b_2 v/(v^2 + s^2),
/// ```
///
/// the `E1` difference by the ratio's logarithm `ln((v_b + i s)/(v_a + i s))`
/// and the series' divided difference, `P(v_a) - P(v_b) = 2 b_2 (v_a - v_b)(s^2 -
/// v_a v_b)/((v_a^2 + s^2)(v_b^2 + s^2))` and `expm1`: no difference of the
/// ends' values on a short segment. Error estimate as [`rayleigh_series_value`]'s.
fn schlick_series_value(k: &Ends, s: f64) -> (f64, f64) {
    let (va, vb, h) = (k.va, k.vb, k.big_h);
    let (sh, ch) = math::sin_cos(h * s);
    let s2 = s * s;
    let b1 = 0.25 * (1.0 + s2) / s;
    let b2 = 0.25 * (s2 - 1.0);
    let (d, dsize) = e1_difference(va, vb, h, s);
    let a = C::new(-b2 * h, b1);
    let ad = a * d;
    let m1 = ch * ad.re - sh * ad.im;
    let (qa, pa) = (va * va + s2, 2.0 * b2 * va / (va * va + s2));
    let (dp, dp_size) = if vb.is_finite() {
        let qb = vb * vb + s2;
        let diff = 2.0 * b2 * ((va - vb) / qa) * ((s2 - va * vb) / qb);
        let pb = 2.0 * b2 * vb / qb;
        let tail = -pb * math::exp_m1(-h * (vb - va));
        let size = 2.0 * math::abs(b2) * ((vb - va) / qa) * ((s2 + va * vb) / qb) + math::abs(tail) + math::abs(pb);
        (diff + tail, size)
    } else {
        (pa, math::abs(pa))
    };
    let m = 2.0 * m1 + math::exp(-h * va) * dp;
    // the ends' own rounding: v s^2 (1 + v^2)/(v^2 + s^2)^2 at each end
    let g = |v: f64, q: f64| v * s2 * (1.0 + (1.0 - s2) / q) / q;
    let size = 2.0 * l1(a) * dsize + dp_size + g(va, qa) + if vb.is_finite() { g(vb, vb * vb + s2) } else { 0.0 };
    let scale = k.pre * FRAC_1_4PI * math::exp(k.log_shift);
    (scale * m, math::abs(scale) * 8.0 * f64::EPSILON * size)
}

/// `|Re z| + |Im z|`, within `[|z|, sqrt(2) |z|]`: the error estimates' size of a complex number.
#[inline(always)]
fn l1(z: C) -> f64 {
    math::abs(z.re) + math::abs(z.im)
}

/// The `closed_form` method on a frame; `Unsupported` unless [`applies`].
pub fn evaluate(f: &Frame) -> Result<Estimate, EvalError> {
    if !applies(f) {
        return Err(EvalError::Unsupported {
            method: "closed_form",
            reason: "exact only for a point light in an isotropic, Rayleigh or Schlick medium; use auto or adaptive",
        });
    }
    let (v, err) = value(f);
    Ok(Estimate::new(v, Method::ClosedForm, Work::ei(2), err))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::Geometry;
    use crate::phase::Phase;

    /// SplitMix64, for reproducible draws.
    fn next(state: &mut u64) -> f64 {
        *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = *state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// `Ends::new` (no frame) gives the numbers of `Ends::of` on the frame
    /// with the plain root for `h` (`H`, `log_shift`, `pre` bit for bit, the
    /// ends within 8 u, the values within their estimates), and `None`
    /// exactly where that frame is degenerate: lights on both sides of the foot, behind the
    /// origin, near the line (down to 1e-12 of the distance), unbounded and
    /// finite segments, thin and thick media.
    #[test]
    fn direct_ends_equal_the_frames() {
        let mut s = 17u64;
        let mut frames = 0;
        let mut worst_end = 0.0f64;
        for k in 0..4000 {
            let mut r = || next(&mut s);
            let o = [r() * 10.0 - 5.0, r() * 10.0 - 5.0, r() * 10.0 - 5.0];
            let d = [r() - 0.5, r() - 0.5, r() - 0.5];
            let t_min = if k % 4 == 0 { 0.0 } else { r() * 3.0 };
            let t_max = match k % 3 {
                0 => f64::INFINITY,
                1 => t_min,
                _ => t_min + r() * 20.0,
            };
            let Ok(ray) = Ray::new(o, d, t_min, t_max) else {
                continue;
            };
            let along = r() * 30.0 - 10.0;
            let off = 10f64.powf(-12.0 * r()) * if k % 7 == 0 { 0.0 } else { 1.0 };
            let p = ray.at(along);
            let l = [p[0] + off * d[1], p[1] - off * d[0], p[2] + off * 0.3];
            let light = Light::point(l).unwrap();
            let sigma_t = 10f64.powf(4.0 * r() - 3.0);
            let sigma_s = if k % 11 == 0 { 0.0 } else { sigma_t * r() };
            let medium = Medium::new(sigma_s, sigma_t, Phase::Isotropic).unwrap();
            let direct = Ends::new(&ray, &medium, &light, Kind::Isotropic);
            match Geometry::new_plain_h(&ray, &medium, &light) {
                Ok(Geometry::Frame(f)) => {
                    let want = Ends::of(&f);
                    let got = direct.expect("a frame, so Ends::new must answer");
                    for (a, b) in [
                        (got.big_h, want.big_h),
                        (got.log_shift, want.log_shift),
                        (got.pre, want.pre),
                    ] {
                        assert_eq!(a.to_bits(), b.to_bits(), "case {k}: {got:?} vs {want:?}");
                    }
                    // the ends within 8 u of the frame's (each within 4.5 u of the truth)
                    for (a, b) in [(got.va, want.va), (got.vb, want.vb)] {
                        assert!(
                            a == b || (a - b).abs() <= 8.0 * 1.12e-16 * b.abs(),
                            "case {k}: {got:?} vs {want:?}"
                        );
                        worst_end = worst_end.max(if a == b { 0.0 } else { (a - b).abs() / b.abs() });
                    }
                    // and the values within the two estimates (which cover the
                    // ends' rounding) and the kernel's amplification of it
                    let (v, e) = value_of(&got);
                    let (vf, ef) = value(&f);
                    let far = if got.vb.is_finite() { got.vb } else { got.va };
                    let amp = 1.0 + got.big_h * (got.va + far);
                    assert!(
                        (v - vf).abs() <= 2.0 * (e + ef) + 2e-15 * amp * vf.abs(),
                        "case {k}: {v} (+- {e}) vs {vf} (+- {ef})"
                    );
                    frames += 1;
                }
                _ => assert!(direct.is_none(), "case {k}: degenerate, yet {direct:?}"),
            }
        }
        assert!(frames > 1500, "only {frames} frames");
        println!("ends against the frame's: worst relative difference {worst_end:.2e}");
    }

    /// Inside the series disc the series form and the two `e^z E1(z)` agree
    /// within the sum of their error estimates, `v_a` from 1e-6 to 1e3, `H` up
    /// to the disc's edge, segments from `1e-12 v_a` long to unbounded; and on
    /// the short ones, where the Ei form cancels, the series form agrees with
    /// Simpson's rule to 1e-14.
    #[test]
    fn series_form_agrees_with_the_ei_form() {
        let mut s = 5u64;
        let (mut worst, mut worst_short) = (0.0f64, 0.0f64);
        for k in 0..3000 {
            let e = disc_ends(&mut || next(&mut s), k, Kind::Isotropic);
            let (vs, es) = series_value(&e);
            let (ve, ee) = ei_value(&e, Truncation::Full);
            assert!(
                (vs - ve).abs() <= es + ee,
                "case {k}: {e:?}: series {vs} (+- {es}) vs Ei {ve} (+- {ee})"
            );
            assert!(vs > 0.0, "case {k}: {e:?}: {vs}");
            if k % 4 == 1 {
                // a segment of relative length 1e-12 to 1e-6 (v_b - v_a exact,
                // by Sterbenz), where the Ei form loses up to 12 digits: Simpson's
                // rule is exact there to ~(v_b - v_a)^4 relative
                let mid = simpson(&e);
                let rel = (vs - mid).abs() / mid;
                assert!(rel <= 1e-13, "case {k}: {e:?}: series {vs} vs Simpson {mid}: {rel:.2e}");
                worst_short = worst_short.max(rel);
            } else if ee <= 1e-14 * ve {
                worst = worst.max((vs - ve).abs() / vs);
            }
        }
        println!(
            "series vs Ei form where the Ei form's estimate is below 1e-14: worst relative difference {worst:.2e}; \
             short segments against Simpson's rule: {worst_short:.2e}"
        );
        assert!(worst <= 1e-14);
    }

    /// Ends inside the series disc of `kind` from the uniform draws `r`, by
    /// `case % 4`: unbounded, a segment of relative length 1e-12 to 1e-6
    /// (`v_b - v_a` exact, by Sterbenz), or one from 1e-3 to 1e3 long; `v_a`
    /// from 1e-6 to 1e3, `H` up to the disc's edge `1/|v + i s|`.
    fn disc_ends(r: &mut impl FnMut() -> f64, case: usize, kind: Kind) -> Ends {
        let ps = kind.pole();
        let va = 10f64.powf(9.0 * r() - 6.0);
        let vb = match case % 4 {
            0 => f64::INFINITY,
            1 => va * (1.0 + 10f64.powf(-6.0 - 6.0 * r())),
            _ => va + 10f64.powf(6.0 * r() - 3.0),
        };
        let edge = if vb.is_finite() { vb } else { va };
        let big_h = 10f64.powf(-6.0 * r()) / (edge * edge + ps * ps).sqrt();
        Ends {
            big_h,
            va,
            vb,
            log_shift: -r(),
            pre: 1.0,
            kind,
        }
    }

    /// Simpson's rule for the closed form's value on `e`'s finite ends (`pre`
    /// 1): exact to ~`(v_b - v_a)^4` relative on the short segments, where
    /// the Ei forms cancel.
    fn simpson(e: &Ends) -> f64 {
        let g = |v: f64| math::exp(-e.big_h * v) * rational(e.kind, v);
        let vm = 0.5 * (e.va + e.vb);
        math::exp(e.log_shift) * (e.vb - e.va) / 6.0 * (g(e.va) + 4.0 * g(vm) + g(e.vb))
    }

    /// The integrand of a kind's closed form in `v` without the kernel and the
    /// prefactor's exponential: `f / (1 + v^2)`.
    fn rational(kind: Kind, v: f64) -> f64 {
        let q = 1.0 + v * v;
        match kind {
            Kind::Isotropic => FRAC_1_4PI / q,
            Kind::Rayleigh => FRAC_3_8PI * (1.0 + v * v * v * v) / (q * q * q),
            Kind::Schlick { s } => {
                let d = v * v + s * s;
                FRAC_1_4PI * s * s * q / (d * d)
            }
        }
    }

    /// Rayleigh's and Schlick's (`k` from -0.9 to 0.95) two forms agree inside
    /// the series disc within the sum of their estimates (the draws of
    /// [`series_form_agrees_with_the_ei_form`]), and on the short segments,
    /// where the `S_n` form cancels, the series form agrees with Simpson's
    /// rule on `e^{-H v} f/(1 + v^2)` to 1e-13.
    #[test]
    fn rational_series_forms_agree_with_the_ei_forms() {
        let mut s = 7u64;
        let (mut worst, mut worst_short) = (0.0f64, 0.0f64);
        let kinds = [-0.9f64, -0.5, 0.3, 0.7, 0.95].map(|k| Kind::Schlick {
            s: ((1.0 - k) / (1.0 + k)).sqrt(),
        });
        for k in 0..6000 {
            let kind = if k % 2 == 0 { Kind::Rayleigh } else { kinds[(k / 2) % 5] };
            let e = disc_ends(&mut || next(&mut s), k / 2, kind);
            let ((vs, es), (ve, ee)) = match kind {
                Kind::Schlick { s } => (schlick_series_value(&e, s), schlick_ei_value(&e, s, Truncation::Full)),
                _ => (rayleigh_series_value(&e), rayleigh_ei_value(&e, Truncation::Full)),
            };
            assert!(
                (vs - ve).abs() <= es + ee,
                "case {k}: {e:?}: series {vs} (+- {es}) vs S_n {ve} (+- {ee})"
            );
            assert!(vs > 0.0, "case {k}: {e:?}: {vs}");
            if (k / 2) % 4 == 1 {
                let mid = simpson(&e);
                let rel = (vs - mid).abs() / mid;
                assert!(rel <= 1e-13, "case {k}: {e:?}: series {vs} vs Simpson {mid}: {rel:.2e}");
                worst_short = worst_short.max(rel);
            } else if ee <= 1e-14 * ve {
                worst = worst.max((vs - ve).abs() / vs);
            }
        }
        println!(
            "Rayleigh and Schlick series vs S_n forms where the latter's estimate is below 1e-14: worst relative \
             difference {worst:.2e}; short segments against Simpson's rule: {worst_short:.2e}"
        );
        assert!(worst <= 1e-14);
    }

    /// Rayleigh's and Schlick's (`k` from -0.95 to 0.95) closed forms (both
    /// forms each, through [`value`]) against the reference quadrature on random frames: lights on both sides of the foot,
    /// near the line and far from it, finite and unbounded segments, `sigma_t`
    /// from 1e-4 to 1e2 (`H` from about 1e-6 to 1e3). The difference within the
    /// closed form's estimate plus the reference's own `1e-11` (and `1e-300`:
    /// a value far below the normal range, as in the stress tests); where the
    /// estimate is below `1e-14` of the value, the worst difference is printed.
    #[test]
    fn rational_kinds_match_the_reference_quadrature() {
        let mut s = 23u64;
        let (mut n, mut n_disc, mut worst) = (0, 0, 0.0f64);
        for k in 0..1600 {
            let mut r = || next(&mut s);
            let o = [r() * 10.0 - 5.0, r() * 10.0 - 5.0, r() * 10.0 - 5.0];
            let d = [r() - 0.5, r() - 0.5, r() - 0.5];
            let t_min = if k % 3 == 0 { 0.0 } else { r() * 3.0 };
            let t_max = if k % 2 == 0 {
                f64::INFINITY
            } else {
                t_min + 10f64.powf(3.0 * r() - 1.0)
            };
            let Ok(ray) = Ray::new(o, d, t_min, t_max) else {
                continue;
            };
            let p = ray.at(r() * 30.0 - 10.0);
            let off = 10f64.powf(2.0 * r() - 2.0);
            let light = Light::point([p[0] + off * d[1], p[1] - off * d[0], p[2] + off * 0.3]).unwrap();
            let sigma_t = 10f64.powf(6.0 * r() - 4.0);
            let phase = if k % 2 == 0 {
                Phase::Rayleigh
            } else {
                Phase::Schlick { k: 1.9 * r() - 0.95 }
            };
            let medium = Medium::new(sigma_t * r(), sigma_t, phase).unwrap();
            let Ok(Geometry::Frame(f)) = Geometry::new(&ray, &medium, &light) else {
                continue;
            };
            assert!(applies(&f));
            let k_ends = Ends::of(&f);
            let rb = if k_ends.vb.is_finite() { k_ends.vb } else { k_ends.va };
            let ps = k_ends.kind.pole();
            if k_ends.big_h * k_ends.big_h * (rb * rb + ps * ps) <= 1.0 {
                n_disc += 1;
            }
            let (v, e) = value(&f);
            let want = crate::eval::reference::evaluate(&f).value;
            assert!(
                (v - want).abs() <= e + 1e-11 * want.abs() + 1e-300,
                "case {k}: {k_ends:?}: closed {v} (+- {e:.2e}) vs reference {want}"
            );
            if e <= 1e-14 * v.abs() && want > 1e-290 {
                worst = worst.max((v - want).abs() / want);
            }
            n += 1;
        }
        println!("Rayleigh and Schlick closed forms vs reference on {n} frames ({n_disc} in the series disc): worst relative difference {worst:.2e}");
        assert!(n > 1200 && n_disc > 60, "{n} frames, {n_disc} in the disc");
    }

    /// Extreme ends (`v` up to `f64::MAX`, `H` down to 1e-300, in and out of
    /// the series disc) give a finite value and a finite estimate for every
    /// kind (products such as `v^4` or `(q_a q_b)^2` are formed as ratios).
    #[test]
    fn extreme_ends_stay_finite() {
        let kinds = [
            Kind::Isotropic,
            Kind::Rayleigh,
            Kind::Schlick { s: 0.0071 },
            Kind::Schlick { s: 0.5 },
            Kind::Schlick { s: 141.0 },
        ];
        for kind in kinds {
            for va in [1e-300, 1e-8, 0.5, 1e20, 1e100, 1e149, 1e200, f64::MAX] {
                for vb in [va * 1.5, va * 1e10, f64::INFINITY] {
                    for big_h in [1e-300, 1e-200, 1e-160, 1e-20, 1e-3, 10.0, 1e3] {
                        let e = Ends {
                            big_h,
                            va,
                            vb: if vb.is_nan() { f64::INFINITY } else { vb },
                            log_shift: 0.0,
                            pre: 1.0,
                            kind,
                        };
                        let (v, err) = value_of(&e);
                        assert!(v.is_finite() && err.is_finite() && err >= 0.0, "{e:?}: {v} +- {err}");
                    }
                }
            }
        }
    }
}
