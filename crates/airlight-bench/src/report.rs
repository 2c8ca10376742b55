//! The results of one run, the targets computed from them, and the writers:
//! Markdown tables (`results.md`, `targets.md`), JSON (`results.json`), and
//! one PNG per category ([`crate::plot`]).
//!
//! "Time at error E" of a method in a category: the median time per
//! evaluation of the cheapest point of its sweep whose **p99** relative
//! error (over the category's queries) is at most E. The Pareto check uses
//! the same p99 error.

use std::fmt::Write as _;

use serde_json::{json, Value};

use crate::mpmath::Check;
use crate::stage::ImageStats;
use crate::sweep::{Stats, BASELINES};

/// The machine the numbers come from.
#[derive(Clone, Debug)]
pub struct Machine {
    pub nproc: usize,
    pub cpu: String,
    pub date: String,
    /// `git describe --always --dirty` of the working tree the suite was built from.
    pub revision: String,
}

impl Machine {
    pub fn detect() -> Machine {
        let nproc = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
        let cpu = std::fs::read_to_string("/proc/cpuinfo")
            .ok()
            .and_then(|s| {
                s.lines()
                    .find(|l| l.starts_with("model name"))
                    .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())
            })
            .unwrap_or_else(|| "unknown".to_string());
        let date = std::process::Command::new("date")
            .arg("-u")
            .arg("+%Y-%m-%d %H:%M UTC")
            .output()
            .ok()
            .and_then(|o| String::from_utf8(o.stdout).ok())
            .map(|s| s.trim().to_string())
            .unwrap_or_else(|| "unknown".to_string());
        let revision = std::process::Command::new("git")
            .args(["-C", env!("CARGO_MANIFEST_DIR"), "describe", "--always", "--dirty"])
            .output()
            .ok()
            .and_then(|o| String::from_utf8(o.stdout).ok())
            .map(|s| s.trim().to_string())
            .filter(|s| !s.is_empty())
            .unwrap_or_else(|| "unknown".to_string());
        Machine {
            nproc,
            cpu,
            date,
            revision,
        }
    }
}

#[derive(Clone, Debug)]
pub struct CategoryResult {
    pub name: String,
    pub group: String,
    pub description: String,
    pub thick: bool,
    pub isotropic: bool,
    pub queries: usize,
    /// Range of `H` over the queries.
    pub h_range: (f64, f64),
    pub stats: Vec<Stats>,
    /// Two complex `e^z E1(z)` evaluations, median ns (isotropic categories).
    pub ei_floor_ns: Option<f64>,
    /// `auto` at 1e-6 timed beside the floor, query by query, median ns.
    pub ei_floor_auto_ns: Option<f64>,
}

#[derive(Clone, Debug)]
pub struct Run {
    pub machine: Machine,
    pub quick: bool,
    pub seed: u64,
    pub per_category: usize,
    pub batch_ns: f64,
    pub batches: usize,
    pub reference_check: Check,
    pub categories: Vec<CategoryResult>,
    pub images: Option<Vec<ImageStats>>,
    pub image_size: (u32, u32),
    pub wall_s: f64,
}

/// The cheapest point of `family` whose p99 error is at most `level`.
pub fn time_at<'a>(stats: &'a [Stats], family: &str, level: f64) -> Option<&'a Stats> {
    stats
        .iter()
        .filter(|s| s.family == family && s.err_p99 <= level)
        .min_by(|a, b| a.time_ns.partial_cmp(&b.time_ns).unwrap())
}

/// The most expensive point of `family` (a lower bound on its time at a level it never reaches).
pub fn slowest<'a>(stats: &'a [Stats], family: &str) -> Option<&'a Stats> {
    stats
        .iter()
        .filter(|s| s.family == family)
        .max_by(|a, b| a.time_ns.partial_cmp(&b.time_ns).unwrap())
}

pub fn fmt_ns(ns: f64) -> String {
    if !ns.is_finite() {
        "—".into()
    } else if ns < 1e3 {
        format!("{ns:.0} ns")
    } else if ns < 1e6 {
        format!("{:.1} µs", ns / 1e3)
    } else if ns < 1e9 {
        format!("{:.2} ms", ns / 1e6)
    } else {
        format!("{:.2} s", ns / 1e9)
    }
}

pub fn fmt_e(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if x.is_finite() {
        format!("{x:.1e}")
    } else {
        "inf".into()
    }
}

