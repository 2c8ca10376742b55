//! A-priori error bound of an `n`-node Gauss-Legendre rule on one kink-free
//! piece, from the integrand's analyticity (Bernstein ellipses), and the
//! cheapest node count that meets a tolerance: the cost model of `auto`.
//!
//! For `g` analytic inside the ellipse `E_rho` with foci at the ends of
//! `[c - r, c + r]` (semi-axes `r a`, `r b`, `a = (rho + 1/rho)/2`,
//! `b = (rho - 1/rho)/2`) and `|g| <= M` there (Trefethen, *Approximation
//! Theory and Approximation Practice*, Thm. 19.3, scaled to the interval;
//! ATAP's `I_n` is the rule of `n + 1` points, so an `n`-node rule has
//! `rho^{2(n-1)}`: a first version used `rho^{2n}` and the test of all node
//! counts below caught it, an error 2.8x its bound at 3 nodes):
//!
//! ```text
//! |I - Q_n| <= r 64 M / (15 (rho^2 - 1) rho^{2 (n - 1)})
//! ```
//!
//! The integrand of a piece is `e^{kernel} P(x) F(x)` with
//! `P = phase(mu(x)) / (1 + x^2)` a product of powers of `|z^2 + y^2|` (`y`: the
//! distances from 0 of the poles `+- i y` on the imaginary axis: `y = 1` from
//! `1 + x^2`, `y = s` from the phase's peak, module docs of [`super::adaptive`]'s
//! `peak_scale`) and of `1 + z^4` (Rayleigh, Cornette-Shanks), and `F` the
//! profile on the piece's branch (`F = 1` in regime `Full`). On `E_rho`:
//! - the distance from `+- i y` to the ellipse is at least
//!   `(sqrt((c + r)^2 + y^2) + sqrt((c - r)^2 + y^2))/2 - r a` (the difference of
//!   the semi-major axes of confocal ellipses; checked numerically on 20 000
//!   random ellipses and points, ratio >= 1), and `|z^2 + y^2|` at most
//!   `(sqrt(c^2 + y^2) + r a)^2`;
//! - the kernel: `|e^{-H z}| <= e^{-H (c - r a)}` in `v` (exact); in `nu`,
//!   `|e^{-H/z}| = e^{-H Re(1/z)}` with `Re(1/z) >= (c - r a)/(c + r a)^2`
//!   (the ellipse must exclude the essential singularity at 0).
//!
//! **The profile factor** (regimes `Smooth` and `Interval`). In the candidate's
//! variable `z` (`v`, or `nu`), the light's cosine is rational with the same
//! poles `+- i` as `1/(1 + z^2)` (frame/integrand.rs):
//!
//! ```text
//! cos_l(z) = N(z) / (1 + z^2),  N = d_el (z^2 - 1) + 2 d_c z  (v),  -d_el (z^2 - 1) + 2 d_c z  (nu)
//! cos_l(z) - c0 = Q(z) / (1 + z^2),  Q = alpha z^2 + beta z + gamma,
//!   v:  (alpha, beta, gamma) = (d_el - c0, 2 d_c, -(d_el + c0))
//!   nu: (alpha, beta, gamma) = (-d_el - c0, 2 d_c, d_el - c0)
//! ```
//!
//! (`Q = 0` are the kinks at `cos_l = c0`, frame/kinks.rs). On `E_rho`,
//! `|z - c| <= r a` and `|1 + z^2| = |z - i||z + i| >= (s_1 - r a)^2` (`s_1` the
//! semi-major axis through `+- i`, as above), and the quadratic's exact Taylor
//! form at `c` gives
//!
//! ```text
//! |cos_l(z) - c0| <= T(c0) = (|Q(c)| + |Q'(c)| r a + |alpha| (r a)^2 + delta) / (s_1 - r a)^2
//! ```
//!
//! with `delta = 8 eps (|d_el| + |d_c| + |c0|)(1 + (|c| + r a)^2)` for the rounding of `Q(c)`
//! (a narrow cone's `c0` near 1 cancels). Two tightenings, each the smaller
//! or larger of two valid bounds ([`ProfileFactor::log_bound`], [`pole_low`];
//! test `bernstein_and_real_part_factors_hold`): the numerator also by
//! Bernstein's lemma, `|Q| <= rho^2 max_[c-r, c+r] |Q|` on `E_rho` (tight where
//! `Q`'s terms cancel on the piece), and `|1 + z^2|` (and the phase's
//! `|z^2 + y^2|`) from below also by its real part, `1 + x_min^2 - (r b)^2`
//! (tight on thin ellipses). The profile's branches:
//! - cone falloff `F = s^2`, `s = (cos_l - cos_o)/(cos_i - cos_o)`: a polynomial in
//!   `cos_l`, analytic wherever `cos_l` is (no new singularity):
//!   `|F| <= (T(cos_o) / (cos_i - cos_o))^2`;
//! - `cos^e`, `F = cos_l^e` with `cos_l > 0` on the piece: for integer `e` a
//!   polynomial in `cos_l` again; otherwise `cos_l^e` has branch points at the
//!   roots of `N` (complex, or real outside the piece: the `cos_l = 0` kinks),
//!   so the ellipse is also kept inside the confocal ellipse through the
//!   nearest root (`|p - (c - r)| + |p - (c + r)| = 2 r a`); inside it `cos_l` is
//!   analytic and non-zero on a simply connected set, so the branch that is
//!   real on the piece is analytic and `|cos_l^e| = |cos_l|^e <= T(0)^e`;
//!   `T(0)` is also bounded by **the angle form** and the smaller taken: with
//!   `z = cot(th/2)` (the half-angle substitution) `cos_l = A cos(th - th0)`,
//!   `A <= 1`, and `|cos(a + i b)|^2 = cos^2 a + sinh^2 b`, so `|cos_l|` on the
//!   ellipse is at most `A` times `sqrt(cos^2 + sinh^2)` of how far `th` can
//!   move off the real piece's range ([`ProfileFactor::angle_bound`]); tight on
//!   thin ellipses, where `T(0)`, the numerator's maximum over the
//!   denominator's minimum, is loose and `e` powers the looseness (the
//!   looseness test's median 10^5.2 to 10^4.2, p90 10^30 to 10^9.1);
//! - a tabulated profile's cubic `I = y_i + m_i t + A_i t^2 + B_i t^3`,
//!   `t = cos_l - c_i` (light.rs, `Table`): `|I| <= |y_i| + T (|m_i| + T (|A_i| + T |B_i|))`,
//!   `T = T(c_i)`.
//!
//! So `M` is a rigorous upper bound and the bound above is rigorous for the
//! integrand in exact arithmetic. Not rigorous: the relative tolerance is
//! measured against the computed `Q_n` (the integrand is positive, so the
//! pieces' relative errors add to at most the same relative error of the
//! total, but `Q_n` itself carries the error it bounds, <= tolerance); and
//! rounding (the rule's own `~ n eps` relative, far below any tolerance > 1e-13).
//! `rho` is tried on a grid between 1 and the nearest singularity, so the node
//! count is the cheapest on that grid, not the cheapest overall. How loose
//! the bound is, measured against composite quadrature (the tests below,
//! `profile_bounds_hold_and_how_loose`): printed by the test; docs/numerics.md
//! quotes the figures.
//!
//! Not covered (the caller keeps the a-posteriori series pieces there):
//! tabulated pieces (bounded here but not used by auto yet: [`gauss_piece`]),
//! pieces touching `nu = 0` (no ellipse about them avoids the kernel's
//! essential singularity: [`gauss_piece`] hands them to `eval/product.rs`,
//! which uses this module's bound of the integrand without the kernel), pieces whose nearest singularity is too close
//! (a non-integer `cos^e` next to its `cos_l = 0` kink, a steep `cos^e` whose
//! `T^e` outgrows the menu), and pieces needing more than [`MAX_GAUSS`] nodes.

use crate::frame::{Frame, Side};
use crate::light::{Profile, Regime};
use crate::math;
use crate::phase::Phase;

/// Node counts a piece's plain Gauss rule may use (the cost model's menu;
/// steps of at most 25% from 4 on, each rule's table computed once with `std`;
/// 1 and 2 nodes for the small pieces of a thin medium at loose tolerances).
const NODES: [usize; 20] = [1, 2, 3, 4, 5, 6, 7, 8, 10, 12, 14, 16, 20, 24, 28, 32, 40, 48, 56, 64];

/// The most nodes a plain Gauss rule on one piece may take before the
/// series pieces are cheaper (docs/bench: at rendering tolerances in thick
/// media gauss_legendre with 64 nodes a half beat the series pieces).
pub const MAX_GAUSS: usize = 64;

/// A `nu` piece's second candidate form is bounded only when the first
/// needs more nodes than this ([`gauss_piece`]): the second can save at most
/// the difference to the menu's smallest rule, and costs about 8-10 nodes.
const SECOND_FORM_ABOVE: usize = 16;

/// The same where the kernel is gentle (`H <= 1`): there both forms' bounds
/// are of similar size, and a second bound (about 8-10 evaluations) pays only
/// when the first asks for many nodes.
const SECOND_FORM_ABOVE_THIN: usize = 10;

/// The `rho` grid as powers `rho_max^tau` of the nearest singularity's
/// `rho_max` (equal steps in `ln rho` towards it, then halving the rest:
/// the kernel-dominated optimum lies low, the pole-dominated one close to
/// `rho_max`); square roots and products make all three with one logarithm.
/// (Five points, adding 1/2 and 7/8, cost a fifth of auto's time on
/// thin-hg0.99 at 1e-2 in `Model::with_form`; three moved the looseness
/// median from 10^5.7 to 10^5.9 and made auto faster on every thin and point
/// category of the bench.)
const RHO_T: [f64; 3] = [0.25, 0.75, 0.9375];

/// One factor of the bound of `|P|`: `coef |z^2 + y^2|^{-p2/2} |1 + z^2|^{q2/2} (1 + |z|^4)^{z4}`.
#[derive(Clone, Copy)]
struct Term {
    coef: f64,
    y: f64,
    /// twice the power of `|z^2 + y^2|` in the denominator (an integer)
    p2: i32,
    /// twice the power of `|1 + z^2|` (negative: denominator)
    q2: i32,
    z4: bool,
}

/// The phase's part of the bound on one side: depends only on the phase
/// function, so a [`crate::Prepared`] light computes it once.
#[derive(Clone, Copy)]
pub(crate) struct PhaseBound {
    terms: [Term; 2],
    n: usize,
}

impl PhaseBound {
    /// The bound's terms of `phase` on `side`.
    pub(crate) fn new(phase: Phase, side: Side) -> PhaseBound {
        let (terms, n) = terms(phase, side);
        PhaseBound { terms, n }
    }

    /// Both sides, indexed by [`side_index`].
    pub(crate) fn both(phase: Phase) -> [PhaseBound; 2] {
        [PhaseBound::new(phase, Side::V), PhaseBound::new(phase, Side::Nu)]
    }
}

