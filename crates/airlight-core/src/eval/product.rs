//! `auto`'s rule for a `nu` piece `[0, b]` (an unbounded ray's far end, where
//! `e^{-H/nu}` has its essential singularity at `nu = 0`): product
//! integration, the smooth factor interpolated, the kernel integrated exactly.
//!
//! ```text
//! J = Int_0^b e^{L - H/x} g(x) dx,   g = f(nu) / (1 + nu^2)   (f = profile phase)
//! p_d = the interpolant of g at the d + 1 Chebyshev points x_j = b sin^2(j pi / (2 d))
//!     = sum_j g(x_j) l_j(x/b),   l_j(s) = sum_k l_jk s^k   (Lagrange basis on [0, 1])
//! Q = Int_0^b e^{L - H/x} p_d dx = e^{L - y} sum_j g(x_j) sum_k l_jk m_k,
//! m_k = e^{y - L} Int_0^b e^{L - H/x} (x/b)^k dx = b e^y E_{k+2}(y),   y = H/b
//! ```
//!
//! **Error.** The kernel is positive, so
//! `|J - Q| <= ||g - p_d||_inf Int_0^b e^{L - H/x} dx = ||g - p_d|| e^{L - y} m_0`, and for
//! `g` analytic inside the Bernstein ellipse `E_rho` of `[0, b]` with `|g| <= M`
//! there, `||g - p_d|| <= 4 M rho^{-d} / (rho - 1)` (Trefethen, ATAP Thm 8.2,
//! Chebyshev points of the second kind). `M` is `eval/bound.rs`'s bound of
//! `phase F / (1 + z^2)` (its poles `+- i`, the phase's `+- i s`, the profile's
//! factor and branch points) without the kernel: the ellipse need not avoid
//! `nu = 0`, which is what lets a few points do what the Gauss rules cannot
//! there (their ellipse must exclude 0, so `rho -> 1` on a piece reaching it)
//! and what the series at 0 does only with radius 1 (the poles `+- i`).
//! The bound is independent of `H`.
//!
//! **Rounding and the moments.** The Lagrange coefficients in powers of `s`
//! are ill-conditioned (the Chebyshev polynomials of `[0, 1]` have
//! coefficients up to about `5.8^d`); with `la_jk` the coefficients of
//! `prod_{i != j} (s + s_i) / |s_j - s_i|` (every product's magnitude, the
//! points being >= 0), the computed sum is within
//! `(4 eps_E + 8 (d + 2) u) sum_j |g(x_j)| sum_k la_jk m_k` of the exact one,
//! with `eps_E` the relative accuracy asked of the `E_n` ([`en_scaled_to`]:
//! "within about `eps_E`" from a truncated continued fraction, taken as 4x;
//! not proven) and `u` the unit roundoff (the table's products and the
//! sums). This term is added to the bound; a degree whose rounding would
//! exceed the tolerance is refused, so high tolerances fall back to the
//! series.
//!
//! **The tolerance** is judged against the computed `Q` (a first guess from
//! `g(b)` picks the degree, one retry from the computed value), as the Gauss
//! pieces' in `eval/bound.rs`. Degrees 1 to [`MAX_DEGREE`].

use super::bound::{fast_ln, Model, PhaseBound, ProfileFactor, LN_MARGIN};
use crate::frame::{Frame, Side};
use crate::light::Regime;
use crate::math;
use crate::special::en_scaled_to;

/// The highest degree of the interpolant (13 points): beyond it the
/// monomial form's rounding (`5.8^12 u ~ 3e-7`) approaches the tolerances
/// where the series is cheaper anyway.
pub(crate) const MAX_DEGREE: usize = 12;

const P: usize = MAX_DEGREE + 1;

/// The points and Lagrange coefficients of one degree.
#[derive(Clone, Copy)]
struct Table {
    s: [f64; P],
    /// `l[j][k]`: the coefficient of `s^k` in `l_j`
    l: [[f64; P]; P],
    /// the magnitudes' majorant `la[j][k]` (module docs)
    la: [[f64; P]; P],
}

