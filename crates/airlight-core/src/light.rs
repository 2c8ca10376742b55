//! Light emission profiles (conventions.md section 3).
//!
//! `I(cos_l) = intensity * profile(cos_l)`, with `cos_l` the cosine between
//! the light's unit axis and the direction to the lit point.
//!
//! | profile | value | kinks (non-analytic cosines) |
//! |---|---|---|
//! | uniform (point light) | 1 | none |
//! | cos_power, e > 0 | max(cos_l, 0)^e | cos_l = 0 (unless e is an even integer... it is clamped, so always) |
//! | cone (glTF KHR_lights_punctual) | s^2, s = clamp((cos_l - cos a_o)/(cos a_i - cos a_o), 0, 1) | cos_l = cos a_o, cos_l = cos a_i |
//!
//! The evaluators split their domain at the kinks and classify each piece by
//! its regime ([`Regime`]); inside one regime the profile is analytic and is
//! written once, generic over [`Scalar`].

use crate::error::{finite, ParamError};
use crate::math::{self, Vec3};
use crate::series::Scalar;

/// The angular emission profile of a light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Profile {
    /// A point light: the same intensity in every direction.
    Uniform,
    /// `max(cos_l, 0)^exponent`, `exponent > 0` (built by [`Profile::cos_power`]).
    CosPower {
        /// The exponent `e > 0`.
        exponent: f64,
    },
    /// glTF cone (built by [`Profile::cone`], which caches its cosines).
    Cone(Cone),
}

/// A glTF `KHR_lights_punctual` cone: angles in degrees, with their cosines
/// cached. `omc_* = 1 - cos_*`, computed as `2 sin^2(angle/2)`: a narrow
/// cone's falloff is evaluated from `1 - cos_l` without cancellation. The
/// fields are private so that the cache cannot disagree with the angles;
/// build one with [`Profile::cone`].
///
/// ```
/// use airlight_core::Profile;
/// let Profile::Cone(c) = Profile::cone(20.0, 30.0).unwrap() else { unreachable!() };
/// assert_eq!((c.inner_deg(), c.outer_deg()), (20.0, 30.0));
/// assert!((c.cos_outer() - 30f64.to_radians().cos()).abs() < 1e-16);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cone {
    inner_deg: f64,
    outer_deg: f64,
    cos_inner: f64,
    cos_outer: f64,
    omc_inner: f64,
    omc_outer: f64,
}

impl Cone {
    /// Inner angle, degrees, in `[0, 90)`: full intensity inside it.
    pub fn inner_deg(&self) -> f64 {
        self.inner_deg
    }
    /// Outer angle, degrees, in `(inner, 90]`: dark outside it.
    pub fn outer_deg(&self) -> f64 {
        self.outer_deg
    }
    /// `cos(inner angle)`.
    pub fn cos_inner(&self) -> f64 {
        self.cos_inner
    }
    /// `cos(outer angle)`.
    pub fn cos_outer(&self) -> f64 {
        self.cos_outer
    }
    /// `1 - cos(inner angle)`, computed as `2 sin^2(inner/2)`.
    pub fn omc_inner(&self) -> f64 {
        self.omc_inner
    }
    /// `1 - cos(outer angle)`, computed as `2 sin^2(outer/2)`.
    pub fn omc_outer(&self) -> f64 {
        self.omc_outer
    }
}

/// Which analytic branch of the profile a piece of the domain lies in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Regime {
    /// Profile identically zero (outside the cone, or behind a cos_power spot).
    Dark,
    /// Profile identically one (point light, or inside a cone's inner angle).
    Full,
    /// The smooth part: `cos^e` for cos > 0, or the cone's falloff `s^2`.
    Smooth,
}

impl Profile {
    /// `max(cos_l, 0)^exponent`; the exponent must be finite and `> 0`.
    ///
    /// ```
    /// use airlight_core::Profile;
    /// assert_eq!(Profile::cos_power(2.0).unwrap().eval(0.5), 0.25);
    /// assert!(Profile::cos_power(0.0).is_err());
    /// ```
    pub fn cos_power(exponent: f64) -> Result<Self, ParamError> {
        let e = finite("light.profile.exponent", exponent)?;
        if e > 0.0 {
            Ok(Profile::CosPower { exponent: e })
        } else {
            Err(ParamError::with_value("light.profile.exponent", "must be > 0", e))
        }
    }

