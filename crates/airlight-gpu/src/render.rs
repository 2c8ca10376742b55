//! Scene rendering on the GPU (conventions.md section 6): one submission per
//! frame, two passes on the device, one read-back at the end.
//!
//! 1. **Render pass** (`render_main`, `render_entry.wgsl`, `intersect.wgsl`,
//!    f32): one invocation per camera sample (the CPU renderer's pixel
//!    centres and stratified offsets, [`airlight_core::scene::sample_offset`])
//!    intersects the planes, spheres and the triangles' BVH (fixed stack),
//!    shades the Lambertian surface with one shadow ray per light and writes
//!    `(e^{-sigma_t t_hit} L_surface, t_hit)`.
//! 2. **Air-light pass** (`segment_main`, `segment_entry.wgsl`): per sample
//!    the same camera ray and its segment `[0, t_hit]`, per light and medium
//!    channel the f32 ray-light frame relative to the light (`frame.wgsl`,
//!    error bound in docs/gpu.md) and the air-light of the scene's variant
//!    (the medium's phase function and only the profiles the scene uses;
//!    closed form for an isotropic medium lit by point lights), added to the
//!    sample. A cone that misses the segment costs its kink test and nothing
//!    else (every piece dark).
//!
//! The host packs the scene (O(objects + lights): camera, lights relative to
//! the camera in f64 then f32, medium) and averages the samples of each pixel
//! after the read-back. The f64 planning of eval queries stays in
//! [`crate::eval`].

use std::collections::BTreeMap;
use std::time::Instant;

use airlight_core::scene::{sample_offset, Scene};
use airlight_core::{Method, Profile};

use crate::device::{pipeline, run_frame, Gpu};
use crate::error::GpuError;
use crate::shader::{self, profile_params, Entry, PhaseKind, SeriesParams, Variant};

/// A rendered image: linear RGB radiance, row-major, top row first.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Image {
    pub width: usize,
    pub height: usize,
    pub pixels: Vec<[f32; 3]>,
}

/// Options of a GPU render (the scene's `[render]` settings are used
/// otherwise).
#[derive(Clone, Copy, Debug)]
pub struct RenderOptions {
    /// Relative tolerance of the air-light (default: the scene method's
    /// tolerance, 1e-4 for a method without one). f32 bounds it to about 1e-6.
    pub tolerance: Option<f64>,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions { tolerance: None }
    }
}

/// What a render did, besides the image.
#[derive(Clone, Copy, Debug, Default)]
pub struct RenderStats {
    /// Camera samples that passed exactly through a light (that light's
    /// air-light left out, as on the CPU); the device frame leaves such a
    /// light out of a sample without counting it, so this is 0.
    pub diverged: u64,
    /// (sample, light, medium channel) segments the air-light pass looped
    /// over, and channels answered on the host (0: the frame is on the device).
    pub gpu_jobs: u64,
    pub host_jobs: u64,
    /// Seconds: the frame's submission (both passes, compilation included on
    /// the first call) with its read-back; host packing of the scene and
    /// averaging of the samples; 0 (kept for the eval-based layout of the
    /// statistics).
    pub shade_s: f64,
    pub build_s: f64,
    pub eval_s: f64,
}

/// A render's image and statistics.
#[derive(Clone, Debug)]
pub struct Rendered {
    pub image: Image,
    pub stats: RenderStats,
}

/// The tolerance a scene's method asks for.
pub fn scene_tolerance(m: &Method) -> f64 {
    m.tolerance()
        .unwrap_or(airlight_core::scene::RenderSettings::DEFAULT_TOLERANCE)
}

/// The GPU path has no tabulated (IES) profile yet: such a scene is refused
/// before any device work (`GpuError::Input`, naming the light).
pub fn check_profiles(scene: &Scene) -> Result<(), GpuError> {
    for (k, (l, _)) in scene.lights.iter().enumerate() {
        if let Profile::Tabulated(_) = l.profile() {
            return Err(GpuError::Input(format!(
                "light {k}: the GPU backend does not support the tabulated (ies) profile yet; use the CPU backend"
            )));
        }
    }
    Ok(())
}

/// The eval variant of a scene: its phase function and the profiles present.
pub fn scene_variant(scene: &Scene, tolerance: f64) -> Variant {
    let (phase, _) = PhaseKind::of(&scene.medium.phase());
    let mut cos_power = false;
    let mut cone = false;
    for (l, _) in &scene.lights {
        match l.profile() {
            Profile::Uniform => {}
            Profile::CosPower { .. } => cos_power = true,
            Profile::Cone { .. } => cone = true,
            // refused by `check_profiles` before any variant is built
            Profile::Tabulated(_) => {}
        }
    }
    Variant {
        entry: Entry::Eval,
        phase,
        cos_power,
        cone,
        series: SeriesParams::for_tolerance(tolerance),
    }
}

