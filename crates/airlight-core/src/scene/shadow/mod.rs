//! Volumetric shadows: the exact lit and occluded parts of a ray segment.
//!
//! With volumetric shadows the air-light integrand gains the visibility
//! (conventions.md section 6)
//!
//! ```text
//! V(p(t), l) = 0  when the open segment (p(t), l) crosses a surface of the scene,
//!              1  otherwise,
//! ```
//!
//! and, since the air-light is additive over sub-segments, the shadowed
//! air-light of `[t0, t1]` is the sum of the unshadowed evaluator over the
//! lit intervals (see [`eval`]). This module finds those intervals in closed
//! form, per occluder, for a light at `l` and the segment `o + t d`,
//! `t in [t0, t1]` (`t1` may be infinite):
//!
//! | occluder | occluded part of the line (light outside the object) | file |
//! |---|---|---|
//! | plane | the half-space on the far side from the light: one linear inequality | [`plane`] |
//! | sphere | (tangent cone from `l` beyond the plane of the tangency circle) union (the ball): a quadratic and a linear inequality, union the chord | [`sphere`] |
//! | triangle | the far side of its plane, inside the three planes through `l` and its edges: four linear inequalities | [`polyhedron`] |
//! | box (convex) | its faces facing the light, inside the planes through `l` and its silhouette edges: at most 3 + 6 linear inequalities | [`polyhedron`] |
//! | the scene's triangles | union of the triangles' intervals, over the triangles that a BVH query finds | [`mesh`] |
//!
//! Each convex occluder shadows a convex set (`{l + s (q - l) : q in O, s >= 1}`),
//! so a line meets it in one interval. The surfaces are taken as surfaces,
//! as the scene's shadow rays take them: a light *inside* a sphere or box
//! lights the inside (the segment from an inside point to the light crosses
//! nothing) and everything outside is occluded; a light *on* the surface
//! (exactly, in f64) occludes, outside the object, the open half-space (or
//! the wedge, at an edge of a box) of directions that enter it, and nothing
//! inside; a light in the plane of a plane or triangle casts no shadow of
//! non-zero volume, so none. A triangle of zero area casts none.
//!
//! **The epsilon at interval ends.** Each interval end is computed to a few
//! rounding errors of the geometry (times its conditioning: a line that
//! grazes a shadow boundary at angle `a` moves its end by about
//! `eps |p| / sin a`). The union then merges occluded intervals whose gap is
//! at most [`SHADOW_EPS`]` (|o - l| + |t|)` and drops occluded and lit
//! pieces shorter than that (so that the shared edges of a mesh leave no
//! sliver to evaluate); this moves each end by at most that length, so the
//! air-light by at most that length times the integrand there. No NaN can
//! arise: divisions are guarded (a line parallel to a plane is entirely on
//! one side) and a discriminant below 0 means no root.

pub mod casters;
pub mod eval;
pub mod mesh;
pub mod plane;
pub mod polyhedron;
pub mod sphere;

use alloc::vec::Vec;

use crate::error::{finite, ParamError};
use crate::math::{self, Vec3};
use crate::scene::shapes::{check_box, Transform};

pub use casters::LightShadow;
pub use eval::{airlight_occluded, airlight_over_intervals};
pub use mesh::{bvh_occluded, linear_occluded};

/// Relative length below which interval gaps are closed and pieces dropped
/// (see the module docs): `SHADOW_EPS (|o - l| + |t|)` at parameter `t`.
pub const SHADOW_EPS: f64 = 1e-10;

/// A closed interval `[lo, hi]` of the ray parameter (`hi` may be infinite).
pub type Span = (f64, f64);

/// An occluder of the eval query: the same objects as a scene's.
#[derive(Clone, Debug, PartialEq)]
pub enum Occluder {
    /// The plane through `point` with normal `normal` (any length > 0).
    Plane {
        /// A point of the plane.
        point: Vec3,
        /// The normal (either side: a plane shadows the half-space away from the light).
        normal: Vec3,
    },
    /// The ball of `radius` > 0 about `center`.
    Sphere {
        /// The centre.
        center: Vec3,
        /// The radius (> 0).
        radius: f64,
    },
    /// The box `[min, max]` under `transform` (a convex hexahedron).
    Box {
        /// The object-space corner of least coordinates.
        min: Vec3,
        /// The object-space corner of greatest coordinates (each > `min`'s).
        max: Vec3,
        /// Object to world (translate, rotate about y, scale).
        transform: Transform,
    },
    /// One triangle (two-sided).
    Triangle([Vec3; 3]),
}

