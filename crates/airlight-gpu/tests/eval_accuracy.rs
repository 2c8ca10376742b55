//! Batch eval on a real adapter against tests/data/airlight.jsonl (mpmath):
//! relative error <= 1e-4 on 99% of the lines, <= 1e-3 on every line whose
//! reference exceeds 1e-30 (below it any answer <= 1e-30 is right), never NaN
//! or infinite; then, with the same pipelines (only the variants the data
//! already compiled), random queries against airlight-core's
//! `Method::Reference` (f64) under the same bounds, never 0 where the
//! reference is not; then tabulated (IES) profiles the same way; then
//! queries with occluders (volumetric shadows) against mpmath and against
//! the CPU backend (`airlight_occluded`, f64), in the same variants.

mod common;

use airlight_core::math::{cross, dot, sub};
use airlight_core::scene::shadow::{airlight_occluded, Occluder};
use airlight_core::scene::Transform;
use airlight_core::{airlight_rgb, Light, MediumRgb, Method, Profile, Ray};
use airlight_gpu::shader::SeriesParams;
use airlight_gpu::EvalQuery;
use common::{tol, Lcg};

#[test]
fn gpu_eval_matches_mpmath() {
    let Some(gpu) = airlight_gpu::gpu_or_skip("gpu_eval_matches_mpmath") else {
        return;
    };
    let text = std::fs::read_to_string(common::data("airlight.jsonl")).unwrap();
    let lines: Vec<serde_json::Value> = text
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert!(!lines.is_empty());
    let queries: Vec<_> = lines.iter().map(common::query).collect();
    let t0 = std::time::Instant::now();
    let mut ev = airlight_gpu::Evaluator::new();
    let out = ev.eval_batch(&gpu.device, &gpu.queue, &queries).unwrap();
    let dt = t0.elapsed();
    let mut errs = Vec::new();
    let mut bad = Vec::new();
    for (i, (l, o)) in lines.iter().zip(&out).enumerate() {
        let want: f64 = l["ref"].as_str().unwrap().parse().unwrap();
        let got = o.as_ref().unwrap_or_else(|e| panic!("line {}: {e}", i + 1))[0] as f64;
        assert!(got.is_finite(), "line {}: {got}", i + 1);
        let cat = l["category"].as_str().unwrap();
        let e = if want <= tol::EVAL_FLOOR {
            if got <= tol::EVAL_FLOOR {
                0.0
            } else {
                f64::INFINITY
            }
        } else {
            (got - want).abs() / want
        };
        if e > tol::EVAL_REL_MOST {
            bad.push(format!(
                "line {} ({cat}, {} {}): got {got:.6e} want {want:.6e} rel {e:.2e}",
                i + 1,
                l["medium"]["phase"]["type"],
                l["light"]["type"]
            ));
        }
        errs.push(e);
    }
    let n = errs.len();
    let within = errs.iter().filter(|&&e| e <= tol::EVAL_REL_MOST).count();
    let (med, max, _) = common::quantiles(errs.clone());
    println!(
        "GPU eval on {}: {n} lines in {:.1} ms, median rel err {med:.2e}, max {max:.2e}, {within}/{n} within {:.0e}",
        gpu.adapter_name,
        dt.as_secs_f64() * 1e3,
        tol::EVAL_REL_MOST
    );
    for b in &bad {
        println!("  {b}");
    }
    assert!(
        errs.iter().all(|&e| e <= tol::EVAL_REL_ALL),
        "some line exceeds {:.0e}",
        tol::EVAL_REL_ALL
    );
    assert!(
        within as f64 >= tol::EVAL_MOST_SHARE * n as f64,
        "only {within}/{n} within {:.0e}",
        tol::EVAL_REL_MOST
    );

    // random queries in the variants compiled above
    let variants: std::collections::BTreeSet<_> = queries
        .iter()
        .map(|q| {
            airlight_gpu::eval::eval_variant(&q.medium.phase(), &q.light, SeriesParams::for_tolerance(q.tolerance))
        })
        .collect();
    let mut rng = Lcg(0xa1e_11a7);
    let mut rq = Vec::new();
    while rq.len() < 400 {
        let q = random_query(&mut rng, &queries);
        let v = airlight_gpu::eval::eval_variant(&q.medium.phase(), &q.light, SeriesParams::for_tolerance(q.tolerance));
        if variants.contains(&v) {
            rq.push(q);
        }
    }
    let t0 = std::time::Instant::now();
    let out = ev.eval_batch(&gpu.device, &gpu.queue, &rq).unwrap();
    let dt = t0.elapsed();
    let mut errs = Vec::new();
    let mut bad = Vec::new();
    for (i, (q, o)) in rq.iter().zip(&out).enumerate() {
        let want = airlight_rgb(&q.ray, &q.medium, &q.light, q.intensity, &Method::Reference).unwrap()[0];
        let got = o.as_ref().unwrap()[0] as f64;
        assert!(got.is_finite(), "random {i}: {got}");
        let e = common::rel_err_never_zero(got, want);
        if e > tol::EVAL_REL_MOST {
            bad.push(format!("random {i}: got {got:.6e} want {want:.6e} rel {e:.2e}: {q:?}"));
        }
        errs.push(e);
    }
    let head = format!(
        "GPU eval, {} random queries in {} variants against Method::Reference: {:.1} ms",
        errs.len(),
        variants.len(),
        dt.as_secs_f64() * 1e3
    );
    assert_error_bounds("random", &head, &errs, &bad);

    tabulated_queries_match_the_reference(&mut ev, &gpu);
    closed_form_queries_match_the_reference(&mut ev, &gpu);
    occluded_queries_match_mpmath_and_the_cpu(&mut ev, &gpu, &queries, &variants);
}

