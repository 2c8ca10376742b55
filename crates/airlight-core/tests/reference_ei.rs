//! The complex Ei against the 25-digit mpmath values of `tests/data/ei.jsonl`:
//! `|computed - ref| / |ref| <= 1e-14` on every point, median `<= 2e-16`;
//! the error per region is printed (the figures quoted in `special/ei.rs`).

mod common;

use airlight_core::special::{ei, region, Region};
use num_complex::Complex64 as C;

struct Point {
    category: String,
    z: C,
    want: C,
}

fn load() -> Vec<Point> {
    let text = std::fs::read_to_string(common::data_path("ei.jsonl")).unwrap();
    text.lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let v: serde_json::Value = serde_json::from_str(l).unwrap();
            let z = C::new(v["z"][0].as_f64().unwrap(), v["z"][1].as_f64().unwrap());
            let p = |s: &serde_json::Value| s.as_str().unwrap().parse::<f64>().unwrap();
            Point {
                category: v["category"].as_str().unwrap().into(),
                z,
                want: C::new(p(&v["ei"][0]), p(&v["ei"][1])),
            }
        })
        .collect()
}

fn stats(mut e: Vec<f64>) -> (f64, f64, usize) {
    e.sort_by(|a, b| a.partial_cmp(b).unwrap());
    if e.is_empty() {
        return (0.0, 0.0, 0);
    }
    (e[e.len() / 2], *e.last().unwrap(), e.len())
}

#[test]
fn ei_matches_reference() {
    let pts = load();
    let mut all = vec![];
    let mut by_region: Vec<(Region, Vec<f64>)> = [
        Region::Root,
        Region::PowerSeries,
        Region::Table,
        Region::FixedFraction,
        Region::ContinuedFraction,
        Region::Asymptotic,
    ]
    .into_iter()
    .map(|r| (r, vec![]))
    .collect();
    let mut by_cat: std::collections::BTreeMap<String, Vec<f64>> = Default::default();
    let mut worst = vec![];
    for p in &pts {
        let n = p.want.norm();
        if !(1e-290..=1e300).contains(&n) {
            // outside the f64 range: the right answer is an overflow or an underflow
            let got = ei(p.z);
            assert!(!got.re.is_nan() && !got.im.is_nan(), "NaN at {}", p.z);
            continue;
        }
        let got = ei(p.z);
        let err = (got - p.want).norm() / n;
        all.push(err);
        by_region
            .iter_mut()
            .find(|(r, _)| *r == region(p.z))
            .unwrap()
            .1
            .push(err);
        by_cat.entry(p.category.clone()).or_default().push(err);
        if err > 1e-14 {
            worst.push(format!(
                "{} {:?} z={} got {} want {} rel {:.2e}",
                p.category,
                region(p.z),
                p.z,
                got,
                p.want,
                err
            ));
        }
    }
    for (r, e) in by_region {
        let (med, max, n) = stats(e);
        println!("region {r:?}: n={n} median {med:.2e} max {max:.2e}");
    }
    for (c, e) in by_cat {
        let (med, max, n) = stats(e);
        println!("category {c}: n={n} median {med:.2e} max {max:.2e}");
    }
    for w in &worst {
        println!("  {w}");
    }
    let (med, max, n) = stats(all);
    println!("all: n={n} median {med:.2e} max {max:.2e}");
    assert!(worst.is_empty(), "{} points above 1e-14", worst.len());
    assert!(med <= 2e-16, "median {med:.2e}");
}

#[test]
fn real_e1_matches_reference_grid() {
    use airlight_core::special::{e1_real, e1_real_scaled};
    let text = std::fs::read_to_string(common::data_path("e1_real.jsonl")).unwrap();
    let (mut max, mut max_s) = (0.0f64, 0.0f64);
    for l in text.lines() {
        let v: serde_json::Value = serde_json::from_str(l).unwrap();
        let x = v["x"].as_f64().unwrap();
        let want: f64 = v["e1"].as_str().unwrap().parse().unwrap();
        let want_s: f64 = v["e1_scaled"].as_str().unwrap().parse().unwrap();
        if want > 1e-300 {
            let e = ((e1_real(x) - want) / want).abs();
            if e > 4.0 * f64::EPSILON {
                println!("  x={x}: rel {e:.2e}");
            }
            max = max.max(e);
        }
        max_s = max_s.max(((e1_real_scaled(x) - want_s) / want_s).abs());
    }
    println!("real E1: max rel {max:.2e}; e^x E1: max rel {max_s:.2e}");
    assert!(max <= 4.0 * f64::EPSILON && max_s <= 4.0 * f64::EPSILON);
}

