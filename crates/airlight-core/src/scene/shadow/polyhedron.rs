//! The volumetric shadows of a triangle and of a convex hexahedron (a box
//! under a [`Transform`]), by clipping the line against planes.
//!
//! **Triangle** `v0, v1, v2`, `n = (v1 - v0) x (v2 - v0)`, light at `l` with
//! `s = n.(l - v0) != 0`. The points whose open segment to `l` crosses the
//! triangle form the frustum on the far side of its plane inside the three
//! planes through `l` and its edges:
//!
//! ```text
//! sign(s) n.(p - v0) <= 0,   sign(s) m_ij.(p - l) <= 0,   m_ij = (v_i - l) x (v_j - l),  ij = 01, 12, 20
//! ```
//!
//! (`m_01.(v2 - l) = det(v0 - l, v1 - l, v2 - l) = -s`, so the third vertex
//! satisfies each edge inequality: one sign serves all three). A light in the
//! triangle's plane (`s == 0`, a triangle of zero area included) casts none.
//!
//! **Convex hexahedron** with outward face normals `n_f` and signed light
//! distances `s_f = n_f.(l - q_f)`: with the light outside (`max s_f > 0`)
//! the shadow (the box included) is bounded by the faces facing the light
//! (`s_f > 0`: `n_f.(p - q_f) <= 0`) and by the planes through `l` and the
//! silhouette edges (between a face with `s > 0` and one with `s <= 0`),
//! oriented to contain the box's centre. With the light inside (`max s_f < 0`)
//! the occluded part is the outside of the box (the complement of its chord);
//! exactly on its surface (`max s_f == 0`) it is the outside of the box within
//! the open wedge `n_f.(p - l) < 0` of the faces through `l`.
//!
//! Each end is the root `-a/b` of one plane's linear function, good to a few
//! ulps of its dot products divided by the sine of the line's angle to the
//! plane.

use alloc::vec::Vec;

use super::{clip, push_outside, Span};
use crate::math::{self, Vec3};
use crate::scene::shapes::Transform;

/// Appends the triangle's occluded part of `[t0, t1]`.
#[allow(clippy::too_many_arguments)]
pub fn triangle_occluded(
    l: Vec3,
    o: Vec3,
    d: Vec3,
    t0: f64,
    t1: f64,
    v0: Vec3,
    v1: Vec3,
    v2: Vec3,
    out: &mut Vec<Span>,
) {
    let n = math::cross(math::sub(v1, v0), math::sub(v2, v0));
    triangle_occluded_n(l, o, d, t0, t1, [v0, v1, v2], n, out)
}

/// The same with the normal given (the BVH's triangles store `e1 x e2`).
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn triangle_occluded_n(l: Vec3, o: Vec3, d: Vec3, t0: f64, t1: f64, v: [Vec3; 3], n: Vec3, out: &mut Vec<Span>) {
    let s = math::dot(n, math::sub(l, v[0]));
    if s == 0.0 || !s.is_finite() {
        return;
    }
    let sg = if s > 0.0 { 1.0 } else { -1.0 };
    let (mut lo, mut hi) = (t0, t1);
    if !clip(
        &mut lo,
        &mut hi,
        sg * math::dot(n, math::sub(o, v[0])),
        sg * math::dot(n, d),
    ) {
        return;
    }
    let w = math::sub(o, l);
    let a = [math::sub(v[0], l), math::sub(v[1], l), math::sub(v[2], l)];
    for (i, j) in [(0, 1), (1, 2), (2, 0)] {
        let m = math::cross(a[i], a[j]);
        if !clip(&mut lo, &mut hi, sg * math::dot(m, w), sg * math::dot(m, d)) {
            return;
        }
    }
    out.push((lo, hi));
}

/// Faces as corner quads, counter-clockwise seen from outside (the same
/// corner numbering as [`crate::scene::shapes::box_triangles`]).
const QUADS: [[usize; 4]; 6] = [
    [0, 4, 6, 2], // -x
    [1, 3, 7, 5], // +x
    [0, 1, 5, 4], // -y
    [2, 6, 7, 3], // +y
    [0, 2, 3, 1], // -z
    [4, 5, 7, 6], // +z
];