/// Tabulated (IES) profiles, one more variant (HG, tables) at the default
/// tolerance: the three example files and random tables (2 to 40 knots,
/// ending at 90 or 180 degrees or earlier, with zero runs), random geometry
/// as `random_query`, against `Method::Reference` of the same interpolated
/// profile, under the same bounds.
fn tabulated_queries_match_the_reference(ev: &mut airlight_gpu::Evaluator, gpu: &airlight_gpu::Gpu) {
    let mut profiles = Vec::new();
    for f in ["narrow_spot.ies", "street_lantern.ies", "wall_washer.ies"] {
        let text = std::fs::read_to_string(common::example(&format!("ies/{f}"))).unwrap();
        let ies = airlight_scene::ies::parse(f, &text).unwrap();
        profiles.push(ies.profile(1e-3).unwrap());
    }
    let mut g = Lcg(0x1e5_7ab1e);
    while profiles.len() < 40 {
        let n = 2 + (g.next() * 39.0) as usize;
        let end = [90.0, 180.0, 60.0 + 100.0 * g.next()][(g.next() * 3.0) as usize % 3];
        let start = if g.next() < 0.7 { 0.0 } else { 10.0 * g.next() };
        let angles: Vec<f64> = (0..n)
            .map(|k| start + (end - start) * k as f64 / (n - 1) as f64)
            .collect();
        let mut values: Vec<f64> = (0..n).map(|_| g.next()).collect();
        // zero runs and a dark end
        for v in values.iter_mut() {
            if g.next() < 0.15 {
                *v = 0.0;
            }
        }
        if g.next() < 0.5 {
            values[n - 1] = 0.0;
        }
        if values.iter().all(|&v| v == 0.0) {
            values[0] = 1.0;
        }
        profiles.push(Profile::tabulated(&angles, &values, 1.0).unwrap());
    }
    let phase = airlight_core::Phase::HenyeyGreenstein { g: 0.7 };
    let mut rq = Vec::new();
    for k in 0..300 {
        let (l, axis, ray, medium) = random_geometry(&mut g, phase);
        let light = Light::spot(l, axis, profiles[k % profiles.len()]).unwrap();
        rq.push(EvalQuery {
            ray,
            medium,
            light,
            intensity: [1.0; 3],
            tolerance: Method::DEFAULT_TOLERANCE,
            occluders: Vec::new(),
        });
    }
    let t0 = std::time::Instant::now();
    let out = ev.eval_batch(&gpu.device, &gpu.queue, &rq).unwrap();
    let dt = t0.elapsed();
    let mut errs = Vec::new();
    let mut bad = Vec::new();
    let mut lit = 0;
    for (i, (q, o)) in rq.iter().zip(&out).enumerate() {
        let want = airlight_rgb(&q.ray, &q.medium, &q.light, q.intensity, &Method::Reference).unwrap()[0];
        let got = o.as_ref().unwrap()[0] as f64;
        assert!(got.is_finite(), "table {i}: {got}");
        if want > tol::EVAL_FLOOR && got != 0.0 {
            lit += 1;
        }
        let e = common::rel_err_never_zero(got, want);
        if e > tol::EVAL_REL_MOST {
            bad.push(format!("table {i}: got {got:.6e} want {want:.6e} rel {e:.2e}: {q:?}"));
        }
        errs.push(e);
    }
    let n = errs.len();
    let head = format!(
        "GPU eval, {n} tabulated-profile queries ({lit} lit, {} tables) against Method::Reference: {:.1} ms (compilation included)",
        profiles.len(),
        dt.as_secs_f64() * 1e3
    );
    assert_error_bounds("tabulated", &head, &errs, &bad);
    assert!(lit > n / 2, "only {lit}/{n} tabulated queries are lit");
}

