//! Every evaluator against the 40-digit mpmath data (`tests/data/airlight.jsonl`).

mod common;

use airlight_core::{airlight, airlight_rgb, Method};
use common::{load_airlight, rel_err};

/// Runs `method` on every line; returns the per-line relative errors.
fn errors(method: Method) -> Vec<(usize, String, f64, f64, f64)> {
    load_airlight()
        .iter()
        .map(|c| {
            let v = airlight_rgb(&c.ray, &c.medium, &c.light, c.intensity, &method).unwrap()[0];
            (c.line, c.category.clone(), v, c.reference, rel_err(v, c.reference))
        })
        .collect()
}

fn report(name: &str, errs: &[(usize, String, f64, f64, f64)]) -> (f64, f64) {
    let mut e: Vec<f64> = errs.iter().map(|x| x.4).collect();
    e.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let p99 = e[((e.len() as f64) * 0.99).ceil() as usize - 1];
    let max = *e.last().unwrap();
    println!("{name}: median {:.2e}, p99 {:.2e}, max {:.2e} over {} lines", e[e.len() / 2], p99, max, e.len());
    for x in errs.iter().filter(|x| x.4 > 1e-12) {
        println!("  line {} ({}): got {:e} ref {:e} rel {:.2e}", x.0, x.1, x.2, x.3, x.4);
    }
    (p99, max)
}

#[test]
fn reference_meets_1e_11_on_every_line() {
    let errs = errors(Method::Reference);
    let (_, max) = report("reference", &errs);
    assert!(max <= 1e-11, "max {max}");
}

#[test]
fn nothing_is_nan_negative_or_infinite() {
    for c in load_airlight() {
        for m in ["reference", "gauss_legendre", "ray_march", "equiangular", "dual", "first", "adaptive", "auto"] {
            let method = Method::by_name(m).unwrap();
            let v = airlight(&c.ray, &c.medium.channel(0), &c.light, &method);
            if let Ok(e) = v {
                assert!(e.value.is_finite() && e.value >= 0.0, "{m} line {}: {}", c.line, e.value);
            }
        }
    }
}
