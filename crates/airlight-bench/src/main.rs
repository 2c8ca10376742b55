//! `airlight-bench`: run time against error of every evaluator; writes
//! `results.md`, `targets.md`, `results.json` and `plots/*.png` under
//! `docs/bench/` (or `--out DIR`).
//!
//! ```text
//! CARGO_TARGET_DIR=/work/target-bench cargo run --release -p airlight-bench            # the full suite (a few minutes)
//! CARGO_TARGET_DIR=/work/target-bench cargo run --release -p airlight-bench -- --quick # a smoke run (seconds)
//! ```
//!
//! Options: `--quick`, `--out DIR`, `--queries N` (a category), `--seed S`,
//! `--only SUBSTRING` (categories whose name contains it), `--no-images`,
//! `--image WxH`, `--strict` (exit 1 when a method fails its claimed error).

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use airlight_bench::plot::{self, Series};
use airlight_bench::queries;
use airlight_bench::report::{self, CategoryResult, Machine, Run};
use airlight_bench::stage;
use airlight_bench::sweep::{self, Settings};
use airlight_core::Method;

struct Args {
    quick: bool,
    out: PathBuf,
    queries: Option<usize>,
    seed: u64,
    only: Option<String>,
    images: bool,
    image: Option<(u32, u32)>,
    strict: bool,
}

fn parse() -> Result<Args, String> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut a = Args {
        quick: false,
        out: root.join("docs/bench"),
        queries: None,
        seed: 20240605,
        only: None,
        images: true,
        image: None,
        strict: false,
    };
    let mut it = std::env::args().skip(1);
    while let Some(x) = it.next() {
        let mut val = |name: &str| it.next().ok_or_else(|| format!("{name}: missing value"));
        match x.as_str() {
            "--quick" => a.quick = true,
            "--out" => a.out = PathBuf::from(val("--out")?),
            "--queries" => a.queries = Some(val("--queries")?.parse().map_err(|e| format!("--queries: {e}"))?),
            "--seed" => a.seed = val("--seed")?.parse().map_err(|e| format!("--seed: {e}"))?,
            "--only" => a.only = Some(val("--only")?),
            "--no-images" => a.images = false,
            "--strict" => a.strict = true,
            "--image" => {
                let v = val("--image")?;
                let (w, h) = v.split_once('x').ok_or("--image: expected WxH")?;
                a.image = Some((
                    w.parse().map_err(|e| format!("--image: {e}"))?,
                    h.parse().map_err(|e| format!("--image: {e}"))?,
                ));
            }
            "--bench" => {} // passed by `cargo bench`
            "-h" | "--help" => {
                println!("airlight-bench [--quick] [--out DIR] [--queries N] [--seed S] [--only SUBSTRING] [--no-images] [--image WxH] [--strict]");
                std::process::exit(0);
            }
            other => return Err(format!("unknown argument {other}")),
        }
    }
    Ok(a)
}

fn main() -> ExitCode {
    let a = match parse() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("airlight-bench: {e}");
            return ExitCode::from(2);
        }
    };
    let t0 = Instant::now();
    let machine = Machine::detect();
    eprintln!("machine: {} ({} CPUs), {}", machine.cpu, machine.nproc, machine.date);

    // 1. the reference against mpmath: panics (loudly) when it disagrees
    let lines = airlight_bench::mpmath::load().expect("tests/data/airlight.jsonl");
    let check = airlight_bench::mpmath::assert_reference(&lines);
    eprintln!(
        "reference vs mpmath: {} lines, max relative error {:.2e}: ok",
        check.lines, check.max_err
    );

    // 2. the queries and their reference values
    let n = a.queries.unwrap_or(if a.quick { 10 } else { 100 });
    let mut cats = queries::categories(n, a.seed);
    if let Some(s) = &a.only {
        cats.retain(|c| c.name.contains(s.as_str()));
    }
    eprintln!(
        "{} categories x {} queries drawn ({:.1} s)",
        cats.len(),
        n,
        t0.elapsed().as_secs_f64()
    );
    let settings = if a.quick {
        Settings {
            batch_ns: 2e4,
            batches: 2,
        }
    } else {
        Settings {
            batch_ns: 5e4,
            batches: 3,
        }
    };

    // 3. verify, then time, each point on each category
    let points = sweep::sweep(a.quick);
    let mut results = Vec::new();
    let mut failures = 0;
    for c in &cats {
        let tc = Instant::now();
        let mut stats = Vec::new();
        for p in &points {
            if matches!(p.method, Method::ClosedForm) && !c.closed_form {
                continue;
            }
            let s = sweep::measure(p, c, &settings);
            if let Some(k) = s.failing.filter(|&k| k > 0) {
                eprintln!(
                    "  NOT VERIFIED: {} {:?} fails its claimed error on {k}/{} queries of {}",
                    p.family, p.param, s.queries, c.name
                );
                failures += 1;
            }
            stats.push(s);
        }
        let floor = c.isotropic.then(|| sweep::ei_floor_ns(c, &settings));
        let (hlo, hhi) = c
            .queries
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), q| (a.min(q.big_h), b.max(q.big_h)));
        eprintln!(
            "{:>20}: {} points in {:.1} s",
            c.name,
            stats.len(),
            tc.elapsed().as_secs_f64()
        );
        results.push(CategoryResult {
            name: c.name.clone(),
            group: c.group.to_string(),
            description: c.description.clone(),
            thick: c.thick,
            isotropic: c.isotropic,
            queries: c.queries.len(),
            h_range: (hlo, hhi),
            stats,
            ei_floor_ns: floor.map(|f| f.0),
            ei_floor_auto_ns: floor.map(|f| f.1),
        });
    }

    // 4. whole images
    let size = a.image.unwrap_or(if a.quick { (96, 54) } else { (480, 270) });
    let stage_path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/stage.toml");
    let images = if a.images {
        match render_images(&stage_path, size, a.quick) {
            Ok(v) => Some(v),
            Err(e) => {
                eprintln!("whole images skipped: {e}");
                None
            }
        }
    } else {
        None
    };

    let run = Run {
        machine,
        quick: a.quick,
        seed: a.seed,
        per_category: n,
        batch_ns: settings.batch_ns,
        batches: settings.batches,
        reference_check: check,
        categories: results,
        images,
        image_size: size,
        wall_s: t0.elapsed().as_secs_f64(),
    };
    if let Err(e) = write(&a, &run) {
        eprintln!("airlight-bench: {e}");
        return ExitCode::from(2);
    }
    for o in report::pareto(&run)
        .iter()
        .chain(&report::at_1e6(&run))
        .chain(&report::ei_floor(&run))
    {
        eprintln!(
            "{} {:>18} {:<36} {:.2}",
            if o.pass { "pass" } else { "FAIL" },
            o.category,
            o.target,
            o.ratio
        );
    }
    eprintln!("wrote {} in {:.0} s", a.out.display(), run.wall_s);
    if a.strict && failures > 0 {
        eprintln!("{failures} points fail their claimed error");
        return ExitCode::from(1);
    }
    ExitCode::SUCCESS
}

