//! Truncated Taylor series arithmetic, fixed capacity, no allocation.
//!
//! A [`Series<N>`] holds the coefficients `c_0 .. c_{N-1}` of
//! `f(x0 + e) = sum_k c_k e^k + O(e^N)`. Arithmetic on series is exact
//! (up to rounding) in the kept orders: the product is the truncated Cauchy
//! product, and `/`, `sqrt`, `exp`, `ln` and `powf` use the classical
//! recurrences that follow from differentiating `q b = a`, `s^2 = a`,
//! `y' = a' y`, `a l' = a'` and `a y' = p a' y` (Knuth, TAOCP vol. 2, 4.7;
//! Griewank and Walther, *Evaluating Derivatives*, ch. 13). Each costs
//! `O(N^2)` operations; no recurrence divides by anything but `c_0`.
//!
//! Phase functions and light profiles are written once, generic over
//! [`Scalar`], and give their value with `f64` and their Taylor coefficients
//! with `Series<N>` at any expansion point.
//!
//! Accuracy: each coefficient carries the rounding of its recurrence, a few
//! ulps times the condition of the operation; no truncation error beyond
//! order `N - 1` (that is the Taylor remainder, which the evaluators
//! estimate). Tested against known expansions in this file.

use core::ops::{Add, Div, Mul, Neg, Sub};

use crate::math;

/// What phase functions and light profiles need of a number.
pub trait Scalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    /// The constant `c`.
    fn constant(c: f64) -> Self;
    /// The value at the expansion point (the number itself for `f64`).
    fn value(&self) -> f64;
    /// Square root.
    fn sqrt(self) -> Self;
    /// Exponential.
    fn exp(self) -> Self;
    /// Natural logarithm.
    fn ln(self) -> Self;
    /// `self^p` for a real `p`.
    fn powf(self, p: f64) -> Self;
    /// `self^{-3/2}` (the Henyey-Greenstein family's power).
    fn pow_m3_2(self) -> Self {
        self.powf(-1.5)
    }
    /// `(a^{-3/2}, b^{-3/2})` (double Henyey-Greenstein's two powers): each
    /// bit for bit [`Scalar::pow_m3_2`], in one call where that pays.
    fn pow_m3_2_pair(a: Self, b: Self) -> (Self, Self) {
        (a.pow_m3_2(), b.pow_m3_2())
    }
    /// `1 / self`.
    fn recip(self) -> Self {
        Self::constant(1.0) / self
    }
}

impl Scalar for f64 {
    #[inline]
    fn constant(c: f64) -> Self {
        c
    }
    #[inline]
    fn value(&self) -> f64 {
        *self
    }
    #[inline]
    fn sqrt(self) -> Self {
        math::sqrt(self)
    }
    #[inline]
    fn exp(self) -> Self {
        math::exp(self)
    }
    #[inline]
    fn ln(self) -> Self {
        math::ln(self)
    }
    #[inline]
    fn powf(self, p: f64) -> Self {
        math::powf(self, p)
    }
    /// `x^{-3/2}` as `1 / (x sqrt(x))` with its rounding errors recovered by
    /// fused multiply-adds (error-free residuals of the square root, the
    /// product and the reciprocal, then one first-order correction): about
    /// half an ulp like libm's `pow`, at a fraction of its cost, for `x` in
    /// `[1e-200, 1e200]` (no overflow or underflow of `x sqrt(x)`); `pow` elsewhere.
    #[inline]
    fn pow_m3_2(self) -> Self {
        if (1e-200..=1e200).contains(&self) {
            // The three `fma` below are calls into the runtime-dispatched
            // libm `fma` on the baseline x86-64 target (the compiler may not
            // assume the instruction): two calls each, a sixth of the
            // instructions of a Henyey-Greenstein evaluation. Where the CPU
            // has FMA, one call into a copy compiled with it instead; the
            // same correctly rounded operations, so the same bits.
            #[cfg(all(feature = "std", target_arch = "x86_64"))]
            if std::is_x86_feature_detected!("fma") {
                // SAFETY: the CPU supports the `fma` target feature.
                return unsafe { pow_m3_2_with_fma(self) };
            }
            pow_m3_2_in_range(self)
        } else {
            math::powf(self, -1.5)
        }
    }
    #[inline]
    fn pow_m3_2_pair(a: f64, b: f64) -> (f64, f64) {
        #[cfg(all(feature = "std", target_arch = "x86_64"))]
        if (1e-200..=1e200).contains(&a) && (1e-200..=1e200).contains(&b) && std::is_x86_feature_detected!("fma") {
            // SAFETY: the CPU supports the `fma` target feature.
            return unsafe { pow_m3_2_pair_with_fma(a, b) };
        }
        (a.pow_m3_2(), b.pow_m3_2())
    }
}

