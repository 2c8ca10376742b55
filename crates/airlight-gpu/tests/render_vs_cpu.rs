//! Volumetric shadows on (shadow.wgsl; the CPU's exact lit intervals).
//!
//! The GPU renderer against the CPU renderer (airlight-core's
//! `Scene::pixel`, method auto, tolerance 1e-4) on the example scenes
//! (road_ies: IES lanterns, tabulated profiles) at 64x36, one sample per pixel and, for the stage, 3 stratified samples per
//! pixel (the lattice path of `sample_offset`).
//!
//! Per pixel and channel: `|gpu - cpu| / max(|cpu|, FLOOR)`; the pixel's
//! error is the largest over its channels. At least `SHARE` of the pixels
//! must be within `REL`.

mod common;

use airlight_core::scene::{Camera, Scene};
use airlight_core::Method;
use airlight_gpu::shader::BufferLayout;
use airlight_gpu::{gpu_or_skip, Image, Pipelines, RenderOptions, Renderer};

/// Relative tolerance per pixel (the CPU and GPU air-light are each within
/// 1e-4; f32 surfaces and hit distances add ~1e-6).
const REL: f64 = 1e-3;
/// Share of pixels that must be within REL (the rest: shadow and silhouette
/// edges that f32 and f64 ray tests may resolve differently).
const SHARE: f64 = 0.999;
/// Absolute floor of the denominator, W/(m^2 sr): radiances below it count
/// as black (the example scenes' lit pixels are 1e-3 and brighter).
const FLOOR: f64 = 1e-6;

/// Per pixel of `got` (row-major): the CPU renderer's radiance of `scene`
/// (`Scene::pixel`) and the pixel's error, the largest over its channels of
/// `|gpu - cpu| / max(|cpu|, FLOOR)`; every GPU value must be finite, and
/// the pixels beyond REL are printed under `label`.
fn pixel_errors(label: &str, scene: &Scene, got: &Image) -> (Vec<[f64; 3]>, Vec<f64>) {
    let (w, h) = (got.width, got.height);
    let (mut wants, mut errs) = (Vec::with_capacity(w * h), Vec::with_capacity(w * h));
    for j in 0..h {
        for i in 0..w {
            let want = scene.pixel(i as u32, j as u32).unwrap().radiance();
            let g = got.pixels[j * w + i];
            let mut e = 0.0f64;
            for c in 0..3 {
                assert!(g[c].is_finite(), "{label}: pixel ({i}, {j}) is {g:?}");
                e = e.max((g[c] as f64 - want[c]).abs() / want[c].abs().max(FLOOR));
            }
            if e > REL {
                eprintln!("  {label}: pixel ({i}, {j}) error {e:.2e}: cpu {want:?} gpu {g:?}");
            }
            wants.push(want);
            errs.push(e);
        }
    }
    (wants, errs)
}

/// The errors' median and maximum, how many are within REL, and how many
/// there are.
fn error_summary(errs: &[f64]) -> (f64, f64, usize, usize) {
    let (median, max, n) = common::quantiles(errs.to_vec());
    (median, max, errs.iter().filter(|&&e| e <= REL).count(), n)
}

/// A TOML scene and its GPU image through the test's shared pipelines.
fn render_text(text: &str, cache: &mut Pipelines, gpu: &airlight_gpu::Gpu) -> (Scene, Image) {
    let scene = airlight_scene::from_str(text, airlight_scene::Format::Toml).unwrap_or_else(|e| panic!("{e}"));
    let got = cache
        .render(&gpu.device, &gpu.queue, &scene, &RenderOptions::default())
        .unwrap()
        .image;
    (scene, got)
}

