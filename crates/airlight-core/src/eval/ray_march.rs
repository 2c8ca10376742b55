//! Baseline: uniform ray marching, the midpoint rule along `t`.
//!
//! `L ~ dt sum_i F(t_min + (i + 1/2) dt)` on `[t_min, t_end]`, where `F` is
//! the direct integrand of conventions.md section 1. An unbounded segment is
//! marched to `t_end = max(t_min, x_h) + 1000 h + 40/sigma_t` (where less
//! than `e^{-80}` of the attenuated part and `~1e-3` of the vacuum tail
//! remain; a real-time marcher must stop somewhere too). Error: `O(dt^2)`
//! for a smooth integrand, `O(dt)` across a profile kink; no error estimate.

use crate::eval::{Estimate, Method, Work};
use crate::frame::Frame;

/// The end of the marched (or sampled) range.
pub(crate) fn march_end(f: &Frame) -> f64 {
    if f.t_max.is_finite() {
        return f.t_max;
    }
    let extra = if f.sigma_t > 0.0 { 40.0 / f.sigma_t } else { 0.0 };
    f.t_min.max(f.x_h) + (1000.0 * f.h + extra).min(1e300)
}

/// The `ray_march` method with `steps` midpoint steps.
pub fn evaluate(f: &Frame, steps: usize) -> Estimate {
    let t_end = march_end(f);
    let dt = (t_end - f.t_min) / steps as f64;
    let mut sum = 0.0;
    for i in 0..steps {
        sum += f.integrand_t(f.t_min + (i as f64 + 0.5) * dt);
    }
    Estimate::new(
        sum * dt,
        Method::RayMarch { steps },
        Work::evaluations(steps as u32),
        0.0,
    )
}
