//! The volumetric shadow of many triangles: a BVH query that visits only
//! the triangles whose shadow can reach the segment.
//!
//! A point `p(t)` is shadowed by a triangle `T` exactly when the segment
//! `[p(t), l]` meets `T`, so the segment `[t0, t1]` has a point in `T`'s
//! shadow only when `T` meets the *visibility sheet*
//!
//! ```text
//! W = { l + a (p(t) - l) : a in [0, 1], t in [t0, t1] },
//! ```
//!
//! the planar triangle `(l, p(t0), p(t1))` (for `t1` infinite, the wedge
//! between `p(t0) - l` and `d`; inside any bounded box `B` it lies in the
//! quadrilateral `l, p0, p0 + T d, l + T d` with `T = max_B |x - l| + |p0 - l|`,
//! since `x = l + a (p0 - l) + s d` has `|s| <= |x - l| + |p0 - l|`). The
//! query walks the scene's [`Bvh`] and descends into a node only when its
//! box, grown by a relative margin of `1e-9`, is not separated from the
//! sheet's polygon on any of the separating axes of a convex polygon and a
//! box (the 3 box axes, the polygon's normal, the 9 or 12 cross products of
//! box axes and polygon edges). The test is conservative, so the union of the
//! candidates' intervals (each by [`triangle_occluded_n`], then
//! [`super::normalize`], which depends only on the set of non-empty intervals)
//! is the same as the linear scan's ([`linear_occluded`]), bit for bit,
//! unless a triangle the margin separates from the sheet had a non-empty
//! computed interval (rounding beyond `1e-9` of the scene size; the tests
//! compare the two on every segment they draw).

use alloc::vec::Vec;

use super::polyhedron::triangle_occluded_n;
use super::Span;
use crate::math::{self, Vec3};
use crate::scene::bvh::{Aabb, Bvh, Triangle, MAX_DEPTH};

/// Relative growth of node boxes in the cull test.
pub const CULL_MARGIN: f64 = 1e-9;

/// The visibility sheet of one segment, with its separating axes.
struct Sheet {
    /// Axes and the polygon's projection interval on each.
    axes: [(Vec3, f64, f64); 16],
    n_axes: usize,
    /// The polygon's bounding box.
    bounds: Aabb,
    /// Absolute margin per unit of `|axis|_1`.
    margin: f64,
}

impl Sheet {
    fn new(l: Vec3, o: Vec3, d: Vec3, t0: f64, t1: f64, root: &Aabb) -> Sheet {
        let p0 = math::add(o, math::scale(d, t0));
        let mut poly = [[0.0; 3]; 4];
        let n_v;
        if t1.is_finite() {
            poly[0] = l;
            poly[1] = p0;
            poly[2] = math::add(o, math::scale(d, t1));
            n_v = 3;
        } else {
            let mut far = 0.0f64;
            for k in 0..8 {
                let x = [
                    if k & 1 != 0 { root.max[0] } else { root.min[0] },
                    if k & 2 != 0 { root.max[1] } else { root.min[1] },
                    if k & 4 != 0 { root.max[2] } else { root.min[2] },
                ];
                far = far.max(math::norm(math::sub(x, l)));
            }
            let big = 1.01 * (far + math::norm(math::sub(p0, l))) + 1.0;
            poly[0] = l;
            poly[1] = p0;
            poly[2] = math::add(p0, math::scale(d, big));
            poly[3] = math::add(l, math::scale(d, big));
            n_v = 4;
        }
        let poly = &poly[..n_v];
        let mut bounds = Aabb::EMPTY;
        let mut size = 0.0f64;
        for p in poly {
            for k in 0..3 {
                bounds.min[k] = bounds.min[k].min(p[k]);
                bounds.max[k] = bounds.max[k].max(p[k]);
                size = size.max(p[k].abs());
            }
        }
        for k in 0..3 {
            size = size.max(root.min[k].abs()).max(root.max[k].abs());
        }
        let mut axes = [([0.0; 3], 0.0, 0.0); 16];
        let mut n_axes = 0;
        let mut push = |a: Vec3| {
            if a == [0.0; 3] || !(a[0].is_finite() && a[1].is_finite() && a[2].is_finite()) {
                return;
            }
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for p in poly {
                let x = math::dot(a, *p);
                lo = lo.min(x);
                hi = hi.max(x);
            }
            axes[n_axes] = (a, lo, hi);
            n_axes += 1;
        };
        let edge = |i: usize| math::sub(poly[(i + 1) % n_v], poly[i]);
        push(math::cross(edge(0), math::sub(poly[2], poly[0])));
        for i in 0..n_v {
            let e = edge(i);
            for k in 0..3 {
                let mut u = [0.0; 3];
                u[k] = 1.0;
                push(math::cross(u, e));
            }
        }
        Sheet {
            axes,
            n_axes,
            bounds,
            margin: CULL_MARGIN * (1.0 + size),
        }
    }

