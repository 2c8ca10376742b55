//! # airlight-core
//!
//! Single scattering of light in a homogeneous medium (the *air-light*),
//! computed analytically after Pegoraro, Schott and Parker, "An Analytical
//! Approach to Single Scattering for Anisotropic Media and Light
//! Distributions", and beyond it.
//!
//! The air-light of a ray segment lit by a point or spot light is
//!
//! ```text
//! L_m = sigma_s Int_{t_min}^{t_max} e^{-sigma_t (t - t_min)} I(cos_l(t)) e^{-sigma_t r(t)} / r(t)^2 phase(mu(t)) dt
//! ```
//!
//! (the contract: `shared/spec/conventions.md`, copied into the repository's
//! `docs/conventions.md`). The API in a few lines:
//!
//! ```
//! use airlight_core::{airlight, Light, Medium, Method, Phase, Profile, Ray};
//! let ray = Ray::new([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], 0.0, 20.0).unwrap();
//! let medium = Medium::new(0.1, 0.2, Phase::hg(0.9).unwrap()).unwrap();
//! let light = Light::spot([1.0, 0.0, 5.0], [0.0, 0.0, -1.0], Profile::cone(20.0, 30.0).unwrap()).unwrap();
//! let l = airlight(&ray, &medium, &light, &Method::Auto { tolerance: 1e-6 }).unwrap();
//! let r = airlight(&ray, &medium, &light, &Method::Reference).unwrap();
//! assert!((l.value - r.value).abs() <= 1e-6 * r.value);
//! ```
//!
//! The crate is `#![no_std]` without the default `std` feature (enable
//! `libm` instead) and allocates nothing on the evaluation path.

#![cfg_attr(not(feature = "std"), no_std)]
#![warn(missing_docs)]
// `!(x > 0.0)` and the like are deliberate: they are true for NaN, which the
// evaluators must route to their fallback branch.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
// Index loops over several parallel arrays (moments, coefficients, nodes)
// follow the formulas' subscripts; iterator chains would hide them.
#![allow(clippy::needless_range_loop)]

#[cfg(feature = "alloc")]
extern crate alloc;

pub mod error;
pub mod eval;
pub mod frame;
pub mod light;
pub mod math;
pub mod medium;
pub mod moments;
pub mod phase;
pub mod quad;
#[cfg(feature = "alloc")]
pub mod scene;
pub mod series;
pub mod special;

pub use error::{EvalError, ParamError};
pub use eval::{airlight, airlight_rgb, check_tolerance, Estimate, Expansion, Method, Prepared, PreparedRgb, Work};
pub use light::{Cone, Light, Profile, Regime, Table, MAX_KNOTS};
pub use medium::{Medium, MediumRgb, Ray};
pub use phase::Phase;

/// Helpers of the unit tests.
#[cfg(test)]
pub(crate) mod test_util {
    /// A seeded uniform draw in [0, 1): the 64-bit LCG (Knuth's MMIX
    /// constants) that every unit test's random geometry uses, its top 53
    /// bits as the fraction.
    pub(crate) fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
        move || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        }
    }
}