fn fmt_param(s: &Stats) -> String {
    match s.param.0 {
        "-" => String::new(),
        "tolerance" => format!("tol {:.0e}", s.param.1),
        name => format!("{name} {}", s.param.1 as u64),
    }
}

fn verified(s: &Stats, run: &Run) -> String {
    if s.family == "reference" {
        let c = &run.reference_check;
        return if c.failing.is_empty() {
            format!("yes (mpmath, {} lines)", c.lines)
        } else {
            format!("NO ({} mpmath lines)", c.failing.len())
        };
    }
    match s.failing {
        Some(0) => "yes".into(),
        Some(n) => format!("NO ({n}/{})", s.queries),
        None => "no claim".into(),
    }
}

/// One target outcome.
#[derive(Clone, Debug)]
pub struct Outcome {
    pub target: String,
    pub category: String,
    pub measured: String,
    pub ratio: f64,
    pub pass: bool,
}

/// Target 1: `auto` on the Pareto front (p99 error). For each point of auto's
/// sweep, the fastest point of each baseline with p99 error at most auto's:
/// fail when it is more than 10% faster (`t_auto > 1.1 t_baseline`).
pub fn pareto(run: &Run) -> Vec<Outcome> {
    let mut out = Vec::new();
    for c in &run.categories {
        let mut worst: Option<(f64, String)> = None;
        for a in c.stats.iter().filter(|s| s.family == "auto") {
            for b in BASELINES {
                if let Some(bs) = time_at(&c.stats, b, a.err_p99) {
                    let r = a.time_ns / bs.time_ns; // > 1.1: the baseline is more than 10% faster
                    if worst.as_ref().is_none_or(|w| r > w.0) {
                        worst = Some((
                            r,
                            format!(
                                "auto {} ({}, p99 {}) vs {} {} ({})",
                                fmt_param(a),
                                fmt_ns(a.time_ns),
                                fmt_e(a.err_p99),
                                b,
                                fmt_param(bs),
                                fmt_ns(bs.time_ns)
                            ),
                        ));
                    }
                }
            }
        }
        let (r, what) = worst.unwrap_or((0.0, "no baseline reaches any of auto's error levels".into()));
        out.push(Outcome {
            target: "pareto".into(),
            category: c.name.clone(),
            measured: what,
            ratio: r,
            pass: r <= 1.1,
        });
    }
    out
}

/// Target 2: at p99 error 1e-6, `auto` against gauss_legendre (3x in thick
/// categories, 1x elsewhere) and ray_march (30x, thick categories).
pub fn at_1e6(run: &Run) -> Vec<Outcome> {
    let level = 1e-6;
    let mut out = Vec::new();
    for c in &run.categories {
        let auto = time_at(&c.stats, "auto", level);
        let mut targets = vec![("gauss_legendre", if c.thick { 3.0 } else { 1.0 })];
        if c.thick {
            targets.push(("ray_march", 30.0));
        }
        for (b, need) in targets {
            let name = format!("{b} / auto >= {need}x at 1e-6");
            let Some(a) = auto else {
                out.push(Outcome {
                    target: name,
                    category: c.name.clone(),
                    measured: "auto never reaches p99 1e-6".into(),
                    ratio: 0.0,
                    pass: false,
                });
                continue;
            };
            match time_at(&c.stats, b, level) {
                Some(bs) => {
                    let r = bs.time_ns / a.time_ns;
                    out.push(Outcome {
                        target: name,
                        category: c.name.clone(),
                        measured: format!(
                            "auto {} {} vs {} {} {}",
                            fmt_param(a),
                            fmt_ns(a.time_ns),
                            b,
                            fmt_param(bs),
                            fmt_ns(bs.time_ns)
                        ),
                        ratio: r,
                        pass: r >= need,
                    });
                }
                None => {
                    // never reaches 1e-6 within the sweep: its time there is above
                    // its slowest point's; gauss_legendre's sweep ends at MAX_NODES,
                    // so there it cannot reach 1e-6 at all
                    let top = slowest(&c.stats, b);
                    let s = top.map(|s| s.time_ns).unwrap_or(f64::NAN);
                    let whole_range = b == "gauss_legendre"
                        && top.is_some_and(|t| t.param.1 as usize == airlight_core::eval::MAX_NODES);
                    let r = s / a.time_ns;
                    let pass = whole_range || r >= need;
                    let why = if whole_range {
                        "cannot reach 1e-6 at all (not even at its maximum of 256 nodes)".to_string()
                    } else if pass {
                        format!(
                            "never reaches 1e-6 in the sweep; its largest point already takes {}",
                            fmt_ns(s)
                        )
                    } else {
                        format!(
                            "never reaches 1e-6 in the sweep (largest point {}): undetermined, counted as a fail",
                            fmt_ns(s)
                        )
                    };
                    out.push(Outcome {
                        target: name,
                        category: c.name.clone(),
                        measured: format!(
                            "auto {} {}; {b} {why}: ratio > {:.1}",
                            fmt_param(a),
                            fmt_ns(a.time_ns),
                            r
                        ),
                        ratio: r,
                        pass,
                    });
                }
            }
        }
    }
    out
}

