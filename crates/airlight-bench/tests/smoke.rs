//! A fast smoke test of the bench's verification logic on a handful of
//! queries: the reference passes the mpmath check, a poor method is caught,
//! a method's claimed error is enforced, and the targets' bookkeeping
//! picks the cheapest point that reaches an error level.

use airlight_bench::mpmath;
use airlight_bench::queries;
use airlight_bench::report::time_at;
use airlight_bench::sweep::{self, claimed_bound, errors, quantile, rel_err, Point, Settings, Stats};
use airlight_core::Method;

#[test]
fn reference_passes_and_a_poor_method_is_caught() {
    let lines = mpmath::load().unwrap();
    let c = mpmath::assert_reference(&lines);
    assert!(c.lines >= 50 && c.max_err <= mpmath::REFERENCE_BOUND);
    let poor = mpmath::check(&lines, &Method::GaussLegendre { nodes: 2 }, 1e-10);
    assert!(!poor.failing.is_empty());
}

#[test]
fn queries_are_deterministic_and_verified_claims_hold() {
    let a = queries::categories(2, 7);
    let b = queries::categories(2, 7);
    assert_eq!(a.len(), 25);
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x.name, y.name);
        for (p, q) in x.queries.iter().zip(&y.queries) {
            assert_eq!(p.reference, q.reference);
            assert!(p.reference > 1e-280);
        }
    }
    let thick = a.iter().find(|c| c.name == "thick-hg0.9").unwrap();
    assert!(thick.queries.iter().all(|q| q.big_h >= 10.0));
    // auto holds its claim on these queries; a 2-node rule reported as if it claimed 1e-6 would not
    let tol = 1e-6;
    let e = errors(&Method::Auto { tolerance: tol }, &thick.queries);
    assert!(e
        .iter()
        .all(|&x| x <= claimed_bound(&Method::Auto { tolerance: tol }).unwrap()));
    let s = Settings {
        batch_ns: 1e3,
        batches: 1,
    };
    let p = Point {
        family: "ray_march",
        param: ("steps", 2.0),
        method: Method::RayMarch { steps: 2 },
    };
    let st = sweep::measure(&p, thick, &s);
    assert!(st.failing.is_none() && st.err_max > 1e-3 && st.time_ns > 0.0);
    let p = Point {
        family: "auto",
        param: ("tolerance", tol),
        method: Method::Auto { tolerance: tol },
    };
    assert_eq!(sweep::measure(&p, thick, &s).failing, Some(0));
}

fn st(family: &'static str, t: f64, e: f64) -> Stats {
    Stats {
        family,
        param: ("x", t),
        time_ns: t,
        err_median: e,
        err_p99: e,
        err_max: e,
        failing: None,
        queries: 1,
        work_median: 0,
    }
}

#[test]
fn bookkeeping() {
    assert_eq!(rel_err(1.1, 1.0), 0.10000000000000009);
    assert_eq!(rel_err(0.0, 0.0), 0.0);
    assert_eq!(quantile(&[1.0, 2.0, 3.0, 4.0], 0.5), 2.0);
    assert_eq!(quantile(&[1.0, 2.0, 3.0, 4.0], 0.99), 4.0);
    let s = vec![st("gl", 10.0, 1e-3), st("gl", 20.0, 1e-7), st("gl", 40.0, 1e-12)];
    assert_eq!(time_at(&s, "gl", 1e-6).unwrap().time_ns, 20.0);
    assert!(time_at(&s, "gl", 1e-13).is_none());
}
