//! A test-local scene loader: the TOML of conventions.md section 6 to an
//! airlight-core `Scene`, the minimal path of the CLI's `scene_file.rs`
//! (which lives in the CLI binary): camera, medium, point and spot lights,
//! planes, spheres, boxes and OBJ meshes (positions read as f32 like tobj,
//! faces fan-triangulated like tobj's `triangulate`), translate / rotate_y /
//! scale. No validation messages beyond the core's, no animation.
#![allow(dead_code)]

use std::path::Path;

use airlight_core::scene::{box_triangles, Camera, Object, RenderSettings, Scene, Shape, Transform};
use airlight_core::{Light, MediumRgb, Method, Phase, Profile};
use toml::Value;

fn f(v: &Value) -> f64 {
    v.as_float()
        .or_else(|| v.as_integer().map(|i| i as f64))
        .expect("a number")
}

fn v3(v: &Value) -> [f64; 3] {
    let a = v.as_array().expect("a 3-vector");
    [f(&a[0]), f(&a[1]), f(&a[2])]
}

/// A colour: a number or [r, g, b].
fn colour(v: &Value) -> [f64; 3] {
    if v.is_array() {
        v3(v)
    } else {
        [f(v); 3]
    }
}

fn phase(v: &Value) -> Phase {
    let g = |k: &str| f(&v[k]);
    match v["type"].as_str().unwrap() {
        "isotropic" => Phase::Isotropic,
        "rayleigh" => Phase::Rayleigh,
        "hg" => Phase::HenyeyGreenstein { g: g("g") },
        "schlick" => Phase::Schlick { k: g("k") },
        "double_hg" => Phase::DoubleHg {
            g1: g("g1"),
            g2: g("g2"),
            weight: g("weight"),
        },
        "cornette_shanks" => Phase::CornetteShanks { g: g("g") },
        t => panic!("phase type {t}"),
    }
}

fn transform(o: &Value) -> Transform {
    let t = o.get("translate").map(v3).unwrap_or([0.0; 3]);
    let r = o.get("rotate_y").map(f).unwrap_or(0.0);
    let s = o.get("scale").map(colour).unwrap_or([1.0; 3]);
    Transform::new(t, r, s).unwrap()
}

fn obj_triangles(path: &Path, xf: &Transform) -> Vec<[[f64; 3]; 3]> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut vs: Vec<[f64; 3]> = Vec::new();
    let mut out = Vec::new();
    for line in text.lines() {
        let mut it = line.split_whitespace();
        match it.next() {
            Some("v") => {
                let p: Vec<f64> = it.take(3).map(|x| x.parse::<f32>().unwrap() as f64).collect();
                vs.push([p[0], p[1], p[2]]);
            }
            Some("f") => {
                let idx: Vec<usize> = it
                    .map(|t| {
                        let i: i64 = t.split('/').next().unwrap().parse().unwrap();
                        if i < 0 {
                            (vs.len() as i64 + i) as usize
                        } else {
                            i as usize - 1
                        }
                    })
                    .collect();
                for k in 1..idx.len() - 1 {
                    out.push([xf.apply(vs[idx[0]]), xf.apply(vs[idx[k]]), xf.apply(vs[idx[k + 1]])]);
                }
            }
            _ => {}
        }
    }
    out
}

/// Loads `path` at `width x height`, air-light method `method`.
pub fn load(path: &Path, width: u32, height: u32, method: Method) -> Scene {
    let text = std::fs::read_to_string(path).unwrap();
    let doc: Value = text.parse().unwrap();
    let c = &doc["camera"];
    let camera = Camera::new(
        v3(&c["position"]),
        v3(&c["look_at"]),
        c.get("up").map(v3).unwrap_or([0.0, 1.0, 0.0]),
        f(&c["fov_y"]),
        width,
        height,
    )
    .unwrap();
    let m = &doc["medium"];
    let medium = MediumRgb::new(colour(&m["sigma_s"]), colour(&m["sigma_t"]), phase(&m["phase"])).unwrap();
    let mut lights = Vec::new();
    for l in doc["lights"].as_array().unwrap() {
        let pos = v3(&l["position"]);
        let light = match l["type"].as_str().unwrap() {
            "point" => Light::point(pos).unwrap(),
            "spot" => {
                let p = &l["profile"];
                let prof = match p["type"].as_str().unwrap() {
                    "cone" => Profile::cone(f(&p["inner_angle"]), f(&p["outer_angle"])).unwrap(),
                    "cos_power" => Profile::cos_power(f(&p["exponent"])).unwrap(),
                    t => panic!("profile {t}"),
                };
                Light::spot(pos, v3(&l["direction"]), prof).unwrap()
            }
            t => panic!("light {t}"),
        };
        lights.push((light, colour(&l["intensity"])));
    }
    let dir = path.parent().unwrap();
    let mut objects = Vec::new();
    for o in doc["objects"].as_array().unwrap() {
        let albedo = colour(&o["albedo"]);
        let shape = match o["type"].as_str().unwrap() {
            "plane" => Shape::Plane {
                point: v3(&o["point"]),
                normal: v3(&o["normal"]),
            },
            "sphere" => Shape::Sphere {
                center: v3(&o["center"]),
                radius: f(&o["radius"]),
            },
            "box" => Shape::Triangles(box_triangles(v3(&o["min"]), v3(&o["max"]), &transform(o)).to_vec()),
            "mesh" => Shape::Triangles(obj_triangles(&dir.join(o["path"].as_str().unwrap()), &transform(o))),
            t => panic!("object {t}"),
        };
        objects.push(Object { shape, albedo });
    }
    let mut settings = RenderSettings {
        method,
        ..RenderSettings::default()
    };
    if let Some(r) = doc.get("render") {
        if let Some(n) = r.get("samples_per_pixel") {
            settings.samples_per_pixel = n.as_integer().unwrap() as u32;
        }
        if let Some(b) = r.get("background") {
            settings.background = colour(b);
        }
    }
    Scene::new(camera, medium, lights, objects, settings).unwrap()
}

pub fn example(name: &str) -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name)
}