/// Returns the share of pixels within REL, the largest error and the number
/// of pixels whose CPU radiance the volumetric shadows change by more than REL
/// (so that the comparison is not one of unshadowed images).
fn compare(name: &str, spp: u32, r: &mut Pipelines, gpu: &airlight_gpu::Gpu) -> (f64, f64, usize) {
    let mut scene = common::scene(name, 64, 36, Method::Auto { tolerance: 1e-4 });
    scene.settings.samples_per_pixel = spp;
    // volumetric shadows on (the scenes' default; shadow.wgsl on the device)
    assert!(scene.settings.volumetric_shadows);
    let t = std::time::Instant::now();
    let got = r
        .render(&gpu.device, &gpu.queue, &scene, &RenderOptions::default())
        .unwrap();
    let gpu_s = t.elapsed().as_secs_f64();
    let mut open = scene.clone();
    open.settings.volumetric_shadows = false;
    let t = std::time::Instant::now();
    let w = got.image.width;
    let (wants, errs) = pixel_errors(name, &scene, &got.image);
    let mut shadowed = 0;
    for (k, want) in wants.iter().enumerate() {
        let unlit = open.pixel((k % w) as u32, (k / w) as u32).unwrap().radiance();
        if (0..3).any(|c| (unlit[c] - want[c]).abs() > REL * want[c].abs().max(FLOOR)) {
            shadowed += 1;
        }
    }
    // the first of the largest errors, and the brightest channel
    let mut worst = 0;
    for (k, &e) in errs.iter().enumerate() {
        if e > errs[worst] {
            worst = k;
        }
    }
    let peak = wants.iter().flatten().fold(0.0f64, |a, &b| a.max(b));
    let cpu_s = t.elapsed().as_secs_f64();
    let (median, max, within, n) = error_summary(&errs);
    eprintln!(
        "{name} spp {spp}: {within}/{n} pixels within {REL:e}; median {median:.2e}, max {max:.2e} \
         (pixel ({}, {}): cpu {:?} gpu {:?}); peak {peak:.3e}; {shadowed} pixels changed by the shadows; gpu {gpu_s:.2} s ({} jobs, eval {:.2} s), cpu {cpu_s:.2} s",
        worst % w,
        worst / w,
        wants[worst],
        got.image.pixels[worst],
        got.stats.gpu_jobs,
        got.stats.eval_s,
    );
    (within as f64 / n as f64, max, shadowed)
}

#[test]
fn example_scenes_match_the_cpu_renderer() {
    let Some(gpu) = gpu_or_skip("example_scenes_match_the_cpu_renderer") else {
        return;
    };
    eprintln!("adapter: {}", gpu.adapter_name);
    let mut r = Pipelines::new();
    let mut failed = Vec::new();
    for (name, spp) in [
        ("stage.toml", 1),
        ("park.toml", 1),
        ("lighthouse.toml", 1),
        ("road.toml", 1),
        ("road_ies.toml", 1),
        ("street.toml", 1),
        ("stage.toml", 3),
    ] {
        let (share, _, shadowed) = compare(name, spp, &mut r, &gpu);
        if share < SHARE {
            failed.push(format!("{name} (spp {spp}): {:.4} within {REL:e}", share));
        }
        // the stage's sphere, box and meshes and the park's tree shadow the fog
        if (name == "stage.toml" || name == "park.toml") && shadowed == 0 {
            failed.push(format!("{name}: no pixel is changed by the volumetric shadows"));
        }
    }
    assert!(failed.is_empty(), "below {SHARE} of pixels: {failed:?}");
    many_occluded_intervals_per_segment(&mut r, &gpu);
    many_lights_reach_one_point(&mut r, &gpu);
    rays_parallel_to_box_faces(&mut r, &gpu);
    frame_renderer_reuses_its_resources(&mut r, &gpu);
    tiled_frames_equal_the_untiled(&mut r, &gpu);
    buffer_layouts_give_the_same_frame(&mut r, &gpu);
    rays_aimed_at_lights(&mut r, &gpu, false);
    rays_aimed_at_lights(&mut r, &gpu, true);
    closed_form_media_match_the_cpu(&mut r, &gpu);
}