/// Target 3: isotropic light and phase, auto (at tolerance 1e-6) within 2x
/// of two complex Ei evaluations (issue 5), and within 1.2x (issue 10); auto
/// is timed beside the floor, query by query ([`crate::sweep::ei_floor_ns`]).
pub fn ei_floor(run: &Run) -> Vec<Outcome> {
    let mut out = Vec::new();
    for c in run.categories.iter().filter(|c| c.isotropic) {
        let (Some(floor), Some(a)) = (c.ei_floor_ns, c.ei_floor_auto_ns) else {
            continue;
        };
        let r = a / floor;
        for (level, issue) in [(2.0, 5), (1.2, 10)] {
            out.push(Outcome {
                target: format!("auto / (2 complex Ei) <= {level} (issue {issue})"),
                category: c.name.clone(),
                measured: format!(
                    "issue {issue}, <= {level}: auto tol 1e-6 {} vs two e1_scaled_c {}, timed in turn on each query",
                    fmt_ns(a),
                    fmt_ns(floor)
                ),
                ratio: r,
                pass: r <= level,
            });
        }
    }
    out
}

/// Informational: non-baseline evaluators (adaptive, the paper's first and
/// dual) more than 10% faster than auto at auto's error levels.
pub fn pareto_all(run: &Run) -> Vec<Outcome> {
    let mut out = Vec::new();
    for c in &run.categories {
        for a in c.stats.iter().filter(|s| s.family == "auto") {
            for b in ["adaptive", "first", "dual", "dual_fixed", "closed_form"] {
                if let Some(bs) = time_at(&c.stats, b, a.err_p99) {
                    let r = a.time_ns / bs.time_ns;
                    if r > 1.1 {
                        out.push(Outcome {
                            target: "auto vs other".into(),
                            category: c.name.clone(),
                            measured: format!(
                                "auto {} ({}, p99 {}) vs {} {} ({}, p99 {})",
                                fmt_param(a),
                                fmt_ns(a.time_ns),
                                fmt_e(a.err_p99),
                                b,
                                fmt_param(bs),
                                fmt_ns(bs.time_ns),
                                fmt_e(bs.err_p99)
                            ),
                            ratio: r,
                            pass: false,
                        });
                    }
                }
            }
        }
    }
    out
}

fn header(run: &Run) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Machine: {} ({} logical CPUs as seen by the process, shared with other work), {}.",
        run.machine.cpu, run.machine.nproc, run.machine.date
    );
    let _ = writeln!(
        s,
        "Code: working tree at `{}` (the revision at the start of the run; `-dirty`: with uncommitted edits).",
        run.machine.revision
    );
    let _ = writeln!(
        s,
        "Run: {} mode, seed {}, {} queries a category, each query timed as the fastest of {} batches of >= {:.0} µs; whole run {:.0} s.\n",
        if run.quick { "**quick**" } else { "default" },
        run.seed,
        run.per_category,
        run.batches,
        run.batch_ns / 1e3,
        run.wall_s
    );
    s
}

const SUMMARY_FAMILIES: [&str; 7] = [
    "auto",
    "adaptive",
    "dual",
    "first",
    "gauss_legendre",
    "ray_march",
    "equiangular",
];

