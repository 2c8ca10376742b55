//! A light in a medium, prepared for many rays: what depends only on the
//! medium, the light and the method (its validation, whether the closed form
//! applies, the phase function's part of `auto`'s a-priori bounds, the Taylor
//! order and the mesh grading of the tolerance, the Gauss-Legendre node
//! tables) is computed once, in [`Prepared::new`]; [`Prepared::airlight`] then
//! does only the per-ray work (the frame, the kinks, the pieces).
//! [`airlight`](super::airlight) gives the same numbers as
//! `Prepared::new(..)?.airlight(ray)` without building the `Prepared` (which
//! copies the light, about 1.6 kB with a tabulated profile's table inline):
//! it checks the method as [`Prepared::new`] does and runs the same per-ray
//! code on the borrowed medium and light, making `auto`'s plan only when the
//! closed form does not answer.

use super::adaptive::Plan;
use super::closed_form::Kind;
use super::{adaptive, auto, closed_form, dual, equiangular, first, gauss_legendre, ray_march, reference};
use super::{Estimate, Method, Work};
use crate::error::EvalError;
use crate::frame::Geometry;
use crate::light::{Light, Profile};
use crate::medium::{Medium, MediumRgb, Ray};

/// One light of unit intensity in one medium, evaluated by one method.
///
/// ```
/// use airlight_core::{airlight, Light, Medium, Method, Phase, Prepared, Ray};
/// let medium = Medium::new(0.05, 0.1, Phase::HenyeyGreenstein { g: 0.7 }).unwrap();
/// let light = Light::point([1.0, 0.0, 5.0]).unwrap();
/// let method = Method::Auto { tolerance: 1e-6 };
/// let prepared = Prepared::new(&medium, &light, &method).unwrap();
/// for k in 0..4 {
///     let ray = Ray::new([0.0; 3], [0.1 * k as f64, 0.0, 1.0], 0.0, 20.0).unwrap();
///     let e = prepared.airlight(&ray).unwrap();
///     // the same number as the one-shot call
///     assert_eq!(e.value, airlight(&ray, &medium, &light, &method).unwrap().value);
/// }
/// // a bad method is refused once, when preparing
/// assert!(Prepared::new(&medium, &light, &Method::GaussLegendre { nodes: 0 }).is_err());
/// ```
#[derive(Clone, Copy)]
pub struct Prepared {
    medium: Medium,
    light: Light,
    method: Method,
    /// `auto` and `adaptive`: the ray-independent part of the evaluation
    plan: Option<Plan>,
    /// The closed form's kind where `auto` or `closed_form` takes it ([`closed_kind`])
    closed: Option<Kind>,
}

impl core::fmt::Debug for Prepared {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Prepared")
            .field("medium", &self.medium)
            .field("light", &self.light)
            .field("method", &self.method)
            .finish_non_exhaustive()
    }
}

impl Prepared {
    /// Validates `method` against the medium and the light and precomputes
    /// what does not depend on the ray. Errors as [`airlight`](super::airlight)'s.
    pub fn new(medium: &Medium, light: &Light, method: &Method) -> Result<Prepared, EvalError> {
        check(medium, light, method)?;
        let plan = match *method {
            Method::Auto { tolerance } => Some(Plan::new(medium.phase(), tolerance, 0, true)),
            Method::Adaptive { tolerance, terms } => Some(Plan::new(medium.phase(), tolerance, terms, false)),
            _ => None,
        };
        if let Method::GaussLegendre { nodes } = *method {
            // fill the node table now (a no-op without std)
            gauss_legendre::with_rule(nodes, |_, _| ());
        }
        Ok(Prepared {
            medium: *medium,
            light: *light,
            method: *method,
            plan,
            closed: closed_kind(*method, light, medium),
        })
    }

    /// The method it evaluates with.
    pub fn method(&self) -> Method {
        self.method
    }

