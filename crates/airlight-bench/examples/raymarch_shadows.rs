//! Volumetric shadows by ray marching with a shadow ray per step, against the
//! exact lit intervals, at equal image error (issue 11).
//!
//! For one scene file at `width` x `height`, one sample per pixel (the pixel
//! centre), one thread, volumetric shadows on:
//!
//! * the truth: our renderer with `auto` at tolerance `1e-8` (lit intervals
//!   in closed form, each integrated to 1e-8);
//! * ours with `auto` at the tolerances 1e-2, 1e-3 and 1e-4;
//! * a ray marcher with `N` steps per camera ray, `N` doubling from 16: the
//!   midpoint rule along `t` on `[0, t_end]` of the integrand of
//!   conventions.md section 6 for every light,
//!   `sigma_s e^{-sigma_t (t + r)} I profile(cos_l) phase(mu) / r^2 * V`,
//!   where `V` is a shadow ray from the sample point to the light through the
//!   scene's own intersection code (`Scene::occluded`: planes, spheres, the
//!   triangles' BVH), cast only where the profile is non-zero. `t_end` is the
//!   surface hit, or `40 / min(sigma_t)` for a ray that hits nothing (where
//!   `e^{-40}` of the attenuation remains). Deterministic (midpoints, no
//!   jitter). Error: `O(dt)` at every shadow and cone boundary the ray crosses.
//!
//! Only the air-light part of each pixel is compared (surfaces are identical
//! for both: one shadow ray each), by the bench's relative RMSE and max
//! relative error (`airlight_bench::stage::compare`) and the relative L1
//! `sum |A - A_ref| / sum A_ref` over pixels and channels. Marching stops at
//! the first `N` whose relative RMSE is at most that of ours at 1e-3, or at
//! `max_steps`.
//!
//! `cargo run --release -p airlight-bench --example raymarch_shadows -- [SCENE.toml width height max_steps]`
//! (defaults: examples/stage.toml 240 135 16384)

use std::path::{Path, PathBuf};
use std::time::Instant;

use airlight_bench::stage;
use airlight_core::scene::{sample_offset, Scene};
use airlight_core::Method;

/// Relative L1 of the air-light images.
fn rel_l1(img: &[[f64; 3]], reference: &[[f64; 3]]) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for (a, r) in img.iter().zip(reference) {
        for c in 0..3 {
            num += (a[c] - r[c]).abs();
            den += r[c].abs();
        }
    }
    num / den.max(f64::MIN_POSITIVE)
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The ray-marched air-light of the camera ray through the centre of pixel (i, j).
fn march_pixel(scene: &Scene, i: u32, j: u32, steps: usize, t_far: f64) -> [f64; 3] {
    let (sx, sy) = sample_offset(0, 1);
    let d = scene.camera.direction(i, j, sx, sy);
    let o = scene.camera.position();
    let t_end = scene.intersect(o, d, 0.0, f64::INFINITY).map_or(t_far, |h| h.t);
    let sigma_s = scene.medium.sigma_s();
    let sigma_t = scene.medium.sigma_t();
    let phase = scene.medium.phase();
    let dt = t_end / steps as f64;
    let mut acc = [0.0; 3];
    for k in 0..steps {
        let t = (k as f64 + 0.5) * dt;
        let p = [o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]];
        for (light, intensity) in &scene.lights {
            let profile = light.profile_towards(p);
            if profile == 0.0 {
                continue;
            }
            let l = light.position();
            let w = [l[0] - p[0], l[1] - p[1], l[2] - p[2]];
            let r = dot(w, w).sqrt();
            if r == 0.0 {
                continue;
            }
            let wl = [w[0] / r, w[1] / r, w[2] / r];
            // the same relative end offsets as the surface shadow rays
            let eps = 1e-7 * (1.0 + p[0].abs().max(p[1].abs()).max(p[2].abs()));
            if scene.occluded(p, wl, eps, r - eps) {
                continue;
            }
            // mu = (p - l) . (-d) / r = w . d / r
            let g = profile * phase.eval(dot(w, d) / r) / (r * r);
            for c in 0..3 {
                acc[c] += sigma_s[c] * (-sigma_t[c] * (t + r)).exp() * intensity[c] * g;
            }
        }
    }
    [acc[0] * dt, acc[1] * dt, acc[2] * dt]
}

fn march(scene: &Scene, steps: usize, t_far: f64) -> (Vec<[f64; 3]>, f64) {
    let (w, h) = (scene.camera.width(), scene.camera.height());
    let mut out = Vec::with_capacity((w * h) as usize);
    let t0 = Instant::now();
    for j in 0..h {
        for i in 0..w {
            out.push(march_pixel(scene, i, j, steps, t_far));
        }
    }
    (out, t0.elapsed().as_secs_f64())
}

/// The scene with volumetric shadows on (`stage::load` turns them off for the evaluator benchmarks).
fn shadowed(path: &Path, w: u32, h: u32, method: Method) -> Scene {
    let mut s = stage::load(path, w, h, method).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    s.settings.volumetric_shadows = true;
    s
}

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let path = a
        .first()
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/stage.toml"));
    let num = |k: usize, d: usize| a.get(k).map(|s| s.parse().expect("a whole number")).unwrap_or(d);
    let (w, h, max_steps) = (num(1, 240) as u32, num(2, 135) as u32, num(3, 16384));

    let truth_scene = shadowed(&path, w, h, Method::Auto { tolerance: 1e-8 });
    let (truth, t_truth) = stage::render(&truth_scene).unwrap();
    let min_sigma_t = truth_scene
        .medium
        .sigma_t()
        .iter()
        .cloned()
        .fold(f64::INFINITY, f64::min);
    let t_far = 40.0 / min_sigma_t;
    println!(
        "{} {w}x{h}, 1 spp, one thread, volumetric shadows on; truth: auto 1e-8 ({t_truth:.2} s)",
        path.display()
    );
    println!();
    println!("| method | steps | time | rel. RMSE | rel. L1 | max rel. |");
    println!("|---|---|---|---|---|---|");
    let mut target = 0.0;
    for tol in [1e-2, 1e-3, 1e-4] {
        let scene = shadowed(&path, w, h, Method::Auto { tolerance: tol });
        let (img, secs) = stage::render(&scene).unwrap();
        let (rmse, max_rel) = stage::compare(&img, &truth);
        if tol == 1e-3 {
            target = rmse;
        }
        println!(
            "| ours, auto {tol:.0e} | exact lit intervals | {secs:.2} s | {rmse:.2e} | {:.2e} | {max_rel:.2e} |",
            rel_l1(&img, &truth)
        );
    }
    let mut steps = 16;
    while steps <= max_steps {
        let (img, secs) = march(&truth_scene, steps, t_far);
        let (rmse, max_rel) = stage::compare(&img, &truth);
        println!(
            "| ray march + shadow ray per step | {steps} | {secs:.2} s | {rmse:.2e} | {:.2e} | {max_rel:.2e} |",
            rel_l1(&img, &truth)
        );
        if rmse <= target {
            break;
        }
        steps *= 2;
    }
    if steps > max_steps {
        println!();
        println!("(ray marching did not reach ours at 1e-3, rel. RMSE {target:.2e}, within {max_steps} steps)");
    }
}
