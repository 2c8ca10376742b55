//! The paper's two series methods: `first` (the first reformulation, Taylor
//! in `v` over the whole domain) and `dual` (the combined formulation: `v` on
//! `u < 0`, `w` on `u > 0`).
//!
//! In both, `f = profile(cos_l) phase(mu)` is replaced by its Taylor
//! polynomial of `terms` terms at one point per domain (`fixed`: at the foot,
//! `v = 1` / `w = -1`; `midpoint`: the middle of the domain) and each power is
//! integrated against the kernel in closed form:
//!
//! - `first`, `v` in `[v_a, v_b]` (`v_b = inf` for an unbounded ray):
//!   `M_n = Int e^{-H v} (v - v0)^n / (1 + v^2)` from the paper's `i_0, i_1`
//!   (complex Ei, [`rational_m0_m1_ei`]) and the polynomial-division
//!   recurrence `M_{n+2} = P_n - 2 v0 M_{n+1} - (1 + v0^2) M_n`, run upward as
//!   the paper does. On an unbounded domain the moments grow factorially and
//!   upward is their stable direction; on a bounded one it is not, which is
//!   one of the reasons this formulation fails (math-notes).
//! - `dual`, `v` half: the same moments on `(0, 1]`, computed downward
//!   (Miller, [`rational_moments`]), which is stable there.
//! - `dual`, `w` half (here in `nu = -w`): `Int e^{-H/nu} nu^k / (1 + nu^2)`
//!   by polynomial division, `mu_{k+2} = T_k - mu_k` with
//!   `T_k = [nu^{k+1} E_{k+2}(H/nu)]` (real `E_n`), `mu_0` and `mu_1` from the
//!   complex Ei and `E1`; the Taylor polynomial is re-expanded in powers of
//!   `nu` for it, which costs up to `((nu0 + R)/R)^n` in relative accuracy
//!   (3^n at the midpoint of `[0, 1]`): measured, and one more reason for
//!   `adaptive`.
//!
//! Only the profile's regime at the expansion point is used: no split at a
//! cone boundary (the paper's "kinks" failure). Error: the truncation of the
//! Taylor series, unbounded in general (the paper's tables in math-notes);
//! the last term is returned as an indication.

use crate::error::EvalError;
use crate::eval::closed_form::v_range;
use crate::eval::{Estimate, Expansion, Method, Work};
use crate::frame::{Frame, Side};
use crate::math;
use crate::moments::{interval_exp_moments, rational_m0_m1_ei, rational_moments, MAX_LEN};
use crate::series::Series;
use crate::special::{e1_real_scaled, en_scaled};

/// Calls `$body` with a `const $n: usize` at least `$terms` (one of a few
/// sizes, so that the series code is compiled a handful of times, not 32).
macro_rules! with_order {
    ($terms:expr, $n:ident => $body:expr) => {
        match $terms {
            0..=4 => {
                const $n: usize = 4;
                $body
            }
            5..=6 => {
                const $n: usize = 6;
                $body
            }
            7..=8 => {
                const $n: usize = 8;
                $body
            }
            9..=10 => {
                const $n: usize = 10;
                $body
            }
            11..=12 => {
                const $n: usize = 12;
                $body
            }
            13..=16 => {
                const $n: usize = 16;
                $body
            }
            17..=24 => {
                const $n: usize = 24;
                $body
            }
            _ => {
                const $n: usize = 32;
                $body
            }
        }
    };
}
pub(crate) use with_order;

pub fn first(f: &Frame, terms: usize, expansion: Expansion) -> Result<Estimate, EvalError> {
    let (va, vb) = v_range(f);
    let x0 = match expansion {
        Expansion::Fixed => 1.0,
        Expansion::Midpoint if vb.is_finite() => 0.5 * (va + vb),
        Expansion::Midpoint => va + 1.0,
    };
    let regime = f.regime(Side::V, x0);
    let h = f.big_h;
    let mut m = [0.0; MAX_LEN];
    let mut p = [0.0; MAX_LEN];
    let n = terms;
    // P_n = Int_{va}^{vb} e^{-H (v - va)} (v - x0)^n dv
    let sa = va - x0;
    if vb.is_finite() {
        let sb = vb - x0;
        let r = sa.abs().max(sb.abs()).max(1e-300);
        let shift = interval_exp_moments(h * r, sa / r, sb / r, &mut p[..n]);
        // e^{-H (x0 - va)} e^{shift} r^{n+1}
        let mut scale = math::exp(shift - h * (x0 - va)) * r;
        for pk in p[..n].iter_mut() {
            *pk *= scale;
            scale *= r;
        }
    } else {
        // Q_n = Int_{sa}^inf e^{-H s} s^n ds, times e^{H sa}: upward, all terms add
        let mut q = 1.0 / h;
        let mut pow = 1.0;
        p[0] = q;
        for k in 1..n {
            pow *= sa;
            q = pow / h + k as f64 * q / h;
            p[k] = q;
        }
    }
    let (i0, i1) = rational_m0_m1_ei(h, va, vb);
    m[0] = i0;
    if n > 1 {
        m[1] = i1 - x0 * i0;
    }
    let c = 1.0 + x0 * x0;
    for k in 0..n.saturating_sub(2) {
        m[k + 2] = p[k] - 2.0 * x0 * m[k + 1] - c * m[k];
    }
    let (sum, last) = with_order!(terms, N => {
        let s: Series<N> = f.f_series(Side::V, x0, 1.0, regime);
        dot(&s.c[..n], &m[..n])
    });
    let front = f.pre * math::exp(f.log_shift - h * va);
    let value = front * sum;
    if !value.is_finite() {
        return Err(EvalError::Diverged { method: "first" });
    }
    Ok(Estimate::new(
        value,
        Method::First { terms, expansion },
        Work::pieces(1),
        (front * last).abs(),
    ))
}

