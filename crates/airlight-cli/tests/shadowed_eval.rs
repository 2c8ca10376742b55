//! `airlight eval` queries with occluders against the mpmath reference
//! (`tests/data/shadowed_airlight.jsonl`, generator
//! `tests/data/generators/shadowed_airlight.py`: visibility by segment tests,
//! interval ends bisected to 1e-25, tanh-sinh quadrature over the lit parts).

use std::io::Write;
use std::process::{Command, Stdio};

use serde_json::Value;

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/shadowed_airlight.jsonl");

/// The answers of `airlight eval` with `args` to the data's queries; the references and the unshadowed values.
fn run(args: &[&str]) -> Vec<(f64, f64, f64, String)> {
    let text = std::fs::read_to_string(DATA).unwrap();
    let mut refs = Vec::new();
    let mut input = String::new();
    for line in text.lines() {
        let mut q: Value = serde_json::from_str(line).unwrap();
        let o = q.as_object_mut().unwrap();
        let r: f64 = o.remove("ref").unwrap().as_str().unwrap().parse().unwrap();
        let u: f64 = o.remove("unshadowed").unwrap().as_str().unwrap().parse().unwrap();
        let c = o.remove("category").unwrap().as_str().unwrap().to_string();
        refs.push((r, u, c));
        input.push_str(&q.to_string());
        input.push('\n');
    }
    let mut child = Command::new(env!("CARGO_BIN_EXE_airlight"))
        .arg("eval")
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(input.as_bytes()).unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success());
    let answers: Vec<f64> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str::<Value>(l).unwrap()["radiance"].as_f64().unwrap())
        .collect();
    assert_eq!(answers.len(), refs.len());
    answers
        .into_iter()
        .zip(refs)
        .map(|(a, (r, u, c))| (a, r, u, c))
        .collect()
}

fn check(args: &[&str], within: f64) {
    for (k, (got, want, open, cat)) in run(args).into_iter().enumerate() {
        let rel = (got - want).abs() / want;
        assert!(
            rel <= within,
            "{args:?} line {} ({cat}): {got} vs {want}: {rel:e}",
            k + 1
        );
        // each case has a shadow that matters at this accuracy
        assert!(
            (open - want) / want > 100.0 * within,
            "line {}: {open} vs {want}",
            k + 1
        );
    }
}

#[test]
fn auto_at_1e_6_is_within_1e_5() {
    check(&["--method", "auto", "--tolerance", "1e-6"], 1e-5);
}

#[test]
fn reference_is_within_1e_10() {
    check(&["--method", "reference"], 1e-10);
}

/// `--backend gpu` on the data's isotropic lines (the closed-form variant,
/// cheap to compile on lavapipe; the HG lines and random occluded queries
/// against the CPU run in airlight-gpu's `eval_accuracy`, with the pipelines
/// that test already compiles): each within 1e-4 of mpmath (f32). Without an
/// adapter the only failure allowed is the missing adapter.
#[test]
fn gpu_backend_answers_occluded_queries() {
    let text = std::fs::read_to_string(DATA).unwrap();
    let mut refs = Vec::new();
    let mut input = String::new();
    for line in text.lines() {
        let mut q: Value = serde_json::from_str(line).unwrap();
        if q["medium"].get("phase").is_some() {
            continue;
        }
        let o = q.as_object_mut().unwrap();
        let r: f64 = o.remove("ref").unwrap().as_str().unwrap().parse().unwrap();
        o.remove("unshadowed");
        let c = o.remove("category").unwrap().as_str().unwrap().to_string();
        refs.push((r, c));
        input.push_str(&q.to_string());
        input.push('\n');
    }
    assert!(refs.len() >= 10);
    let mut child = Command::new(env!("CARGO_BIN_EXE_airlight"))
        .args(["eval", "--backend", "gpu"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(input.as_bytes()).unwrap();
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    if !out.status.success() {
        assert!(err.contains("no GPU adapter"), "{err}");
        assert!(std::env::var_os("AIRLIGHT_REQUIRE_GPU").is_none(), "no adapter: {err}");
        eprintln!("gpu_backend_answers_occluded_queries: SKIPPED, {err}");
        return;
    }
    let answers: Vec<Value> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(answers.len(), refs.len());
    for (k, (a, (want, cat))) in answers.iter().zip(&refs).enumerate() {
        assert_eq!(a["method"], "gpu_adaptive_f32", "{a}");
        let got = a["radiance"].as_f64().unwrap();
        let rel = (got - want).abs() / want;
        assert!(rel <= 1e-4, "line {} ({cat}): {got} vs {want}: {rel:e}", k + 1);
    }
}
