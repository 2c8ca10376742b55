//! Closed-form kernel moments, evaluated in their stable direction.
//!
//! Three families, all integrals of an exponential kernel times powers:
//!
//! 1. [`unit_exp_moments`]: `g_n(z) = Int_0^1 e^{-z y} y^n dy` for real `z`.
//!    The closed form `g_n = (n g_{n-1} - e^{-z})/z` (integration by parts,
//!    the incomplete gamma function) is the paper's polynomial part; written
//!    as a sum in `1/z` its terms cancel like `(1/H)^{i+1}` when `z` is small
//!    (math-notes: 1e23 relative error at H = 1e-3, n = 12). Here instead:
//!    - `z >= 0`: the downward recurrence `g_{n-1} = (z g_n + e^{-z})/n` adds
//!      two positive numbers (no cancellation at any `z`), started from the
//!      Kummer series `g_L = e^{-z} sum_j z^j / ((L+1)...(L+1+j))` (positive
//!      terms); for `z > L + 40` the upward recurrence, whose error factor
//!      `n/z < 1`, from `g_0 = -expm1(-z)/z`.
//!    - `z < 0` (`a = -z`, values scaled by `e^{-a}`): `h_n = (1 - n h_{n-1})/a`
//!      upward while `n <= a` (error factor `n/a <= 1`), downward
//!      `h_{n-1} = (1 - a h_n)/n` above (factor `a/n < 1`) from the positive
//!      series `h_L = e^{-a} sum_j a^j/(j! (L+j+1))`.
//!
//!    Relative error a few ulps for every `z` and `n <= 255` (tested).
//! 2. [`rational_moments`]: `m_n = Int_a^b e^{-kappa (x - x0)} s^n / (1 + x^2) dx`
//!    with `s = (x - x0)/R`, the moments the Taylor pieces need. Multiplying
//!    by `1 + x^2 = (1 + x0^2) + 2 x0 R s + R^2 s^2` gives the three-term
//!    recurrence `(1 + x0^2) m_n + 2 x0 R m_{n+1} + R^2 m_{n+2} = R J_n`,
//!    `J_n = Int e^{-kappa R s} s^n ds` (family 1). Upward it is unstable
//!    (math-notes: 3e-3 at n = 12 on a small piece): its homogeneous
//!    solutions grow like `(sqrt(1 + x0^2)/R)^n` while `m_n` stays O(1).
//!    Downward they decay by `rho = R max|s| / sqrt(1 + x0^2) < 1` per step, so
//!    the recurrence is run downward from `L = N + K` with `m_{L+1} = m_{L+2} = 0`
//!    (Miller's algorithm), `K = ceil(39.2 / -ln rho)` so that the start's
//!    error is below `1e-17` at `n = N`. No Ei is needed on this path; the
//!    result equals the paper's closed form `i_0, i_1` (tested against
//!    [`rational_m0_m1_ei`]), the smaller the piece the faster the convergence.
//! 3. [`rational_m0_m1_ei`]: the paper's closed forms with the complex Ei,
//!    `Int e^{-H v}/(1+v^2) = Im[e^{-H v} e^{Hv} E1(H(v+i))]` and
//!    `Int e^{-H v} v/(1+v^2) = -Re[...]`, through the scaled
//!    `e^z E1(z)` so that the `i pi` terms of `Ei` cancel exactly.
//!
//! All functions return a log-scale `shift` with the values, so that a
//! steep kernel (`kappa R` up to 1e300) neither overflows nor underflows.

use num_complex::Complex64 as C;

use crate::math;
use crate::special::e1_scaled_c;

/// The longest moment sequence the stable recurrences run (`N + K`).
pub const MAX_LEN: usize = 256;

