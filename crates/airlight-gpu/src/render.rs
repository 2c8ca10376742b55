//! Scene rendering on the GPU (conventions.md section 6): [`Renderer`] keeps
//! pipelines, buffers, the frame's storage texture and bind groups across
//! frames; [`Renderer::render_frame`] uploads the per-frame constants and
//! submits three passes in one compute pass; [`Renderer::read_back`] is a
//! separate call.
//!
//! 1. **Render pass** (`render_main`, `render_entry.wgsl`, `intersect.wgsl`,
//!    f32): one invocation per camera sample (the CPU renderer's pixel
//!    centres and stratified offsets, [`airlight_core::scene::sample_offset`])
//!    intersects the planes, spheres and the triangles' BVH (stackless, by escape links),
//!    shades the Lambertian surface with one shadow ray per light that
//!    reaches the point (gathered first, eight at a time) and writes
//!    `(e^{-sigma_t t_hit} L_surface, t_hit)`.
//! 2. **Air-light pass** (`segment_main`, `segment_entry.wgsl`): per sample
//!    the same camera ray and its segment `[0, t_hit]`, per light and medium
//!    channel the f32 ray-light frame relative to the light (`frame.wgsl`,
//!    error bound in docs/gpu.md) and the air-light of the scene's variant
//!    (the medium's phase function and only the profiles the scene uses;
//!    closed form for an isotropic or Rayleigh medium lit by point lights), added to the
//!    sample. A cone that misses the segment costs its cull test
//!    (`segment_may_be_lit`) and nothing else.
//! 3. **Resolve pass** (`resolve_main`, `resolve_entry.wgsl`): per pixel the
//!    mean of its samples into the rgba32float texture.
//!
//! **Bands.** The per-sample buffer holds `(w spp)` samples a row, 16 bytes
//! each; where the frame's samples exceed one storage binding (the device's
//! `max_storage_buffer_binding_size` or `max_buffer_size`: 1920x1080 at more
//! than 4 spp under WebGPU's default 128 MiB) the three passes run per band
//! of rows, in the same compute pass and submission, over one sample buffer
//! sized to a band: each band's dispatches read their first row and row count
//! from their own copy of the uniforms (bound at an aligned offset of one
//! buffer), and every sample is computed from its frame index exactly as
//! untiled, so a tiled image equals the untiled one bit for bit.
//! [`RenderOptions::band_rows`] caps a band's rows (tests, small devices).
//!
//! The host packs the scene once (O(objects + lights)) and per frame writes
//! the camera and the lights' positions relative to it (f64 then f32).
//! The f64 planning of eval queries stays in
//! [`crate::eval`].

use std::collections::{btree_map, BTreeMap};
use std::time::Instant;

use airlight_core::scene::{sample_offset, Camera, Scene};
use airlight_core::{Method, Profile};

use crate::device::{groups_for, pipeline, Gpu};
use crate::error::GpuError;
use crate::shader::{self, profile_params, BufferLayout, Entry, PhaseKind, SeriesParams, Variant};

/// A rendered image: linear RGB radiance, row-major, top row first.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Image {
    /// Pixels per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// `width * height` linear RGB radiances, row-major, top row first.
    pub pixels: Vec<[f32; 3]>,
}

/// Options of a GPU render (the scene's `[render]` settings are used
/// otherwise).
#[derive(Clone, Copy, Debug, Default)]
pub struct RenderOptions {
    /// Relative tolerance of the air-light (default: the scene method's
    /// tolerance, 1e-4 for a method without one). f32 bounds it to about 1e-6.
    pub tolerance: Option<f64>,
    /// The most rows of the image one band of dispatches covers (default:
    /// as many as fit the device's storage-binding and buffer limits, all
    /// of them for most frames); `Some(0)` is an error. The image does not
    /// depend on it.
    pub band_rows: Option<u32>,
    /// Form every camera ray's ray-light frame from the plain cross product
    /// `q x d` of the f32 ray, not from the sample's offset to the light's
    /// image (docs/gpu.md): the device frame before that remedy, for tests
    /// that measure what the offsets buy. Off by default.
    pub plain_frame: bool,
    /// Bind the scene and the lights' constants as storage buffers even
    /// where they fit uniform buffers (the layout before docs/gpu.md's fifth
    /// round; the image is the same, bit for bit): for tests and
    /// measurements. Off by default.
    pub storage_buffers: bool,
    /// The vec4s of one uniform page of the scene (a power of two; default:
    /// the device's `max_uniform_buffer_binding_size` / 16, at most 4096):
    /// for tests of a scene split over several pages.
    #[doc(hidden)]
    pub uniform_page: Option<u32>,
}

/// What a render did, besides the image.
#[derive(Clone, Copy, Debug, Default)]
pub struct RenderStats {
    /// Camera samples that passed exactly through a light (that light's
    /// air-light left out, as on the CPU); the device frame leaves such a
    /// light out of a sample without counting it, so this is 0.
    pub diverged: u64,
    /// (sample, light, medium channel) segments the air-light pass looped
    /// over.
    pub gpu_jobs: u64,
    /// Channels answered on the host (0: the frame is on the device).
    pub host_jobs: u64,
    /// Seconds: the frame's submission (both passes, compilation included on
    /// the first call) with its read-back.
    pub shade_s: f64,
    /// Seconds: host packing of the scene and averaging of the samples.
    pub build_s: f64,
    /// Seconds: 0 (kept for the eval-based layout of the statistics).
    pub eval_s: f64,
    /// Bands of rows the frame was dispatched in (1: untiled).
    pub bands: u32,
}

/// A render's image and statistics.
#[derive(Clone, Debug)]
pub struct Rendered {
    /// The image.
    pub image: Image,
    /// What producing it did.
    pub stats: RenderStats,
}

/// The tolerance a scene's method asks for.
pub fn scene_tolerance(m: &Method) -> f64 {
    m.tolerance()
        .unwrap_or(airlight_core::scene::RenderSettings::DEFAULT_TOLERANCE)
}

