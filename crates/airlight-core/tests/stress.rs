//! Stress: properties of every evaluator over the whole valid input space
//! (issue 5, part 2). The space and its edges are declared in
//! `tests/common/strategies.rs`; the hazards these tests probe are described
//! in `docs/numerics.md`.
//!
//! Each property runs twice: in the default test run with a modest number of
//! cases ([`CASES`], the whole file well under 20 s in the test profile), and
//! under `#[ignore]` with [`CASES_LARGE`] cases:
//!
//! ```text
//! CARGO_TARGET_DIR=/work/target-stress cargo test -p airlight-core --test stress -- --ignored --nocapture
//! ```
//!
//! (`STRESS_CASES=n` overrides both counts.) Each run prints what it counted:
//! how often `first`/`dual` reported `Diverged`, how many queries had the light
//! on the segment, how many comparisons were skipped as ill-conditioned.
//!
//! ## Tolerances (STYLE item 3: one table, each with its reason)
//!
//! | constant | value | where | reason |
//! |---|---|---|---|
//! | [`AUTO_FACTOR`] | 10 | `auto` vs `reference` at tol 1e-3, 1e-6 | the issue's criterion: relative error <= 10 tol (the mpmath-data test allows 10 tol on every line, tol on 99%) |
//! | [`TINY`] | 1e-290 | every comparison | below it the reference itself underflows; any answer in [0, 1e-290] is right (tests/data/README.md convention) |
//! | [`REF_TRUST`] | 1e-3 | `auto` vs `reference` | the reference counts as truth when its own error estimate is below 1e-3 tol of its value; otherwise the case is counted as "reference unconverged" and not compared |
//! | [`TIGHT`] | 1e-9 | invariants on `auto` | tight enough that a real bug shows, loose enough that adaptive stays fast |
//! | [`INV_AUTO`] | 2e-8 | additivity, rigid motion, monotonicity on `auto` at [`TIGHT`] | two (or three) answers, each within 10 x 1e-9 |
//! | [`INV_REF`] | 1e-9 | the same on `reference` | reference stops at 1e-13 estimated and meets 1e-11 on the mpmath data, but its Gauss-Kronrod estimate is optimistic by up to ~100x on unbounded segments (1.4e-10 measured between a query and its rotation, cos^1 spot 100 away, unbounded; see known failure D for a worse case) |
//! | [`SCALE_TOL`] | 1e-12 | scaling law, both | scaling by a power of two is exact in the inputs, and every decision in the code is scale-invariant, so only the few non-scale-invariant guards (`1e-300` floors) may differ |
//! | [`SCALE_FLOOR`] | 1e-280 | scaling law | the reference stops on an absolute `1e-300` error floor (eval/reference.rs), so its relative accuracy is only `1e-300 / L` below ~1e-287; scaled values below the floor are not compared (counted) |
//! | [`COND_SAFETY`] | 10 | rigid motion | the motion rounds the inputs by a few ulps of the coordinates; the larger of the first-order condition number of `L` ([`conditioning`]) and the measured change of the reference under such a nudge of the light ([`sensitivity`]), times this safety factor, is added to the tolerance; cases where it exceeds [`COND_SKIP`] = 0.1 are not compared (counted) |
// `!(a >= b)` is deliberate: it is true for NaN, which must end the case.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

#[path = "common/strategies.rs"]
mod strategies;

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::time::Instant;

use airlight_core::{airlight, Estimate, EvalError, Expansion, Method, Phase, Profile};
use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence, TestCaseError, TestError, TestRunner};
use strategies::*;

const CASES: u32 = 400;
const CASES_LARGE: u32 = 20_000;
const AUTO_FACTOR: f64 = 10.0;
const TINY: f64 = 1e-290;
const REF_TRUST: f64 = 1e-3;
const TIGHT: f64 = 1e-9;
const INV_AUTO: f64 = 2e-8;
const INV_REF: f64 = 1e-9;
const SCALE_TOL: f64 = 1e-12;
const SCALE_FLOOR: f64 = 1e-280;
const COND_SAFETY: f64 = 10.0;
const COND_SKIP: f64 = 0.1;

// ---------------------------------------------------------------- harness

fn cases(default: u32) -> u32 {
    std::env::var("STRESS_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

/// Counts of outcomes, printed at the end of a property.
#[derive(Default)]
struct Tally(RefCell<BTreeMap<String, u64>>);

impl Tally {
    fn add(&self, key: impl Into<String>) {
        *self.0.borrow_mut().entry(key.into()).or_insert(0) += 1;
    }
    fn print(&self, name: &str) {
        let m = self.0.borrow();
        let s: Vec<String> = m.iter().map(|(k, v)| format!("{k}: {v}")).collect();
        println!("{name}: {}", s.join(", "));
    }
}

fn run<S: Strategy>(
    name: &str,
    n: u32,
    strategy: S,
    tally: &Tally,
    test: impl Fn(S::Value) -> Result<(), TestCaseError>,
) where
    S::Value: std::fmt::Debug,
{
    let config = Config {
        cases: n,
        source_file: Some(file!()),
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            "proptest-regressions/stress.txt",
        ))),
        max_shrink_iters: 2048,
        ..Config::default()
    };
    // Deterministic by default, so that a run is reproducible and CI is not
    // flaky; AIRLIGHT_STRESS_SEED=<u64> explores other cases.
    let seed: u64 = std::env::var("AIRLIGHT_STRESS_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0x00A1_C0DE);
    let mut bytes = [0u8; 32];
    bytes[..8].copy_from_slice(&seed.to_le_bytes());
    let rng = proptest::test_runner::TestRng::from_seed(proptest::test_runner::RngAlgorithm::ChaCha, &bytes);
    let mut runner = TestRunner::new_with_rng(config, rng);
    let start = Instant::now();
    let result = runner.run(&strategy, test);
    let secs = start.elapsed().as_secs_f64();
    tally.print(&format!("{name} ({n} cases, {secs:.1} s)"));
    match result {
        Ok(()) => {}
        Err(TestError::Fail(reason, value)) => {
            panic!("{name}: {reason}\nminimal failing input: {value:#?}")
        }
        Err(TestError::Abort(reason)) => panic!("{name}: aborted: {reason}"),
    }
}

/// The reported failures that the properties step around until they are
/// fixed, recognised by their signature in the answer; each has a regression
/// test at the end of this file. `None` for an answer without a known defect.
///
/// None is stepped around now: A (NaN estimate; last seen as issue 10's
/// `cos^e` zero at `nu = 0` and the thick-medium split to the ulp), C (closed
/// form cancelling) and E (`cos^e` underflow) are fixed, and a NaN estimate
/// fails `every_method_finite` like any other non-finite one.
fn known_failure(_q: &Query, _e: &Estimate) -> Option<&'static str> {
    None
}

/// Why a property skipped a query.
enum Skip {
    OnSegment,
    Known(&'static str),
}

/// The air-light of a query, or why it is not compared.
fn eval(q: &Query, m: &Method) -> Result<Result<f64, Skip>, EvalError> {
    match airlight(&q.ray(), &q.medium(), &q.light(), m) {
        Ok(e) => Ok(match known_failure(q, &e) {
            Some(k) => Err(Skip::Known(k)),
            None => Ok(e.value),
        }),
        Err(EvalError::LightOnSegment) => Ok(Err(Skip::OnSegment)),
        Err(e) => Err(e),
    }
}

fn must(q: &Query, m: &Method) -> Result<Result<f64, Skip>, TestCaseError> {
    eval(q, m).map_err(|e| TestCaseError::fail(format!("{m:?} returned {e:?}")))
}

/// All of `vs`, or the first reason to skip (counted in `tally`).
fn all<const K: usize>(vs: [Result<f64, Skip>; K], tally: &Tally, m: &Method) -> Option<[f64; K]> {
    let mut out = [0.0; K];
    for (o, v) in out.iter_mut().zip(vs) {
        match v {
            Ok(x) => *o = x,
            Err(Skip::OnSegment) => {
                tally.add("light on segment");
                return None;
            }
            Err(Skip::Known(k)) => {
                tally.add(format!("{} known failure {k}", m.name()));
                return None;
            }
        }
    }
    Some(out)
}

/// `|a - b| <= tol max(a, b)`, or both below [`TINY`].
fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * a.max(b) || (a.max(b) <= TINY)
}