/// A row of 24 balls and 12 thin slabs (boxes) under two spots, seen along
/// the row: camera segments with up to ~40 occluded intervals, more than
/// shadow.wgsl's list of 8, so that the window restarts (its exactness) are
/// exercised; the stage's variant (HG, cone + cos^e), so no new pipeline.
fn many_occluded_intervals_per_segment(cache: &mut Pipelines, gpu: &airlight_gpu::Gpu) {
    let mut text = String::from(
        r#"[camera]
position = [0.0, 0.3, -3.0]
look_at  = [0.0, 0.6, 20.0]
fov_y    = 40.0
width    = 48
height   = 27
[medium]
sigma_s = 0.08
sigma_t = 0.1
phase   = { type = "hg", g = 0.5 }
[[lights]]
type = "spot"
position  = [0.0, 6.0, 8.0]
direction = [0.0, -1.0, 0.1]
intensity = 40.0
profile   = { type = "cone", inner_angle = 50.0, outer_angle = 70.0 }
[[lights]]
type = "spot"
position  = [1.0, 5.0, 2.0]
direction = [0.0, -1.0, 0.4]
intensity = 25.0
profile   = { type = "cos_power", exponent = 2.0 }
[render]
method = "auto"
tolerance = 1e-4
"#,
    );
    for k in 0..24 {
        let z = 0.8 * k as f64;
        let x = if k % 2 == 0 { -0.3 } else { 0.3 };
        text.push_str(&format!(
            "[[objects]]\ntype = \"sphere\"\ncenter = [{x}, 2.5, {z}]\nradius = 0.22\nalbedo = 0.5\n"
        ));
    }
    for k in 0..12 {
        let z = 0.4 + 1.6 * k as f64;
        text.push_str(&format!(
            "[[objects]]\ntype = \"box\"\nmin = [-1.5, 3.5, {z}]\nmax = [1.5, 3.55, {}]\nalbedo = 0.5\n",
            z + 0.5
        ));
    }
    let (scene, got) = render_text(&text, cache, gpu);
    let mut open = scene.clone();
    open.settings.volumetric_shadows = false;
    let (w, h) = (got.width, got.height);
    // the most lit intervals of one camera segment (the CPU's), over the pixels
    let mut most = 0;
    let o = scene.camera.position();
    for j in 0..h as u32 {
        for i in 0..w as u32 {
            let d = scene.camera.direction(i, j, 0.5, 0.5);
            let t1 = scene.intersect(o, d, 0.0, f64::INFINITY).map_or(f64::INFINITY, |x| x.t);
            for (k, (l, _)) in scene.lights.iter().enumerate() {
                most = most.max(scene.lit_spans(k, l, o, d, 0.0, t1).len());
            }
        }
    }
    let (wants, errs) = pixel_errors("row of occluders", &scene, &got);
    let mut shadowed = 0;
    for (k, want) in wants.iter().enumerate() {
        let unlit = open.pixel((k % w) as u32, (k / w) as u32).unwrap().radiance();
        shadowed += (0..3)
            .filter(|&c| (unlit[c] - want[c]).abs() > 0.05 * want[c].abs().max(FLOOR))
            .count();
    }
    let (median, max, within, n) = error_summary(&errs);
    eprintln!(
        "row of 24 balls and 12 slabs: {within}/{n} pixels within {REL:e}; median {median:.2e}, max {max:.2e}; \
         {shadowed} channel values changed by > 5% by the shadows; up to {most} lit intervals a segment"
    );
    assert!(
        most > 8,
        "no segment overflows shadow.wgsl's list of 8: {most} lit intervals at most"
    );
    assert!(shadowed > n / 4, "the occluders barely shadow the fog: {shadowed}");
    assert!(
        within as f64 >= SHARE * n as f64,
        "row of occluders: {within}/{n} within {REL:e}"
    );
}

/// Twelve spots in a ring over a floor, every one reaching the floor's
/// middle, and a box that shadows part of it from some of them: the render
/// pass gathers the lights that reach a surface point in chunks of
/// render_entry.wgsl's RD_CAP = 8 before their shadow rays, so points
/// reached by more than 8 lights take a second chunk (checked here, with
/// the CPU's count); the stage's variant (HG, cone + cos^e), so no new
/// pipeline.
fn many_lights_reach_one_point(cache: &mut Pipelines, gpu: &airlight_gpu::Gpu) {
    let mut text = String::from(
        r#"[camera]
position = [0.0, 6.0, -5.0]
look_at  = [0.0, 0.0, 0.5]
fov_y    = 50.0
width    = 40
height   = 30
[medium]
sigma_s = 0.05
sigma_t = 0.06
phase   = { type = "hg", g = 0.55 }
[[objects]]
type   = "plane"
point  = [0.0, 0.0, 0.0]
normal = [0.0, 1.0, 0.0]
albedo = 0.4
[[objects]]
type   = "box"
min    = [-0.4, 0.0, -0.4]
max    = [0.4, 1.2, 0.4]
albedo = 0.6
[render]
method = "auto"
tolerance = 1e-4
"#,
    );
    for k in 0..12 {
        let a = std::f64::consts::TAU * k as f64 / 12.0;
        let (x, z) = (3.0 * a.cos(), 3.0 * a.sin());
        let profile = if k % 2 == 0 {
            r#"{ type = "cone", inner_angle = 25.0, outer_angle = 40.0 }"#
        } else {
            r#"{ type = "cos_power", exponent = 2.0 }"#
        };
        text.push_str(&format!(
            "[[lights]]\ntype = \"spot\"\nposition = [{x}, 4.0, {z}]\ndirection = [{}, -4.0, {}]\n\
             intensity = [{}, 20.0, {}]\nprofile = {profile}\n",
            -x,
            -z,
            10.0 + k as f64,
            30.0 - k as f64
        ));
    }
    let (scene, got) = render_text(&text, cache, gpu);
    let (w, h) = (got.width, got.height);
    let o = scene.camera.position();
    let mut most = 0;
    for j in 0..h {
        for i in 0..w {
            let d = scene.camera.direction(i as u32, j as u32, 0.5, 0.5);
            if let Some(x) = scene.intersect(o, d, 0.0, f64::INFINITY) {
                // the lights in front of the hit point whose profile is lit there
                let p = [o[0] + x.t * d[0], o[1] + x.t * d[1], o[2] + x.t * d[2]];
                let nr = x.normal;
                let n = if nr[0] * d[0] + nr[1] * d[1] + nr[2] * d[2] > 0.0 {
                    [-nr[0], -nr[1], -nr[2]]
                } else {
                    nr
                };
                let reach = scene
                    .lights
                    .iter()
                    .filter(|(l, _)| {
                        let q = l.position();
                        let wv = [q[0] - p[0], q[1] - p[1], q[2] - p[2]];
                        wv[0] * n[0] + wv[1] * n[1] + wv[2] * n[2] > 0.0 && l.profile_towards(p) > 0.0
                    })
                    .count();
                most = most.max(reach);
            }
        }
    }
    let (_, errs) = pixel_errors("twelve spots", &scene, &got);
    let (median, max, within, n) = error_summary(&errs);
    eprintln!(
        "twelve spots over a floor: {within}/{n} pixels within {REL:e}; median {median:.2e}, max {max:.2e}; \
         up to {most} lights reach one surface point"
    );
    assert!(most > 8, "no surface point is reached by more than 8 lights: {most}");
    assert!(
        within as f64 >= SHARE * n as f64,
        "twelve spots: {within}/{n} within {REL:e}"
    );
}