/// The tabulated profiles' records of a scene (table.wgsl's layout), each
/// distinct table once, and per light the base of its records (0 for a
/// light without a table).
pub fn scene_tables(scene: &Scene) -> (Vec<[f32; 4]>, Vec<u32>) {
    let mut recs: Vec<[f32; 4]> = Vec::new();
    let mut seen: Vec<(Vec<[f32; 4]>, u32)> = Vec::new();
    let mut bases = Vec::with_capacity(scene.lights.len());
    for (l, _) in &scene.lights {
        let Profile::Tabulated(t) = l.profile() else {
            bases.push(0);
            continue;
        };
        let r = shader::table_records(&t);
        let base = match seen.iter().find(|(x, _)| *x == r) {
            Some((_, b)) => *b,
            None => {
                let b = recs.len() as u32;
                recs.extend_from_slice(&r);
                seen.push((r, b));
                b
            }
        };
        bases.push(base);
    }
    (recs, bases)
}

/// The eval variant of a scene: its phase function and the profiles present.
pub fn scene_variant(scene: &Scene, tolerance: f64) -> Variant {
    let (phase, _) = PhaseKind::of(&scene.medium.phase());
    let mut cos_power = false;
    let mut cos_power_int = true;
    let mut cone = false;
    let mut tabulated = false;
    for (l, _) in &scene.lights {
        match l.profile() {
            Profile::Uniform => {}
            Profile::CosPower { exponent } => {
                cos_power = true;
                cos_power_int &= exponent.fract() == 0.0 && (1.0..=16.0).contains(&exponent);
            }
            Profile::Cone { .. } => cone = true,
            Profile::Tabulated(_) => tabulated = true,
        }
    }
    Variant {
        entry: Entry::Eval,
        phase,
        cos_power,
        cos_power_int: cos_power && cos_power_int,
        cone,
        tabulated,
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
    offs3: [u32; 4],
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
    p.offs3[3] = push_escapes(&scene.bvh.nodes, &mut buf);
    let (tables, bases) = scene_tables(scene);
    p.offs2[0] = buf.len() as u32;
    for (k, (l, i)) in scene.lights.iter().enumerate() {
        let (kind, p0, p1) = match l.profile() {
            Profile::Uniform => (0.0, 0.0, 0.0),
            Profile::CosPower { exponent } => (1.0, exponent as f32, 0.0),
            Profile::Cone(c) => (2.0, c.omc_inner() as f32, c.omc_outer() as f32),
            Profile::Tabulated(t) => (3.0, bases[k] as f32, t.len() as f32),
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
        // the offset, and in .zw the same as integers of the sample grid
        // (offset_grid: the odd multiple of 1/G the f64 offset rounds), for
        // the offsets to a light's image
        let g = offset_grid(spp) as f64;
        buf.push([sx as f32, sy as f32, (sx * g).round() as f32, (sy * g).round() as f32]);
    }
    p.offs2[3] = buf.len() as u32;
    buf.extend_from_slice(&tables);
    pack_casters(scene, &mut buf, &mut p);
    (buf, p)
}

/// The escape links of a BVH for the device's stackless walks
/// (intersect.wgsl's `bvh_trace`, shadow.wgsl's `sh_mesh`): node `k`'s is
/// the node a depth-first walk (left child first) visits next when it skips
/// `k`'s subtree, its right sibling if `k` is a left child, else its
/// parent's escape; `nodes.len()` (past the last node) for the root and the
/// right spine. Each node is visited at most once, so a walk ends after at
/// most `nodes.len()` steps.
fn escapes(nodes: &[airlight_core::scene::bvh::BvhNode]) -> Vec<u32> {
    let n = nodes.len();
    let mut esc = vec![n as u32; n];
    let mut work = vec![0usize];
    while let Some(k) = work.pop() {
        if k >= n || nodes[k].count > 0 {
            continue;
        }
        let a = nodes[k].left_first as usize;
        if a + 1 < n {
            esc[a] = (a + 1) as u32;
            esc[a + 1] = esc[k];
            work.push(a);
            work.push(a + 1);
        }
    }
    esc
}

/// Appends `nodes`' escape links, four to a vec4 (exact in f32 below 2^24),
/// and returns where they start.
fn push_escapes(nodes: &[airlight_core::scene::bvh::BvhNode], buf: &mut Vec<[f32; 4]>) -> u32 {
    let at = buf.len() as u32;
    for c in escapes(nodes).chunks(4) {
        let mut v = [0.0f32; 4];
        for (x, &e) in v.iter_mut().zip(c) {
            *x = e as f32;
        }
        buf.push(v);
    }
    at
}

/// Per light, the occluders of its volumetric shadows (shadow.wgsl's
/// `sh_collect`): the core's selection ([`airlight_core::scene::LightShadow`]:
/// the planes and spheres that may reach the light's cone, a BVH of the
/// triangles inside it) where the scene holds one for this light, else all
/// of the scene's. Records at `offs3.x` (two vec4 a light), then the index
/// lists and the lights' own BVHs (nodes, triangles) they point at.
fn pack_casters(scene: &Scene, buf: &mut Vec<[f32; 4]>, p: &mut Params) {
    let n = scene.lights.len();
    let cs = buf.len();
    p.offs3[0] = cs as u32;
    buf.resize(cs + 2 * n, [0.0; 4]);
    // the scene's own occluders, for a light without a selection of its own
    let all_planes: Vec<u32> = (0..scene.planes.len() as u32).collect();
    let all_spheres: Vec<u32> = (0..scene.spheres.len() as u32).collect();
    for (k, (l, _)) in scene.lights.iter().enumerate() {
        let sel = scene.light_shadows.get(k).filter(|s| s.light == *l);
        let planes = sel.map_or(&all_planes, |s| &s.planes);
        let spheres = sel.map_or(&all_spheres, |s| &s.spheres);
        let pl = buf.len();
        buf.extend(planes.iter().map(|&i| [i as f32, 0.0, 0.0, 0.0]));
        let sl = buf.len();
        buf.extend(spheres.iter().map(|&i| [i as f32, 0.0, 0.0, 0.0]));
        let (nb, tb, nn, eb) = match sel.and_then(|s| s.mesh.as_ref()) {
            Some(bvh) => {
                let nb = buf.len();
                for nd in &bvh.nodes {
                    buf.push(v4(nd.bounds.min, nd.left_first as f32));
                    buf.push(v4(nd.bounds.max, nd.count as f32));
                }
                let tb = buf.len();
                for t in &bvh.triangles {
                    buf.push(v4(t.v0, t.object as f32));
                    buf.push(v4(t.e1, 0.0));
                    buf.push(v4(t.e2, 0.0));
                }
                let eb = push_escapes(&bvh.nodes, buf);
                (nb, tb, if bvh.triangles.is_empty() { 0 } else { bvh.nodes.len() }, eb)
            }
            None => (
                p.offs[2] as usize,
                p.offs[3] as usize,
                if scene.bvh.triangles.is_empty() {
                    0
                } else {
                    scene.bvh.nodes.len()
                },
                p.offs3[3],
            ),
        };
        buf[cs + 2 * k] = [pl as f32, planes.len() as f32, sl as f32, spheres.len() as f32];
        buf[cs + 2 * k + 1] = [nb as f32, tb as f32, nn as f32, eb as f32];
    }
}

/// The per-light constants of the air-light pass (segment_entry.wgsl):
/// medium (sigma_s with the grey flag, sigma_t, phase parameters), then per
/// light its position relative to the camera (formed in f64), kind, axis,
/// profile parameters (the cone in `1 - cos` form) and intensity, and the
/// two records of its image on the camera ([`light_image`]).
fn pack_segment(scene: &Scene, plain: bool) -> Vec<[f32; 4]> {
    let m = &scene.medium;
    let mut out = vec![
        v4(m.sigma_s(), if m.is_grey() { 1.0 } else { 0.0 }),
        v4(m.sigma_t(), 0.0),
        PhaseKind::of(&m.phase()).1,
    ];
    let o = scene.camera.position();
    let (_, bases) = scene_tables(scene);
    for (k, (l, i)) in scene.lights.iter().enumerate() {
        let (kind, mut prof) = profile_params(&l.profile());
        if kind == shader::LIGHT_TABLE {
            prof[0] = bases[k] as f32;
        }
        let q = [l.position()[0] - o[0], l.position()[1] - o[1], l.position()[2] - o[2]];
        // volumetric shadows of this light (shadow.wgsl): on where the scene and
        // the light switch them on and an occluder may reach its cone
        let shadowed = scene.light_has_volumetric_shadows(k);
        out.push(v4(q, kind as f32));
        out.push(v4(l.axis(), if shadowed { 1.0 } else { 0.0 }));
        out.push(prof);
        out.push(v4(*i, 0.0));
        let im = if plain {
            [[0.0; 4]; 2]
        } else {
            light_image(&scene.camera, scene.settings.samples_per_pixel.max(1), q)
        };
        out.extend_from_slice(&im);
    }
    out
}

/// vec4s per light in the air-light pass's buffer (segment_entry.wgsl's SEG_STRIDE).
const SEG_STRIDE: usize = 6;

/// The sample grid of `spp` samples a pixel: [`sample_offset`] is an odd
/// multiple of `1 / G` in both coordinates (to its f64 rounding), `G = 2 m` for `spp = m^2` (the
/// lattice `(a + 1/2) / m`), else `G = 2 spp` (`(s + 1/2) / spp`); `G <= 8190`.
fn offset_grid(spp: u32) -> u32 {
    let m = (spp as f64).sqrt().round() as u32;
    if m * m == spp {
        2 * m
    } else {
        2 * spp
    }
}

/// The light at `q = l - o` (f64, relative to the camera) as the camera
/// images it, for segment_entry.wgsl's `camera_cx`: with `q_f = q . f`,
/// `x_L = q . r / q_f`, `y_L = q . up / q_f` on the image plane, the light's
/// projected position in pixels (the inverse of `Camera::direction`'s map),
/// `X_L = (x_L h / tan_half + w) / 2`, `Y_L = (h - y_L h / tan_half) / 2`,
/// on the sample grid of `spp` ([`offset_grid`], `G` points a pixel):
/// `X_L = i_L + (n_X + phi_X) / G` with integers `i_L = floor(X_L)` and
/// `n_X` (the nearest grid point) and `|phi_X| <= 1/2`, the same for `Y`; as
/// `[i_L, n_X, j_L, n_Y]`, `[phi_X, phi_Y, G, q_f]`. All zero (`q_f = 0`:
/// the plain cross product) for a light not in front of the camera or
/// whose image lies more than an image's size outside the image: its rays
/// are no nearer to it than that, where `q x d` is as good.
fn light_image(camera: &Camera, spp: u32, q: [f64; 3]) -> [[f32; 4]; 2] {
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let qf = dot(q, camera.forward());
    let (w, h) = (camera.width() as f64, camera.height() as f64);
    let (xl, yl) = (dot(q, camera.right()) / qf, dot(q, camera.up()) / qf);
    let px = 0.5 * (xl * h / camera.tan_half() + w);
    let py = 0.5 * (h - yl * h / camera.tan_half());
    if !(qf > 0.0 && (-w..=2.0 * w).contains(&px) && (-h..=2.0 * h).contains(&py)) {
        return [[0.0; 4]; 2];
    }
    let g = offset_grid(spp) as f64;
    let split = |x: f64| {
        let i = x.floor();
        let f = (x - i) * g;
        let n = f.round();
        (i as f32, n as f32, (f - n) as f32)
    };
    let (ix, nx, fx) = split(px);
    let (iy, ny, fy) = split(py);
    [[ix, nx, iy, ny], [fx, fy, g as f32, qf as f32]]
}

/// Compiled pipelines (the render pass and the air-light pass of each scene
/// variant, and the resolve pass), shared by the [`Renderer`]s of one device
/// and reused across frames and scenes.
#[derive(Default)]
pub struct Pipelines {
    /// Keyed by the variant, whether the walk of shadowed lights is in, and
    /// how the scene and the lights are bound.
    frames: BTreeMap<(Variant, bool, BufferLayout), (wgpu::ComputePipeline, wgpu::ComputePipeline)>,
    resolve: Option<wgpu::ComputePipeline>,
}

impl Pipelines {
    /// A cache with no pipeline compiled yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// The render and air-light pipelines of `variant` (with the shadow
    /// walk where `shadows`) and the resolve pipeline, compiled on first use.
    fn get(
        &mut self,
        device: &wgpu::Device,
        variant: Variant,
        shadows: bool,
        layout: BufferLayout,
    ) -> Result<(wgpu::ComputePipeline, wgpu::ComputePipeline, wgpu::ComputePipeline), GpuError> {
        if let btree_map::Entry::Vacant(e) = self.frames.entry((variant, shadows, layout)) {
            let src = shader::frame_source_with(variant, shadows, layout)?;
            let shade = pipeline(device, &src, "render_main", "airlight render")?;
            let seg = pipeline(device, &src, "segment_main", "airlight air-light")?;
            e.insert((shade, seg));
        }
        if self.resolve.is_none() {
            let src = shader::resolve_source()?;
            self.resolve = Some(pipeline(device, &src, "resolve_main", "airlight resolve")?);
        }
        let (a, b) = &self.frames[&(variant, shadows, layout)];
        Ok((a.clone(), b.clone(), self.resolve.clone().expect("compiled above")))
    }

    /// Renders `scene` on `device` (the convenience path): a [`Renderer`]
    /// with these pipelines, one [`Renderer::render_frame`] with the scene's
    /// camera and one [`Renderer::read_back`]. Each pixel is the mean over
    /// its samples of the surface term and the air-light summed over the lights.
    pub fn render(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        opts: &RenderOptions,
    ) -> Result<Rendered, GpuError> {
        let mut r = Renderer::with_pipelines(device, queue, scene, opts, self)?;
        let t0 = Instant::now();
        r.render_frame(&scene.camera)?;
        let image = r.read_back()?;
        let mut stats = r.stats;
        stats.shade_s = t0.elapsed().as_secs_f64();
        Ok(Rendered { image, stats })
    }
}

/// The per-frame uniform of the resolve pass (resolve_entry.wgsl).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, bytemuck::Pod, bytemuck::Zeroable)]
struct ResolveParams {
    dims: [u32; 4],
}

/// The buffers, texture and bind groups that depend on the image size.
struct Target {
    width: u32,
    height: u32,
    spp: u32,
    texture: wgpu::Texture,
    /// The per-sample buffer the passes share, one band's worth (held with
    /// the bind groups).
    _samples: wgpu::Buffer,
    /// Per band: its first row and its rows.
    bands: Vec<(u32, u32)>,
    /// The uniforms of every band (render and air-light passes: `Params`;
    /// resolve: `ResolveParams`), band `b` at `b` times the stride.
    params_buf: wgpu::Buffer,
    resolve_buf: wgpu::Buffer,
    /// `Params` and `ResolveParams` rounded up to the device's
    /// `min_uniform_buffer_offset_alignment`.
    strides: (u64, u64),
    /// Per band: the bind groups of the render, air-light and resolve passes.
    binds: Vec<[wgpu::BindGroup; 3]>,
}

/// A frame renderer on an application's own wgpu device: persistent
/// pipelines, buffers and bind groups; [`Renderer::render_frame`] uploads
/// the per-frame constants (camera; per light its position relative to the
/// camera, axis, profile in `1 - cos` form, intensity: O(lights)) and records
/// one submission (render pass, air-light pass, resolve pass) into an
/// rgba32float storage texture ([`Renderer::texture`]); [`Renderer::read_back`]
/// copies it to the host. [`Renderer::set_scene`] rebuilds only what changed
/// (the pipelines when the variant changes, the scene buffer when its size
/// changes); a camera of another size rebuilds the texture and sample buffer.
pub struct Renderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    tolerance_opt: Option<f64>,
    band_rows: Option<u32>,
    plain_frame: bool,
    variant: Variant,
    shadows: bool,
    shade: wgpu::ComputePipeline,
    segment: wgpu::ComputePipeline,
    resolve: wgpu::ComputePipeline,
    pipelines: Pipelines,
    scene_host: Vec<[f32; 4]>,
    params: Params,
    lights_rel: Vec<[f32; 4]>,
    /// Light positions (f64), for the per-frame constants relative to the camera.
    light_pos: Vec<[f64; 3]>,
    air: bool,
    /// How the scene and the lights are bound (buffer_layout).
    layout: BufferLayout,
    storage_buffers: bool,
    uniform_page: Option<u32>,
    /// The scene: one storage buffer, or layout.scene_pages uniform pages.
    scene_bufs: Vec<wgpu::Buffer>,
    seg_buf: wgpu::Buffer,
    target: Option<Target>,
    /// Statistics of the last frame (build_s: the host's per-frame upload).
    pub stats: RenderStats,
}

/// How a scene of `scene_len` vec4s with `lights_len` vec4s of light
/// constants is bound on `device` (shader::BufferLayout): uniform buffers
/// where they fit the device's `max_uniform_buffer_binding_size` (pages of
/// at most 4096 vec4s, or `page` where a test asks for smaller ones; at most
/// MAX_SCENE_PAGES of them) and its `max_uniform_buffers_per_shader_stage`
/// (the pass's params take one), else storage buffers; all storage where
/// `storage` asks for it. The lights' array and the pages are declared at
/// their full length, so that a scene of another size reuses the pipelines
/// while it needs as many pages.
fn buffer_layout(
    device: &wgpu::Device,
    storage: bool,
    page: Option<u32>,
    scene_len: usize,
    lights_len: usize,
) -> BufferLayout {
    if storage {
        return BufferLayout::STORAGE;
    }
    let lim = device.limits();
    let most = (lim.max_uniform_buffer_binding_size / 16).min(4096) as u32;
    if most == 0 {
        return BufferLayout::STORAGE;
    }
    let full = 1u32 << (31 - most.leading_zeros());
    let page = page.map_or(full, |p| p.clamp(1, full));
    let page = 1u32 << (31 - page.leading_zeros());
    let mut left = lim.max_uniform_buffers_per_shader_stage.saturating_sub(1);
    let lights = if lights_len <= full as usize && left >= 1 {
        left -= 1;
        full
    } else {
        0
    };
    let pages = scene_len.max(1).div_ceil(page as usize) as u32;
    if pages <= shader::MAX_SCENE_PAGES && pages <= left {
        BufferLayout {
            scene_pages: pages,
            page,
            lights,
        }
    } else {
        BufferLayout {
            scene_pages: 0,
            page: 0,
            lights,
        }
    }
}

fn storage_buffer(device: &wgpu::Device, label: &str, bytes: u64, usage: wgpu::BufferUsages) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: bytes.max(16),
        usage,
        mapped_at_creation: false,
    })
}

