//! The scene side: which objects can shadow each light, and the air-light
//! of a camera segment summed over its lit intervals.
//!
//! Per light, once per scene ([`LightShadow::build`]), the occluders are
//! filtered by the light's lit cone: an object entirely outside the cone
//! (its bounding sphere beyond the outer angle, with a margin of `1e-6` rad)
//! shadows only points where the profile is already zero (the shadow of `q`
//! lies along the direction of `q` from the light), so it is dropped
//! exactly; a plane is kept when some direction of the cone reaches its far
//! side (`a.n' > -sin(angle)`, `n'` the normal towards the plane). The
//! triangles that survive get a BVH of their own (none when all survive:
//! the scene's is used). A light without any occluder left costs nothing
//! extra; otherwise each camera segment costs a cull per plane and sphere
//! (their closed forms) and one BVH query ([`super::mesh::bvh_occluded`]).

use alloc::vec::Vec;

use super::{complement, mesh, normalize, plane, sphere, Span};
use crate::error::EvalError;
use crate::light::{Light, Profile};
use crate::math::{self, Vec3};
use crate::medium::Ray;
use crate::scene::bvh::{Bvh, Triangle};
use crate::scene::{cone, Plane, Sample, Scene, Sphere};

/// The occluders that can shadow one light, and its switch.
#[derive(Clone, Debug, PartialEq)]
pub struct LightShadow {
    /// The light the occluders were selected for (a light changed after the
    /// scene was built falls back to every occluder).
    pub light: Light,
    /// The per-light switch (`volumetric_shadows` of a light), together
    /// with [`crate::scene::RenderSettings::volumetric_shadows`].
    pub enabled: bool,
    /// Indices into [`Scene::planes`].
    pub planes: Vec<u32>,
    /// Indices into [`Scene::spheres`].
    pub spheres: Vec<u32>,
    /// The triangles inside the cone; `None`: all of the scene's.
    pub mesh: Option<Bvh>,
}

/// Half-angle of the lit cone, `None` for a point light.
fn cone_angle(light: &Light) -> Option<f64> {
    match light.profile_ref() {
        Profile::Uniform => None,
        Profile::CosPower { .. } => Some(0.5 * math::PI),
        Profile::Cone(c) => Some(c.outer_deg() * math::PI / 180.0),
        // knots in decreasing cosine; the interpolant is zero on an interval
        // whose two knots are zero (monotone between them) and beyond the table
        Profile::Tabulated(t) => {
            let (c, v) = (t.cosines(), t.values());
            let lowest = (0..c.len())
                .filter(|&k| v[k] > 0.0 || (k > 0 && v[k - 1] > 0.0))
                .map(|k| c[k])
                .fold(1.0f64, f64::min);
            Some(math::acos(lowest.clamp(-1.0, 1.0)))
        }
    }
}

/// Can the ball `(m, rho)` meet the cone of half-angle `theta` at the light?
fn ball_in_cone(light: &Light, theta: f64, m: Vec3, rho: f64) -> bool {
    let v = math::sub(m, light.position());
    let dist = math::norm(v);
    if !(dist > rho * (1.0 + 1e-9)) {
        return true;
    }
    let c = (math::dot(v, light.axis()) / dist).clamp(-1.0, 1.0);
    math::acos(c) <= theta + math::atan2(rho, math::sqrt((dist - rho) * (dist + rho))) + 1e-6
}

impl LightShadow {
    /// Selects the occluders of `light` among a scene's.
    pub fn build(light: &Light, planes: &[Plane], spheres: &[Sphere], bvh: &Bvh) -> LightShadow {
        let l = light.position();
        let theta = cone_angle(light);
        let planes = planes
            .iter()
            .enumerate()
            .filter(|(_, p)| {
                let s = math::dot(p.normal, math::sub(l, p.point));
                s != 0.0
                    && theta.is_none_or(|th| {
                        let towards = math::scale(p.normal, if s > 0.0 { -1.0 } else { 1.0 });
                        math::dot(light.axis(), towards) > -math::sin(th) - 1e-9
                    })
            })
            .map(|(k, _)| k as u32)
            .collect();
        let spheres = spheres
            .iter()
            .enumerate()
            .filter(|(_, s)| theta.is_none_or(|th| ball_in_cone(light, th, s.center, s.radius)))
            .map(|(k, _)| k as u32)
            .collect();
        let mesh = theta.and_then(|th| {
            let keep: Vec<Triangle> = bvh
                .triangles
                .iter()
                .filter(|t| {
                    let v1 = math::add(t.v0, t.e1);
                    let v2 = math::add(t.v0, t.e2);
                    let mut lo = t.v0;
                    let mut hi = t.v0;
                    for p in [v1, v2] {
                        for k in 0..3 {
                            lo[k] = lo[k].min(p[k]);
                            hi[k] = hi[k].max(p[k]);
                        }
                    }
                    let m = math::scale(math::add(lo, hi), 0.5);
                    let rho = 0.5 * math::norm(math::sub(hi, lo)) * (1.0 + 1e-9);
                    ball_in_cone(light, th, m, rho)
                })
                .copied()
                .collect();
            (keep.len() < bvh.triangles.len()).then(|| Bvh::build(keep))
        });
        LightShadow {
            light: *light,
            enabled: true,
            planes,
            spheres,
            mesh,
        }
    }