fn closed_form_applies(q: &Query) -> bool {
    matches!(q.profile, Profile::Uniform)
        && (q.phase.is_isotropic() || q.phase.is_rayleigh() || matches!(q.phase, Phase::Schlick { .. }))
}

// ---------------------------------------------------------------- methods

/// Every evaluator, with parameters drawn over their valid ranges.
fn methods() -> impl Strategy<Value = Vec<Method>> {
    let expansion = prop_oneof![Just(Expansion::Fixed), Just(Expansion::Midpoint)];
    (
        (1usize..=32, expansion.clone(), 1usize..=32, expansion),
        (
            log_uniform(1e-12, 0.5),
            prop_oneof![Just(0usize), 2usize..=32],
            log_uniform(1e-12, 0.5),
        ),
        (1usize..=256, 1usize..=4096, 1usize..=1024, any::<u64>()),
    )
        .prop_map(
            |((tf, ef, td, ed), (tol, terms, atol), (nodes, steps, samples, seed))| {
                vec![
                    Method::Reference,
                    Method::ClosedForm,
                    Method::Auto { tolerance: 1e-3 },
                    Method::Auto { tolerance: 1e-6 },
                    Method::Auto { tolerance: atol },
                    Method::First {
                        terms: tf,
                        expansion: ef,
                    },
                    Method::Dual {
                        terms: td,
                        expansion: ed,
                    },
                    Method::Adaptive { tolerance: tol, terms },
                    Method::GaussLegendre { nodes },
                    Method::RayMarch { steps },
                    Method::Equiangular { samples, seed },
                ]
            },
        )
}

fn every_method_is_finite_and_non_negative(n: u32) {
    let tally = Tally::default();
    run(
        "every method finite, >= 0",
        n,
        (query(), methods()),
        &tally,
        |(q, ms)| {
            let on_segment = matches!(eval(&q, &Method::Reference), Ok(Err(Skip::OnSegment)));
            if on_segment {
                tally.add("light on segment");
            }
            for m in &ms {
                match airlight(&q.ray(), &q.medium(), &q.light(), m) {
                    Ok(e) => {
                        if let Some(k) = known_failure(&q, &e) {
                            tally.add(format!("{} known failure {k}", m.name()));
                            continue;
                        }
                        prop_assert!(
                            !on_segment,
                            "{m:?}: a value where reference says the light is on the segment"
                        );
                        prop_assert!(e.value.is_finite() && e.value >= 0.0, "{m:?}: value {}", e.value);
                        prop_assert!(
                            e.error_estimate.is_finite() && e.error_estimate >= 0.0,
                            "{m:?}: error estimate {} (value {})",
                            e.error_estimate,
                            e.value
                        );
                        if matches!(m, Method::ClosedForm) {
                            // an empty segment is 0 for every method, before any method-specific check
                            prop_assert!(
                                closed_form_applies(&q) || (q.t_min == q.t_max && e.value == 0.0),
                                "closed_form answered a case it does not apply to"
                            );
                        }
                        tally.add(format!("{} ok", m.name()));
                    }
                    Err(EvalError::LightOnSegment) => {
                        prop_assert!(on_segment, "{m:?}: LightOnSegment, reference disagrees")
                    }
                    Err(EvalError::Unsupported { .. }) if matches!(m, Method::ClosedForm) => {
                        prop_assert!(!closed_form_applies(&q), "closed_form refused a case it applies to");
                    }
                    Err(EvalError::Diverged { .. }) if matches!(m, Method::First { .. } | Method::Dual { .. }) => {
                        tally.add(format!("{} diverged", m.name()));
                    }
                    Err(e) => prop_assert!(false, "{m:?}: unexpected error {e:?}"),
                }
            }
            Ok(())
        },
    );
}

#[test]
fn every_method_finite() {
    every_method_is_finite_and_non_negative(cases(CASES));
}

#[test]
#[ignore = "large: run with --ignored"]
fn every_method_finite_large() {
    every_method_is_finite_and_non_negative(cases(CASES_LARGE));
}

// ---------------------------------------------------------------- auto vs reference

/// The reference value of a query, or `None` (tallied) where the light lies
/// on the segment; any other reference error fails the case.
fn reference_or_skip(q: &Query, tally: &Tally) -> Result<Option<Estimate>, TestCaseError> {
    match airlight(&q.ray(), &q.medium(), &q.light(), &Method::Reference) {
        Err(EvalError::LightOnSegment) => {
            tally.add("light on segment");
            Ok(None)
        }
        r => r
            .map(Some)
            .map_err(|e| TestCaseError::fail(format!("reference: {e:?}"))),
    }
}

fn auto_matches_reference(n: u32, tol: f64) {
    let tally = Tally::default();
    run(&format!("auto({tol:e}) vs reference"), n, query(), &tally, |q| {
        let Some(r) = reference_or_skip(&q, &tally)? else {
            return Ok(());
        };
        if r.value >= TINY && r.error_estimate > REF_TRUST * tol * r.value {
            tally.add("reference unconverged");
            return Ok(());
        }
        let a = airlight(&q.ray(), &q.medium(), &q.light(), &Method::Auto { tolerance: tol })
            .map_err(|e| TestCaseError::fail(format!("auto: {e:?}")))?;
        if let Some(k) = known_failure(&q, &a) {
            tally.add(format!("known failure {k}"));
            return Ok(());
        }
        tally.add(format!("compared ({})", a.method.name()));
        // auto's last resort (eval/auto.rs `pieces`): the adaptive pieces ran out
        // or met a non-finite number; none is known on this space (issue 10's
        // NaN pieces made 36 of the large run's 40 000 comparisons come from it)
        prop_assert!(
            !matches!(a.method, Method::Reference),
            "auto fell back to the reference quadrature: {a:?}"
        );
        let ok = if r.value < TINY {
            (a.value - r.value).abs() <= TINY
        } else {
            (a.value - r.value).abs() <= AUTO_FACTOR * tol * r.value
        };
        prop_assert!(
            ok,
            "auto {} ({}, {} pieces, est {:e}) vs reference {} (est {:e}): rel {:.3e}",
            a.value,
            a.method.name(),
            a.work.total(),
            a.error_estimate,
            r.value,
            r.error_estimate,
            ((a.value - r.value) / r.value).abs()
        );
        Ok(())
    });
}

#[test]
fn auto_1e_3_matches_reference() {
    auto_matches_reference(cases(CASES), 1e-3);
}

#[test]
fn auto_1e_6_matches_reference() {
    auto_matches_reference(cases(CASES), 1e-6);
}

#[test]
#[ignore = "large: run with --ignored"]
fn auto_1e_3_matches_reference_large() {
    auto_matches_reference(cases(CASES_LARGE), 1e-3);
}

#[test]
#[ignore = "large: run with --ignored"]
fn auto_1e_6_matches_reference_large() {
    auto_matches_reference(cases(CASES_LARGE), 1e-6);
}

// ---------------------------------------------------------------- closed form vs reference

/// The space of [`query`] with a point light in a medium whose phase has a
/// closed form: isotropic, Rayleigh, Cornette-Shanks at `g = 0` and Schlick
/// (`k` from [`strategies::asymmetry`], `+-0.9999` included).
fn closed_form_query() -> impl Strategy<Value = Query> {
    let phase = prop_oneof![
        Just(Phase::Isotropic),
        Just(Phase::Rayleigh),
        Just(Phase::CornetteShanks { g: 0.0 }),
        asymmetry().prop_map(|k| Phase::Schlick { k }),
        asymmetry().prop_map(|k| Phase::Schlick { k }),
    ];
    (query(), phase).prop_map(|(q, phase)| Query {
        phase,
        profile: Profile::Uniform,
        ..q
    })
}

