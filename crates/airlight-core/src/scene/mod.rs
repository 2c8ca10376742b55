//! A scene of Lambertian objects in fog, lit by point and spot lights, and the
//! per-pixel shading of conventions.md section 6 (CPU, f64).
//!
//! For the camera ray `o + t d` of a pixel sample, with `t_hit` the nearest hit
//! (infinite if none):
//!
//! ```text
//! radiance = e^{-sigma_t t_hit} L_surface + sum over lights of L_m(0, t_hit)
//! L_surface = sum over lights of albedo/pi I(cos_l) max(0, n.w_l)/r^2 e^{-sigma_t r} V
//!             (background when nothing is hit)
//! ```
//!
//! per RGB channel, with `V` a shadow ray. With volumetric shadows
//! ([`RenderSettings::volumetric_shadows`] and each light's switch) the
//! air-light of each light is summed over the segment's lit intervals
//! against that light, found in closed form by [`shadow`]. Surfaces are two-sided: the normal is turned
//! to face the camera ray. Work the scene does not need is skipped: a light
//! whose cone the segment misses ([`cone::segment_may_be_lit`]) or of zero
//! intensity, and all air-light when `sigma_s` is zero.
//!
//! The data are plain arrays so that a GPU port can copy them: planes,
//! spheres, one [`bvh::Bvh`] over the triangles of every box and mesh (in
//! world space), and one albedo per object.

pub mod bvh;
pub mod camera;
pub mod cone;
mod prepared;
pub mod shadow;
pub mod shapes;

use alloc::vec::Vec;

use crate::error::{finite, EvalError, ParamError};
use crate::eval::Method;
use crate::light::Light;
use crate::math::{self, Vec3};
use crate::medium::{MediumRgb, Ray};

pub use bvh::{Aabb, Bvh, BvhNode, Triangle};
pub use camera::{sample_offset, Camera, MAX_RESOLUTION};
pub use prepared::PreparedLights;
pub use shapes::{box_triangles, Transform};

/// The most samples per pixel accepted.
pub const MAX_SAMPLES_PER_PIXEL: u32 = 4096;

/// A shape in world space.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// The plane through `point` with normal `normal` (any length > 0).
    Plane {
        /// A point of the plane.
        point: Vec3,
        /// The normal (any length > 0).
        normal: Vec3,
    },
    /// The sphere of centre `center` and radius `radius` (> 0).
    Sphere {
        /// Centre.
        center: Vec3,
        /// Radius (> 0).
        radius: f64,
    },
    /// Triangles (a box or a mesh, already transformed).
    Triangles(Vec<[Vec3; 3]>),
}

/// A shape and its Lambertian albedo.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// The geometry.
    pub shape: Shape,
    /// RGB Lambertian albedo, each in [0, 1].
    pub albedo: [f64; 3],
}

/// A plane of the built scene: unit normal, owning object.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    /// A point of the plane.
    pub point: Vec3,
    /// Unit normal.
    pub normal: Vec3,
    /// Index of the owning object (for its albedo).
    pub object: u32,
}

/// A sphere of the built scene, with its owning object.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    /// Centre.
    pub center: Vec3,
    /// Radius (> 0).
    pub radius: f64,
    /// Index of the owning object (for its albedo).
    pub object: u32,
}

/// The `[render]` section.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderSettings {
    /// The air-light evaluator, tolerance included.
    pub method: Method,
    /// Camera rays per pixel (1 to [`MAX_SAMPLES_PER_PIXEL`]).
    pub samples_per_pixel: u32,
    /// Radiance of rays that hit nothing (attenuated like a surface at infinity).
    pub background: [f64; 3],
    /// The visibility of the light in the air-light integrand (see [`shadow`]);
    /// each light also has its own switch ([`Scene::set_light_volumetric_shadows`]).
    pub volumetric_shadows: bool,
}

impl Default for RenderSettings {
    fn default() -> Self {
        RenderSettings {
            method: Method::Auto {
                tolerance: Self::DEFAULT_TOLERANCE,
            },
            samples_per_pixel: 1,
            background: [0.0; 3],
            volumetric_shadows: true,
        }
    }
}

