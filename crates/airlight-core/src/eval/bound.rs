//! A-priori error bound of an `n`-node Gauss-Legendre rule on one kink-free
//! piece, from the integrand's analyticity (Bernstein ellipses), and the
//! cheapest node count that meets a tolerance: the cost model of `auto`.
//!
//! For `g` analytic inside the ellipse `E_rho` with foci at the ends of
//! `[c - r, c + r]` (semi-axes `r a`, `r b`, `a = (rho + 1/rho)/2`,
//! `b = (rho - 1/rho)/2`) and `|g| <= M` there (Trefethen, *Approximation
//! Theory and Approximation Practice*, Thm. 19.3, scaled to the interval):
//!
//! ```text
//! |I - Q_n| <= r 64 M / (15 (rho^2 - 1) rho^{2n})
//! ```
//!
//! The integrand of a piece in regime `Full` (constant profile: a point
//! light, or inside a cone's inner angle) is `e^{kernel} P(x)` with
//! `P = phase(mu(x)) / (1 + x^2)` a product of powers of `|z^2 + y^2|` (`y`: the
//! distances from 0 of the poles `+- i y` on the imaginary axis: `y = 1` from
//! `1 + x^2`, `y = s` from the phase's peak, module docs of [`super::adaptive`]'s
//! `peak_scale`) and of `1 + z^4` (Rayleigh, Cornette-Shanks). On `E_rho`:
//! - the distance from `+- i y` to the ellipse is at least
//!   `(sqrt((c + r)^2 + y^2) + sqrt((c - r)^2 + y^2))/2 - r a` (the difference of
//!   the semi-major axes of confocal ellipses; checked numerically on 20 000
//!   random ellipses and points, ratio >= 1), and `|z^2 + y^2|` at most
//!   `(sqrt(c^2 + y^2) + r a)^2`;
//! - the kernel: `|e^{-H z}| <= e^{-H (c - r a)}` in `v` (exact); in `nu`,
//!   `|e^{-H/z}| = e^{-H Re(1/z)}` with `Re(1/z) >= (c - r a)/(c + r a)^2`
//!   (the ellipse must exclude the essential singularity at 0).
//!
//! So `M` is a rigorous upper bound and the bound above is rigorous for the
//! integrand in exact arithmetic. Not rigorous: the relative tolerance is
//! measured against the computed `Q_n` (the integrand is positive, so the
//! pieces' relative errors add to at most the same relative error of the
//! total, but `Q_n` itself carries the error it bounds, <= tolerance); and
//! rounding (the rule's own `~ n eps` relative, far below any tolerance > 1e-13).
//! `rho` is tried on a grid between 1 and the nearest singularity, so the node
//! count is the cheapest on that grid, not the cheapest overall.
//!
//! Not covered (the caller keeps the a-posteriori series pieces there):
//! profiles in their smooth regime (`cos^e` and cone edges: `|cos_l|^e` on
//! the ellipse grows with `e`, no bound implemented), pieces touching
//! `nu = 0`, and pieces needing more than [`MAX_GAUSS`] nodes.

use crate::frame::{Frame, Side};
use crate::light::Regime;
use crate::math;
use crate::phase::Phase;

/// Node counts a piece's plain Gauss rule may use (the cost model's menu).
const NODES: [usize; 10] = [3, 4, 6, 8, 12, 16, 24, 32, 48, 64];

/// The most nodes a plain Gauss rule on one piece may take before the
/// series pieces are cheaper (docs/bench: at rendering tolerances in thick
/// media gauss_legendre with 64 nodes a half beat the series pieces).
pub const MAX_GAUSS: usize = 64;

/// Fractions `t` of the way from 1 to the nearest singularity's `rho`.
const RHO_T: [f64; 5] = [0.1, 0.25, 0.45, 0.7, 0.9];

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

/// The bound's pieces on one interval in one form.
struct Model {
    c: f64,
    r: f64,
    h: f64,
    log_shift: f64,
    /// the `nu` form (kernel `e^{-H/x}`) rather than the `v` form (`e^{-H x}`)
    nu: bool,
    terms: [Term; 2],
    n_terms: usize,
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
}

