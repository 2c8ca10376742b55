//! GPU eval on wide random queries against the f64 core's reference
//! (`cargo test -p airlight-gpu --test gpu_stress -- --ignored --nocapture`;
//! about a minute in a release build, longer in the test profile): lights at
//! distance 1e-4 to 1e2 from the ray's line with the foot anywhere in
//! [-20, 20], segments from 1e-2 to 30 long or unbounded, starting at 0 or up
//! to 10 along, sigma_t 1e-4 to 3, every phase family (HG g up to 0.99),
//! point lights, cos^e with e = 1 to 100, cones of 0.01 to 89 degrees, axes
//! at random, at a point of the ray, or perpendicular to it (1 in 5).
//! Required: no NaN, never 0 where the reference is above 1e-30, and 99.9%
//! of the lit queries within 1e-3 (99.5% within 1e-4 at tolerance 1e-4).
//! Measured 2026-12-16 (lavapipe): seeds 2 and 3 at 1e-4 and 4 at 1e-3, 1812,
//! 1802 and 1797 lit queries: 1812, 1802 and 1795 within 1e-4, all within
//! 1e-3, no NaN, no zero. Before the tail's limits and the cone kinks'
//! second form of 2026-12-16 (main at 38998fc, seeds 2 and 3): 8 and 4 zeros
//! (all cos^e), and cones followed by the ray within 1e-4 rad up to 20% off.

use airlight_core::{airlight_rgb, Light, MediumRgb, Method, Phase, Profile, Ray};
use airlight_gpu::EvalQuery;

mod common;
use common::Lcg;

fn queries(n: usize, seed: u64, tol: f64) -> (Vec<EvalQuery>, Vec<String>) {
    let mut g = Lcg(seed);
    let mut qs = Vec::new();
    let mut names = Vec::new();
    for _ in 0..n {
        let h = 10f64.powf(-4.0 + 6.0 * g.next());
        let d = g.unit();
        // a light at distance h from the ray's line, foot at t_f
        let mut p = g.unit();
        let dp = p[0] * d[0] + p[1] * d[1] + p[2] * d[2];
        for i in 0..3 {
            p[i] -= dp * d[i];
        }
        let pn = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        let t_f = 40.0 * g.next() - 20.0;
        let l = [
            t_f * d[0] + h * p[0] / pn,
            t_f * d[1] + h * p[1] / pn,
            t_f * d[2] + h * p[2] / pn,
        ];
        let bounded = g.next() < 0.5;
        let t_min = if g.next() < 0.3 { 10.0 * g.next() } else { 0.0 };
        let t_max = if bounded {
            t_min + 10f64.powf(-2.0 + 3.5 * g.next())
        } else {
            f64::INFINITY
        };
        let ray = Ray::new([0.0; 3], d, t_min, t_max).unwrap();
        let sigma_t = 10f64.powf(-4.0 + 4.5 * g.next());
        let sigma_s = sigma_t * (0.1 + 0.9 * g.next());
        let ph = match (g.next() * 6.0) as u32 {
            0 => Phase::Isotropic,
            1 => Phase::Rayleigh,
            2 => Phase::hg([0.3, 0.8, 0.95, 0.99, -0.7][(g.next() * 5.0) as usize % 5]).unwrap(),
            3 => Phase::schlick(0.8).unwrap(),
            4 => Phase::double_hg(0.9, -0.5, 0.7).unwrap(),
            _ => Phase::hg(0.6).unwrap(),
        };
        let medium = MediumRgb::new([sigma_s; 3], [sigma_t; 3], ph).unwrap();
        let r = g.next();
        let axis = if r < 0.2 {
            // perpendicular to the ray
            let mut a = g.unit();
            let da = a[0] * d[0] + a[1] * d[1] + a[2] * d[2];
            for i in 0..3 {
                a[i] -= da * d[i];
            }
            let an = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
            [a[0] / an, a[1] / an, a[2] / an]
        } else if r < 0.6 {
            let t = t_f + 10.0 * (g.next() - 0.5);
            let q = [d[0] * t - l[0], d[1] * t - l[1], d[2] * t - l[2]];
            let qn = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]).sqrt();
            [q[0] / qn, q[1] / qn, q[2] / qn]
        } else {
            g.unit()
        };
        let kind = (g.next() * 3.0) as u32;
        let (light, name) = match kind {
            0 => (Light::point(l).unwrap(), "point".to_string()),
            1 => {
                let e = [1.0, 2.0, 3.0, 5.0, 8.0, 16.0, 32.0, 100.0][(g.next() * 8.0) as usize % 8];
                (
                    Light::spot(l, axis, Profile::cos_power(e).unwrap()).unwrap(),
                    format!("cos^{e}"),
                )
            }
            _ => {
                let outer = 10f64.powf(-2.0 + 3.95 * g.next()).min(89.0);
                let inner = outer * g.next();
                (
                    Light::spot(l, axis, Profile::cone(inner, outer).unwrap()).unwrap(),
                    format!("cone {inner:.3}-{outer:.3}"),
                )
            }
        };
        names.push(format!(
            "{name} {ph:?} h={h:.2e} sigma_t={sigma_t:.1e} t=[{t_min:.2},{t_max:.2}] t_f={t_f:.2}"
        ));
        qs.push(EvalQuery {
            ray,
            medium,
            light,
            intensity: [1.0; 3],
            tolerance: tol,
            occluders: Vec::new(),
        });
    }
    (qs, names)
}

