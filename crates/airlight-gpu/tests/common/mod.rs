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

pub fn quantiles(mut v: Vec<f64>) -> (f64, f64, usize) {
    if v.is_empty() {
        return (0.0, 0.0, 0);
    }
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    (v[v.len() / 2], v[v.len() - 1], v.len())
}

use airlight_core::{Light, MediumRgb, Phase, Profile, Ray};
use airlight_gpu::EvalQuery;
use serde_json::Value;

fn v3(v: &Value) -> [f64; 3] {
    let a = v.as_array().expect("a 3-vector");
    [a[0].as_f64().unwrap(), a[1].as_f64().unwrap(), a[2].as_f64().unwrap()]
}

fn colour(v: &Value) -> [f64; 3] {
    match v.as_f64() {
        Some(x) => [x; 3],
        None => v3(v),
    }
}

fn phase(v: Option<&Value>) -> Phase {
    let Some(v) = v else { return Phase::Isotropic };
    let f = |k: &str| v[k].as_f64().unwrap();
    match v["type"].as_str().unwrap() {
        "isotropic" => Phase::Isotropic,
        "rayleigh" => Phase::Rayleigh,
        "hg" => Phase::hg(f("g")).unwrap(),
        "schlick" => Phase::schlick(f("k")).unwrap(),
        "double_hg" => Phase::double_hg(f("g1"), f("g2"), f("weight")).unwrap(),
        "cornette_shanks" => Phase::cornette_shanks(f("g")).unwrap(),
        t => panic!("phase {t}"),
    }
}

/// An eval query line (the test data's extra fields `ref` and `category` ignored).
pub fn query(v: &Value) -> EvalQuery {
    let r = &v["ray"];
    let t_min = r.get("t_min").and_then(|x| x.as_f64()).unwrap_or(0.0);
    let t_max = r.get("t_max").and_then(|x| x.as_f64()).unwrap_or(f64::INFINITY);
    let ray = Ray::new(v3(&r["origin"]), v3(&r["direction"]), t_min, t_max).unwrap();
    let m = &v["medium"];
    let medium = MediumRgb::new(colour(&m["sigma_s"]), colour(&m["sigma_t"]), phase(m.get("phase"))).unwrap();
    let l = &v["light"];
    let light = match l["type"].as_str().unwrap() {
        "point" => Light::point(v3(&l["position"])).unwrap(),
        "spot" => {
            let p = &l["profile"];
            let prof = match p["type"].as_str().unwrap() {
                "cos_power" => Profile::cos_power(p["exponent"].as_f64().unwrap()).unwrap(),
                "cone" => {
                    Profile::cone(p["inner_angle"].as_f64().unwrap(), p["outer_angle"].as_f64().unwrap()).unwrap()
                }
                t => panic!("profile {t}"),
            };
            Light::spot(v3(&l["position"]), v3(&l["direction"]), prof).unwrap()
        }
        t => panic!("light {t}"),
    };
    let tolerance = v.get("tolerance").and_then(|x| x.as_f64()).unwrap_or(1e-6);
    EvalQuery {
        ray,
        medium,
        light,
        intensity: colour(&l["intensity"]),
        tolerance,
    }
}