    /// The air-light along `ray` for a light of unit intensity (as
    /// [`airlight`](super::airlight)).
    pub fn airlight(&self, ray: &Ray) -> Result<Estimate, EvalError> {
        evaluate_ray(
            ray,
            &self.medium,
            &self.light,
            self.method,
            self.plan.as_ref(),
            self.closed,
        )
    }
}

/// The closed form's [`Kind`] for a ray of this method, light and medium
/// (`auto` and `closed_form` on a point light in an isotropic, Rayleigh or
/// Schlick medium), `None` elsewhere: ray-independent, so a [`Prepared`]
/// finds it once (Schlick's `s` is a square root) and the one-shot calls once
/// a call, for every channel.
#[inline]
pub(crate) fn closed_kind(method: Method, light: &Light, medium: &Medium) -> Option<Kind> {
    match (method, light.profile_ref()) {
        (Method::Auto { .. } | Method::ClosedForm, Profile::Uniform) => Kind::of(&medium.phase()),
        _ => None,
    }
}

/// What [`Prepared::new`] refuses: a bad method, and `closed_form` where it
/// is not exact. The one-shot [`airlight`](super::airlight) checks the same.
pub(crate) fn check(medium: &Medium, light: &Light, method: &Method) -> Result<(), EvalError> {
    // auto with a tolerance in (0, 1), the renderer's and the one-shot
    // queries' case, without building validate()'s Result<(), ParamError>
    // (about 50 instructions a query on the closed form's path, callgrind)
    if let Method::Auto { tolerance } = *method {
        if tolerance > 0.0 && tolerance < 1.0 {
            return Ok(());
        }
    }
    method.validate()?;
    if *method == Method::ClosedForm && !closed_form::applies_to(light.profile_ref(), &medium.phase()) {
        return Err(EvalError::Unsupported {
            method: "closed_form",
            reason: "exact only for a point light in an isotropic, Rayleigh or Schlick medium; use auto or adaptive",
        });
    }
    Ok(())
}

/// The per-ray work of [`Prepared::airlight`] and of the one-shot
/// [`airlight`](super::airlight), for a `method` that passed [`check`]: the
/// frame (which borrows the light's profile, no copy), then the method.
/// `plan`: `auto`'s or `adaptive`'s plan when prepared; without one, the
/// method makes it when it needs it (`auto` only after the closed form
/// declined, so that a one-shot isotropic query pays for no plan). A point
/// light in an isotropic, Rayleigh or Schlick medium under `auto` or
/// `closed_form` (`closed`, [`closed_kind`] of the method, light and medium,
/// found by the caller once for all rays and channels) gets the closed
/// form on the numbers of [`Geometry::new_plain_h`]'s frame (`h` by the plain
/// root, 30 ns less), computed without the frame
/// ([`closed_form::Ends::new`]); where `auto`'s closed form declines (its
/// rounding estimate), the usual frame and `auto` from the start, which tries
/// the closed form again.
pub(crate) fn evaluate_ray(
    ray: &Ray,
    medium: &Medium,
    light: &Light,
    method: Method,
    plan: Option<&Plan>,
    closed: Option<Kind>,
) -> Result<Estimate, EvalError> {
    // a point light in an isotropic, Rayleigh or Schlick medium: the closed form straight from the
    // ray (closed_form::Ends::new: the numbers of Geometry::new_plain_h's
    // frame without building it); auto goes on with the usual frame only where
    // the closed form's rounding estimate declines, and the degenerate cases
    // (Ends::new gives None) take the usual path, which sorts them out
    if let Some(kind) = closed {
        if let Some(k) = closed_form::Ends::new(ray, medium, light, kind) {
            let got = match method {
                Method::Auto { tolerance } => auto::closed_ends(&k, tolerance),
                _ => Some(closed_form::value_of(&k)),
            };
            if let Some((v, err)) = got {
                return Ok(Estimate::new(super::clean(v), Method::ClosedForm, Work::ei(2), err));
            }
        }
    }
    let frame = match Geometry::new(ray, medium, light)? {
        Geometry::Zero => return Ok(Estimate::new(0.0, method, Work::NONE, 0.0)),
        Geometry::OnLine(l) => return Ok(Estimate::new(l.value(), method, Work::NONE, 0.0)),
        Geometry::Frame(f) => f,
    };
    let est = match (method, plan) {
        (Method::Auto { tolerance }, Some(plan)) => auto::evaluate_planned(&frame, plan, tolerance),
        (Method::Adaptive { .. }, Some(plan)) => adaptive::evaluate_planned(&frame, plan),
        (Method::Auto { tolerance }, None) => auto::evaluate(&frame, tolerance),
        (Method::Adaptive { tolerance, terms }, None) => adaptive::evaluate(&frame, tolerance, terms),
        (Method::Reference, _) => reference::evaluate(&frame),
        (Method::ClosedForm, _) => closed_form::evaluate(&frame)?,
        (Method::First { terms, expansion }, _) => first::evaluate(&frame, terms, expansion)?,
        (Method::Dual { terms, expansion }, _) => dual::evaluate(&frame, terms, expansion)?,
        (Method::GaussLegendre { nodes }, _) => gauss_legendre::evaluate(&frame, nodes),
        (Method::RayMarch { steps }, _) => ray_march::evaluate(&frame, steps),
        (Method::Equiangular { samples, seed }, _) => equiangular::evaluate(&frame, samples, seed),
    };
    Ok(Estimate {
        value: super::clean(est.value),
        ..est
    })
}