/// Every region of `special/ei.rs` at and around its edges, and the method's
/// lines, against `tests/data/ei_regions.jsonl` (40-digit mpmath, generator
/// `tests/data/generators/ei_regions.py`): `Ei(z)` and the scaled
/// `e^u E1(u)` at `u = -z` ([`e1_scaled_c`], what the evaluators call), both
/// within `1e-14` relative (`|computed - ref| / |ref|`) at every point. The
/// per-region and per-set max / median are printed (quoted in `special/ei.rs`).
#[test]
fn ei_regions_match_reference() {
    use airlight_core::special::e1_scaled_c;
    let text = std::fs::read_to_string(common::data_path("ei_regions.jsonl")).unwrap();
    let pair = |v: &serde_json::Value| -> C {
        let p = |s: &serde_json::Value| s.as_str().unwrap().parse::<f64>().unwrap();
        C::new(p(&v[0]), p(&v[1]))
    };
    let mut by_region: std::collections::BTreeMap<String, (Vec<f64>, Vec<f64>)> = Default::default();
    let mut by_set: std::collections::BTreeMap<String, Vec<f64>> = Default::default();
    let mut worst = vec![];
    let mut n = 0;
    for l in text.lines().filter(|l| !l.trim().is_empty()) {
        let v: serde_json::Value = serde_json::from_str(l).unwrap();
        let z = C::new(v["z"][0].as_f64().unwrap(), v["z"][1].as_f64().unwrap());
        let set = v["set"].as_str().unwrap().to_string();
        let reg = format!("{:?}", region(z));
        let entry = by_region.entry(reg.clone()).or_default();
        // mpmath's E1 on the cut is the value from above: a zero imaginary part is +0 there
        let u = C::new(-z.re, if z.im == 0.0 { 0.0 } else { -z.im });
        let want_s = pair(&v["e1s"]);
        let mut errs = vec![];
        if (1e-290..=1e300).contains(&want_s.norm()) {
            let got = e1_scaled_c(u);
            let e = (got - want_s).norm() / want_s.norm();
            entry.1.push(e);
            errs.push(("e1_scaled_c(-z)", got, want_s, e));
        }
        if !v["ei"].is_null() {
            let want = pair(&v["ei"]);
            let got = ei(z);
            if (1e-290..=1e300).contains(&want.norm()) {
                let e = (got - want).norm() / want.norm();
                entry.0.push(e);
                errs.push(("ei(z)", got, want, e));
            } else {
                assert!(!got.re.is_nan() && !got.im.is_nan(), "NaN at {z}");
            }
        }
        for (what, got, want, e) in errs {
            by_set.entry(set.clone()).or_default().push(e);
            n += 1;
            if e.is_nan() || e > 1e-14 {
                worst.push(format!("{set} {reg} {what} z={z}: got {got} want {want} rel {e:.2e}"));
            }
        }
    }
    println!("{n} comparisons");
    for (r, (a, b)) in by_region {
        let (ma, xa, na) = stats(a);
        let (mb, xb, nb) = stats(b);
        println!("region {r}: Ei n={na} median {ma:.2e} max {xa:.2e}; e^u E1(u) n={nb} median {mb:.2e} max {xb:.2e}");
    }
    for (s, e) in by_set {
        let (med, max, n) = stats(e);
        println!("set {s}: n={n} median {med:.2e} max {max:.2e}");
    }
    for w in &worst {
        println!("  {w}");
    }
    assert!(worst.is_empty(), "{} comparisons above 1e-14", worst.len());
}