fn make_table(d: usize) -> Table {
    let mut t = Table {
        s: [0.0; P],
        l: [[0.0; P]; P],
        la: [[0.0; P]; P],
    };
    for j in 0..=d {
        let x = math::sin(0.5 * math::PI * j as f64 / d as f64);
        t.s[j] = x * x;
    }
    for j in 0..=d {
        let (l, la) = (&mut t.l[j], &mut t.la[j]);
        l[0] = 1.0;
        la[0] = 1.0;
        let mut deg = 0;
        for i in 0..=d {
            if i == j {
                continue;
            }
            let w = 1.0 / (t.s[j] - t.s[i]);
            // multiply by (s - s_i) w and the majorant by (s + s_i) |w|
            for k in (0..=deg + 1).rev() {
                let hi = if k > 0 { l[k - 1] } else { 0.0 };
                let lo = if k <= deg { l[k] } else { 0.0 };
                l[k] = (hi - t.s[i] * lo) * w;
                let hi = if k > 0 { la[k - 1] } else { 0.0 };
                let lo = if k <= deg { la[k] } else { 0.0 };
                la[k] = (hi + t.s[i] * lo) * math::abs(w);
            }
            deg += 1;
        }
    }
    t
}

/// The table of degree `d`: computed once per degree with `std`, on the stack without.
fn with_table<R>(d: usize, k: impl FnOnce(&Table) -> R) -> R {
    #[cfg(feature = "std")]
    {
        use std::sync::OnceLock;
        static CACHE: [OnceLock<Table>; P] = [const { OnceLock::new() }; P];
        k(CACHE[d].get_or_init(|| make_table(d)))
    }
    #[cfg(not(feature = "std"))]
    {
        k(&make_table(d))
    }
}

/// `(Q, bound of |J - Q|)` without `e^{L - y}`, for degree `d`: `g` at the
/// points, the moments `m[..d + 1]`, the interpolation bound `e^{log_int}`.
fn sum(f: &Frame, regime: Regime, b: f64, d: usize, m: &[f64], log_int: f64, eps_e: f64) -> (f64, f64) {
    with_table(d, |t| {
        let (mut q, mut r) = (0.0, 0.0);
        for j in 0..=d {
            let x = b * t.s[j];
            let g = f.f(Side::Nu, x, regime) / (1.0 + x * x);
            let (mut w, mut wa) = (0.0, 0.0);
            for k in 0..=d {
                w += t.l[j][k] * m[k];
                wa += t.la[j][k] * m[k];
            }
            q += g * w;
            r += math::abs(g) * wa;
        }
        let round = (4.0 * eps_e + 8.0 * (d + 2) as f64 * f64::EPSILON) * r;
        (q, math::exp(log_int) * m[0] + round)
    })
}

/// The moments `m[..d + 1]` (module docs, without `e^{L - y}`) and the
/// relative accuracy `eps_E` they are taken to have: asked of the continued
/// fraction (`y > 1`) as `tolerance / (50 6^d)`, so that the rounding term stays
/// near a tenth of the tolerance despite the monomial form's `5.8^d`; for
/// `y <= 1` [`en_scaled_to`] runs the stable upward recurrence from a
/// full-accuracy `E_1` (within a few ulp, taken as `32 u`).
fn moments(y: f64, b: f64, d: usize, tolerance: f64, m: &mut [f64; P]) -> f64 {
    let eps_e = if y <= 1.0 {
        32.0 * f64::EPSILON
    } else {
        (0.02 * tolerance / math::powi(6.0, d as i32)).clamp(1.2e-16, 1e-6)
    };
    let mut en = [0.0; P + 1];
    en_scaled_to(y, &mut en[..d + 2], eps_e);
    for k in 0..=d {
        m[k] = b * en[k + 1];
    }
    eps_e.max(32.0 * f64::EPSILON)
}

