//! The air-light from a shader of one's own: [`airlight_gpu::api::library`]
//! gives the WGSL of `airlight_segment` for the medium's phase family and the
//! lights' profiles; this example appends a minimal compute kernel of its own
//! (its own bindings: rays, lights, medium, output), builds the pipeline with
//! plain wgpu calls, runs it on N random rays from one origin (some bounded,
//! some unbounded) through an RGB Henyey-Greenstein fog lit by a cone spot, a
//! `cos^e` spot and a point light, and compares every ray with the f64 core
//! (`airlight_rgb`, auto at 1e-10):
//!
//!     cargo run --release -p airlight-gpu --example user_shader [-- N [TOL]]
//!
//! (N = 4096 rays, TOL = 1e-4 unless given.) It prints the worst and the 99th
//! percentile relative error over the rays whose reference is above 1e-30,
//! and the compilation and dispatch times.

use std::time::Instant;

use airlight_core::{airlight_rgb, Light, MediumRgb, Method, Phase, Profile, Ray};
use airlight_gpu::api::{library, AirlightLight, AirlightMedium};
use airlight_gpu::Gpu;
use wgpu::util::DeviceExt;

/// The user's part of the shader: its bindings and its kernel. Anything
/// goes here except the library's own names.
const USER_WGSL: &str = r#"
@group(0) @binding(0) var<storage, read> user_rays: array<vec4f>;
@group(0) @binding(1) var<storage, read> user_lights: array<AirlightLight>;
@group(0) @binding(2) var<storage, read> user_medium: AirlightMedium;
@group(0) @binding(3) var<storage, read_write> user_out: array<vec4f>;

@compute @workgroup_size(64)
fn user_main(@builtin(global_invocation_id) id: vec3u) {
    let i = id.x;
    if (i >= arrayLength(&user_rays)) {
        return;
    }
    let r = user_rays[i];
    var rgb = vec3f(0.0);
    for (var k = 0u; k < arrayLength(&user_lights); k++) {
        rgb = rgb + airlight_segment(r.xyz, 0.0, r.w, user_lights[k], user_medium);
    }
    user_out[i] = vec4f(rgb, 0.0);
}
"#;

struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let n: usize = args.first().map(|a| a.parse().expect("N")).unwrap_or(4096).max(1);
    let tol: f64 = args.get(1).map(|a| a.parse().expect("TOL")).unwrap_or(1e-4);

    let medium = MediumRgb::new(
        [0.03, 0.04, 0.05],
        [0.04, 0.05, 0.07],
        Phase::HenyeyGreenstein { g: 0.6 },
    )
    .expect("medium");
    let lights = [
        (
            Light::spot(
                [0.5, 4.0, 6.0],
                [0.0, -1.0, 0.1],
                Profile::cone(15.0, 25.0).expect("cone"),
            )
            .expect("spot"),
            [300.0, 250.0, 200.0],
        ),
        (
            Light::spot(
                [-3.0, 2.0, 9.0],
                [0.3, -0.2, -1.0],
                Profile::CosPower { exponent: 20.0 },
            )
            .expect("spot"),
            [80.0, 120.0, 160.0],
        ),
        (Light::point([2.0, 1.0, 3.0]).expect("point"), [20.0, 20.0, 20.0]),
    ];
    let origin = [0.0, 1.5, 0.0];

    let gpu = Gpu::new().expect("a GPU adapter (lavapipe: apt-get install mesa-vulkan-drivers)");
    let (device, queue) = (&gpu.device, &gpu.queue);
    let only: Vec<Light> = lights.iter().map(|(l, _)| *l).collect();
    let src = format!("{}\n{USER_WGSL}", library(&medium, &only, tol).expect("library"));

    let tc = Instant::now();
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("user shader"),
        source: wgpu::ShaderSource::Wgsl(src.into()),
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some("user pipeline"),
        layout: None,
        module: &module,
        entry_point: Some("user_main"),
        compilation_options: Default::default(),
        cache: None,
    });

    // the rays: random directions in the forward half-space, every third unbounded
    let mut rng = Lcg(7);
    let mut rays = Vec::with_capacity(n);
    for i in 0..n {
        let d = loop {
            let v = [2.0 * rng.next() - 1.0, 2.0 * rng.next() - 1.0, rng.next()];
            let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            if l > 0.1 && l <= 1.0 {
                break [v[0] / l, v[1] / l, v[2] / l];
            }
        };
        let t_max = if i % 3 == 0 {
            f64::INFINITY
        } else {
            1.0 + 30.0 * rng.next()
        };
        rays.push((d, t_max));
    }
    let ray_data: Vec<[f32; 4]> = rays
        .iter()
        .map(|(d, t)| {
            [
                d[0] as f32,
                d[1] as f32,
                d[2] as f32,
                if t.is_finite() { *t as f32 } else { -1.0 },
            ]
        })
        .collect();
    let light_data: Vec<AirlightLight> = lights
        .iter()
        .map(|(l, i)| AirlightLight::new(l, *i, origin).expect("light"))
        .collect();
    let medium_data = AirlightMedium::new(&medium);
    let storage = |label: &str, bytes: &[u8]| {
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents: bytes,
            usage: wgpu::BufferUsages::STORAGE,
        })
    };
    let b_rays = storage("rays", bytemuck::cast_slice(&ray_data));
    let b_lights = storage("lights", bytemuck::cast_slice(&light_data));
    let b_medium = storage("medium", bytemuck::bytes_of(&medium_data));
    let size = (n * 16) as u64;
    let b_out = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("out"),
        size,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let b_read = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("read"),
        size,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("user bindings"),
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: b_rays.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: b_lights.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 2,
                resource: b_medium.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 3,
                resource: b_out.as_entire_binding(),
            },
        ],
    });
    let run = |label: &str| {
        let t = Instant::now();
        let mut enc = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some(label) });
        {
            let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some(label),
                timestamp_writes: None,
            });
            pass.set_pipeline(&pipeline);
            pass.set_bind_group(0, &bind, &[]);
            pass.dispatch_workgroups((n as u32).div_ceil(64), 1, 1);
        }
        enc.copy_buffer_to_buffer(&b_out, 0, &b_read, 0, size);
        queue.submit([enc.finish()]);
        let slice = b_read.slice(..);
        slice.map_async(wgpu::MapMode::Read, |r| r.expect("map"));
        device.poll(wgpu::PollType::wait_indefinitely()).expect("poll");
        let out: Vec<[f32; 4]> = bytemuck::cast_slice(&slice.get_mapped_range().expect("mapped")).to_vec();
        b_read.unmap();
        (out, t.elapsed().as_secs_f64())
    };
    run("first dispatch (compiles)");
    let compile_s = tc.elapsed().as_secs_f64();
    let (out, run_s) = run("dispatch");

    let method = Method::Auto { tolerance: 1e-10 };
    let mut errs = Vec::new();
    let mut zero_where_lit = 0;
    for ((d, t_max), got) in rays.iter().zip(&out) {
        let ray = Ray::new(origin, *d, 0.0, *t_max).expect("ray");
        let mut want = [0.0f64; 3];
        for (l, i) in &lights {
            let v = airlight_rgb(&ray, &medium, l, *i, &method).expect("reference");
            for c in 0..3 {
                want[c] += v[c];
            }
        }
        for c in 0..3 {
            if want[c] > 1e-30 {
                errs.push((got[c] as f64 - want[c]).abs() / want[c]);
                if got[c] == 0.0 {
                    zero_where_lit += 1;
                }
            }
        }
    }
    errs.sort_by(|a, b| a.total_cmp(b));
    println!(
        "adapter {}; {n} rays x {} lights, library planned for tolerance {tol:e}",
        gpu.adapter_name,
        lights.len()
    );
    println!(
        "relative error against the f64 core: p99 {:.2e}, max {:.2e} over {} channels; {} zero where lit",
        errs[(errs.len() * 99 / 100).min(errs.len() - 1)],
        errs[errs.len() - 1],
        errs.len(),
        zero_where_lit
    );
    println!(
        "first dispatch (module and pipeline compilation included) {compile_s:.2} s; then one dispatch {:.1} ms",
        run_s * 1e3
    );
}
