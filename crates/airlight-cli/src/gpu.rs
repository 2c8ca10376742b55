//! `--backend gpu` for `airlight eval`: the queries are parsed and validated
//! here exactly as on the CPU, then evaluated in one batch by airlight-gpu
//! (f32 WGSL through wgpu; lavapipe where there is no GPU). Lines that fail
//! to parse answer their error in place; a missing adapter is a clear error
//! and exit status 2.

use std::io::{BufRead, Write};
use std::process::ExitCode;

use airlight_core::Method;
use airlight_gpu::EvalQuery;
use serde_json::json;

use crate::eval::{parse_line, read_chunks, Overrides, Parsed};

/// The tolerance the GPU plans its pieces for: the method's own, else the default.
fn tolerance_of(m: &Method) -> f64 {
    match *m {
        Method::Auto { tolerance } | Method::Adaptive { tolerance, .. } => tolerance,
        _ => Method::DEFAULT_TOLERANCE,
    }
}

pub fn eval(reader: Box<dyn BufRead>, ov: &Overrides) -> ExitCode {
    let mut lines: Vec<(usize, Result<Parsed, String>)> = Vec::new();
    if let Err(e) = read_chunks(reader, |chunk| {
        lines.extend(chunk.into_iter().map(|(n, t)| {
            let p = parse_line(&t, ov).and_then(|p| match p.occluders.is_empty() {
                true => Ok(p),
                false => Err("occluders: the GPU backend has no volumetric shadows yet; use --backend cpu".to_string()),
            });
            (n, p)
        }));
        true
    }) {
        eprintln!("airlight eval: {e}");
        return ExitCode::from(2);
    }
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
    let (results, adapter) = match airlight_gpu::eval_batch(&queries) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("airlight eval --backend gpu: {e}");
            return ExitCode::from(2);
        }
    };
    eprintln!("airlight eval: {} queries on {adapter}", queries.len());
    let mut results = results.into_iter();
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    let mut failed = false;
    for (line, parsed) in &lines {
        let v = match parsed {
            Err(msg) => {
                failed = true;
                json!({"error": msg, "line": line})
            }
            Ok(p) => match results.next() {
                Some(Ok(rgb)) => {
                    let radiance = if p.medium.numbers && p.light.number {
                        json!(rgb[0])
                    } else {
                        json!(rgb)
                    };
                    json!({"radiance": radiance, "method": "gpu_adaptive_f32", "backend": adapter})
                }
                Some(Err(e)) => {
                    failed = true;
                    json!({"error": e.to_string(), "line": line})
                }
                None => {
                    failed = true;
                    json!({"error": "the GPU returned fewer answers than queries", "line": line})
                }
            },
        };
        if writeln!(out, "{v}").is_err() {
            return ExitCode::from(2);
        }
    }
    if out.flush().is_err() {
        return ExitCode::from(2);
    }
    if failed {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}
