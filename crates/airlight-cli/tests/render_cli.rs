//! End-to-end tests of `airlight render`: the binary on real files.
//! Renders are tiny (a few hundred pixels) to keep the default run fast.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod common;

use common::{examples, scratch, stderr, BIN};

fn render(args: &[&str]) -> Output {
    Command::new(BIN)
        .arg("render")
        .args(args)
        .output()
        .expect("run airlight")
}

/// Reads an EXR back: (width, height, channel names, RGB pixels top row first).
fn read_exr(path: &Path) -> (usize, usize, Vec<String>, Vec<[f32; 3]>) {
    let img = exr::prelude::read_all_flat_layers_from_file(path).expect("a readable EXR");
    let layer = &img.layer_data[0];
    let (w, h) = (layer.size.0, layer.size.1);
    let names: Vec<String> = layer.channel_data.list.iter().map(|c| c.name.to_string()).collect();
    let mut px = vec![[0.0f32; 3]; w * h];
    for ch in &layer.channel_data.list {
        let c = match ch.name.to_string().as_str() {
            "R" => 0,
            "G" => 1,
            "B" => 2,
            n => panic!("unexpected channel {n}"),
        };
        let exr::prelude::FlatSamples::F32(v) = &ch.sample_data else {
            panic!("channel {} is not f32", ch.name)
        };
        for (k, s) in v.iter().enumerate() {
            px[k][c] = *s;
        }
    }
    (w, h, names, px)
}

const SCENE: &str = r#"
[camera]
position = [0.0, 1.6, -6.0]
look_at  = [0.0, 1.0, 0.0]
fov_y    = 50.0
width    = 24
height   = 14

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

[[objects]]
type = "mesh"
path = "tri.obj"
translate = [0.0, 0.5, 1.0]
albedo = 0.7

[render]
method = "auto"
tolerance = 1e-4
samples_per_pixel = 1
background = [0.0, 0.0, 0.0]
"#;

const TRI_OBJ: &str = "v -1 0 0\nv 1 0 0\nv 0 1.5 0\nf 1 2 3\n";

/// Writes the test scene (with `edit` applied) and its mesh into `dir`.
fn write_scene(dir: &Path, name: &str, edit: impl Fn(&str) -> String) -> PathBuf {
    fs::write(dir.join("tri.obj"), TRI_OBJ).unwrap();
    let p = dir.join(name);
    fs::write(&p, edit(SCENE)).unwrap();
    p
}