fn run(n: usize, seed: u64, tol: f64) {
    let Some(gpu) = airlight_gpu::gpu_or_skip("gpu_stress") else {
        return;
    };
    let (qs, names) = queries(n, seed, tol);
    let out = airlight_gpu::Evaluator::new()
        .eval_batch(&gpu.device, &gpu.queue, &qs)
        .unwrap();
    let (mut ok4, mut ok3, mut lit) = (0usize, 0usize, 0usize);
    let mut bad = Vec::new();
    let mut worst: Vec<(f64, String)> = Vec::new();
    for ((q, o), name) in qs.iter().zip(&out).zip(&names) {
        let want = airlight_rgb(&q.ray, &q.medium, &q.light, [1.0; 3], &Method::Reference).unwrap()[0];
        let got = o.as_ref().map(|v| v[0] as f64).unwrap_or(f64::NAN);
        assert!(want.is_finite() && want >= 0.0, "{name}: reference {want:e}");
        if want <= 1e-30 {
            assert!(!got.is_nan(), "{name}: NaN where the reference is {want:e}");
            continue;
        }
        lit += 1;
        let e = (got - want).abs() / want;
        if got.is_nan() || got == 0.0 {
            bad.push(format!("{name}: got {got:e} want {want:e}"));
        }
        ok4 += (e <= 1e-4) as usize;
        ok3 += (e <= 1e-3) as usize;
        if e.is_nan() || e > 1e-4 {
            worst.push((
                if e.is_nan() { f64::INFINITY } else { e },
                format!("{name}: got {got:.5e} want {want:.5e}"),
            ));
        }
    }
    worst.sort_by(|a, b| b.0.partial_cmp(&a.0).unwrap());
    println!("seed {seed}, tolerance {tol:e}: {n} queries, {lit} above 1e-30: {ok4} within 1e-4, {ok3} within 1e-3");
    for (e, s) in worst.iter().take(10) {
        println!("  {e:.2e} {s}");
    }
    assert!(bad.is_empty(), "NaN or 0 where the reference is not: {bad:#?}");
    assert!(ok3 as f64 >= 0.999 * lit as f64, "only {ok3}/{lit} within 1e-3");
    if tol <= 1e-4 {
        assert!(ok4 as f64 >= 0.995 * lit as f64, "only {ok4}/{lit} within 1e-4");
    }
}

#[test]
#[ignore]
fn gpu_eval_on_wide_random_queries() {
    run(3000, 2, 1e-4);
    run(3000, 3, 1e-4);
    run(3000, 4, 1e-3);
}