impl Model {
    fn new(f: &Frame, pb: &PhaseBound, c: f64, r: f64, nu: bool) -> Model {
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
        let rho_max = a_max + math::sqrt((a_max * a_max - 1.0).max(0.0));
        let mut m = Model {
            c,
            r,
            h: f.big_h,
            log_shift: f.log_shift,
            nu,
            terms,
            n_terms,
            s_one,
            s_y,
            c_one: math::sqrt(c * c + 1.0),
            lb: [0.0; RHO_T.len()],
            lr: [0.0; RHO_T.len()],
            n_rho: 0,
        };
        if rho_max > 1.0 && rho_max.is_finite() {
            for t in RHO_T {
                let rho = 1.0 + (rho_max - 1.0) * t;
                if rho > 1.0 {
                    let (lb, lr) = m.log_b0(rho);
                    if lb.is_finite() && lr > 0.0 {
                        m.lb[m.n_rho] = lb;
                        m.lr[m.n_rho] = lr;
                        m.n_rho += 1;
                    }
                }
            }
        }
        m
    }

    /// `ln` of `r 64 M / (15 (rho^2 - 1))` and `ln rho`.
    fn log_b0(&self, rho: f64) -> (f64, f64) {
        let (c, r) = (self.c, self.r);
        let a = 0.5 * (rho + 1.0 / rho);
        let ra = r * a;
        let lo_one = self.s_one - ra;
        let hi_one = self.c_one + ra;
        let zmax = math::abs(c) + ra;
        let mut p = 0.0;
        for k in 0..self.n_terms {
            let t = self.terms[k];
            let mut v = t.coef;
            if t.p2 > 0 {
                v /= math::powi(self.s_y[k] - ra, t.p2);
            }
            if t.q2 > 0 {
                v *= math::powi(hi_one, t.q2);
            } else if t.q2 < 0 {
                v /= math::powi(lo_one, -t.q2);
            }
            if t.z4 {
                v *= 1.0 + zmax * zmax * zmax * zmax;
            }
            p += v;
        }
        let kernel = self.log_shift
            + if self.nu {
                -self.h * (c - ra) / ((c + ra) * (c + ra))
            } else {
                -self.h * (c - ra)
            };
        let lb = kernel + fast_ln(r * 64.0 * p / (15.0 * (rho * rho - 1.0))) + LN_MARGIN;
        (lb, fast_ln(rho) * (1.0 - LN_MARGIN))
    }

    /// The fewest nodes on the menu whose bound is below `e^{log_target}`,
    /// or `None`.
    fn nodes(&self, log_target: f64) -> Option<usize> {
        let mut best = f64::INFINITY;
        for k in 0..self.n_rho {
            let n = (self.lb[k] - log_target) / (2.0 * self.lr[k]);
            if !n.is_nan() {
                best = best.min(n);
            }
        }
        NODES.iter().copied().find(|&n| n as f64 >= best && n <= MAX_GAUSS)
    }

    /// Whether the bound for `n` nodes is below `e^{log_target}`.
    fn meets(&self, n: usize, log_target: f64) -> bool {
        (0..self.n_rho).any(|k| self.lb[k] - 2.0 * n as f64 * self.lr[k] <= log_target)
    }
}

