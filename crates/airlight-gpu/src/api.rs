//! The air-light as a WGSL library for a renderer of one's own: the
//! per-ray entry `airlight_segment` (src/shaders/airlight_api.wgsl), its
//! two input structs, and the host-side packing of those structs.
//!
//! ```wgsl
//! struct AirlightLight  { to_light: vec4f, axis: vec4f, profile: vec4f, intensity: vec4f }
//! struct AirlightMedium { sigma_s: vec4f, sigma_t: vec4f, phase: vec4f }
//! fn airlight_segment(dir: vec3f, t_min: f32, t_max: f32,
//!                     light: AirlightLight, medium: AirlightMedium) -> vec3f
//! ```
//!
//! returns the single-scattered RGB radiance that reaches the ray's origin
//! from the segment `[t_min, t_max]` (`t_max < 0`: unbounded) of the ray
//! along `dir`, lit by one light, with no visibility term (sum it over the
//! lit intervals for volumetric shadows): `e^{-sigma_t t_min}` times the
//! eval contract's `L_m`, which arrives at `p(t_min)` (conventions.md
//! section 1). It is the function the crate's own renderer calls per camera
//! sample, light and lit piece (segment_entry.wgsl).
//!
//! [`library`] composes the WGSL a shader needs for one medium phase family,
//! a set of light profiles and a tolerance, the way Bevy's shader imports
//! bring in its fog functions: no bindings and no entry points, so the
//! user's shader text goes after it in one module. [`AirlightLight::new`]
//! and [`AirlightMedium::new`] pack the structs (16-byte aligned `vec4f`s:
//! the same layout in a storage buffer, a uniform buffer or an array).
//! The library's other names (`airlight`, `frame_job`, `Job`, `S`, and the
//! functions of the modules it lists) are not namespaced: a user shader must
//! not define them again; naga reports a redefinition when composing.
//!
//! The accuracy is the renderer's (docs/gpu.md): the series are planned for
//! the tolerance given to [`library`] (f32 bounds it to about 1e-6), and the
//! frame is exact for the f32 inputs, so the light's offset from the ray's
//! origin, `l - o`, is best formed on the host in f64 (which
//! [`AirlightLight::new`] does).
//!
//! ```
//! use airlight_core::{Light, MediumRgb, Phase, Profile};
//! let medium = MediumRgb::new([0.04; 3], [0.05; 3], Phase::HenyeyGreenstein { g: 0.6 }).unwrap();
//! let spot = Light::spot([0.0, 4.0, 0.0], [0.0, -1.0, 0.0], Profile::cone(20.0, 30.0).unwrap()).unwrap();
//! let lib = airlight_gpu::api::library(&medium, &[spot], 1e-3).unwrap();
//! assert!(lib.contains("fn airlight_segment("));
//! // a user's kernel after it, validated as one module
//! let user = format!("{lib}\n@compute @workgroup_size(1) fn main() {{
//!     let m = AirlightMedium(vec4f(0.04), vec4f(0.05), vec4f(0.6, 0.0, 0.0, 0.0));
//!     let l = AirlightLight(vec4f(0.0, 4.0, 5.0, 2.0), vec4f(0.0, -1.0, 0.0, 0.0), vec4f(0.06, 0.13, 0.0, 0.0), vec4f(100.0));
//!     let _rgb = airlight_segment(vec3f(0.0, 0.0, 1.0), 0.0, 10.0, l, m);
//! }}");
//! airlight_gpu::shader::validate(&user).unwrap();
//! let packed = airlight_gpu::api::AirlightLight::new(&spot, [100.0; 3], [0.0, 0.0, -5.0]).unwrap();
//! assert_eq!(packed.to_light, [0.0, 4.0, 5.0, 2.0]);
//! ```

use airlight_core::{Light, MediumRgb, Profile};
use bytemuck::{Pod, Zeroable};

use crate::error::GpuError;
use crate::shader::{self, profile_params, Entry, PhaseKind, SeriesParams, Variant};

