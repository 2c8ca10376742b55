//! The ray-light frame computed on the device in f32 (frame.wgsl) against
//! the host's f64 frame (`eval::job_of` on airlight-core's `Geometry`) at the
//! same f32 inputs, over random rays and lights, grazing ones (h / |l - o|
//! down to 1e-7) included; and its air-light (isotropic closed form) against
//! airlight-core's `Method::Reference`. The bounds are frame.wgsl's:
//! h (hence H) to 2 eps + 4 eps |l - o| / h; v at a segment end to that plus
//! 4 eps + eps (3 |l - o| + |t|) / r(t) (r: the end's distance to the light);
//! each with a factor 2 of margin and half an eps for the host's f32 rounding.

mod common;

use airlight_core::frame::Geometry;
use airlight_core::{airlight, Light, Medium, Method, Phase, Profile, Ray};
use airlight_gpu::device::{groups_for, pipeline, run_compute};
use airlight_gpu::frame::{frame_source_isotropic, FrameIn, FrameOut};
use airlight_gpu::shader::{profile_params, SeriesParams};
use common::Lcg;

const EPS: f64 = 5.960464477539063e-8; // 2^-24

fn r32(v: [f64; 3]) -> [f64; 3] {
    [v[0] as f32 as f64, v[1] as f32 as f64, v[2] as f32 as f64]
}

struct Case {
    fin: FrameIn,
    ray: Ray,
    light: Light,
    medium: Medium,
}

fn cases() -> Vec<Case> {
    let mut g = Lcg(0x5eed_f4a3e);
    let mut out = Vec::new();
    for i in 0..400 {
        // the light at distance dist along a direction, the ray passing at h = dist * rel
        let d = r32(g.unit());
        let dist = 10f64.powf(-1.0 + 3.0 * g.next());
        let rel = if i % 2 == 0 {
            10f64.powf(-7.0 * g.next())
        } else {
            g.next()
        };
        let side = g.unit();
        // the perpendicular offset: side minus its component along d
        let sd = side[0] * d[0] + side[1] * d[1] + side[2] * d[2];
        let perp = [side[0] - sd * d[0], side[1] - sd * d[1], side[2] - sd * d[2]];
        let pn = (perp[0] * perp[0] + perp[1] * perp[1] + perp[2] * perp[2]).sqrt();
        let along = dist * (2.0 * g.next() - 0.5);
        let q = r32([
            along * d[0] + dist * rel * perp[0] / pn,
            along * d[1] + dist * rel * perp[1] / pn,
            along * d[2] + dist * rel * perp[2] / pn,
        ]);
        let t_min = if i % 3 == 0 {
            0.0
        } else {
            (dist * g.next()) as f32 as f64
        };
        let t_max = match i % 4 {
            0 => f64::INFINITY,
            1 => (t_min + 0.01 * dist) as f32 as f64,
            _ => (t_min + 3.0 * dist * g.next() + 1e-3) as f32 as f64,
        };
        let sigma_t = 10f64.powf(-3.0 + 2.5 * g.next()) as f32 as f64;
        let sigma_s = (sigma_t * g.next()) as f32 as f64;
        let ray = Ray::new([0.0; 3], d, t_min, t_max).unwrap();
        let medium = Medium::new(sigma_s, sigma_t, Phase::Isotropic).unwrap();
        let (light, axis) = if i % 5 == 4 {
            let a = r32(g.unit());
            let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
            let a = [a[0] / n, a[1] / n, a[2] / n];
            (Light::spot(q, a, Profile::cone(2.0, 30.0).unwrap()).unwrap(), a)
        } else {
            (Light::point(q).unwrap(), [0.0, 0.0, 1.0])
        };
        let (kind, prof) = profile_params(&light.profile());
        let fin = FrameIn {
            q: [q[0] as f32, q[1] as f32, q[2] as f32, t_min as f32],
            d: [
                d[0] as f32,
                d[1] as f32,
                d[2] as f32,
                if t_max.is_finite() { t_max as f32 } else { -1.0 },
            ],
            axis: [axis[0] as f32, axis[1] as f32, axis[2] as f32, kind as f32],
            medium: [sigma_s as f32, sigma_t as f32, 0.0, 0.0],
            prof,
            phase: [0.0; 4],
        };
        out.push(Case {
            fin,
            ray,
            light,
            medium,
        });
    }
    out
}

