//! Does a ray segment pass through the lit cone of a spot light?
//!
//! A spot light with axis `a` at `l` is dark outside the cone
//! `(p - l).a >= c |p - l|`, with `c = cos(outer_angle)` for the glTF cone
//! and `c = 0` (the front half-space) for `cos_power`; for a tabulated
//! profile `c` is the cosine below which it is zero (`Table::cos_dark_below`;
//! a table lit beyond 90 degrees is never culled). Along the segment
//! `p(t) = o + t d`, `f(t) = (p(t) - l).a - c |p(t) - l|` is a linear function
//! minus `c` times a convex one, so concave for `c >= 0` (always: angles are
//! at most 90 degrees). Its maximum on `[t0, t1]` is at the clamped
//! stationary point
//!
//! ```text
//! f'(t) = B - c (t - x_h)/sqrt((t - x_h)^2 + h^2) = 0
//!   =>  t* = x_h + h k/sqrt(1 - k^2),  k = B/c,  |k| < 1,
//! ```
//!
//! (`B = d.a`, `x_h = (l - o).d`, `h` the distance from `l` to the line) and
//! at an end point otherwise. The segment is dark, so its air-light is exactly
//! 0, when that maximum is below `-1e-9 (1 + |o - l| + t)`; the margin keeps
//! the test conservative against rounding.

use crate::light::{Light, Profile};
use crate::math::{self, Vec3};

/// False only when the light's profile is zero on the whole segment
/// `[t0, t1]` (`t1` may be infinite) of the ray `o + t d` (unit `d`).
pub fn segment_may_be_lit(light: &Light, o: Vec3, d: Vec3, t0: f64, t1: f64) -> bool {
    let c = match light.profile_ref() {
        Profile::Uniform => return true,
        Profile::CosPower { .. } => 0.0,
        Profile::Cone(k) => k.cos_outer().max(0.0),
        // dark for cos_l <= c; below c = 0 the test's concavity fails
        Profile::Tabulated(t) => {
            let c = t.cos_dark_below();
            if c < 0.0 {
                return true;
            }
            c
        }
    };
    let a = light.axis();
    let lo = math::sub(light.position(), o);
    let x_h = math::dot(lo, d);
    let q = math::sub(lo, math::scale(d, x_h));
    let h = math::norm(q);
    let b = math::dot(d, a);
    // f(t) = (o - l).a + t B - c sqrt((t - x_h)^2 + h^2)
    let a0 = -math::dot(lo, a);
    let f = |t: f64| a0 + t * b - c * math::hypot_plain(t - x_h, h);
    let margin = |t: f64| 1e-9 * (1.0 + math::norm(lo) + t.abs());
    if t1.is_infinite() && b >= c {
        // f grows (or tends to a constant) without bound: treat as lit.
        return true;
    }
    let t_star = if c > 0.0 && b.abs() < c {
        let k = b / c;
        x_h + h * k / math::sqrt(1.0 - k * k)
    } else if b >= c {
        t1
    } else {
        t0
    };
    let t = t_star.clamp(t0, t1);
    f(t) > -margin(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Dense sampling of the profile along the segment.
    fn sampled_lit(light: &Light, o: Vec3, d: Vec3, t1: f64) -> bool {
        (0..=20000).any(|k| {
            let t = t1 * k as f64 / 20000.0;
            light.profile_towards(math::add(o, math::scale(d, t))) > 0.0
        })
    }

    #[test]
    fn never_rejects_a_lit_segment() {
        let mut u = crate::test_util::uniform(7);
        let mut r = || u() * 2.0 - 1.0;
        let mut rejected = 0;
        for k in 0..2000 {
            let profile = if k % 2 == 0 {
                Profile::cone(10.0 * (r() + 1.0), 25.0 + 20.0 * (r() + 1.0)).unwrap()
            } else {
                Profile::cos_power(3.0).unwrap()
            };
            let light = Light::spot([r() * 5.0, r() * 5.0, r() * 5.0], [r(), r(), r() + 0.01], profile).unwrap();
            let o = [r() * 5.0, r() * 5.0, r() * 5.0];
            let d = math::normalize([r(), r(), r()]).unwrap();
            let t1 = 10.0 * (r() + 1.0);
            let may = segment_may_be_lit(&light, o, d, 0.0, t1);
            if !may {
                rejected += 1;
                assert!(!sampled_lit(&light, o, d, t1), "case {k}: rejected a lit segment");
            }
        }
        assert!(rejected > 200, "the test rejects too little to be useful: {rejected}");
    }

    #[test]
    fn ray_behind_a_downward_spot_is_dark() {
        let light = Light::spot([0.0, 5.0, 0.0], [0.0, -1.0, 0.0], Profile::cone(10.0, 20.0).unwrap()).unwrap();
        // A horizontal ray above the light.
        assert!(!segment_may_be_lit(
            &light,
            [-10.0, 6.0, 0.0],
            [1.0, 0.0, 0.0],
            0.0,
            f64::INFINITY
        ));
        // A ray through the axis below it.
        assert!(segment_may_be_lit(
            &light,
            [-10.0, 1.0, 0.0],
            [1.0, 0.0, 0.0],
            0.0,
            f64::INFINITY
        ));
        // Unbounded ray heading down into the cone.
        assert!(segment_may_be_lit(
            &light,
            [0.0, 10.0, 0.0],
            [0.0, -1.0, 0.0],
            0.0,
            f64::INFINITY
        ));
    }
}
