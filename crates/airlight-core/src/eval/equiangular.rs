//! Baseline: Monte Carlo with equiangular sampling (Kulla and Fajardo,
//! "Importance Sampling Techniques for Path Tracing in Participating Media",
//! EGSR 2012).
//!
//! `t = x_h + h tan(theta)`, `theta` uniform on `[theta_a, theta_b]`, has the
//! pdf `h / ((theta_b - theta_a)(h^2 + (t - x_h)^2))`, which cancels the
//! `1/r^2` of the integrand exactly; the estimator is
//! `(theta_b - theta_a)/h * mean(r^2 F(t))`. The `theta` samples are
//! stratified (one jittered sample per stratum), as production renderers do.
//! Error: unbiased, standard error `O(samples^{-1/2})` (better with
//! stratification for smooth integrands); the estimate of it is returned.

use crate::eval::{Estimate, Method, Work};
use crate::frame::Frame;
use crate::math;

/// SplitMix64 (Steele, Lea and Flood 2014): a small, well-mixed generator.
pub(crate) struct SplitMix(pub u64);

impl SplitMix {
    pub fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// The `equiangular` estimate with `samples` stratified samples, the
/// sequence fixed by `seed`.
pub fn evaluate(f: &Frame, samples: usize, seed: u64) -> Estimate {
    let theta_a = math::atan2(f.t_min - f.x_h, f.h);
    let theta_b = if f.t_max.is_finite() {
        math::atan2(f.t_max - f.x_h, f.h)
    } else {
        0.5 * math::PI
    };
    let span = theta_b - theta_a;
    let mut rng = SplitMix(seed ^ 0x5DEE_CE66_D1CE_4E5B);
    let (mut sum, mut sum2) = (0.0, 0.0);
    let n = samples as f64;
    for i in 0..samples {
        let theta = theta_a + span * ((i as f64 + rng.next_f64()) / n);
        let (s, c) = math::sin_cos(theta);
        if c <= 0.0 {
            continue;
        }
        let t = f.x_h + f.h * (s / c);
        // r^2 F(t) / h, with r = h / cos(theta)
        let r = f.h / c;
        let g = f.integrand_t(t) * r * r / f.h;
        sum += g;
        sum2 += g * g;
    }
    let mean = sum / n;
    let var = (sum2 / n - mean * mean).max(0.0);
    Estimate::new(
        mean * span,
        Method::Equiangular { samples, seed },
        Work::evaluations(samples as u32),
        span * math::sqrt(var / n),
    )
}