/// 0 for `v`, 1 for `nu`.
pub(crate) fn side_index(side: Side) -> usize {
    match side {
        Side::V => 0,
        Side::Nu => 1,
    }
}

/// The phase's terms on a side (at most two).
fn terms(phase: Phase, side: Side) -> ([Term; 2], usize) {
    let none = Term {
        coef: 0.0,
        y: 1.0,
        p2: 0,
        q2: 0,
        z4: false,
    };
    // HG-type base (1 + g^2 - 2 g mu) = lead^2 (z^2 + y^2) / (1 + z^2)
    let hg = |g: f64| -> (f64, f64) {
        let (lead, y) = match side {
            Side::V => (1.0 + g, (1.0 - g) / (1.0 + g)),
            Side::Nu => (1.0 - g, (1.0 + g) / (1.0 - g)),
        };
        (lead, y)
    };
    let hg_term = |g: f64, w: f64| -> Term {
        let (lead, y) = hg(g);
        Term {
            coef: w * (1.0 - g * g) * math::FRAC_1_4PI / (lead * lead * lead),
            y,
            p2: 3,
            q2: 1,
            z4: false,
        }
    };
    match phase {
        Phase::Isotropic => (
            [
                Term {
                    coef: math::FRAC_1_4PI,
                    q2: -2,
                    ..none
                },
                none,
            ],
            1,
        ),
        Phase::Rayleigh => (
            [
                Term {
                    coef: 2.0 * 3.0 / (16.0 * math::PI),
                    q2: -6,
                    z4: true,
                    ..none
                },
                none,
            ],
            1,
        ),
        Phase::HenyeyGreenstein { g } => ([hg_term(g, 1.0), none], 1),
        Phase::DoubleHg { g1, g2, weight } => ([hg_term(g1, weight), hg_term(g2, 1.0 - weight)], 2),
        Phase::CornetteShanks { g } => {
            let (lead, y) = hg(g);
            (
                [
                    Term {
                        coef: 2.0 * 3.0 * (1.0 - g * g) / (8.0 * math::PI * (2.0 + g * g)) / (lead * lead * lead),
                        y,
                        p2: 3,
                        q2: -3,
                        z4: true,
                    },
                    none,
                ],
                1,
            )
        }
        Phase::Schlick { k } => {
            // 1 - k mu = lead (z^2 + y^2) / (1 + z^2)
            let (lead, y2) = match side {
                Side::V => (1.0 + k, (1.0 - k) / (1.0 + k)),
                Side::Nu => (1.0 - k, (1.0 + k) / (1.0 - k)),
            };
            (
                [
                    Term {
                        coef: (1.0 - k * k) * math::FRAC_1_4PI / (lead * lead),
                        y: math::sqrt(y2),
                        p2: 4,
                        q2: 2,
                        z4: false,
                    },
                    none,
                ],
                1,
            )
        }
    }
}

/// `(sqrt((c + r)^2 + y^2) + sqrt((c - r)^2 + y^2)) / 2`: the semi-major axis
/// of the ellipse with foci `c -+ r` through `+- i y`.
fn semi_major(c: f64, r: f64, y: f64) -> f64 {
    // (no hypot: libm's costs more than the rest of the bound; c and r are
    // variables in (0, 1e154) here, a non-finite result turns the rule down)
    0.5 * (math::sqrt((c + r) * (c + r) + y * y) + math::sqrt((c - r) * (c - r) + y * y))
}

/// The profile's factor `F` of the bound on a piece (module docs): `T(c0)`
/// from the quadratic `Q = q[0] z^2 + q[1] z + q[2]` of `cos_l - c0` in the
/// candidate's variable, then `(scale T)^power` or the cubic's majorant.
#[derive(Clone, Copy)]
pub(crate) struct ProfileFactor {
    kind: FactorKind,
    q: [f64; 3],
    /// `8 eps (|d_el| + |d_c| + |c0|)`: the rounding allowance `delta / (1 + (|c| + r a)^2)`
    round: f64,
}

#[derive(Clone, Copy)]
enum FactorKind {
    One,
    /// `(scale T)^power`; `branch`: non-integer power, the roots of `N` are
    /// branch points; `trig`: `c0 = 0` (the profile is `cos_l^power`), so
    /// that `T` is also bounded by the angle form ([`ProfileFactor::angle_bound`])
    Power {
        scale: f64,
        power: f64,
        branch: bool,
        trig: bool,
    },
    /// `|y| + T (|m| + T (|a| + T |b|))`
    Cubic {
        k: [f64; 4],
    },
}

impl ProfileFactor {
    /// The factor of `f`'s profile on a piece of `side` (the candidate's
    /// variable) in `regime`; `None` where no bound is implemented.
    pub(crate) fn new(f: &Frame, side: Side, regime: Regime) -> Option<ProfileFactor> {
        let quad = |c0: f64| match side {
            Side::V => [f.d_el - c0, 2.0 * f.d_c, -(f.d_el + c0)],
            Side::Nu => [-f.d_el - c0, 2.0 * f.d_c, f.d_el - c0],
        };
        let round = |c0: f64| 8.0 * f64::EPSILON * (math::abs(f.d_el) + math::abs(f.d_c) + math::abs(c0));
        let make = |c0: f64, kind: FactorKind| ProfileFactor {
            kind,
            q: quad(c0),
            round: round(c0),
        };
        match (regime, f.profile) {
            (Regime::Full, _) | (_, Profile::Uniform) => Some(make(0.0, FactorKind::One)),
            (Regime::Dark, _) => None,
            (Regime::Smooth, Profile::Cone(k)) => Some(make(
                k.cos_outer(),
                FactorKind::Power {
                    scale: 1.0 / (k.omc_outer() - k.omc_inner()),
                    power: 2.0,
                    branch: false,
                    trig: false,
                },
            )),
            (Regime::Smooth, Profile::CosPower { exponent }) => Some(make(
                0.0,
                FactorKind::Power {
                    scale: 1.0,
                    power: *exponent,
                    branch: !math::is_integer(*exponent),
                    trig: true,
                },
            )),
            (Regime::Interval(i), Profile::Tabulated(t)) => {
                let i = i as usize;
                let (c, y, m) = (t.cosines(), t.values(), t.slopes());
                if i + 1 >= c.len() {
                    return None;
                }
                let h = c[i + 1] - c[i];
                let d = (y[i + 1] - y[i]) / h;
                let a = (3.0 * d - 2.0 * m[i] - m[i + 1]) / h;
                let b = (m[i] + m[i + 1] - 2.0 * d) / (h * h);
                // each coefficient rounded up by a few ulps (they are computed)
                let up = |x: f64| math::abs(x) * (1.0 + 16.0 * f64::EPSILON);
                Some(make(
                    c[i],
                    FactorKind::Cubic {
                        k: [up(y[i]), up(m[i]), up(a), up(b)],
                    },
                ))
            }
            _ => None,
        }
    }

    /// The bound's `a` must stay below this (the semi-major axis over `r` of
    /// the confocal ellipse through the nearest branch point), `inf` without one.
    fn a_limit(&self, c: f64, r: f64) -> f64 {
        let FactorKind::Power { branch: true, .. } = self.kind else {
            return f64::INFINITY;
        };
        // roots of q[0] z^2 + q[1] z + q[2] (c0 = 0 for cos^e): the zeros of N
        let [qa, qb, qc] = self.q;
        let through = |re: f64, im: f64| {
            0.5 * (math::sqrt((re - c + r) * (re - c + r) + im * im)
                + math::sqrt((re - c - r) * (re - c - r) + im * im))
                / r
        };
        if qa == 0.0 {
            return if qb == 0.0 {
                f64::INFINITY
            } else {
                through(-qc / qb, 0.0)
            };
        }
        let disc = qb * qb - 4.0 * qa * qc;
        if disc >= 0.0 {
            let (roots, n) = crate::frame::quadratic_roots(qa, qb, qc);
            roots[..n]
                .iter()
                .map(|&x| through(x, 0.0))
                .fold(f64::INFINITY, f64::min)
        } else {
            let (re, im) = (-qb / (2.0 * qa), math::sqrt(-disc) / (2.0 * math::abs(qa)));
            through(re, im)
        }
    }

    /// `max |Q|` over the real piece `[c - r, c + r]` (the ends and the
    /// vertex, rounded up), the base of the Bernstein-lemma form of
    /// [`ProfileFactor::log_bound`]; 0 for the factor `One`.
    fn seg_max(&self, c: f64, r: f64) -> f64 {
        if let FactorKind::One = self.kind {
            return 0.0;
        }
        let [qa, qb, qc] = self.q;
        let q = |x: f64| math::abs((qa * x + qb) * x + qc);
        let (lo, hi) = (c - r, c + r);
        let mut m = q(lo).max(q(hi));
        if qa != 0.0 {
            let xv = -qb / (2.0 * qa);
            if xv > lo && xv < hi {
                m = m.max(q(xv));
            }
        }
        // the evaluations' rounding: a few eps of |a| x^2 + |b| |x| + |c|
        let zc = math::abs(c) + r;
        m + self.round * (1.0 + zc * zc)
    }

    /// `ln` of the factor's bound on the ellipse `E_rho` (semi-major axis
    /// `ra` about `c`), with `lo_one = s_1 - r a` (rounded up) and `seg` =
    /// [`ProfileFactor::seg_max`]; `-inf`: the profile vanishes. `|Q|` on
    /// `E_rho` is bounded two ways and the smaller taken: the Taylor form
    /// `|Q(c)| + |Q'(c)| r a + |alpha| (r a)^2` (module docs), and Bernstein's
    /// lemma for a polynomial of degree 2, `max_{E_rho} |Q| <= rho^2 max_{[c-r, c+r]} |Q|`
    /// (Bernstein's inequality for polynomials on ellipses: `Q(z) / phi(z)^2`,
    /// `phi(z) = w + sqrt(w^2 - 1)` with `w = (z - c) / r` the exterior map of
    /// the interval, is analytic outside it and at infinity (`Q` has degree 2)
    /// with `|phi| -> 1` on the interval, so by the maximum principle
    /// `|Q| <= max_[c-r, c+r] |Q| |phi|^2 = rho^2 max |Q|` on `E_rho`, and inside by
    /// the maximum principle again).
    /// The second is the tight one where `Q`'s terms cancel on the piece
    /// (a narrow cone's falloff band: `|Q| <= (cos_i - cos_o)(1 + x^2)` there,
    /// while `|alpha|` is of order 1; on the stage it was 10-30x below the first).
    fn log_bound(&self, c: f64, ra: f64, lo_one: f64, rho: f64, seg: f64) -> f64 {
        if let FactorKind::One = self.kind {
            return 0.0;
        }
        let [qa, qb, qc] = self.q;
        let zc = math::abs(c) + ra;
        let taylor = math::abs((qa * c + qb) * c + qc) + math::abs(2.0 * qa * c + qb) * ra + math::abs(qa) * ra * ra;
        // (rho^2 rounded up by a few eps; delta: the coefficients' rounding, module docs)
        let bernstein = rho * rho * (1.0 + 4.0 * f64::EPSILON) * seg;
        let qb_up = taylor.min(bernstein) + self.round * (1.0 + zc * zc);
        let t = qb_up / (lo_one * lo_one);
        match self.kind {
            FactorKind::One => 0.0,
            FactorKind::Power { scale, power, trig, .. } => {
                let t = if trig {
                    t.min(self.angle_bound(c, ra, lo_one, rho))
                } else {
                    t
                };
                power * (fast_ln(scale * t) + LN_MARGIN)
            }
            FactorKind::Cubic { k } => fast_ln(k[0] + t * (k[1] + t * (k[2] + t * k[3]))) + LN_MARGIN,
        }
    }

