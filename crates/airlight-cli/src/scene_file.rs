//! Scene files (conventions.md section 6), TOML or JSON by extension, and the
//! OBJ meshes they name.
//!
//! Every table is deserialised with unknown fields rejected and converted
//! into validated core types during deserialisation (the types of `spec.rs`
//! for the medium and the lights), so that every error names the file, the
//! line and column where the parser knows them, and the field's path:
//!
//! ```text
//! stage.toml:14:1: lights[1]: light.profile.outer_angle: must be greater than inner_angle ... (got 10)
//! ```
//!
//! Beyond section 6, one optional table animates a scene for `--frame K`:
//!
//! ```toml
//! [animation]
//! frames = 64            # one turn in 64 frames
//! lights = [0, 1]        # indices into [[lights]] that spin
//! pivot  = [0.0, 0.0, 0.0]   # the vertical (+y) axis they spin about
//! ```
//!
//! Frame `K` turns those lights (position and direction) by `360 K / frames`
//! degrees about the vertical axis through `pivot`, counter-clockwise seen
//! from above (+z towards +x), as `rotate_y` does for objects.

use std::fmt;
use std::path::{Path, PathBuf};

use airlight_core::scene::{self, box_triangles, Camera, Object, RenderSettings, Shape, Transform};
use airlight_core::{Light, Method};
use serde::Deserialize;

use crate::spec::{Colour, LightField, MediumField, MethodField};

/// The default `[render]` tolerance (relative).
pub const DEFAULT_TOLERANCE: f64 = 1e-4;

/// A scene-file or mesh error, ready to print.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneError {
    pub file: String,
    /// 1-based line and column, where known.
    pub position: Option<(usize, usize)>,
    /// The field's path, e.g. `objects[2].radius`.
    pub path: Option<String>,
    pub message: String,
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some((l, c)) = self.position {
            write!(f, ":{l}:{c}")?;
        }
        write!(f, ": ")?;
        if let Some(p) = &self.path {
            write!(f, "{p}: ")?;
        }
        write!(f, "{}", self.message)
    }
}

impl std::error::Error for SceneError {}

fn err(file: &str, path: Option<String>, message: impl Into<String>) -> SceneError {
    SceneError {
        file: file.to_string(),
        position: None,
        path,
        message: message.into(),
    }
}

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
    Ready(Object),
    Mesh {
        path: String,
        transform: Transform,
        albedo: [f64; 3],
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
                })
            }
        }
    }
}

// ---------------------------------------------------------------- render, animation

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
    pub method: Option<MethodField>,
    pub tolerance: Option<f64>,
    pub settings: RenderSettings,
}

impl Default for RenderField {
    fn default() -> Self {
        RenderField::try_from(RenderSpec::default()).expect("the defaults are valid")
    }
}

/// The method of a `[render]` table or the command line: a method given
/// without its own tolerance takes `tolerance` (default 1e-4).
pub fn resolve_method(method: Option<MethodField>, tolerance: Option<f64>) -> Method {
    let tol = tolerance.unwrap_or(DEFAULT_TOLERANCE);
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

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AnimationSpec {
    frames: u32,
    #[serde(default)]
    lights: Vec<usize>,
    #[serde(default)]
    pivot: Option<[f64; 3]>,
}

/// The `[animation]` table, validated.
#[derive(Clone, Debug, Deserialize)]
#[serde(try_from = "AnimationSpec")]
pub struct AnimationField {
    pub frames: u32,
    pub lights: Vec<usize>,
    pub pivot: [f64; 3],
}

impl TryFrom<AnimationSpec> for AnimationField {
    type Error = String;
    fn try_from(a: AnimationSpec) -> Result<Self, String> {
        if a.frames == 0 {
            return Err("animation.frames: must be >= 1".into());
        }
        let pivot = a.pivot.unwrap_or([0.0; 3]);
        if pivot.iter().any(|x| !x.is_finite()) {
            return Err("animation.pivot: must be finite".into());
        }
        Ok(AnimationField {
            frames: a.frames,
            lights: a.lights,
            pivot,
        })
    }
}

// ---------------------------------------------------------------- the file

/// A parsed scene file (meshes not yet loaded).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    pub camera: CameraField,
    pub medium: MediumField,
    #[serde(default)]
    pub lights: Vec<LightField>,
    #[serde(default)]
    pub objects: Vec<ObjectField>,
    #[serde(default)]
    pub render: RenderField,
    #[serde(default)]
    pub animation: Option<AnimationField>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Toml,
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

/// 1-based line and column of byte `offset` in `text`.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before
        .rfind('\n')
        .map_or(before.chars().count(), |k| before[k + 1..].chars().count())
        + 1;
    (line, col)
}