/// [`Scalar::pow_m3_2`] of `x` in `[1e-200, 1e200]`, compiled with the `fma`
/// target feature (the caller has checked that the CPU has it).
#[cfg(all(feature = "std", target_arch = "x86_64"))]
#[target_feature(enable = "fma")]
unsafe fn pow_m3_2_with_fma(x: f64) -> f64 {
    pow_m3_2_in_range(x)
}

/// [`Scalar::pow_m3_2_pair`] of `a` and `b` in `[1e-200, 1e200]`, compiled
/// with the `fma` target feature (the caller has checked that the CPU has it).
#[cfg(all(feature = "std", target_arch = "x86_64"))]
#[target_feature(enable = "fma")]
unsafe fn pow_m3_2_pair_with_fma(a: f64, b: f64) -> (f64, f64) {
    (pow_m3_2_in_range(a), pow_m3_2_in_range(b))
}

/// `x^{-3/2}` for `x` in `[1e-200, 1e200]` to within an ulp: `1 / (x sqrt(x))`
/// with the roundings of the root, the product and the quotient recovered by
/// exact `fma` residuals (first order, which is exact to well below an ulp).
#[inline(always)]
fn pow_m3_2_in_range(x: f64) -> f64 {
    let s = math::sqrt(x);
    // sqrt(x) = s + rs / (2 s),  x s = p + ep  (both residuals exact)
    let rs = math::fma(-s, s, x);
    let p = x * s;
    let ep = math::fma(x, s, -p);
    // x sqrt(x) = p + e
    // (x rs / (2 s) = s rs / 2 to first order, without overflowing x rs)
    let e = ep + 0.5 * s * rs;
    // 1/p = q (1 + eq) to first order, eq = 1 - q p exactly
    let q = 1.0 / p;
    let eq = math::fma(-q, p, 1.0);
    q + q * (eq - e * q)
}

/// A Taylor series truncated after `N` coefficients.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Series<const N: usize> {
    /// The coefficients, constant term first.
    pub c: [f64; N],
}

impl<const N: usize> Series<N> {
    /// The zero series.
    pub const ZERO: Self = Series { c: [0.0; N] };

    /// The independent variable `x = x0 + scale * s`, as a series in `s`.
    /// With `scale` the half-width of a piece, the coefficients come out
    /// already multiplied by `scale^k`, which keeps them O(1).
    #[inline]
    pub fn variable(x0: f64, scale: f64) -> Self {
        let mut c = [0.0; N];
        if N > 0 {
            c[0] = x0;
        }
        if N > 1 {
            c[1] = scale;
        }
        Series { c }
    }

    #[inline]
    /// The constant `v`.
    pub fn constant(v: f64) -> Self {
        let mut c = [0.0; N];
        if N > 0 {
            c[0] = v;
        }
        Series { c }
    }

    /// Horner evaluation at `s` (in the series' own variable).
    pub fn eval(&self, s: f64) -> f64 {
        self.c.iter().rev().fold(0.0, |acc, &ck| acc * s + ck)
    }

