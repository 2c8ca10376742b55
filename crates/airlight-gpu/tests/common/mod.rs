//! Shared helpers of the GPU tests: the reference data and the tolerance table.
#![allow(dead_code)]

use std::path::PathBuf;

/// Tolerances of the tests, in one place (STYLE.md item 3), with reasons.
pub mod tol {
    /// f32 complex Ei against the f64 Ei at the same (f32-rounded) input, |z| <= 1e3.
    pub const EI_REL: f64 = 1e-5;
    /// Batch eval against mpmath: this share of lines within EVAL_REL_MOST ...
    pub const EVAL_MOST_SHARE: f64 = 0.99;
    pub const EVAL_REL_MOST: f64 = 1e-4;
    /// ... and every line whose reference exceeds EVAL_FLOOR within EVAL_REL_ALL.
    pub const EVAL_REL_ALL: f64 = 1e-3;
    /// Below this reference value any answer <= EVAL_FLOOR is right (f32 range).
    pub const EVAL_FLOOR: f64 = 1e-30;
}

pub fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data")
        .join(name)
}

pub fn quantiles(mut v: Vec<f64>) -> (f64, f64, usize) {
    if v.is_empty() {
        return (0.0, 0.0, 0);
    }
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    (v[v.len() / 2], v[v.len() - 1], v.len())
}
