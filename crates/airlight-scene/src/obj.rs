//! OBJ meshes through `tobj`, with the line of the first malformed statement
//! found by a scan of our own (tobj does not report it).
//!
//! Only `v` and `f` statements are used (faces fan-triangulated by tobj);
//! positions are read as f32, as tobj does. The file must be a regular file
//! of at most [`MAX_FILE_BYTES`](crate::MAX_FILE_BYTES).

use std::path::Path;

use airlight_core::scene::Transform;

use crate::SceneError;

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

/// The triangles of every model in the OBJ file at `path`, transformed to
/// world space by `xf`; the error names the mesh file and, for a malformed
/// statement, its line.
pub fn load(path: &Path, xf: &Transform) -> Result<Vec<[[f64; 3]; 3]>, SceneError> {
    let text = crate::read::text(path).map_err(|e| fail(path, None, format!("cannot read mesh file: {e}")))?;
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