impl Occluder {
    /// Checks the parameters (the error names the field; the caller adds
    /// the occluder's position in its list).
    pub fn validate(&self) -> Result<(), ParamError> {
        let vec = |field: &'static str, v: &Vec3| -> Result<(), ParamError> {
            for x in v {
                finite(field, *x)?;
            }
            Ok(())
        };
        match self {
            Occluder::Plane { point, normal } => {
                vec("occluders.point", point)?;
                vec("occluders.normal", normal)?;
                math::normalize(*normal).ok_or(ParamError::new("occluders.normal", "must be a non-zero vector"))?;
            }
            Occluder::Sphere { center, radius } => {
                vec("occluders.center", center)?;
                let r = finite("occluders.radius", *radius)?;
                if r <= 0.0 {
                    return Err(ParamError::with_value("occluders.radius", "must be > 0", r));
                }
            }
            Occluder::Box { min, max, transform } => {
                check_box(*min, *max)?;
                Transform::new(transform.translate, transform.rotate_y_deg, transform.scale)?;
            }
            Occluder::Triangle(v) => {
                for p in v {
                    vec("occluders.vertices", p)?;
                }
            }
        }
        Ok(())
    }

    /// Appends the occluded part of `o + t d`, `t in [t0, t1]`, for a light
    /// at `l` (unsorted, possibly overlapping: see [`normalize`]).
    pub fn occluded(&self, l: Vec3, o: Vec3, d: Vec3, t0: f64, t1: f64, out: &mut Vec<Span>) {
        match self {
            Occluder::Plane { point, normal } => {
                let n = math::normalize(*normal).unwrap_or(*normal);
                plane::occluded(l, o, d, t0, t1, *point, n, out)
            }
            Occluder::Sphere { center, radius } => sphere::occluded(l, o, d, t0, t1, *center, *radius, out),
            Occluder::Box { min, max, transform } => {
                polyhedron::Hexahedron::from_box(*min, *max, transform).occluded(l, o, d, t0, t1, out)
            }
            Occluder::Triangle(v) => polyhedron::triangle_occluded(l, o, d, t0, t1, v[0], v[1], v[2], out),
        }
    }
}

/// The merge length at parameter `t` (see [`SHADOW_EPS`]).
#[inline]
pub fn eps_at(scale: f64, t: f64) -> f64 {
    SHADOW_EPS * (scale + t.abs())
}

/// The merge length of a span: [`eps_at`] at its larger finite end.
#[inline]
fn span_eps(scale: f64, s: Span) -> f64 {
    let m = if s.1.is_finite() {
        s.0.abs().max(s.1.abs())
    } else {
        s.0.abs()
    };
    eps_at(scale, m)
}

/// Sorts and merges `spans` into disjoint, increasing intervals inside
/// `[t0, t1]`: pieces are clipped to `[t0, t1]`, gaps (also to `t0` and
/// `t1`) of at most [`eps_at`]`(scale, t)` are closed, and pieces no longer
/// than that are dropped. `scale` is `|o - l|`. The result depends only on
/// the multiset of input spans, not on their order.
pub fn normalize(spans: &mut Vec<Span>, t0: f64, t1: f64, scale: f64) {
    spans.retain_mut(|s| {
        s.0 = s.0.max(t0);
        s.1 = s.1.min(t1);
        s.0 <= s.1
    });
    spans.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let mut w = 0;
    for k in 0..spans.len() {
        let s = spans[k];
        if w > 0 && s.0 <= spans[w - 1].1 + eps_at(scale, spans[w - 1].1) {
            spans[w - 1].1 = spans[w - 1].1.max(s.1);
        } else {
            spans[w] = s;
            w += 1;
        }
    }
    spans.truncate(w);
    if let Some(f) = spans.first_mut() {
        if f.0 - t0 <= eps_at(scale, f.0) {
            f.0 = t0;
        }
    }
    if let Some(l) = spans.last_mut() {
        if l.1.is_finite() && t1 - l.1 <= eps_at(scale, l.1) {
            l.1 = t1;
        }
    }
    spans.retain(|&s| s.1 - s.0 > span_eps(scale, s));
}

