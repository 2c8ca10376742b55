//! `airlight render` of glTF scenes (issue 12): the example stage as
//! `.gltf`, `.glb` and sidecar, `--camera` and `--medium`, and bad input
//! (missing or malformed files, a camera that does not exist, unsupported
//! primitives, a sidecar naming a missing glTF): one line of error naming
//! the file and the node / mesh / primitive, exit status 2, never a panic.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod common;

use common::{scratch, BIN};

const MEDIUM: &str = r#"{"sigma_s": 0.05, "sigma_t": 0.06, "phase": {"type": "hg", "g": 0.55}}"#;

fn examples() -> PathBuf {
    common::examples().join("gltf")
}

fn run(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().expect("run airlight")
}

/// `airlight render SCENE -o OUT --width 16 EXTRA...`.
fn render(scene: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut a = vec![
        "render",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--width",
        "16",
    ];
    a.extend_from_slice(extra);
    run(&a)
}

/// Asserts exit status 2, one line of error with every needle, no output.
fn rejected(scene: &Path, extra: &[&str], needles: &[&str]) {
    let out = scene.with_extension("exr");
    let o = render(scene, &out, extra);
    let e = common::stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert_eq!(e.trim_end().lines().count(), 1, "not one line: {e}");
    for n in needles {
        assert!(e.contains(n), "{e:?} lacks {n:?}");
    }
    assert!(!out.exists());
}

/// The example stage as glTF JSON, to edit.
fn stage_json() -> serde_json::Value {
    serde_json::from_str(&fs::read_to_string(examples().join("stage.gltf")).unwrap()).unwrap()
}

/// Writes `doc` as `name` in `dir`, beside a copy of stage.bin.
fn write_gltf(dir: &Path, name: &str, doc: &serde_json::Value) -> PathBuf {
    fs::copy(examples().join("stage.bin"), dir.join("stage.bin")).unwrap();
    let p = dir.join(name);
    fs::write(&p, serde_json::to_string_pretty(doc).unwrap()).unwrap();
    p
}

#[test]
fn the_example_renders_as_gltf_glb_and_sidecar() {
    let d = scratch("ok");
    for (scene, extra) in [
        ("stage.gltf", vec!["--medium", MEDIUM]),
        ("stage.glb", vec!["--medium", MEDIUM, "--camera", "front_of_house"]),
        ("stage.toml", vec![]),
    ] {
        let out = d.join(format!("{scene}.exr"));
        let o = render(&examples().join(scene), &out, &extra);
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{scene}: {e}");
        assert!(e.contains("16x9 x 1 spp"), "{scene}: {e}");
        assert!(out.exists());
    }
}

#[test]
fn missing_and_malformed_files() {
    let d = scratch("files");
    rejected(&d.join("none.gltf"), &["--medium", MEDIUM], &["none.gltf: cannot read"]);
    let p = d.join("bad.gltf");
    fs::write(&p, "{\"asset\": {\"version\": \"2.0\"},\n  \"nodes\": [}").unwrap();
    rejected(&p, &["--medium", MEDIUM], &["bad.gltf:2:", "malformed glTF JSON"]);
    let glb = fs::read(examples().join("stage.glb")).unwrap();
    let p = d.join("cut.glb");
    fs::write(&p, &glb[..glb.len() / 2]).unwrap();
    rejected(&p, &["--medium", MEDIUM], &["cut.glb: ", "GLB"]);
    // An external buffer that is not there.
    let p = d.join("nobin.gltf");
    fs::write(&p, serde_json::to_string(&stage_json()).unwrap()).unwrap();
    rejected(
        &p,
        &["--medium", MEDIUM],
        &["nobin.gltf: buffers[0].uri: ", "stage.bin: cannot read"],
    );
    // Not glTF at all.
    let p = d.join("text.glb");
    fs::write(&p, "hello").unwrap();
    rejected(&p, &["--medium", MEDIUM], &["text.glb:1:1: malformed glTF JSON"]);
}

#[test]
fn a_camera_that_does_not_exist() {
    rejected(
        &examples().join("stage.glb"),
        &["--medium", MEDIUM, "--camera", "balcony"],
        &[
            "stage.glb: --camera / camera.name: no camera named \"balcony\"",
            "\"front_of_house\"",
        ],
    );
    // --camera on a scene without glTF cameras.
    rejected(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/stage.toml"),
        &["--camera", "front_of_house"],
        &["--camera: \"front_of_house\": only a glTF scene"],
    );
}

#[test]
fn unsupported_primitives_and_lights_are_named() {
    let d = scratch("prims");
    let mut doc = stage_json();
    doc["meshes"][6]["primitives"][0]["mode"] = 1.into();
    let p = write_gltf(&d, "lines.gltf", &doc);
    rejected(
        &p,
        &["--medium", MEDIUM],
        &[
            "lines.gltf: ",
            "nodes[6] \"mirror_ball\"",
            "meshes[6] \"mirror_ball\" primitives[0]: mode Lines is not supported",
        ],
    );
    let mut doc = stage_json();
    doc["extensions"]["KHR_lights_punctual"]["lights"][1] = serde_json::json!({"type": "directional", "name": "sun"});
    let p = write_gltf(&d, "sun.gltf", &doc);
    rejected(
        &p,
        &["--medium", MEDIUM],
        &["KHR_lights_punctual.lights[1] \"sun\": directional lights are not supported"],
    );
}

#[test]
fn a_bare_gltf_needs_a_medium() {
    rejected(
        &examples().join("stage.gltf"),
        &[],
        &["stage.gltf: medium: glTF has no fog", "--medium"],
    );
    rejected(
        &examples().join("stage.gltf"),
        &["--medium", r#"{"sigma_s": 0.1, "sigma_t": 0.05}"#],
        &["--medium: "],
    );
}

#[test]
fn a_sidecar_naming_a_missing_gltf() {
    let d = scratch("sidecar");
    let p = d.join("s.toml");
    fs::write(&p, "gltf = \"gone.glb\"\n\n[medium]\nsigma_s = 0.05\nsigma_t = 0.06\n").unwrap();
    rejected(&p, &[], &["s.toml:1:8: gltf: ", "gone.glb: cannot read"]);
    // A sidecar's own mistakes keep their positions.
    fs::copy(examples().join("stage.glb"), d.join("stage.glb")).unwrap();
    fs::write(&p, "gltf = \"stage.glb\"\n\n[medium]\nsigma_s = 0.5\nsigma_t = 0.06\n").unwrap();
    rejected(&p, &[], &["s.toml:3:1: medium: "]);
    fs::write(
        &p,
        "gltf = \"stage.glb\"\n\n[medium]\nsigma_s = 0.05\nsigma_t = 0.06\n[camera]\nname = \"x\"\n",
    )
    .unwrap();
    rejected(&p, &[], &["no camera named \"x\""]);
}
