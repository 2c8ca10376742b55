//! The glTF sidecar: a scene file (TOML or JSON) with a top-level
//! `gltf = "street.glb"` key, whose geometry, lights and camera come from
//! that glTF file (relative to the sidecar), and whose `[medium]` and
//! `[render]` (glTF has no fog) are the scene file's tables
//! (conventions.md section 7):
//!
//! ```toml
//! gltf = "stage.glb"
//! intensity_scale = 1.0          # our intensity per candela (default 1)
//!
//! [camera]                       # optional: which glTF camera, and the image size
//! name   = "Main"                #   (or position / look_at / up / fov_y: a camera of its own)
//! width  = 960
//! height = 540
//!
//! [medium]
//! sigma_s = 0.05
//! sigma_t = 0.06
//!
//! [render]
//! tolerance = 1e-4
//!
//! [[lights]]                     # more lights, after the glTF's
//! [[objects]]                    # more objects, after the glTF's
//!
//! [gltf_lights.lantern]          # every glTF spot light named "lantern":
//! profile = { type = "ies", file = "lamp.ies", scale = 1.0 }
//! ```
//!
//! A bare `.gltf` / `.glb` is the same with no sidecar: the medium then
//! comes from the command line ([`Overrides::medium`]).

use std::path::{Path, PathBuf};

use airlight_core::scene::Camera;
use serde::Deserialize;

use crate::animation::AnimationField;
use crate::build::{build, Overrides};
use crate::error::{err, line_col};
use crate::file::{deserialize, locate_mesh_paths, CameraField, Format, ObjectField, RenderField, SceneFile};
use crate::gltf::GltfScene;
use crate::spec::{LightField, MediumField};
use crate::SceneError;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraSpec {
    name: Option<String>,
    position: Option<[f64; 3]>,
    look_at: Option<[f64; 3]>,
    up: Option<[f64; 3]>,
    fov_y: Option<f64>,
    width: Option<u32>,
    height: Option<u32>,
}

/// The sidecar's `[camera]`: a glTF camera (by name, else the first
/// perspective one) at a chosen size, or a camera of its own.
#[derive(Clone, Debug, Deserialize)]
#[serde(try_from = "CameraSpec")]
pub enum SidecarCamera {
    /// A camera of the glTF file.
    Gltf {
        /// A node's or camera's name; `None`: the first perspective camera.
        name: Option<String>,
        /// Image width (default: from the height and the camera's aspect ratio).
        width: Option<u32>,
        /// Image height (default 540, or from the width and aspect ratio).
        height: Option<u32>,
    },
    /// `position`, `look_at`, `up`, `fov_y`, as in a scene file's `[camera]`
    /// (width and height default to 960 x 540).
    Own(Camera),
}

impl TryFrom<CameraSpec> for SidecarCamera {
    type Error = String;
    fn try_from(c: CameraSpec) -> Result<Self, String> {
        if c.position.is_none() && c.look_at.is_none() && c.up.is_none() && c.fov_y.is_none() {
            return Ok(SidecarCamera::Gltf {
                name: c.name,
                width: c.width,
                height: c.height,
            });
        }
        if c.name.is_some() {
            return Err("camera.name: names a glTF camera, so position, look_at, up and fov_y must be left out".into());
        }
        let (Some(position), Some(look_at), Some(fov_y)) = (c.position, c.look_at, c.fov_y) else {
            return Err("camera: a camera of its own needs position, look_at and fov_y (or give only name, width, height to use a glTF camera)".into());
        };
        Camera::new(
            position,
            look_at,
            c.up.unwrap_or([0.0, 1.0, 0.0]),
            fov_y,
            c.width.unwrap_or(960),
            c.height.unwrap_or(540),
        )
        .map(SidecarCamera::Own)
        .map_err(|e| e.to_string())
    }
}

