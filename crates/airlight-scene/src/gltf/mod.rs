//! glTF 2.0 scenes (`.gltf` with external or base64 buffers, `.glb`)
//! through the `gltf` crate: cameras, `KHR_lights_punctual` point and spot
//! lights, and triangle meshes with their base colour, placed by the full
//! node hierarchy (conventions.md section 7).
//!
//! The mapping, exact up to the rounding of the f32 values of the file to
//! f64 (which is exact) and of the f64 arithmetic below:
//!
//! - node transforms: `M = parent * (T R S)` or the node's `matrix`, in f64;
//!   a point `p` is at `M p`;
//! - a camera looks along its node's `-Z` with `+Y` up; `yfov` (radians) is
//!   our `fov_y` in degrees, `yfov * (180 / pi)`;
//! - a point light is at `M (0, 0, 0)`; a spot light also points along
//!   `M (0, 0, -1, 0)`, and its `innerConeAngle` / `outerConeAngle` are the
//!   `cone` profile's `inner_angle` / `outer_angle` (the same `s^2` falloff:
//!   conventions.md section 3), in degrees; intensity per channel is
//!   `color * intensity * intensity_scale` (candela to our intensity unit,
//!   scale 1 by default); `range` is not applied (the falloff stays the
//!   physical inverse square);
//! - each primitive of mode `TRIANGLES` is one object of triangles in world
//!   space with albedo `baseColorFactor.rgb` of its material (textures,
//!   alpha, metallic and roughness are not used: surfaces are Lambertian and
//!   two-sided); skins and morph targets are not applied.
//!
//! Directional lights, orthographic cameras (when asked for by name), other
//! primitive modes and sparse accessors are refused with an error naming the
//! node, mesh, primitive or accessor.

mod buffers;
pub mod sidecar;

use std::path::Path;

use airlight_core::scene::{Camera, Object, Shape};
use airlight_core::{Light, Profile};
use gltf::khr_lights_punctual::Kind;
use gltf::mesh::Mode;

use crate::error::err;
use crate::spec::LightField;
use crate::SceneError;

/// The default image height of a glTF camera; the width follows its
/// `aspectRatio` (16:9, 960 x 540, without one).
pub const DEFAULT_HEIGHT: u32 = 540;

/// A camera placed by a node.
#[derive(Clone, Debug, PartialEq)]
pub struct CameraNode {
    /// The node's index and name.
    pub node: (usize, Option<String>),
    /// The camera's index and name.
    pub camera: (usize, Option<String>),
    /// `Some((yfov in degrees, aspectRatio))` for a perspective camera,
    /// `None` for an orthographic one.
    pub perspective: Option<(f64, Option<f64>)>,
    /// The camera's position (world space).
    pub position: [f64; 3],
    /// Its viewing direction, `M (0, 0, -1)` (not normalised).
    pub forward: [f64; 3],
    /// Its up direction, `M (0, 1, 0)` (not normalised).
    pub up: [f64; 3],
}

impl CameraNode {
    fn label(&self) -> String {
        format!(
            "nodes[{}]{} (cameras[{}]{})",
            self.node.0,
            quoted(&self.node.1),
            self.camera.0,
            quoted(&self.camera.1)
        )
    }

    /// True when `name` is the node's or the camera's name.
    pub fn is_named(&self, name: &str) -> bool {
        self.node.1.as_deref() == Some(name) || self.camera.1.as_deref() == Some(name)
    }

    /// The core camera at `width` x `height` (each defaulting as for
    /// [`DEFAULT_HEIGHT`]); an error for an orthographic camera.
    pub fn camera(&self, width: Option<u32>, height: Option<u32>) -> Result<Camera, String> {
        let Some((fov_y, aspect)) = self.perspective else {
            return Err(format!(
                "{}: is orthographic; airlight renders perspective cameras only",
                self.label()
            ));
        };
        let aspect = aspect.unwrap_or(16.0 / 9.0);
        let (w, h) = match (width, height) {
            (Some(w), Some(h)) => (w, h),
            (Some(w), None) => (w, ((w as f64 / aspect).round() as u32).max(1)),
            (None, Some(h)) => (((h as f64 * aspect).round() as u32).max(1), h),
            (None, None) => (((DEFAULT_HEIGHT as f64 * aspect).round() as u32).max(1), DEFAULT_HEIGHT),
        };
        let look_at = [
            self.position[0] + self.forward[0],
            self.position[1] + self.forward[1],
            self.position[2] + self.forward[2],
        ];
        Camera::new(self.position, look_at, self.up, fov_y, w, h).map_err(|e| format!("{}: {e}", self.label()))
    }
}

