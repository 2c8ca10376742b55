//! The paper's first reformulation (`first`): Taylor in `v` over the whole
//! domain, `v` in `[v_a, v_b]` (`v_b = inf` for an unbounded ray).
//!
//! `M_n = Int e^{-H v} (v - v0)^n / (1 + v^2)` from the paper's `i_0, i_1`
//! (complex Ei, [`rational_m0_m1_ei`]) and the polynomial-division
//! recurrence `M_{n+2} = P_n - 2 v0 M_{n+1} - (1 + v0^2) M_n`, run upward as
//! the paper does, with `P_n = Int e^{-H (v - v_a)} (v - v0)^n`
//! ([`interval_exp_moments`]). On an unbounded domain the moments grow
//! factorially and upward is their stable direction; on a bounded one it is
//! not, which is one of the reasons this formulation fails (math-notes).
//! Shared with `dual`: `eval/taylor.rs` (expansion points, error).

use crate::error::EvalError;
use crate::eval::closed_form::v_range;
use crate::eval::taylor::{dot, with_order};
use crate::eval::{Estimate, Expansion, Method, Work};
use crate::frame::{Frame, Side};
use crate::math;
use crate::moments::{interval_exp_moments, rational_m0_m1_ei, MAX_LEN};
use crate::series::Series;

/// The `first` method with `terms` Taylor terms expanded at `expansion`
/// (fixed: `v = 1`; midpoint: the middle of `[v_a, v_b]`, or `v_a + 1` on an
/// unbounded ray). `Diverged` where the sum is not finite.
pub fn evaluate(f: &Frame, terms: usize, expansion: Expansion) -> Result<Estimate, EvalError> {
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
