//! The bytes of a glTF file's buffers (the GLB `BIN` chunk, `data:` URIs in
//! base64, files relative to the glTF file) and of its accessors, every
//! offset, stride and length checked against the data, so that a malformed
//! file is an error naming the accessor, never an out-of-range read.
//!
//! Only what the renderer reads is decoded: `VEC3` float positions and
//! scalar unsigned indices. Sparse accessors are refused.

use std::path::Path;

use gltf::accessor::{DataType, Dimensions};
use gltf::buffer::Source;
use gltf::{Accessor, Document};

/// Every buffer's bytes, in the order of the `buffers` array; the error is
/// `buffers[K]: ...`.
pub(crate) fn load(doc: &Document, blob: Option<&[u8]>, dir: Option<&Path>) -> Result<Vec<Vec<u8>>, String> {
    let mut out = Vec::new();
    for b in doc.buffers() {
        let k = b.index();
        let data = match b.source() {
            Source::Bin => blob
                .ok_or_else(|| format!("buffers[{k}]: has no uri, and the file has no GLB BIN chunk"))?
                .to_vec(),
            Source::Uri(uri) => {
                if let Some(rest) = uri.strip_prefix("data:") {
                    let (_, data) = rest.split_once(";base64,").ok_or_else(|| {
                        format!("buffers[{k}].uri: a data URI must be base64 (\"data:...;base64,...\")")
                    })?;
                    base64(data).map_err(|e| format!("buffers[{k}].uri: {e}"))?
                } else {
                    if uri.contains("://") {
                        return Err(format!(
                            "buffers[{k}].uri: {uri:?}: only data URIs and relative file paths are read"
                        ));
                    }
                    let rel = percent_decode(uri).map_err(|e| format!("buffers[{k}].uri: {uri:?}: {e}"))?;
                    let path = match dir {
                        Some(d) => d.join(&rel),
                        None => Path::new(&rel).to_path_buf(),
                    };
                    crate::read::bytes(&path)
                        .map_err(|e| format!("buffers[{k}].uri: {}: cannot read: {e}", path.display()))?
                }
            }
        };
        if data.len() < b.length() {
            return Err(format!(
                "buffers[{k}]: byteLength is {} but the data has only {} bytes",
                b.length(),
                data.len()
            ));
        }
        out.push(data);
    }
    Ok(out)
}

/// The raw elements of an accessor: `count` slices of `elem` bytes each.
fn elements<'a>(acc: &Accessor, buffers: &'a [Vec<u8>], elem: usize) -> Result<Option<Vec<&'a [u8]>>, String> {
    let k = acc.index();
    if acc.sparse().is_some() {
        return Err(format!("accessors[{k}]: sparse accessors are not supported"));
    }
    let count = acc.count();
    if count == 0 {
        return Err(format!("accessors[{k}]: count must be at least 1"));
    }
    // No bufferView (and not sparse): every element is zero (glTF 2.0, 3.6.2.3).
    let Some(view) = acc.view() else {
        return Ok(None);
    };
    let v = view.index();
    let data = buffers
        .get(view.buffer().index())
        .ok_or_else(|| format!("bufferViews[{v}]: buffer {} does not exist", view.buffer().index()))?;
    let view_end = view
        .offset()
        .checked_add(view.length())
        .filter(|&e| e <= data.len())
        .ok_or_else(|| {
            format!(
                "bufferViews[{v}]: bytes {}..{}+{} lie outside buffer {} ({} bytes)",
                view.offset(),
                view.offset(),
                view.length(),
                view.buffer().index(),
                data.len()
            )
        })?;
    let stride = view.stride().unwrap_or(elem);
    if stride < elem {
        return Err(format!(
            "bufferViews[{v}]: byteStride {stride} is less than the element size {elem} of accessors[{k}]"
        ));
    }
    let start = view.offset().checked_add(acc.offset());
    let end = start.and_then(|s| {
        stride
            .checked_mul(count - 1)
            .and_then(|x| x.checked_add(elem))
            .and_then(|x| x.checked_add(s))
    });
    let (Some(start), Some(end)) = (start, end) else {
        return Err(format!("accessors[{k}]: byteOffset and count overflow"));
    };
    if end > view_end {
        return Err(format!(
            "accessors[{k}]: {count} elements of {elem} bytes at offset {} (stride {stride}) run past the end of bufferViews[{v}] ({} bytes)",
            acc.offset(),
            view.length()
        ));
    }
    Ok(Some(
        (0..count)
            .map(|i| &data[start + i * stride..start + i * stride + elem])
            .collect(),
    ))
}