/// What a glTF file gives the scene: its cameras, lights and objects, in
/// the depth-first order of the scene's nodes.
#[derive(Clone, Debug)]
pub struct GltfScene {
    /// Every camera node (perspective or not).
    pub cameras: Vec<CameraNode>,
    /// The point and spot lights, intensity in candela times the colour.
    pub lights: Vec<LightField>,
    /// Each light's name (`KHR_lights_punctual.lights[K].name`, else the node's).
    pub light_names: Vec<Option<String>>,
    /// One object per triangle primitive.
    pub objects: Vec<Object>,
}

impl GltfScene {
    /// The camera named `name` (a node's or a camera's name), or the first
    /// perspective camera; errors name the file's cameras.
    pub fn pick_camera(&self, name: Option<&str>) -> Result<&CameraNode, String> {
        match name {
            Some(n) => self.cameras.iter().find(|c| c.is_named(n)).ok_or_else(|| {
                let mut names: Vec<String> = Vec::new();
                for s in self.cameras.iter().flat_map(|c| [&c.node.1, &c.camera.1]).flatten() {
                    let s = format!("{s:?}");
                    if !names.contains(&s) {
                        names.push(s);
                    }
                }
                if names.is_empty() {
                    format!("no camera named {n:?}: the file has no named cameras")
                } else {
                    format!("no camera named {n:?} (the file has {})", names.join(", "))
                }
            }),
            None => {
                self.cameras.iter().find(|c| c.perspective.is_some()).ok_or_else(|| {
                    "the file has no perspective camera (give one in the sidecar's [camera] table)".into()
                })
            }
        }
    }
}

fn quoted(name: &Option<String>) -> String {
    name.as_ref().map_or(String::new(), |n| format!(" {n:?}"))
}

/// Reads and converts the glTF (`.gltf`) or binary glTF (`.glb`, by its
/// magic) file at `path`; buffers are relative to its directory and
/// `intensity_scale` multiplies each light's intensity.
pub fn load(path: &Path, intensity_scale: f64) -> Result<GltfScene, SceneError> {
    let name = path.display().to_string();
    let bytes = crate::read::bytes(path).map_err(|e| err(&name, None, format!("cannot read: {e}")))?;
    from_slice(&bytes, &name, path.parent(), intensity_scale)
}

/// [`load`] of bytes already read; `name` names them in errors and `dir`
/// is where external buffers are (`None`: the working directory).
pub fn from_slice(bytes: &[u8], name: &str, dir: Option<&Path>, intensity_scale: f64) -> Result<GltfScene, SceneError> {
    if !(intensity_scale.is_finite() && intensity_scale >= 0.0) {
        return Err(err(
            name,
            Some("intensity_scale".into()),
            format!("must be finite and >= 0 (got {intensity_scale})"),
        ));
    }
    let parsed = std::panic::catch_unwind(|| gltf::Gltf::from_slice(bytes));
    let g = match parsed {
        Ok(Ok(g)) => g,
        Ok(Err(e)) => return Err(gltf_error(name, bytes, e)),
        Err(_) => return Err(err(name, None, "malformed glTF: the glTF reader failed")),
    };
    let buffers = buffers::load(&g.document, g.blob.as_deref(), dir).map_err(|e| err(name, None, e))?;
    let scene = g
        .document
        .default_scene()
        .or_else(|| g.document.scenes().next())
        .ok_or_else(|| err(name, None, "the glTF file has no scene"))?;
    let mut w = Walk {
        buffers: &buffers,
        scale: intensity_scale,
        seen: vec![false; g.document.nodes().count()],
        out: GltfScene {
            cameras: Vec::new(),
            lights: Vec::new(),
            light_names: Vec::new(),
            objects: Vec::new(),
        },
        triangles: 0,
    };
    for n in scene.nodes() {
        w.node(&n, &IDENTITY).map_err(|e| err(name, None, e))?;
    }
    Ok(w.out)
}

/// A `gltf` crate error in our words, with the line and column of a JSON
/// error (in the JSON chunk of a GLB file).
fn gltf_error(name: &str, bytes: &[u8], e: gltf::Error) -> SceneError {
    let glb = bytes.starts_with(b"glTF");
    match e {
        gltf::Error::Deserialize(j) if j.line() > 0 => {
            let msg = j.to_string();
            let msg = msg.rfind(" at line ").map_or(msg.as_str(), |k| &msg[..k]).to_string();
            let chunk = if glb { "GLB JSON chunk: " } else { "" };
            SceneError {
                file: name.to_string(),
                position: (!glb).then_some((j.line(), j.column())),
                path: None,
                message: if glb {
                    format!(
                        "{chunk}malformed glTF JSON at line {} column {}: {msg}",
                        j.line(),
                        j.column()
                    )
                } else {
                    format!("malformed glTF JSON: {msg}")
                },
            }
        }
        gltf::Error::Binary(b) => err(name, None, format!("malformed GLB: {b}")),
        gltf::Error::Validation(v) => {
            let list: Vec<String> = v.iter().take(8).map(|(p, e)| format!("{p}: {e}")).collect();
            err(name, None, format!("invalid glTF: {}", list.join("; ")))
        }
        other => err(name, None, format!("malformed glTF: {other}")),
    }
}

