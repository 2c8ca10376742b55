//! Scene rendering on the GPU (conventions.md section 6), in two passes:
//!
//! 1. **Render pass** (`render_entry.wgsl`, `intersect.wgsl`, f32): one
//!    invocation per camera sample (the CPU renderer's pixel centres and
//!    stratified offsets, [`airlight_core::scene::sample_offset`]) intersects
//!    the planes, spheres and the triangles' BVH (fixed stack), shades the
//!    Lambertian surface with one shadow ray per light and writes
//!    `(e^{-sigma_t t_hit} L_surface, t_hit)`.
//! 2. **Air-light**: the host reads `t_hit` back and builds, per (sample,
//!    light, medium channel), the eval kernel's [`Job`] in f64 exactly as the
//!    batch evaluator does ([`crate::eval::plan`]: foot of the perpendicular,
//!    `h`, `d_c` without cancellation; lights on the ray's line and empty
//!    segments on the host), skipping the lights whose cone misses the
//!    segment ([`airlight_core::scene::cone::segment_may_be_lit`], as the CPU
//!    renderer does). The jobs run through **one** eval variant specialised
//!    to the scene: the medium's phase function and only the light profiles
//!    the scene uses (closed form for an isotropic medium lit by point lights).
//!
//! Why the jobs are built on the host: the frame needs f64 to keep its
//! digits for grazing rays and rays passing near a light (the eval tests
//! depend on it), and on lavapipe the "GPU" shares memory and cores with the
//! host, so the read-back costs nothing. On a discrete GPU an f32 frame
//! builder in WGSL would remove the round trip (see docs/gpu.md).

use std::time::Instant;

use airlight_core::scene::{cone, sample_offset, Scene};
use airlight_core::{EvalError, Method, Profile, Ray};

use crate::device::{groups_for, pipeline, run_compute, Gpu};
use crate::error::GpuError;
use crate::eval::{plan, Evaluator, Job, Planned};
use crate::shader::{self, Entry, PhaseKind, SeriesParams, Variant};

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
    /// Most eval jobs per dispatch (bounds the job buffer: 64 bytes a job).
    pub max_jobs_per_dispatch: usize,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            tolerance: None,
            max_jobs_per_dispatch: 1 << 20,
        }
    }
}

/// What a render did, besides the image.
#[derive(Clone, Copy, Debug, Default)]
pub struct RenderStats {
    /// Camera samples that passed exactly through a light (that light's
    /// air-light left out, as on the CPU).
    pub diverged: u64,
    /// Eval jobs run on the GPU, and channels answered on the host.
    pub gpu_jobs: u64,
    pub host_jobs: u64,
    /// Seconds: render pass (dispatch + read-back), job building on the
    /// host, eval dispatches (compilation included on the first call).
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

/// Compiled pipelines (the render pass and the eval variants), reused
/// across frames and scenes on one device.
#[derive(Default)]
pub struct Renderer {
    shade: Option<wgpu::ComputePipeline>,
    eval: Evaluator,
}

/// Which channels of a pixel an eval job answers.
#[derive(Clone, Copy)]
struct Slot {
    pixel: u32,
    light: u16,
    /// 0..3: that channel; 3: all three (grey medium).
    chan: u8,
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
        let mut stats = RenderStats::default();
        let tol = opts
            .tolerance
            .unwrap_or_else(|| scene_tolerance(&scene.settings.method));
        airlight_core::check_tolerance("tolerance", tol).map_err(|e| GpuError::Input(e.to_string()))?;
        if scene.lights.len() > u16::MAX as usize {
            return Err(GpuError::Input("too many lights for the GPU path".into()));
        }
        let cam = &scene.camera;
        let (w, h) = (cam.width() as usize, cam.height() as usize);
        let spp = scene.settings.samples_per_pixel.max(1) as usize;
        let n_samples = w * h * spp;

        // pass 1: intersection and surfaces
        let t0 = Instant::now();
        if self.shade.is_none() {
            let src = shader::render_source()?;
            self.shade = Some(pipeline(device, &src, "render_main", "airlight render")?);
        }
        let (buf, params) = pack(scene);
        let out = run_compute(
            device,
            queue,
            self.shade.as_ref().unwrap(),
            &[bytemuck::cast_slice(&buf)],
            Some(bytemuck::bytes_of(&params)),
            (n_samples * 16) as u64,
            groups_for(n_samples),
        )?;
        let shaded: &[[f32; 4]] = bytemuck::cast_slice(&out);
        stats.shade_s = t0.elapsed().as_secs_f64();

        let inv_spp = 1.0 / spp as f64;
        let mut acc = vec![[0.0f64; 3]; w * h];
        for (k, s) in shaded.iter().enumerate() {
            let a = &mut acc[k / spp];
            for c in 0..3 {
                a[c] += s[c] as f64 * inv_spp;
            }
        }