/// `closed_form`'s value within its own error estimate of the reference
/// (plus the reference's trust and `TINY`), everywhere on its domain: the
/// estimate is what `auto` judges it by, so an estimate that understates the
/// error (the Rayleigh and Schlick partial fractions cancelling near
/// `k = +-1`, the ends cancelling on a short segment) would let `auto`
/// accept a wrong value.
fn closed_form_within_its_estimate(n: u32) {
    let tally = Tally::default();
    run("closed_form within its estimate", n, closed_form_query(), &tally, |q| {
        let Some(r) = reference_or_skip(&q, &tally)? else {
            return Ok(());
        };
        // closed_form itself, then auto's closed form at three tolerances
        // (its E1 and E3 truncated at the tolerance's level,
        // special::Truncation), where auto takes it
        let methods = [
            Method::ClosedForm,
            Method::Auto { tolerance: 1e-2 },
            Method::Auto { tolerance: 1e-6 },
            Method::Auto { tolerance: 1e-9 },
        ];
        for m in methods {
            let c = airlight(&q.ray(), &q.medium(), &q.light(), &m)
                .map_err(|e| TestCaseError::fail(format!("{m:?}: {e:?}")))?;
            if m != Method::ClosedForm && c.method != Method::ClosedForm {
                // auto took another evaluator: the other properties' business
                continue;
            }
            if m == Method::ClosedForm {
                tally.add(if c.error_estimate <= 1e-7 * c.value {
                    "compared (estimate <= 1e-7)"
                } else {
                    "compared (estimate > 1e-7)"
                });
            }
            let slack = c.error_estimate + r.error_estimate + 1e-12 * r.value + TINY;
            prop_assert!(
                (c.value - r.value).abs() <= slack,
                "{m:?}'s closed form {} (est {:e}) vs reference {} (est {:e}): rel {:.3e}",
                c.value,
                c.error_estimate,
                r.value,
                r.error_estimate,
                ((c.value - r.value) / r.value).abs()
            );
        }
        Ok(())
    });
}

#[test]
fn closed_form_meets_its_estimate() {
    closed_form_within_its_estimate(cases(CASES));
}

#[test]
#[ignore = "large: run with --ignored"]
fn closed_form_meets_its_estimate_large() {
    closed_form_within_its_estimate(cases(CASES_LARGE));
}

// ---------------------------------------------------------------- cos^e zero at nu = 0

/// The space of [`query`] with a `cos^e` spot (the exponents of
/// [`strategies::profile`]) whose axis is perpendicular to the ray, pointing
/// at its line: `cos_l -> 0` as `t -> inf`, the profile's zero at `nu = 0`
/// (`d_el = 0` up to rounding; issue 10's NaN pieces). Before the fix, a scan
/// of 20 000 draws of [`query`] with every axis drawn this way found, among
/// the 11 416 `cos^e` answers at 1e-3 and 1e-6, 813 `adaptive` answers with a
/// non-finite estimate and 643 `auto` answers from its reference fallback
/// (after: none; its 17 104 cone answers had 2 fallbacks and 1 answer off by
/// 1.3e-5 at 1e-6, failures of the 90 degree cone's numbers, fixed since:
/// [`regression_hemisphere_edge_grazing`]; [`query`] itself now draws such an
/// axis for every profile, one in nine, and a scan with every axis drawn so,
/// seeds 0-3, passes all eight large properties).
fn perpendicular_cos_power_query() -> impl Strategy<Value = Query> {
    (
        query(),
        prop_oneof![
            1 => Just(1000.0),
            1 => Just(EXP_MAX),
            4 => log_uniform(0.1, EXP_MAX),
        ],
    )
        .prop_map(|(q, e)| {
            let d = norm(q.direction);
            let to_line = sub(q.origin, q.position);
            let p = sub(to_line, scale(d, dot(to_line, d)));
            let axis = if dot(p, p) > 0.0 { norm(p) } else { q.axis };
            Query {
                axis,
                profile: Profile::CosPower { exponent: e },
                ..q
            }
        })
}

fn perpendicular_cos_power(n: u32) {
    let tally = Tally::default();
    run(
        "cos^e, axis perpendicular to the ray",
        n,
        perpendicular_cos_power_query(),
        &tally,
        |q| {
            let Some(r) = reference_or_skip(&q, &tally)? else {
                return Ok(());
            };
            for tol in [1e-3, 1e-6] {
                let ad = airlight(
                    &q.ray(),
                    &q.medium(),
                    &q.light(),
                    &Method::Adaptive {
                        tolerance: tol,
                        terms: 0,
                    },
                )
                .map_err(|e| TestCaseError::fail(format!("adaptive: {e:?}")))?;
                prop_assert!(
                    ad.error_estimate.is_finite() && ad.error_estimate >= 0.0,
                    "adaptive({tol:e}): {ad:?}"
                );
                let a = airlight(&q.ray(), &q.medium(), &q.light(), &Method::Auto { tolerance: tol })
                    .map_err(|e| TestCaseError::fail(format!("auto: {e:?}")))?;
                prop_assert!(
                    a.error_estimate.is_finite() && a.error_estimate >= 0.0,
                    "auto({tol:e}): {a:?}"
                );
                prop_assert!(
                    !matches!(a.method, Method::Reference),
                    "auto({tol:e}) fell back to the reference quadrature: {a:?}"
                );
                if r.value >= TINY && r.error_estimate > REF_TRUST * tol * r.value {
                    tally.add("reference unconverged");
                    continue;
                }
                let ok = if r.value < TINY {
                    (a.value - r.value).abs() <= TINY
                } else {
                    (a.value - r.value).abs() <= AUTO_FACTOR * tol * r.value
                };
                prop_assert!(
                    ok,
                    "auto({tol:e}) {} ({} pieces, est {:e}) vs reference {}: rel {:.3e}",
                    a.value,
                    a.work.total(),
                    a.error_estimate,
                    r.value,
                    ((a.value - r.value) / r.value).abs()
                );
                tally.add(format!("compared at {tol:e}"));
            }
            Ok(())
        },
    );
}

#[test]
fn cos_power_axis_perpendicular() {
    perpendicular_cos_power(cases(CASES));
}

#[test]
#[ignore = "large: run with --ignored"]
fn cos_power_axis_perpendicular_large() {
    perpendicular_cos_power(cases(CASES_LARGE));
}

// ---------------------------------------------------------------- invariants

/// The two evaluators the invariants are checked on, with their tolerances.
fn checked() -> [(Method, f64); 2] {
    [
        (Method::Auto { tolerance: TIGHT }, INV_AUTO),
        (Method::Reference, INV_REF),
    ]
}

/// A bounded query, or an unbounded one (every segment kind but the empty one).
fn nonempty_query() -> impl Strategy<Value = Query> {
    query().prop_filter("non-empty segment", |q| q.t_max > q.t_min)
}

/// A point inside `(t_min, t_max)`, at fraction `frac` (for an unbounded
/// segment, `frac / (1 - frac)` distances from the ray start to the light).
fn inside(q: &Query, frac: f64) -> f64 {
    if q.t_max.is_finite() {
        q.t_min + frac * (q.t_max - q.t_min)
    } else {
        let start = add(q.origin, scale(norm(q.direction), q.t_min));
        let d = len(sub(q.position, start)).max(1e-300);
        q.t_min + frac / (1.0 - frac) * d
    }
}

fn additivity(n: u32) {
    let tally = Tally::default();
    run(
        "additivity",
        n,
        (nonempty_query(), 0.01f64..0.99),
        &tally,
        |(q, frac)| {
            let (a, c) = (q.t_min, q.t_max);
            let b = inside(&q, frac);
            if !(b > a && b < c) {
                tally.add("split point not inside");
                return Ok(());
            }
            for (m, tol) in checked() {
                let Some([whole, left, right]) = all(
                    [
                        must(&q, &m)?,
                        must(&q.with_segment(a, b), &m)?,
                        must(&q.with_segment(b, c), &m)?,
                    ],
                    &tally,
                    &m,
                ) else {
                    continue;
                };
                let sum = left + (-q.sigma_t * (b - a)).exp() * right;
                if !close(whole, sum, tol) && matches!(m, Method::Reference) && c.is_infinite() && whole < sum {
                    // known_failure_reference_unbounded_grazing: the unbounded whole comes out low
                    tally.add("reference known failure D (unbounded, low)");
                    continue;
                }
                prop_assert!(
                close(whole, sum, tol),
                "{}: L(a,c) = {whole:e}, L(a,b) + T L(b,c) = {left:e} + {:e} {right:e} = {sum:e}, rel {:.3e} (b = {b:e})",
                m.name(),
                (-q.sigma_t * (b - a)).exp(),
                (whole - sum).abs() / whole.max(sum)
            );
                tally.add(format!("{} checked", m.name()));
            }
            Ok(())
        },
    );
}

