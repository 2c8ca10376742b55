//! `airlight render`: a scene file (conventions.md section 6) or a glTF
//! scene (section 7) to OpenEXR.
//!
//! The scene is parsed and built (`airlight_scene`), both output files are
//! created as temporaries before any work (so an unwritable path fails
//! at once), the rows are shaded in parallel with rayon through the core's
//! per-pixel function (`airlight_core::scene::Scene::pixel`), and the
//! images are renamed into place only when complete (`output`).
//! Every failure prints one line and exits with status 2.

#[path = "output.rs"]
pub mod output;

use std::io::IsTerminal;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use airlight_core::scene::Scene;
use airlight_core::Method;
use rayon::prelude::*;

use airlight_scene::spec::{MediumField, MethodField};
use airlight_scene::Overrides;
use output::{AtomicFile, Image};

#[derive(clap::Args)]
pub struct RenderArgs {
    /// Scene file: .toml or .json (a glTF sidecar when it has gltf = "..."), or a .gltf / .glb file
    /// (default: the embedded concert stage).
    pub scene: Option<PathBuf>,
    /// Output OpenEXR file (linear RGB, 32-bit float).
    #[arg(short, long, value_name = "OUT.exr")]
    pub output: PathBuf,
    /// Also write a display-referred PNG preview (ACES filmic, sRGB).
    #[arg(long, value_name = "OUT.png")]
    pub png: Option<PathBuf>,
    /// Preview exposure in stops (the PNG shows radiance * 2^E).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub exposure: f32,
    /// Air-light method: a name (auto, reference, adaptive, ...) or a JSON object; overrides [render].
    #[arg(long)]
    pub method: Option<String>,
    /// Relative tolerance of the air-light; overrides [render].
    #[arg(long)]
    pub tolerance: Option<f64>,
    /// Samples per pixel (stratified); overrides [render].
    #[arg(long)]
    pub spp: Option<u32>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Image width (alone: keeps the camera's aspect ratio).
    #[arg(long)]
    pub width: Option<u32>,
    /// Image height (alone: keeps the camera's aspect ratio).
    #[arg(long)]
    pub height: Option<u32>,
    /// Frame of an animated scene ([animation] table).
    #[arg(long)]
    pub frame: Option<u32>,
    /// Render frames A..B (B excluded) or A..=B of an animated scene, one
    /// image each: OUT.exr becomes OUT.0007.exr (or a run of '#' in the name
    /// is replaced by the zero-padded frame number); prints each frame's time
    /// (on the GPU: device time from timestamp queries where the adapter has
    /// them, else wall time around the submission; and host time).
    #[arg(long, value_name = "A..B")]
    pub frames: Option<String>,
    /// Where to render: cpu (f64, rayon) or gpu (f32 WGSL through wgpu;
    /// lavapipe where there is no GPU). The GPU plans its series from the
    /// scene's tolerance; it takes only auto or adaptive.
    #[arg(long, default_value = "cpu")]
    pub backend: String,
    /// Turn volumetric shadows off for every light (overrides [render] and the lights).
    #[arg(long)]
    pub no_volumetric_shadows: bool,
    /// The medium, as a JSON object with the fields of [medium], e.g.
    /// '{"sigma_s": 0.05, "sigma_t": 0.06, "phase": {"type": "hg", "g": 0.5}}'; overrides [medium]
    /// (a bare .gltf / .glb file has no fog and needs it).
    #[arg(long, value_name = "JSON")]
    pub medium: Option<String>,
    /// The glTF camera to render from, by node or camera name (default: the first perspective camera).
    #[arg(long, value_name = "NAME")]
    pub camera: Option<String>,
}

pub fn run(a: RenderArgs) -> ExitCode {
    match render(a) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("airlight render: {e}");
            ExitCode::from(2)
        }
    }
}

