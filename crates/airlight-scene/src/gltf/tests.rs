//! glTF loading: transforms, lights, cameras and meshes against values
//! worked out by hand, and malformed files.

use super::*;
use airlight_core::scene::{box_triangles, Transform};

/// Little-endian f32 bytes in base64, for a `data:` buffer.
fn b64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::new();
    for c in bytes.chunks(3) {
        let n = (c[0] as u32) << 16 | (*c.get(1).unwrap_or(&0) as u32) << 8 | *c.get(2).unwrap_or(&0) as u32;
        for k in 0..4 {
            if k <= c.len() {
                s.push(A[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}

/// The unit cube's 8 corners and its 12 triangles (as `box_triangles`).
fn cube() -> (Vec<u8>, usize, Vec<u8>) {
    let mut pos = Vec::new();
    for k in 0..8 {
        for a in 0..3 {
            let v: f32 = if k & (1 << a) != 0 { 1.0 } else { -1.0 };
            pos.extend(v.to_le_bytes());
        }
    }
    const QUADS: [[u16; 4]; 6] = [
        [0, 4, 6, 2],
        [1, 3, 7, 5],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 2, 3, 1],
        [4, 5, 7, 6],
    ];
    let mut idx = Vec::new();
    for q in QUADS {
        for i in [q[0], q[1], q[2], q[0], q[2], q[3]] {
            idx.extend(i.to_le_bytes());
        }
    }
    (pos, 96, idx)
}

/// A glTF document: a cube mesh on node `child` (rotated 90 degrees about
/// y, then scaled by 2, translated by (1, 2, 3)) under a parent translated
/// by (0, 0, 10); a spot light and a camera; `extra` is spliced into the
/// root object.
fn doc(mode: u32, nodes_extra: &str) -> String {
    let (pos, n, idx) = cube();
    let mut buf = pos;
    buf.extend(&idx);
    let h = std::f32::consts::FRAC_1_SQRT_2;
    format!(
        r#"{{
  "asset": {{"version": "2.0"}},
  "extensionsUsed": ["KHR_lights_punctual"],
  "extensions": {{"KHR_lights_punctual": {{"lights": [
     {{"type": "spot", "name": "key", "color": [1.0, 0.5, 0.25], "intensity": 8.0,
       "spot": {{"innerConeAngle": 0.25, "outerConeAngle": 0.5}}}},
     {{"type": "point", "intensity": 3.0}}]}}}},
  "scene": 0,
  "scenes": [{{"nodes": [0, 3, 4]}}],
  "nodes": [
    {{"name": "parent", "translation": [0.0, 0.0, 10.0], "children": [1, 2]}},
    {{"name": "child", "mesh": 0, "translation": [1.0, 2.0, 3.0], "rotation": [0.0, {h}, 0.0, {h}], "scale": [2.0, 2.0, 2.0]}},
    {{"name": "lamp", "translation": [0.0, 5.0, 0.0], "rotation": [-{h}, 0.0, 0.0, {h}],
      "extensions": {{"KHR_lights_punctual": {{"light": 0}}}}}},
    {{"name": "eye", "camera": 0, "matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,1,-5,1]}},
    {{"name": "bulb", "translation": [4.0, 4.0, 4.0], "extensions": {{"KHR_lights_punctual": {{"light": 1}}}}}}
    {nodes_extra}
  ],
  "cameras": [{{"name": "main", "type": "perspective", "perspective": {{"yfov": 0.8, "aspectRatio": 2.0, "znear": 0.1}}}}],
  "materials": [{{"name": "red", "pbrMetallicRoughness": {{"baseColorFactor": [0.5, 0.25, 0.125, 1.0]}}}}],
  "meshes": [{{"name": "cube", "primitives": [{{"attributes": {{"POSITION": 0}}, "indices": 1, "material": 0, "mode": {mode}}}]}}],
  "accessors": [
    {{"bufferView": 0, "componentType": 5126, "count": 8, "type": "VEC3", "min": [-1,-1,-1], "max": [1,1,1]}},
    {{"bufferView": 1, "componentType": 5123, "count": 36, "type": "SCALAR"}}],
  "bufferViews": [{{"buffer": 0, "byteOffset": 0, "byteLength": {n}}}, {{"buffer": 0, "byteOffset": {n}, "byteLength": 72}}],
  "buffers": [{{"byteLength": {len}, "uri": "data:application/octet-stream;base64,{data}"}}]
}}"#,
        len = buf.len(),
        data = b64(&buf)
    )
}

fn load_str(s: &str) -> Result<GltfScene, SceneError> {
    from_slice(s.as_bytes(), "t.gltf", None, 1.0)
}

fn close(a: [f64; 3], b: [f64; 3], tol: f64) -> bool {
    (0..3).all(|i| (a[i] - b[i]).abs() <= tol)
}

#[test]
fn the_hierarchy_places_the_mesh() {
    let g = load_str(&doc(4, "")).unwrap();
    assert_eq!(g.objects.len(), 1);
    assert_eq!(g.objects[0].albedo, [0.5, 0.25, 0.125]);
    let Shape::Triangles(t) = &g.objects[0].shape else {
        panic!()
    };
    // Rotation by +90 degrees about y takes x to -z; our rotate_y takes
    // x to -z for +90 too (Transform::apply), so the box is the same.
    let want = box_triangles(
        [-1.0; 3],
        [1.0; 3],
        &Transform::new([1.0, 2.0, 13.0], 90.0, [2.0; 3]).unwrap(),
    );
    assert_eq!(t.len(), 12);
    for (a, b) in t.iter().zip(want.iter()) {
        for c in 0..3 {
            assert!(close(a[c], b[c], 1e-6), "{a:?} vs {b:?}");
        }
    }
}

#[test]
fn lights_map_to_cone_and_point() {
    let g = load_str(&doc(4, "")).unwrap();
    assert_eq!(g.lights.len(), 2);
    let spot = &g.lights[0];
    assert_eq!(spot.intensity, [8.0, 4.0, 2.0]);
    assert!(close(spot.light.position(), [0.0, 5.0, 10.0], 0.0));
    // The lamp is turned -90 degrees about x: -z becomes -y.
    assert!(
        close(spot.light.axis(), [0.0, -1.0, 0.0], 1e-7),
        "{:?}",
        spot.light.axis()
    );
    match spot.light.profile() {
        Profile::Cone(c) => {
            assert!((c.inner_deg() - 0.25f64.to_degrees()).abs() < 1e-12);
            assert!((c.outer_deg() - 0.5f64.to_degrees()).abs() < 1e-12);
        }
        p => panic!("{p:?}"),
    }
    assert_eq!(g.light_names[0].as_deref(), Some("key"));
    assert_eq!(g.lights[1].intensity, [3.0; 3]);
    assert_eq!(g.lights[1].light.position(), [4.0, 4.0, 4.0]);
    assert!(matches!(g.lights[1].light.profile(), Profile::Uniform));
}

#[test]
fn the_camera_looks_down_minus_z() {
    let g = load_str(&doc(4, "")).unwrap();
    let c = g.pick_camera(None).unwrap();
    assert_eq!(c.node.1.as_deref(), Some("eye"));
    let cam = c.camera(None, None).unwrap();
    assert_eq!((cam.width(), cam.height()), (1080, 540));
    assert_eq!(cam.position(), [0.0, 1.0, -5.0]);
    assert!(close(cam.forward(), [0.0, 0.0, -1.0], 0.0));
    assert!((cam.fov_y() - 0.8f32 as f64 * 180.0 / std::f64::consts::PI).abs() < 1e-12);
    assert_eq!(c.camera(Some(100), None).unwrap().height(), 50);
    assert!(g.pick_camera(Some("main")).is_ok());
    assert!(g.pick_camera(Some("eye")).is_ok());
    let e = g.pick_camera(Some("nope")).unwrap_err();
    assert!(e.contains("no camera named \"nope\"") && e.contains("\"eye\""), "{e}");
}

#[test]
fn other_modes_are_refused_by_name() {
    let e = load_str(&doc(5, "")).unwrap_err().to_string();
    assert!(
        e.contains("meshes[0] \"cube\" primitives[0]")
            && e.contains("TriangleStrip")
            && e.contains("nodes[1] \"child\""),
        "{e}"
    );
}

#[test]
fn directional_lights_are_refused() {
    let s = doc(4, "").replace(r#"{"type": "point", "intensity": 3.0}"#, r#"{"type": "directional"}"#);
    let e = load_str(&s).unwrap_err().to_string();
    assert!(
        e.contains("nodes[4] \"bulb\"") && e.contains("directional lights are not supported"),
        "{e}"
    );
}

#[test]
fn cycles_and_bad_indices_are_errors() {
    let s = doc(4, "").replace(r#""name": "bulb","#, r#""name": "bulb", "children": [0],"#);
    let e = load_str(&s).unwrap_err().to_string();
    assert!(e.contains("reached twice"), "{e}");
    // An index past the 8 vertices.
    let (pos, _, mut idx) = cube();
    idx[0] = 9;
    let mut buf = pos;
    buf.extend(&idx);
    let s = doc(4, "").replace(
        &b64(&{
            let (p, _, i) = cube();
            let mut b = p;
            b.extend(&i);
            b
        }),
        &b64(&buf),
    );
    let e = load_str(&s).unwrap_err().to_string();
    assert!(e.contains("index 9 is out of range"), "{e}");
    // An accessor that runs past its view.
    let s = doc(4, "").replace(r#""count": 36"#, r#""count": 37"#);
    let e = load_str(&s).unwrap_err().to_string();
    assert!(e.contains("accessors[1]") && e.contains("run past the end"), "{e}");
}

#[test]
fn malformed_json_and_glb_are_errors() {
    let e = load_str("{\"asset\": ").unwrap_err();
    assert!(e.to_string().contains("malformed glTF JSON"), "{e}");
    assert_eq!(e.position.map(|p| p.0), Some(1));
    let e = from_slice(b"glTF\x02\x00\x00\x00\xff\xff\x00\x00", "t.glb", None, 1.0).unwrap_err();
    assert!(e.to_string().contains("GLB"), "{e}");
    let e = load_str(r#"{"asset": {"version": "2.0"}}"#).unwrap_err();
    assert!(e.to_string().contains("no scene"), "{e}");
}

#[test]
fn a_glb_holds_the_same_scene() {
    // The same document with its buffer moved into the BIN chunk.
    let (pos, _, idx) = cube();
    let mut bin = pos;
    bin.extend(&idx);
    let json = doc(4, "").replace(
        &format!(r#""uri": "data:application/octet-stream;base64,{}""#, b64(&bin)),
        r#""name": "bin""#,
    );
    let mut j = json.into_bytes();
    while j.len() % 4 != 0 {
        j.push(b' ');
    }
    let mut glb = Vec::new();
    let total = 12 + 8 + j.len() + 8 + bin.len();
    glb.extend(b"glTF");
    glb.extend(2u32.to_le_bytes());
    glb.extend((total as u32).to_le_bytes());
    glb.extend((j.len() as u32).to_le_bytes());
    glb.extend(b"JSON");
    glb.extend(&j);
    glb.extend((bin.len() as u32).to_le_bytes());
    glb.extend(b"BIN\0");
    glb.extend(&bin);
    let a = from_slice(&glb, "t.glb", None, 1.0).unwrap();
    let b = load_str(&doc(4, "")).unwrap();
    assert_eq!(a.objects, b.objects);
    assert_eq!(a.cameras, b.cameras);
}
