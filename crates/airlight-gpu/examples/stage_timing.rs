//! Frame time of the concert stage (examples/stage.toml, 960x540, 1 spp,
//! auto 1e-4) on the GPU renderer and on the CPU renderer in the same run:
//!
//!     CARGO_TARGET_DIR=/work/target-gpu cargo run --release -p airlight-gpu --example stage_timing [-- WIDTH HEIGHT]
//!
//! The GPU pipelines are compiled first by a 16x9 warm-up render (lavapipe
//! compiles a series variant in 10-30 s at its first dispatch); the GPU frame
//! time is then measured warm. The CPU renderer is airlight-core's
//! `Scene::pixel` over rows shared by all cores (std threads; the CLI does the
//! same with rayon). Also prints the per-pixel agreement of the two images.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use airlight_core::Method;
use airlight_gpu::{Gpu, RenderOptions, Renderer};

fn main() {
    let args: Vec<u32> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("WIDTH HEIGHT"))
        .collect();
    let (w, h) = if args.len() == 2 {
        (args[0], args[1])
    } else {
        (960, 540)
    };
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/stage.toml");
    let method = Method::Auto { tolerance: 1e-4 };
    let load = |width, height| {
        let o = airlight_scene::Overrides {
            width: Some(width),
            height: Some(height),
            ..Default::default()
        };
        let mut scene = airlight_scene::load_with(Some(&path), &o).unwrap_or_else(|e| panic!("{e}"));
        scene.settings.method = method;
        scene
    };
    let scene = load(w, h);
    let small = load(16, 9);

    let gpu = Gpu::new().expect("a GPU adapter (lavapipe: apt-get install mesa-vulkan-drivers)");
    let mut r = Renderer::new();
    let t = Instant::now();
    r.render(&gpu.device, &gpu.queue, &small, &RenderOptions::default())
        .unwrap();
    let warm_s = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let g = r
        .render(&gpu.device, &gpu.queue, &scene, &RenderOptions::default())
        .unwrap();
    let gpu_s = t.elapsed().as_secs_f64();
    let st = g.stats;

    let threads = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    let (wu, hu) = (w as usize, h as usize);
    let next = AtomicUsize::new(0);
    let t = Instant::now();
    let rows: Vec<Vec<(usize, Vec<[f64; 3]>)>> = std::thread::scope(|s| {
        let hs: Vec<_> = (0..threads)
            .map(|_| {
                s.spawn(|| {
                    let mut mine = Vec::new();
                    loop {
                        let j = next.fetch_add(1, Ordering::Relaxed);
                        if j >= hu {
                            break;
                        }
                        let row = (0..wu)
                            .map(|i| scene.pixel(i as u32, j as u32).unwrap().radiance())
                            .collect();
                        mine.push((j, row));
                    }
                    mine
                })
            })
            .collect();
        hs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let cpu_s = t.elapsed().as_secs_f64();

    let mut n_ok = 0usize;
    let mut worst = 0.0f64;
    for (j, row) in rows.iter().flatten() {
        for (i, want) in row.iter().enumerate() {
            let got = g.image.pixels[j * wu + i];
            let mut e = 0.0f64;
            for c in 0..3 {
                e = e.max((got[c] as f64 - want[c]).abs() / want[c].abs().max(1e-6));
            }
            worst = worst.max(e);
            n_ok += (e <= 1e-3) as usize;
        }
    }
    println!("scene: examples/stage.toml at {w}x{h}, 1 spp, auto 1e-4");
    println!("adapter: {}", gpu.adapter_name);
    println!("gpu warm-up (16x9, pipeline compilation): {warm_s:.2} s");
    println!(
        "gpu frame: {:.3} s = render pass {:.3} s + host job building {:.3} s + eval {:.3} s ({} eval jobs, {} on the host)",
        gpu_s, st.shade_s, st.build_s, st.eval_s, st.gpu_jobs, st.host_jobs
    );
    println!("cpu frame: {cpu_s:.3} s ({threads} threads, Scene::pixel)");
    println!("cpu / gpu: {:.2}x", cpu_s / gpu_s);
    println!(
        "agreement: {n_ok}/{} pixels within 1e-3 relative (floor 1e-6), max {worst:.2e}",
        wu * hu
    );
}
