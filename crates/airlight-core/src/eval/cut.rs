//! `auto`'s cut of the kernel's tail: in a thick medium the part of the
//! segment where `e^{kernel}` has fallen far below its largest value is
//! dropped, with a rigorous bound of what is dropped.
//!
//! In the `v` form of both halves (`v` itself before the foot, `v = 1/nu`
//! after it, where `dnu/(1 + nu^2) = dv/(1 + v^2)`) the kernel is the same
//! decreasing exponential `e^{log_shift - H v}`, so "the kernel below a level"
//! is one tail `v > v_cut` of each half. With `F_h` an upper bound of
//! `f = profile phase` on half `h` (below), the dropped integral of that
//! half, starting at `x_c = max(v_cut, the half's smallest v)`, is at most
//!
//! ```text
//! D_h = Int_{x_c}^inf e^{log_shift - H v} F_h / (1 + v^2) dv
//!     <= F_h e^{log_shift - H x_c} / (H (1 + x_c^2))          (1/(1 + v^2) decreasing for v > 0)
//! ```
//!
//! `F_h` is rigorous: profile at most 1 (point light, cone, `cos^e`; a
//! tabulated profile: its largest knot value, the Fritsch-Carlson cubic being
//! monotone between knots) times the phase's maximum over the half's range of
//! `mu` (`mu = (1 - v^2)/(1 + v^2)` before the foot, `(nu^2 - 1)/(1 + nu^2)`
//! after it: monotone in the variable, so the range comes from the half's
//! ends; HG, Schlick and Rayleigh take their maximum over an interval at an
//! end; double HG: the sum of its components' maxima; Cornette-Shanks: the
//! product of the maxima of its two monotone factors), rounded up by 1e-12.
//!
//! **The choice of `v_cut`** is a priori, from an estimate of the total: the
//! dominant end `v*` (the smallest `v` of either half, where the kernel is
//! largest) and `g* = f(v*)/(1 + v*^2)` there,
//! `I_est = e^{log_shift - H v*} g* min(w, 1/H) / 2` (`w`: that half's span in
//! `v`; the kernel's integral over it is at least that when `f` stays near
//! `g*`), and `v_cut` where `(F_V + F_nu) e^{log_shift - H v_cut} / H =
//! CUT_SHARE tolerance CUT_MARGIN I_est`. **The check is a posteriori**: after
//! the kept pieces are integrated, `sum D_h <= CUT_SHARE tolerance |total|`
//! (the integrand is positive, the total is the computed one, the same
//! judgement as the Gauss pieces' in `eval/bound.rs`); if it fails (`f` falls
//! off steeply from `v*`, or is dark there), the evaluation is redone without
//! a cut. The bound `sum D_h` is added to the reported error estimate.
//!
//! No cut where it cannot help (`H <= 1`: every half spans at most 1 in `v`),
//! where `g*` is not positive (a spot dark at the dominant end), or where no
//! bound `F_h` is finite.

use crate::frame::{Frame, Side};
use crate::light::Profile;
use crate::math;
use crate::phase::Phase;

/// The share of the relative tolerance given to the dropped tail.
pub(crate) const CUT_SHARE: f64 = 0.25;

/// The factor by which the a-priori estimate `I_est` is lowered before
/// `v_cut` is chosen (so that the a-posteriori check rarely fails: an
/// estimate 100x too high still passes).
const CUT_MARGIN: f64 = 1e-2;

/// The cut of one evaluation: `v_cut = inf` keeps everything.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Cut {
    /// The kept part is `v <= v_cut` (`nu >= 1/v_cut`).
    pub(crate) v_cut: f64,
    /// `F_h` of the `v` and `nu` halves.
    f_max: [f64; 2],
}

impl Cut {
    /// Keeps the whole segment.
    pub(crate) const NONE: Cut = Cut {
        v_cut: f64::INFINITY,
        f_max: [0.0; 2],
    };