#[test]
fn additive_over_sub_segments() {
    additivity(cases(CASES));
}

#[test]
#[ignore = "large: run with --ignored"]
fn additive_over_sub_segments_large() {
    additivity(cases(CASES_LARGE));
}

/// First-order relative condition number of `L` with respect to rounding the
/// inputs at the scale `mag` (the largest coordinate involved): a perturbation
/// `delta = 4 eps mag` of the light's position relative to the line changes
/// `L` through `1/h^2` and `e^{-sigma_t r}` (`2 delta / h`, `2 sigma_t delta`),
/// through the segment's end (`delta / len`), and through the direction to the
/// light (an angle up to `delta / h`, and `eps` from the rotated axis) the
/// profile (`P`, its logarithmic derivative in angle) and the phase
/// (`Phi`, its logarithmic derivative in `mu`).
fn conditioning(q: &Query, mag: f64) -> f64 {
    let eps = f64::EPSILON;
    let d = norm(q.direction);
    let lo = sub(q.position, q.origin);
    let x_h = dot(lo, d);
    let h = len(sub(lo, scale(d, x_h)));
    let ends = q.t_min.abs() + if q.t_max.is_finite() { q.t_max.abs() } else { 0.0 };
    let delta = 4.0 * eps * (mag + ends + x_h.abs());
    let seg = if q.t_max.is_finite() {
        q.t_max - q.t_min
    } else {
        f64::INFINITY
    };
    let p = match q.profile {
        Profile::Uniform => 0.0,
        Profile::CosPower { exponent } => exponent,
        Profile::Cone(c) => 2.0 * c.outer_deg().to_radians().sin() / (c.cos_inner() - c.cos_outer()),
        // the largest |dI/dcos| over the knots, relative to the largest value
        Profile::Tabulated(t) => {
            let ymax = t.values().iter().fold(0.0f64, |a, b| a.max(*b));
            t.slopes().iter().fold(0.0f64, |a, b| a.max(b.abs())) / ymax
        }
    };
    let g_term = |g: f64| 3.0 * g.abs() / ((1.0 - g.abs()) * (1.0 - g.abs()));
    let phi = match q.phase {
        Phase::Isotropic => 0.0,
        Phase::Rayleigh => 1.0,
        Phase::HenyeyGreenstein { g } | Phase::CornetteShanks { g } => g_term(g) + 1.0,
        Phase::Schlick { k } => 2.0 * k.abs() / (1.0 - k.abs()),
        Phase::DoubleHg { g1, g2, .. } => g_term(g1).max(g_term(g2)),
    };
    let c = delta * (2.0 / h + 2.0 * q.sigma_t + 2.0 / seg + (p + phi) / h) + 4.0 * eps * (p + phi);
    if c.is_finite() {
        c
    } else {
        f64::INFINITY
    }
}

/// The measured relative change of the reference when the light or the ray
/// origin moves by `4 eps mag` along each axis, or the light's axis turns by
/// `4 eps` (a spot lit only far along the ray amplifies that: found with
/// an axis component of 1e-6), (infinite when a dark
/// configuration lights up) (the first-order model of [`conditioning`]
/// misses a spot whose bright side starts at the segment's end, say).
fn sensitivity(q: &Query, mag: f64) -> f64 {
    let Ok(Ok(base)) = eval(q, &Method::Reference) else {
        return f64::INFINITY;
    };
    let delta = 4.0 * f64::EPSILON * mag.max(len(q.position));
    let mut worst: f64 = 0.0;
    for i in 0..18 {
        let mut p = q.clone();
        let (v, step) = if i < 6 {
            (&mut p.position, delta)
        } else if i < 12 {
            (&mut p.origin, delta)
        } else {
            (&mut p.axis, 4.0 * f64::EPSILON)
        };
        v[(i % 6) / 2] += if i % 2 == 0 { step } else { -step };
        match eval(&p, &Method::Reference) {
            Ok(Ok(v)) if base > TINY => worst = worst.max((v - base).abs() / base),
            // a dark configuration that a nudge lights: no relative scale
            Ok(Ok(v)) if v > TINY => return f64::INFINITY,
            Ok(Ok(_)) => {}
            _ => return f64::INFINITY,
        }
    }
    worst
}

fn moved(q: &Query, rot: &[[f64; 3]; 3], shift: [f64; 3]) -> Query {
    Query {
        origin: add(apply(rot, q.origin), shift),
        direction: apply(rot, q.direction),
        position: add(apply(rot, q.position), shift),
        axis: apply(rot, q.axis),
        ..q.clone()
    }
}

fn rigid_motion(n: u32) {
    let tally = Tally::default();
    let shift =
        (unit_vector(), prop_oneof![1 => Just(0.0), 3 => log_uniform(1e-3, 1e6)]).prop_map(|(u, m)| scale(u, m));
    run(
        "rigid motion",
        n,
        (nonempty_query(), rotation(), shift),
        &tally,
        |(q, rot, shift)| {
            let p = moved(&q, &rot, shift);
            let mag = len(q.origin) + len(q.position) + 2.0 * len(shift);
            let mut cond = conditioning(&q, mag);
            if cond <= COND_SKIP {
                cond = cond.max(sensitivity(&q, mag));
            }
            let cond = COND_SAFETY * cond;
            if cond > COND_SKIP {
                tally.add("ill-conditioned, skipped");
                return Ok(());
            }
            for (m, tol) in checked() {
                let Some([a, b]) = all([must(&q, &m)?, must(&p, &m)?], &tally, &m) else {
                    continue;
                };
                prop_assert!(
                    close(a, b, tol + cond),
                    "{}: L = {a:e}, moved {b:e}, rel {:.3e} > {:.3e} (cond {cond:.2e}); moved query {p:?}",
                    m.name(),
                    (a - b).abs() / a.max(b),
                    tol + cond
                );
                tally.add(format!("{} checked", m.name()));
            }
            Ok(())
        },
    );
}

#[test]
fn invariant_under_rigid_motion() {
    rigid_motion(cases(CASES));
}

#[test]
#[ignore = "large: run with --ignored"]
fn invariant_under_rigid_motion_large() {
    rigid_motion(cases(CASES_LARGE));
}

fn scaling(n: u32) {
    let tally = Tally::default();
    run("scaling law", n, (query(), -20i32..=20), &tally, |(q, k)| {
        let s = 2f64.powi(k);
        let p = Query {
            origin: scale(q.origin, s),
            t_min: q.t_min * s,
            t_max: q.t_max * s,
            position: scale(q.position, s),
            sigma_s: q.sigma_s / s,
            sigma_t: q.sigma_t / s,
            ..q.clone()
        };
        for (m, _) in checked() {
            let Some([a, b]) = all([must(&q, &m)?, must(&p, &m)?], &tally, &m) else {
                continue;
            };
            if a.min(b) < SCALE_FLOOR {
                tally.add("below 1e-280, not compared");
                continue;
            }
            // intensity x s^2
            let b = b * s * s;
            prop_assert!(
                close(a, b, SCALE_TOL),
                "{}: L = {a:e}, scaled by 2^{k}: {b:e}, rel {:.3e}",
                m.name(),
                (a - b).abs() / a.max(b)
            );
            tally.add(format!("{} checked", m.name()));
        }
        Ok(())
    });
}

#[test]
fn scaling_law() {
    scaling(cases(CASES));
}

#[test]
#[ignore = "large: run with --ignored"]
fn scaling_law_large() {
    scaling(cases(CASES_LARGE));
}