/// Mirrors `render_entry.wgsl`'s `Params` (std140-compatible: vec4s only).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, bytemuck::Pod, bytemuck::Zeroable)]
struct Params {
    cam_pos: [f32; 4],
    cam_fwd: [f32; 4],
    cam_right: [f32; 4],
    cam_up: [f32; 4],
    sigma_t: [f32; 4],
    background: [f32; 4],
    counts: [u32; 4],
    counts2: [u32; 4],
    offs: [u32; 4],
    offs2: [u32; 4],
}

/// Relative size of the shadow rays' offset from the surface (f32: the CPU
/// renderer's 1e-7 is below the rounding of a hit point).
pub const SHADOW_EPS: f32 = 1e-5;

fn v4(v: [f64; 3], w: f32) -> [f32; 4] {
    [v[0] as f32, v[1] as f32, v[2] as f32, w]
}

/// The packed scene buffer and its parameters (layout: intersect.wgsl).
fn pack(scene: &Scene) -> (Vec<[f32; 4]>, Params) {
    let mut buf: Vec<[f32; 4]> = Vec::new();
    let mut p = Params::default();
    let c = &scene.camera;
    p.cam_pos = v4(c.position(), c.tan_half() as f32);
    p.cam_fwd = v4(c.forward(), 0.0);
    p.cam_right = v4(c.right(), 0.0);
    p.cam_up = v4(c.up(), 0.0);
    p.sigma_t = v4(scene.medium.sigma_t(), SHADOW_EPS);
    p.background = v4(scene.settings.background, 0.0);
    let spp = scene.settings.samples_per_pixel.max(1);
    p.counts = [
        scene.planes.len() as u32,
        scene.spheres.len() as u32,
        scene.bvh.nodes.len() as u32,
        scene.bvh.triangles.len() as u32,
    ];
    p.counts2 = [scene.lights.len() as u32, spp, c.width(), c.height()];
    p.offs[0] = buf.len() as u32;
    for pl in &scene.planes {
        buf.push(v4(pl.point, pl.object as f32));
        buf.push(v4(pl.normal, 0.0));
    }
    p.offs[1] = buf.len() as u32;
    for s in &scene.spheres {
        buf.push(v4(s.center, s.radius as f32));
        buf.push([s.object as f32, 0.0, 0.0, 0.0]);
    }
    p.offs[2] = buf.len() as u32;
    for n in &scene.bvh.nodes {
        buf.push(v4(n.bounds.min, n.left_first as f32));
        buf.push(v4(n.bounds.max, n.count as f32));
    }
    p.offs[3] = buf.len() as u32;
    for t in &scene.bvh.triangles {
        buf.push(v4(t.v0, t.object as f32));
        buf.push(v4(t.e1, 0.0));
        buf.push(v4(t.e2, 0.0));
    }
    p.offs2[0] = buf.len() as u32;
    for (l, i) in &scene.lights {
        let (kind, p0, p1) = match l.profile() {
            Profile::Uniform => (0.0, 0.0, 0.0),
            Profile::CosPower { exponent } => (1.0, exponent as f32, 0.0),
            Profile::Cone(c) => (2.0, c.omc_inner() as f32, c.omc_outer() as f32),
            // refused by `check_profiles` before packing
            Profile::Tabulated(_) => (0.0, 0.0, 0.0),
        };
        buf.push(v4(l.position(), kind));
        buf.push(v4(l.axis(), p0));
        buf.push(v4(*i, p1));
    }
    p.offs2[1] = buf.len() as u32;
    for a in &scene.albedo {
        buf.push(v4(*a, 0.0));
    }
    p.offs2[2] = buf.len() as u32;
    for s in 0..spp {
        let (sx, sy) = sample_offset(s, spp);
        buf.push([sx as f32, sy as f32, 0.0, 0.0]);
    }
    (buf, p)
}

/// The per-light constants of the air-light pass (segment_entry.wgsl):
/// medium (sigma_s with the grey flag, sigma_t, phase parameters), then per
/// light its position relative to the camera (formed in f64), kind, axis,
/// profile parameters (the cone in `1 - cos` form) and intensity.
fn pack_segment(scene: &Scene) -> Vec<[f32; 4]> {
    let m = &scene.medium;
    let mut out = vec![
        v4(m.sigma_s(), if m.is_grey() { 1.0 } else { 0.0 }),
        v4(m.sigma_t(), 0.0),
        PhaseKind::of(&m.phase()).1,
    ];
    let o = scene.camera.position();
    for (l, i) in &scene.lights {
        let (kind, prof) = profile_params(&l.profile());
        let q = [l.position()[0] - o[0], l.position()[1] - o[1], l.position()[2] - o[2]];
        out.push(v4(q, kind as f32));
        out.push(v4(l.axis(), 0.0));
        out.push(prof);
        out.push(v4(*i, 0.0));
    }
    out
}

/// Compiled pipelines (the render pass and the air-light pass of each scene
/// variant), reused across frames and scenes on one device.
#[derive(Default)]
pub struct Renderer {
    frames: BTreeMap<Variant, (wgpu::ComputePipeline, wgpu::ComputePipeline)>,
}

impl Renderer {
    pub fn new() -> Self {
        Self::default()
    }

