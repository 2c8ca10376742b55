//! IES profiles end to end: a scene with IES lights renders, an eval query
//! takes a file or an inline table, and bad files get one clear line naming
//! the file and the line (render: exit status 2; eval: the line's answer).

use std::fs;

mod common;

use common::{examples, run, scratch};

fn scene(ies: &str) -> String {
    format!(
        r#"[camera]
position = [0.0, 1.6, -6.0]
look_at  = [0.0, 1.0, 0.0]
fov_y    = 50.0
width    = 8
height   = 4

[medium]
sigma_s = 0.04
sigma_t = 0.05

[[lights]]
type = "spot"
position  = [0.0, 4.0, 0.0]
direction = [0.0, -1.0, 0.0]
intensity = 1.0
profile   = {{ type = "ies", file = "{ies}", scale = 0.05 }}
"#
    )
}

const LAMP: &str =
    "IESNA:LM-63-2002\n[TEST] t\nTILT=NONE\n1 1000 1.0 4 1 1 2 0.1 0.1 0.0\n1.0 1.0 50\n0 30 60 90\n0\n100 80 20 0\n";

fn rejected(args: &[&str], needles: &[&str]) {
    let o = run(args, b"");
    let e = common::stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert_eq!(e.trim_end().lines().count(), 1, "not one line: {e}");
    for n in needles {
        assert!(e.contains(n), "{e:?} lacks {n:?}");
    }
}

#[test]
fn a_scene_with_ies_lights_renders_relative_to_the_scene_file() {
    let d = scratch("render");
    fs::write(d.join("lamp.ies"), LAMP).unwrap();
    fs::write(d.join("s.toml"), scene("lamp.ies")).unwrap();
    let out = d.join("s.exr");
    let o = run(
        &[
            "render",
            d.join("s.toml").to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ],
        b"",
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.exists());
    // the example scene with the sample lantern
    let out = d.join("road.exr");
    let road = examples().join("road_ies.toml");
    let o = run(
        &[
            "render",
            road.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--width",
            "16",
            "--height",
            "9",
        ],
        b"",
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn bad_ies_files_are_refused_with_file_and_line() {
    let d = scratch("bad");
    let s = d.join("s.toml");
    fs::write(&s, scene("lamp.ies")).unwrap();
    let out = d.join("s.exr");
    let args = ["render", s.to_str().unwrap(), "-o", out.to_str().unwrap()];
    // a malformed candela on line 8
    fs::write(d.join("lamp.ies"), LAMP.replace("100 80 20 0", "100 8O 20 0")).unwrap();
    rejected(&args, &["s.toml", "lights[0]", "lamp.ies:8:", "candela"]);
    // type A photometry, line 4
    fs::write(d.join("lamp.ies"), LAMP.replace("4 1 1 2", "4 1 3 2")).unwrap();
    rejected(&args, &["lamp.ies:4:", "type A"]);
    // truncated
    fs::write(d.join("lamp.ies"), &LAMP[..LAMP.len() - 5]).unwrap();
    rejected(&args, &["lamp.ies:8:", "ends before"]);
    // missing
    fs::remove_file(d.join("lamp.ies")).unwrap();
    rejected(&args, &["lamp.ies", "cannot read"]);
    // both a file and a table
    fs::write(
        &s,
        scene("lamp.ies").replace("scale = 0.05", "scale = 0.05, angles = [0, 90], candelas = [1, 0]"),
    )
    .unwrap();
    rejected(&args, &["either `file` or both `angles` and `candelas`"]);
    assert!(!out.exists());
}

#[test]
fn the_gpu_backend_renders_ies_lights() {
    // With an adapter (lavapipe) the scene renders; without one the only
    // refusal is the missing adapter, never the profile.
    let d = scratch("gpu");
    fs::write(d.join("lamp.ies"), LAMP).unwrap();
    fs::write(d.join("s.toml"), scene("lamp.ies")).unwrap();
    let out = d.join("s.exr");
    let o = run(
        &[
            "render",
            d.join("s.toml").to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--backend",
            "gpu",
        ],
        b"",
    );
    let e = common::stderr(&o);
    assert!(!e.contains("tabulated"), "{e}");
    if o.status.success() {
        assert!(out.exists());
    } else {
        assert!(e.contains("no GPU adapter"), "{e}");
        assert!(std::env::var_os("AIRLIGHT_REQUIRE_GPU").is_none(), "no adapter: {e}");
    }
}

#[test]
fn eval_takes_a_file_or_an_inline_table() {
    let d = scratch("eval");
    let lamp = d.join("lamp.ies");
    fs::write(&lamp, LAMP).unwrap();
    let q = |profile: String| {
        format!(
            r#"{{"ray": {{"origin": [-5, 1, 0], "direction": [1, 0, 0], "t_max": 10}}, "medium": {{"sigma_s": 0.1, "sigma_t": 0.2}}, "light": {{"type": "spot", "position": [0, 3, 0], "direction": [0, -1, 0], "intensity": 1, "profile": {profile}}}, "tolerance": 1e-9}}"#
        )
    };
    let file = q(format!(
        r#"{{"type": "ies", "file": {:?}, "scale": 0.01}}"#,
        lamp.to_str().unwrap()
    ));
    let inline = q(r#"{"type": "ies", "angles": [0, 30, 60, 90], "candelas": [1, 0.8, 0.2, 0], "scale": 1.0}"#.into());
    let bad = d.join("bad.ies");
    fs::write(&bad, LAMP.replace("0 30 60 90", "0 30 20 90")).unwrap();
    let broken = q(format!(r#"{{"type": "ies", "file": {:?}}}"#, bad.to_str().unwrap()));
    let o = run(&["eval"], format!("{file}\n{inline}\n{broken}\n").as_bytes());
    let lines: Vec<serde_json::Value> = String::from_utf8(o.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 3, "{lines:?}");
    let (a, b) = (
        lines[0]["radiance"].as_f64().unwrap(),
        lines[1]["radiance"].as_f64().unwrap(),
    );
    assert!(a > 0.0 && (a - b).abs() <= 1e-12 * a, "{a} vs {b}");
    let e = lines[2].to_string();
    assert!(e.contains("bad.ies:6:") && e.contains("vertical angle 3"), "{e}");
    assert_eq!(o.status.code(), Some(1));
}