    /// `|cos_l|` on and inside the ellipse `E_rho` of semi-major axis `ra`
    /// about `c` (`lo_one^2` a lower bound of `|1 + z^2|` there), for `c0 = 0`,
    /// by the angle form (module docs): with `Q = P (z^2 - 1) + 2 S z` (`P =
    /// q[0]`, `S = q[1] / 2` on either side), `cos_l = P cos th + S sin th = A
    /// cos(th - th0)`, `A = sqrt(P^2 + S^2)`, `th(z) = 2 arccot z` (the
    /// half-angle substitution; analytic where `1 + z^2 != 0`, `th' = -2/(1 +
    /// z^2)`, real on the real axis). On the vertical segment from `Re z` to
    /// `z` (length at most the half-height `r b`), `|th'| <= 2 / lo_one^2`, so
    /// `|th(z) - th(Re z)| <= delta = 2 r b / lo_one^2`, and
    /// [`ProfileFactor::angle_range`] over `Re z` in `[c - r a, c + r a]`
    /// gives the bound. Tight on thin ellipses, where it tends to the largest
    /// real `|cos_l|` on the piece; the Taylor form `T(0)` divides the
    /// numerator's maximum by the denominator's minimum, which a `cos^e`
    /// factor then raises to the `e`-th power. Test `angle_form_bounds_cos_l`.
    fn angle_bound(&self, c: f64, ra: f64, lo_one: f64, rho: f64) -> f64 {
        // the ellipse's half-height r b = r a (rho - 1/rho) / (rho + 1/rho)
        let rb = ra * (rho * rho - 1.0) / (rho * rho + 1.0);
        self.angle_range(c - ra, c + ra, rb * 2.0 / (lo_one * lo_one))
    }

    /// The angle form's bound of `|cos_l|` on a region whose points `z` have
    /// `Re z` in `[x_lo, x_hi]` and `|th(z) - th(Re z)| <= delta`: with `a =
    /// th - th0`, `|cos_l| = A sqrt(cos^2(Re a) + sinh^2(Im a))`, `|Im a| <=
    /// delta`, and `Re a` within `delta` of the real range of `a` over `[x_lo,
    /// x_hi]`, on which `|cos a|` is largest at an end unless `sin a` changes
    /// sign (then 1; also where the range straddles `x = 0`, where it may be
    /// longer than `pi`); at an end, `|cos(a + t)| <= |cos a| |cos t| + |sin a|
    /// |sin t| <= |cos a| + |t| |sin a|`, `A cos a = cos_l(x)` and `A sin a = S cos th - P sin th`
    /// at the end `x` (rational in `x`: `cos th = (x^2 - 1)/(x^2 + 1)`, `sin th
    /// = 2 x/(1 + x^2)`).
    fn angle_range(&self, x_lo: f64, x_hi: f64, delta: f64) -> f64 {
        let [p, qb, _] = self.q;
        let s = 0.5 * qb;
        let amp = math::sqrt(p * p + s * s) * (1.0 + 4.0 * f64::EPSILON);
        // (cos_l(x) and A sin a to a few eps of |P| + |S|)
        let slack = 8.0 * f64::EPSILON * (math::abs(p) + math::abs(s));
        let delta = delta * (1.0 + 1e-12);
        let at = |x: f64| {
            let d = 1.0 + x * x;
            let (ct, st) = ((x * x - 1.0) / d, 2.0 * x / d);
            (p * ct + s * st, s * ct - p * st)
        };
        let ((c_lo, s_lo), (c_hi, s_hi)) = (at(x_lo), at(x_hi));
        let straddles = !(x_lo > 0.0 || x_hi < 0.0);
        let same_sign = s_lo.abs() > slack && s_hi.abs() > slack && (s_lo > 0.0) == (s_hi > 0.0);
        let re = if straddles || !same_sign {
            amp
        } else {
            let end = |c: f64, sn: f64| math::abs(c) + slack + delta * (math::abs(sn) + slack);
            amp.min(end(c_lo, s_lo).max(end(c_hi, s_hi)))
        };
        let im = amp * sinh_up(delta);
        math::sqrt(re * re + im * im) * (1.0 + 4.0 * f64::EPSILON)
    }
}

/// An upper bound of `sinh x` for `x >= 0` (`inf` where it overflows): `x +
/// 1.001 x^3 / 6` below 1/8 (the rest of the series, at most `x^5 cosh(x) /
/// 120`, is below `0.001 x^3 / 6` there), else `(e^x - e^{-x}) / 2` raised by
/// `1e-13` (its cancellation costs at most `9 eps` relative from 1/8 on).
#[inline]
fn sinh_up(x: f64) -> f64 {
    if x < 0.125 {
        x + x * x * x * (1.001 / 6.0)
    } else {
        let e = math::exp(x);
        0.5 * (e - 1.0 / e) * (1.0 + 1e-13)
    }
}

/// [`Model::lo_pole`] for the ellipse `E_rho` about `[c - r, c + r]`.
#[inline]
fn pole_low(c: f64, r: f64, y: f64, s_y: f64, ra: f64, rho: f64) -> f64 {
    let rb = r * 0.5 * (rho - 1.0 / rho);
    let x_min = if c - ra > 0.0 {
        c - ra
    } else if c + ra < 0.0 {
        -(c + ra)
    } else {
        0.0
    };
    let (pos, neg) = (y * y + x_min * x_min, rb * rb);
    let re = (pos - neg) - 4.0 * f64::EPSILON * (pos + neg);
    let re_low = if re > 0.0 {
        math::sqrt(re) * (1.0 - 2.0 * f64::EPSILON)
    } else {
        0.0
    };
    (s_y - ra).max(re_low)
}

/// The bound's pieces on one interval in one form.
#[derive(Clone, Copy)]
pub(super) struct Model {
    c: f64,
    r: f64,
    h: f64,
    log_shift: f64,
    /// the `nu` form (kernel `e^{-H/x}`) rather than the `v` form (`e^{-H x}`)
    nu: bool,
    /// [`super::product`]'s form: the bound of `g = phase F / (1 + x^2)`
    /// alone, without the kernel, for Chebyshev interpolation
    /// (`lb = ln(4 M / (rho - 1))`)
    interp: bool,
    terms: [Term; 2],
    n_terms: usize,
    prof: ProfileFactor,
    /// [`ProfileFactor::seg_max`] on this piece
    seg: f64,
    /// semi-major axes through `+- i` and the terms' poles
    s_one: f64,
    s_y: [f64; 2],
    /// `sqrt(c^2 + 1)`
    c_one: f64,
    /// `ln` of the bound's factor `r 64 M / (15 (rho^2 - 1))` (rounded up) and
    /// `ln rho` (rounded down) on the `rho` grid
    lb: [f64; RHO_T.len()],
    lr: [f64; RHO_T.len()],
    n_rho: usize,
    /// the channel-independent parts of `lb` on the `rho` grid (not the
    /// interpolation form): `r a`, the `ln` of `r 64 P / (15 (rho^2 - 1))`
    /// and the profile's `ln` bound, and `ln rho`; [`Model::fill`] adds a
    /// channel's kernel ([`Model::for_channel`])
    parts: [(f64, f64, f64, f64); RHO_T.len()],
    n_parts: usize,
}

/// How far a piece's integrand is analytic: the largest `rho` of a
/// Bernstein ellipse about `[c - r, c + r]` that avoids the singularities
/// (module docs: the poles `+- i` and the phase's `+- i y`, in `nu` the
/// essential singularity at 0, a non-integer `cos^e`'s branch points), with
/// the semi-major axes through `+- i` and `+- i y` that the bound reuses.
#[derive(Clone, Copy)]
struct Reach {
    rho_max: f64,
    s_one: f64,
    s_y: [f64; 2],
}

impl Reach {
    #[inline(always)]
    fn of(pb: &PhaseBound, prof: &ProfileFactor, c: f64, r: f64, nu: bool) -> Reach {
        let (terms, n_terms) = (pb.terms, pb.n);
        let s_one = semi_major(c, r, 1.0);
        let mut s_y = [0.0; 2];
        let mut a_max = s_one / r;
        for k in 0..n_terms {
            s_y[k] = semi_major(c, r, terms[k].y);
            if terms[k].p2 > 0 {
                a_max = a_max.min(s_y[k] / r);
            }
        }
        if nu {
            // the essential singularity at 0
            a_max = a_max.min(math::abs(c) / r);
        }
        a_max = a_max.min(prof.a_limit(c, r));
        Reach {
            rho_max: a_max + math::sqrt((a_max * a_max - 1.0).max(0.0)),
            s_one,
            s_y,
        }
    }
}

/// Whether a Gauss piece with reach `rho_max` is declined whatever its
/// bound's factors: no `rho` point of the grid can give at most
/// [`MAX_GAUSS`] nodes for the target `log_tol + log_est` ([`gauss_piece`]).
///
/// Why (in exact arithmetic, then the margins): at a grid point `rho <
/// rho_max`, `lb = kernel + ln(r 64 P / (15 (rho^2 - 1))) + LN_MARGIN + lp`
/// ([`Model::log_b0_parts`], [`Model::kernel_rates`]); `P e^{lp}` bounds
/// `|g|` on the ellipse, so at its centre, `P e^{lp} >= |g(c)| = p_mid`; the
/// kernel's term is at least its value at the piece's near end (in `v`,
/// `-H (c - r a)` is at least `-H (c - r)`; in `nu`, `-H (c - r a)/(c + r
/// a)^2` is at least `-H/c`), which is [`log_first_guess`]'s `log_k` less
/// the `ln` of a length at most `2 r`. So `lb - log_tol - log_est` is at
/// least `E = ln(32 / (15 (rho_max^2 - 1))) - log_tol` and, with `ln rho <=
/// L = ln rho_max`, every point's node count `1 + (lb - target) / (2 ln
/// rho)` is at least `1 + E / (2 L)`. Margins: the four [`fast_ln`] on
/// either side (1.4e-5 each, absolute), against `LN_MARGIN` and 1e-4 more
/// here. `rho_max <= 1` (or not a number): the grid is empty, no rule
/// either. The same decisions, bit for bit (test
/// `hopeless_pieces_are_declined_by_the_full_bound`).
#[inline]
fn hopeless(rho_max: f64, log_tol: f64) -> bool {
    if !(rho_max > 1.0 && rho_max.is_finite()) {
        return true;
    }
    // without a logarithm where it cannot hold (nearly every piece): with
    // L = ln rho_max, rho_max^2 - 1 >= 2 L, so hopeless needs 128 L <
    // ln(16 / (15 L)) - log_tol, below 4.92 - log_tol where L >= 1/128; and
    // L >= (rho_max - 1) / rho_max
    if (rho_max - 1.0) * 128.0 >= rho_max * (4.92 - log_tol) {
        return false;
    }
    let e = fast_ln(32.0 / (15.0 * (rho_max * rho_max - 1.0))) - log_tol - 1.5e-4;
    let l = fast_ln(rho_max) + 3e-5;
    e > 0.0 && l > 0.0 && 1.0 + e / (2.0 * l) > (MAX_GAUSS + 1) as f64
}

