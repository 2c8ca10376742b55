//! The check before the check: the `reference` evaluator, which gives every
//! benchmark query its true value, is itself compared with the 40-digit
//! mpmath data of `tests/data/airlight.jsonl` (see its README). The suite
//! refuses to run when it disagrees by more than [`REFERENCE_BOUND`].

use airlight_core::{airlight, airlight_rgb, Light, MediumRgb, Method, Phase, Profile, Ray};
use serde_json::Value;

use crate::sweep::rel_err;

/// The relative error the reference evaluator claims (and is held to).
pub const REFERENCE_BOUND: f64 = 1e-10;

pub struct Line {
    pub line: usize,
    pub ray: Ray,
    pub medium: MediumRgb,
    pub light: Light,
    pub intensity: [f64; 3],
    pub value: f64,
}

pub fn data_path() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/airlight.jsonl")
}

fn v3(v: &Value) -> Result<[f64; 3], String> {
    let a = v.as_array().ok_or("expected an array")?;
    let g = |i: usize| {
        a.get(i)
            .and_then(|x| x.as_f64())
            .ok_or_else(|| "expected 3 numbers".to_string())
    };
    Ok([g(0)?, g(1)?, g(2)?])
}

fn colour(v: &Value) -> Result<[f64; 3], String> {
    match v {
        Value::Array(_) => v3(v),
        _ => Ok([v.as_f64().ok_or("expected a number")?; 3]),
    }
}

fn num(v: &Value, k: &str) -> Result<f64, String> {
    v.get(k).and_then(|x| x.as_f64()).ok_or_else(|| format!("missing {k}"))
}

fn parse(line: usize, q: &Value) -> Result<Line, String> {
    let r = &q["ray"];
    let t_max = r.get("t_max").and_then(|v| v.as_f64()).unwrap_or(f64::INFINITY);
    let t_min = r.get("t_min").and_then(|v| v.as_f64()).unwrap_or(0.0);
    let ray = Ray::new(v3(&r["origin"])?, v3(&r["direction"])?, t_min, t_max).map_err(|e| e.to_string())?;
    let m = &q["medium"];
    let p = &m["phase"];
    let phase = match p.get("type").and_then(|t| t.as_str()).unwrap_or("isotropic") {
        "isotropic" => Ok(Phase::Isotropic),
        "rayleigh" => Ok(Phase::Rayleigh),
        "hg" => Phase::hg(num(p, "g")?),
        "schlick" => Phase::schlick(num(p, "k")?),
        "double_hg" => Phase::double_hg(num(p, "g1")?, num(p, "g2")?, num(p, "weight")?),
        "cornette_shanks" => Phase::cornette_shanks(num(p, "g")?),
        other => return Err(format!("phase {other}")),
    }
    .map_err(|e| e.to_string())?;
    let medium = MediumRgb::new(colour(&m["sigma_s"])?, colour(&m["sigma_t"])?, phase).map_err(|e| e.to_string())?;
    let l = &q["light"];
    let pos = v3(&l["position"])?;
    let light = match l["type"].as_str() {
        Some("point") => Light::point(pos),
        _ => {
            let pr = &l["profile"];
            let profile = match pr["type"].as_str() {
                Some("cos_power") => Profile::cos_power(num(pr, "exponent")?),
                _ => Profile::cone(num(pr, "inner_angle")?, num(pr, "outer_angle")?),
            }
            .map_err(|e| e.to_string())?;
            Light::spot(pos, v3(&l["direction"])?, profile)
        }
    }
    .map_err(|e| e.to_string())?;
    let value = match &q["ref"] {
        Value::String(s) => s.parse().map_err(|_| "ref".to_string())?,
        Value::Array(a) => a[0].as_str().ok_or("ref")?.parse().map_err(|_| "ref".to_string())?,
        other => other.as_f64().ok_or("ref")?,
    };
    Ok(Line {
        line,
        ray,
        medium,
        light,
        intensity: colour(&l["intensity"])?,
        value,
    })
}

pub fn load() -> Result<Vec<Line>, String> {
    let path = data_path();
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| {
            let v: Value = serde_json::from_str(l).map_err(|e| format!("line {}: {e}", i + 1))?;
            parse(i + 1, &v).map_err(|e| format!("line {}: {e}", i + 1))
        })
        .collect()
}

/// The outcome of checking `method` against the mpmath lines.
#[derive(Clone, Debug)]
pub struct Check {
    pub lines: usize,
    pub max_err: f64,
    /// Lines whose error exceeds the bound, with their errors.
    pub failing: Vec<(usize, f64)>,
}

/// `method` on every line, against `bound` (relative).
pub fn check(lines: &[Line], method: &Method, bound: f64) -> Check {
    let mut max_err: f64 = 0.0;
    let mut failing = Vec::new();
    for l in lines {
        let e = match airlight_rgb(&l.ray, &l.medium, &l.light, l.intensity, method) {
            Ok(v) => rel_err(v[0], l.value),
            Err(_) => f64::INFINITY,
        };
        max_err = max_err.max(e);
        if e.is_nan() || e > bound {
            failing.push((l.line, e));
        }
    }
    Check {
        lines: lines.len(),
        max_err,
        failing,
    }
}

/// Panics, loudly, when `reference` is off the mpmath data by more than the
/// bound on any line: every error the suite reports would be meaningless.
pub fn assert_reference(lines: &[Line]) -> Check {
    let c = check(lines, &Method::Reference, REFERENCE_BOUND);
    assert!(
        c.failing.is_empty(),
        "the reference evaluator disagrees with the mpmath data beyond {REFERENCE_BOUND:e} on lines {:?}: \
         no error in this benchmark can be trusted",
        c.failing
    );
    // the test of the test: a deliberately poor method must be caught
    let poor = check(lines, &Method::RayMarch { steps: 4 }, REFERENCE_BOUND);
    assert!(
        !poor.failing.is_empty(),
        "the mpmath check let ray_march with 4 steps through"
    );
    c
}

/// The value of one line with one method (used by the smoke test).
pub fn value(l: &Line, method: &Method) -> Option<f64> {
    airlight(&l.ray, &l.medium.channel(0), &l.light, method)
        .ok()
        .map(|e| e.value * l.intensity[0])
}