/// The closed forms' variants (point lights in isotropic, Rayleigh,
/// Cornette-Shanks g = 0 and Schlick media with `|k|` up to the gate
/// `shader::SCHLICK_CLOSED_MAX_K`, closed_form.wgsl), cheap to compile: random
/// geometry over the regimes the forms switch between (`H = sigma_t h` from
/// 1e-3 to 100, so `|w|` on both sides of the series disc and of the `S_3`
/// fraction's switch; segments from 1e-4 to 3 times the light's distance, so
/// the short-segment Gauss rule and the ends' difference both run; bounded
/// and unbounded; rays aimed close to the light and away from it), against
/// `Method::Reference`: every error within `tol::EVAL_REL_MOST`, the same
/// bound as the eval's 99% (the closed forms have no series truncation).
fn closed_form_queries_match_the_reference(ev: &mut airlight_gpu::Evaluator, gpu: &airlight_gpu::Gpu) {
    let phases = [
        ("isotropic", airlight_core::Phase::Isotropic),
        ("rayleigh", airlight_core::Phase::Rayleigh),
        ("cornette_shanks(0)", airlight_core::Phase::CornetteShanks { g: 0.0 }),
        ("schlick(0.5)", airlight_core::Phase::Schlick { k: 0.5 }),
        ("schlick(-0.5)", airlight_core::Phase::Schlick { k: -0.5 }),
        ("schlick(0.9)", airlight_core::Phase::Schlick { k: 0.9 }),
        ("schlick(-0.9)", airlight_core::Phase::Schlick { k: -0.9 }),
    ];
    let mut g = Lcg(0x00c1_05ed);
    let mut rq = Vec::new();
    let mut names = Vec::new();
    for k in 0..std::env::var("AIRLIGHT_GPU_CLOSED_QUERIES")
        .map(|v| v.parse().unwrap())
        .unwrap_or(600)
    {
        let (name, phase) = phases[k % phases.len()];
        let dist = 10f64.powf(2.0 * g.next() - 1.0);
        let l = [dist * (2.0 * g.next() - 1.0), dist * (2.0 * g.next() - 1.0), dist];
        // a direction at angle theta from the light's: h/|l| = sin theta from 1e-3 to 1
        let to_l = unit(l);
        let perp = unit(cross(to_l, g.unit()));
        let sin_t = 10f64.powf(-3.0 * g.next());
        let cos_t = (1.0 - sin_t * sin_t).sqrt() * if g.next() < 0.8 { 1.0 } else { -1.0 };
        let d = axpy(sin_t, perp, [to_l[0] * cos_t, to_l[1] * cos_t, to_l[2] * cos_t]);
        let h = dist * sin_t;
        // H from 1e-3 to 100, the whole path's optical depth kept below 60
        let big_h = 10f64.powf(-3.0 + 5.0 * g.next());
        let sigma_t = (big_h / h).min(60.0 / (4.0 * dist));
        let sigma_s = sigma_t * (0.2 + 0.8 * g.next());
        let t_min = [0.0, dist * g.next(), dist * 2.0 * g.next()][(g.next() * 3.0) as usize % 3];
        let t_max = match (g.next() * 3.0) as usize {
            0 => f64::INFINITY,
            1 => t_min + dist * 10f64.powf(-4.0 + 3.0 * g.next()),
            _ => t_min + dist * 3.0 * g.next() + 1e-6,
        };
        let Ok(ray) = Ray::new([0.0; 3], d, t_min, t_max) else {
            continue;
        };
        let medium = MediumRgb::new([sigma_s; 3], [sigma_t; 3], phase).unwrap();
        let tolerance = [1e-3, Method::DEFAULT_TOLERANCE, 1e-6][k % 3];
        rq.push(EvalQuery {
            ray,
            medium,
            light: Light::point(l).unwrap(),
            intensity: [1.0; 3],
            tolerance,
            occluders: Vec::new(),
        });
        names.push(name);
    }
    for q in &rq {
        let v = airlight_gpu::eval::eval_variant(&q.medium.phase(), &q.light, SeriesParams::for_tolerance(q.tolerance));
        assert!(v.closed_form(), "{q:?}: not the closed form's variant");
    }
    let t0 = std::time::Instant::now();
    let out = ev.eval_batch(&gpu.device, &gpu.queue, &rq).unwrap();
    let dt = t0.elapsed();
    let mut all = Vec::new();
    let mut bad = Vec::new();
    for (name, _) in phases {
        let mut errs = Vec::new();
        for (i, (q, o)) in rq.iter().zip(&out).enumerate() {
            if names[i] != name {
                continue;
            }
            let want = airlight_rgb(&q.ray, &q.medium, &q.light, q.intensity, &Method::Reference).unwrap()[0];
            let got = o.as_ref().unwrap()[0] as f64;
            assert!(got.is_finite(), "closed form {i}: {got}");
            let e = common::rel_err_never_zero(got, want);
            if e > tol::EVAL_REL_MOST {
                bad.push(format!(
                    "closed form {i} ({name}): got {got:.6e} want {want:.6e} rel {e:.2e}: {q:?}"
                ));
            }
            errs.push(e);
        }
        let (med, max, _) = common::quantiles(errs.clone());
        println!(
            "  closed form, {name}: {} queries, median rel err {med:.2e}, max {max:.2e}",
            errs.len()
        );
        all.extend(errs);
    }
    println!(
        "GPU eval, {} closed-form queries against Method::Reference: {:.1} ms (compilation included)",
        all.len(),
        dt.as_secs_f64() * 1e3
    );
    for b in &bad {
        println!("  {b}");
    }
    assert!(
        bad.is_empty(),
        "{} closed-form queries beyond {:.0e}",
        bad.len(),
        tol::EVAL_REL_MOST
    );
}