/// A convex hexahedron: corners, outward face normals.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hexahedron {
    /// The corners, indexed by the bits (x, y, z) of the box's corner (bit 0: x).
    pub corners: [Vec3; 8],
    /// Outward normals (not unit) of the faces -x, +x, -y, +y, -z, +z.
    pub normals: [Vec3; 6],
}

impl Hexahedron {
    /// The box `[min, max]` under `xf` (scale, rotation about y, translation).
    pub fn from_box(min: Vec3, max: Vec3, xf: &Transform) -> Hexahedron {
        let mut corners = [[0.0; 3]; 8];
        for (k, c) in corners.iter_mut().enumerate() {
            *c = xf.apply([
                if k & 1 != 0 { max[0] } else { min[0] },
                if k & 2 != 0 { max[1] } else { min[1] },
                if k & 4 != 0 { max[2] } else { min[2] },
            ]);
        }
        let mut normals = [[0.0; 3]; 6];
        for (f, q) in QUADS.iter().enumerate() {
            let c = |k: usize| corners[q[k]];
            normals[f] = math::cross(math::sub(c(1), c(0)), math::sub(c(3), c(0)));
        }
        Hexahedron { corners, normals }
    }

    fn centre(&self) -> Vec3 {
        let mut c = [0.0; 3];
        for p in &self.corners {
            c = math::add(c, *p);
        }
        math::scale(c, 0.125)
    }

    /// The chord of the line through the solid, if any.
    fn chord(&self, o: Vec3, d: Vec3) -> Option<Span> {
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        for (f, n) in self.normals.iter().enumerate() {
            let q = self.corners[QUADS[f][0]];
            if !clip(&mut lo, &mut hi, math::dot(*n, math::sub(o, q)), math::dot(*n, d)) {
                return None;
            }
        }
        Some((lo, hi))
    }

    /// Appends the occluded part of `[t0, t1]` for a light at `l`.
    pub fn occluded(&self, l: Vec3, o: Vec3, d: Vec3, t0: f64, t1: f64, out: &mut Vec<Span>) {
        let mut s = [0.0; 6];
        for f in 0..6 {
            s[f] = math::dot(self.normals[f], math::sub(l, self.corners[QUADS[f][0]]));
        }
        let smax = s.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b));
        if !smax.is_finite() {
            return;
        }
        if smax < 0.0 {
            push_outside(t0, t1, self.chord(o, d), out);
            return;
        }
        let w = math::sub(o, l);
        let (mut lo, mut hi) = (t0, t1);
        if smax == 0.0 {
            for f in 0..6 {
                if s[f] == 0.0
                    && !clip(
                        &mut lo,
                        &mut hi,
                        math::dot(self.normals[f], w),
                        math::dot(self.normals[f], d),
                    )
                {
                    return;
                }
            }
            push_outside(lo, hi, self.chord(o, d), out);
            return;
        }
        for f in 0..6 {
            if s[f] > 0.0 {
                let q = self.corners[QUADS[f][0]];
                if !clip(
                    &mut lo,
                    &mut hi,
                    math::dot(self.normals[f], math::sub(o, q)),
                    math::dot(self.normals[f], d),
                ) {
                    return;
                }
            }
        }
        let centre = math::sub(self.centre(), l);
        for f in 0..6 {
            if !(s[f] > 0.0) {
                continue;
            }
            for k in 0..4 {
                let (a, b) = (QUADS[f][k], QUADS[f][(k + 1) % 4]);
                // The other face of edge (a, b) runs it as (b, a).
                let g = (0..6)
                    .find(|&g| g != f && (0..4).any(|j| QUADS[g][j] == b && QUADS[g][(j + 1) % 4] == a))
                    .unwrap_or(f);
                if s[g] > 0.0 {
                    continue;
                }
                let mut m = math::cross(math::sub(self.corners[a], l), math::sub(self.corners[b], l));
                if m == [0.0; 3] {
                    continue;
                }
                if math::dot(m, centre) > 0.0 {
                    m = math::scale(m, -1.0);
                }
                if !clip(&mut lo, &mut hi, math::dot(m, w), math::dot(m, d)) {
                    return;
                }
            }
        }
        out.push((lo, hi));
    }
}
