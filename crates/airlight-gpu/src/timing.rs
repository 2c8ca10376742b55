//! Per-frame device time of a [`Renderer`] frame: GPU timestamps written at
//! the start and end of the frame's compute pass where the device was
//! created with `wgpu::Features::TIMESTAMP_QUERY` ([`Gpu::with_timestamps`]
//! asks for it when the adapter has it), and always the wall time from the
//! start of the frame's recording to the end of `poll(wait)` (which adds the
//! host's recording, the driver's submit and the wake-up latency: an upper
//! bound of the device time).
//!
//! On lavapipe (Mesa 22.3) the timestamps do not bracket the dispatches'
//! work: a 480x270 stage frame without its air-light pass reads 2-4 ms of
//! timestamps against 53 ms of wall time, 80% of the process's samples in
//! the shader code, and removing the render pass's shadow rays takes 26 ms
//! off the wall time and nothing off the timestamps (docs/gpu.md). So on a
//! CPU adapter the wall time is the figure; on a GPU the timestamps.
//!
//! Host time is the time [`Renderer::render_frame_timed`] itself takes: the
//! per-frame constants, the recording and the submission.
//!
//! [`Gpu::with_timestamps`]: crate::device::Gpu::with_timestamps

use std::time::Instant;

use airlight_core::scene::Camera;

use crate::error::GpuError;
use crate::render::Renderer;

/// Where a [`FrameTime::device_s`] comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DeviceClock {
    /// Timestamp queries around the frame's compute pass.
    Timestamps,
    /// Wall time from the submission to the end of the wait.
    Wall,
}

impl DeviceClock {
    /// A short description, for printing beside the figures.
    pub fn describe(self) -> &'static str {
        match self {
            DeviceClock::Timestamps => "timestamp queries",
            DeviceClock::Wall => "wall time around submit + wait (no TIMESTAMP_QUERY)",
        }
    }
}

/// The times of one frame, in seconds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameTime {
    /// The device's time for the frame (see [`FrameTimer::clock`]).
    pub device_s: f64,
    /// The host's time in `render_frame_timed` (constants, recording, submission).
    pub host_s: f64,
    /// The part of `host_s` before the submission (constants, uploads,
    /// recording: `RenderStats::build_s`). On lavapipe the submission wakes
    /// the driver's worker threads, which on a machine of few cores can
    /// preempt the host thread inside `host_s` but not inside this.
    pub build_s: f64,
    /// From the start of `render_frame_timed` to the end of the wait for the
    /// frame: host time, submission, the device's work and the wake-up.
    pub wall_s: f64,
}

/// Times frames of a [`Renderer`] on one device.
pub struct FrameTimer {
    query: Option<Query>,
    period_ns: f64,
}

struct Query {
    set: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    read: wgpu::Buffer,
}

impl FrameTimer {
    /// A timer for `device`: timestamps if the device was created with
    /// `TIMESTAMP_QUERY`, else wall time.
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> FrameTimer {
        let query = device
            .features()
            .contains(wgpu::Features::TIMESTAMP_QUERY)
            .then(|| Query {
                set: device.create_query_set(&wgpu::QuerySetDescriptor {
                    label: Some("airlight frame timestamps"),
                    ty: wgpu::QueryType::Timestamp,
                    count: 2,
                }),
                resolve: device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("airlight timestamps"),
                    size: 16,
                    usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
                    mapped_at_creation: false,
                }),
                read: device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("airlight timestamps read"),
                    size: 16,
                    usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                }),
            });
        FrameTimer {
            query,
            period_ns: queue.get_timestamp_period() as f64,
        }
    }

    /// Where the device times come from.
    pub fn clock(&self) -> DeviceClock {
        if self.query.is_some() {
            DeviceClock::Timestamps
        } else {
            DeviceClock::Wall
        }
    }

    /// Renders one frame with `camera` (as [`Renderer::render_frame`]),
    /// waits for it and returns its times. The image stays in the renderer's
    /// texture ([`Renderer::read_back`]).
    pub fn frame(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        renderer: &mut Renderer,
        camera: &Camera,
    ) -> Result<FrameTime, GpuError> {
        let t = Instant::now();
        renderer.render_frame_timed(camera, self.query.as_ref().map(|q| &q.set))?;
        let host_s = t.elapsed().as_secs_f64();
        let build_s = renderer.stats.build_s;
        renderer.wait()?;
        let wall_s = t.elapsed().as_secs_f64();
        let Some(q) = &self.query else {
            return Ok(FrameTime {
                device_s: wall_s,
                host_s,
                build_s,
                wall_s,
            });
        };
        let mut enc = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("airlight timestamps"),
        });
        enc.resolve_query_set(&q.set, 0..2, &q.resolve, 0);
        enc.copy_buffer_to_buffer(&q.resolve, 0, &q.read, 0, 16);
        queue.submit([enc.finish()]);
        let bytes = crate::device::read_mapped(device, &q.read).map_err(|e| match e {
            GpuError::Readback(m) => GpuError::Readback(format!("timestamps: {m}")),
            e => e,
        })?;
        let ts: [u64; 2] = bytemuck::pod_read_unaligned(&bytes[..16]);
        Ok(FrameTime {
            device_s: ts[1].wrapping_sub(ts[0]) as f64 * self.period_ns * 1e-9,
            host_s,
            build_s,
            wall_s,
        })
    }
}

/// The median of `v` (the upper one of an even count); `None` when empty.
pub fn median(v: &[f64]) -> Option<f64> {
    let mut s: Vec<f64> = v.to_vec();
    s.sort_by(|a, b| a.total_cmp(b));
    s.get(s.len() / 2).copied()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_of_odd_even_and_empty() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(&[4.0, 1.0, 3.0, 2.0]), Some(3.0));
        assert_eq!(median(&[]), None);
    }
}