impl Renderer {
    /// A renderer of `scene` on `device` (its pipelines compiled here).
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        opts: &RenderOptions,
    ) -> Result<Renderer, GpuError> {
        Self::with_pipelines(device, queue, scene, opts, &mut Pipelines::new())
    }

    /// As [`Renderer::new`], taking compiled pipelines from (and adding new
    /// ones to) `cache`.
    pub fn with_pipelines(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        opts: &RenderOptions,
        cache: &mut Pipelines,
    ) -> Result<Renderer, GpuError> {
        let tol = opts
            .tolerance
            .unwrap_or_else(|| scene_tolerance(&scene.settings.method));
        airlight_core::check_tolerance("tolerance", tol).map_err(|e| GpuError::Input(e.to_string()))?;
        if opts.band_rows == Some(0) {
            return Err(GpuError::Input("band_rows: must be at least 1".into()));
        }
        let variant = scene_variant(scene, tol);
        // the frame module's SHADOWS: the walk of shadowed lights is compiled in
        let shadows = scene.has_volumetric_shadows();
        let packed = (pack(scene), pack_segment(scene, opts.plain_frame));
        let layout = buffer_layout(
            device,
            opts.storage_buffers,
            opts.uniform_page,
            packed.0 .0.len(),
            packed.1.len(),
        );
        let (shade, segment, resolve) = cache.get(device, variant, shadows, layout)?;
        let mut pipelines = Pipelines::new();
        pipelines
            .frames
            .insert((variant, shadows, layout), (shade.clone(), segment.clone()));
        pipelines.resolve = Some(resolve.clone());
        let u = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST;
        let mut r = Renderer {
            device: device.clone(),
            queue: queue.clone(),
            tolerance_opt: opts.tolerance,
            band_rows: opts.band_rows,
            plain_frame: opts.plain_frame,
            variant,
            shadows,
            shade,
            segment,
            resolve,
            pipelines,
            scene_host: Vec::new(),
            params: Params::default(),
            lights_rel: Vec::new(),
            light_pos: Vec::new(),
            air: false,
            layout,
            storage_buffers: opts.storage_buffers,
            uniform_page: opts.uniform_page,
            scene_bufs: Vec::new(),
            seg_buf: storage_buffer(device, "segment lights", 16, u),
            target: None,
            stats: RenderStats::default(),
        };
        r.set_scene_packed(scene, packed, cache)?;
        Ok(r)
    }

    /// Replaces the scene: new pipelines only when its variant (phase,
    /// profiles, tolerance) differs, new scene or light buffers only when
    /// their sizes differ (else rewritten in place), new bind groups only
    /// when a buffer was replaced.
    pub fn set_scene(&mut self, scene: &Scene) -> Result<(), GpuError> {
        let mut cache = std::mem::take(&mut self.pipelines);
        let r = self.set_scene_inner(scene, &mut cache);
        self.pipelines = cache;
        r
    }

    fn set_scene_inner(&mut self, scene: &Scene, cache: &mut Pipelines) -> Result<(), GpuError> {
        let packed = (pack(scene), pack_segment(scene, self.plain_frame));
        self.set_scene_packed(scene, packed, cache)
    }

    #[allow(clippy::type_complexity)]
    fn set_scene_packed(
        &mut self,
        scene: &Scene,
        packed: ((Vec<[f32; 4]>, Params), Vec<[f32; 4]>),
        cache: &mut Pipelines,
    ) -> Result<(), GpuError> {
        let ((buf, params), lights) = packed;
        let tol = self
            .tolerance_opt
            .unwrap_or_else(|| scene_tolerance(&scene.settings.method));
        airlight_core::check_tolerance("tolerance", tol).map_err(|e| GpuError::Input(e.to_string()))?;
        let variant = scene_variant(scene, tol);
        // the frame module's SHADOWS: the walk of shadowed lights is compiled in
        let shadows = scene.has_volumetric_shadows();
        let layout = buffer_layout(
            &self.device,
            self.storage_buffers,
            self.uniform_page,
            buf.len(),
            lights.len(),
        );
        let mut rebind = false;
        if variant != self.variant || shadows != self.shadows || layout != self.layout || self.target.is_none() {
            let (a, b, c) = cache.get(&self.device, variant, shadows, layout)?;
            self.shade = a;
            self.segment = b;
            self.resolve = c;
            self.variant = variant;
            self.shadows = shadows;
            rebind = true;
        }
        let u = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST;
        let uni = wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST;
        // the scene: one storage buffer, or full uniform pages (a binding
        // covers its array's whole declared length)
        let sizes: Vec<u64> = if layout.scene_pages == 0 {
            vec![(buf.len() * 16).max(16) as u64]
        } else {
            vec![layout.page as u64 * 16; layout.scene_pages as usize]
        };
        if layout != self.layout || self.scene_bufs.iter().map(|b| b.size()).ne(sizes.iter().copied()) {
            let usage = if layout.scene_pages == 0 { u } else { uni };
            self.scene_bufs = sizes
                .iter()
                .map(|&n| storage_buffer(&self.device, "scene", n, usage))
                .collect();
            rebind = true;
        }
        let per = if layout.scene_pages == 0 {
            buf.len().max(1)
        } else {
            layout.page as usize
        };
        for (b, chunk) in self.scene_bufs.iter().zip(buf.chunks(per)) {
            self.queue.write_buffer(b, 0, bytemuck::cast_slice(chunk));
        }
        let (seg_bytes, seg_usage) = if layout.lights == 0 {
            ((lights.len() * 16).max(16) as u64, u)
        } else {
            (layout.lights as u64 * 16, uni)
        };
        if layout != self.layout || self.seg_buf.size() != seg_bytes {
            self.seg_buf = storage_buffer(&self.device, "segment lights", seg_bytes, seg_usage);
            rebind = true;
        }
        self.layout = layout;
        self.scene_host = buf;
        self.params = params;
        self.lights_rel = lights;
        self.light_pos = scene.lights.iter().map(|(l, _)| l.position()).collect();
        self.air = scene.medium.sigma_s().iter().any(|&x| x != 0.0) && !scene.lights.is_empty();
        let spp = scene.settings.samples_per_pixel.max(1);
        if rebind || self.target.as_ref().is_some_and(|t| t.spp != spp) {
            self.target = None;
        }
        self.params.counts2[1] = spp;
        Ok(())
    }

    /// How the scene and the lights' constants are bound on this device
    /// (uniform pages where they fit, else storage buffers; docs/gpu.md).
    pub fn buffer_layout(&self) -> BufferLayout {
        self.layout
    }

    /// The storage texture the frames land in (rgba32float, the camera's
    /// width x height; alpha 1), for an application to sample or copy.
    /// `None` before the first frame.
    pub fn texture(&self) -> Option<&wgpu::Texture> {
        self.target.as_ref().map(|t| &t.texture)
    }

    /// The rows of one band for `w x h` with `spp` samples: all of them
    /// where the frame's samples fit one storage binding and one buffer,
    /// else as many as do (and at most [`RenderOptions::band_rows`]); an
    /// error naming the limit where not even one row fits.
    fn band_rows_for(&self, w: u32, h: u32, spp: u32) -> Result<u32, GpuError> {
        let lim = self.device.limits();
        let row = w as u64 * spp as u64 * 16;
        let cap = lim.max_storage_buffer_binding_size.min(lim.max_buffer_size);
        if row > cap {
            return Err(GpuError::Input(format!(
                "camera: one row of {w} pixels with {spp} samples per pixel needs a {row}-byte sample buffer; the \
                 device's max_storage_buffer_binding_size is {} and max_buffer_size {}",
                lim.max_storage_buffer_binding_size, lim.max_buffer_size
            )));
        }
        let fit = (cap / row).min(h as u64) as u32;
        Ok(self.band_rows.map_or(fit, |b| b.min(fit)).max(1))
    }

    /// Builds the size-dependent resources for `w x h` with `spp` samples,
    /// in bands of rows that each fit one storage binding, checking the
    /// device's limits (naming the limit that is exceeded).
    fn build_target(&mut self, w: u32, h: u32, spp: u32) -> Result<(), GpuError> {
        let lim = self.device.limits();
        let rows = self.band_rows_for(w, h, spp)?;
        let bytes = w as u64 * rows as u64 * spp as u64 * 16;
        if w > lim.max_texture_dimension_2d || h > lim.max_texture_dimension_2d {
            return Err(GpuError::Input(format!(
                "camera: {w}x{h} exceeds the device's max_texture_dimension_2d {}",
                lim.max_texture_dimension_2d
            )));
        }
        let g = groups_for(bytes as usize / 16);
        if g.1 > lim.max_compute_workgroups_per_dimension {
            return Err(GpuError::Input(format!(
                "camera: {w}x{rows}x{spp} samples a band need {} workgroup rows, over \
                 max_compute_workgroups_per_dimension {}",
                g.1, lim.max_compute_workgroups_per_dimension
            )));
        }
        let bands: Vec<(u32, u32)> = (0..h.div_ceil(rows))
            .map(|b| (b * rows, rows.min(h - b * rows)))
            .collect();
        let align = lim.min_uniform_buffer_offset_alignment.max(16) as u64;
        let strides = (
            (std::mem::size_of::<Params>() as u64).next_multiple_of(align),
            (std::mem::size_of::<ResolveParams>() as u64).next_multiple_of(align),
        );
        let uni = wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST;
        let n = bands.len() as u64;
        let params_buf = storage_buffer(&self.device, "params", n * strides.0, uni);
        let resolve_buf = storage_buffer(&self.device, "resolve", n * strides.1, uni);
        let samples = storage_buffer(&self.device, "samples", bytes, wgpu::BufferUsages::STORAGE);
        let texture = self.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("airlight frame"),
            size: wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba32Float,
            usage: wgpu::TextureUsages::STORAGE_BINDING
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        fn entry(binding: u32, b: &wgpu::Buffer) -> wgpu::BindGroupEntry<'_> {
            wgpu::BindGroupEntry {
                binding,
                resource: b.as_entire_binding(),
            }
        }
        // band b's copy of a uniform
        fn slice(binding: u32, b: &wgpu::Buffer, offset: u64, size: usize) -> wgpu::BindGroupEntry<'_> {
            wgpu::BindGroupEntry {
                binding,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: b,
                    offset,
                    size: wgpu::BufferSize::new(size as u64),
                }),
            }
        }
        let d = &self.device;
        let (ps, rs) = (std::mem::size_of::<Params>(), std::mem::size_of::<ResolveParams>());
        // the scene's storage buffer at 0, or its uniform pages
        let scene_entries: Vec<wgpu::BindGroupEntry<'_>> = self
            .scene_bufs
            .iter()
            .zip(shader::SCENE_PAGE_BINDINGS)
            .map(|(buf, binding)| entry(binding, buf))
            .collect();
        let binds = (0..n)
            .map(|b| {
                let b_shade = d.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("render pass"),
                    layout: &self.shade.get_bind_group_layout(0),
                    entries: &[
                        &scene_entries[..],
                        &[entry(1, &samples), slice(2, &params_buf, b * strides.0, ps)],
                    ]
                    .concat(),
                });
                let b_seg = d.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("air-light pass"),
                    layout: &self.segment.get_bind_group_layout(0),
                    entries: &[
                        &scene_entries[..],
                        &[
                            entry(1, &samples),
                            slice(2, &params_buf, b * strides.0, ps),
                            entry(3, &self.seg_buf),
                        ],
                    ]
                    .concat(),
                });
                let b_res = d.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("resolve pass"),
                    layout: &self.resolve.get_bind_group_layout(0),
                    entries: &[
                        entry(0, &samples),
                        wgpu::BindGroupEntry {
                            binding: 1,
                            resource: wgpu::BindingResource::TextureView(&view),
                        },
                        slice(2, &resolve_buf, b * strides.1, rs),
                    ],
                });
                [b_shade, b_seg, b_res]
            })
            .collect();
        self.target = Some(Target {
            width: w,
            height: h,
            spp,
            texture,
            _samples: samples,
            bands,
            params_buf,
            resolve_buf,
            strides,
            binds,
        });
        Ok(())
    }

    /// Records and submits one frame seen by `camera` (its size may differ
    /// from the last frame's: then the texture and sample buffer are
    /// rebuilt). The host writes the camera and the lights' positions
    /// relative to it; nothing is read back.
    pub fn render_frame(&mut self, camera: &Camera) -> Result<(), GpuError> {
        self.render_frame_timed(camera, None)
    }

    /// As [`Renderer::render_frame`], writing timestamps at the start and
    /// end of the frame's compute pass into queries 0 and 1 of `timestamps`
    /// (a device with `wgpu::Features::TIMESTAMP_QUERY`; the caller resolves them).
    pub fn render_frame_timed(&mut self, camera: &Camera, timestamps: Option<&wgpu::QuerySet>) -> Result<(), GpuError> {
        let tb = Instant::now();
        let (w, h) = (camera.width(), camera.height());
        let spp = self.params.counts2[1];
        if self
            .target
            .as_ref()
            .is_none_or(|t| t.width != w || t.height != h || t.spp != spp)
        {
            self.target = None;
            self.build_target(w, h, spp)?;
        }
        let p = &mut self.params;
        p.cam_pos = v4(camera.position(), camera.tan_half() as f32);
        p.cam_fwd = v4(camera.forward(), 0.0);
        p.cam_right = v4(camera.right(), 0.0);
        p.cam_up = v4(camera.up(), 0.0);
        p.counts2[2] = w;
        p.counts2[3] = h;
        let o = camera.position();
        for (k, lp) in self.light_pos.iter().enumerate() {
            let q = [lp[0] - o[0], lp[1] - o[1], lp[2] - o[2]];
            let b = 3 + SEG_STRIDE * k;
            let slot = &mut self.lights_rel[b];
            *slot = v4(q, slot[3]);
            if !self.plain_frame {
                let im = light_image(camera, self.params.counts2[1], q);
                self.lights_rel[b + 4..b + 6].copy_from_slice(&im);
            }
        }
        let t = self.target.as_ref().expect("built above");
        // per band its uniforms: the frame's, with the band's first row and rows
        let nb = t.bands.len();
        let mut pb = vec![0u8; nb * t.strides.0 as usize];
        let mut rb = vec![0u8; nb * t.strides.1 as usize];
        for (b, &(j0, rows)) in t.bands.iter().enumerate() {
            let mut p = self.params;
            p.offs3[1] = j0;
            p.offs3[2] = rows;
            let at = b * t.strides.0 as usize;
            pb[at..at + std::mem::size_of::<Params>()].copy_from_slice(bytemuck::bytes_of(&p));
            let rp = ResolveParams {
                dims: [w, rows, spp, j0],
            };
            let at = b * t.strides.1 as usize;
            rb[at..at + std::mem::size_of::<ResolveParams>()].copy_from_slice(bytemuck::bytes_of(&rp));
        }
        self.queue.write_buffer(&t.params_buf, 0, &pb);
        self.queue.write_buffer(&t.resolve_buf, 0, &rb);
        self.queue
            .write_buffer(&self.seg_buf, 0, bytemuck::cast_slice(&self.lights_rel));
        let n = (w * h * spp) as usize;
        let mut enc = self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("airlight frame"),
        });
        {
            let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("airlight frame"),
                timestamp_writes: timestamps.map(|q| wgpu::ComputePassTimestampWrites {
                    query_set: q,
                    beginning_of_pass_write_index: Some(0),
                    end_of_pass_write_index: Some(1),
                }),
            });
            // the bands one after another over the one sample buffer (each
            // dispatch sees the previous one's writes)
            for (&(_, rows), binds) in t.bands.iter().zip(&t.binds) {
                let groups = groups_for((w * rows * spp) as usize);
                pass.set_pipeline(&self.shade);
                pass.set_bind_group(0, &binds[0], &[]);
                pass.dispatch_workgroups(groups.0, groups.1, 1);
                if self.air {
                    pass.set_pipeline(&self.segment);
                    pass.set_bind_group(0, &binds[1], &[]);
                    pass.dispatch_workgroups(groups.0, groups.1, 1);
                }
                pass.set_pipeline(&self.resolve);
                pass.set_bind_group(0, &binds[2], &[]);
                pass.dispatch_workgroups(w.div_ceil(8), rows.div_ceil(8), 1);
            }
        }
        let cmd = enc.finish();
        self.stats = RenderStats {
            bands: nb as u32,
            ..RenderStats::default()
        };
        self.stats.build_s = tb.elapsed().as_secs_f64();
        if self.air {
            let nch = if self.lights_rel[0][3] > 0.5 { 1 } else { 3 };
            self.stats.gpu_jobs = (n * self.light_pos.len() * nch) as u64;
        }
        self.queue.submit([cmd]);
        Ok(())
    }

    /// Waits for the device to finish the submitted frames.
    pub fn wait(&self) -> Result<(), GpuError> {
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map(|_| ())
            .map_err(|e| GpuError::Readback(e.to_string()))
    }

    /// Copies the last frame's texture to the host (its own submission and
    /// wait): the image's RGB, row-major, top row first.
    pub fn read_back(&self) -> Result<Image, GpuError> {
        let t = self
            .target
            .as_ref()
            .ok_or_else(|| GpuError::Input("read_back: no frame rendered yet".into()))?;
        let (w, h) = (t.width as usize, t.height as usize);
        let row = (w * 16).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT as usize);
        let buf = storage_buffer(
            &self.device,
            "frame read-back",
            (row * h) as u64,
            wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        );
        let mut enc = self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("airlight read-back"),
        });
        enc.copy_texture_to_buffer(
            t.texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &buf,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(row as u32),
                    rows_per_image: Some(h as u32),
                },
            },
            t.texture.size(),
        );
        self.queue.submit([enc.finish()]);
        let bytes = crate::device::read_mapped(&self.device, &buf)?;
        let mut pixels = Vec::with_capacity(w * h);
        for j in 0..h {
            let r: &[[f32; 4]] = bytemuck::cast_slice(&bytes[j * row..j * row + w * 16]);
            pixels.extend(r.iter().map(|p| [p[0], p[1], p[2]]));
        }
        Ok(Image {
            width: w,
            height: h,
            pixels,
        })
    }
}

