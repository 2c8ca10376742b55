//! Scene files for airlight: the TOML or JSON of conventions.md section 6
//! (and the `[animation]` table of docs/render.md) to an
//! [`airlight_core::scene::Scene`], with OBJ meshes, and errors that name the
//! file, line, column and field:
//!
//! ```text
//! stage.toml:14:1: lights[1]: light.profile.outer_angle: must be greater than inner_angle ... (got 10)
//! ```
//!
//! ```
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/stage.toml");
//! let scene = airlight_scene::load(path)?;
//! assert!(!scene.lights.is_empty());
//! # Ok::<(), airlight_scene::SceneError>(())
//! ```
//!
//! The modules, by concern:
//!
//! | module | what |
//! |---|---|
//! | [`spec`] | the contract's objects shared by eval queries and scene files: colour, medium, phase, light, method |
//! | [`file`](mod@file) | the scene file's tables, parsed and validated into a [`SceneFile`] |
//! | [`error`] | [`SceneError`]: file, line and column, field path, message |
//! | [`obj`] | OBJ meshes (through `tobj`, with the line of a malformed statement) |
//! | [`ies`] | IES (LM-63) photometric files to a tabulated profile, errors with file and line |
//! | [`gltf`](mod@gltf) | glTF 2.0 scenes (`.gltf`, `.glb`): cameras, `KHR_lights_punctual` lights, triangle meshes; the sidecar scene file (`gltf = "..."`) |
//! | [`animation`] | the `[animation]` table: lights that spin for `--frame K` |
//! | [`build`](mod@build) | reading, [`Overrides`], mesh loading, the core [`Scene`](airlight_core::scene::Scene) |
//!
//! Scene and mesh files must be regular files of at most [`MAX_FILE_BYTES`]
//! (512 MiB); anything else (a device such as `/dev/zero`, a pipe, a
//! directory, a larger file) is refused with an error before it is read.
#![warn(missing_docs)]

pub mod animation;
pub mod build;
pub mod error;
pub mod file;
pub mod gltf;
pub mod ies;
pub mod obj;
mod read;
pub mod spec;

pub use build::{build, from_str, from_str_with, load, load_with, Overrides, DEFAULT_SCENE, DEFAULT_SCENE_NAME};
pub use error::SceneError;
pub use file::{parse, Format, SceneFile};
pub use read::MAX_FILE_BYTES;

#[cfg(test)]
mod tests;