    /// The glTF cone of inner and outer angles in degrees,
    /// `0 <= inner < outer <= 90`.
    ///
    /// ```
    /// use airlight_core::Profile;
    /// let p = Profile::cone(20.0, 30.0).unwrap();
    /// assert_eq!(p.eval(1.0), 1.0);
    /// assert!(Profile::cone(30.0, 20.0).is_err());
    /// ```
    pub fn cone(inner_deg: f64, outer_deg: f64) -> Result<Self, ParamError> {
        let i = finite("light.profile.inner_angle", inner_deg)?;
        let o = finite("light.profile.outer_angle", outer_deg)?;
        if !(0.0..90.0).contains(&i) {
            return Err(ParamError::with_value(
                "light.profile.inner_angle",
                "must lie in [0, 90) degrees",
                i,
            ));
        }
        if !(o > i && o <= 90.0) {
            return Err(ParamError::with_value(
                "light.profile.outer_angle",
                "must be greater than inner_angle and at most 90 degrees",
                o,
            ));
        }
        let rad = math::PI / 180.0;
        let omc = |deg: f64| {
            let s = math::sin(0.5 * deg * rad);
            2.0 * s * s
        };
        Ok(Profile::Cone(Cone {
            inner_deg: i,
            outer_deg: o,
            cos_inner: math::cos(i * rad),
            cos_outer: math::cos(o * rad),
            omc_inner: omc(i),
            omc_outer: omc(o),
        }))
    }

    /// Checks the parameters (a `CosPower` can be written literally).
    pub fn validate(&self) -> Result<(), ParamError> {
        match *self {
            Profile::Uniform => Ok(()),
            Profile::CosPower { exponent } => Profile::cos_power(exponent).map(|_| ()),
            Profile::Cone(c) => Profile::cone(c.inner_deg, c.outer_deg).map(|_| ()),
        }
    }

    /// The cosines at which the profile has a kink (at most two): the array
    /// and how many of its entries are used.
    pub fn kinks(&self) -> ([f64; 2], usize) {
        match *self {
            Profile::Uniform => ([0.0; 2], 0),
            Profile::CosPower { .. } => ([0.0, 0.0], 1),
            Profile::Cone(c) => ([c.cos_outer, c.cos_inner], 2),
        }
    }

    /// The regime at cosine `c` (decided on the value, so a piece between two
    /// consecutive kinks is classified by its midpoint).
    pub fn regime(&self, c: f64) -> Regime {
        match *self {
            Profile::Uniform => Regime::Full,
            Profile::CosPower { .. } => {
                if c > 0.0 {
                    Regime::Smooth
                } else {
                    Regime::Dark
                }
            }
            Profile::Cone(k) => {
                if c <= k.cos_outer {
                    Regime::Dark
                } else if c >= k.cos_inner {
                    Regime::Full
                } else {
                    Regime::Smooth
                }
            }
        }
    }

    /// The profile's value at cosine `c` in f64 (with the clamps).
    pub fn eval(&self, c: f64) -> f64 {
        match self.regime(c) {
            Regime::Dark => 0.0,
            Regime::Full => 1.0,
            Regime::Smooth => self.eval_smooth(c),
        }
    }

    /// The analytic branch of the smooth regime, for any [`Scalar`]; valid
    /// where `regime` is `Smooth`.
    #[inline]
    pub fn eval_smooth<S: Scalar>(&self, c: S) -> S {
        match *self {
            Profile::Uniform => S::constant(1.0),
            Profile::CosPower { exponent } => c.powf(exponent),
            Profile::Cone(k) => {
                let s = (c - k.cos_outer) * (1.0 / (k.cos_inner - k.cos_outer));
                s * s
            }
        }
    }

    /// The cone's regime from `omc = 1 - cos_l` (other profiles: from `1 - omc`).
    pub fn regime_omc(&self, omc: f64) -> Regime {
        match *self {
            Profile::Cone(k) => {
                if omc >= k.omc_outer {
                    Regime::Dark
                } else if omc <= k.omc_inner {
                    Regime::Full
                } else {
                    Regime::Smooth
                }
            }
            p => p.regime(1.0 - omc),
        }
    }

    /// The cone's falloff `s^2` from `omc = 1 - cos_l`:
    /// `s = (omc_outer - omc)/(omc_outer - omc_inner)`, with no difference of
    /// two numbers near 1 (valid where `regime_omc` is `Smooth`).
    #[inline]
    pub fn eval_cone_omc<S: Scalar>(&self, omc: S) -> S {
        match *self {
            Profile::Cone(k) => {
                let s = (-omc + k.omc_outer) * (1.0 / (k.omc_outer - k.omc_inner));
                s * s
            }
            _ => self.eval_smooth(-omc + 1.0),
        }
    }

