//! The ray-light frame: the paper's variables in the contract's notation.
//!
//! With `x_h = (l - o) . d` the foot of the perpendicular, `h` the distance
//! from the light to the ray line, `u = (t - x_h)/h`, the air-light is
//!
//! ```text
//! L_m = (2 sigma_s / h) e^{sigma_t (t_min - x_h)} [ Int_v e^{-H v} f(v) / (1 + v^2) dv
//!                                              + Int_nu e^{-H / nu} f(nu) / (1 + nu^2) dnu ]
//! ```
//!
//! with `H = sigma_t h`, `v = u + sqrt(1 + u^2)` in (0, 1] on the part of the
//! segment before the foot (`u < 0`) and `nu = -w = sqrt(1 + u^2) - u = 1/v` in
//! \[0, 1) after it (`u > 0`). Both halves are bounded; `nu = 0` is `t = inf`.
//! The paper writes the second half in `w = -nu`; `nu` keeps every domain inside
//! (0, 1] and the formulas of the two halves nearly symmetric.
//!
//! On each half, `f = profile(cos_l) phase(mu)` is a rational function of `x`:
//!
//! | | v side | nu side |
//! |---|---|---|
//! | `1 - mu` | `2 x^2 / (1 + x^2)` | `2 / (1 + x^2)` |
//! | `1 + mu` | `2 / (1 + x^2)` | `2 x^2 / (1 + x^2)` |
//! | `cos_l` | `(d_el (x^2 - 1) + 2 d_c x) / (1 + x^2)` | `(d_el (1 - x^2) + 2 d_c x) / (1 + x^2)` |
//! | kernel exponent | `-H x` | `-H / x` |
//!
//! so a cone boundary `cos_l = c` is a root of `(d_el - c) x^2 + 2 d_c x - (d_el + c)`
//! (v side) or `(d_el + c) x^2 - 2 d_c x - (d_el - c)` (nu side).
//!
//! Hazards handled here: `v` and `nu` are computed as `h / (r + |t - x_h|)`,
//! never as a difference; `h` comes from a cross product; the exponent
//! `sigma_t (t_min - x_h) - H x` is kept as one number (it is `<= 0` at the
//! start of each half), never as a product of an overflowing and an
//! underflowing exponential.

//!
//! The module by concern: this file (the frame, its halves and the map
//! between `t` and the half variables), `build.rs` (the frame from a ray, a
//! medium and a light), `integrand.rs` (`f = profile phase` and the
//! integrand), `series.rs` (the Taylor series of `f`), `kinks.rs` (profile
//! kinks and the quadratic solver), `online.rs` (the closed form for a light
//! on the ray's line).

mod build;
mod integrand;
mod kinks;
mod online;
mod series;

pub(crate) use build::{line_offset, on_line};
pub use kinks::{quadratic_roots, ANALYTIC_KINKS, MAX_KINKS};
pub use online::OnLine;

use crate::light::Profile;
use crate::math::{self, Vec3};
use crate::medium::Ray;
use crate::phase::Phase;

/// Which half of the dual formulation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// Before the foot of the perpendicular: `v` in (0, 1].
    V,
    /// After it: `nu = 1/v` in [0, 1).
    Nu,
}

/// A half's domain `[lo, hi]` in its variable.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Half {
    /// Which half.
    pub side: Side,
    /// Lower end, in the half's variable (`v` or `nu`), `>= 0`.
    pub lo: f64,
    /// Upper end, `<= 1`.
    pub hi: f64,
}

