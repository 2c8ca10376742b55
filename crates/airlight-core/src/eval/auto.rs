//! `auto`: for each query, the cheapest evaluator that meets the tolerance.
//!
//! 1. Nothing to integrate (a ray that misses a spotlight's cone): the
//!    adaptive method's kink split finds only dark pieces and does no work.
//! 2. A point light in an isotropic, a Rayleigh or a Schlick medium: the
//!    closed form (two complex Ei evaluations; Rayleigh and Schlick: `E_1` to
//!    `E_3` at each end, one continued fraction or one `E1` and two recurrence
//!    steps), exact but for rounding, unless its own rounding estimate
//!    (the two Ei terms cancel on a short or distant segment) exceeds a tenth
//!    of the tolerance (then 3). The forms' `e^z E1(z)` (Rayleigh and
//!    Schlick: `e^z E3(z)`) are truncated at a millionth of the tolerance
//!    where their continued fraction serves (`special::e1_scaled_to`,
//!    `e123_scaled_to`: 1e-9 from tolerance 1e-3,
//!    1e-12 from 1e-6; at `|z| = 10`, 8 to 10 and 12 to 15 terms where the
//!    full table takes 20 to 26), the truncation's bound in the estimate,
//!    and recomputed in full where that estimate is too large (`closed_ends`).
//! 3. Everything else: the adaptive method's kink split, each kink-free
//!    interval first clipped to where the kernel matters (`eval/cut.rs`: in a
//!    thick medium the tail where `e^{log_shift - H v}` has fallen below a
//!    level set from the tolerance is dropped, with a rigorous bound of what
//!    is dropped, at most a quarter of the tolerance of the computed total,
//!    checked a posteriori, else the evaluation is redone uncut; the bound is
//!    added to the error estimate); then, by a cost
//!    model with a-priori error bounds (`eval/bound.rs`): each kink-free
//!    piece with a constant profile (point light, inside a cone's inner
//!    angle), a cone's falloff or a `cos^e` profile whose Bernstein-ellipse
//!    bound (from the distance to the nearest singularity: the poles `+- i`
//!    and the phase's `+- i s`, a non-integer `cos^e`'s branch points, the
//!    kernel's and the profile's growth on the ellipse, `nu = 0`) says that a plain
//!    Gauss-Legendre rule of at most 64 nodes meets half the tolerance
//!    gets the fewest such nodes, and nothing else (no estimate
//!    computed and thrown away). Rigorous: the bound itself (for the
//!    integrand in exact arithmetic). Not rigorous, so checked a posteriori:
//!    the relative tolerance is measured against the rule's own value (a first
//!    size guess picks the nodes; if the value says more are needed, one
//!    retry, else the piece goes on below). A `nu` piece reaching `nu = 0`
//!    (an unbounded ray's far end) gets instead, where its bound allows at
//!    most degree 12, the product rule of `eval/product.rs`: `f / (1 + nu^2)`
//!    interpolated at Chebyshev points, the kernel `e^{-H/nu}` integrated
//!    exactly against it (real `E_n`), bounded by the same ellipse bound of
//!    `f / (1 + nu^2)` alone. The remaining pieces (tabulated
//!    profiles; bounds asking for more than 64 nodes or degree 12, e.g. a
//!    steep `cos^e` or a backward peak at `nu = 0`) keep the a-posteriori machinery:
//!    the adaptive method's pieces (graded
//!    mesh, error-driven bisection), each integrated by the analytic series
//!    where the kernel is steep over it (`H R > 2`) and by one Gauss-Kronrod
//!    7-15 panel where it is gentle and 15 plain evaluations are cheaper
//!    ([`adaptive::evaluate_hybrid`]; measured in docs/bench: at loose
//!    tolerances a baseline rule beat the series pieces in thin media),
//!    the bisection splitting only these pieces until all the pieces'
//!    claims together are within the tolerance (3/4 of it where a tail is
//!    cut; the Gauss pieces claim at most half of it); if that ends with an
//!    error estimate above 10x the tolerance (out of pieces) or a non-finite
//!    number, the `reference` quadrature.
//!
//! On a coloured RGB medium (`evaluate_planned_rgb`) the channels are
//! evaluated together: what does not depend on `sigma_s`, `sigma_t` (the
//! frame's geometry, the kink split, step 3's forms, the bound's phase and
//! profile terms, `f / (1 + x^2)` at the nodes of a rule the channels share)
//! is computed once; each channel's choices, checks, series pieces and
//! fallback stay its own, so each channel's value is bit for bit what it gets
//! alone and its error claim is its own.