/// The product rule on the kink-free `nu` piece `[0, b]` in `regime` (any but
/// `Dark` and `Interval`), when its bound meets relative `tolerance` with at
/// most [`MAX_DEGREE`]: `(value, error bound, evaluations)` without the factor
/// `f.pre`, as [`super::bound::gauss_piece`]'s.
pub(crate) fn zero_piece(
    f: &Frame,
    bound: &PhaseBound,
    regime: Regime,
    b: f64,
    tolerance: f64,
) -> Option<(f64, f64, usize)> {
    let y = f.big_h / b;
    let front = math::exp(f.log_shift - y);
    if !(b > 0.0) || !(front > 0.0) || !y.is_finite() {
        return None;
    }
    let prof = ProfileFactor::new(f, Side::Nu, regime)?;
    let model = Model::interp(f, bound, prof, 0.5 * b, 0.5 * b);
    let g_end = f.f(Side::Nu, b, regime) / (1.0 + b * b);
    let log_tol = fast_ln(tolerance) - LN_MARGIN;
    // the first guess: Q ~ g(b) m_0 (the kernel is largest at b)
    let d = model.degree(log_tol + fast_ln(g_end), MAX_DEGREE)?;
    let mut m = [0.0; P];
    let eps_e = moments(y, b, d, tolerance, &mut m);
    let (mut q, mut err) = sum(f, regime, b, d, &m, model.log_interp_error(d), eps_e);
    let mut evals = d + 1;
    if !(q > 0.0) || !q.is_finite() {
        return None;
    }
    if !(err <= tolerance * q) {
        // the guess was off: the degree from the computed value, once
        let d2 = model.degree(log_tol + fast_ln(q / m[0]), MAX_DEGREE)?;
        if d2 <= d {
            return None;
        }
        let eps_e = moments(y, b, d2, tolerance, &mut m);
        (q, err) = sum(f, regime, b, d2, &m, model.log_interp_error(d2), eps_e);
        evals += d2 + 1;
        if !(q > 0.0) || !q.is_finite() || !(err <= tolerance * q) {
            return None;
        }
    }
    Some((q * front, tolerance * q * front, evals))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::Geometry;
    use crate::light::{Light, Profile};
    use crate::medium::{Medium, Ray};
    use crate::phase::Phase;

    /// The Lagrange tables reproduce every monomial up to the degree at the
    /// points (so the interpolant of a polynomial is the polynomial itself),
    /// and the majorant bounds the coefficients.
    #[test]
    fn tables_interpolate_monomials() {
        for d in 1..=MAX_DEGREE {
            let t = make_table(d);
            assert_eq!((t.s[0], t.s[d]), (0.0, 1.0));
            for p in 0..=d {
                // sum_j s_j^p l_j(s) = s^p: coefficient k is [k == p]
                for k in 0..=d {
                    let c: f64 = (0..=d).map(|j| t.s[j].powi(p as i32) * t.l[j][k]).sum();
                    let scale: f64 = (0..=d).map(|j| t.la[j][k]).sum();
                    let want = if k == p { 1.0 } else { 0.0 };
                    assert!((c - want).abs() <= 1e-13 * scale.max(1.0), "d {d} p {p} k {k}: {c}");
                }
            }
            for j in 0..=d {
                for k in 0..=d {
                    assert!(t.l[j][k].abs() <= t.la[j][k] * (1.0 + 1e-12));
                }
            }
        }
    }

    /// `Int_0^b e^{L - H/x} g` by composite Gauss-Legendre, graded towards 0
    /// (where the kernel switches on): far below every bound tested.
    fn composite(f: &Frame, regime: Regime, b: f64) -> f64 {
        let mut x = [0.0; 32];
        let mut w = [0.0; 32];
        crate::quad::gauss_legendre(&mut x, &mut w);
        let n = 200;
        let at = |k: usize| b * (k as f64 / n as f64).powi(4);
        (0..n)
            .map(|k| {
                let (lo, hi) = (at(k), at(k + 1));
                let (c, r) = (0.5 * (lo + hi), 0.5 * (hi - lo));
                r * (0..32)
                    .map(|i| {
                        let z = c + r * x[i];
                        w[i] * math::exp(f.log_shift - f.big_h / z) * f.f(Side::Nu, z, regime) / (1.0 + z * z)
                    })
                    .sum::<f64>()
            })
            .sum()
    }

    /// On unbounded rays (every phase family, point lights, cones inside
    /// their inner angle and on their falloff, `cos^e` with integer and
    /// non-integer `e`, `H` from 1e-4 to 50, tolerances 1e-2 to 1e-8), the
    /// rule's error against composite quadrature of the piece `[0, b]` is
    /// never above the bound it reports; and it is chosen on most of them.
    #[test]
    fn zero_pieces_meet_their_bounds() {
        let mut rnd = crate::test_util::uniform(20261216);
        let phases = [
            Phase::Isotropic,
            Phase::Rayleigh,
            Phase::HenyeyGreenstein { g: 0.99 },
            Phase::HenyeyGreenstein { g: -0.9 },
            Phase::Schlick { k: 0.7 },
            Phase::CornetteShanks { g: 0.5 },
            Phase::DoubleHg {
                g1: 0.9,
                g2: -0.5,
                weight: 0.6,
            },
        ];
        let profiles = [
            Profile::Uniform,
            Profile::cone(20.0, 50.0).unwrap(),
            Profile::cos_power(3.0).unwrap(),
            Profile::cos_power(7.5).unwrap(),
        ];
        let (mut tried, mut chosen, mut worst) = (0, 0, 0.0f64);
        for case in 0..700 {
            let phase = phases[case % phases.len()];
            let profile = profiles[(case / phases.len()) % profiles.len()];
            let tol = [1e-2, 1e-3, 1e-5, 1e-8][case % 4];
            let big_h = 1e-4 * 5e5f64.powf(rnd());
            let pos = [4.0 * rnd() - 2.0, 0.5 + 3.0 * rnd(), 10.0 * rnd() - 5.0];
            let light = if profile == Profile::Uniform {
                Light::point(pos).unwrap()
            } else {
                // aimed down the ray, so that its far end is lit
                let aim = [0.0, 0.0, 20.0 + 20.0 * rnd()];
                Light::spot(pos, [aim[0] - pos[0], aim[1] - pos[1], aim[2] - pos[2]], profile).unwrap()
            };
            let ray = Ray::new([0.0; 3], [0.0, 0.0, 1.0], 0.0, f64::INFINITY).unwrap();
            let h = math::sqrt(pos[0] * pos[0] + pos[1] * pos[1]);
            let medium = Medium::new(0.5 * big_h / h, big_h / h, phase).unwrap();
            let Ok(Geometry::Frame(f)) = Geometry::new(&ray, &medium, &light) else {
                continue;
            };
            let Some(half) = f.nu_half else { continue };
            let mut ks = [0.0; crate::frame::MAX_KINKS];
            let nk = f.kinks(half, &mut ks);
            let b = if nk > 0 { ks[0] } else { half.hi };
            let regime = f.regime(Side::Nu, 0.5 * b);
            if matches!(regime, Regime::Dark | Regime::Interval(_)) {
                continue;
            }
            tried += 1;
            let Some((q, err, _)) = zero_piece(&f, &PhaseBound::new(phase, Side::Nu), regime, b, tol) else {
                continue;
            };
            chosen += 1;
            let exact = composite(&f, regime, b);
            assert!(
                (q - exact).abs() <= err + 1e-14 * exact,
                "{phase:?} {profile:?} H {big_h} tol {tol} b {b}: {q} vs {exact}, bound {err}"
            );
            worst = worst.max((q - exact).abs() / (tol * exact));
        }
        std::println!("zero pieces: {chosen} of {tried} chosen; largest error / tolerance {worst:.2e}");
        // declined: mostly a backward peak at nu = 0 (HG -0.9, the double
        // HG's -0.5 component), steep cos^e factors, and 1e-8 (rounding)
        assert!(tried > 600 && chosen * 5 > 2 * tried, "{chosen} of {tried}");
    }
}