/// `e123_scaled` (`e^u E_n(u)`, n = 1, 2, 3, `Re u >= 0`) against the 40-digit
/// mpmath values of `tests/data/en_scaled.jsonl` (the method's lines, the
/// switch between the upward recurrence and the fraction, every row of the
/// fraction's term table, `|u|` up to 1e12, `|u|` down to 1e-12): each value
/// within its returned error bound, and within 1e-14 relative (`S_3` 2e-14:
/// the upward recurrence below `|u| = 9.49` amplifies `S_1`'s error by up to
/// `|u|^2/2`, 1.1e-14 measured at the switch); the worst
/// relative error per set and `n` is printed (the figures quoted in
/// `special/ei.rs`).
#[test]
fn e123_matches_reference() {
    use airlight_core::special::e123_scaled;
    let text = std::fs::read_to_string(common::data_path("en_scaled.jsonl")).unwrap();
    let mut worst: std::collections::BTreeMap<(String, usize), f64> = Default::default();
    let mut fails = vec![];
    let mut count = 0;
    for l in text.lines().filter(|l| !l.trim().is_empty()) {
        let v: serde_json::Value = serde_json::from_str(l).unwrap();
        let u = C::new(v["u"][0].as_f64().unwrap(), v["u"][1].as_f64().unwrap());
        let set = v["set"].as_str().unwrap().to_string();
        let p = |s: &serde_json::Value| s.as_str().unwrap().parse::<f64>().unwrap();
        let (got, bound) = e123_scaled(u);
        for n in 0..3 {
            let key = format!("s{}", n + 1);
            let want = C::new(p(&v[&key][0]), p(&v[&key][1]));
            let d = got[n] - want;
            let l1 = d.re.abs() + d.im.abs();
            let rel = d.norm() / want.norm();
            let w = worst.entry((set.clone(), n + 1)).or_insert(0.0);
            *w = w.max(rel);
            // the bound, plus the reference's own rounding to 20 digits
            let within = l1 <= bound[n] + 1e-19 * (want.re.abs() + want.im.abs());
            let close = rel <= if n == 2 { 2e-14 } else { 1e-14 };
            if !within || !close || rel.is_nan() {
                fails.push(format!(
                    "{set} u={u} S_{}: got {} want {want} rel {rel:.2e} bound {:.2e}",
                    n + 1,
                    got[n],
                    bound[n] / want.norm()
                ));
            }
            count += 1;
        }
    }
    for ((set, n), w) in &worst {
        println!("{set:8} S_{n}: max rel {w:.2e}");
    }
    assert!(count > 3000, "{count} values");
    assert!(
        fails.is_empty(),
        "{} of {count} off:\n{}",
        fails.len(),
        fails.join("\n")
    );
}