    /// True when no occluder is left for this light.
    pub fn is_empty(&self, scene_bvh: &Bvh) -> bool {
        self.planes.is_empty()
            && self.spheres.is_empty()
            && self.mesh.as_ref().unwrap_or(scene_bvh).triangles.is_empty()
    }
}

impl Scene {
    /// Turns the volumetric shadows of light `k` on or off (they are on
    /// where [`crate::scene::RenderSettings::volumetric_shadows`] is and the
    /// light's switch is; every light's switch starts on).
    pub fn set_light_volumetric_shadows(&mut self, k: usize, on: bool) {
        if let Some(s) = self.light_shadows.get_mut(k) {
            s.enabled = on;
        }
    }

    /// Whether light `k` casts volumetric shadows in this scene's renders.
    pub fn volumetric_shadows_of(&self, k: usize) -> bool {
        self.settings.volumetric_shadows && self.light_shadows.get(k).is_none_or(|s| s.enabled)
    }

    /// Whether any light's air-light is shadowed in this scene's renders: a
    /// light casts volumetric shadows ([`Scene::volumetric_shadows_of`]) and
    /// an occluder may reach its cone. False for a scene without objects.
    pub fn has_volumetric_shadows(&self) -> bool {
        (0..self.lights.len()).any(|k| self.light_has_volumetric_shadows(k))
    }

    /// Whether light `k`'s air-light is shadowed in this scene's renders: it
    /// casts volumetric shadows ([`Scene::volumetric_shadows_of`]) and an
    /// occluder may reach its cone (its cached selection, or the scene's own
    /// occluders where the selection is for another light).
    pub fn light_has_volumetric_shadows(&self, k: usize) -> bool {
        self.volumetric_shadows_of(k)
            && match self.light_shadows.get(k).filter(|s| s.light == self.lights[k].0) {
                Some(s) => !s.is_empty(&self.bvh),
                None => !(self.planes.is_empty() && self.spheres.is_empty() && self.bvh.triangles.is_empty()),
            }
    }

    /// Appends the occluded intervals of `o + t d`, `t in seg = [t0, t1]`,
    /// for light `k` (unsorted; see [`normalize`]); the scene's own occluders
    /// are used when the cached selection is for another light.
    pub fn occluded_spans(&self, k: usize, light: &Light, o: Vec3, d: Vec3, seg: Span, out: &mut Vec<Span>) {
        let (t0, t1) = seg;
        let l = light.position();
        let cached = self.light_shadows.get(k).filter(|s| s.light == *light);
        match cached {
            Some(c) => {
                for &i in &c.planes {
                    let p = &self.planes[i as usize];
                    plane::occluded(l, o, d, t0, t1, p.point, p.normal, out);
                }
                for &i in &c.spheres {
                    let s = &self.spheres[i as usize];
                    sphere::occluded(l, o, d, t0, t1, s.center, s.radius, out);
                }
                mesh::bvh_occluded(c.mesh.as_ref().unwrap_or(&self.bvh), l, o, d, t0, t1, out);
            }
            None => {
                for p in &self.planes {
                    plane::occluded(l, o, d, t0, t1, p.point, p.normal, out);
                }
                for s in &self.spheres {
                    sphere::occluded(l, o, d, t0, t1, s.center, s.radius, out);
                }
                mesh::bvh_occluded(&self.bvh, l, o, d, t0, t1, out);
            }
        }
    }

    /// The lit intervals of `[t0, t1]` for light `k` (all of it when its
    /// volumetric shadows are off or nothing can shadow it).
    pub fn lit_spans(&self, k: usize, light: &Light, o: Vec3, d: Vec3, t0: f64, t1: f64) -> Vec<Span> {
        let on = self.volumetric_shadows_of(k)
            && self
                .light_shadows
                .get(k)
                .is_none_or(|s| s.light != *light || !s.is_empty(&self.bvh));
        if !on {
            return alloc::vec![(t0, t1)];
        }
        let mut occ = Vec::new();
        self.occluded_spans(k, light, o, d, (t0, t1), &mut occ);
        let scale = math::norm(math::sub(o, light.position()));
        normalize(&mut occ, t0, t1, scale);
        complement(&occ, t0, t1, scale)
    }

    /// Adds light `k`'s air-light over the lit part of `ray` (from `ray.t_min()`)
    /// to `s`; a light on a lit interval counts in `s.diverged` and adds nothing.
    pub(crate) fn add_light_airlight(
        &self,
        k: usize,
        ray: &Ray,
        o: Vec3,
        d: Vec3,
        s: &mut Sample,
    ) -> Result<(), EvalError> {
        let light = &self.lights[k].0;
        let lit = self.lit_spans(k, light, o, d, ray.t_min(), ray.t_max());
        let mut acc = [0.0; 3];
        for &(a, b) in &lit {
            if lit.len() > 1 && !cone::segment_may_be_lit(light, o, d, a, b) {
                continue;
            }
            let sub = super::eval::sub_ray(ray, a, b)?;
            match self.light_airlight_rgb(k, &sub) {
                Ok(v) => {
                    for c in 0..3 {
                        acc[c] += super::eval::attenuation(self.medium.sigma_t()[c], a - ray.t_min()) * v[c];
                    }
                }
                Err(EvalError::LightOnSegment) => {
                    s.diverged += 1;
                    return Ok(());
                }
                Err(e) => return Err(e),
            }
        }
        for c in 0..3 {
            s.airlight[c] += acc[c];
        }
        Ok(())
    }
}