/// The geometry of one ray, one light and one medium channel. It borrows the
/// light's profile (a tabulated one is about 1.5 kB inline, and copying it
/// into every frame was a fifth of the closed form's cost).
#[derive(Clone, Copy, Debug)]
pub struct Frame<'a> {
    /// Scattering coefficient, 1/length.
    pub sigma_s: f64,
    /// Extinction coefficient, 1/length.
    pub sigma_t: f64,
    /// The medium's phase function.
    pub phase: Phase,
    /// The light's profile.
    pub profile: &'a Profile,
    /// Start of the segment (ray parameter).
    pub t_min: f64,
    /// End of the segment (may be infinite).
    pub t_max: f64,
    /// Foot of the perpendicular.
    pub x_h: f64,
    /// Distance from the light to the ray line.
    pub h: f64,
    /// `sigma_t h`.
    pub big_h: f64,
    /// The light's axis along the ray direction, `a . d`.
    pub d_el: f64,
    /// The axis along the unit vector from the foot towards the light, `a . e2`.
    pub d_c: f64,
    /// The axis' component out of the plane of the ray and the light,
    /// `a . (d x e2)` with `e2 = -q/h`: with `d_el`, `d_c` it gives
    /// `1 - cos_l` as a sum of squares.
    pub d_out: f64,
    /// `2 sigma_s / h`.
    pub pre: f64,
    /// `sigma_t (t_min - x_h)`.
    pub log_shift: f64,
    /// The two halves (`None` where the segment has no part on that side).
    pub v_half: Option<Half>,
    /// The `nu` half (after the foot).
    pub nu_half: Option<Half>,
}

/// A frame, or the degenerate configuration of a light on the ray's line
/// (outside the segment), where every variable of the paper is singular but
/// the integral is elementary.
// the frame carries the light's profile, a tabulated one inline
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Copy, Debug)]
pub enum Geometry<'a> {
    /// The general case.
    Frame(Frame<'a>),
    /// `h = 0`, light outside the segment: profile and phase are constant.
    OnLine(OnLine),
    /// Nothing to integrate: `sigma_s = 0` or `t_min = t_max`.
    Zero,
}

/// `h / (r + |t - x_h|)`, the half's variable at `t`, with `r = sqrt(h^2 + (t - x_h)^2)`
/// by [`math::hypot_plain`] (within 2 u; the frame's ends, four a frame, were a
/// sixth of the closed form's cost with libm's `hypot`); relative error at most 4 u.
#[inline]
pub fn var_at(h: f64, dt: f64) -> f64 {
    if dt.is_infinite() {
        return 0.0;
    }
    if dt == 0.0 {
        // the foot, where a half ends: `h / (hypot(h, 0) + 0)`, exactly 1
        return 1.0;
    }
    let r = math::hypot_plain(h, dt);
    h / (r + math::abs(dt))
}

