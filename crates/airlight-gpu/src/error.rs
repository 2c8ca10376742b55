//! The crate's error type.

use core::fmt;

/// What can go wrong on the GPU path.
#[derive(Debug)]
pub enum GpuError {
    /// No wgpu adapter (no GPU and no software rasteriser such as lavapipe).
    NoAdapter(String),
    /// The adapter refused a device with the features and limits we need.
    Device(String),
    /// A shader failed to compose or validate (a bug: the test suite checks every variant).
    Shader(String),
    /// Mapping the result buffer or waiting for the queue failed.
    Readback(String),
    /// An input the GPU path cannot take (reported by the host before any work).
    Input(String),
}

impl fmt::Display for GpuError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GpuError::NoAdapter(m) => write!(f, "no GPU adapter available ({m}); install a Vulkan driver (e.g. mesa-vulkan-drivers for lavapipe) or use the CPU backend"),
            GpuError::Device(m) => write!(f, "GPU device request failed: {m}"),
            GpuError::Shader(m) => write!(f, "shader error: {m}"),
            GpuError::Readback(m) => write!(f, "GPU readback failed: {m}"),
            GpuError::Input(m) => write!(f, "{m}"),
        }
    }
}

impl std::error::Error for GpuError {}
