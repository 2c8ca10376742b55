//! The GPU backend (`--backend gpu`): the queries, parsed and validated by
//! [`query`](super::query) exactly as for the CPU, evaluated in one batch by
//! airlight-gpu (f32 WGSL through wgpu; lavapipe where there is no GPU).
//! Lines that failed to parse keep their error; a missing adapter is an
//! error for the whole batch (exit status 2).

use airlight_core::Method;
use airlight_gpu::EvalQuery;
use serde_json::json;

use super::query::Parsed;
use super::write::Answer;

/// The tolerance the GPU plans its pieces for: the method's own, else the
/// eval default ([`Method::DEFAULT_TOLERANCE`]).
fn tolerance_of(m: &Method) -> f64 {
    m.tolerance().unwrap_or(Method::DEFAULT_TOLERANCE)
}

/// The answers to every line, in order; `Err` when the GPU cannot run.
pub fn answer_all(lines: &[(usize, Result<Parsed, String>)]) -> Result<Vec<Answer>, String> {
    let queries: Vec<EvalQuery> = lines
        .iter()
        .filter_map(|(_, p)| p.as_ref().ok())
        .map(|p| EvalQuery {
            ray: p.ray,
            medium: p.medium.medium,
            light: p.light.light,
            intensity: p.light.intensity,
            tolerance: tolerance_of(&p.method),
        })
        .collect();
    let (results, adapter) = airlight_gpu::eval_batch(&queries).map_err(|e| format!("--backend gpu: {e}"))?;
    eprintln!("airlight eval: {} queries on {adapter}", queries.len());
    let mut results = results.into_iter();
    Ok(lines
        .iter()
        .map(|(_, parsed)| {
            let p = parsed.as_ref().map_err(Clone::clone)?;
            match results.next() {
                Some(Ok(rgb)) => {
                    let radiance = if p.medium.numbers && p.light.number {
                        json!(rgb[0])
                    } else {
                        json!(rgb)
                    };
                    Ok(json!({"radiance": radiance, "method": "gpu_adaptive_f32", "backend": adapter}))
                }
                Some(Err(e)) => Err(e.to_string()),
                None => Err("the GPU returned fewer answers than queries".to_string()),
            }
        })
        .collect())
}
