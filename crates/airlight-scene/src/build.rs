//! From a file or text to the core's [`Scene`]: read (regular files of at
//! most [`MAX_FILE_BYTES`](crate::MAX_FILE_BYTES)), parse
//! ([`parse`]), apply the command line's [`Overrides`], load
//! the meshes relative to the scene file, turn the animated lights to the
//! frame asked for, and build.

use std::path::{Path, PathBuf};

use airlight_core::scene::{Object, Scene, Shape};
use airlight_core::Light;

use crate::error::err;
use crate::file::{parse, resolve_method, Format, ObjectField, SceneFile};
use crate::spec::{MediumField, MethodField};
use crate::{obj, SceneError};

/// The embedded default scene (the concert stage, `examples/stage.toml`).
pub const DEFAULT_SCENE: &str = include_str!("../../../examples/stage.toml");
/// The name errors give the embedded default scene.
pub const DEFAULT_SCENE_NAME: &str = "<embedded stage.toml>";

/// Changes to the scene from outside the file (the CLI's options). Each
/// `None` keeps what the file says.
#[derive(Clone, Debug, Default)]
pub struct Overrides {
    /// Image width; alone, the height follows the camera's aspect ratio.
    pub width: Option<u32>,
    /// Image height; alone, the width follows the camera's aspect ratio.
    pub height: Option<u32>,
    /// The air-light method (replaces `[render] method`).
    pub method: Option<MethodField>,
    /// The relative tolerance (replaces `[render] tolerance`).
    pub tolerance: Option<f64>,
    /// Samples per pixel.
    pub samples_per_pixel: Option<u32>,
    /// The frame of an animated scene (`[animation]`); an error without one.
    pub frame: Option<u32>,
    /// `--no-volumetric-shadows`: off for every light.
    pub no_volumetric_shadows: bool,
    /// `--medium`: replaces `[medium]` (the medium of a bare glTF file).
    pub medium: Option<MediumField>,
    /// `--camera NAME`: the glTF camera (node or camera name) to render
    /// from; an error for a scene that does not come from a glTF file.
    pub camera: Option<String>,
}

/// Reads, parses and builds the scene file at `path` (TOML or JSON by
/// extension; a glTF sidecar when it has a top-level `gltf` key; `.gltf` or
/// `.glb`: a glTF file, [`gltf`](crate::gltf)), meshes relative to its directory.
///
/// ```
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/stage.toml");
/// let scene = airlight_scene::load(path).unwrap();
/// assert_eq!((scene.camera.width(), scene.camera.height()), (960, 540));
/// let e = airlight_scene::load("no/such/scene.toml").unwrap_err();
/// assert!(e.to_string().starts_with("no/such/scene.toml: cannot read"));
/// ```
pub fn load(path: impl AsRef<Path>) -> Result<Scene, SceneError> {
    load_with(Some(path.as_ref()), &Overrides::default())
}

/// [`load`] with [`Overrides`]; `None` loads the embedded default scene
/// ([`DEFAULT_SCENE`], meshes relative to the current directory).
pub fn load_with(path: Option<&Path>, o: &Overrides) -> Result<Scene, SceneError> {
    let Some(p) = path else {
        return from_str_with(DEFAULT_SCENE, Format::Toml, DEFAULT_SCENE_NAME, None, o);
    };
    let name = p.display().to_string();
    let ext = p.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    if matches!(ext.as_deref(), Some("gltf" | "glb")) {
        return crate::gltf::sidecar::build_gltf(p, o);
    }
    let format = Format::of(p).ok_or_else(|| {
        err(
            &name,
            None,
            "unknown scene format: the file name must end in .toml, .json, .gltf or .glb",
        )
    })?;
    let text = crate::read::text(p).map_err(|e| err(&name, None, format!("cannot read: {e}")))?;
    let dir = p.parent().map(Path::to_path_buf).unwrap_or_default();
    from_str_with(&text, format, &name, Some(&dir), o)
}

