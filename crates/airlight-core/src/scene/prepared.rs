//! The scene's lights prepared once: one [`PreparedRgb`] per light for the
//! scene's medium and method, built by [`Scene::new`] (and again by
//! [`Scene::prepare`] after the settings, the medium or the lights were
//! changed), so that a pixel's air-light pays only the per-ray work of the
//! evaluator (its frame, kinks and pieces), not the validation and the
//! ray-independent plan of every light on every camera ray.
//!
//! Exactness: the prepared evaluation is the one-shot [`airlight_rgb`] bit for
//! bit ([`PreparedRgb`]'s contract). A cache entry is used only while the
//! scene still holds the medium, the method and the light it was built for;
//! otherwise (a field changed after the scene was built) the light is
//! prepared on the spot, as before, so a stale cache can cost time but never
//! change a number.

use alloc::vec::Vec;

use crate::error::EvalError;
use crate::eval::{airlight_rgb, Method, PreparedRgb};
use crate::light::Light;
use crate::medium::{MediumRgb, Ray};
use crate::scene::Scene;

/// Per light: the prepared evaluator (`None` when the method refuses the
/// light, e.g. `closed_form` for a spot: the error is then returned per ray,
/// as the one-shot call returns it), for the key it was built for.
#[derive(Clone)]
pub struct PreparedLights {
    medium: MediumRgb,
    method: Method,
    lights: Vec<(Light, [f64; 3], Option<PreparedRgb>)>,
}

impl PreparedLights {
    /// Prepares every light of `lights` in `medium` for `method`.
    pub fn new(medium: &MediumRgb, lights: &[(Light, [f64; 3])], method: &Method) -> PreparedLights {
        PreparedLights {
            medium: *medium,
            method: *method,
            lights: lights
                .iter()
                .map(|(l, i)| (*l, *i, PreparedRgb::new(medium, l, *i, method).ok()))
                .collect(),
        }
    }

    /// The prepared light `k` if it was built for exactly this medium,
    /// method, light and intensity.
    fn get(
        &self,
        k: usize,
        medium: &MediumRgb,
        method: &Method,
        light: &Light,
        intensity: &[f64; 3],
    ) -> Option<&PreparedRgb> {
        if self.method != *method || self.medium != *medium {
            return None;
        }
        let (l, i, p) = self.lights.get(k)?;
        if l != light || i != intensity {
            return None;
        }
        p.as_ref()
    }
}

impl PartialEq for PreparedLights {
    /// Two caches are equal when built for the same key (the prepared values
    /// are functions of it).
    fn eq(&self, o: &PreparedLights) -> bool {
        self.medium == o.medium
            && self.method == o.method
            && self.lights.len() == o.lights.len()
            && self.lights.iter().zip(&o.lights).all(|(a, b)| a.0 == b.0 && a.1 == b.1)
    }
}

impl core::fmt::Debug for PreparedLights {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("PreparedLights")
            .field("method", &self.method)
            .field("lights", &self.lights.len())
            .finish_non_exhaustive()
    }
}

impl Scene {
    /// Rebuilds the prepared evaluators of the lights ([`PreparedLights`])
    /// from the scene's current medium, lights and `settings.method`. Call it
    /// after changing any of them on a built scene: renders stay correct
    /// without it (a light whose cache does not match is prepared per ray),
    /// only slower.
    pub fn prepare(&mut self) {
        self.prepared = PreparedLights::new(&self.medium, &self.lights, &self.settings.method);
    }

    /// The RGB air-light of light `k` (with its intensity) along `ray`, by the
    /// scene's method: through the prepared light when it matches, else
    /// prepared on the spot ([`airlight_rgb`]); the same numbers either way.
    pub(crate) fn light_airlight_rgb(&self, k: usize, ray: &Ray) -> Result<[f64; 3], EvalError> {
        let (light, intensity) = &self.lights[k];
        match self
            .prepared
            .get(k, &self.medium, &self.settings.method, light, intensity)
        {
            Some(p) => p.airlight(ray),
            None => airlight_rgb(ray, &self.medium, light, *intensity, &self.settings.method),
        }
    }
}