/// The WGSL library of `airlight_segment` for a medium of `medium`'s phase
/// family and lights of the profiles in `lights`, its series planned for
/// the relative `tolerance` (in (0, 1); below about 1e-6 f32 is the limit).
/// The library takes each light's and the medium's numbers at run time
/// ([`AirlightLight`], [`AirlightMedium`]): only the phase family and the
/// set of profile kinds are compiled in, so one library serves every light
/// of those kinds. `GpuError::Input` for a tabulated (IES) profile, which
/// the library does not take yet, or a bad tolerance.
pub fn library(medium: &MediumRgb, lights: &[Light], tolerance: f64) -> Result<String, GpuError> {
    airlight_core::check_tolerance("tolerance", tolerance).map_err(|e| GpuError::Input(e.to_string()))?;
    let (phase, _) = PhaseKind::of(&medium.phase());
    let (mut cos_power, mut cone) = (false, false);
    for (k, l) in lights.iter().enumerate() {
        match l.profile() {
            Profile::Uniform => {}
            Profile::CosPower { .. } => cos_power = true,
            Profile::Cone(_) => cone = true,
            Profile::Tabulated(_) => return Err(tabulated(k)),
        }
    }
    let v = Variant {
        entry: Entry::Eval,
        phase,
        cos_power,
        // the library takes any exponent at run time
        cos_power_int: false,
        cone,
        tabulated: false,
        series: SeriesParams::for_tolerance(tolerance),
    };
    let mut roots = vec!["airlight_api"];
    roots.extend(v.roots().into_iter().filter(|r| *r != "eval_entry"));
    shader::compose(&roots, &v.header())
}

fn tabulated(k: usize) -> GpuError {
    GpuError::Input(format!(
        "light {k}: the WGSL library does not take the tabulated (ies) profile yet"
    ))
}

/// `AirlightLight` of airlight_api.wgsl: one light as `airlight_segment`
/// takes it.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct AirlightLight {
    /// xyz: the light's position minus the ray's origin; w: the profile's
    /// kind ([`shader::LIGHT_POINT`], [`shader::LIGHT_COS_POWER`],
    /// [`shader::LIGHT_CONE`]).
    pub to_light: [f32; 4],
    /// xyz: the spot's unit axis.
    pub axis: [f32; 4],
    /// The profile's constants ([`shader::profile_params`]).
    pub profile: [f32; 4],
    /// xyz: RGB radiant intensity on the axis, W/sr.
    pub intensity: [f32; 4],
}

impl AirlightLight {
    /// `light` with RGB `intensity` (W/sr), seen from rays that start at
    /// `origin` (the offset formed in f64, then rounded once).
    pub fn new(light: &Light, intensity: [f64; 3], origin: [f64; 3]) -> Result<AirlightLight, GpuError> {
        if let Profile::Tabulated(_) = light.profile() {
            return Err(tabulated(0));
        }
        let (kind, profile) = profile_params(&light.profile());
        let p = light.position();
        let a = light.axis();
        let f = |x: f64| x as f32;
        Ok(AirlightLight {
            to_light: [
                f(p[0] - origin[0]),
                f(p[1] - origin[1]),
                f(p[2] - origin[2]),
                kind as f32,
            ],
            axis: [f(a[0]), f(a[1]), f(a[2]), 0.0],
            profile,
            intensity: [f(intensity[0]), f(intensity[1]), f(intensity[2]), 0.0],
        })
    }
}

/// `AirlightMedium` of airlight_api.wgsl: the medium as `airlight_segment`
/// takes it.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct AirlightMedium {
    /// xyz: RGB scattering coefficient, 1/m.
    pub sigma_s: [f32; 4],
    /// xyz: RGB extinction coefficient, 1/m.
    pub sigma_t: [f32; 4],
    /// The phase function's parameters ([`PhaseKind::of`]); its family must
    /// be the one the [`library`] was composed for (a Schlick medium's family
    /// depends on `|k|`: [`PhaseKind::SchlickMild`] up to
    /// [`crate::shader::SCHLICK_CLOSED_MAX_K`], whose library with point
    /// lights only is the closed form, exact for those `k` only).
    pub phase: [f32; 4],
}

impl AirlightMedium {
    /// `medium`, packed.
    pub fn new(medium: &MediumRgb) -> AirlightMedium {
        let (s, t) = (medium.sigma_s(), medium.sigma_t());
        let f = |x: f64| x as f32;
        AirlightMedium {
            sigma_s: [f(s[0]), f(s[1]), f(s[2]), 0.0],
            sigma_t: [f(t[0]), f(t[1]), f(t[2]), 0.0],
            phase: PhaseKind::of(&medium.phase()).1,
        }
    }
}
