//! Issue 12's check: the TOML stage and its glTF export render the same
//! image. `examples/gltf/` is written by `examples/generators/stage_gltf.py`:
//! `stage_meshes.toml` (the stage as glTF holds it, in TOML with OBJ meshes),
//! `stage.gltf` (external buffer), `stage.glb` and the sidecar `stage.toml`.
//! Rendered at 64 x 36 through the core's per-pixel function, every pixel
//! and channel must agree to 1e-6 relative.

use std::path::{Path, PathBuf};
use std::time::Instant;

use airlight_core::scene::Scene;
use airlight_scene::spec::MediumField;
use airlight_scene::Overrides;

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/gltf")
        .join(name)
}

fn small() -> Overrides {
    Overrides {
        width: Some(64),
        height: Some(36),
        ..Default::default()
    }
}

fn render(scene: &Scene) -> Vec<[f64; 3]> {
    let (w, h) = (scene.camera.width(), scene.camera.height());
    let mut img = Vec::with_capacity((w * h) as usize);
    for j in 0..h {
        for i in 0..w {
            img.push(scene.pixel(i, j).unwrap().radiance());
        }
    }
    img
}

/// The largest relative difference over pixels and channels (absolute
/// where the reference is below 1e-300), and the mean pixel value.
fn max_rel(a: &[[f64; 3]], b: &[[f64; 3]]) -> (f64, f64) {
    assert_eq!(a.len(), b.len());
    let mut worst: f64 = 0.0;
    let mut sum = 0.0;
    for (p, q) in a.iter().zip(b) {
        for c in 0..3 {
            let d = (p[c] - q[c]).abs() / p[c].abs().max(1e-300);
            worst = worst.max(d);
            sum += p[c];
        }
    }
    (worst, sum / (3 * a.len()) as f64)
}

#[test]
fn the_toml_stage_and_its_gltf_export_render_the_same_image() {
    let t = Instant::now();
    let toml = airlight_scene::load_with(Some(&example("stage_meshes.toml")), &small()).unwrap();
    let sidecar = airlight_scene::load_with(Some(&example("stage.toml")), &small()).unwrap();
    let medium = MediumField::from_arg(
        r#"{"sigma_s": [0.050, 0.052, 0.056], "sigma_t": [0.060, 0.062, 0.066], "phase": {"type": "hg", "g": 0.55}}"#,
    )
    .unwrap();
    let bare = airlight_scene::load_with(
        Some(&example("stage.gltf")),
        &Overrides {
            medium: Some(medium),
            ..small()
        },
    )
    .unwrap();
    assert_eq!(toml.lights.len(), 4);
    assert_eq!(sidecar.lights.len(), 4);
    assert_eq!(toml.albedo.len(), 7);
    let a = render(&toml);
    let (_, mean) = max_rel(&a, &a);
    assert!(mean > 1e-3, "the image is dark: mean {mean}");
    for (name, s) in [("stage.toml (sidecar, stage.glb)", &sidecar), ("stage.gltf", &bare)] {
        let b = render(s);
        let (d, _) = max_rel(&a, &b);
        eprintln!("{name}: max relative pixel difference {d:e} against stage_meshes.toml");
        assert!(d <= 1e-6, "{name}: {d:e}");
    }
    eprintln!("3 loads and 3 renders at 64x36 in {:.2} s", t.elapsed().as_secs_f64());
}

#[test]
fn the_built_scenes_are_the_same_numbers() {
    // Beyond the image: the camera, lights and triangles are equal.
    let toml = airlight_scene::load_with(Some(&example("stage_meshes.toml")), &small()).unwrap();
    let glb = airlight_scene::load_with(Some(&example("stage.toml")), &small()).unwrap();
    assert_eq!(toml.camera, glb.camera);
    assert_eq!(toml.lights, glb.lights);
    assert_eq!(toml.albedo, glb.albedo);
    assert_eq!(toml.bvh, glb.bvh);
}

#[test]
fn the_export_keeps_the_stage_where_it_was() {
    // The glTF's float32 quaternions turn -Z to where the stage's lights and
    // camera point (a wrong quaternion convention would pass the equality
    // above, since the generator copies the loader's arithmetic).
    let stage = airlight_scene::load_with(None, &small()).unwrap();
    let glb = airlight_scene::load_with(Some(&example("stage.toml")), &small()).unwrap();
    let close = |a: [f64; 3], b: [f64; 3], tol: f64| (0..3).all(|k| (a[k] - b[k]).abs() <= tol);
    assert!(close(stage.camera.forward(), glb.camera.forward(), 1e-6));
    assert!(close(stage.camera.up(), glb.camera.up(), 1e-6));
    assert!(close(stage.camera.position(), glb.camera.position(), 1e-6));
    assert!((stage.camera.fov_y() - glb.camera.fov_y()).abs() < 1e-5);
    for ((a, ia), (b, ib)) in stage.lights.iter().zip(&glb.lights) {
        assert!(close(a.position(), b.position(), 1e-6));
        assert!(close(a.axis(), b.axis(), 1e-6), "{:?} vs {:?}", a.axis(), b.axis());
        assert!(close(*ia, *ib, 1e-4));
    }
}

#[test]
fn the_street_sidecar_turns_the_lanterns_into_ies_profiles() {
    let street = airlight_scene::load_with(Some(&example("street.toml")), &small()).unwrap();
    assert_eq!(street.lights.len(), 6);
    for (l, i) in &street.lights {
        assert!(
            matches!(l.profile(), airlight_core::Profile::Tabulated(_)),
            "{:?}",
            l.profile()
        );
        assert_eq!(*i, [1.0f32, 0.73, 0.35].map(|c| c as f64 * 250.0)); // color * intensity, f32 colour
        assert!((l.axis()[1] + 1.0).abs() < 1e-12, "{:?}", l.axis());
    }
    // A name that no glTF light has, and a profile on a point light.
    let dir = std::env::temp_dir().join(format!("airlight-gltf-patch-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(example("street.glb"), dir.join("street.glb")).unwrap();
    let side = dir.join("s.toml");
    let text = "gltf = \"street.glb\"\n[medium]\nsigma_s = 0.04\nsigma_t = 0.05\n[gltf_lights.lamp]\nvolumetric_shadows = false\n";
    std::fs::write(&side, text).unwrap();
    let e = airlight_scene::load(&side).unwrap_err().to_string();
    assert!(
        e.contains("gltf_lights.lamp: ") && e.contains("has no light named \"lamp\""),
        "{e}"
    );
    let text = text.replace(
        "[gltf_lights.lamp]\nvolumetric_shadows = false",
        "[gltf_lights.lantern]\nprofile = { type = \"cone\", inner_angle = 50.0, outer_angle = 40.0 }",
    );
    std::fs::write(&side, text).unwrap();
    let e = airlight_scene::load(&side).unwrap_err().to_string();
    assert!(
        e.contains("gltf_lights.lantern.profile: ") && e.contains("outer_angle"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
