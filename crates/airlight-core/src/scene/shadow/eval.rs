//! The air-light over the lit intervals of a segment.
//!
//! The air-light of `[t_min, t_max]` (conventions.md section 1) is additive:
//! for `t_min <= a <= b <= t_max`,
//!
//! ```text
//! L_m[t_min, t_max] = sum over a partition [a_k, b_k] of e^{-sigma_t (a_k - t_min)} L_m[a_k, b_k],
//! ```
//!
//! because `L_m[a, b]`, the air-light of the sub-ray with `t_min = a`,
//! attenuates from `a` while the whole ray's integrand attenuates from
//! `t_min`: `e^{-sigma_t (t - t_min)} = e^{-sigma_t (a - t_min)} e^{-sigma_t (t - a)}`.
//! With the visibility `V` in the integrand, the shadowed air-light is that
//! sum over the lit intervals only. Each piece is evaluated by the chosen
//! method with its own tolerance, so the error estimate of the sum is the sum
//! of the (attenuated) estimates. A segment with no occluded part is one
//! interval, `[t_min, t_max]` itself, and gives bit for bit the unshadowed
//! answer.

use alloc::vec::Vec;

use super::{lit_intervals, Occluder, Span};
use crate::error::EvalError;
use crate::eval::{Estimate, Method, Prepared, Work};
use crate::light::Light;
use crate::math;
use crate::medium::{Medium, Ray};

/// `e^{-sigma_t x}`, exactly 1 in vacuum or at `x == 0`: the weight of a
/// lit piece that starts `x` past the segment's `t_min` (airlight-gpu's
/// eval sums its pieces with it too).
#[inline]
pub fn attenuation(sigma_t: f64, x: f64) -> f64 {
    if sigma_t == 0.0 || x == 0.0 {
        1.0
    } else {
        math::exp(-sigma_t * x)
    }
}

/// The sub-ray `[a, b]` of `ray` (the same line: built from the direction as
/// given, so that its unit direction is the same bits).
pub fn sub_ray(ray: &Ray, a: f64, b: f64) -> Result<Ray, EvalError> {
    Ok(Ray::new(ray.origin(), ray.direction_raw(), a, b)?)
}

/// The sum of `method` over the `lit` intervals of `ray` (increasing,
/// disjoint, inside `[t_min, t_max]`), each attenuated from `ray.t_min()`.
/// `work` and `error_estimate` are summed; `method` is the evaluator the pieces
/// share (for `auto`, the one chosen if all chose the same, else `method` itself).
pub fn airlight_over_intervals(
    ray: &Ray,
    medium: &Medium,
    light: &Light,
    lit: &[Span],
    method: &Method,
) -> Result<Estimate, EvalError> {
    method.validate()?;
    // the light prepared once for all the intervals (the same numbers as one
    // `airlight` call each); preparing refuses what `airlight` would refuse
    let prepared = if lit.is_empty() {
        None
    } else {
        Some(Prepared::new(medium, light, method)?)
    };
    let mut out = Estimate {
        value: 0.0,
        method: *method,
        work: Work::NONE,
        error_estimate: 0.0,
    };
    for (k, &(a, b)) in lit.iter().enumerate() {
        let Some(p) = &prepared else { break };
        let e = p.airlight(&sub_ray(ray, a, b)?)?;
        let w = attenuation(medium.sigma_t(), a - ray.t_min());
        out.value += w * e.value;
        out.error_estimate += w * e.error_estimate;
        out.work = out.work + e.work;
        if k == 0 {
            out.method = e.method;
        } else if e.method != out.method {
            out.method = *method;
        }
    }
    Ok(out)
}

/// The air-light of `ray` with the volumetric shadows of `occluders`: the
/// integrand of conventions.md section 1 times the visibility `V(p(t), l)`
/// (section 6), as the sum of `method` over the lit intervals
/// ([`lit_intervals`]); the error estimate is the sum of the pieces'.
///
/// ```
/// use airlight_core::scene::shadow::{airlight_occluded, Occluder};
/// use airlight_core::{airlight, Light, Medium, Method, Phase, Ray};
/// let ray = Ray::new([-10.0, -2.0, 0.0], [1.0, 0.0, 0.0], 0.0, 20.0).unwrap();
/// let medium = Medium::new(0.1, 0.2, Phase::hg(0.5).unwrap()).unwrap();
/// let light = Light::point([0.0, 3.0, 0.0]).unwrap();
/// let method = Method::Auto { tolerance: 1e-8 };
/// // A ball between the light and the ray darkens the middle of the ray.
/// let ball = Occluder::Sphere { center: [0.0, 1.0, 0.0], radius: 1.0 };
/// let open = airlight(&ray, &medium, &light, &method).unwrap();
/// let shadowed = airlight_occluded(&ray, &medium, &light, &[ball], &method).unwrap();
/// assert!(shadowed.value < 0.9 * open.value);
/// // With no occluder it is the plain air-light, bit for bit.
/// let none = airlight_occluded(&ray, &medium, &light, &[], &method).unwrap();
/// assert_eq!(none.value, open.value);
/// ```
pub fn airlight_occluded(
    ray: &Ray,
    medium: &Medium,
    light: &Light,
    occluders: &[Occluder],
    method: &Method,
) -> Result<Estimate, EvalError> {
    for o in occluders {
        o.validate()?;
    }
    let lit: Vec<Span> = lit_intervals(
        light.position(),
        ray.origin(),
        ray.direction(),
        ray.t_min(),
        ray.t_max(),
        occluders,
    );
    airlight_over_intervals(ray, medium, light, &lit, method)
}