fn render(a: RenderArgs) -> Result<(), String> {
    if !a.exposure.is_finite() {
        return Err(format!("--exposure: must be a finite number (got {})", a.exposure));
    }
    let overrides = Overrides {
        width: a.width,
        height: a.height,
        method: a.method.as_deref().map(MethodField::from_arg).transpose()?,
        tolerance: a.tolerance,
        samples_per_pixel: a.spp,
        frame: a.frame,
        no_volumetric_shadows: a.no_volumetric_shadows,
        medium: a.medium.as_deref().map(MediumField::from_arg).transpose()?,
        camera: a.camera.clone(),
    };
    let gpu = match a.backend.as_str() {
        "cpu" => false,
        "gpu" => true,
        other => return Err(format!("--backend: unknown backend {other:?} (expected cpu or gpu)")),
    };
    if let Some(f) = a.frames.as_deref() {
        let frames = parse_frames(f)?;
        if a.frame.is_some() {
            return Err("--frame and --frames: give one of them".into());
        }
        return render_sequence(&a, overrides, frames, gpu);
    }
    let scene = airlight_scene::load_with(a.scene.as_deref(), &overrides).map_err(|e| e.to_string())?;
    check_gpu_method(gpu, &scene)?;
    let exr_out = AtomicFile::create(&a.output)?;
    let png_out = a.png.as_deref().map(AtomicFile::create).transpose()?;

    let pool = thread_pool(&a)?;
    let start = Instant::now();
    let mut device = None;
    let (img, diverged) = if gpu {
        let r = airlight_gpu::render_scene_for_cli(&scene).map_err(|e| format!("--backend gpu: {e}"))?;
        device = Some(r.adapter_name);
        (
            Image {
                width: r.width,
                height: r.height,
                pixels: r.pixels,
            },
            r.diverged,
        )
    } else {
        pool.install(|| shade_image(&scene, std::io::stderr().is_terminal()))?
    };
    let secs = start.elapsed().as_secs_f64();

    write_outputs(exr_out, png_out, &img, a.exposure)?;
    let rays = img.width as f64 * img.height as f64 * scene.settings.samples_per_pixel as f64;
    let on = match &device {
        Some(name) => format!("GPU {name}"),
        None => format!("{} threads", pool.current_num_threads()),
    };
    eprintln!(
        "{}x{} x {} spp in {:.2} s ({}/s camera rays), method {}, {} -> {}",
        img.width,
        img.height,
        scene.settings.samples_per_pixel,
        secs,
        si(rays / secs.max(1e-9)),
        method_label(&scene.settings.method),
        on,
        a.output.display()
    );
    if diverged > 0 {
        eprintln!(
            "note: {diverged} camera rays passed exactly through a light; that light's air-light was left out of them"
        );
    }
    Ok(())
}

/// The CPU renderer's workers: `--threads`, or one per core.
fn thread_pool(a: &RenderArgs) -> Result<rayon::ThreadPool, String> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(a.threads.unwrap_or(0))
        .build()
        .map_err(|e| format!("--threads: {e}"))
}

fn check_gpu_method(gpu: bool, scene: &Scene) -> Result<(), String> {
    if gpu && !matches!(scene.settings.method, Method::Auto { .. } | Method::Adaptive { .. }) {
        return Err(format!(
            "--backend gpu: the GPU evaluates the adaptive series only; method {} needs --backend cpu",
            scene.settings.method.name()
        ));
    }
    Ok(())
}

/// Most frames one `--frames` may ask for.
const MAX_FRAMES: u32 = 1_000_000;

/// `A..B` (B excluded) or `A..=B`, non-empty.
fn parse_frames(s: &str) -> Result<Range<u32>, String> {
    let bad = |why: &str| format!("--frames: {why} (got {s:?}; expected A..B or A..=B, e.g. 0..64)");
    let (a, b, inclusive) = if let Some((a, b)) = s.split_once("..=") {
        (a, b, true)
    } else if let Some((a, b)) = s.split_once("..") {
        (a, b, false)
    } else {
        return Err(bad("no range"));
    };
    let num = |x: &str| {
        x.trim()
            .parse::<u32>()
            .map_err(|_| bad(&format!("{x:?} is not a frame number")))
    };
    let (a, b) = (num(a)?, num(b)?);
    let end = if inclusive {
        b.checked_add(1).ok_or_else(|| bad("end too large"))?
    } else {
        b
    };
    if end <= a {
        return Err(bad("the range is empty"));
    }
    if end - a > MAX_FRAMES {
        return Err(bad(&format!("more than {MAX_FRAMES} frames")));
    }
    Ok(a..end)
}