use crate::eval::closed_form;
use crate::eval::{adaptive, Estimate, Method, Work};
use crate::frame::Frame;
use crate::math;
use crate::special::Truncation;

/// The `auto` method on a frame, at relative `tolerance` in (0, 1) (the
/// module docs give the choice). The adaptive plan is made only when the
/// closed form does not answer.
pub fn evaluate(f: &Frame, tolerance: f64) -> Estimate {
    if let Some(e) = closed(f, tolerance) {
        return e;
    }
    pieces(f, &adaptive::Plan::new(f.phase, tolerance, 0, true), tolerance)
}

/// [`evaluate`] with the plan of a [`crate::Prepared`] light.
pub(crate) fn evaluate_planned(f: &Frame, plan: &adaptive::Plan, tolerance: f64) -> Estimate {
    if let Some(e) = closed(f, tolerance) {
        return e;
    }
    pieces(f, plan, tolerance)
}

/// [`evaluate_planned`] for the channels of an RGB medium at once: `fs[c]`
/// one ray's frames for the channels ([`Frame::with_channel`]), `active[c]`
/// which to evaluate (the others answer 0). What does not depend on the
/// channel is done once (the kink split; in each kink-free piece the plain
/// Gauss rule's form, bound parts and profile x phase values:
/// [`adaptive::run_rgb`]); the series pieces, the refinement and the
/// reference fallback are per channel. `None` where the closed form applies
/// or a channel's kernel would be cut (the caller then evaluates the channels
/// one by one). Each channel's estimate is the one [`evaluate_planned`] gives
/// on its frame, bit for bit, so its error claim is that channel's own.
pub(crate) fn evaluate_planned_rgb(
    fs: &[Frame; 3],
    active: [bool; 3],
    plan: &adaptive::Plan,
    tolerance: f64,
) -> Option<[Estimate; 3]> {
    if closed_form::applies(&fs[0]) {
        return None;
    }
    let mut out = adaptive::evaluate_planned_rgb(fs, active, plan)?;
    for c in 0..3 {
        if active[c] {
            out[c] = checked(&fs[c], out[c], tolerance);
        }
    }
    Some(out)
}

/// Step 2: the closed form, where it applies and its rounding estimate is
/// below a tenth of the tolerance.
pub(crate) fn closed(f: &Frame, tolerance: f64) -> Option<Estimate> {
    if closed_form::applies(f) {
        let (v, err) = closed_ends(&closed_form::Ends::of(f), tolerance)?;
        return Some(Estimate::new(v, Method::ClosedForm, Work::ei(2), err));
    }
    None
}

/// The closed form's value and estimate on `k` where [`closed_accepts`]
/// takes them: first with `e^z E1(z)` truncated at the tolerance's level
/// ([`Truncation::for_tolerance`]: 1e-9 from tolerance 1e-3, 1e-12 from
/// 1e-6), then, where that estimate is too large and the level was not
/// already `Full`, at full accuracy.
#[inline]
pub(crate) fn closed_ends(k: &closed_form::Ends, tolerance: f64) -> Option<(f64, f64)> {
    let level = Truncation::for_tolerance(tolerance);
    let (v, err) = closed_form::value_of_to(k, level);
    if closed_accepts(v, err, tolerance) {
        return Some((v, err));
    }
    if level != Truncation::Full {
        let (v, err) = closed_form::value_of(k);
        if closed_accepts(v, err, tolerance) {
            return Some((v, err));
        }
    }
    None
}

/// Step 2's test: the closed form's value `v` with rounding estimate `err`
/// is taken where `err <= tolerance |v| / 10`.
#[inline]
pub(crate) fn closed_accepts(v: f64, err: f64, tolerance: f64) -> bool {
    err <= 0.1 * tolerance * math::abs(v)
}

/// Step 3: the pieces, and the reference quadrature if they fail.
fn pieces(f: &Frame, plan: &adaptive::Plan, tolerance: f64) -> Estimate {
    checked(f, adaptive::evaluate_planned(f, plan), tolerance)
}

/// The pieces' estimate `e`, or the reference quadrature where it failed.
fn checked(f: &Frame, e: Estimate, tolerance: f64) -> Estimate {
    if e.value.is_finite() && e.error_estimate.is_finite() && e.error_estimate <= 10.0 * tolerance * math::abs(e.value)
    {
        return e;
    }
    // the adaptive method ran out of pieces or met a non-finite number: the
    // reference quadrature answers instead (never seen on the stress tests
    // since their fixes; kept so that auto cannot return a wrong number quietly)
    let r = crate::eval::reference::evaluate(f);
    Estimate {
        work: r.work + e.work,
        ..r
    }
}
