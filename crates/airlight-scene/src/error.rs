//! Scene-file and mesh errors, ready to print as `file:line:column: path: message`.
//!
//! ```text
//! stage.toml:14:1: lights[1]: light.profile.outer_angle: must be greater than inner_angle ... (got 10)
//! ```

use std::fmt;

/// A scene-file or mesh error: the file, the 1-based line and column where
/// known, the field's path where known, and what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneError {
    /// The file the error is in (`<embedded stage.toml>` for the default scene).
    pub file: String,
    /// 1-based line and column, where known.
    pub position: Option<(usize, usize)>,
    /// The field's path, e.g. `objects[2].radius`.
    pub path: Option<String>,
    /// What is wrong, in the words of the scene file.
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

/// An error without a position.
pub(crate) fn err(file: &str, path: Option<String>, message: impl Into<String>) -> SceneError {
    SceneError {
        file: file.to_string(),
        position: None,
        path,
        message: message.into(),
    }
}

/// 1-based line and column (in characters) of byte `offset` in `text`.
pub(crate) fn line_col(text: &str, offset: usize) -> (usize, usize) {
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
pub(crate) fn tidy(message: &str) -> String {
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

/// A `serde_path_to_error` path, `None` at the root.
pub(crate) fn path_of(p: &serde_path_to_error::Path) -> Option<String> {
    let s = p.to_string();
    (s != ".").then_some(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_and_column_count_characters() {
        assert_eq!(line_col("ab\ncd", 0), (1, 1));
        assert_eq!(line_col("ab\ncd", 4), (2, 2));
        assert_eq!(line_col("é\nx", 1), (1, 1)); // inside a character: its start
        assert_eq!(line_col("ab", 99), (1, 3));
    }

    #[test]
    fn display_puts_the_position_first() {
        let e = SceneError {
            file: "s.toml".into(),
            position: Some((3, 7)),
            path: Some("camera.fov_y".into()),
            message: "must lie in (0, 180)".into(),
        };
        assert_eq!(e.to_string(), "s.toml:3:7: camera.fov_y: must lie in (0, 180)");
        assert_eq!(err("s.toml", None, "x").to_string(), "s.toml: x");
    }
}
