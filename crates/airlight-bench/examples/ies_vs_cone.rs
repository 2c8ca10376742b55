//! Render time of tabulated (IES) lights against cone lights of the same
//! extent, on the CPU, one thread: the concert stage (`examples/stage.toml`)
//! as it is, and with each cone light replaced by a table sampled from that
//! cone's falloff every `step` degrees (knots on the inner and outer angles;
//! profile error at most `8 h / (27 (cos a_i - cos a_o))`, tests/tabulated.rs),
//! rendered alternately `runs` times each; medians and their ratio.
//!
//! `cargo run --release -p airlight-bench --example ies_vs_cone -- [width height runs step tolerance]`

use std::path::Path;

use airlight_bench::stage;
use airlight_core::{Light, Method, Profile};

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    v[v.len() / 2]
}

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let arg = |k: usize, d: f64| a.get(k).map(|s| s.parse().unwrap()).unwrap_or(d);
    let (w, h, runs, step, tol) = (
        arg(0, 160.0) as u32,
        arg(1, 90.0) as u32,
        arg(2, 5.0) as usize,
        arg(3, 0.5),
        arg(4, 1e-3),
    );
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/stage.toml");
    let cone_scene = stage::load(&path, w, h, Method::Auto { tolerance: tol }).unwrap();
    let mut ies_scene = cone_scene.clone();
    let mut replaced = 0;
    for (l, _) in ies_scene.lights.iter_mut() {
        if let Profile::Cone(c) = l.profile() {
            let p = l.profile();
            let n = (c.outer_deg() / step).ceil() as usize + 1;
            let mut angles: Vec<f64> = (0..n).map(|k| k as f64 * step).collect();
            angles.extend([c.inner_deg(), c.outer_deg(), 90.0]);
            angles.retain(|x| *x <= 90.0);
            angles.sort_by(|a, b| a.partial_cmp(b).unwrap());
            angles.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
            let values: Vec<f64> = angles.iter().map(|t| p.eval(t.to_radians().cos())).collect();
            let table = Profile::tabulated(&angles, &values, 1.0).unwrap();
            *l = Light::spot(l.position(), l.axis(), table).unwrap();
            replaced += 1;
        }
    }
    let (mut tc, mut ti) = (Vec::new(), Vec::new());
    let (mut img_c, mut img_i) = (Vec::new(), Vec::new());
    for _ in 0..runs {
        let (ic, sc) = stage::render(&cone_scene).unwrap();
        let (ii, si) = stage::render(&ies_scene).unwrap();
        tc.push(sc);
        ti.push(si);
        img_c = ic;
        img_i = ii;
    }
    let (rmse, max_rel) = stage::compare(&img_i, &img_c);
    let (mc, mi) = (median(&mut tc), median(&mut ti));
    println!(
        "stage {w}x{h}, auto {tol:e}, {replaced} cone lights as tables every {step} deg: cone {mc:.3} s, ies {mi:.3} s (medians of {runs}), ratio ies/cone {:.3}; image rel. RMSE {rmse:.2e}, max rel {max_rel:.2e}",
        mi / mc
    );
}
