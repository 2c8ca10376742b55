//! The paper's combined (dual) formulation (`dual`): `v` on `u < 0`, `w` on
//! `u > 0` (here in `nu = -w`), one Taylor expansion per half.
//!
//! - `v` half: the moments `Int e^{-H v} (v - v0)^n / (1 + v^2)` on `(0, 1]`,
//!   computed downward (Miller, [`rational_moments`]), which is stable there.
//! - `nu` half: `Int e^{-H/nu} nu^k / (1 + nu^2)` by polynomial division,
//!   `mu_{k+2} = T_k - mu_k` with `T_k = [nu^{k+1} E_{k+2}(H/nu)]` (real
//!   `E_n`, [`en_scaled`]), `mu_0` and `mu_1` from the complex Ei
//!   ([`rational_m0_m1_ei`]) and `E1` ([`e1_real_scaled`]); the Taylor
//!   polynomial is re-expanded in powers of `nu` for it, which costs up to
//!   `((nu0 + R)/R)^n` in relative accuracy (3^n at the midpoint of
//!   `[0, 1]`): measured, and one more reason for `adaptive`.
//!
//! Shared with `first`: `eval/taylor.rs` (expansion points, error).

use crate::error::EvalError;
use crate::eval::taylor::{dot, with_order};
use crate::eval::{Estimate, Expansion, Method, Work};
use crate::frame::{Frame, Side};
use crate::math;
use crate::moments::{rational_m0_m1_ei, rational_moments, MAX_LEN};
use crate::series::Series;
use crate::special::{e1_real_scaled, en_scaled};

/// The `dual` method with `terms` Taylor terms per half expanded at
/// `expansion` (fixed: `v = 1` / `nu = 1`; midpoint: the middle of each
/// half). `Diverged` where the sum is not finite.
pub fn evaluate(f: &Frame, terms: usize, expansion: Expansion) -> Result<Estimate, EvalError> {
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
