//! Batch eval on a real adapter against tests/data/airlight.jsonl (mpmath):
//! relative error <= 1e-4 on 99% of the lines, <= 1e-3 on every line whose
//! reference exceeds 1e-30 (below it any answer <= 1e-30 is right), never NaN
//! or infinite.

mod common;

use common::tol;

#[test]
fn gpu_eval_matches_mpmath() {
    let Some(gpu) = airlight_gpu::gpu_or_skip("gpu_eval_matches_mpmath") else {
        return;
    };
    let text = std::fs::read_to_string(common::data("airlight.jsonl")).unwrap();
    let lines: Vec<serde_json::Value> = text
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert!(!lines.is_empty());
    let queries: Vec<_> = lines.iter().map(common::query).collect();
    let t0 = std::time::Instant::now();
    let out = airlight_gpu::Evaluator::new()
        .eval_batch(&gpu.device, &gpu.queue, &queries)
        .unwrap();
    let dt = t0.elapsed();
    let mut errs = Vec::new();
    let mut bad = Vec::new();
    for (i, (l, o)) in lines.iter().zip(&out).enumerate() {
        let want: f64 = l["ref"].as_str().unwrap().parse().unwrap();
        let got = o.as_ref().unwrap_or_else(|e| panic!("line {}: {e}", i + 1))[0] as f64;
        assert!(got.is_finite(), "line {}: {got}", i + 1);
        let cat = l["category"].as_str().unwrap();
        let e = if want <= tol::EVAL_FLOOR {
            if got <= tol::EVAL_FLOOR {
                0.0
            } else {
                f64::INFINITY
            }
        } else {
            (got - want).abs() / want
        };
        if e > tol::EVAL_REL_MOST {
            bad.push(format!(
                "line {} ({cat}, {} {}): got {got:.6e} want {want:.6e} rel {e:.2e}",
                i + 1,
                l["medium"]["phase"]["type"],
                l["light"]["type"]
            ));
        }
        errs.push(e);
    }
    let n = errs.len();
    let within = errs.iter().filter(|&&e| e <= tol::EVAL_REL_MOST).count();
    let (med, max, _) = common::quantiles(errs.clone());
    println!(
        "GPU eval on {}: {n} lines in {:.1} ms, median rel err {med:.2e}, max {max:.2e}, {within}/{n} within {:.0e}",
        gpu.adapter_name,
        dt.as_secs_f64() * 1e3,
        tol::EVAL_REL_MOST
    );
    for b in &bad {
        println!("  {b}");
    }
    assert!(
        errs.iter().all(|&e| e <= tol::EVAL_REL_ALL),
        "some line exceeds {:.0e}",
        tol::EVAL_REL_ALL
    );
    assert!(
        within as f64 >= tol::EVAL_MOST_SHARE * n as f64,
        "only {within}/{n} within {:.0e}",
        tol::EVAL_REL_MOST
    );
}
