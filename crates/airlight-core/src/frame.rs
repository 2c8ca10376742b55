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
//! [0, 1) after it (`u > 0`). Both halves are bounded; `nu = 0` is `t = inf`.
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

use crate::error::EvalError;
use crate::light::{Light, Profile, Regime};
use crate::math::{self, Vec3};
use crate::medium::{Medium, Ray};
use crate::phase::Phase;
use crate::series::{Scalar, Series};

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
    pub side: Side,
    pub lo: f64,
    pub hi: f64,
}

/// The geometry of one ray, one light and one medium channel.
#[derive(Clone, Copy, Debug)]
pub struct Frame {
    pub sigma_s: f64,
    pub sigma_t: f64,
    pub phase: Phase,
    pub profile: Profile,
    pub t_min: f64,
    pub t_max: f64,
    /// Foot of the perpendicular.
    pub x_h: f64,
    /// Distance from the light to the ray line.
    pub h: f64,
    /// `sigma_t h`.
    pub big_h: f64,
    pub d_el: f64,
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
    pub nu_half: Option<Half>,
}

/// A frame, or the degenerate configuration of a light on the ray's line
/// (outside the segment), where every variable of the paper is singular but
/// the integral is elementary.
#[derive(Clone, Copy, Debug)]
pub enum Geometry {
    Frame(Frame),
    /// `h = 0`, light outside the segment: profile and phase are constant.
    OnLine(OnLine),
    /// Nothing to integrate: `sigma_s = 0` or `t_min = t_max`.
    Zero,
}

#[derive(Clone, Copy, Debug)]
pub struct OnLine {
    pub sigma_s: f64,
    pub sigma_t: f64,
    /// `I(cos_l) phase(mu)`, constant along the segment.
    pub f: f64,
    /// Distance from the light to the segment's near end (> 0).
    pub y_near: f64,
    /// Distance to the far end (may be infinite).
    pub y_far: f64,
    /// True when the segment lies before the light (`t < x_h`).
    pub before: bool,
    /// `sigma_t (t_min - x_h)`.
    pub log_shift: f64,
}

/// `h / (r + |t - x_h|)`, the half's variable at `t`, with `r = sqrt(h^2 + (t - x_h)^2)`.
#[inline]
pub fn var_at(h: f64, dt: f64) -> f64 {
    if dt.is_infinite() {
        return 0.0;
    }
    let r = math::hypot(h, dt);
    h / (r + math::abs(dt))
}