#[test]
fn renders_a_scene_to_a_readable_exr_and_png() {
    let d = scratch("ok");
    let scene = write_scene(&d, "s.toml", |s| s.to_string());
    let out = d.join("out.exr");
    let png = d.join("out.png");
    let o = render(&[
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--png",
        png.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (w, h, names, px) = read_exr(&out);
    assert_eq!((w, h), (24, 14));
    let mut sorted = names.clone();
    sorted.sort();
    assert_eq!(sorted, ["B", "G", "R"]);
    assert!(px.iter().flatten().all(|v| v.is_finite() && *v >= 0.0));
    assert!(px.iter().any(|p| p[0] > 0.0), "the image is black");
    // The spot lights the floor below the image centre: the bottom half is brighter.
    let mean = |rows: std::ops::Range<usize>| -> f32 {
        rows.flat_map(|j| (0..w).map(move |i| (j, i)))
            .map(|(j, i)| px[j * w + i][0])
            .sum()
    };
    assert!(mean(7..14) > mean(0..7));
    let png_bytes = fs::read(&png).unwrap();
    assert_eq!(&png_bytes[1..4], b"PNG");
    // One summary line on stderr naming the resolution and the method.
    let e = stderr(&o);
    assert!(e.contains("24x14") && e.contains("auto"), "{e}");
    // No temporary files are left.
    let names: Vec<_> = fs::read_dir(&d).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(names.len(), 4, "{names:?}");
}

#[test]
fn no_volumetric_shadows_flag_changes_only_the_air_light_behind_objects() {
    let d = scratch("vs");
    let scene = write_scene(&d, "s.toml", |s| s.to_string());
    let (a, b) = (d.join("on.exr"), d.join("off.exr"));
    let o = render(&[scene.to_str().unwrap(), "-o", a.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = render(&[
        scene.to_str().unwrap(),
        "-o",
        b.to_str().unwrap(),
        "--no-volumetric-shadows",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (_, _, _, on) = read_exr(&a);
    let (_, _, _, off) = read_exr(&b);
    // Shadows only remove light: never brighter, somewhere darker.
    assert!(on.iter().zip(&off).all(|(x, y)| x[0] <= y[0] * (1.0 + 1e-6)));
    assert!(
        on.iter().zip(&off).any(|(x, y)| x[0] < 0.999 * y[0]),
        "no pixel is in a shadow"
    );
}

#[test]
fn json_scene_and_overrides() {
    let d = scratch("json");
    let v: serde_json::Value = {
        let t: toml::Value = toml::from_str(SCENE).unwrap();
        serde_json::to_value(t).unwrap()
    };
    fs::write(d.join("tri.obj"), TRI_OBJ).unwrap();
    let scene = d.join("s.json");
    fs::write(&scene, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    let out = d.join("j.exr");
    let o = render(&[
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--width",
        "12",
        "--method",
        "reference",
        "--spp",
        "4",
        "--threads",
        "1",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (w, h, _, _) = read_exr(&out);
    assert_eq!((w, h), (12, 7));
    assert!(stderr(&o).contains("reference"), "{}", stderr(&o));
}

#[test]
fn default_scene_renders_without_a_file() {
    let d = scratch("default");
    let out = d.join("stage.exr");
    let o = render(&["-o", out.to_str().unwrap(), "--width", "32", "--height", "18"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (w, h, _, px) = read_exr(&out);
    assert_eq!((w, h), (32, 18));
    assert!(px.iter().any(|p| p[1] > 0.0));
}

#[test]
fn every_example_renders_and_the_lighthouse_turns() {
    let d = scratch("examples");
    for s in ["stage", "park", "road", "lighthouse"] {
        let out = d.join(format!("{s}.exr"));
        let scene = examples().join(format!("{s}.toml"));
        let o = render(&[
            scene.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--width",
            "16",
            "--height",
            "9",
        ]);
        assert!(o.status.success(), "{s}: {}", stderr(&o));
    }
    let scene = examples().join("lighthouse.toml");
    let (a, b) = (d.join("f0.exr"), d.join("f16.exr"));
    for (f, out) in [("0", &a), ("16", &b)] {
        let o = render(&[
            scene.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--width",
            "16",
            "--height",
            "9",
            "--frame",
            f,
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    assert_ne!(read_exr(&a).3, read_exr(&b).3, "frame 16 equals frame 0");
}

#[test]
fn frames_render_a_numbered_sequence_on_the_cpu() {
    let d = scratch("frames-cpu");
    let scene = examples().join("lighthouse.toml");
    let small = ["--width", "16", "--height", "9", "--no-volumetric-shadows"];
    let out = d.join("beam.exr");
    let args = [
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--frames",
        "15..=16",
    ];
    let o = render(&[&args[..], &small[..]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    let (f15, f16) = (d.join("beam.0015.exr"), d.join("beam.0016.exr"));
    assert!(f15.exists() && f16.exists() && !out.exists(), "{}", stderr(&o));
    for k in ["frame 15:", "frame 16:", "2 frames"] {
        assert!(stderr(&o).contains(k), "{k}: {}", stderr(&o));
    }
    // each frame is the image --frame K renders
    let single = d.join("single.exr");
    let args = [scene.to_str().unwrap(), "-o", single.to_str().unwrap(), "--frame", "16"];
    let o = render(&[&args[..], &small[..]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(read_exr(&single).3, read_exr(&f16).3);
    assert_ne!(read_exr(&f15).3, read_exr(&f16).3, "the beam did not turn");
    // a run of '#' takes the frame number, padded to its length
    let hashes = d.join("f###.exr");
    let args = [
        scene.to_str().unwrap(),
        "-o",
        hashes.to_str().unwrap(),
        "--frames",
        "7..8",
    ];
    let o = render(&[&args[..], &small[..]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(d.join("f007.exr").exists(), "{}", stderr(&o));
}

#[test]
fn frames_are_checked_before_rendering() {
    let d = scratch("frames-bad");
    let scene = examples().join("lighthouse.toml");
    let out = d.join("x.exr");
    for (range, why) in [
        ("3..3", "empty"),
        ("5..2", "empty"),
        ("a..4", "not a frame number"),
        ("4", "no range"),
        ("0..4294967295", "more than"),
    ] {
        let o = render(&[scene.to_str().unwrap(), "-o", out.to_str().unwrap(), "--frames", range]);
        assert_eq!(o.status.code(), Some(2), "{range}: {}", stderr(&o));
        assert!(
            stderr(&o).contains("--frames") && stderr(&o).contains(why),
            "{range}: {}",
            stderr(&o)
        );
    }
    let o = render(&[
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--frames",
        "0..2",
        "--frame",
        "1",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    // a scene without [animation] has no frames
    let o = render(&["-o", out.to_str().unwrap(), "--width", "8", "--frames", "0..2"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("animation"), "{}", stderr(&o));
    assert!(std::fs::read_dir(&d).unwrap().next().is_none(), "files left behind");
}

#[test]
fn frames_on_the_gpu_print_device_time_and_match_single_frames() {
    let d = scratch("frames-gpu");
    let scene = examples().join("lighthouse.toml");
    let small = [
        "--width",
        "16",
        "--height",
        "9",
        "--no-volumetric-shadows",
        "--backend",
        "gpu",
    ];
    let out = d.join("g.exr");
    let args = [scene.to_str().unwrap(), "-o", out.to_str().unwrap(), "--frames", "0..3"];
    let o = render(&[&args[..], &small[..]].concat());
    if !o.status.success() && std::env::var("AIRLIGHT_REQUIRE_GPU").as_deref() != Ok("1") {
        eprintln!("SKIPPED (no GPU adapter?): {}", stderr(&o));
        return;
    }
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    for k in [
        "device time from",
        "frame 0: device",
        "frame 2: device",
        "3 frames",
        "median device",
        "ms, wall ",
    ] {
        assert!(err.contains(k), "{k}: {err}");
    }
    // frame 2 of the sequence (set_scene on a live renderer) is the image a
    // fresh GPU render of --frame 2 gives
    let single = d.join("one.exr");
    let args = [scene.to_str().unwrap(), "-o", single.to_str().unwrap(), "--frame", "2"];
    let o = render(&[&args[..], &small[..]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    let (a, b) = (read_exr(&d.join("g.0002.exr")).3, read_exr(&single).3);
    assert_eq!(a.len(), b.len());
    for (p, q) in a.iter().zip(&b) {
        for c in 0..3 {
            assert!((p[c] - q[c]).abs() <= 1e-6 * q[c].abs().max(1e-30), "{p:?} vs {q:?}");
        }
    }
    assert_ne!(read_exr(&d.join("g.0000.exr")).3, a, "the beam did not turn");
}

/// A bad input: exit status 2, one line on stderr containing every `needle`,
/// no output file, and an existing output left as it was.
fn assert_rejected(tag: &str, edit: impl Fn(&str) -> String, needles: &[&str]) {
    let d = scratch(tag);
    let scene = write_scene(&d, "bad.toml", edit);
    let out = d.join("out.exr");
    let o = render(&[scene.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{tag}: {e}");
    assert_eq!(e.trim_end().lines().count(), 1, "{tag}: not one line: {e}");
    assert!(!e.contains("panicked"), "{tag}: {e}");
    for n in needles {
        assert!(e.contains(n), "{tag}: {e:?} lacks {n:?}");
    }
    assert!(!out.exists(), "{tag}: an output file was written");
    // An existing file is not touched.
    fs::write(&out, b"old").unwrap();
    let o = render(&[scene.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(fs::read(&out).unwrap(), b"old", "{tag}");
    assert_eq!(fs::read_dir(&d).unwrap().count(), 3, "{tag}: stray files");
}

fn rep(from: &'static str, to: &'static str) -> impl Fn(&str) -> String {
    move |s: &str| {
        assert!(s.contains(from), "{from}");
        s.replacen(from, to, 1)
    }
}

#[test]
fn syntax_error_names_file_line_and_column() {
    let line = SCENE.lines().position(|l| l == "[render]").unwrap() + 1;
    let at = format!("bad.toml:{line}:");
    assert_rejected("syntax", rep("[render]", "[render"), &[&at]);
}

#[test]
fn json_syntax_error_names_line_and_column() {
    let d = scratch("jsonsyntax");
    let scene = d.join("bad.json");
    fs::write(&scene, "{\"camera\": {\n  \"position\": [0, 0,]}}").unwrap();
    let o = render(&[scene.to_str().unwrap(), "-o", d.join("o.exr").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("bad.json:2:"), "{}", stderr(&o));
}

#[test]
fn unknown_field_is_an_error() {
    assert_rejected(
        "unknown",
        rep("fov_y    = 50.0", "fov_y    = 50.0\nfov_x = 3"),
        &["bad.toml:", "camera", "fov_x"],
    );
}

#[test]
fn missing_field_is_an_error() {
    assert_rejected(
        "missing",
        rep("height   = 14\n", ""),
        &["bad.toml:", "camera", "height"],
    );
}

#[test]
fn wrong_type_is_an_error() {
    assert_rejected(
        "type",
        rep("width    = 24", "width    = \"wide\""),
        &["bad.toml:6:", "camera.width"],
    );
}

#[test]
fn negative_sigma_is_an_error() {
    assert_rejected(
        "neg",
        rep("sigma_s = [0.04, 0.04, 0.045]", "sigma_s = [-0.04, 0.04, 0.045]"),
        &["medium.sigma_s"],
    );
}

#[test]
fn scattering_above_extinction_is_an_error() {
    assert_rejected(
        "sts",
        rep("sigma_t = [0.05, 0.05, 0.055]", "sigma_t = [0.03, 0.05, 0.055]"),
        &["medium.sigma_t"],
    );
}

#[test]
fn asymmetry_of_one_is_an_error() {
    assert_rejected("g", rep("g = 0.8", "g = -1.0"), &["medium.phase.g"]);
}

#[test]
fn inner_angle_above_outer_is_an_error() {
    assert_rejected(
        "cone",
        rep("inner_angle = 15.0", "inner_angle = 25.0"),
        &["lights[0]", "outer_angle"],
    );
}

#[test]
fn fov_out_of_range_is_an_error() {
    assert_rejected("fov0", rep("fov_y    = 50.0", "fov_y    = 0.0"), &["camera.fov_y"]);
    assert_rejected("fov180", rep("fov_y    = 50.0", "fov_y    = 180.0"), &["camera.fov_y"]);
}

#[test]
fn zero_vectors_are_errors() {
    assert_rejected(
        "normal",
        rep("normal = [0.0, 1.0, 0.0]", "normal = [0.0, 0.0, 0.0]"),
        &["objects[0]", "normal"],
    );
    assert_rejected(
        "dir",
        rep("direction = [0.0, -1.0, 0.2]", "direction = [0.0, 0.0, 0.0]"),
        &["light.direction"],
    );
    assert_rejected(
        "look",
        rep("look_at  = [0.0, 1.0, 0.0]", "look_at  = [0.0, 1.6, -6.0]"),
        &["camera.look_at"],
    );
}

#[test]
fn bad_resolutions_are_errors() {
    assert_rejected("w0", rep("width    = 24", "width    = 0"), &["camera.width"]);
    assert_rejected("h16385", rep("height   = 14", "height   = 16385"), &["camera.height"]);
    assert_rejected("wneg", rep("width    = 24", "width    = -3"), &["camera.width"]);
}

#[test]
fn nan_values_are_errors() {
    assert_rejected(
        "nanpos",
        rep("position  = [0.0, 4.0, 0.0]", "position  = [nan, 4.0, 0.0]"),
        &["light.position"],
    );
    assert_rejected(
        "nanalb",
        rep("albedo = [0.5, 0.5, 0.5]", "albedo = [0.5, nan, 0.5]"),
        &["albedo"],
    );
}

#[test]
fn missing_obj_is_an_error() {
    assert_rejected(
        "noobj",
        rep("path = \"tri.obj\"", "path = \"nowhere.obj\""),
        &["objects[1].path", "nowhere.obj"],
    );
}

#[test]
fn malformed_obj_is_an_error() {
    let d = scratch("badobj");
    let scene = write_scene(&d, "bad.toml", |s| s.replace("tri.obj", "broken.obj"));
    fs::write(d.join("broken.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 zero\nf 1 2 3\n").unwrap();
    let out = d.join("out.exr");
    let o = render(&[scene.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("broken.obj:3") && e.contains("objects[1].path"), "{e}");
    assert!(!out.exists());
    fs::write(d.join("broken.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n").unwrap();
    let o = render(&[scene.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("broken.obj:4"), "{}", stderr(&o));
}

#[test]
fn unwritable_output_is_an_error_before_rendering() {
    let d = scratch("unwritable");
    let scene = write_scene(&d, "s.toml", |s| s.to_string());
    for out in [d.join("no/such/folder/out.exr"), d.clone()] {
        let o = render(&[scene.to_str().unwrap(), "-o", out.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert_eq!(stderr(&o).trim_end().lines().count(), 1, "{}", stderr(&o));
    }
    let o = render(&[
        scene.to_str().unwrap(),
        "-o",
        d.join("ok.exr").to_str().unwrap(),
        "--png",
        "/no/such/dir/p.png",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        !d.join("ok.exr").exists(),
        "the EXR was written although the PNG path is bad"
    );
}

#[test]
fn bad_command_line_values_are_errors() {
    let d = scratch("cli");
    let scene = write_scene(&d, "s.toml", |s| s.to_string());
    let out = d.join("o.exr");
    let s = scene.to_str().unwrap();
    let o2 = out.to_str().unwrap();
    for args in [
        vec![s, "-o", o2, "--method", "magic"],
        vec![s, "-o", o2, "--tolerance", "2"],
        vec![s, "-o", o2, "--spp", "0"],
        vec![s, "-o", o2, "--width", "0"],
        vec![s, "-o", o2, "--height", "20000"],
        vec![s, "-o", o2, "--frame", "3"],
        vec!["nope.yaml", "-o", o2],
        vec!["missing.toml", "-o", o2],
    ] {
        let o = render(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).contains("panicked"));
        assert!(!out.exists(), "{args:?}");
    }
}

#[test]
fn hundred_thousand_triangle_obj_renders() {
    use std::fmt::Write;
    let d = scratch("bigmesh");
    // A 224 x 224 height field: 100,352 triangles.
    let n = 224;
    let mut obj = String::new();
    for a in 0..=n {
        for b in 0..=n {
            let (x, z) = (a as f64 / n as f64 * 4.0 - 2.0, b as f64 / n as f64 * 4.0 - 2.0);
            writeln!(obj, "v {x} {} {z}", 0.1 * (3.0 * x).sin() * (2.0 * z).cos()).unwrap();
        }
    }
    let id = |a: usize, b: usize| a * (n + 1) + b + 1;
    for a in 0..n {
        for b in 0..n {
            writeln!(obj, "f {} {} {}", id(a, b), id(a + 1, b), id(a + 1, b + 1)).unwrap();
            writeln!(obj, "f {} {} {}", id(a, b), id(a + 1, b + 1), id(a, b + 1)).unwrap();
        }
    }
    fs::write(d.join("terrain.obj"), obj).unwrap();
    let scene = write_scene(&d, "s.toml", |s| s.replace("tri.obj", "terrain.obj"));
    let out = d.join("t.exr");
    let t0 = std::time::Instant::now();
    let o = render(&[
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--width",
        "32",
        "--height",
        "18",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(read_exr(&out).0, 32);
    eprintln!("100k-triangle render: {:?}", t0.elapsed());
}

#[test]
fn backend_flag_is_checked_before_rendering() {
    let dir = scratch("backend");
    let out = dir.join("x.exr");
    let o = render(&["--backend", "tpu", "--width", "8", "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--backend"), "{}", stderr(&o));
    assert!(!out.exists());
    // the GPU evaluates the adaptive series only: a reference render is refused up front
    let o = render(&[
        "--backend",
        "gpu",
        "--method",
        "reference",
        "--width",
        "8",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--backend gpu"), "{}", stderr(&o));
    assert!(!out.exists());
}

#[test]
fn gpu_backend_renders_volumetric_shadows_without_a_note() {
    // The GPU renders the volumetric shadows (shadow.wgsl): no note, with or without an adapter.
    let dir = scratch("gpu-note");
    let out = dir.join("x.exr");
    let args = ["--backend", "gpu", "--width", "8", "-o", out.to_str().unwrap()];
    let o = render(&args);
    assert!(
        !stderr(&o).contains("volumetric shadows are not rendered"),
        "{}",
        stderr(&o)
    );
    if !o.status.success() {
        assert!(stderr(&o).contains("no GPU adapter"), "{}", stderr(&o));
    }
}

#[test]
fn eval_answers_every_line_in_order_and_fails_bad_ones() {
    use std::io::Write;
    let bin = env!("CARGO_BIN_EXE_airlight");
    let good = r#"{"ray": {"origin": [0,0,0], "direction": [0,0,1], "t_max": 20}, "medium": {"sigma_s": 0.1, "sigma_t": 0.2}, "light": {"type": "point", "position": [1,0,5], "intensity": 10}}"#;
    let input = format!("{good}\n\n{{\"ray\": 1}}\n{good}\n");
    let mut child = std::process::Command::new(bin)
        .args(["eval", "--tolerance", "1e-9"])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(input.as_bytes()).unwrap();
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(1));
    let lines: Vec<serde_json::Value> = String::from_utf8(o.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 3);
    assert!(lines[0]["radiance"].as_f64().unwrap() > 0.0);
    assert_eq!(lines[1]["line"], 3);
    assert!(lines[1]["error"].as_str().unwrap().contains("ray"));
    assert_eq!(lines[0]["radiance"], lines[2]["radiance"]);
}
