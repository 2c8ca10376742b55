//! The frame of one ray, one light and one medium channel
//! ([`Geometry::new`]): the foot of the perpendicular, `h` from a compensated
//! cross product, the light's axis in the frame, the two halves; or the
//! degenerate configurations ([`Geometry::OnLine`], [`Geometry::Zero`]).

use super::{var_at, Frame, Geometry, Half, OnLine, Side};
use crate::error::EvalError;
use crate::light::{Light, Profile};
use crate::math;
use crate::medium::{Medium, Ray};

impl<'a> Geometry<'a> {
    /// The frame of `ray`, `medium` and `light`, or a degenerate case;
    /// `LightOnSegment` where the light lies on the segment.
    // (inline: built in its caller's frame, not copied out of a return slot)
    #[inline]
    pub fn new(ray: &Ray, medium: &Medium, light: &'a Light) -> Result<Geometry<'a>, EvalError> {
        Self::build(ray, medium, light, false)
    }

    /// [`Geometry::new`] with `h` by the plain root of the sum of squares
    /// (within 2.5 u, against 2 u for two `hypot` calls, which cost 30 ns):
    /// the closed form's frame (`auto` and `closed_form` for a point light in
    /// an isotropic medium), where a few ulps of `h` are rounding like the
    /// rest; every other method keeps `h` as the reference data saw it.
    /// (Only the tests build it now: the closed form's direct path,
    /// `closed_form::Ends::new`, computes this frame's numbers without the
    /// frame, and its test holds the two equal bit for bit.)
    #[cfg(test)]
    pub(crate) fn new_plain_h(ray: &Ray, medium: &Medium, light: &'a Light) -> Result<Geometry<'a>, EvalError> {
        Self::build(ray, medium, light, true)
    }

    #[inline(always)]
    fn build(ray: &Ray, medium: &Medium, light: &'a Light, plain_h: bool) -> Result<Geometry<'a>, EvalError> {
        if medium.sigma_s() == 0.0 || ray.t_min() == ray.t_max() {
            return Ok(Geometry::Zero);
        }
        let d = ray.direction();
        let (x_h, cvec, h) = line_offset(ray, light, plain_h);
        let (t_min, t_max) = (ray.t_min(), ray.t_max());
        let sigma_t = medium.sigma_t();
        let log_shift = sigma_t * (t_min - x_h);
        if on_line(x_h, h) {
            // light on the ray's line
            if x_h >= t_min && x_h <= t_max {
                return Err(EvalError::LightOnSegment);
            }
            let before = t_max < x_h;
            let (y_near, y_far) = if before {
                (x_h - t_max, x_h - t_min)
            } else {
                (t_min - x_h, t_max - x_h)
            };
            // direction from light to the points: -d before, +d after
            let cos_l = if before {
                -math::dot(d, light.axis())
            } else {
                math::dot(d, light.axis())
            };
            let prof = light.profile_ref().eval(cos_l);
            // mu = (p - l).(-d)/r = +1 before the light, -1 after
            let ph = if before {
                medium.phase().eval_split(0.0, 2.0)
            } else {
                medium.phase().eval_split(2.0, 0.0)
            };
            return Ok(Geometry::OnLine(OnLine {
                sigma_s: medium.sigma_s(),
                sigma_t,
                f: prof * ph,
                y_near,
                y_far,
                before,
                log_shift,
            }));
        }
        let (d_el, d_c, d_out) = match light.profile_ref() {
            Profile::Uniform => (0.0, 0.0, 0.0),
            _ => {
                // q = l - o - x_h d = d x ((l - o) x d), free of cancellation
                let q = math::cross(d, cvec);
                let e2 = math::scale(q, -1.0 / h);
                let e3 = math::cross(d, e2);
                (
                    math::dot(d, light.axis()),
                    math::dot(e2, light.axis()),
                    math::dot(e3, light.axis()),
                )
            }
        };
        let v_half = if t_min < x_h {
            Some(Half {
                side: Side::V,
                lo: var_at(h, t_min - x_h),
                hi: var_at(h, t_max.min(x_h) - x_h),
            })
        } else {
            None
        };
        let nu_half = if t_max > x_h {
            Some(Half {
                side: Side::Nu,
                lo: var_at(h, t_max - x_h),
                hi: var_at(h, t_min.max(x_h) - x_h),
            })
        } else {
            None
        };
        Ok(Geometry::Frame(Frame {
            sigma_s: medium.sigma_s(),
            sigma_t,
            phase: medium.phase(),
            profile: light.profile_ref(),
            t_min,
            t_max,
            x_h,
            h,
            big_h: sigma_t * h,
            d_el,
            d_c,
            d_out,
            pre: 2.0 * medium.sigma_s() / h,
            log_shift,
            v_half,
            nu_half,
        }))
    }
}

/// True where the light counts as on the ray's line (`h` zero, NaN, or below
/// `1e-300 max(|x_h|, 1)`): [`Geometry::OnLine`] or `LightOnSegment`.
#[inline(always)]
pub(crate) fn on_line(x_h: f64, h: f64) -> bool {
    !(h > 0.0) || h < 1e-300 * math::abs(x_h).max(1.0)
}

/// `(x_h, c, h)`: the foot of the perpendicular `x_h = (l - o) . d`, the vector
/// `c = (l - o) x d / |d_raw|` from the line to the light turned by 90 degrees
/// (from [`math::accurate_offset_cross`] on the direction as given: a few ulps
/// of its own length, however close the light is to the line) and its length
/// `h`: by two `hypot` calls (within 2 u of `|c|`), or with `plain_h` by the
/// plain root of the sum of squares where that can neither under- nor overflow
/// (within 2.5 u). [`Geometry::new`] and the closed form's direct path
/// ([`crate::eval::closed_form::Ends::new`]) share it.
#[inline(always)]
pub(crate) fn line_offset(ray: &Ray, light: &Light, plain_h: bool) -> (f64, math::Vec3, f64) {
    let d = ray.direction();
    let lo = math::sub(light.position(), ray.origin());
    let x_h = math::dot(lo, d);
    // (l - o) x d / |d_raw|: the vector from the line to the light, turned
    // by 90 degrees; its length is h, computed without cancellation.
    let raw = ray.direction_raw();
    let cvec = math::scale(
        math::accurate_offset_cross(light.position(), ray.origin(), raw),
        ray.inv_norm_raw(),
    );
    // (two hypot calls, about 15 ns each here, a fifth of the closed form's
    // time: for every method but the closed form h stays as the reference
    // data saw it, since the plain root of the sum of squares (2.5 u) moved
    // gauss_legendre's median error on the mpmath lines from 2.8e-15 to
    // 3.0e-15, and a double-double root with a Newton step (half an ulp)
    // to 1.2e-14: on the thick lines a one-ulp change of h moves the
    // value by about H ulps)
    let h = if plain_h {
        let s2 = math::dot(cvec, cvec);
        if (math::PLAIN_MIN..=f64::MAX).contains(&s2) {
            math::sqrt(s2)
        } else {
            math::norm(cvec)
        }
    } else {
        math::norm(cvec)
    };
    (x_h, cvec, h)
}
