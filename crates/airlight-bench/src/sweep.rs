//! The evaluators and the parameter sweep of each, and the measurement:
//! verify (error against the reference) first, then time.
//!
//! Time per evaluation of one query: the query is evaluated in batches of
//! `reps` calls (`reps` chosen so that a batch lasts at least
//! [`Settings::batch_ns`]), `batches` times; the fastest batch divided by
//! `reps` is the query's time (the minimum filters out interruptions on a
//! shared machine). A category's time is the median over its queries.

use std::hint::black_box;
use std::time::Instant;

use airlight_core::special::e1_scaled_c;
use airlight_core::{airlight, Expansion, Method};
use num_complex::Complex64;

use crate::queries::{Category, Query};

/// One point of a sweep.
#[derive(Clone, Debug)]
pub struct Point {
    /// Evaluator family (the plot's series): auto, adaptive, first, dual, dual_fixed, ...
    pub family: &'static str,
    /// The swept parameter's name and value, e.g. ("tolerance", 1e-6).
    pub param: (&'static str, f64),
    pub method: Method,
}

/// The error the method claims, if any: a query is a failure when its
/// relative error exceeds this.
pub fn claimed_bound(m: &Method) -> Option<f64> {
    match *m {
        Method::Auto { tolerance } | Method::Adaptive { tolerance, .. } => Some(10.0 * tolerance),
        Method::Reference => Some(1e-10),
        _ => None,
    }
}

/// Families that are baselines for the targets (what a user would otherwise pick).
pub const BASELINES: [&str; 3] = ["gauss_legendre", "ray_march", "equiangular"];

/// The sweeps. `quick` keeps a few points of each.
pub fn sweep(quick: bool) -> Vec<Point> {
    let mut v = Vec::new();
    let tols: &[f64] = if quick {
        &[1e-3, 1e-6, 1e-9]
    } else {
        &[1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11]
    };
    for &t in tols {
        v.push(Point {
            family: "auto",
            param: ("tolerance", t),
            method: Method::Auto { tolerance: t },
        });
    }
    for &t in tols {
        v.push(Point {
            family: "adaptive",
            param: ("tolerance", t),
            method: Method::Adaptive { tolerance: t, terms: 0 },
        });
    }
    let terms: &[usize] = if quick { &[4, 16] } else { &[2, 4, 8, 12, 16, 24, 32] };
    for &n in terms {
        v.push(Point {
            family: "first",
            param: ("terms", n as f64),
            method: Method::First {
                terms: n,
                expansion: Expansion::Midpoint,
            },
        });
    }
    for &n in terms {
        v.push(Point {
            family: "dual",
            param: ("terms", n as f64),
            method: Method::Dual {
                terms: n,
                expansion: Expansion::Midpoint,
            },
        });
    }
    let fixed: &[usize] = if quick { &[4] } else { &[2, 4, 8, 16] };
    for &n in fixed {
        v.push(Point {
            family: "dual_fixed",
            param: ("terms", n as f64),
            method: Method::Dual {
                terms: n,
                expansion: Expansion::Fixed,
            },
        });
    }
    let nodes: &[usize] = if quick {
        &[8, 64]
    } else {
        &[2, 4, 8, 16, 32, 64, 128, 256]
    };
    for &n in nodes {
        v.push(Point {
            family: "gauss_legendre",
            param: ("nodes", n as f64),
            method: Method::GaussLegendre { nodes: n },
        });
    }
    let steps: &[usize] = if quick {
        &[64, 1024]
    } else {
        &[16, 64, 256, 1024, 4096, 16384, 65536]
    };
    for &n in steps {
        v.push(Point {
            family: "ray_march",
            param: ("steps", n as f64),
            method: Method::RayMarch { steps: n },
        });
    }
    let samples: &[usize] = if quick {
        &[64, 1024]
    } else {
        &[16, 64, 256, 1024, 4096, 16384]
    };
    for &n in samples {
        v.push(Point {
            family: "equiangular",
            param: ("samples", n as f64),
            method: Method::Equiangular { samples: n, seed: 1 },
        });
    }
    v.push(Point {
        family: "reference",
        param: ("-", 0.0),
        method: Method::Reference,
    });
    v.push(Point {
        family: "closed_form",
        param: ("-", 0.0),
        method: Method::ClosedForm,
    });
    v
}

/// Relative error with tests/data/README.md's convention below 1e-290.
pub fn rel_err(got: f64, reference: f64) -> f64 {
    if reference < 1e-290 {
        return if (0.0..=1e-290).contains(&got) {
            0.0
        } else {
            f64::INFINITY
        };
    }
    ((got - reference) / reference).abs()
}

#[derive(Clone, Copy, Debug)]
pub struct Settings {
    pub batch_ns: f64,
    pub batches: usize,
}

/// Measured statistics of one point over one category.
#[derive(Clone, Debug)]
pub struct Stats {
    pub family: &'static str,
    pub param: (&'static str, f64),
    /// Median over queries of the time per evaluation, in nanoseconds.
    pub time_ns: f64,
    pub err_median: f64,
    pub err_p99: f64,
    pub err_max: f64,
    /// Some(failing count) where the method claims an error bound.
    pub failing: Option<usize>,
    pub queries: usize,
    /// Median of `Estimate::work` (pieces, nodes, steps or samples; for auto, of the method it chose).
    pub work_median: u32,
}

/// `q`-quantile (nearest rank) of a sorted slice.
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    let n = sorted.len();
    let k = ((n as f64 * q).ceil() as usize).clamp(1, n);
    sorted[k - 1]
}

pub fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    quantile(v, 0.5)
}