    /// The first `m` coefficients of the series (`m <= N`), the rest zero:
    /// the same function truncated to a lower order.
    pub fn truncated(&self, m: usize) -> Self {
        let mut out = *self;
        for ck in out.c.iter_mut().skip(m) {
            *ck = 0.0;
        }
        out
    }

    /// `outer(self)`, where `outer` is a series in `(y - self.c[0])`:
    /// Horner in the shifted inner series. `O(N^3)`; used for composition
    /// with functions whose Taylor series is known in closed form.
    pub fn compose(outer: &Self, inner: &Self) -> Self {
        let mut d = *inner;
        d.c[0] = 0.0;
        let mut acc = Self::ZERO;
        for k in (0..N).rev() {
            acc = acc * d;
            acc.c[0] += outer.c[k];
        }
        acc
    }
}

impl<const N: usize> Add for Series<N> {
    type Output = Self;
    #[inline]
    fn add(mut self, o: Self) -> Self {
        for k in 0..N {
            self.c[k] += o.c[k];
        }
        self
    }
}
impl<const N: usize> Sub for Series<N> {
    type Output = Self;
    #[inline]
    fn sub(mut self, o: Self) -> Self {
        for k in 0..N {
            self.c[k] -= o.c[k];
        }
        self
    }
}
impl<const N: usize> Neg for Series<N> {
    type Output = Self;
    #[inline]
    fn neg(mut self) -> Self {
        for ck in self.c.iter_mut() {
            *ck = -*ck;
        }
        self
    }
}
impl<const N: usize> Add<f64> for Series<N> {
    type Output = Self;
    #[inline]
    fn add(mut self, o: f64) -> Self {
        self.c[0] += o;
        self
    }
}
impl<const N: usize> Sub<f64> for Series<N> {
    type Output = Self;
    #[inline]
    fn sub(mut self, o: f64) -> Self {
        self.c[0] -= o;
        self
    }
}
impl<const N: usize> Mul<f64> for Series<N> {
    type Output = Self;
    #[inline]
    fn mul(mut self, o: f64) -> Self {
        for ck in self.c.iter_mut() {
            *ck *= o;
        }
        self
    }
}
impl<const N: usize> Div<f64> for Series<N> {
    type Output = Self;
    #[inline]
    fn div(self, o: f64) -> Self {
        self * (1.0 / o)
    }
}

impl<const N: usize> Mul for Series<N> {
    type Output = Self;
    /// Truncated Cauchy product, as `N` shifted axpy updates (which
    /// vectorise, where the textbook double loop over `k` and `j` does not).
    #[inline]
    fn mul(self, o: Self) -> Self {
        let mut c = [0.0; N];
        for i in 0..N {
            let ai = self.c[i];
            for (ck, bj) in c[i..].iter_mut().zip(o.c.iter()) {
                *ck += ai * *bj;
            }
        }
        Series { c }
    }
}

impl<const N: usize> Div for Series<N> {
    type Output = Self;
    /// `q = a / b`: `q_k = (a_k - sum_{j=1..k} b_j q_{k-j}) / b_0`.
    #[inline]
    fn div(self, b: Self) -> Self {
        let mut q = [0.0; N];
        let inv = 1.0 / b.c[0];
        for k in 0..N {
            let mut acc = self.c[k];
            for j in 1..=k {
                acc -= b.c[j] * q[k - j];
            }
            q[k] = acc * inv;
        }
        Series { c: q }
    }
}

impl<const N: usize> Scalar for Series<N> {
    #[inline]
    fn constant(c: f64) -> Self {
        Series::constant(c)
    }
    #[inline]
    fn value(&self) -> f64 {
        self.c[0]
    }

    /// `s^2 = a`: `s_k = (a_k - sum_{j=1..k-1} s_j s_{k-j}) / (2 s_0)`.
    fn sqrt(self) -> Self {
        let mut s = [0.0; N];
        s[0] = math::sqrt(self.c[0]);
        let inv = 0.5 / s[0];
        for k in 1..N {
            let mut acc = self.c[k];
            for j in 1..k {
                acc -= s[j] * s[k - j];
            }
            s[k] = acc * inv;
        }
        Series { c: s }
    }