/// A built scene, ready to shade.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The camera.
    pub camera: Camera,
    /// The homogeneous medium filling the scene.
    pub medium: MediumRgb,
    /// Each light with its RGB intensity (W/sr).
    pub lights: Vec<(Light, [f64; 3])>,
    /// The planes.
    pub planes: Vec<Plane>,
    /// The spheres.
    pub spheres: Vec<Sphere>,
    /// The triangles of all boxes and meshes.
    pub bvh: Bvh,
    /// One albedo per object, indexed by the `object` fields.
    pub albedo: Vec<[f64; 3]>,
    /// The `[render]` settings.
    pub settings: RenderSettings,
    /// Per light: the occluders that can shadow it, and its switch.
    pub light_shadows: Vec<shadow::LightShadow>,
    /// Per light: its evaluator prepared for the medium and the method, built
    /// once per scene ([`PreparedLights`]; [`Scene::prepare`] rebuilds it).
    prepared: PreparedLights,
}

/// A surface hit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Ray parameter of the hit (distance along the unit direction).
    pub t: f64,
    /// Unit geometric normal (not yet turned towards the ray).
    pub normal: Vec3,
    /// Index of the object hit (for its albedo).
    pub object: u32,
}

/// The radiance of one camera ray (or a pixel's mean), split in two.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sample {
    /// `e^{-sigma_t t_hit} L_surface` (or the attenuated background).
    pub surface: [f64; 3],
    /// The air-light summed over the lights.
    pub airlight: [f64; 3],
    /// Lights skipped because they lie on the camera ray (the integral diverges).
    pub diverged: u32,
}

impl Sample {
    /// Surface plus air-light, RGB.
    pub fn radiance(&self) -> [f64; 3] {
        [
            self.surface[0] + self.airlight[0],
            self.surface[1] + self.airlight[1],
            self.surface[2] + self.airlight[2],
        ]
    }
}

fn check_colour(field: &'static str, c: [f64; 3], max: f64) -> Result<(), ParamError> {
    for v in c {
        let v = finite(field, v)?;
        if !(0.0..=max).contains(&v) {
            return Err(ParamError::with_value(
                field,
                if max == 1.0 {
                    "must lie in [0, 1]"
                } else {
                    "must be >= 0"
                },
                v,
            ));
        }
    }
    Ok(())
}

impl RenderSettings {
    /// The relative tolerance of a scene whose `[render]` table gives none
    /// (conventions.md section 6: `1e-4`; eval queries default to
    /// [`Method::DEFAULT_TOLERANCE`], 1e-6).
    pub const DEFAULT_TOLERANCE: f64 = 1e-4;

    /// Checks the method, the samples per pixel and the background.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.method.validate()?;
        if !(1..=MAX_SAMPLES_PER_PIXEL).contains(&self.samples_per_pixel) {
            return Err(ParamError::with_value(
                "render.samples_per_pixel",
                "must lie in 1..=4096",
                self.samples_per_pixel as f64,
            ));
        }
        check_colour("render.background", self.background, f64::INFINITY)
    }
}

/// Validates a plane's or sphere's parameters and an albedo.
pub fn validate_object(o: &Object) -> Result<(), ParamError> {
    check_colour("albedo", o.albedo, 1.0)?;
    match &o.shape {
        Shape::Plane { point, normal } => {
            for x in point {
                finite("point", *x)?;
            }
            for x in normal {
                finite("normal", *x)?;
            }
            math::normalize(*normal).ok_or(ParamError::new("normal", "must be a non-zero vector"))?;
        }
        Shape::Sphere { center, radius } => {
            for x in center {
                finite("center", *x)?;
            }
            let r = finite("radius", *radius)?;
            if r <= 0.0 {
                return Err(ParamError::with_value("radius", "must be > 0", r));
            }
        }
        Shape::Triangles(t) => {
            for v in t.iter().flatten().flatten() {
                finite("vertices", *v)?;
            }
        }
    }
    Ok(())
}

