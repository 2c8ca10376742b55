// measurement tool (not a test): the BVH query of scene::shadow::mesh against
// the linear scan at 100k triangles. For each of two meshes (a closed UV sphere
// and a canopy of small random triangles, both ~100k triangles) and a point
// light, the camera rays of a 96x54 image (segment to the first hit, or
// unbounded) are queried both ways; the normalised intervals are checked to
// be identical before anything is timed. Prints the median over 5 runs of the
// total time of each, and the ratio.
//
//   cargo run --release -p airlight-core --example shadow_mesh
use airlight_core::math::{self, Vec3};
use airlight_core::scene::bvh::{Bvh, Triangle};
use airlight_core::scene::shadow::{bvh_occluded, linear_occluded, normalize};
use std::time::Instant;

fn uv_sphere(c: Vec3, r: f64, nu: usize, nv: usize) -> Vec<Triangle> {
    let p = |i: usize, j: usize| {
        let (th, ph) = (math::PI * j as f64 / nv as f64, 2.0 * math::PI * i as f64 / nu as f64);
        [
            c[0] + r * th.sin() * ph.cos(),
            c[1] + r * th.cos(),
            c[2] + r * th.sin() * ph.sin(),
        ]
    };
    let mut out = Vec::new();
    for j in 0..nv {
        for i in 0..nu {
            let (a, b, cc, d) = (p(i, j), p(i + 1, j), p(i + 1, j + 1), p(i, j + 1));
            out.push(Triangle::new([a, b, cc], 0));
            out.push(Triangle::new([a, cc, d], 0));
        }
    }
    out
}

fn canopy(n: usize) -> Vec<Triangle> {
    let mut s = 99u64;
    let mut r = || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let c = [2.0 * r(), 2.0 + 1.2 * r(), 2.0 * r()];
        if c[0] * c[0] + (c[1] - 2.0) * (c[1] - 2.0) / 1.44 + c[2] * c[2] > 4.0 {
            continue;
        }
        let v = |r: &mut dyn FnMut() -> f64| [c[0] + 0.05 * r(), c[1] + 0.05 * r(), c[2] + 0.05 * r()];
        out.push(Triangle::new([v(&mut r), v(&mut r), v(&mut r)], 0));
    }
    out
}

fn main() {
    let l = [2.5, 6.0, -1.0];
    let cam = [0.0, 1.5, -9.0];
    for (name, tris) in [
        ("uv sphere", uv_sphere([0.0, 2.0, 0.0], 2.0, 224, 224)),
        ("canopy", canopy(100_000)),
    ] {
        let bvh = Bvh::build(tris);
        let (w, h) = (96, 54);
        let mut rays = Vec::new();
        for j in 0..h {
            for i in 0..w {
                let x = (2.0 * (i as f64 + 0.5) / w as f64 - 1.0) * 0.7 * 16.0 / 9.0;
                let y = (1.0 - 2.0 * (j as f64 + 0.5) / h as f64) * 0.7;
                let d = math::normalize([x, y + 0.05, 1.0]).unwrap();
                let t1 = bvh
                    .intersect(cam, d, 0.0, f64::INFINITY)
                    .map_or(f64::INFINITY, |(t, _)| t);
                rays.push((d, t1));
            }
        }
        let scale = math::norm(math::sub(cam, l));
        let mut shadowed = 0;
        let mut tested = 0u64;
        for &(d, t1) in &rays {
            let (mut a, mut b) = (Vec::new(), Vec::new());
            tested += bvh_occluded(&bvh, l, cam, d, 0.0, t1, &mut a) as u64;
            linear_occluded(&bvh.triangles, l, cam, d, 0.0, t1, &mut b);
            normalize(&mut a, 0.0, t1, scale);
            normalize(&mut b, 0.0, t1, scale);
            assert_eq!(a, b, "BVH query and linear scan differ");
            shadowed += !a.is_empty() as usize;
        }
        let mut tb = Vec::new();
        let mut tl = Vec::new();
        for _ in 0..5 {
            let t = Instant::now();
            let mut n = 0;
            for &(d, t1) in &rays {
                let mut a = Vec::new();
                bvh_occluded(&bvh, l, cam, d, 0.0, t1, &mut a);
                normalize(&mut a, 0.0, t1, scale);
                n += a.len();
            }
            tb.push(t.elapsed().as_secs_f64());
            std::hint::black_box(n);
            let t = Instant::now();
            let mut n = 0;
            for &(d, t1) in &rays {
                let mut b = Vec::new();
                linear_occluded(&bvh.triangles, l, cam, d, 0.0, t1, &mut b);
                normalize(&mut b, 0.0, t1, scale);
                n += b.len();
            }
            tl.push(t.elapsed().as_secs_f64());
            std::hint::black_box(n);
        }
        tb.sort_by(f64::total_cmp);
        tl.sort_by(f64::total_cmp);
        let nr = rays.len() as f64;
        println!(
            "{name}: {} triangles, {} segments ({shadowed} shadowed), identical intervals; BVH query tests {:.2}% of the triangles; median per segment: BVH {:.2} us, linear {:.1} us, ratio {:.0}x",
            bvh.triangles.len(),
            rays.len(),
            100.0 * tested as f64 / (nr * bvh.triangles.len() as f64),
            tb[2] / nr * 1e6,
            tl[2] / nr * 1e6,
            tl[2] / tb[2]
        );
    }
}