/// The output path of frame `k`: the last run of '#' in the file name
/// replaced by `k` zero-padded to the run's length, or else `.KKKK` (at
/// least four digits) before the extension.
fn frame_path(p: &Path, k: u32) -> PathBuf {
    let name = p
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let new = if let Some(end) = name.rfind('#') {
        let start = name[..end].rfind(|c| c != '#').map_or(0, |i| i + 1);
        let width = end + 1 - start;
        format!("{}{k:0width$}{}", &name[..start], &name[end + 1..])
    } else {
        match p.extension() {
            Some(ext) => {
                let stem = p
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_default();
                format!("{stem}.{k:04}.{}", ext.to_string_lossy())
            }
            None => format!("{name}.{k:04}"),
        }
    };
    p.with_file_name(new)
}

/// `--frames`: each frame's scene built from the file with `frame = k`,
/// rendered and written before the next; on the GPU one [`Renderer`] lives
/// through the sequence (`set_scene` rewrites its buffers in place, the
/// pipelines compile once) and each frame is timed by [`FrameTimer`].
///
/// [`Renderer`]: airlight_gpu::Renderer
/// [`FrameTimer`]: airlight_gpu::FrameTimer
fn render_sequence(a: &RenderArgs, overrides: Overrides, frames: Range<u32>, gpu: bool) -> Result<(), String> {
    let load = |k: u32| {
        let o = Overrides {
            frame: Some(k),
            ..overrides.clone()
        };
        airlight_scene::load_with(a.scene.as_deref(), &o).map_err(|e| e.to_string())
    };
    let mut scene = load(frames.start)?;
    check_gpu_method(gpu, &scene)?;
    let outputs = |k: u32| -> Result<(PathBuf, AtomicFile, Option<AtomicFile>), String> {
        let exr = frame_path(&a.output, k);
        let png = a
            .png
            .as_deref()
            .map(|p| AtomicFile::create(&frame_path(p, k)))
            .transpose()?;
        Ok((exr.clone(), AtomicFile::create(&exr)?, png))
    };
    let n = frames.len();
    // the first frame's files are created before any work, so that an
    // unwritable path fails at once
    let mut first = Some(outputs(frames.start)?);
    let (mut device_s, mut host_s, mut wall_s) = (Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n));
    if gpu {
        let g = airlight_gpu::Gpu::with_timestamps().map_err(|e| format!("--backend gpu: {e}"))?;
        let timer = airlight_gpu::FrameTimer::new(&g.device, &g.queue);
        let t = Instant::now();
        let mut r = airlight_gpu::Renderer::new(&g.device, &g.queue, &scene, &airlight_gpu::RenderOptions::default())
            .map_err(|e| format!("--backend gpu: {e}"))?;
        let setup_s = t.elapsed().as_secs_f64();
        eprintln!(
            "GPU {}: renderer built in {setup_s:.2} s; device time from {}",
            g.adapter_name,
            timer.clock().describe()
        );
        for k in frames.clone() {
            let (path, exr, png) = match first.take() {
                Some(o) => o,
                None => {
                    scene = load(k)?;
                    r.set_scene(&scene)
                        .map_err(|e| format!("frame {k}: --backend gpu: {e}"))?;
                    outputs(k)?
                }
            };
            let ft = timer
                .frame(&g.device, &g.queue, &mut r, &scene.camera)
                .map_err(|e| format!("frame {k}: --backend gpu: {e}"))?;
            let img = r.read_back().map_err(|e| format!("frame {k}: --backend gpu: {e}"))?;
            write_outputs(
                exr,
                png,
                &Image {
                    width: img.width,
                    height: img.height,
                    pixels: img.pixels,
                },
                a.exposure,
            )?;
            eprintln!(
                "frame {k}: device {:.3} ms, wall {:.3} ms, host {:.3} ms{} -> {}",
                ft.device_s * 1e3,
                ft.wall_s * 1e3,
                ft.host_s * 1e3,
                if k == frames.start {
                    " (first: pipeline compilation included)"
                } else {
                    ""
                },
                path.display()
            );
            device_s.push(ft.device_s);
            host_s.push(ft.host_s);
            wall_s.push(ft.wall_s);
        }
    } else {
        let pool = thread_pool(a)?;
        for k in frames.clone() {
            let (path, exr, png) = match first.take() {
                Some(o) => o,
                None => {
                    scene = load(k)?;
                    outputs(k)?
                }
            };
            let t = Instant::now();
            let (img, _) = pool.install(|| shade_image(&scene, false))?;
            let secs = t.elapsed().as_secs_f64();
            write_outputs(exr, png, &img, a.exposure)?;
            eprintln!(
                "frame {k}: {:.3} s on {} threads -> {}",
                secs,
                pool.current_num_threads(),
                path.display()
            );
            device_s.push(secs);
        }
    }
    // the first GPU frame compiles the pipelines: left out of the medians
    let steady = if gpu && n > 1 { 1 } else { 0 };
    let med = |v: &[f64]| airlight_gpu::timing::median(&v[steady..]).unwrap_or(0.0);
    if gpu {
        eprintln!(
            "{n} frames, {}x{} x {} spp, method {}: median device {:.3} ms, wall {:.3} ms, host {:.3} ms per frame{}",
            scene.camera.width(),
            scene.camera.height(),
            scene.settings.samples_per_pixel,
            method_label(&scene.settings.method),
            med(&device_s) * 1e3,
            med(&wall_s) * 1e3,
            med(&host_s) * 1e3,
            if steady == 1 { " (the first frame left out)" } else { "" }
        );
    } else {
        eprintln!(
            "{n} frames, {}x{} x {} spp, method {}: median {:.3} s per frame",
            scene.camera.width(),
            scene.camera.height(),
            scene.settings.samples_per_pixel,
            method_label(&scene.settings.method),
            med(&device_s)
        );
    }
    Ok(())
}