/// `ln x` to 1.4e-5 absolute for positive normal `x` (and `ln x >= 0`: to
/// 2e-5 relative): exponent bits and `2 atanh(s)` to `s^7`, `s = (m - 1)/(m + 1)`,
/// `m` in [1, 2) (truncation `<= 2 s^9 / (9 (1 - s^2)) <= 1.3e-5`, `|s| <= 1/3`).
/// The callers add [`LN_MARGIN`] where a bound must stay an upper bound.
#[inline]
fn fast_ln(x: f64) -> f64 {
    if !(x > 0.0) || !x.is_finite() || x < f64::MIN_POSITIVE {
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
const LN_MARGIN: f64 = 1e-4;

/// `n`-node Gauss-Legendre of the piece's integrand without `pre`: in `v`
/// form `e^{log_shift - H x} f(V, x) / (1 + x^2)` on `[c - r, c + r]`, in `nu`
/// form `e^{log_shift - H/x} f(Nu, x) / (1 + x^2)`.
fn rule(f: &Frame, side: Side, c: f64, r: f64, nu: bool, n: usize) -> f64 {
    let (h, l) = (f.big_h, f.log_shift);
    super::gauss_legendre::with_rule(n, |x, w| {
        let mut s = 0.0;
        for i in 0..x.len() {
            let z = c + r * x[i];
            let k = if nu { l - h / z } else { l - h * z };
            s += w[i] * math::exp(k) * f.f(side, z, Regime::Full) / (1.0 + z * z);
        }
        s * r
    })
}

/// A plain Gauss rule on the kink-free piece `[a, b]` of `side` in regime
/// `Full`, when the bound says that at most [`MAX_GAUSS`] nodes give relative
/// error `tolerance`: `(value, error bound, nodes)` without the factor `f.pre`.
/// A `nu` piece is taken in `nu` or as `[1/b, 1/a]` in `v`, whichever needs fewer nodes.
pub(crate) fn gauss_piece(
    f: &Frame,
    bounds: &[PhaseBound; 2],
    side: Side,
    a: f64,
    b: f64,
    tolerance: f64,
) -> Option<(f64, f64, usize)> {
    if !(b > a) {
        return None;
    }
    // candidate forms: (side of f, c, r, nu form)
    let mut cands = [(Side::V, 0.0, 0.0, false); 2];
    let mut n_c = 0;
    match side {
        Side::V => {
            cands[0] = (Side::V, 0.5 * (a + b), 0.5 * (b - a), false);
            n_c = 1;
        }
        Side::Nu => {
            if a > 0.0 {
                cands[n_c] = (Side::V, 0.5 * (1.0 / a + 1.0 / b), 0.5 * (1.0 / a - 1.0 / b), false);
                n_c += 1;
                cands[n_c] = (Side::Nu, 0.5 * (a + b), 0.5 * (b - a), true);
                n_c += 1;
            }
        }
    }
    if n_c == 0 {
        return None;
    }
    // a first guess of the piece's value: f at the middle times the kernel's integral
    let log_tol = fast_ln(tolerance) - LN_MARGIN;
    let mut best: Option<(usize, usize, Model, f64)> = None;
    for (i, &(s, c, r, nu)) in cands[..n_c].iter().enumerate() {
        let m = Model::new(f, &bounds[side_index(s)], c, r, nu);
        let p_mid = f.f(s, c, Regime::Full) / (1.0 + c * c);
        let log_k = if nu {
            f.log_shift - f.big_h / c + fast_ln(2.0 * r)
        } else {
            // e^{-H (c - r)} (1 - e^{-2 H r}) / H within a factor 2
            f.log_shift - f.big_h * (c - r) + fast_ln((2.0 * r).min(1.0 / f.big_h))
        };
        let log_est = log_k + fast_ln(p_mid);
        if let Some(n) = m.nodes(log_tol + log_est) {
            if best.as_ref().is_none_or(|b| n < b.0) {
                best = Some((n, i, m, log_est));
            }
        }
    }
    let (mut n, i, m, _) = best?;
    let (s, c, r, nu) = cands[i];
    let mut q = rule(f, s, c, r, nu, n);
    let mut evals = n;
    // the check against the computed value (the first guess of the size may be off)
    let log_q = fast_ln(q) - LN_MARGIN;
    if !(q > 0.0) || !q.is_finite() {
        return None;
    }
    if !m.meets(n, log_tol + log_q) {
        n = m.nodes(log_tol + log_q)?;
        q = rule(f, s, c, r, nu, n);
        evals += n;
        if !(q > 0.0) || !q.is_finite() || !m.meets(n, log_tol + fast_ln(q) - LN_MARGIN) {
            return None;
        }
    }
    Some((q, tolerance * q, evals))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::Geometry;
    use crate::light::Light;
    use crate::medium::{Medium, Ray};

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
                        let Some((q, err, _)) =
                            gauss_piece(&f, &PhaseBound::both(phase), half.side, half.lo, half.hi, tol)
                        else {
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
}
