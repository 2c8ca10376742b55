//! `auto`: for each query, the cheapest evaluator that meets the tolerance.
//!
//! 1. Nothing to integrate (a ray that misses a spotlight's cone): the
//!    adaptive method's kink split finds only dark pieces and does no work.
//! 2. A point light in an isotropic medium: the closed form (two complex Ei
//!    evaluations), exact, unless the segment is so short compared with its
//!    distance to the light that the two Ei terms cancel (then 3).
//! 3. Everything else: `adaptive` with the number of Taylor terms chosen
//!    from the tolerance ([`adaptive::default_terms`]).

use crate::eval::closed_form::{self, v_range};
use crate::eval::{adaptive, Estimate};
use crate::frame::Frame;

pub fn evaluate(f: &Frame, tolerance: f64) -> Estimate {
    if closed_form::applies(f) {
        let (va, vb) = v_range(f);
        // relative rounding of the closed form ~ 1e-16 va / (vb - va)
        if (vb - va) > 1e-6 * va {
            let mut e = Estimate::new(closed_form::value(f), "closed_form", 2, 0.0);
            e.method = "closed_form";
            return e;
        }
    }
    adaptive::evaluate(f, tolerance, 0)
}
