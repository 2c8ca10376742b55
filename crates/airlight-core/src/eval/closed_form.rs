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
//! Error: a few ulps of the two `e^z E1(z)` values, amplified by the
//! cancellation between them when the segment is short or far from the light
//! (the difference of the two is then much smaller than each): the estimate
//! `4 eps (|S_a| + |S_b|) / |S_b - S_a|` is returned as `error_estimate`, and
//! `auto` uses the adaptive method where it exceeds a tenth of the tolerance.

use crate::error::EvalError;
use crate::eval::{Estimate, Method, Work};
use crate::frame::Frame;
use crate::light::Profile;
use crate::math::{self, FRAC_1_4PI};
use crate::special::e1_scaled_c;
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
    matches!(f.profile, Profile::Uniform) && f.phase.is_isotropic()
}

/// The closed-form value and an estimate of its rounding error (absolute),
/// without checking [`applies`]. The two `e^z E1(z)` values carry a few ulps
/// of their own size; their difference can be much smaller (a short segment,
/// or one far from the light), so the estimate is
/// `4 eps (|S_a| + |S_b|) / |S_b - S_a|` relative, formed as the absolute
/// `4 eps (|S_a| + |S_b|)` times the prefactor, so that a complete
/// cancellation (`S_b = S_a` in f64: a segment very short or very far from
/// the light) reports that error on a value of 0, not `0 * inf = NaN`
/// (the stress test's "known failure A" on the closed form).
pub(crate) fn value(f: &Frame) -> (f64, f64) {
    let (va, vb) = v_range(f);
    let h = f.big_h;
    let wa = e1_scaled_c(C::new(h * va, h));
    let wb = if vb.is_finite() {
        e1_scaled_c(C::new(h * vb, h)) * math::exp(-h * (vb - va))
    } else {
        C::new(0.0, 0.0)
    };
    let m0 = (wb - wa).im;
    let log_front = f.log_shift - h * va; // = -sigma_t r(t_min)
    let scale = f.pre * FRAC_1_4PI * math::exp(log_front);
    let v = scale * m0;
    // (|S| by the plain root: an estimate; within 2 u of hypot)
    let err = 4.0 * f64::EPSILON * (math::hypot_plain(wa.re, wa.im) + math::hypot_plain(wb.re, wb.im));
    (v, math::abs(scale) * err)
}

/// The `closed_form` method on a frame; `Unsupported` unless [`applies`].
pub fn evaluate(f: &Frame) -> Result<Estimate, EvalError> {
    if !applies(f) {
        return Err(EvalError::Unsupported {
            method: "closed_form",
            reason: "exact only for a point light in an isotropic medium; use auto or adaptive",
        });
    }
    let (v, err) = value(f);
    Ok(Estimate::new(v, Method::ClosedForm, Work::ei(2), err))
}