pub fn results_md(run: &Run) -> String {
    let mut s = String::from("# Run time against error: results\n\n");
    s += &header(run);
    let c = &run.reference_check;
    let _ = writeln!(
        s,
        "Reference check: `reference` against the 40-digit mpmath data, {} lines, max relative error {} ({}).\n",
        c.lines,
        fmt_e(c.max_err),
        if c.failing.is_empty() {
            "all within 1e-10"
        } else {
            "FAILING"
        }
    );
    s += "Errors are relative, against `reference`, over the queries of the category; times are the median over the queries of the time per evaluation (single thread). \
          `verified`: a method with a claimed error (auto/adaptive: 10x its tolerance; reference: 1e-10 against mpmath) fails a query beyond it: `NO (failing/total)`.\n\n";
    s += "## Time at p99 relative error <= 1e-6\n\nThe cheapest point of each sweep whose p99 error is <= 1e-6 (`—`: never, within the sweep).\n\n";
    s += "| category | H | ";
    s += &SUMMARY_FAMILIES.join(" | ");
    s += " |\n|---|---|";
    s += &"---|".repeat(SUMMARY_FAMILIES.len());
    s += "\n";
    for c in &run.categories {
        let _ = write!(
            s,
            "| [{}](#{}) | {}..{} |",
            c.name,
            c.name.replace('.', ""),
            fmt_e(c.h_range.0),
            fmt_e(c.h_range.1)
        );
        for f in SUMMARY_FAMILIES {
            match time_at(&c.stats, f, 1e-6) {
                Some(p) => {
                    let _ = write!(s, " {} ({}) |", fmt_ns(p.time_ns), fmt_param(p));
                }
                None => s += " — |",
            }
        }
        s += "\n";
    }
    s += "\n";
    for c in &run.categories {
        let _ = writeln!(
            s,
            "## {}\n\n{} ({} queries, H {}..{}). ![{}](plots/{}.png)\n",
            c.name,
            c.description,
            c.queries,
            fmt_e(c.h_range.0),
            fmt_e(c.h_range.1),
            c.name,
            c.name
        );
        if let Some(f) = c.ei_floor_ns {
            let _ = writeln!(
                s,
                "Floor: two complex `e1_scaled_c` evaluations, median {} (auto at 1e-6 timed beside it, query by query: {}).\n",
                fmt_ns(f),
                c.ei_floor_auto_ns.map_or("-".into(), fmt_ns)
            );
        }
        s += "| method | parameter | time / eval | work (median) | err median | err p99 | err max | verified |\n|---|---|---|---|---|---|---|---|\n";
        for st in &c.stats {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} | {} | {} |",
                st.family,
                fmt_param(st),
                fmt_ns(st.time_ns),
                st.work_median,
                fmt_e(st.err_median),
                fmt_e(st.err_p99),
                fmt_e(st.err_max),
                verified(st, run)
            );
        }
        s += "\n";
    }
    if let Some(images) = &run.images {
        s += &images_md(run, images);
    }
    s
}

pub fn images_md(run: &Run, images: &[ImageStats]) -> String {
    let mut s = format!(
        "## Whole images: the concert stage at {}x{}\n\n`examples/stage.toml` (3 spots, non-grey haze, hg 0.55), 1 sample per pixel, rendered through `airlight_core::scene::Scene::pixel` on one thread. \
         Image error: relative RMSE of the air-light image (all pixels, RGB) against the `reference` render, `sqrt(sum (A - A_ref)^2 / sum A_ref^2)`; max: the largest per-pixel relative error among pixels whose reference air-light exceeds 1e-3 of the image's mean. ![stage](plots/stage.png)\n\n",
        run.image_size.0, run.image_size.1
    );
    s += "| method | parameter | render time | air-light relative RMSE | max pixel relative error |\n|---|---|---|---|---|\n";
    for im in images {
        let _ = writeln!(
            s,
            "| {} | {} | {:.2} s | {} | {} |",
            im.family,
            im.param,
            im.seconds,
            fmt_e(im.rel_rmse),
            fmt_e(im.max_rel)
        );
    }
    s + "\n"
}

fn outcome_table(s: &mut String, o: &[Outcome], ratio_name: &str) {
    let _ = writeln!(s, "| category | {ratio_name} | pass | measured |\n|---|---|---|---|");
    for x in o {
        let _ = writeln!(
            s,
            "| {} | {:.2} | {} | {} |",
            x.category,
            x.ratio,
            if x.pass { "pass" } else { "**FAIL**" },
            x.measured
        );
    }
    let n = o.iter().filter(|x| x.pass).count();
    let _ = writeln!(s, "\n{} of {} pass.\n", n, o.len());
}