/// `(sum c_k m_k, c_{n-1} m_{n-1})`.
fn dot(c: &[f64], m: &[f64]) -> (f64, f64) {
    let sum = c.iter().zip(m).map(|(a, b)| a * b).sum();
    let last = c.last().zip(m.last()).map(|(a, b)| a * b).unwrap_or(0.0);
    (sum, last)
}

pub fn dual(f: &Frame, terms: usize, expansion: Expansion) -> Result<Estimate, EvalError> {
    let mut total = 0.0;
    let mut last_total = 0.0;
    for half in f.halves() {
        let x0 = match expansion {
            Expansion::Fixed => 1.0,
            Expansion::Midpoint => 0.5 * (half.lo + half.hi),
        };
        let regime = f.regime(half.side, x0);
        let (v, last) = match half.side {
            Side::V => dual_v(f, half.lo, half.hi, x0, terms, regime),
            Side::Nu => dual_nu(f, half.lo, half.hi, x0, terms, regime),
        };
        total += v;
        last_total += last.abs();
    }
    if !total.is_finite() {
        return Err(EvalError::Diverged { method: "dual" });
    }
    Ok(Estimate::new(
        total,
        Method::Dual { terms, expansion },
        Work::pieces(2),
        last_total,
    ))
}

fn dual_v(f: &Frame, lo: f64, hi: f64, x0: f64, terms: usize, regime: crate::light::Regime) -> (f64, f64) {
    let r = (x0 - lo).max(hi - x0);
    if !(r > 0.0) {
        return (0.0, 0.0);
    }
    let mut m = [0.0; MAX_LEN];
    let shift = rational_moments(f.big_h, x0, r, lo, hi, &mut m[..terms]);
    let (sum, last) = with_order!(terms, N => {
        let s: Series<N> = f.f_series(Side::V, x0, r, regime);
        dot(&s.c[..terms], &m[..terms])
    });
    let front = f.pre * math::exp(f.log_shift - f.big_h * x0 + shift);
    (front * sum, front * last)
}

fn dual_nu(f: &Frame, lo: f64, hi: f64, x0: f64, terms: usize, regime: crate::light::Regime) -> (f64, f64) {
    let h = f.big_h;
    let n = terms;
    // monomial moments mu_k = e^{H/hi} Int_lo^hi e^{-H/nu} nu^k / (1 + nu^2) dnu
    let (a, b) = (1.0 / hi, if lo > 0.0 { 1.0 / lo } else { f64::INFINITY });
    let (i0, i1) = rational_m0_m1_ei(h, a, b);
    let mut mu = [0.0; MAX_LEN + 2];
    mu[0] = i0;
    // Int_a^b e^{-H (v - a)} / v dv = e1s(Ha) - e^{-H (b - a)} e1s(Hb)
    let e1_part = e1_real_scaled(h * a)
        - if b.is_finite() {
            math::exp(-h * (b - a)) * e1_real_scaled(h * b)
        } else {
            0.0
        };
    mu[1] = e1_part - i1;
    let mut en_hi = [0.0; MAX_LEN + 2];
    let mut en_lo = [0.0; MAX_LEN + 2];
    en_scaled(h / hi, &mut en_hi[..n + 1]);
    let lo_fold = if lo > 0.0 { math::exp(h / hi - h / lo) } else { 0.0 };
    if lo_fold > 0.0 {
        en_scaled(h / lo, &mut en_lo[..n + 1]);
    }
    let (mut ph, mut pl) = (hi, lo);
    for k in 0..n.saturating_sub(2) {
        // T_k = [nu^{k+1} E_{k+2}(H/nu)]_lo^hi, folded by e^{H/hi}
        let t = ph * en_hi[k + 1] - pl * lo_fold * en_lo[k + 1];
        mu[k + 2] = t - mu[k];
        ph *= hi;
        pl *= lo;
    }
    // Taylor at x0 (unscaled), re-expanded in powers of nu
    let (sum, last) = with_order!(terms, N => {
        let s: Series<N> = f.f_series(Side::Nu, x0, 1.0, regime);
        let mut acoef = [0.0; N];
        for (k, ak) in acoef.iter_mut().enumerate().take(n) {
            // a_k = sum_{j>=k} c_j binom(j, k) (-x0)^{j-k}
            let mut binom = 1.0;
            let mut pw = 1.0;
            let mut acc = 0.0;
            for j in k..n {
                acc += s.c[j] * binom * pw;
                binom = binom * (j + 1) as f64 / (j + 1 - k) as f64;
                pw *= -x0;
            }
            *ak = acc;
        }
        let sum: f64 = (0..n).map(|k| acoef[k] * mu[k]).sum();
        // the last Taylor term's own contribution, as an error indication
        let mut lastc = [0.0; N];
        lastc[n - 1] = s.c[n - 1];
        (sum, lastc[n - 1] * mu[n - 1].abs())
    });
    let front = f.pre * math::exp(f.log_shift - h / hi);
    (front * sum, front * last)
}