/// Prints `head` with the median and the largest of `errs` (relative errors
/// of `what` queries, [`common::rel_err_never_zero`]) and the `bad` lines,
/// then asserts the random-query bounds: every error within
/// `tol::EVAL_REL_ALL`, a share `tol::EVAL_MOST_SHARE` within
/// `tol::EVAL_REL_MOST`.
fn assert_error_bounds(what: &str, head: &str, errs: &[f64], bad: &[String]) {
    let n = errs.len();
    let within = errs.iter().filter(|&&e| e <= tol::EVAL_REL_MOST).count();
    let (med, max, _) = common::quantiles(errs.to_vec());
    println!(
        "{head}, median rel err {med:.2e}, max {max:.2e}, {within}/{n} within {:.0e}",
        tol::EVAL_REL_MOST
    );
    for b in bad {
        println!("  {b}");
    }
    assert!(
        errs.iter().all(|&e| e <= tol::EVAL_REL_ALL),
        "a {what} query exceeds {:.0e}",
        tol::EVAL_REL_ALL
    );
    assert!(
        within as f64 >= tol::EVAL_MOST_SHARE * n as f64,
        "only {within}/{n} {what} queries within 1e-4"
    );
}

/// The random geometry both random query sets share: a light within 10 of
/// the origin, a ray from the origin (unbounded or up to 30 long), a grey
/// medium (sigma_t log-uniform in 1e-3 to 0.32, albedo 0.1 to 1) and a
/// spot axis either random or towards a point of the ray: (light position,
/// axis, ray, medium).
fn random_geometry(g: &mut Lcg, phase: airlight_core::Phase) -> ([f64; 3], [f64; 3], Ray, MediumRgb) {
    let l = [20.0 * g.next() - 10.0, 20.0 * g.next() - 10.0, 20.0 * g.next() - 10.0];
    let d = g.unit();
    let t_max = if g.next() < 0.5 {
        f64::INFINITY
    } else {
        30.0 * g.next() + 0.01
    };
    let ray = Ray::new([0.0; 3], d, 0.0, t_max).unwrap();
    let sigma_t = 10f64.powf(-3.0 + 2.5 * g.next());
    let sigma_s = sigma_t * (0.1 + 0.9 * g.next());
    let medium = MediumRgb::new([sigma_s; 3], [sigma_t; 3], phase).unwrap();
    let axis = if g.next() < 0.5 {
        g.unit()
    } else {
        // towards a point of the ray
        let t = 10.0 * g.next();
        let p = [d[0] * t - l[0], d[1] * t - l[1], d[2] * t - l[2]];
        let n = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        [p[0] / n, p[1] / n, p[2] / n]
    };
    (l, axis, ray, medium)
}

/// A random ray, light and medium; the phase and light kind of a random line
/// of the data (so that its variant is one of theirs), fresh geometry and
/// medium: origin within 10 of the light, optical depths 1e-3 to 3, bounded
/// and unbounded segments, spots aimed anywhere and at the ray.
fn random_query(g: &mut Lcg, data: &[EvalQuery]) -> EvalQuery {
    let base = &data[(g.next() * data.len() as f64) as usize % data.len()];
    let phase = base.medium.phase();
    let (l, axis, ray, medium) = random_geometry(g, phase);
    let light = match base.light.profile() {
        Profile::Uniform => Light::point(l).unwrap(),
        Profile::CosPower { .. } => Light::spot(
            l,
            axis,
            Profile::cos_power([1.0, 2.0, 3.0, 4.0, 8.0, 16.0][(g.next() * 6.0) as usize % 6]).unwrap(),
        )
        .unwrap(),
        Profile::Cone { .. } => {
            let outer = 1.0 + 60.0 * g.next();
            Light::spot(l, axis, Profile::cone(outer * g.next(), outer).unwrap()).unwrap()
        }
        p => panic!("the reference data has no {} light", p.name()),
    };
    EvalQuery {
        ray,
        medium,
        light,
        intensity: [1.0; 3],
        tolerance: base.tolerance,
        occluders: Vec::new(),
    }
}

