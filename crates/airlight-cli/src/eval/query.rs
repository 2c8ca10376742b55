//! One query line (conventions.md section 5) parsed and validated, with the
//! command line's `--method` and `--tolerance` applied; errors name the
//! field's path in the query and, for syntax errors, the column.

use airlight_core::scene::shadow::Occluder;
use airlight_core::scene::Transform;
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
    #[serde(default)]
    occluders: Vec<OccluderSpec>,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum ScaleSpec {
    Uniform(f64),
    Xyz([f64; 3]),
}

/// An occluder of the query (conventions.md section 5): the scene's objects.
#[derive(Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
enum OccluderSpec {
    Plane {
        point: [f64; 3],
        normal: [f64; 3],
    },
    Sphere {
        center: [f64; 3],
        radius: f64,
    },
    Box {
        min: [f64; 3],
        max: [f64; 3],
        translate: Option<[f64; 3]>,
        rotate_y: Option<f64>,
        scale: Option<ScaleSpec>,
    },
    Triangles {
        vertices: Vec<[[f64; 3]; 3]>,
    },
}

/// The validated occluders of a query, `occluders[k]` naming the bad one.
fn occluders(specs: Vec<OccluderSpec>) -> Result<Vec<Occluder>, String> {
    let mut out = Vec::new();
    for (k, o) in specs.into_iter().enumerate() {
        let at = |e: String| format!("occluders[{k}]: {e}");
        let start = out.len();
        match o {
            OccluderSpec::Plane { point, normal } => out.push(Occluder::Plane { point, normal }),
            OccluderSpec::Sphere { center, radius } => out.push(Occluder::Sphere { center, radius }),
            OccluderSpec::Box {
                min,
                max,
                translate,
                rotate_y,
                scale,
            } => {
                let scale = match scale {
                    None => [1.0; 3],
                    Some(ScaleSpec::Uniform(s)) => [s; 3],
                    Some(ScaleSpec::Xyz(s)) => s,
                };
                let transform = Transform::new(translate.unwrap_or([0.0; 3]), rotate_y.unwrap_or(0.0), scale)
                    .map_err(|e| at(e.to_string()))?;
                out.push(Occluder::Box { min, max, transform });
            }
            OccluderSpec::Triangles { vertices } => out.extend(vertices.into_iter().map(Occluder::Triangle)),
        }
        for o in &out[start..] {
            o.validate().map_err(|e| at(e.to_string()))?;
        }
    }
    Ok(out)
}

/// A parsed, validated query.
pub struct Parsed {
    pub ray: Ray,
    pub medium: MediumField,
    pub light: LightField,
    pub method: Method,
    /// The occluders whose volumetric shadows apply (empty when the light's
    /// `volumetric_shadows` is false).
    pub occluders: Vec<Occluder>,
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
    let mut occ = occluders(q.occluders)?;
    if !light.volumetric_shadows {
        occ.clear();
    }
    Ok(Parsed {
        ray,
        medium: q.medium,
        light,
        method,
        occluders: occ,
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
    use airlight_core::scene::shadow::airlight_occluded;
    use airlight_core::{Light, Medium};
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

    fn radiance_of(q: &str) -> f64 {
        let (s, ok) = answer_line(q, 1, &none());
        assert!(ok, "{s}");
        serde_json::from_str::<Value>(&s).unwrap()["radiance"].as_f64().unwrap()
    }

    /// A point light above a ray, a sphere between them.
    const SHADOWED: &str = r#"{"ray": {"origin": [-10,-2,0], "direction": [1,0,0], "t_max": 20}, "medium": {"sigma_s": 0.1, "sigma_t": 0.2}, "light": {"type": "point", "position": [0,3,0], "intensity": 10}, "method": "auto", "tolerance": 1e-8, "occluders": [{"type": "sphere", "center": [0,1,0], "radius": 0.5}]}"#;

    #[test]
    fn occluders_darken_and_match_the_core() {
        let open = radiance_of(&SHADOWED.replace(
            r#", "occluders": [{"type": "sphere", "center": [0,1,0], "radius": 0.5}]"#,
            "",
        ));
        let shadowed = radiance_of(SHADOWED);
        assert!(shadowed < 0.9 * open, "{shadowed} vs {open}");
        let ray = Ray::new([-10.0, -2.0, 0.0], [1.0, 0.0, 0.0], 0.0, 20.0).unwrap();
        let m = Medium::new(0.1, 0.2, airlight_core::Phase::Isotropic).unwrap();
        let l = Light::point([0.0, 3.0, 0.0]).unwrap();
        let occ = [Occluder::Sphere {
            center: [0.0, 1.0, 0.0],
            radius: 0.5,
        }];
        let want = airlight_occluded(&ray, &m, &l, &occ, &Method::Auto { tolerance: 1e-8 }).unwrap();
        assert_eq!(shadowed, 10.0 * want.value);
        // The light's own switch turns them off.
        let off = SHADOWED.replace(
            r#""intensity": 10}"#,
            r#""intensity": 10, "volumetric_shadows": false}"#,
        );
        assert_eq!(radiance_of(&off), open);
        // Every kind parses; a plane below the ray and a box and triangles above it.
        let all = SHADOWED.replace(
            r#"{"type": "sphere", "center": [0,1,0], "radius": 0.5}"#,
            r#"{"type": "plane", "point": [0,-5,0], "normal": [0,1,0]}, {"type": "box", "min": [-1,0,-1], "max": [1,1,1], "translate": [3,0,0], "rotate_y": 30, "scale": 0.5}, {"type": "triangles", "vertices": [[[-4,1,-1],[-3,1,1],[-5,1,1]]]}"#,
        );
        let v = radiance_of(&all);
        assert!(v < open && v > 0.0, "{v} vs {open}");
    }

    #[test]
    fn bad_occluders_name_the_field_and_position() {
        let cases = [
            (SHADOWED.replace(r#""radius": 0.5"#, r#""radius": -1"#), "occluders[0]: occluders.radius"),
            (SHADOWED.replace(r#""type": "sphere""#, r#""type": "cone""#), "occluders[0]"),
            (SHADOWED.replace(r#""radius": 0.5"#, r#""radius": 0.5, "colour": 1"#), "colour"),
            (
                SHADOWED.replace(
                    r#"{"type": "sphere", "center": [0,1,0], "radius": 0.5}"#,
                    r#"{"type": "plane", "point": [0,0,0], "normal": [0,1,0]}, {"type": "box", "min": [1,0,0], "max": [0,1,1]}"#,
                ),
                "occluders[1]: max",
            ),
            (
                SHADOWED.replace(
                    r#"{"type": "sphere", "center": [0,1,0], "radius": 0.5}"#,
                    r#"{"type": "plane", "point": [0,0,0], "normal": [0,0,0]}"#,
                ),
                "occluders[0]: occluders.normal",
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