pub fn targets_md(run: &Run) -> String {
    let mut s = String::from("# Targets (issue 5): measured, from one run\n\n");
    s += &header(run);
    s += "Error level: the **p99** relative error over a category's queries; a method's time at a level: its cheapest sweep point that reaches it (see results.md). \
          The numbers are what one run on a shared, noisy machine measured; nothing was tuned to make a target pass.\n\n";
    s += "## 1. `auto` on the Pareto front in every category\n\nFor every point of auto's sweep, the fastest point of each baseline (gauss_legendre, ray_march, equiangular) with p99 error at most auto's. \
          Ratio = t_auto / t_baseline at the worst such pair; pass when <= 1.1 (no baseline more than 10% faster).\n\n";
    outcome_table(&mut s, &pareto(run), "worst t_auto / t_baseline");
    s += "## 2. At p99 error 1e-6: `auto` >= 3x faster than gauss_legendre and >= 30x faster than ray_march in thick categories (H >= 10), >= 1x gauss_legendre elsewhere\n\n";
    outcome_table(&mut s, &at_1e6(run), "t_baseline / t_auto");
    s += "## 3. Isotropic light and phase: `auto` within 2x (issue 5) and 1.2x (issue 10) of two complex Ei evaluations\n\nThe floor: `airlight_core::special::e1_scaled_c` at the closed form's two arguments `H (v_a + i)`, `H (v_b + i)` of each query (unbounded rays: `v_a` twice). `auto` at tolerance 1e-6 is timed beside it, in turn on each query (three alternations, the fastest of each), so that the machine's load cannot change between the two; the medians over the category are compared.\n\n";
    outcome_table(&mut s, &ei_floor(run), "t_auto / t_floor");
    let other = pareto_all(run);
    s += "## For the record: other evaluators faster than `auto` at auto's own error levels\n\nNot a target (they are not baselines), but where `auto`'s choice leaves speed on the table.\n\n";
    if other.is_empty() {
        s += "None.\n";
    } else {
        outcome_table(&mut s, &other, "t_auto / t_other");
    }
    s
}

fn stats_json(s: &Stats) -> Value {
    let num = |x: f64| if x.is_finite() { json!(x) } else { json!(null) };
    json!({
        "method": s.family,
        "param": s.param.0,
        "value": s.param.1,
        "time_ns": s.time_ns,
        "work_median": s.work_median,
        "err_median": num(s.err_median),
        "err_p99": num(s.err_p99),
        "err_max": num(s.err_max),
        "failing": s.failing,
        "queries": s.queries,
    })
}

fn outcomes_json(o: &[Outcome]) -> Value {
    Value::Array(o.iter().map(|x| json!({"target": x.target, "category": x.category, "ratio": if x.ratio.is_finite() { json!(x.ratio) } else { json!(null) }, "pass": x.pass, "measured": x.measured})).collect())
}

pub fn results_json(run: &Run) -> Value {
    json!({
        "machine": {"nproc": run.machine.nproc, "cpu": run.machine.cpu, "date": run.machine.date, "revision": run.machine.revision},
        "quick": run.quick,
        "seed": run.seed,
        "queries_per_category": run.per_category,
        "timing": {"batch_ns": run.batch_ns, "batches": run.batches, "statistic": "median over queries of the fastest batch's time per evaluation"},
        "error_level_statistic": "p99",
        "reference_check": {"lines": run.reference_check.lines, "max_rel_err": run.reference_check.max_err, "failing": run.reference_check.failing.iter().map(|x| x.0).collect::<Vec<_>>()},
        "categories": run.categories.iter().map(|c| json!({
            "name": c.name, "group": c.group, "description": c.description, "thick": c.thick, "isotropic": c.isotropic,
            "queries": c.queries, "h_min": c.h_range.0, "h_max": c.h_range.1,
            "ei_floor_ns": c.ei_floor_ns, "ei_floor_auto_ns": c.ei_floor_auto_ns,
            "points": c.stats.iter().map(stats_json).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
        "images": run.images.as_ref().map(|v| v.iter().map(|i| json!({"method": i.family, "param": i.param, "seconds": i.seconds, "rel_rmse": i.rel_rmse, "max_rel": i.max_rel})).collect::<Vec<_>>()),
        "image_size": [run.image_size.0, run.image_size.1],
        "targets": {"pareto": outcomes_json(&pareto(run)), "at_1e-6": outcomes_json(&at_1e6(run)), "ei_floor": outcomes_json(&ei_floor(run)), "others_faster_than_auto": outcomes_json(&pareto_all(run))},
        "wall_s": run.wall_s,
    })
}
