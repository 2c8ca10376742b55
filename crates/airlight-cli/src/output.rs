//! Image output: OpenEXR (linear, channels R, G, B as f32, top row first) and
//! a display-referred PNG preview, each written to a temporary file in the
//! destination folder and renamed over the destination only when complete.
//!
//! The preview maps linear radiance `x` to a display value by
//! `x 2^exposure`, then the ACES filmic curve fitted by Narkowicz (2015),
//! `f(x) = x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14)` clamped to [0, 1],
//! then the sRGB transfer function (IEC 61966-2-1), 8 bits.

use std::fs::{self, File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// A file that appears at its destination only on [`AtomicFile::commit`];
/// dropped uncommitted, it leaves no trace (the destination is untouched).
pub struct AtomicFile {
    dest: PathBuf,
    tmp: PathBuf,
    file: Option<File>,
}

impl AtomicFile {
    /// Creates the temporary file now, so that an unwritable destination is
    /// reported before any work is done.
    pub fn create(dest: &Path) -> Result<AtomicFile, String> {
        let shown = dest.display();
        if dest.as_os_str().is_empty() {
            return Err("output path is empty".into());
        }
        if dest.is_dir() {
            return Err(format!("{shown}: is a directory"));
        }
        let name = dest.file_name().ok_or_else(|| format!("{shown}: not a file name"))?;
        let dir = match dest.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        if !dir.is_dir() {
            return Err(format!("{shown}: the folder {} does not exist", dir.display()));
        }
        for k in 0..100u32 {
            let tmp = dir.join(format!(".{}.{}-{k}.tmp", name.to_string_lossy(), std::process::id()));
            match OpenOptions::new().write(true).create_new(true).open(&tmp) {
                Ok(file) => {
                    return Ok(AtomicFile {
                        dest: dest.to_path_buf(),
                        tmp,
                        file: Some(file),
                    })
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
                Err(e) => return Err(format!("{shown}: cannot write in {}: {e}", dir.display())),
            }
        }
        Err(format!("{shown}: cannot create a temporary file"))
    }

    /// Writes the content with `write`, flushes, syncs and renames.
    pub fn commit<F>(mut self, write: F) -> Result<(), String>
    where
        F: FnOnce(&mut BufWriter<File>) -> Result<(), String>,
    {
        let shown = self.dest.display().to_string();
        let file = self.file.take().expect("a file not yet committed");
        let mut w = BufWriter::new(file);
        write(&mut w).map_err(|e| format!("{shown}: {e}"))?;
        let file = w.into_inner().map_err(|e| format!("{shown}: {}", e.error()))?;
        file.sync_all().map_err(|e| format!("{shown}: {e}"))?;
        drop(file);
        fs::rename(&self.tmp, &self.dest).map_err(|e| format!("{shown}: {e}"))?;
        self.tmp = PathBuf::new();
        Ok(())
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        self.file.take();
        if !self.tmp.as_os_str().is_empty() {
            let _ = fs::remove_file(&self.tmp);
        }
    }
}

/// An RGB image of linear radiance, row 0 at the top.
pub struct Image {
    pub width: usize,
    pub height: usize,
    pub pixels: Vec<[f32; 3]>,
}

/// Writes `img` as OpenEXR (ZIP-compressed scan lines, increasing Y).
pub fn write_exr(out: AtomicFile, img: &Image) -> Result<(), String> {
    use exr::prelude::*;
    out.commit(|w| {
        let channels = SpecificChannels::rgb(|p: Vec2<usize>| {
            let c = img.pixels[p.y() * img.width + p.x()];
            (c[0], c[1], c[2])
        });
        let encoding = Encoding {
            compression: Compression::ZIP16,
            blocks: Blocks::ScanLines,
            line_order: LineOrder::Increasing,
        };
        let layer = Layer::new((img.width, img.height), LayerAttributes::default(), encoding, channels);
        exr::image::Image::from_layer(layer)
            .write()
            .to_buffered(w)
            .map_err(|e| e.to_string())
    })
}

/// The preview's tone curve for one channel (see the module docs).
pub fn display_value(x: f32, exposure: f32) -> u8 {
    let x = (x.max(0.0) * exposure.exp2()) as f64;
    let f = (x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14)).clamp(0.0, 1.0);
    let s = if f <= 0.003_130_8 {
        12.92 * f
    } else {
        1.055 * f.powf(1.0 / 2.4) - 0.055
    };
    (s * 255.0 + 0.5).clamp(0.0, 255.0) as u8
}

/// Writes the display-referred preview as PNG.
pub fn write_png(out: AtomicFile, img: &Image, exposure: f32) -> Result<(), String> {
    let mut bytes = Vec::with_capacity(img.pixels.len() * 3);
    for p in &img.pixels {
        for c in p {
            bytes.push(display_value(*c, exposure));
        }
    }
    let buf = image::RgbImage::from_raw(img.width as u32, img.height as u32, bytes).ok_or("image size mismatch")?;
    out.commit(|w| {
        buf.write_to(w, image::ImageFormat::Png).map_err(|e| e.to_string())?;
        w.flush().map_err(|e| e.to_string())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmpdir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("airlight-output-{tag}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).unwrap();
        d
    }

    fn sample() -> Image {
        let (width, height) = (7, 5);
        let pixels = (0..width * height)
            .map(|k| [k as f32 * 0.5, (k % 3) as f32, 1e-3 * k as f32])
            .collect();
        Image { width, height, pixels }
    }

    #[test]
    fn exr_reads_back_identically() {
        let d = tmpdir("exr");
        let path = d.join("a.exr");
        let img = sample();
        write_exr(AtomicFile::create(&path).unwrap(), &img).unwrap();
        let back = exr::prelude::read_all_flat_layers_from_file(&path).unwrap();
        let layer = &back.layer_data[0];
        assert_eq!(layer.size, exr::prelude::Vec2(7, 5));
        let names: Vec<String> = layer.channel_data.list.iter().map(|c| c.name.to_string()).collect();
        assert_eq!(names, ["B", "G", "R"]); // stored alphabetically
        for (ci, ch) in layer.channel_data.list.iter().enumerate() {
            let c = match names[ci].as_str() {
                "R" => 0,
                "G" => 1,
                _ => 2,
            };
            let exr::prelude::FlatSamples::F32(v) = &ch.sample_data else {
                panic!("not f32")
            };
            for (k, s) in v.iter().enumerate() {
                assert_eq!(*s, img.pixels[k][c], "channel {} pixel {k}", names[ci]);
            }
        }
        // No temporary file is left behind.
        assert_eq!(fs::read_dir(&d).unwrap().count(), 1);
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn uncommitted_file_leaves_no_trace_and_keeps_the_old_one() {
        let d = tmpdir("atomic");
        let path = d.join("b.exr");
        fs::write(&path, b"old").unwrap();
        drop(AtomicFile::create(&path).unwrap());
        let f = AtomicFile::create(&path).unwrap();
        assert!(f.commit(|_| Err("boom".into())).is_err());
        assert_eq!(fs::read(&path).unwrap(), b"old");
        assert_eq!(fs::read_dir(&d).unwrap().count(), 1);
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn unwritable_destinations_are_refused_early() {
        assert!(AtomicFile::create(Path::new("/nonexistent-dir-airlight/x.exr")).is_err());
        assert!(AtomicFile::create(&std::env::temp_dir()).is_err());
    }

    #[test]
    fn tone_curve_is_monotone_and_bounded() {
        assert_eq!(display_value(0.0, 0.0), 0);
        assert_eq!(display_value(1e9, 0.0), 255);
        let mut last = 0;
        for k in 0..1000 {
            let v = display_value(k as f32 * 0.01, 0.0);
            assert!(v >= last);
            last = v;
        }
        assert!(display_value(0.18, 1.0) > display_value(0.18, 0.0));
    }
}
