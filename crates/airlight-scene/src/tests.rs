//! Tests of the whole path: parse, errors with positions, overrides, animation, fuzz.

use std::path::Path;

use airlight_core::Method;

use crate::file::ObjectField;
use crate::spec::MethodField;
use crate::*;

const MINIMAL: &str = r#"
[camera]
position = [0.0, 1.6, -6.0]
look_at  = [0.0, 1.0, 0.0]
fov_y    = 50.0
width    = 16
height   = 9

[medium]
sigma_s = [0.04, 0.04, 0.045]
sigma_t = [0.05, 0.05, 0.055]
phase   = { type = "hg", g = 0.8 }

[[lights]]
type = "spot"
position  = [0.0, 4.0, 0.0]
direction = [0.0, -1.0, 0.2]
intensity = [200.0, 150.0, 100.0]
profile   = { type = "cone", inner_angle = 15.0, outer_angle = 25.0 }

[[objects]]
type = "plane"
point  = [0.0, 0.0, 0.0]
normal = [0.0, 1.0, 0.0]
albedo = [0.5, 0.5, 0.5]

[render]
method = "auto"
tolerance = 1e-4
samples_per_pixel = 1
background = [0.0, 0.0, 0.0]
"#;

fn toml_err(text: &str) -> SceneError {
    parse(text, Format::Toml, "s.toml").unwrap_err()
}

#[test]
fn conventions_example_parses() {
    let s = parse(MINIMAL, Format::Toml, "s.toml").unwrap();
    assert_eq!(s.camera.0.width(), 16);
    assert_eq!(s.lights.len(), 1);
    assert_eq!(s.render.settings.method, Method::Auto { tolerance: 1e-4 });
    let sc = build(s, None, "s.toml", &Overrides::default()).unwrap();
    assert_eq!(sc.planes.len(), 1);
}

#[test]
fn default_scene_parses_and_builds() {
    let s = parse(DEFAULT_SCENE, Format::Toml, DEFAULT_SCENE_NAME).unwrap();
    build(s, Some(Path::new("../../examples")), "stage", &Overrides::default()).unwrap();
}

#[test]
fn json_scene_parses() {
    let v: toml::Value = toml::from_str(MINIMAL).unwrap();
    let json = serde_json::to_string_pretty(&v).unwrap();
    let s = parse(&json, Format::Json, "s.json").unwrap();
    assert_eq!(s.camera.0.height(), 9);
}

#[test]
fn errors_name_line_column_and_field() {
    let e = toml_err(&MINIMAL.replace("fov_y    = 50.0", "fov_y    = 180.0"));
    assert_eq!(e.path.as_deref(), Some("camera"));
    assert!(e.message.contains("camera.fov_y"), "{e}");
    assert_eq!(e.position.map(|p| p.0), Some(2), "{e}");

    let e = toml_err(&MINIMAL.replace("sigma_s = [0.04, 0.04, 0.045]", "sigma_s = [0.04, 0.04, 0.06]"));
    assert!(e.message.contains("medium.sigma_t"), "{e}");

    let e = toml_err(&MINIMAL.replace("albedo = [0.5, 0.5, 0.5]", "albedo = [0.5, 0.5, 0.5]\ncolour = 1"));
    assert!(e.message.contains("unknown field `colour`"), "{e}");
    assert!(e.path.as_deref().unwrap_or("").starts_with("objects[0]"), "{e}");

    let e = toml_err(&MINIMAL.replace("width    = 16\n", ""));
    assert!(e.message.contains("missing field `width`"), "{e}");

    let e = toml_err(&MINIMAL.replace("width    = 16", "width    = \"16\""));
    assert!(e.path.as_deref() == Some("camera.width"), "{e}");
    assert_eq!(e.position, Some((6, 12)), "{e}");

    let e = toml_err(&MINIMAL.replace("[render]", "[render"));
    assert!(e.position.is_some(), "{e}");

    let e = toml_err(&MINIMAL.replace("g = 0.8", "g = 1.0"));
    assert!(e.message.contains("medium.phase.g"), "{e}");

    let e = toml_err(&MINIMAL.replace("inner_angle = 15.0", "inner_angle = 25.0"));
    assert!(e.message.contains("outer_angle"), "{e}");
    assert_eq!(e.path.as_deref(), Some("lights[0]"), "{e}");

    let e = toml_err(&MINIMAL.replace("height   = 9", "height   = 16385"));
    assert!(e.message.contains("camera.height"), "{e}");

    let e = toml_err(&MINIMAL.replace("normal = [0.0, 1.0, 0.0]", "normal = [0.0, 0.0, 0.0]"));
    assert!(e.message.contains("normal"), "{e}");

    let e = toml_err(&MINIMAL.replace("fov_y    = 50.0", "fov_y    = nan"));
    assert!(e.message.contains("camera.fov_y"), "{e}");

    let e = toml_err(&MINIMAL.replace("samples_per_pixel = 1", "samples_per_pixel = 0"));
    assert!(e.message.contains("samples_per_pixel"), "{e}");
}