/// A camera looking straight down with an odd image size: the middle
/// column's and row's rays have a direction component that is exactly 0,
/// parallel to box faces, and the middle ray starts on two boxes' face
/// planes (x = 0 and z = 0): the BVH's slab test (intersect.wgsl's
/// hit_node, branch-free) must treat a parallel slab as unbounded when the
/// origin is inside it or on its face and as missed when outside, as the
/// CPU does. Lights on the same axes, so shadow rays are parallel too;
/// the stage's variant, so no new pipeline.
fn rays_parallel_to_box_faces(cache: &mut Pipelines, gpu: &airlight_gpu::Gpu) {
    let text = r#"[camera]
position = [0.0, 6.0, 0.0]
look_at  = [0.0, 0.0, 0.0]
up       = [0.0, 0.0, 1.0]
fov_y    = 60.0
width    = 33
height   = 31
[medium]
sigma_s = 0.05
sigma_t = 0.06
phase   = { type = "hg", g = 0.3 }
[[lights]]
type = "spot"
position  = [0.0, 5.0, 2.0]
direction = [0.0, -1.0, 0.0]
intensity = 30.0
profile   = { type = "cone", inner_angle = 30.0, outer_angle = 45.0 }
[[lights]]
type = "spot"
position  = [2.0, 4.0, 0.0]
direction = [0.0, -1.0, 0.0]
intensity = 20.0
profile   = { type = "cos_power", exponent = 2.0 }
[[objects]]
type   = "plane"
point  = [0.0, 0.0, 0.0]
normal = [0.0, 1.0, 0.0]
albedo = 0.4
[[objects]]
type   = "box"
min    = [0.0, 0.0, 0.5]
max    = [1.0, 1.0, 2.0]
albedo = 0.6
[[objects]]
type   = "box"
min    = [-2.0, 0.0, 0.0]
max    = [-0.5, 0.5, 1.5]
albedo = 0.5
[[objects]]
type   = "box"
min    = [0.5, 0.0, -2.0]
max    = [1.5, 2.0, -0.8]
albedo = 0.7
[render]
method = "auto"
tolerance = 1e-4
"#;
    let (scene, got) = render_text(text, cache, gpu);
    let d = scene.camera.direction(16, 15, 0.5, 0.5);
    assert!(d[0] == 0.0 && d[2] == 0.0, "the middle ray is not axis-aligned: {d:?}");
    let (_, errs) = pixel_errors("parallel rays", &scene, &got);
    let (median, max, within, n) = error_summary(&errs);
    eprintln!("rays parallel to box faces: {within}/{n} pixels within {REL:e}; median {median:.2e}, max {max:.2e}");
    assert_eq!(within, n, "rays parallel to box faces: {within}/{n} within {REL:e}");
}

