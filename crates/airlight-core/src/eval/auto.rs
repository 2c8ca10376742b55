//! `auto`: for each query, the cheapest evaluator that meets the tolerance.
//!
//! 1. Nothing to integrate (a ray that misses a spotlight's cone): the
//!    adaptive method's kink split finds only dark pieces and does no work.
//! 2. A point light in an isotropic medium: the closed form (two complex Ei
//!    evaluations), exact but for rounding, unless its own rounding estimate
//!    (the two Ei terms cancel on a short or distant segment) exceeds a tenth
//!    of the tolerance (then 3).
//! 3. Everything else: `adaptive` with the number of Taylor terms chosen
//!    from the tolerance ([`adaptive::default_terms`]); if that ends with an
//!    error estimate above 10x the tolerance (out of pieces) or a non-finite
//!    number, the `reference` quadrature.

use crate::eval::closed_form;
use crate::math;
use crate::eval::{adaptive, Estimate};
use crate::frame::Frame;

pub fn evaluate(f: &Frame, tolerance: f64) -> Estimate {
    if closed_form::applies(f) {
        let (v, err) = closed_form::value(f);
        if err <= 0.1 * tolerance * math::abs(v) {
            return Estimate::new(v, "closed_form", 2, err);
        }
    }
    let e = adaptive::evaluate(f, tolerance, 0);
    if e.value.is_finite() && e.error_estimate.is_finite() && e.error_estimate <= 10.0 * tolerance * math::abs(e.value) {
        return e;
    }
    // the adaptive method ran out of pieces or met a non-finite number: the
    // reference quadrature answers instead (never seen on the stress tests
    // since their fixes; kept so that auto cannot return a wrong number quietly)
    let r = crate::eval::reference::evaluate(f);
    Estimate { work: r.work + e.work, ..r }
}