/// One line, in the words of the scene file rather than of our Rust types.
fn tidy(message: &str) -> String {
    let mut m = message.trim().replace('\n', "; ");
    m = m.replace(
        "data did not match any variant of untagged enum Colour",
        "a colour (albedo, background, sigma_s, sigma_t, intensity) must be a number or [r, g, b]",
    );
    m = m.replace(
        "data did not match any variant of untagged enum ScaleSpec",
        "scale must be a positive number or [x, y, z]",
    );
    m = m.replace(
        "data did not match any variant of untagged enum MethodSpec",
        "method must be a name or a table with a type",
    );
    for t in ["CameraSpec", "RenderSpec", "AnimationSpec", "MediumSpec", "SceneFile"] {
        m = m.replace(&format!("struct {t}"), "a table");
    }
    m
}

fn path_of(p: &serde_path_to_error::Path) -> Option<String> {
    let s = p.to_string();
    (s != ".").then_some(s)
}

/// Parses and validates scene text; `file` names it in errors.
pub fn parse(text: &str, format: Format, file: &str) -> Result<SceneFile, SceneError> {
    let scene: SceneFile = match format {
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
            let r: Result<SceneFile, _> = serde_path_to_error::deserialize(&mut de);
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
    };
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
    Ok(scene)
}

/// The embedded default scene (the concert stage).
pub const DEFAULT_SCENE: &str = include_str!("../../../examples/stage.toml");
pub const DEFAULT_SCENE_NAME: &str = "<embedded stage.toml>";

/// Options from the command line that change the scene.
#[derive(Clone, Debug, Default)]
pub struct Overrides {
    pub width: Option<u32>,
    pub height: Option<u32>,
    pub method: Option<MethodField>,
    pub tolerance: Option<f64>,
    pub samples_per_pixel: Option<u32>,
    pub frame: Option<u32>,
    /// `--no-volumetric-shadows`: off for every light.
    pub no_volumetric_shadows: bool,
}

/// Reads, parses, loads the meshes and builds the core scene. `None` renders
/// the embedded default.
pub fn load(path: Option<&Path>, o: &Overrides) -> Result<scene::Scene, SceneError> {
    let (text, name, dir, format) = match path {
        None => (
            DEFAULT_SCENE.to_string(),
            DEFAULT_SCENE_NAME.to_string(),
            None,
            Format::Toml,
        ),
        Some(p) => {
            let name = p.display().to_string();
            let format = Format::of(p).ok_or_else(|| {
                err(
                    &name,
                    None,
                    "unknown scene format: the file name must end in .toml or .json",
                )
            })?;
            let text = std::fs::read_to_string(p).map_err(|e| err(&name, None, format!("cannot read: {e}")))?;
            (
                text,
                name,
                Some(p.parent().map(Path::to_path_buf).unwrap_or_default()),
                format,
            )
        }
    };
    let file = parse(&text, format, &name)?;
    build(file, dir.as_deref(), &name, o)
}