/// The frame API on one `Renderer`: a second frame from a moved camera of
/// another size (texture and sample buffer rebuilt, pipelines and scene
/// buffer kept) equals a fresh render of that view, and a third frame back
/// at the first view reproduces the first frame bit for bit.
fn frame_renderer_reuses_its_resources(cache: &mut Pipelines, gpu: &airlight_gpu::Gpu) {
    let scene = common::scene("stage.toml", 64, 36, Method::Auto { tolerance: 1e-4 });
    let mut fr = Renderer::with_pipelines(&gpu.device, &gpu.queue, &scene, &RenderOptions::default(), cache).unwrap();
    fr.render_frame(&scene.camera).unwrap();
    let first = fr.read_back().unwrap();
    assert!(fr
        .texture()
        .is_some_and(|t| t.format() == wgpu::TextureFormat::Rgba32Float));
    let moved = Camera::new([1.5, 2.8, -9.0], [0.0, 2.0, 2.0], [0.0, 1.0, 0.0], 40.0, 48, 27).unwrap();
    fr.render_frame(&moved).unwrap();
    let second = fr.read_back().unwrap();
    let mut s2 = scene.clone();
    s2.camera = moved;
    let want = cache
        .render(&gpu.device, &gpu.queue, &s2, &RenderOptions::default())
        .unwrap()
        .image;
    assert_eq!((second.width, second.height), (48, 27));
    assert_eq!(second, want, "moved camera: frame renderer vs fresh render");
    fr.render_frame(&scene.camera).unwrap();
    assert_eq!(fr.read_back().unwrap(), first, "back at the first view");
    assert!(first.pixels.iter().any(|p| p[0] > 0.0), "a black stage");
}

/// A scene of the closed-form variant (isotropic phase, point lights, no
/// volumetric shadows: cheap to compile), 40x23 pixels with 2 samples each,
/// for the tests of how a frame is dispatched and bound; its box's triangles
/// and BVH make it long enough to span several small uniform pages in which
/// an off-by-one page choice shows.
fn small_closed_form_scene() -> Scene {
    airlight_scene::from_str(SMALL_CLOSED_FORM, airlight_scene::Format::Toml).unwrap_or_else(|e| panic!("{e}"))
}

/// [`small_closed_form_scene`]'s text.
const SMALL_CLOSED_FORM: &str = r#"[camera]
position = [0.0, 1.0, -5.0]
look_at  = [0.0, 1.0, 0.0]
fov_y    = 50.0
width    = 40
height   = 23
[medium]
sigma_s = [0.05, 0.04, 0.03]
sigma_t = [0.08, 0.07, 0.06]
[[lights]]
type = "point"
position = [1.0, 3.0, 0.0]
intensity = 30.0
[[lights]]
type = "point"
position = [-2.0, 1.0, 2.0]
intensity = [5.0, 10.0, 20.0]
[[objects]]
type = "sphere"
center = [0.0, 1.0, 0.0]
radius = 0.7
albedo = 0.6
[[objects]]
type = "box"
min = [-2.5, 0.0, 0.5]
max = [-1.5, 1.2, 1.5]
albedo = 0.5
[[objects]]
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 1.0, 0.0]
albedo = 0.4
[render]
samples_per_pixel = 2
volumetric_shadows = false
"#;

/// The Rayleigh and Schlick closed forms (closed_form.wgsl's `CLOSED_PHASE`
/// 1 and 2) in a frame: [`small_closed_form_scene`] in a Rayleigh and in a
/// Schlick (`k = 0.7`) medium, open and with volumetric shadows
/// (window_closed.wgsl: a closed form a lit piece), against the CPU renderer
/// pixel by pixel under the file's bounds; cheap variants to compile, as the
/// isotropic one.
fn closed_form_media_match_the_cpu(cache: &mut Pipelines, gpu: &airlight_gpu::Gpu) {
    for phase in [r#"{ type = "rayleigh" }"#, r#"{ type = "schlick", k = 0.7 }"#] {
        let text = SMALL_CLOSED_FORM.replace("[medium]\n", &format!("[medium]\nphase = {phase}\n"));
        assert!(text.contains(phase));
        for shadows in [false, true] {
            let text = text.replace("volumetric_shadows = false", &format!("volumetric_shadows = {shadows}"));
            let (scene, got) = render_text(&text, cache, gpu);
            let label = format!("point lights, phase {phase}, shadows {shadows}");
            let (_, errs) = pixel_errors(&label, &scene, &got);
            let (median, max, within, n) = error_summary(&errs);
            eprintln!("{label}: {within}/{n} pixels within {REL:e}; median {median:.2e}, max {max:.2e}");
            assert!(
                within as f64 >= SHARE * n as f64,
                "{label}: {within}/{n} within {REL:e}"
            );
        }
    }
}

