//! The closed form for a light on the ray's line, outside the segment
//! (`h = 0`), where the paper's variables are singular but profile and phase
//! are constant and the integral is elementary.

use crate::math;

#[derive(Clone, Copy, Debug)]
/// A light on the ray's line, outside the segment: the data of the
/// elementary integral ([`OnLine::value`]).
pub struct OnLine {
    /// Scattering coefficient, 1/length.
    pub sigma_s: f64,
    /// Extinction coefficient, 1/length.
    pub sigma_t: f64,
    /// `I(cos_l) phase(mu)`, constant along the segment.
    pub f: f64,
    /// Distance from the light to the segment's near end (> 0).
    pub y_near: f64,
    /// Distance to the far end (may be infinite).
    pub y_far: f64,
    /// True when the segment lies before the light (`t < x_h`).
    pub before: bool,
    /// `sigma_t (t_min - x_h)`.
    pub log_shift: f64,
}

impl OnLine {
    /// The exact air-light: `sigma_s f Int e^{-sigma_t (t - t_min)} e^{-sigma_t y} / y^2 dt`.
    /// Before the light the two exponents sum to the constant `sigma_t (x_h - t_min)`;
    /// after it, `Int e^{-c y}/y^2 = e^{-c y}/y - c E1(c y)` with `c = 2 sigma_t`.
    pub fn value(&self) -> f64 {
        if self.f == 0.0 {
            return 0.0;
        }
        let base = self.sigma_s * self.f;
        if self.before {
            let inv = 1.0 / self.y_near - if self.y_far.is_finite() { 1.0 / self.y_far } else { 0.0 };
            base * math::exp(self.log_shift) * inv
        } else {
            let c = 2.0 * self.sigma_t;
            let anti = |y: f64| -> f64 {
                // e^{log_shift} (e^{-c y}/y - c E1(c y)) with log_shift = -sigma_t y_near... folded
                if y.is_infinite() {
                    return 0.0;
                }
                let e = math::exp(self.log_shift - c * y);
                let e1 = if c == 0.0 {
                    0.0
                } else {
                    c * crate::special::e1_scaled(c * y) * e
                };
                e / y - e1
            };
            base * (anti(self.y_near) - anti(self.y_far))
        }
    }
}
