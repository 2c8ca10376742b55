//! The volumetric shadow of a sphere.
//!
//! Sphere of centre `c`, radius `R`; light at `l`, `e = c - l`,
//! `F = |l - c|^2 - R^2` (computed as `(D - R)(D + R)`, `D = |e|`); along
//! `p(t) = o + t d`, `w = o - l`, so `p(t) - l = w + t d`.
//!
//! **Light outside (`F > 0`).** The open segment `(p, l)` crosses the sphere
//! exactly when `p` is in the ball, or in the tangent cone from `l` beyond
//! the plane of the tangency circle. The cone is "the line from `l` through
//! `p` passes within `R` of `c`":
//!
//! ```text
//! g(t) = R^2 |w + t d|^2 - |e x (w + t d)|^2 >= 0           (a quadratic A t^2 + 2 B t + C)
//! A = R^2 d.d - |e x d|^2,  B = R^2 w.d - (e x w).(e x d),  C = R^2 w.w - |e x w|^2
//! ```
//!
//! (written with the cross products, not `(e.w)^2 - F w.w`, so that the
//! distance of the line from `c` enters without cancellation), and the plane
//! of tangency is `(p - c).(l - c) = R^2`, beyond it `e.(w + t d) >= F`
//! (which also selects the forward nappe). The roots are taken as
//! `q = -(B + sign(B) sqrt(B^2 - A C))`, `q/A` and `C/q` (no cancellation
//! between `B` and the root). The occluded set is
//! `{g >= 0, e.(w + t d) >= F} union chord` (convex, so one interval in
//! exact arithmetic; the union is kept as computed).
//!
//! **Light inside (`F < 0`).** Every segment from an outside point crosses
//! the sphere once, from an inside point never: the occluded part is the
//! complement of the chord.
//!
//! **Light on the sphere (`F == 0`).** Outside the ball, the points whose
//! segment to `l` enters the ball are those with `e.(p - l) > 0` (the open
//! half-space behind the tangent plane at `l`); inside the ball nothing is
//! occluded: the half-space minus the chord.
//!
//! Accuracy: the ends are the roots of a quadratic with coefficients good to
//! a few ulps of `R^2 |w|^2`; a line that grazes the cone at angle `a` gets
//! its ends to about `eps |w| / a` (the inherent conditioning).

use alloc::vec::Vec;

use super::{ball_chord, clip, push_outside, Span};
use crate::math::{self, Vec3};

/// Appends the occluded part of `[t0, t1]` (unit `d`).
#[allow(clippy::too_many_arguments)]
pub fn occluded(l: Vec3, o: Vec3, d: Vec3, t0: f64, t1: f64, c: Vec3, r: f64, out: &mut Vec<Span>) {
    let e = math::sub(c, l);
    let dist = math::norm(e);
    let f = (dist - r) * (dist + r);
    let chord = ball_chord(o, d, c, r);
    if !(f > 0.0) {
        if f < 0.0 {
            push_outside(t0, t1, chord, out);
        } else {
            // On the sphere: e.(w + t d) > 0, minus the chord.
            let w = math::sub(o, l);
            let (mut lo, mut hi) = (t0, t1);
            if clip(&mut lo, &mut hi, -math::dot(e, w), -math::dot(e, d)) {
                push_outside(lo, hi, chord, out);
            }
        }
        return;
    }
    if let Some(ch) = chord {
        out.push(ch);
    }
    let w = math::sub(o, l);
    let exd = math::cross(e, d);
    let exw = math::cross(e, w);
    let r2 = r * r;
    let qa = r2 * math::dot(d, d) - math::dot(exd, exd);
    let qb = r2 * math::dot(w, d) - math::dot(exw, exd);
    let qc = r2 * math::dot(w, w) - math::dot(exw, exw);
    // Beyond the plane of tangency: F - e.w - t e.d <= 0.
    let (pa, pb) = (f - math::dot(e, w), -math::dot(e, d));
    let mut piece = |lo: f64, hi: f64| {
        let (mut lo, mut hi) = (lo.max(t0), hi.min(t1));
        if lo <= hi && clip(&mut lo, &mut hi, pa, pb) {
            out.push((lo, hi));
        }
    };
    if qa == 0.0 {
        // 2 B t + C >= 0.
        if qb == 0.0 {
            if qc >= 0.0 {
                piece(t0, t1);
            }
        } else {
            let t = -qc / (2.0 * qb);
            if qb > 0.0 {
                piece(t, f64::INFINITY);
            } else {
                piece(f64::NEG_INFINITY, t);
            }
        }
        return;
    }
    let disc = qb * qb - qa * qc;
    if disc < 0.0 {
        // No root: g has the sign of A everywhere.
        if qa > 0.0 {
            piece(t0, t1);
        }
        return;
    }
    let q = -(qb + math::sqrt(disc).copysign(qb));
    let (r1, r2) = if q == 0.0 { (0.0, 0.0) } else { (q / qa, qc / q) };
    let (r1, r2) = if r1 <= r2 { (r1, r2) } else { (r2, r1) };
    if qa < 0.0 {
        piece(r1, r2);
    } else {
        piece(f64::NEG_INFINITY, r1);
        piece(r2, f64::INFINITY);
    }
}