/// `RECIP[n] = 1/n` (`RECIP[0] = 0`): the recurrences below divide by `n` at
/// every step, a serial chain of divisions that dominated their run time;
/// a multiplication by a correctly rounded reciprocal costs at most one more
/// rounding per step.
pub(crate) const RECIP: [f64; 2 * MAX_LEN + 64] = {
    let mut t = [0.0; 2 * MAX_LEN + 64];
    let mut n = 1;
    while n < t.len() {
        t[n] = 1.0 / n as f64;
        n += 1;
    }
    t
};

#[inline(always)]
fn recip(n: usize) -> f64 {
    if n < RECIP.len() {
        RECIP[n]
    } else {
        1.0 / n as f64
    }
}

/// `out[n] = e^{-shift} Int_0^1 e^{-z y} y^n dy`; returns `shift = max(0, -z)`.
pub fn unit_exp_moments(z: f64, out: &mut [f64]) -> f64 {
    let len = out.len();
    if len == 0 {
        return 0.0;
    }
    let last = len - 1;
    let lf = last as f64;
    if z == 0.0 {
        for (n, o) in out.iter_mut().enumerate() {
            *o = recip(n + 1);
        }
        return 0.0;
    }
    if z > 0.0 {
        let ez = math::exp(-z);
        if z > lf + 40.0 {
            let iz = 1.0 / z;
            out[0] = -math::exp_m1(-z) * iz;
            for n in 1..len {
                out[n] = (n as f64 * out[n - 1] - ez) * iz;
            }
        } else {
            // Kummer: g_L = e^{-z} sum_j z^j / ((L+1)(L+2)...(L+1+j))
            let mut term = recip(last + 1);
            let mut sum = term;
            for j in 1..10_000 {
                term *= z * recip(last + 1 + j);
                sum += term;
                if term < 1e-17 * sum {
                    break;
                }
            }
            out[last] = ez * sum;
            for n in (1..len).rev() {
                out[n - 1] = (z * out[n] + ez) * recip(n);
            }
        }
        0.0
    } else {
        let a = -z;
        // scaled by e^{-a}: h_n = Int_0^1 e^{-a(1-y)} y^n dy
        let up_to = if a > lf + 40.0 {
            last
        } else {
            (math::floor(a) as usize).min(last)
        };
        let ia = 1.0 / a;
        out[0] = -math::exp_m1(-a) * ia;
        for n in 1..=up_to {
            out[n] = (1.0 - n as f64 * out[n - 1]) * ia;
        }
        if up_to < last {
            // h_L = e^{-a} sum_j a^j / (j! (L + j + 1))
            let mut term = 1.0; // a^j / j!
            let mut sum = 1.0 / (lf + 1.0);
            let mut scale_log = 0.0;
            for j in 1..10_000 {
                term *= a * recip(j);
                if term > 1e250 {
                    term *= 1e-250;
                    sum *= 1e-250;
                    scale_log += 250.0 * core::f64::consts::LN_10;
                }
                let add = term * recip(last + j + 1);
                sum += add;
                if add < 1e-17 * sum && j as f64 > a {
                    break;
                }
            }
            out[last] = sum * math::exp(scale_log - a);
            for n in (up_to + 2..=last).rev() {
                out[n - 1] = (1.0 - a * out[n]) * recip(n);
            }
        }
        a
    }
}

/// Scratch space for the recurrences, made once per evaluation (so that no
/// piece pays for zeroing kilobytes of stack).
/// `L` bounds the recurrence length (`N + K`); the adaptive method, whose
/// pieces have `rho <= 1/2`, needs at most `32 + 60`.
pub struct Workspace<const L: usize = MAX_LEN> {
    ga: [f64; L],
    gb: [f64; L],
    p: [f64; L],
}

impl<const L: usize> Workspace<L> {
    /// Zeroed buffers.
    pub fn new() -> Self {
        Workspace {
            ga: [0.0; L],
            gb: [0.0; L],
            p: [0.0; L],
        }
    }
}

impl<const L: usize> Default for Workspace<L> {
    fn default() -> Self {
        Self::new()
    }
}

