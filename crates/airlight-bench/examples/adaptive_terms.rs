//! How the number of Taylor terms of `adaptive` trades pieces for terms:
//! for each tolerance (1e-3, 1e-6, 1e-9) and each fixed number of terms, the
//! mean time and mean pieces per query, the worst relative error and the
//! number of queries above the tolerance, over every query category of the
//! bench (100 queries each, the bench's seed), and the same for `terms: 0`
//! (the terms chosen from the tolerance by
//! `airlight_core::eval::adaptive::default_terms`).
//!
//! `cargo run --release -p airlight-bench --example adaptive_terms`
//!
//! A measurement tool: the times are of one run on whatever machine runs it
//! (quote medians of several runs); the pieces and errors are deterministic.

use std::hint::black_box;
use std::time::Instant;

use airlight_bench::queries;
use airlight_bench::sweep::rel_err;
use airlight_core::{airlight, Method};

fn main() {
    let cats = queries::categories(100, 20240605);
    let all: Vec<&queries::Query> = cats.iter().flat_map(|c| c.queries.iter()).collect();
    println!("{} queries in {} categories", all.len(), cats.len());
    for tol in [1e-3, 1e-6, 1e-9] {
        for terms in [0, 4, 6, 8, 10, 12, 16, 20] {
            let m = Method::Adaptive { tolerance: tol, terms };
            let (mut pieces, mut maxe, mut over, mut failed) = (0u64, 0.0f64, 0, 0);
            let t = Instant::now();
            for q in &all {
                match black_box(airlight(&q.ray, &q.medium, &q.light, &m)) {
                    Ok(e) => {
                        pieces += u64::from(e.work.pieces);
                        let r = rel_err(e.value, q.reference);
                        maxe = maxe.max(r);
                        if r.is_nan() || r > tol {
                            over += 1;
                        }
                    }
                    Err(_) => failed += 1,
                }
            }
            let us = t.elapsed().as_secs_f64() * 1e6 / all.len() as f64;
            let label = if terms == 0 {
                "auto".to_string()
            } else {
                terms.to_string()
            };
            println!(
                "tol {tol:.0e} terms {label:>4}: {us:7.2} us/query, mean pieces {:6.1}, max err {maxe:.1e}, over tol {over}, errors {failed}",
                pieces as f64 / all.len() as f64
            );
        }
    }
}
