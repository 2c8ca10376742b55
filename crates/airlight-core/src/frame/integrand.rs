//! `f = profile(cos_l) phase(mu)` on each half, for values and series alike,
//! and the whole integrand in the half variables, in `t` and in `dt = t - x_h`
//! (the table of the rational forms is in the module docs of [`super`]).

use super::{Frame, Side};
use crate::light::{Profile, Regime};
use crate::math;
use crate::series::Scalar;

impl Frame<'_> {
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
            Profile::Cone(k) if k.by_cos() => self.profile.regime(self.cos_l(side, x_mid)),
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
    pub(super) fn f_from_parts<S: Scalar>(&self, side: Side, x2_d: S, inv_d: S, x_d: S, regime: Regime) -> S {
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
            Regime::Interval(_) => {
                let a = match side {
                    Side::V => x2_d - inv_d,
                    Side::Nu => inv_d - x2_d,
                };
                ph * self.profile.eval_regime(regime, a * self.d_el + x_d * (2.0 * self.d_c))
            }
            _ => ph,
        }
    }

    /// The smooth branch of the profile from `A = u/sqrt(1+u^2)`, `B = 1/sqrt(1+u^2)`:
    /// `cos_l = d_el A + d_c B`; a narrow cone through `1 - cos_l`
    /// ([`Self::omc_from`]), a wide one through `cos_l` ([`crate::light::Cone::by_cos`]).
    #[inline]
    fn profile_smooth<S: Scalar>(&self, a: S, b: S) -> S {
        match self.profile {
            Profile::Cone(k) if !k.by_cos() => self.profile.eval_cone_omc(self.omc_from(a, b)),
            p => p.eval_smooth(a * self.d_el + b * self.d_c),
        }
    }

    /// `f` at a point, with the profile's clamps (for quadrature).
    #[inline]
    pub fn f_at(&self, side: Side, x: f64) -> f64 {
        self.f(side, x, self.regime(side, x))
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
        // var_at's variable from this r (libm's hypot: the reference's integrand)
        let x = self.h / (r + math::abs(dt));
        let e = math::exp(-self.sigma_t * ((dt + (self.x_h - self.t_min)) + r));
        if e == 0.0 {
            return 0.0;
        }
        self.sigma_s * e * self.f_at(side, x) / (r * r)
    }
}