    /// The cut for `f` at relative `tolerance` (module docs), or [`Cut::NONE`].
    pub(crate) fn new(f: &Frame, tolerance: f64) -> Cut {
        let h = f.big_h;
        if !(h > 1.0) || !h.is_finite() {
            return Cut::NONE;
        }
        let p_max = profile_max(f.profile);
        if !p_max.is_finite() {
            return Cut::NONE;
        }
        let mut f_max = [0.0; 2];
        // the dominant end: (side, variable, v form, span in v)
        let mut best: Option<(Side, f64, f64, f64)> = None;
        for half in f.halves() {
            let (i, v_lo, w) = match half.side {
                Side::V => (0, half.lo, half.hi - half.lo),
                Side::Nu => (1, 1.0 / half.hi, 1.0 / half.lo - 1.0 / half.hi),
            };
            f_max[i] = p_max * phase_max(f.phase, half.side, half.lo, half.hi) * (1.0 + 1e-12);
            let x = match half.side {
                Side::V => half.lo,
                Side::Nu => half.hi,
            };
            if best.is_none_or(|b| v_lo < b.2) {
                best = Some((half.side, x, v_lo, w));
            }
        }
        let Some((side, x, v_star, w)) = best else {
            return Cut::NONE;
        };
        let g_star = f.f_at(side, x) / (1.0 + x * x);
        let sum_f = f_max[0] + f_max[1];
        if !(g_star > 0.0) || !sum_f.is_finite() || !v_star.is_finite() {
            return Cut::NONE;
        }
        // I_est without e^{log_shift - H v*}
        let i_est = g_star * 0.5 * w.min(1.0 / h);
        // sum_f e^{-H (v_cut - v*)} / H = CUT_SHARE tolerance CUT_MARGIN i_est
        let l = math::ln(sum_f / (h * CUT_SHARE * tolerance * CUT_MARGIN * i_est));
        if !(l > 0.0) {
            return Cut::NONE;
        }
        Cut {
            v_cut: v_star + l / h,
            f_max,
        }
    }

    /// The kept part of the piece `[a, b]` of `side`, or `None` when all of it is cut.
    #[inline]
    pub(crate) fn clip(&self, side: Side, a: f64, b: f64) -> Option<(f64, f64)> {
        match side {
            Side::V => (a < self.v_cut).then(|| (a, b.min(self.v_cut))),
            Side::Nu => {
                let nu_cut = 1.0 / self.v_cut;
                (b > nu_cut).then(|| (a.max(nu_cut), b))
            }
        }
    }

    /// `sum D_h` (module docs): a bound of the integral dropped, without the
    /// frame's factor `pre`; 0 when nothing is cut.
    pub(crate) fn dropped(&self, f: &Frame) -> f64 {
        if self.v_cut == f64::INFINITY {
            return 0.0;
        }
        let mut d = 0.0;
        for half in f.halves() {
            let (i, v_lo, v_hi) = match half.side {
                Side::V => (0, half.lo, half.hi),
                Side::Nu => (1, 1.0 / half.hi, 1.0 / half.lo),
            };
            if v_hi > self.v_cut {
                let x = self.v_cut.max(v_lo);
                d += self.f_max[i] * math::exp(f.log_shift - f.big_h * x) / (f.big_h * (1.0 + x * x));
            }
        }
        d
    }
}

/// An upper bound of the profile (module docs), `inf` where none is known.
fn profile_max(p: &Profile) -> f64 {
    match p {
        Profile::Uniform | Profile::CosPower { .. } | Profile::Cone(_) => 1.0,
        Profile::Tabulated(t) => t.values().iter().fold(0.0f64, |m, &y| m.max(y)),
    }
}

/// `(1 - mu, 1 + mu)` at `x` of a side (module docs of [`crate::frame`]).
fn split(side: Side, x: f64) -> (f64, f64) {
    let d = 1.0 + x * x;
    let (a, b) = (2.0 * x * x / d, 2.0 / d);
    match side {
        Side::V => (a, b),
        Side::Nu => (b, a),
    }
}