impl Frame<'_> {
    /// The frame of the same ray and light in another channel of an RGB
    /// medium (the same phase), with scattering `sigma_s > 0` and extinction
    /// `sigma_t`: only the coefficients and what is made of them (`big_h`,
    /// `pre`, `log_shift`) change, each by the same operation as in
    /// [`Geometry::new`], so the result is bit for bit the frame that
    /// [`Geometry::new`] builds for that channel (the geometry does not
    /// depend on the coefficients).
    pub(crate) fn with_channel(&self, sigma_s: f64, sigma_t: f64) -> Self {
        Frame {
            sigma_s,
            sigma_t,
            big_h: sigma_t * self.h,
            pre: 2.0 * sigma_s / self.h,
            log_shift: sigma_t * (self.t_min - self.x_h),
            ..*self
        }
    }

    /// The halves present, in order of `t`.
    pub fn halves(&self) -> impl Iterator<Item = Half> {
        self.v_half.into_iter().chain(self.nu_half)
    }

    /// The kernel's exponent at `x`, including `log_shift`: `<= 0` everywhere.
    #[inline]
    pub fn log_kernel(&self, side: Side, x: f64) -> f64 {
        match side {
            Side::V => self.log_shift - self.big_h * x,
            Side::Nu => {
                if x <= 0.0 {
                    f64::NEG_INFINITY
                } else {
                    self.log_shift - self.big_h / x
                }
            }
        }
    }

    /// `t - x_h` at variable `x` of a side.
    pub fn dt_at(&self, side: Side, x: f64) -> f64 {
        if x <= 0.0 {
            return if side == Side::Nu {
                f64::INFINITY
            } else {
                f64::NEG_INFINITY
            };
        }
        let u = 0.5 * (x - 1.0 / x);
        match side {
            Side::V => self.h * u,
            Side::Nu => -self.h * u,
        }
    }

    /// The ray parameter `t` at variable `x` of a side.
    pub fn t_at(&self, side: Side, x: f64) -> f64 {
        self.x_h + self.dt_at(side, x)
    }

    /// The ray point's position `p(t)` for diagnostics.
    pub fn point_at(&self, ray: &Ray, t: f64) -> Vec3 {
        ray.at(t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::light::Light;
    use crate::medium::Medium;
    use crate::series::Series;

    fn frame() -> (Ray, Medium, Light, Frame<'static>) {
        let ray = Ray::new([0.1, -3.0, 0.0], [0.05, 0.0, 1.0], 0.5, 20.0).unwrap();
        let medium = Medium::new(0.1, 0.2, Phase::HenyeyGreenstein { g: 0.6 }).unwrap();
        let light = Light::spot([1.0, 0.5, 6.0], [0.2, -1.0, 0.1], Profile::cone(20.0, 40.0).unwrap()).unwrap();
        // the frame borrows the light's profile: a test's light may live for ever
        let light_ref: &'static Light = std::boxed::Box::leak(std::boxed::Box::new(light));
        let Geometry::Frame(f) = Geometry::new(&ray, &medium, light_ref).unwrap() else {
            panic!()
        };
        (ray, medium, light, f)
    }

    #[test]
    fn variables_reproduce_the_geometry() {
        let (ray, medium, light, f) = frame();
        for (side, x) in [(Side::V, 0.3), (Side::V, 0.97), (Side::Nu, 0.5), (Side::Nu, 0.05)] {
            let t = f.t_at(side, x);
            let p = ray.at(t);
            let dl = math::sub(p, light.position());
            let r = math::norm(dl);
            let cos_l = math::dot(dl, light.axis()) / r;
            let mu = -math::dot(dl, ray.direction()) / r;
            assert!((f.cos_l(side, x) - cos_l).abs() < 1e-13, "{side:?} {x}");
            let ph = medium.phase().eval(mu) * light.profile().eval(cos_l);
            assert!((f.f_at(side, x) - ph).abs() < 1e-12 * ph.max(1e-300), "{side:?} {x}");
            // x back from t
            let back = var_at(f.h, t - f.x_h);
            assert!((back - x).abs() < 1e-14);
            // kernel exponent = -sigma_t ((t - t_min) + r)
            let want = -medium.sigma_t() * ((t - ray.t_min()) + r);
            assert!((f.log_kernel(side, x) - want).abs() < 1e-12);
        }
    }

    #[test]
    fn fast_series_matches_generic_series() {
        let (_, _, _, f) = frame();
        for side in [Side::V, Side::Nu] {
            for &(x0, r) in &[(0.5, 0.5), (0.03, 0.01), (0.9, 0.1)] {
                let regime = f.regime(side, x0);
                let fast: Series<12> = f.f_series(side, x0, r, regime);
                let slow: Series<12> = f.f(side, Series::<12>::variable(x0, r), regime);
                for k in 0..12 {
                    let scale = slow.c.iter().fold(0.0f64, |m, c| m.max(c.abs()));
                    assert!(
                        (fast.c[k] - slow.c[k]).abs() <= 1e-13 * scale,
                        "{side:?} x0={x0} k={k}: {} vs {}",
                        fast.c[k],
                        slow.c[k]
                    );
                }
            }
        }
    }

    #[test]
    fn kinks_are_cone_boundaries() {
        let (_, _, light, f) = frame();
        let Profile::Cone(cone) = light.profile() else { panic!() };
        let (cos_inner, cos_outer) = (cone.cos_inner(), cone.cos_outer());
        let mut ks = [0.0; MAX_KINKS];
        let mut found = 0;
        for half in f.halves() {
            let n = f.kinks(half, &mut ks);
            for &x in &ks[..n] {
                let c = f.cos_l(half.side, x);
                assert!((c - cos_inner).abs() < 1e-12 || (c - cos_outer).abs() < 1e-12);
                found += 1;
            }
        }
        assert!(found >= 1);
    }

    #[test]
    fn quadratic_roots_no_cancellation() {
        let (r, n) = quadratic_roots(1.0, -1e8, 1.0);
        assert_eq!(n, 2);
        let small = r[0].min(r[1]);
        assert!((small - 1e-8).abs() < 1e-22);
    }
}
