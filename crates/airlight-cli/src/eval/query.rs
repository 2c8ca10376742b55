//! One query line (conventions.md section 5) parsed and validated, with the
//! command line's `--method` and `--tolerance` applied; errors name the
//! field's path in the query and, for syntax errors, the column.

use airlight_core::{check_tolerance, Method, Ray};
use airlight_scene::spec::{LightField, MediumField, MethodField};
use serde::Deserialize;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RaySpec {
    origin: [f64; 3],
    direction: [f64; 3],
    #[serde(default)]
    t_min: f64,
    #[serde(default)]
    t_max: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Query {
    ray: RaySpec,
    medium: MediumField,
    light: LightField,
    #[serde(default)]
    method: Option<MethodField>,
    #[serde(default)]
    tolerance: Option<f64>,
}

/// A parsed, validated query.
pub struct Parsed {
    pub ray: Ray,
    pub medium: MediumField,
    pub light: LightField,
    pub method: Method,
}

/// The command-line overrides, parsed once.
#[derive(Clone, Copy)]
pub struct Overrides {
    pub method: Option<MethodField>,
    pub tolerance: Option<f64>,
}

impl Overrides {
    pub fn parse(method: Option<&str>, tolerance: Option<f64>) -> Result<Self, String> {
        let method = method.map(MethodField::from_arg).transpose()?;
        if let Some(t) = tolerance {
            check_tolerance("--tolerance", t).map_err(|e| e.to_string())?;
        }
        Ok(Overrides { method, tolerance })
    }
}

/// `serde_path_to_error` message: `path: inner`, without repeating a path
/// the inner message already starts with.
fn describe(err: serde_path_to_error::Error<serde_json::Error>) -> String {
    let path = err.path().to_string();
    let inner = err.into_inner();
    let msg = inner.to_string();
    // serde_json appends " at line L column C"; keep the column, drop "line 1"
    let msg = match msg.rfind(" at line ") {
        Some(i) => {
            let pos = &msg[i + 9..];
            let col = pos.split(" column ").nth(1).unwrap_or("");
            format!("{} (column {col})", &msg[..i])
        }
        None => msg,
    };
    if path == "." || msg.starts_with(&path) {
        msg
    } else {
        format!("{path}: {msg}")
    }
}

/// Parses one line into a validated query.
pub fn parse_line(text: &str, ov: &Overrides) -> Result<Parsed, String> {
    let de = &mut serde_json::Deserializer::from_str(text);
    let q: Query = serde_path_to_error::deserialize(de).map_err(describe)?;
    let t_max = q.ray.t_max.unwrap_or(f64::INFINITY);
    let ray = Ray::new(q.ray.origin, q.ray.direction, q.ray.t_min, t_max).map_err(|e| e.to_string())?;
    if let Some(t) = q.tolerance {
        check_tolerance("tolerance", t).map_err(|e| e.to_string())?;
    }
    let base = ov.method.or(q.method).unwrap_or(MethodField {
        method: Method::Auto {
            tolerance: Method::DEFAULT_TOLERANCE,
        },
        has_tolerance: false,
    });
    let tol = ov.tolerance.or(if base.has_tolerance { None } else { q.tolerance });
    let method = match tol {
        Some(t) => base.method.with_tolerance(t),
        None => base.method,
    };
    let mut light = q.light;
    // an `ies` profile's file, relative to the working directory
    light.resolve(None)?;
    Ok(Parsed {
        ray,
        medium: q.medium,
        light,
        method,
    })
}

/// A line's text (or why it has none) parsed into a validated query.
pub fn parse_text(text: &Result<String, String>, ov: &Overrides) -> Result<Parsed, String> {
    text.as_ref().map_err(Clone::clone).and_then(|t| parse_line(t, ov))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eval::cpu::answer_line;
    use serde_json::Value;

    const GOOD: &str = r#"{"ray": {"origin": [0,0,0], "direction": [0,0,1], "t_min": 0, "t_max": 20}, "medium": {"sigma_s": 0.1, "sigma_t": 0.2, "phase": {"type": "hg", "g": 0.9}}, "light": {"type": "spot", "position": [1,0,5], "direction": [0,0,-1], "intensity": 10, "profile": {"type": "cone", "inner_angle": 20, "outer_angle": 30}}, "method": "auto", "tolerance": 1e-6}"#;

    fn none() -> Overrides {
        Overrides {
            method: None,
            tolerance: None,
        }
    }

    #[test]
    fn good_line_gives_a_number() {
        let (s, ok) = answer_line(GOOD, 1, &none());
        assert!(ok, "{s}");
        let v: Value = serde_json::from_str(&s).unwrap();
        assert!(v["radiance"].as_f64().unwrap() > 0.0);
    }

    #[test]
    fn rgb_medium_gives_a_triple() {
        let q = GOOD.replace(r#""sigma_s": 0.1"#, r#""sigma_s": [0.1, 0.05, 0.02]"#);
        let (s, ok) = answer_line(&q, 1, &none());
        assert!(ok, "{s}");
        let v: Value = serde_json::from_str(&s).unwrap();
        assert_eq!(v["radiance"].as_array().unwrap().len(), 3);
    }

    fn error_of(q: &str) -> String {
        let (s, ok) = answer_line(q, 7, &none());
        assert!(!ok, "{s}");
        let v: Value = serde_json::from_str(&s).unwrap();
        assert_eq!(v["line"], 7);
        v["error"].as_str().unwrap().to_string()
    }

    #[test]
    fn bad_lines_name_the_field() {
        let cases = [
            (GOOD.replace(r#""g": 0.9"#, r#""g": 1.5"#), "medium.phase.g"),
            (GOOD.replace(r#""t_max": 20"#, r#""t_max": 20, "tmax": 3"#), "tmax"),
            (GOOD.replace(r#""sigma_t": 0.2"#, r#""sigma_t": 0.05"#), "sigma_t"),
            (
                GOOD.replace(r#""inner_angle": 20"#, r#""inner_angle": 40"#),
                "outer_angle",
            ),
            (
                GOOD.replace(r#""direction": [0,0,1]"#, r#""direction": [0,0,0]"#),
                "ray.direction",
            ),
            (GOOD.replace(r#""method": "auto""#, r#""method": "magic""#), "method"),
            (GOOD.replace(r#""tolerance": 1e-6"#, r#""tolerance": 2"#), "tolerance"),
            (GOOD.replace(r#""origin": [0,0,0]"#, r#""origin": [0,0]"#), "ray.origin"),
            (GOOD[..40].to_string(), "column"),
            (
                GOOD.replace(r#""position": [1,0,5]"#, r#""position": [0,0,5]"#),
                "light.position",
            ),
        ];
        for (q, field) in cases {
            let e = error_of(&q);
            assert!(e.contains(field), "{field}: {e}");
        }
    }

    use proptest::prelude::*;

    /// Every byte string, and every single-character mutation of a valid
    /// query, answers one line of JSON (a value or an error) without panicking.
    fn no_panic(text: &str) -> Result<(), TestCaseError> {
        let (s, ok) = answer_line(text, 1, &none());
        let v: Value = serde_json::from_str(&s).map_err(|e| TestCaseError::fail(format!("{e}: {s}")))?;
        if ok {
            let r = &v["radiance"];
            let finite = |x: &Value| x.as_f64().is_some_and(|f| f.is_finite() && f >= 0.0);
            prop_assert!(finite(r) || r.as_array().is_some_and(|a| a.iter().all(finite)), "{s}");
        } else {
            prop_assert!(v["error"].is_string(), "{s}");
        }
        Ok(())
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(512))]
        #[test]
        fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..300)) {
            no_panic(&String::from_utf8_lossy(&bytes))?;
        }

        #[test]
        fn mutated_queries_never_panic(pos in 0usize..GOOD.len(), c in prop_oneof![Just('0'), Just('-'), Just('9'), Just('e'), Just('"'), Just('}'), Just(','), Just('.'), Just('1'), any::<char>()]) {
            let mut q: Vec<char> = GOOD.chars().collect();
            let i = pos % q.len();
            q[i] = c;
            no_panic(&q.into_iter().collect::<String>())?;
        }

        #[test]
        fn numbers_anywhere_never_panic(x in prop_oneof![any::<f64>(), Just(0.0), Just(-1.0), Just(1e308), Just(-1e-308), Just(1e-320)]) {
            // every numeric field replaced by x in turn
            for field in [r#""sigma_s": 0.1"#, r#""sigma_t": 0.2"#, r#""g": 0.9"#, r#""t_max": 20"#, r#""intensity": 10"#, r#""inner_angle": 20"#, r#""outer_angle": 30"#, r#""tolerance": 1e-6"#] {
                let key = field.split(':').next().unwrap();
                let num = if x.is_finite() { format!("{x:e}") } else { "1e999".to_string() };
                no_panic(&GOOD.replace(field, &format!("{key}: {num}")))?;
            }
        }
    }

    /// The long run (`cargo test -p airlight-cli -- --ignored`): 20 000 cases.
    #[test]
    #[ignore]
    fn arbitrary_lines_never_panic_long() {
        let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig::with_cases(20_000));
        runner
            .run(&proptest::collection::vec(any::<u8>(), 0..400), |b| {
                no_panic(&String::from_utf8_lossy(&b))
            })
            .unwrap();
        runner
            .run(&(0usize..GOOD.len(), any::<char>()), |(pos, c)| {
                let mut q: Vec<char> = GOOD.chars().collect();
                q[pos % GOOD.chars().count()] = c;
                no_panic(&q.into_iter().collect::<String>())
            })
            .unwrap();
    }

    #[test]
    fn overrides_win_over_the_line() {
        let ov = Overrides::parse(Some("reference"), None).unwrap();
        let (s, _) = answer_line(GOOD, 1, &ov);
        assert!(s.contains("\"reference\""), "{s}");
        let ov = Overrides::parse(Some(r#"{"type": "gauss_legendre", "nodes": 8}"#), None).unwrap();
        let (s, _) = answer_line(GOOD, 1, &ov);
        assert!(s.contains("gauss_legendre"), "{s}");
        assert!(Overrides::parse(Some("nope"), None).is_err());
        assert!(Overrides::parse(None, Some(0.0)).is_err());
    }
}