/// The phase's maximum over the `mu` of a half `[lo, hi]` of `side` (module docs).
///
/// Henyey-Greenstein and Schlick are monotone in `mu` (increasing where `g`
/// or `k` is at least 0, decreasing below), so each is evaluated once, at
/// the end of larger `mu` (smaller `1 - mu`) or of smaller `mu` (smaller
/// `1 + mu`): their `eval_split` is a monotone function of that one argument
/// (`hg_base` and Schlick's `d` are `t a + b` with `a > 0` in it). Rayleigh's
/// `1 + mu^2` is cheap at both ends.
fn phase_max(phase: Phase, side: Side, lo: f64, hi: f64) -> f64 {
    let (e0, e1) = (split(side, lo), split(side, hi));
    let at_ends = |p: Phase| p.eval_split(e0.0, e0.1).max(p.eval_split(e1.0, e1.1));
    // one evaluation at the end where a family increasing (`up`) or
    // decreasing in mu peaks: the smaller 1 - mu, or the smaller 1 + mu
    let monotone = |p: Phase, up: bool| {
        let first = if up { e0.0 <= e1.0 } else { e0.1 <= e1.1 };
        let e = if first { e0 } else { e1 };
        p.eval_split(e.0, e.1)
    };
    match phase {
        Phase::Isotropic | Phase::Rayleigh => at_ends(phase),
        Phase::HenyeyGreenstein { g } => monotone(phase, g >= 0.0),
        Phase::Schlick { k } => monotone(phase, k >= 0.0),
        Phase::DoubleHg { g1, g2, weight } => {
            weight * monotone(Phase::HenyeyGreenstein { g: g1 }, g1 >= 0.0)
                + (1.0 - weight) * monotone(Phase::HenyeyGreenstein { g: g2 }, g2 >= 0.0)
        }
        Phase::CornetteShanks { g } => {
            // (1 + mu^2) (1 + g^2 - 2 g mu)^{-3/2} c: the HG factor's maximum
            // times that of (1 + mu^2) over the same ends
            let one_plus = |(omm, opm): (f64, f64)| 0.5 * (omm * omm + opm * opm);
            let hg = monotone(Phase::HenyeyGreenstein { g }, g >= 0.0) / ((1.0 - g * g) * math::FRAC_1_4PI);
            one_plus(e0).max(one_plus(e1)) * hg * (3.0 * (1.0 - g * g) / (8.0 * math::PI * (2.0 + g * g)))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::Geometry;
    use crate::light::Light;
    use crate::medium::{Medium, Ray};

    /// `Int_lo^hi g` by 400 panels of 16-node Gauss-Legendre, geometric
    /// towards `lo` (where a tail's integrand is largest): accurate far
    /// beyond the 1e-3 that comparing with a bound needs.
    fn composite(g: &dyn Fn(f64) -> f64, lo: f64, hi: f64, toward_hi: bool) -> f64 {
        let mut x = [0.0; 16];
        let mut w = [0.0; 16];
        crate::quad::gauss_legendre(&mut x, &mut w);
        let n = 400;
        let at = |k: usize| {
            let t = (k as f64 / n as f64).powi(4);
            if toward_hi {
                hi - (hi - lo) * t
            } else {
                lo + (hi - lo) * t
            }
        };
        (0..n)
            .map(|k| {
                let (a, b) = (at(k), at(k + 1));
                let (c, r) = (0.5 * (a + b), 0.5 * (b - a));
                r * (0..16).map(|i| w[i] * g(c + r * x[i])).sum::<f64>()
            })
            .sum::<f64>()
            .abs()
    }

    /// On a spread of thick frames (every phase family, point lights,
    /// cones, `cos^e`, H from 2 to 300, finite and unbounded rays, at
    /// tolerances 1e-2 to 1e-10), the integral of what the cut drops,
    /// by composite quadrature of each half's tail, is never above
    /// [`Cut::dropped`]; and the kept part is what [`Cut::clip`] says.
    #[test]
    fn dropped_bounds_the_tail() {
        let mut rnd = crate::test_util::uniform(20261216);
        let phases = [
            Phase::Isotropic,
            Phase::Rayleigh,
            Phase::HenyeyGreenstein { g: 0.99 },
            Phase::HenyeyGreenstein { g: -0.6 },
            Phase::Schlick { k: 0.8 },
            Phase::CornetteShanks { g: 0.5 },
            Phase::DoubleHg {
                g1: 0.9,
                g2: -0.4,
                weight: 0.7,
            },
        ];
        let profiles = [
            Profile::Uniform,
            Profile::cone(10.0, 30.0).unwrap(),
            Profile::cos_power(20.0).unwrap(),
        ];
        let (mut cut, mut checked, mut ratios) = (0usize, 0usize, alloc::vec::Vec::new());
        for case in 0..600 {
            let phase = phases[case % phases.len()];
            let profile = profiles[(case / phases.len()) % profiles.len()];
            let tol = [1e-2, 1e-4, 1e-6, 1e-10][case % 4];
            let h_big = 2.0 * 150f64.powf(rnd());
            let pos = [4.0 * rnd() - 2.0, 1.0 + 3.0 * rnd(), 10.0 * rnd() - 2.0];
            let light = if profile == Profile::Uniform {
                Light::point(pos).unwrap()
            } else {
                let aim = [0.0, 0.0, 8.0 * rnd()];
                Light::spot(pos, [aim[0] - pos[0], aim[1] - pos[1], aim[2] - pos[2]], profile).unwrap()
            };
            let t_max = if rnd() < 0.5 { f64::INFINITY } else { 1.0 + 15.0 * rnd() };
            let ray = Ray::new([0.0; 3], [0.0, 0.0, 1.0], 0.0, t_max).unwrap();
            let h = math::sqrt(pos[0] * pos[0] + pos[1] * pos[1]);
            let medium = Medium::new(0.5 * h_big / h, h_big / h, phase).unwrap();
            let Ok(Geometry::Frame(f)) = Geometry::new(&ray, &medium, &light) else {
                continue;
            };
            let c = Cut::new(&f, tol);
            if c.v_cut == f64::INFINITY {
                continue;
            }
            cut += 1;
            let mut tail = 0.0;
            for half in f.halves() {
                let g = |x: f64| f.integrand(half.side, x) / f.pre;
                match half.side {
                    Side::V => {
                        if let Some((a, b)) = c.clip(Side::V, half.lo, half.hi) {
                            assert!(a == half.lo && b <= half.hi && b <= c.v_cut);
                        }
                        if half.hi > c.v_cut {
                            tail += composite(&g, c.v_cut.max(half.lo), half.hi, false);
                        }
                    }
                    Side::Nu => {
                        let nu_cut = 1.0 / c.v_cut;
                        if let Some((a, b)) = c.clip(Side::Nu, half.lo, half.hi) {
                            assert!(b == half.hi && a >= half.lo && a >= nu_cut);
                        }
                        if half.lo < nu_cut {
                            tail += composite(&g, half.lo, nu_cut.min(half.hi), true);
                        }
                    }
                }
            }
            let d = c.dropped(&f);
            assert!(
                tail <= d * (1.0 + 1e-9) + 1e-300,
                "{phase:?} {profile:?} H {h_big} tol {tol}: tail {tail:e} above the bound {d:e}"
            );
            checked += 1;
            if tail > 0.0 {
                ratios.push(d / tail);
            }
        }
        ratios.sort_by(f64::total_cmp);
        assert!(cut > 300 && checked == cut, "{cut} cut, {checked} checked");
        std::println!(
            "cut tails: {checked} checked; bound/tail over {}: min {:.2}, median {:.1}, max {:.2e}",
            ratios.len(),
            ratios[0],
            ratios[ratios.len() / 2],
            ratios[ratios.len() - 1]
        );
    }

    /// The phase bound is at least the phase on a fine grid of each half's
    /// `mu` range, for every family (including Cornette-Shanks' product).
    #[test]
    fn phase_max_bounds_the_phase() {
        let phases = [
            Phase::Isotropic,
            Phase::Rayleigh,
            Phase::HenyeyGreenstein { g: 0.99 },
            Phase::HenyeyGreenstein { g: -0.7 },
            Phase::Schlick { k: 0.9 },
            Phase::Schlick { k: -0.5 },
            Phase::CornetteShanks { g: 0.6 },
            Phase::CornetteShanks { g: -0.3 },
            Phase::DoubleHg {
                g1: 0.9,
                g2: -0.4,
                weight: 0.7,
            },
        ];
        for phase in phases {
            for side in [Side::V, Side::Nu] {
                for &(lo, hi) in &[(0.0, 1.0), (1e-3, 0.02), (0.3, 0.9), (0.7, 1.0), (0.0, 0.1)] {
                    let m = phase_max(phase, side, lo, hi);
                    for k in 0..=2000 {
                        let x = lo + (hi - lo) * k as f64 / 2000.0;
                        let (omm, opm) = split(side, x);
                        let p = phase.eval_split(omm, opm);
                        assert!(
                            p <= m * (1.0 + 1e-13),
                            "{phase:?} {side:?} [{lo}, {hi}] at {x}: {p} > {m}"
                        );
                    }
                }
            }
        }
    }
}