impl Scene {
    /// Validates and builds (the triangles' BVH included).
    ///
    /// ```
    /// use airlight_core::scene::{Camera, Object, RenderSettings, Scene, Shape};
    /// use airlight_core::{Light, MediumRgb, Phase};
    /// let camera = Camera::new([0.0, 1.0, 5.0], [0.0, 1.0, 0.0], [0.0, 1.0, 0.0], 60.0, 8, 6).unwrap();
    /// let medium = MediumRgb::grey(0.05, 0.1, Phase::hg(0.3).unwrap()).unwrap();
    /// let lights = vec![(Light::point([1.0, 2.0, 0.0]).unwrap(), [10.0; 3])];
    /// let floor = Object { shape: Shape::Plane { point: [0.0; 3], normal: [0.0, 1.0, 0.0] }, albedo: [0.5; 3] };
    /// let scene = Scene::new(camera, medium, lights, vec![floor], RenderSettings::default()).unwrap();
    /// let s = scene.pixel(4, 3).unwrap();
    /// assert!(s.airlight[0] > 0.0 && s.radiance()[0] >= s.airlight[0]);
    /// ```
    pub fn new(
        camera: Camera,
        medium: MediumRgb,
        lights: Vec<(Light, [f64; 3])>,
        objects: Vec<Object>,
        settings: RenderSettings,
    ) -> Result<Scene, ParamError> {
        settings.validate()?;
        for (_, i) in &lights {
            check_colour("light.intensity", *i, f64::INFINITY)?;
        }
        let mut planes = Vec::new();
        let mut spheres = Vec::new();
        let mut tris = Vec::new();
        let mut albedo = Vec::with_capacity(objects.len());
        for (k, o) in objects.into_iter().enumerate() {
            validate_object(&o)?;
            let object = k as u32;
            albedo.push(o.albedo);
            match o.shape {
                Shape::Plane { point, normal } => planes.push(Plane {
                    point,
                    normal: math::normalize(normal).unwrap_or(normal),
                    object,
                }),
                Shape::Sphere { center, radius } => spheres.push(Sphere { center, radius, object }),
                Shape::Triangles(t) => tris.extend(t.into_iter().map(|v| Triangle::new(v, object))),
            }
        }
        let bvh = Bvh::build(tris);
        let light_shadows = lights
            .iter()
            .map(|(l, _)| shadow::LightShadow::build(l, &planes, &spheres, &bvh))
            .collect();
        let prepared = PreparedLights::new(&medium, &lights, &settings.method);
        Ok(Scene {
            camera,
            medium,
            lights,
            planes,
            spheres,
            bvh,
            albedo,
            settings,
            light_shadows,
            prepared,
        })
    }

    /// The nearest surface hit in `(t_min, t_max)`.
    pub fn intersect(&self, o: Vec3, d: Vec3, t_min: f64, t_max: f64) -> Option<Hit> {
        let mut best: Option<Hit> = None;
        let mut t_max = t_max;
        for p in &self.planes {
            if let Some(t) = shapes::intersect_plane(o, d, p.point, p.normal, t_min, t_max) {
                t_max = t;
                best = Some(Hit {
                    t,
                    normal: p.normal,
                    object: p.object,
                });
            }
        }
        for s in &self.spheres {
            if let Some(t) = shapes::intersect_sphere(o, d, s.center, s.radius, t_min, t_max) {
                t_max = t;
                let n = math::scale(math::sub(math::add(o, math::scale(d, t)), s.center), 1.0 / s.radius);
                best = Some(Hit {
                    t,
                    normal: n,
                    object: s.object,
                });
            }
        }
        if let Some((t, k)) = self.bvh.intersect(o, d, t_min, t_max) {
            let tri = &self.bvh.triangles[k as usize];
            let n = math::normalize(tri.normal()).unwrap_or([0.0, 1.0, 0.0]);
            best = Some(Hit {
                t,
                normal: n,
                object: tri.object,
            });
        }
        best
    }

    /// True when a surface blocks `(t_min, t_max)`.
    pub fn occluded(&self, o: Vec3, d: Vec3, t_min: f64, t_max: f64) -> bool {
        self.planes
            .iter()
            .any(|p| shapes::intersect_plane(o, d, p.point, p.normal, t_min, t_max).is_some())
            || self
                .spheres
                .iter()
                .any(|s| shapes::intersect_sphere(o, d, s.center, s.radius, t_min, t_max).is_some())
            || self.bvh.occluded(o, d, t_min, t_max)
    }