/// Builds the core scene from a parsed file, loading meshes relative to `dir`
/// (the current directory for the embedded scene).
pub fn build(file: SceneFile, dir: Option<&Path>, name: &str, o: &Overrides) -> Result<scene::Scene, SceneError> {
    let mut camera = file.camera.0;
    let (w0, h0) = (camera.width, camera.height);
    let (w, h) = match (o.width, o.height) {
        (None, None) => (w0, h0),
        (Some(w), Some(h)) => (w, h),
        // One given: keep the aspect ratio.
        (Some(w), None) => (w, ((w as f64 * h0 as f64 / w0 as f64).round() as u32).max(1)),
        (None, Some(h)) => (((h as f64 * w0 as f64 / h0 as f64).round() as u32).max(1), h),
    };
    camera = camera
        .with_resolution(w, h)
        .map_err(|e| err(name, Some("--width/--height".into()), e.to_string()))?;

    let mut settings = file.render.settings;
    if o.method.is_some() || o.tolerance.is_some() {
        let method = o.method.or(file.render.method);
        let tol = o.tolerance.or(file.render.tolerance);
        settings.method = resolve_method(method, tol);
    }
    if let Some(n) = o.samples_per_pixel {
        settings.samples_per_pixel = n;
    }
    if o.no_volumetric_shadows {
        settings.volumetric_shadows = false;
    }
    settings
        .validate()
        .map_err(|e| err(name, Some("command line".into()), e.to_string()))?;

    let mut lights: Vec<(Light, [f64; 3])> = file.lights.iter().map(|l| (l.light, l.intensity)).collect();
    if let Some(k) = o.frame {
        let a = file.animation.as_ref().ok_or_else(|| {
            err(
                name,
                Some("--frame".into()),
                "the scene has no [animation] table, so it has only one frame",
            )
        })?;
        let turn = (k % a.frames) as f64 / a.frames as f64 * 360.0;
        for &i in &a.lights {
            lights[i].0 = spin(&lights[i].0, a.pivot, turn);
        }
    }

    let mut objects = Vec::with_capacity(file.objects.len());
    for (k, obj) in file.objects.into_iter().enumerate() {
        match obj {
            ObjectField::Ready(o) => objects.push(o),
            ObjectField::Mesh {
                path,
                transform,
                albedo,
            } => {
                let full = match dir {
                    Some(d) => d.join(&path),
                    None => PathBuf::from(&path),
                };
                let tris = obj::load(&full, &transform)
                    .map_err(|e| err(name, Some(format!("objects[{k}].path")), e.to_string()))?;
                objects.push(Object {
                    shape: Shape::Triangles(tris),
                    albedo,
                });
            }
        }
    }
    let mut sc = scene::Scene::new(camera, file.medium.medium, lights, objects, settings)
        .map_err(|e| err(name, None, e.to_string()))?;
    for (k, l) in file.lights.iter().enumerate() {
        sc.set_light_volumetric_shadows(k, l.volumetric_shadows);
    }
    Ok(sc)
}

/// A light turned by `deg` degrees about the vertical axis through `pivot`.
fn spin(l: &Light, pivot: [f64; 3], deg: f64) -> Light {
    let xf = Transform {
        translate: [0.0; 3],
        rotate_y_deg: deg,
        scale: [1.0; 3],
    };
    let rel = [
        l.position[0] - pivot[0],
        l.position[1] - pivot[1],
        l.position[2] - pivot[2],
    ];
    let p = xf.apply(rel);
    let position = [p[0] + pivot[0], p[1] + pivot[1], p[2] + pivot[2]];
    let axis = xf.apply(l.axis);
    Light {
        position,
        axis,
        profile: l.profile,
    }
}

/// OBJ meshes through `tobj`, with the line of the first malformed statement
/// found by a scan of our own (tobj does not report it).
pub mod obj {
    use std::path::Path;

    use airlight_core::scene::Transform;

    use super::SceneError;

    /// Most triangles accepted from one file.
    pub const MAX_TRIANGLES: usize = 50_000_000;

    fn fail(path: &Path, line: Option<usize>, message: String) -> SceneError {
        SceneError {
            file: path.display().to_string(),
            position: line.map(|l| (l, 1)),
            path: None,
            message,
        }
    }

