//! Special functions: the complex exponential integral and the real E1/E_n.
//!
//! - [`ei`], [`ei_scaled`], [`e1`], [`e1_scaled`]: complex, full f64 accuracy
//!   (see `ei.rs` for the regions and the measured error).
//! - [`e1_real`], [`e1_real_scaled`], [`en_scaled`]: real `E1` and `E_n` for
//!   `x > 0`, f64 accurate.
//! - [`e1_as_5_1_53`], [`e1_as_5_1_56`]: the two Abramowitz-Stegun
//!   approximations the paper uses on the GPU (fast, ~2e-7 / 2e-8).

mod e1;
mod ei;
mod ei_table;

pub use e1::{e1_as, e1_as_5_1_53, e1_as_5_1_56, e1_real, e1_real_scaled, en_scaled};
pub use ei::{e1, e1_scaled as e1_scaled_c, ei, ei_scaled, region, Region};

/// `e^x E1(x)` for real `x >= 0` (`+inf` at 0).
#[inline]
pub fn e1_scaled(x: f64) -> f64 {
    e1_real_scaled(x)
}