/// A `VEC3` float accessor (positions); every value finite.
pub(crate) fn vec3_f32(acc: &Accessor, buffers: &[Vec<u8>]) -> Result<Vec<[f32; 3]>, String> {
    let k = acc.index();
    if acc.dimensions() != Dimensions::Vec3 || acc.data_type() != DataType::F32 || acc.normalized() {
        return Err(format!(
            "accessors[{k}]: POSITION must be VEC3 of FLOAT (got {:?} of {:?})",
            acc.dimensions(),
            acc.data_type()
        ));
    }
    let out: Vec<[f32; 3]> = match elements(acc, buffers, 12)? {
        None => vec![[0.0; 3]; acc.count()],
        Some(el) => el
            .iter()
            .map(|b| {
                let f = |i: usize| f32::from_le_bytes([b[4 * i], b[4 * i + 1], b[4 * i + 2], b[4 * i + 3]]);
                [f(0), f(1), f(2)]
            })
            .collect(),
    };
    if let Some(i) = out.iter().position(|p| p.iter().any(|x| !x.is_finite())) {
        return Err(format!("accessors[{k}]: element {i} is not finite ({:?})", out[i]));
    }
    Ok(out)
}

/// A scalar unsigned-integer accessor (indices).
pub(crate) fn indices(acc: &Accessor, buffers: &[Vec<u8>]) -> Result<Vec<u32>, String> {
    let k = acc.index();
    let size = match (acc.dimensions(), acc.data_type()) {
        (Dimensions::Scalar, DataType::U8) => 1,
        (Dimensions::Scalar, DataType::U16) => 2,
        (Dimensions::Scalar, DataType::U32) => 4,
        (d, t) => {
            return Err(format!(
                "accessors[{k}]: indices must be SCALAR of UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT (got {d:?} of {t:?})"
            ))
        }
    };
    Ok(match elements(acc, buffers, size)? {
        None => vec![0; acc.count()],
        Some(el) => el
            .iter()
            .map(|b| match size {
                1 => b[0] as u32,
                2 => u16::from_le_bytes([b[0], b[1]]) as u32,
                _ => u32::from_le_bytes([b[0], b[1], b[2], b[3]]),
            })
            .collect(),
    })
}

/// Standard base64 (RFC 4648, `+` and `/`, `=` padding optional).
pub(crate) fn base64(s: &str) -> Result<Vec<u8>, String> {
    let s = s.trim_end_matches('=');
    let mut out = Vec::with_capacity(s.len() * 3 / 4);
    let (mut acc, mut bits) = (0u32, 0u32);
    for (i, c) in s.bytes().enumerate() {
        let v = match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' => 62,
            b'/' => 63,
            _ => return Err(format!("invalid base64 character {:?} at offset {i}", c as char)),
        };
        acc = (acc << 6) | v as u32;
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
            acc &= (1 << bits) - 1;
        }
    }
    if bits >= 6 {
        return Err("truncated base64 (one character too many)".into());
    }
    Ok(out)
}

/// `%XX` escapes of a URI path (glTF URIs are percent-encoded).
fn percent_decode(s: &str) -> Result<String, String> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = b.get(i + 1..i + 3).and_then(|h| std::str::from_utf8(h).ok());
            let v = hex
                .and_then(|h| u8::from_str_radix(h, 16).ok())
                .ok_or_else(|| format!("malformed %-escape at offset {i}"))?;
            out.push(v);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| "a %-escape is not UTF-8".into())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_round_trips() {
        assert_eq!(base64("").unwrap(), b"");
        assert_eq!(base64("Zg==").unwrap(), b"f");
        assert_eq!(base64("Zm8=").unwrap(), b"fo");
        assert_eq!(base64("Zm9v").unwrap(), b"foo");
        assert_eq!(base64("Zm9vYmFy").unwrap(), b"foobar");
        assert_eq!(base64("AAECA/7/").unwrap(), [0, 1, 2, 3, 254, 255]);
        assert!(base64("Zm9v!").unwrap_err().contains("offset 4"));
        assert!(base64("Zm9vY").is_err());
    }

    #[test]
    fn percent_escapes() {
        assert_eq!(percent_decode("a%20b.bin").unwrap(), "a b.bin");
        assert_eq!(percent_decode("plain.bin").unwrap(), "plain.bin");
        assert!(percent_decode("bad%2").is_err());
        assert!(percent_decode("bad%zz").is_err());
    }
}
