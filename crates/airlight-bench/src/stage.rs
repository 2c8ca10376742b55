//! Whole images: the concert stage (`examples/stage.toml`) rendered with
//! each evaluator through the core's per-pixel function
//! ([`airlight_core::scene::Scene::pixel`]), against a `reference` render.
//!
//! The scene file is read here with a small loader of its own (planes,
//! spheres, boxes with `translate`/`rotate_y`/`scale`; the stage has no
//! meshes) because the CLI's loader lives in a binary crate; the air-light
//! part of each pixel (`Sample::airlight`) is what is compared, so the
//! surface shading, identical for every method, does not dilute the error.

use std::path::Path;
use std::time::Instant;

use airlight_core::scene::{box_triangles, Camera, Object, RenderSettings, Scene, Shape, Transform};
use airlight_core::{Light, MediumRgb, Method, Phase, Profile};
use toml::Value;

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

fn f(v: &Value) -> Result<f64, String> {
    v.as_float()
        .or_else(|| v.as_integer().map(|i| i as f64))
        .ok_or_else(|| format!("expected a number, got {v}"))
}
fn v3(v: &Value) -> Result<[f64; 3], String> {
    let a = v.as_array().ok_or("expected an array")?;
    if a.len() != 3 {
        return Err("expected 3 numbers".into());
    }
    Ok([f(&a[0])?, f(&a[1])?, f(&a[2])?])
}
fn colour(v: &Value) -> Result<[f64; 3], String> {
    if v.is_array() {
        v3(v)
    } else {
        Ok([f(v)?; 3])
    }
}
fn get<'a>(t: &'a Value, k: &str) -> Result<&'a Value, String> {
    t.get(k).ok_or_else(|| format!("missing {k}"))
}

fn phase(v: Option<&Value>) -> Result<Phase, String> {
    let Some(p) = v else { return Ok(Phase::Isotropic) };
    let g = |k: &str| get(p, k).and_then(f);
    match get(p, "type")?.as_str() {
        Some("isotropic") => Ok(Phase::Isotropic),
        Some("rayleigh") => Ok(Phase::Rayleigh),
        Some("hg") => Phase::hg(g("g")?).map_err(|e| e.to_string()),
        Some("schlick") => Phase::schlick(g("k")?).map_err(|e| e.to_string()),
        Some("double_hg") => Phase::double_hg(g("g1")?, g("g2")?, g("weight")?).map_err(|e| e.to_string()),
        Some("cornette_shanks") => Phase::cornette_shanks(g("g")?).map_err(|e| e.to_string()),
        other => Err(format!("phase type {other:?}")),
    }
}

/// The scene file at `path`, at `width` x `height`, rendered with `method`.
pub fn load(path: &Path, width: u32, height: u32, method: Method) -> Result<Scene, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let doc: Value = toml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    let c = get(&doc, "camera")?;
    let up = c.get("up").map(v3).transpose()?.unwrap_or([0.0, 1.0, 0.0]);
    let camera = Camera::new(
        v3(get(c, "position")?)?,
        v3(get(c, "look_at")?)?,
        up,
        f(get(c, "fov_y")?)?,
        width,
        height,
    )
    .map_err(|e| e.to_string())?;
    let m = get(&doc, "medium")?;
    let medium = MediumRgb::new(
        colour(get(m, "sigma_s")?)?,
        colour(get(m, "sigma_t")?)?,
        phase(m.get("phase"))?,
    )
    .map_err(|e| e.to_string())?;
    let mut lights = Vec::new();
    for l in doc.get("lights").and_then(|v| v.as_array()).into_iter().flatten() {
        let pos = v3(get(l, "position")?)?;
        let light = match get(l, "type")?.as_str() {
            Some("point") => Light::point(pos),
            Some("spot") => {
                let p = get(l, "profile")?;
                let profile = match get(p, "type")?.as_str() {
                    Some("cos_power") => Profile::cos_power(f(get(p, "exponent")?)?),
                    Some("cone") => Profile::cone(f(get(p, "inner_angle")?)?, f(get(p, "outer_angle")?)?),
                    other => return Err(format!("profile type {other:?}")),
                }
                .map_err(|e| e.to_string())?;
                Light::spot(pos, v3(get(l, "direction")?)?, profile)
            }
            other => return Err(format!("light type {other:?}")),
        }
        .map_err(|e| e.to_string())?;
        lights.push((light, colour(get(l, "intensity")?)?));
    }
    let mut objects = Vec::new();
    for o in doc.get("objects").and_then(|v| v.as_array()).into_iter().flatten() {
        let albedo = colour(get(o, "albedo")?)?;
        let shape = match get(o, "type")?.as_str() {
            Some("plane") => Shape::Plane {
                point: v3(get(o, "point")?)?,
                normal: v3(get(o, "normal")?)?,
            },
            Some("sphere") => Shape::Sphere {
                center: v3(get(o, "center")?)?,
                radius: f(get(o, "radius")?)?,
            },
            Some("box") => {
                let xf = Transform::new(
                    o.get("translate").map(v3).transpose()?.unwrap_or([0.0; 3]),
                    o.get("rotate_y").map(f).transpose()?.unwrap_or(0.0),
                    o.get("scale").map(colour).transpose()?.unwrap_or([1.0; 3]),
                )
                .map_err(|e| e.to_string())?;
                Shape::Triangles(box_triangles(v3(get(o, "min")?)?, v3(get(o, "max")?)?, &xf).to_vec())
            }
            other => return Err(format!("object type {other:?} (this loader knows plane, sphere, box)")),
        };
        objects.push(Object { shape, albedo });
    }
    let background = doc
        .get("render")
        .and_then(|r| r.get("background"))
        .map(colour)
        .transpose()?
        .unwrap_or([0.0; 3]);
    let settings = RenderSettings {
        method,
        samples_per_pixel: 1,
        background,
        // The benchmarks time the unshadowed air-light (the figures in docs/bench).
        volumetric_shadows: false,
    };
    Scene::new(camera, medium, lights, objects, settings).map_err(|e| e.to_string())
}

/// Renders the air-light image (RGB per pixel, row-major) on this thread; seconds taken.
pub fn render(scene: &Scene) -> Result<(Vec<[f64; 3]>, f64), String> {
    let (w, h) = (scene.camera.width, scene.camera.height);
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