#[test]
fn json_errors_have_line_and_column() {
    let e = parse(
        "{\"camera\": {\"position\": [0, 0, 0],\n \"look_at\": 3}}",
        Format::Json,
        "s.json",
    )
    .unwrap_err();
    assert_eq!(e.path.as_deref(), Some("camera.look_at"));
    assert_eq!(e.position.map(|p| p.0), Some(2));
    let e = parse("{\"camera\": ", Format::Json, "s.json").unwrap_err();
    assert!(e.position.is_some(), "{e}");
    let e = parse("{} x", Format::Json, "s.json").unwrap_err();
    assert!(e.to_string().starts_with("s.json:"), "{e}");
}

#[test]
fn overrides_apply() {
    let s = parse(MINIMAL, Format::Toml, "s.toml").unwrap();
    let o = Overrides {
        width: Some(32),
        method: Some(MethodField {
            method: Method::Reference,
            has_tolerance: false,
        }),
        ..Default::default()
    };
    let sc = build(s, None, "s.toml", &o).unwrap();
    assert_eq!((sc.camera.width(), sc.camera.height()), (32, 18));
    assert_eq!(sc.settings.method, Method::Reference);
    let s = parse(MINIMAL, Format::Toml, "s.toml").unwrap();
    let o = Overrides {
        tolerance: Some(1e-3),
        ..Default::default()
    };
    assert_eq!(
        build(s, None, "s.toml", &o).unwrap().settings.method,
        Method::Auto { tolerance: 1e-3 }
    );
    let s = parse(MINIMAL, Format::Toml, "s.toml").unwrap();
    let o = Overrides {
        frame: Some(3),
        ..Default::default()
    };
    assert!(build(s, None, "s.toml", &o)
        .unwrap_err()
        .to_string()
        .contains("--frame"));
}

#[test]
fn volumetric_shadows_render_table_light_and_flag() {
    // A ball in the spot's beam: its shadow darkens the fog below it.
    let ball = "[[objects]]\ntype = \"sphere\"\ncenter = [0.0, 2.5, 0.1]\nradius = 0.4\nalbedo = 0.5\n";
    let text = format!("{MINIMAL}\n{ball}");
    let load =
        |text: &str, o: &Overrides| build(parse(text, Format::Toml, "s.toml").unwrap(), None, "s.toml", o).unwrap();
    let on = load(&text, &Overrides::default());
    assert!(on.settings.volumetric_shadows && on.volumetric_shadows_of(0));
    assert!(on.has_volumetric_shadows());
    let bare = MINIMAL.replace(
        "[[objects]]\ntype = \"plane\"\npoint  = [0.0, 0.0, 0.0]\nnormal = [0.0, 1.0, 0.0]\nalbedo = [0.5, 0.5, 0.5]\n",
        "",
    );
    assert!(!bare.contains("[[objects]]"));
    let bare = load(&bare, &Overrides::default());
    assert!(
        bare.volumetric_shadows_of(0) && !bare.has_volumetric_shadows(),
        "no objects, no shadows"
    );
    let flag = load(
        &text,
        &Overrides {
            no_volumetric_shadows: true,
            ..Default::default()
        },
    );
    assert!(!flag.volumetric_shadows_of(0) && !flag.has_volumetric_shadows());
    let table = load(
        &text.replace(
            "background = [0.0, 0.0, 0.0]",
            "background = [0.0, 0.0, 0.0]\nvolumetric_shadows = false",
        ),
        &Overrides::default(),
    );
    assert!(!table.settings.volumetric_shadows);
    let light = load(
        &text.replace(
            "outer_angle = 25.0 }",
            "outer_angle = 25.0 }\nvolumetric_shadows = false",
        ),
        &Overrides::default(),
    );
    assert!(light.settings.volumetric_shadows && !light.volumetric_shadows_of(0));
    assert!(!light.has_volumetric_shadows());
    // Looking down through the shadow below the ball.
    let (o, d) = ([0.6, 1.8, -1.0], [-0.5, -0.3, 0.8]);
    let d = airlight_core::math::normalize(d).unwrap();
    let a = on.trace(o, d).unwrap().airlight[0];
    let b = flag.trace(o, d).unwrap().airlight[0];
    assert!(a < 0.95 * b, "{a} vs {b}");
    assert_eq!(table.trace(o, d).unwrap(), flag.trace(o, d).unwrap());
    assert_eq!(light.trace(o, d).unwrap(), flag.trace(o, d).unwrap());
    let bad = text.replace(
        "background = [0.0, 0.0, 0.0]",
        "background = [0.0, 0.0, 0.0]\nvolumetric_shadows = 3",
    );
    assert!(parse(&bad, Format::Toml, "s.toml")
        .unwrap_err()
        .to_string()
        .contains("volumetric_shadows"));
}

