//! Queries a new user runs into, on the GPU against the f64 core
//! (`Method::Reference`): a short segment far from the light aimed nearly at
//! it (the isotropic closed form's two Ei terms cancel there in f32), and rays
//! crossing the axis of narrow cones, 0.001 to 10 degrees (f32 `cos` of the
//! cone's angles loses their digits; the GPU keeps `1 - cos`).
//! Required: relative error <= 1e-4 each (every case here is far above the
//! f32 range floor), never 0.

use airlight_core::{airlight_rgb, Light, MediumRgb, Method, Phase, Profile, Ray};
use airlight_gpu::EvalQuery;

const REL: f64 = 1e-4;

fn query(ray: Ray, phase: Phase, sigma_s: f64, sigma_t: f64, light: Light) -> EvalQuery {
    EvalQuery {
        ray,
        medium: MediumRgb::new([sigma_s; 3], [sigma_t; 3], phase).unwrap(),
        light,
        intensity: [1.0; 3],
        tolerance: 1e-6,
        occluders: Vec::new(),
    }
}

fn cases() -> Vec<(String, EvalQuery)> {
    let mut out = Vec::new();
    // grazing: the light 100 units ahead, the segment [0, 1] aimed within
    // angle a of it, isotropic and HG media
    for &a in &[1e-2, 1e-3, 1e-4, 1e-5, 1e-6] {
        for &(s, t) in &[(0.1, 0.1), (1e-3, 2e-3), (0.02, 0.05)] {
            let d = [a, 0.0, 1.0];
            let ray = Ray::new([0.0; 3], d, 0.0, 1.0).unwrap();
            let light = Light::point([0.0, 0.0, 100.0]).unwrap();
            out.push((
                format!("grazing iso a={a:e} sigma=({s},{t})"),
                query(ray, Phase::Isotropic, s, t, light),
            ));
        }
        let ray = Ray::new([0.0; 3], [a, 0.0, 1.0], 0.0, 1.0).unwrap();
        let light = Light::point([0.0, 0.0, 100.0]).unwrap();
        out.push((
            format!("grazing hg a={a:e}"),
            query(ray, Phase::hg(0.7).unwrap(), 0.1, 0.1, light),
        ));
    }
    // narrow cones: a spot at the origin aimed along +z, rays crossing its
    // axis at z = 10 and z = 100, at right angles and obliquely, bounded and not
    for &(inner, outer) in &[
        (5.0, 10.0),
        (0.5, 1.0),
        (0.05, 0.1),
        (0.005, 0.01),
        (0.0005, 0.001),
        (0.0, 0.001),
    ] {
        for &z in &[10.0, 100.0] {
            for &(dx, dz, bounded, off) in &[(1.0, 0.0, false, 0.0), (1.0, 0.3, true, 0.0), (1.0, -0.5, false, 0.6)] {
                // off: the ray's distance from the axis in units of the cone's outer radius
                let o = [-1.0, off * z * f64::to_radians(outer).tan(), z];
                let t_max = if bounded { 3.0 } else { f64::INFINITY };
                let ray = Ray::new(o, [dx, 0.0, dz], 0.0, t_max).unwrap();
                let light = Light::spot([0.0; 3], [0.0, 0.0, 1.0], Profile::cone(inner, outer).unwrap()).unwrap();
                out.push((
                    format!("cone {inner}-{outer} deg z={z} d=({dx},{dz}) bounded={bounded} off={off}"),
                    query(ray, Phase::Isotropic, 0.05, 0.1, light),
                ));
            }
        }
    }
    // a profile kink that recedes to v = inf: rays parallel to a cone's inner
    // or outer edge (1 - cos_l = c has a root at v = inf) and rays
    // perpendicular to a cos^e spot's axis (cos_l = 0 at nu = 0), unbounded,
    // starting before and after the foot of the perpendicular; the tail's
    // [0, 0.999 / v_kink] in nu was 0 there and its series NaN
    for &(kind, angle) in &[
        ("cone-inner", 20.0),
        ("cone-outer", 30.0),
        ("cos8", 90.0),
        ("cos2", 90.0),
    ] {
        let a = f64::to_radians(angle);
        for &t0 in &[-5.0, 2.0, 30.0] {
            let d = [a.sin(), 0.0, a.cos()];
            // the ray's line 1.5 inside the cone's edge (or, for cos^e, on
            // the lit side of the axis' normal plane), 0.4 off the plane y = 0
            let o = [-1.5 * a.cos() + t0 * d[0], 0.4, 1.5 * a.sin() + t0 * d[2]];
            let ray = Ray::new(o, d, 0.0, f64::INFINITY).unwrap();
            let profile = match kind {
                "cos8" => Profile::cos_power(8.0).unwrap(),
                "cos2" => Profile::cos_power(2.0).unwrap(),
                _ => Profile::cone(20.0, 30.0).unwrap(),
            };
            let light = Light::spot([0.0; 3], [0.0, 0.0, 1.0], profile).unwrap();
            out.push((
                format!("{kind} kink at v = inf: t0={t0}"),
                query(ray, Phase::hg(0.6).unwrap(), 0.05, 0.1, light),
            ));
        }
    }
    // cos^e tails over which cos_l changes a lot: a ray lit only far beyond
    // the foot (cos_l -> d_el = 0.127 as t -> inf, dark at the foot: its
    // kink 3.9 past the foot), and a ray starting 18 past the foot, where
    // cos_l grows by 36% over the tail; e = 16 and 100. The tail's Taylor
    // series once reached the kink (it answered 0) or spanned the growth
    // (2% off); its length is now bounded by the nearest zero of cos_l
    // (d_el = 0.7 for e = 100, so that the answer stays far above f32's range)
    for &(e, de) in &[(16.0, 0.127f64), (100.0, 0.7)] {
        let dd = [(1.0 - de * de).sqrt(), 0.0, de];
        let nn = [de, 0.0, -(1.0 - de * de).sqrt()];
        for &t0 in &[-20.0, 18.0] {
            let o = [t0 * dd[0] + 0.5 * nn[0], 0.0, t0 * dd[2] + 0.5 * nn[2]];
            let o = if t0 > 0.0 {
                [o[0] - 1.0 * nn[0], 0.0, o[2] - 1.0 * nn[2]]
            } else {
                o
            };
            let ray = Ray::new(o, dd, 0.0, f64::INFINITY).unwrap();
            let light = Light::spot([0.0; 3], [0.0, 0.0, 1.0], Profile::cos_power(e).unwrap()).unwrap();
            out.push((
                format!("cos^{e} tail with a zero of cos_l near it: t0={t0}"),
                query(ray, Phase::hg(0.6).unwrap(), 0.05, 0.1, light),
            ));
        }
    }
    // rays within 2e-5 to 1e-4 rad of a cone's axis, passing 1e-4 to 3e-4
    // from the light: the crossing of the axis plane lies at v ~ 1e4 to 1e5,
    // far from the kinks (v ~ 6 and 8), and the kink quadratic written about
    // the crossing lost every digit (3.7e-4, 14% and 120x off); the GPU now
    // solves it in v where that cancels less
    for &(th, h, t_max) in &[(5e-5, 1e-4, 7.7), (2e-5, 3e-4, f64::INFINITY), (1e-4, 1e-4, 30.0)] {
        let d = [f64::sin(th), 0.0, f64::cos(th)];
        // the light at h from the line, on the side that puts the crossing
        // ahead: (light - foot) . axis = -h sin(th) (the foot 5.64 along)
        let o = [-5.64 * d[0] - h * f64::cos(th), 0.0, -5.64 * d[2] + h * f64::sin(th)];
        let ray = Ray::new(o, d, 0.0, t_max).unwrap();
        let light = Light::spot([0.0; 3], [0.0, 0.0, 1.0], Profile::cone(14.3, 19.5).unwrap()).unwrap();
        out.push((
            format!("cone 14.3-19.5 deg, ray {th:e} rad off its axis at h = {h:e}, t_max = {t_max}"),
            query(ray, Phase::hg(0.6).unwrap(), 0.05, 0.1, light),
        ));
    }
    out
}