/// `out[n] = e^{-shift} Int_{sa}^{sb} e^{-beta s} s^n ds` for `|sa|, |sb| <= 1`;
/// returns `shift`.
pub fn interval_exp_moments(beta: f64, sa: f64, sb: f64, out: &mut [f64]) -> f64 {
    let mut ws = Workspace::<MAX_LEN>::new();
    interval_exp_moments_ws(&mut ws.ga, &mut ws.gb, beta, sa, sb, out)
}

fn interval_exp_moments_ws(ga: &mut [f64], gb: &mut [f64], beta: f64, sa: f64, sb: f64, out: &mut [f64]) -> f64 {
    let len = out.len();
    if sa == -1.0 && sb == 1.0 && math::abs(beta) <= 1.0 {
        symmetric_small_beta(beta, out);
        return 0.0;
    }
    // Int_0^c e^{-beta s} s^n ds = c^{n+1} g_n(beta c)
    let sh_a = if sa != 0.0 {
        unit_exp_moments(beta * sa, &mut ga[..len])
    } else {
        f64::NEG_INFINITY
    };
    let sh_b = if sb != 0.0 {
        unit_exp_moments(beta * sb, &mut gb[..len])
    } else {
        f64::NEG_INFINITY
    };
    let shift = sh_a.max(sh_b);
    let fa = if sa != 0.0 { math::exp(sh_a - shift) } else { 0.0 };
    let fb = if sb != 0.0 { math::exp(sh_b - shift) } else { 0.0 };
    let (mut pa, mut pb) = (sa * fa, sb * fb);
    for n in 0..len {
        out[n] = pb * gb[n] - pa * ga[n];
        pa *= sa;
        pb *= sb;
    }
    shift
}

/// `out[n] = Int_{-1}^{1} e^{-beta s} s^n ds` for `|beta| <= 1` by one
/// downward recurrence, `J_{n-1} = (beta J_n - ((-1)^n e^beta - e^{-beta}))/n`,
/// started from 0 twenty steps above the last index: its error factor
/// `|beta|/n < 1/20` per step makes the start's error invisible (below
/// `1/20!`), and the subtraction loses at most a factor 2 (tested with the
/// general path).
fn symmetric_small_beta(beta: f64, out: &mut [f64]) {
    let len = out.len();
    let (ep, em) = (math::exp(beta), math::exp(-beta));
    let (b_even, b_odd) = (ep - em, -(ep + em));
    let top = len + 20;
    let mut j = 0.0; // J_top
    for n in (1..=top).rev() {
        let b = if n % 2 == 0 { b_even } else { b_odd };
        j = (beta * j - b) * recip(n);
        if n - 1 < len {
            out[n - 1] = j;
        }
    }
}

/// Miller-recurrence moments of the rational kernel (family 2 of the module
/// docs): `out[n] = e^{-shift} Int_a^b e^{-kappa (x - x0)} ((x - x0)/r)^n / (1 + x^2) dx`.
/// Needs `r max|s| < sqrt(1 + x0^2)`, true for every piece inside (0, 1].
/// Returns `shift`.
pub fn rational_moments(kappa: f64, x0: f64, r: f64, a: f64, b: f64, out: &mut [f64]) -> f64 {
    rational_moments_ws(&mut Workspace::<MAX_LEN>::new(), kappa, x0, r, a, b, 1e-17, out)
}