/// The time of `f` per call in nanoseconds (fastest of `s.batches` batches).
pub fn time_ns(s: &Settings, mut f: impl FnMut()) -> f64 {
    let t0 = Instant::now();
    f();
    let once = t0.elapsed().as_nanos() as f64;
    let reps = ((s.batch_ns / once.max(1.0)).ceil() as usize).clamp(1, 1_000_000);
    let mut best = f64::INFINITY;
    for _ in 0..s.batches {
        let t = Instant::now();
        for _ in 0..reps {
            f();
        }
        best = best.min(t.elapsed().as_nanos() as f64 / reps as f64);
    }
    best
}

/// The errors of `method` on each query (infinite where it fails to answer).
pub fn errors(method: &Method, queries: &[Query]) -> Vec<f64> {
    queries
        .iter()
        .map(|q| match airlight(&q.ray, &q.medium, &q.light, method) {
            Ok(e) => rel_err(e.value, q.reference),
            Err(_) => f64::INFINITY,
        })
        .collect()
}

/// Verifies, then times, one point over one category.
pub fn measure(p: &Point, cat: &Category, s: &Settings) -> Stats {
    let q = &cat.queries;
    let mut err = errors(&p.method, q);
    let mut work: Vec<f64> = q
        .iter()
        .map(|q| airlight(&q.ray, &q.medium, &q.light, &p.method).map_or(0.0, |e| e.work.total() as f64))
        .collect();
    let failing = claimed_bound(&p.method).map(|b| err.iter().filter(|&&e| e.is_nan() || e > b).count());
    let mut times: Vec<f64> = q
        .iter()
        .map(|q| {
            time_ns(s, || {
                let _ = black_box(airlight(
                    black_box(&q.ray),
                    black_box(&q.medium),
                    black_box(&q.light),
                    black_box(&p.method),
                ));
            })
        })
        .collect();
    err.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    Stats {
        family: p.family,
        param: p.param,
        time_ns: median(&mut times),
        err_median: quantile(&err, 0.5),
        err_p99: quantile(&err, 0.99),
        err_max: *err.last().unwrap(),
        failing,
        queries: q.len(),
        work_median: median(&mut work) as u32,
    }
}

/// The floor of the isotropic targets: two complex `e^z E1(z)` evaluations
/// at the closed form's arguments `H (v_a + i)` and `H (v_b + i)` (for an
/// unbounded ray, `v_a` twice), and `auto` at tolerance 1e-6 on the same
/// query, timed right after it: the pair is measured query by query, so that a
/// change of the machine's load between the sweep and the floor (seen: the
/// floor alone moved 72-139 ns between runs) cannot move the ratio. Medians
/// over the category's queries, ns: `(floor, auto)`.
pub fn ei_floor_ns(cat: &Category, s: &Settings) -> (f64, f64) {
    let auto = Method::Auto { tolerance: 1e-6 };
    let (mut floor, mut beside): (Vec<f64>, Vec<f64>) = cat
        .queries
        .iter()
        .map(|q| {
            let (va, vb) = q.v_range;
            let vb = if vb.is_finite() { vb } else { va };
            let za = Complex64::new(q.big_h * va, q.big_h);
            let zb = Complex64::new(q.big_h * vb, q.big_h);
            let (mut f, mut a) = (f64::INFINITY, f64::INFINITY);
            // alternate three times, keeping each one's fastest
            for _ in 0..3 {
                f = f.min(time_ns(s, || {
                    black_box(e1_scaled_c(black_box(za)));
                    black_box(e1_scaled_c(black_box(zb)));
                }));
                a = a.min(time_ns(s, || {
                    let _ = black_box(airlight(
                        black_box(&q.ray),
                        black_box(&q.medium),
                        black_box(&q.light),
                        black_box(&auto),
                    ));
                }));
            }
            (f, a)
        })
        .unzip();
    (median(&mut floor), median(&mut beside))
}
