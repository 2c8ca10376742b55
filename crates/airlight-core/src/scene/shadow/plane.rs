//! The volumetric shadow of a plane.
//!
//! A plane through `P` with unit normal `n` and a light at `l` with
//! `s = n.(l - P) != 0`: the open segment from `p` to `l` crosses the plane
//! exactly when `p` lies on the far side, `sign(s) n.(p - P) <= 0` (the plane
//! itself included, a set of zero length on a line that is not in it). Along
//! `p(t) = o + t d` that is the one linear inequality
//!
//! ```text
//! a + b t <= 0,   a = sign(s) n.(o - P),   b = sign(s) n.d
//! ```
//!
//! whose root `-a/b` is exact to an ulp or two of the computed dot products
//! (a line parallel to the plane, `b == 0`, is wholly on one side). A light
//! in the plane (`s == 0`) casts no shadow of non-zero volume: none.

use alloc::vec::Vec;

use super::{clip, Span};
use crate::math::{self, Vec3};

/// Appends the occluded part of `[t0, t1]` (unit normal `n`).
#[allow(clippy::too_many_arguments)]
pub fn occluded(l: Vec3, o: Vec3, d: Vec3, t0: f64, t1: f64, point: Vec3, n: Vec3, out: &mut Vec<Span>) {
    let s = math::dot(n, math::sub(l, point));
    if s == 0.0 || !s.is_finite() {
        return;
    }
    let sg = if s > 0.0 { 1.0 } else { -1.0 };
    let (mut lo, mut hi) = (t0, t1);
    if clip(
        &mut lo,
        &mut hi,
        sg * math::dot(n, math::sub(o, point)),
        sg * math::dot(n, d),
    ) {
        out.push((lo, hi));
    }
}