/// Renders `scene` on a caller's device (an application with its own wgpu
/// device and queue). Pipelines are compiled for this call; keep a
/// [`Renderer`] (or [`Pipelines`]) to reuse them across frames.
pub fn render_with_device(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    scene: &Scene,
    opts: &RenderOptions,
) -> Result<Image, GpuError> {
    let mut r = Renderer::new(device, queue, scene, opts)?;
    r.render_frame(&scene.camera)?;
    r.read_back()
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
    let r = Pipelines::new().render(&gpu.device, &gpu.queue, scene, &RenderOptions::default())?;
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
    /// Pixels per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Linear RGB, row-major, top row first.
    pub pixels: Vec<[f32; 3]>,
    /// As [`RenderStats::diverged`].
    pub diverged: u64,
    /// The adapter that rendered it.
    pub adapter_name: String,
    /// Wall time of the render, seconds.
    pub seconds: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every sample offset is an odd integer on its grid (so the device's
    /// offsets to a light's image are integer differences), up to the
    /// largest sample count.
    #[test]
    fn sample_offsets_lie_on_the_grid() {
        let counts = (1..=300).chain([1023, 1024, 2025, 4093, 4095, 4096]);
        for spp in counts {
            let g = offset_grid(spp) as f64;
            assert!(g <= 8190.0);
            for s in 0..spp {
                let (sx, sy) = sample_offset(s, spp);
                for v in [sx * g, sy * g] {
                    let n = v.round();
                    assert!((v - n).abs() < 1e-9 && n as u64 % 2 == 1, "spp {spp}, sample {s}: {v}");
                }
            }
        }
    }

    /// The escape links walk a BVH in the depth-first preorder of a stack walk
    /// (left child first), every node once, and end past the last node: BVHs
    /// of 1 to 300 triangles (one leaf up to several levels), each walked
    /// both ways.
    #[test]
    fn escape_links_walk_the_tree_in_preorder() {
        use airlight_core::scene::bvh::{Bvh, Triangle};
        let mut x = 0x9e37_79b9_7f4a_7c15u64;
        let mut r = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64
        };
        for n in [1usize, 2, 3, 5, 8, 17, 64, 300] {
            let tris: Vec<Triangle> = (0..n)
                .map(|k| {
                    let c = [10.0 * r(), 10.0 * r(), 10.0 * r()];
                    Triangle::new(
                        [c, [c[0] + 0.3, c[1], c[2]], [c[0], c[1] + 0.2 * r(), c[2] + 0.3]],
                        k as u32,
                    )
                })
                .collect();
            let bvh = Bvh::build(tris);
            let nodes = &bvh.nodes;
            // preorder by a stack
            let mut want = Vec::new();
            let mut stack = vec![0usize];
            while let Some(k) = stack.pop() {
                want.push(k);
                if nodes[k].count == 0 {
                    let a = nodes[k].left_first as usize;
                    stack.push(a + 1);
                    stack.push(a);
                }
            }
            // by escape links, descending everywhere
            let esc = escapes(nodes);
            let mut got = Vec::new();
            let mut k = 0usize;
            while k < nodes.len() {
                assert!(got.len() < nodes.len(), "{n} triangles: the walk does not end");
                got.push(k);
                k = if nodes[k].count == 0 {
                    nodes[k].left_first as usize
                } else {
                    esc[k] as usize
                };
            }
            assert_eq!(got, want, "{n} triangles");
            assert_eq!(got.len(), nodes.len());
            // skipping the root's left subtree goes to its right child
            if nodes[0].count == 0 {
                let a = nodes[0].left_first as usize;
                assert_eq!(esc[a] as usize, a + 1);
                assert_eq!(esc[a + 1] as usize, nodes.len());
            }
        }
    }

    /// light_image is the inverse of Camera::direction: a light on the ray of
    /// (i, j, sx, sy) comes back as that position in pixels, and lights
    /// behind the camera or far outside the image get the plain form.
    #[test]
    fn light_image_inverts_the_camera() {
        let cam = Camera::new([0.3, 1.0, -4.0], [0.0, 1.4, 3.0], [0.0, 1.0, 0.0], 47.0, 96, 54).unwrap();
        for spp in [1, 3, 4, 7] {
            let g = offset_grid(spp) as f64;
            for (i, j, sx, sy) in [(0, 0, 0.1, 0.9), (40, 30, 0.5 + 1e-9, 0.25), (95, 53, 0.999, 0.001)] {
                let d = cam.direction(i, j, sx, sy);
                let q = [7.0 * d[0], 7.0 * d[1], 7.0 * d[2]];
                let [a, b] = light_image(&cam, spp, q);
                let x = a[0] as f64 + (a[1] as f64 + b[0] as f64) / g;
                let y = a[2] as f64 + (a[3] as f64 + b[1] as f64) / g;
                // phi's f32 rounding: eps |phi| / G <= 2^-25 / G pixel
                let tol = 2f64.powi(-25) / g + 1e-12;
                assert!(
                    (x - (i as f64 + sx)).abs() < tol && (y - (j as f64 + sy)).abs() < tol,
                    "{x} {y}"
                );
                assert!(b[0].abs() <= 0.5 && b[1].abs() <= 0.5 && b[2] as f64 == g);
                assert!((b[3] as f64 - 7.0 * dot3(d, cam.forward())).abs() < 1e-5);
            }
        }
        let f = cam.forward();
        assert_eq!(light_image(&cam, 1, [-f[0], -f[1], -f[2]]), [[0.0; 4]; 2]);
        let r = cam.right();
        let far = [f[0] + 5.0 * r[0], f[1] + 5.0 * r[1], f[2] + 5.0 * r[2]];
        assert_eq!(light_image(&cam, 1, far), [[0.0; 4]; 2]);
    }

    fn dot3(a: [f64; 3], b: [f64; 3]) -> f64 {
        a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    }

    #[test]
    fn render_pass_validates() {
        let src = shader::render_source().unwrap();
        shader::validate(&src).unwrap();
        assert!(!src.contains("module airlight"));
    }

    #[test]
    fn params_layout_is_vec4_aligned() {
        assert_eq!(std::mem::size_of::<Params>(), 11 * 16);
    }
}