/// Tiling (render.rs, "Bands"): a frame dispatched in bands of rows equals
/// the untiled frame bit for bit. First the stage at 64x36 with 3 samples per
/// pixel (its pipelines, compiled above) under `RenderOptions::band_rows` of
/// 5 (8 bands, the last of 1 row), 1, 36 and 100 rows; then a scene of the
/// closed-form variant (isotropic, point lights: cheap to compile) on a
/// second device whose `max_storage_buffer_binding_size` holds 7 rows of
/// its samples, so that the device's limit alone makes the bands.
fn tiled_frames_equal_the_untiled(cache: &mut Pipelines, gpu: &airlight_gpu::Gpu) {
    let mut scene = common::scene("stage.toml", 64, 36, Method::Auto { tolerance: 1e-4 });
    scene.settings.samples_per_pixel = 3;
    let frame = |cache: &mut Pipelines, rows: Option<u32>| {
        let opts = RenderOptions {
            band_rows: rows,
            ..RenderOptions::default()
        };
        let mut fr = Renderer::with_pipelines(&gpu.device, &gpu.queue, &scene, &opts, cache).unwrap();
        fr.render_frame(&scene.camera).unwrap();
        (fr.read_back().unwrap(), fr.stats.bands)
    };
    let (whole, bands) = frame(cache, None);
    assert_eq!(bands, 1);
    assert!(whole.pixels.iter().any(|p| p[0] > 0.0), "a black stage");
    for (rows, want_bands) in [(5, 8), (1, 36), (36, 1), (100, 1)] {
        let (img, bands) = frame(cache, Some(rows));
        assert_eq!(bands, want_bands, "band_rows {rows}");
        assert!(
            img == whole,
            "band_rows {rows}: the tiled stage differs from the untiled one"
        );
    }
    let opts = RenderOptions {
        band_rows: Some(0),
        ..RenderOptions::default()
    };
    let e = Renderer::with_pipelines(&gpu.device, &gpu.queue, &scene, &opts, cache)
        .err()
        .expect("band_rows 0 is refused");
    assert!(e.to_string().contains("band_rows"), "{e}");

    // the device's limit: 40x23 pixels, 2 samples each, 16 bytes a sample
    let cheap = small_closed_form_scene();
    let row = 40 * 2 * 16u64;
    let whole = cache
        .render(&gpu.device, &gpu.queue, &cheap, &RenderOptions::default())
        .unwrap();
    assert_eq!(whole.stats.bands, 1);
    let (device, queue) = pollster::block_on(async {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapter = instance
            .request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                ..Default::default()
            })
            .await
            .unwrap();
        let limits = wgpu::Limits {
            max_storage_buffer_binding_size: 7 * row,
            ..airlight_gpu::device::required_limits(&adapter)
        };
        adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("small storage bindings"),
                required_limits: limits,
                ..Default::default()
            })
            .await
            .unwrap()
    });
    assert_eq!(device.limits().max_storage_buffer_binding_size, 7 * row);
    let mut small = Pipelines::new();
    let tiled = small
        .render(&device, &queue, &cheap, &RenderOptions::default())
        .unwrap();
    assert_eq!(tiled.stats.bands, 4, "23 rows in bands of 7");
    assert!(whole.image.pixels.iter().any(|p| p[2] > 0.0), "a black scene");
    assert!(
        tiled.image == whole.image,
        "the frame tiled by the device's limit differs from the untiled one"
    );
    eprintln!(
        "tiling: the stage in bands of 5 and 1 rows and a scene tiled by a {}-byte binding limit (4 bands) equal their untiled frames bit for bit",
        7 * row
    );
}

