//! The f32 complex Ei of ei.wgsl on a real adapter against tests/data/ei.jsonl
//! (mpmath, 25 digits), by category and by the shader's region.
//!
//! Two errors are reported: against the reference at the exact input, which
//! includes the rounding of z to f32 (a relative error of about |z| 6e-8 that
//! no f32 algorithm avoids), and against airlight-core's f64 Ei at the
//! f32-rounded input, which is the algorithm's own error; the latter is held
//! below `tol::EI_REL` for |z| <= 1e3.

mod common;

use std::collections::BTreeMap;

use airlight_gpu::device::{groups_for, pipeline, run_compute};
use airlight_gpu::shader::{Entry, PhaseKind, SeriesParams, Variant};
use common::{quantiles, tol};
use num_complex::Complex64 as C;

fn region(z: C) -> &'static str {
    let a = z.norm();
    if (z - C::new(0.372_507_410_781_366_6, 0.0)).norm() < 0.08 {
        "root"
    } else if a >= 20.0 {
        "asymptotic"
    } else if a <= 2.0 || (z.re > 0.0 && z.im * z.im <= 5.0 * z.re) {
        "power"
    } else {
        "cont_frac"
    }
}

#[test]
fn ei_f32_matches_reference() {
    let Some(gpu) = airlight_gpu::gpu_or_skip("ei_f32_matches_reference") else {
        return;
    };
    let text = std::fs::read_to_string(common::data("ei.jsonl")).unwrap();
    let mut zs = Vec::new();
    let mut refs = Vec::new();
    let mut cats = Vec::new();
    for line in text.lines().filter(|l| !l.trim().is_empty()) {
        let v: serde_json::Value = serde_json::from_str(line).unwrap();
        let z = C::new(v["z"][0].as_f64().unwrap(), v["z"][1].as_f64().unwrap());
        let e = C::new(
            v["ei"][0].as_str().unwrap().parse::<f64>().unwrap(),
            v["ei"][1].as_str().unwrap().parse::<f64>().unwrap(),
        );
        zs.push(z);
        refs.push(e);
        cats.push(v["category"].as_str().unwrap().to_string());
    }
    assert!(!zs.is_empty());
    let input: Vec<[f32; 2]> = zs.iter().map(|z| [z.re as f32, z.im as f32]).collect();
    let v = Variant {
        entry: Entry::EiTest,
        phase: PhaseKind::Isotropic,
        cos_power: false,
        cos_power_int: false,
        cone: false,
        tabulated: false,
        series: SeriesParams::for_tolerance(1e-6),
    };
    let p = pipeline(&gpu.device, &v.source().unwrap(), v.entry_point(), "ei test").unwrap();
    let out = run_compute(
        &gpu.device,
        &gpu.queue,
        &p,
        &[bytemuck::cast_slice(&input)],
        None,
        (input.len() * 16) as u64,
        groups_for(input.len()),
    )
    .unwrap();
    let out: &[[f32; 4]] = bytemuck::cast_slice(&out);
    let mut by_cat: BTreeMap<String, (Vec<f64>, Vec<f64>)> = BTreeMap::new();
    let mut by_region: BTreeMap<&str, (Vec<f64>, Vec<f64>)> = BTreeMap::new();
    let mut worst = (0.0f64, C::new(0.0, 0.0));
    for i in 0..zs.len() {
        let o = out[i];
        let got = C::new(o[0] as f64, o[1] as f64);
        let got = if o[2] > 0.0 {
            C::new(o[0] as f64, o[1] as f64) * (o[2] as f64).exp()
        } else {
            got
        };
        let zr = C::new(input[i][0] as f64, input[i][1] as f64);
        let exact_at_rounded = airlight_core::special::ei(zr);
        let r = refs[i];
        let in_range = r.norm() < 1e300 && r.norm() > 1e-290 && exact_at_rounded.norm().is_finite();
        if !in_range {
            continue;
        }
        assert!(got.re.is_finite() && got.im.is_finite(), "z = {}: {got}", zs[i]);
        let e_ref = (got - r).norm() / r.norm();
        let e_alg = (got - exact_at_rounded).norm() / exact_at_rounded.norm();
        let c = by_cat.entry(cats[i].clone()).or_default();
        c.0.push(e_ref);
        c.1.push(e_alg);
        let g = by_region.entry(region(zr)).or_default();
        g.0.push(e_ref);
        g.1.push(e_alg);
        if zs[i].norm() <= 1e3 && e_alg > worst.0 {
            worst = (e_alg, zs[i]);
        }
    }
    println!("f32 Ei on {}: relative error, median / max (n)", gpu.adapter_name);
    println!("{:<12} {:>24} {:>24}", "", "vs mpmath at exact z", "vs f64 Ei at f32 z");
    for (name, (a, b)) in by_cat
        .iter()
        .map(|(k, v)| (k.as_str(), v))
        .chain(by_region.iter().map(|(k, v)| (*k, v)))
    {
        let (am, ax, n) = quantiles(a.clone());
        let (bm, bx, _) = quantiles(b.clone());
        println!("{name:<12} {am:>9.2e} / {ax:>9.2e} ({n:>3}) {bm:>9.2e} / {bx:>9.2e}");
    }
    println!(
        "worst algorithmic error for |z| <= 1e3: {:.2e} at z = {}",
        worst.0, worst.1
    );
    assert!(
        worst.0 < tol::EI_REL,
        "f32 Ei error {:.2e} at z = {} exceeds {:.0e}",
        worst.0,
        worst.1,
        tol::EI_REL
    );
}
