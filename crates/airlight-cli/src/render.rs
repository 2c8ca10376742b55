//! `airlight render`: a scene file (conventions.md section 6) to OpenEXR.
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
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use airlight_core::scene::Scene;
use airlight_core::Method;
use rayon::prelude::*;

use airlight_scene::spec::MethodField;
use airlight_scene::Overrides;
use output::{AtomicFile, Image};

#[derive(clap::Args)]
pub struct RenderArgs {
    /// Scene file, .toml or .json (default: the embedded concert stage).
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
    /// Where to render: cpu (f64, rayon) or gpu (f32 WGSL through wgpu;
    /// lavapipe where there is no GPU). The GPU plans its series from the
    /// scene's tolerance; it takes only auto or adaptive.
    #[arg(long, default_value = "cpu")]
    pub backend: String,
    /// Turn volumetric shadows off for every light (overrides [render] and the lights).
    #[arg(long)]
    pub no_volumetric_shadows: bool,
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
    };
    let gpu = match a.backend.as_str() {
        "cpu" => false,
        "gpu" => true,
        other => return Err(format!("--backend: unknown backend {other:?} (expected cpu or gpu)")),
    };
    let scene = airlight_scene::load_with(a.scene.as_deref(), &overrides).map_err(|e| e.to_string())?;
    if gpu
        && !matches!(
            scene.settings.method,
            airlight_core::Method::Auto { .. } | airlight_core::Method::Adaptive { .. }
        )
    {
        return Err(format!(
            "--backend gpu: the GPU evaluates the adaptive series only; method {} needs --backend cpu",
            scene.settings.method.name()
        ));
    }
    let exr_out = AtomicFile::create(&a.output)?;
    let png_out = a.png.as_deref().map(AtomicFile::create).transpose()?;

    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(a.threads.unwrap_or(0))
        .build()
        .map_err(|e| format!("--threads: {e}"))?;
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
