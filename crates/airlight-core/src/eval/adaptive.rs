//! `adaptive`: beyond the paper. The dual domain is cut at the light
//! profile's kinks (cone boundaries are roots of quadratics in `v` and `nu`,
//! [`Frame::kinks`]); pieces outside the cone are dropped, pieces inside its
//! inner angle have profile 1. Each remaining piece gets the midpoint Taylor
//! series of `f` integrated in closed form against the kernel, and the piece
//! with the largest error estimate is bisected until the summed estimate is
//! below the tolerance (a global error-driven strategy, as in QUADPACK's QAG,
//! with a fixed-capacity piece list: no allocation).
//!
//! Per piece `[a, b]`, midpoint `x0`, half-width `R`, `s = (x - x0)/R`:
//! - `v` side: `Int e^{-H x} f(x) / (1 + x^2) dx = e^{-H x0} sum_n c_n m_n`
//!   with `c_n` the scaled Taylor coefficients of `f` ([`Series`]) and `m_n`
//!   the rational-kernel moments ([`rational_moments`], downward recurrence,
//!   stable on every piece: the smaller the piece the faster it converges).
//! - `nu` side, piece not touching 0: the kernel `e^{-H/x}` is split into its
//!   tangent exponential at `x0`, `e^{-H/x0 + (H/x0^2)(x - x0)}`, which the
//!   moments integrate exactly, and the smooth remainder
//!   `e^{-H (x - x0)^2 / (x0^2 x)}`, which joins `f` in the Taylor series.
//! - `nu` side, a piece `[a, b]` close to 0 (`a <= b/4`; `[0, b]` for an
//!   unbounded ray, `t -> inf`): `e^{-H/x}` has an essential singularity at 0,
//!   which the tangent split above cannot follow, but `f/(1 + x^2)` is analytic
//!   there, so it is expanded at 0 and integrated against `e^{-H/x}` exactly:
//!   `Int_a^b e^{-H/x} (x/b)^n dx = b [E_{n+2}(H/b) - (a/b)^{n+1} E_{n+2}(H/a)]`
//!   (real `E_n`, [`en_scaled`]; two positive terms, the second at most
//!   `4^{-n-1}` of the first).
//!
//! Error estimate of a piece: the geometric extrapolation of its last series
//! terms ([`tail_estimate`]; the Taylor coefficients of an analytic function
//! decay geometrically, at the rate set by the nearest complex singularity).
//! The loop stops when the summed estimate is below `tolerance / 2` of the
//! total. Measured against the mpmath data (tests/reference_airlight.rs):
//! relative error below the tolerance on every line for 1e-3, 1e-6, 1e-9.

use crate::eval::taylor::with_order;
use crate::eval::Estimate;
use crate::frame::{Frame, Side};
use crate::light::Regime;
use crate::math;
use crate::moments::{rational_moments_ws, Workspace};
use crate::series::{Scalar, Series};
use crate::special::en_scaled;

/// A `nu` piece `[a, b]` with `a <= NEAR_ZERO b` is expanded at 0 (the
/// tangent-exponential split would converge with ratio `R/x0 >= 0.6`).
const NEAR_ZERO: f64 = 0.25;

/// The most pieces one evaluation may use.
pub const MAX_PIECES: usize = 384;

#[derive(Clone, Copy, Debug)]
struct Piece {
    side: Side,
    a: f64,
    b: f64,
    regime: Regime,
    value: f64,
    err: f64,
}

/// Taylor terms used when the caller leaves the choice to the tolerance.
pub fn default_terms(tolerance: f64) -> usize {
    let digits = -math::log10(tolerance);
    (math::ceil(digits * 0.8) as usize + 3).clamp(4, 16)
}

pub fn evaluate(f: &Frame, tolerance: f64, terms: usize) -> Estimate {
    let terms = if terms == 0 { default_terms(tolerance) } else { terms };
    with_order!(terms, N => run::<N>(f, tolerance, terms))
}

