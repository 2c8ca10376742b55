//! The scene file's tables (conventions.md section 6), TOML or JSON, parsed
//! into a [`SceneFile`] whose values are already validated: every table is
//! deserialised with unknown fields rejected and converted into core types
//! *during* deserialisation (the types of [`spec`](crate::spec) for the
//! medium and the lights), so that every error names the file, the line and
//! column where the parser knows them, and the field's path. Meshes are
//! named here and loaded by [`build`](fn@crate::build).

use std::path::Path;

use airlight_core::scene::{self, box_triangles, Camera, Object, RenderSettings, Shape, Transform};
use airlight_core::Method;
use serde::Deserialize;

use crate::animation::AnimationField;
use crate::error::{err, line_col, path_of, tidy};
use crate::spec::{Colour, LightField, MediumField, MethodField};
use crate::SceneError;

// ---------------------------------------------------------------- camera

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraSpec {
    position: [f64; 3],
    look_at: [f64; 3],
    #[serde(default = "default_up")]
    up: [f64; 3],
    fov_y: f64,
    width: u32,
    height: u32,
}

fn default_up() -> [f64; 3] {
    [0.0, 1.0, 0.0]
}

/// A validated `[camera]` table.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(try_from = "CameraSpec")]
pub struct CameraField(pub Camera);

impl TryFrom<CameraSpec> for CameraField {
    type Error = String;
    fn try_from(c: CameraSpec) -> Result<Self, String> {
        Camera::new(c.position, c.look_at, c.up, c.fov_y, c.width, c.height)
            .map(CameraField)
            .map_err(|e| e.to_string())
    }
}

// ---------------------------------------------------------------- objects

#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(untagged)]
enum ScaleSpec {
    Uniform(f64),
    Axes([f64; 3]),
}

#[derive(Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
enum ObjectSpec {
    Plane {
        point: [f64; 3],
        normal: [f64; 3],
        albedo: Colour,
    },
    Sphere {
        center: [f64; 3],
        radius: f64,
        albedo: Colour,
    },
    Box {
        min: [f64; 3],
        max: [f64; 3],
        albedo: Colour,
        translate: Option<[f64; 3]>,
        rotate_y: Option<f64>,
        scale: Option<ScaleSpec>,
    },
    Mesh {
        path: String,
        albedo: Colour,
        translate: Option<[f64; 3]>,
        rotate_y: Option<f64>,
        scale: Option<ScaleSpec>,
    },
}

/// A validated object; a mesh is loaded later, relative to the scene file.
#[derive(Clone, Debug, Deserialize)]
#[serde(try_from = "ObjectSpec")]
pub enum ObjectField {
    /// A plane, sphere or box, ready for the core.
    Ready(Object),
    /// A mesh: the OBJ file's path as written, its transform and albedo.
    Mesh {
        /// The OBJ file, relative to the scene file's directory.
        path: String,
        /// `translate`, `rotate_y`, `scale`.
        transform: Transform,
        /// RGB albedo in [0, 1].
        albedo: [f64; 3],
        /// 1-based line and column of the `path` value in the scene file,
        /// where found (filled in by [`parse`]).
        position: Option<(usize, usize)>,
    },
}

fn transform(t: Option<[f64; 3]>, r: Option<f64>, s: Option<ScaleSpec>) -> Result<Transform, String> {
    let scale = match s {
        None => [1.0; 3],
        Some(ScaleSpec::Uniform(v)) => [v; 3],
        Some(ScaleSpec::Axes(v)) => v,
    };
    Transform::new(t.unwrap_or([0.0; 3]), r.unwrap_or(0.0), scale).map_err(|e| e.to_string())
}