/// A parsed sidecar (the glTF not yet read).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sidecar {
    /// The glTF or GLB file, relative to the sidecar.
    pub gltf: String,
    /// Our intensity per candela of the glTF lights (default 1).
    #[serde(default)]
    pub intensity_scale: Option<f64>,
    /// `[camera]`.
    #[serde(default)]
    pub camera: Option<SidecarCamera>,
    /// `[medium]` (else the command line's).
    #[serde(default)]
    pub medium: Option<MediumField>,
    /// `[[lights]]`, after the glTF's.
    #[serde(default)]
    pub lights: Vec<LightField>,
    /// `[[objects]]`, after the glTF's.
    #[serde(default)]
    pub objects: Vec<ObjectField>,
    /// `[render]`.
    #[serde(default)]
    pub render: RenderField,
    /// `[animation]` (light indices count the glTF's lights first).
    #[serde(default)]
    pub animation: Option<AnimationField>,
    /// `[gltf_lights.NAME]`: changes to the glTF lights named `NAME`.
    #[serde(default)]
    pub gltf_lights: std::collections::BTreeMap<String, LightPatch>,
}

/// `[gltf_lights.NAME]`: a profile of conventions.md section 3 for every
/// glTF spot light named `NAME` (an `ies` file relative to the sidecar;
/// the glTF intensity still multiplies it), and its volumetric-shadow switch.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LightPatch {
    /// The profile object, replacing the glTF cone.
    #[serde(default)]
    pub profile: Option<serde_json::Value>,
    /// `volumetric_shadows` of those lights.
    #[serde(default)]
    pub volumetric_shadows: Option<bool>,
}

/// True when `text` is a scene file with a top-level `gltf` key (a text
/// that does not parse is not, and is reported by the scene-file parser).
pub fn is_sidecar(text: &str, format: Format) -> bool {
    match format {
        Format::Toml => toml::from_str::<toml::Table>(text).is_ok_and(|t| t.contains_key("gltf")),
        Format::Json => serde_json::from_str::<serde_json::Value>(text).is_ok_and(|v| v.get("gltf").is_some()),
    }
}

/// Where the `gltf` value stands in the sidecar text.
fn gltf_position(text: &str, format: Format) -> Option<(usize, usize)> {
    #[derive(Deserialize)]
    struct Span {
        gltf: toml::Spanned<String>,
    }
    match format {
        Format::Toml => toml::from_str::<Span>(text)
            .ok()
            .map(|s| line_col(text, s.gltf.span().start)),
        Format::Json => text.find("\"gltf\"").map(|k| line_col(text, k)),
    }
}

/// Parses a sidecar, reads its glTF file (relative to `dir`), and builds the
/// scene; `name` names the sidecar in errors.
pub fn build_sidecar(
    text: &str,
    format: Format,
    name: &str,
    dir: Option<&Path>,
    o: &Overrides,
) -> Result<airlight_core::scene::Scene, SceneError> {
    let mut sc: Sidecar = deserialize(text, format, name)?;
    locate_mesh_paths(&mut sc.objects, text, format);
    if sc.gltf.is_empty() {
        return Err(SceneError {
            position: gltf_position(text, format),
            ..err(name, Some("gltf".into()), "must name a .gltf or .glb file")
        });
    }
    let path = match dir {
        Some(d) => d.join(&sc.gltf),
        None => PathBuf::from(&sc.gltf),
    };
    if let Err(e) = std::fs::metadata(&path) {
        return Err(SceneError {
            position: gltf_position(text, format),
            ..err(
                name,
                Some("gltf".into()),
                format!("{}: cannot read: {e}", path.display()),
            )
        });
    }
    let g = crate::gltf::load(&path, sc.intensity_scale.unwrap_or(1.0))?;
    assemble(g, &path.display().to_string(), Some(sc), name, dir, o)
}

/// Reads a bare `.gltf` / `.glb` file and builds the scene: the medium from
/// [`Overrides::medium`], default render settings.
pub fn build_gltf(path: &Path, o: &Overrides) -> Result<airlight_core::scene::Scene, SceneError> {
    let name = path.display().to_string();
    let g = crate::gltf::load(path, 1.0)?;
    assemble(g, &name, None, &name, path.parent(), o)
}