/// Per-evaluation scratch: the moment recurrences' buffers.
struct Scratch {
    /// Relative accuracy asked of the moments: `tolerance / 100`.
    eps: f64,
    ws: Workspace<WS_LEN>,
    m: [f64; 40],
    en: [f64; 40],
    en_a: [f64; 40],
}

/// Recurrence length bound for adaptive pieces (`rho <= 1/2`, <= 32 terms).
const WS_LEN: usize = 96;

fn run<const N: usize>(f: &Frame, tolerance: f64, terms: usize) -> Estimate {
    let mut sc = Scratch { eps: (tolerance * 1e-2).clamp(1e-17, 1e-5), ws: Workspace::new(), m: [0.0; 40], en: [0.0; 40], en_a: [0.0; 40] };
    // Only `pieces[..len]` is ever read, and each is written first: a
    // MaybeUninit array saves zeroing 18 kB per evaluation.
    let mut store = [core::mem::MaybeUninit::<Piece>::uninit(); MAX_PIECES];
    let mut len = 0;
    macro_rules! piece {
        ($i:expr) => {
            // SAFETY: indices below `len` have been written.
            unsafe { store[$i].assume_init_mut() }
        };
    }
    let mut kinks = [0.0; 4];
    for half in f.halves() {
        let k = f.kinks(half, &mut kinks);
        let mut lo = half.lo;
        for &x in kinks[..k].iter().chain(core::iter::once(&half.hi)) {
            if x > lo {
                let regime = f.regime(half.side, 0.5 * (lo + x));
                if regime != Regime::Dark {
                    let mut p = Piece { side: half.side, a: lo, b: x, regime, value: 0.0, err: 0.0 };
                    eval_piece::<N>(f, &mut p, terms, &mut sc);
                    store[len].write(p);
                    len += 1;
                }
                lo = x;
            }
        }
    }
    let target = 0.5 * tolerance;
    let mut evaluations = len as u32;
    loop {
        let (mut total, mut err) = (0.0, 0.0);
        let (mut worst, mut worst_err) = (0, -1.0);
        for i in 0..len {
            let p = *piece!(i);
            total += p.value;
            err += p.err;
            if p.err > worst_err {
                worst = i;
                worst_err = p.err;
            }
        }
        if len == 0 || err <= target * math::abs(total) || len + 1 > MAX_PIECES || !(err > 0.0) {
            return Estimate::new(total * f.pre, "adaptive", evaluations, err * f.pre);
        }
        let p = *piece!(worst);
        let mid = 0.5 * (p.a + p.b);
        if !(mid > p.a && mid < p.b) {
            piece!(worst).err = 0.0;
            continue;
        }
        let mut left = Piece { b: mid, ..p };
        let mut right = Piece { a: mid, ..p };
        eval_piece::<N>(f, &mut left, terms, &mut sc);
        eval_piece::<N>(f, &mut right, terms, &mut sc);
        *piece!(worst) = left;
        store[len].write(right);
        len += 1;
        evaluations += 2;
    }
}

/// The truncation error of `sum c_n m_n` from its last terms: with
/// `A = |t_{N-1}| + |t_{N-2}|` and `B = |t_{N-3}| + |t_{N-4}|` (pairs, so that
/// series with vanishing odd or even terms are covered), the ratio `q = A/B`
/// extrapolates the geometric tail, `A / (1 - q)`. A series that is not
/// visibly converging (`q > 0.7`, e.g. `cos^20` near its zero, where the
/// terms cancel to a tiny sum) reports `2 sum |c_n| |m_0|`, a bound on the
/// polynomial's integral, so that the piece is split.
fn tail_estimate(c: &[f64], m: &[f64]) -> f64 {
    let n = c.len();
    let t = |k: usize| math::abs(c[k] * m[k]);
    let bound = || 2.0 * c.iter().map(|x| math::abs(*x)).sum::<f64>() * math::abs(m[0]);
    if n < 4 {
        return bound();
    }
    let a = t(n - 1) + t(n - 2);
    let b = t(n - 3) + t(n - 4);
    if a == 0.0 {
        return 0.0;
    }
    let q = a / b;
    if q <= 0.7 {
        a / (1.0 - q)
    } else {
        bound()
    }
}