    /// `e^{-sigma_t r}` per channel (1 in vacuum, also for infinite `r`).
    fn transmittance(&self, r: f64) -> [f64; 3] {
        let s = self.medium.sigma_t();
        let f = |s: f64| if s == 0.0 { 1.0 } else { math::exp(-s * r) };
        [f(s[0]), f(s[1]), f(s[2])]
    }

    /// Direct light reflected towards `-d` at hit point `p` with unit normal `n`.
    pub fn surface_radiance(&self, p: Vec3, n: Vec3, d: Vec3, albedo: [f64; 3]) -> [f64; 3] {
        let n = if math::dot(n, d) > 0.0 { math::scale(n, -1.0) } else { n };
        let eps = 1e-7 * (1.0 + p[0].abs().max(p[1].abs()).max(p[2].abs()));
        let origin = math::add(p, math::scale(n, eps));
        let mut out = [0.0; 3];
        for (light, intensity) in &self.lights {
            let w = math::sub(light.position(), p);
            let r = math::norm(w);
            if !(r > 0.0) || intensity.iter().all(|&i| i == 0.0) {
                continue;
            }
            let wl = math::scale(w, 1.0 / r);
            let cos_n = math::dot(n, wl);
            if cos_n <= 0.0 {
                continue;
            }
            let profile = light.profile_towards(p);
            if profile == 0.0 {
                continue;
            }
            if self.occluded(origin, wl, 0.0, r - 2.0 * eps) {
                continue;
            }
            let tr = self.transmittance(r);
            let g = profile * cos_n / (r * r) / math::PI;
            for c in 0..3 {
                out[c] += albedo[c] * intensity[c] * g * tr[c];
            }
        }
        out
    }

    /// The radiance arriving at `o` along `-d` (unit `d`).
    pub fn trace(&self, o: Vec3, d: Vec3) -> Result<Sample, EvalError> {
        let hit = self.intersect(o, d, 0.0, f64::INFINITY);
        let t_hit = hit.map_or(f64::INFINITY, |h| h.t);
        let tr = self.transmittance(t_hit);
        let mut s = Sample::default();
        let l_surface = match hit {
            Some(h) => {
                let p = math::add(o, math::scale(d, h.t));
                self.surface_radiance(p, h.normal, d, self.albedo[h.object as usize])
            }
            None => self.settings.background,
        };
        for c in 0..3 {
            s.surface[c] = if l_surface[c] == 0.0 { 0.0 } else { tr[c] * l_surface[c] };
        }
        if self.medium.sigma_s().iter().all(|&x| x == 0.0) {
            return Ok(s);
        }
        let ray = Ray::new(o, d, 0.0, t_hit)?;
        for (k, (light, intensity)) in self.lights.iter().enumerate() {
            if intensity.iter().all(|&i| i == 0.0) || !cone::segment_may_be_lit(light, o, d, 0.0, t_hit) {
                continue;
            }
            self.add_light_airlight(k, &ray, o, d, &mut s)?;
        }
        Ok(s)
    }