/// A user's own pipeline around `api::library` (closed-form variant: an
/// isotropic RGB medium lit by point lights, cheap to compile on lavapipe;
/// the series variants go through the same `airlight_segment` in every
/// render test): per ray the sum over two lights from one origin, bounded
/// and unbounded segments, some starting away from the origin, against the
/// f64 core.
#[test]
fn user_shader_around_the_library_matches_the_core() {
    use airlight_gpu::api::{library, AirlightLight, AirlightMedium};
    use wgpu::util::DeviceExt;
    let Some(gpu) = airlight_gpu::gpu_or_skip("user_shader_around_the_library_matches_the_core") else {
        return;
    };
    let (device, queue) = (&gpu.device, &gpu.queue);
    let medium = MediumRgb::new([0.02, 0.05, 0.0], [0.03, 0.08, 0.01], airlight_core::Phase::Isotropic).unwrap();
    let lights = [
        (Light::point([1.0, 2.0, 4.0]).unwrap(), [40.0, 30.0, 20.0]),
        (Light::point([-2.0, 0.5, 12.0]).unwrap(), [5.0, 0.0, 9.0]),
    ];
    let origin = [0.25, -0.5, 1.0];
    let user = r#"
@group(0) @binding(0) var<storage, read> user_rays: array<vec4f>;
@group(0) @binding(1) var<storage, read> user_lights: array<AirlightLight>;
@group(0) @binding(2) var<storage, read> user_medium: AirlightMedium;
@group(0) @binding(3) var<storage, read_write> user_out: array<vec4f>;
@compute @workgroup_size(64)
fn user_main(@builtin(global_invocation_id) id: vec3u) {
    if (2u * id.x >= arrayLength(&user_rays)) {
        return;
    }
    // per ray: (direction, t_min), (t_max, -, -, -)
    let r = user_rays[2u * id.x];
    let t_max = user_rays[2u * id.x + 1u].x;
    var rgb = vec3f(0.0);
    for (var k = 0u; k < arrayLength(&user_lights); k++) {
        rgb = rgb + airlight_segment(r.xyz, r.w, t_max, user_lights[k], user_medium);
    }
    user_out[id.x] = vec4f(rgb, 0.0);
}
"#;
    let only: Vec<Light> = lights.iter().map(|(l, _)| *l).collect();
    let src = format!("{}\n{user}", library(&medium, &only, 1e-4).unwrap());
    let pipeline = airlight_gpu::device::pipeline(device, &src, "user_main", "user shader").unwrap();
    let mut g = Lcg(11);
    let rays: Vec<([f64; 3], f64, f64)> = (0..200)
        .map(|i| {
            let d = g.unit();
            // every fourth unbounded, every third starting away from the
            // origin (a lit piece of a shadowed segment); raw (unnormalised)
            // directions are fine
            let t1 = if i % 4 == 0 {
                f64::INFINITY
            } else {
                0.5 + 40.0 * g.next()
            };
            let t0 = if i % 3 == 0 {
                (0.7 * g.next() * t1.min(30.0)) as f32 as f64
            } else {
                0.0
            };
            ([2.0 * d[0], 2.0 * d[1], 2.0 * d[2]], t0, t1)
        })
        .collect();
    let data: Vec<[f32; 4]> = rays
        .iter()
        .flat_map(|(d, t0, t1)| {
            let t1 = if t1.is_finite() { *t1 as f32 } else { -1.0 };
            [[d[0] as f32, d[1] as f32, d[2] as f32, *t0 as f32], [t1, 0.0, 0.0, 0.0]]
        })
        .collect();
    let packed: Vec<AirlightLight> = lights
        .iter()
        .map(|(l, i)| AirlightLight::new(l, *i, origin).unwrap())
        .collect();
    let m = AirlightMedium::new(&medium);
    let init = |bytes: &[u8], usage| {
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: None,
            contents: bytes,
            usage,
        })
    };
    let size = (rays.len() * 16) as u64;
    let s = wgpu::BufferUsages::STORAGE;
    let bufs = [
        init(bytemuck::cast_slice(&data), s),
        init(bytemuck::cast_slice(&packed), s),
        init(bytemuck::bytes_of(&m), s),
        init(&vec![0u8; size as usize], s | wgpu::BufferUsages::COPY_SRC),
    ];
    let read = init(
        &vec![0u8; size as usize],
        wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
    );
    let entries: Vec<wgpu::BindGroupEntry> = bufs
        .iter()
        .enumerate()
        .map(|(i, b)| wgpu::BindGroupEntry {
            binding: i as u32,
            resource: b.as_entire_binding(),
        })
        .collect();
    let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout: &pipeline.get_bind_group_layout(0),
        entries: &entries,
    });
    let mut enc = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: None });
    {
        let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor::default());
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &bind, &[]);
        pass.dispatch_workgroups((rays.len() as u32).div_ceil(64), 1, 1);
    }
    enc.copy_buffer_to_buffer(&bufs[3], 0, &read, 0, size);
    queue.submit([enc.finish()]);
    read.slice(..).map_async(wgpu::MapMode::Read, |r| r.unwrap());
    device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
    let out: Vec<[f32; 4]> = bytemuck::cast_slice(&read.slice(..).get_mapped_range().unwrap()).to_vec();
    let method = Method::Auto { tolerance: 1e-10 };
    let mut worst = 0.0f64;
    for ((d, t0, t), got) in rays.iter().zip(&out) {
        let ray = Ray::new(origin, *d, *t0, *t).unwrap();
        let mut want = [0.0; 3];
        for (l, i) in &lights {
            let v = airlight_rgb(&ray, &medium, l, *i, &method).unwrap();
            // the contract's L_m arrives at p(t_min); airlight_segment's at
            // the origin, through e^{-sigma_t t_min} more fog
            let st = medium.sigma_t();
            (0..3).for_each(|c| want[c] += v[c] * (-st[c] * t0).exp());
        }
        for c in 0..3 {
            let g = got[c] as f64;
            if want[c] > 1e-30 {
                let e = (g - want[c]).abs() / want[c];
                worst = worst.max(e);
                assert!(
                    e <= 1e-3 && g != 0.0,
                    "ray {d:?} t {t} channel {c}: got {g:e} want {:e}",
                    want[c]
                );
            } else {
                assert!(g.abs() <= 1e-30, "channel {c} has no light: got {g:e}");
            }
        }
    }
    eprintln!("user shader: {} rays, worst relative error {worst:.2e}", rays.len());
}