impl Model {
    /// The Gauss model of the piece, or `None` where [`hopeless`] shows
    /// before the `rho` grid that no rule of at most [`MAX_GAUSS`] nodes can
    /// meet `e^{log_tol}` times the piece's first guess: the answer
    /// [`Rates::nodes`] would give on the full model (see there), at the cost
    /// of a comparison (two logarithms on the rare pieces near the limit).
    fn new(f: &Frame, pb: &PhaseBound, prof: ProfileFactor, c: f64, r: f64, nu: bool, log_tol: f64) -> Option<Model> {
        Self::build(f, pb, prof, c, r, nu, false, Some(log_tol))
    }

    /// The interpolation form of [`super::product`] on `[c - r, c + r]` of the
    /// `nu` side: the ellipse need not exclude `nu = 0` (the kernel is integrated exactly).
    pub(super) fn interp(f: &Frame, pb: &PhaseBound, prof: ProfileFactor, c: f64, r: f64) -> Model {
        Self::with_form(f, pb, prof, c, r, false, true)
    }

    fn with_form(f: &Frame, pb: &PhaseBound, prof: ProfileFactor, c: f64, r: f64, nu: bool, interp: bool) -> Model {
        match Self::build(f, pb, prof, c, r, nu, interp, None) {
            Some(m) => m,
            None => unreachable!("build declines only with a tolerance"),
        }
    }

    /// The model; `None` only where `log_tol` is given and the piece is [`hopeless`].
    #[allow(clippy::too_many_arguments)]
    fn build(
        f: &Frame,
        pb: &PhaseBound,
        prof: ProfileFactor,
        c: f64,
        r: f64,
        nu: bool,
        interp: bool,
        log_tol: Option<f64>,
    ) -> Option<Model> {
        let reach = Reach::of(pb, &prof, c, r, nu && !interp);
        if log_tol.is_some_and(|t| hopeless(reach.rho_max, t)) {
            return None;
        }
        let (terms, n_terms) = (pb.terms, pb.n);
        let Reach { rho_max, s_one, s_y } = reach;
        let mut m = Model {
            c,
            r,
            h: f.big_h,
            log_shift: f.log_shift,
            nu,
            interp,
            terms,
            n_terms,
            prof,
            seg: prof.seg_max(c, r),
            s_one,
            s_y,
            c_one: math::sqrt(c * c + 1.0),
            lb: [0.0; RHO_T.len()],
            lr: [0.0; RHO_T.len()],
            n_rho: 0,
            parts: [(0.0, 0.0, 0.0, 0.0); RHO_T.len()],
            n_parts: 0,
        };
        if rho_max > 1.0 && rho_max.is_finite() {
            // rho_max^tau for tau = 1/4, 3/4, 15/16 (RHO_T) by square
            // roots and products, and ln rho = tau ln rho_max: one logarithm
            // for the three (rounded down: fast_ln's relative error, the
            // roundings of the roots and products, a few eps absolute)
            let l = fast_ln(rho_max) * (1.0 - LN_MARGIN);
            let r2 = math::sqrt(rho_max);
            let r4 = math::sqrt(r2);
            let r8 = math::sqrt(r4);
            let r16 = math::sqrt(r8);
            let r34 = r2 * r4;
            let r78 = r34 * r8;
            let rhos = [r4, r34, r78 * r16];
            for (k, &rho) in rhos.iter().enumerate() {
                let lr = RHO_T[k] * l - 8.0 * f64::EPSILON;
                if rho > 1.0 && lr > 0.0 {
                    if interp {
                        let lb = m.log_b0(rho);
                        if lb.is_finite() {
                            m.lb[m.n_rho] = lb;
                            m.lr[m.n_rho] = lr;
                            m.n_rho += 1;
                        }
                    } else {
                        let (ra, la, lp) = m.log_b0_parts(rho);
                        m.parts[m.n_parts] = (ra, la, lp, lr);
                        m.n_parts += 1;
                    }
                }
            }
            m.fill();
        }
        Some(m)
    }

    /// The same model for another channel of an RGB medium: `f` differs from
    /// the frame the model was made on only in `sigma_s` and `sigma_t` (so in
    /// `H` and `log_shift`, the only channel-dependent inputs of the bound:
    /// the ellipses, the phase's and the profile's factors are geometry).
    /// Bit for bit the model [`Model::new`] makes on `f` (the same
    /// operations on the same channel-independent parts).
    pub(super) fn for_channel(&self, f: &Frame) -> Rates {
        self.kernel_rates(f.big_h, f.log_shift)
    }

    /// The `rho` grid's bound parts of this model (what [`Model::nodes`] reads).
    fn rates(&self) -> Rates {
        Rates {
            lb: self.lb,
            lr: self.lr,
            n: self.n_rho,
        }
    }

    /// `lb` on the `rho` grid from the channel-independent parts and the
    /// kernel of this model's `H` and `log_shift` (the interpolation form has
    /// no kernel and keeps the `lb` it was made with).
    fn fill(&mut self) {
        if self.interp {
            return;
        }
        let r = self.kernel_rates(self.h, self.log_shift);
        (self.lb, self.lr, self.n_rho) = (r.lb, r.lr, r.n);
    }

    /// [`Model::fill`]'s `lb` for the kernel of `h` and `log_shift` (a
    /// channel's), from the channel-independent parts, without copying the
    /// model (it was 6% of auto's instructions on the stage, in `memcpy`).
    fn kernel_rates(&self, h: f64, log_shift: f64) -> Rates {
        let mut out = Rates {
            lb: [0.0; RHO_T.len()],
            lr: [0.0; RHO_T.len()],
            n: 0,
        };
        for k in 0..self.n_parts {
            let (ra, la, lp, lr) = self.parts[k];
            let c = self.c;
            let kernel = log_shift
                + if self.nu {
                    -h * (c - ra) / ((c + ra) * (c + ra))
                } else {
                    -h * (c - ra)
                };
            let lb = kernel + la + LN_MARGIN + lp;
            if lb.is_finite() {
                out.lb[out.n] = lb;
                out.lr[out.n] = lr;
                out.n += 1;
            }
        }
        out
    }

    /// The parts of [`Model::log_b0`] (not the interpolation form) that do not
    /// depend on the channel: `(r a, ln(r 64 P / (15 (rho^2 - 1))), the
    /// profile's ln bound)`; `log_b0 = kernel(r a) + la + LN_MARGIN + lp`.
    fn log_b0_parts(&self, rho: f64) -> (f64, f64, f64) {
        let (c, r) = (self.c, self.r);
        let a = 0.5 * (rho + 1.0 / rho);
        let ra = r * a;
        let lo_one = self.lo_pole(1.0, self.s_one, ra, rho);
        let p = self.phase_sum(ra, lo_one, rho);
        (
            ra,
            fast_ln(r * 64.0 * p / (15.0 * (rho * rho - 1.0))),
            self.prof.log_bound(c, ra, lo_one, rho, self.seg),
        )
    }

    /// A lower bound of `sqrt|z^2 + y^2|` on and inside `E_rho` (semi-major
    /// axis `ra`, `s_y` the semi-major axis through `+- i y`), the larger of two:
    /// - `s_y - r a`, a lower bound of each of `|z -+ i y|` (module docs);
    /// - `sqrt(y^2 + x_min^2 - (r b)^2)` where positive: `|z^2 + y^2| >=
    ///   Re(z^2 + y^2) = y^2 + x^2 - Im(z)^2`, with `|Im z| <= r b` and
    ///   `|x| >= x_min`, the distance of the ellipse's real extent
    ///   `[c - r a, c + r a]` from 0; rounded down by `4 eps` of its terms.
    ///
    /// The second is the tight one on thin ellipses (`rho` near 1), where the
    /// first is the distance to the fat ellipse through `+- i y`: on the
    /// stage's `nu` pieces `[0.04, 1]`, 0.72 against 0.999 for `y = 1`, which
    /// a `cos^8` profile's `|cos_l|^8 = |N|^8 / |1 + z^2|^8` had raised to 250x.
    #[inline]
    fn lo_pole(&self, y: f64, s_y: f64, ra: f64, rho: f64) -> f64 {
        pole_low(self.c, self.r, y, s_y, ra, rho)
    }

    /// The phase factors' bound `P` on the ellipse `E_rho` of semi-major axis
    /// `r a`; `lo_one` = [`Model::lo_pole`] for `y = 1`.
    #[inline]
    fn phase_sum(&self, ra: f64, lo_one: f64, rho: f64) -> f64 {
        let c = self.c;
        let hi_one = self.c_one + ra;
        let zmax = math::abs(c) + ra;
        let mut p = 0.0;
        for k in 0..self.n_terms {
            let t = self.terms[k];
            // numerator and denominator apart: one division a term
            let (mut num, mut den) = (t.coef, 1.0);
            if t.p2 > 0 {
                den = ipow(self.lo_pole(t.y, self.s_y[k], ra, rho), t.p2 as u32);
            }
            if t.q2 > 0 {
                num *= ipow(hi_one, t.q2 as u32);
            } else if t.q2 < 0 {
                den *= ipow(lo_one, (-t.q2) as u32);
            }
            if t.z4 {
                num *= 1.0 + zmax * zmax * zmax * zmax;
            }
            p += num / den;
        }
        p
    }

    /// The interpolation form's `ln(4 M / (rho - 1))` (ATAP Thm 8.2:
    /// `||g - p_d|| <= 4 M rho^{-d} / (rho - 1)`); the Gauss forms'
    /// `ln(r 64 M / (15 (rho^2 - 1)))` is [`Model::log_b0_parts`] and [`Model::fill`].
    fn log_b0(&self, rho: f64) -> f64 {
        let (c, r) = (self.c, self.r);
        let a = 0.5 * (rho + 1.0 / rho);
        let ra = r * a;
        let lo_one = self.lo_pole(1.0, self.s_one, ra, rho);
        let p = self.phase_sum(ra, lo_one, rho);
        fast_ln(4.0 * p / (rho - 1.0)) + LN_MARGIN + self.prof.log_bound(c, ra, lo_one, rho, self.seg)
    }