impl Geometry {
    pub fn new(ray: &Ray, medium: &Medium, light: &Light) -> Result<Geometry, EvalError> {
        if medium.sigma_s() == 0.0 || ray.t_min() == ray.t_max() {
            return Ok(Geometry::Zero);
        }
        let d = ray.direction();
        let lo = math::sub(light.position(), ray.origin());
        let x_h = math::dot(lo, d);
        // (l - o) x d / |d_raw|: the vector from the line to the light, turned
        // by 90 degrees; its length is h, computed without cancellation.
        let raw = ray.direction_raw();
        let cvec = math::scale(
            math::accurate_offset_cross(light.position(), ray.origin(), raw),
            1.0 / math::norm(raw),
        );
        let h = math::norm(cvec);
        let (t_min, t_max) = (ray.t_min(), ray.t_max());
        let sigma_t = medium.sigma_t();
        let log_shift = sigma_t * (t_min - x_h);
        if !(h > 0.0) || h < 1e-300 * math::abs(x_h).max(1.0) {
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
            let prof = light.profile().eval(cos_l);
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
        let (d_el, d_c, d_out) = match light.profile() {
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
            profile: light.profile(),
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

impl OnLine {
    /// The exact air-light: `sigma_s f Int e^{-sigma_t (t - t_min)} e^{-sigma_t y} / y^2 dt`.
    /// Before the light the two exponents sum to the constant `sigma_t (x_h - t_min)`;
    /// after it, `Int e^{-c y}/y^2 = e^{-c y}/y - c E1(c y)` with `c = 2 sigma_t`.
    pub fn value(&self) -> f64 {
        if self.f == 0.0 {
            return 0.0;
        }
        let base = self.sigma_s * self.f;
        if self.before {
            let inv = 1.0 / self.y_near - if self.y_far.is_finite() { 1.0 / self.y_far } else { 0.0 };
            base * math::exp(self.log_shift) * inv
        } else {
            let c = 2.0 * self.sigma_t;
            let anti = |y: f64| -> f64 {
                // e^{log_shift} (e^{-c y}/y - c E1(c y)) with log_shift = -sigma_t y_near... folded
                if y.is_infinite() {
                    return 0.0;
                }
                let e = math::exp(self.log_shift - c * y);
                let e1 = if c == 0.0 {
                    0.0
                } else {
                    c * crate::special::e1_scaled(c * y) * e
                };
                e / y - e1
            };
            base * (anti(self.y_near) - anti(self.y_far))
        }
    }
}

impl Frame {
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

    /// `cos_l` at `x` on a side (f64 or series).
    #[inline]
    pub fn cos_l<S: Scalar>(&self, side: Side, x: S) -> S {
        let x2 = x * x;
        let d = x2 + 1.0;
        let num = match side {
            Side::V => (x2 - 1.0) * self.d_el + x * (2.0 * self.d_c),
            Side::Nu => (-x2 + 1.0) * self.d_el + x * (2.0 * self.d_c),
        };
        num / d
    }

    /// The profile's regime on a piece, decided at its midpoint.
    #[inline]
    pub fn regime(&self, side: Side, x_mid: f64) -> Regime {
        match self.profile {
            Profile::Uniform => Regime::Full,
            p @ Profile::Cone { .. } => p.regime_omc(self.omc_l_at(side, x_mid)),
            p => p.regime(self.cos_l(side, x_mid)),
        }
    }

    /// `1 - cos_l = |p_hat - a|^2 / 2` as a sum of squares, from the
    /// components of the direction to the point, `u/sqrt(1+u^2) = A` and
    /// `1/sqrt(1+u^2) = B`, in the frame (d, e2, e3):
    /// `((A - d_el)^2 + (B - d_c)^2 + d_out^2) / 2`. A narrow cone's edge
    /// (`1 - cos_o` ~ 1e-6) keeps full relative accuracy, where
    /// `cos_l - cos_o` would keep only `eps/(1 - cos_o)`.
    #[inline]
    fn omc_from<S: Scalar>(&self, a: S, b: S) -> S {
        let da = a - self.d_el;
        let db = b - self.d_c;
        (da * da + db * db + self.d_out * self.d_out) * 0.5
    }

    /// `1 - cos_l` at a point.
    pub fn omc_l_at(&self, side: Side, x: f64) -> f64 {
        let d = 1.0 + x * x;
        let b = 2.0 * x / d;
        let a = match side {
            Side::V => (x * x - 1.0) / d,
            Side::Nu => (1.0 - x * x) / d,
        };
        self.omc_from(a, b)
    }

    /// `f = profile(cos_l) phase(mu)` on a piece in regime `regime`.
    #[inline]
    pub fn f<S: Scalar>(&self, side: Side, x: S, regime: Regime) -> S {
        if regime == Regime::Dark {
            return S::constant(0.0);
        }
        let x2 = x * x;
        let inv_d = (x2 + 1.0).recip();
        self.f_from_parts(side, x2 * inv_d, inv_d, x * inv_d, regime)
    }

    /// `f` from `x^2/D`, `1/D` and `x/D` (`D = 1 + x^2`), for values and
    /// series alike: `1 -+ mu` are `2 x^2/D` and `2/D` (the pair swaps
    /// between the sides), `u/sqrt(1+u^2) = +-(x^2 - 1)/D`, `1/sqrt(1+u^2) = 2x/D`.
    #[inline]
    fn f_from_parts<S: Scalar>(&self, side: Side, x2_d: S, inv_d: S, x_d: S, regime: Regime) -> S {
        let (omm, opm) = match side {
            Side::V => (x2_d * 2.0, inv_d * 2.0),
            Side::Nu => (inv_d * 2.0, x2_d * 2.0),
        };
        let ph = self.phase.eval_split(omm, opm);
        match regime {
            Regime::Smooth => {
                let a = match side {
                    Side::V => x2_d - inv_d,
                    Side::Nu => inv_d - x2_d,
                };
                ph * self.profile_smooth(a, x_d * 2.0)
            }
            _ => ph,
        }
    }

    /// The smooth branch of the profile from `A = u/sqrt(1+u^2)`, `B = 1/sqrt(1+u^2)`:
    /// `cos_l = d_el A + d_c B`; the cone through `1 - cos_l` ([`Self::omc_from`]).
    #[inline]
    fn profile_smooth<S: Scalar>(&self, a: S, b: S) -> S {
        match self.profile {
            Profile::Cone(_) => self.profile.eval_cone_omc(self.omc_from(a, b)),
            p => p.eval_smooth(a * self.d_el + b * self.d_c),
        }
    }

    /// `f` at a point, with the profile's clamps (for quadrature).
    #[inline]
    pub fn f_at(&self, side: Side, x: f64) -> f64 {
        self.f(side, x, self.regime(side, x))
    }

    /// Taylor coefficients of `f` about `x0` in the scaled variable
    /// `s = (x - x0)/scale`.
    ///
    /// The rational parts need no series division: with
    /// `1/(x - i) = sum_n (-scale s)^n / (x0 - i)^{n+1}`, `1/(1 + x^2)` is its
    /// imaginary part and `x/(1 + x^2)` its real part, `O(N)` in all, and
    /// `x^2/(1 + x^2) = x * (x/(1 + x^2))` keeps its small constant term exact.
    /// Only the phase function's and the profile's powers cost `O(N^2)`.
    #[inline]
    pub fn f_series<const N: usize>(&self, side: Side, x0: f64, scale: f64, regime: Regime) -> Series<N> {
        if regime == Regime::Dark {
            return Series::ZERO;
        }
        let mut inv_d = Series::<N>::ZERO;
        let mut x_d = Series::<N>::ZERO;
        // powers of 1/(x0 - i) times (-scale)^n
        let den = 1.0 + x0 * x0;
        let (mut pr, mut pi) = (x0 / den, 1.0 / den); // 1/(x0 - i) = (x0 + i)/(1 + x0^2)
        let (qr, qi) = (-scale * pr, -scale * pi);
        for n in 0..N {
            x_d.c[n] = pr;
            inv_d.c[n] = pi;
            let (nr, ni) = (pr * qr - pi * qi, pr * qi + pi * qr);
            pr = nr;
            pi = ni;
        }
        let mut x2_d = Series::<N>::ZERO;
        x2_d.c[0] = x0 * x_d.c[0];
        for n in 1..N {
            x2_d.c[n] = x0 * x_d.c[n] + scale * x_d.c[n - 1];
        }
        self.f_from_parts(side, x2_d, inv_d, x_d, regime)
    }

    /// The whole integrand of a half in its variable, including the
    /// prefactor: `pre e^{log_kernel} f / (1 + x^2)`.
    #[inline]
    pub fn integrand(&self, side: Side, x: f64) -> f64 {
        let k = self.log_kernel(side, x);
        if k == f64::NEG_INFINITY {
            return 0.0;
        }
        self.pre * math::exp(k) * self.f_at(side, x) / (1.0 + x * x)
    }

    /// The direct integrand of conventions.md section 1 at ray parameter `t`:
    /// `sigma_s e^{-sigma_t ((t - t_min) + r)} f / r^2`.
    #[inline]
    pub fn integrand_t(&self, t: f64) -> f64 {
        self.integrand_dt(t - self.x_h)
    }

    /// The same integrand as a function of `dt = t - x_h`, the distance past
    /// the foot: near a grazing light (`h` tiny) `t` itself cannot resolve the
    /// peak of width `h`, `dt` can.
    #[inline]
    pub fn integrand_dt(&self, dt: f64) -> f64 {
        if dt.is_infinite() {
            return 0.0;
        }
        let r = math::hypot(self.h, dt);
        let side = if dt < 0.0 { Side::V } else { Side::Nu };
        let x = var_at(self.h, dt);
        let e = math::exp(-self.sigma_t * ((dt + (self.x_h - self.t_min)) + r));
        if e == 0.0 {
            return 0.0;
        }
        self.sigma_s * e * self.f_at(side, x) / (r * r)
    }

    /// The kink positions of the profile inside `(lo, hi)` on a side, sorted.
    /// Returns the count (at most 4: two cosines, two roots each).
    pub fn kinks(&self, half: Half, out: &mut [f64; 4]) -> usize {
        let (cs, nc) = self.profile.kinks();
        let mut n = 0;
        for &c in &cs[..nc] {
            // v side: (d_el - c) x^2 + 2 d_c x - (d_el + c) = 0
            // nu side: (d_el + c) x^2 - 2 d_c x - (d_el - c) = 0
            let (a, b, cc) = match half.side {
                Side::V => (self.d_el - c, 2.0 * self.d_c, -(self.d_el + c)),
                Side::Nu => (self.d_el + c, -2.0 * self.d_c, -(self.d_el - c)),
            };
            let (roots, k) = quadratic_roots(a, b, cc);
            for &x in &roots[..k] {
                if x > half.lo && x < half.hi && n < 4 {
                    out[n] = x;
                    n += 1;
                }
            }
        }
        out[..n].sort_unstable_by(|a, b| a.partial_cmp(b).unwrap());
        n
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

/// Real roots of `a x^2 + b x + c` by the cancellation-free formula.
pub fn quadratic_roots(a: f64, b: f64, c: f64) -> ([f64; 2], usize) {
    if a == 0.0 {
        if b == 0.0 {
            return ([0.0; 2], 0);
        }
        return ([-c / b, 0.0], 1);
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return ([0.0; 2], 0);
    }
    let sq = math::sqrt(disc);
    let q = -0.5 * (b + if b >= 0.0 { sq } else { -sq });
    if q == 0.0 {
        return ([0.0, 0.0], 1);
    }
    ([q / a, c / q], 2)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame() -> (Ray, Medium, Light, Frame) {
        let ray = Ray::new([0.1, -3.0, 0.0], [0.05, 0.0, 1.0], 0.5, 20.0).unwrap();
        let medium = Medium::new(0.1, 0.2, Phase::HenyeyGreenstein { g: 0.6 }).unwrap();
        let light = Light::spot([1.0, 0.5, 6.0], [0.2, -1.0, 0.1], Profile::cone(20.0, 40.0).unwrap()).unwrap();
        let Geometry::Frame(f) = Geometry::new(&ray, &medium, &light).unwrap() else {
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
        let mut ks = [0.0; 4];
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