impl TryFrom<ObjectSpec> for ObjectField {
    type Error = String;
    fn try_from(o: ObjectSpec) -> Result<Self, String> {
        let ready = |shape: Shape, albedo: Colour| {
            let o = Object {
                shape,
                albedo: albedo.rgb(),
            };
            scene::validate_object(&o).map_err(|e| e.to_string())?;
            Ok(ObjectField::Ready(o))
        };
        match o {
            ObjectSpec::Plane { point, normal, albedo } => ready(Shape::Plane { point, normal }, albedo),
            ObjectSpec::Sphere { center, radius, albedo } => ready(Shape::Sphere { center, radius }, albedo),
            ObjectSpec::Box {
                min,
                max,
                albedo,
                translate,
                rotate_y,
                scale,
            } => {
                scene::shapes::check_box(min, max).map_err(|e| e.to_string())?;
                let xf = transform(translate, rotate_y, scale)?;
                ready(Shape::Triangles(box_triangles(min, max, &xf).to_vec()), albedo)
            }
            ObjectSpec::Mesh {
                path,
                albedo,
                translate,
                rotate_y,
                scale,
            } => {
                if path.is_empty() {
                    return Err("path: must name an OBJ file".into());
                }
                let transform = transform(translate, rotate_y, scale)?;
                // Validate the albedo now (with a placeholder shape).
                let o = Object {
                    shape: Shape::Triangles(Vec::new()),
                    albedo: albedo.rgb(),
                };
                scene::validate_object(&o).map_err(|e| e.to_string())?;
                Ok(ObjectField::Mesh {
                    path,
                    transform,
                    albedo: albedo.rgb(),
                    position: None,
                })
            }
        }
    }
}

// ---------------------------------------------------------------- render

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RenderSpec {
    method: Option<MethodField>,
    tolerance: Option<f64>,
    samples_per_pixel: Option<u32>,
    background: Option<Colour>,
    volumetric_shadows: Option<bool>,
}

/// The `[render]` table, validated.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(try_from = "RenderSpec")]
pub struct RenderField {
    /// The `method` as written (a command-line `--tolerance` re-resolves it).
    pub method: Option<MethodField>,
    /// The `tolerance` as written.
    pub tolerance: Option<f64>,
    /// The resolved settings.
    pub settings: RenderSettings,
}

impl Default for RenderField {
    fn default() -> Self {
        RenderField::try_from(RenderSpec::default()).expect("the defaults are valid")
    }
}

/// The method of a `[render]` table or the command line: a method given
/// without its own tolerance takes `tolerance` (default
/// [`RenderSettings::DEFAULT_TOLERANCE`], 1e-4).
pub fn resolve_method(method: Option<MethodField>, tolerance: Option<f64>) -> Method {
    let tol = tolerance.unwrap_or(RenderSettings::DEFAULT_TOLERANCE);
    match method {
        None => Method::Auto { tolerance: tol },
        Some(m) if m.has_tolerance && tolerance.is_none() => m.method,
        Some(m) => m.method.with_tolerance(tol),
    }
}

impl TryFrom<RenderSpec> for RenderField {
    type Error = String;
    fn try_from(r: RenderSpec) -> Result<Self, String> {
        let settings = RenderSettings {
            method: resolve_method(r.method, r.tolerance),
            samples_per_pixel: r.samples_per_pixel.unwrap_or(1),
            background: r.background.map_or([0.0; 3], Colour::rgb),
            volumetric_shadows: r.volumetric_shadows.unwrap_or(true),
        };
        settings.validate().map_err(|e| e.to_string())?;
        Ok(RenderField {
            method: r.method,
            tolerance: r.tolerance,
            settings,
        })
    }
}

// ---------------------------------------------------------------- the file

/// A parsed scene file (meshes not yet loaded).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    /// `[camera]`.
    pub camera: CameraField,
    /// `[medium]`.
    pub medium: MediumField,
    /// `[[lights]]`.
    #[serde(default)]
    pub lights: Vec<LightField>,
    /// `[[objects]]`.
    #[serde(default)]
    pub objects: Vec<ObjectField>,
    /// `[render]`.
    #[serde(default)]
    pub render: RenderField,
    /// `[animation]`.
    #[serde(default)]
    pub animation: Option<AnimationField>,
}

/// The syntax of a scene file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// TOML (`.toml`).
    Toml,
    /// JSON (`.json`).
    Json,
}