fn monotonicity(n: u32) {
    let tally = Tally::default();
    run(
        "monotone in t_max",
        n,
        (nonempty_query(), 0.0f64..1.0, 0.0f64..1.0),
        &tally,
        |(q, f1, f2)| {
            let (lo, hi) = (f1.min(f2), f1.max(f2));
            let t1 = inside(&q, lo);
            // t2: the far end itself half of the time
            let t2 = if hi > 0.5 { q.t_max } else { inside(&q, hi) };
            if !(t2 >= t1) {
                return Ok(());
            }
            for (m, tol) in checked() {
                let Some([short, long]) = all(
                    [
                        must(&q.with_segment(q.t_min, t1), &m)?,
                        must(&q.with_segment(q.t_min, t2), &m)?,
                    ],
                    &tally,
                    &m,
                ) else {
                    continue;
                };
                prop_assert!(
                    long >= short * (1.0 - tol) - TINY,
                    "{}: L(t_min, {t1:e}) = {short:e} > L(t_min, {t2:e}) = {long:e}, rel {:.3e}",
                    m.name(),
                    (short - long) / short
                );
                tally.add(format!("{} checked", m.name()));
            }
            Ok(())
        },
    );
}

#[test]
fn monotone_in_t_max() {
    monotonicity(cases(CASES));
}

#[test]
#[ignore = "large: run with --ignored"]
fn monotone_in_t_max_large() {
    monotonicity(cases(CASES_LARGE));
}

// ---------------------------------------------------------------- known failures

/// `auto` and `adaptive` at each of `tols` on a query whose mpmath value is
/// `want` (a regression test's own check): a finite, non-negative error
/// estimate, no answer from auto's reference fallback, and a relative error
/// within [`AUTO_FACTOR`] times the tolerance. `label` names the case in a
/// failure; the answers are returned for a test's further checks.
fn auto_and_adaptive_meet_mpmath(q: &Query, want: f64, tols: &[f64], label: &str) -> Vec<(Method, Estimate)> {
    let mut out = Vec::new();
    for &tol in tols {
        for m in [
            Method::Auto { tolerance: tol },
            Method::Adaptive {
                tolerance: tol,
                terms: 0,
            },
        ] {
            let a = airlight(&q.ray(), &q.medium(), &q.light(), &m).unwrap();
            assert!(
                a.error_estimate.is_finite() && a.error_estimate >= 0.0,
                "{label}{m:?}: {a:?}"
            );
            assert!(
                !matches!(a.method, Method::Reference),
                "{label}{m:?}: fell back to reference"
            );
            let rel = (a.value - want).abs() / want;
            assert!(
                rel <= AUTO_FACTOR * tol,
                "{label}{m:?}: {a:?} vs {want:e}, rel {rel:.2e}"
            );
            out.push((m, a));
        }
    }
    out
}

/// The shrunk query of known failure A (adaptive.rs, `eval_piece`, the
/// `Side::Nu` branch for a piece `[a, b]` with `a <= b/4`): the piece starts at
/// the `cos_l = 0` kink of a cos_power spot with a non-integer exponent; its
/// Taylor series is taken at `x = 0`, outside the piece, where `cos_l < 0`,
/// so `powf` of the series gives NaN coefficients. The NaN error estimate ends
/// the refinement loop (`!(err > 0.0)`) and `clean` turns the NaN value into 0.
#[test]
// fixed (was: adaptive near-zero nu piece expands cos^e at x = 0 beyond the kink, NaN cleaned to 0)
fn regression_nan_near_zero_nu_piece() {
    let q = Query {
        origin: [0.0, 0.0, 0.0],
        direction: [-0.20960373892024725, 0.0, 0.977786414627782],
        t_min: 0.0,
        t_max: f64::INFINITY,
        sigma_s: 1000.0,
        sigma_t: 1000.0,
        phase: Phase::Isotropic,
        position: [0.0007681796906847816, 0.0, 0.0011874040784651627],
        axis: [-0.9002315345802692, 0.0, -0.43541151127095146],
        profile: Profile::CosPower {
            exponent: 0.9755822278034813,
        },
    };
    let r = airlight(&q.ray(), &q.medium(), &q.light(), &Method::Reference).unwrap();
    // reference 15839.721621769833 (gauss_legendre 64 nodes: 15839.7214996)
    assert!((r.value - 15839.721621769833).abs() < 1e-8 * r.value);
    for tol in [1e-3, 1e-6] {
        let a = airlight(&q.ray(), &q.medium(), &q.light(), &Method::Auto { tolerance: tol }).unwrap();
        // got: value 0, error_estimate NaN, 2 pieces
        assert!(!a.error_estimate.is_nan(), "auto({tol:e}): error estimate NaN");
        assert!(
            (a.value - r.value).abs() <= AUTO_FACTOR * tol * r.value,
            "auto({tol:e}): {} vs {}",
            a.value,
            r.value
        );
    }
}

/// Known failure A again (issue 10; adaptive.rs `run`, `eval_piece`, the
/// near-zero `Side::Nu` branch): a `cos^e` spot whose axis is perpendicular to
/// the ray (`d_el = 0` exactly, as an axis-aligned scene gives it; the stress
/// run drew it as direction `[0, 0, -1]`, axis `[1, 0, 0]` and the like). Then
/// `cos_l = 0` at `nu = 0` itself (`t -> inf`): the profile's zero, a branch
/// point of `powf`, sits at the half's end, where no kink is reported, so the
/// piece `[0, b]` was expanded at 0, where `c_0 = 0` and the `powf`
/// recurrence's `0 * (1/0)` made every coefficient NaN. Adaptive answered 0
/// with a NaN estimate (9 of the large run's 20 000 `every_method_finite`
/// cases), auto fell back to the reference quadrature (36 of its 40 000
/// comparisons; 1000-1700 integrand evaluations instead of ~20 pieces). Now
/// such a piece next to 0 is a tail piece with a rigorous bound (value 0,
/// halved by the error-driven loop) and `v` pieces above it. Light 1 below the
/// line at its foot, axis towards it, so `cos_l = 1/r`; the values are
/// mpmath's (tests/data/generators/stress_regressions.py, 40 digits, two
/// subdivisions agree to 1e-35).
#[test]
#[allow(clippy::excessive_precision)] // reference values as printed (20 digits)
                                      // fixed (was: adaptive value 0, estimate NaN, 1 piece; auto the reference's answer)
fn regression_cos_power_zero_at_nu_0() {
    let cases: [(f64, f64, f64); 6] = [
        (0.5, 0.3, 0.014204638104461045484),
        (0.5, 1e-6, 9.5344603157694002036e-8),
        (216.1, 0.3, 0.0014808453608534901592),
        (216.1, 1e-6, 6.7767241979867627685e-9),
        (10000.0, 0.3, 0.00022111935642468929198),
        (10000.0, 1e-6, 9.9732976208489353609e-10),
    ];
    for (e, sigma, want) in cases {
        let q = Query {
            origin: [0.0, 0.0, 0.0],
            direction: [1.0, 0.0, 0.0],
            t_min: 0.0,
            t_max: f64::INFINITY,
            sigma_s: sigma,
            sigma_t: sigma,
            phase: Phase::Isotropic,
            position: [0.0, -1.0, 0.0],
            axis: [0.0, 1.0, 0.0],
            profile: Profile::CosPower { exponent: e },
        };
        let r = airlight(&q.ray(), &q.medium(), &q.light(), &Method::Reference).unwrap();
        assert!(
            (r.value - want).abs() < 1e-12 * want,
            "cos^{e}, sigma {sigma}: reference {r:?} vs mpmath {want:e}"
        );
        auto_and_adaptive_meet_mpmath(&q, want, &[1e-3, 1e-6, TIGHT], &format!("cos^{e}, sigma {sigma}, "));
    }
}

