//! Shared by the reference-data tests: parse a line of `tests/data/airlight.jsonl`
//! into core types (serde_json `Value`, no CLI dependency).
#![allow(dead_code)]

use airlight_core::{Light, MediumRgb, Phase, Profile, Ray};
use serde_json::Value;

pub struct Case {
    pub line: usize,
    pub category: String,
    pub ray: Ray,
    pub medium: MediumRgb,
    pub light: Light,
    pub intensity: [f64; 3],
    /// The reference value (first channel if RGB; the reference files hold numbers).
    pub reference: f64,
}

fn v3(v: &Value) -> [f64; 3] {
    let a = v.as_array().unwrap();
    [a[0].as_f64().unwrap(), a[1].as_f64().unwrap(), a[2].as_f64().unwrap()]
}

fn colour(v: &Value) -> [f64; 3] {
    match v {
        Value::Array(_) => v3(v),
        _ => [v.as_f64().unwrap(); 3],
    }
}

pub fn data_path(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data")
        .join(name)
}

pub fn load_airlight() -> Vec<Case> {
    let text = std::fs::read_to_string(data_path("airlight.jsonl")).unwrap();
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| parse(i + 1, &serde_json::from_str(l).unwrap()))
        .collect()
}

pub fn parse(line: usize, q: &Value) -> Case {
    let r = &q["ray"];
    let t_max = r.get("t_max").and_then(|v| v.as_f64()).unwrap_or(f64::INFINITY);
    let t_min = r.get("t_min").and_then(|v| v.as_f64()).unwrap_or(0.0);
    let ray = Ray::new(v3(&r["origin"]), v3(&r["direction"]), t_min, t_max).unwrap();
    let m = &q["medium"];
    let p = &m["phase"];
    let g = |k: &str| p[k].as_f64().unwrap();
    let phase = match p.get("type").and_then(|t| t.as_str()).unwrap_or("isotropic") {
        "isotropic" => Phase::Isotropic,
        "rayleigh" => Phase::Rayleigh,
        "hg" => Phase::hg(g("g")).unwrap(),
        "schlick" => Phase::schlick(g("k")).unwrap(),
        "double_hg" => Phase::double_hg(g("g1"), g("g2"), g("weight")).unwrap(),
        "cornette_shanks" => Phase::cornette_shanks(g("g")).unwrap(),
        other => panic!("phase {other}"),
    };
    let medium = MediumRgb::new(colour(&m["sigma_s"]), colour(&m["sigma_t"]), phase).unwrap();
    let l = &q["light"];
    let light = match l["type"].as_str().unwrap() {
        "point" => Light::point(v3(&l["position"])).unwrap(),
        _ => {
            let pr = &l["profile"];
            let profile = match pr["type"].as_str().unwrap() {
                "cos_power" => Profile::cos_power(pr["exponent"].as_f64().unwrap()).unwrap(),
                _ => Profile::cone(pr["inner_angle"].as_f64().unwrap(), pr["outer_angle"].as_f64().unwrap()).unwrap(),
            };
            Light::spot(v3(&l["position"]), v3(&l["direction"]), profile).unwrap()
        }
    };
    let reference = match &q["ref"] {
        Value::String(s) => s.parse().unwrap(),
        Value::Array(a) => a[0].as_str().unwrap().parse().unwrap(),
        other => other.as_f64().unwrap(),
    };
    Case {
        line,
        category: q["category"].as_str().unwrap_or("").to_string(),
        ray,
        medium,
        light,
        intensity: colour(&l["intensity"]),
        reference,
    }
}

/// Relative error, with the convention of tests/data/README.md: where the
/// reference is below 1e-290 any non-negative answer up to 1e-290 is right.
pub fn rel_err(got: f64, reference: f64) -> f64 {
    if reference < 1e-290 {
        return if (0.0..=1e-290).contains(&got) {
            0.0
        } else {
            f64::INFINITY
        };
    }
    ((got - reference) / reference).abs()
}
