//! Shared helpers of the GPU tests: the reference data and the tolerance table.
#![allow(dead_code)]

use std::path::PathBuf;

/// Tolerances of the tests, in one place (STYLE.md item 3), with reasons.
pub mod tol {
    /// f32 complex Ei against the f64 Ei at the same (f32-rounded) input, |z| <= 1e3.
    pub const EI_REL: f64 = 1e-5;
    /// Batch eval against mpmath: this share of lines within EVAL_REL_MOST ...
    pub const EVAL_MOST_SHARE: f64 = 0.99;
    pub const EVAL_REL_MOST: f64 = 1e-4;
    /// ... and every line whose reference exceeds EVAL_FLOOR within EVAL_REL_ALL.
    pub const EVAL_REL_ALL: f64 = 1e-3;
    /// Below this reference value any answer <= EVAL_FLOOR is right (f32 range).
    pub const EVAL_FLOOR: f64 = 1e-30;
}

pub fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data")
        .join(name)
}

/// The relative error of a GPU answer `got` against the f64 reference
/// `want`, as the random-query bounds read it: where the reference is at or
/// below `tol::EVAL_FLOOR` any answer at or below it is right (0) and a
/// larger one infinitely wrong; above it, 0 is infinitely wrong (never 0
/// where the truth is not).
pub fn rel_err_never_zero(got: f64, want: f64) -> f64 {
    if want <= tol::EVAL_FLOOR {
        if got <= tol::EVAL_FLOOR {
            0.0
        } else {
            f64::INFINITY
        }
    } else if got == 0.0 {
        f64::INFINITY
    } else {
        (got - want).abs() / want
    }
}

pub fn quantiles(mut v: Vec<f64>) -> (f64, f64, usize) {
    if v.is_empty() {
        return (0.0, 0.0, 0);
    }
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    (v[v.len() / 2], v[v.len() - 1], v.len())
}

use airlight_core::scene::shadow::Occluder;
use airlight_core::scene::Transform;
use airlight_core::{Method, Ray};
use airlight_gpu::EvalQuery;
use airlight_scene::spec::{LightField, MediumField};
use serde_json::Value;

/// `examples/NAME`.
pub fn example(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name)
}

/// An example scene at `width x height` with the air-light method `method`,
/// through airlight-scene (the CLI's loader).
pub fn scene(name: &str, width: u32, height: u32, method: Method) -> airlight_core::scene::Scene {
    let o = airlight_scene::Overrides {
        width: Some(width),
        height: Some(height),
        ..Default::default()
    };
    let mut scene = airlight_scene::load_with(Some(&example(name)), &o).unwrap_or_else(|e| panic!("{e}"));
    method.validate().unwrap();
    scene.settings.method = method;
    scene.prepare();
    scene
}

fn v3(v: &Value) -> [f64; 3] {
    let a = v.as_array().expect("a 3-vector");
    [a[0].as_f64().unwrap(), a[1].as_f64().unwrap(), a[2].as_f64().unwrap()]
}

/// An eval query line (the test data's extra fields `ref` and `category`
/// ignored); the medium and light through airlight-scene's contract objects.
pub fn query(v: &Value) -> EvalQuery {
    let r = &v["ray"];
    let t_min = r.get("t_min").and_then(|x| x.as_f64()).unwrap_or(0.0);
    let t_max = r.get("t_max").and_then(|x| x.as_f64()).unwrap_or(f64::INFINITY);
    let ray = Ray::new(v3(&r["origin"]), v3(&r["direction"]), t_min, t_max).unwrap();
    let medium: MediumField = serde_json::from_value(v["medium"].clone()).unwrap();
    let light: LightField = serde_json::from_value(v["light"].clone()).unwrap();
    let tolerance = v
        .get("tolerance")
        .and_then(|x| x.as_f64())
        .unwrap_or(Method::DEFAULT_TOLERANCE);
    EvalQuery {
        ray,
        medium: medium.medium,
        light: light.light,
        intensity: light.intensity,
        tolerance,
        occluders: Vec::new(),
    }
}

/// The `occluders` of a query line (conventions.md section 5), as the CLI
/// reads them: planes, spheres, boxes (optional `translate`, `rotate_y`,
/// `scale`) and triangle lists (one occluder per triangle).
pub fn occluders(v: &Value) -> Vec<Occluder> {
    let mut out = Vec::new();
    for o in v.get("occluders").and_then(|x| x.as_array()).into_iter().flatten() {
        match o["type"].as_str().unwrap() {
            "plane" => out.push(Occluder::Plane {
                point: v3(&o["point"]),
                normal: v3(&o["normal"]),
            }),
            "sphere" => out.push(Occluder::Sphere {
                center: v3(&o["center"]),
                radius: o["radius"].as_f64().unwrap(),
            }),
            "box" => {
                let scale = match o.get("scale") {
                    None => [1.0; 3],
                    Some(Value::Number(n)) => [n.as_f64().unwrap(); 3],
                    Some(x) => v3(x),
                };
                let translate = o.get("translate").map(v3).unwrap_or([0.0; 3]);
                let rotate_y = o.get("rotate_y").and_then(|x| x.as_f64()).unwrap_or(0.0);
                out.push(Occluder::Box {
                    min: v3(&o["min"]),
                    max: v3(&o["max"]),
                    transform: Transform::new(translate, rotate_y, scale).unwrap(),
                });
            }
            "triangles" => {
                for t in o["vertices"].as_array().unwrap() {
                    let t = t.as_array().unwrap();
                    out.push(Occluder::Triangle([v3(&t[0]), v3(&t[1]), v3(&t[2])]));
                }
            }
            k => panic!("no occluder type {k}"),
        }
    }
    out
}

/// A 64-bit linear congruential generator (Knuth's MMIX constants): the
/// tests' reproducible random queries.
pub struct Lcg(pub u64);
impl Lcg {
    /// Uniform in [0, 1), 53 bits.
    pub fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64) / ((1u64 << 53) as f64)
    }
    /// A uniformly distributed unit vector (rejection from the unit ball).
    pub fn unit(&mut self) -> [f64; 3] {
        loop {
            let v = [
                2.0 * self.next() - 1.0,
                2.0 * self.next() - 1.0,
                2.0 * self.next() - 1.0,
            ];
            let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            if n > 0.1 && n < 1.0 {
                return [v[0] / n, v[1] / n, v[2] / n];
            }
        }
    }
}