#[test]
fn device_frame_matches_the_f64_frame() {
    let Some(gpu) = airlight_gpu::gpu_or_skip("device_frame_matches_the_f64_frame") else {
        return;
    };
    let cases = cases();
    let src = frame_source_isotropic(SeriesParams::for_tolerance(1e-6)).unwrap();
    let p = pipeline(&gpu.device, &src, "frame_main", "frame test").unwrap();
    let ins: Vec<FrameIn> = cases.iter().map(|c| c.fin).collect();
    let bytes = run_compute(
        &gpu.device,
        &gpu.queue,
        &p,
        &[bytemuck::cast_slice(&ins)],
        None,
        (ins.len() * std::mem::size_of::<FrameOut>()) as u64,
        groups_for(ins.len()),
    )
    .unwrap();
    let outs: &[FrameOut] = bytemuck::cast_slice(&bytes);
    let mut bad = Vec::new();
    let (mut worst_v, mut worst_h, mut worst_val, mut n_val) = (0.0f64, 0.0f64, 0.0f64, 0);
    let mut worst_val_wide = 0.0f64;
    // the host's job is rounded to f32 too: half an eps more on each field
    let rel = |a: f32, b: f32| ((a as f64) - (b as f64)).abs() / (b as f64).abs().max(1e-300);
    let rel64 = |a: f32, b: f64| ((a as f64) - b).abs() / b.abs().max(1e-300);
    for (i, (c, o)) in cases.iter().zip(outs).enumerate() {
        let Geometry::Frame(f) = Geometry::new(&c.ray, &c.medium, &c.light).unwrap() else {
            bad.push(format!("case {i}: no host frame"));
            continue;
        };
        let want = airlight_gpu::eval::job_of(&f, &c.light);
        let got = o.job;
        let qn = (f.x_h * f.x_h + f.h * f.h).sqrt();
        let r_lo = f.h.hypot(f.t_min - f.x_h);
        let bound_h = 2.0 * (2.5 * EPS + 4.0 * EPS * qn / f.h);
        let eh = rel(got.geo0[2], want.geo0[2]);
        worst_h = worst_h.max(eh / bound_h);
        if eh > bound_h {
            bad.push(format!(
                "case {i}: H {} vs {} ({eh:.1e}, h/|q| {:.1e})",
                got.geo0[2],
                want.geo0[2],
                f.h / qn
            ));
        }
        let bound_lo = bound_h + 2.0 * (4.5 * EPS + EPS * (3.0 * qn + f.t_min.abs()) / r_lo);
        let ev = rel(got.geo0[0], want.geo0[0]);
        worst_v = worst_v.max(ev / bound_lo);
        if ev > bound_lo {
            bad.push(format!(
                "case {i}: v_lo {} vs {} ({ev:.1e} > {bound_lo:.1e})",
                got.geo0[0], want.geo0[0]
            ));
        }
        let mut bound_hi = 0.0;
        if f.t_max.is_finite() && want.geo0[1] > 0.0 {
            let r_hi = f.h.hypot(f.t_max - f.x_h);
            bound_hi = bound_h + 2.0 * (4.5 * EPS + EPS * (3.0 * qn + f.t_max.abs()) / r_hi);
            let e = rel(got.geo0[1], want.geo0[1]);
            worst_v = worst_v.max(e / bound_hi);
            if e > bound_hi {
                bad.push(format!(
                    "case {i}: v_hi {} vs {} ({e:.1e} > {bound_hi:.1e})",
                    got.geo0[1], want.geo0[1]
                ));
            }
            let b = bound_lo + bound_hi + 8.0 * EPS;
            let e = rel(got.geo3[1], want.geo3[1]);
            if e > b {
                bad.push(format!(
                    "case {i}: dv {} vs {} ({e:.1e} > {b:.1e})",
                    got.geo3[1], want.geo3[1]
                ));
            }
        }
        if (got.geo1[0] as f64 - want.geo1[0] as f64).abs() > bound_h + 8.0 * EPS * (1.0 + want.geo1[0].abs() as f64) {
            bad.push(format!("case {i}: ln_pre {} vs {}", got.geo1[0], want.geo1[0]));
        }
        if c.fin.axis[3] != 0.0 {
            // d_el = d . a to a few eps; d_c = e2 . a, e2 along c, whose
            // direction carries h's relative error
            if ((got.geo1[1] as f64) - (want.geo1[1] as f64)).abs() > 8.0 * EPS {
                bad.push(format!("case {i}: d_el {} vs {}", got.geo1[1], want.geo1[1]));
            }
            if ((got.geo1[2] as f64) - (want.geo1[2] as f64)).abs() > 8.0 * EPS + bound_h {
                bad.push(format!("case {i}: d_c {} vs {}", got.geo1[2], want.geo1[2]));
            }
        }
        // the air-light of the device frame (point lights: the closed form)
        if c.fin.axis[3] == 0.0 {
            let r = airlight(&c.ray, &c.medium, &c.light, &Method::Reference).unwrap().value;
            if r > 1e-30 {
                let e = rel64(o.value[0], r);
                // the closed form's own f32 error (docs/gpu.md: ~1e-6) plus h's and the ends' v
                let allowed = 1e-5 + bound_h + 2.0 * (bound_lo + bound_hi);
                worst_val = worst_val.max(e);
                if f.h >= 1e-3 * qn {
                    worst_val_wide = worst_val_wide.max(e);
                }
                n_val += 1;
                if e > allowed {
                    bad.push(format!("case {i}: air-light {} vs {r:e} ({e:.1e})", o.value[0]));
                }
            }
        }
    }
    println!(
        "device frame, {} cases on {}: H worst {:.2} of its bound, v worst {:.2} of its bound; \
         air-light of {} point-light cases worst rel err {:.1e} ({:.1e} where h >= 1e-3 |l - o|)",
        cases.len(),
        gpu.adapter_name,
        worst_h,
        worst_v,
        n_val,
        worst_val,
        worst_val_wide
    );
    assert!(bad.is_empty(), "{} off:\n{}", bad.len(), bad.join("\n"));
}
