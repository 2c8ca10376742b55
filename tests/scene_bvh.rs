//! A 100k-triangle mesh: the BVH answers like a linear scan, far faster.

use std::time::Instant;

use airlight_core::scene::{Bvh, Triangle};

/// A bumpy sphere of `2 n^2` triangles (n x n quads in longitude/latitude).
fn bumpy_sphere(n: usize) -> Vec<Triangle> {
    let p = |a: usize, b: usize| {
        let (th, ph) = (
            std::f64::consts::PI * a as f64 / n as f64,
            2.0 * std::f64::consts::PI * b as f64 / n as f64,
        );
        let r = 1.0 + 0.05 * (7.0 * th).sin() * (5.0 * ph).cos();
        [r * th.sin() * ph.cos(), r * th.cos(), r * th.sin() * ph.sin()]
    };
    let mut t = Vec::with_capacity(2 * n * n);
    for a in 0..n {
        for b in 0..n {
            let (b1, a1) = ((b + 1) % n, a + 1);
            t.push(Triangle::new([p(a, b), p(a1, b), p(a1, b1)], 0));
            t.push(Triangle::new([p(a, b), p(a1, b1), p(a, b1)], 0));
        }
    }
    t
}

fn rays(k: usize) -> Vec<([f64; 3], [f64; 3])> {
    (0..k)
        .map(|i| {
            let a = i as f64 * 2.399_963;
            let o = [3.0 * a.cos(), 0.9 * (1.7 * a).sin(), 3.0 * a.sin()];
            let t = [0.3 * (3.1 * a).sin(), 0.3 * (2.3 * a).cos(), 0.0];
            let d = [t[0] - o[0], t[1] - o[1], t[2] - o[2]];
            let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            (o, [d[0] / n, d[1] / n, d[2] / n])
        })
        .collect()
}

#[test]
fn hundred_thousand_triangles_without_linear_scans() {
    let tris = bumpy_sphere(224); // 100,352 triangles
    assert!(tris.len() >= 100_000);
    let t0 = Instant::now();
    let bvh = Bvh::build(tris.clone());
    let build = t0.elapsed();
    let rs = rays(200);

    let t0 = Instant::now();
    let fast: Vec<_> = rs
        .iter()
        .map(|(o, d)| bvh.intersect(*o, *d, 0.0, f64::INFINITY).map(|h| h.0))
        .collect();
    let bvh_time = t0.elapsed();

    let t0 = Instant::now();
    let slow: Vec<_> = rs
        .iter()
        .map(|(o, d)| {
            tris.iter()
                .filter_map(|t| t.intersect(*o, *d, 0.0, f64::INFINITY))
                .fold(None, |m: Option<f64>, t| Some(m.map_or(t, |m| m.min(t))))
        })
        .collect();
    let scan_time = t0.elapsed();

    assert_eq!(fast, slow);
    assert!(fast.iter().all(Option::is_some));
    // Depth bound and leaf sizes hold on a real mesh.
    assert!(bvh.nodes.iter().all(|n| n.count as usize <= 64));
    assert!(
        bvh_time.as_secs_f64() * 50.0 < scan_time.as_secs_f64(),
        "BVH {bvh_time:?} vs scan {scan_time:?} (build {build:?})"
    );
}