    /// The mean over the pixel's stratified samples (see [`camera`]).
    pub fn pixel(&self, i: u32, j: u32) -> Result<Sample, EvalError> {
        let n = self.settings.samples_per_pixel.max(1);
        let mut acc = Sample::default();
        for k in 0..n {
            let (sx, sy) = sample_offset(k, n);
            let d = self.camera.direction(i, j, sx, sy);
            let s = self.trace(self.camera.position(), d)?;
            for c in 0..3 {
                acc.surface[c] += s.surface[c];
                acc.airlight[c] += s.airlight[c];
            }
            acc.diverged += s.diverged;
        }
        let w = 1.0 / n as f64;
        for c in 0..3 {
            acc.surface[c] *= w;
            acc.airlight[c] *= w;
        }
        Ok(acc)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eval::airlight_rgb;
    use crate::light::Profile;
    use crate::phase::Phase;

    fn base(objects: Vec<Object>, sigma_t: f64) -> Scene {
        let camera = Camera::new([0.0, 1.0, -5.0], [0.0, 1.0, 0.0], [0.0, 1.0, 0.0], 60.0, 8, 6).unwrap();
        let medium = MediumRgb::grey(0.5 * sigma_t, sigma_t, Phase::Isotropic).unwrap();
        let light = Light::point([0.0, 3.0, 0.0]).unwrap();
        Scene::new(
            camera,
            medium,
            alloc::vec![(light, [10.0; 3])],
            objects,
            RenderSettings::default(),
        )
        .unwrap()
    }

    #[test]
    fn lambertian_floor_in_vacuum_matches_the_formula() {
        let floor = Object {
            shape: Shape::Plane {
                point: [0.0; 3],
                normal: [0.0, 1.0, 0.0],
            },
            albedo: [0.5; 3],
        };
        let s = base(alloc::vec![floor], 0.0);
        // Straight down from above the floor, right under the light.
        let r = s.trace([0.0, 2.0, 0.0], [0.0, -1.0, 0.0]).unwrap();
        let want = 0.5 / math::PI * 10.0 / 9.0;
        assert!((r.surface[0] - want).abs() < 1e-14 * want, "{r:?}");
        assert_eq!(r.airlight, [0.0; 3]);
    }

    #[test]
    fn occluder_casts_a_shadow() {
        let floor = Object {
            shape: Shape::Plane {
                point: [0.0; 3],
                normal: [0.0, 1.0, 0.0],
            },
            albedo: [0.5; 3],
        };
        let ball = Object {
            shape: Shape::Sphere {
                center: [0.0, 1.5, 0.0],
                radius: 0.5,
            },
            albedo: [0.5; 3],
        };
        let s = base(alloc::vec![floor, ball], 0.0);
        let r = s.trace([1e-3, 0.5, 0.0], [0.0, -1.0, 0.0]).unwrap();
        assert_eq!(r.surface, [0.0; 3]);
    }

    #[test]
    fn box_and_sphere_hits_have_outward_normals() {
        let b = Object {
            shape: Shape::Triangles(box_triangles([-1.0; 3], [1.0; 3], &Transform::default()).to_vec()),
            albedo: [1.0; 3],
        };
        let s = base(alloc::vec![b], 0.1);
        let h = s
            .intersect([0.3, 0.2, -5.0], [0.0, 0.0, 1.0], 0.0, f64::INFINITY)
            .unwrap();
        assert!((h.t - 4.0).abs() < 1e-14 && h.normal[2] < -0.99, "{h:?}");
    }

    #[test]
    fn airlight_of_a_missed_hit_is_the_unbounded_integral() {
        let s = base(Vec::new(), 0.1);
        let d = s.camera.direction(3, 2, 0.5, 0.5);
        let got = s.trace(s.camera.position(), d).unwrap();
        let ray = Ray::new(s.camera.position(), d, 0.0, f64::INFINITY).unwrap();
        let want = airlight_rgb(&ray, &s.medium, &s.lights[0].0, [10.0; 3], &Method::Reference).unwrap();
        assert!((got.airlight[0] - want[0]).abs() <= 1e-3 * want[0]);
        assert_eq!(got.surface, [0.0; 3]);
    }

    #[test]
    fn spot_behind_the_camera_costs_nothing() {
        let mut s = base(Vec::new(), 0.1);
        s.lights = alloc::vec![(
            Light::spot([0.0, 1.0, -6.0], [0.0, 0.0, -1.0], Profile::cone(10.0, 20.0).unwrap()).unwrap(),
            [5.0; 3]
        )];
        let p = s.pixel(4, 3).unwrap();
        assert_eq!(p.radiance(), [0.0; 3]);
    }

    #[test]
    fn bad_objects_name_the_field() {
        let f = |shape: Shape, albedo: [f64; 3]| validate_object(&Object { shape, albedo }).unwrap_err().field;
        assert_eq!(
            f(
                Shape::Sphere {
                    center: [0.0; 3],
                    radius: -1.0
                },
                [0.5; 3]
            ),
            "radius"
        );
        assert_eq!(
            f(
                Shape::Plane {
                    point: [0.0; 3],
                    normal: [0.0; 3]
                },
                [0.5; 3]
            ),
            "normal"
        );
        assert_eq!(
            f(
                Shape::Sphere {
                    center: [0.0; 3],
                    radius: 1.0
                },
                [1.5, 0.0, 0.0]
            ),
            "albedo"
        );
    }
}