/// The scene and the lights' constants bound as uniform pages (the default
/// where they fit), as storage buffers (`RenderOptions::storage_buffers`) or
/// over several small pages (`uniform_page`) read the same values, so the
/// frames agree bit for bit: the stage at 64x36 with 3 samples (its default
/// pipelines compiled above) over four pages of 128 vec4s, and the tiling
/// test's small scene of the closed-form variant (`small_closed_form_scene`,
/// its pipelines compiled there) over one page, over two to four, with too
/// many pages (the scene falls back to a storage buffer, the
/// lights stay uniform) and all storage. The 100-light street of
/// example_scenes_match_the_cpu_renderer takes three pages of 4096 on
/// lavapipe.
fn buffer_layouts_give_the_same_frame(cache: &mut Pipelines, gpu: &airlight_gpu::Gpu) {
    let frame = |cache: &mut Pipelines, scene: &Scene, storage: bool, page: Option<u32>| {
        let opts = RenderOptions {
            storage_buffers: storage,
            uniform_page: page,
            ..RenderOptions::default()
        };
        let mut fr = Renderer::with_pipelines(&gpu.device, &gpu.queue, scene, &opts, cache).unwrap();
        fr.render_frame(&scene.camera).unwrap();
        (fr.read_back().unwrap(), fr.buffer_layout())
    };
    let mut stage = common::scene("stage.toml", 64, 36, Method::Auto { tolerance: 1e-4 });
    stage.settings.samples_per_pixel = 3;
    let (whole, l0) = frame(cache, &stage, false, None);
    assert_eq!(l0.scene_pages, 1, "{l0:?}");
    assert!(l0.lights > 0, "{l0:?}");
    assert!(whole.pixels.iter().any(|p| p[0] > 0.0), "a black stage");
    let (paged, l1) = frame(cache, &stage, false, Some(128));
    assert_eq!((l1.scene_pages, l1.page), (4, 128), "{l1:?}");
    assert!(
        paged == whole,
        "the stage over four uniform pages differs from one page"
    );

    let cheap = small_closed_form_scene();
    let (one, c0) = frame(cache, &cheap, false, None);
    assert_eq!(c0.scene_pages, 1, "{c0:?}");
    assert!(one.pixels.iter().any(|p| p[2] > 0.0), "a black scene");
    let mut seen = vec![format!("{c0:?}")];
    // the smallest page of 4, 8, ... that holds the scene in at most four
    let mut multi = None;
    for page in [4, 8, 16, 32, 64] {
        let (img, l) = frame(cache, &cheap, false, Some(page));
        if l.scene_pages == 0 {
            continue;
        }
        assert!(img == one, "{l:?}: the frame differs from the one-page frame");
        seen.push(format!("{l:?}"));
        multi = Some(l);
        break;
    }
    let multi = multi.expect("a page size that splits the small scene over two to four pages");
    assert!((2..=4).contains(&multi.scene_pages), "{multi:?}");
    for (storage, page) in [(false, Some(1)), (true, None)] {
        let (img, l) = frame(cache, &cheap, storage, page);
        if storage {
            assert_eq!(l, BufferLayout::STORAGE);
        } else {
            assert_eq!((l.scene_pages, l.lights > 0), (0, true), "{l:?}");
        }
        assert!(img == one, "{l:?}: the frame differs from the one-page frame");
        seen.push(format!("{l:?}"));
    }
    eprintln!("buffer layouts: the stage over 1 and 4 uniform pages, a small scene over {seen:?}: the same frames bit for bit");
}

