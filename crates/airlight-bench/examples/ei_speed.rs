//! ns per call of the complex `E1` / `Ei` on the arguments the method
//! produces, against scipy's complex `exp1` / `expi` on the same points in the
//! same run:
//!
//! `cargo run --release -p airlight-bench --example ei_speed [points] [seed] [lines|disc50]`
//!
//! Points (the `E1` argument `u`; `Ei` is evaluated at `z = -u`): half on the
//! v line `u = H (v + i)`, `v` in (0, 1] (math-notes: `z = -H (v + i)`), half
//! on the w line `u = H/|w| - i H`, `w` in [-1, 0) (`z = H/w + i H`; its mirror
//! `H (v + i)`, `v >= 1`, is what the closed form and the moments pass to
//! `e1_scaled_c` at the segment's far side), `H` log-uniform over 1e-9 to 1e3,
//! `|u| <= 1e3` (points beyond are drawn again). Fixed seed. `disc50`
//! instead: `u` uniform over the disc `|u| <= 50` of the whole plane (the
//! distribution of issue 10's first figure; half of it is the right
//! half-plane of `Ei`, which the method does not produce).
//!
//! Per point: `REPS` calls on the same argument, the best of `BATCHES`
//! batches, divided by `REPS`; the figure quoted is the median over the points
//! (also per region of `special::region`). "stream": all points in a row (the
//! branch predictor and the caches see the mix), best of `BATCHES`, mean per
//! call. scipy: `crates/airlight-bench/scripts/scipy_ei.py` (numpy arrays of
//! copies of each point, so Python's call overhead is spread out).

use std::collections::BTreeMap;
use std::hint::black_box;
use std::io::Write;
use std::time::Instant;

use airlight_core::special::{e1, e1_scaled_c, ei, region};
use num_complex::Complex64 as C;

const REPS: usize = 2000;
const BATCHES: usize = 5;

/// splitmix64 in [0, 1)
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn points(n: usize, seed: u64, disc: bool) -> Vec<C> {
    let mut rng = Rng(seed);
    let mut out = Vec::with_capacity(n);
    while disc && out.len() < n {
        let u = C::new(100.0 * rng.next() - 50.0, 100.0 * rng.next() - 50.0);
        if u.norm() <= 50.0 && u.norm() > 0.0 {
            out.push(u);
        }
    }
    while out.len() < n {
        let h = 10f64.powf(-9.0 + 12.0 * rng.next());
        let u = if out.len() % 2 == 0 {
            C::new(h * (1.0 - rng.next()), h)
        } else {
            let w = -(1.0 - rng.next());
            C::new(-h / w, -h)
        };
        if u.norm() <= 1e3 {
            out.push(u);
        }
    }
    out
}

fn per_call(f: &dyn Fn(C) -> C, u: C) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..BATCHES {
        let t = Instant::now();
        for _ in 0..REPS {
            black_box(f(black_box(u)));
        }
        best = best.min(t.elapsed().as_nanos() as f64 / REPS as f64);
    }
    best
}

fn stream(f: &dyn Fn(C) -> C, us: &[C]) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..BATCHES {
        let t = Instant::now();
        for &u in us {
            black_box(f(black_box(u)));
        }
        best = best.min(t.elapsed().as_nanos() as f64 / us.len() as f64);
    }
    best
}

fn median(v: &[f64]) -> f64 {
    let mut v = v.to_vec();
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    if v.is_empty() {
        f64::NAN
    } else {
        v[v.len() / 2]
    }
}

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().map(|s| s.parse().unwrap()).unwrap_or(1000);
    let seed: u64 = args.next().map(|s| s.parse().unwrap()).unwrap_or(20261216);
    let dist = args.next().unwrap_or_else(|| "lines".into());
    assert!(
        dist == "lines" || dist == "disc50",
        "distribution: lines or disc50, not {dist}"
    );
    let us = points(n, seed, dist == "disc50");
    let funcs: [(&str, &dyn Fn(C) -> C); 3] = [
        ("e1_scaled_c(u)", &|u| e1_scaled_c(u)),
        ("e1(u)", &|u| e1(u)),
        ("ei(-u)", &|u| ei(-u)),
    ];
    let ours: Vec<Vec<f64>> = funcs
        .iter()
        .map(|(_, f)| us.iter().map(|&u| per_call(*f, u)).collect())
        .collect();
    let ours_stream: Vec<f64> = funcs.iter().map(|(_, f)| stream(*f, &us)).collect();

    // scipy on the same points
    let path = std::env::temp_dir().join(format!("ei_speed_points_{}.txt", std::process::id()));
    {
        let mut f = std::fs::File::create(&path).unwrap();
        for u in &us {
            writeln!(f, "{:e} {:e}", u.re, u.im).unwrap();
        }
    }
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/scripts/scipy_ei.py");
    let out = std::process::Command::new("python3").arg(script).arg(&path).output();
    let _ = std::fs::remove_file(&path);
    let scipy: Option<serde_json::Value> = match out {
        Ok(o) if o.status.success() => serde_json::from_slice(&o.stdout).ok(),
        Ok(o) => {
            eprintln!("scipy script failed: {}", String::from_utf8_lossy(&o.stderr));
            None
        }
        Err(e) => {
            eprintln!("python3 not run: {e}");
            None
        }
    };
    let sc = |k: &str| -> Option<Vec<f64>> {
        scipy
            .as_ref()
            .map(|v| v[k].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect())
    };
    let (s_e1, s_ei) = (sc("exp1"), sc("expi"));

    println!(
        "{} points ({dist}, seed {seed}); ns per call, median over points",
        us.len()
    );
    if let Some(v) = &scipy {
        println!("scipy {}", v["scipy"].as_str().unwrap_or("?"));
    }
    // per region of Ei's argument z = -u
    let mut groups: BTreeMap<String, Vec<usize>> = BTreeMap::new();
    for (i, &u) in us.iter().enumerate() {
        groups.entry(format!("{:?}", region(-u))).or_default().push(i);
    }
    groups.insert("all".into(), (0..us.len()).collect());
    println!("| region | n | e1_scaled_c | e1 | ei | scipy exp1 | scipy expi | exp1 / e1_scaled_c | expi / ei |");
    println!("|---|---|---|---|---|---|---|---|---|");
    for (name, idx) in &groups {
        let pick = |v: &[f64]| median(&idx.iter().map(|&i| v[i]).collect::<Vec<_>>());
        let (a, b, c) = (pick(&ours[0]), pick(&ours[1]), pick(&ours[2]));
        let (d, e) = (
            s_e1.as_ref().map(|v| pick(v)).unwrap_or(f64::NAN),
            s_ei.as_ref().map(|v| pick(v)).unwrap_or(f64::NAN),
        );
        println!(
            "| {name} | {} | {a:.0} | {b:.0} | {c:.0} | {d:.0} | {e:.0} | {:.1} | {:.1} |",
            idx.len(),
            d / a,
            e / c
        );
    }
    let get = |k: &str| scipy.as_ref().and_then(|v| v[k].as_f64()).unwrap_or(f64::NAN);
    println!(
        "stream (mean per call): e1_scaled_c {:.0}, e1 {:.0}, ei {:.0}; scipy exp1 {:.0}, expi {:.0}",
        ours_stream[0],
        ours_stream[1],
        ours_stream[2],
        get("exp1_stream"),
        get("expi_stream")
    );
}