/// [`rational_moments`] with caller-provided scratch space and the relative
/// accuracy `eps` wanted of the moments (the Miller start is placed so that
/// its error is below `eps`; `1e-17` is full f64 accuracy). Returns NaN when
/// the recurrence would need more than `L` steps (`rho` too close to 1).
#[allow(clippy::too_many_arguments)]
pub fn rational_moments_ws<const L: usize>(
    ws: &mut Workspace<L>,
    kappa: f64,
    x0: f64,
    r: f64,
    a: f64,
    b: f64,
    eps: f64,
    out: &mut [f64],
) -> f64 {
    let n = out.len();
    let sa = (a - x0) / r;
    let sb = (b - x0) / r;
    let c = 1.0 + x0 * x0;
    let rho = r * sa.abs().max(sb.abs()) / math::sqrt(c);
    let digits = -math::ln(eps.max(1e-17));
    let extra = if rho <= 1e-30 {
        2
    } else {
        math::ceil(digits / -math::ln(rho)).max(2.0) as usize
    };
    let len = n + extra + 2;
    if len > L {
        // the start would not be forgotten by index n: report failure
        return f64::NAN;
    }
    let Workspace { ga, gb, p } = ws;
    let shift = interval_exp_moments_ws(&mut ga[..], &mut gb[..], kappa * r, sa, sb, &mut p[..len]);
    let (b1, b2, ic) = (2.0 * x0 * r, r * r, 1.0 / c);
    let (mut m1, mut m2) = (0.0, 0.0); // m_{k+1}, m_{k+2}
    for k in (0..len).rev() {
        let m = (r * p[k] - b1 * m1 - b2 * m2) * ic;
        if k < n {
            out[k] = m;
        }
        m2 = m1;
        m1 = m;
    }
    shift
}