/// Occluded queries (volumetric shadows), in variants the data compiled:
///
/// 1. `tests/data/shadowed_airlight.jsonl` (mpmath; spheres, boxes,
///    triangle lists, planes and mixes; isotropic and HG point lights):
///    every line within `tol::EVAL_REL_MOST` of the reference.
/// 2. Random queries (`random_query`'s rays, media and lights, a third of
///    them with an RGB medium, half with `t_min > 0`) shadowed by a sphere,
///    a rotated and scaled box, a triangle, a plane, a closed octahedral
///    mesh of eight triangles, or a mix, placed across the line from a
///    point of the segment to the light (so it shadows that point); and
///    wholly shadowed ones (a sphere or a box around the light, a plane
///    parallel to the ray between it and the light): every channel against
///    the CPU backend's `airlight_occluded` with `Method::Reference`, every
///    channel within `tol::EVAL_REL_MOST` (never 0 where the CPU is not);
///    the wholly shadowed ones exactly 0 on both; a third of each partial
///    kind strictly between 0 and the unshadowed value on the CPU (the
///    shadow matters), and some queries with several lit pieces.
/// 3. An occluder that hides nothing: the same answer as without it, bit
///    for bit.
fn occluded_queries_match_mpmath_and_the_cpu(
    ev: &mut airlight_gpu::Evaluator,
    gpu: &airlight_gpu::Gpu,
    data: &[EvalQuery],
    variants: &std::collections::BTreeSet<airlight_gpu::shader::Variant>,
) {
    let variant = |q: &EvalQuery| {
        airlight_gpu::eval::eval_variant(&q.medium.phase(), &q.light, SeriesParams::for_tolerance(q.tolerance))
    };
    // 1. the mpmath reference
    let text = std::fs::read_to_string(common::data("shadowed_airlight.jsonl")).unwrap();
    let lines: Vec<serde_json::Value> = text.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    let qs: Vec<EvalQuery> = lines
        .iter()
        .map(|l| EvalQuery {
            occluders: common::occluders(l),
            ..common::query(l)
        })
        .collect();
    assert!(
        qs.iter().all(|q| variants.contains(&variant(q))),
        "a shadowed line needs a new variant"
    );
    let out = ev.eval_batch(&gpu.device, &gpu.queue, &qs).unwrap();
    let mut worst: f64 = 0.0;
    for (i, (l, o)) in lines.iter().zip(&out).enumerate() {
        let want: f64 = l["ref"].as_str().unwrap().parse().unwrap();
        let open: f64 = l["unshadowed"].as_str().unwrap().parse().unwrap();
        let got = o.as_ref().unwrap()[0] as f64;
        let e = (got - want).abs() / want;
        assert!(
            e <= tol::EVAL_REL_MOST,
            "shadowed line {} ({}): got {got:.8e} want {want:.8e} rel {e:.2e}",
            i + 1,
            l["category"]
        );
        // the shadow matters at this accuracy
        assert!((open - want) / want > 10.0 * tol::EVAL_REL_MOST, "line {}", i + 1);
        worst = worst.max(e);
    }
    println!(
        "GPU eval, {} shadowed lines against mpmath: max rel err {worst:.2e}",
        lines.len()
    );

    // 2. random occluded queries against the CPU backend
    const KINDS: [&str; 9] = [
        "sphere",
        "box",
        "triangle",
        "plane",
        "mesh",
        "mix",
        "full_sphere",
        "full_box",
        "full_plane",
    ];
    const PER_KIND: usize = 30;
    let mut g = Lcg(0x5_4ad_0e5);
    let mut rq: Vec<(&str, EvalQuery)> = Vec::new();
    for kind in KINDS {
        let mut n = 0;
        while n < PER_KIND {
            let base = random_query(&mut g, data);
            if let Some(q) = occluded_query(&mut g, base, kind) {
                assert!(variants.contains(&variant(&q)));
                rq.push((kind, q));
                n += 1;
            }
        }
    }
    let batch: Vec<EvalQuery> = rq.iter().map(|(_, q)| q.clone()).collect();
    let t0 = std::time::Instant::now();
    let out = ev.eval_batch(&gpu.device, &gpu.queue, &batch).unwrap();
    let dt = t0.elapsed();
    let mut errs = Vec::new();
    let mut bad = Vec::new();
    let mut partial = std::collections::BTreeMap::<&str, usize>::new();
    let (mut pieces, mut several) = (0, 0);
    for (i, ((kind, q), o)) in rq.iter().zip(&out).enumerate() {
        let got = o.as_ref().unwrap_or_else(|e| panic!("occluded {i} ({kind}): {e}"));
        let open = airlight_rgb(&q.ray, &q.medium, &q.light, q.intensity, &Method::Reference).unwrap();
        let r = &q.ray;
        let n = airlight_core::scene::shadow::lit_intervals(
            q.light.position(),
            r.origin(),
            r.direction(),
            r.t_min(),
            r.t_max(),
            &q.occluders,
        )
        .len();
        pieces += n;
        several += (n > 1) as usize;
        for c in 0..3 {
            let want = airlight_occluded(&q.ray, &q.medium.channel(c), &q.light, &q.occluders, &Method::Reference)
                .unwrap()
                .value
                * q.intensity[c];
            let got = got[c] as f64;
            assert!(got.is_finite(), "occluded {i} ({kind}): {got}");
            if kind.starts_with("full") {
                assert_eq!(want, 0.0, "occluded {i} ({kind}): the CPU answers {want:e}: {q:?}");
                assert_eq!(got, 0.0, "occluded {i} ({kind}): the GPU answers {got:e}: {q:?}");
                continue;
            }
            if c == 0 && want > tol::EVAL_FLOOR && want < (1.0 - 1e-3) * open[0] {
                *partial.entry(kind).or_default() += 1;
            }
            let e = common::rel_err_never_zero(got, want);
            if e > tol::EVAL_REL_MOST {
                bad.push(format!(
                    "occluded {i} ({kind}) channel {c}: got {got:.6e} want {want:.6e} rel {e:.2e}: {q:?}"
                ));
            }
            errs.push(e);
        }
    }
    let (med, max, n) = common::quantiles(errs.clone());
    println!(
        "GPU eval, {} occluded queries ({pieces} lit pieces, {several} queries of several; partially shadowed per kind {partial:?}) against the CPU's airlight_occluded (Method::Reference): {:.1} ms, {n} channels, median rel err {med:.2e}, max {max:.2e}",
        rq.len(),
        dt.as_secs_f64() * 1e3
    );
    for b in &bad {
        println!("  {b}");
    }
    assert!(
        bad.is_empty(),
        "{} occluded channels beyond {:.0e}",
        bad.len(),
        tol::EVAL_REL_MOST
    );
    // the draws exercise what they are meant to (a third: margin for the
    // spots whose cone misses the shadow and the planes that hide it all)
    for kind in &KINDS[..6] {
        let p = partial.get(kind).copied().unwrap_or(0);
        assert!(
            p >= PER_KIND / 3,
            "only {p}/{PER_KIND} {kind} queries are partially shadowed"
        );
    }
    assert!(several >= PER_KIND, "only {several} queries have several lit pieces");

    // 3. an occluder that hides nothing (a ball beyond the light, on the
    // side away from the ray) changes nothing, bit for bit: one piece,
    // `[t_min, t_max]`, the same job
    let mut pairs = Vec::new();
    while pairs.len() < 2 * PER_KIND {
        let q = random_query(&mut g, data);
        let (l, o, d) = (q.light.position(), q.ray.origin(), q.ray.direction());
        let away = sub(l, axpy(dot(sub(l, o), d), d, o));
        if dot(away, away) < 1e-4 {
            continue;
        }
        let r = 0.5 + g.next();
        let hidden = EvalQuery {
            occluders: vec![Occluder::Sphere {
                center: axpy(1.5 * r, unit(away), l),
                radius: r,
            }],
            ..q.clone()
        };
        pairs.push(q);
        pairs.push(hidden);
    }
    let out = ev.eval_batch(&gpu.device, &gpu.queue, &pairs).unwrap();
    for (k, pair) in out.chunks(2).enumerate() {
        assert_eq!(
            pair[0].as_ref().unwrap(),
            pair[1].as_ref().unwrap(),
            "pair {k}: {:?}",
            pairs[2 * k + 1]
        );
    }
}

