//! Device setup, kept apart from the work: [`Gpu::new`] finds an adapter and
//! creates a device; everything else takes `(&wgpu::Device, &wgpu::Queue)`
//! so that an application with its own wgpu device can call it.

use crate::error::GpuError;

/// A device, its queue and the adapter's name.
pub struct Gpu {
    /// The logical device the crate's pipelines and buffers live on.
    pub device: wgpu::Device,
    /// Its queue: every submission of the crate goes here.
    pub queue: wgpu::Queue,
    /// e.g. "llvmpipe (LLVM 15.0.6, 256 bits)" for lavapipe.
    pub adapter_name: String,
}

/// The limits requested: WebGPU's defaults (every adapter wgpu supports
/// offers them), with storage and uniform buffers as large as the adapter
/// allows.
pub fn required_limits(adapter: &wgpu::Adapter) -> wgpu::Limits {
    let a = adapter.limits();
    wgpu::Limits {
        max_storage_buffer_binding_size: a.max_storage_buffer_binding_size,
        // the renderer's uniform pages of the scene (render.rs's buffer_layout)
        max_uniform_buffer_binding_size: a.max_uniform_buffer_binding_size,
        max_buffer_size: a.max_buffer_size,
        ..wgpu::Limits::downlevel_defaults()
    }
}

impl Gpu {
    /// The first adapter wgpu finds (env `WGPU_BACKEND`, `WGPU_ADAPTER_NAME`
    /// are honoured), with no optional features: the shaders need none.
    pub fn new() -> Result<Gpu, GpuError> {
        Gpu::with_optional_features(wgpu::Features::empty())
    }

    /// As [`Gpu::new`], with `TIMESTAMP_QUERY` where the adapter has it (for
    /// [`crate::timing::FrameTimer`]; `device.features()` tells).
    pub fn with_timestamps() -> Result<Gpu, GpuError> {
        Gpu::with_optional_features(wgpu::Features::TIMESTAMP_QUERY)
    }

    /// As [`Gpu::new`], with those of `wanted` the adapter has.
    fn with_optional_features(wanted: wgpu::Features) -> Result<Gpu, GpuError> {
        pollster::block_on(async {
            let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
            let adapter = instance
                .request_adapter(&wgpu::RequestAdapterOptions {
                    power_preference: wgpu::PowerPreference::HighPerformance,
                    force_fallback_adapter: false,
                    compatible_surface: None,
                    ..Default::default()
                })
                .await
                .map_err(|e| GpuError::NoAdapter(e.to_string()))?;
            let info = adapter.get_info();
            let (device, queue) = adapter
                .request_device(&wgpu::DeviceDescriptor {
                    label: Some("airlight-gpu"),
                    required_features: adapter.features() & wanted,
                    required_limits: required_limits(&adapter),
                    ..Default::default()
                })
                .await
                .map_err(|e| GpuError::Device(e.to_string()))?;
            Ok(Gpu {
                device,
                queue,
                adapter_name: format!("{} ({:?})", info.name, info.backend),
            })
        })
    }
}

/// For tests: a device, or `None` after printing that the test skips.
/// With `AIRLIGHT_REQUIRE_GPU=1` a missing adapter is a panic instead.
pub fn gpu_or_skip(test: &str) -> Option<Gpu> {
    match Gpu::new() {
        Ok(g) => Some(g),
        Err(e) => {
            if std::env::var("AIRLIGHT_REQUIRE_GPU").map(|v| v == "1").unwrap_or(false) {
                panic!("{test}: AIRLIGHT_REQUIRE_GPU=1 but {e}");
            }
            eprintln!("{test}: SKIPPED, {e}");
            None
        }
    }
}

/// Compiles a validated WGSL source into a compute pipeline with an
/// automatic layout.
pub fn pipeline(device: &wgpu::Device, src: &str, entry: &str, label: &str) -> Result<wgpu::ComputePipeline, GpuError> {
    crate::shader::validate(src)?;
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(src.into()),
    });
    Ok(device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some(label),
        layout: None,
        module: &module,
        entry_point: Some(entry),
        compilation_options: Default::default(),
        cache: None,
    }))
}

