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
//! cancellation between them when the segment is short compared with its
//! distance to the light (`(v_b - v_a) / v_a` small): the relative error is
//! about `1e-16 v_a / (v_b - v_a)`. `auto` uses the adaptive method there.

use crate::error::EvalError;
use crate::eval::Estimate;
use crate::frame::Frame;
use crate::light::Profile;
use crate::math::{self, FRAC_1_4PI};
use crate::moments::rational_m0_m1_ei;

/// `(v_a, v_b)`: the first reformulation's variable at `t_min` and `t_max`.
pub(crate) fn v_range(f: &Frame) -> (f64, f64) {
    let v = |t: f64, end: bool| -> f64 {
        if t.is_infinite() {
            return f64::INFINITY;
        }
        let dt = t - f.x_h;
        let x = crate::frame::var_at(f.h, dt);
        if dt <= 0.0 {
            x
        } else if x == 0.0 {
            if end {
                f64::INFINITY
            } else {
                f64::MAX
            }
        } else {
            1.0 / x
        }
    };
    (v(f.t_min, false), v(f.t_max, true))
}

/// True when the closed form is exact for this frame.
pub fn applies(f: &Frame) -> bool {
    matches!(f.profile, Profile::Uniform) && f.phase.is_isotropic()
}

/// The closed-form value, without checking [`applies`].
pub(crate) fn value(f: &Frame) -> f64 {
    let (va, vb) = v_range(f);
    let (m0, _) = rational_m0_m1_ei(f.big_h, va, vb);
    let log_front = f.log_shift - f.big_h * va; // = -sigma_t r(t_min)
    f.pre * FRAC_1_4PI * math::exp(log_front) * m0
}

pub fn evaluate(f: &Frame) -> Result<Estimate, EvalError> {
    if !applies(f) {
        return Err(EvalError::Unsupported {
            method: "closed_form",
            reason: "exact only for a point light in an isotropic medium; use auto or adaptive",
        });
    }
    Ok(Estimate::new(value(f), "closed_form", 2, 0.0))
}