/// The RGB air-light of `light` with RGB `intensity` along `ray`, for a
/// `method` that passed [`check`] (on channel 0; the channels differ only in
/// the coefficients, which the check does not look at): a grey medium is
/// integrated once; `auto` on a coloured medium evaluates the channels
/// together ([`auto::evaluate_planned_rgb`]: one frame's geometry, one kink
/// split, the plain Gauss pieces' bounds and profile x phase values shared),
/// each channel's value bit for bit what it gets alone; where that does not
/// apply (the closed form's point light in an isotropic, Rayleigh or Schlick medium, a channel
/// without scattering, a light on the ray's line, a cut kernel in a thick
/// channel) and for every other method, the channels one by one. `plan`:
/// `auto`'s plan when prepared (the plan depends on the phase and the
/// tolerance only: one for all channels).
pub(crate) fn evaluate_ray_rgb(
    ray: &Ray,
    medium: &MediumRgb,
    light: &Light,
    intensity: [f64; 3],
    method: Method,
    plan: Option<&Plan>,
    closed: Option<Kind>,
) -> Result<[f64; 3], EvalError> {
    let i = intensity;
    if medium.is_grey() {
        let e = evaluate_ray(ray, &medium.channel(0), light, method, plan, closed)?;
        return Ok([e.value * i[0], e.value * i[1], e.value * i[2]]);
    }
    if let Method::Auto { tolerance } = method {
        // (the closed form takes the channels one by one)
        if closed.is_none() {
            if let Some(out) = auto_rgb(ray, medium, light, intensity, tolerance, plan)? {
                return Ok(out);
            }
        }
    }
    let mut out = [0.0; 3];
    for c in 0..3 {
        if i[c] != 0.0 {
            out[c] = evaluate_ray(ray, &medium.channel(c), light, method, plan, closed)?.value * i[c];
        }
    }
    Ok(out)
}

