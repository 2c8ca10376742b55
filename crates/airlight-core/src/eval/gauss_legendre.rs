//! Baseline: Gauss-Legendre in the dual variables, `n` nodes on each half
//! (`v` in `[v_lo, v_hi]` before the foot, `nu` after it), applied to the
//! whole integrand `pre e^{log_kernel} f / (1 + x^2)`.
//!
//! Error: spectral in `n` for an analytic integrand; it degrades when the
//! kernel `e^{-H x}` steepens (large `H`), near forward peaks (poles of the
//! phase function close to the real axis) and across profile kinks, which
//! it does not split at (that is what a user of a plain rule gets).

use crate::eval::{Estimate, Method, Work};
use crate::frame::Frame;
use crate::quad;

/// Nodes and weights for `n` points: computed once per `n` into a static
/// table with `std` (no heap allocation), recomputed on the stack without.
pub(crate) fn with_rule<R>(n: usize, k: impl FnOnce(&[f64], &[f64]) -> R) -> R {
    #[cfg(feature = "std")]
    {
        use std::sync::OnceLock;
        const M: usize = crate::eval::MAX_NODES;
        static CACHE: [OnceLock<([f64; M], [f64; M])>; M + 1] = [const { OnceLock::new() }; M + 1];
        let (x, w) = CACHE[n].get_or_init(|| {
            let mut x = [0.0; M];
            let mut w = [0.0; M];
            quad::gauss_legendre(&mut x[..n], &mut w[..n]);
            (x, w)
        });
        k(&x[..n], &w[..n])
    }
    #[cfg(not(feature = "std"))]
    {
        let mut x = [0.0; crate::eval::MAX_NODES];
        let mut w = [0.0; crate::eval::MAX_NODES];
        quad::gauss_legendre(&mut x[..n], &mut w[..n]);
        k(&x[..n], &w[..n])
    }
}

/// The `gauss_legendre` method with `nodes` nodes on each half (1 to
/// [`crate::eval::MAX_NODES`]).
pub fn evaluate(f: &Frame, nodes: usize) -> Estimate {
    let total = with_rule(nodes, |x, w| {
        let mut total = 0.0;
        for half in f.halves() {
            let c = 0.5 * (half.hi + half.lo);
            let r = 0.5 * (half.hi - half.lo);
            let mut s = 0.0;
            for i in 0..x.len() {
                s += w[i] * f.integrand(half.side, c + r * x[i]);
            }
            total += s * r;
        }
        total
    });
    Estimate::new(
        total,
        Method::GaussLegendre { nodes },
        Work::evaluations(2 * nodes as u32),
        0.0,
    )
}