/// Runs `pipeline` over `n` invocations (workgroups of 64, folded into two
/// dimensions past 65535 groups) with `inputs` bound at 0.. and one output
/// buffer of `out_bytes` bound after them; returns the output's bytes.
pub fn run_compute(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    pipeline: &wgpu::ComputePipeline,
    inputs: &[&[u8]],
    uniform: Option<&[u8]>,
    out_bytes: u64,
    groups: (u32, u32),
) -> Result<Vec<u8>, GpuError> {
    run_compute_with(device, queue, pipeline, inputs, uniform, out_bytes, groups, &[])
}

/// As [`run_compute`], with `extra` read-only storage buffers bound at the
/// given binding numbers (after the output and the uniform).
#[allow(clippy::too_many_arguments)]
pub fn run_compute_with(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    pipeline: &wgpu::ComputePipeline,
    inputs: &[&[u8]],
    uniform: Option<&[u8]>,
    out_bytes: u64,
    groups: (u32, u32),
    extra: &[(u32, &[u8])],
) -> Result<Vec<u8>, GpuError> {
    use wgpu::util::DeviceExt;
    let mut buffers = Vec::new();
    for (i, bytes) in inputs.iter().enumerate() {
        // a storage binding may not be empty
        let data: Vec<u8> = if bytes.is_empty() {
            vec![0u8; 16]
        } else {
            bytes.to_vec()
        };
        buffers.push(device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(&format!("input {i}")),
            contents: &data,
            usage: wgpu::BufferUsages::STORAGE,
        }));
    }
    let out_size = out_bytes.max(16);
    let out = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("output"),
        size: out_size,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let readback = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: out_size,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let ubuf = uniform.map(|u| {
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("params"),
            contents: u,
            usage: wgpu::BufferUsages::UNIFORM,
        })
    });
    let extra_bufs: Vec<(u32, wgpu::Buffer)> = extra
        .iter()
        .map(|(b, bytes)| {
            let data: Vec<u8> = if bytes.is_empty() {
                vec![0u8; 16]
            } else {
                bytes.to_vec()
            };
            let buf = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(&format!("binding {b}")),
                contents: &data,
                usage: wgpu::BufferUsages::STORAGE,
            });
            (*b, buf)
        })
        .collect();
    let layout = pipeline.get_bind_group_layout(0);
    let mut entries: Vec<wgpu::BindGroupEntry> = buffers
        .iter()
        .enumerate()
        .map(|(i, b)| wgpu::BindGroupEntry {
            binding: i as u32,
            resource: b.as_entire_binding(),
        })
        .collect();
    entries.push(wgpu::BindGroupEntry {
        binding: buffers.len() as u32,
        resource: out.as_entire_binding(),
    });
    if let Some(u) = &ubuf {
        entries.push(wgpu::BindGroupEntry {
            binding: buffers.len() as u32 + 1,
            resource: u.as_entire_binding(),
        });
    }
    for (b, buf) in &extra_bufs {
        entries.push(wgpu::BindGroupEntry {
            binding: *b,
            resource: buf.as_entire_binding(),
        });
    }
    let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout: &layout,
        entries: &entries,
    });
    let mut enc = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: None });
    {
        let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: None,
            timestamp_writes: None,
        });
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, &bind, &[]);
        pass.dispatch_workgroups(groups.0, groups.1, 1);
    }
    enc.copy_buffer_to_buffer(&out, 0, &readback, 0, out_size);
    queue.submit([enc.finish()]);
    let mut bytes = read_mapped(device, &readback)?;
    bytes.truncate(out_bytes as usize);
    Ok(bytes)
}

/// The bytes of `buffer` (`MAP_READ`, its copies already submitted): maps
/// it, waits for the device, copies the bytes out and unmaps it.
pub fn read_mapped(device: &wgpu::Device, buffer: &wgpu::Buffer) -> Result<Vec<u8>, GpuError> {
    let slice = buffer.slice(..);
    let (tx, rx) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        let _ = tx.send(r);
    });
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| GpuError::Readback(e.to_string()))?;
    rx.recv()
        .map_err(|e| GpuError::Readback(e.to_string()))?
        .map_err(|e| GpuError::Readback(e.to_string()))?;
    let bytes = slice
        .get_mapped_range()
        .map_err(|e| GpuError::Readback(e.to_string()))?
        .to_vec();
    buffer.unmap();
    Ok(bytes)
}

/// Workgroup counts for `n` invocations of 64, as (x, y) with x <= 65535.
pub fn groups_for(n: usize) -> (u32, u32) {
    let g = n.div_ceil(64).max(1) as u32;
    if g <= 65535 {
        (g, 1)
    } else {
        (65535, g.div_ceil(65535))
    }
}
