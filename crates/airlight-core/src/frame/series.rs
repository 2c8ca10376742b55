//! The Taylor series of `f = profile(cos_l) phase(mu)` about a point of a
//! half, in the scaled variable `s = (x - x0)/scale`: what the series
//! methods integrate against the kernel moments.

use super::{Frame, Side};
use crate::light::Regime;
use crate::series::Series;

impl Frame<'_> {
    /// Taylor coefficients of `f` about `x0` in the scaled variable
    /// `s = (x - x0)/scale`.
    ///
    /// The rational parts need no series division: with
    /// `1/(x - i) = sum_n (-scale s)^n / (x0 - i)^{n+1}`, `1/(1 + x^2)` is its
    /// imaginary part and `x/(1 + x^2)` its real part, `O(N)` in all, and
    /// `x^2/(1 + x^2) = x * (x/(1 + x^2))` keeps its small constant term exact.
    /// Only the phase function's and the profile's powers cost `O(N^2)`.
    #[inline]
    pub fn f_series<const N: usize>(&self, side: Side, x0: f64, scale: f64, regime: Regime) -> Series<N> {
        if regime == Regime::Dark {
            return Series::ZERO;
        }
        let mut inv_d = Series::<N>::ZERO;
        let mut x_d = Series::<N>::ZERO;
        // powers of 1/(x0 - i) times (-scale)^n
        let den = 1.0 + x0 * x0;
        let (mut pr, mut pi) = (x0 / den, 1.0 / den); // 1/(x0 - i) = (x0 + i)/(1 + x0^2)
        let (qr, qi) = (-scale * pr, -scale * pi);
        for n in 0..N {
            x_d.c[n] = pr;
            inv_d.c[n] = pi;
            let (nr, ni) = (pr * qr - pi * qi, pr * qi + pi * qr);
            pr = nr;
            pi = ni;
        }
        let mut x2_d = Series::<N>::ZERO;
        x2_d.c[0] = x0 * x_d.c[0];
        for n in 1..N {
            x2_d.c[n] = x0 * x_d.c[n] + scale * x_d.c[n - 1];
        }
        self.f_from_parts(side, x2_d, inv_d, x_d, regime)
    }
}
