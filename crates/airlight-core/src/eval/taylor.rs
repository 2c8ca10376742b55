//! What the paper's two series methods share ([`super::first`] and
//! [`super::dual`]; `adaptive` uses the order dispatch too): the Taylor
//! order as a compile-time size ([`with_order`]) and the sum of Taylor
//! coefficients against kernel moments ([`dot`]).
//!
//! In both methods, `f = profile(cos_l) phase(mu)` is replaced by its Taylor
//! polynomial of `terms` terms at one point per domain (`fixed`: at the foot,
//! `v = 1` / `w = -1`; `midpoint`: the middle of the domain) and each power is
//! integrated against the kernel in closed form. Only the profile's regime at
//! the expansion point is used: no split at a cone boundary (the paper's
//! "kinks" failure). Error: the truncation of the Taylor series, unbounded in
//! general (the paper's tables in math-notes); the last term is returned as
//! an indication.

/// Calls `$body` with a `const $n: usize` at least `$terms` (one of a few
/// sizes, so that the series code is compiled a handful of times, not 32).
macro_rules! with_order {
    ($terms:expr, $n:ident => $body:expr) => {
        match $terms {
            0..=4 => {
                const $n: usize = 4;
                $body
            }
            5..=6 => {
                const $n: usize = 6;
                $body
            }
            7..=8 => {
                const $n: usize = 8;
                $body
            }
            9..=10 => {
                const $n: usize = 10;
                $body
            }
            11..=12 => {
                const $n: usize = 12;
                $body
            }
            13..=16 => {
                const $n: usize = 16;
                $body
            }
            17..=24 => {
                const $n: usize = 24;
                $body
            }
            _ => {
                const $n: usize = 32;
                $body
            }
        }
    };
}
pub(crate) use with_order;

/// `(sum c_k m_k, c_{n-1} m_{n-1})`.
pub(crate) fn dot(c: &[f64], m: &[f64]) -> (f64, f64) {
    let sum = c.iter().zip(m).map(|(a, b)| a * b).sum();
    let last = c.last().zip(m.last()).map(|(a, b)| a * b).unwrap_or(0.0);
    (sum, last)
}