/// The scene file that a glTF scene and its sidecar (if any) amount to,
/// built with the command line's overrides. `gltf_name` names the glTF file,
/// `name` the sidecar (or the glTF file), `dir` the sidecar's directory.
fn assemble(
    g: GltfScene,
    gltf_name: &str,
    sc: Option<Sidecar>,
    name: &str,
    dir: Option<&Path>,
    o: &Overrides,
) -> Result<airlight_core::scene::Scene, SceneError> {
    let (cam, medium, lights, objects, render, animation, patches) = match sc {
        Some(s) => (
            s.camera,
            s.medium,
            s.lights,
            s.objects,
            s.render,
            s.animation,
            s.gltf_lights,
        ),
        None => (
            None,
            None,
            Vec::new(),
            Vec::new(),
            RenderField::default(),
            None,
            Default::default(),
        ),
    };
    let mut g = g;
    for (n, patch) in &patches {
        let field = format!("gltf_lights.{n}");
        let mut found = false;
        for (l, ln) in g.lights.iter_mut().zip(&g.light_names) {
            if ln.as_deref() != Some(n.as_str()) {
                continue;
            }
            found = true;
            if let Some(p) = &patch.profile {
                if matches!(l.light.profile(), airlight_core::Profile::Uniform) {
                    return Err(err(name, Some(field), "is a point light; a profile needs a spot light"));
                }
                let spec = serde_json::json!({
                    "type": "spot",
                    "position": l.light.position(),
                    "direction": l.light.axis(),
                    "intensity": l.intensity,
                    "profile": p,
                });
                let mut nl = LightField::deserialize(spec)
                    .map_err(|e| err(name, Some(format!("{field}.profile")), e.to_string()))?;
                nl.volumetric_shadows = l.volumetric_shadows;
                *l = nl;
            }
            if let Some(v) = patch.volumetric_shadows {
                l.volumetric_shadows = v;
            }
        }
        if !found {
            return Err(err(name, Some(field), format!("{gltf_name} has no light named {n:?}")));
        }
    }
    let camera = match (&o.camera, cam) {
        (None, Some(SidecarCamera::Own(c))) => c,
        (Some(n), Some(SidecarCamera::Gltf { width, height, .. })) => pick(&g, Some(n), width, height, gltf_name)?,
        (Some(n), _) => pick(&g, Some(n), None, None, gltf_name)?,
        (None, Some(SidecarCamera::Gltf { name: n, width, height })) => {
            pick(&g, n.as_deref(), width, height, gltf_name)?
        }
        (None, None) => pick(&g, None, None, None, gltf_name)?,
    };
    let medium = o.medium.or(medium).ok_or_else(|| {
        err(
            name,
            Some("medium".into()),
            "glTF has no fog: give the medium with --medium '{\"sigma_s\": .., \"sigma_t\": ..}' or in a [medium] table of a sidecar scene file (gltf = \"...\")",
        )
    })?;
    let n_gltf = g.lights.len();
    let mut all_lights = g.lights;
    all_lights.extend(lights);
    if let Some(a) = &animation {
        if let Some(&k) = a.lights.iter().find(|&&k| k >= all_lights.len()) {
            return Err(err(
                name,
                Some("animation.lights".into()),
                format!(
                    "light index {k} is out of range (the scene has {} lights, {n_gltf} from the glTF file)",
                    all_lights.len()
                ),
            ));
        }
    }
    let mut all_objects: Vec<ObjectField> = g.objects.into_iter().map(ObjectField::Ready).collect();
    all_objects.extend(objects);
    let file = SceneFile {
        camera: CameraField(camera),
        medium,
        lights: all_lights,
        objects: all_objects,
        render,
        animation,
    };
    let o = Overrides {
        camera: None,
        ..o.clone()
    };
    build(file, dir, name, &o)
}

fn pick(g: &GltfScene, n: Option<&str>, w: Option<u32>, h: Option<u32>, gltf_name: &str) -> Result<Camera, SceneError> {
    let field = if n.is_some() {
        "--camera / camera.name"
    } else {
        "camera"
    };
    g.pick_camera(n)
        .and_then(|c| c.camera(w, h))
        .map_err(|e| err(gltf_name, Some(field.into()), e))
}
