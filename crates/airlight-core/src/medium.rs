//! The homogeneous medium and the ray segment (conventions.md sections 1 and 4).

use crate::error::{finite, ParamError};
use crate::light::check_vec;
use crate::math::{self, Vec3};
use crate::phase::Phase;

/// One colour channel of a homogeneous medium.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Medium {
    /// Scattering coefficient, 1/length.
    pub sigma_s: f64,
    /// Extinction coefficient, 1/length, `>= sigma_s`.
    pub sigma_t: f64,
    pub phase: Phase,
}

impl Medium {
    pub fn new(sigma_s: f64, sigma_t: f64, phase: Phase) -> Result<Self, ParamError> {
        check_sigma(sigma_s, sigma_t)?;
        phase.validate()?;
        Ok(Medium {
            sigma_s,
            sigma_t,
            phase,
        })
    }
}

fn check_sigma(sigma_s: f64, sigma_t: f64) -> Result<(), ParamError> {
    let s = finite("medium.sigma_s", sigma_s)?;
    let t = finite("medium.sigma_t", sigma_t)?;
    if s < 0.0 {
        return Err(ParamError::with_value("medium.sigma_s", "must be >= 0", s));
    }
    if t < s {
        return Err(ParamError::with_value("medium.sigma_t", "must be >= sigma_s", t));
    }
    Ok(())
}

/// An RGB medium: per-channel coefficients, one phase function.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MediumRgb {
    pub sigma_s: [f64; 3],
    pub sigma_t: [f64; 3],
    pub phase: Phase,
}

impl MediumRgb {
    pub fn new(sigma_s: [f64; 3], sigma_t: [f64; 3], phase: Phase) -> Result<Self, ParamError> {
        for c in 0..3 {
            check_sigma(sigma_s[c], sigma_t[c])?;
        }
        phase.validate()?;
        Ok(MediumRgb {
            sigma_s,
            sigma_t,
            phase,
        })
    }
    pub fn grey(sigma_s: f64, sigma_t: f64, phase: Phase) -> Result<Self, ParamError> {
        Self::new([sigma_s; 3], [sigma_t; 3], phase)
    }
    /// True when all three channels have the same coefficients, so that one
    /// integration serves all of them.
    pub fn is_grey(&self) -> bool {
        self.sigma_s[0] == self.sigma_s[1]
            && self.sigma_s[1] == self.sigma_s[2]
            && self.sigma_t[0] == self.sigma_t[1]
            && self.sigma_t[1] == self.sigma_t[2]
    }
    pub fn channel(&self, c: usize) -> Medium {
        Medium {
            sigma_s: self.sigma_s[c],
            sigma_t: self.sigma_t[c],
            phase: self.phase,
        }
    }
}

/// A ray segment `p(t) = origin + t direction`, `t` in `[t_min, t_max]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    pub origin: Vec3,
    /// Unit direction.
    pub direction: Vec3,
    /// The direction as given (the line is defined by it exactly; the
    /// frame uses it where the normalisation's rounding would show).
    pub direction_raw: Vec3,
    pub t_min: f64,
    /// May be `f64::INFINITY`.
    pub t_max: f64,
}

impl Ray {
    /// A validated segment; `direction` is normalised here.
    pub fn new(origin: Vec3, direction: Vec3, t_min: f64, t_max: f64) -> Result<Self, ParamError> {
        check_vec("ray.origin", origin)?;
        check_vec("ray.direction", direction)?;
        let direction_raw = direction;
        let direction =
            math::normalize(direction).ok_or(ParamError::new("ray.direction", "must be a non-zero vector"))?;
        let t_min = finite("ray.t_min", t_min)?;
        if t_max.is_nan() || t_max == f64::NEG_INFINITY {
            return Err(ParamError::with_value(
                "ray.t_max",
                "must be a number or null (unbounded)",
                t_max,
            ));
        }
        if t_max < t_min {
            return Err(ParamError::with_value("ray.t_max", "must be >= t_min", t_max));
        }
        Ok(Ray {
            origin,
            direction,
            direction_raw,
            t_min,
            t_max,
        })
    }

    pub fn at(&self, t: f64) -> Vec3 {
        math::add(self.origin, math::scale(self.direction, t))
    }
}