fn axpy(s: f64, x: [f64; 3], y: [f64; 3]) -> [f64; 3] {
    [y[0] + s * x[0], y[1] + s * x[1], y[2] + s * x[2]]
}
fn unit(a: [f64; 3]) -> [f64; 3] {
    let n = dot(a, a).sqrt();
    [a[0] / n, a[1] / n, a[2] / n]
}

/// `base` (a ray from `random_query`) shadowed as `kind` says (see
/// `occluded_queries_match_mpmath_and_the_cpu`); `None` where the draw does
/// not fit the kind (the light within 1e-2 of the ray's line).
fn occluded_query(g: &mut Lcg, base: EvalQuery, kind: &str) -> Option<EvalQuery> {
    let r = base.ray;
    let d = r.direction();
    // half with t_min > 0
    let t_min = if g.next() < 0.5 { 0.0 } else { 5.0 * g.next() };
    let t_max = if r.t_max().is_finite() {
        t_min + r.t_max()
    } else {
        f64::INFINITY
    };
    let ray = Ray::new(r.origin(), d, t_min, t_max).unwrap();
    // a third with an RGB medium (the same albedo, other extinctions)
    let medium = if g.next() < 1.0 / 3.0 {
        let (s, t) = (base.medium.sigma_s()[0], base.medium.sigma_t()[0]);
        let k = [1.0, 0.4 + 1.2 * g.next(), 0.4 + 1.2 * g.next()];
        MediumRgb::new(
            [s * k[0], s * k[1], s * k[2]],
            [t * k[0], t * k[1], t * k[2]],
            base.medium.phase(),
        )
        .unwrap()
    } else {
        base.medium
    };
    let l = base.light.position();
    let o = ray.origin();
    let foot = axpy(dot(sub(l, o), d), d, o);
    let h = dot(sub(foot, l), sub(foot, l)).sqrt();
    if h < 1e-2 {
        return None;
    }
    // a point of the segment, a point of the line from it to the light, and
    // the size of an occluder there (a fraction of its distance to the light)
    let across = |g: &mut Lcg| {
        let t = t_min + (t_max.min(t_min + 15.0) - t_min) * g.next();
        let p = ray.at(t);
        let s = 0.3 + 0.5 * g.next();
        let c = axpy(s, sub(p, l), l);
        let size = s * dot(sub(p, l), sub(p, l)).sqrt() * (0.02 + 0.2 * g.next());
        (c, size)
    };
    let ball = |c, size| Occluder::Sphere {
        center: c,
        radius: size,
    };
    let cube = |g: &mut Lcg, c: [f64; 3], size: f64| Occluder::Box {
        min: [-size, -0.5 * size, -0.8 * size],
        max: [size, 0.5 * size, 0.8 * size],
        transform: Transform::new(c, 360.0 * g.next(), [1.0, 0.5 + g.next(), 1.0]).unwrap(),
    };
    // an equilateral triangle about c in a random plane (c inside it)
    let triangle = |g: &mut Lcg, c: [f64; 3], size: f64| {
        let a = unit(cross(g.unit(), g.unit()));
        let b = cross(unit(sub(c, l)), a);
        let b = if dot(b, b) > 1e-6 {
            unit(b)
        } else {
            unit(cross(a, g.unit()))
        };
        let k = 3f64.sqrt() / 2.0;
        Occluder::Triangle([
            axpy(2.0 * size, a, c),
            axpy(-size, a, axpy(2.0 * k * size, b, c)),
            axpy(-size, a, axpy(-2.0 * k * size, b, c)),
        ])
    };
    let occluders = match kind {
        "sphere" => {
            let (c, size) = across(g);
            vec![ball(c, size)]
        }
        "box" => {
            let (c, size) = across(g);
            vec![cube(g, c, size)]
        }
        "triangle" => {
            let (c, size) = across(g);
            vec![triangle(g, c, size)]
        }
        "plane" => {
            let (c, _) = across(g);
            vec![Occluder::Plane {
                point: c,
                normal: g.unit(),
            }]
        }
        "mesh" => {
            // a closed octahedron: eight triangles over its six vertices
            let (c, size) = across(g);
            let v = |i: usize, sgn: f64| {
                let mut e = [0.0; 3];
                e[i] = sgn * 1.5 * size;
                axpy(1.0, e, c)
            };
            let mut tris = Vec::new();
            for sx in [-1.0, 1.0] {
                for sy in [-1.0, 1.0] {
                    for sz in [-1.0, 1.0] {
                        tris.push(Occluder::Triangle([v(0, sx), v(1, sy), v(2, sz)]));
                    }
                }
            }
            tris
        }
        "mix" => {
            let (c1, s1) = across(g);
            let (c2, s2) = across(g);
            let (c3, s3) = across(g);
            vec![ball(c1, s1), cube(g, c2, s2), triangle(g, c3, s3)]
        }
        // the segment is at least h from the light
        "full_sphere" => vec![ball(l, 0.5 * h)],
        "full_box" => vec![cube(g, l, 0.3 * h)],
        // parallel to the ray, halfway between it and the light
        "full_plane" => vec![Occluder::Plane {
            point: axpy(0.5, sub(foot, l), l),
            normal: sub(foot, l),
        }],
        k => panic!("no kind {k}"),
    };
    Some(EvalQuery {
        ray,
        medium,
        occluders,
        ..base
    })
}
