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
    println!(
        "{name}: median {:.2e}, p99 {:.2e}, max {:.2e} over {} lines",
        e[e.len() / 2],
        p99,
        max,
        e.len()
    );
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
        for m in [
            "reference",
            "gauss_legendre",
            "ray_march",
            "equiangular",
            "dual",
            "first",
            "adaptive",
            "auto",
        ] {
            let method = Method::by_name(m).unwrap();
            let v = airlight(&c.ray, &c.medium.channel(0), &c.light, &method);
            if let Ok(e) = v {
                assert!(
                    e.value.is_finite() && e.value >= 0.0,
                    "{m} line {}: {}",
                    c.line,
                    e.value
                );
            }
        }
    }
}

/// The target: error <= tolerance on >= 99% of lines and <= 10x on all.
fn meets(method: Method, tol: f64) {
    let errs = errors(method);
    let (p99, max) = report(&format!("{method:?}"), &errs);
    assert!(
        p99 <= tol && max <= 10.0 * tol,
        "{method:?}: p99 {p99:.2e}, max {max:.2e}"
    );
}

#[test]
fn adaptive_meets_its_tolerance() {
    for tol in [1e-3, 1e-6, 1e-9] {
        meets(
            Method::Adaptive {
                tolerance: tol,
                terms: 0,
            },
            tol,
        );
    }
}

#[test]
fn auto_meets_its_tolerance() {
    for tol in [1e-3, 1e-6, 1e-9] {
        meets(Method::Auto { tolerance: tol }, tol);
    }
}

#[test]
fn closed_form_is_exact_where_it_applies() {
    let mut n = 0;
    let mut worst = 0.0f64;
    for c in load_airlight() {
        let m = c.medium.channel(0);
        if let Ok(e) = airlight(&c.ray, &m, &c.light, &Method::ClosedForm) {
            let v = e.value * c.intensity[0];
            worst = worst.max(rel_err(v, c.reference));
            println!("  closed_form line {}: rel {:.3e}", c.line, rel_err(v, c.reference));
            assert!(
                rel_err(v, c.reference) < 1e-12,
                "line {}: {v} vs {}",
                c.line,
                c.reference
            );
            n += 1;
        }
    }
    println!("closed_form: max {worst:.2e} over {n} lines");
    assert!(n >= 5, "only {n} isotropic, Rayleigh or Schlick point-light lines");
}

/// The factor by which a measured error may exceed its documented figure in
/// [`paper_methods_error_table`] before the test fails.
const DOCUMENTED_FACTOR: f64 = 3.0;

/// The paper's methods and the baselines are not held to a tolerance
/// (math-notes: the series fail on forward peaks and kinks), but their
/// errors on this data are documented (README.md, "Accuracy"): this prints
/// them and fails when a median or maximum exceeds its documented figure by
/// more than [`DOCUMENTED_FACTOR`], so that a regression shows.
#[test]
fn paper_methods_error_table() {
    use airlight_core::Expansion::*;
    let dual = |terms| Method::Dual {
        terms,
        expansion: Midpoint,
    };
    // (label, method, documented median, documented max)
    let table = [
        (
            "first fixed 8",
            Method::First {
                terms: 8,
                expansion: Fixed,
            },
            1.0,
            3.3e44,
        ),
        (
            "first mid 8",
            Method::First {
                terms: 8,
                expansion: Midpoint,
            },
            6.6e-1,
            9.7e27,
        ),
        (
            "dual fixed 8",
            Method::Dual {
                terms: 8,
                expansion: Fixed,
            },
            4.6e-1,
            8.1e1,
        ),
        ("dual mid 8", dual(8), 8.4e-3, 1.0),
        ("dual mid 16", dual(16), 2.3e-4, 2.0),
        // 1.4e-5 before the table-driven complex Ei (a6a4474): the dual's
        // upward moment recurrence amplifies the Ei's last-bit rounding by
        // 1e6-1e10 on the thick lines 10 and 24 and the grazing line 54 (README)
        ("dual mid 24", dual(24), 3.9e-5, 2.3),
        ("gauss_legendre 16", Method::GaussLegendre { nodes: 16 }, 2.3e-8, 6.0e-2),
        (
            "gauss_legendre 64",
            Method::GaussLegendre { nodes: 64 },
            2.8e-15,
            2.5e-3,
        ),
        ("ray_march 256", Method::RayMarch { steps: 256 }, 3.9e-4, 1.2),
        (
            "equiangular 256",
            Method::Equiangular { samples: 256, seed: 7 },
            5.7e-4,
            4.8e-2,
        ),
    ];
    let mut failures = Vec::new();
    for (name, m, doc_median, doc_max) in table {
        let mut e: Vec<f64> = load_airlight()
            .iter()
            .filter_map(|c| {
                let v = airlight(&c.ray, &c.medium.channel(0), &c.light, &m).ok()?.value * c.intensity[0];
                assert!(v.is_finite());
                Some(rel_err(v, c.reference))
            })
            .collect();
        e.sort_by(|a, b| a.partial_cmp(b).unwrap());
        let (median, max) = (e[e.len() / 2], e[e.len() - 1]);
        println!(
            "{name:>20}: median {:.2e} p90 {:.2e} max {:.2e}",
            median,
            e[e.len() * 9 / 10],
            max
        );
        if !(median <= DOCUMENTED_FACTOR * doc_median && max <= DOCUMENTED_FACTOR * doc_max) {
            failures.push(format!(
                "{name}: median {median:.2e} (documented {doc_median:.1e}), max {max:.2e} (documented {doc_max:.1e})"
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "errors above {DOCUMENTED_FACTOR}x their documented figures:\n{}",
        failures.join("\n")
    );
}