/// A 4x4 matrix, column-major as in glTF (`m[c][r]`).
type Mat = [[f64; 4]; 4];

const IDENTITY: Mat = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];

fn mul(a: &Mat, b: &Mat) -> Mat {
    let mut m = [[0.0; 4]; 4];
    for (c, col) in m.iter_mut().enumerate() {
        for (r, x) in col.iter_mut().enumerate() {
            *x = a[0][r] * b[c][0] + a[1][r] * b[c][1] + a[2][r] * b[c][2] + a[3][r] * b[c][3];
        }
    }
    m
}

/// `T R S` of a node: the rotation matrix of the quaternion `(x, y, z, w)`
/// as written (glTF requires a unit quaternion; it is not renormalised).
pub(crate) fn trs(t: [f32; 3], q: [f32; 4], s: [f32; 3]) -> Mat {
    let [x, y, z, w] = q.map(f64::from);
    let [sx, sy, sz] = s.map(f64::from);
    let r = [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y + z * w),
            2.0 * (x * z - y * w),
        ],
        [
            2.0 * (x * y - z * w),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z + x * w),
        ],
        [
            2.0 * (x * z + y * w),
            2.0 * (y * z - x * w),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ];
    [
        [r[0][0] * sx, r[0][1] * sx, r[0][2] * sx, 0.0],
        [r[1][0] * sy, r[1][1] * sy, r[1][2] * sy, 0.0],
        [r[2][0] * sz, r[2][1] * sz, r[2][2] * sz, 0.0],
        [f64::from(t[0]), f64::from(t[1]), f64::from(t[2]), 1.0],
    ]
}

/// `M p` for a point (`w = 1`) or a direction (`w = 0`).
fn apply(m: &Mat, p: [f64; 3], w: f64) -> [f64; 3] {
    let mut out = [0.0; 3];
    for (r, o) in out.iter_mut().enumerate() {
        *o = m[0][r] * p[0] + m[1][r] * p[1] + m[2][r] * p[2] + m[3][r] * w;
    }
    out
}

/// Radians (f32, from the file) to degrees.
fn degrees(rad: f32) -> f64 {
    f64::from(rad) * (180.0 / std::f64::consts::PI)
}

struct Walk<'a> {
    buffers: &'a [Vec<u8>],
    scale: f64,
    seen: Vec<bool>,
    out: GltfScene,
    triangles: usize,
}