/// Parses and builds scene text in `format`; errors name it `<string>`, and
/// meshes are read relative to the current directory.
///
/// ```
/// use airlight_scene::Format;
/// let text = r#"
/// [camera]
/// position = [0.0, 1.6, -6.0]
/// look_at  = [0.0, 1.0, 0.0]
/// fov_y    = 50.0
/// width    = 16
/// height   = 9
///
/// [medium]
/// sigma_s = 0.04
/// sigma_t = 0.05
///
/// [[lights]]
/// type = "point"
/// position  = [0.0, 4.0, 0.0]
/// intensity = 100.0
/// "#;
/// let scene = airlight_scene::from_str(text, Format::Toml).unwrap();
/// assert_eq!(scene.lights.len(), 1);
/// let e = airlight_scene::from_str(&text.replace("fov_y    = 50.0", "fov_y    = 180.0"), Format::Toml);
/// assert!(e.unwrap_err().to_string().starts_with("<string>:2:1: camera: camera.fov_y"));
/// ```
pub fn from_str(text: &str, format: Format) -> Result<Scene, SceneError> {
    from_str_with(text, format, "<string>", None, &Overrides::default())
}

/// [`from_str`] with the name errors give the text, the directory meshes
/// are relative to (`None`: the current directory) and [`Overrides`].
pub fn from_str_with(
    text: &str,
    format: Format,
    name: &str,
    dir: Option<&Path>,
    o: &Overrides,
) -> Result<Scene, SceneError> {
    if crate::gltf::sidecar::is_sidecar(text, format) {
        return crate::gltf::sidecar::build_sidecar(text, format, name, dir, o);
    }
    let file = parse(text, format, name)?;
    build(file, dir, name, o)
}

/// Builds the core scene from a parsed file, loading meshes relative to `dir`
/// (`None`: the current directory); `name` names the file in errors.
pub fn build(file: SceneFile, dir: Option<&Path>, name: &str, o: &Overrides) -> Result<Scene, SceneError> {
    if let Some(c) = &o.camera {
        return Err(err(
            name,
            Some("--camera".into()),
            format!("{c:?}: only a glTF scene (.gltf, .glb, or a scene file with gltf = \"...\") has named cameras"),
        ));
    }
    let mut camera = file.camera.0;
    let (w0, h0) = (camera.width(), camera.height());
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

    let mut lights: Vec<(Light, [f64; 3])> = Vec::with_capacity(file.lights.len());
    for (k, l) in file.lights.iter().enumerate() {
        let mut l = l.clone();
        // an `ies` profile's file, relative to the scene file
        l.resolve(dir).map_err(|e| err(name, Some(format!("lights[{k}]")), e))?;
        lights.push((l.light, l.intensity));
    }
    if let Some(k) = o.frame {
        let a = file.animation.as_ref().ok_or_else(|| {
            err(
                name,
                Some("--frame".into()),
                "the scene has no [animation] table, so it has only one frame",
            )
        })?;
        a.apply(&mut lights, k)
            .map_err(|e| err(name, Some("--frame".into()), e.to_string()))?;
    }

    let mut objects = Vec::with_capacity(file.objects.len());
    for (k, obj) in file.objects.into_iter().enumerate() {
        match obj {
            ObjectField::Ready(o) => objects.push(o),
            ObjectField::Mesh {
                path,
                transform,
                albedo,
                position,
            } => {
                let full = match dir {
                    Some(d) => d.join(&path),
                    None => PathBuf::from(&path),
                };
                let tris = obj::load(&full, &transform).map_err(|e| SceneError {
                    position,
                    ..err(name, Some(format!("objects[{k}].path")), e.to_string())
                })?;
                objects.push(Object {
                    shape: Shape::Triangles(tris),
                    albedo,
                });
            }
        }
    }
    let medium = o.medium.map_or(file.medium.medium, |m| m.medium);
    let mut sc = Scene::new(camera, medium, lights, objects, settings).map_err(|e| err(name, None, e.to_string()))?;
    for (k, l) in file.lights.iter().enumerate() {
        sc.set_light_volumetric_shadows(k, l.volumetric_shadows);
    }
    Ok(sc)
}
