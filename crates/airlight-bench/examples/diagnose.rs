//! Prints the queries of a category on which `auto` misses its claimed
//! error, with independent estimates (fine ray marching, Gauss-Legendre at
//! its maximum, adaptive at 1e-11) so that a wrong reference can be told
//! from a wrong evaluator.
//!
//! `cargo run --release -p airlight-bench --example diagnose -- CATEGORY [TOL]`

use airlight_bench::queries;
use airlight_bench::sweep::rel_err;
use airlight_core::{airlight, Method};

fn main() {
    let mut args = std::env::args().skip(1);
    let name = args.next().unwrap_or_else(|| "cos_power-far".into());
    let tol: f64 = args.next().map(|s| s.parse().unwrap()).unwrap_or(1e-6);
    let cats = queries::categories(100, 20240605);
    let c = cats.iter().find(|c| c.name == name).expect("no such category");
    for (k, q) in c.queries.iter().enumerate() {
        let v = |m: Method| {
            airlight(&q.ray, &q.medium, &q.light, &m)
                .map(|e| (e.value, e.work.total()))
                .unwrap_or((f64::NAN, 0))
        };
        let (auto, work) = v(Method::Auto { tolerance: tol });
        if rel_err(auto, q.reference) <= 10.0 * tol {
            continue;
        }
        println!(
            "query {k}: {:?}\n  {:?}\n  {:?}\n  H {:.3e}, v range {:?}",
            q.ray, q.medium, q.light, q.big_h, q.v_range
        );
        println!("  reference         {:.15e}", q.reference);
        println!(
            "  auto {tol:e}      {:.15e} (rel {:.2e}, {work} pieces)",
            auto,
            rel_err(auto, q.reference)
        );
        for (label, m) in [
            (
                "adaptive 1e-11",
                Method::Adaptive {
                    tolerance: 1e-11,
                    terms: 0,
                },
            ),
            ("gauss_legendre 256", Method::GaussLegendre { nodes: 256 }),
            ("ray_march 2^22", Method::RayMarch { steps: 1 << 22 }),
            (
                "equiangular 2^20",
                Method::Equiangular {
                    samples: 1 << 20,
                    seed: 3,
                },
            ),
        ] {
            let (x, _) = v(m);
            println!(
                "  {label:<18}{x:.15e} (rel to reference {:.2e})",
                rel_err(x, q.reference)
            );
        }
    }
}
