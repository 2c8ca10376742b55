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
//! submission to the end of `poll(wait)`. Host time: `render_frame` itself
//! (per-frame constants, recording, submission). The first frame of each
//! scene (pipeline compilation, lavapipe: 10-30 s) is reported apart and
//! left out of the medians. The camera moves a little every frame, so each
//! frame uploads its constants.

use std::time::Instant;

use airlight_core::scene::{Camera, Scene};
use airlight_core::Method;
use airlight_gpu::{Pipelines, RenderOptions, Renderer};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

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

    let (device, queue, name, timestamps) = pollster::block_on(async {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapter = instance
            .request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                ..Default::default()
            })
            .await
            .expect("a GPU adapter (lavapipe: apt-get install mesa-vulkan-drivers)");
        let want = wgpu::Features::TIMESTAMP_QUERY;
        let ts = adapter.features().contains(want);
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("frame_times"),
                required_features: if ts { want } else { wgpu::Features::empty() },
                required_limits: airlight_gpu::device::required_limits(&adapter),
                ..Default::default()
            })
            .await
            .expect("a device");
        let info = adapter.get_info();
        (device, queue, format!("{} ({:?})", info.name, info.backend), ts)
    });
    println!(
        "adapter: {name}; device time from {}",
        if timestamps {
            "timestamp queries"
        } else {
            "wall time around submit + poll (no TIMESTAMP_QUERY)"
        }
    );
    let query = timestamps.then(|| {
        let set = device.create_query_set(&wgpu::QuerySetDescriptor {
            label: Some("frame"),
            ty: wgpu::QueryType::Timestamp,
            count: 2,
        });
        let resolve = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("timestamps"),
            size: 16,
            usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let read = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("timestamps read"),
            size: 16,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        (set, resolve, read)
    });
    let period_ns = queue.get_timestamp_period() as f64;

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
        }
        if open {
            scene.settings.volumetric_shadows = false;
        }
        let c0 = scene.camera.clone();
        let opts = RenderOptions::default();
        let t = Instant::now();
        let mut r = Renderer::with_pipelines(&device, &queue, &scene, &opts, &mut cache).expect("renderer");
        r.render_frame(&c0).expect("frame");
        r.wait().expect("wait");
        let first_s = t.elapsed().as_secs_f64();
        let (mut dev, mut host) = (Vec::new(), Vec::new());
        for f in 0..frames {
            // a small dolly along the view, so every frame has new constants
            let p = c0.position();
            let fw = c0.forward();
            let s = 0.01 * (f + 1) as f64;
            let pos = [p[0] + s * fw[0], p[1] + s * fw[1], p[2] + s * fw[2]];
            let at = [pos[0] + fw[0], pos[1] + fw[1], pos[2] + fw[2]];
            let cam = Camera::new(pos, at, [0.0, 1.0, 0.0], c0.fov_y(), w, h).expect("camera");
            let th = Instant::now();
            r.render_frame_timed(&cam, query.as_ref().map(|q| &q.0)).expect("frame");
            host.push(th.elapsed().as_secs_f64());
            if let Some((set, resolve, read)) = &query {
                let mut enc = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: None });
                enc.resolve_query_set(set, 0..2, resolve, 0);
                enc.copy_buffer_to_buffer(resolve, 0, read, 0, 16);
                queue.submit([enc.finish()]);
                let slice = read.slice(..);
                slice.map_async(wgpu::MapMode::Read, |_| {});
                r.wait().expect("wait");
                let ts: [u64; 2] = bytemuck::pod_read_unaligned(&slice.get_mapped_range().unwrap()[..16]);
                read.unmap();
                dev.push(ts[1].wrapping_sub(ts[0]) as f64 * period_ns * 1e-9);
            } else {
                r.wait().expect("wait");
                dev.push(th.elapsed().as_secs_f64());
            }
        }
        println!(
            "{entry} {w}x{h}, {} lights{}: first frame (compilation) {:.3} s; median over {frames} frames: device {:.3} ms, host {:.3} ms",
            scene.lights.len(),
            if scene.has_volumetric_shadows() { ", volumetric shadows" } else { "" },
            first_s,
            median(dev) * 1e3,
            median(host) * 1e3
        );
    }
}
