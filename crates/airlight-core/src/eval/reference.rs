//! `reference`: adaptive Gauss-Kronrod (7-15) quadrature of the direct
//! t-integral of conventions.md section 1, in f64, in the variable
//! `dt = t - x_h` (so that a peak of width `h` far from the origin is resolved).
//!
//! The segment is split before integration at the foot of the perpendicular
//! `x_h`, at `x_h +- h 2^k / 100` over the whole segment (the `1/r^2` peak
//! has width `h`, its flanks span many decades), at the profile's
//! kinks (cone boundaries, converted to `t`) and, past the foot, in steps of
//! one optical depth. An unbounded segment ends in a tail `[x_h + c, inf)`
//! integrated in `s = c/(t - x_h)` on `(0, 1]`, where the integrand is smooth
//! and bounded, on a geometric grid `s = 2^-k` (a backward peak of a grazing
//! light can sit at any scale). Then the panel with the largest error estimate is bisected
//! (QUADPACK's QAG strategy, a fixed-capacity heap: no allocation) until the
//! summed estimate is below `1e-14` of the total.
//!
//! Error: relative `<= 1e-11` on every line of `tests/data/airlight.jsonl`
//! (the 40-digit mpmath data), measured in `tests/reference_airlight.rs`.

use crate::eval::{Estimate, Method, Work};
use crate::frame::{Frame, Side};
use crate::math;
use crate::quad::gk15;

const CAP: usize = 2048;
const REL_TOL: f64 = 1e-13;

#[derive(Clone, Copy)]
struct Panel {
    a: f64,
    b: f64,
    val: f64,
    err: f64,
    tail: bool,
}

struct Heap {
    items: [Panel; CAP],
    len: usize,
}

impl Heap {
    fn push(&mut self, p: Panel) {
        let mut i = self.len;
        self.items[i] = p;
        self.len += 1;
        while i > 0 {
            let parent = (i - 1) / 2;
            if self.items[parent].err >= self.items[i].err {
                break;
            }
            self.items.swap(parent, i);
            i = parent;
        }
    }
    fn pop(&mut self) -> Panel {
        let top = self.items[0];
        self.len -= 1;
        self.items[0] = self.items[self.len];
        let mut i = 0;
        loop {
            let (l, r) = (2 * i + 1, 2 * i + 2);
            let mut m = i;
            if l < self.len && self.items[l].err > self.items[m].err {
                m = l;
            }
            if r < self.len && self.items[r].err > self.items[m].err {
                m = r;
            }
            if m == i {
                break;
            }
            self.items.swap(i, m);
            i = m;
        }
        top
    }
}

/// The tail's scale: it starts at `t = x_h + c`.
fn tail_scale(f: &Frame) -> f64 {
    (f.t_min - f.x_h).max(0.0).max(1000.0 * f.h)
}

fn panel(f: &Frame, a: f64, b: f64, tail: bool) -> Panel {
    let (val, err) = if tail {
        let c = tail_scale(f);
        gk15(
            &mut |s: f64| {
                if s <= 0.0 {
                    0.0
                } else {
                    f.integrand_dt(c / s) * c / (s * s)
                }
            },
            a,
            b,
        )
    } else {
        gk15(&mut |dt| f.integrand_dt(dt), a, b)
    };
    Panel { a, b, val, err, tail }
}

/// The `reference` quadrature on a frame (the module docs give its
/// accuracy).
pub fn evaluate(f: &Frame) -> Estimate {
    // breakpoints of the finite part
    let mut bp = [0.0f64; 320];
    let mut n = 0;
    let push = |t: f64, bp: &mut [f64; 320], n: &mut usize| {
        if *n < bp.len() && t.is_finite() {
            bp[*n] = t;
            *n += 1;
        }
    };
    // everything below is in dt = t - x_h
    let lo = f.t_min - f.x_h;
    let hi = if f.t_max.is_finite() {
        f.t_max - f.x_h
    } else {
        tail_scale(f)
    };
    push(lo, &mut bp, &mut n);
    push(hi, &mut bp, &mut n);
    push(0.0, &mut bp, &mut n);
    // geometric around the foot over the whole segment: a panel spanning many
    // decades of the 1/dt^2 falloff is sampled only at its far end by
    // Gauss-Kronrod, whose error estimate then misses the rise (stress test D)
    let mut k = f.h * 0.01;
    while (-k > lo || k < hi) && n < bp.len() - 48 {
        if -k > lo {
            push(-k, &mut bp, &mut n);
        }
        if k < hi {
            push(k, &mut bp, &mut n);
        }
        k *= 2.0;
    }
    if f.sigma_t > 0.0 {
        for j in 1..=40 {
            push(lo.max(0.0) + j as f64 / f.sigma_t, &mut bp, &mut n);
        }
    }
    let mut kinks = [0.0; 4];
    let mut tail_kinks = [0.0f64; 8];
    let mut ntk = 0;
    for half in f.halves() {
        let m = f.kinks(half, &mut kinks);
        for &x in &kinks[..m] {
            let dt = f.dt_at(half.side, x);
            if dt <= hi {
                push(dt, &mut bp, &mut n);
            } else if half.side == Side::Nu && ntk < 8 {
                tail_kinks[ntk] = tail_scale(f) / dt;
                ntk += 1;
            }
        }
    }
    let bp = &mut bp[..n];
    bp.sort_unstable_by(|a, b| a.partial_cmp(b).unwrap());

    let mut heap = Heap {
        items: [Panel {
            a: 0.0,
            b: 0.0,
            val: 0.0,
            err: 0.0,
            tail: false,
        }; CAP],
        len: 0,
    };
    for w in bp.windows(2) {
        let (a, b) = (w[0].max(lo), w[1].min(hi));
        if b > a {
            heap.push(panel(f, a, b, false));
        }
    }
    if f.t_max.is_infinite() {
        // the tail in s = c/dt: kinks, and a geometric grid 2^-k (the tail of
        // a grazing light is scale-free: a backward peak can sit at any s)
        let mut ts = [0.0f64; 8 + 48];
        let mut nts = 0;
        for &s in &tail_kinks[..ntk] {
            ts[nts] = s;
            nts += 1;
        }
        let mut g = 0.5;
        for _ in 0..48 {
            ts[nts] = g;
            nts += 1;
            g *= 0.5;
        }
        let ts = &mut ts[..nts];
        ts.sort_unstable_by(|a, b| a.partial_cmp(b).unwrap());
        let mut lo = 0.0;
        for &s in ts.iter().chain(core::iter::once(&1.0)) {
            if s > lo {
                heap.push(panel(f, lo, s, true));
                lo = s;
            }
        }
    }
    let mut evaluations = heap.len as u32;
    loop {
        let (mut total, mut err) = (0.0, 0.0);
        for p in &heap.items[..heap.len] {
            total += p.val;
            err += p.err;
        }
        if err <= REL_TOL * math::abs(total) || heap.len + 2 > CAP || err <= 1e-300 {
            return Estimate::new(total, Method::Reference, Work::evaluations(evaluations * 15), err);
        }
        let p = heap.pop();
        let mid = 0.5 * (p.a + p.b);
        if !(mid > p.a && mid < p.b) {
            // cannot split further: keep it, with its error frozen at zero
            heap.push(Panel { err: 0.0, ..p });
            continue;
        }
        heap.push(panel(f, p.a, mid, p.tail));
        heap.push(panel(f, mid, p.b, p.tail));
        evaluations += 2;
    }
}
