//! Frame time and image error of the concert stage for a few methods, against
//! one reference render: the whole-image targets of issue 10.
//!
//! `cargo run --release -p airlight-bench --example stage_frames -- [WxH] [--repeat N] [--ref METHOD] METHOD...`
//!
//! METHOD: `auto:TOL`, `gl:NODES` (gauss_legendre), `adaptive:TOL` or
//! `reference`; `--ref` defaults to `auto:1e-6`. The scene is
//! `examples/stage.toml` loaded as the bench loads it ([`stage::load`]: one
//! sample per pixel, **volumetric shadows off**, the setting of every figure
//! in docs/bench), rendered on one thread through `Scene::pixel`. Printed per
//! method: the median render time over `--repeat` renders (default 1), the
//! ratio to the first method's median, and the air-light image's error
//! against the reference render: relative L1 `sum |A - A_ref| / sum A_ref`,
//! relative RMSE and the largest per-pixel relative error (pixels above 1e-3
//! of the mean, as in docs/bench). A measurement tool: times are of one run on
//! whatever machine runs it.

use std::path::PathBuf;

use airlight_bench::stage;
use airlight_core::Method;

fn parse(s: &str) -> Result<Method, String> {
    let (name, v) = s.split_once(':').unwrap_or((s, ""));
    let num = |v: &str| v.parse::<f64>().map_err(|e| format!("{s}: {e}"));
    Ok(match name {
        "auto" => Method::Auto { tolerance: num(v)? },
        "adaptive" => Method::Adaptive {
            tolerance: num(v)?,
            terms: 0,
        },
        "gl" => Method::GaussLegendre {
            nodes: num(v)? as usize,
        },
        "reference" => Method::Reference,
        _ => return Err(format!("unknown method {s}")),
    })
}

fn l1(img: &[[f64; 3]], reference: &[[f64; 3]]) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for (a, r) in img.iter().zip(reference) {
        for c in 0..3 {
            num += (a[c] - r[c]).abs();
            den += r[c].abs();
        }
    }
    num / den.max(f64::MIN_POSITIVE)
}

fn main() -> Result<(), String> {
    let (mut w, mut h, mut repeat) = (480u32, 270u32, 1usize);
    let mut reference = Method::Auto { tolerance: 1e-6 };
    let mut methods = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        if a == "--repeat" {
            repeat = args
                .next()
                .ok_or("--repeat N")?
                .parse()
                .map_err(|e| format!("--repeat: {e}"))?;
        } else if a == "--ref" {
            reference = parse(&args.next().ok_or("--ref METHOD")?)?;
        } else if let Some((x, y)) = a.split_once('x').filter(|(x, _)| x.parse::<u32>().is_ok()) {
            w = x.parse().map_err(|e| format!("{a}: {e}"))?;
            h = y.parse().map_err(|e| format!("{a}: {e}"))?;
        } else {
            methods.push((a.clone(), parse(&a)?));
        }
    }
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/stage.toml");
    let (ref_img, ref_s) = stage::render(&stage::load(&path, w, h, reference)?)?;
    println!("stage {w}x{h}, one thread, volumetric shadows off; reference {reference:?}: {ref_s:.2} s");
    println!("| method | median s | ratio to first | rel L1 | rel RMSE | max pixel rel |");
    println!("|---|---|---|---|---|---|");
    let mut first = None;
    for (label, m) in methods {
        let scene = stage::load(&path, w, h, m)?;
        let mut times = Vec::new();
        let mut img = Vec::new();
        for _ in 0..repeat.max(1) {
            let (i, s) = stage::render(&scene)?;
            times.push(s);
            img = i;
        }
        times.sort_by(f64::total_cmp);
        let med = times[times.len() / 2];
        let base = *first.get_or_insert(med);
        let (rmse, max_rel) = stage::compare(&img, &ref_img);
        println!(
            "| {label} | {med:.2} | {:.2} | {:.1e} | {rmse:.1e} | {max_rel:.1e} |",
            med / base,
            l1(&img, &ref_img)
        );
    }
    Ok(())
}
