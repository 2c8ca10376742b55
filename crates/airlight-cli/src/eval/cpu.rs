//! The CPU backend: each query in f64 through airlight-core, a chunk of
//! lines in parallel (rayon).

use airlight_core::scene::shadow::airlight_occluded;
use airlight_core::{airlight, Estimate, EvalError, Light, Medium};
use rayon::prelude::*;
use serde_json::{json, Value};

use super::input::Line;
use super::query::{self, Overrides, Parsed};
use super::write::Answer;

/// One channel: the air-light, with the volumetric shadows of the occluders if any.
fn channel(p: &Parsed, m: &Medium, light: &Light) -> Result<Estimate, EvalError> {
    if p.occluders.is_empty() {
        airlight(&p.ray, m, light, &p.method)
    } else {
        airlight_occluded(&p.ray, m, light, &p.occluders, &p.method)
    }
}

/// The answer for one parsed query: RGB radiance and the first channel's estimate.
pub fn evaluate(p: &Parsed) -> Result<([f64; 3], Estimate), EvalError> {
    let m = &p.medium.medium;
    let i = p.light.intensity;
    if m.is_grey() {
        let e = channel(p, &m.channel(0), &p.light.light)?;
        return Ok(([e.value * i[0], e.value * i[1], e.value * i[2]], e));
    }
    let mut out = [0.0; 3];
    let mut first = None;
    for c in 0..3 {
        let e = channel(p, &m.channel(c), &p.light.light)?;
        out[c] = e.value * i[c];
        first.get_or_insert(e);
    }
    Ok((out, first.expect("three channels")))
}

fn answer_json(p: &Parsed, rgb: [f64; 3], e: &Estimate) -> Value {
    let radiance = if p.medium.numbers && p.light.number {
        json!(rgb[0])
    } else {
        json!(rgb)
    };
    json!({
        "radiance": radiance,
        "method": e.method.name(),
        "work": e.work.total(),
        "error_estimate": e.error_estimate * p.light.intensity.iter().cloned().fold(0.0, f64::max),
    })
}

/// The answer to one parsed query.
pub fn answer(p: &Parsed) -> Answer {
    let (rgb, e) = evaluate(p).map_err(|e| e.to_string())?;
    Ok(answer_json(p, rgb, &e))
}

/// The answers to a chunk of lines, in order, evaluated in parallel.
pub fn answer_chunk(chunk: &[Line], ov: &Overrides) -> Vec<Answer> {
    chunk
        .par_iter()
        .map(|(_, text)| query::parse_text(text, ov).and_then(|p| answer(&p)))
        .collect()
}

/// One output line for one input line (`line` is 1-based); true unless an error.
#[cfg(test)]
pub fn answer_line(text: &str, line: usize, ov: &Overrides) -> (String, bool) {
    super::write::render(line, query::parse_line(text, ov).and_then(|p| answer(&p)))
}
