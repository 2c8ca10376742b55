//! The tabulated (IES) profile: the interpolant's properties, `auto` and
//! `adaptive` against the reference quadrature of the same interpolated
//! profile, a cone-shaped table against the `cone` profile, kinks, dark tails.

use airlight_core::{airlight, Light, Medium, Method, Phase, Profile, Ray, Regime};
use proptest::prelude::*;

struct Rng(u64);
impl Rng {
    fn u(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn s(&mut self) -> f64 {
        2.0 * self.u() - 1.0
    }
}

/// A street-lantern-like table: batwing with a peak near 65 degrees, dark beyond 90.
fn lantern() -> Profile {
    let angles: Vec<f64> = (0..=18).map(|k| 5.0 * k as f64).collect();
    let values: Vec<f64> = angles
        .iter()
        .map(|&a: &f64| {
            let p = (-(a - 65.0) * (a - 65.0) / 300.0).exp();
            if a >= 90.0 {
                0.0
            } else {
                300.0 + 900.0 * p
            }
        })
        .collect();
    Profile::tabulated(&angles, &values, 1.0 / 1200.0).unwrap()
}

/// A narrow spot: 1 degree steps to 20 degrees, dark beyond.
fn spot() -> Profile {
    let angles: Vec<f64> = (0..=24).map(|k| k as f64).chain([30.0, 60.0, 90.0]).collect();
    let values: Vec<f64> = angles
        .iter()
        .map(|&a| {
            let x = a / 9.0;
            if a > 20.0 {
                0.0
            } else {
                5000.0 * (-x * x).exp()
            }
        })
        .collect();
    Profile::tabulated(&angles, &values, 1e-3).unwrap()
}

/// A full-sphere table (0 to 180) with light behind and an inner zero run.
fn sphere() -> Profile {
    let angles = [0.0, 20.0, 45.0, 70.0, 90.0, 100.0, 110.0, 130.0, 150.0, 180.0];
    let values = [10.0, 12.0, 8.0, 3.0, 0.0, 0.0, 0.0, 2.0, 4.0, 4.5];
    Profile::tabulated(&angles, &values, 0.1).unwrap()
}

fn random_case(r: &mut Rng, profile: Profile) -> (Ray, Medium, Light) {
    let light = Light::spot(
        [3.0 * r.s(), 3.0 * r.s(), 3.0 * r.s()],
        [r.s(), r.s() - 0.5, r.s()],
        profile,
    )
    .unwrap();
    let t_max = if r.u() < 0.3 { f64::INFINITY } else { 2.0 + 20.0 * r.u() };
    let ray = Ray::new(
        [4.0 * r.s(), 4.0 * r.s(), 4.0 * r.s()],
        [r.s(), r.s(), r.s() + 1e-3],
        0.0,
        t_max,
    )
    .unwrap();
    let sigma_t = 0.02 + 0.6 * r.u();
    let phase = Phase::HenyeyGreenstein { g: 0.8 * r.s() };
    let medium = Medium::new(sigma_t * (0.3 + 0.7 * r.u()), sigma_t, phase).unwrap();
    (ray, medium, light)
}

/// (relative error, reference, value) of `method` on many random rays.
fn worst(method: Method, profiles: &[Profile], n: usize, seed: u64) -> (f64, usize) {
    let mut r = Rng(seed);
    let mut worst: f64 = 0.0;
    let mut lit = 0;
    for k in 0..n {
        let profile = profiles[k % profiles.len()];
        let (ray, medium, light) = random_case(&mut r, profile);
        let reference = match airlight(&ray, &medium, &light, &Method::Reference) {
            Ok(e) => e.value,
            Err(_) => continue, // light on the segment
        };
        let v = airlight(&ray, &medium, &light, &method).unwrap().value;
        if reference == 0.0 {
            assert_eq!(v, 0.0, "case {k}: reference 0, {method:?} gave {v}");
            continue;
        }
        lit += 1;
        let e = (v - reference).abs() / reference.abs();
        assert!(e.is_finite(), "case {k}");
        worst = worst.max(e);
    }
    (worst, lit)
}

#[test]
fn auto_and_adaptive_meet_their_tolerance_against_reference() {
    let profiles = [lantern(), spot(), sphere()];
    for tol in [1e-3, 1e-6, 1e-9] {
        for method in [
            Method::Auto { tolerance: tol },
            Method::Adaptive {
                tolerance: tol,
                terms: 0,
            },
        ] {
            let (w, lit) = worst(method, &profiles, 300, 11);
            println!("{method:?}: worst relative error {w:.2e} over {lit} lit rays");
            assert!(lit > 150, "too few lit rays to test: {lit}");
            assert!(w <= tol, "{method:?}: worst relative error {w:e} > {tol:e}");
        }
    }
}

/// A cone's glTF falloff sampled at `step` degrees (knots on the inner and
/// outer angles) against the cone itself. On an interval inside the falloff
/// the parabolic slopes are exact for the quadratic `s^2` in `cos`, so the
/// cubic is the falloff itself; at the outer knot the slope (0, the flat dark
/// side) is the true one; only at the inner knot the slope is 0 where the
/// falloff's is `2/(c_i - c_o)`. A Hermite cubic with one end slope off by
/// `dm` is off by `dm h t (1 - t)^2` (`t` in [0, 1]), at most `4 h dm / 27`,
/// so the profile error is at most `8 h / (27 (c_i - c_o))`, `h` the cosine
/// width of the interval just outside the inner angle (`[cos(inner + step),
/// cos(inner)]`); and the air-light
/// error at most that times the air-light of a point light.
#[test]
fn cone_shaped_table_reproduces_the_cone() {
    let (inner, outer, step) = (20.0f64, 30.0f64, 0.5f64);
    let cone = Profile::cone(inner, outer).unwrap();
    let angles: Vec<f64> = (0..=180).map(|k| k as f64 * step).collect();
    let values: Vec<f64> = angles.iter().map(|a| cone.eval(a.to_radians().cos())).collect();
    let table = Profile::tabulated(&angles, &values, 1.0).unwrap();
    let (ci, co) = (inner.to_radians().cos(), outer.to_radians().cos());
    let h = ci - (inner + step).to_radians().cos();
    let bound = 8.0 * h / (27.0 * (ci - co));
    let mut max_err: f64 = 0.0;
    let mut max_err_inside: f64 = 0.0;
    for k in 0..=200_000 {
        let c = -1.0 + 2.0 * k as f64 / 200_000.0;
        let e = (table.eval(c) - cone.eval(c)).abs();
        max_err = max_err.max(e);
        if c < (inner + step).to_radians().cos() {
            max_err_inside = max_err_inside.max(e);
        }
    }
    println!("cone {inner}/{outer} sampled at {step} deg: max profile error {max_err:.3e} (bound {bound:.3e}); away from the inner knot's interval {max_err_inside:.3e}");
    assert!(max_err <= bound * (1.0 + 1e-9), "{max_err} > {bound}");
    assert!(max_err > 0.2 * bound, "the bound is not tight: {max_err} vs {bound}");
    assert!(
        max_err_inside < 1e-12,
        "the falloff intervals must be exact: {max_err_inside}"
    );
    // air-light
    let mut r = Rng(5);
    let method = Method::Auto { tolerance: 1e-9 };
    let mut worst_ratio: f64 = 0.0;
    for _ in 0..200 {
        let (ray, medium, l) = random_case(&mut r, cone);
        let lt = Light::spot(l.position(), l.axis(), table).unwrap();
        let lp = Light::point(l.position()).unwrap();
        let (Ok(a), Ok(b), Ok(p)) = (
            airlight(&ray, &medium, &l, &method),
            airlight(&ray, &medium, &lt, &method),
            airlight(&ray, &medium, &lp, &method),
        ) else {
            continue;
        };
        let d = (a.value - b.value).abs();
        assert!(
            d <= bound * p.value + 1e-9 * a.value.abs(),
            "{} vs {}",
            a.value,
            b.value
        );
        if p.value > 0.0 {
            worst_ratio = worst_ratio.max(d / p.value);
        }
    }
    println!("air-light: max |L_table - L_cone| / L_point = {worst_ratio:.3e} (bound {bound:.3e})");
}

#[test]
fn interpolant_hits_knots_and_is_c1() {
    for p in [lantern(), spot(), sphere()] {
        let Profile::Tabulated(t) = p else { panic!() };
        let (c, y, m) = (t.cosines(), t.values(), t.slopes());
        for i in 0..t.len() {
            let inside = |x: f64| x > -1.0 && x < 1.0;
            if inside(c[i]) {
                assert!((p.eval(c[i]) - y[i]).abs() <= 1e-14 * y[i].max(1.0), "knot {i}");
            }
            if i > 0 && i + 1 < t.len() {
                // one-sided derivatives by the cubics of both intervals agree with m_i
                let d = 1e-7 * (c[i + 1] - c[i]).min(c[i] - c[i - 1]);
                let right = (t.cubic(i, c[i] + d) - t.cubic(i, c[i])) / d;
                let left = (t.cubic(i - 1, c[i]) - t.cubic(i - 1, c[i] - d)) / d;
                let scale = m[i].abs().max(y.iter().fold(0.0f64, |a, b| a.max(*b)));
                assert!((right - m[i]).abs() <= 1e-5 * scale, "knot {i}: {right} vs {}", m[i]);
                assert!((left - m[i]).abs() <= 1e-5 * scale, "knot {i}: {left} vs {}", m[i]);
            }
        }
    }
}

#[test]
fn dark_tails_and_zero_runs_are_dark() {
    let p = sphere();
    // the zero run 90..110 degrees
    for a in [90.5, 95.0, 105.0, 109.9] {
        let c = f64::to_radians(a).cos();
        assert_eq!(p.regime(c), Regime::Dark, "{a}");
        assert_eq!(p.eval(c), 0.0);
    }
    // beyond a table that ends at 90: dark behind
    let l = lantern();
    assert_eq!(l.regime(-0.3), Regime::Dark);
    assert_eq!(l.regime(1.0), Regime::Interval(l_len(&l) as u16 - 2));
    // a ray entirely behind a lantern hanging down: exactly 0, from every method
    let light = Light::spot([0.0, 5.0, 0.0], [0.0, -1.0, 0.0], l).unwrap();
    let ray = Ray::new([-10.0, 6.0, 0.0], [1.0, 0.1, 0.0], 0.0, f64::INFINITY).unwrap();
    let medium = Medium::new(0.1, 0.2, Phase::HenyeyGreenstein { g: 0.3 }).unwrap();
    for m in [
        Method::Reference,
        Method::Auto { tolerance: 1e-6 },
        Method::Adaptive {
            tolerance: 1e-6,
            terms: 0,
        },
    ] {
        assert_eq!(airlight(&ray, &medium, &light, &m).unwrap().value, 0.0, "{m:?}");
    }
    // the scene's culling agrees
    let up = 1.0 / 1.01f64.sqrt();
    assert!(!airlight_core::scene::cone::segment_may_be_lit(
        &light,
        [-10.0, 6.0, 0.0],
        [up, 0.1 * up, 0.0],
        0.0,
        f64::INFINITY
    ));
    assert!(airlight_core::scene::cone::segment_may_be_lit(
        &light,
        [-10.0, 1.0, 0.0],
        [1.0, 0.0, 0.0],
        0.0,
        f64::INFINITY
    ));
}

fn l_len(p: &Profile) -> usize {
    let Profile::Tabulated(t) = p else { panic!() };
    t.len()
}

#[test]
fn single_nonzero_knot_is_a_bump() {
    let angles = [0.0, 10.0, 20.0, 30.0, 40.0, 90.0];
    let values = [0.0, 0.0, 0.0, 7.0, 0.0, 0.0];
    let p = Profile::tabulated(&angles, &values, 1.0).unwrap();
    let c = |a: f64| a.to_radians().cos();
    assert!((p.eval(c(30.0)) - 7.0).abs() < 1e-13);
    for a in [0.0, 5.0, 15.0, 19.99, 40.01, 60.0, 89.0, 120.0] {
        assert_eq!(p.eval(c(a)), 0.0, "{a}");
    }
    for k in 1..100 {
        let a = 20.0 + 0.2 * k as f64;
        let v = p.eval(c(a));
        assert!(v > 0.0 && v <= 7.0 + 1e-12, "{a}: {v}");
    }
    // the air-light of rays through the bump: adaptive and auto against reference
    let medium = Medium::new(0.1, 0.15, Phase::HenyeyGreenstein { g: 0.5 }).unwrap();
    let light = Light::spot([0.0, 4.0, 0.0], [0.0, -1.0, 0.0], p).unwrap();
    for (x0, dir) in [
        ([-10.0, 1.0, 0.0], [1.0, 0.0, 0.0]),
        ([-6.0, 0.0, 1.0], [1.0, 0.1, -0.1]),
    ] {
        let ray = Ray::new(x0, dir, 0.0, 30.0).unwrap();
        let r = airlight(&ray, &medium, &light, &Method::Reference).unwrap().value;
        assert!(r > 0.0);
        for tol in [1e-3, 1e-6, 1e-9] {
            for m in [
                Method::Auto { tolerance: tol },
                Method::Adaptive {
                    tolerance: tol,
                    terms: 0,
                },
            ] {
                let v = airlight(&ray, &medium, &light, &m).unwrap().value;
                assert!((v - r).abs() <= tol * r, "{m:?}: {v} vs {r}");
            }
        }
    }
}

#[test]
fn a_ray_crossing_every_knot_is_split_at_each() {
    // a ray under the lantern crosses each knot's cone twice
    let p = lantern();
    let light = Light::spot([0.0, 3.0, 0.0], [0.0, -1.0, 0.0], p).unwrap();
    let ray = Ray::new([-200.0, 0.0, 0.3], [1.0, 0.0, 0.0], 0.0, 400.0).unwrap();
    let medium = Medium::new(0.01, 0.02, Phase::Isotropic).unwrap();
    let r = airlight(&ray, &medium, &light, &Method::Reference).unwrap().value;
    for tol in [1e-3, 1e-6, 1e-9] {
        for m in [
            Method::Auto { tolerance: tol },
            Method::Adaptive {
                tolerance: tol,
                terms: 0,
            },
        ] {
            let e = airlight(&ray, &medium, &light, &m).unwrap();
            assert!((e.value - r).abs() <= tol * r, "{m:?}: {} vs {r}", e.value);
        }
    }
}

#[test]
fn bad_tables_name_the_field() {
    let f = |a: &[f64], v: &[f64], s: f64| Profile::tabulated(a, v, s).unwrap_err().field;
    assert_eq!(f(&[0.0, 10.0], &[1.0], 1.0), "light.profile.values");
    assert_eq!(f(&[0.0], &[1.0], 1.0), "light.profile.angles");
    assert_eq!(f(&[0.0, 200.0], &[1.0, 1.0], 1.0), "light.profile.angles");
    assert_eq!(f(&[10.0, 5.0], &[1.0, 1.0], 1.0), "light.profile.angles");
    assert_eq!(f(&[0.0, f64::NAN], &[1.0, 1.0], 1.0), "light.profile.angles");
    assert_eq!(f(&[0.0, 5.0], &[1.0, -1.0], 1.0), "light.profile.values");
    assert_eq!(f(&[0.0, 5.0], &[0.0, 0.0], 1.0), "light.profile.values");
    assert_eq!(f(&[0.0, 5.0], &[1.0, 1.0], 0.0), "light.profile.scale");
    let many: Vec<f64> = (0..=100).map(|k| 0.9 * k as f64).collect();
    assert_eq!(f(&many, &vec![1.0; 101], 1.0), "light.profile.angles");
    // but zero runs do not count against the capacity
    let mut vals = vec![0.0; 101];
    vals[3] = 1.0;
    assert!(Profile::tabulated(&many, &vals, 1.0).is_ok());
}

fn table_strategy() -> impl Strategy<Value = (Vec<f64>, Vec<f64>)> {
    (2usize..30).prop_flat_map(|n| {
        (
            proptest::collection::vec(0.05f64..10.0, n),
            proptest::collection::vec(prop_oneof![Just(0.0), 0.0f64..100.0], n),
            0.0f64..1.0,
        )
            .prop_map(|(gaps, mut vals, start)| {
                let total: f64 = gaps.iter().sum();
                let span = 180.0 * (1.0 - 0.5 * start);
                let mut a = 0.5 * start * 180.0 * (start > 0.5) as u8 as f64;
                let mut angles = Vec::new();
                for g in &gaps {
                    angles.push(a.min(180.0));
                    a += g / total * span * 0.999;
                }
                if vals.iter().all(|v| *v == 0.0) {
                    vals[0] = 1.0;
                }
                (angles, vals)
            })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Nonnegative, within the two knot values of each interval (so monotone
    /// data stay monotone), zero outside, the series branch equal to the values.
    #[test]
    fn interpolant_is_shape_preserving((angles, values) in table_strategy(), u in 0.0f64..1.0) {
        let p = Profile::tabulated(&angles, &values, 1.0).unwrap();
        let Profile::Tabulated(t) = p else { unreachable!() };
        let (c, y) = (t.cosines(), t.values());
        for i in 0..t.len() - 1 {
            let x = c[i] + u * (c[i + 1] - c[i]);
            let v = p.eval(x);
            let (lo, hi) = (y[i].min(y[i + 1]), y[i].max(y[i + 1]));
            prop_assert!(v >= lo - 1e-12 * hi && v <= hi + 1e-12 * hi, "interval {}: {} not in [{}, {}]", i, v, lo, hi);
            if let Regime::Interval(k) = p.regime(x) {
                let s = p.eval_regime(Regime::Interval(k), airlight_core::series::Series::<6>::variable(x, 1e-3));
                prop_assert!((s.eval(0.0) - v).abs() <= 1e-12 * hi.max(1e-300));
            }
        }
        let last = angles[angles.len() - 1];
        if last < 179.0 {
            prop_assert_eq!(p.eval(((last + 180.0) * 0.5).to_radians().cos()), 0.0);
        }
    }

    /// adaptive against the reference on random rays and random tables.
    #[test]
    fn adaptive_meets_tolerance_on_random_tables((angles, values) in table_strategy(), seed in 0u64..1000) {
        let p = Profile::tabulated(&angles, &values, 1.0).unwrap();
        let mut r = Rng(seed);
        let (ray, medium, light) = random_case(&mut r, p);
        if let Ok(reference) = airlight(&ray, &medium, &light, &Method::Reference) {
            for tol in [1e-3, 1e-6, 1e-9] {
                let v = airlight(&ray, &medium, &light, &Method::Auto { tolerance: tol }).unwrap().value;
                prop_assert!((v - reference.value).abs() <= tol * reference.value.abs(), "tol {}: {} vs {}", tol, v, reference.value);
            }
        }
    }
}