/// The camera looks almost straight at lights (docs/gpu.md, "The ray-light
/// frame on the device"): five lights placed in f64 so that the first sample
/// (offset (1/6, 1/6), not an f32 number) of five pixels passes at
/// `h / |l - o|` from about 1e-7 to 1e-3 of each; the sample's `1/h`
/// air-light dominates its pixel. Against the CPU renderer at tolerance 1e-6,
/// every pixel is within 1e-3 where the frame is formed from pixel offsets
/// (the default), and the plain f32 cross product (`RenderOptions::plain_frame`,
/// the same pipeline) is not, at the smallest `h`. `stage_variant` false: the
/// tiling test's closed-form variant (isotropic, point lights, no volumetric
/// shadows); true: the stage's (HG, cos^e spots aimed back at the camera and
/// a cone over a ball that shadows the fog), so no new pipeline.
fn rays_aimed_at_lights(cache: &mut Pipelines, gpu: &airlight_gpu::Gpu, stage_variant: bool) {
    let (w, h, spp) = (32u32, 18u32, 3u32);
    let (pos, look) = ([0.2, 1.0, -10.0], [0.0, 1.3, 0.0]);
    let camera = Camera::new(pos, look, [0.0, 1.0, 0.0], 40.0, w, h).unwrap();
    let (sx, sy) = airlight_core::scene::sample_offset(0, spp);
    // (pixel, offset of the light's image from the sample in pixels, distance)
    let aims = [
        ((5u32, 4u32), 2.5e-6, 7.0),
        ((12, 9), 2.5e-5, 9.0),
        ((20, 5), 2.5e-4, 11.0),
        ((26, 12), 2.5e-3, 8.0),
        ((8, 14), 2.0e-2, 10.0),
    ];
    let mut text = format!(
        "[camera]\nposition = {pos:?}\nlook_at = {look:?}\nfov_y = 40.0\nwidth = {w}\nheight = {h}\n[medium]\n"
    );
    if stage_variant {
        text.push_str(
            "sigma_s = [0.05, 0.052, 0.056]\nsigma_t = [0.06, 0.062, 0.066]\nphase = { type = \"hg\", g = 0.55 }\n",
        );
    } else {
        text.push_str("sigma_s = [0.05, 0.04, 0.03]\nsigma_t = [0.08, 0.07, 0.06]\n");
    }
    let mut lights = Vec::new();
    for &((i, j), off, dist) in &aims {
        let d = camera.direction(i, j, sx + off, sy - 0.6 * off);
        let l = [pos[0] + dist * d[0], pos[1] + dist * d[1], pos[2] + dist * d[2]];
        lights.push(l);
        if stage_variant {
            let back = [-d[0], -d[1], -d[2]];
            text.push_str(&format!(
                "[[lights]]\ntype = \"spot\"\nposition = {l:?}\ndirection = {back:?}\nintensity = [30.0, 20.0, 10.0]\n\
                 profile = {{ type = \"cos_power\", exponent = 8.0 }}\n"
            ));
        } else {
            text.push_str(&format!(
                "[[lights]]\ntype = \"point\"\nposition = {l:?}\nintensity = [30.0, 20.0, 10.0]\n"
            ));
        }
    }
    if stage_variant {
        text.push_str(
            "[[lights]]\ntype = \"spot\"\nposition = [3.0, 6.0, 2.0]\ndirection = [0.0, -1.0, 0.0]\nintensity = 200.0\n\
             profile = { type = \"cone\", inner_angle = 10.0, outer_angle = 20.0 }\n\
             [[objects]]\ntype = \"sphere\"\ncenter = [3.0, 1.0, 2.0]\nradius = 0.8\nalbedo = 0.5\n",
        );
    }
    text.push_str("[[objects]]\ntype = \"plane\"\npoint = [0.0, -2.0, 0.0]\nnormal = [0.0, 1.0, 0.0]\nalbedo = 0.4\n");
    text.push_str(&format!("[render]\nsamples_per_pixel = {spp}\n"));
    if stage_variant {
        text.push_str("method = \"auto\"\ntolerance = 1e-4\n");
    } else {
        text.push_str("volumetric_shadows = false\n");
    }
    let scene = airlight_scene::from_str(&text, airlight_scene::Format::Toml).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(scene.has_volumetric_shadows(), stage_variant);
    let name = if stage_variant {
        "aimed (stage variant)"
    } else {
        "aimed (closed form)"
    };
    // h / |l - o| of each aimed sample, in f64
    let o = camera.position();
    let mut ratios = Vec::new();
    for (k, &((i, j), _, _)) in aims.iter().enumerate() {
        let d = camera.direction(i, j, sx, sy);
        let q = [lights[k][0] - o[0], lights[k][1] - o[1], lights[k][2] - o[2]];
        let c = [
            q[1] * d[2] - q[2] * d[1],
            q[2] * d[0] - q[0] * d[2],
            q[0] * d[1] - q[1] * d[0],
        ];
        let n = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        ratios.push(n(c) / n(q));
    }
    assert!(
        ratios[0] >= 1e-7 && ratios[0] < 3e-7 && ratios[4] > 3e-4 && ratios[4] <= 1e-3,
        "{name}: h / |l - o| {ratios:?}"
    );
    let mut reference = scene.clone();
    reference.settings.method = Method::Auto { tolerance: 1e-6 };
    let render = |cache: &mut Pipelines, plain: bool| {
        let opts = RenderOptions {
            plain_frame: plain,
            ..RenderOptions::default()
        };
        cache.render(&gpu.device, &gpu.queue, &scene, &opts).unwrap().image
    };
    let offsets = render(cache, false);
    let plain = render(cache, true);
    let err = |img: &airlight_gpu::Image, i: u32, j: u32| {
        let want = reference.pixel(i, j).unwrap().radiance();
        let g = img.pixels[(j * w + i) as usize];
        (0..3)
            .map(|c| (g[c] as f64 - want[c]).abs() / want[c].abs().max(FLOOR))
            .fold(0.0f64, f64::max)
    };
    let mut worst = (0.0f64, 0u32, 0u32);
    for j in 0..h {
        for i in 0..w {
            let e = err(&offsets, i, j);
            if e > worst.0 {
                worst = (e, i, j);
            }
        }
    }
    let mut plain_errs = Vec::new();
    for (k, &((i, j), _, _)) in aims.iter().enumerate() {
        let (e_new, e_old) = (err(&offsets, i, j), err(&plain, i, j));
        eprintln!(
            "  {name}: pixel ({i}, {j}), h / |l - o| = {:.2e}: offsets {e_new:.2e}, plain q x d {e_old:.2e}",
            ratios[k]
        );
        plain_errs.push(e_old);
    }
    eprintln!(
        "{name}: worst pixel ({}, {}) error {:.2e} with the offset frame",
        worst.1, worst.2, worst.0
    );
    assert!(
        worst.0 <= REL,
        "{name}: pixel ({}, {}) error {:.2e}",
        worst.1,
        worst.2,
        worst.0
    );
    assert!(
        plain_errs[0] > REL && plain_errs[1] > REL,
        "{name}: the plain cross product is within {REL:e} at h / |l - o| ~ 1e-7, 1e-6: {plain_errs:?}"
    );
}
