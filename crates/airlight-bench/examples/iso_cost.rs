//! Where the isotropic closed form's time goes (issue 10: "within 1.2x of
//! two complex Ei calls"): on the bench's isotropic categories (the bench's
//! queries and seed), the median over queries of the time per call of
//!
//! - `floor`: two `e1_scaled_c` at the closed form's arguments (the bench's
//!   floor: for an unbounded ray `v_a` twice, though the closed form makes one call);
//! - `frame`: `Geometry::new` alone (the general frame; the closed form's own
//!   path, `closed_form::Ends::new`, builds none);
//! - `closed_form`: `closed_form::evaluate` on a ready frame;
//! - `prepared`: `Prepared::airlight` of a `Prepared` made once (a renderer's path);
//! - `one-shot`: `airlight()` (the bench's path: checks the method, computes
//!   the closed form's numbers from the ray, evaluates), with `auto` and with
//!   `closed_form`;
//!
//! at `auto` tolerance 1e-6 (the bench's figure), each timed as the bench
//! times (the fastest of 3 batches of >= 50 us; `ISO_BATCHES=N` for N, more
//! robust on a loaded machine); then the same as means of a loop over the
//! queries (no timer per call). `iso_cost frame` (or `closed_form`: the
//! one-shot call with that method; anything else: the one-shot auto) runs that
//! part alone for 3 s on thin-isotropic (`ISO_CAT=thick-isotropic` for the
//! other), for `perf record`.
//!
//! `cargo run --release -p airlight-bench --example iso_cost`

use std::hint::black_box;

use airlight_bench::queries;
use airlight_bench::sweep::{median, time_ns, Settings};
use airlight_core::eval::closed_form;
use airlight_core::frame::Geometry;
use airlight_core::special::e1_scaled_c;
use airlight_core::{airlight, Method, Prepared};
use num_complex::Complex64;

fn main() {
    // ISO_BATCHES=N: the fastest of N batches (the bench's 3 by default; more on a loaded machine)
    let batches = std::env::var("ISO_BATCHES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3);
    let s = Settings { batch_ns: 5e4, batches };
    let m = Method::Auto { tolerance: 1e-6 };
    let cats = queries::categories(100, 20240605);
    if let Some(mode) = std::env::args().nth(1) {
        // a loop for `perf record`: `iso_cost frame|one-shot`
        // ISO_CAT=thick-isotropic for the other category
        let name = std::env::var("ISO_CAT").unwrap_or_else(|_| "thin-isotropic".into());
        let c = cats.iter().find(|c| c.name == name).unwrap();
        let t = std::time::Instant::now();
        while t.elapsed().as_secs_f64() < 3.0 {
            for q in &c.queries {
                match mode.as_str() {
                    "frame" => {
                        let _ = black_box(Geometry::new(&q.ray, &q.medium, &q.light));
                    }
                    "closed_form" => {
                        let _ = black_box(airlight(&q.ray, &q.medium, &q.light, &Method::ClosedForm));
                    }
                    _ => {
                        let _ = black_box(airlight(&q.ray, &q.medium, &q.light, &m));
                    }
                }
            }
        }
        return;
    }
    println!("median ns per call over each category's queries; ratios to the floor");
    for c in cats.iter().filter(|c| c.isotropic) {
        let (mut floor, mut frame, mut cf, mut prep, mut one) = (vec![], vec![], vec![], vec![], vec![]);
        let mut one_cf = vec![];
        for q in &c.queries {
            let (va, vb) = q.v_range;
            let vb = if vb.is_finite() { vb } else { va };
            let za = Complex64::new(q.big_h * va, q.big_h);
            let zb = Complex64::new(q.big_h * vb, q.big_h);
            floor.push(time_ns(&s, || {
                black_box(e1_scaled_c(black_box(za)));
                black_box(e1_scaled_c(black_box(zb)));
            }));
            frame.push(time_ns(&s, || {
                let _ = black_box(Geometry::new(
                    black_box(&q.ray),
                    black_box(&q.medium),
                    black_box(&q.light),
                ));
            }));
            if let Ok(Geometry::Frame(f)) = Geometry::new(&q.ray, &q.medium, &q.light) {
                cf.push(time_ns(&s, || {
                    let _ = black_box(closed_form::evaluate(black_box(&f)));
                }));
            }
            let p = Prepared::new(&q.medium, &q.light, &m).unwrap();
            prep.push(time_ns(&s, || {
                let _ = black_box(black_box(&p).airlight(black_box(&q.ray)));
            }));
            one.push(time_ns(&s, || {
                let _ = black_box(airlight(
                    black_box(&q.ray),
                    black_box(&q.medium),
                    black_box(&q.light),
                    black_box(&m),
                ));
            }));
            one_cf.push(time_ns(&s, || {
                let _ = black_box(airlight(
                    black_box(&q.ray),
                    black_box(&q.medium),
                    black_box(&q.light),
                    black_box(&Method::ClosedForm),
                ));
            }));
        }
        loops(c);
        let fl = median(&mut floor);
        println!("{}: {} queries", c.name, c.queries.len());
        for (name, v) in [
            ("floor (2 e1_scaled_c)", fl),
            ("frame (Geometry::new)", median(&mut frame)),
            ("closed_form on a frame", median(&mut cf)),
            ("prepared auto 1e-6", median(&mut prep)),
            ("one-shot auto 1e-6", median(&mut one)),
            ("one-shot closed_form", median(&mut one_cf)),
        ] {
            println!("  {name:<24} {v:7.1} ns  {:5.2}x", v / fl);
        }
    }
}

/// Mean ns per query of `f` over all queries, looped (no per-call timer).
fn looped(qs: &[queries::Query], mut f: impl FnMut(&queries::Query)) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let t = std::time::Instant::now();
        for _ in 0..200 {
            for q in qs {
                f(black_box(q));
            }
        }
        best = best.min(t.elapsed().as_nanos() as f64 / (200 * qs.len()) as f64);
    }
    best
}

fn loops(c: &queries::Category) {
    let m = Method::Auto { tolerance: 1e-6 };
    let frames: Vec<_> = c
        .queries
        .iter()
        .map(|q| match Geometry::new(&q.ray, &q.medium, &q.light) {
            Ok(Geometry::Frame(f)) => Some(f),
            _ => None,
        })
        .collect();
    let qs = &c.queries;
    let empty = looped(qs, |q| {
        black_box(q);
    });
    let floor = looped(qs, |q| {
        let (va, vb) = q.v_range;
        let vb = if vb.is_finite() { vb } else { va };
        black_box(e1_scaled_c(Complex64::new(q.big_h * va, q.big_h)));
        black_box(e1_scaled_c(Complex64::new(q.big_h * vb, q.big_h)));
    });
    let frame = looped(qs, |q| {
        let _ = black_box(Geometry::new(&q.ray, &q.medium, &q.light));
    });
    let mut k = 0;
    let cf = looped(qs, |_| {
        if let Some(f) = &frames[k % frames.len()] {
            let _ = black_box(closed_form::evaluate(black_box(f)));
        }
        k += 1;
    });
    let one = looped(qs, |q| {
        let _ = black_box(airlight(&q.ray, &q.medium, &q.light, &m));
    });
    println!(
        "  looped means: empty {empty:.1}, floor {floor:.1}, frame {frame:.1}, closed_form {cf:.1}, one-shot {one:.1} ns (one-shot / floor {:.2})",
        one / floor
    );
}