    /// The profile's name in the query format (`uniform`, `cos_power`, `cone`).
    pub fn name(&self) -> &'static str {
        match self {
            Profile::Uniform => "uniform",
            Profile::CosPower { .. } => "cos_power",
            Profile::Cone(_) => "cone",
        }
    }
}

/// A light of unit intensity: position, axis and profile. The intensity
/// (a colour) multiplies the air-light outside, so that a grey medium is
/// integrated once for all three channels.
///
/// ```
/// use airlight_core::{Light, Profile};
/// let l = Light::spot([0.0; 3], [0.0, 0.0, -2.0], Profile::cone(10.0, 20.0).unwrap()).unwrap();
/// assert_eq!(l.axis(), [0.0, 0.0, -1.0]);
/// assert_eq!(l.profile_towards([0.0, 0.0, -5.0]), 1.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    position: Vec3,
    axis: Vec3,
    profile: Profile,
}

impl Light {
    /// A point light at `position` (finite).
    ///
    /// ```
    /// use airlight_core::Light;
    /// let l = Light::point([1.0, 2.0, 3.0]).unwrap();
    /// assert_eq!(l.profile_towards([0.0; 3]), 1.0);
    /// assert!(Light::point([f64::NAN, 0.0, 0.0]).is_err());
    /// ```
    pub fn point(position: Vec3) -> Result<Self, ParamError> {
        check_vec("light.position", position)?;
        Ok(Light {
            position,
            axis: [0.0, 0.0, 1.0],
            profile: Profile::Uniform,
        })
    }

    /// A spot light; `direction` is normalised here.
    pub fn spot(position: Vec3, direction: Vec3, profile: Profile) -> Result<Self, ParamError> {
        check_vec("light.position", position)?;
        check_vec("light.direction", direction)?;
        profile.validate()?;
        let axis = math::normalize(direction).ok_or(ParamError::new("light.direction", "must be a non-zero vector"))?;
        Ok(Light {
            position,
            axis,
            profile,
        })
    }

    /// The position (length units).
    pub fn position(&self) -> Vec3 {
        self.position
    }
    /// The unit axis (`[0, 0, 1]`, unused, for a point light).
    pub fn axis(&self) -> Vec3 {
        self.axis
    }
    /// The emission profile.
    pub fn profile(&self) -> Profile {
        self.profile
    }

    /// The profile towards point `p` (1 for a point light).
    pub fn profile_towards(&self, p: Vec3) -> f64 {
        match self.profile {
            Profile::Uniform => 1.0,
            _ => {
                let d = math::sub(p, self.position);
                let r = math::norm(d);
                if r == 0.0 {
                    return 0.0;
                }
                self.profile.eval(math::dot(d, self.axis) / r)
            }
        }
    }
}

pub(crate) fn check_vec(field: &'static str, v: Vec3) -> Result<Vec3, ParamError> {
    for x in v {
        finite(field, x)?;
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::series::Series;

    #[test]
    fn cone_is_gltf_attenuation() {
        let p = Profile::cone(20.0, 30.0).unwrap();
        assert_eq!(p.eval(1.0), 1.0);
        assert_eq!(p.eval(math::cos(31f64.to_radians())), 0.0);
        let c = 0.5 * (math::cos(20f64.to_radians()) + math::cos(30f64.to_radians()));
        assert!((p.eval(c) - 0.25).abs() < 1e-15);
    }

    #[test]
    fn cos_power_clamps_behind() {
        let p = Profile::cos_power(3.0).unwrap();
        assert_eq!(p.eval(-0.5), 0.0);
        assert!((p.eval(0.5) - 0.125).abs() < 1e-16);
    }

    #[test]
    fn validation_names_the_field() {
        assert_eq!(
            Profile::cone(30.0, 20.0).unwrap_err().field,
            "light.profile.outer_angle"
        );
        assert_eq!(
            Profile::cone(-1.0, 20.0).unwrap_err().field,
            "light.profile.inner_angle"
        );
        assert_eq!(
            Profile::cone(10.0, 91.0).unwrap_err().field,
            "light.profile.outer_angle"
        );
        assert_eq!(Profile::cos_power(0.0).unwrap_err().field, "light.profile.exponent");
        assert_eq!(
            Light::spot([0.0; 3], [0.0; 3], Profile::Uniform).unwrap_err().field,
            "light.direction"
        );
        assert_eq!(Light::point([f64::NAN, 0.0, 0.0]).unwrap_err().field, "light.position");
    }

    #[test]
    fn smooth_branch_series_matches_values() {
        let p = Profile::cos_power(7.5).unwrap();
        let s = p.eval_smooth(Series::<10>::variable(0.6, 0.1));
        assert!((s.eval(0.3) - p.eval(0.63)).abs() < 1e-13);
    }
}
