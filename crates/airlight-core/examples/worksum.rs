// measurement tool (not a test): mean work, time and worst error of adaptive over the reference lines, per tolerance and terms
#[path = "../tests/common/mod.rs"]
mod common;
use airlight_core::{airlight, Method};
use std::time::Instant;
fn main() {
    let cases = common::load_airlight();
    for tol in [1e-3, 1e-6, 1e-9] {
        for terms in [4, 6, 8, 10, 12, 16, 20] {
            let m = Method::Adaptive { tolerance: tol, terms };
            let (mut work, mut maxe, mut over) = (0u32, 0.0f64, 0);
            let t = Instant::now();
            for _ in 0..10 {
                for c in &cases {
                    let e = airlight(&c.ray, &c.medium.channel(0), &c.light, &m).unwrap();
                    work += e.work;
                    let r = common::rel_err(e.value * c.intensity[0], c.reference);
                    maxe = maxe.max(r);
                    if r > tol {
                        over += 1;
                    }
                }
            }
            let us = t.elapsed().as_secs_f64() * 1e6 / (10 * cases.len()) as f64;
            println!(
                "tol {tol:.0e} terms {terms:>2}: {us:6.2} us, mean work {:5.1}, max err {maxe:.1e}, over {over}",
                work as f64 / (10 * cases.len()) as f64
            );
        }
    }
}
