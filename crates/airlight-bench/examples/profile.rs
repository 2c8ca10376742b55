//! Runs one evaluator on one category in a loop, for `perf record`:
//!
//! `perf record -g target/release/examples/profile thick-rayleigh 1e-6 5`
//! (auto at the tolerance; `gl:N` for gauss_legendre with N nodes).

use std::hint::black_box;
use std::time::Instant;

use airlight_bench::queries;
use airlight_core::{airlight, Method};

fn main() {
    let mut args = std::env::args().skip(1);
    let name = args.next().unwrap_or_else(|| "thick-rayleigh".into());
    let m = args.next().unwrap_or_else(|| "1e-6".into());
    let secs: f64 = args.next().map(|s| s.parse().unwrap()).unwrap_or(5.0);
    let method = match m.strip_prefix("gl:") {
        Some(n) => Method::GaussLegendre {
            nodes: n.parse().unwrap(),
        },
        None => Method::Auto {
            tolerance: m.parse().unwrap(),
        },
    };
    let cats = queries::categories(100, 20240605);
    let c = cats.iter().find(|c| c.name == name).expect("no such category");
    let t = Instant::now();
    let mut n = 0u64;
    while t.elapsed().as_secs_f64() < secs {
        for q in &c.queries {
            let _ = black_box(airlight(&q.ray, &q.medium, &q.light, &method));
        }
        n += c.queries.len() as u64;
    }
    eprintln!(
        "{n} evaluations, {:.0} ns each",
        t.elapsed().as_nanos() as f64 / n as f64
    );
}