#[test]
fn gpu_hard_cases_match_the_core() {
    let Some(gpu) = airlight_gpu::gpu_or_skip("gpu_hard_cases_match_the_core") else {
        return;
    };
    let cases = cases();
    let queries: Vec<EvalQuery> = cases.iter().map(|c| c.1.clone()).collect();
    let out = airlight_gpu::Evaluator::new()
        .eval_batch(&gpu.device, &gpu.queue, &queries)
        .unwrap();
    let mut bad = Vec::new();
    let mut worst = 0.0f64;
    for ((name, q), o) in cases.iter().zip(&out) {
        let want = airlight_rgb(&q.ray, &q.medium, &q.light, [1.0; 3], &Method::Reference).unwrap()[0];
        let got = o.as_ref().unwrap()[0] as f64;
        let e = (got - want).abs() / want;
        worst = worst.max(e);
        println!("{name}: got {got:.7e} want {want:.7e} rel {e:.2e}");
        // Written so that a NaN error or reference counts as a failure.
        let fine = want > 1e-30 && e <= REL && got != 0.0;
        if !fine {
            bad.push(format!("{name}: got {got:e} want {want:e} rel {e:.2e}"));
        }
    }
    println!("{} cases, worst rel err {worst:.2e}", cases.len());
    assert!(bad.is_empty(), "{} cases off:\n{}", bad.len(), bad.join("\n"));
}