    /// The interpolation form: the lowest degree `d <= max` whose bound
    /// `e^{lb - d ln rho}` is below `e^{log_target}`, or `None`.
    pub(super) fn degree(&self, log_target: f64, max: usize) -> Option<usize> {
        let mut best = f64::INFINITY;
        for k in 0..self.n_rho {
            let d = (self.lb[k] - log_target) / self.lr[k];
            if !d.is_nan() {
                best = best.min(d);
            }
        }
        let d = math::ceil(best.max(1.0));
        (d <= max as f64).then_some(d as usize)
    }

    /// The interpolation form's bound `ln ||g - p_d||` for degree `d`.
    pub(super) fn log_interp_error(&self, d: usize) -> f64 {
        (0..self.n_rho)
            .map(|k| self.lb[k] - d as f64 * self.lr[k])
            .fold(f64::INFINITY, f64::min)
    }
}

/// A Gauss model's bound on its `rho` grid for one channel: `ln` of the
/// bound's factor `lb` and `ln rho` (`lr`) at each of its `n` points; what
/// the node count and the a-posteriori check read.
#[derive(Clone, Copy)]
pub(super) struct Rates {
    lb: [f64; RHO_T.len()],
    lr: [f64; RHO_T.len()],
    n: usize,
}

impl Rates {
    /// The fewest nodes on the menu whose bound is below `e^{log_target}`,
    /// or `None`.
    #[inline]
    fn nodes(&self, log_target: f64) -> Option<usize> {
        let mut best = f64::INFINITY;
        for k in 0..self.n {
            // n nodes: the theorem's I_{n-1} (ATAP numbers rules by n + 1 points)
            let n = 1.0 + (self.lb[k] - log_target) / (2.0 * self.lr[k]);
            if !n.is_nan() {
                best = best.min(n);
            }
        }
        NODES.iter().copied().find(|&n| n as f64 >= best && n <= MAX_GAUSS)
    }

    /// Whether the bound for `n` nodes is below `e^{log_target}`.
    fn meets(&self, n: usize, log_target: f64) -> bool {
        (0..self.n).any(|k| self.lb[k] - 2.0 * (n as f64 - 1.0) * self.lr[k] <= log_target)
    }
}

/// `x^n` for the small powers of the bound's terms (`n <= 6`) by repeated
/// multiplication (`powi`'s library call costs more than the rest of a
/// term; at most `n eps` relative, far inside [`LN_MARGIN`]).
#[inline]
fn ipow(x: f64, n: u32) -> f64 {
    let mut y = 1.0;
    for _ in 0..n {
        y *= x;
    }
    y
}

/// `ln x` to 1.4e-5 absolute for positive normal `x` (and `ln x >= 0`: to
/// 2e-5 relative): exponent bits and `2 atanh(s)` to `s^7`, `s = (m - 1)/(m + 1)`,
/// `m` in [1, 2) (truncation `<= 2 s^9 / (9 (1 - s^2)) <= 1.3e-5`, `|s| <= 1/3`).
/// The callers add [`LN_MARGIN`] where a bound must stay an upper bound.
#[inline]
pub(super) fn fast_ln(x: f64) -> f64 {
    // (one range test: NaN, zero, negative, subnormal and infinite all fail it)
    if !(f64::MIN_POSITIVE..=f64::MAX).contains(&x) {
        return math::ln(x);
    }
    let bits = x.to_bits();
    let e = ((bits >> 52) & 0x7ff) as i64 - 1023;
    let m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
    let s = (m - 1.0) / (m + 1.0);
    let s2 = s * s;
    let l = 2.0 * s * (1.0 + s2 * (1.0 / 3.0 + s2 * (1.0 / 5.0 + s2 * (1.0 / 7.0))));
    e as f64 * core::f64::consts::LN_2 + l
}

/// What each [`fast_ln`] may be off by, with room.
pub(super) const LN_MARGIN: f64 = 1e-4;

/// `n`-node Gauss-Legendre of the piece's integrand without `pre`: in `v`
/// form `e^{log_shift - H x} f(V, x) / (1 + x^2)` on `[c - r, c + r]`, in `nu`
/// form `e^{log_shift - H/x} f(Nu, x) / (1 + x^2)`.
fn rule(f: &Frame, side: Side, regime: Regime, c: f64, r: f64, nu: bool, n: usize) -> f64 {
    let (h, l) = (f.big_h, f.log_shift);
    super::gauss_legendre::with_rule(n, |x, w| {
        let mut s = 0.0;
        for i in 0..x.len() {
            let z = c + r * x[i];
            let k = if nu { l - h / z } else { l - h * z };
            s += w[i] * math::exp(k) * f.f(side, z, regime) / (1.0 + z * z);
        }
        s * r
    })
}

/// A Gauss rule's form of a kink-free piece: `(side of f, c, r, nu form)`,
/// the rule on `[c - r, c + r]` in that side's variable.
type Form = (Side, f64, f64, bool);

/// The candidate forms of the piece `[a, b]` of `side`, in a fixed order
/// (`v` first), and how many there are: a `v` piece in `v`; a `nu` piece as
/// `[1/b, 1/a]` in `v` or in `nu`. `None` for a `nu` piece reaching
/// `nu = 0`, which no Gauss rule's ellipse can keep away from (the product
/// rule's, `eval/product.rs`).
fn forms(side: Side, a: f64, b: f64) -> Option<([Form; 2], usize)> {
    let v_of = |a: f64, b: f64| (Side::V, 0.5 * (a + b), 0.5 * (b - a), false);
    match side {
        Side::V => Some(([v_of(a, b), v_of(a, b)], 1)),
        Side::Nu if a > 0.0 => Some((
            [v_of(1.0 / b, 1.0 / a), (Side::Nu, 0.5 * (a + b), 0.5 * (b - a), true)],
            2,
        )),
        Side::Nu => None,
    }
}

/// The order in which a channel tries [`forms`]: the form likelier to win
/// first, `v` where the kernel is steep (`H > 1`; in `nu` its bound is
/// loose), else `nu`.
fn form_order(f: &Frame, n_c: usize) -> [usize; 2] {
    if n_c == 1 || f.big_h > 1.0 {
        [0, 1]
    } else {
        [1, 0]
    }
}

/// The logarithm of a first guess of a form's value (without `f.pre`):
/// `p_mid = f / (1 + c^2)` at the middle times the kernel's integral over
/// the piece, within a factor 2 (`v`: `e^{-H (c - r)} (1 - e^{-2 H r}) / H`).
#[inline(always)]
fn log_first_guess(f: &Frame, c: f64, r: f64, nu: bool, p_mid: f64) -> f64 {
    let log_k = if nu {
        f.log_shift - f.big_h / c + fast_ln(2.0 * r)
    } else {
        f.log_shift - f.big_h * (c - r) + fast_ln((2.0 * r).min(1.0 / f.big_h))
    };
    log_k + fast_ln(p_mid)
}

/// [`log_first_guess`] from `ln_2r = fast_ln(2 r)` and `ln_p = fast_ln(p_mid)`,
/// which do not depend on the channel of an RGB medium, made once per form
/// in [`gauss_piece_rgb`] (the same value bit for bit: `fast_ln` of `min(2 r,
/// 1/H)` is `ln_2r` wherever the minimum is `2 r`; test
/// `first_guess_from_shared_logs_is_bit_equal`).
#[inline(always)]
fn log_first_guess_from(f: &Frame, c: f64, r: f64, nu: bool, ln_2r: f64, ln_p: f64) -> f64 {
    let log_k = if nu {
        f.log_shift - f.big_h / c + ln_2r
    } else {
        let len = (2.0 * r).min(1.0 / f.big_h);
        let ln_len = if len.to_bits() == (2.0 * r).to_bits() {
            ln_2r
        } else {
            fast_ln(len)
        };
        f.log_shift - f.big_h * (c - r) + ln_len
    };
    log_k + ln_p
}

/// The node count up to which the first form's rule is kept without
/// bounding the second. A second form's bound costs about as much as 8 to 10
/// evaluations of the integrand (measured, thick-rayleigh): where the kernel
/// is steep (H > 1) it is not tried unless it could save more than that; in
/// thin media unless the first asks for more than 10 (both forms were
/// bounded there before; with the product rule at nu = 0 and three rho
/// points the second bound no longer paid at few nodes).
fn second_form_above(f: &Frame) -> usize {
    if f.big_h > 1.0 {
        SECOND_FORM_ABOVE
    } else {
        SECOND_FORM_ABOVE_THIN
    }
}

/// A plain Gauss rule on the kink-free piece `[a, b]` of `side` in `regime`
/// (any but `Dark`), when the bound says that at most [`MAX_GAUSS`] nodes give relative
/// error `tolerance`: `(value, error bound, nodes)` without the factor `f.pre`.
/// A `nu` piece is taken in `nu` or as `[1/b, 1/a]` in `v`, whichever needs
/// fewer nodes; the form likelier to win (`v` where `H > 1`) is bounded first
/// and, where `H > 1`, the other only when the first needs more than
/// [`SECOND_FORM_ABOVE`] nodes.
pub(crate) fn gauss_piece(
    f: &Frame,
    bounds: &[PhaseBound; 2],
    side: Side,
    regime: Regime,
    a: f64,
    b: f64,
    tolerance: f64,
) -> Option<(f64, f64, usize)> {
    // Tabulated cubics: the bound is implemented and tested
    // (`profile_bounds_hold_and_how_loose`), but not used: with it, auto at
    // 1e-9 missed tests/tabulated.rs's proptest (a table lit only behind the
    // light, value 1.4e-12) by 1.1x the tolerance against `reference`; not yet
    // told whether the rule or the reference is off, so those pieces stay on
    // the series.
    if !(b > a) || matches!(regime, Regime::Dark | Regime::Interval(_)) {
        return None;
    }
    let Some((cands, n_c)) = forms(side, a, b) else {
        // [0, b]: no Gauss rule's ellipse can avoid nu = 0; the
        // product rule integrates the kernel exactly instead
        return super::product::zero_piece(f, &bounds[1], regime, b, tolerance);
    };
    let log_tol = fast_ln(tolerance) - LN_MARGIN;
    let mut best: Option<(usize, usize, Rates)> = None;
    for &i in &form_order(f, n_c)[..n_c] {
        let (s, c, r, nu) = cands[i];
        let prof = ProfileFactor::new(f, s, regime)?;
        let Some(m) = Model::new(f, &bounds[side_index(s)], prof, c, r, nu, log_tol) else {
            // no rule of this form can pass (`hopeless`): as `nodes` = None
            continue;
        };
        let m = m.rates();
        let log_est = log_first_guess(f, c, r, nu, f.f(s, c, regime) / (1.0 + c * c));
        if let Some(n) = m.nodes(log_tol + log_est) {
            if best.as_ref().is_none_or(|b| n < b.0) {
                best = Some((n, i, m));
            }
        }
        if best.as_ref().is_some_and(|b| b.0 <= second_form_above(f)) {
            break;
        }
    }
    let (n, i, m) = best?;
    let (s, c, r, nu) = cands[i];
    let q = rule(f, s, regime, c, r, nu, n);
    checked(f, &m, regime, cands[i], n, q, log_tol, tolerance)
}

