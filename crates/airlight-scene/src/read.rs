//! Reading scene and mesh files: regular files only, at most
//! [`MAX_FILE_BYTES`] (conventions.md section 6), so that a path such as
//! `/dev/zero` or a named pipe is refused at once instead of read forever.

use std::io::Read;
use std::path::Path;

/// The largest scene or mesh file accepted, in bytes (512 MiB).
pub const MAX_FILE_BYTES: u64 = 512 << 20;

/// The text of the regular file at `path`, or why not (without the file name).
pub(crate) fn text(path: &Path) -> Result<String, String> {
    let bytes = bytes(path)?;
    String::from_utf8(bytes).map_err(|e| {
        format!(
            "not UTF-8 text (invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        )
    })
}

/// The bytes of the regular file at `path`, or why not (without the file name).
pub(crate) fn bytes(path: &Path) -> Result<Vec<u8>, String> {
    let meta = std::fs::metadata(path).map_err(|e| e.to_string())?;
    if !meta.is_file() {
        return Err("not a regular file (a directory, device or pipe cannot be read as a scene or mesh)".into());
    }
    if meta.len() > MAX_FILE_BYTES {
        return Err(too_big(meta.len()));
    }
    let f = std::fs::File::open(path).map_err(|e| e.to_string())?;
    // The file may grow after the check: read one byte past the limit at most.
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    f.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| e.to_string())?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(too_big(bytes.len() as u64));
    }
    Ok(bytes)
}

fn too_big(len: u64) -> String {
    format!("larger than the limit of {} MiB ({len} bytes)", MAX_FILE_BYTES >> 20)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn devices_and_directories_are_refused() {
        #[cfg(unix)]
        assert!(text(Path::new("/dev/zero")).unwrap_err().contains("not a regular file"));
        assert!(text(Path::new(".")).unwrap_err().contains("not a regular file"));
        assert!(text(Path::new("no/such/file.obj")).is_err());
    }

    #[test]
    fn a_regular_file_is_read() {
        let p = std::env::temp_dir().join(format!("airlight-scene-read-{}.txt", std::process::id()));
        std::fs::write(&p, "v 0 0 0\n").unwrap();
        assert_eq!(text(&p).unwrap(), "v 0 0 0\n");
        std::fs::write(&p, [b'v', 0xff, b'\n']).unwrap();
        assert!(text(&p).unwrap_err().contains("UTF-8"));
        std::fs::remove_file(&p).unwrap();
    }
}