/// `auto`'s channels together ([`evaluate_ray_rgb`]), or `None` where the
/// channels are to be evaluated one by one.
fn auto_rgb(
    ray: &Ray,
    medium: &MediumRgb,
    light: &Light,
    i: [f64; 3],
    tolerance: f64,
    plan: Option<&Plan>,
) -> Result<Option<[f64; 3]>, EvalError> {
    let active = [i[0] != 0.0, i[1] != 0.0, i[2] != 0.0];
    let Some(first) = active.iter().position(|&a| a) else {
        return Ok(None);
    };
    let (sigma_s, sigma_t) = (medium.sigma_s(), medium.sigma_t());
    if (0..3).any(|c| active[c] && sigma_s[c] == 0.0) {
        return Ok(None);
    }
    let mc = medium.channel(first);
    let f = match Geometry::new(ray, &mc, light)? {
        Geometry::Frame(f) => f,
        _ => return Ok(None),
    };
    let fs = [
        f.with_channel(sigma_s[0], sigma_t[0]),
        f.with_channel(sigma_s[1], sigma_t[1]),
        f.with_channel(sigma_s[2], sigma_t[2]),
    ];
    let owned;
    let plan = match plan {
        Some(p) => p,
        None => {
            owned = Plan::new(mc.phase(), tolerance, 0, true);
            &owned
        }
    };
    let Some(est) = auto::evaluate_planned_rgb(&fs, active, plan, tolerance) else {
        return Ok(None);
    };
    let mut out = [0.0; 3];
    for c in 0..3 {
        if active[c] {
            out[c] = super::clean(est[c].value) * i[c];
        }
    }
    Ok(Some(out))
}

/// A light with an RGB intensity in an RGB medium, prepared: one
/// [`Prepared`] for a grey medium, one a channel otherwise (`auto` evaluates
/// a coloured medium's channels together, sharing what does not depend on the channel).
///
/// ```
/// use airlight_core::{airlight_rgb, Light, MediumRgb, Method, Phase, PreparedRgb, Ray};
/// let rgb = MediumRgb::new([0.1, 0.2, 0.3], [0.2, 0.3, 0.4], Phase::Rayleigh).unwrap();
/// let light = Light::point([1.0, 0.0, 5.0]).unwrap();
/// let m = Method::Auto { tolerance: 1e-4 };
/// let p = PreparedRgb::new(&rgb, &light, [1.0, 2.0, 3.0], &m).unwrap();
/// let ray = Ray::new([0.0; 3], [0.0, 0.0, 1.0], 0.0, 10.0).unwrap();
/// assert_eq!(p.airlight(&ray).unwrap(), airlight_rgb(&ray, &rgb, &light, [1.0, 2.0, 3.0], &m).unwrap());
/// ```
#[derive(Clone, Copy, Debug)]
pub struct PreparedRgb {
    medium: MediumRgb,
    channels: [Prepared; 3],
    grey: bool,
    intensity: [f64; 3],
}

impl PreparedRgb {
    /// Prepares the light of RGB `intensity` in `medium` for `method`.
    pub fn new(
        medium: &MediumRgb,
        light: &Light,
        intensity: [f64; 3],
        method: &Method,
    ) -> Result<PreparedRgb, EvalError> {
        let c0 = Prepared::new(&medium.channel(0), light, method)?;
        let grey = medium.is_grey();
        let channels = if grey {
            [c0; 3]
        } else {
            [
                c0,
                Prepared::new(&medium.channel(1), light, method)?,
                Prepared::new(&medium.channel(2), light, method)?,
            ]
        };
        Ok(PreparedRgb {
            medium: *medium,
            channels,
            grey,
            intensity,
        })
    }

    /// The RGB air-light along `ray` (as [`airlight_rgb`](super::airlight_rgb)).
    pub fn airlight(&self, ray: &Ray) -> Result<[f64; 3], EvalError> {
        let i = self.intensity;
        if self.grey {
            let e = self.channels[0].airlight(ray)?;
            return Ok([e.value * i[0], e.value * i[1], e.value * i[2]]);
        }
        let p = &self.channels[0];
        if matches!(p.method, Method::Auto { .. }) {
            return evaluate_ray_rgb(ray, &self.medium, &p.light, i, p.method, p.plan.as_ref(), p.closed);
        }
        // every other method: the channels' own Prepared, one by one
        let mut out = [0.0; 3];
        for c in 0..3 {
            if i[c] != 0.0 {
                out[c] = self.channels[c].airlight(ray)?.value * i[c];
            }
        }
        Ok(out)
    }
}
