// measurement tool (not a test): timing over the reference lines: mean time per evaluation and max error
#[path = "../tests/common/mod.rs"]
mod common;
use airlight_core::{airlight, Expansion, Method};
use std::time::Instant;
fn main() {
    let cases = common::load_airlight();
    let methods = [
        Method::Auto { tolerance: 1e-3 },
        Method::Auto { tolerance: 1e-6 },
        Method::Auto { tolerance: 1e-9 },
        Method::Adaptive {
            tolerance: 1e-6,
            terms: 6,
        },
        Method::Adaptive {
            tolerance: 1e-6,
            terms: 10,
        },
        Method::Adaptive {
            tolerance: 1e-6,
            terms: 14,
        },
        Method::GaussLegendre { nodes: 16 },
        Method::GaussLegendre { nodes: 64 },
        Method::Dual {
            terms: 16,
            expansion: Expansion::Midpoint,
        },
        Method::RayMarch { steps: 1024 },
        Method::Reference,
    ];
    for m in methods {
        let reps = 20;
        let t = Instant::now();
        let mut maxe = 0.0f64;
        let mut work = 0u64;
        for _ in 0..reps {
            for c in &cases {
                let e = airlight(&c.ray, &c.medium.channel(0), &c.light, &m).unwrap();
                maxe = maxe.max(common::rel_err(e.value * c.intensity[0], c.reference));
                work += e.work as u64;
            }
        }
        let dt = t.elapsed().as_secs_f64() / (reps * cases.len()) as f64;
        println!(
            "{:<50} {:>9.2} us/eval  max err {:.1e}  mean work {:.1}",
            format!("{m:?}"),
            dt * 1e6,
            maxe,
            work as f64 / (reps * cases.len()) as f64
        );
    }
}