fn write_outputs(exr_out: AtomicFile, png_out: Option<AtomicFile>, img: &Image, exposure: f32) -> Result<(), String> {
    output::write_exr(exr_out, img)?;
    if let Some(p) = png_out {
        output::write_png(p, img, exposure)?;
    }
    Ok(())
}

fn method_label(m: &Method) -> String {
    match m {
        Method::Auto { tolerance } | Method::Adaptive { tolerance, .. } => {
            format!("{} (tolerance {tolerance:e})", m.name())
        }
        _ => m.name().to_string(),
    }
}

fn si(x: f64) -> String {
    if x >= 1e6 {
        format!("{:.2}M", x / 1e6)
    } else if x >= 1e3 {
        format!("{:.1}k", x / 1e3)
    } else {
        format!("{x:.0}")
    }
}

/// Shades every pixel, rows in parallel; the number of rays that met a light.
pub fn shade_image(scene: &Scene, progress: bool) -> Result<(Image, u64), String> {
    let (w, h) = (scene.camera.width() as usize, scene.camera.height() as usize);
    let mut pixels = vec![[0.0f32; 3]; w * h];
    let bar = if progress {
        let b = indicatif::ProgressBar::new(h as u64);
        if let Ok(style) = indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} rows, {elapsed} (eta {eta})") {
            b.set_style(style);
        }
        b
    } else {
        indicatif::ProgressBar::hidden()
    };
    let diverged = AtomicU64::new(0);
    pixels.par_chunks_mut(w).enumerate().try_for_each(|(j, row)| {
        for (i, px) in row.iter_mut().enumerate() {
            let s = scene
                .pixel(i as u32, j as u32)
                .map_err(|e| format!("pixel ({i}, {j}): {e} (method {})", scene.settings.method.name()))?;
            let r = s.radiance();
            *px = [r[0] as f32, r[1] as f32, r[2] as f32];
            if s.diverged > 0 {
                diverged.fetch_add(s.diverged as u64, Ordering::Relaxed);
            }
        }
        bar.inc(1);
        Ok::<(), String>(())
    })?;
    bar.finish_and_clear();
    Ok((
        Image {
            width: w,
            height: h,
            pixels,
        },
        diverged.into_inner(),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_ranges() {
        assert_eq!(parse_frames("0..64"), Ok(0..64));
        assert_eq!(parse_frames("3..=3"), Ok(3..4));
        assert_eq!(parse_frames(" 2 .. 5 "), Ok(2..5));
        for bad in ["", "7", "3..3", "4..1", "x..2", "1..y", "-1..2", "0..=4294967295"] {
            assert!(parse_frames(bad).unwrap_err().starts_with("--frames: "), "{bad}");
        }
    }

    #[test]
    fn frame_paths() {
        let p = |s: &str, k| frame_path(Path::new(s), k).display().to_string();
        assert_eq!(p("out/beam.exr", 7), "out/beam.0007.exr");
        assert_eq!(p("beam.exr", 123456), "beam.123456.exr");
        assert_eq!(p("beam", 2), "beam.0002");
        assert_eq!(p("a#b/f_###.exr", 7), "a#b/f_007.exr");
        assert_eq!(p("##x##.png", 3), "##x03.png");
        assert_eq!(p("#.exr", 42), "42.exr");
    }
}
