//! The ray-light frame on the device (frame.wgsl): the f32 counterpart of
//! [`crate::eval::job_of`], computed per (ray, light) relative to the light,
//! the building block of a frame that never leaves the device. Its error
//! bound is stated in frame.wgsl and docs/gpu.md; `tests/device_frame.rs`
//! checks it against the host's f64 frame.

use bytemuck::{Pod, Zeroable};

use crate::error::GpuError;
use crate::eval::Job;
use crate::shader::{compose, SeriesParams};

/// One (ray, light) pair as frame.wgsl reads it.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable, PartialEq)]
pub struct FrameIn {
    /// xyz: `l - o`, w: `t_min`.
    pub q: [f32; 4],
    /// xyz: the direction (any length), w: `t_max` (< 0: unbounded).
    pub d: [f32; 4],
    /// xyz: the light's axis (unit), w: the light kind (`shader::LIGHT_*`).
    pub axis: [f32; 4],
    /// `sigma_s, sigma_t, 0, 0`.
    pub medium: [f32; 4],
    /// Profile parameters (`shader::profile_params`).
    pub prof: [f32; 4],
    /// Phase parameters (`shader::PhaseKind::of`).
    pub phase: [f32; 4],
}

/// What `frame_main` writes per pair: the job and, in `value[0]`, its
/// unit-intensity air-light (0 where there is no frame: `job.geo0[0] < 0`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable, PartialEq)]
pub struct FrameOut {
    /// The job `frame_main` built.
    pub job: Job,
    /// `value[0]`: its unit-intensity air-light; the other lanes are 0.
    pub value: [f32; 4],
}

/// The WGSL of `frame_main` for an isotropic medium lit by point lights (the
/// closed form's airlight(); no series, so it compiles in well under a second).
pub fn frame_source_isotropic(series: SeriesParams) -> Result<String, GpuError> {
    compose(
        &["frame_entry", "closed_form"],
        &format!("{}{}", series.consts(), crate::shader::closed_consts(0)),
    )
}