    /// `y' = a' y`: `y_k = (1/k) sum_{j=1..k} j a_j y_{k-j}`.
    fn exp(self) -> Self {
        let mut y = [0.0; N];
        y[0] = math::exp(self.c[0]);
        for k in 1..N {
            let mut acc = 0.0;
            for j in 1..=k {
                acc += (j as f64) * self.c[j] * y[k - j];
            }
            y[k] = acc / k as f64;
        }
        Series { c: y }
    }

    /// `a l' = a'`: `l_k = (a_k - (1/k) sum_{j=1..k-1} j l_j a_{k-j}) / a_0`.
    fn ln(self) -> Self {
        let mut l = [0.0; N];
        l[0] = math::ln(self.c[0]);
        let inv = 1.0 / self.c[0];
        for k in 1..N {
            let mut acc = 0.0;
            for j in 1..k {
                acc += (j as f64) * l[j] * self.c[k - j];
            }
            l[k] = (self.c[k] - acc / k as f64) * inv;
        }
        Series { c: l }
    }

    /// `a y' = p a' y`: `y_k = (1/(k a_0)) sum_{j=1..k} (p j - (k - j)) a_j y_{k-j}`.
    fn powf(self, p: f64) -> Self {
        let mut y = [0.0; N];
        y[0] = math::powf(self.c[0], p);
        let inv = 1.0 / self.c[0];
        for k in 1..N {
            let mut acc = 0.0;
            for j in 1..=k {
                acc += (p * j as f64 - (k - j) as f64) * self.c[j] * y[k - j];
            }
            y[k] = acc * inv / k as f64;
        }
        Series { c: y }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const N: usize = 12;
    type S = Series<N>;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * b.abs().max(1e-300)
    }

    fn factorial(k: usize) -> f64 {
        (1..=k).map(|i| i as f64).product()
    }

    #[test]
    fn exp_matches_known_expansion() {
        // exp(x0 + e) = e^x0 sum e^k / k!
        let x0 = 0.7;
        let y = S::variable(x0, 1.0).exp();
        for k in 0..N {
            assert!(close(y.c[k], x0.exp() / factorial(k), 1e-14), "k={k}");
        }
    }

    #[test]
    fn ln_matches_known_expansion() {
        // ln(x0 + e) = ln x0 + sum_{k>=1} (-1)^{k+1} e^k / (k x0^k)
        let x0 = 1.5;
        let y = S::variable(x0, 1.0).ln();
        assert!(close(y.c[0], x0.ln(), 1e-15));
        for k in 1..N {
            let want = (-1f64).powi(k as i32 + 1) / (k as f64 * x0.powi(k as i32));
            assert!(close(y.c[k], want, 1e-13), "k={k}");
        }
    }

    #[test]
    fn pow_m3_2_within_an_ulp_of_pow() {
        // over 1e-205 to 1e205 (both branches, results normal): within 1 ulp of libm's pow,
        // itself within an ulp of x^{-3/2}
        let mut x = 1e-205;
        let mut worst: f64 = 0.0;
        while x < 1e205 {
            for k in 0..13 {
                let y = x * (1.0 + k as f64 / 13.0);
                let (a, b) = (y.pow_m3_2(), y.powf(-1.5));
                let u = ((a - b) / b).abs() / f64::EPSILON;
                assert!(u <= 1.0, "x = {y:e}: {a:e} vs pow {b:e}, {u} ulp");
                worst = worst.max(u);
            }
            x *= 1.37;
        }
        assert!(worst <= 1.0, "{worst} ulp");
    }

