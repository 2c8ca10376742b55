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