/// The a-posteriori part of [`gauss_piece`]: the `n`-node value `q` of form
/// `cand` checked against the bound `m` at the relative tolerance measured
/// against `q` itself (the first guess of the size may be off); one retry
/// with the nodes that `q` says are needed, else `None`.
#[allow(clippy::too_many_arguments)]
#[inline]
fn checked(
    f: &Frame,
    m: &Rates,
    regime: Regime,
    cand: (Side, f64, f64, bool),
    mut n: usize,
    mut q: f64,
    log_tol: f64,
    tolerance: f64,
) -> Option<(f64, f64, usize)> {
    let (s, c, r, nu) = cand;
    let mut evals = n;
    let log_q = fast_ln(q) - LN_MARGIN;
    if !(q > 0.0) || !q.is_finite() {
        return None;
    }
    if !m.meets(n, log_tol + log_q) {
        n = m.nodes(log_tol + log_q)?;
        q = rule(f, s, regime, c, r, nu, n);
        evals += n;
        if !(q > 0.0) || !q.is_finite() || !m.meets(n, log_tol + fast_ln(q) - LN_MARGIN) {
            return None;
        }
    }
    Some((q, tolerance * q, evals))
}

/// [`gauss_piece`] for the channels of an RGB medium at once: `fs[c]` are
/// one ray's frames for the channels, equal but for `sigma_s` and `sigma_t`
/// (`Frame::with_channel`); `active[c]` says which to evaluate (the others
/// answer `None`). Each channel gets exactly what [`gauss_piece`] gives it
/// on its own, bit for bit (a test holds it to that): the same forms in the
/// same order, the same node counts, the same checks; what is shared is what
/// does not depend on the channel: the candidate forms, the profile factor,
/// the bound's channel-independent parts ([`Model::for_channel`]: the phase's
/// and the profile's factors on the ellipses; per channel only the kernel's
/// term of each `rho` point is added), the first guess's `f` at the middle,
/// and, where channels choose the same form and node count, `f / (1 + x^2)` at
/// the nodes (one profile x phase evaluation a node, one exponential a node
/// and channel). Pieces at `nu = 0` (the product rule) stay per channel.
#[allow(clippy::too_many_arguments)]
pub(crate) fn gauss_piece_rgb(
    fs: &[Frame; 3],
    active: [bool; 3],
    bounds: &[PhaseBound; 2],
    side: Side,
    regime: Regime,
    a: f64,
    b: f64,
    tolerance: f64,
) -> [Option<(f64, f64, usize)>; 3] {
    let mut out = [None; 3];
    if !(b > a) || matches!(regime, Regime::Dark | Regime::Interval(_)) {
        return out;
    }
    // the candidate forms in a fixed order; each channel tries them in
    // gauss_piece's order for its own H
    let Some((cands, n_c)) = forms(side, a, b) else {
        for c in 0..3 {
            if active[c] {
                out[c] = super::product::zero_piece(&fs[c], &bounds[1], regime, b, tolerance);
            }
        }
        return out;
    };
    let log_tol = fast_ln(tolerance) - LN_MARGIN;
    // per form, made by the first channel that tries it: the model (the
    // outer None where the profile has no factor, the inner where the form
    // is `hopeless`) and the middle's f / (1 + c^2)
    let mut shared: [Option<SharedForm>; 2] = [None, None];
    let mut choice: [Option<(usize, usize, Rates)>; 3] = [None, None, None];
    for ch in 0..3 {
        if !active[ch] {
            continue;
        }
        let f = &fs[ch];
        let mut best: Option<(usize, usize, Rates)> = None;
        let mut declined = false;
        for &j in &form_order(f, n_c)[..n_c] {
            let (s, c, r, nu) = cands[j];
            let entry = shared[j].get_or_insert_with(|| {
                ProfileFactor::new(f, s, regime).map(|prof| {
                    Model::new(f, &bounds[side_index(s)], prof, c, r, nu, log_tol)
                        .map(|m| (m, fast_ln(2.0 * r), fast_ln(f.f(s, c, regime) / (1.0 + c * c))))
                })
            });
            let Some(entry) = entry else {
                // as gauss_piece's `?`
                declined = true;
                break;
            };
            // (the `hopeless` test does not depend on the channel)
            let Some((base, ln_2r, ln_p)) = entry else {
                continue;
            };
            let m = base.for_channel(f);
            let log_est = log_first_guess_from(f, c, r, nu, *ln_2r, *ln_p);
            if let Some(n) = m.nodes(log_tol + log_est) {
                if best.as_ref().is_none_or(|b| n < b.0) {
                    best = Some((n, j, m));
                }
            }
            if best.as_ref().is_some_and(|b| b.0 <= second_form_above(f)) {
                break;
            }
        }
        if !declined {
            choice[ch] = best;
        }
    }
    // the rules: channels with the same form and node count share the nodes' f
    let mut done = [false; 3];
    for ch in 0..3 {
        let Some((n, j, _)) = choice[ch] else {
            continue;
        };
        if done[ch] {
            continue;
        }
        let mut group = [false; 3];
        for d in ch..3 {
            if choice[d].as_ref().is_some_and(|x| x.0 == n && x.1 == j) {
                group[d] = true;
                done[d] = true;
            }
        }
        let (s, c, r, nu) = cands[j];
        let q = rule_rgb(fs, group, s, regime, c, r, nu, n);
        for d in 0..3 {
            if group[d] {
                let m = &choice[d].as_ref().unwrap().2;
                out[d] = checked(&fs[d], m, regime, cands[j], n, q[d], log_tol, tolerance);
            }
        }
    }
    out
}

/// [`gauss_piece_rgb`]'s per-form entry: `None` where the profile has no
/// factor, `Some(None)` where the form is [`hopeless`], else the model and
/// the channel-independent logarithms of [`log_first_guess_from`]: of `2 r`
/// and of the middle's `f / (1 + c^2)`.
type SharedForm = Option<Option<(Model, f64, f64)>>;

