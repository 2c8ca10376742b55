//! The GPU renderer at a render tolerance against the CPU renderer at a
//! tight one, on the four example scenes (the accuracy target: GPU
//! within 1e-3 relative of the CPU renderer at 1e-6 on 99.9% of pixels):
//!
//!     cargo run --release -p airlight-gpu --example scene_accuracy [-- WIDTH HEIGHT GPU_TOL CPU_TOL]
//!
//! (defaults 320 180 1e-3 1e-6). Per pixel: the largest over channels of
//! `|gpu - cpu| / max(|cpu|, 1e-6)`; prints the share within 1e-3, the
//! median, the 99.9th percentile and the maximum, and both frame times.

use std::time::Instant;

mod common;

use airlight_core::Method;
use airlight_gpu::{Gpu, Pipelines, RenderOptions};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |i: usize, d: &str| args.get(i).cloned().unwrap_or_else(|| d.to_string());
    let w: u32 = arg(0, "320").parse().expect("WIDTH");
    let h: u32 = arg(1, "180").parse().expect("HEIGHT");
    let gpu_tol: f64 = arg(2, "1e-3").parse().expect("GPU_TOL");
    let cpu_tol: f64 = arg(3, "1e-6").parse().expect("CPU_TOL");
    let gpu = Gpu::new().expect("a GPU adapter (lavapipe: apt-get install mesa-vulkan-drivers)");
    println!(
        "adapter: {}; {w}x{h}, GPU auto {gpu_tol:e} against CPU auto {cpu_tol:e}",
        gpu.adapter_name
    );
    let mut r = Pipelines::new();
    let threads = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    for name in ["stage.toml", "park.toml", "lighthouse.toml", "road.toml"] {
        let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../../examples")
            .join(name);
        let load = |tolerance| {
            let o = airlight_scene::Overrides {
                width: Some(w),
                height: Some(h),
                ..Default::default()
            };
            let mut scene = airlight_scene::load_with(Some(&path), &o).unwrap_or_else(|e| panic!("{e}"));
            scene.settings.method = Method::Auto { tolerance };
            scene.prepare();
            scene
        };
        let (gs, cs) = (load(gpu_tol), load(cpu_tol));
        let t = Instant::now();
        let g = r
            .render(&gpu.device, &gpu.queue, &gs, &RenderOptions::default())
            .unwrap();
        let gpu_s = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let cpu = common::cpu_image(&cs, threads);
        let cpu_s = t.elapsed().as_secs_f64();
        let mut errs: Vec<f64> = g
            .image
            .pixels
            .iter()
            .zip(&cpu)
            .map(|(&gp, &cp)| common::pixel_error(gp, cp))
            .collect();
        errs.sort_by(|a, b| a.partial_cmp(b).unwrap());
        let n = errs.len();
        let within = errs.iter().filter(|&&e| e <= 1e-3).count();
        println!(
            "{name}: {within}/{n} pixels within 1e-3 ({:.4}%); median {:.2e}, p99.9 {:.2e}, max {:.2e}; gpu {gpu_s:.2} s, cpu {cpu_s:.2} s",
            100.0 * within as f64 / n as f64,
            errs[n / 2],
            errs[(n * 999 / 1000).min(n - 1)],
            errs[n - 1]
        );
    }
}
