//! Frame time of the concert stage (examples/stage.toml, 960x540, 1 spp,
//! auto tolerance, 1e-4 unless given) on the GPU renderer and on the CPU
//! renderer in the same run, alternating GPU and CPU frames REPEATS times (3
//! unless given) and printing the medians:
//!
//!     cargo run --release -p airlight-gpu --example stage_timing [-- WIDTH HEIGHT [TOL [REPEATS [shadows|open]]]]
//!
//! Both renderers draw volumetric shadows (the scene's default) unless the
//! fifth argument is `open`.
//!
//! The GPU frames go through the frame API: one [`Renderer`] built once,
//! then per frame `render_frame` (one submission) and `read_back`. The GPU
//! pipelines are compiled first by a 16x9 warm-up render (lavapipe
//! compiles a series variant in 10-30 s at its first dispatch); the GPU frame
//! time is then measured warm. The CPU renderer is airlight-core's
//! `Scene::pixel` over rows shared by all cores (std threads; the CLI does the
//! same with rayon). Also prints the per-pixel agreement of the two images.

use std::time::Instant;

mod common;

use airlight_core::Method;
use airlight_gpu::{Gpu, Pipelines, RenderOptions, Renderer};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (w, h) = if args.len() >= 2 {
        (args[0].parse().expect("WIDTH"), args[1].parse().expect("HEIGHT"))
    } else {
        (960u32, 540u32)
    };
    let tol: f64 = args.get(2).map(|a| a.parse().expect("TOL")).unwrap_or(1e-4);
    let repeats: usize = args.get(3).map(|a| a.parse().expect("REPEATS")).unwrap_or(3);
    let shadows = match args.get(4).map(String::as_str) {
        None | Some("shadows") => true,
        Some("open") => false,
        Some(other) => panic!("SHADOWS: shadows or open, not {other:?}"),
    };
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/stage.toml");
    let method = Method::Auto { tolerance: tol };
    let load = |width, height| {
        let o = airlight_scene::Overrides {
            width: Some(width),
            height: Some(height),
            ..Default::default()
        };
        let mut scene = airlight_scene::load_with(Some(&path), &o).unwrap_or_else(|e| panic!("{e}"));
        scene.settings.method = method;
        scene.prepare();
        scene.settings.volumetric_shadows = shadows;
        scene
    };
    let scene = load(w, h);
    let small = load(16, 9);

    let gpu = Gpu::new().expect("a GPU adapter (lavapipe: apt-get install mesa-vulkan-drivers)");
    let mut r = Pipelines::new();
    let t = Instant::now();
    r.render(&gpu.device, &gpu.queue, &small, &RenderOptions::default())
        .unwrap();
    let warm_s = t.elapsed().as_secs_f64();

    let threads = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    let (wu, hu) = (w as usize, h as usize);
    let cpu_frame = || common::cpu_image(&scene, threads);
    let (mut gpu_times, mut cpu_times) = (Vec::new(), Vec::new());
    let (mut gpu_cpu_s, mut cpu_cpu_s) = (Vec::new(), Vec::new());
    let mut fr = Renderer::with_pipelines(&gpu.device, &gpu.queue, &scene, &RenderOptions::default(), &mut r).unwrap();
    let mut g = None;
    let mut rows = Vec::new();
    let (mut host_s, mut submit_s) = (0.0, 0.0);
    let mut rb_times = Vec::new();
    for _ in 0..repeats.max(1) {
        let c0 = common::process_cpu_s();
        let t = Instant::now();
        fr.render_frame(&scene.camera).unwrap();
        host_s = fr.stats.build_s;
        fr.wait().unwrap();
        submit_s = t.elapsed().as_secs_f64();
        g = Some(fr.read_back().unwrap());
        gpu_times.push(t.elapsed().as_secs_f64());
        rb_times.push(t.elapsed().as_secs_f64() - submit_s);
        let c1 = common::process_cpu_s();
        let t = Instant::now();
        rows = cpu_frame();
        cpu_times.push(t.elapsed().as_secs_f64());
        gpu_cpu_s.push(c1 - c0);
        cpu_cpu_s.push(common::process_cpu_s() - c1);
    }
    let g = g.unwrap();
    let median = |v: &mut Vec<f64>| {
        v.sort_by(|a, b| a.partial_cmp(b).unwrap());
        v[v.len() / 2]
    };
    let gpu_s = median(&mut gpu_times);
    let rb_s = median(&mut rb_times);
    let cpu_s = median(&mut cpu_times);
    let gpu_c = median(&mut gpu_cpu_s);
    let cpu_c = median(&mut cpu_cpu_s);

    let mut n_ok = 0usize;
    let mut worst = 0.0f64;
    for (got, want) in g.pixels.iter().zip(&rows) {
        let e = common::pixel_error(*got, *want);
        worst = worst.max(e);
        n_ok += (e <= 1e-3) as usize;
    }
    println!(
        "scene: examples/stage.toml at {w}x{h}, 1 spp, auto {tol:e}, {} alternating GPU/CPU frames",
        gpu_times.len()
    );
    println!("adapter: {}", gpu.adapter_name);
    println!("gpu warm-up (16x9, pipeline compilation): {warm_s:.2} s");
    println!(
        "gpu frame through Renderer::render_frame + read_back (median; last: render_frame to the end of poll {submit_s:.3} s, \
         host {host_s:.4} s = per-frame constants + recording; {} segments): {gpu_s:.3} s\n\
         gpu frames: {gpu_times:.3?}; read_back (median) {rb_s:.3} s",
        fr.stats.gpu_jobs
    );
    println!("cpu frame (median, {threads} threads, Scene::pixel): {cpu_s:.3} s\ncpu frames: {cpu_times:.3?}");
    println!("cpu / gpu: {:.2}x", cpu_s / gpu_s);
    println!(
        "processor time (user + system, all threads; less sensitive to other load than wall time): \
         gpu frame {gpu_c:.3} s, cpu frame {cpu_c:.3} s, cpu / gpu {:.2}x",
        cpu_c / gpu_c
    );
    println!(
        "agreement: {n_ok}/{} pixels within 1e-3 relative (floor 1e-6), max {worst:.2e}",
        wu * hu
    );
}
