//! End-to-end tests of inputs that once misbehaved (issue 8, item 8): a
//! mesh or scene path that is not a regular file (`/dev/zero` was read
//! forever) or is larger than the limit, and an `airlight eval` line that is
//! not UTF-8 (it used to end the whole batch).

use std::fs;

mod common;

use common::{run, scratch};

/// A scene whose only object is a mesh at `path` (its value at line 14, column 8 of the TOML).
fn scene(path: &str) -> String {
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

[[objects]]
type = "mesh"
path = "{path}"
albedo = 0.5
"#
    )
}

/// Renders `scene_file`; asserts exit status 2, one line of error with every needle, no output.
fn rejected(scene_file: &std::path::Path, needles: &[&str]) {
    let out = scene_file.with_extension("exr");
    let o = run(
        &["render", scene_file.to_str().unwrap(), "-o", out.to_str().unwrap()],
        b"",
    );
    let e = common::stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert_eq!(e.trim_end().lines().count(), 1, "not one line: {e}");
    for n in needles {
        assert!(e.contains(n), "{e:?} lacks {n:?}");
    }
    assert!(!out.exists());
}

#[cfg(unix)]
#[test]
fn a_device_as_mesh_is_refused_at_once_with_field_and_position() {
    let d = scratch("devzero");
    let s = d.join("s.toml");
    fs::write(&s, scene("/dev/zero")).unwrap();
    rejected(
        &s,
        &["s.toml:14:8: objects[0].path: ", "/dev/zero", "not a regular file"],
    );
    // JSON: the same field, the position of the path's value.
    let v: toml::Value = toml::from_str(&scene("/dev/zero")).unwrap();
    let j = d.join("s.json");
    fs::write(&j, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    let text = fs::read_to_string(&j).unwrap();
    let line = text.lines().position(|l| l.contains("/dev/zero")).unwrap() + 1;
    rejected(
        &j,
        &[&format!("s.json:{line}:"), "objects[0].path", "not a regular file"],
    );
}

#[test]
fn a_directory_as_mesh_is_refused() {
    let d = scratch("dir");
    fs::create_dir_all(d.join("meshes.obj")).unwrap();
    let s = d.join("s.toml");
    fs::write(&s, scene("meshes.obj")).unwrap();
    rejected(
        &s,
        &["s.toml:14:8: objects[0].path", "meshes.obj", "not a regular file"],
    );
}

#[test]
fn a_mesh_above_the_size_limit_is_refused_before_it_is_read() {
    let d = scratch("huge");
    // A sparse file: 1 byte past 512 MiB long, no disk used.
    let f = fs::File::create(d.join("huge.obj")).unwrap();
    f.set_len((512 << 20) + 1).unwrap();
    let s = d.join("s.toml");
    fs::write(&s, scene("huge.obj")).unwrap();
    rejected(
        &s,
        &[
            "s.toml:14:8: objects[0].path",
            "huge.obj",
            "larger than the limit of 512 MiB",
        ],
    );
}

#[cfg(unix)]
#[test]
fn a_scene_file_that_is_a_device_is_refused() {
    let d = scratch("scene-dev");
    let s = d.join("zero.toml");
    std::os::unix::fs::symlink("/dev/zero", &s).unwrap();
    rejected(&s, &["zero.toml: cannot read: not a regular file"]);
}

#[test]
fn eval_answers_a_line_that_is_not_utf8_and_goes_on() {
    let good = r#"{"ray": {"origin": [0,0,0], "direction": [0,0,1], "t_max": 20}, "medium": {"sigma_s": 0.1, "sigma_t": 0.2}, "light": {"type": "point", "position": [1,0,5], "intensity": 10}}"#;
    let mut input = Vec::new();
    input.extend_from_slice(good.as_bytes());
    input.extend_from_slice(b"\n{\"ray\": \"\xff\xfe\"}\n");
    input.extend_from_slice(good.as_bytes());
    input.push(b'\n');
    {
        let o = run(&["eval"], &input);
        let e = common::stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{e}");
        let lines: Vec<serde_json::Value> = String::from_utf8(o.stdout)
            .unwrap()
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect();
        assert_eq!(lines.len(), 3, "{lines:?}");
        assert!(lines[0]["radiance"].as_f64().unwrap() > 0.0);
        assert_eq!(lines[1]["line"], 2);
        assert!(
            lines[1]["error"].as_str().unwrap().contains("not valid UTF-8"),
            "{}",
            lines[1]
        );
        assert_eq!(lines[0]["radiance"], lines[2]["radiance"]);
    }
}
