//! Frame times of the frame API ([`airlight_gpu::Renderer::render_frame`]):
//! the concert stage (examples/stage.toml) and the 100-spotlight street
//! (examples/street.toml), WIDTH x HEIGHT (1920x1080 unless given), FRAMES
//! frames each (60 unless given), tolerance TOL (the scenes' 1e-4 unless
//! given), printing per scene the median device time per frame and the
//! median host time per frame:
//!
//!     cargo run --release -p airlight-gpu --example frame_times [-- WIDTH HEIGHT [FRAMES [TOL [SCENES]]]]
//!
//! SCENES: comma-separated files of examples/ (default `stage.toml,street.toml`;
//! `road.toml,road_ies.toml` compares the road's cone lamps with IES lanterns;
//! a name ending in `:open` renders that scene with `volumetric_shadows = false`,
//! so `stage.toml,stage.toml:open` gives the cost of the volumetric shadows).
//!
//! Device time: timestamp queries around the frame's compute pass where the
//! adapter has `wgpu::Features::TIMESTAMP_QUERY`, else the wall time from the
//! submission to the end of `poll(wait)`; wall: that wall time, always (on
//! lavapipe the timestamps leave out most of the dispatches' work, so wall
//! is the figure there; `airlight_gpu::timing`). Host time: `render_frame` itself
//! (per-frame constants, recording, submission). The first frame of each
//! scene (pipeline compilation, lavapipe: 10-30 s) is reported apart and
//! left out of the medians. The camera moves a little every frame, so each
//! frame uploads its constants.

use std::time::Instant;

use airlight_core::scene::{Camera, Scene};
use airlight_core::Method;
use airlight_gpu::timing::median;
use airlight_gpu::{FrameTimer, Gpu, Pipelines, RenderOptions, Renderer};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (w, h) = if args.len() >= 2 {
        (args[0].parse().expect("WIDTH"), args[1].parse().expect("HEIGHT"))
    } else {
        (1920u32, 1080u32)
    };
    let frames: usize = args.get(2).map(|a| a.parse().expect("FRAMES")).unwrap_or(60).max(1);
    let tol: Option<f64> = args.get(3).map(|a| a.parse().expect("TOL"));
    let scenes: Vec<String> = args
        .get(4)
        .map(|a| a.split(',').map(str::to_string).collect())
        .unwrap_or_else(|| vec!["stage.toml".into(), "street.toml".into()]);

    let gpu = Gpu::with_timestamps().expect("a GPU adapter (lavapipe: apt-get install mesa-vulkan-drivers)");
    let (device, queue) = (&gpu.device, &gpu.queue);
    let timer = FrameTimer::new(device, queue);
    println!(
        "adapter: {}; device time from {}",
        gpu.adapter_name,
        timer.clock().describe()
    );

    let mut cache = Pipelines::new();
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    for entry in &scenes {
        let (file, open) = match entry.strip_suffix(":open") {
            Some(f) => (f, true),
            None => (entry.as_str(), false),
        };
        let o = airlight_scene::Overrides {
            width: Some(w),
            height: Some(h),
            ..Default::default()
        };
        let mut scene: Scene = airlight_scene::load_with(Some(&root.join(file)), &o).unwrap_or_else(|e| panic!("{e}"));
        if let Some(t) = tol {
            scene.settings.method = Method::Auto { tolerance: t };
            scene.prepare();
        }
        if open {
            scene.settings.volumetric_shadows = false;
        }
        let c0 = scene.camera;
        let opts = RenderOptions::default();
        let t = Instant::now();
        let mut r = Renderer::with_pipelines(device, queue, &scene, &opts, &mut cache).expect("renderer");
        r.render_frame(&c0).expect("frame");
        r.wait().expect("wait");
        let first_s = t.elapsed().as_secs_f64();
        let (mut dev, mut host, mut wall, mut build) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for f in 0..frames {
            // a small dolly along the view, so every frame has new constants
            let p = c0.position();
            let fw = c0.forward();
            let s = 0.01 * (f + 1) as f64;
            let pos = [p[0] + s * fw[0], p[1] + s * fw[1], p[2] + s * fw[2]];
            let at = [pos[0] + fw[0], pos[1] + fw[1], pos[2] + fw[2]];
            let cam = Camera::new(pos, at, [0.0, 1.0, 0.0], c0.fov_y(), w, h).expect("camera");
            let ft = timer.frame(device, queue, &mut r, &cam).expect("frame");
            dev.push(ft.device_s);
            host.push(ft.host_s);
            build.push(ft.build_s);
            wall.push(ft.wall_s);
        }
        println!(
            "{entry} {w}x{h}, {} lights{}: first frame (compilation) {:.3} s; median over {frames} frames: device {:.3} ms, wall {:.3} ms, host {:.3} ms (before the submission {:.3} ms)",
            scene.lights.len(),
            if scene.has_volumetric_shadows() { ", volumetric shadows" } else { "" },
            first_s,
            median(&dev).expect("frames") * 1e3,
            median(&wall).expect("frames") * 1e3,
            median(&host).expect("frames") * 1e3,
            median(&build).expect("frames") * 1e3
        );
    }
}