/// Known failure A, the other way it came back (the stress property's shrunk
/// case; adaptive.rs `underflows_inside`): a `cos^10000` spot in a thick
/// medium, the light 590 optical depths from the segment. The check that splits
/// a piece whose series underflowed (value and estimate 0) looked at `cos^e`
/// alone: where `cos^e` crossed `e^{-700}` the piece was split again and
/// again, though the kernel (`e^{-600}` and below) made the whole piece
/// worthless, down to a piece one ulp wide, whose moments are NaN: adaptive
/// answered 0 with a NaN estimate after 110 pieces, auto fell back to the
/// reference. The check now weighs the integrand itself (kernel, phase and
/// prefactor included) times the piece's width against the absolute floor
/// `1e-300`. mpmath: `L = 2.2492504117311688e-920` (below the f64 range, so
/// any answer in `[0, 1e-290]` is right).
#[test]
// fixed (was: adaptive 0 with estimate NaN after splitting to the ulp, 110 pieces)
fn regression_thick_cos_power_no_ulp_split() {
    let q = Query {
        origin: [0.0, 0.0, 0.0],
        direction: [1.0, 0.0, 0.0],
        t_min: 0.0,
        t_max: 1000.0,
        sigma_s: 1.0,
        sigma_t: 1.0,
        phase: Phase::Isotropic,
        position: [13.163045378509096, 313.9739900400002, -495.78013764953073],
        axis: [0.9261610982945433, -0.20177396825934216, 0.31861086883332024],
        profile: Profile::CosPower { exponent: 10000.0 },
    };
    for m in [
        Method::Adaptive {
            tolerance: 1e-12,
            terms: 0,
        },
        Method::Auto { tolerance: 1e-3 },
        Method::Auto { tolerance: 1e-6 },
        Method::Auto { tolerance: 1e-12 },
    ] {
        let a = airlight(&q.ray(), &q.medium(), &q.light(), &m).unwrap();
        assert!(a.error_estimate.is_finite() && a.error_estimate >= 0.0, "{m:?}: {a:?}");
        assert!(a.value <= TINY, "{m:?}: {a:?}");
        assert!(!matches!(a.method, Method::Reference), "{m:?}: fell back to reference");
        // (4 pieces now)
        assert!(a.work.pieces <= 16, "{m:?}: {:?}", a.work);
    }
}

/// Issue 10: a `cos^10000` spot whose beam (about 0.01 rad wide) crosses the
/// segment between the points the series pieces check (their ends and
/// midpoints, where `cos^10000` underflows): auto answered 0 for a lit
/// segment, with an error estimate of 0. The first query is the widened stress
/// run's shrunk failure, the second a spot 0.022 rad off a ray it grazes
/// (found by a scan of 200 000 grazing cos^e spots, e in 1e3..1e4: 172 answered
/// 0 or missed 1e-5 at 1e-6 before the fix, 1 after, at L = 9e-271).
#[test]
// fixed (was: auto 0, 1 or 2 pieces, est 0, for a lit segment)
fn regression_cos10000_beam_between_checked_points() {
    let grazing = Query {
        origin: [0.0, 0.0, 0.0],
        direction: [1.0, 0.0, 0.0],
        t_min: 0.0,
        t_max: f64::INFINITY,
        sigma_s: 1e-6,
        sigma_t: 1e-6,
        phase: Phase::Isotropic,
        position: [-2.7419414731619158e-12, 0.00010892139011858664, 0.0],
        axis: [0.9211484819704843, -0.3892113489654079, 0.0],
        profile: Profile::CosPower { exponent: 10000.0 },
    };
    let (h, th, ta): (f64, f64, f64) = (2.082724546430003e-2, 0.022069114471718155, 0.03568340229596394);
    let n = (h * h + ta * ta).sqrt();
    let off = Query {
        origin: [0.0, 0.0, 0.0],
        direction: [0.0, 0.0, 1.0],
        t_min: -0.09928644020169536,
        t_max: -0.09928644020169536 + 0.30086574638563146,
        sigma_s: 0.7 * 1.1258710274317316e-6,
        sigma_t: 1.1258710274317316e-6,
        phase: Phase::HenyeyGreenstein { g: 0.3 },
        position: [0.0, h, 0.0],
        axis: [th.sin(), -th.cos() * h / n, th.cos() * ta / n],
        profile: Profile::CosPower { exponent: 10000.0 },
    };
    for q in [grazing, off] {
        let r = airlight(&q.ray(), &q.medium(), &q.light(), &Method::Reference).unwrap();
        assert!(r.value > 1e-12 && r.error_estimate < 1e-9 * r.value, "{r:?}");
        for tol in [1e-3, 1e-6] {
            let a = airlight(&q.ray(), &q.medium(), &q.light(), &Method::Auto { tolerance: tol }).unwrap();
            assert!(
                (a.value - r.value).abs() <= AUTO_FACTOR * tol * r.value,
                "auto({tol:e}): {} vs {} ({:?})",
                a.value,
                r.value,
                a.work
            );
        }
    }
}

/// The shrunk pair of known failure B (light.rs, `Profile::eval_smooth` for
/// the cone, and `Profile::regime`): a 0.184 degree cone, `1 - cos_o = 5.2e-6`,
/// that the ray only grazes. `s = (cos_l - cos_o)/(cos_i - cos_o)` subtracts
/// two numbers near 1, so a rotation that changes `d_el`, `d_c` by an ulp changes
/// `L` by 6.6e-9 relative (reference) and moves `auto` at 1e-9 by 3.5e-9 from
/// the reference. The fix is to carry `1 - cos_l` (known without cancellation
/// from the frame, as `1 - mu` is for the phase) and `1 - cos_o = 2 sin^2(a_o/2)`.
#[test]
// fixed (was: narrow cone profile loses digits in cos_l - cos_outer (rotation changes L by 6.6e-9))
fn regression_narrow_cone_rotation() {
    let prof = Profile::cone(0.0, 0.18405790151294546).unwrap();
    let q = Query {
        origin: [0.0, 0.0, 0.0],
        direction: [0.0, 0.0, -1.0],
        t_min: 0.0,
        t_max: 1000.0,
        sigma_s: 0.001,
        sigma_t: 0.001,
        phase: Phase::Isotropic,
        position: [909.194688779011, 416.37125008342906, 0.0],
        axis: [-0.886139108012375, -0.40232673427199506, -0.22997973854464648],
        profile: prof,
    };
    let p = Query {
        direction: [0.0, -0.4915375477486918, 0.870856382621843],
        position: [-909.1946887790106, 362.59956067538997, 204.662103219066],
        axis: [0.8861391080123746, -0.4634124811562901, 0.002520626827512057],
        ..q.clone()
    };
    for m in [Method::Reference, Method::Auto { tolerance: TIGHT }] {
        let a = airlight(&q.ray(), &q.medium(), &q.light(), &m).unwrap().value;
        let b = airlight(&p.ray(), &p.medium(), &p.light(), &m).unwrap().value;
        // reference: 8.8297797417376071e-15 vs 8.8297797997823412e-15
        // auto(1e-9): 8.8297797104552790e-15 vs 8.8297798178898686e-15
        assert!(
            close(a, b, INV_REF),
            "{}: {a:e} vs rotated {b:e}, rel {:.2e}",
            m.name(),
            (a - b).abs() / a
        );
    }
}

fn point_query(t_max: f64, sigma: f64, position: [f64; 3]) -> Query {
    Query {
        origin: [0.0, 0.0, 0.0],
        direction: [1.0, 0.0, 0.0],
        t_min: 0.0,
        t_max,
        sigma_s: sigma,
        sigma_t: sigma,
        phase: Phase::Isotropic,
        position,
        axis: [0.0, 0.0, 1.0],
        profile: Profile::Uniform,
    }
}

/// `auto` on `q` against `want` (the reference, confirmed by adaptive at
/// 1e-12 and gauss_legendre with 256 nodes to 1e-11).
fn auto_close_to(q: &Query, want: f64) {
    let r = airlight(&q.ray(), &q.medium(), &q.light(), &Method::Reference)
        .unwrap()
        .value;
    assert!((r - want).abs() < 1e-10 * want, "reference {r:e} vs {want:e}");
    for tol in [1e-3, 1e-6, TIGHT] {
        let a = airlight(&q.ray(), &q.medium(), &q.light(), &Method::Auto { tolerance: tol }).unwrap();
        let rel = (a.value - want).abs() / want;
        assert!(
            rel <= AUTO_FACTOR * tol,
            "auto({tol:e}) [{}]: {:e} vs {want:e}, rel {rel:.2e}",
            a.method.name(),
            a.value
        );
    }
}