    /// The copies compiled for the FMA instruction (one power, a pair) give
    /// the bits of the baseline build's (whose `fma` is libm's, correctly rounded too), on
    /// the range and 20 000 log-uniform points: the dispatch cannot change a
    /// result, only its cost.
    #[cfg(all(feature = "std", target_arch = "x86_64"))]
    #[test]
    fn pow_m3_2_fma_copies_give_the_same_bits() {
        if !std::is_x86_feature_detected!("fma") {
            return;
        }
        let mut rng = 0x9e37_79b9_7f4a_7c15u64;
        for k in 0..20_002 {
            let x = match k {
                0 => 1e-200,
                1 => 1e200,
                _ => {
                    rng = rng.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                    10f64.powf(-200.0 + 400.0 * (rng >> 11) as f64 / (1u64 << 53) as f64)
                }
            };
            // SAFETY: the CPU has FMA (checked above).
            let fast = unsafe { super::pow_m3_2_with_fma(x) };
            assert_eq!(fast.to_bits(), super::pow_m3_2_in_range(x).to_bits(), "x = {x:e}");
            // the pair, with the other argument in and out of range
            for y in [0.37, 1e-250, 1e250] {
                let (a, b) = f64::pow_m3_2_pair(x, y);
                assert_eq!(
                    (a.to_bits(), b.to_bits()),
                    (x.pow_m3_2().to_bits(), y.pow_m3_2().to_bits()),
                    "x = {x:e}, y = {y:e}"
                );
            }
        }
    }

    #[test]
    fn powf_matches_binomial_series() {
        // (x0 + e)^p = sum binom(p, k) x0^{p-k} e^k
        let (x0, p) = (0.8, -1.5);
        let y = S::variable(x0, 1.0).powf(p);
        let mut binom = 1.0;
        for k in 0..N {
            let want = binom * x0.powf(p - k as f64);
            assert!(close(y.c[k], want, 1e-13), "k={k}: {} vs {want}", y.c[k]);
            binom *= (p - k as f64) / (k + 1) as f64;
        }
    }

    #[test]
    fn sqrt_and_div_are_inverse_of_mul() {
        let a = S::variable(2.0, 0.5) * S::variable(2.0, 0.5) + 1.0;
        let s = a.sqrt();
        let back = s * s;
        for k in 0..N {
            assert!((back.c[k] - a.c[k]).abs() < 1e-14, "k={k}");
        }
        let q = a / s;
        for k in 0..N {
            assert!((q.c[k] - s.c[k]).abs() < 1e-14, "k={k}");
        }
    }

    #[test]
    fn rational_function_matches_geometric_series() {
        // 1 / (1 + x^2) at x0 = 0: 1 - e^2 + e^4 - ...
        let x = S::variable(0.0, 1.0);
        let y = (x * x + 1.0).recip();
        for k in 0..N {
            let want = if k % 2 == 0 { (-1f64).powi(k as i32 / 2) } else { 0.0 };
            assert!((y.c[k] - want).abs() < 1e-15, "k={k}");
        }
    }

    #[test]
    fn scaled_variable_scales_coefficients() {
        let r = 0.25;
        let a = S::variable(0.3, 1.0).powf(2.5);
        let b = S::variable(0.3, r).powf(2.5);
        for k in 0..N {
            assert!(close(b.c[k], a.c[k] * r.powi(k as i32), 1e-13));
        }
        // and evaluating reproduces the function inside the radius
        // within a twelfth of the radius of convergence 12 terms give 1e-13
        let s = 0.1;
        assert!(close(b.eval(s), (0.3f64 + r * s).powf(2.5), 1e-12));
    }

    #[test]
    fn compose_matches_direct_evaluation() {
        // exp(sin-like series): compose the exp series at y0 with an inner series
        let inner = S::variable(0.2, 1.0) * S::variable(0.2, 1.0); // (0.2+e)^2
        let y0 = inner.c[0];
        let mut outer = S::ZERO;
        for k in 0..N {
            outer.c[k] = y0.exp() / factorial(k);
        }
        let composed = S::compose(&outer, &inner);
        let direct = inner.exp();
        for k in 0..N {
            assert!(close(composed.c[k], direct.c[k], 1e-13), "k={k}");
        }
    }
}