/// [`rule`] for the channels in `group` at once: `f / (1 + x^2)` at each node
/// once, the kernel per channel; each channel's sum bit for bit [`rule`]'s
/// (the same products in the same order).
#[allow(clippy::too_many_arguments)]
fn rule_rgb(
    fs: &[Frame; 3],
    group: [bool; 3],
    side: Side,
    regime: Regime,
    c: f64,
    r: f64,
    nu: bool,
    n: usize,
) -> [f64; 3] {
    let first = group.iter().position(|&g| g).unwrap_or(0);
    let f0 = &fs[first];
    let h = [fs[0].big_h, fs[1].big_h, fs[2].big_h];
    let l = [fs[0].log_shift, fs[1].log_shift, fs[2].log_shift];
    super::gauss_legendre::with_rule(n, |x, w| {
        let mut s = [0.0; 3];
        for i in 0..x.len() {
            let z = c + r * x[i];
            let fz = f0.f(side, z, regime);
            let dz = 1.0 + z * z;
            for ch in 0..3 {
                if group[ch] {
                    let k = if nu { l[ch] - h[ch] / z } else { l[ch] - h[ch] * z };
                    s[ch] += w[i] * math::exp(k) * fz / dz;
                }
            }
        }
        [s[0] * r, s[1] * r, s[2] * r]
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::Geometry;
    use crate::light::Light;
    use crate::medium::{Medium, Ray};

    /// A random ellipse of the factor tests: the piece `[c - r, c + r]`
    /// (`c` in `[-3, 3]`, `r` from 1e-3 to 2), `rho - 1` from 1e-4 to 3, and
    /// the ellipse's semi-axes `(r a, r b)`.
    fn random_ellipse(rnd: &mut impl FnMut() -> f64) -> (f64, f64, f64, f64, f64) {
        let c = 6.0 * rnd() - 3.0;
        let r = 10f64.powf(-3.0 + 3.3 * rnd());
        let rho = 1.0 + 10f64.powf(-4.0 + 4.5 * rnd());
        let (a, b) = (0.5 * (rho + 1.0 / rho), 0.5 * (rho - 1.0 / rho));
        (c, r, rho, r * a, r * b)
    }

    /// Point `k` of the 1000 equally spaced in angle on the ellipse of
    /// semi-axes `(ra, rb)` about `c`.
    fn on_ellipse(c: f64, ra: f64, rb: f64, k: usize) -> (f64, f64) {
        let t = core::f64::consts::TAU * k as f64 / 1000.0;
        (c + ra * t.cos(), rb * t.sin())
    }

    /// The angle form of `|cos_l|` ([`ProfileFactor::angle_bound`]) against
    /// dense samples of the ellipse (1000 points; `cos_l` is analytic inside,
    /// so the boundary's maximum is the ellipse's): 5000 random cases, axes
    /// of every direction (`A = sqrt(P^2 + S^2)` from 0.05 to 1), pieces on
    /// both sides of 0, thin ellipses and ellipses next to the poles `+- i`
    /// included; never below the sampled maximum. Also counted: how often it
    /// is tighter than the Taylor form `T(0)`, and by how much at the median.
    #[test]
    fn angle_form_bounds_cos_l() {
        let mut rnd = crate::test_util::uniform(8);
        let (mut checked, mut wins, mut gains) = (0, 0, Vec::new());
        for case in 0..5_000 {
            let (c, r, rho, ra, rb) = random_ellipse(&mut rnd);
            let s_one = semi_major(c, r, 1.0);
            if !(ra < s_one) {
                continue;
            }
            let lo_one = pole_low(c, r, 1.0, s_one, ra, rho);
            let amp = 0.05 + 0.95 * rnd();
            let th0 = core::f64::consts::TAU * rnd();
            let (p, sv) = (amp * th0.cos(), amp * th0.sin());
            let q = [p, 2.0 * sv, -p];
            let pf = ProfileFactor {
                kind: FactorKind::Power {
                    scale: 1.0,
                    power: 1.0,
                    branch: false,
                    trig: true,
                },
                q,
                round: 8.0 * f64::EPSILON * (q[0].abs() + q[1].abs() + q[2].abs()),
            };
            let bound = pf.angle_bound(c, ra, lo_one, rho);
            let cmax = (0..1000)
                .map(|k| {
                    let (x, y) = on_ellipse(c, ra, rb, k);
                    // Q(z) / (1 + z^2), z = x + i y
                    let (qre, qim) = (q[0] * (x * x - y * y) + q[1] * x + q[2], 2.0 * q[0] * x * y + q[1] * y);
                    let (dre, dim) = (1.0 + x * x - y * y, 2.0 * x * y);
                    qre.hypot(qim) / dre.hypot(dim)
                })
                .fold(0.0, f64::max);
            assert!(
                cmax <= bound * (1.0 + 1e-12),
                "case {case}: max |cos_l| {cmax:e} above its angle bound {bound:e} (c {c}, r {r}, rho {rho}, P {p}, S {sv})"
            );
            checked += 1;
            let seg = pf.seg_max(c, r);
            let taylor = (math::abs((q[0] * c + q[1]) * c + q[2])
                + math::abs(2.0 * q[0] * c + q[1]) * ra
                + math::abs(q[0]) * ra * ra)
                .min(rho * rho * seg)
                / (lo_one * lo_one);
            if bound < taylor {
                wins += 1;
            }
            gains.push(taylor / bound.min(taylor));
        }
        gains.sort_by(f64::total_cmp);
        std::println!(
            "angle form: {checked} ellipses, tighter than the Taylor form in {wins}, median gain {:.2}x, p90 {:.2}x",
            gains[gains.len() / 2],
            gains[gains.len() * 9 / 10]
        );
        assert!(
            checked > 3000 && wins > 1000,
            "the angle form is exercised ({checked}, {wins})"
        );
    }

    /// The two tighter factors of the bound against dense samples of the
    /// ellipse `E_rho` (1000 points), 5000 random cases each, thin ellipses (`rho - 1`
    /// down to 1e-4) and ellipses next to the poles included: `|Q|` (Taylor
    /// form or Bernstein's lemma, `e^{`[`ProfileFactor::log_bound`]`}` with `L_1 = 1`)
    /// is never below the largest sampled `|Q(z)|`, and [`pole_low`] never
    /// above the smallest sampled `sqrt|z^2 + y^2|` (the minimum modulus
    /// principle: `z^2 + y^2` has no zero inside, so the boundary's minimum is
    /// the ellipse's). Also counted: how often each new form is the tighter one.
    #[test]
    fn bernstein_and_real_part_factors_hold() {
        let mut rnd = crate::test_util::uniform(7);
        let (mut bern_wins, mut re_wins, mut poles) = (0, 0, 0);
        for case in 0..5_000 {
            let (c, r, rho, ra, rb) = random_ellipse(&mut rnd);
            let bound_at = |z: (f64, f64), f: &dyn Fn(f64, f64) -> f64| f(z.0, z.1);
            let on = |k: usize| on_ellipse(c, ra, rb, k);
            // a quadratic whose roots lie near the piece half the time (its
            // terms cancel there, as a narrow cone's falloff band's do)
            let alpha = 4.0 * rnd() - 2.0;
            let (x1, x2) = if case % 2 == 0 {
                (c + r * (2.4 * rnd() - 1.2), c + r * (2.4 * rnd() - 1.2))
            } else {
                (6.0 * rnd() - 3.0, 6.0 * rnd() - 3.0)
            };
            let q = [alpha, -alpha * (x1 + x2), alpha * x1 * x2];
            let pf = ProfileFactor {
                kind: FactorKind::Power {
                    scale: 1.0,
                    power: 1.0,
                    branch: false,
                    trig: false,
                },
                q,
                round: 8.0 * f64::EPSILON * (q[0].abs() + q[1].abs() + q[2].abs()),
            };
            let seg = pf.seg_max(c, r);
            // (as the model uses it: fast_ln's error inside LN_MARGIN)
            let bound = pf.log_bound(c, ra, 1.0, rho, seg).exp();
            let taylor = (q[0] * c + q[1]) * c + q[2];
            let taylor = taylor.abs() + (2.0 * q[0] * c + q[1]).abs() * ra + q[0].abs() * ra * ra;
            if rho * rho * seg < taylor {
                bern_wins += 1;
            }
            let qmax = (0..1000)
                .map(|k| {
                    bound_at(on(k), &|x, y| {
                        // Q(x + i y) = (q0 (x^2 - y^2) + q1 x + q2) + i (2 q0 x y + q1 y)
                        let re = q[0] * (x * x - y * y) + q[1] * x + q[2];
                        let im = 2.0 * q[0] * x * y + q[1] * y;
                        re.hypot(im)
                    })
                })
                .fold(0.0, f64::max);
            assert!(
                qmax <= bound * (1.0 + 1e-12) + 1e-300,
                "case {case}: max |Q| {qmax:e} above its bound {bound:e} (c {c}, r {r}, rho {rho}, q {q:?})"
            );
            // the poles +- i y, the ellipse kept off them
            let y = 10f64.powf(-3.0 + 3.7 * rnd());
            let s_y = semi_major(c, r, y);
            if !(ra < s_y) {
                continue;
            }
            poles += 1;
            let low = pole_low(c, r, y, s_y, ra, rho);
            if low > s_y - ra {
                re_wins += 1;
            }
            let pmin = (0..1000)
                .map(|k| {
                    bound_at(on(k), &|x, yy| {
                        let re = x * x - yy * yy + y * y;
                        let im = 2.0 * x * yy;
                        re.hypot(im).sqrt()
                    })
                })
                .fold(f64::INFINITY, f64::min);
            assert!(
                low <= pmin * (1.0 + 1e-12),
                "case {case}: lower bound {low:e} above min sqrt|z^2 + y^2| {pmin:e} (c {c}, r {r}, rho {rho}, y {y})"
            );
        }
        std::println!("Bernstein's lemma tighter in {bern_wins} of 5000; the real part in {re_wins} of {poles}");
        assert!(bern_wins > 250 && re_wins > 250, "the new forms are exercised");
    }

    #[test]
    fn fast_ln_within_its_stated_error() {
        let mut x = 1e-300;
        while x < 1e300 {
            for k in 0..7 {
                let y = x * (1.0 + k as f64 / 7.0);
                let (a, b) = (fast_ln(y), y.ln());
                assert!((a - b).abs() <= 1.4e-5, "{y}: {a} vs {b}");
                if b >= 0.0 {
                    assert!((a - b).abs() <= 2e-5 * b.abs() + 1e-300, "{y}");
                }
            }
            x *= 3.7;
        }
    }

    /// The node counts of the looseness statistic (the menu before it was refined).
    const LOOSENESS_NODES: [usize; 10] = [3, 4, 6, 8, 12, 16, 24, 32, 48, 64];

    /// The kink-free intervals of `f`'s halves, split at the profile's
    /// kinks as `adaptive::intervals` splits them (without a cut), each with
    /// its regime at the middle: `(side, a, b, regime)`.
    fn kink_free_pieces(f: &Frame) -> alloc::vec::Vec<(Side, f64, f64, Regime)> {
        let mut out = alloc::vec::Vec::new();
        let mut ks = [0.0; crate::frame::MAX_KINKS];
        for half in f.halves() {
            let nk = f.kinks(half, &mut ks);
            let mut lo = half.lo;
            for &x in ks[..nk].iter().chain(core::iter::once(&half.hi)) {
                if x > lo {
                    out.push((half.side, lo, x, f.regime(half.side, 0.5 * (lo + x))));
                    lo = x;
                }
            }
        }
        out
    }

    /// 64 panels of 64-node Gauss-Legendre, graded towards `lo` (where a
    /// forward peak sits): far below every bound tested.
    fn composite(g: &dyn Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
        let mut x = [0.0; 64];
        let mut w = [0.0; 64];
        crate::quad::gauss_legendre(&mut x, &mut w);
        let at = |k: f64| lo + (hi - lo) * (k / 64.0).powi(3);
        (0..64)
            .map(|k| {
                let (a, b) = (at(k as f64), at(k as f64 + 1.0));
                let (c, r) = (0.5 * (a + b), 0.5 * (b - a));
                r * (0..64).map(|i| w[i] * g(c + r * x[i])).sum::<f64>()
            })
            .sum()
    }

    /// On every kink-free piece where a rule is chosen, its error against the
    /// reference quadrature of the same piece is below the bound it reports.
    #[test]
    fn chosen_rules_meet_their_bounds() {
        let phases = [
            Phase::Isotropic,
            Phase::Rayleigh,
            Phase::HenyeyGreenstein { g: 0.5 },
            Phase::HenyeyGreenstein { g: -0.7 },
            Phase::HenyeyGreenstein { g: 0.95 },
            Phase::Schlick { k: 0.6 },
            Phase::CornetteShanks { g: 0.4 },
            Phase::DoubleHg {
                g1: 0.8,
                g2: -0.3,
                weight: 0.7,
            },
        ];
        let mut chosen = 0;
        for (i, &phase) in phases.iter().enumerate() {
            for (j, &sigma_t) in [1e-3, 0.1, 2.0, 30.0].iter().enumerate() {
                for &tol in &[1e-2, 1e-4, 1e-8] {
                    let ray = Ray::new([0.0; 3], [0.0, 0.0, 1.0], 0.3 * j as f64, 4.0 + i as f64).unwrap();
                    let medium = Medium::new(0.5 * sigma_t, sigma_t, phase).unwrap();
                    let light = Light::point([0.7, 0.2, 2.0 + 0.5 * i as f64]).unwrap();
                    let Geometry::Frame(f) = Geometry::new(&ray, &medium, &light).unwrap() else {
                        panic!()
                    };
                    for half in f.halves() {
                        let Some((q, err, _)) = gauss_piece(
                            &f,
                            &PhaseBound::both(phase),
                            half.side,
                            Regime::Full,
                            half.lo,
                            half.hi,
                            tol,
                        ) else {
                            continue;
                        };
                        chosen += 1;
                        let exact = composite(&|x: f64| f.integrand(half.side, x) / f.pre, half.lo, half.hi);
                        assert!(
                            (q - exact).abs() <= err + 1e-14 * exact,
                            "{phase:?} sigma_t {sigma_t} tol {tol}: {q} vs {exact}, bound {err}"
                        );
                    }
                }
            }
        }
        assert!(chosen > 50, "{chosen}");
    }

    /// `log_first_guess_from` with the shared logarithms is
    /// `log_first_guess` bit for bit, in both forms, where `2 r` or `1/H` is
    /// the shorter length and where they tie.
    #[test]
    fn first_guess_from_shared_logs_is_bit_equal() {
        let mut rnd = crate::test_util::uniform(20261223);
        let mut ties = 0;
        for k in 0..20_000 {
            let sigma_t = 10f64.powf(-4.0 + 6.0 * rnd());
            let medium = Medium::new(0.5 * sigma_t, sigma_t, Phase::HenyeyGreenstein { g: 0.5 }).unwrap();
            let ray = Ray::new([0.0; 3], [0.0, 0.0, 1.0], 0.0, 10f64.powf(3.0 * rnd())).unwrap();
            let light = Light::point([1.0 + rnd(), 0.3, 2.0 * rnd()]).unwrap();
            let Geometry::Frame(f) = Geometry::new(&ray, &medium, &light).unwrap() else {
                continue;
            };
            let c = 10f64.powf(-3.0 + 5.0 * rnd());
            // every fourth: 2 r exactly 1/H (when that is a valid radius)
            let r = if k % 4 == 0 { 0.5 / f.big_h } else { c * rnd() };
            if (2.0 * r).to_bits() == (1.0 / f.big_h).to_bits() {
                ties += 1;
            }
            let p_mid = 10f64.powf(-10.0 + 12.0 * rnd());
            for nu in [false, true] {
                let a = log_first_guess(&f, c, r, nu, p_mid);
                let b = log_first_guess_from(&f, c, r, nu, fast_ln(2.0 * r), fast_ln(p_mid));
                assert_eq!(a.to_bits(), b.to_bits(), "c {c:e} r {r:e} H {:e} nu {nu}", f.big_h);
            }
        }
        assert!(ties > 1000, "{ties}");
    }

    /// [`hopeless`] only declines what the full bound declines: on every
    /// kink-free piece of a spread of frames (point, cone and `cos^e` lights,
    /// `e` up to 10 000 and non-integer; six phases; `sigma_t` from 1e-4 to
    /// 100; near, far and unbounded rays), both candidate forms, at five
    /// tolerances, a piece that `hopeless` turns down gets no node count from
    /// the full model either, so `gauss_piece`'s decisions are unchanged.
    #[test]
    fn hopeless_pieces_are_declined_by_the_full_bound() {
        let mut rnd = crate::test_util::uniform(20261222);
        let profiles = [
            Profile::Uniform,
            Profile::cone(6.0, 11.0).unwrap(),
            Profile::cone(0.5, 1.0).unwrap(),
            Profile::cos_power(2.5).unwrap(),
            Profile::cos_power(8.0).unwrap(),
            Profile::cos_power(100.5).unwrap(),
            Profile::cos_power(10000.0).unwrap(),
        ];
        let phases = [
            Phase::Isotropic,
            Phase::HenyeyGreenstein { g: 0.55 },
            Phase::HenyeyGreenstein { g: -0.99 },
            Phase::Schlick { k: 0.9 },
            Phase::CornetteShanks { g: 0.7 },
            Phase::DoubleHg {
                g1: 0.9,
                g2: -0.4,
                weight: 0.6,
            },
        ];
        let (mut pieces, mut hopeless_n, mut declined_n) = (0usize, 0usize, 0usize);
        for case in 0..1500 {
            let profile = profiles[case % profiles.len()];
            let phase = phases[(case / profiles.len()) % phases.len()];
            let sigma_t = 10f64.powf(-4.0 + 6.0 * rnd());
            let pos = [4.0 * rnd() - 2.0, 10f64.powf(-3.0 + 4.0 * rnd()), 6.0 * rnd()];
            let aim = [2.0 * rnd() - 1.0, 0.0, 8.0 * rnd()];
            let axis = [aim[0] - pos[0], aim[1] - pos[1], aim[2] - pos[2]];
            let light = match profile {
                Profile::Uniform => Light::point(pos),
                p => Light::spot(pos, axis, p),
            };
            let Ok(light) = light else {
                continue;
            };
            let t_max = if case % 3 == 0 {
                f64::INFINITY
            } else {
                10f64.powf(3.0 * rnd())
            };
            let Ok(ray) = Ray::new([0.0; 3], [0.1 * rnd(), 0.05 * rnd(), 1.0], 0.0, t_max) else {
                continue;
            };
            let medium = Medium::new(0.5 * sigma_t, sigma_t, phase).unwrap();
            let Ok(Geometry::Frame(f)) = Geometry::new(&ray, &medium, &light) else {
                continue;
            };
            let pbs = PhaseBound::both(phase);
            for (side, a, b, regime) in kink_free_pieces(&f) {
                if matches!(regime, Regime::Dark | Regime::Interval(_)) {
                    continue;
                }
                let Some((cands, n_c)) = forms(side, a, b) else {
                    continue;
                };
                for &(s, c, r, nu) in &cands[..n_c] {
                    let Some(prof) = ProfileFactor::new(&f, s, regime) else {
                        continue;
                    };
                    pieces += 1;
                    let full = Model::with_form(&f, &pbs[side_index(s)], prof, c, r, nu, false).rates();
                    let reach = Reach::of(&pbs[side_index(s)], &prof, c, r, nu);
                    let log_est = log_first_guess(&f, c, r, nu, f.f(s, c, regime) / (1.0 + c * c));
                    for tol in [0.25 * 1e-1, 0.25 * 1e-2, 0.25 * 1e-4, 0.25 * 1e-8, 0.25 * 1e-12] {
                        let log_tol = fast_ln(tol) - LN_MARGIN;
                        let n = full.nodes(log_tol + log_est);
                        if n.is_none() {
                            declined_n += 1;
                        }
                        if hopeless(reach.rho_max, log_tol) {
                            hopeless_n += 1;
                            assert!(
                                n.is_none(),
                                "{phase:?} {profile:?} sigma_t {sigma_t:e} [{a:e}, {b:e}] {s:?} tol {tol:e}: \
                                     hopeless, but the full bound gives {n:?} nodes (rho_max {})",
                                reach.rho_max
                            );
                        }
                    }
                }
            }
        }
        std::println!(
            "{pieces} pieces x 5 tolerances: {declined_n} declined by the full bound, {hopeless_n} of them by hopeless"
        );
        assert!(
            pieces > 2000 && hopeless_n > 500 && hopeless_n < declined_n,
            "{pieces} {hopeless_n} {declined_n}"
        );
    }

    /// The profile bounds (cone falloff, `cos^e` with integer and
    /// non-integer `e`, tabulated cubics): on every kink-free piece of a
    /// spread of frames, for both candidate forms and every node count of the
    /// menu, the bound of the module docs is never below the error of the
    /// `n`-node rule against composite quadrature of the same piece; and how
    /// loose it is, as `log10(bound / error)` over the cases whose error is
    /// above 1e-12 of the value (printed; asserted to stay under 1e6 at the
    /// median, so that auto's choice is not wastefully expensive).
    #[test]
    fn profile_bounds_hold_and_how_loose() {
        let mut rnd = crate::test_util::uniform(20261216);
        let profiles = [
            Profile::cone(6.0, 11.0).unwrap(),
            Profile::cone(20.0, 40.0).unwrap(),
            Profile::cone(0.5, 1.0).unwrap(),
            Profile::cos_power(1.0).unwrap(),
            Profile::cos_power(2.5).unwrap(),
            Profile::cos_power(8.0).unwrap(),
            Profile::cos_power(30.0).unwrap(),
            Profile::cos_power(100.5).unwrap(),
            Profile::tabulated(
                &[0.0, 10.0, 25.0, 40.0, 60.0, 90.0],
                &[1.0, 0.9, 0.6, 0.5, 0.1, 0.0],
                2.0,
            )
            .unwrap(),
        ];
        let phases = [
            Phase::Isotropic,
            Phase::Rayleigh,
            Phase::HenyeyGreenstein { g: 0.55 },
            Phase::HenyeyGreenstein { g: -0.8 },
            Phase::Schlick { k: 0.4 },
        ];
        let (mut checked, mut logs) = (0usize, Vec::new());
        for case in 0..400 {
            let profile = profiles[case % profiles.len()];
            let phase = phases[(case / profiles.len()) % phases.len()];
            let sigma_t = 10f64.powf(-2.0 + 3.0 * rnd());
            let pos = [4.0 * rnd() - 2.0, 1.0 + 3.0 * rnd(), 6.0 * rnd()];
            let aim = [2.0 * rnd() - 1.0, 0.0, 8.0 * rnd()];
            let axis = [aim[0] - pos[0], aim[1] - pos[1], aim[2] - pos[2]];
            let Ok(light) = Light::spot(pos, axis, profile) else {
                continue;
            };
            let ray = Ray::new([0.0; 3], [0.1 * rnd(), 0.05 * rnd(), 1.0], 0.0, 2.0 + 10.0 * rnd()).unwrap();
            let medium = Medium::new(0.5 * sigma_t, sigma_t, phase).unwrap();
            let Ok(Geometry::Frame(f)) = Geometry::new(&ray, &medium, &light) else {
                continue;
            };
            let pbs = PhaseBound::both(phase);
            for (side, a, b, regime) in kink_free_pieces(&f) {
                if matches!(regime, Regime::Dark | Regime::Full) {
                    continue;
                }
                // the two forms of gauss_piece
                let Some((cands, n_c)) = forms(side, a, b) else {
                    continue;
                };
                for &(s, c, r, nu) in &cands[..n_c] {
                    let prof = ProfileFactor::new(&f, s, regime).unwrap();
                    let m = Model::with_form(&f, &pbs[side_index(s)], prof, c, r, nu, false);
                    if m.n_rho == 0 {
                        continue;
                    }
                    let g = |z: f64| {
                        let k = if nu {
                            f.log_shift - f.big_h / z
                        } else {
                            f.log_shift - f.big_h * z
                        };
                        math::exp(k) * f.f(s, z, regime) / (1.0 + z * z)
                    };
                    let exact = composite(&g, c - r, c + r);
                    for n in NODES {
                        let q = rule(&f, s, regime, c, r, nu, n);
                        let bound = (0..m.n_rho)
                            .map(|k| m.lb[k] - 2.0 * (n - 1) as f64 * m.lr[k])
                            .fold(f64::INFINITY, f64::min)
                            .exp();
                        let err = (q - exact).abs();
                        assert!(
                            err <= bound + 1e-13 * exact.abs(),
                            "{profile:?} {phase:?} sigma_t {sigma_t} {s:?} nu-form {nu} [{}, {}] n {n}: \
                                 error {err:e} above the bound {bound:e} (value {exact:e})",
                            c - r,
                            c + r
                        );
                        checked += 1;
                        // the looseness statistic over the first menu's node
                        // counts, so that it compares with the figures quoted
                        // in docs/numerics.md (the bound is checked at all)
                        if err > 1e-12 * exact.abs() && bound.is_finite() && LOOSENESS_NODES.contains(&n) {
                            logs.push((bound / err).log10());
                        }
                    }
                }
            }
        }
        logs.sort_by(f64::total_cmp);
        assert!(
            checked > 2000 && logs.len() > 200,
            "{checked} checked, {} above rounding",
            logs.len()
        );
        let at = |p: f64| logs[((logs.len() - 1) as f64 * p) as usize];
        std::println!(
            "profile bounds: {checked} (piece, form, n) checked; log10(bound/error) over {} cases: \
             min {:.1}, median {:.1}, p90 {:.1}, max {:.1}",
            logs.len(),
            logs[0],
            at(0.5),
            at(0.9),
            logs[logs.len() - 1]
        );
        assert!(at(0.5) < 6.0, "median looseness 10^{:.1}", at(0.5));
    }
}
