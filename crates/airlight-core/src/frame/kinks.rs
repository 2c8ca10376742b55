//! The profile's kinks on a half (cone boundaries, the `cos_l = 0` of a
//! `cos_power` spot, a tabulated profile's knots): roots of a quadratic in the half variable,
//! `(d_el - c) x^2 + 2 d_c x - (d_el + c)` (v side) or
//! `(d_el + c) x^2 - 2 d_c x - (d_el - c)` (nu side), found by
//! [`quadratic_roots`].

use super::{Frame, Half, Side};
use crate::light::MAX_KNOTS;
use crate::math;

/// The most kinks on one half: two roots per kink cosine. (A line meets a
/// cone `cos_l = c` at most twice, so both halves together hold at most
/// `2 MAX_KNOTS` too.)
pub const MAX_KINKS: usize = 2 * MAX_KNOTS;

/// The most kinks on one half for a profile that is not tabulated: a cone's
/// two cosines, two roots each.
pub const ANALYTIC_KINKS: usize = 4;

impl Frame<'_> {
    /// The room [`Frame::kinks`] needs on one half: [`MAX_KINKS`] for a
    /// tabulated profile, else [`ANALYTIC_KINKS`].
    pub fn kink_room(&self) -> usize {
        if let crate::light::Profile::Tabulated(_) = self.profile {
            MAX_KINKS
        } else {
            ANALYTIC_KINKS
        }
    }

    /// The kink positions of the profile inside `(lo, hi)` on a side, sorted.
    /// Returns the count (at most [`MAX_KINKS`]: two roots per kink cosine;
    /// at most [`ANALYTIC_KINKS`] for a profile that is not tabulated). `out`
    /// must have room for them: [`MAX_KINKS`] always does ([`Frame::kink_room`]).
    pub fn kinks(&self, half: Half, out: &mut [f64]) -> usize {
        // (a tabulated profile's knots need MAX_KNOTS of room; the others'
        // kink cosines, at most two, are not worth zeroing 512 bytes a call)
        let mut small = [0.0; 2];
        let mut big;
        let cs: &[f64] = if let crate::light::Profile::Tabulated(_) = self.profile {
            big = [0.0; MAX_KNOTS];
            let nc = self.profile.kinks(&mut big);
            &big[..nc]
        } else {
            let nc = self.profile.analytic_kinks(&mut small);
            &small[..nc]
        };
        let cap = out.len().min(MAX_KINKS);
        let mut n = 0;
        for &c in cs {
            // v side: (d_el - c) x^2 + 2 d_c x - (d_el + c) = 0
            // nu side: (d_el + c) x^2 - 2 d_c x - (d_el - c) = 0
            let (a, b, cc) = match half.side {
                Side::V => (self.d_el - c, 2.0 * self.d_c, -(self.d_el + c)),
                Side::Nu => (self.d_el + c, -2.0 * self.d_c, -(self.d_el - c)),
            };
            let (roots, k) = quadratic_roots(a, b, cc);
            for &x in &roots[..k] {
                if x > half.lo && x < half.hi && n < cap {
                    out[n] = x;
                    n += 1;
                }
            }
        }
        out[..n].sort_unstable_by(|a, b| a.partial_cmp(b).unwrap());
        n
    }
}

/// Real roots of `a x^2 + b x + c` by the cancellation-free formula.
pub fn quadratic_roots(a: f64, b: f64, c: f64) -> ([f64; 2], usize) {
    if a == 0.0 {
        if b == 0.0 {
            return ([0.0; 2], 0);
        }
        return ([-c / b, 0.0], 1);
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return ([0.0; 2], 0);
    }
    let sq = math::sqrt(disc);
    let q = -0.5 * (b + if b >= 0.0 { sq } else { -sq });
    if q == 0.0 {
        return ([0.0, 0.0], 1);
    }
    ([q / a, c / q], 2)
}