/// `e1_scaled_to` and `e123_scaled_to` at their truncated levels on every
/// point of `tests/data/en_scaled.jsonl`, and `e1_scaled_to` on every point
/// of `ei_regions.jsonl` (4182: every region's boundary, the Taylor table's
/// cell edges among them) (en_scaled: 1154 points: the method's lines, the rows
/// of the continued fraction's term table at their lower radius, where each
/// row's truncation is largest, and `pi/4 -+ 1e-9`, where the angle class
/// changes; the switch at 9.49, `|u|` to 1e12): within the returned level
/// (plus `8 eps` of rounding) in the fraction's and the Taylor table's
/// regions (`|u| > 1`; the set `small` has the table's radii), and full accuracy
/// (`1e-14`, as `e1_scaled_c`) with a returned level of 0 elsewhere; each
/// `S_n` of `e123_scaled_to` within its returned bound and 50 times the level;
/// the worst error per level and set is printed (the figures in `special/ei.rs`).
#[test]
fn loose_e1_is_within_its_level() {
    use airlight_core::special::{e1_scaled_to, Truncation};
    let text = std::fs::read_to_string(common::data_path("en_scaled.jsonl")).unwrap();
    let mut worst: std::collections::BTreeMap<(String, String), f64> = Default::default();
    let mut fails = vec![];
    let mut in_fraction = 0;
    // e1_scaled_to at both levels against the reference `want` of S_1(u):
    // within the level in the truncated regions (the fixed fraction, |u| >
    // 9.49, and the Taylor table, |u| > 1; true returned), full accuracy
    // elsewhere; the worst error kept per level and `set`
    let check_e1 = |u: C,
                    want: C,
                    set: &str,
                    worst: &mut std::collections::BTreeMap<(String, String), f64>,
                    fails: &mut Vec<String>|
     -> bool {
        let truncated = u.re >= 0.0 && u.re * u.re + u.im * u.im > 1.0;
        for (name, level, bound) in [
            ("1e-12", Truncation::Rel1e12, 1e-12),
            ("1e-9", Truncation::Rel1e9, 1e-9),
        ] {
            let (got, claimed) = e1_scaled_to(u, level);
            let rel = (got - want).norm() / want.norm();
            let w = worst.entry((name.to_string(), set.to_string())).or_insert(0.0);
            *w = w.max(rel);
            let ok = if truncated {
                claimed == bound && rel <= bound + 8.0 * f64::EPSILON
            } else {
                claimed == 0.0 && rel <= 1e-14
            };
            if !ok || rel.is_nan() {
                fails.push(format!(
                    "{set} u={u} level {name}: got {got} want {want} rel {rel:.2e} claimed {claimed:.1e}"
                ));
            }
        }
        truncated
    };
    for l in text.lines().filter(|l| !l.trim().is_empty()) {
        let v: serde_json::Value = serde_json::from_str(l).unwrap();
        let u = C::new(v["u"][0].as_f64().unwrap(), v["u"][1].as_f64().unwrap());
        let set = v["set"].as_str().unwrap().to_string();
        let p = |s: &serde_json::Value| s.as_str().unwrap().parse::<f64>().unwrap();
        let want = C::new(p(&v["s1"][0]), p(&v["s1"][1]));
        in_fraction += check_e1(u, want, &set, &mut worst, &mut fails) as usize;
        // Full is e1_scaled_c itself
        let (full, claimed) = e1_scaled_to(u, Truncation::Full);
        assert_eq!((full, claimed), (airlight_core::special::e1_scaled_c(u), 0.0), "u={u}");
        // e123_scaled_to: every S_n within its bound (the reference's own
        // rounding to 20 digits besides) and within 50 times the level (the
        // upward recurrence below |u| = 9.49 multiplies S_1's truncation by
        // up to |u|^2/2 = 45 in S_3)
        for (name, level, lv) in [
            ("1e-12", Truncation::Rel1e12, 1e-12),
            ("1e-9", Truncation::Rel1e9, 1e-9),
        ] {
            let (got, bound) = airlight_core::special::e123_scaled_to(u, level);
            for n in 0..3 {
                let key = format!("s{}", n + 1);
                let want = C::new(p(&v[&key][0]), p(&v[&key][1]));
                let d = got[n] - want;
                let rel = d.norm() / want.norm();
                let w = worst.entry((format!("{name} S_{}", n + 1), set.clone())).or_insert(0.0);
                *w = w.max(rel);
                let within = d.re.abs() + d.im.abs() <= bound[n] + 1e-19 * (want.re.abs() + want.im.abs());
                if !within || rel.is_nan() || rel > 50.0 * lv + 2e-14 {
                    fails.push(format!(
                        "{set} u={u} S_{} level {name}: got {} want {want} rel {rel:.2e} bound {:.2e}",
                        n + 1,
                        got[n],
                        bound[n] / want.norm()
                    ));
                }
            }
        }
        assert_eq!(
            airlight_core::special::e123_scaled_to(u, Truncation::Full),
            airlight_core::special::e123_scaled(u),
            "u={u}"
        );
    }
    // and e1_scaled_to on the 4182 points of ei_regions.jsonl (every region's
    // boundary, the Taylor table's cells' edges among them: set table_edge)
    let text = std::fs::read_to_string(common::data_path("ei_regions.jsonl")).unwrap();
    for l in text.lines().filter(|l| !l.trim().is_empty()) {
        let v: serde_json::Value = serde_json::from_str(l).unwrap();
        let z = C::new(v["z"][0].as_f64().unwrap(), v["z"][1].as_f64().unwrap());
        let u = C::new(-z.re, if z.im == 0.0 { 0.0 } else { -z.im });
        let p = |s: &serde_json::Value| s.as_str().unwrap().parse::<f64>().unwrap();
        let want = C::new(p(&v["e1s"][0]), p(&v["e1s"][1]));
        if !(1e-290..=1e300).contains(&want.norm()) {
            continue;
        }
        let set = format!("regions:{}", v["set"].as_str().unwrap());
        in_fraction += check_e1(u, want, &set, &mut worst, &mut fails) as usize;
    }
    for ((level, set), w) in &worst {
        println!("level {level:6} {set:8}: max rel {w:.2e}");
    }
    assert!(in_fraction > 1000, "{in_fraction} points in the truncated regions");
    assert!(fails.is_empty(), "{} off:\n{}", fails.len(), fails.join("\n"));
    assert_eq!(Truncation::for_tolerance(1e-2), Truncation::Rel1e9);
    assert_eq!(Truncation::for_tolerance(1e-3), Truncation::Rel1e9);
    assert_eq!(Truncation::for_tolerance(9.9e-4), Truncation::Rel1e12);
    assert_eq!(Truncation::for_tolerance(1e-6), Truncation::Rel1e12);
    assert_eq!(Truncation::for_tolerance(9.9e-7), Truncation::Full);
}