impl Format {
    /// By extension (`.toml`, `.json`, case-insensitive).
    pub fn of(path: &Path) -> Option<Format> {
        match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
            "toml" => Some(Format::Toml),
            "json" => Some(Format::Json),
            _ => None,
        }
    }
}

/// Parses and validates scene text; `file` names it in errors.
pub fn parse(text: &str, format: Format, file: &str) -> Result<SceneFile, SceneError> {
    let mut scene: SceneFile = deserialize(text, format, file)?;
    if let Some(a) = &scene.animation {
        if let Some(&k) = a.lights.iter().find(|&&k| k >= scene.lights.len()) {
            return Err(err(
                file,
                Some("animation.lights".into()),
                format!(
                    "light index {k} is out of range (the scene has {} lights)",
                    scene.lights.len()
                ),
            ));
        }
    }
    locate_mesh_paths(&mut scene.objects, text, format);
    Ok(scene)
}

/// Fills in where each mesh's `path` value stands in `text`: from the TOML
/// parser's spans, or for JSON (whose parser keeps none) the next occurrence
/// of the path as a JSON string after the previous mesh's.
pub(crate) fn locate_mesh_paths(objects: &mut [ObjectField], text: &str, format: Format) {
    #[derive(Deserialize)]
    struct Spans {
        #[serde(default)]
        objects: Vec<ObjectSpan>,
    }
    #[derive(Deserialize)]
    struct ObjectSpan {
        #[serde(default)]
        path: Option<toml::Spanned<String>>,
    }
    let spans: Vec<Option<usize>> = match format {
        Format::Toml => toml::from_str::<Spans>(text)
            .map(|s| s.objects.into_iter().map(|o| o.path.map(|p| p.span().start)).collect())
            .unwrap_or_default(),
        Format::Json => {
            let mut from = 0;
            objects
                .iter()
                .map(|o| match o {
                    ObjectField::Mesh { path, .. } => {
                        let quoted = serde_json::to_string(path).ok()?;
                        let k = from + text.get(from..)?.find(&quoted)?;
                        from = k + quoted.len();
                        Some(k)
                    }
                    ObjectField::Ready(_) => None,
                })
                .collect()
        }
    };
    for (o, at) in objects.iter_mut().zip(spans) {
        if let (ObjectField::Mesh { position, .. }, Some(at)) = (o, at) {
            *position = Some(line_col(text, at));
        }
    }
}

/// Deserialises TOML or JSON text into `T`, the error with the file, line,
/// column and field path (the scene file and the glTF sidecar share it).
pub(crate) fn deserialize<T: serde::de::DeserializeOwned>(
    text: &str,
    format: Format,
    file: &str,
) -> Result<T, SceneError> {
    Ok(match format {
        Format::Toml => {
            let de = toml::Deserializer::new(text);
            serde_path_to_error::deserialize(de).map_err(|e| {
                let path = path_of(e.path());
                let inner = e.into_inner();
                SceneError {
                    file: file.to_string(),
                    position: inner.span().map(|s| line_col(text, s.start)),
                    path,
                    message: tidy(inner.message()),
                }
            })?
        }
        Format::Json => {
            let mut de = serde_json::Deserializer::from_str(text);
            let r: Result<T, _> = serde_path_to_error::deserialize(&mut de);
            let json_err = |path: Option<String>, e: serde_json::Error| {
                let msg = e.to_string();
                // serde_json appends " at line L column C"; we print it in front.
                let msg = match msg.rfind(" at line ") {
                    Some(k) if e.line() > 0 => msg[..k].to_string(),
                    _ => msg,
                };
                SceneError {
                    file: file.to_string(),
                    position: (e.line() > 0).then(|| (e.line(), e.column())),
                    path,
                    message: tidy(&msg),
                }
            };
            let s = r.map_err(|e| {
                let path = path_of(e.path());
                json_err(path, e.into_inner())
            })?;
            de.end().map_err(|e| json_err(None, e))?;
            s
        }
    })
}
