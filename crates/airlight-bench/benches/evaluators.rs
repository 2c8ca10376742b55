//! Criterion timings of the evaluators on a few categories, each checked
//! before it is timed (house style, item 12): the reference against the
//! mpmath data, then every method with a claimed error against the
//! reference on the very queries it is timed on. The full sweep with tables
//! and plots is the `airlight-bench` binary (docs/bench/README.md).
//!
//! `CARGO_TARGET_DIR=/work/target-bench cargo bench -p airlight-bench`

use std::hint::black_box;

use airlight_bench::mpmath;
use airlight_bench::queries::{self, Category};
use airlight_bench::sweep::{claimed_bound, errors};
use airlight_core::special::e1_scaled_c;
use airlight_core::{airlight, Method};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use num_complex::Complex64;

const QUERIES: usize = 16;

fn methods() -> Vec<(&'static str, Method)> {
    vec![
        ("auto_1e-6", Method::Auto { tolerance: 1e-6 }),
        (
            "adaptive_1e-6",
            Method::Adaptive {
                tolerance: 1e-6,
                terms: 0,
            },
        ),
        ("gauss_legendre_32", Method::GaussLegendre { nodes: 32 }),
        ("ray_march_1024", Method::RayMarch { steps: 1024 }),
        ("equiangular_256", Method::Equiangular { samples: 256, seed: 1 }),
        ("reference", Method::Reference),
    ]
}

fn verify(c: &Category, name: &str, m: &Method) {
    if let Some(bound) = claimed_bound(m) {
        let e = errors(m, &c.queries);
        let bad = e.iter().filter(|&&x| x.is_nan() || x > bound).count();
        assert!(
            bad == 0,
            "{name} fails its claimed error {bound:e} on {bad}/{} queries of {}: not timing a wrong answer",
            e.len(),
            c.name
        );
    }
}

fn bench(cr: &mut Criterion) {
    let lines = mpmath::load().expect("tests/data/airlight.jsonl");
    mpmath::assert_reference(&lines);
    let wanted = ["thin-isotropic", "thick-hg0.9", "cone-near", "cos_power-far"];
    let cats: Vec<Category> = queries::categories(QUERIES, 20240605)
        .into_iter()
        .filter(|c| wanted.contains(&c.name.as_str()))
        .collect();
    for c in &cats {
        let mut g = cr.benchmark_group(c.name.as_str());
        g.throughput(Throughput::Elements(c.queries.len() as u64));
        g.sample_size(20);
        g.warm_up_time(std::time::Duration::from_millis(300));
        g.measurement_time(std::time::Duration::from_secs(1));
        for (name, m) in methods() {
            verify(c, name, &m);
            g.bench_function(name, |b| {
                b.iter(|| {
                    for q in &c.queries {
                        let _ = black_box(airlight(
                            black_box(&q.ray),
                            black_box(&q.medium),
                            black_box(&q.light),
                            black_box(&m),
                        ));
                    }
                })
            });
        }
        if c.isotropic {
            let args: Vec<(Complex64, Complex64)> = c
                .queries
                .iter()
                .map(|q| {
                    let (va, vb) = q.v_range;
                    let vb = if vb.is_finite() { vb } else { va };
                    (
                        Complex64::new(q.big_h * va, q.big_h),
                        Complex64::new(q.big_h * vb, q.big_h),
                    )
                })
                .collect();
            g.bench_function("floor_two_e1_scaled_c", |b| {
                b.iter(|| {
                    for (za, zb) in &args {
                        black_box(e1_scaled_c(black_box(*za)));
                        black_box(e1_scaled_c(black_box(*zb)));
                    }
                })
            });
        }
        g.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