impl Walk<'_> {
    fn node(&mut self, n: &gltf::Node, parent: &Mat) -> Result<(), String> {
        let k = n.index();
        let here = format!("nodes[{k}]{}", quoted(&n.name().map(String::from)));
        if std::mem::replace(&mut self.seen[k], true) {
            return Err(format!(
                "{here}: is reached twice (a cycle, or two parents): glTF nodes must form disjoint trees"
            ));
        }
        let local = match n.transform() {
            gltf::scene::Transform::Matrix { matrix } => matrix.map(|c| c.map(f64::from)),
            gltf::scene::Transform::Decomposed {
                translation,
                rotation,
                scale,
            } => trs(translation, rotation, scale),
        };
        if local.iter().flatten().any(|x| !x.is_finite()) {
            return Err(format!("{here}: the transform is not finite"));
        }
        let m = mul(parent, &local);
        if let Some(c) = n.camera() {
            let perspective = match c.projection() {
                gltf::camera::Projection::Perspective(p) => Some((degrees(p.yfov()), p.aspect_ratio().map(f64::from))),
                gltf::camera::Projection::Orthographic(_) => None,
            };
            self.out.cameras.push(CameraNode {
                node: (k, n.name().map(String::from)),
                camera: (c.index(), c.name().map(String::from)),
                perspective,
                position: apply(&m, [0.0; 3], 1.0),
                forward: apply(&m, [0.0, 0.0, -1.0], 0.0),
                up: apply(&m, [0.0, 1.0, 0.0], 0.0),
            });
        }
        if let Some(l) = n.light() {
            self.light(&l, &m, &here)?;
        }
        if let Some(mesh) = n.mesh() {
            self.mesh(&mesh, &m, &here)?;
        }
        for c in n.children() {
            self.node(&c, &m)?;
        }
        Ok(())
    }

    fn light(&mut self, l: &gltf::khr_lights_punctual::Light, m: &Mat, here: &str) -> Result<(), String> {
        let here = format!(
            "{here}: KHR_lights_punctual.lights[{}]{}",
            l.index(),
            quoted(&l.name().map(String::from))
        );
        let i = f64::from(l.intensity());
        if !(i.is_finite() && i >= 0.0) {
            return Err(format!("{here}: intensity must be finite and >= 0 (got {i})"));
        }
        let color = l.color().map(f64::from);
        if color.iter().any(|c| !(c.is_finite() && *c >= 0.0)) {
            return Err(format!("{here}: color must be finite and >= 0 (got {color:?})"));
        }
        let intensity = color.map(|c| c * i * self.scale);
        let position = apply(m, [0.0; 3], 1.0);
        let light = match l.kind() {
            Kind::Point => Light::point(position),
            Kind::Spot {
                inner_cone_angle,
                outer_cone_angle,
            } => {
                // glTF allows outerConeAngle = pi/2, which in f32 is just above it.
                let right = |d: f64| if d > 90.0 && d < 90.0 + 1e-5 { 90.0 } else { d };
                let profile = Profile::cone(right(degrees(inner_cone_angle)), right(degrees(outer_cone_angle)))
                    .map_err(|e| format!("{here}: spot innerConeAngle / outerConeAngle: {e}"))?;
                Light::spot(position, apply(m, [0.0, 0.0, -1.0], 0.0), profile)
            }
            Kind::Directional => {
                return Err(format!(
                    "{here}: directional lights are not supported (airlight's lights are points and spots at a finite position)"
                ))
            }
        }
        .map_err(|e| format!("{here}: {e}"))?;
        self.out.lights.push(LightField {
            light,
            intensity,
            number: false,
            ies_file: None,
            volumetric_shadows: true,
        });
        self.out.light_names.push(l.name().map(String::from));
        Ok(())
    }

    fn mesh(&mut self, mesh: &gltf::Mesh, m: &Mat, here: &str) -> Result<(), String> {
        for p in mesh.primitives() {
            let here = format!(
                "{here}: meshes[{}]{} primitives[{}]",
                mesh.index(),
                quoted(&mesh.name().map(String::from)),
                p.index()
            );
            if p.mode() != Mode::Triangles {
                return Err(format!(
                    "{here}: mode {:?} is not supported (only TRIANGLES, mode 4)",
                    p.mode()
                ));
            }
            let pos = p
                .get(&gltf::Semantic::Positions)
                .ok_or_else(|| format!("{here}: has no POSITION attribute"))?;
            let pos = buffers::vec3_f32(&pos, self.buffers).map_err(|e| format!("{here}: {e}"))?;
            let idx = match p.indices() {
                Some(a) => buffers::indices(&a, self.buffers).map_err(|e| format!("{here}: {e}"))?,
                None => (0..pos.len() as u32).collect(),
            };
            if idx.len() % 3 != 0 {
                return Err(format!("{here}: {} vertices do not make whole triangles", idx.len()));
            }
            if let Some(&bad) = idx.iter().find(|&&i| i as usize >= pos.len()) {
                return Err(format!(
                    "{here}: index {bad} is out of range (the primitive has {} vertices)",
                    pos.len()
                ));
            }
            self.triangles += idx.len() / 3;
            if self.triangles > crate::obj::MAX_TRIANGLES {
                return Err(format!("{here}: more than {} triangles", crate::obj::MAX_TRIANGLES));
            }
            let world: Vec<[f64; 3]> = pos.iter().map(|v| apply(m, v.map(f64::from), 1.0)).collect();
            let tris = idx
                .chunks_exact(3)
                .map(|t| [world[t[0] as usize], world[t[1] as usize], world[t[2] as usize]])
                .collect();
            let mat = p.material();
            let c = mat.pbr_metallic_roughness().base_color_factor();
            let albedo = [c[0], c[1], c[2]].map(f64::from);
            if albedo.iter().any(|a| !(0.0..=1.0).contains(a)) {
                return Err(format!(
                    "{here}: materials[{}]{}: baseColorFactor must lie in [0, 1] (got {albedo:?})",
                    mat.index().map_or("default".into(), |i| i.to_string()),
                    quoted(&mat.name().map(String::from))
                ));
            }
            self.out.objects.push(Object {
                shape: Shape::Triangles(tris),
                albedo,
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests;
