//! The homogeneous medium and the ray segment (conventions.md sections 1 and 4).

use crate::error::{finite, ParamError};
use crate::light::check_vec;
use crate::math::{self, Vec3};
use crate::phase::Phase;

/// One colour channel of a homogeneous medium. Built by [`Medium::new`],
/// which validates it; the fields are read through accessors.
///
/// ```
/// use airlight_core::{Medium, Phase};
/// let m = Medium::new(0.1, 0.2, Phase::Isotropic).unwrap();
/// assert_eq!((m.sigma_s(), m.sigma_t()), (0.1, 0.2));
/// assert!(Medium::new(0.3, 0.2, Phase::Isotropic).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Medium {
    sigma_s: f64,
    sigma_t: f64,
    phase: Phase,
}

impl Medium {
    /// A validated medium: `sigma_s >= 0` and `sigma_t >= sigma_s`, both
    /// finite, in 1/length; `phase` validated by [`Phase::validate`].
    pub fn new(sigma_s: f64, sigma_t: f64, phase: Phase) -> Result<Self, ParamError> {
        check_sigma(sigma_s, sigma_t)?;
        phase.validate()?;
        Ok(Medium {
            sigma_s,
            sigma_t,
            phase,
        })
    }
    /// Scattering coefficient, 1/length, `>= 0`.
    pub fn sigma_s(&self) -> f64 {
        self.sigma_s
    }
    /// Extinction coefficient, 1/length, `>= sigma_s`.
    pub fn sigma_t(&self) -> f64 {
        self.sigma_t
    }
    /// The phase function.
    pub fn phase(&self) -> Phase {
        self.phase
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
///
/// ```
/// use airlight_core::{MediumRgb, Phase};
/// let m = MediumRgb::new([0.1, 0.2, 0.3], [0.2, 0.3, 0.4], Phase::Isotropic).unwrap();
/// assert_eq!(m.channel(1).sigma_t(), 0.3);
/// assert!(!m.is_grey());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MediumRgb {
    sigma_s: [f64; 3],
    sigma_t: [f64; 3],
    phase: Phase,
}

impl MediumRgb {
    /// A validated RGB medium: each channel as in [`Medium::new`].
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
    /// The same coefficients in all three channels.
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
    /// Per-channel scattering coefficients, 1/length.
    pub fn sigma_s(&self) -> [f64; 3] {
        self.sigma_s
    }
    /// Per-channel extinction coefficients, 1/length.
    pub fn sigma_t(&self) -> [f64; 3] {
        self.sigma_t
    }
    /// The phase function (shared by the channels).
    pub fn phase(&self) -> Phase {
        self.phase
    }
    /// Channel `c` (0, 1 or 2; panics on a larger index) as a [`Medium`].
    pub fn channel(&self, c: usize) -> Medium {
        Medium {
            sigma_s: self.sigma_s[c],
            sigma_t: self.sigma_t[c],
            phase: self.phase,
        }
    }
}

/// A ray segment `p(t) = origin + t direction`, `t` in `[t_min, t_max]`.
///
/// ```
/// use airlight_core::Ray;
/// let r = Ray::new([0.0; 3], [0.0, 0.0, 2.0], 1.0, f64::INFINITY).unwrap();
/// assert_eq!(r.direction(), [0.0, 0.0, 1.0]);
/// assert_eq!(r.at(3.0), [0.0, 0.0, 3.0]);
/// assert!(Ray::new([0.0; 3], [0.0; 3], 0.0, 1.0).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    origin: Vec3,
    direction: Vec3,
    direction_raw: Vec3,
    /// `1 / |direction_raw|`, the normalisation's factor (the frame needs it
    /// per light; two `hypot` calls a frame saved)
    inv_norm_raw: f64,
    t_min: f64,
    t_max: f64,
}

impl Ray {
    /// A validated segment; `direction` is normalised here.
    pub fn new(origin: Vec3, direction: Vec3, t_min: f64, t_max: f64) -> Result<Self, ParamError> {
        check_vec("ray.origin", origin)?;
        check_vec("ray.direction", direction)?;
        let direction_raw = direction;
        let n = math::norm(direction);
        if !(n > 0.0 && n.is_finite()) {
            return Err(ParamError::new("ray.direction", "must be a non-zero vector"));
        }
        // as math::normalize
        let inv_norm_raw = 1.0 / n;
        let direction = math::scale(direction, inv_norm_raw);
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
            inv_norm_raw,
            t_min,
            t_max,
        })
    }

    /// The origin (length units).
    pub fn origin(&self) -> Vec3 {
        self.origin
    }
    /// The unit direction.
    pub fn direction(&self) -> Vec3 {
        self.direction
    }
    /// The direction as given (the line is defined by it exactly; the
    /// frame uses it where the normalisation's rounding would show).
    pub fn direction_raw(&self) -> Vec3 {
        self.direction_raw
    }
    /// `1 / |direction_raw|` as [`Ray::new`] normalised with it.
    pub(crate) fn inv_norm_raw(&self) -> f64 {
        self.inv_norm_raw
    }
    /// The start of the segment, in the ray parameter `t` (length units).
    pub fn t_min(&self) -> f64 {
        self.t_min
    }
    /// The end of the segment, `>= t_min`; may be `f64::INFINITY`.
    pub fn t_max(&self) -> f64 {
        self.t_max
    }
    /// The point `origin + t direction`.
    pub fn at(&self, t: f64) -> Vec3 {
        math::add(self.origin, math::scale(self.direction, t))
    }
}
