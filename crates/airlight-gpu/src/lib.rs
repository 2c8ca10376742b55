//! # airlight-gpu
//!
//! The air-light of airlight-core on the GPU: WGSL compute shaders in f32,
//! run through wgpu (any Vulkan, Metal, DX12 or GL device; Mesa's lavapipe on
//! a machine without a GPU).
//!
//! - [`shader`]: the WGSL modules (one concept each, in `src/shaders/`) and
//!   their composition into variants specialised to a scene.
//! - [`api`]: the per-ray air-light as a WGSL library for a user's own
//!   shader (`airlight_segment`, composed by [`api::library`]).
//! - [`device`]: adapter and device setup, kept apart from the work.
//! - [`eval`]: batch evaluation of eval queries ([`eval_batch`]).
//! - [`frame`](mod@frame): the ray-light frame in f32 on the device (frame.wgsl).
//! - [`render`](mod@render): scene rendering: [`Renderer`] (an
//!   application's own device; `render_frame(camera)` records one submission
//!   into an rgba32float storage texture, `read_back()` copies it to the
//!   host), [`Pipelines`] (compiled pipelines shared across renderers),
//!   [`render()`] and [`render_scene_for_cli`] on top of them.
//! - [`timing`]: per-frame device and host time ([`FrameTimer`]: timestamp
//!   queries where the device has them, else wall time).
//!
//! The method on the GPU mirrors the core's: the dual variables, splits at
//! the profile's kinks, dark pieces skipped, a Gauss-Legendre rule per
//! graded kink-free piece (node count from the tolerance, error bound from
//! the Bernstein ellipse), one midpoint Taylor series against closed-form
//! kernel moments for the tail `t -> inf`, the closed form (two complex Ei
//! terms, Gauss-Legendre where they cancel) for isotropic media lit by point
//! lights, and its analogue with `E_1` to `E_3` for Rayleigh media. See `docs/gpu.md`.

#![warn(missing_docs)]

pub mod api;
pub mod device;
pub mod error;
pub mod eval;
pub mod frame;
pub mod render;
pub mod shader;
pub mod timing;

pub use device::{gpu_or_skip, Gpu};
pub use error::GpuError;
pub use eval::{eval_batch, EvalQuery, Evaluator, Job};
pub use render::{
    render, render_scene_for_cli, render_with_device, CliRender, Image, Pipelines, RenderOptions, RenderStats,
    Rendered, Renderer,
};
pub use timing::{DeviceClock, FrameTime, FrameTimer};