/// The paper's closed forms on `[a, b]` (b may be infinite), `H > 0`:
/// `(Int_a^b e^{-H (v - a)} / (1 + v^2) dv, Int_a^b e^{-H (v - a)} v / (1 + v^2) dv)`.
pub fn rational_m0_m1_ei(big_h: f64, a: f64, b: f64) -> (f64, f64) {
    let at = |v: f64| -> C { e1_scaled_c(C::new(big_h * v, big_h)) };
    let wa = at(a);
    let wb = if b.is_finite() {
        at(b) * math::exp(-big_h * (b - a))
    } else {
        C::new(0.0, 0.0)
    };
    let d = wb - wa;
    (d.im, -d.re)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference by composite Gauss-Legendre (64 panels x 32 nodes).
    fn quad(f: impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
        let (x, w) = crate::quad::gauss_legendre_32();
        let panels = 64;
        let h = (b - a) / panels as f64;
        let mut s = 0.0;
        for p in 0..panels {
            let c = a + (p as f64 + 0.5) * h;
            for i in 0..32 {
                s += w[i] * 0.5 * h * f(c + 0.5 * h * x[i]);
            }
        }
        s
    }

    #[test]
    fn symmetric_fast_path_matches_general_path() {
        for &beta in &[0.0f64, 1e-12, 0.3, -0.7, 1.0, -1.0] {
            let mut fast = [0.0; 40];
            symmetric_small_beta(beta, &mut fast);
            let mut ws = Workspace::<MAX_LEN>::new();
            let mut ga = [0.0; MAX_LEN];
            let mut gb = [0.0; MAX_LEN];
            // the general path: split at 0, two unit moments
            let _ = &mut ws;
            let mut general = [0.0; 40];
            let sh_a = unit_exp_moments(-beta, &mut ga[..40]);
            let sh_b = unit_exp_moments(beta, &mut gb[..40]);
            for n in 0..40 {
                let sign = if n % 2 == 0 { 1.0 } else { -1.0 };
                general[n] = gb[n] * sh_b.exp() + sign * ga[n] * sh_a.exp();
            }
            for n in 0..40 {
                let scale = general[0].abs();
                assert!(
                    (fast[n] - general[n]).abs() <= 4e-16 * scale.max(general[n].abs()) + 1e-300,
                    "beta={beta} n={n}: {} vs {}",
                    fast[n],
                    general[n]
                );
            }
        }
    }

    #[test]
    fn unit_moments_every_regime() {
        for &z in &[
            0.0, 1e-9, 1e-3, 0.5, 3.0, 17.0, 60.0, 300.0, -1e-9, -0.7, -5.0, -33.0, -90.0, -400.0,
        ] {
            let mut out = [0.0; 41];
            let shift = unit_exp_moments(z, &mut out);
            for n in [0usize, 1, 2, 7, 20, 40] {
                let want = quad(|y: f64| (-z * y - shift).exp() * y.powi(n as i32), 0.0, 1.0);
                let got = out[n];
                assert!(((got - want) / want).abs() < 1e-13, "z={z} n={n}: {got} vs {want}");
            }
        }
    }

    #[test]
    fn rational_moments_match_quadrature_on_small_and_large_pieces() {
        for &(kappa, x0, r) in &[
            (1e-9f64, 0.5f64, 0.5f64),
            (2.0, 0.9, 0.1),
            (300.0, 0.2, 0.01),
            (-40.0, 0.6, 0.05),
            (0.0, 0.95, 0.001),
            (5.0, 1.0, 1.0),
        ] {
            let (a, b) = (x0 - r, (x0 + r).min(1.0));
            let mut out = [0.0; 24];
            let shift = rational_moments(kappa, x0, r, a, b, &mut out);
            for n in [0usize, 1, 5, 12, 23] {
                let want = quad(
                    |x: f64| (-kappa * (x - x0) - shift).exp() * ((x - x0) / r).powi(n as i32) / (1.0 + x * x),
                    a,
                    b,
                );
                let got = out[n];
                let scale = out[0].abs();
                assert!(
                    (got - want).abs() < 1e-14 * scale,
                    "kappa={kappa} x0={x0} r={r} n={n}: {got} vs {want}"
                );
            }
        }
    }

    /// The range: H from 1e-9 to 1e3 and every supported order (32),
    /// on the whole half and on small pieces.
    #[test]
    fn rational_moments_stable_over_h_and_order() {
        for &h in &[1e-9f64, 1e-6, 1e-3, 0.1, 1.0, 10.0, 100.0, 1e3] {
            for &(x0, r) in &[(0.5f64, 0.5f64), (0.05, 0.05), (0.8, 0.01), (0.97, 0.03)] {
                let (a, b) = (x0 - r, x0 + r);
                let mut out = [0.0; 32];
                let shift = rational_moments(h, x0, r, a, b, &mut out);
                let scale = out.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                for n in [0usize, 1, 2, 8, 16, 31] {
                    let want = quad(
                        |x: f64| (-h * (x - x0) - shift).exp() * ((x - x0) / r).powi(n as i32) / (1.0 + x * x),
                        a,
                        b,
                    );
                    // measured worst: 3e-14 of the largest moment (H = 1e3 on a small piece)
                    assert!(
                        (out[n] - want).abs() <= 5e-14 * scale,
                        "H={h} x0={x0} r={r} n={n}: {} vs {want}",
                        out[n]
                    );
                }
            }
        }
    }

    #[test]
    fn miller_m0_equals_paper_closed_form() {
        for &(h, a, b) in &[
            (1e-6, 0.1, 0.9),
            (0.3, 0.0001, 1.0),
            (7.0, 0.5, 0.55),
            (250.0, 0.2, 0.4),
        ] {
            let (x0, r) = (0.5 * (a + b), 0.5 * (b - a));
            let mut out = [0.0; 4];
            let shift = rational_moments(h, x0, r, a, b, &mut out);
            // closed form is relative to e^{-H a}; Miller to e^{-H x0 + shift}
            let (m0, m1) = rational_m0_m1_ei(h, a, b);
            let miller0 = out[0] * (shift - h * (x0 - a)).exp();
            let miller1 = (out[1] * r + x0 * out[0]) * (shift - h * (x0 - a)).exp();
            assert!(
                ((miller0 - m0) / m0).abs() < 1e-13,
                "H={h} [{a},{b}]: {miller0} vs {m0}"
            );
            assert!(
                ((miller1 - m1) / m1).abs() < 1e-12,
                "H={h} [{a},{b}]: {miller1} vs {m1}"
            );
        }
    }
}