#[test]
fn animation_spins_lights_about_the_pivot() {
    let text = format!("{MINIMAL}\n[animation]\nframes = 4\nlights = [0]\npivot = [0.0, 0.0, 1.0]\n");
    let s = parse(&text, Format::Toml, "s.toml").unwrap();
    let sc = build(
        s,
        None,
        "s.toml",
        &Overrides {
            frame: Some(1),
            ..Default::default()
        },
    )
    .unwrap();
    let p = sc.lights[0].0.position();
    // (0, 4, 0) relative (0, 4, -1) turned 90 degrees: (-1, 4, 0) + pivot.
    assert!(
        (p[0] + 1.0).abs() < 1e-12 && (p[1] - 4.0).abs() < 1e-12 && (p[2] - 1.0).abs() < 1e-12,
        "{p:?}"
    );
    let bad = format!("{MINIMAL}\n[animation]\nframes = 4\nlights = [1]\n");
    assert!(toml_err(&bad).to_string().contains("animation.lights"));
}

mod fuzz {
    use super::*;
    use proptest::prelude::*;

    fn mutate(text: &str, edits: &[(usize, u8, u8)]) -> String {
        let mut b = text.as_bytes().to_vec();
        for &(pos, op, byte) in edits {
            if b.is_empty() {
                break;
            }
            let p = pos % b.len();
            match op % 3 {
                0 => b[p] = byte,
                1 => {
                    b.remove(p);
                }
                _ => b.insert(p, byte),
            }
        }
        String::from_utf8_lossy(&b).into_owned()
    }

    fn check(text: &str) {
        for f in [Format::Toml, Format::Json] {
            if let Ok(s) = parse(text, f, "fuzz") {
                // Mesh paths would touch the file system: build the rest.
                let mut s = s;
                s.objects.retain(|o| matches!(o, ObjectField::Ready(_)));
                let _ = build(s, None, "fuzz", &Overrides::default());
            }
        }
    }

    fn json_minimal() -> String {
        let v: toml::Value = toml::from_str(MINIMAL).unwrap();
        serde_json::to_string_pretty(&v).unwrap()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]
        #[test]
        fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..512)) {
            check(&String::from_utf8_lossy(&bytes));
        }

        #[test]
        fn mutated_scenes_never_panic(edits in proptest::collection::vec((any::<usize>(), any::<u8>(), 32u8..127), 1..8)) {
            check(&mutate(MINIMAL, &edits));
            check(&mutate(&json_minimal(), &edits));
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(20000))]
        #[test]
        #[ignore = "long fuzz run: cargo test -p airlight-cli -- --ignored"]
        fn mutated_scenes_never_panic_long(edits in proptest::collection::vec((any::<usize>(), any::<u8>(), any::<u8>()), 1..16)) {
            check(&mutate(MINIMAL, &edits));
            check(&mutate(&json_minimal(), &edits));
            check(&mutate(DEFAULT_SCENE, &edits));
        }
    }
}