    /// The first line that is not a well-formed `v` or `f` statement (the
    /// statements the renderer uses), with what is wrong with it.
    fn first_bad_line(text: &str) -> Option<(usize, String)> {
        let mut vertices = 0i64;
        for (k, line) in text.lines().enumerate() {
            let mut tok = line.split_whitespace();
            match tok.next() {
                Some("v") => {
                    let xs: Vec<_> = tok.collect();
                    if xs.len() < 3
                        || xs
                            .iter()
                            .take(3)
                            .any(|x| x.parse::<f32>().map_or(true, |v| !v.is_finite()))
                    {
                        return Some((k + 1, "a vertex needs three finite coordinates".into()));
                    }
                    vertices += 1;
                }
                Some("f") => {
                    let refs: Vec<_> = tok.collect();
                    if refs.len() < 3 {
                        return Some((k + 1, "a face needs at least three vertices".into()));
                    }
                    for r in refs {
                        let i = r.split('/').next().unwrap_or("").parse::<i64>();
                        match i {
                            Ok(i) if (i > 0 && i <= vertices) || (i < 0 && -i <= vertices) => {}
                            Ok(i) => {
                                return Some((
                                    k + 1,
                                    format!("face vertex {i} does not exist (only {vertices} vertices so far)"),
                                ))
                            }
                            Err(_) => return Some((k + 1, format!("malformed face vertex {r:?}"))),
                        }
                    }
                }
                _ => {}
            }
        }
        None
    }

    /// The triangles of every model in the file, transformed to world space.
    pub fn load(path: &Path, xf: &Transform) -> Result<Vec<[[f64; 3]; 3]>, SceneError> {
        let text =
            std::fs::read_to_string(path).map_err(|e| fail(path, None, format!("cannot read mesh file: {e}")))?;
        if let Some((line, why)) = first_bad_line(&text) {
            return Err(fail(path, Some(line), format!("malformed OBJ: {why}")));
        }
        let opts = tobj::LoadOptions {
            triangulate: true,
            ignore_points: true,
            ignore_lines: true,
            ..Default::default()
        };
        let loaded = std::panic::catch_unwind(|| {
            tobj::load_obj_buf(&mut text.as_bytes(), &opts, |_| Err(tobj::LoadError::OpenFileFailed))
        });
        let models = match loaded {
            Ok(Ok((models, _materials))) => models,
            Ok(Err(e)) => return Err(fail(path, None, format!("malformed OBJ: {e}"))),
            Err(_) => return Err(fail(path, None, "malformed OBJ: the OBJ reader failed".into())),
        };
        let mut out = Vec::new();
        for m in &models {
            let pos = &m.mesh.positions;
            let nv = pos.len() / 3;
            for f in m.mesh.indices.chunks_exact(3) {
                let mut tri = [[0.0; 3]; 3];
                for (c, &i) in f.iter().enumerate() {
                    let i = i as usize;
                    if i >= nv {
                        return Err(fail(
                            path,
                            None,
                            format!("malformed OBJ: vertex index {} out of range", i + 1),
                        ));
                    }
                    let v = [pos[3 * i] as f64, pos[3 * i + 1] as f64, pos[3 * i + 2] as f64];
                    tri[c] = xf.apply(v);
                }
                out.push(tri);
            }
            if out.len() > MAX_TRIANGLES {
                return Err(fail(path, None, format!("more than {MAX_TRIANGLES} triangles")));
            }
        }
        if out.is_empty() {
            return Err(fail(path, None, "the OBJ file has no faces".into()));
        }
        Ok(out)
    }

    #[cfg(test)]
    mod tests {
        use super::*;