/// Known failure C (eval/closed_form.rs `value`, chosen by eval/auto.rs):
/// `m0 = Im[e^{-H(v_b - v_a)} S(H(v_b + i)) - S(H(v_a + i))]` is a difference
/// of two numbers of size `|S| ~ |ln H| + pi/2` (small `H`) whose difference
/// is `~ v_b - v_a`. Here `v_b - v_a = 4.7e-18` and `H = 4e-13`: every digit
/// cancels and closed_form answers 0. `auto`'s guard `(v_b - v_a) > 1e-6 v_a`
/// models the rounding as relative to `v_a`, but it is relative to `|S|`, i.e.
/// absolute here (`v_a = 4.7e-13`); and `auto` ignores its tolerance when it
/// takes the closed form. Reference 2.1875212977654649e-11; got 0 at every tolerance.
#[test]
#[allow(clippy::excessive_precision)] // reference values as printed (17 digits)
                                      // fixed (was: closed_form cancels to 0 for a far light and a short segment; auto picks it)
fn regression_closed_form_short_segment_far_light() {
    let q = point_query(0.001, 0.0041721923168893775, [100.001, 9.469981839444893e-11, 0.0]);
    auto_close_to(&q, 2.1875212977654649e-11);
}

/// Known failure C, milder: the same cancellation with `h` not tiny
/// (`H = 2.5e-5`, `v_b - v_a = 8.5e-9`): closed_form is off by 3.4e-8, which
/// fails `auto` at 1e-9 (and the additivity property, 2.6e-8).
/// Reference 1.1334608529761962e-12; auto(any tol) 1.1334608139633636e-12.
#[test]
// fixed (was: closed_form error 3.4e-8 (cancellation of the two Ei terms), auto uses it at tol 1e-9)
fn regression_closed_form_relative_error_3e_8() {
    let q = point_query(0.001, 0.0001445100542375238, [100.001, 0.17087329966459552, 0.0]);
    auto_close_to(&q, 1.1334608529761962e-12);
}

/// Known failure C, with a second cause (special/ei.rs `e1_scaled`, the
/// power-series branch): for `z = H(v + i)` with `v = 2e11`, `H = 1.3e-14`
/// (a light 1e5 behind the origin, 1e-6 off the line), `E1(z)` is formed as
/// `-Ei(-z) - i pi`, where `Im Ei(-z) = -(pi - arg z)`: the `i pi` is
/// subtracted from a nearly equal number and `Im E1 = -1/v + H` keeps only
/// 5 digits (2.7e-5 relative, measured). The module docs say no `i pi` is
/// ever subtracted from a nearly equal number; here it is. Unbounded ray:
/// closed_form 1.040437069801382e-14 vs reference 1.040480763399585e-14
/// (4.2e-5); on [0, 7.82] and [0, 13.7] the cancellation between the two ends
/// adds to it: 9.999e-19 vs 7.973e-19 (25%) and 9.982e-19 vs 1.3999e-18 (29%),
/// so auto's answer even decreases as t_max grows (the monotonicity property).
#[test]
#[allow(clippy::excessive_precision)] // reference values as printed (17 digits)
                                      // fixed (was: e1_scaled power series subtracts i pi from ~pi (Im E1 to 2.7e-5); closed_form 25% off)
fn regression_closed_form_light_far_behind() {
    let p = [-103577.16880238571, 9.725297332413101e-7, 0.0];
    let sigma = 1.3770313080670952e-8;
    auto_close_to(&point_query(f64::INFINITY, sigma, p), 1.040480763399585e-14);
    auto_close_to(&point_query(7.817442252952629, sigma, p), 7.9729365355946956e-19);
    auto_close_to(&point_query(13.72634125392845, sigma, p), 1.3998567913342508e-18);
}

/// The `e1_scaled` part of the last failure on its own:
/// `Im e^z E1(z)` at `z = H (v + i)`, `H = 1.3392038906994245e-14`,
/// `v = 2.13e11`; `E1(z) = -gamma - ln z + z - z^2/4 + O(z^3)` with
/// `|z| = 2.9e-3` gives it to 1e-15 relative.
#[test]
// fixed (was: e1_scaled loses the imaginary part near the positive real axis (2.7e-5))
fn regression_e1_scaled_near_positive_real_axis() {
    use num_complex::Complex64 as C;
    let (h, v) = (1.3392038906994245e-14f64, 2.13e11f64);
    let z = C::new(h * v, h);
    let got = airlight_core::special::e1_scaled_c(z);
    // E1(z) = -gamma - ln z + sum (-1)^{k+1} z^k/(k k!), summed to convergence
    let mut sum = C::new(0.0, 0.0);
    let mut term = C::new(1.0, 0.0);
    for k in 1..30 {
        term = term * (-z) / k as f64;
        sum -= term / k as f64;
    }
    let e1 = C::new(-0.577_215_664_901_532_9, 0.0) - C::new(z.norm().ln(), (1.0f64 / v).atan()) + sum;
    let want = z.exp() * e1;
    // got -4.62398007e-12, want -4.62385400e-12
    assert!(
        ((got.im - want.im) / want.im).abs() < 1e-12,
        "Im {:e} vs {:e}",
        got.im,
        want.im
    );
}

/// Known failure D (eval/reference.rs): an unbounded segment, a light
/// 1e-12 off the line at `t = 0.977`, a back-scattering lobe (double HG,
/// `g2 = -0.999`). `reference` on `[0, inf)` answers 8.703887064271149e7 with
/// an error estimate of 5.9e-6 (7e-14 relative), but `[0, 1000]` alone gives
/// 8.703887326062326e7 (adaptive at 1e-12 agrees to 2e-15 on every bounded
/// piece and gives 8.703887326070881e7 on `[0, inf)`): the unbounded answer is
/// 3.0e-8 low. `[0.5, inf)`, `[0.9, inf)`, `[x_h, inf)` are right. Likely
/// cause: the breakpoints `x_h +- h 3^k` stop at `3e3 h` = 3e-9, so the v-side
/// panel `[t_min - x_h, -3e-9]` spans 8.5 decades of a `1/dt^2` integrand; its
/// Gauss-Kronrod estimate is falsely small and, against the total's absolute
/// budget (1e-13 of 8.7e7), it is never bisected.
#[test]
// fixed (was: reference 3e-8 low on an unbounded segment with a grazing light (false GK convergence))
fn regression_reference_unbounded_grazing() {
    let q = Query {
        origin: [0.0, 0.0, 0.0],
        direction: [1.0, 0.0, 0.0],
        t_min: 0.0,
        t_max: f64::INFINITY,
        sigma_s: 1e-6,
        sigma_t: 1e-6,
        phase: Phase::DoubleHg {
            g1: -0.6512049204784102,
            g2: -0.999,
            weight: 0.45449360807072214,
        },
        position: [0.9765897945072399, 1.0000000000000002e-12, 0.0],
        axis: [-1.0, -1.0239713804346811e-12, 0.0],
        profile: Profile::Uniform,
    };
    let b = 2.977596321375219e-1;
    let r = |q: &Query| {
        airlight(&q.ray(), &q.medium(), &q.light(), &Method::Reference)
            .unwrap()
            .value
    };
    let (whole, left, right) = (r(&q), r(&q.with_segment(0.0, b)), r(&q.with_segment(b, f64::INFINITY)));
    let sum = left + (-q.sigma_t * b).exp() * right;
    // got 8.703887064271149e7 vs 8.703887326071365e7 (rel 3.0e-8)
    assert!(
        close(whole, sum, INV_REF),
        "L(0, inf) = {whole:e}, L(0, b) + T L(b, inf) = {sum:e}"
    );
    let bounded = r(&q.with_segment(0.0, 1000.0));
    assert!(whole >= bounded, "L(0, inf) = {whole:e} < L(0, 1000) = {bounded:e}");
}