fn render_images(path: &std::path::Path, (w, h): (u32, u32), quick: bool) -> Result<Vec<stage::ImageStats>, String> {
    let reference = stage::load(path, w, h, Method::Reference)?;
    let (ref_img, ref_s) = stage::render(&reference)?;
    eprintln!("stage {w}x{h}: reference in {ref_s:.1} s");
    let mut out = vec![stage::ImageStats {
        family: "reference".into(),
        param: String::new(),
        seconds: ref_s,
        rel_rmse: 0.0,
        max_rel: 0.0,
    }];
    for (family, param, m) in stage::image_sweep(quick) {
        let scene = stage::load(path, w, h, m)?;
        let (img, s) = stage::render(&scene)?;
        let (rmse, max_rel) = stage::compare(&img, &ref_img);
        eprintln!("  {family} {param}: {s:.2} s, rel RMSE {rmse:.2e}, max {max_rel:.2e}");
        out.push(stage::ImageStats {
            family: family.into(),
            param,
            seconds: s,
            rel_rmse: rmse,
            max_rel,
        });
    }
    Ok(out)
}

fn write(a: &Args, run: &Run) -> Result<(), String> {
    let plots = a.out.join("plots");
    std::fs::create_dir_all(&plots).map_err(|e| format!("{}: {e}", plots.display()))?;
    let font = plot::load_font();
    for c in &run.categories {
        let mut series: Vec<Series> = Vec::new();
        for s in &c.stats {
            match series.iter_mut().find(|x| x.family == s.family) {
                Some(x) => x.points.push((s.time_ns, s.err_p99)),
                None => series.push(Series {
                    family: s.family.to_string(),
                    points: vec![(s.time_ns, s.err_p99)],
                }),
            }
        }
        series.retain(|s| s.family != "reference"); // error 0 by definition
        series.sort_by_key(|s| s.family == "auto"); // auto drawn last, on top
        let title = format!("{}: p99 relative error vs time per evaluation", c.name);
        plot::plot(
            &plots.join(format!("{}.png", c.name)),
            &title,
            "time per evaluation (ns)",
            "p99 relative error",
            &series,
            1e-6,
            font,
        )?;
    }
    if let Some(images) = &run.images {
        let mut series: Vec<Series> = Vec::new();
        for im in images.iter().filter(|i| i.family != "reference") {
            match series.iter_mut().find(|x| x.family == im.family) {
                Some(x) => x.points.push((im.seconds, im.rel_rmse)),
                None => series.push(Series {
                    family: im.family.clone(),
                    points: vec![(im.seconds, im.rel_rmse)],
                }),
            }
        }
        series.sort_by_key(|s| s.family == "auto");
        let title = format!(
            "concert stage {}x{}: air-light relative RMSE vs render time",
            run.image_size.0, run.image_size.1
        );
        plot::plot(
            &plots.join("stage.png"),
            &title,
            "render time, one thread (s)",
            "relative RMSE",
            &series,
            1e-6,
            font,
        )?;
    }
    let w = |name: &str, text: String| std::fs::write(a.out.join(name), text).map_err(|e| format!("{name}: {e}"));
    let mut results = report::results_md(run);
    if !font {
        results += "\nThe plots have no text (no font found); colours: ";
        results += &plot::COLOURS
            .iter()
            .map(|c| format!("{} {}", c.0, c.2))
            .collect::<Vec<_>>()
            .join(", ");
        results +=
            "; x: time per evaluation (log), y: p99 relative error (log, clamped to [1e-17, 10]); dashed: 1e-6.\n";
    }
    w("results.md", results)?;
    w("targets.md", report::targets_md(run))?;
    w(
        "results.json",
        serde_json::to_string_pretty(&report::results_json(run)).unwrap() + "\n",
    )?;
    Ok(())
}
