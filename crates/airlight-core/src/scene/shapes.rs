//! Analytic shapes (plane, sphere), the object transform, and the box as
//! twelve triangles.
//!
//! Intersections are computed in f64 and return the ray parameter `t` of the
//! nearest hit in `(t_min, t_max)`.
//! - plane through `p` with unit normal `n`: `t = (p - o).n / (d.n)`;
//! - sphere: `t = b -+ sqrt(b^2 - c)` with `b = (c - o).d`,
//!   `c = |o - center|^2 - radius^2`, the root taken as
//!   `q = b + sign(b) sqrt(..)`, `t = q` and `c/q` (no cancellation).

use crate::error::{finite, ParamError};
use crate::math::{self, Vec3};

/// `p_world = translate + R_y(rotate_y) (scale * p_local)`: scale first, then
/// the rotation about +y (degrees, counter-clockwise seen from +y, i.e. +z
/// turns towards +x), then the translation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// Translation, applied last.
    pub translate: Vec3,
    /// Rotation about +y, degrees.
    pub rotate_y_deg: f64,
    /// Per-axis scale (> 0), applied first.
    pub scale: Vec3,
}

impl Default for Transform {
    fn default() -> Self {
        Transform {
            translate: [0.0; 3],
            rotate_y_deg: 0.0,
            scale: [1.0; 3],
        }
    }
}

impl Transform {
    /// A validated transform: finite values, scale `> 0`.
    pub fn new(translate: Vec3, rotate_y_deg: f64, scale: Vec3) -> Result<Self, ParamError> {
        for x in translate {
            finite("translate", x)?;
        }
        finite("rotate_y", rotate_y_deg)?;
        for x in scale {
            let x = finite("scale", x)?;
            if x <= 0.0 {
                return Err(ParamError::with_value("scale", "must be > 0", x));
            }
        }
        Ok(Transform {
            translate,
            rotate_y_deg,
            scale,
        })
    }

    /// The world position of the local point `p`.
    pub fn apply(&self, p: Vec3) -> Vec3 {
        let (s, c) = math::sin_cos(self.rotate_y_deg * math::PI / 180.0);
        let q = [p[0] * self.scale[0], p[1] * self.scale[1], p[2] * self.scale[2]];
        let r = [c * q[0] + s * q[2], q[1], -s * q[0] + c * q[2]];
        math::add(r, self.translate)
    }
}

/// The nearest `t` in `(t_min, t_max)` where the ray meets the plane.
#[inline]
pub fn intersect_plane(o: Vec3, d: Vec3, point: Vec3, normal: Vec3, t_min: f64, t_max: f64) -> Option<f64> {
    let dn = math::dot(d, normal);
    if dn == 0.0 {
        return None;
    }
    let t = math::dot(math::sub(point, o), normal) / dn;
    (t > t_min && t < t_max).then_some(t)
}

/// The nearest `t` in `(t_min, t_max)` where the ray (unit `d`) meets the sphere.
#[inline]
pub fn intersect_sphere(o: Vec3, d: Vec3, center: Vec3, radius: f64, t_min: f64, t_max: f64) -> Option<f64> {
    let oc = math::sub(center, o);
    let b = math::dot(oc, d);
    // c = |oc|^2 - r^2, and the discriminant from the perpendicular distance
    // (|oc - b d|^2), which keeps precision for small spheres far away.
    let c = math::dot(oc, oc) - radius * radius;
    let perp = math::sub(oc, math::scale(d, b));
    let disc = radius * radius - math::dot(perp, perp);
    if disc < 0.0 {
        return None;
    }
    let q = b + math::sqrt(disc).copysign(b);
    let (t0, t1) = if q == 0.0 { (0.0, 0.0) } else { (c / q, q) };
    let (lo, hi) = if t0 <= t1 { (t0, t1) } else { (t1, t0) };
    if lo > t_min && lo < t_max {
        Some(lo)
    } else if hi > t_min && hi < t_max {
        Some(hi)
    } else {
        None
    }
}

/// Validated box corners.
pub fn check_box(min: Vec3, max: Vec3) -> Result<(), ParamError> {
    for k in 0..3 {
        finite("min", min[k])?;
        finite("max", max[k])?;
        if !(min[k] < max[k]) {
            return Err(ParamError::with_value(
                "max",
                "must exceed min in every coordinate",
                max[k],
            ));
        }
    }
    Ok(())
}

/// The box `[min, max]` as 12 triangles, transformed, outward winding.
pub fn box_triangles(min: Vec3, max: Vec3, xf: &Transform) -> [[Vec3; 3]; 12] {
    let corner = |k: usize| {
        xf.apply([
            if k & 1 != 0 { max[0] } else { min[0] },
            if k & 2 != 0 { max[1] } else { min[1] },
            if k & 4 != 0 { max[2] } else { min[2] },
        ])
    };
    // Faces as corner quads (counter-clockwise seen from outside).
    const QUADS: [[usize; 4]; 6] = [
        [0, 4, 6, 2], // -x
        [1, 3, 7, 5], // +x
        [0, 1, 5, 4], // -y
        [2, 6, 7, 3], // +y
        [0, 2, 3, 1], // -z
        [4, 5, 7, 6], // +z
    ];
    let mut out = [[[0.0; 3]; 3]; 12];
    for (f, q) in QUADS.iter().enumerate() {
        out[2 * f] = [corner(q[0]), corner(q[1]), corner(q[2])];
        out[2 * f + 1] = [corner(q[0]), corner(q[2]), corner(q[3])];
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sphere_hits_front_then_back() {
        let t = intersect_sphere([0.0, 0.0, -5.0], [0.0, 0.0, 1.0], [0.0; 3], 1.0, 0.0, f64::INFINITY);
        assert_eq!(t, Some(4.0));
        let t = intersect_sphere([0.0; 3], [0.0, 0.0, 1.0], [0.0; 3], 1.0, 0.0, f64::INFINITY);
        assert_eq!(t, Some(1.0));
        assert_eq!(
            intersect_sphere([0.0, 2.0, -5.0], [0.0, 0.0, 1.0], [0.0; 3], 1.0, 0.0, 1e9),
            None
        );
    }

    #[test]
    fn plane_hit_and_parallel_miss() {
        let t = intersect_plane([0.0, 2.0, 0.0], [0.0, -1.0, 0.0], [0.0; 3], [0.0, 1.0, 0.0], 0.0, 10.0);
        assert_eq!(t, Some(2.0));
        assert_eq!(
            intersect_plane([0.0, 2.0, 0.0], [1.0, 0.0, 0.0], [0.0; 3], [0.0, 1.0, 0.0], 0.0, 10.0),
            None
        );
    }

    #[test]
    fn rotate_y_turns_z_towards_x() {
        let xf = Transform::new([1.0, 0.0, 0.0], 90.0, [2.0; 3]).unwrap();
        let p = xf.apply([0.0, 0.0, 1.0]);
        assert!((p[0] - 3.0).abs() < 1e-15 && p[1] == 0.0 && p[2].abs() < 1e-15);
    }

    #[test]
    fn box_faces_point_outwards() {
        let tris = box_triangles([-1.0; 3], [1.0; 3], &Transform::default());
        for t in tris {
            let n = math::cross(math::sub(t[1], t[0]), math::sub(t[2], t[0]));
            let c = math::scale(math::add(math::add(t[0], t[1]), t[2]), 1.0 / 3.0);
            assert!(math::dot(n, c) > 0.0, "{t:?}");
        }
    }
}
