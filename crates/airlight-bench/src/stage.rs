//! Whole images: the concert stage (`examples/stage.toml`) rendered with
//! each evaluator through the core's per-pixel function
//! ([`airlight_core::scene::Scene::pixel`]), against a `reference` render.
//!
//! The scene file is read by airlight-scene, the CLI's loader; the air-light
//! part of each pixel (`Sample::airlight`) is what is compared, so the
//! surface shading, identical for every method, does not dilute the error.

use std::path::Path;
use std::time::Instant;

use airlight_core::scene::Scene;
use airlight_core::Method;

/// One render's outcome.
#[derive(Clone, Debug)]
pub struct ImageStats {
    pub family: String,
    pub param: String,
    pub seconds: f64,
    /// `sqrt(sum (A - A_ref)^2 / sum A_ref^2)` over all pixels and channels.
    pub rel_rmse: f64,
    /// The largest per-pixel relative error where the reference exceeds 1e-3 of the mean.
    pub max_rel: f64,
}

/// The scene file at `path` (through airlight-scene, as the CLI reads it),
/// at `width` x `height`, one sample per pixel, rendered with `method`.
pub fn load(path: &Path, width: u32, height: u32, method: Method) -> Result<Scene, String> {
    let o = airlight_scene::Overrides {
        width: Some(width),
        height: Some(height),
        samples_per_pixel: Some(1),
        ..Default::default()
    };
    let mut scene = airlight_scene::load_with(Some(path), &o).map_err(|e| e.to_string())?;
    method.validate().map_err(|e| e.to_string())?;
    scene.settings.method = method;
    // The benchmarks time the unshadowed air-light (the figures in docs/bench).
    scene.settings.volumetric_shadows = false;
    // the lights prepared for the method just set (once per scene, not per ray)
    scene.prepare();
    Ok(scene)
}

/// Renders the air-light image (RGB per pixel, row-major) on this thread; seconds taken.
pub fn render(scene: &Scene) -> Result<(Vec<[f64; 3]>, f64), String> {
    let (w, h) = (scene.camera.width(), scene.camera.height());
    let mut out = Vec::with_capacity((w * h) as usize);
    let t = Instant::now();
    for j in 0..h {
        for i in 0..w {
            let s = scene.pixel(i, j).map_err(|e| format!("pixel ({i}, {j}): {e}"))?;
            out.push(s.airlight);
        }
    }
    Ok((out, t.elapsed().as_secs_f64()))
}

/// Relative RMSE and max relative error (pixels above 1e-3 of the mean) of `img` against `reference`.
pub fn compare(img: &[[f64; 3]], reference: &[[f64; 3]]) -> (f64, f64) {
    let (mut num, mut den, mut sum) = (0.0, 0.0, 0.0);
    for (a, r) in img.iter().zip(reference) {
        for c in 0..3 {
            num += (a[c] - r[c]) * (a[c] - r[c]);
            den += r[c] * r[c];
            sum += r[c];
        }
    }
    let floor = 1e-3 * sum / (3.0 * reference.len() as f64);
    let mut max_rel: f64 = 0.0;
    for (a, r) in img.iter().zip(reference) {
        for c in 0..3 {
            if r[c] > floor {
                max_rel = max_rel.max(((a[c] - r[c]) / r[c]).abs());
            }
        }
    }
    ((num / den.max(f64::MIN_POSITIVE)).sqrt(), max_rel)
}

/// The methods of the image sweep: (family, parameter label, method).
pub fn image_sweep(quick: bool) -> Vec<(&'static str, String, Method)> {
    use airlight_core::Expansion::Midpoint;
    let mut v: Vec<(&'static str, String, Method)> = Vec::new();
    let tols: &[f64] = if quick {
        &[1e-3, 1e-6]
    } else {
        &[1e-2, 1e-3, 1e-4, 1e-6]
    };
    for &t in tols {
        v.push(("auto", format!("tol {t:.0e}"), Method::Auto { tolerance: t }));
    }
    // on the stage (spots only) auto is adaptive: one point for the record
    v.push((
        "adaptive",
        "tol 1e-4".into(),
        Method::Adaptive {
            tolerance: 1e-4,
            terms: 0,
        },
    ));
    let terms: &[usize] = if quick { &[8] } else { &[8, 16] };
    for &n in terms {
        v.push((
            "dual",
            format!("terms {n}"),
            Method::Dual {
                terms: n,
                expansion: Midpoint,
            },
        ));
    }
    let nodes: &[usize] = if quick { &[8, 32] } else { &[4, 8, 16, 32, 64] };
    for &n in nodes {
        v.push((
            "gauss_legendre",
            format!("nodes {n}"),
            Method::GaussLegendre { nodes: n },
        ));
    }
    let steps: &[usize] = if quick { &[64] } else { &[16, 64, 256] };
    for &n in steps {
        v.push(("ray_march", format!("steps {n}"), Method::RayMarch { steps: n }));
    }
    let samples: &[usize] = if quick { &[64] } else { &[16, 64] };
    for &n in samples {
        v.push((
            "equiangular",
            format!("samples {n}"),
            Method::Equiangular { samples: n, seed: 1 },
        ));
    }
    v
}