    /// False only when the box (grown by the margin) misses the polygon.
    #[inline]
    fn may_meet(&self, b: &Aabb) -> bool {
        let m = self.margin;
        for k in 0..3 {
            if self.bounds.min[k] > b.max[k] + m || self.bounds.max[k] < b.min[k] - m {
                return false;
            }
        }
        let c = math::scale(math::add(b.min, b.max), 0.5);
        let h = math::scale(math::sub(b.max, b.min), 0.5);
        for &(a, lo, hi) in &self.axes[..self.n_axes] {
            let aa = [a[0].abs(), a[1].abs(), a[2].abs()];
            let r = math::dot(h, aa) + m * (aa[0] + aa[1] + aa[2]);
            let x = math::dot(a, c);
            if lo > x + r || hi < x - r {
                return false;
            }
        }
        true
    }
}

#[inline]
fn tri_occluded(tri: &Triangle, l: Vec3, o: Vec3, d: Vec3, t0: f64, t1: f64, out: &mut Vec<Span>) {
    let v = [tri.v0, math::add(tri.v0, tri.e1), math::add(tri.v0, tri.e2)];
    triangle_occluded_n(l, o, d, t0, t1, v, tri.normal(), out);
}

/// Appends the occluded intervals of every triangle of `tris` (the linear
/// scan, the reference of [`bvh_occluded`]).
pub fn linear_occluded(tris: &[Triangle], l: Vec3, o: Vec3, d: Vec3, t0: f64, t1: f64, out: &mut Vec<Span>) {
    for t in tris {
        tri_occluded(t, l, o, d, t0, t1, out);
    }
}

/// Appends the occluded intervals of the triangles of `bvh` whose shadow
/// can reach `[t0, t1]` (see the module docs); returns the number of
/// triangles tested.
pub fn bvh_occluded(bvh: &Bvh, l: Vec3, o: Vec3, d: Vec3, t0: f64, t1: f64, out: &mut Vec<Span>) -> u32 {
    let Some(root) = bvh.nodes.first() else {
        return 0;
    };
    if !(t0 <= t1) {
        return 0;
    }
    let sheet = Sheet::new(l, o, d, t0, t1, &root.bounds);
    if !sheet.may_meet(&root.bounds) {
        return 0;
    }
    let mut tested = 0;
    let mut stack = [0u32; MAX_DEPTH + 2];
    let mut sp = 1;
    while sp > 0 {
        sp -= 1;
        let n = &bvh.nodes[stack[sp] as usize];
        if n.count > 0 {
            let first = n.left_first as usize;
            for t in &bvh.triangles[first..first + n.count as usize] {
                tri_occluded(t, l, o, d, t0, t1, out);
            }
            tested += n.count;
            continue;
        }
        for c in [n.left_first, n.left_first + 1] {
            if sheet.may_meet(&bvh.nodes[c as usize].bounds) {
                stack[sp] = c;
                sp += 1;
            }
        }
    }
    tested
}