/// The complement of the normalised `occluded` spans in `[t0, t1]`: the lit
/// intervals, increasing, each longer than the merge length (with no
/// occluded span, `[t0, t1]` itself).
pub fn complement(occluded: &[Span], t0: f64, t1: f64, scale: f64) -> Vec<Span> {
    let mut out = Vec::with_capacity(occluded.len() + 1);
    if occluded.is_empty() {
        out.push((t0, t1));
        return out;
    }
    let mut a = t0;
    for s in occluded {
        if s.0 > a {
            out.push((a, s.0));
        }
        a = a.max(s.1);
    }
    if a < t1 {
        out.push((a, t1));
    }
    out.retain(|&s| s.1 - s.0 > span_eps(scale, s));
    out
}

/// The occluded part of `o + t d` (unit `d`), `t in [t0, t1]`, behind the
/// `occluders` of a light at `l`: disjoint, increasing intervals.
///
/// ```
/// use airlight_core::scene::shadow::{occluded_intervals, Occluder};
/// // A unit sphere at the origin, a light above it; a horizontal line below.
/// let ball = Occluder::Sphere { center: [0.0; 3], radius: 1.0 };
/// let spans = occluded_intervals([0.0, 10.0, 0.0], [-5.0, -2.0, 0.0], [1.0, 0.0, 0.0], 0.0, 10.0, &[ball]);
/// assert_eq!(spans.len(), 1);
/// // The tangent cone's radius at y = -2 is 12 tan(asin(1/10)) = 1.2060...
/// let half = 12.0 * (1.0f64 / 10.0).asin().tan();
/// assert!((spans[0].0 - (5.0 - half)).abs() < 1e-12 && (spans[0].1 - (5.0 + half)).abs() < 1e-12);
/// ```
pub fn occluded_intervals(l: Vec3, o: Vec3, d: Vec3, t0: f64, t1: f64, occluders: &[Occluder]) -> Vec<Span> {
    let mut out = Vec::new();
    for occ in occluders {
        occ.occluded(l, o, d, t0, t1, &mut out);
    }
    normalize(&mut out, t0, t1, math::norm(math::sub(o, l)));
    out
}

/// The lit part: the complement of [`occluded_intervals`] in `[t0, t1]`.
pub fn lit_intervals(l: Vec3, o: Vec3, d: Vec3, t0: f64, t1: f64, occluders: &[Occluder]) -> Vec<Span> {
    let occ = occluded_intervals(l, o, d, t0, t1, occluders);
    complement(&occ, t0, t1, math::norm(math::sub(o, l)))
}

/// Clips `[lo, hi]` to `{t : a + b t <= 0}`; false when it becomes empty.
/// A line parallel to the plane (`b == 0`) is inside when `a <= 0`.
#[inline]
pub(crate) fn clip(lo: &mut f64, hi: &mut f64, a: f64, b: f64) -> bool {
    if b == 0.0 {
        if a > 0.0 {
            return false;
        }
    } else {
        let t = -a / b;
        if b > 0.0 {
            *hi = hi.min(t);
        } else {
            *lo = lo.max(t);
        }
    }
    *lo <= *hi
}

/// The interval of `t` with `|o + t d - c|^2 <= r^2` (unit `d`), if any:
/// the same root formulas as [`crate::scene::shapes::intersect_sphere`].
#[inline]
pub(crate) fn ball_chord(o: Vec3, d: Vec3, c: Vec3, r: f64) -> Option<Span> {
    let oc = math::sub(c, o);
    let b = math::dot(oc, d);
    let cc = math::dot(oc, oc) - r * r;
    let perp = math::sub(oc, math::scale(d, b));
    let disc = r * r - math::dot(perp, perp);
    if disc < 0.0 {
        return None;
    }
    let q = b + math::sqrt(disc).copysign(b);
    let (t0, t1) = if q == 0.0 { (0.0, 0.0) } else { (cc / q, q) };
    Some(if t0 <= t1 { (t0, t1) } else { (t1, t0) })
}

/// Pushes `[t0, t1]` minus the interval `hole` (the part outside an object).
pub(crate) fn push_outside(t0: f64, t1: f64, hole: Option<Span>, out: &mut Vec<Span>) {
    match hole {
        None => out.push((t0, t1)),
        Some((a, b)) => {
            if a > t0 {
                out.push((t0, a.min(t1)));
            }
            if b < t1 {
                out.push((b.max(t0), t1));
            }
        }
    }
}

#[cfg(test)]
pub(crate) mod tests;