/// Value and error estimate of one piece, without the factor `f.pre`.
///
/// Besides the tail of the series, the Taylor polynomial is compared with the
/// function it stands for at both ends of the piece (two plain evaluations):
/// a function that the polynomial cannot follow (a steep `cos^e` near its
/// zero, seen only through its first few tiny coefficients) shows there.
fn eval_piece<const N: usize>(f: &Frame, p: &mut Piece, terms: usize, sc: &mut Scratch) {
    let h = f.big_h;
    let Scratch { ws, m, en, en_a, eps } = sc;
    let sc_eps = *eps;
    let (a, b) = (p.a, p.b);
    let (x0, r) = (0.5 * (a + b), 0.5 * (b - a));
    // (coefficients, log of the front factor, the function at a and b, s at a and b)
    let (coef, log_front, fa, fb, sa, sb): (Series<N>, f64, f64, f64, f64, f64) = match p.side {
        Side::V => {
            let shift = rational_moments_ws(ws, h, x0, r, a, b, sc_eps, &mut m[..terms]);
            let g = |x: f64| f.f(Side::V, x, p.regime);
            (f.f_series(Side::V, x0, r, p.regime), f.log_shift - h * x0 + shift, g(a), g(b), -1.0, 1.0)
        }
        Side::Nu if a > NEAR_ZERO * b => {
            let slope = h / (x0 * x0);
            let shift = rational_moments_ws(ws, -slope, x0, r, a, b, sc_eps, &mut m[..terms]);
            // the remainder exponent is at most H R^2 / (x0^2 a) on the piece
            let rest = if slope * r * r / a > 1e-3 * sc_eps {
                let x = Series::<N>::variable(x0, r);
                let d = x - x0;
                ((d * d) / x * (-slope)).exp()
            } else {
                Series::constant(1.0)
            };
            let g = |x: f64| f.f(Side::Nu, x, p.regime) * math::exp(-slope * (x - x0) * (x - x0) / x);
            (f.f_series::<N>(Side::Nu, x0, r, p.regime) * rest, f.log_shift - h / x0 + shift, g(a), g(b), -1.0, 1.0)
        }
        Side::Nu => {
            // [a, b] near 0: expansion at 0, moments
            // b [E_{n+2}(H/b) - (a/b)^{n+1} E_{n+2}(H/a)] (scaled by e^{H/b})
            en_scaled(h / b, &mut en[..terms + 1]);
            let fold_a = if a > 0.0 { math::exp(h / b - h / a) } else { 0.0 };
            if fold_a > 0.0 {
                en_scaled(h / a, &mut en_a[..terms + 1]);
            }
            let ratio = a / b;
            let mut pw = ratio * fold_a;
            for k in 0..terms {
                m[k] = b * (en[k + 1] - if pw > 0.0 { pw * en_a[k + 1] } else { 0.0 });
                pw *= ratio;
            }
            let x = Series::<N>::variable(0.0, b);
            let series = f.f_series::<N>(Side::Nu, 0.0, b, p.regime) * (x * x + 1.0).recip();
            let g = |x: f64| f.f(Side::Nu, x, p.regime) / (1.0 + x * x);
            (series, f.log_shift - h / b, g(a), g(b), ratio, 1.0)
        }
    };
    let front = math::exp(log_front);
    let mut sum = 0.0;
    for k in 0..terms {
        sum += coef.c[k] * m[k];
    }
    let poly = |s: f64| coef.c[..terms].iter().rev().fold(0.0, |acc, &c| acc * s + c);
    let end_err = math::abs(poly(sa) - fa).max(math::abs(poly(sb) - fb)) * math::abs(m[0]);
    p.value = front * sum;
    p.err = front * tail_estimate(&coef.c[..terms], &m[..terms]).max(end_err);
}