    /// Renders `scene` on `device`: each pixel is the mean over its
    /// samples of the surface term and the air-light summed over the lights.
    pub fn render(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        opts: &RenderOptions,
    ) -> Result<Rendered, GpuError> {
        check_profiles(scene)?;
        let mut stats = RenderStats::default();
        let tol = opts
            .tolerance
            .unwrap_or_else(|| scene_tolerance(&scene.settings.method));
        airlight_core::check_tolerance("tolerance", tol).map_err(|e| GpuError::Input(e.to_string()))?;
        let cam = &scene.camera;
        let (w, h) = (cam.width() as usize, cam.height() as usize);
        let spp = scene.settings.samples_per_pixel.max(1) as usize;
        let n_samples = w * h * spp;
        let variant = scene_variant(scene, tol);
        if !self.frames.contains_key(&variant) {
            let src = shader::frame_source(variant)?;
            let shade = pipeline(device, &src, "render_main", "airlight render")?;
            let seg = pipeline(device, &src, "segment_main", "airlight air-light")?;
            self.frames.insert(variant, (shade, seg));
        }
        let (shade, seg) = &self.frames[&variant];
        let tb = Instant::now();
        let (buf, params) = pack(scene);
        let lights = pack_segment(scene);
        let air = scene.medium.sigma_s().iter().any(|&x| x != 0.0) && !scene.lights.is_empty();
        stats.build_s = tb.elapsed().as_secs_f64();
        let t0 = Instant::now();
        let out = run_frame(
            device,
            queue,
            shade,
            air.then_some(seg),
            bytemuck::cast_slice(&buf),
            bytemuck::bytes_of(&params),
            bytemuck::cast_slice(&lights),
            n_samples,
        )?;
        stats.shade_s = t0.elapsed().as_secs_f64();
        if air {
            let nch = if scene.medium.is_grey() { 1 } else { 3 };
            stats.gpu_jobs = (n_samples * scene.lights.len() * nch) as u64;
        }
        let tb = Instant::now();
        let samples: &[[f32; 4]] = bytemuck::cast_slice(&out);
        let inv_spp = 1.0 / spp as f64;
        let pixels = (0..w * h)
            .map(|px| {
                let mut a = [0.0f64; 3];
                for s in &samples[px * spp..(px + 1) * spp] {
                    for c in 0..3 {
                        a[c] += s[c] as f64 * inv_spp;
                    }
                }
                [a[0] as f32, a[1] as f32, a[2] as f32]
            })
            .collect();
        stats.build_s += tb.elapsed().as_secs_f64();
        Ok(Rendered {
            image: Image {
                width: w,
                height: h,
                pixels,
            },
            stats,
        })
    }
}

/// Renders `scene` on a caller's device (an application with its own wgpu
/// device and queue). Pipelines are compiled for this call; keep a
/// [`Renderer`] to reuse them across frames.
pub fn render_with_device(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    scene: &Scene,
    opts: &RenderOptions,
) -> Result<Image, GpuError> {
    Ok(Renderer::new().render(device, queue, scene, opts)?.image)
}

/// Renders `scene` on a device of the crate's choosing: the image and the
/// adapter's name. `Err(GpuError::NoAdapter)` when there is no GPU.
pub fn render(scene: &Scene, opts: &RenderOptions) -> Result<(Image, String), GpuError> {
    check_profiles(scene)?;
    let gpu = Gpu::new()?;
    let img = render_with_device(&gpu.device, &gpu.queue, scene, opts)?;
    Ok((img, gpu.adapter_name))
}

/// What `airlight render --backend gpu` calls: the scene as the CLI built it
/// (overrides applied), the image, the number of camera samples that met a
/// light, the adapter's name and the seconds spent (device setup excluded).
pub fn render_scene_for_cli(scene: &Scene) -> Result<CliRender, GpuError> {
    check_profiles(scene)?;
    let gpu = Gpu::new()?;
    let t = Instant::now();
    let r = Renderer::new().render(&gpu.device, &gpu.queue, scene, &RenderOptions::default())?;
    Ok(CliRender {
        width: r.image.width,
        height: r.image.height,
        pixels: r.image.pixels,
        diverged: r.stats.diverged,
        adapter_name: gpu.adapter_name,
        seconds: t.elapsed().as_secs_f64(),
    })
}

/// The result of [`render_scene_for_cli`] (fields match the CLI's
/// `output::Image`: width, height, row-major RGB pixels, top row first).
#[derive(Clone, Debug)]
pub struct CliRender {
    pub width: usize,
    pub height: usize,
    pub pixels: Vec<[f32; 3]>,
    pub diverged: u64,
    pub adapter_name: String,
    pub seconds: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn render_pass_validates() {
        let src = shader::render_source().unwrap();
        shader::validate(&src).unwrap();
        assert!(!src.contains("module airlight"));
    }

    #[test]
    fn params_layout_is_vec4_aligned() {
        assert_eq!(std::mem::size_of::<Params>(), 10 * 16);
    }
}