/// Known failure E (adaptive.rs `eval_piece`, the near-zero `Side::Nu`
/// branch, as in A): a cos^1000 spot whose near-zero piece `[2.4e-7, 0.998]`
/// is expanded at `x = 0`, where `cos_l = d_el = 0.41` and `0.41^1000 = 1e-387`
/// underflows: every Taylor coefficient of `powf` is a multiple of `c_0^e`, so
/// all are 0, the end checks see 0 at both ends, the error estimate is 0 and
/// nothing is bisected. Reference 1.125573866996848e-236 (gauss_legendre 256:
/// 1.1255738669968163e-236); auto and adaptive answer 0.
#[test]
// fixed (was: adaptive cos^1000 series at x = 0 underflows, answer 0 with estimate 0)
fn regression_cos_power_underflow_at_zero() {
    let q = Query {
        origin: [0.0, 0.0, 0.0],
        direction: [-0.6041703246315974, -0.7968552056895594, 0.0],
        t_min: 0.0,
        t_max: 0.001,
        sigma_s: 1e-6,
        sigma_t: 1e-6,
        phase: Phase::Isotropic,
        position: [-3.413308365926676e-10, 2.6004970648544234e-10, -2.1100850573213576e-10],
        axis: [0.33088895479007846, -0.7660620295626613, -0.5510548670144069],
        profile: Profile::CosPower { exponent: 1000.0 },
    };
    auto_close_to(&q, 1.125573866996848e-236);
}

/// The closed form on a segment so short and far from the light that its two
/// `e^w E1(w)` terms are equal in f64 (found by the stress property "every
/// method finite": value 0 and error estimate NaN, `|v| * rel = 0 * inf`).
/// The estimate is now the absolute rounding bound, finite, so a value of 0
/// comes with an error that says it is not to be trusted; auto then goes to
/// its pieces and is right. (Inside the Ei series' disc, as here, the closed
/// form is now one `E1` difference without cancellation: 1.0372091230915e-11,
/// 5.5e-12 off the reference, the ends' own rounding, which its estimate
/// covers.)
#[test]
// fixed (was: closed_form value 0, error estimate NaN)
fn regression_closed_form_complete_cancellation() {
    let q = Query {
        origin: [1000.0, 0.0, 0.0],
        direction: [-0.9006372490714125, 0.3367809479310999, 0.27464729872275906],
        t_min: 0.0,
        t_max: 0.001,
        sigma_s: 0.0019782371667724573,
        sigma_t: 0.0041721923168893775,
        phase: Phase::HenyeyGreenstein { g: 0.0 },
        position: [909.9353744556497, 33.67843157410833, 27.465004519644094],
        axis: [0.9006372490710121, -0.336780947931604, -0.2746472987234537],
        profile: Profile::Uniform,
    };
    let c = airlight(&q.ray(), &q.medium(), &q.light(), &Method::ClosedForm).unwrap();
    assert!(
        c.error_estimate.is_finite() && c.error_estimate >= 0.0,
        "closed_form: error estimate {}",
        c.error_estimate
    );
    // the estimate covers what the value misses
    let r = airlight(&q.ray(), &q.medium(), &q.light(), &Method::Reference).unwrap();
    assert!(r.value > 0.0);
    assert!(
        (c.value - r.value).abs() <= c.error_estimate.max(1e-12 * r.value),
        "closed_form {} (est {}) vs reference {}",
        c.value,
        c.error_estimate,
        r.value
    );
    let a = airlight(&q.ray(), &q.medium(), &q.light(), &Method::Auto { tolerance: 1e-6 }).unwrap();
    assert!(
        (a.value - r.value).abs() <= AUTO_FACTOR * 1e-6 * r.value,
        "auto {} vs {}",
        a.value,
        r.value
    );
}

/// Issue 10, the strategy's axis perpendicular to the ray drawn for every
/// profile: a 90 degree cone ("hemisphere") whose axis is perpendicular to
/// the ray, the light grazing the ray's line (`h` = 1e-12 and 3e-17), so
/// that `cos_l` ~ 1e-9 and 5e-14 near the cone's edge. Two defects of the
/// cone's numbers (light.rs): its edge was `cos(pi/2 rounded)` = 6.1e-17,
/// a kink at `nu ~ 3e-17`, 1e-17 from `nu = 0` (adaptive spent all 767
/// pieces, auto fell back to the reference quadrature), and the falloff was
/// formed from `1 - cos_l`, whose rounding (`eps` absolute) is `eps / cos_l`
/// relative to `s ~ cos_l`: 1.6e-8 off at 1e-9 by a Gauss rule (additivity at
/// [`TIGHT`] failed by 3.6e-8), and the reference took 61 380 evaluations
/// (30 now). Now the edge is exactly `cos_l = 0` and a wide cone's
/// falloff is formed from `cos_l` (`Cone::by_cos`). mpmath values
/// (tests/data/generators/stress_regressions.py, 40 digits, two subdivisions
/// agree to 1e-24; the thick one by Gauss-Legendre on 137 and 160 panels, to 3e-16).
#[test]
#[allow(clippy::excessive_precision)] // reference values as printed (20 digits)
                                      // fixed (was: auto 1.6e-8 off at 1e-9; auto's reference fallback)
fn regression_hemisphere_edge_grazing() {
    let hemi = Profile::cone(0.0, 90.0).unwrap();
    let thin = Query {
        origin: [0.0, 0.0, 0.0],
        direction: [1.0, 0.0, 0.0],
        t_min: 0.0,
        t_max: 0.001,
        sigma_s: 0.00024134248362688232,
        sigma_t: 0.00024134248362688232,
        phase: Phase::Isotropic,
        position: [-0.001, 1.0000000000000002e-12, 0.0],
        axis: [0.0, -1.0, 0.0],
        profile: hemi,
    };
    let b = 0.0002962148300768212;
    let thick = Query {
        t_max: f64::INFINITY,
        sigma_s: 1e6,
        sigma_t: 1e6,
        position: [-0.0005999999999999699, 3.000012015587496e-17, 0.0],
        ..thin.clone()
    };
    let cases = [
        (thin.clone(), 5.6015800574834581312e-21),
        (thin.with_segment(0.0, b), 3.4623191024443045362e-21),
        (thin.with_segment(b, 0.001), 2.1392611079732620563e-21),
        (thick, 7.2990769242650083e-283),
    ];
    for (q, want) in cases {
        let r = airlight(&q.ray(), &q.medium(), &q.light(), &Method::Reference).unwrap();
        assert!(
            (r.value - want).abs() < 1e-12 * want,
            "reference {r:?} vs mpmath {want:e}"
        );
        for (m, a) in auto_and_adaptive_meet_mpmath(&q, want, &[1e-3, 1e-6, TIGHT], "") {
            assert!(a.work.total() < 100, "{m:?}: {:?}", a.work);
        }
    }
}

/// Issue 10 (the all-profile perpendicular axis, seed 1): a `cos^0.1` spot
/// whose axis is perpendicular to a bounded ray up to rounding (`cos_l`'s
/// zero at `|nu| ~ 1e-17`), `nu` from 5e-10. The zero check of
/// `eval/adaptive.rs` (`zero_reach`) looked only at intervals from `nu = 0`
/// (unbounded rays), so `[5e-10, 1]` was expanded at 0, inside `powf`'s
/// branch point's disc: the series overflowed, adaptive at 1e-12 answered
/// `inf` (auto fell back to the reference). mpmath: 2.6220928879339446843e-5.
#[test]
#[allow(clippy::excessive_precision)]
// fixed (was: adaptive value inf, estimate inf, 1 piece)
fn regression_cos_power_zero_near_nu_0_bounded() {
    let q = Query {
        origin: [0.0, 0.0, 0.0],
        direction: [0.0, 0.7713119235556877, -0.6364573171712499],
        t_min: 0.0,
        t_max: 66.82084273792425,
        sigma_s: 1.4965390423495047e-11,
        sigma_t: 1.4965390423495047e-11,
        phase: Phase::Isotropic,
        position: [-6.562388300946197e-8, -8.013576504612778e-9, -9.711518654235925e-9],
        axis: [0.9820870303423612, 0.11992630108007693, 0.1453366682656958],
        profile: Profile::CosPower { exponent: 0.1 },
    };
    let want = 2.6220928879339446843e-5;
    auto_and_adaptive_meet_mpmath(&q, want, &[1e-3, 1e-6, TIGHT, 1e-12], "");
}