        #[test]
        fn bad_lines_are_found() {
            assert_eq!(first_bad_line("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"), None);
            assert_eq!(first_bad_line("v 0 0 0\nv 1 0\n").map(|x| x.0), Some(2));
            assert_eq!(
                first_bad_line("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n").map(|x| x.0),
                Some(4)
            );
            assert_eq!(first_bad_line("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1/2/3 -2//1 -3\n"), None);
            assert_eq!(first_bad_line("v nan 0 0\n").map(|x| x.0), Some(1));
            assert_eq!(first_bad_line("f a b c\n").map(|x| x.0), Some(1));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = r#"
[camera]
position = [0.0, 1.6, -6.0]
look_at  = [0.0, 1.0, 0.0]
fov_y    = 50.0
width    = 16
height   = 9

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

[render]
method = "auto"
tolerance = 1e-4
samples_per_pixel = 1
background = [0.0, 0.0, 0.0]
"#;

    fn toml_err(text: &str) -> SceneError {
        parse(text, Format::Toml, "s.toml").unwrap_err()
    }

    #[test]
    fn conventions_example_parses() {
        let s = parse(MINIMAL, Format::Toml, "s.toml").unwrap();
        assert_eq!(s.camera.0.width, 16);
        assert_eq!(s.lights.len(), 1);
        assert_eq!(s.render.settings.method, Method::Auto { tolerance: 1e-4 });
        let sc = build(s, None, "s.toml", &Overrides::default()).unwrap();
        assert_eq!(sc.planes.len(), 1);
    }

    #[test]
    fn default_scene_parses_and_builds() {
        let s = parse(DEFAULT_SCENE, Format::Toml, DEFAULT_SCENE_NAME).unwrap();
        build(s, Some(Path::new("../../examples")), "stage", &Overrides::default()).unwrap();
    }

    #[test]
    fn json_scene_parses() {
        let v: toml::Value = toml::from_str(MINIMAL).unwrap();
        let json = serde_json::to_string_pretty(&v).unwrap();
        let s = parse(&json, Format::Json, "s.json").unwrap();
        assert_eq!(s.camera.0.height, 9);
    }

    #[test]
    fn errors_name_line_column_and_field() {
        let e = toml_err(&MINIMAL.replace("fov_y    = 50.0", "fov_y    = 180.0"));
        assert_eq!(e.path.as_deref(), Some("camera"));
        assert!(e.message.contains("camera.fov_y"), "{e}");
        assert_eq!(e.position.map(|p| p.0), Some(2), "{e}");

        let e = toml_err(&MINIMAL.replace("sigma_s = [0.04, 0.04, 0.045]", "sigma_s = [0.04, 0.04, 0.06]"));
        assert!(e.message.contains("medium.sigma_t"), "{e}");

        let e = toml_err(&MINIMAL.replace("albedo = [0.5, 0.5, 0.5]", "albedo = [0.5, 0.5, 0.5]\ncolour = 1"));
        assert!(e.message.contains("unknown field `colour`"), "{e}");
        assert!(e.path.as_deref().unwrap_or("").starts_with("objects[0]"), "{e}");

        let e = toml_err(&MINIMAL.replace("width    = 16\n", ""));
        assert!(e.message.contains("missing field `width`"), "{e}");

        let e = toml_err(&MINIMAL.replace("width    = 16", "width    = \"16\""));
        assert!(e.path.as_deref() == Some("camera.width"), "{e}");
        assert_eq!(e.position, Some((6, 12)), "{e}");

        let e = toml_err(&MINIMAL.replace("[render]", "[render"));
        assert!(e.position.is_some(), "{e}");

        let e = toml_err(&MINIMAL.replace("g = 0.8", "g = 1.0"));
        assert!(e.message.contains("medium.phase.g"), "{e}");

        let e = toml_err(&MINIMAL.replace("inner_angle = 15.0", "inner_angle = 25.0"));
        assert!(e.message.contains("outer_angle"), "{e}");
        assert_eq!(e.path.as_deref(), Some("lights[0]"), "{e}");

        let e = toml_err(&MINIMAL.replace("height   = 9", "height   = 16385"));
        assert!(e.message.contains("camera.height"), "{e}");

        let e = toml_err(&MINIMAL.replace("normal = [0.0, 1.0, 0.0]", "normal = [0.0, 0.0, 0.0]"));
        assert!(e.message.contains("normal"), "{e}");

        let e = toml_err(&MINIMAL.replace("fov_y    = 50.0", "fov_y    = nan"));
        assert!(e.message.contains("camera.fov_y"), "{e}");

        let e = toml_err(&MINIMAL.replace("samples_per_pixel = 1", "samples_per_pixel = 0"));
        assert!(e.message.contains("samples_per_pixel"), "{e}");
    }

    #[test]
    fn json_errors_have_line_and_column() {
        let e = parse(
            "{\"camera\": {\"position\": [0, 0, 0],\n \"look_at\": 3}}",
            Format::Json,
            "s.json",
        )
        .unwrap_err();
        assert_eq!(e.path.as_deref(), Some("camera.look_at"));
        assert_eq!(e.position.map(|p| p.0), Some(2));
        let e = parse("{\"camera\": ", Format::Json, "s.json").unwrap_err();
        assert!(e.position.is_some(), "{e}");
        let e = parse("{} x", Format::Json, "s.json").unwrap_err();
        assert!(e.to_string().starts_with("s.json:"), "{e}");
    }

    #[test]
    fn overrides_apply() {
        let s = parse(MINIMAL, Format::Toml, "s.toml").unwrap();
        let o = Overrides {
            width: Some(32),
            method: Some(MethodField {
                method: Method::Reference,
                has_tolerance: false,
            }),
            ..Default::default()
        };
        let sc = build(s, None, "s.toml", &o).unwrap();
        assert_eq!((sc.camera.width, sc.camera.height), (32, 18));
        assert_eq!(sc.settings.method, Method::Reference);
        let s = parse(MINIMAL, Format::Toml, "s.toml").unwrap();
        let o = Overrides {
            tolerance: Some(1e-3),
            ..Default::default()
        };
        assert_eq!(
            build(s, None, "s.toml", &o).unwrap().settings.method,
            Method::Auto { tolerance: 1e-3 }
        );
        let s = parse(MINIMAL, Format::Toml, "s.toml").unwrap();
        let o = Overrides {
            frame: Some(3),
            ..Default::default()
        };
        assert!(build(s, None, "s.toml", &o)
            .unwrap_err()
            .to_string()
            .contains("--frame"));
    }

    #[test]
    fn volumetric_shadows_render_table_light_and_flag() {
        // A ball in the spot's beam: its shadow darkens the fog below it.
        let ball = "[[objects]]\ntype = \"sphere\"\ncenter = [0.0, 2.5, 0.1]\nradius = 0.4\nalbedo = 0.5\n";
        let text = format!("{MINIMAL}\n{ball}");
        let load =
            |text: &str, o: &Overrides| build(parse(text, Format::Toml, "s.toml").unwrap(), None, "s.toml", o).unwrap();
        let on = load(&text, &Overrides::default());
        assert!(on.settings.volumetric_shadows && on.volumetric_shadows_of(0));
        let flag = load(
            &text,
            &Overrides {
                no_volumetric_shadows: true,
                ..Default::default()
            },
        );
        assert!(!flag.volumetric_shadows_of(0));
        let table = load(
            &text.replace(
                "background = [0.0, 0.0, 0.0]",
                "background = [0.0, 0.0, 0.0]\nvolumetric_shadows = false",
            ),
            &Overrides::default(),
        );
        assert!(!table.settings.volumetric_shadows);
        let light = load(
            &text.replace(
                "outer_angle = 25.0 }",
                "outer_angle = 25.0 }\nvolumetric_shadows = false",
            ),
            &Overrides::default(),
        );
        assert!(light.settings.volumetric_shadows && !light.volumetric_shadows_of(0));
        // Looking down through the shadow below the ball.
        let (o, d) = ([0.6, 1.8, -1.0], [-0.5, -0.3, 0.8]);
        let d = airlight_core::math::normalize(d).unwrap();
        let a = on.trace(o, d).unwrap().airlight[0];
        let b = flag.trace(o, d).unwrap().airlight[0];
        assert!(a < 0.95 * b, "{a} vs {b}");
        assert_eq!(table.trace(o, d).unwrap(), flag.trace(o, d).unwrap());
        assert_eq!(light.trace(o, d).unwrap(), flag.trace(o, d).unwrap());
        let bad = text.replace(
            "background = [0.0, 0.0, 0.0]",
            "background = [0.0, 0.0, 0.0]\nvolumetric_shadows = 3",
        );
        assert!(parse(&bad, Format::Toml, "s.toml")
            .unwrap_err()
            .to_string()
            .contains("volumetric_shadows"));
    }

    #[test]
    fn animation_spins_lights_about_the_pivot() {
        let text = format!("{MINIMAL}\n[animation]\nframes = 4\nlights = [0]\npivot = [0.0, 0.0, 1.0]\n");
        let s = parse(&text, Format::Toml, "s.toml").unwrap();
        let sc = build(
            s,
            None,
            "s.toml",
            &Overrides {
                frame: Some(1),
                ..Default::default()
            },
        )
        .unwrap();
        let p = sc.lights[0].0.position;
        // (0, 4, 0) relative (0, 4, -1) turned 90 degrees: (-1, 4, 0) + pivot.
        assert!(
            (p[0] + 1.0).abs() < 1e-12 && (p[1] - 4.0).abs() < 1e-12 && (p[2] - 1.0).abs() < 1e-12,
            "{p:?}"
        );
        let bad = format!("{MINIMAL}\n[animation]\nframes = 4\nlights = [1]\n");
        assert!(toml_err(&bad).to_string().contains("animation.lights"));
    }

    mod fuzz {
        use super::*;
        use proptest::prelude::*;

        fn mutate(text: &str, edits: &[(usize, u8, u8)]) -> String {
            let mut b = text.as_bytes().to_vec();
            for &(pos, op, byte) in edits {
                if b.is_empty() {
                    break;
                }
                let p = pos % b.len();
                match op % 3 {
                    0 => b[p] = byte,
                    1 => {
                        b.remove(p);
                    }
                    _ => b.insert(p, byte),
                }
            }
            String::from_utf8_lossy(&b).into_owned()
        }

        fn check(text: &str) {
            for f in [Format::Toml, Format::Json] {
                if let Ok(s) = parse(text, f, "fuzz") {
                    // Mesh paths would touch the file system: build the rest.
                    let mut s = s;
                    s.objects.retain(|o| matches!(o, ObjectField::Ready(_)));
                    let _ = build(s, None, "fuzz", &Overrides::default());
                }
            }
        }

        fn json_minimal() -> String {
            let v: toml::Value = toml::from_str(MINIMAL).unwrap();
            serde_json::to_string_pretty(&v).unwrap()
        }

        proptest! {
            #![proptest_config(ProptestConfig::with_cases(256))]
            #[test]
            fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..512)) {
                check(&String::from_utf8_lossy(&bytes));
            }

            #[test]
            fn mutated_scenes_never_panic(edits in proptest::collection::vec((any::<usize>(), any::<u8>(), 32u8..127), 1..8)) {
                check(&mutate(MINIMAL, &edits));
                check(&mutate(&json_minimal(), &edits));
            }
        }

        proptest! {
            #![proptest_config(ProptestConfig::with_cases(20000))]
            #[test]
            #[ignore = "long fuzz run: cargo test -p airlight-cli -- --ignored"]
            fn mutated_scenes_never_panic_long(edits in proptest::collection::vec((any::<usize>(), any::<u8>(), any::<u8>()), 1..16)) {
                check(&mutate(MINIMAL, &edits));
                check(&mutate(&json_minimal(), &edits));
                check(&mutate(DEFAULT_SCENE, &edits));
            }
        }
    }
}