        // pass 2: the air-light of each camera segment per light
        let medium = &scene.medium;
        if medium.sigma_s().iter().any(|&x| x != 0.0) && !scene.lights.is_empty() {
            let variant = scene_variant(scene, tol);
            let grey = medium.is_grey();
            let channels: Vec<_> = (0..3).map(|c| medium.channel(c)).collect();
            let offsets: Vec<(f64, f64)> = (0..spp as u32).map(|s| sample_offset(s, spp as u32)).collect();
            let cap = opts.max_jobs_per_dispatch.max(1);
            let mut jobs: Vec<Job> = Vec::with_capacity(cap.min(n_samples * 4));
            let mut slots: Vec<Slot> = Vec::with_capacity(jobs.capacity());
            let o = cam.position();
            let mut flush = |jobs: &mut Vec<Job>,
                             slots: &mut Vec<Slot>,
                             acc: &mut Vec<[f64; 3]>,
                             stats: &mut RenderStats|
             -> Result<(), GpuError> {
                if jobs.is_empty() {
                    return Ok(());
                }
                let t = Instant::now();
                let unit = self.eval.execute(device, queue, variant, jobs)?;
                stats.eval_s += t.elapsed().as_secs_f64();
                stats.gpu_jobs += jobs.len() as u64;
                for (u, s) in unit.iter().zip(slots.iter()) {
                    let inten = &scene.lights[s.light as usize].1;
                    let a = &mut acc[s.pixel as usize];
                    let u = *u as f64 * inv_spp;
                    if s.chan == 3 {
                        for c in 0..3 {
                            a[c] += u * inten[c];
                        }
                    } else {
                        a[s.chan as usize] += u * inten[s.chan as usize];
                    }
                }
                jobs.clear();
                slots.clear();
                Ok(())
            };
            let mut tb = Instant::now();
            for (k, s) in shaded.iter().enumerate() {
                let px = k / spp;
                let (i, j) = ((px % w) as u32, (px / w) as u32);
                let (sx, sy) = offsets[k % spp];
                let d = cam.direction(i, j, sx, sy);
                let t_hit = if s[3] < 0.0 { f64::INFINITY } else { s[3] as f64 };
                let ray = Ray::new(o, d, 0.0, t_hit).map_err(|e| GpuError::Input(format!("pixel ({i}, {j}): {e}")))?;
                for (li, (light, inten)) in scene.lights.iter().enumerate() {
                    if inten.iter().all(|&x| x == 0.0) || !cone::segment_may_be_lit(light, o, d, 0.0, t_hit) {
                        continue;
                    }
                    let nch = if grey { 1 } else { 3 };
                    for c in 0..nch {
                        if !grey && inten[c] == 0.0 {
                            continue;
                        }
                        match plan(&ray, &channels[c], light, tol) {
                            Ok(Planned::Host(v)) => {
                                stats.host_jobs += 1;
                                let a = &mut acc[px];
                                if grey {
                                    for cc in 0..3 {
                                        a[cc] += v * inten[cc] * inv_spp;
                                    }
                                } else {
                                    a[c] += v * inten[c] * inv_spp;
                                }
                            }
                            Ok(Planned::Gpu(_, job)) => {
                                jobs.push(job);
                                slots.push(Slot {
                                    pixel: px as u32,
                                    light: li as u16,
                                    chan: if grey { 3 } else { c as u8 },
                                });
                            }
                            Err(EvalError::LightOnSegment) => {
                                stats.diverged += 1;
                                break;
                            }
                            Err(e) => return Err(GpuError::Input(format!("pixel ({i}, {j}): {e}"))),
                        }
                    }
                }
                if jobs.len() + 3 * scene.lights.len() > cap {
                    stats.build_s += tb.elapsed().as_secs_f64();
                    flush(&mut jobs, &mut slots, &mut acc, &mut stats)?;
                    tb = Instant::now();
                }
            }
            stats.build_s += tb.elapsed().as_secs_f64();
            flush(&mut jobs, &mut slots, &mut acc, &mut stats)?;
        }
        let pixels = acc.iter().map(|a| [a[0] as f32, a[1] as f32, a[2] as f32]).collect();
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
    let gpu = Gpu::new()?;
    let img = render_with_device(&gpu.device, &gpu.queue, scene, opts)?;
    Ok((img, gpu.adapter_name))
}

/// What `airlight render --backend gpu` calls: the scene as the CLI built it
/// (overrides applied), the image, the number of camera samples that met a
/// light, the adapter's name and the seconds spent (device setup excluded).
pub fn render_scene_for_cli(scene: &Scene) -> Result<CliRender, GpuError> {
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
