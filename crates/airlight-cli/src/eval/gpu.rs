//! The GPU backend (`--backend gpu`): the queries, parsed and validated by
//! [`query`](super::query) exactly as for the CPU, evaluated in one batch by
//! airlight-gpu (f32 WGSL through wgpu; lavapipe where there is no GPU).
//! Lines that failed to parse keep their error; a missing adapter is an
//! error for the whole batch (exit status 2). Occluders are answered as on
//! the CPU: the segment split into its lit intervals by airlight-core, one
//! GPU job per lit piece, summed on the host (airlight-gpu's `eval`).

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

/// The GPU's query for a parsed line: the same ray, medium, light,
/// tolerance and occluders the CPU evaluates.
fn query_of(p: &Parsed) -> EvalQuery {
    EvalQuery {
        ray: p.ray,
        medium: p.medium.medium,
        light: p.light.light,
        intensity: p.light.intensity,
        tolerance: tolerance_of(&p.method),
        occluders: p.occluders.clone(),
    }
}

/// The answers to every line, in order; `Err` when the GPU cannot run.
pub fn answer_all(lines: &[(usize, Result<Parsed, String>)]) -> Result<Vec<Answer>, String> {
    let queries: Vec<EvalQuery> = lines
        .iter()
        .filter_map(|(_, p)| p.as_ref().ok())
        .map(query_of)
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

#[cfg(test)]
mod tests {
    use super::super::query::{parse_line, Overrides};
    use super::*;

    #[test]
    fn occluders_reach_the_gpu_query_unless_the_light_ignores_them() {
        let ov = Overrides::parse(None, Some(1e-5)).unwrap();
        let q = r#"{"ray": {"origin": [-10,-2,0], "direction": [1,0,0], "t_max": 20}, "medium": {"sigma_s": 0.1, "sigma_t": 0.2}, "light": {"type": "point", "position": [0,3,0], "intensity": 10}}"#;
        let open = query_of(&parse_line(q, &ov).unwrap());
        assert!(open.occluders.is_empty());
        assert_eq!(open.tolerance, 1e-5);
        let shadowed = q.replace(
            r#""intensity": 10}"#,
            r#""intensity": 10}, "occluders": [{"type": "sphere", "center": [0,1,0], "radius": 0.5}, {"type": "triangles", "vertices": [[[0,1,0], [1,1,0], [0,1,1]], [[0,1,0], [-1,1,0], [0,1,-1]]]}]"#,
        );
        let p = parse_line(&shadowed, &ov).unwrap();
        assert_eq!(query_of(&p).occluders, p.occluders);
        assert_eq!(p.occluders.len(), 3);
        // with the light's shadows off there is nothing to integrate around
        let off = shadowed.replace(
            r#""intensity": 10}"#,
            r#""intensity": 10, "volumetric_shadows": false}"#,
        );
        assert!(query_of(&parse_line(&off, &ov).unwrap()).occluders.is_empty());
    }
}
